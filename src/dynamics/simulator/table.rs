//! The simulator's copy of a mesh stiffness table, averaged over the angle of one step.

use super::lumped::{Friction, LumpedMesh};
use super::period::PeriodReduction;
#[cfg(doc)]
use crate::dynamics::{MeshExcitation, SimulatorConfig};
use crate::stiffness::{MeshTable, TableRow};

/// One row of the simulator's copy of a [`MeshTable`], with the interpolation steps to the
/// next row and the friction terms worked out once: one cache line.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(64))]
struct TableEntry {
    stiffness: f64,
    /// `k_(i+1) - k_i` (N/m).
    stiffness_step: f64,
    te: f64,
    /// `e_(i+1) - e_i` (m).
    te_step: f64,
    /// `(e_(i+1) - e_i) / step` (m/rad), the slope [`MeshTable::at`] gives on this segment.
    te_slope: f64,
    friction: Friction,
}

/// The simulator's copy of a [`MeshTable`] (see [`MeshExcitation::as_table`]).
///
/// It gives what [`MeshTable::at`] gives, with the friction terms of [`Friction::of`] on the
/// nearer row's contacts, up to rounding: the angle `theta_ref + phi_p` is located as the
/// reference angle's position, reduced by the exact period and found off the chain of
/// dependencies that carries the state from step to step, plus `phi_p` times the rows per
/// radian. (`MeshTable::at` divides the reduced sum by the row step instead.) The rows are the
/// table's with the first repeated at the end, so the next row never wraps.
///
/// With a positive averaging window (see [`SimulatorConfig::average_table_over_step`]) the
/// rows hold the moving averages of [`box_average`] instead, and the friction sums are
/// interpolated between rows.
#[derive(Debug, Clone)]
pub(super) struct TabulatedMesh {
    entries: Vec<TableEntry>,
    period_rad: f64,
    rows_per_rad: f64,
    last_row: usize,
    reduction: PeriodReduction,
    /// Pinion angle deviation at the last relocation, `phi_0` of [`TabulatedMesh::locate`] (rad).
    phi_offset_rad: f64,
    /// Whether the friction terms are interpolated between rows (averaged table) or taken from
    /// the nearer row (point samples, as `MeshTable::at`).
    interpolate_friction: bool,
}

impl TabulatedMesh {
    /// The copy of `table` with the friction terms of a mesh with pitch point
    /// `pitch_point_roll_m` and line of action `line_length_m`, averaged over `window_rows`
    /// rows (none below 1e-6); `None` for an empty table or one without a positive, finite
    /// period.
    pub(super) fn new(
        table: &MeshTable,
        pitch_point_roll_m: f64,
        line_length_m: f64,
        window_rows: f64,
    ) -> Option<Self> {
        let rows = table.rows();
        let reduction = PeriodReduction::new(table.period_rad())?;
        if rows.is_empty() || !(table.step_rad() > 0.0) {
            return None;
        }
        let friction = |row: &TableRow| {
            let n = row.contact_count.min(row.contacts.len());
            Friction::of(
                row.contacts[..n].iter().copied(),
                pitch_point_roll_m,
                line_length_m,
            )
        };
        let stiffness = box_average(
            &rows.iter().map(|r| r.stiffness_n_per_m).collect::<Vec<_>>(),
            window_rows,
        );
        let te = box_average(
            &rows.iter().map(|r| r.static_te_m).collect::<Vec<_>>(),
            window_rows,
        );
        let n = rows.len();
        let point_friction: Vec<Friction> = rows.iter().map(friction).collect();
        let part = |pick: fn(&Friction) -> f64| {
            box_average(
                &point_friction.iter().map(pick).collect::<Vec<_>>(),
                window_rows,
            )
        };
        let (sign, pinion_arm, gear_arm) = (
            part(|f| f.sign),
            part(|f| f.pinion_arm_m),
            part(|f| f.gear_arm_m),
        );
        let mut entries: Vec<TableEntry> = (0..n)
            .map(|i| {
                let j = (i + 1) % n;
                TableEntry {
                    stiffness: stiffness[i],
                    stiffness_step: stiffness[j] - stiffness[i],
                    te: te[i],
                    te_step: te[j] - te[i],
                    te_slope: (te[j] - te[i]) / table.step_rad(),
                    friction: Friction {
                        sign: sign[i],
                        pinion_arm_m: pinion_arm[i],
                        gear_arm_m: gear_arm[i],
                    },
                }
            })
            .collect();
        entries.push(entries[0]);
        Some(Self {
            entries,
            period_rad: table.period_rad(),
            rows_per_rad: 1.0 / table.step_rad(),
            last_row: rows.len() - 1,
            reduction,
            phi_offset_rad: 0.0,
            interpolate_friction: window_rows > 1e-6,
        })
    }

    /// Row index and fraction of the row step at pinion angle `theta_ref + phi_p`,
    /// `phi_p = phi_base - phi_slope F`.
    ///
    /// The angle is split as `(theta_ref + phi_0) + (phi_p - phi_0)` with `phi_0` the deviation
    /// at the last relocation: the first part, reduced by the period, is known before the step,
    /// and the second stays within a row or so (the deviation drifts slowly, with the speed
    /// governor's offset, and vibrates by far less than a row), so the force enters the row
    /// fraction through one multiply-add.
    #[inline(always)]
    fn locate(
        &mut self,
        reference_angle_rad: f64,
        phi_base: f64,
        phi_slope: f64,
        force: f64,
    ) -> (usize, f64) {
        let reduced = self
            .reduction
            .reduce(reference_angle_rad + self.phi_offset_rad);
        let phase = reduced * self.rows_per_rad;
        let row = (phase as usize).min(self.last_row);
        let fraction = ((phase - row as f64)
            + (phi_base - self.phi_offset_rad) * self.rows_per_rad)
            - (phi_slope * self.rows_per_rad) * force;
        // The deviation moves the angle into the next or the previous row now and then
        // (branches rather than a conversion of the sum, which would lengthen the chain every
        // step).
        if (0.0..1.0).contains(&fraction) {
            (row, fraction)
        } else if (1.0..2.0).contains(&fraction) {
            (
                if row == self.last_row { 0 } else { row + 1 },
                fraction - 1.0,
            )
        } else if (-1.0..0.0).contains(&fraction) {
            (
                if row == 0 { self.last_row } else { row - 1 },
                fraction + 1.0,
            )
        } else {
            self.locate_far(reference_angle_rad, phi_base - phi_slope * force)
        }
    }

    /// [`TabulatedMesh::locate`] when the deviation has moved by more than a row since the
    /// last relocation (or the angle is negative): relocates at the deviation `phi_p`.
    #[cold]
    fn locate_far(&mut self, reference_angle_rad: f64, phi_p_rad: f64) -> (usize, f64) {
        if phi_p_rad.is_finite() {
            self.phi_offset_rad = phi_p_rad;
        }
        let theta = (reference_angle_rad + phi_p_rad).rem_euclid(self.period_rad);
        let phase = theta * self.rows_per_rad;
        let row = (phase as usize).min(self.last_row);
        (row, phase - row as f64)
    }

    #[inline(always)]
    pub(super) fn at(
        &mut self,
        reference_angle_rad: f64,
        phi_base: f64,
        phi_slope: f64,
        force: f64,
    ) -> LumpedMesh {
        let (row, fraction) = self.locate(reference_angle_rad, phi_base, phi_slope, force);
        let (a, b) = (&self.entries[row], &self.entries[row + 1]);
        LumpedMesh {
            stiffness: a.stiffness + fraction * a.stiffness_step,
            te: a.te + fraction * a.te_step,
            te_slope: a.te_slope,
            // Contacts from the nearer row, as `MeshTable::at`; interpolated on an averaged
            // table.
            friction: if self.interpolate_friction {
                Friction {
                    sign: a.friction.sign + fraction * (b.friction.sign - a.friction.sign),
                    pinion_arm_m: a.friction.pinion_arm_m
                        + fraction * (b.friction.pinion_arm_m - a.friction.pinion_arm_m),
                    gear_arm_m: a.friction.gear_arm_m
                        + fraction * (b.friction.gear_arm_m - a.friction.gear_arm_m),
                }
            } else if fraction < 0.5 {
                a.friction
            } else {
                b.friction
            },
        }
    }
}

/// Centred moving average of width `width_rows` rows of the periodic piecewise-linear function
/// through `values` (one per row), at each row: `(S(i + w/2) - S(i - w/2)) / w` with S its
/// integral. The values unchanged for a width below 1e-6 rows.
fn box_average(values: &[f64], width_rows: f64) -> Vec<f64> {
    let n = values.len();
    if !(width_rows > 1e-6) || n == 0 {
        return values.to_vec();
    }
    let mut prefix = Vec::with_capacity(n + 1);
    prefix.push(0.0);
    for i in 0..n {
        let next = values[(i + 1) % n];
        prefix.push(prefix[i] + 0.5 * (values[i] + next));
    }
    let total = prefix[n];
    let len = n as f64;
    let integral = |u: f64| {
        let periods = (u / len).floor();
        let r = u - periods * len;
        let i = (r as usize).min(n - 1);
        let f = r - i as f64;
        let (a, b) = (values[i], values[(i + 1) % n]);
        periods * total + prefix[i] + a * f + 0.5 * (b - a) * f * f
    };
    (0..n)
        .map(|i| {
            let x = i as f64;
            (integral(x + 0.5 * width_rows) - integral(x - 0.5 * width_rows)) / width_rows
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::box_average;

    /// The periodic piecewise-linear function through `values` at row coordinate `u`.
    fn linear(values: &[f64], u: f64) -> f64 {
        let n = values.len();
        let r = u.rem_euclid(n as f64);
        let i = r.floor() as usize % n;
        let f = r - r.floor();
        values[i] + f * (values[(i + 1) % n] - values[i])
    }

    #[test]
    fn box_average_is_the_mean_over_the_window() {
        // Against a midpoint sum with 200,000 points across the window (error below 1e-9 of
        // the range for a piecewise-linear function: the kinks cost h^2 each), for windows
        // narrower than a row, across rows, across the wrap and wider than the period.
        let values = [3.0, 3.0, 1.0, -2.0, 5.0, 5.5, 0.0];
        for width in [0.3, 1.0, 2.2, 6.9, 9.5] {
            let got = box_average(&values, width);
            for (i, g) in got.iter().enumerate() {
                let m = 200_000;
                let h = width / m as f64;
                let start = i as f64 - 0.5 * width;
                let mean = (0..m)
                    .map(|k| linear(&values, start + (k as f64 + 0.5) * h))
                    .sum::<f64>()
                    / m as f64;
                assert!(
                    (g - mean).abs() < 1e-9 * 7.5,
                    "width {width} row {i}: {g} vs {mean}"
                );
            }
        }
        // A constant stays, and a width below 1e-6 rows changes nothing.
        assert!(
            box_average(&[2.5; 5], 1.7)
                .iter()
                .all(|v| (v - 2.5).abs() < 1e-15)
        );
        assert_eq!(box_average(&values, 1e-7), values.to_vec());
    }
}
