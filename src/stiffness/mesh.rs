//! Mesh stiffness over the mesh cycle or a whole revolution, with faults, relief and load.
//!
//! Position: the pinion angle `theta_p` (rad). The roll coordinate of the newest pair in
//! contact is `s_0 = s_start + u p_b` with `u = frac(theta_p r_b1 / p_b)`; pair `n` (engaged `n`
//! mesh periods earlier) is at `s_0 + n p_b` while that stays below `s_end`. Engagement number
//! `e = floor(theta_p r_b1 / p_b) - n` meshes pinion tooth `e mod z1` with gear tooth
//! `e mod z2`: tooth 0 of both gears engages at `theta_p = 0`.

use crate::geometry::{FaultKind, Member, PairGeometry};

use super::StiffnessError;
use super::slices::{SliceSet, Spring, share_load};
use super::tooth::{Quadrature, Section, ToothCompliance, ToothTable};

/// Most tooth pairs that can share the load at once (contact ratio below 4).
pub const MAX_PAIRS: usize = 4;

/// State of one tooth pair at one mesh position.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct PairState {
    /// Engagement number (pinion tooth `e mod z1` with gear tooth `e mod z2`).
    pub engagement: i64,
    /// Pinion tooth index.
    pub pinion_tooth: u32,
    /// Gear tooth index.
    pub gear_tooth: u32,
    /// Roll coordinate of the contact (m from the pinion base tangent point).
    pub roll_m: f64,
    /// Stiffness of the pair over the full face, unloaded geometry (N/m); 0 where a fault
    /// removes the contact.
    pub stiffness_n_per_m: f64,
    /// Smallest unloaded separation of the pair from relief and crowning (m).
    pub separation_m: f64,
    /// Share of the load carried by the pair (0..1).
    pub load_share: f64,
}

/// The mesh at one position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshPoint {
    /// Pinion angle (rad).
    pub pinion_angle_rad: f64,
    /// Mesh stiffness: sum of the stiffness of the springs in contact under the load (N/m).
    pub stiffness_n_per_m: f64,
    /// Approach of the teeth along the line of action under the load (m); NaN when no pair
    /// is in contact.
    pub loaded_te_m: f64,
    /// Number of valid entries in `pairs`.
    pub pair_count: usize,
    /// Pairs inside the path of contact, newest first.
    pub pairs: [PairState; MAX_PAIRS],
}

impl MeshPoint {
    /// The pairs inside the path of contact.
    pub fn pairs(&self) -> &[PairState] {
        &self.pairs[..self.pair_count]
    }

    /// Number of pairs that carry load.
    pub fn loaded_pairs(&self) -> usize {
        self.pairs().iter().filter(|p| p.load_share > 0.0).count()
    }
}

/// Statistics of a stiffness curve.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MeshSummary {
    /// Mean mesh stiffness (N/m).
    pub mean_n_per_m: f64,
    /// Standard deviation (population) of the mesh stiffness (N/m).
    pub std_n_per_m: f64,
    /// Smallest mesh stiffness (N/m).
    pub min_n_per_m: f64,
    /// Largest mesh stiffness (N/m).
    pub max_n_per_m: f64,
    /// Fraction of positions where exactly one pair carries load.
    pub single_pair_fraction: f64,
    /// Fraction of positions where no pair carries load (a fault removed the contact).
    pub contact_loss_fraction: f64,
    /// Mean loaded transmission error over positions with contact (m).
    pub mean_loaded_te_m: f64,
    /// Peak-to-peak loaded transmission error over positions with contact (m).
    pub ppv_loaded_te_m: f64,
}

/// A stiffness curve: one [`MeshPoint`] per position, equally spaced in pinion angle.
#[derive(Debug, Clone)]
pub struct MeshCurve {
    /// Positions.
    pub points: Vec<MeshPoint>,
    /// Load along the line of action (N).
    pub load_n: f64,
    /// Mesh periods covered.
    pub mesh_periods: usize,
}

impl MeshCurve {
    /// Summary statistics (uniform weights: positions are equally spaced).
    pub fn summary(&self) -> MeshSummary {
        let n = self.points.len() as f64;
        let mean = self.points.iter().map(|p| p.stiffness_n_per_m).sum::<f64>() / n;
        let var = self
            .points
            .iter()
            .map(|p| (p.stiffness_n_per_m - mean).powi(2))
            .sum::<f64>()
            / n;
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut single, mut lost) = (0usize, 0usize);
        let (mut te_sum, mut te_n, mut te_lo, mut te_hi) =
            (0.0, 0usize, f64::INFINITY, f64::NEG_INFINITY);
        for p in &self.points {
            lo = lo.min(p.stiffness_n_per_m);
            hi = hi.max(p.stiffness_n_per_m);
            match p.loaded_pairs() {
                0 => lost += 1,
                1 => single += 1,
                _ => {}
            }
            if p.loaded_te_m.is_finite() {
                te_sum += p.loaded_te_m;
                te_n += 1;
                te_lo = te_lo.min(p.loaded_te_m);
                te_hi = te_hi.max(p.loaded_te_m);
            }
        }
        MeshSummary {
            mean_n_per_m: mean,
            std_n_per_m: var.sqrt(),
            min_n_per_m: lo,
            max_n_per_m: hi,
            single_pair_fraction: single as f64 / n,
            contact_loss_fraction: lost as f64 / n,
            mean_loaded_te_m: if te_n > 0 {
                te_sum / te_n as f64
            } else {
                f64::NAN
            },
            ppv_loaded_te_m: if te_n > 0 { te_hi - te_lo } else { f64::NAN },
        }
    }
}

#[derive(Debug, Clone, Copy)]
struct ToothFaults {
    table: usize,
    missing: bool,
    max_contact_radius_m: f64,
    spall: Option<(f64, f64, f64)>,
}

/// Single-pair stiffness along the path of contact with its parts.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SinglePair {
    /// Roll coordinate (m).
    pub roll_m: f64,
    /// Pair stiffness (N/m).
    pub stiffness_n_per_m: f64,
    /// Hertzian compliance (m/N).
    pub hertz_m_per_n: f64,
    /// Pinion tooth compliance terms (m/N).
    pub pinion: ToothCompliance,
    /// Gear tooth compliance terms (m/N).
    pub gear: ToothCompliance,
}

/// The mesh stiffness model of one gear pair: tooth tables built once, evaluated per position.
#[derive(Debug, Clone)]
pub struct MeshModel {
    geometry: PairGeometry,
    tables: [Vec<ToothTable>; 2],
    teeth: [Vec<ToothFaults>; 2],
    hertz_per_width_n_per_m2: f64,
    slices: SliceSet,
    has_modifications: bool,
}

fn idx(member: Member) -> usize {
    match member {
        Member::Pinion => 0,
        Member::Gear => 1,
    }
}

impl MeshModel {
    /// Builds the model for a validated pair geometry.
    pub fn new(geometry: PairGeometry, quadrature: Quadrature) -> MeshModel {
        let spec = &geometry.spec;
        let mut tables: [Vec<ToothTable>; 2] = [Vec::new(), Vec::new()];
        let mut teeth: [Vec<ToothFaults>; 2] = [Vec::new(), Vec::new()];
        for member in [Member::Pinion, Member::Gear] {
            let g = geometry.member(member);
            let table = |section| {
                ToothTable::new(
                    &g.profile,
                    g.material.youngs_modulus_pa,
                    g.material.shear_modulus_pa(),
                    g.bore_radius_m,
                    section,
                    quadrature,
                )
            };
            let i = idx(member);
            tables[i].push(table(Section::Healthy));
            teeth[i] = vec![
                ToothFaults {
                    table: 0,
                    missing: false,
                    max_contact_radius_m: f64::INFINITY,
                    spall: None,
                };
                g.teeth as usize
            ];
            for fault in spec.faults.iter().filter(|f| f.member == member) {
                let t = &mut teeth[i][fault.tooth as usize];
                match fault.kind {
                    FaultKind::RootCrack { depth_m, angle_rad } => {
                        let (_, h_root) = g.profile.crack_start_point();
                        tables[i].push(table(Section::Cracked {
                            tip_half_thickness_m: h_root - depth_m * angle_rad.sin(),
                        }));
                        t.table = tables[i].len() - 1;
                    }
                    FaultKind::Spall {
                        width_m,
                        length_m,
                        centre_radius_m,
                    } => {
                        let r_b = g.base_radius_m;
                        let centre = centre_radius_m.unwrap_or(g.pitch_radius_m);
                        // Involute arc length from the base circle: sigma = roll^2 / (2 r_b).
                        let sigma = (centre * centre - r_b * r_b) / (2.0 * r_b);
                        t.spall = Some((sigma, length_m, width_m));
                    }
                    FaultKind::BrokenTooth { lost_height_m } => {
                        t.max_contact_radius_m = g.tip_radius_m - lost_height_m;
                    }
                    FaultKind::MissingTooth => t.missing = true,
                }
            }
        }
        let (mp, mg) = (geometry.pinion.material, geometry.gear.material);
        let hertz = std::f64::consts::PI
            / (2.0
                * ((1.0 - mp.poisson_ratio.powi(2)) / mp.youngs_modulus_pa
                    + (1.0 - mg.poisson_ratio.powi(2)) / mg.youngs_modulus_pa));
        let leads = spec.pinion.lead.is_some() || spec.gear.lead.is_some();
        let has_modifications = leads
            || [&spec.pinion, &spec.gear]
                .iter()
                .any(|g| g.tip_relief.is_some() || g.root_relief.is_some());
        let slices = SliceSet::spur(spec.face_width_m, [spec.pinion.lead, spec.gear.lead]);
        MeshModel {
            geometry,
            tables,
            teeth,
            hertz_per_width_n_per_m2: hertz,
            slices,
            has_modifications,
        }
    }

    /// The pair geometry.
    pub fn geometry(&self) -> &PairGeometry {
        &self.geometry
    }

    /// True if relief or crowning make the mesh stiffness load dependent.
    pub fn is_load_dependent(&self) -> bool {
        self.has_modifications
    }

    /// Load along the line of action (N) for a pinion torque (N m).
    pub fn load_from_torque(&self, pinion_torque_nm: f64) -> f64 {
        pinion_torque_nm / self.geometry.pinion.base_radius_m
    }

    /// Stiffness and compliance parts of one healthy tooth pair at roll `s` (m).
    pub fn single_pair(&self, roll_m: f64) -> SinglePair {
        let geo = &self.geometry;
        let l = geo.spec.face_width_m;
        let cp = self.tables[0][0].compliance(geo.contact_radius(Member::Pinion, roll_m));
        let cg = self.tables[1][0].compliance(geo.contact_radius(Member::Gear, roll_m));
        let hertz = 1.0 / (self.hertz_per_width_n_per_m2 * l);
        let scale = |c: ToothCompliance| ToothCompliance {
            bending: c.bending / l,
            shear: c.shear / l,
            axial: c.axial / l,
            foundation: c.foundation / l,
        };
        let (p, g) = (scale(cp), scale(cg));
        SinglePair {
            roll_m,
            stiffness_n_per_m: 1.0 / (hertz + p.total() + g.total()),
            hertz_m_per_n: hertz,
            pinion: p,
            gear: g,
        }
    }

    /// Tooth compliance of both healthy teeth at roll `s`, times face width (m^2/N): the sum
    /// of bending, shear, compression and fillet-foundation terms, in the transverse plane.
    pub(crate) fn tooth_compliance_per_width(&self, roll_m: f64) -> f64 {
        let geo = &self.geometry;
        let cp = self.tables[0][0].compliance(geo.contact_radius(Member::Pinion, roll_m));
        let cg = self.tables[1][0].compliance(geo.contact_radius(Member::Gear, roll_m));
        cp.total() + cg.total()
    }

    /// Hertzian contact stiffness per unit contact-line length (N/m^2).
    pub(crate) fn hertz_per_width_n_per_m2(&self) -> f64 {
        self.hertz_per_width_n_per_m2
    }

    /// True if either gear has tip or root relief.
    pub(crate) fn has_profile_relief(&self) -> bool {
        let spec = &self.geometry.spec;
        [&spec.pinion, &spec.gear]
            .iter()
            .any(|g| g.tip_relief.is_some() || g.root_relief.is_some())
    }

    /// Single-pair stiffness at `n` equally spaced roll positions over the path of contact.
    pub fn single_pair_curve(&self, n: usize) -> Vec<SinglePair> {
        let (a, b) = (self.geometry.contact_start_m, self.geometry.contact_end_m);
        (0..n)
            .map(|i| self.single_pair(a + (b - a) * i as f64 / (n - 1).max(1) as f64))
            .collect()
    }

    fn pair_stiffness(&self, roll_m: f64, pinion_tooth: u32, gear_tooth: u32) -> f64 {
        let geo = &self.geometry;
        let l = geo.spec.face_width_m;
        let mut hertz_width = l;
        let mut tooth_compliance = 0.0;
        for (member, tooth) in [(Member::Pinion, pinion_tooth), (Member::Gear, gear_tooth)] {
            let i = idx(member);
            let f = self.teeth[i][tooth as usize];
            let radius = geo.contact_radius(member, roll_m);
            if f.missing || radius > f.max_contact_radius_m {
                return 0.0;
            }
            if let Some((sigma_c, length, width)) = f.spall {
                let roll = geo.member_roll(member, roll_m);
                let sigma = roll * roll / (2.0 * geo.member(member).base_radius_m);
                if (sigma - sigma_c).abs() <= 0.5 * length {
                    hertz_width -= width;
                }
            }
            tooth_compliance += self.tables[i][f.table].compliance(radius).total() / l;
        }
        if hertz_width <= 0.0 {
            return 0.0;
        }
        1.0 / (1.0 / (self.hertz_per_width_n_per_m2 * hertz_width) + tooth_compliance)
    }

    /// Unloaded separation of a healthy pair at roll `s` from the tip and root relief of both
    /// gears (m).
    pub(crate) fn separation(&self, roll_m: f64) -> f64 {
        let geo = &self.geometry;
        let spec = &geo.spec;
        let (a, b) = (geo.contact_start_m, geo.contact_end_m);
        let mut gap = 0.0;
        if let Some(r) = spec.pinion.tip_relief {
            gap += r.deviation(roll_m - (b - r.length_m));
        }
        if let Some(r) = spec.pinion.root_relief {
            gap += r.deviation(a + r.length_m - roll_m);
        }
        if let Some(r) = spec.gear.tip_relief {
            gap += r.deviation(a + r.length_m - roll_m);
        }
        if let Some(r) = spec.gear.root_relief {
            gap += r.deviation(roll_m - (b - r.length_m));
        }
        gap
    }

    /// The mesh at pinion angle `theta_p` (rad) under load `load_n` along the line of action.
    pub fn point(&self, pinion_angle_rad: f64, load_n: f64) -> MeshPoint {
        let geo = &self.geometry;
        let p_b = geo.base_pitch_m;
        let mut w = pinion_angle_rad * geo.pinion.base_radius_m / p_b;
        // A position on a mesh-period boundary (up to rounding) starts the new period, so
        // that a curve sampled at whole periods repeats exactly.
        if (w - w.round()).abs() < 1e-9 {
            w = w.round();
        }
        let cycle = w.floor();
        let u = w - cycle;
        let (z1, z2) = (geo.pinion.teeth as i64, geo.gear.teeth as i64);
        let mut pairs = [PairState::default(); MAX_PAIRS];
        let mut count = 0;
        for n in 0..MAX_PAIRS {
            let roll = geo.contact_start_m + (u + n as f64) * p_b;
            if roll > geo.contact_end_m * (1.0 + 1e-12) {
                break;
            }
            let engagement = cycle as i64 - n as i64;
            let (pt, gt) = (
                engagement.rem_euclid(z1) as u32,
                engagement.rem_euclid(z2) as u32,
            );
            pairs[count] = PairState {
                engagement,
                pinion_tooth: pt,
                gear_tooth: gt,
                roll_m: roll,
                stiffness_n_per_m: self.pair_stiffness(roll, pt, gt),
                separation_m: if self.has_modifications {
                    self.separation(roll)
                } else {
                    0.0
                },
                load_share: 0.0,
            };
            count += 1;
        }
        let (stiffness, te) = self.share_pairs(&mut pairs[..count], load_n);
        MeshPoint {
            pinion_angle_rad,
            stiffness_n_per_m: stiffness,
            loaded_te_m: te,
            pair_count: count,
            pairs,
        }
    }

    /// Solves `sum k_ij max(d - Delta_ij, 0) = F` and fills the load shares; returns the
    /// tangent stiffness and the approach `d`.
    fn share_pairs(&self, pairs: &mut [PairState], load_n: f64) -> (f64, f64) {
        if !self.has_modifications {
            let k: f64 = pairs.iter().map(|p| p.stiffness_n_per_m).sum();
            if k <= 0.0 {
                return (0.0, f64::NAN);
            }
            for p in pairs.iter_mut() {
                p.load_share = p.stiffness_n_per_m / k;
            }
            return (k, load_n / k);
        }
        // One spring per pair and face slice.
        let n_slices = self.slices.len();
        let mut springs: Vec<Spring> = Vec::with_capacity(pairs.len() * n_slices);
        let lead_min = self.slices.min_lead_gap_m();
        for (i, p) in pairs.iter_mut().enumerate() {
            if p.stiffness_n_per_m <= 0.0 {
                continue;
            }
            for (j, slice) in self.slices.slices().iter().enumerate() {
                springs.push(Spring {
                    stiffness_n_per_m: p.stiffness_n_per_m / n_slices as f64,
                    gap_m: p.separation_m + slice.lead_gap_m,
                    pair: i as u32,
                    slice: j as u32,
                });
            }
            p.separation_m += lead_min;
        }
        let (k_sum, d, active) = share_load(&mut springs, load_n);
        if active == 0 {
            return (0.0, f64::NAN);
        }
        for s in &springs[..active] {
            pairs[s.pair as usize].load_share +=
                s.stiffness_n_per_m * (d - s.gap_m).max(0.0) / load_n;
        }
        (k_sum, d)
    }

    /// Mesh stiffness over one mesh period at `positions` equally spaced pinion angles, teeth
    /// of engagement 0 onward (faults on other teeth do not show: use [`Self::revolution`]).
    pub fn mesh_cycle(&self, positions: usize, load_n: f64) -> Result<MeshCurve, StiffnessError> {
        self.curve_over(positions, 1, load_n)
    }

    /// Mesh stiffness over one revolution of `member` at `positions_per_period` positions per
    /// mesh period, starting where tooth 0 of both gears engages.
    pub fn revolution(
        &self,
        member: Member,
        positions_per_period: usize,
        load_n: f64,
    ) -> Result<MeshCurve, StiffnessError> {
        let periods = self.geometry.member(member).teeth as usize;
        self.curve_over(positions_per_period, periods, load_n)
    }

    /// Mesh stiffness over `periods` mesh periods from engagement 0.
    pub fn curve_over(
        &self,
        positions_per_period: usize,
        periods: usize,
        load_n: f64,
    ) -> Result<MeshCurve, StiffnessError> {
        check_curve_request(positions_per_period, load_n)?;
        let geo = &self.geometry;
        let period_rad = geo.base_pitch_m / geo.pinion.base_radius_m;
        let total = positions_per_period * periods;
        let points = (0..total)
            .map(|i| {
                let theta = period_rad * i as f64 / positions_per_period as f64;
                self.point(theta, load_n)
            })
            .collect();
        Ok(MeshCurve {
            points,
            load_n,
            mesh_periods: periods,
        })
    }
}

/// The checks every stiffness curve makes on its request: 2..=1,000,000 positions per mesh
/// period and a positive, finite load (N).
pub(crate) fn check_curve_request(
    positions_per_period: usize,
    load_n: f64,
) -> Result<(), StiffnessError> {
    if !(2..=1_000_000).contains(&positions_per_period) {
        return Err(StiffnessError::OutOfRange {
            name: "positions",
            value: positions_per_period as f64,
            expected: "expected 2..1000000 positions per mesh period".into(),
        });
    }
    if !(load_n > 0.0 && load_n.is_finite()) {
        return Err(StiffnessError::OutOfRange {
            name: "load_n",
            value: load_n,
            expected: "expected a positive load (give a positive --torque-nm)".into(),
        });
    }
    Ok(())
}
