//! What drives the pair: the rigid-body reference motion and the load, as a function of time.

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
