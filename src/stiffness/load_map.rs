//! Load distribution over the flanks of a sliced pair (seed 001 §5.1): the normal load on each
//! loaded slice at each position, its Coulomb friction, friction torque and Hertzian pressure.
//!
//! * Normal load `F_ij = k_ij (d - Delta_ij)` from the contact solution (so the slice loads
//!   of a position add up to the mesh load); the seed's `F_i = k_i F / sum k` is the same
//!   thing without modification.
//! * Friction `f = mu F sign(s - s_pitch)`, `mu` = [`FRICTION_COEFF`] by default: the sliding
//!   velocity reverses at the pitch point `s_pitch`, so the friction force flips there (0 on
//!   the pitch line itself). It acts in the transverse plane, normal to the plane of action.
//! * Friction torque on the pinion `T_f = f s`: the friction force is perpendicular to the
//!   line of action at the contact point, so its lever arm about the pinion axis is the
//!   distance from the base tangent point `T_1` to the contact along the line of action, the
//!   roll coordinate `s`. The seed writes `T_f = f r_b`; `r_b` is the lever arm of the normal
//!   force (the line of action is tangent to the base circle), not of the friction force.
//! * Peak Hertzian pressure of the slice (line contact):
//!   `p_0 = sqrt(w E* / (pi R))` with the line load `w = F / (w_j / cos beta_b)` on the
//!   contact-line length of the slice, `1/E* = (1 - nu_1^2)/E_1 + (1 - nu_2^2)/E_2`, and the
//!   relative radius in the normal section `1/R = (1/rho_1 + 1/rho_2) cos beta_b`
//!   (`rho_n = rho_t / cos beta_b`, `rho_t` the transverse involute radii `s` and `g - s`; for a
//!   ring, whose flank is concave, `1/R = (1/rho_1 - 1/rho_2) cos beta_b` with `rho_2 = g + s`).

use crate::geometry::Member;

use super::StiffnessError;
use super::sliced::{Scratch, SlicedMesh};

/// Friction coefficient of seed 001 §5.1 (a constant mean value).
pub const FRICTION_COEFF: f64 = 0.05;

/// One loaded slice at one position.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LoadMapRow {
    /// Position index within the curve.
    pub position: usize,
    /// Pinion angle (rad).
    pub pinion_angle_rad: f64,
    /// Helix (0 or 1).
    pub helix: usize,
    /// Engagement number of the tooth pair.
    pub engagement: i64,
    /// Pinion tooth.
    pub pinion_tooth: u32,
    /// Gear tooth.
    pub gear_tooth: u32,
    /// Slice index.
    pub slice: usize,
    /// Axial position of the slice centre from the reference section (m).
    pub axial_m: f64,
    /// Roll coordinate of the contact (m).
    pub roll_m: f64,
    /// Contact radius on the pinion (m).
    pub pinion_radius_m: f64,
    /// Contact radius on the gear (m).
    pub gear_radius_m: f64,
    /// Normal load on the slice (N).
    pub normal_load_n: f64,
    /// Normal load per unit contact-line length (N/m).
    pub line_load_n_per_m: f64,
    /// Friction force `mu F sign(s - s_pitch)` (N).
    pub friction_force_n: f64,
    /// Friction torque on the pinion `f s` (N m).
    pub friction_torque_nm: f64,
    /// Peak Hertzian pressure (Pa).
    pub hertz_pressure_pa: f64,
}

/// The load map over `positions` positions of one mesh period under normal load `load_n`,
/// friction coefficient `mu`.
pub fn load_map(
    mesh: &SlicedMesh,
    positions: usize,
    load_n: f64,
    mu: f64,
) -> Result<Vec<LoadMapRow>, StiffnessError> {
    if !(2..=1_000_000).contains(&positions) {
        return Err(StiffnessError::OutOfRange {
            name: "positions",
            value: positions as f64,
            expected: "expected 2..1000000 positions per mesh period".into(),
        });
    }
    if !(load_n > 0.0 && load_n.is_finite()) {
        return Err(StiffnessError::OutOfRange {
            name: "load_n",
            value: load_n,
            expected: "expected a positive load".into(),
        });
    }
    let geo = mesh.geometry();
    let (z1, z2) = (geo.pinion.teeth as i64, geo.gear.teeth as i64);
    let cos_b = mesh.helical().base_helix_angle_rad.cos();
    let (mp, mg) = (geo.pinion.material, geo.gear.material);
    let e_star = 1.0
        / ((1.0 - mp.poisson_ratio.powi(2)) / mp.youngs_modulus_pa
            + (1.0 - mg.poisson_ratio.powi(2)) / mg.youngs_modulus_pa);
    let period_rad = geo.base_pitch_m / geo.pinion.base_radius_m;
    let mut scratch = Scratch::default();
    let mut rows = Vec::new();
    for i in 0..positions {
        let theta = period_rad * i as f64 / positions as f64;
        for l in mesh.slice_loads(theta, load_n, &mut scratch) {
            let s = l.roll_m;
            let (rho1, rho2) = (
                geo.member_roll(Member::Pinion, s),
                geo.member_roll(Member::Gear, s),
            );
            let line_load = l.normal_load_n * cos_b / l.width_m;
            // A ring's flank is concave: the relative curvature is the difference.
            let inv_r = if geo.is_internal() {
                (1.0 / rho1 - 1.0 / rho2) * cos_b
            } else {
                (1.0 / rho1 + 1.0 / rho2) * cos_b
            };
            let sign = if s > geo.pitch_point_m {
                1.0
            } else if s < geo.pitch_point_m {
                -1.0
            } else {
                0.0
            };
            let friction = mu * l.normal_load_n * sign;
            rows.push(LoadMapRow {
                position: i,
                pinion_angle_rad: theta,
                helix: l.helix,
                engagement: l.engagement,
                pinion_tooth: l.engagement.rem_euclid(z1) as u32,
                gear_tooth: l.engagement.rem_euclid(z2) as u32,
                slice: l.slice,
                axial_m: l.axial_m,
                roll_m: s,
                pinion_radius_m: geo.contact_radius(Member::Pinion, s),
                gear_radius_m: geo.contact_radius(Member::Gear, s),
                normal_load_n: l.normal_load_n,
                line_load_n_per_m: line_load,
                friction_force_n: friction,
                friction_torque_nm: friction * s,
                hertz_pressure_pa: (line_load * e_star * inv_r / std::f64::consts::PI).sqrt(),
            });
        }
    }
    Ok(rows)
}
