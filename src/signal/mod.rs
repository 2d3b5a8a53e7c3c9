//! Synthetic signatures: operating profiles and what a sensor would see.
//!
//! - [`OperatingProfile`]: pinion speed constant or ramped, load torque constant or
//!   fluctuating; it is the [`crate::dynamics::Drive`] of the simulator.
//! - [`TransferPath`]: bearing forces to housing acceleration through structural resonances
//!   (bilinear transform, pre-warped at each resonance), fed by a [`ForceMix`] of the four
//!   bearing force components.
//! - [`SensorNoise`]: white Gaussian noise of a given RMS, seeded `ChaCha8Rng`.
//! - [`Tachometer`]: once-per-revolution pulse times, interpolated between samples.
//! - [`SignalGenerator`]: all channels block by block, in constant memory.

mod generator;
mod noise;
mod profile;
mod tacho;
mod transfer;

pub use crate::units::rad_per_s_from_rpm;
pub use generator::{Block, SignalGenerator};
pub use noise::SensorNoise;
pub use profile::{OperatingProfile, SpeedProfile, TorqueProfile};
pub use tacho::Tachometer;
pub use transfer::{ForceMix, StructuralMode, TransferPath};

use crate::range::RangeError;

/// What can be wrong with the inputs of the signal stage.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SignalError {
    /// An input outside the values it may take (not finite, not positive, negative, or out of
    /// its range).
    #[error(transparent)]
    Range(#[from] RangeError),
    /// A transfer path without any mode.
    #[error("the transfer path has no structural mode: give at least one")]
    NoModes,
    /// A structural mode at or above the Nyquist frequency.
    #[error(
        "structural mode at {frequency_hz} Hz is not between 0 and the Nyquist frequency {nyquist_hz} Hz: raise the sample rate or drop the mode"
    )]
    ModeAboveNyquist {
        /// The mode frequency (Hz).
        frequency_hz: f64,
        /// Half the sample rate (Hz).
        nyquist_hz: f64,
    },
    /// The transfer path and the simulator run at different sample rates.
    #[error(
        "transfer path designed for {path_hz} Hz but the simulator samples at {simulator_hz} Hz: design the path at the simulator's rate"
    )]
    SampleRateMismatch {
        /// The path's sample rate (Hz).
        path_hz: f64,
        /// The simulator's sample rate (Hz).
        simulator_hz: f64,
    },
}
