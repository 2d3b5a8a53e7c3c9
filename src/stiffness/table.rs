//! A precomputed mesh-stiffness table for time-domain simulation: stiffness, static
//! transmission error and contact positions tabulated over the shortest angle after which the
//! mesh repeats, looked up by pinion angle with linear interpolation.
//!
//! Period: one mesh period for a healthy pair; one pinion (gear) revolution when only the
//! pinion (gear) carries faults; the hunting period `lcm(z1, z2)` mesh periods when both do.
//!
//! Static transmission error: with relief or crowning the mesh force is
//! `F = k_t (d - e)` about the loaded state, where `k_t` is the tangent stiffness and `d` the
//! loaded approach at the table's load; so `e = d - F / k_t`. Without modifications `e = 0`.

use crate::geometry::Member;

use super::StiffnessError;
use super::mesh::MeshModel;

/// Most contacts stored per position.
pub const TABLE_CONTACTS: usize = 3;

/// One row of the table.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TableRow {
    /// Mesh stiffness (N/m).
    pub stiffness_n_per_m: f64,
    /// Static transmission error along the line of action (m).
    pub static_te_m: f64,
    /// Its slope with pinion angle (m/rad), from the interpolation segment.
    pub static_te_slope_m_per_rad: f64,
    /// Roll coordinate (m) and load share of the loaded pairs, newest first.
    pub contacts: [(f64, f64); TABLE_CONTACTS],
    /// Number of valid contacts.
    pub contact_count: usize,
}

/// Mesh stiffness tabulated over its period of repetition.
#[derive(Debug, Clone)]
pub struct MeshTable {
    rows: Vec<TableRow>,
    period_rad: f64,
    step_rad: f64,
    mean_n_per_m: f64,
    max_n_per_m: f64,
    pinion_teeth: u32,
    pitch_point_m: f64,
}

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 { a } else { gcd(b, a % b) }
}

impl MeshTable {
    /// Tabulates `model` at `positions_per_period` positions per mesh period under `load_n`.
    pub fn new(
        model: &MeshModel,
        positions_per_period: usize,
        load_n: f64,
    ) -> Result<MeshTable, StiffnessError> {
        let geo = model.geometry();
        let (z1, z2) = (geo.pinion.teeth as u64, geo.gear.teeth as u64);
        let faulty = |m: Member| geo.spec.faults.iter().any(|f| f.member == m);
        let periods = match (faulty(Member::Pinion), faulty(Member::Gear)) {
            (false, false) => 1,
            (true, false) => z1,
            (false, true) => z2,
            (true, true) => z1 / gcd(z1, z2) * z2,
        } as usize;
        let curve = model.curve_over(positions_per_period, periods, load_n)?;
        let rows: Vec<TableRow> = curve
            .points
            .iter()
            .map(|p| {
                let mut row = TableRow {
                    stiffness_n_per_m: p.stiffness_n_per_m,
                    static_te_m: if model.is_load_dependent() && p.stiffness_n_per_m > 0.0 {
                        p.loaded_te_m - load_n / p.stiffness_n_per_m
                    } else {
                        0.0
                    },
                    ..TableRow::default()
                };
                for s in p.pairs().iter().filter(|s| s.load_share > 0.0) {
                    if row.contact_count < TABLE_CONTACTS {
                        row.contacts[row.contact_count] = (s.roll_m, s.load_share);
                        row.contact_count += 1;
                    }
                }
                row
            })
            .collect();
        let n = rows.len() as f64;
        let mean = rows.iter().map(|r| r.stiffness_n_per_m).sum::<f64>() / n;
        let max = rows.iter().map(|r| r.stiffness_n_per_m).fold(0.0, f64::max);
        let period_rad = geo.base_pitch_m / geo.pinion.base_radius_m * periods as f64;
        Ok(MeshTable {
            step_rad: period_rad / rows.len() as f64,
            rows,
            period_rad,
            mean_n_per_m: mean,
            max_n_per_m: max,
            pinion_teeth: geo.pinion.teeth,
            pitch_point_m: geo.pitch_point_m,
        })
    }

    /// Linear interpolation of the table at pinion angle `theta_p` (rad, unwrapped).
    pub fn at(&self, pinion_angle_rad: f64) -> TableRow {
        // The simulator reduces its angle to [0, period) already; `rem_euclid` returns such an
        // angle unchanged, so skipping it there gives the same bits.
        let reduced = if (0.0..self.period_rad).contains(&pinion_angle_rad) {
            pinion_angle_rad
        } else {
            pinion_angle_rad.rem_euclid(self.period_rad)
        };
        let phase = reduced / self.step_rad;
        // `phase >= 0`, so truncation is the floor.
        let i = (phase as usize).min(self.rows.len() - 1);
        let f = phase - i as f64;
        let (a, b) = (&self.rows[i], &self.rows[(i + 1) % self.rows.len()]);
        // Contacts are taken from the nearer row (they jump when a pair enters or leaves).
        let mut row = if f < 0.5 { *a } else { *b };
        row.stiffness_n_per_m =
            a.stiffness_n_per_m + f * (b.stiffness_n_per_m - a.stiffness_n_per_m);
        row.static_te_m = a.static_te_m + f * (b.static_te_m - a.static_te_m);
        row.static_te_slope_m_per_rad = (b.static_te_m - a.static_te_m) / self.step_rad;
        row
    }

    /// Mean stiffness over the table (N/m).
    pub fn mean_n_per_m(&self) -> f64 {
        self.mean_n_per_m
    }

    /// Largest stiffness in the table (N/m).
    pub fn max_n_per_m(&self) -> f64 {
        self.max_n_per_m
    }

    /// Angle after which the table repeats (rad of the pinion).
    pub fn period_rad(&self) -> f64 {
        self.period_rad
    }

    /// Angle between rows (rad of the pinion): row `i` sits at `i * step_rad`.
    pub fn step_rad(&self) -> f64 {
        self.step_rad
    }

    /// The rows, one per `step_rad` from angle 0; after the last the table starts again.
    pub fn rows(&self) -> &[TableRow] {
        &self.rows
    }

    /// Pinion tooth count.
    pub fn pinion_teeth(&self) -> u32 {
        self.pinion_teeth
    }

    /// Roll coordinate of the pitch point (m), where friction changes sign.
    pub fn pitch_point_m(&self) -> f64 {
        self.pitch_point_m
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// True if the table is empty (never for a built table).
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }
}
