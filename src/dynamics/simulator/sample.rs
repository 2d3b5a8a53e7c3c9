//! One output sample of the simulation.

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
