//! Operating profiles: pinion speed (constant or ramp) and load torque (constant or fluctuating).

use super::SignalError;
use crate::dynamics::{Drive, DriveState};
use crate::range::{non_negative, positive, within};
use crate::units::{rad_per_s_from_hz, rad_per_s_from_rpm};

/// Pinion speed over time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpeedProfile {
    /// Constant pinion speed (rpm).
    Constant {
        /// Pinion speed (rpm).
        speed_rpm: f64,
    },
    /// Linear ramp from `start_rpm` to `end_rpm` over `duration_s`, constant at `end_rpm` after.
    Ramp {
        /// Pinion speed at t = 0 (rpm).
        start_rpm: f64,
        /// Pinion speed at the end of the ramp and after (rpm).
        end_rpm: f64,
        /// Ramp duration (s).
        duration_s: f64,
    },
}

/// Load torque on the gear over time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TorqueProfile {
    /// Constant load torque (N m).
    Constant {
        /// Load torque on the gear (N m).
        torque_nm: f64,
    },
    /// Sinusoidal fluctuation `T(t) = mean + amplitude sin(2 pi f t)` (N m).
    Fluctuating {
        /// Mean load torque (N m).
        mean_nm: f64,
        /// Amplitude of the fluctuation (N m), not above the mean so the load never reverses.
        amplitude_nm: f64,
        /// Frequency of the fluctuation (Hz).
        frequency_hz: f64,
    },
}

/// An operating profile: speed of the pinion and load on the gear.
///
/// Reference pinion angle: `theta(t) = theta_0 + omega_0 t + alpha t^2 / 2` during a ramp
/// (`alpha = (omega_1 - omega_0) / T_ramp`), then `omega_1` constant. Speeds in rad/s are
/// `2 pi rpm / 60`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingProfile {
    speed: SpeedProfile,
    torque: TorqueProfile,
    initial_angle_rad: f64,
    /// Speed at t = 0 (rad/s).
    start_rad_per_s: f64,
    /// Speed at the end of the ramp (rad/s); the start speed when constant.
    end_rad_per_s: f64,
    /// Angular acceleration during the ramp (rad/s^2).
    accel_rad_per_s2: f64,
    /// Ramp duration (s); 0 when constant.
    ramp_s: f64,
}

impl OperatingProfile {
    /// Validates and builds a profile. Speeds and torques must be finite and not negative (the
    /// model has no back-flank contact, so the load must not reverse), a ramp lasts a positive
    /// time, a fluctuation's amplitude is not above its mean and its frequency is not negative.
    ///
    /// ```
    /// use gearcm::signal::{OperatingProfile, SpeedProfile, TorqueProfile};
    /// let speed = SpeedProfile::Constant { speed_rpm: 1500.0 };
    /// assert!(OperatingProfile::new(speed, TorqueProfile::Constant { torque_nm: 500.0 }).is_ok());
    /// let reversing = TorqueProfile::Fluctuating { mean_nm: 100.0, amplitude_nm: 200.0, frequency_hz: 5.0 };
    /// assert!(OperatingProfile::new(speed, reversing).is_err());
    /// ```
    pub fn new(speed: SpeedProfile, torque: TorqueProfile) -> Result<Self, SignalError> {
        match speed {
            SpeedProfile::Constant { speed_rpm } => {
                non_negative("pinion speed", speed_rpm)?;
            }
            SpeedProfile::Ramp {
                start_rpm,
                end_rpm,
                duration_s,
            } => {
                non_negative("ramp start speed", start_rpm)?;
                non_negative("ramp end speed", end_rpm)?;
                positive("ramp duration", duration_s)?;
            }
        }
        match torque {
            TorqueProfile::Constant { torque_nm } => {
                non_negative("load torque", torque_nm)?;
            }
            TorqueProfile::Fluctuating {
                mean_nm,
                amplitude_nm,
                frequency_hz,
            } => {
                non_negative("mean load torque", mean_nm)?;
                non_negative("load fluctuation amplitude", amplitude_nm)?;
                non_negative("load fluctuation frequency", frequency_hz)?;
                within(
                    "load fluctuation amplitude",
                    amplitude_nm,
                    amplitude_nm <= mean_nm,
                    "not above the mean load torque (the load would reverse)",
                )?;
            }
        }
        let (start_rpm, end_rpm, ramp_s) = match speed {
            SpeedProfile::Constant { speed_rpm } => (speed_rpm, speed_rpm, 0.0),
            SpeedProfile::Ramp {
                start_rpm,
                end_rpm,
                duration_s,
            } => (start_rpm, end_rpm, duration_s),
        };
        let start_rad_per_s = rad_per_s_from_rpm(start_rpm);
        let end_rad_per_s = rad_per_s_from_rpm(end_rpm);
        Ok(Self {
            speed,
            torque,
            initial_angle_rad: 0.0,
            start_rad_per_s,
            end_rad_per_s,
            accel_rad_per_s2: if ramp_s > 0.0 {
                (end_rad_per_s - start_rad_per_s) / ramp_s
            } else {
                0.0
            },
            ramp_s,
        })
    }

    /// The same profile starting at pinion angle `initial_angle_rad` (rad).
    pub fn with_initial_angle(mut self, initial_angle_rad: f64) -> Self {
        self.initial_angle_rad = initial_angle_rad;
        self
    }

    /// The speed profile.
    pub fn speed(&self) -> SpeedProfile {
        self.speed
    }

    /// The torque profile.
    pub fn torque(&self) -> TorqueProfile {
        self.torque
    }

    /// Load torque on the gear at `time_s` (N m).
    #[inline]
    pub fn load_torque_nm(&self, time_s: f64) -> f64 {
        match self.torque {
            TorqueProfile::Constant { torque_nm } => torque_nm,
            TorqueProfile::Fluctuating {
                mean_nm,
                amplitude_nm,
                frequency_hz,
            } => mean_nm + amplitude_nm * (rad_per_s_from_hz(frequency_hz) * time_s).sin(),
        }
    }
}

impl Drive for OperatingProfile {
    #[inline]
    fn at(&self, time_s: f64) -> DriveState {
        let (w0, w1, alpha) = (
            self.start_rad_per_s,
            self.end_rad_per_s,
            self.accel_rad_per_s2,
        );
        let (angle, speed, accel) = if time_s < self.ramp_s {
            (
                w0 * time_s + 0.5 * alpha * time_s * time_s,
                w0 + alpha * time_s,
                alpha,
            )
        } else {
            // After the ramp (or always, at constant speed): the ramp's angle, then w1.
            let ramp_angle = 0.5 * (w0 + w1) * self.ramp_s;
            (ramp_angle + w1 * (time_s - self.ramp_s), w1, 0.0)
        };
        DriveState {
            pinion_angle_rad: self.initial_angle_rad + angle,
            pinion_speed_rad_per_s: speed,
            pinion_accel_rad_per_s2: accel,
            load_torque_nm: self.load_torque_nm(time_s),
        }
    }

    fn max_pinion_speed_rad_per_s(&self) -> f64 {
        match self.speed {
            SpeedProfile::Constant { speed_rpm } => rad_per_s_from_rpm(speed_rpm),
            SpeedProfile::Ramp {
                start_rpm, end_rpm, ..
            } => rad_per_s_from_rpm(start_rpm.max(end_rpm)),
        }
    }
}
