//! The integrator's settings and the rule that picks the step: the Newmark period error on the
//! highest mode, the stability limit and the steps per mesh period.

use crate::dynamics::DynamicsError;
use crate::range::{RangeError, non_negative, positive, within};
use crate::units::rad_per_s_from_hz;
#[cfg(doc)]
use crate::{dynamics::MeshExcitation, stiffness::MeshTable};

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

    /// Checks the settings: a positive, finite sample rate, period error and steps per mesh
    /// period, a Newmark beta in (0, 1/2] and a governor that is not negative.
    pub(super) fn validate(&self) -> Result<(), DynamicsError> {
        positive("sample rate", self.sample_rate_hz)?;
        let beta = self.newmark_beta;
        within(
            "Newmark beta",
            beta,
            beta > 0.0 && beta <= 0.5,
            "in (0, 1/2]",
        )?;
        positive("largest period error", self.max_period_error)?;
        positive("steps per mesh period", self.min_steps_per_mesh_period)?;
        non_negative("governor bandwidth", self.governor_bandwidth_hz)?;
        non_negative("governor damping ratio", self.governor_damping_ratio)?;
        Ok(())
    }

    /// Newmark sub-steps per output sample, the override if one is set: otherwise the smallest
    /// count that keeps `omega h` of the highest natural frequency `highest_mode_hz` (Hz) within
    /// the stability margin and its period error within [`SimulatorConfig::max_period_error`],
    /// and at least [`SimulatorConfig::min_steps_per_mesh_period`] steps per period of the
    /// mesh frequency at top speed `top_mesh_hz` (Hz).
    pub(super) fn substeps(
        &self,
        highest_mode_hz: f64,
        top_mesh_hz: f64,
    ) -> Result<u32, DynamicsError> {
        let fs = self.sample_rate_hz;
        let beta = self.newmark_beta;
        let omega_max = rad_per_s_from_hz(highest_mode_hz);
        match self.substeps_override {
            Some(n) if n > 0 => Ok(n),
            Some(n) => Err(RangeError::NonPositive {
                name: "sub-step count",
                value: f64::from(n),
            }
            .into()),
            None => {
                let by_mesh = (self.min_steps_per_mesh_period * top_mesh_hz / fs).ceil();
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
                            .is_some_and(|e| e.abs() <= self.max_period_error)
                };
                let (mut lo, mut hi) = (0.0, 1.0);
                while !meets(hi) {
                    (lo, hi) = (hi, 2.0 * hi);
                    if hi > f64::from(u32::MAX) {
                        return Err(RangeError::OutOfRange {
                            name: "sub-steps per sample for the largest period error",
                            value: hi,
                            expected: "below 2^32",
                        }
                        .into());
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
                Ok(hi.max(by_mesh) as u32)
            }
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
