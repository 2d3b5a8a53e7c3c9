//! Static transmission error from runout and pitch errors, added to any mesh excitation.

use std::f64::consts::TAU;

use super::DynamicsError;
use super::excitation::{MeshExcitation, MeshState};
use crate::range::{finite, positive, within};

/// Geometric errors that shift the flanks along the line of action, independent of load.
///
/// Static transmission error added (m, along the line of action), with pinion angle theta_p and
/// the kinematic gear angle `theta_g = theta_p z_p / z_g`:
///
/// `e = E_p sin(theta_p + phi_p) + E_g sin(theta_g + phi_g) + P_p[j_p] + P_g[j_g]`
///
/// - E_p, E_g: runout (eccentricity of each gear's pitch circle, m) projected on the line of
///   action, so it recurs once per revolution of its gear; phi_p, phi_g its phase (rad).
/// - P_p, P_g: pitch error of each tooth (m, along the line of action), for the tooth whose
///   mesh cycle is running, `j_p = floor(z_p theta_p / 2 pi) mod z_p` and
///   `j_g = floor(z_p theta_p / 2 pi) mod z_g` (the gear tooth that meets the pinion in
///   cycle n is n mod z_g). The pitch error is piecewise constant: its jump between teeth
///   reaches the mesh force through the stiffness term, its rate is not added to the damping
///   term (a step has no finite rate).
///
/// Profile errors and tooth modifications vary inside a mesh cycle and belong to the stiffness
/// table (`crate::stiffness`), which returns them in its own static TE.
#[derive(Debug, Clone, PartialEq)]
pub struct GeometricErrors {
    /// Pinion runout E_p projected on the line of action (m).
    pub pinion_runout_m: f64,
    /// Phase phi_p of the pinion runout (rad).
    pub pinion_runout_phase_rad: f64,
    /// Gear runout E_g projected on the line of action (m).
    pub gear_runout_m: f64,
    /// Phase phi_g of the gear runout (rad).
    pub gear_runout_phase_rad: f64,
    /// Pitch error per pinion tooth (m); empty for none, else z_p entries.
    pub pinion_pitch_errors_m: Vec<f64>,
    /// Pitch error per gear tooth (m); empty for none, else z_g entries.
    pub gear_pitch_errors_m: Vec<f64>,
}

/// A mesh excitation with [`GeometricErrors`] added to its static transmission error.
#[derive(Debug, Clone, PartialEq)]
pub struct WithGeometricErrors<E: MeshExcitation> {
    inner: E,
    errors: GeometricErrors,
    pinion_teeth: u32,
    gear_teeth: u32,
}

impl<E: MeshExcitation> WithGeometricErrors<E> {
    /// Adds `errors` to `inner` for a pair of `pinion_teeth` / `gear_teeth` teeth. Pitch error
    /// tables must be empty or hold one value per tooth; all values must be finite.
    ///
    /// ```
    /// use gearcm::dynamics::{ConstantMesh, GeometricErrors, WithGeometricErrors};
    /// let errors = GeometricErrors {
    ///     pinion_runout_m: 10e-6, pinion_runout_phase_rad: 0.0,
    ///     gear_runout_m: 0.0, gear_runout_phase_rad: 0.0,
    ///     pinion_pitch_errors_m: vec![], gear_pitch_errors_m: vec![],
    /// };
    /// let mesh = ConstantMesh::new(1.5e9).unwrap();
    /// assert!(WithGeometricErrors::new(mesh, errors.clone(), 22, 133).is_ok());
    /// let wrong = GeometricErrors { pinion_pitch_errors_m: vec![1e-6; 3], ..errors };
    /// assert!(WithGeometricErrors::new(mesh, wrong, 22, 133).is_err());
    /// ```
    pub fn new(
        inner: E,
        errors: GeometricErrors,
        pinion_teeth: u32,
        gear_teeth: u32,
    ) -> Result<Self, DynamicsError> {
        positive("tooth count", f64::from(pinion_teeth.min(gear_teeth)))?;
        for (name, table, teeth) in [
            (
                "pinion pitch error table length",
                &errors.pinion_pitch_errors_m,
                pinion_teeth,
            ),
            (
                "gear pitch error table length",
                &errors.gear_pitch_errors_m,
                gear_teeth,
            ),
        ] {
            within(
                name,
                table.len() as f64,
                table.is_empty() || table.len() == teeth as usize,
                "0 or the number of teeth of that gear",
            )?;
        }
        let scalars = [
            ("pinion runout", errors.pinion_runout_m),
            ("pinion runout phase", errors.pinion_runout_phase_rad),
            ("gear runout", errors.gear_runout_m),
            ("gear runout phase", errors.gear_runout_phase_rad),
        ];
        let tables = errors
            .pinion_pitch_errors_m
            .iter()
            .map(|v| ("pinion pitch error", *v))
            .chain(
                errors
                    .gear_pitch_errors_m
                    .iter()
                    .map(|v| ("gear pitch error", *v)),
            );
        for (name, value) in scalars.into_iter().chain(tables) {
            finite(name, value)?;
        }
        Ok(Self {
            inner,
            errors,
            pinion_teeth,
            gear_teeth,
        })
    }

    /// The static transmission error added at pinion angle `theta_p_rad` (m) and its
    /// derivative with respect to the pinion angle (m/rad, runout only).
    #[inline]
    pub fn added_te(&self, theta_p_rad: f64) -> (f64, f64) {
        let e = &self.errors;
        let ratio = f64::from(self.pinion_teeth) / f64::from(self.gear_teeth);
        let theta_g = theta_p_rad * ratio;
        let mut te = e.pinion_runout_m * (theta_p_rad + e.pinion_runout_phase_rad).sin()
            + e.gear_runout_m * (theta_g + e.gear_runout_phase_rad).sin();
        let slope = e.pinion_runout_m * (theta_p_rad + e.pinion_runout_phase_rad).cos()
            + e.gear_runout_m * ratio * (theta_g + e.gear_runout_phase_rad).cos();
        let cycle = (theta_p_rad * f64::from(self.pinion_teeth) / TAU).floor() as i64;
        if !e.pinion_pitch_errors_m.is_empty() {
            te += e.pinion_pitch_errors_m[cycle.rem_euclid(i64::from(self.pinion_teeth)) as usize];
        }
        if !e.gear_pitch_errors_m.is_empty() {
            te += e.gear_pitch_errors_m[cycle.rem_euclid(i64::from(self.gear_teeth)) as usize];
        }
        (te, slope)
    }
}

impl<E: MeshExcitation> MeshExcitation for WithGeometricErrors<E> {
    #[inline]
    fn at(&self, theta_p_rad: f64) -> MeshState {
        let mut state = self.inner.at(theta_p_rad);
        let (te, slope) = self.added_te(theta_p_rad);
        state.static_te_m += te;
        state.static_te_slope_m_per_rad += slope;
        state
    }
    fn mean_stiffness_n_per_m(&self) -> f64 {
        self.inner.mean_stiffness_n_per_m()
    }
    fn max_stiffness_n_per_m(&self) -> f64 {
        self.inner.max_stiffness_n_per_m()
    }
    fn pinion_teeth(&self) -> Option<u32> {
        Some(self.pinion_teeth)
    }
}
