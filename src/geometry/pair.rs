//! The derived geometry of a pair: radii, operating pressure angle, path of contact, tip
//! thickness, body mass and inertia.
//!
//! A helical pair is computed in its transverse section (see [`super::helix`]): transverse
//! module and pressure angle, lengths of the basic rack (`h_a* m_n`, `c* m_n`, `x m_n`) in the
//! normal module. The rack that cuts the section is the transverse section of the normal
//! rack: its flanks are at `a_t` and its tip rounding, a circle of radius `rho = rho* m_n` in
//! the normal section, is an ellipse there (semi-axes `rho` in depth and `rho / cos b` along
//! the pitch line). The profile generator takes a circle: gearcm uses the circle tangent to the
//! same tip line and flank that meets the flank at the same depth as the ellipse,
//! `rho_t = rho (1 - sin a_n) / (1 - sin a_t)` (capped at the transverse full-round radius). So
//! the root circle, the form circle (where the involute starts) and the undercut limit are
//! exact, and only the fillet curve between them is the circle's rather than the ellipse's
//! (the circle is `rho_t / rho` = 1.11 times the normal radius for seed 001's a_n 25 deg,
//! b 31.9 deg; the ellipse's curvature radius runs from `rho cos b` to `rho / cos^2 b`).
//!
//! An internal gear (the ring, always the gear of a pair) has its tip circle inside,
//! `r_a = r - m (h_a* - x)`, its root circle outside, `r_f = r + m (h_a* + c* + x)`, and meshes
//! at `inv a_wt = inv a_t + 2 tan a_n (x2 - x1) / (z2 - z1)`, `a = m_t (z2 - z1) / 2`; its roll
//! coordinate is `g + s`, and its contact ratio is
//! `[sqrt(r_a1^2 - r_b1^2) - sqrt(r_a2^2 - r_b2^2) + a_w sin a_w] / p_b`.

use std::f64::consts::PI;

use super::helix::{HelixGeometry, TransverseAngles};
use super::internal::{self, InternalClearance};
use super::validation::{check_mass, foundation_warnings, validate_spec};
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
    /// An internal gear (ring): tip circle inside, root circle outside.
    pub internal: bool,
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
    /// Bore radius (m); the rim's outer radius of an internal gear.
    pub bore_radius_m: f64,
    /// Tooth thickness on the tip circle (m), in the transverse section.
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

/// Derived geometry of the pair: radii, operating pressure angle, path of contact. For a
/// helical pair every field is of the transverse section (see [`PairGeometry::helix`]).
///
/// Roll coordinate `s`: distance along the line of action from the pinion's base tangent point
/// `T1` (m). Contact starts at `s_start` where the gear's tip circle cuts the line of action and
/// ends at `s_end` on the pinion's tip circle; the gear's roll coordinate is `g - s` with
/// `g = a_w sin a_w` the length `T1 T2` (`g + s` for an internal gear).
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
    /// Module of the section (m): the transverse module `m_t`, `m` for a spur pair.
    pub transverse_module_m: f64,
    /// Pressure angle of the section (rad): `a_t`, `a` for a spur pair.
    pub transverse_pressure_angle_rad: f64,
    /// The helix of a helical or herringbone pair.
    pub helix: Option<HelixGeometry>,
    /// The interference margins of an internal pair.
    pub internal_clearance: Option<InternalClearance>,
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
        let section = Section::of(&spec);
        // Lengths of the basic rack are in the normal module `m`; the section's circles are in
        // the transverse module `m_t` (both `m` for a spur pair).
        let m = spec.module_m;
        let m_t = section.module_m;
        let alpha_n = spec.pressure_angle_rad;
        let alpha = section.pressure_angle_rad;
        let internal = spec.gear.internal;
        let (z1, z2) = (spec.pinion.teeth as f64, spec.gear.teeth as f64);
        let (x1, x2) = (spec.pinion.shift_coeff, spec.gear.shift_coeff);
        // An internal mesh is an external one with the ring's tooth count and shift negated.
        let (z_sum, x_sum) = if internal {
            (z2 - z1, x2 - x1)
        } else {
            (z1 + z2, x1 + x2)
        };
        let inv_aw = involute(alpha) + 2.0 * alpha_n.tan() * x_sum / z_sum;
        let alpha_w = involute_inverse(inv_aw);
        let a_ref = m_t * z_sum / 2.0;
        let a_w = a_ref * alpha.cos() / alpha_w.cos();
        let y = (a_w - a_ref) / m;
        let k = x_sum - y;
        let k_used = if spec.tip_shortening { k } else { 0.0 };
        let rho_coeff = section.rack_tip_radius_coeff;
        let toothed_width = spec.face_width_m * section.helices as f64;

        let mut build = |member: Member| -> Result<GearGeometry, GeometryError> {
            let g = spec.member(member);
            let z = g.teeth as f64;
            let x = g.shift_coeff;
            let r = m_t * z / 2.0;
            let r_b = r * alpha.cos();
            let a2 = PI / (2.0 * z) + 2.0 * x * alpha_n.tan() / z + involute(alpha);
            let (r_a, r_f, profile) = if g.internal {
                let r_a = r - m * (spec.addendum_coeff - x);
                let r_f = r + m * (spec.addendum_coeff + spec.clearance_coeff + x);
                if r_a <= r_b {
                    return Err(GeometryError::TipInterference {
                        member: member.mate(),
                        mate: member,
                        detail: format!(
                            "circle ({:.3} mm) lies inside the ring's base circle ({:.3} mm), where the ring has no involute",
                            mm_from_m(r_a),
                            mm_from_m(r_b)
                        ),
                    });
                }
                (r_a, r_f, ToothProfile::internal(g.teeth, r_b, a2, r_a, r_f))
            } else {
                let r_a = r + m * (spec.addendum_coeff + x - k_used);
                let r_f = r - m * (spec.addendum_coeff + spec.clearance_coeff - x);
                let profile = ToothProfile::generate(
                    spec.root_model,
                    profile::RackCutter {
                        module_m: m_t,
                        pressure_angle_rad: alpha,
                        addendum_coeff: (spec.addendum_coeff + spec.clearance_coeff)
                            * section.module_ratio,
                        tip_radius_coeff: rho_coeff,
                    },
                    g.teeth,
                    x * section.module_ratio,
                    r_a,
                );
                (r_a, r_f, profile)
            };
            if profile.undercut {
                warnings.push(Warning {
                    code: "undercut",
                    message: format!(
                        "{member} with {} teeth at shift {x} is undercut by the generating rack (no undercut needs shift >= {:.3}); the involute starts at {:.3} mm, above the base circle {:.3} mm, and the fillet is modelled as cut",
                        g.teeth,
                        profile.undercut_free_shift / section.module_ratio,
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
            // The thin-tip limit is on the normal tip thickness `s_at cos b_a`,
            // `tan b_a = tan b r_a / r`.
            let normal_tip = match &spec.helix {
                Some(h) => tip_thickness * (h.helix_angle_rad.tan() * r_a / r).atan().cos(),
                None => tip_thickness,
            };
            if normal_tip < 0.25 * m {
                warnings.push(Warning {
                    code: "thin_tip",
                    message: format!(
                        "{member} tip thickness is {:.3} mm at shift {x}, below 0.25 m = {:.3} mm (a common hardened-gear limit); the tip may chip",
                        mm_from_m(normal_tip),
                        mm_from_m(0.25 * m)
                    ),
                });
            }
            if !g.internal {
                foundation_warnings(member, &profile, r_f, g.bore_radius_m, &mut warnings);
            }
            let (mut geo_mass, mut geo_inertia) = profile.body_mass_inertia(
                g.teeth,
                g.bore_radius_m,
                toothed_width,
                g.material.density_kg_per_m3,
            );
            if let Some(groove) = section.groove_width_m {
                // The groove is cut down to the root circle: a plain annulus between the root
                // circle and the bore (or the rim's outer circle).
                let (lo, hi) = (r_f.min(g.bore_radius_m), r_f.max(g.bore_radius_m));
                let rho = g.material.density_kg_per_m3;
                geo_mass += rho * groove * PI * (hi * hi - lo * lo);
                geo_inertia += rho * groove * PI / 2.0 * (hi.powi(4) - lo.powi(4));
            }
            let mass = g.mass_kg.unwrap_or(geo_mass);
            let inertia = g.inertia_kg_m2.unwrap_or(geo_inertia);
            let (inner, outer) = if g.internal {
                (r_a, g.bore_radius_m)
            } else {
                (g.bore_radius_m, r_a)
            };
            check_mass(member, mass, inertia, geo_mass, inner, outer, &mut warnings)?;
            Ok(GearGeometry {
                teeth: g.teeth,
                shift_coeff: x,
                internal: g.internal,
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

        let p_b = PI * m_t * alpha.cos();
        let g_len = a_w * alpha_w.sin();
        let s_end = pinion.roll_at_radius(pinion.tip_radius_m);
        // The gear's roll is `g - s` on an external mesh and `g + s` on an internal one.
        let s_start = if internal {
            gear.roll_at_radius(gear.tip_radius_m) - g_len
        } else {
            g_len - gear.roll_at_radius(gear.tip_radius_m)
        };
        let contact_ratio = (s_end - s_start) / p_b;
        if contact_ratio < 1.0 {
            return Err(GeometryError::ContactRatioBelowOne { contact_ratio });
        }
        // Tip interference: the mate's tip must meet each flank on its involute.
        let gear_roll_at_end = if internal {
            g_len + s_end
        } else {
            g_len - s_end
        };
        for (member, mate, geo, roll) in [
            (Member::Pinion, Member::Gear, &pinion, s_start),
            (Member::Gear, Member::Pinion, &gear, gear_roll_at_end),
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
            if geo.internal {
                // The ring's involute runs outward from its tip to its root circle.
                if contact_radius > form * (1.0 + 1e-12) {
                    return Err(GeometryError::TipInterference {
                        member,
                        mate,
                        detail: format!(
                            "meets the ring flank at radius {:.3} mm, beyond its root circle ({:.3} mm)",
                            mm_from_m(contact_radius),
                            mm_from_m(form)
                        ),
                    });
                }
            } else if contact_radius < form * (1.0 - 1e-12) {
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
        let interference = if internal {
            Some(internal::check(&pinion, &gear, a_w, alpha_w)?)
        } else {
            None
        };
        let pitch_point = pinion.base_radius_m * alpha_w.tan();
        let helix = spec
            .helix
            .as_ref()
            .map(|h| HelixGeometry::new(h, m, alpha_n, spec.face_width_m, contact_ratio));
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
            transverse_module_m: m_t,
            transverse_pressure_angle_rad: alpha,
            helix,
            internal_clearance: interference,
        };
        pair.validate_faults()?;
        pair.validate_reliefs()?;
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
            Member::Gear if self.gear.internal => self.tangent_length_m + s_m,
            Member::Gear => self.tangent_length_m - s_m,
        }
    }

    /// The helix of a helical or herringbone pair; `None` for a spur pair.
    pub fn helix(&self) -> Option<&HelixGeometry> {
        self.helix.as_ref()
    }

    /// True if the gear is internal (a ring).
    pub fn is_internal(&self) -> bool {
        self.gear.internal
    }

    /// Refuses pairs a stage models only as external spur pairs: `stage` names it in the
    /// message (e.g. "the mesh stiffness").
    pub fn require_external_spur(&self, stage: &str) -> Result<(), GeometryError> {
        self.require_spur(stage)?;
        if self.gear.internal {
            return Err(GeometryError::NotModelled {
                what: format!(
                    "gear.internal = true: {stage} is modelled for external pairs only so far; the geometry of internal pairs is (see `gearcm design`)"
                ),
            });
        }
        Ok(())
    }

    /// Refuses helical and herringbone pairs in a stage that models spur pairs (external or
    /// internal) only: `stage` names it in the message.
    pub fn require_spur(&self, stage: &str) -> Result<(), GeometryError> {
        if let Some(h) = &self.helix {
            return Err(GeometryError::NotModelled {
                what: format!(
                    "pair.helix_angle_deg = {}{}: {stage} is modelled for spur pairs only so far; the geometry of helical and herringbone pairs is (see `gearcm design`)",
                    crate::units::deg_from_rad(h.helix_angle_rad),
                    if h.is_herringbone() {
                        " (herringbone)"
                    } else {
                        ""
                    }
                ),
            });
        }
        Ok(())
    }

    /// Checks each relief against the path of contact: a relief zone cannot be longer than
    /// the path `s_end - s_start`.
    fn validate_reliefs(&self) -> Result<(), GeometryError> {
        let path = self.contact_end_m - self.contact_start_m;
        for member in [Member::Pinion, Member::Gear] {
            let g = self.spec.member(member);
            for (key, relief) in [("relief", &g.tip_relief), ("root_relief", &g.root_relief)] {
                if let Some(r) = relief
                    && r.length_m > path
                {
                    return Err(GeometryError::OutOfRange {
                        name: format!("{member}.{key}.length_mm"),
                        value: mm_from_m(r.length_m),
                        expected: format!(
                            "a relief zone must be at most the path of contact, {:.3} mm",
                            mm_from_m(path)
                        ),
                    });
                }
            }
        }
        Ok(())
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
    let section = Section::of(spec);
    let m = spec.module_m;
    let m_t = section.module_m;
    let alpha = section.pressure_angle_rad;
    let internal = spec.gear.internal;
    let sign = if internal { -1.0 } else { 1.0 };
    let (z1, z2) = (spec.pinion.teeth as f64, spec.gear.teeth as f64);
    let (x1, x2) = (spec.pinion.shift_coeff, spec.gear.shift_coeff);
    let (z_sum, x_sum) = if internal {
        (z2 - z1, x2 - x1)
    } else {
        (z1 + z2, x1 + x2)
    };
    let alpha_w =
        involute_inverse(involute(alpha) + 2.0 * spec.pressure_angle_rad.tan() * x_sum / z_sum);
    let a_w = m_t * z_sum / 2.0 * alpha.cos() / alpha_w.cos();
    let k = if spec.tip_shortening {
        x_sum - (a_w - m_t * z_sum / 2.0) / m
    } else {
        0.0
    };
    let roll = |z: f64, x: f64, ring: bool| {
        let r = m_t * z / 2.0;
        let r_a = if ring {
            r - m * (spec.addendum_coeff - x)
        } else {
            r + m * (spec.addendum_coeff + x - k)
        };
        let r_b = r * alpha.cos();
        (r_a * r_a - r_b * r_b).sqrt()
    };
    (roll(z1, x1, false) + sign * roll(z2, x2, internal) - sign * a_w * alpha_w.sin())
        / (PI * m_t * alpha.cos())
}

/// The transverse section of a pair's basic rack (see the module documentation).
pub(super) struct Section {
    /// Transverse module `m_t` (m).
    pub module_m: f64,
    /// Transverse pressure angle `a_t` (rad).
    pub pressure_angle_rad: f64,
    /// `m_n / m_t = cos b`: converts coefficients of the normal module into the transverse one.
    pub module_ratio: f64,
    /// Tip radius of the section's rack as a multiple of `m_t`.
    pub rack_tip_radius_coeff: f64,
    /// Number of helices carrying teeth (1, or 2 for a herringbone).
    pub helices: u32,
    /// Groove width of a herringbone (m).
    pub groove_width_m: Option<f64>,
}

impl Section {
    pub(super) fn of(spec: &PairSpec) -> Section {
        let rho = cutter_tip_radius_coeff(spec);
        let herringbone = spec.helix.and_then(|h| h.herringbone);
        let helices = if herringbone.is_some() { 2 } else { 1 };
        let groove_width_m = herringbone.map(|h| h.groove_width_m);
        let beta = spec.helix.map_or(0.0, |h| h.helix_angle_rad);
        if beta == 0.0 {
            return Section {
                module_m: spec.module_m,
                pressure_angle_rad: spec.pressure_angle_rad,
                module_ratio: 1.0,
                rack_tip_radius_coeff: rho,
                helices,
                groove_width_m,
            };
        }
        let t = TransverseAngles::new(spec.module_m, spec.pressure_angle_rad, beta);
        let ratio = spec.module_m / t.module_m;
        let (an, at) = (spec.pressure_angle_rad, t.pressure_angle_rad);
        let rho_t = rho * ratio * (1.0 - an.sin()) / (1.0 - at.sin());
        let full_round = profile::full_round_tip_radius_coeff(
            at,
            (spec.addendum_coeff + spec.clearance_coeff) * ratio,
        );
        Section {
            module_m: t.module_m,
            pressure_angle_rad: at,
            module_ratio: ratio,
            rack_tip_radius_coeff: rho_t.min(full_round),
            helices,
            groove_width_m,
        }
    }
}

pub(super) fn cutter_tip_radius_coeff(spec: &PairSpec) -> f64 {
    let alpha = spec.pressure_angle_rad;
    let fit = spec.clearance_coeff / (1.0 - alpha.sin());
    let full_round =
        profile::full_round_tip_radius_coeff(alpha, spec.addendum_coeff + spec.clearance_coeff);
    spec.cutter_tip_radius_coeff.unwrap_or(fit.min(full_round))
}
