//! ISO 6336-1:2006 Method B tooth stiffness: an independent cross-check of the
//! potential-energy model, not an oracle to 2 %.
//!
//! * `q' = 0.04723 + 0.15551/z_n1 + 0.25791/z_n2 - 0.00635 x1 - 0.11654 x1/z_n1 - 0.00193 x2
//!   - 0.24188 x2/z_n2 + 0.00529 x1^2 + 0.00182 x2^2` (mm um / N), `z_n = z` for spur gears;
//! * single stiffness `c' = C_M C_R C_B cos(beta) / q'` (N/(mm um)) with `C_M = 0.8`,
//!   `C_R = 1` (solid gear bodies), `C_B = [1 + 0.5 (1.2 - h_fP/m)] [1 - 0.02 (20 deg - a_Pn)]`,
//!   `h_fP = (h_a* + c*) m` the dedendum of the basic rack;
//! * mesh stiffness `c_ga = c' (0.75 e_a + 0.25)`;
//! * steel reference `E = 206 GPa`: other materials scale by `E / 206 GPa` (for two materials,
//!   `E = 2 E1 E2 / (E1 + E2)`).
//!
//! Values are per unit face width: times the face width in mm they give N/um, times 1e6 N/m.
//!
//! An internal pair (a ring) takes `z_n2 = infinity` (ISO 6336-1, Method B of the single
//! stiffness), so its `q'` keeps only the pinion's and the `x2` terms.

use crate::geometry::{PairGeometry, PairSpec};
use crate::units::{deg_from_rad, mm_from_m, n_per_m_from_n_per_um};

/// ISO 6336-1 Method B stiffness of a spur pair.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct IsoStiffness {
    /// Theoretical single stiffness `1/q'` (N/(mm um)).
    pub c_th_n_per_mm_um: f64,
    /// Basic-rack factor `C_B`.
    pub c_b: f64,
    /// Single stiffness `c'` times face width (N/m).
    pub single_n_per_m: f64,
    /// Mesh stiffness `c_ga` times face width (N/m).
    pub mesh_n_per_m: f64,
}

/// Method B stiffness for the pair with its own geometry and contact ratio.
pub fn method_b(pair: &PairGeometry) -> IsoStiffness {
    method_b_for(&pair.spec, pair.contact_ratio)
}

/// Method B stiffness from the basic data of a spec and a transverse contact ratio (usable
/// where the pair geometry itself is invalid, e.g. to tabulate ISO beside an infeasible shift).
pub fn method_b_for(spec: &PairSpec, contact_ratio: f64) -> IsoStiffness {
    let (z1, z2) = (spec.pinion.teeth as f64, virtual_gear_teeth(spec, 1.0));
    method_b_with(spec, contact_ratio, [z1, z2], 1.0, spec.face_width_m)
}

/// Method B for a helical or herringbone pair: virtual tooth counts
/// `z_n = z / (cos^2 beta_b cos beta)`, `c' = c'_th C_M C_R C_B cos beta`, the basic rack and
/// shifts in the normal section (as the gear file gives them), `eps_alpha` the transverse
/// contact ratio, and `b` the whole face width carrying load (both helices of a herringbone).
/// ISO's `c'` and `c_gamma_alpha` are transverse values (the transverse tangential load at the
/// base circle per unit face width over the deflection in the transverse plane); the normal
/// stiffness is `c_gamma_alpha b / cos^2 beta_b`. For a spur pair it is [`method_b`].
pub fn method_b_helical(pair: &PairGeometry) -> IsoStiffness {
    let Some(h) = pair.helix() else {
        return method_b(pair);
    };
    let (b, bb) = (h.helix_angle_rad, h.base_helix_angle_rad);
    let zn = |z: u32| z as f64 / (bb.cos().powi(2) * b.cos());
    let width = h.helices.iter().map(|x| x.face_width_m).sum();
    method_b_with(
        &pair.spec,
        pair.contact_ratio,
        [
            zn(pair.spec.pinion.teeth),
            virtual_gear_teeth(&pair.spec, bb.cos().powi(2) * b.cos()),
        ],
        b.cos(),
        width,
    )
}

/// The gear's (virtual) tooth count in `q'`: `z2 / (cos^2 beta_b cos beta)` (`factor` is the
/// denominator), and infinite for an internal gear, as ISO 6336-1 prescribes for `z_n2` of an
/// internal gear (the `1/z_n2` terms vanish; the `x2` terms stay, with the ring's shift as the
/// gear file gives it).
fn virtual_gear_teeth(spec: &PairSpec, factor: f64) -> f64 {
    if spec.gear.internal {
        f64::INFINITY
    } else {
        spec.gear.teeth as f64 / factor
    }
}

fn method_b_with(
    spec: &PairSpec,
    contact_ratio: f64,
    [z1, z2]: [f64; 2],
    cos_beta: f64,
    face_width_m: f64,
) -> IsoStiffness {
    let (x1, x2) = (spec.pinion.shift_coeff, spec.gear.shift_coeff);
    let q = 0.04723 + 0.15551 / z1 + 0.25791 / z2
        - 0.00635 * x1
        - 0.11654 * x1 / z1
        - 0.00193 * x2
        - 0.24188 * x2 / z2
        + 0.00529 * x1 * x1
        + 0.00182 * x2 * x2;
    let c_th = 1.0 / q;
    let h_fp = spec.addendum_coeff + spec.clearance_coeff;
    let c_b =
        (1.0 + 0.5 * (1.2 - h_fp)) * (1.0 - 0.02 * (20.0 - deg_from_rad(spec.pressure_angle_rad)));
    let (e1, e2) = (
        spec.pinion.material.youngs_modulus_pa,
        spec.gear.material.youngs_modulus_pa,
    );
    let e_factor = 2.0 * e1 * e2 / (e1 + e2) / 206e9;
    let c_single = c_th * 0.8 * 1.0 * c_b * e_factor * cos_beta;
    let c_mesh = c_single * (0.75 * contact_ratio + 0.25);
    let b_mm = mm_from_m(face_width_m);
    IsoStiffness {
        c_th_n_per_mm_um: c_th,
        c_b,
        single_n_per_m: n_per_m_from_n_per_um(c_single * b_mm),
        mesh_n_per_m: n_per_m_from_n_per_um(c_mesh * b_mm),
    }
}
