//! Condition-monitoring features of one window of one channel.
//!
//! - [`time_stats`]: time-domain indicators (RMS, SRA, PPV, peak, crest factor, kurtosis,
//!   skewness, shape, impulse and clearance factors) in two vectorised passes.
//! - [`tsa`]: time-synchronous averaging of a shaft from pulse times; [`gear_signals`] and
//!   [`shaft_metrics`] split the average into regular, residual and difference signals by exact
//!   order-bin zeroing and compute FM0, FM4, M6A, M8A, the energy ratio and the sideband index
//!   and level factor; [`Na4State`] forms NA4 and NB4 over a run.
//! - [`Extractor`]: everything for one window given the [`Kinematics`] (tooth counts and a
//!   speed source), returning a [`WindowFeatures`] row whose [`WindowFeatures::columns`] are the
//!   feature-table columns; a [`FeatureRow`] is that row with the window's identification.
//!
//! NaN and infinite samples are counted and excluded: left out of the time-domain sums, and the
//! Welch segments and TSA revolutions that hold them are skipped (and counted), never averaged.

mod extractor;
mod kinematics;
mod operating;
mod row;
mod time;
mod tsa;

pub use extractor::{Extractor, ExtractorConfig, Na4State, RunState};
pub use kinematics::{
    DetectedLine, Kinematics, MIN_LINE_PROMINENCE, MIN_TEETH, SpeedSource, detect_fundamental,
};
pub use operating::{OperatingPoint, OperatingPoints, TORQUE_LOAD_UNIT};
pub use row::{
    ColumnRole, ColumnSpec, FEATURE_SCHEMA_VERSION, FeatureRow, FeatureRowNames, FeatureValue,
    ValueKind, WindowFeatureNames, WindowFeatures,
};
pub use time::{EvenMoments, TimeStats, even_moments, time_stats};
pub use tsa::{
    GearSignals, MIN_POINTS_PER_REV, OrderSpec, ShaftMetrics, Tsa, derived_pulse_times,
    event_spread, gear_signals, shaft_metrics, tsa,
};

use crate::spectrum::SpectrumError;

/// What went wrong in feature extraction, with the offending values.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FeatureError {
    /// The sample rate is not finite and positive.
    #[error("sample rate is {sample_rate_hz} Hz: it must be finite and positive")]
    SampleRate {
        /// The rejected sample rate (Hz).
        sample_rate_hz: f64,
    },
    /// A tooth count below [`MIN_TEETH`].
    #[error("{member} has {teeth} teeth: at least {min} are needed")]
    Teeth {
        /// `"pinion"` or `"gear"`.
        member: &'static str,
        /// The rejected tooth count.
        teeth: u32,
        /// The smallest accepted count.
        min: u32,
    },
    /// A constant shaft speed that is not finite and positive.
    #[error("pinion shaft frequency is {pinion_shaft_hz} Hz: it must be finite and positive")]
    ShaftSpeed {
        /// The rejected frequency (Hz).
        pinion_shaft_hz: f64,
    },
    /// Fewer than two tacho pulses.
    #[error("{count} tacho pulses given: at least two are needed to mark a revolution")]
    TooFewPulses {
        /// Pulses given.
        count: usize,
    },
    /// Tacho pulses that are not finite and strictly increasing.
    #[error(
        "tacho pulse {index} is at {time_s} s after a pulse at {previous_s} s: pulse times must be finite and strictly increasing"
    )]
    PulseOrder {
        /// Index of the offending pulse.
        index: usize,
        /// Time of the pulse before it (s).
        previous_s: f64,
        /// Its time (s).
        time_s: f64,
    },
    /// Too few TSA points per revolution.
    #[error("{points} points per revolution asked: at least {min} are needed")]
    PointsPerRev {
        /// Points asked.
        points: usize,
        /// Fewest accepted.
        min: usize,
    },
    /// No full, finite revolution inside the samples.
    #[error(
        "no full revolution with finite samples lies within the {samples} samples ({duration_s} s); {skipped} revolutions held non-finite samples"
    )]
    NoRevolution {
        /// Samples given.
        samples: usize,
        /// Their duration (s).
        duration_s: f64,
        /// Revolutions skipped for non-finite samples.
        skipped: usize,
    },
    /// A window of the wrong length.
    #[error("window has {len} samples but the extractor was built for {expected}")]
    WindowLength {
        /// Samples given.
        len: usize,
        /// Samples expected.
        expected: usize,
    },
    /// An extractor setting out of range.
    #[error("{name} is {value}: {expected}")]
    Config {
        /// The setting.
        name: &'static str,
        /// Its rejected value.
        value: f64,
        /// What would be right.
        expected: &'static str,
    },
    /// A spectral computation failed.
    #[error(transparent)]
    Spectrum(#[from] SpectrumError),
}
