//! A general lumped-parameter system: rigid bodies with a chosen subset of their degrees of
//! freedom, linear spring-dampers (supports) and line-of-action couplings, the assembled mass,
//! damping and stiffness matrices, and the undamped natural frequencies and mode shapes.
//!
//! This module knows nothing of gears: a coupling is a spring along a unit direction whose ends
//! move with the bodies' translations and, through signed lever arms, with their rotations. The
//! trains of [`crate::dynamics::train`] are built on it, and so can the 6-DOF spur pair be (the
//! spur pair's own fast path in [`crate::dynamics::SpurPairModel`] stays as it is).
//!
//! # Coordinates
//!
//! Every body has up to four degrees of freedom, in this order: translations x, y, z (m) of its
//! centre in a fixed frame and a rotation θ (rad) about the z axis, positive anticlockwise
//! seen from +z. A body carries only the ones it is given ([`DofSet`]); a missing one is held
//! at zero. The system's coordinate vector `q` stacks the bodies in the order they were added,
//! each body's present degrees of freedom in the order x, y, z, θ ([`System::index`]).
//!
//! # Elements
//!
//! * A [`Support`] is a spring-damper between a point of a body and the ground, or between
//!   points of two bodies. Along a translation direction n its deflection is
//!   `n · u_a + θ_a (o_a × n)_z - (n · u_b + θ_b (o_b × n)_z)` with `o` the attachment point's
//!   offset from the body's centre in the x-y plane; a torsional support deflects by
//!   `θ_a - θ_b`.
//! * A [`MeshCoupling`] is a spring-damper along a line of action inclined by an angle β_b to
//!   the x-y plane: transverse unit direction `t = (cos φ, sin φ)`, axial sense s = ±1. Its
//!   deflection is
//!   `δ = cos β_b [t · (u_1 - u_2) + a_1 θ_1 + a_2 θ_2] + s sin β_b (z_1 - z_2)`
//!   with a_1, a_2 the signed lever arms of its two ends (for gears, ± the base radius): the
//!   normal line of action has lever arms `a cos β_b` and an axial part `± sin β_b`. Its
//!   stiffness is a [`MeshStiffness`] read at the coupling's phase.
//!
//! Each element contributes `k g gᵀ` to K and `c g gᵀ` to C, with `g` the gradient of its
//! deflection over `q`; the mass matrix is diagonal (m for translations, the polar inertia I
//! for rotations).
//!
//! # Modes
//!
//! [`System::modes`] solves the generalised symmetric eigenproblem `K φ = ω² M φ` by the
//! Cholesky factor of M (`M = L Lᵀ`, `A = L⁻¹ K L⁻ᵀ`, `φ = L⁻ᵀ v`), so the mode shapes are
//! mass-normalised (`φᵀ M φ = 1`).

mod assembly;
mod body;
mod coupling;
mod modes;

pub use assembly::{StiffnessLevel, System};
pub use body::{Body, BodyId, Dof, DofSet};
pub use coupling::{Attachment, Direction, MeshCoupling, MeshEnd, MeshStiffness, Support};
pub use modes::Modes;

/// What can be wrong with a system or one of its elements.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SystemError {
    /// A value outside the values it may take.
    #[error("{element}: {quantity} is {value}: it must be {expected}")]
    Value {
        /// The body, support or coupling (its name).
        element: String,
        /// Which quantity.
        quantity: &'static str,
        /// The offending value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// An element names a body that is not in the system.
    #[error("{element}: no body with index {index} (the system has {bodies})")]
    NoSuchBody {
        /// The support or coupling (its name).
        element: String,
        /// The index given.
        index: usize,
        /// Number of bodies in the system.
        bodies: usize,
    },
    /// An element acts on a degree of freedom that none of its bodies has.
    #[error("{element}: acts on no degree of freedom of its bodies")]
    Inert {
        /// The support or coupling (its name).
        element: String,
    },
    /// The mass matrix is not positive definite (a body without mass on a present DOF).
    #[error("the mass matrix is not positive definite")]
    SingularMass,
    /// The system has no degree of freedom.
    #[error("the system has no degree of freedom")]
    Empty,
}

/// `value` if finite and above zero.
fn check_positive(element: &str, quantity: &'static str, value: f64) -> Result<f64, SystemError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(SystemError::Value {
            element: element.to_string(),
            quantity,
            value,
            expected: "finite and positive",
        })
    }
}

/// `value` if finite and not negative.
fn check_non_negative(
    element: &str,
    quantity: &'static str,
    value: f64,
) -> Result<f64, SystemError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(SystemError::Value {
            element: element.to_string(),
            quantity,
            value,
            expected: "finite and not negative",
        })
    }
}

/// `value` if finite.
fn check_finite(element: &str, quantity: &'static str, value: f64) -> Result<f64, SystemError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(SystemError::Value {
            element: element.to_string(),
            quantity,
            value,
            expected: "a finite number",
        })
    }
}
