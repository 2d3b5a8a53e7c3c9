//! Lumped-parameter dynamics of a spur pair (the 6-DOF model of seed 000, written in the
//! standard form).
//!
//! # Coordinates and sign conventions
//!
//! The line of action runs from T1 (tangent point on the pinion base circle) to T2 (on the gear
//! base circle). x is along the line of action, in the direction of the normal force the pinion
//! exerts on the gear; y is across it, in the direction in which both flank surfaces move at the
//! contact point. Both angles are positive in the sense of motion: theta_p in the driving sense
//! of the pinion, theta_g in the driven sense of the gear, so rigid rolling is
//! `r_bp theta_p = r_bg theta_g`.
//!
//! The rotations are integrated as deviations from a rigid-body reference motion given by the
//! operating profile, `theta_p = theta_ref + phi_p`, `theta_g = (r_bp/r_bg) theta_ref + phi_g`,
//! so the small vibration is never the difference of two large unwrapped angles. The state is
//! `q = [phi_p, phi_g, x_p, x_g, y_p, y_g]`.
//!
//! # Equations
//!
//! Mesh deflection (= DTE as seed 000 defines it, static deflection included), in m:
//!
//! `d = r_bp phi_p - r_bg phi_g + x_p - x_g - e(theta_p)`
//!
//! with e the static transmission error from the [`MeshExcitation`]. Mesh force (N), with
//! contact loss (no adhesion, no back-flank contact):
//!
//! `F = k(theta_p) d + c_m d_dot` if `d > 0` and that sum is positive, else `F = 0`;
//! `c_m = 2 zeta sqrt(k_mean m_e)`, `m_e = I_p I_g / (I_p r_bg^2 + I_g r_bp^2)`.
//!
//! Friction on pair i (share S_i of F, contact at roll s_i from T1): `mu S_i F`, sign
//! `lambda_i = sgn(s_i - s_pitch)` (-1 in approach, +1 in recess: the pinion surface slides
//! faster than the gear's after the pitch point), arms `s_i` about the pinion and `L - s_i` about
//! the gear, `L = |T1 T2|`. Equations of motion (k_b, c_b bearing stiffness and damping):
//!
//! ```text
//! I_p theta_p'' = T_p - r_bp F - mu F sum_i S_i lambda_i s_i
//! I_g theta_g'' = r_bg F - T_g + mu F sum_i S_i lambda_i (L - s_i)
//! m_p x_p'' + c_bp x_p' + k_bp x_p = -F
//! m_g x_g'' + c_bg x_g' + k_bg x_g = +F
//! m_p y_p'' + c_bp y_p' + k_bp y_p = -mu F sum_i S_i lambda_i
//! m_g y_g'' + c_bg y_g' + k_bg y_g = +mu F sum_i S_i lambda_i
//! ```
//!
//! The friction power `mu F |v_slide|` is never negative with these signs.
//!
//! Seed 000 writes (angles beta of opposite senses, Eq. of motion as printed):
//! `I_p beta_p'' = -F_m R_bp - T_p`, `I_g beta_g'' = -F_m R_bg - T_g`,
//! `F_m = k(t)[x_p - x_g + R_bg beta_g - e(t)] + c_m[...]`, `F_f = -mu F_m` and
//! `DTE = x_p - x_g + R_bp beta_p + R_bg beta_g - e(t)`. The mesh-force bracket omits the pinion
//! rotation that the DTE includes, and the torque signs cannot both hold with torques that drive
//! and load; with `beta_g = -theta_g` its DTE is the `d` above, which this module uses throughout.
//!
//! # Drive
//!
//! The load torque T_g comes from the [`Drive`]. The input torque is the rigid-body feed-forward
//! `T_g r_bp/r_bg + (I_p + I_g (r_bp/r_bg)^2) theta_ref''` plus a speed governor on the pinion,
//! `-J (omega_c^2 phi_p + 2 zeta_c omega_c phi_p')` with `J = I_p + I_g (r_bp/r_bg)^2`, which holds
//! the mean speed on the profile against friction losses (bandwidth f_c a few hertz, far below
//! the mesh modes; 0 turns it off).
//!
//! # Integrator
//!
//! Newmark with gamma 1/2 and beta 1/12 (Fox-Goodwin), fixed step, a whole number of sub-steps
//! per output sample. Why:
//! - Its error on a linear undamped mode is a period error of about `-(omega h)^4 / 480`
//!   (fourth order; [`newmark_period_error`] gives it exactly), against `(omega h)^2 / 12` for
//!   average acceleration (beta 1/4). For the seed 000 pair at 50 kHz one step per sample puts
//!   the highest modes (pinion bearings, 9 to 10 kHz) within 0.6 %; average acceleration needs
//!   four steps per sample for 1 %.
//! - A step costs the same for any beta: since bearings and masses are diagonal and the mesh
//!   couples through one vector, each step solves its 6x6 system by one Sherman-Morrison update
//!   at the cost of one explicit force evaluation.
//! - With gamma 1/2 it adds no numerical damping and conserves, on a linear undamped system,
//!   the energy `E + 1/2 (beta - 1/4) h^2 a^T M a` exactly.
//! - The price: it is stable only for `omega h < sqrt(6)`. The step rule keeps the highest mode
//!   at the largest stiffness within 80 % of that and within the period error, and the
//!   linearised model is checked for growing modes first. Beta 1/4, unconditionally stable,
//!   remains a setting ([`SimulatorConfig::newmark_beta`]).
//!
//! The step h is the output period divided by the smallest whole number of sub-steps with the
//! period error [`newmark_period_error`] of the highest natural frequency at the largest mesh
//! stiffness within `max_period_error` (1 %), and at least `min_steps_per_mesh_period` steps
//! per mesh period at top speed. The stiffness is read at the predicted pinion angle of the end
//! of each step; contact loss is an active-set choice per step.
//!
//! What limits the accuracy at one step per sample is not the period error but the stiffness
//! jumps at the start and end of double contact, which a step samples once: their mesh
//! harmonics above half the step rate fold onto frequencies that are not mesh harmonics. So a
//! tabulated mesh is averaged over the angle of one step
//! ([`SimulatorConfig::average_table_over_step`]). On the seed 000 pair
//! (`datasets/scenarios/seed000-healthy.toml`, 2 s, `gearcm simulate --json --substeps N`,
//! `--point-sampled-table`, `--newmark-beta 0.25`),
//! one step per sample puts the DTE RMS within 0.03 % of its value at 32 sub-steps, the
//! standard deviation within 0.2 % and the peak-to-peak within 0.3 %; without the average
//! they are 0.05 %, 0.6 % and 1.5 % off. Average acceleration at two sub-steps, the previous
//! default at twice the cost, was within 0.01 %, 0.03 % and 0.5 %, with its bearing modes
//! 3.3 % slow. Halving the step on the rectangular mesh (not averaged) changes the DTE RMS by
//! 0.02 % (the criterion is 0.5 %; tests/integration/dynamics.rs).

mod excitation;
mod model;
mod simulator;
mod stats;
pub mod system;
mod te;
pub mod train;

pub use excitation::{
    ClosureMesh, ConstantMesh, ContactPoint, MAX_CONTACTS, MeshExcitation, MeshState,
    RectangularMesh,
};
pub use model::{DOF, SpurPairModel, SpurPairParams, natural_frequencies_hz};
pub use simulator::{
    Drive, DriveState, FOX_GOODWIN_BETA, Sample, Simulator, SimulatorConfig, newmark_period_error,
};
pub use stats::{DteAccumulator, DteStatistics};
pub use te::{
    ContactSpan, GeometricErrors, ProfileErrors, RevolutionPart, RevolutionTe, WithGeometricErrors,
};

use crate::range::RangeError;

/// What can be wrong with the inputs of the dynamic model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DynamicsError {
    /// An input outside the values it may take (not finite, not positive, negative, or out of
    /// its range).
    #[error(transparent)]
    Range(#[from] RangeError),
    /// The sample rate does not resolve the mesh frequency.
    #[error(
        "sample rate {sample_rate_hz} Hz is not above twice the mesh frequency {mesh_frequency_hz} Hz at top speed: raise the sample rate or lower the speed"
    )]
    SampleRateTooLow {
        /// The sample rate (Hz).
        sample_rate_hz: f64,
        /// The mesh frequency at top speed (Hz).
        mesh_frequency_hz: f64,
    },
    /// The linearised model has a growing mode.
    #[error(
        "the linearised model is unstable with mesh stiffness {mesh_stiffness_n_per_m} N/m, friction coefficient {friction_coeff} and mesh damping ratio {mesh_damping_ratio}: a mode at {frequency_hz} Hz grows at {growth_rate_per_s} 1/s; the mesh stiffness must be positive, the friction coefficient low and the damping not negative"
    )]
    Unstable {
        /// The mesh stiffness of the linearisation (N/m).
        mesh_stiffness_n_per_m: f64,
        /// The friction coefficient in use.
        friction_coeff: f64,
        /// The mesh damping ratio in use.
        mesh_damping_ratio: f64,
        /// Real part of the growing eigenvalue (1/s).
        growth_rate_per_s: f64,
        /// Its frequency (Hz).
        frequency_hz: f64,
    },
}
