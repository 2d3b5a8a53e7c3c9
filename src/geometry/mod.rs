//! Involute spur-gear geometry with profile shift, rack-generated fillets and tooth modifications.
//!
//! Symbols (SI): module `m` (m), pressure angle `alpha` (rad), tooth counts `z1, z2`, shift
//! coefficients `x1, x2` (dimensionless, the shift is `x m`), addendum coefficient `h_a*`,
//! clearance coefficient `c*`.
//!
//! * `inv a = tan a - a`; the operating pressure angle solves
//!   `inv a_w = inv a + 2 tan a (x1 + x2) / (z1 + z2)`.
//! * Centre distance `a_w = a cos a / cos a_w` with `a = m (z1 + z2) / 2`; centre-distance
//!   modification `y = (a_w - a) / m`; tip shortening `k = (x1 + x2) - y`.
//! * Radii: reference `r = m z / 2`, base `r_b = r cos a`, tip `r_a = r + m (h_a* + x - k)`
//!   (`k` only with [`PairSpec::tip_shortening`], default off as in the mesh-stiffness papers),
//!   root `r_f = r - m (h_a* + c* - x)`.
//! * Base pitch `p_b = pi m cos a`; transverse contact ratio
//!   `e_a = [sqrt(r_a1^2 - r_b1^2) + sqrt(r_a2^2 - r_b2^2) - a_w sin a_w] / p_b`.
//!
//! The tooth below the involute is the fillet cut by the rounded tip of the generating rack
//! (see [`profile`]); the contact point moves linearly in roll distance along the line of action.

pub mod modification;
pub mod profile;

use std::f64::consts::PI;

pub use modification::{Fault, FaultKind, LeadCrowning, Member, Relief};
pub use profile::{RootModel, ToothProfile};

/// `inv a = tan a - a`, the involute function (rad).
pub fn involute(alpha_rad: f64) -> f64 {
    alpha_rad.tan() - alpha_rad
}

/// Inverse of the involute function by Newton iteration: the angle `a` (rad) with `inv a = value`.
///
/// Converges to machine precision for `0 <= value < 1.0` (pressure angles up to 60 degrees).
pub fn involute_inverse(value: f64) -> f64 {
    // Starting point from the series inv a ~ a^3/3 (good for small angles), then Newton on
    // f(a) = tan a - a - value, f'(a) = tan^2 a.
    let mut a = (3.0 * value).cbrt().min(1.2);
    for _ in 0..50 {
        let t = a.tan();
        let f = t - a - value;
        let step = f / (t * t).max(1e-300);
        a -= step;
        if step.abs() < 1e-15 {
            break;
        }
    }
    a
}

pub use crate::units::{deg_from_rad, rad_from_deg};
use crate::units::{m_from_mm, mm_from_m};

/// Isotropic elastic material and density of one gear.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Young's modulus (Pa).
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio.
    pub poisson_ratio: f64,
    /// Density (kg/m^3).
    pub density_kg_per_m3: f64,
}

impl Material {
    /// Shear modulus `G = E / (2 (1 + nu))` (Pa).
    pub fn shear_modulus_pa(&self) -> f64 {
        self.youngs_modulus_pa / (2.0 * (1.0 + self.poisson_ratio))
    }
}

/// One gear of the pair as the user specified it (SI).
#[derive(Debug, Clone, PartialEq)]
pub struct GearSpec {
    /// Number of teeth.
    pub teeth: u32,
    /// Profile-shift coefficient `x` (the shift is `x m`).
    pub shift_coeff: f64,
    /// Radius of the bore or rim inner circle (m): the `r_int` of the fillet-foundation formula.
    pub bore_radius_m: f64,
    /// Material of the gear body.
    pub material: Material,
    /// Mass (kg) if given; otherwise derived from the geometry and density.
    pub mass_kg: Option<f64>,
    /// Polar moment of inertia (kg m^2) if given; otherwise derived.
    pub inertia_kg_m2: Option<f64>,
    /// Tip relief of the flank, if any.
    pub tip_relief: Option<Relief>,
    /// Root relief of the flank, if any.
    pub root_relief: Option<Relief>,
    /// Lead crowning across the face width, if any.
    pub lead: Option<LeadCrowning>,
}

/// A spur gear pair as specified (SI). Build the derived geometry with [`PairGeometry::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct PairSpec {
    /// Human-readable name.
    pub name: String,
    /// Module (m).
    pub module_m: f64,
    /// Pressure angle of the basic rack (rad).
    pub pressure_angle_rad: f64,
    /// Face width (m).
    pub face_width_m: f64,
    /// Addendum coefficient `h_a*` of the basic rack.
    pub addendum_coeff: f64,
    /// Clearance coefficient `c*` of the basic rack.
    pub clearance_coeff: f64,
    /// Tip radius of the generating rack, as a multiple of the module (`rho_f* `). `None` uses
    /// the largest radius that fits the clearance, `c* / (1 - sin a)` (0.38 for c* = 0.25 at
    /// 20 degrees, the ISO 53 profile A value), capped at the full-round radius.
    pub cutter_tip_radius_coeff: Option<f64>,
    /// Apply the tip shortening `k m` to both tip radii (off by default, as in seed 000).
    pub tip_shortening: bool,
    /// How the flank below the involute is modelled.
    pub root_model: RootModel,
    /// The driving pinion (gear 1).
    pub pinion: GearSpec,
    /// The driven gear (gear 2).
    pub gear: GearSpec,
    /// Tooth faults.
    pub faults: Vec<Fault>,
}

impl PairSpec {
    /// Returns the spec of the named member.
    pub fn member(&self, member: Member) -> &GearSpec {
        match member {
            Member::Pinion => &self.pinion,
            Member::Gear => &self.gear,
        }
    }

    /// Returns a copy with other shift coefficients (`None` keeps the current one).
    pub fn with_shifts(&self, pinion_shift: Option<f64>, gear_shift: Option<f64>) -> PairSpec {
        let mut spec = self.clone();
        if let Some(x) = pinion_shift {
            spec.pinion.shift_coeff = x;
        }
        if let Some(x) = gear_shift {
            spec.gear.shift_coeff = x;
        }
        spec
    }
}

/// Something suspicious about the geometry that does not stop the computation.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Warning {
    /// Stable machine-readable code, e.g. `undercut`.
    pub code: &'static str,
    /// Plain-words explanation naming the value.
    pub message: String,
}

/// Why a gear pair cannot be built.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum GeometryError {
    /// A parameter outside its physical range.
    #[error("{name} is {value}: {expected}")]
    OutOfRange {
        /// Parameter name as in the gear file.
        name: String,
        /// The offending value.
        value: f64,
        /// What would be right.
        expected: String,
    },
    /// The tooth tip is pointed.
    #[error(
        "{member} tip thickness is {thickness_mm:.3} mm at shift {shift}: the tooth is pointed; lower the shift"
    )]
    PointedTip {
        /// Which gear.
        member: Member,
        /// Tip thickness (mm), negative or zero.
        thickness_mm: f64,
        /// Shift coefficient.
        shift: f64,
    },
    /// The contact ratio is below one: the mesh would lose contact.
    #[error(
        "contact ratio is {contact_ratio:.3} (below 1): the pair cannot transmit motion continuously; raise the addendum or lower the shifts"
    )]
    ContactRatioBelowOne {
        /// The transverse contact ratio.
        contact_ratio: f64,
    },
    /// The mate's tip reaches below the start of this gear's involute.
    #[error(
        "tip interference: the {mate} tip {detail}; raise the {member} shift or lower the {mate} addendum"
    )]
    TipInterference {
        /// The gear whose flank is hit.
        member: Member,
        /// The other gear.
        mate: Member,
        /// Where it meets the flank, with values.
        detail: String,
    },
    /// Mass or inertia cannot belong to a body of this geometry and density.
    #[error("{member} {what}")]
    InconsistentMass {
        /// Which gear.
        member: Member,
        /// Explanation naming values.
        what: String,
    },
    /// A fault that does not fit the gear.
    #[error("fault {index} ({kind}): {what}")]
    BadFault {
        /// Index of the fault in the gear file.
        index: usize,
        /// Fault kind name.
        kind: &'static str,
        /// Explanation naming values.
        what: String,
    },
}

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

    fn validate_faults(&self) -> Result<(), GeometryError> {
        for (index, fault) in self.spec.faults.iter().enumerate() {
            let geo = self.member(fault.member);
            let bad = |what: String| GeometryError::BadFault {
                index,
                kind: fault.kind.name(),
                what,
            };
            if fault.tooth >= geo.teeth {
                return Err(bad(format!(
                    "tooth {} does not exist on the {} (teeth 0..{})",
                    fault.tooth,
                    fault.member,
                    geo.teeth - 1
                )));
            }
            match fault.kind {
                FaultKind::RootCrack { depth_m, angle_rad } => {
                    let limit = geo.profile.crack_depth_limit_m(angle_rad);
                    if !(depth_m > 0.0 && depth_m < limit) {
                        return Err(bad(format!(
                            "crack depth {:.3} mm is outside 0..{:.3} mm, the depth at which a crack at {:.1} deg would cut the whole root section",
                            mm_from_m(depth_m),
                            mm_from_m(limit),
                            deg_from_rad(angle_rad)
                        )));
                    }
                    if !(angle_rad > 0.0 && angle_rad < PI / 2.0) {
                        return Err(bad(format!(
                            "crack angle {:.1} deg must lie between 0 and 90 deg from the tooth centreline",
                            deg_from_rad(angle_rad)
                        )));
                    }
                }
                FaultKind::Spall {
                    width_m, length_m, ..
                } => {
                    if !(width_m > 0.0 && width_m <= self.spec.face_width_m) {
                        return Err(bad(format!(
                            "spall width {:.3} mm must lie in 0..face width {:.3} mm",
                            mm_from_m(width_m),
                            mm_from_m(self.spec.face_width_m)
                        )));
                    }
                    if length_m <= 0.0 {
                        return Err(bad(format!(
                            "spall length {:.3} mm must be positive",
                            mm_from_m(length_m)
                        )));
                    }
                }
                FaultKind::BrokenTooth { lost_height_m } => {
                    let height = geo.tip_radius_m - geo.root_radius_m;
                    if !(lost_height_m > 0.0 && lost_height_m <= height) {
                        return Err(bad(format!(
                            "lost height {:.3} mm must lie in 0..tooth height {:.3} mm",
                            mm_from_m(lost_height_m),
                            mm_from_m(height)
                        )));
                    }
                }
                FaultKind::MissingTooth => {}
            }
        }
        Ok(())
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

fn cutter_tip_radius_coeff(spec: &PairSpec) -> f64 {
    let alpha = spec.pressure_angle_rad;
    let fit = spec.clearance_coeff / (1.0 - alpha.sin());
    let full_round =
        profile::full_round_tip_radius_coeff(alpha, spec.addendum_coeff + spec.clearance_coeff);
    spec.cutter_tip_radius_coeff.unwrap_or(fit.min(full_round))
}

fn validate_spec(spec: &PairSpec) -> Result<(), GeometryError> {
    let range = |name: &str, value: f64, ok: bool, expected: &str| {
        if ok && value.is_finite() {
            Ok(())
        } else {
            Err(GeometryError::OutOfRange {
                name: name.to_string(),
                value,
                expected: expected.to_string(),
            })
        }
    };
    range(
        "module_mm",
        mm_from_m(spec.module_m),
        spec.module_m > 0.0,
        "expected a positive module",
    )?;
    let alpha_deg = deg_from_rad(spec.pressure_angle_rad);
    range(
        "pressure_angle_deg",
        alpha_deg,
        (10.0..=35.0).contains(&alpha_deg),
        "expected 10..35 degrees",
    )?;
    range(
        "face_width_mm",
        mm_from_m(spec.face_width_m),
        spec.face_width_m > 0.0,
        "expected a positive face width",
    )?;
    range(
        "addendum_coeff",
        spec.addendum_coeff,
        (0.5..=1.5).contains(&spec.addendum_coeff),
        "expected 0.5..1.5",
    )?;
    range(
        "clearance_coeff",
        spec.clearance_coeff,
        (0.1..=0.5).contains(&spec.clearance_coeff),
        "expected 0.1..0.5",
    )?;
    let rho = cutter_tip_radius_coeff(spec);
    let full_round = profile::full_round_tip_radius_coeff(
        spec.pressure_angle_rad,
        spec.addendum_coeff + spec.clearance_coeff,
    );
    range(
        "cutter_tip_radius_coeff",
        rho,
        rho >= 0.0
            && rho <= full_round + 1e-12
            && rho <= spec.clearance_coeff / (1.0 - spec.pressure_angle_rad.sin()) + 1e-12,
        &format!(
            "expected 0..{:.4} (the rack tip radius must fit both the clearance and the tooth)",
            full_round.min(spec.clearance_coeff / (1.0 - spec.pressure_angle_rad.sin()))
        ),
    )?;
    for (member, g) in [(Member::Pinion, &spec.pinion), (Member::Gear, &spec.gear)] {
        let p = |key: &str| format!("{member}.{key}");
        range(
            &p("teeth"),
            g.teeth as f64,
            (6..=1000).contains(&g.teeth),
            "expected 6..1000 teeth",
        )?;
        range(
            &p("shift_coeff"),
            g.shift_coeff,
            (-1.0..=1.5).contains(&g.shift_coeff),
            "expected -1.0..1.5 (beyond that the tooth is pointed or cut away)",
        )?;
        let r_f = spec.module_m
            * (g.teeth as f64 / 2.0 - (spec.addendum_coeff + spec.clearance_coeff - g.shift_coeff));
        range(
            &p("bore_radius_mm"),
            mm_from_m(g.bore_radius_m),
            g.bore_radius_m > 0.0 && g.bore_radius_m < 0.95 * r_f,
            &format!(
                "expected a positive bore radius below 95 % of the root radius {:.3} mm",
                mm_from_m(r_f)
            ),
        )?;
        range(
            &p("youngs_modulus_pa"),
            g.material.youngs_modulus_pa,
            g.material.youngs_modulus_pa > 1e9,
            "expected a Young's modulus above 1 GPa",
        )?;
        range(
            &p("poisson_ratio"),
            g.material.poisson_ratio,
            (0.0..0.5).contains(&g.material.poisson_ratio),
            "expected 0..0.5",
        )?;
        range(
            &p("density_kg_per_m3"),
            g.material.density_kg_per_m3,
            g.material.density_kg_per_m3 > 0.0,
            "expected a positive density",
        )?;
        for (key, relief) in [
            ("tip_relief", &g.tip_relief),
            ("root_relief", &g.root_relief),
        ] {
            if let Some(r) = relief {
                r.validate(&p(key))?;
            }
        }
        if let Some(lead) = &g.lead {
            lead.validate(&p("lead"), spec.face_width_m)?;
        }
    }
    Ok(())
}

fn check_mass(
    member: Member,
    mass: f64,
    inertia: f64,
    geo_mass: f64,
    bore_m: f64,
    tip_m: f64,
    warnings: &mut Vec<Warning>,
) -> Result<(), GeometryError> {
    if !(mass > 0.0 && inertia > 0.0) {
        return Err(GeometryError::InconsistentMass {
            member,
            what: format!("mass {mass} kg and inertia {inertia} kg m^2 must be positive"),
        });
    }
    if mass > 1.02 * geo_mass {
        return Err(GeometryError::InconsistentMass {
            member,
            what: format!(
                "mass {mass:.4} kg exceeds {geo_mass:.4} kg, the mass of a solid body of this geometry and density: check mass_kg, density or bore_radius_mm"
            ),
        });
    }
    // All mass lies between the bore and the tip circle, so m r_bore^2 <= I <= m r_a^2.
    let (lo, hi) = (mass * bore_m * bore_m, mass * tip_m * tip_m);
    if inertia < lo || inertia > hi {
        return Err(GeometryError::InconsistentMass {
            member,
            what: format!(
                "inertia {inertia:.4e} kg m^2 cannot belong to a {mass:.4} kg body between the bore ({:.2} mm) and the tip circle ({:.2} mm): it must lie in {lo:.4e}..{hi:.4e} kg m^2",
                mm_from_m(bore_m),
                mm_from_m(tip_m)
            ),
        });
    }
    if mass < 0.3 * geo_mass {
        warnings.push(Warning {
            code: "light_body",
            message: format!(
                "{member} mass {mass:.4} kg is below 30 % of the solid body's {geo_mass:.4} kg: a webbed or spoked body, check mass_kg"
            ),
        });
    }
    Ok(())
}

/// Gear pairs from the literature, built in code (the same data as `datasets/gears/`).
pub mod examples {
    use super::*;

    fn steel(teeth: u32, shift: f64, bore_mm: f64) -> GearSpec {
        GearSpec {
            teeth,
            shift_coeff: shift,
            bore_radius_m: m_from_mm(bore_mm),
            material: Material {
                youngs_modulus_pa: 2.06e11,
                poisson_ratio: 0.3,
                density_kg_per_m3: 7850.0,
            },
            mass_kg: None,
            inertia_kg_m2: None,
            tip_relief: None,
            root_relief: None,
            lead: None,
        }
    }

    /// A steel spur pair with the given basic data (module and face width in mm).
    pub fn steel_pair(
        z1: u32,
        z2: u32,
        module_mm: f64,
        face_width_mm: f64,
        x1: f64,
        x2: f64,
        addendum_coeff: f64,
    ) -> PairSpec {
        let m = m_from_mm(module_mm);
        // Bore radii at 40 % of the root radius keep r_f/r_int = 2.5, inside Sainsot's range.
        // Bore radii at a third of the root radius (r_f/r_int = 3, inside Sainsot's range): solid
        // bodies, as ISO 6336's C_R = 1 assumes.
        let bore =
            |z: u32, x: f64| module_mm * (z as f64 / 2.0 - (addendum_coeff + 0.25 - x)) / 3.0;
        PairSpec {
            name: format!(
                "spur {z1}/{z2} m {module_mm} b {face_width_mm} h_a* {addendum_coeff} x {x1}/{x2}"
            ),
            module_m: m,
            pressure_angle_rad: rad_from_deg(20.0),
            face_width_m: m_from_mm(face_width_mm),
            addendum_coeff,
            clearance_coeff: 0.25,
            cutter_tip_radius_coeff: None,
            tip_shortening: false,
            root_model: RootModel::Trochoid,
            pinion: steel(z1, x1, bore(z1, x1)),
            gear: steel(z2, x2, bore(z2, x2)),
            faults: Vec::new(),
        }
    }

    /// The cross-check panel against ISO 6336 (different tooth counts, modules, addenda and
    /// shifts; steel, solid bodies): 19/48 m 3.2 b 16 (the cracked-tooth pair of Wu, Zuo and
    /// Parey 2008), the seed 000 pair, 25/25, 40/40, 17/38, 30/90, a high-contact-ratio 40/60
    /// (h_a* 1.35, e_a 2.28), 16/24 m 4.5 (FZG size) with x1 0.3, 28/56 with x 0.5/0.5 and 22/60
    /// with x 0.3/-0.3.
    pub fn iso_panel() -> Vec<PairSpec> {
        vec![
            steel_pair(19, 48, 3.2, 16.0, 0.0, 0.0, 1.0),
            seed_000_pair(),
            steel_pair(25, 25, 4.0, 20.0, 0.0, 0.0, 1.0),
            steel_pair(40, 40, 2.0, 20.0, 0.0, 0.0, 1.0),
            steel_pair(17, 38, 3.0, 20.0, 0.0, 0.0, 1.0),
            steel_pair(30, 90, 4.0, 30.0, 0.0, 0.0, 1.0),
            steel_pair(40, 60, 2.5, 25.0, 0.0, 0.0, 1.35),
            steel_pair(16, 24, 4.5, 14.0, 0.3, 0.0, 1.0),
            steel_pair(28, 56, 3.0, 20.0, 0.5, 0.5, 1.0),
            steel_pair(22, 60, 3.0, 20.0, 0.3, -0.3, 1.0),
        ]
    }

    /// Seed 000 Table 1: z 22/133, m 5 mm, b 70 mm, h_a* 1.1, c* 0.25, 20 deg, steel; bore
    /// radii 20 and 100 mm (as `datasets/gears/spur-22-133.toml`); mass and inertia derived.
    pub fn seed_000_pair() -> PairSpec {
        let mut spec = steel_pair(22, 133, 5.0, 70.0, 0.0, 0.0, 1.1);
        spec.name = "seed 000 spur pair 22/133".into();
        spec.pinion.bore_radius_m = 0.020;
        spec.gear.bore_radius_m = 0.100;
        spec
    }
}
