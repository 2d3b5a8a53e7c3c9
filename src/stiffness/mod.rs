//! Time-varying mesh stiffness of a spur pair by the potential-energy method.
//!
//! A tooth pair in contact at pinion roll coordinate `s` (see [`crate::geometry::PairGeometry`])
//! is a chain of springs:
//!
//! `1/k = 1/k_h + sum over both teeth of (1/k_b + 1/k_s + 1/k_a + 1/k_f)`
//!
//! with the tooth terms of [`tooth`] and the Hertzian term of seed 000,
//! `k_h = pi E L / (4 (1 - nu^2))`, written for two materials as
//! `k_h = pi L / (2 [(1 - nu_1^2)/E_1 + (1 - nu_2^2)/E_2])` (the same value for one material).
//!
//! The pairs in contact share the load: with no modification, as parallel springs
//! (`k_mesh = sum k_i`, load share `k_i / k_mesh`). With tip or root relief or lead crowning,
//! each pair `i` (and each face slice `j`) starts carrying load only once the approach `d`
//! exceeds its unloaded separation `Delta_ij`: the approach solves
//! `sum k_ij max(d - Delta_ij, 0) = F` exactly, the mesh stiffness is the tangent stiffness
//! `sum k_ij` over the springs in contact (so it depends on the load), and the loaded
//! transmission error is `d`.
//!
//! The double-contact sum counts the gear bodies once per pair, as seed 000 and most
//! potential-energy papers do; the body-coupling correction of Xie et al. 2018 (Mech. Syst.
//! Signal Process. 111:331-347, a few percent lower in double contact) is not applied.

pub mod helix_table;
pub mod iso6336;
pub mod load_map;
pub mod mesh;
pub mod sliced;
pub mod slices;
pub mod table;
pub mod tooth;

pub use helix_table::{HelixContact, HelixRow, HelixTable};
pub use mesh::{MeshCurve, MeshModel, MeshPoint, MeshSummary, PairState};
pub use sliced::{
    Helical, SliceLoad, SlicedCurve, SlicedMesh, SlicedPair, SlicedPoint, SlicedSummary,
};
pub use slices::{HelixFace, Slice, SliceSet, Spring};
pub use table::{MeshTable, TableRow};
pub use tooth::{Quadrature, Section, ToothCompliance, ToothTable};

/// Why a stiffness computation cannot be done.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum StiffnessError {
    /// A setting outside its range.
    #[error("{name} is {value}: {expected}")]
    OutOfRange {
        /// Parameter name.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// What would be right.
        expected: String,
    },
}
