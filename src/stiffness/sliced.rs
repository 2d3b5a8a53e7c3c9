//! Mesh stiffness of helical and herringbone pairs by slicing along the line of action.
//!
//! The pair is its transverse section, an ordinary spur [`PairGeometry`] (transverse module
//! `m_t`, pressure angle `alpha_t`), cut across the face into the slices of a [`SliceSet`].
//! Slice `j` (axial width `w_j`) is that spur pair with its contact shifted along the transverse
//! line of action by the roll offset `o_j = h (y_j - y_c) tan beta_b`; the slices act in
//! parallel and each has the spur path's Hertz, bending, shear, compression and fillet
//! foundation terms.
//!
//! # Direction
//!
//! The reported stiffness, load and approach are **normal to the flank, along the inclined
//! line of action** (the direction of the tooth force, which the train dynamics project onto
//! their coordinates). With `F_n` the normal load, the transverse component is
//! `F_t = F_n cos beta_b` and a transverse approach `delta_t` along the transverse line of
//! action is a normal approach `delta_n = delta_t cos beta_b`, so
//!
//! * tooth compliance (normal) = `cos^2 beta_b` times the transverse-section compliance
//!   `c_t(s) / w` of the spur tooth tables (bending, shear, compression, foundation);
//! * Hertz (normal) `k_h = pi E L / (4 (1 - nu^2))` on the contact-line length `L = w / cos beta_b`;
//! * slice stiffness per unit axial width
//!   `k'_n(s) = 1 / [cos beta_b / k'_h + cos^2 beta_b c_t(s)]`, with `k'_h` the Hertzian
//!   stiffness per unit contact-line length, tabulated once over the path of contact
//!   ([`ROLL_TABLE_INTERVALS`] intervals, linear interpolation) so that a slice costs a lookup;
//! * the transverse value is `k_t = k_n cos^2 beta_b` (the load and deflection both in the
//!   transverse plane along the transverse line of action). That is the convention of
//!   ISO 6336-1 (its `c'` and `c_gamma` relate the transverse tangential load per unit face
//!   width at the base circle to the deflection in the transverse plane), so ISO is compared
//!   with `mean_transverse`.
//!
//! # Load
//!
//! With relief or lead modification every (pair, slice) spring opens a gap `Delta_ij` (profile
//! relief at its roll plus the slice's lead gap); [`share_load`] solves
//! `sum k_ij max(d - Delta_ij, 0) = F_n` over all pairs and slices of both helices (one rigid
//! approach: the helices share the gear bodies), the mesh stiffness is the tangent stiffness
//! over the loaded springs and `d` is the loaded transmission error (normal).
//!
//! # Loaded contact ratios
//!
//! Over the positions of the curve, `s'_min` and `s'_max` are the smallest and largest roll
//! coordinates of a loaded spring, and per helix `y'_min`, `y'_max` the extreme axial edges of a
//! loaded slice; then `eps'_alpha = (s'_max - s'_min) / p_bt` and
//! `eps'_beta = B' tan beta_b / p_bt = B' sin beta / (pi m_n)` with `B' = y'_max - y'_min`.
//! Without modification they are `eps_alpha` (to the sampling of positions) and `eps_beta`.

use crate::geometry::{HelixGeometry, Member, PairGeometry};

use super::StiffnessError;
use super::mesh::{MeshModel, check_curve_request};
use super::slices::{HelixFace, SliceSet, Spring, share_load};
use super::tooth::Quadrature;

/// Intervals of the per-unit-width stiffness table along the path of contact. The relative
/// error of linear interpolation is below `(h/L)^2 / 8` times the curvature of `k'(s)` over the
/// path (about 1e-7 here).
pub const ROLL_TABLE_INTERVALS: usize = 1024;

/// What the slicer needs to know about the helices of a pair.
#[derive(Debug, Clone, PartialEq)]
pub struct Helical {
    /// Helix angle at the reference circle `beta` (rad).
    pub helix_angle_rad: f64,
    /// Base helix angle `beta_b` (rad).
    pub base_helix_angle_rad: f64,
    /// Normal module `m_n` (m).
    pub normal_module_m: f64,
    /// The helices (one, or two for a herringbone).
    pub faces: Vec<HelixFace>,
    /// Slices per helix.
    pub slices_per_helix: usize,
}

impl Helical {
    /// One helix of face width `b` centred on the face, pinion hand `+1` (right) or `-1`.
    pub fn single(
        helix_angle_rad: f64,
        base_helix_angle_rad: f64,
        normal_module_m: f64,
        face_width_m: f64,
        hand_sign: f64,
        slices_per_helix: usize,
    ) -> Helical {
        Helical {
            helix_angle_rad,
            base_helix_angle_rad,
            normal_module_m,
            faces: vec![HelixFace {
                centre_m: 0.0,
                width_m: face_width_m,
                hand_sign,
                stagger_m: 0.0,
            }],
            slices_per_helix,
        }
    }

    /// Two helices of width `b` each with the groove `b_t` between them; the first (at
    /// negative `y`) has the pinion hand `hand_sign`, the second the opposite hand and a mesh
    /// offset of `stagger_m` along the line of action (stagger in mesh periods times `p_bt`).
    #[allow(clippy::too_many_arguments)]
    pub fn herringbone(
        helix_angle_rad: f64,
        base_helix_angle_rad: f64,
        normal_module_m: f64,
        face_width_m: f64,
        groove_width_m: f64,
        hand_sign: f64,
        stagger_m: f64,
        slices_per_helix: usize,
    ) -> Helical {
        let c = 0.5 * (face_width_m + groove_width_m);
        Helical {
            helix_angle_rad,
            base_helix_angle_rad,
            normal_module_m,
            faces: vec![
                HelixFace {
                    centre_m: -c,
                    width_m: face_width_m,
                    hand_sign,
                    stagger_m: 0.0,
                },
                HelixFace {
                    centre_m: c,
                    width_m: face_width_m,
                    hand_sign: -hand_sign,
                    stagger_m,
                },
            ],
            slices_per_helix,
        }
    }

    /// The slicer's view of a pair's [`HelixGeometry`]: axial positions from its reference
    /// section (apex or face centre), roll offsets equal to
    /// [`HelixGeometry::roll_shift_m`] (the helix-centre form plus a constant per helix),
    /// `slices` per helix (`None`: the gear file's `slices_per_helix`).
    pub fn from_geometry(h: &HelixGeometry, slices: Option<usize>) -> Helical {
        let tan_b = h.base_helix_angle_rad.tan();
        let faces = h
            .helices
            .iter()
            .map(|helix| {
                let centre = helix.axial_start_m + 0.5 * helix.face_width_m - h.reference_axial_m;
                let sign = helix.pinion_hand.sign();
                HelixFace {
                    centre_m: centre,
                    width_m: helix.face_width_m,
                    hand_sign: sign,
                    stagger_m: helix.stagger_roll_m + sign * centre * tan_b,
                }
            })
            .collect();
        Helical {
            helix_angle_rad: h.helix_angle_rad,
            base_helix_angle_rad: h.base_helix_angle_rad,
            normal_module_m: h.normal_module_m,
            faces,
            slices_per_helix: slices.unwrap_or(h.slices_per_helix as usize),
        }
    }

    /// Overlap ratio of one helix of width `b`: `b tan beta_b / p_bt` (= `b sin beta / (pi m_n)`).
    pub fn overlap_ratio(&self, face_width_m: f64, transverse_base_pitch_m: f64) -> f64 {
        face_width_m * self.base_helix_angle_rad.tan() / transverse_base_pitch_m
    }
}

/// Per-unit-width normal stiffness of a healthy pair along the path of contact.
#[derive(Debug, Clone)]
struct RollTable {
    start_m: f64,
    step_m: f64,
    values: Vec<f64>,
}

impl RollTable {
    fn at(&self, roll_m: f64) -> f64 {
        let f = ((roll_m - self.start_m) / self.step_m).max(0.0);
        let i = (f as usize).min(self.values.len() - 2);
        let t = (f - i as f64).min(1.0);
        self.values[i] + t * (self.values[i + 1] - self.values[i])
    }
}

/// A tooth pair of one helix at one position.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct SlicedPair {
    /// Helix (0 or 1).
    pub helix: usize,
    /// Engagement number (pinion tooth `e mod z1` with gear tooth `e mod z2`).
    pub engagement: i64,
    /// Pinion tooth index.
    pub pinion_tooth: u32,
    /// Gear tooth index.
    pub gear_tooth: u32,
    /// Stiffness of the pair's slices inside the path of contact, unloaded (N/m, normal).
    pub stiffness_n_per_m: f64,
    /// Share of the load it carries (0..1).
    pub load_share: f64,
    /// Slices inside the path of contact.
    pub slices_in_contact: usize,
    /// Slices that carry load.
    pub slices_loaded: usize,
}

/// The sliced mesh at one position.
#[derive(Debug, Clone, PartialEq)]
pub struct SlicedPoint {
    /// Pinion angle (rad).
    pub pinion_angle_rad: f64,
    /// Tangent mesh stiffness, normal direction (N/m).
    pub stiffness_n_per_m: f64,
    /// Loaded approach along the normal (m); NaN without contact.
    pub loaded_te_m: f64,
    /// Tangent stiffness of each helix's loaded slices (N/m, normal).
    pub helix_stiffness_n_per_m: [f64; 2],
    /// Smallest and largest roll of a loaded slice (m); `(inf, -inf)` without contact.
    pub loaded_roll_m: (f64, f64),
    /// Per helix, the extreme axial edges of a loaded slice (m).
    pub loaded_axial_m: [(f64, f64); 2],
    /// Tooth pairs with a slice inside the path of contact.
    pub pairs: Vec<SlicedPair>,
}

/// One loaded slice of a pair at one position (for the load map).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SliceLoad {
    /// Helix (0 or 1).
    pub helix: usize,
    /// Engagement number of the pair.
    pub engagement: i64,
    /// Slice index in the slice set.
    pub slice: usize,
    /// Axial position of the slice centre (m).
    pub axial_m: f64,
    /// Axial width of the slice (m).
    pub width_m: f64,
    /// Roll coordinate of its contact (m).
    pub roll_m: f64,
    /// Normal load on the slice (N).
    pub normal_load_n: f64,
    /// Stiffness of the slice (N/m, normal).
    pub stiffness_n_per_m: f64,
}

/// Statistics of a sliced curve.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SlicedSummary {
    /// Mean mesh stiffness, normal (N/m).
    pub mean_n_per_m: f64,
    /// Standard deviation (population), normal (N/m).
    pub std_n_per_m: f64,
    /// Smallest (N/m).
    pub min_n_per_m: f64,
    /// Largest (N/m).
    pub max_n_per_m: f64,
    /// Mean in the transverse direction, `mean cos^2 beta_b` (N/m).
    pub mean_transverse_n_per_m: f64,
    /// Per helix: mean and standard deviation of its stiffness (N/m, normal).
    pub helices: Vec<(f64, f64)>,
    /// Loaded transverse contact ratio `eps'_alpha`.
    pub loaded_transverse_contact_ratio: f64,
    /// Loaded overlap ratio `eps'_beta` per helix.
    pub loaded_overlap_ratios: Vec<f64>,
    /// Mean loaded approach (m, normal).
    pub mean_loaded_te_m: f64,
    /// Largest loaded approach (m, normal).
    pub max_loaded_te_m: f64,
    /// Peak-to-peak loaded approach (m, normal).
    pub ppv_loaded_te_m: f64,
}

/// A sliced stiffness curve: positions equally spaced in pinion angle.
#[derive(Debug, Clone)]
pub struct SlicedCurve {
    /// Positions.
    pub points: Vec<SlicedPoint>,
    /// Normal load (N).
    pub load_n: f64,
    /// Mesh periods covered.
    pub mesh_periods: usize,
    base_pitch_m: f64,
    tan_b: f64,
    helices: usize,
}

impl SlicedCurve {
    /// Summary statistics.
    pub fn summary(&self) -> SlicedSummary {
        let n = self.points.len() as f64;
        let stats = |f: &dyn Fn(&SlicedPoint) -> f64| {
            let mean = self.points.iter().map(f).sum::<f64>() / n;
            let var = self
                .points
                .iter()
                .map(|p| (f(p) - mean).powi(2))
                .sum::<f64>()
                / n;
            (mean, var.sqrt())
        };
        let (mean, std) = stats(&|p| p.stiffness_n_per_m);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut s_lo, mut s_hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let mut axial = vec![(f64::INFINITY, f64::NEG_INFINITY); self.helices];
        let (mut te_sum, mut te_n, mut te_lo, mut te_hi) =
            (0.0, 0usize, f64::INFINITY, f64::NEG_INFINITY);
        for p in &self.points {
            lo = lo.min(p.stiffness_n_per_m);
            hi = hi.max(p.stiffness_n_per_m);
            s_lo = s_lo.min(p.loaded_roll_m.0);
            s_hi = s_hi.max(p.loaded_roll_m.1);
            for (a, b) in axial.iter_mut().zip(&p.loaded_axial_m) {
                a.0 = a.0.min(b.0);
                a.1 = a.1.max(b.1);
            }
            if p.loaded_te_m.is_finite() {
                te_sum += p.loaded_te_m;
                te_n += 1;
                te_lo = te_lo.min(p.loaded_te_m);
                te_hi = te_hi.max(p.loaded_te_m);
            }
        }
        let cos2 = 1.0 / (1.0 + self.tan_b * self.tan_b);
        SlicedSummary {
            mean_n_per_m: mean,
            std_n_per_m: std,
            min_n_per_m: lo,
            max_n_per_m: hi,
            mean_transverse_n_per_m: mean * cos2,
            helices: (0..self.helices)
                .map(|h| stats(&|p| p.helix_stiffness_n_per_m[h]))
                .collect(),
            loaded_transverse_contact_ratio: ((s_hi - s_lo) / self.base_pitch_m).max(0.0),
            loaded_overlap_ratios: axial
                .iter()
                .map(|&(a, b)| ((b - a) * self.tan_b / self.base_pitch_m).max(0.0))
                .collect(),
            mean_loaded_te_m: if te_n > 0 {
                te_sum / te_n as f64
            } else {
                f64::NAN
            },
            max_loaded_te_m: if te_n > 0 { te_hi } else { f64::NAN },
            ppv_loaded_te_m: if te_n > 0 { te_hi - te_lo } else { f64::NAN },
        }
    }

    /// Stiffness samples (N/m, normal).
    pub fn stiffness(&self) -> Vec<f64> {
        self.points.iter().map(|p| p.stiffness_n_per_m).collect()
    }
}

/// Working memory of one evaluation, reused from position to position.
#[derive(Debug, Default, Clone)]
pub struct Scratch {
    springs: Vec<Spring>,
    pairs: Vec<SlicedPair>,
    /// Fraction of the mesh period of the last evaluated position.
    phase: f64,
}

/// The sliced mesh model of a helical or herringbone pair.
#[derive(Debug, Clone)]
pub struct SlicedMesh {
    model: MeshModel,
    helical: Helical,
    slices: SliceSet,
    table: RollTable,
    cos_b: f64,
    profile_relief: bool,
    modified: bool,
    n_min: i64,
    span: usize,
}

impl SlicedMesh {
    /// Builds the model from the transverse section `geometry` (a spur pair in `m_t`,
    /// `alpha_t`) and the helix description. The lead modification of `geometry.spec` applies
    /// per helix, at the ends its [`LeadEnds`](crate::geometry::LeadEnds) names.
    pub fn new(
        geometry: PairGeometry,
        helical: Helical,
        quadrature: Quadrature,
    ) -> Result<SlicedMesh, StiffnessError> {
        if !geometry.spec.faults.is_empty() {
            return Err(StiffnessError::OutOfRange {
                name: "faults",
                value: geometry.spec.faults.len() as f64,
                expected: "tooth faults are modelled on spur pairs only; remove the [[fault]] \
                           tables of a helical or herringbone pair"
                    .into(),
            });
        }
        if !(2..=10_000).contains(&helical.slices_per_helix) {
            return Err(StiffnessError::OutOfRange {
                name: "slices_per_helix",
                value: helical.slices_per_helix as f64,
                expected: "expected 2..10000 slices per helix".into(),
            });
        }
        let b = helical.base_helix_angle_rad;
        if !(b > 0.0 && b < std::f64::consts::FRAC_PI_4 * 1.01) {
            return Err(StiffnessError::OutOfRange {
                name: "base_helix_angle_rad",
                value: b,
                expected: "expected a base helix angle in (0, 45] degrees".into(),
            });
        }
        let spec = &geometry.spec;
        let leads = [spec.pinion.lead, spec.gear.lead];
        let slices = SliceSet::helical(&helical.faces, helical.slices_per_helix, b, leads);
        let model = MeshModel::new(geometry, quadrature);
        let cos_b = b.cos();
        let geo = model.geometry();
        let (s0, s1) = (geo.contact_start_m, geo.contact_end_m);
        let step = (s1 - s0) / ROLL_TABLE_INTERVALS as f64;
        let hertz = cos_b / model.hertz_per_width_n_per_m2();
        let values = (0..=ROLL_TABLE_INTERVALS)
            .map(|i| {
                let c = model.tooth_compliance_per_width(s0 + step * i as f64);
                1.0 / (hertz + cos_b * cos_b * c)
            })
            .collect();
        let p_b = geo.base_pitch_m;
        let (o_lo, o_hi) = slices
            .slices()
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), s| {
                (a.min(s.roll_offset_m), b.max(s.roll_offset_m))
            });
        // Pair n of slice j sits at s_start + (u + n) p_b + o_j, u in [0, 1).
        let n_min = (-o_hi / p_b).floor() as i64 - 1;
        let n_max = ((s1 - s0 - o_lo) / p_b).ceil() as i64 + 1;
        let profile_relief = model.has_profile_relief();
        let modified = profile_relief || slices.slices().iter().any(|s| s.lead_gap_m > 0.0);
        Ok(SlicedMesh {
            table: RollTable {
                start_m: s0,
                step_m: step,
                values,
            },
            model,
            helical,
            slices,
            cos_b,
            profile_relief,
            modified,
            n_min,
            span: (n_max - n_min + 1) as usize,
        })
    }

    /// The model of a helical or herringbone pair from its geometry (the transverse section
    /// with its [`HelixGeometry`]), `slices` per helix (`None`: the gear file's).
    pub fn for_pair(
        geometry: PairGeometry,
        slices: Option<usize>,
        quadrature: Quadrature,
    ) -> Result<SlicedMesh, StiffnessError> {
        let Some(h) = geometry.helix() else {
            return Err(StiffnessError::OutOfRange {
                name: "helix_angle_deg",
                value: 0.0,
                expected: "a spur pair has no slices: use MeshModel".into(),
            });
        };
        let helical = Helical::from_geometry(h, slices);
        SlicedMesh::new(geometry, helical, quadrature)
    }

    /// The transverse-section geometry.
    pub fn geometry(&self) -> &PairGeometry {
        self.model.geometry()
    }

    /// The helix description.
    pub fn helical(&self) -> &Helical {
        &self.helical
    }

    /// The slices.
    pub fn slices(&self) -> &SliceSet {
        &self.slices
    }

    /// True if relief or lead modification make the stiffness load dependent.
    pub fn is_load_dependent(&self) -> bool {
        self.modified
    }

    /// `cos^2 beta_b`: transverse stiffness over normal stiffness.
    pub fn transverse_factor(&self) -> f64 {
        self.cos_b * self.cos_b
    }

    /// Normal load (N) for a pinion torque (N m): `T / (r_b1 cos beta_b)`.
    pub fn load_from_torque(&self, pinion_torque_nm: f64) -> f64 {
        pinion_torque_nm / (self.geometry().pinion.base_radius_m * self.cos_b)
    }

    /// Normal stiffness per unit axial width of one healthy pair slice at roll `s` (N/m^2),
    /// from the table.
    pub fn stiffness_per_width(&self, roll_m: f64) -> f64 {
        self.table.at(roll_m)
    }

    /// Fills `scratch.springs` with every slice inside the path of contact at pinion angle
    /// `theta_p`; returns the mesh cycle number.
    fn springs_at(&self, pinion_angle_rad: f64, scratch: &mut Scratch) -> i64 {
        let geo = self.model.geometry();
        let p_b = geo.base_pitch_m;
        let (s0, s1) = (geo.contact_start_m, geo.contact_end_m);
        let len = (s1 - s0) * (1.0 + 1e-12);
        let mut w = pinion_angle_rad * geo.pinion.base_radius_m / p_b;
        if (w - w.round()).abs() < 1e-9 {
            w = w.round();
        }
        let cycle = w.floor();
        let u = w - cycle;
        scratch.springs.clear();
        scratch.phase = u;
        for (j, slice) in self.slices.slices().iter().enumerate() {
            let base = u * p_b + slice.roll_offset_m;
            let n_lo = (-base / p_b).ceil() as i64;
            let n_hi = ((len - base) / p_b).floor() as i64;
            for n in n_lo..=n_hi {
                let rel = base + n as f64 * p_b;
                if !(0.0..=len).contains(&rel) {
                    continue;
                }
                let s = s0 + rel;
                debug_assert!(n >= self.n_min && ((n - self.n_min) as usize) < self.span);
                let gap = if self.profile_relief {
                    self.model.separation(s) + slice.lead_gap_m
                } else {
                    slice.lead_gap_m
                };
                scratch.springs.push(Spring {
                    stiffness_n_per_m: slice.width_m * self.table.at(s),
                    gap_m: gap,
                    pair: (slice.helix * self.span) as u32 + (n - self.n_min) as u32,
                    slice: j as u32,
                });
            }
        }
        cycle as i64
    }

    /// Solves the contact at pinion angle `theta_p` under normal load `load_n`; returns the
    /// tangent stiffness, the approach and how many springs (the first after solving) carry load.
    fn solve(
        &self,
        pinion_angle_rad: f64,
        load_n: f64,
        scratch: &mut Scratch,
    ) -> (f64, f64, usize, i64) {
        let cycle = self.springs_at(pinion_angle_rad, scratch);
        if !self.modified {
            let k: f64 = scratch.springs.iter().map(|s| s.stiffness_n_per_m).sum();
            let n = scratch.springs.len();
            return if k > 0.0 {
                (k, load_n / k, n, cycle)
            } else {
                (0.0, f64::NAN, 0, cycle)
            };
        }
        let (k, d, active) = share_load(&mut scratch.springs, load_n);
        (k, d, active, cycle)
    }

    /// Roll coordinate of a spring of the last evaluated position (the same operations as
    /// [`Self::springs_at`], so the same bits).
    fn roll_of(&self, spring: &Spring, scratch: &Scratch) -> f64 {
        let geo = self.model.geometry();
        let p_b = geo.base_pitch_m;
        let base = scratch.phase * p_b + self.slices.slices()[spring.slice as usize].roll_offset_m;
        let n = (spring.pair as usize % self.span) as i64 + self.n_min;
        geo.contact_start_m + (base + n as f64 * p_b)
    }

    /// The mesh at pinion angle `theta_p` (rad) under normal load `load_n` (N).
    pub fn point(&self, pinion_angle_rad: f64, load_n: f64, scratch: &mut Scratch) -> SlicedPoint {
        let (k, d, active, cycle) = self.solve(pinion_angle_rad, load_n, scratch);
        let geo = self.model.geometry();
        let (z1, z2) = (geo.pinion.teeth as i64, geo.gear.teeth as i64);
        scratch.pairs.clear();
        scratch
            .pairs
            .resize(self.span * self.slices.helices(), SlicedPair::default());
        let mut point = SlicedPoint {
            pinion_angle_rad,
            stiffness_n_per_m: k,
            loaded_te_m: d,
            helix_stiffness_n_per_m: [0.0; 2],
            loaded_roll_m: (f64::INFINITY, f64::NEG_INFINITY),
            loaded_axial_m: [(f64::INFINITY, f64::NEG_INFINITY); 2],
            pairs: Vec::new(),
        };
        let slices = self.slices.slices();
        for i in 0..scratch.springs.len() {
            let s = scratch.springs[i];
            let roll = self.roll_of(&s, scratch);
            let p = &mut scratch.pairs[s.pair as usize];
            p.slices_in_contact += 1;
            p.stiffness_n_per_m += s.stiffness_n_per_m;
            if i >= active {
                continue;
            }
            let load = s.stiffness_n_per_m * (d - s.gap_m).max(0.0);
            if load <= 0.0 {
                continue;
            }
            p.slices_loaded += 1;
            p.load_share += load / load_n;
            let slice = &slices[s.slice as usize];
            point.helix_stiffness_n_per_m[slice.helix] += s.stiffness_n_per_m;
            point.loaded_roll_m.0 = point.loaded_roll_m.0.min(roll);
            point.loaded_roll_m.1 = point.loaded_roll_m.1.max(roll);
            let a = &mut point.loaded_axial_m[slice.helix];
            a.0 = a.0.min(slice.axial_m - 0.5 * slice.width_m);
            a.1 = a.1.max(slice.axial_m + 0.5 * slice.width_m);
        }
        for (idx, p) in scratch.pairs.iter().enumerate() {
            if p.slices_in_contact == 0 {
                continue;
            }
            let helix = idx / self.span;
            let n = (idx % self.span) as i64 + self.n_min;
            let engagement = cycle - n;
            point.pairs.push(SlicedPair {
                helix,
                engagement,
                pinion_tooth: engagement.rem_euclid(z1) as u32,
                gear_tooth: engagement.rem_euclid(z2) as u32,
                ..*p
            });
        }
        point
    }

    /// The loaded slices at pinion angle `theta_p` (rad) under normal load `load_n` (N).
    pub fn slice_loads(
        &self,
        pinion_angle_rad: f64,
        load_n: f64,
        scratch: &mut Scratch,
    ) -> Vec<SliceLoad> {
        let (_, d, active, cycle) = self.solve(pinion_angle_rad, load_n, scratch);
        let slices = self.slices.slices();
        scratch.springs[..active]
            .iter()
            .filter_map(|s| {
                let roll = self.roll_of(s, scratch);
                let load = s.stiffness_n_per_m * (d - s.gap_m).max(0.0);
                if load <= 0.0 {
                    return None;
                }
                let slice = &slices[s.slice as usize];
                let n = (s.pair as usize % self.span) as i64 + self.n_min;
                Some(SliceLoad {
                    helix: slice.helix,
                    engagement: cycle - n,
                    slice: s.slice as usize,
                    axial_m: slice.axial_m,
                    width_m: slice.width_m,
                    roll_m: roll,
                    normal_load_n: load,
                    stiffness_n_per_m: s.stiffness_n_per_m,
                })
            })
            .collect()
    }

    /// Mesh stiffness over `periods` mesh periods at `positions_per_period` positions each.
    pub fn curve_over(
        &self,
        positions_per_period: usize,
        periods: usize,
        load_n: f64,
    ) -> Result<SlicedCurve, StiffnessError> {
        check_curve_request(positions_per_period, load_n)?;
        let geo = self.model.geometry();
        let period_rad = geo.base_pitch_m / geo.pinion.base_radius_m;
        let mut scratch = Scratch::default();
        let points = (0..positions_per_period * periods)
            .map(|i| {
                let theta = period_rad * i as f64 / positions_per_period as f64;
                self.point(theta, load_n, &mut scratch)
            })
            .collect();
        Ok(SlicedCurve {
            points,
            load_n,
            mesh_periods: periods,
            base_pitch_m: geo.base_pitch_m,
            tan_b: self.helical.base_helix_angle_rad.tan(),
            helices: self.slices.helices(),
        })
    }

    /// Mesh stiffness over one mesh period.
    pub fn mesh_cycle(&self, positions: usize, load_n: f64) -> Result<SlicedCurve, StiffnessError> {
        self.curve_over(positions, 1, load_n)
    }

    /// Mesh stiffness over one revolution of `member`.
    pub fn revolution(
        &self,
        member: Member,
        positions_per_period: usize,
        load_n: f64,
    ) -> Result<SlicedCurve, StiffnessError> {
        let periods = self.geometry().member(member).teeth as usize;
        self.curve_over(positions_per_period, periods, load_n)
    }
}
