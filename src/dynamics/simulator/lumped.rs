//! The mesh at one position as the integrator uses it: stiffness, static TE and the friction
//! sums of the pairs in contact.

/// Friction terms of the pairs in contact at one mesh position, with `lambda_i = sgn(s_i -
/// s_pitch)` the direction of sliding of pair i at roll position `s_i` and `L` the length of the
/// line of action.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct Friction {
    /// Net friction direction `sum_i share_i lambda_i`.
    pub(super) sign: f64,
    /// Friction arm sum about the pinion, `sum_i share_i lambda_i s_i` (m).
    pub(super) pinion_arm_m: f64,
    /// Friction arm sum about the gear, `sum_i share_i lambda_i (L - s_i)` (m).
    pub(super) gear_arm_m: f64,
}

impl Friction {
    /// The sums over `contacts` given as `(roll_m, load_share)`, in their order.
    #[inline(always)]
    pub(super) fn of(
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
pub(super) struct LumpedMesh {
    pub(super) stiffness: f64,
    pub(super) te: f64,
    /// Slope of the static transmission error with pinion angle (m/rad).
    pub(super) te_slope: f64,
    pub(super) friction: Friction,
}
