//! The streaming time integrator: Newmark (gamma 1/2, beta 1/12 by default) with sub-steps.

use super::DynamicsError;
use super::excitation::{MeshExcitation, MeshState};
use super::model::{DOF, SpurPairModel};
use crate::stiffness::{MeshTable, TableRow};
use crate::units::{hz_from_rad_per_s, rad_per_s_from_hz};

/// The rigid-body reference motion and the load at one instant, supplied by an operating
/// profile (`crate::signal::OperatingProfile` implements [`Drive`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveState {
    /// Reference pinion angle theta_ref (rad, unwrapped).
    pub pinion_angle_rad: f64,
    /// Reference pinion speed (rad/s).
    pub pinion_speed_rad_per_s: f64,
    /// Reference pinion angular acceleration (rad/s^2).
    pub pinion_accel_rad_per_s2: f64,
    /// Load torque T_g on the gear, resisting its rotation (N m).
    pub load_torque_nm: f64,
}

/// The operating point as a function of time.
pub trait Drive {
    /// Reference motion and load at `time_s` (s from the start of the run).
    fn at(&self, time_s: f64) -> DriveState;
    /// Largest reference pinion speed over the run (rad/s), for the step bound.
    fn max_pinion_speed_rad_per_s(&self) -> f64;
}

impl<T: Drive + ?Sized> Drive for &T {
    fn at(&self, time_s: f64) -> DriveState {
        (**self).at(time_s)
    }
    fn max_pinion_speed_rad_per_s(&self) -> f64 {
        (**self).max_pinion_speed_rad_per_s()
    }
}

/// Settings of the integrator and of the speed governor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulatorConfig {
    /// Output sample rate f_s (Hz).
    pub sample_rate_hz: f64,
    /// Newmark beta, with gamma 1/2 (dimensionless, in (0, 1/2]). 1/12 (Fox-Goodwin, the
    /// default) is fourth-order accurate in the period of an undamped mode and stable for
    /// `omega h < sqrt(6)`; 1/4 (average acceleration) is unconditionally stable and its period
    /// error is second order. The cost of a step does not depend on beta.
    pub newmark_beta: f64,
    /// Largest relative period error of the Newmark scheme on the highest natural frequency
    /// (dimensionless): the step is the largest output-period fraction for which
    /// [`newmark_period_error`] is within it.
    pub max_period_error: f64,
    /// Fewest integration steps per mesh period at the top speed (the stiffness changes
    /// abruptly at the start and end of double contact, and a step samples it once).
    pub min_steps_per_mesh_period: f64,
    /// Bandwidth f_c of the speed governor on the pinion (Hz); 0 turns it off (free rotation,
    /// used for free-response checks).
    pub governor_bandwidth_hz: f64,
    /// Damping ratio zeta_c of the governor loop.
    pub governor_damping_ratio: f64,
    /// Forces the number of sub-steps per output sample instead of the rule above (for
    /// convergence studies).
    pub substeps_override: Option<u32>,
    /// For a tabulated mesh ([`MeshExcitation::as_table`]): replace the stiffness, the static
    /// TE and the friction sums by their centred moving average over the pinion angle one step
    /// covers at the top speed, and interpolate the friction sums between rows (on by default;
    /// off, the table is point-sampled as [`MeshTable::at`] gives it, friction from the nearer
    /// row).
    ///
    /// Why: the integrator samples the mesh once per step, and the stiffness jumps at the
    /// start and end of double contact and the friction reversal at the pitch point carry mesh
    /// harmonics far above half the step rate, which fold onto frequencies that are not mesh
    /// harmonics. The average over one step is a box filter with zeros at the multiples of the
    /// step rate, where the folds that land near the mesh harmonics come from. Measured at one
    /// step per sample (50 kHz) on `datasets/scenarios/seed000-healthy-1523rpm.toml` and
    /// `-1480rpm.toml` (`gearcm simulate [--point-sampled-table]`, then `gearcm features`;
    /// median of four 1 s windows):
    /// - 1523 rpm: residual energy ratio 0.040 point-sampled, 0.014 averaged (0.013 for
    ///   average acceleration at two steps per sample);
    /// - 1480 rpm, the demo's healthy operating point: energy ratio 0.071 against 0.0062, and
    ///   the third-harmonic sideband ratio `ser_h3` 0.054 against 0.0075 (0.010 for average
    ///   acceleration at two steps).
    ///
    /// It also converges faster: the DTE standard deviation at one step per sample is within
    /// 0.2 % of its value at 16 sub-steps (0.6 % point-sampled). The average vanishes with the
    /// step. A speed ramp is averaged over its top speed's step, a little wider than the step
    /// at lower speeds.
    pub average_table_over_step: bool,
}

impl SimulatorConfig {
    /// Defaults at sample rate `sample_rate_hz`: Fox-Goodwin (beta 1/12), period error 1 % on
    /// the highest mode, 50 steps per mesh period, governor at 5 Hz with damping ratio 1.
    ///
    /// For the seed 000 pair at 50 kHz this gives one step per sample: the highest modes (the
    /// pinion bearing modes, 9 to 10 kHz, `omega h` up to 1.26) run 0.6 % short and the mesh
    /// mode (4.3 kHz) 0.02 %. Average acceleration (beta 1/4) needs four steps per sample for
    /// the same 1 %.
    pub fn new(sample_rate_hz: f64) -> Self {
        Self {
            sample_rate_hz,
            newmark_beta: FOX_GOODWIN_BETA,
            max_period_error: 0.01,
            min_steps_per_mesh_period: 50.0,
            governor_bandwidth_hz: 5.0,
            governor_damping_ratio: 1.0,
            substeps_override: None,
            average_table_over_step: true,
        }
    }
}

/// Newmark beta of the Fox-Goodwin scheme, the default of [`SimulatorConfig`].
pub const FOX_GOODWIN_BETA: f64 = 1.0 / 12.0;

/// Largest `omega h` the step rule accepts for a conditionally stable beta (< 1/4), as a
/// fraction of the stability limit `1 / sqrt(1/4 - beta)`: room for the parametric excitation
/// of the time-varying stiffness.
const STABILITY_MARGIN: f64 = 0.8;

/// Relative period error of Newmark (gamma 1/2, `beta`) on an undamped mode with `omega_h` =
/// omega h: `omega / Omega - 1` with the numerical frequency Omega from
/// `cos(Omega h) = 1 - (omega h)^2 / (2 (1 + beta (omega h)^2))` (the eigenvalues of the
/// scheme's amplification matrix; Hughes, *The Finite Element Method*, 2000, sec. 9.3).
/// Positive when the period is lengthened (beta 1/4: about `(omega h)^2 / 12`), negative when
/// shortened (beta 1/12: about `-(omega h)^4 / 480`); `None` beyond the stability limit or for
/// a negative or NaN `omega_h`.
pub fn newmark_period_error(beta: f64, omega_h: f64) -> Option<f64> {
    if omega_h == 0.0 {
        return Some(0.0);
    }
    let x2 = omega_h * omega_h;
    let cos = 1.0 - x2 / (2.0 * (1.0 + beta * x2));
    (omega_h > 0.0 && (-1.0..=1.0).contains(&cos)).then(|| omega_h / cos.acos() - 1.0)
}

/// One output sample of the simulation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sample {
    /// Time of the sample (s).
    pub time_s: f64,
    /// Pinion angle theta_p (rad, unwrapped, positive in the driving direction).
    pub pinion_angle_rad: f64,
    /// Gear angle theta_g (rad, unwrapped, positive in the driven direction).
    pub gear_angle_rad: f64,
    /// Pinion speed (rad/s).
    pub pinion_speed_rad_per_s: f64,
    /// Dynamic transmission error as seed 000 defines it: the total mesh deflection along the
    /// line of action `d` (m), static deflection included; negative when the teeth separate.
    pub dte_m: f64,
    /// Normal mesh force F (N), zero when the teeth separate.
    pub mesh_force_n: f64,
    /// Net friction force across the line of action on the gear (N).
    pub friction_force_n: f64,
    /// Mesh stiffness at the current mesh position (N/m).
    pub mesh_stiffness_n_per_m: f64,
    /// Static transmission error at the current mesh position (m).
    pub static_te_m: f64,
    /// Whether the teeth are in contact.
    pub in_contact: bool,
    /// Force of the pinion shaft on its bearing `[along, across]` the line of action (N):
    /// `k_bp x_p + c_bp x_p_dot`, likewise for y.
    pub pinion_bearing_force_n: [f64; 2],
    /// Force of the gear shaft on its bearing `[along, across]` the line of action (N).
    pub gear_bearing_force_n: [f64; 2],
    /// Input torque on the pinion from the drive (N m): feed-forward plus governor.
    pub input_torque_nm: f64,
    /// Load torque on the gear (N m).
    pub load_torque_nm: f64,
}

/// Friction terms of the pairs in contact at one mesh position, with `lambda_i = sgn(s_i -
/// s_pitch)` the direction of sliding of pair i at roll position `s_i` and `L` the length of the
/// line of action.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Friction {
    /// Net friction direction `sum_i share_i lambda_i`.
    sign: f64,
    /// Friction arm sum about the pinion, `sum_i share_i lambda_i s_i` (m).
    pinion_arm_m: f64,
    /// Friction arm sum about the gear, `sum_i share_i lambda_i (L - s_i)` (m).
    gear_arm_m: f64,
}

impl Friction {
    /// The sums over `contacts` given as `(roll_m, load_share)`, in their order.
    #[inline(always)]
    fn of(
        contacts: impl Iterator<Item = (f64, f64)>,
        pitch_point_roll_m: f64,
        line_length_m: f64,
    ) -> Self {
        let mut sums = Self::default();
        for (roll_m, load_share) in contacts {
            // sgn(s - s_pitch), 0 at the pitch point, without branches.
            let lambda = f64::from(i8::from(roll_m > pitch_point_roll_m))
                - f64::from(i8::from(roll_m < pitch_point_roll_m));
            sums.sign += load_share * lambda;
            sums.pinion_arm_m += load_share * lambda * roll_m;
            sums.gear_arm_m += load_share * lambda * (line_length_m - roll_m);
        }
        sums
    }
}

/// The mesh at one position as the integrator uses it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct LumpedMesh {
    stiffness: f64,
    te: f64,
    /// Slope of the static transmission error with pinion angle (m/rad).
    te_slope: f64,
    friction: Friction,
}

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
struct TabulatedMesh {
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
    fn new(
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
    fn at(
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

/// Mesh quantities evaluated at one instant.
struct MeshEval {
    stiffness: f64,
    te: f64,
    te_rate: f64,
    /// Generalised direction of the mesh force (projection plus friction terms).
    w: [f64; DOF],
    friction: Friction,
}

/// Exact reduction of a non-negative pinion angle modulo the period P of an excitation
/// ([`MeshExcitation::exact_period_rad`]), with the period count n cached from call to call:
/// the pinion turns a small fraction of a period per step, so n rarely changes and the
/// remainder costs two subtractions instead of a long division.
///
/// Exactness: P is split as `P = P_hi + P_lo` (Veltkamp, each part at most 26 significant
/// bits), so for a whole number `n < 2^26` the products `n P_hi` and `n P_lo` are exact. For
/// `n >= 2` and `n P <= theta < (n + 1) P` the ratio `theta / (n P_hi)` lies in [1/2, 2], so
/// `theta - n P_hi` is exact (Sterbenz); the remainder `theta - n P` is representable (as for
/// `fmod`), so `(theta - n P_hi) - n P_lo` rounds to it exactly. For `n = 1`, `theta - P` is
/// exact by Sterbenz. A remainder is accepted only at least `2^-40 P` away from 0 and P: with a
/// stale count the computed value errs by less than that (a few units in the last place of a
/// few P) while the true value lies outside [0, P), so it cannot be accepted. Near the ends, for
/// a count of `2^26` or more, and for angles below P (negative, NaN) the angle goes unchanged
/// or through `f64::rem_euclid`: the result is always `theta.rem_euclid(P)` for `theta >= 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PeriodReduction {
    period: f64,
    period_hi: f64,
    period_lo: f64,
    /// Margin 2^-40 P kept from both ends of [0, P).
    margin: f64,
    count_hi: f64,
    count_lo: f64,
}

impl PeriodReduction {
    /// Largest period count reduced without `rem_euclid` (exclusive): 2^26.
    const MAX_COUNT: f64 = 67_108_864.0;

    /// The reduction modulo `period` (rad); `None` unless it is positive and finite.
    fn new(period: f64) -> Option<Self> {
        if !(period.is_finite() && period > 0.0) {
            return None;
        }
        // Veltkamp split with the factor 2^27 + 1.
        let t = 134_217_729.0 * period;
        let period_hi = t - (t - period);
        Some(Self {
            period,
            period_hi,
            period_lo: period - period_hi,
            margin: period * 2f64.powi(-40),
            count_hi: 0.0,
            count_lo: 0.0,
        })
    }

    #[inline(always)]
    fn remainder(&self, theta: f64) -> f64 {
        (theta - self.count_hi) - self.count_lo
    }

    #[inline(always)]
    fn accepted(&self, r: f64) -> bool {
        r >= self.margin && r < self.period - self.margin
    }

    /// `theta.rem_euclid(P)` for `theta >= P`, `theta` itself below P.
    #[inline(always)]
    fn reduce(&mut self, theta: f64) -> f64 {
        if !(theta >= self.period) {
            return theta;
        }
        let r = self.remainder(theta);
        if self.accepted(r) {
            return r;
        }
        self.reduce_recount(theta)
    }

    #[cold]
    fn reduce_recount(&mut self, theta: f64) -> f64 {
        // Truncation of a positive quotient: the count or one off it.
        let n = (theta / self.period) as u64 as f64;
        if !(n < Self::MAX_COUNT) {
            return theta.rem_euclid(self.period);
        }
        if n == 1.0 {
            (self.count_hi, self.count_lo) = (self.period, 0.0);
        } else {
            (self.count_hi, self.count_lo) = (n * self.period_hi, n * self.period_lo);
        }
        let r = self.remainder(theta);
        if self.accepted(r) {
            r
        } else {
            theta.rem_euclid(self.period)
        }
    }
}

/// Streaming simulator of a [`SpurPairModel`] driven by a [`Drive`] with a [`MeshExcitation`].
///
/// It advances one output sample per call to [`Simulator::step`], with a fixed number of
/// Newmark sub-steps inside; memory does not grow with the duration.
pub struct Simulator<E: MeshExcitation, D: Drive> {
    model: SpurPairModel,
    excitation: E,
    drive: D,
    substeps: u32,
    step_s: f64,
    /// Newmark beta times h^2 (s^2).
    beta_h2: f64,
    sample_period_s: f64,
    /// Rigid-body inertia referred to the pinion, J = I_p + I_g (r_bp/r_bg)^2 (kg m^2).
    j_eff: f64,
    sample_index: u64,
    mesh_damping: f64,
    governor_k: f64,
    governor_c: f64,
    gear_ratio: f64,
    /// 1 / (M + h/2 C0 + beta h^2 K0), diagonal.
    inv_dynamic: [f64; DOF],
    /// Diagonal stiffness K0 (bearings and governor).
    k0: [f64; DOF],
    /// Diagonal damping C0 (bearings and governor).
    c0: [f64; DOF],
    /// Mesh projection g.
    g: [f64; DOF],
    /// `g . D^-1 w = gz_base + gz_pinion S_p + gz_gear S_g` with the friction arm sums S_p, S_g:
    /// `gz_base = r_bp^2 / D_0 + r_bg^2 / D_1 + 1 / D_2 + 1 / D_3`, `gz_pinion = mu r_bp / D_0`,
    /// `gz_gear = mu r_bg / D_1`.
    gz_base: f64,
    gz_pinion: f64,
    gz_gear: f64,
    /// Weights of the restoring terms in `g . D^-1 r`: `g_i / D_i` times `C0_i`, `K0_i` and
    /// `h C0_i + h^2 K0_i` (zero beyond the four coordinates the mesh projects on).
    g_inv_c0: [f64; 4],
    g_inv_k0: [f64; 4],
    g_inv_step: [f64; 4],
    q: [f64; DOF],
    v: [f64; DOF],
    /// The next step's predictors.
    next: Predictors,
    in_contact: bool,
    last: Sample,
    /// Reduction of the pinion angle by the excitation's exact period, if it has one.
    period: Option<PeriodReduction>,
    /// The simulator's copy of the excitation's table, if it is one.
    table: Option<TabulatedMesh>,
}

/// `g . x` for the mesh projection `g = [r_bp, -r_bg, 1, -1, 0, 0]`, written out so the zero
/// and unit entries cost nothing.
#[inline(always)]
fn project(g: &[f64; DOF], x: &[f64; DOF]) -> f64 {
    (g[0] * x[0] + g[1] * x[1]) + (x[2] - x[3])
}

/// `sum_i w_i x_i` over the four coordinates the mesh projects on.
#[inline(always)]
fn weighted4(w: &[f64; 4], x: &[f64; DOF]) -> f64 {
    (w[0] * x[0] + w[1] * x[1]) + (w[2] * x[2] + w[3] * x[3])
}

/// The next step's Newmark predictors, `q~ = q_base - h^2 z F` and `v~ = v_base - h z F`, held
/// apart from the force F of the step that made them (there `q_base = q~ + h v~ + h^2 a_free`,
/// `v_base = v~ + h a_free`, `a = a_free - z F`), with the sums the next force needs formed
/// before F is known. The next step's force then depends on this one's through a few scalar
/// operations rather than through the six coordinates: the chain of dependent operations from
/// force to force is what sets the integrator's speed.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Predictors {
    q_base: [f64; DOF],
    v_base: [f64; DOF],
    /// `z = D^-1 w` of the step that made them.
    z: [f64; DOF],
    force: f64,
    /// `g . q_base`, `g . v_base`, `g . z`.
    g_q_base: f64,
    g_v_base: f64,
    gz: f64,
    /// `g . D^-1 (C0 v_base + K0 q_base)`.
    restoring_base: f64,
    /// `g . D^-1 (h C0 + h^2 K0) z`.
    restoring_z: f64,
}

impl<E: MeshExcitation, D: Drive> Simulator<E, D> {
    /// Builds a simulator starting at `t = 0` from the static equilibrium under the load at
    /// `t = 0` (mesh deflection `F/k`, bearings deflected by `F/k_b`, no vibration).
    ///
    /// Errors: a sample rate that is not positive and finite, a sample rate not above twice the
    /// mesh frequency at the top speed, a negative governor setting or period error, and a
    /// linearised model (mean and largest stiffness, friction at either end of the line of
    /// action) with a growing mode.
    pub fn new(
        model: SpurPairModel,
        excitation: E,
        drive: D,
        config: SimulatorConfig,
    ) -> Result<Self, DynamicsError> {
        let fs = config.sample_rate_hz;
        if !(fs.is_finite() && fs > 0.0) {
            return Err(DynamicsError::NonPositive {
                name: "sample rate",
                value: fs,
            });
        }
        let beta = config.newmark_beta;
        if !(beta > 0.0 && beta <= 0.5) {
            return Err(DynamicsError::OutOfRange {
                name: "Newmark beta",
                value: beta,
                expected: "in (0, 1/2]",
            });
        }
        if !(config.max_period_error.is_finite() && config.max_period_error > 0.0) {
            return Err(DynamicsError::NonPositive {
                name: "largest period error",
                value: config.max_period_error,
            });
        }
        if !(config.min_steps_per_mesh_period.is_finite() && config.min_steps_per_mesh_period > 0.0)
        {
            return Err(DynamicsError::NonPositive {
                name: "steps per mesh period",
                value: config.min_steps_per_mesh_period,
            });
        }
        for (name, value) in [
            ("governor bandwidth", config.governor_bandwidth_hz),
            ("governor damping ratio", config.governor_damping_ratio),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(DynamicsError::Negative { name, value });
            }
        }
        let max_speed = drive.max_pinion_speed_rad_per_s().abs();
        let teeth = excitation.pinion_teeth().map_or(0.0, f64::from);
        let mesh_hz_max = hz_from_rad_per_s(max_speed * teeth);
        if !mesh_hz_max.is_finite() {
            return Err(DynamicsError::NotFinite {
                name: "top pinion speed",
                value: max_speed,
            });
        }
        if fs <= 2.0 * mesh_hz_max {
            return Err(DynamicsError::SampleRateTooLow {
                sample_rate_hz: fs,
                mesh_frequency_hz: mesh_hz_max,
            });
        }

        let p = *model.params();
        let k_mean = excitation.mean_stiffness_n_per_m();
        let k_max = excitation.max_stiffness_n_per_m().max(k_mean);
        let mesh_damping = model.mesh_damping_n_s_per_m(k_mean);
        let gear_ratio = p.pinion_base_radius_m / p.gear_base_radius_m;
        let j_eff = p.pinion_inertia_kg_m2 + p.gear_inertia_kg_m2 * gear_ratio * gear_ratio;
        let omega_c = rad_per_s_from_hz(config.governor_bandwidth_hz);
        let governor_k = j_eff * omega_c * omega_c;
        let governor_c = j_eff * 2.0 * config.governor_damping_ratio * omega_c;
        let mut extra_k = [0.0; DOF];
        let mut extra_c = [0.0; DOF];
        extra_k[0] = governor_k;
        extra_c[0] = governor_c;
        for k in [k_mean, k_max] {
            for roll in [0.0, model.line_of_action_length_m()] {
                model.check_linear_stability(k, mesh_damping, extra_k, extra_c, roll)?;
            }
        }

        let f_max = super::natural_frequencies_hz(&model, k_max)
            .last()
            .copied()
            .unwrap_or(0.0);
        let omega_max = rad_per_s_from_hz(f_max);
        let substeps = match config.substeps_override {
            Some(n) if n > 0 => n,
            Some(n) => {
                return Err(DynamicsError::NonPositive {
                    name: "sub-step count",
                    value: f64::from(n),
                });
            }
            None => {
                let by_mesh = (config.min_steps_per_mesh_period * mesh_hz_max / fs).ceil();
                let stability_limit = if beta < 0.25 {
                    STABILITY_MARGIN / (0.25 - beta).sqrt()
                } else {
                    f64::INFINITY
                };
                // The period error grows with omega h, so the counts that meet both bounds are
                // all those from the smallest up: double to one that does, then bisect.
                let meets = |n: f64| {
                    let omega_h = omega_max / (fs * n);
                    omega_h <= stability_limit
                        && newmark_period_error(beta, omega_h)
                            .is_some_and(|e| e.abs() <= config.max_period_error)
                };
                let (mut lo, mut hi) = (0.0, 1.0);
                while !meets(hi) {
                    (lo, hi) = (hi, 2.0 * hi);
                    if hi > f64::from(u32::MAX) {
                        return Err(DynamicsError::OutOfRange {
                            name: "sub-steps per sample for the largest period error",
                            value: hi,
                            expected: "below 2^32",
                        });
                    }
                }
                while hi - lo > 1.0 {
                    let mid = (0.5 * (lo + hi)).floor();
                    if meets(mid) {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                hi.max(by_mesh) as u32
            }
        };
        let step_s = 1.0 / (fs * f64::from(substeps));

        let m = model.mass_diagonal();
        let kb = model.bearing_stiffness_diagonal();
        let cb = model.bearing_damping_diagonal();
        let mut inv_dynamic = [0.0; DOF];
        let mut k0 = [0.0; DOF];
        let mut c0 = [0.0; DOF];
        for i in 0..DOF {
            c0[i] = cb[i] + extra_c[i];
            k0[i] = kb[i] + extra_k[i];
            inv_dynamic[i] = 1.0 / (m[i] + 0.5 * step_s * c0[i] + beta * step_s * step_s * k0[i]);
        }
        let g = model.mesh_projection();
        let mu = p.friction_coeff;
        let gz_base = g[0] * g[0] * inv_dynamic[0]
            + g[1] * g[1] * inv_dynamic[1]
            + inv_dynamic[2]
            + inv_dynamic[3];
        let gz_pinion = mu * p.pinion_base_radius_m * inv_dynamic[0];
        let gz_gear = mu * p.gear_base_radius_m * inv_dynamic[1];
        let weights = |coeff: &dyn Fn(usize) -> f64| -> [f64; 4] {
            std::array::from_fn(|i| g[i] * inv_dynamic[i] * coeff(i))
        };
        let g_inv_c0 = weights(&|i| c0[i]);
        let g_inv_k0 = weights(&|i| k0[i]);
        let g_inv_step = weights(&|i| step_s * c0[i] + step_s * step_s * k0[i]);
        let period = excitation.exact_period_rad().and_then(PeriodReduction::new);
        let table = excitation.as_table().and_then(|t| {
            let window_rows = if config.average_table_over_step {
                max_speed * step_s / t.step_rad()
            } else {
                0.0
            };
            TabulatedMesh::new(
                t,
                p.pitch_point_roll_m,
                model.line_of_action_length_m(),
                window_rows,
            )
        });

        let mut sim = Self {
            model,
            excitation,
            drive,
            substeps,
            step_s,
            beta_h2: beta * step_s * step_s,
            sample_period_s: 1.0 / fs,
            j_eff,
            sample_index: 0,
            mesh_damping,
            governor_k,
            governor_c,
            gear_ratio,
            inv_dynamic,
            k0,
            c0,
            g,
            gz_base,
            gz_pinion,
            gz_gear,
            g_inv_c0,
            g_inv_k0,
            g_inv_step,
            q: [0.0; DOF],
            v: [0.0; DOF],
            next: Predictors {
                q_base: [0.0; DOF],
                v_base: [0.0; DOF],
                z: [0.0; DOF],
                force: 0.0,
                g_q_base: 0.0,
                g_v_base: 0.0,
                gz: 0.0,
                restoring_base: 0.0,
                restoring_z: 0.0,
            },
            in_contact: true,
            last: Sample::default(),
            period,
            table,
        };
        sim.start_from_static_equilibrium();
        Ok(sim)
    }

    /// Static equilibrium at t = 0 without friction: phi_p = 0 (governor at rest), bearings
    /// deflected by the mesh force, gear rotated so that the mesh deflects by F/k.
    fn start_from_static_equilibrium(&mut self) {
        let p = *self.model.params();
        let drive = self.drive.at(0.0);
        let mesh = self.lumped_mesh(drive.pinion_angle_rad, 0.0, 0.0, 0.0);
        let force = drive.load_torque_nm / p.gear_base_radius_m;
        let x_p = -force / p.pinion_bearing_stiffness_n_per_m;
        let x_g = force / p.gear_bearing_stiffness_n_per_m;
        let deflection = force / mesh.stiffness;
        let phi_g = (x_p - x_g - mesh.te - deflection) / p.gear_base_radius_m;
        let q = [0.0, phi_g, x_p, x_g, 0.0, 0.0];
        self.set_state(q, [0.0; DOF]);
    }

    /// Sets the state `q = [phi_p, phi_g, x_p, x_g, y_p, y_g]` (rad, rad, m, m, m, m, measured
    /// from the reference motion) and its rate `v` (rad/s, m/s) at the current time, and
    /// recomputes the accelerations from the equations of motion. Free-response studies use it.
    pub fn set_state(&mut self, q: [f64; DOF], v: [f64; DOF]) {
        self.q = q;
        self.v = v;
        let t = self.time_s();
        let drive = self.drive.at(t);
        let mesh = self.mesh_eval(&drive, q[0], 0.0, 0.0, v[0]);
        let d = project(&self.g, &q) - mesh.te;
        let d_rate = project(&self.g, &v) - mesh.te_rate;
        let trial = mesh.stiffness * d + self.mesh_damping * d_rate;
        self.in_contact = d > 0.0 && trial > 0.0;
        let force = if self.in_contact { trial } else { 0.0 };
        let rhs = self.rhs(&drive, &q, &v);
        let m = self.model.mass_diagonal();
        let (h, h2) = (self.step_s, 0.5 * self.step_s);
        // (1/2 - beta) h^2.
        let first_h2 = 0.5 * h * h - self.beta_h2;
        let mut q_pred = [0.0; DOF];
        let mut v_pred = [0.0; DOF];
        for i in 0..DOF {
            let a = (rhs[i] - mesh.w[i] * force) / m[i];
            q_pred[i] = q[i] + h * v[i] + first_h2 * a;
            v_pred[i] = v[i] + h2 * a;
        }
        self.next.q_base = q_pred;
        self.next.v_base = v_pred;
        self.next.z = [0.0; DOF];
        self.next.force = 0.0;
        self.sum_predictors();
        self.last = self.sample(&drive, &mesh, force);
    }

    /// Current state `(q, v)` in the coordinates of [`Simulator::set_state`].
    pub fn state(&self) -> ([f64; DOF], [f64; DOF]) {
        (self.q, self.v)
    }

    /// Time of the latest sample (s).
    pub fn time_s(&self) -> f64 {
        self.sample_index as f64 * self.sample_period_s
    }

    /// Output sample rate (Hz).
    pub fn sample_rate_hz(&self) -> f64 {
        1.0 / self.sample_period_s
    }

    /// Newmark sub-steps per output sample.
    pub fn substeps(&self) -> u32 {
        self.substeps
    }

    /// Integration step h (s).
    pub fn step_s(&self) -> f64 {
        self.step_s
    }

    /// Mesh damping coefficient c_m in use (N s/m).
    pub fn mesh_damping_n_s_per_m(&self) -> f64 {
        self.mesh_damping
    }

    /// The model being integrated.
    pub fn model(&self) -> &SpurPairModel {
        &self.model
    }

    /// The latest sample (the initial state before the first step).
    pub fn last_sample(&self) -> Sample {
        self.last
    }

    /// Right-hand side without the mesh force: external forces minus the diagonal damping and
    /// stiffness terms.
    #[inline(always)]
    fn rhs(&self, drive: &DriveState, q: &[f64; DOF], v: &[f64; DOF]) -> [f64; DOF] {
        let f = self.external_force(drive);
        let mut r = [0.0; DOF];
        for i in 0..DOF {
            r[i] = (f[i] - self.c0[i] * v[i]) - self.k0[i] * q[i];
        }
        r
    }

    /// External generalised forces: the drive's torques.
    #[inline(always)]
    fn external_force(&self, drive: &DriveState) -> [f64; DOF] {
        let p = self.model.params();
        let rho = self.gear_ratio;
        let alpha = drive.pinion_accel_rad_per_s2;
        let t_g = drive.load_torque_nm;
        // Feed-forward input torque minus the reference inertial load on the pinion, and the
        // load plus the reference inertial load on the gear.
        [
            t_g * rho + p.gear_inertia_kg_m2 * rho * rho * alpha,
            -t_g - p.gear_inertia_kg_m2 * rho * alpha,
            0.0,
            0.0,
            0.0,
            0.0,
        ]
    }

    /// The mesh at pinion angle `theta_ref + phi_base - phi_slope F`.
    #[inline(always)]
    fn lumped_mesh(
        &mut self,
        reference_angle_rad: f64,
        phi_base: f64,
        phi_slope: f64,
        force: f64,
    ) -> LumpedMesh {
        if let Some(table) = &mut self.table {
            return table.at(reference_angle_rad, phi_base, phi_slope, force);
        }
        let theta_p = reference_angle_rad + (phi_base - phi_slope * force);
        let theta_p = match &mut self.period {
            Some(period) => period.reduce(theta_p),
            None => theta_p,
        };
        let state: MeshState = self.excitation.at(theta_p);
        let p = self.model.params();
        LumpedMesh {
            stiffness: state.stiffness_n_per_m,
            te: state.static_te_m,
            te_slope: state.static_te_slope_m_per_rad,
            friction: Friction::of(
                state.contacts().iter().map(|c| (c.roll_m, c.load_share)),
                p.pitch_point_roll_m,
                self.model.line_of_action_length_m(),
            ),
        }
    }

    /// Mesh stiffness, static TE and force direction at pinion angle deviation
    /// `phi_p = phi_base - phi_slope F` and its rate `phi_p_rate`.
    #[inline(always)]
    fn mesh_eval(
        &mut self,
        drive: &DriveState,
        phi_base: f64,
        phi_slope: f64,
        force: f64,
        phi_p_rate: f64,
    ) -> MeshEval {
        let mesh = self.lumped_mesh(drive.pinion_angle_rad, phi_base, phi_slope, force);
        let p = self.model.params();
        let omega_p = drive.pinion_speed_rad_per_s + phi_p_rate;
        let mu = p.friction_coeff;
        let friction = mesh.friction;
        MeshEval {
            stiffness: mesh.stiffness,
            te: mesh.te,
            te_rate: mesh.te_slope * omega_p,
            w: [
                p.pinion_base_radius_m + mu * friction.pinion_arm_m,
                -p.gear_base_radius_m - mu * friction.gear_arm_m,
                1.0,
                -1.0,
                mu * friction.sign,
                -mu * friction.sign,
            ],
            friction,
        }
    }

    #[inline(always)]
    fn sample(&self, drive: &DriveState, mesh: &MeshEval, force: f64) -> Sample {
        let p = self.model.params();
        let g = &self.g;
        let (q, v) = (&self.q, &self.v);
        Sample {
            time_s: self.time_s(),
            pinion_angle_rad: drive.pinion_angle_rad + q[0],
            gear_angle_rad: drive.pinion_angle_rad * self.gear_ratio + q[1],
            pinion_speed_rad_per_s: drive.pinion_speed_rad_per_s + v[0],
            dte_m: project(g, q) - mesh.te,
            mesh_force_n: force,
            friction_force_n: p.friction_coeff * mesh.friction.sign * force,
            mesh_stiffness_n_per_m: mesh.stiffness,
            static_te_m: mesh.te,
            in_contact: self.in_contact,
            pinion_bearing_force_n: [
                p.pinion_bearing_stiffness_n_per_m * q[2]
                    + p.pinion_bearing_damping_n_s_per_m * v[2],
                p.pinion_bearing_stiffness_n_per_m * q[4]
                    + p.pinion_bearing_damping_n_s_per_m * v[4],
            ],
            gear_bearing_force_n: [
                p.gear_bearing_stiffness_n_per_m * q[3] + p.gear_bearing_damping_n_s_per_m * v[3],
                p.gear_bearing_stiffness_n_per_m * q[5] + p.gear_bearing_damping_n_s_per_m * v[5],
            ],
            input_torque_nm: drive.load_torque_nm * self.gear_ratio
                + self.j_eff * drive.pinion_accel_rad_per_s2
                - self.governor_k * q[0]
                - self.governor_c * v[0],
            load_torque_nm: drive.load_torque_nm,
        }
    }

    /// The sums of [`Predictors`] over its parts.
    #[inline(always)]
    fn sum_predictors(&mut self) {
        let g = &self.g;
        let next = &mut self.next;
        next.g_q_base = project(g, &next.q_base);
        next.g_v_base = project(g, &next.v_base);
        next.gz = project(g, &next.z);
        next.restoring_base =
            weighted4(&self.g_inv_c0, &next.v_base) + weighted4(&self.g_inv_k0, &next.q_base);
        next.restoring_z = weighted4(&self.g_inv_step, &next.z);
    }

    /// One Newmark step (gamma 1/2, beta of the configuration) from `t` to `t + h` ending at
    /// `t_next`; with `keep_state` it also sets the state `q`, `v` at `t_next`.
    ///
    /// With the predictors `q~ = q + h v + (1/2 - beta) h^2 a`, `v~ = v + h/2 a` the new
    /// acceleration solves `D a + w F = r`, `D = M + h/2 C0 + beta h^2 K0` (diagonal), `r` the
    /// external forces minus `C0 v~ + K0 q~`, with the mesh force `F = H (F~ + kappa g.a)`,
    /// `kappa = beta h^2 k + c_m h/2`, `F~ = k (g.q~ - e) + c_m (g.v~ - e_dot)`, H = 1 in
    /// contact and 0 apart. In contact, `a = D^-1 (r - w F)` put into `F = F~ + kappa g.a`
    /// gives the force directly, `F = (F~ + kappa g.a_free) / (1 + kappa g.z)` with
    /// `a_free = D^-1 r` and `z = D^-1 w` (Sherman-Morrison on the rank-one mesh term); then
    /// `a = a_free - z F`, `q = q~ + beta h^2 a`, `v = v~ + h/2 a`, and the next predictors are
    /// `q~ + h v~ + h^2 a`, `v~ + h a` whatever beta is.
    ///
    /// The predictors come as [`Predictors`] (affine in the previous force), and `g.q~`,
    /// `g.v~`, `g.a_free` and the pinion angle are formed from their parts, so the previous
    /// force enters each through one multiply-add. The coordinates are then updated one at a
    /// time in place.
    #[inline(always)]
    fn newmark_step(&mut self, t_next: f64, keep_state: bool) -> (DriveState, MeshEval, f64) {
        let h = self.step_s;
        let bh2 = self.beta_h2;
        let h2 = 0.5 * h;
        let hh = h * h;
        let drive = self.drive.at(t_next);
        let f_prev = self.next.force;
        let (q_base0, v_base0, z0) = (self.next.q_base[0], self.next.v_base[0], self.next.z[0]);
        let mesh = self.mesh_eval(
            &drive,
            q_base0,
            hh * z0,
            f_prev,
            v_base0 - (h * z0) * f_prev,
        );
        let pre = &self.next;
        let k = mesh.stiffness;
        let c = self.mesh_damping;
        let d_pred = (pre.g_q_base - mesh.te) - (hh * pre.gz) * f_prev;
        let rate_pred = (pre.g_v_base - mesh.te_rate) - (h * pre.gz) * f_prev;
        let force_pred = k * d_pred + c * rate_pred;
        let kappa = bh2 * k + h2 * c;
        let external = self.external_force(&drive);
        // g . D^-1 r, from the parts of the predictors.
        let ga_free = ((self.g[0] * self.inv_dynamic[0] * external[0]
            + self.g[1] * self.inv_dynamic[1] * external[1])
            - pre.restoring_base)
            + pre.restoring_z * f_prev;
        // g . z, from the friction arm sums: three operations after the table lookup instead of
        // the projection of z.
        let gz = self.gz_base
            + self.gz_pinion * mesh.friction.pinion_arm_m
            + self.gz_gear * mesh.friction.gear_arm_m;
        // In contact. `1 + kappa g.z` depends only on the mesh state, so its reciprocal is
        // formed beside the force rather than after it.
        let inv_den = 1.0 / ((1.0 + h2 * c * gz) + (bh2 * gz) * k);
        let force_contact = (force_pred + kappa * ga_free) * inv_den;
        let d_contact = d_pred + bh2 * (ga_free - gz * force_contact);
        let contact = if self.in_contact {
            force_contact > 0.0 && d_contact > 0.0
        } else {
            let d_free = d_pred + bh2 * ga_free;
            let rate_free = rate_pred + h2 * ga_free;
            d_free > 0.0 && k * d_free + c * rate_free > 0.0 && force_contact > 0.0
        };
        let force = if contact { force_contact } else { 0.0 };
        self.in_contact = contact;

        // The coordinates, off the force's chain: this step's predictors, free-flight
        // acceleration and the parts of the next predictors.
        let next = &mut self.next;
        // One index runs through ten arrays of the coordinates.
        #[allow(clippy::needless_range_loop)]
        for i in 0..DOF {
            let qp = next.q_base[i] - (hh * next.z[i]) * f_prev;
            let vp = next.v_base[i] - (h * next.z[i]) * f_prev;
            let inv = self.inv_dynamic[i];
            let a_free = inv * ((external[i] - self.c0[i] * vp) - self.k0[i] * qp);
            let z = inv * mesh.w[i];
            if keep_state {
                let a = a_free - z * force;
                self.q[i] = qp + bh2 * a;
                self.v[i] = vp + h2 * a;
            }
            next.q_base[i] = (qp + h * vp) + hh * a_free;
            next.v_base[i] = vp + h * a_free;
            next.z[i] = z;
        }
        next.force = force;
        self.sum_predictors();
        (drive, mesh, force)
    }

    /// Advances by one output sample (all its sub-steps) and returns the sample at its end.
    #[inline]
    pub fn step(&mut self) -> Sample {
        let n = self.substeps;
        let t0 = self.time_s();
        for j in 1..n {
            self.newmark_step(t0 + f64::from(j) * self.step_s, false);
        }
        self.sample_index += 1;
        let (drive, mesh, force) = self.newmark_step(self.time_s(), true);
        let sample = self.sample(&drive, &mesh, force);
        self.last = sample;
        sample
    }
}

#[cfg(test)]
mod tests {
    use super::{PeriodReduction, box_average};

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
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The reduction against `f64::rem_euclid` (the standard library's exact `fmod`), bit for
    /// bit: the simulator relies on `at(theta)` and `at(reduced theta)` being identical.
    fn check(reduction: &mut PeriodReduction, theta: f64) {
        let period = reduction.period;
        let expected = if theta >= period {
            theta.rem_euclid(period)
        } else {
            theta
        };
        let got = reduction.reduce(theta);
        assert_eq!(
            got.to_bits(),
            expected.to_bits(),
            "theta {theta:e}: reduced to {got:e}, rem_euclid gives {expected:e}"
        );
    }

    #[test]
    fn period_reduction_is_the_exact_remainder() {
        // The seed pair's mesh period 2 pi / 22, a revolution, and a period just below a power
        // of two (where the Sterbenz bound is tightest).
        for period in [
            std::f64::consts::TAU / 22.0,
            std::f64::consts::TAU,
            2f64.next_down(),
        ] {
            let mut reduction = PeriodReduction::new(period).unwrap();
            let mut rng = ChaCha8Rng::seed_from_u64(3);
            // A slowly advancing angle with small vibration, as in a run (cached count).
            let mut theta = 0.0;
            for _ in 0..200_000 {
                theta += period * rng.random_range(0.0..0.02);
                check(&mut reduction, theta + rng.random_range(-1e-6..1e-6));
            }
            // Random angles over 2^26 periods and beyond (count recomputed or rem_euclid).
            for _ in 0..100_000 {
                check(&mut reduction, period * rng.random_range(0.0..7e7));
            }
            // Angles at and a few units in the last place around whole multiples of the period.
            for n in [1.0, 2.0, 3.0, 1000.0, 65_535.0, 3.3e7, 6.7e7, 6.8e7] {
                let mut x = n * period;
                for _ in 0..4 {
                    x = x.next_down();
                }
                for _ in 0..9 {
                    check(&mut reduction, x);
                    x = x.next_up();
                }
            }
            // Below one period, negative, NaN: unchanged.
            for theta in [0.0, -0.0, 0.5 * period, -1e-9, -3.0 * period, f64::NAN] {
                let got = reduction.reduce(theta);
                assert!(got.to_bits() == theta.to_bits(), "{theta} became {got}");
            }
        }
    }
}
