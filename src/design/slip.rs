//! Specific sliding (slip ratio), sliding velocity and frictional heat flux along the path of
//! contact of a pair (seed 001 §2.1, §2.3), in its transverse section.
//!
//! Roll coordinate `s` from the pinion's base tangent point (see
//! [`PairGeometry`]); the radii of curvature of the flanks at
//! the contact point are `rho1 = s` and `rho2 = g - s` (external) or `g + s` (internal ring,
//! concave), `g = a_w sin a_wt`. With the ratio `u = z2 / z1` and the pinion speed `w1`:
//!
//! * rolling (tangential) velocities of the contact point on each flank `v1 = w1 rho1`,
//!   `v2 = w1 rho2 / u`;
//! * specific sliding `zeta1 = (v1 - v2) / v1 = 1 - rho2 / (u rho1)`,
//!   `zeta2 = (v2 - v1) / v2 = 1 - u rho1 / rho2` (standard definition, e.g. Niemann-Winter,
//!   ISO/TR 6336-22); each is negative on its member's dedendum, and the maximum slip ratio of a
//!   member (seed Table 2.3) is its magnitude there, at the member's root end of the path:
//!   `-zeta1` at the start of contact (pinion root), `-zeta2` at the end (gear root). On an
//!   internal pair the ring's positive value at its tip (0.1142 for seed 001) exceeds it; the
//!   seed's 0.1113 is the root value (0.1116 here);
//! * sliding velocity `v_s = |v1 - v2|`, zero at the pitch point;
//! * heat flux `q = mu p v_s phi` with the peak Hertzian pressure `p` of the contact band and
//!   the fraction `phi` of the friction work turned into heat (0.9, §2.3);
//! * partition of `q` between the flanks (Blok) `xi1 = sqrt(l1 r1 c1 v1) / (sqrt(l1 r1 c1 v1) +
//!   sqrt(l2 r2 c2 v2))` (`l` conductivity, `r` density, `c` specific heat).
//!
//! Pressure: the normal load `F_n = T1 / (r_b1 cos b_b)` spread evenly over the contact lines
//! of mean total length `n_h b e_a / cos b_b` (`n_h` helices of width `b`): the line load
//! `w = F_n cos b_b / (n_h b e_a)` is exact when the overlap ratio is an integer and the mean
//! otherwise (for a spur pair it is the mean over the double- and single-contact zones). Hertz
//! for two cylinders of the normal radii `rho / cos b_b`: `p = sqrt(w E* / (pi R))`,
//! `1/R = 1/rho1n +- 1/rho2n` (minus for the concave ring), `1/E* = (1 - nu1^2)/E1 +
//! (1 - nu2^2)/E2`.
//!
//! Seed 001 §2.1 prints `eta1 = (1 + i)/i (1 - L/rho1)` with `L = m_t cos a_t ((z1 + z2)/2 +
//! y)`, the length between the base circles measured along the centre line rather than the
//! length `g` of the line of action between the tangent points: with that `L` its formula
//! gives other values than its own Table 2.3, which the standard definition above reproduces
//! within 0.3 % (Table 2.2's design: 0.4030 and 0.3419 sun-planet, 0.1290 and 0.1116
//! planet-ring by hand against the table's 0.4018, 0.3408, 0.1293, 0.1113). Table 2.3's row 2
//! says a reduction of 31.56 % from 0.6573 to 0.3408, which is 48.2 %: the printed percentage
//! does not fit its own numbers.

use std::f64::consts::PI;

use crate::geometry::PairGeometry;
use crate::units::rad_per_s_from_rpm;

/// The operating point and thermal data of a slip calculation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlipConditions {
    /// Pinion torque (N m).
    pub pinion_torque_nm: f64,
    /// Pinion speed (rpm).
    pub pinion_speed_rpm: f64,
    /// Friction coefficient `mu`.
    pub friction_coeff: f64,
    /// Fraction of the friction work turned into heat `phi`.
    pub heat_fraction: f64,
    /// Thermal conductivity of both gears (W/(m K)).
    pub conductivity_w_per_m_k: f64,
    /// Specific heat of both gears (J/(kg K)).
    pub specific_heat_j_per_kg_k: f64,
}

impl Default for SlipConditions {
    /// Seed 001's rated point: 510 N m at 7500 rpm (Table 4.1), mu 0.05 (§5.1), phi 0.9
    /// (§2.3); a case-hardening steel's 46 W/(m K) and 460 J/(kg K) (the seed gives none).
    fn default() -> Self {
        SlipConditions {
            pinion_torque_nm: 510.0,
            pinion_speed_rpm: 7500.0,
            friction_coeff: 0.05,
            heat_fraction: 0.9,
            conductivity_w_per_m_k: 46.0,
            specific_heat_j_per_kg_k: 460.0,
        }
    }
}

/// One point of the path of contact.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SlipPoint {
    /// Roll coordinate from the pinion's base tangent point (m).
    pub roll_m: f64,
    /// Radius of the contact point on the pinion (m).
    pub pinion_radius_m: f64,
    /// Radius of the contact point on the gear (m).
    pub gear_radius_m: f64,
    /// Specific sliding of the pinion flank `zeta1`.
    pub pinion_specific_sliding: f64,
    /// Specific sliding of the gear flank `zeta2`.
    pub gear_specific_sliding: f64,
    /// Sliding velocity (m/s).
    pub sliding_velocity_m_per_s: f64,
    /// Peak Hertzian pressure (Pa).
    pub hertz_pressure_pa: f64,
    /// Frictional heat flux `mu p v_s phi` (W/m^2).
    pub heat_flux_w_per_m2: f64,
    /// Share of the heat flux into the pinion `xi1` (the gear takes `1 - xi1`).
    pub pinion_heat_partition: f64,
}

/// Specific sliding along the path of contact and its maxima.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SlipProfile {
    /// Points from the start to the end of contact.
    pub points: Vec<SlipPoint>,
    /// Largest `-zeta1`, on the pinion's dedendum (at the start of contact).
    pub max_pinion_specific_sliding: f64,
    /// Largest `-zeta2`, on the gear's dedendum (at the end of contact).
    pub max_gear_specific_sliding: f64,
    /// Largest sliding velocity (m/s).
    pub max_sliding_velocity_m_per_s: f64,
    /// Largest heat flux (W/m^2).
    pub max_heat_flux_w_per_m2: f64,
    /// Line load on the contact lines (N/m).
    pub line_load_n_per_m: f64,
}

/// Evaluates `points` (at least 2) evenly spaced positions from the start to the end of
/// contact.
pub fn slip_profile(
    pair: &PairGeometry,
    conditions: &SlipConditions,
    points: usize,
) -> SlipProfile {
    let n = points.max(2);
    let u = pair.ratio();
    let g = pair.tangent_length_m;
    let internal = pair.is_internal();
    let cos_bb = pair.helix().map_or(1.0, |h| h.base_helix_angle_rad.cos());
    let helices = pair.helix().map_or(1, |h| h.helices.len()) as f64;
    let w1 = rad_per_s_from_rpm(conditions.pinion_speed_rpm);
    let force_transverse = conditions.pinion_torque_nm / pair.pinion.base_radius_m;
    let line_load = force_transverse / (helices * pair.spec.face_width_m * pair.contact_ratio);
    let e_star = {
        let m1 = pair.pinion.material;
        let m2 = pair.gear.material;
        1.0 / ((1.0 - m1.poisson_ratio.powi(2)) / m1.youngs_modulus_pa
            + (1.0 - m2.poisson_ratio.powi(2)) / m2.youngs_modulus_pa)
    };
    let effusivity = |density: f64, v: f64| {
        (conditions.conductivity_w_per_m_k * density * conditions.specific_heat_j_per_kg_k * v)
            .sqrt()
    };
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let s = pair.contact_start_m
            + (pair.contact_end_m - pair.contact_start_m) * i as f64 / (n - 1) as f64;
        let rho1 = s;
        let rho2 = if internal { g + s } else { g - s };
        let v1 = w1 * rho1;
        let v2 = w1 * rho2 / u;
        let (rho1n, rho2n) = (rho1 / cos_bb, rho2 / cos_bb);
        let curvature = if internal {
            1.0 / rho1n - 1.0 / rho2n
        } else {
            1.0 / rho1n + 1.0 / rho2n
        };
        let p = (line_load * e_star * curvature / PI).sqrt();
        let v_s = (v1 - v2).abs();
        let (e1, e2) = (
            effusivity(pair.pinion.material.density_kg_per_m3, v1),
            effusivity(pair.gear.material.density_kg_per_m3, v2),
        );
        out.push(SlipPoint {
            roll_m: s,
            pinion_radius_m: pair.contact_radius(crate::geometry::Member::Pinion, s),
            gear_radius_m: pair.contact_radius(crate::geometry::Member::Gear, s),
            pinion_specific_sliding: 1.0 - rho2 / (u * rho1),
            gear_specific_sliding: 1.0 - u * rho1 / rho2,
            sliding_velocity_m_per_s: v_s,
            hertz_pressure_pa: p,
            heat_flux_w_per_m2: conditions.friction_coeff * p * v_s * conditions.heat_fraction,
            pinion_heat_partition: e1 / (e1 + e2),
        });
    }
    let max = |f: &dyn Fn(&SlipPoint) -> f64| out.iter().map(f).fold(0.0, f64::max);
    SlipProfile {
        max_pinion_specific_sliding: max(&|p| -p.pinion_specific_sliding),
        max_gear_specific_sliding: max(&|p| -p.gear_specific_sliding),
        max_sliding_velocity_m_per_s: max(&|p| p.sliding_velocity_m_per_s),
        max_heat_flux_w_per_m2: max(&|p| p.heat_flux_w_per_m2),
        line_load_n_per_m: line_load,
        points: out,
    }
}

/// The maximum slip ratios `(-zeta1, -zeta2)` of a pair on each member's dedendum: `zeta1` at
/// the start of contact, `zeta2` at the end (the objective terms of seed 001 §2.2).
pub fn max_specific_sliding(pair: &PairGeometry) -> (f64, f64) {
    let u = pair.ratio();
    let g = pair.tangent_length_m;
    let rho2 = |s: f64| if pair.is_internal() { g + s } else { g - s };
    let (s0, s1) = (pair.contact_start_m, pair.contact_end_m);
    (rho2(s0) / (u * s0) - 1.0, u * s1 / rho2(s1) - 1.0)
}
