//! A mesh table per helix of a helical or herringbone pair, for the train dynamics to look up
//! with a mesh phase.
//!
//! The sliced mesh ([`SlicedMesh`]) is solved at `positions` equally spaced positions of one
//! mesh period under one normal load: both helices share one rigid approach `d` (the gear
//! bodies are common), and each helix `h` carries the load `F_h` on its loaded slices with the
//! tangent stiffness `k_h`. The table keeps per helix and position:
//!
//! * `k_h` (N/m, normal to the flank, as [`SlicedMesh`] reports it);
//! * the load `F_h` (N) and the static transmission error `e_h = d - F_h / k_h` (m, normal), so
//!   that about the tabulated state the helix's force is `F_h = k_h (d - e_h)`; zero without
//!   relief or lead modification, where every slice of the path carries load at any approach;
//! * its loaded tooth pairs (up to [`HELIX_TABLE_CONTACTS`]): engagement number, share of the
//!   helix's load and the load-weighted roll coordinate of the pair's loaded slices.
//!
//! The phase is the fraction of a mesh period: pinion angle `theta_p` gives
//! `u = theta_p r_b1 / p_bt mod 1`, the convention of [`SlicedMesh::point`] (phase 0 is the
//! reference section's contact start). Row `i` sits at phase `i / positions`; [`HelixTable::at`]
//! interpolates linearly between rows (stiffness, load, static TE) and takes the contacts of
//! the nearer row (they jump when a pair enters or leaves). The stagger of a herringbone is in
//! the second helix's rows already (its roll offsets carry it): look both helices up at the same
//! phase.

use super::StiffnessError;
use super::sliced::{Scratch, SlicedMesh};

/// Most loaded pairs stored per helix and position (a helix of contact ratio `e_a + e_b` has
/// at most `ceil(e_a + e_b)` pairs in contact; seed 001's 3.9 needs 4).
pub const HELIX_TABLE_CONTACTS: usize = 6;

/// A loaded tooth pair of one helix at one position.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct HelixContact {
    /// Engagement number (pinion tooth `e mod z1` with gear tooth `e mod z2`).
    pub engagement: i64,
    /// Share of the helix's load (0..1).
    pub load_share: f64,
    /// Load-weighted roll coordinate of its loaded slices (m).
    pub roll_m: f64,
}

/// One helix at one phase.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct HelixRow {
    /// Tangent stiffness of the helix's loaded slices (N/m, normal).
    pub stiffness_n_per_m: f64,
    /// Normal load the helix carries (N).
    pub load_n: f64,
    /// Static transmission error `d - F_h / k_h` (m, normal).
    pub static_te_m: f64,
    /// Loaded pairs, by engagement number.
    pub contacts: [HelixContact; HELIX_TABLE_CONTACTS],
    /// Number of valid contacts.
    pub contact_count: usize,
}

/// The mesh of each helix over one mesh period, tabulated against the mesh phase.
#[derive(Debug, Clone)]
pub struct HelixTable {
    /// `rows[h][i]`: helix `h` at phase `i / positions`.
    rows: Vec<Vec<HelixRow>>,
    load_n: f64,
    period_rad: f64,
}

impl HelixTable {
    /// Tabulates `mesh` at `positions` phases of one mesh period under the normal load `load_n`.
    pub fn new(
        mesh: &SlicedMesh,
        positions: usize,
        load_n: f64,
    ) -> Result<HelixTable, StiffnessError> {
        let curve = mesh.mesh_cycle(positions, load_n)?;
        let helices = mesh.slices().helices();
        let mut rows = vec![Vec::with_capacity(positions); helices];
        let mut scratch = Scratch::default();
        for point in &curve.points {
            let loads = mesh.slice_loads(point.pinion_angle_rad, load_n, &mut scratch);
            for (h, helix_rows) in rows.iter_mut().enumerate() {
                let mut row = HelixRow {
                    stiffness_n_per_m: point.helix_stiffness_n_per_m[h],
                    ..HelixRow::default()
                };
                // (engagement, load, load x roll) of each loaded pair of this helix.
                let mut pairs: Vec<(i64, f64, f64)> = Vec::new();
                for l in loads.iter().filter(|l| l.helix == h) {
                    row.load_n += l.normal_load_n;
                    match pairs.iter_mut().find(|p| p.0 == l.engagement) {
                        Some(p) => {
                            p.1 += l.normal_load_n;
                            p.2 += l.normal_load_n * l.roll_m;
                        }
                        None => {
                            pairs.push((l.engagement, l.normal_load_n, l.normal_load_n * l.roll_m))
                        }
                    }
                }
                pairs.sort_by_key(|p| p.0);
                for (slot, &(engagement, load, moment)) in row.contacts.iter_mut().zip(pairs.iter())
                {
                    *slot = HelixContact {
                        engagement,
                        load_share: load / row.load_n,
                        roll_m: moment / load,
                    };
                }
                row.contact_count = pairs.len().min(HELIX_TABLE_CONTACTS);
                row.static_te_m = if mesh.is_load_dependent() && row.stiffness_n_per_m > 0.0 {
                    point.loaded_te_m - row.load_n / row.stiffness_n_per_m
                } else {
                    0.0
                };
                helix_rows.push(row);
            }
        }
        let geo = mesh.geometry();
        Ok(HelixTable {
            rows,
            load_n,
            period_rad: geo.base_pitch_m / geo.pinion.base_radius_m,
        })
    }

    /// Number of helices (1, or 2 for a herringbone).
    pub fn helices(&self) -> usize {
        self.rows.len()
    }

    /// Positions per mesh period.
    pub fn positions(&self) -> usize {
        self.rows[0].len()
    }

    /// The normal load the table was solved at (N).
    pub fn load_n(&self) -> f64 {
        self.load_n
    }

    /// One mesh period as a pinion angle (rad).
    pub fn period_rad(&self) -> f64 {
        self.period_rad
    }

    /// The rows of helix `h`, row `i` at phase `i / positions`.
    pub fn rows(&self, helix: usize) -> &[HelixRow] {
        &self.rows[helix]
    }

    /// Mean stiffness of helix `h` over the mesh period (N/m, normal).
    pub fn mean_n_per_m(&self, helix: usize) -> f64 {
        let r = &self.rows[helix];
        r.iter().map(|x| x.stiffness_n_per_m).sum::<f64>() / r.len() as f64
    }

    /// Mesh phase (fraction of a mesh period, `0..1`) of pinion angle `theta_p` (rad).
    pub fn phase_of(&self, pinion_angle_rad: f64) -> f64 {
        (pinion_angle_rad / self.period_rad).rem_euclid(1.0)
    }

    /// Helix `h` at mesh phase `u` (any real: it wraps with the period), linear between rows.
    pub fn at(&self, helix: usize, phase: f64) -> HelixRow {
        let r = &self.rows[helix];
        let n = r.len();
        let x = phase.rem_euclid(1.0) * n as f64;
        let i = (x as usize).min(n - 1);
        let f = x - i as f64;
        let (a, b) = (&r[i], &r[(i + 1) % n]);
        let mut row = if f < 0.5 { *a } else { *b };
        let lerp = |p: f64, q: f64| p + f * (q - p);
        row.stiffness_n_per_m = lerp(a.stiffness_n_per_m, b.stiffness_n_per_m);
        row.load_n = lerp(a.load_n, b.load_n);
        row.static_te_m = lerp(a.static_te_m, b.static_te_m);
        row
    }
}
