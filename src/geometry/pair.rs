//! The derived geometry of a pair: radii, operating pressure angle, path of contact, tip
//! thickness, body mass and inertia.

use std::f64::consts::PI;

use super::validation::{check_mass, validate_spec};
use super::{
    GeometryError, Material, Member, PairSpec, ToothProfile, Warning, involute, involute_inverse,
    profile,
};
use crate::units::mm_from_m;

/// Derived geometry of one gear of a pair.
#[derive(Debug, Clone)]
pub struct GearGeometry {
    /// Number of teeth.
    pub teeth: u32,
    /// Shift coefficient.
    pub shift_coeff: f64,
    /// Reference radius (m).
    pub reference_radius_m: f64,
    /// Base radius (m).
    pub base_radius_m: f64,
    /// Tip radius (m).
    pub tip_radius_m: f64,
    /// Root radius (m).
    pub root_radius_m: f64,
    /// Operating pitch radius (m).
    pub pitch_radius_m: f64,
    /// Half tooth angle at the base circle `a2 = pi/(2z) + 2 x tan a / z + inv a` (rad).
    pub half_base_angle_rad: f64,
    /// Bore radius (m).
    pub bore_radius_m: f64,
    /// Tooth thickness on the tip circle (m).
    pub tip_thickness_m: f64,
    /// The tooth profile (involute and fillet).
    pub profile: ToothProfile,
    /// Material.
    pub material: Material,
    /// Mass used (kg): given or derived.
    pub mass_kg: f64,
    /// Polar inertia used (kg m^2): given or derived.
    pub inertia_kg_m2: f64,
    /// Mass of the body from the geometry and density (solid blank between bore and teeth) (kg).
    pub geometric_mass_kg: f64,
    /// Inertia of that solid body (kg m^2).
    pub geometric_inertia_kg_m2: f64,
}

impl GearGeometry {
    /// Roll distance along the line of action from this gear's base tangent point to a point on
    /// its involute at radius `r` (m): `sqrt(r^2 - r_b^2)`.
    pub fn roll_at_radius(&self, radius_m: f64) -> f64 {
        (radius_m * radius_m - self.base_radius_m * self.base_radius_m)
            .max(0.0)
            .sqrt()
    }
}

/// Derived geometry of the pair: radii, operating pressure angle, path of contact.
///
/// Roll coordinate `s`: distance along the line of action from the pinion's base tangent point
/// `T1` (m). Contact starts at `s_start` where the gear's tip circle cuts the line of action and
/// ends at `s_end` on the pinion's tip circle; the gear's roll coordinate is `g - s` with
/// `g = a_w sin a_w` the length `T1 T2`.
#[derive(Debug, Clone)]
pub struct PairGeometry {
    /// The spec it was built from.
    pub spec: PairSpec,
    /// Pinion geometry.
    pub pinion: GearGeometry,
    /// Gear geometry.
    pub gear: GearGeometry,
    /// Operating pressure angle `a_w` (rad).
    pub operating_pressure_angle_rad: f64,
    /// Operating centre distance `a_w` (m).
    pub centre_distance_m: f64,
    /// Reference centre distance `a` (m).
    pub reference_centre_distance_m: f64,
    /// Centre-distance modification coefficient `y`.
    pub centre_distance_mod_coeff: f64,
    /// Tip-shortening coefficient `k = x1 + x2 - y`.
    pub tip_shortening_coeff: f64,
    /// Base pitch `p_b` (m).
    pub base_pitch_m: f64,
    /// Length `T1 T2 = a_w sin a_w` of the line of action between base tangent points (m).
    pub tangent_length_m: f64,
    /// Roll coordinate where contact starts (m).
    pub contact_start_m: f64,
    /// Roll coordinate where contact ends (m).
    pub contact_end_m: f64,
    /// Roll coordinate of the pitch point (m).
    pub pitch_point_m: f64,
    /// Transverse contact ratio.
    pub contact_ratio: f64,
}

impl PairGeometry {
    /// Builds and validates the pair geometry.
    ///
    /// Errors name the offending value; warnings (undercut, thin tip, foundation-formula range,
    /// light webbed body) are returned beside the geometry.
    ///
    /// ```
    /// use gearcm::geometry::{PairGeometry, PairSpec};
    /// # fn spec() -> PairSpec { gearcm::geometry::examples::seed_000_pair() }
    /// let (pair, _warnings) = PairGeometry::new(spec()).unwrap();
    /// assert!((pair.contact_ratio - 1.886).abs() < 1e-3);
    /// // A pinion shift of 1.2 makes its tip pointed: an error, not a number.
    /// assert!(PairGeometry::new(spec().with_shifts(Some(1.2), None)).is_err());
    /// ```
    pub fn new(spec: PairSpec) -> Result<(PairGeometry, Vec<Warning>), GeometryError> {
        let mut warnings = Vec::new();
        validate_spec(&spec)?;
        let m = spec.module_m;
        let alpha = spec.pressure_angle_rad;
        let (z1, z2) = (spec.pinion.teeth as f64, spec.gear.teeth as f64);
        let (x1, x2) = (spec.pinion.shift_coeff, spec.gear.shift_coeff);
        let inv_aw = involute(alpha) + 2.0 * alpha.tan() * (x1 + x2) / (z1 + z2);
        let alpha_w = involute_inverse(inv_aw);
        let a_ref = m * (z1 + z2) / 2.0;
        let a_w = a_ref * alpha.cos() / alpha_w.cos();
        let y = (a_w - a_ref) / m;
        let k = (x1 + x2) - y;
        let k_used = if spec.tip_shortening { k } else { 0.0 };
        let rho_coeff = cutter_tip_radius_coeff(&spec);

        let mut build = |member: Member| -> Result<GearGeometry, GeometryError> {
            let g = spec.member(member);
            let z = g.teeth as f64;
            let x = g.shift_coeff;
            let r = m * z / 2.0;
            let r_b = r * alpha.cos();
            let r_a = r + m * (spec.addendum_coeff + x - k_used);
            let r_f = r - m * (spec.addendum_coeff + spec.clearance_coeff - x);
            let a2 = PI / (2.0 * z) + 2.0 * x * alpha.tan() / z + involute(alpha);
            let profile = ToothProfile::generate(
                spec.root_model,
                profile::RackCutter {
                    module_m: m,
                    pressure_angle_rad: alpha,
                    addendum_coeff: spec.addendum_coeff + spec.clearance_coeff,
                    tip_radius_coeff: rho_coeff,
                },
                g.teeth,
                x,
                r_a,
            );
            if profile.undercut {
                warnings.push(Warning {
                    code: "undercut",
                    message: format!(
                        "{member} with {} teeth at shift {x} is undercut by the generating rack (no undercut needs shift >= {:.3}); the involute starts at {:.3} mm, above the base circle {:.3} mm, and the fillet is modelled as cut",
                        g.teeth,
                        profile.undercut_free_shift,
                        mm_from_m(profile.form_radius_m),
                        mm_from_m(r_b)
                    ),
                });
            }
            let tip_half = profile.half_angle_involute(r_a);
            let tip_thickness = 2.0 * r_a * tip_half;
            if tip_thickness <= 0.0 {
                return Err(GeometryError::PointedTip {
                    member,
                    thickness_mm: mm_from_m(tip_thickness),
                    shift: x,
                });
            }
            if tip_thickness < 0.25 * m {
                warnings.push(Warning {
                    code: "thin_tip",
                    message: format!(
                        "{member} tip thickness is {:.3} mm at shift {x}, below 0.25 m = {:.3} mm (a common hardened-gear limit); the tip may chip",
                        mm_from_m(tip_thickness),
                        mm_from_m(0.25 * m)
                    ),
                });
            }
            let h_fi = r_f / g.bore_radius_m;
            if !(1.4..=7.0).contains(&h_fi) {
                warnings.push(Warning {
                    code: "foundation_range",
                    message: format!(
                        "{member} root-to-bore ratio r_f/r_int = {h_fi:.3} (bore radius {:.2} mm) lies outside 1.4..7, where Sainsot's fillet-foundation coefficients were fitted",
                        mm_from_m(g.bore_radius_m)
                    ),
                });
            }
            let theta_f = profile.root_half_angle_rad;
            if !(0.01..=0.12).contains(&theta_f) {
                warnings.push(Warning {
                    code: "foundation_range",
                    message: format!(
                        "{member} half root angle theta_f = {theta_f:.4} rad lies outside 0.01..0.12 rad, where Sainsot's fillet-foundation coefficients were fitted"
                    ),
                });
            }
            let (geo_mass, geo_inertia) = profile.body_mass_inertia(
                g.teeth,
                g.bore_radius_m,
                spec.face_width_m,
                g.material.density_kg_per_m3,
            );
            let mass = g.mass_kg.unwrap_or(geo_mass);
            let inertia = g.inertia_kg_m2.unwrap_or(geo_inertia);
            check_mass(
                member,
                mass,
                inertia,
                geo_mass,
                g.bore_radius_m,
                r_a,
                &mut warnings,
            )?;
            Ok(GearGeometry {
                teeth: g.teeth,
                shift_coeff: x,
                reference_radius_m: r,
                base_radius_m: r_b,
                tip_radius_m: r_a,
                root_radius_m: r_f,
                pitch_radius_m: r_b / alpha_w.cos(),
                half_base_angle_rad: a2,
                bore_radius_m: g.bore_radius_m,
                tip_thickness_m: tip_thickness,
                profile,
                material: g.material,
                mass_kg: mass,
                inertia_kg_m2: inertia,
                geometric_mass_kg: geo_mass,
                geometric_inertia_kg_m2: geo_inertia,
            })
        };
        let pinion = build(Member::Pinion)?;
        let gear = build(Member::Gear)?;

        let p_b = PI * m * alpha.cos();
        let g_len = a_w * alpha_w.sin();
        let s_end = pinion.roll_at_radius(pinion.tip_radius_m);
        let s_start = g_len - gear.roll_at_radius(gear.tip_radius_m);
        let contact_ratio = (s_end - s_start) / p_b;
        if contact_ratio < 1.0 {
            return Err(GeometryError::ContactRatioBelowOne { contact_ratio });
        }
        // Tip interference: the mate's tip must meet each flank on its involute.
        for (member, mate, geo, roll) in [
            (Member::Pinion, Member::Gear, &pinion, s_start),
            (Member::Gear, Member::Pinion, &gear, g_len - s_end),
        ] {
            let contact_radius = (roll.max(0.0).powi(2) + geo.base_radius_m.powi(2)).sqrt();
            let form = geo.profile.form_radius_m;
            if roll < 0.0 {
                return Err(GeometryError::TipInterference {
                    member,
                    mate,
                    detail: format!(
                        "circle cuts the line of action {:.3} mm beyond the {member}'s base tangent point, where no involute exists (contact ratio {:.3} by the formula alone)",
                        -mm_from_m(roll),
                        (s_end - s_start) / p_b
                    ),
                });
            }
            if contact_radius < form * (1.0 - 1e-12) {
                return Err(GeometryError::TipInterference {
                    member,
                    mate,
                    detail: format!(
                        "meets the {member} flank at radius {:.3} mm, below where its involute starts ({:.3} mm)",
                        mm_from_m(contact_radius),
                        mm_from_m(form)
                    ),
                });
            }
        }
        let pitch_point = pinion.base_radius_m * alpha_w.tan();
        let pair = PairGeometry {
            spec,
            pinion,
            gear,
            operating_pressure_angle_rad: alpha_w,
            centre_distance_m: a_w,
            reference_centre_distance_m: a_ref,
            centre_distance_mod_coeff: y,
            tip_shortening_coeff: k,
            base_pitch_m: p_b,
            tangent_length_m: g_len,
            contact_start_m: s_start,
            contact_end_m: s_end,
            pitch_point_m: pitch_point,
            contact_ratio,
        };
        pair.validate_faults()?;
        Ok((pair, warnings))
    }

    /// Returns the geometry of the named member.
    pub fn member(&self, member: Member) -> &GearGeometry {
        match member {
            Member::Pinion => &self.pinion,
            Member::Gear => &self.gear,
        }
    }

    /// Roll coordinate of a contact point measured on the member's own base circle (m):
    /// `s` for the pinion, `g - s` for the gear.
    pub fn member_roll(&self, member: Member, s_m: f64) -> f64 {
        match member {
            Member::Pinion => s_m,
            Member::Gear => self.tangent_length_m - s_m,
        }
    }

    /// Contact radius on the member for the pinion roll coordinate `s` (m).
    pub fn contact_radius(&self, member: Member, s_m: f64) -> f64 {
        let roll = self.member_roll(member, s_m);
        (roll * roll + self.member(member).base_radius_m.powi(2)).sqrt()
    }

    /// Gear ratio `z2 / z1`.
    pub fn ratio(&self) -> f64 {
        self.gear.teeth as f64 / self.pinion.teeth as f64
    }
}

/// Transverse contact ratio from the textbook formula alone (no validation, no interference
/// check): `e_a = [sqrt(r_a1^2 - r_b1^2) + sqrt(r_a2^2 - r_b2^2) - a_w sin a_w] / p_b`.
///
/// [`PairGeometry::new`] gives the same value for a valid pair; this function also answers for
/// pairs whose path of contact would start before the pinion's base tangent point (tip
/// interference), where the formula still gives a number but no such mesh exists.
pub fn nominal_contact_ratio(spec: &PairSpec) -> f64 {
    let m = spec.module_m;
    let alpha = spec.pressure_angle_rad;
    let (z1, z2) = (spec.pinion.teeth as f64, spec.gear.teeth as f64);
    let (x1, x2) = (spec.pinion.shift_coeff, spec.gear.shift_coeff);
    let alpha_w = involute_inverse(involute(alpha) + 2.0 * alpha.tan() * (x1 + x2) / (z1 + z2));
    let a_w = m * (z1 + z2) / 2.0 * alpha.cos() / alpha_w.cos();
    let k = if spec.tip_shortening {
        (x1 + x2) - (a_w - m * (z1 + z2) / 2.0) / m
    } else {
        0.0
    };
    let roll = |z: f64, x: f64| {
        let r = m * z / 2.0;
        let r_a = r + m * (spec.addendum_coeff + x - k);
        let r_b = r * alpha.cos();
        (r_a * r_a - r_b * r_b).sqrt()
    };
    (roll(z1, x1) + roll(z2, x2) - a_w * alpha_w.sin()) / (PI * m * alpha.cos())
}

pub(super) fn cutter_tip_radius_coeff(spec: &PairSpec) -> f64 {
    let alpha = spec.pressure_angle_rad;
    let fit = spec.clearance_coeff / (1.0 - alpha.sin());
    let full_round =
        profile::full_round_tip_radius_coeff(alpha, spec.addendum_coeff + spec.clearance_coeff);
    spec.cutter_tip_radius_coeff.unwrap_or(fit.min(full_round))
}
