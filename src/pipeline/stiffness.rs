//! gear pair -> mesh stiffness curve: what `gearcm stiffness` computes, prints and writes, for
//! the command line and the Python binding alike.
//!
//! The pair (with any shift overrides) is built and checked ([`PairGeometry::new`]), its mesh
//! stiffness computed over one mesh period or one revolution of a gear at the load of a pinion
//! torque (or of [`DEFAULT_LINE_LOAD_N_PER_M`]), beside ISO 6336-1 Method B.

use std::path::{Path, PathBuf};

use serde_json::json;

use crate::geometry::deg_from_rad;
use crate::geometry::{GearGeometry, GeometryError, Member, PairGeometry, PairSpec, Warning};
use crate::io::table::{Column, Table};
use crate::stiffness::iso6336::{self, IsoStiffness};
use crate::stiffness::{MeshCurve, MeshModel, MeshPoint, MeshSummary, Quadrature, StiffnessError};
use crate::units::{mm_from_m, um_from_m};

/// Line load used when no torque is given (N per m of face width): 200 N/mm, a moderate load
/// above the 100 N/mm from which ISO 6336's stiffness values apply.
pub const DEFAULT_LINE_LOAD_N_PER_M: f64 = 200e3;

/// What to compute (the flags of `gearcm stiffness`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffnessOptions {
    /// Pinion shift coefficient instead of the gear file's.
    pub pinion_shift: Option<f64>,
    /// Gear shift coefficient instead of the gear file's.
    pub gear_shift: Option<f64>,
    /// Pinion torque (N m); `None`: [`DEFAULT_LINE_LOAD_N_PER_M`] over the face width.
    pub torque_nm: Option<f64>,
    /// Positions per mesh period.
    pub positions: usize,
    /// One full revolution of this gear instead of one mesh period.
    pub revolution: Option<Member>,
}

/// Why no curve.
#[derive(Debug, thiserror::Error)]
pub enum StiffnessStageError {
    /// The pair's geometry is refused.
    #[error("{path}")]
    Geometry {
        /// The gear file.
        path: PathBuf,
        /// Why.
        #[source]
        source: GeometryError,
    },
    /// The torque is not a positive finite number.
    #[error("--torque-nm is {0}: expected a positive pinion torque in N m")]
    Torque(f64),
    /// The curve cannot be computed.
    #[error(transparent)]
    Curve(#[from] StiffnessError),
}

/// The mesh stiffness of a pair and what `gearcm stiffness` reports beside it.
pub struct StiffnessReport {
    /// The mesh model of the pair.
    pub model: MeshModel,
    /// The curve.
    pub curve: MeshCurve,
    /// Its mean, spread and contact fractions.
    pub summary: MeshSummary,
    /// Largest stiffness of a single tooth pair (N/m), over 401 positions.
    pub single_pair_max_n_per_m: f64,
    /// ISO 6336-1 Method B values of the pair.
    pub iso: IsoStiffness,
    /// The load (N).
    pub load_n: f64,
    /// Where the load came from (`torque_nm`, `default line load 200 N/mm`).
    pub load_source: &'static str,
    /// What the geometry said about the pair.
    pub warnings: Vec<Warning>,
}

/// The stiffness of the pair `spec` (read from `path`, named in messages) with `options`.
pub fn mesh_stiffness(
    spec: PairSpec,
    path: &Path,
    options: &StiffnessOptions,
) -> Result<StiffnessReport, StiffnessStageError> {
    let spec = spec.with_shifts(options.pinion_shift, options.gear_shift);
    let geometry = |source| StiffnessStageError::Geometry {
        path: path.to_path_buf(),
        source,
    };
    let (pair, warnings) = PairGeometry::new(spec).map_err(geometry)?;
    pair.require_spur("the spur mesh stiffness")
        .map_err(geometry)?;
    let iso = iso6336::method_b(&pair);
    let model = MeshModel::new(pair, Quadrature::default());
    let (load_n, load_source) = match options.torque_nm {
        Some(t) => {
            if !(t > 0.0 && t.is_finite()) {
                return Err(StiffnessStageError::Torque(t));
            }
            (model.load_from_torque(t), "torque_nm")
        }
        None => (
            DEFAULT_LINE_LOAD_N_PER_M * model.geometry().spec.face_width_m,
            "default line load 200 N/mm",
        ),
    };
    let curve = match options.revolution {
        Some(member) => model.revolution(member, options.positions, load_n)?,
        None => model.mesh_cycle(options.positions, load_n)?,
    };
    let summary = curve.summary();
    let single_pair_max_n_per_m = model
        .single_pair_curve(401)
        .iter()
        .map(|p| p.stiffness_n_per_m)
        .fold(0.0, f64::max);
    Ok(StiffnessReport {
        model,
        curve,
        summary,
        single_pair_max_n_per_m,
        iso,
        load_n,
        load_source,
        warnings,
    })
}

impl StiffnessReport {
    /// The keys of `gearcm stiffness --json` but `out`; `gear_file` is the file as given.
    pub fn json(&self, gear_file: &str) -> serde_json::Value {
        let geo = self.model.geometry();
        let summary = &self.summary;
        let gear_json = |g: &GearGeometry| {
            json!({
                "teeth": g.teeth,
                "shift_coeff": g.shift_coeff,
                "tip_radius_mm": mm_from_m(g.tip_radius_m),
                "root_radius_mm": mm_from_m(g.root_radius_m),
                "base_radius_mm": mm_from_m(g.base_radius_m),
                "form_radius_mm": mm_from_m(g.profile.form_radius_m),
                "pitch_radius_mm": mm_from_m(g.pitch_radius_m),
                "tip_thickness_mm": mm_from_m(g.tip_thickness_m),
                "undercut": g.profile.undercut,
                "mass_kg": g.mass_kg,
                "inertia_kg_m2": g.inertia_kg_m2,
                "geometric_mass_kg": g.geometric_mass_kg,
                "geometric_inertia_kg_m2": g.geometric_inertia_kg_m2,
            })
        };
        json!({
            "gear_file": gear_file,
            "name": geo.spec.name,
            "mean_n_per_m": summary.mean_n_per_m,
            "std_n_per_m": summary.std_n_per_m,
            "min_n_per_m": summary.min_n_per_m,
            "max_n_per_m": summary.max_n_per_m,
            "single_pair_max_n_per_m": self.single_pair_max_n_per_m,
            "single_pair_fraction": summary.single_pair_fraction,
            "contact_loss_fraction": summary.contact_loss_fraction,
            "contact_ratio": geo.contact_ratio,
            "operating_pressure_angle_deg": deg_from_rad(geo.operating_pressure_angle_rad),
            "centre_distance_mm": mm_from_m(geo.centre_distance_m),
            "base_pitch_mm": mm_from_m(geo.base_pitch_m),
            "load_n": self.load_n,
            "load_source": self.load_source,
            "load_dependent": self.model.is_load_dependent(),
            "mean_loaded_te_um": um_from_m(summary.mean_loaded_te_m),
            "ppv_loaded_te_um": um_from_m(summary.ppv_loaded_te_m),
            "positions": self.curve.points.len(),
            "mesh_periods": self.curve.mesh_periods,
            "iso6336_mesh_n_per_m": self.iso.mesh_n_per_m,
            "iso6336_single_n_per_m": self.iso.single_n_per_m,
            "pinion": gear_json(&geo.pinion),
            "gear": gear_json(&geo.gear),
            "faults": geo.spec.faults.len(),
            "warnings": self.warnings,
        })
    }

    /// The curve as `gearcm stiffness --out` writes it ([`curve_table`]).
    pub fn curve_table(&self) -> Table {
        curve_table(&self.curve)
    }
}

/// The curve as a table: pinion angle, total stiffness, loaded TE and, per pair slot, the
/// pair's stiffness, load share and teeth.
pub fn curve_table(curve: &MeshCurve) -> Table {
    let slots = curve.points.iter().map(|p| p.pair_count).max().unwrap_or(0);
    let mut t = Table::default();
    let col = |f: &dyn Fn(&MeshPoint) -> f64| Column::F64(curve.points.iter().map(f).collect());
    t.push(
        "pinion_angle_deg",
        col(&|p| deg_from_rad(p.pinion_angle_rad)),
    );
    t.push("mesh_stiffness_n_per_m", col(&|p| p.stiffness_n_per_m));
    t.push("loaded_te_um", col(&|p| um_from_m(p.loaded_te_m)));
    t.push(
        "pairs_in_contact",
        Column::U64(
            curve
                .points
                .iter()
                .map(|p| p.loaded_pairs() as u64)
                .collect(),
        ),
    );
    for i in 0..slots {
        let get = |p: &MeshPoint| p.pairs().get(i).copied();
        t.push(
            format!("pair{i}_stiffness_n_per_m"),
            col(&|p| get(p).map_or(f64::NAN, |s| s.stiffness_n_per_m)),
        );
        t.push(
            format!("pair{i}_load_share"),
            col(&|p| get(p).map_or(f64::NAN, |s| s.load_share)),
        );
        t.push(
            format!("pair{i}_roll_mm"),
            col(&|p| get(p).map_or(f64::NAN, |s| mm_from_m(s.roll_m))),
        );
        t.push(
            format!("pair{i}_pinion_tooth"),
            Column::I64(
                curve
                    .points
                    .iter()
                    .map(|p| get(p).map_or(-1, |s| s.pinion_tooth as i64))
                    .collect(),
            ),
        );
        t.push(
            format!("pair{i}_gear_tooth"),
            Column::I64(
                curve
                    .points
                    .iter()
                    .map(|p| get(p).map_or(-1, |s| s.gear_tooth as i64))
                    .collect(),
            ),
        );
    }
    t
}
