//! The 6-DOF lumped-parameter spur pair: parameters, validation and the linearised model.

use nalgebra::{DMatrix, SMatrix, SymmetricEigen};

use super::DynamicsError;
use crate::range::{non_negative, positive, within};
use crate::units::{hz_from_rad_per_s, m_from_mm, rad_from_deg};

/// Number of degrees of freedom: pinion and gear rotation, translation along the line of action
/// (x) and across it (y) of each gear.
pub const DOF: usize = 6;

/// Physical parameters of a spur pair, all SI.
///
/// Bearing stiffness and damping act alike along and across the line of action.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpurPairParams {
    /// Pinion mass m_p (kg).
    pub pinion_mass_kg: f64,
    /// Gear mass m_g (kg).
    pub gear_mass_kg: f64,
    /// Pinion polar moment of inertia I_p (kg m^2).
    pub pinion_inertia_kg_m2: f64,
    /// Gear polar moment of inertia I_g (kg m^2).
    pub gear_inertia_kg_m2: f64,
    /// Pinion base radius r_bp (m).
    pub pinion_base_radius_m: f64,
    /// Gear base radius r_bg (m).
    pub gear_base_radius_m: f64,
    /// Pinion bearing stiffness k_bp (N/m), each direction.
    pub pinion_bearing_stiffness_n_per_m: f64,
    /// Gear bearing stiffness k_bg (N/m), each direction.
    pub gear_bearing_stiffness_n_per_m: f64,
    /// Pinion bearing damping c_bp (N s/m), each direction.
    pub pinion_bearing_damping_n_s_per_m: f64,
    /// Gear bearing damping c_bg (N s/m), each direction.
    pub gear_bearing_damping_n_s_per_m: f64,
    /// Mesh damping ratio zeta: c_m = 2 zeta sqrt(k_mean m_e).
    pub mesh_damping_ratio: f64,
    /// Coulomb friction coefficient mu between the flanks (dimensionless).
    pub friction_coeff: f64,
    /// Roll position of the pitch point along the line of action, from the pinion base tangent
    /// point (m): `r_bp tan(alpha_w)` for operating pressure angle alpha_w.
    pub pitch_point_roll_m: f64,
}

impl SpurPairParams {
    /// Parameters of a built pair geometry (masses, inertias, base radii, pitch point), with
    /// the bearing and damping values that the geometry does not hold.
    pub fn from_pair(
        pair: &crate::geometry::PairGeometry,
        bearing_stiffness_n_per_m: f64,
        bearing_damping_n_s_per_m: f64,
        mesh_damping_ratio: f64,
        friction_coeff: f64,
    ) -> Self {
        Self {
            pinion_mass_kg: pair.pinion.mass_kg,
            gear_mass_kg: pair.gear.mass_kg,
            pinion_inertia_kg_m2: pair.pinion.inertia_kg_m2,
            gear_inertia_kg_m2: pair.gear.inertia_kg_m2,
            pinion_base_radius_m: pair.pinion.base_radius_m,
            gear_base_radius_m: pair.gear.base_radius_m,
            pinion_bearing_stiffness_n_per_m: bearing_stiffness_n_per_m,
            gear_bearing_stiffness_n_per_m: bearing_stiffness_n_per_m,
            pinion_bearing_damping_n_s_per_m: bearing_damping_n_s_per_m,
            gear_bearing_damping_n_s_per_m: bearing_damping_n_s_per_m,
            mesh_damping_ratio,
            friction_coeff,
            pitch_point_roll_m: pair.pitch_point_m,
        }
    }

    /// The spur pair of seed 000, Table 1: z 22/133, m 5 mm, pressure angle 20 deg (unshifted, so
    /// the operating pressure angle is 20 deg), masses 3.08 / 147.61 kg, bearing stiffness
    /// 1e10 N/m. Base radii `m z cos(20 deg) / 2` = 51.68 mm and 312.45 mm.
    ///
    /// Inertias: the paper prints 6.66e-9 kg m^2 for the pinion, a typo (0.5 m r^2 for 3.08 kg at
    /// the 55 mm pitch radius is 4.66e-3 kg m^2, which is used here); the gear's 8.936 kg m^2 is
    /// taken as printed. The paper gives no bearing damping, no friction coefficient and several
    /// damping ratios (0.07 to 0.1), so the caller chooses them.
    pub fn seed_000(
        bearing_damping_n_s_per_m: f64,
        mesh_damping_ratio: f64,
        friction_coeff: f64,
    ) -> Self {
        let alpha = rad_from_deg(20.0);
        let module_m = m_from_mm(5.0);
        let pinion_base_radius_m = module_m * 22.0 * alpha.cos() / 2.0;
        Self {
            pinion_mass_kg: 3.08,
            gear_mass_kg: 147.61,
            pinion_inertia_kg_m2: 4.66e-3,
            gear_inertia_kg_m2: 8.936,
            pinion_base_radius_m,
            gear_base_radius_m: module_m * 133.0 * alpha.cos() / 2.0,
            pinion_bearing_stiffness_n_per_m: 1e10,
            gear_bearing_stiffness_n_per_m: 1e10,
            pinion_bearing_damping_n_s_per_m: bearing_damping_n_s_per_m,
            gear_bearing_damping_n_s_per_m: bearing_damping_n_s_per_m,
            mesh_damping_ratio,
            friction_coeff,
            pitch_point_roll_m: pinion_base_radius_m * alpha.tan(),
        }
    }
}

/// A validated spur pair model.
///
/// Coordinates (all measured from the rigid-body reference motion, see the module docs):
/// `q = [phi_p, phi_g, x_p, x_g, y_p, y_g]` in rad, rad, m, m, m, m.
#[derive(Debug, Clone, PartialEq)]
pub struct SpurPairModel {
    params: SpurPairParams,
    mass: [f64; DOF],
    line_of_action_length_m: f64,
}

impl SpurPairModel {
    /// Validates `params` and builds the model.
    ///
    /// Masses, inertias, base radii, bearing stiffnesses and the pitch-point roll position must be
    /// finite and positive (a zero bearing stiffness leaves a translation without restoring force
    /// and the mesh force would push it away without bound); damping, damping ratio and friction
    /// must be finite and not negative (negative damping feeds energy in); the friction
    /// coefficient must be below 1 (lubricated steel flanks run at 0.03 to 0.1).
    ///
    /// ```
    /// use gearcm::dynamics::{SpurPairModel, SpurPairParams};
    /// let params = SpurPairParams::seed_000(1e3, 0.07, 0.05);
    /// assert!(SpurPairModel::new(params).is_ok());
    /// let unstable = SpurPairParams { mesh_damping_ratio: -0.1, ..params };
    /// assert!(SpurPairModel::new(unstable).is_err());
    /// ```
    pub fn new(params: SpurPairParams) -> Result<Self, DynamicsError> {
        positive("pinion mass", params.pinion_mass_kg)?;
        positive("gear mass", params.gear_mass_kg)?;
        positive("pinion inertia", params.pinion_inertia_kg_m2)?;
        positive("gear inertia", params.gear_inertia_kg_m2)?;
        positive("pinion base radius", params.pinion_base_radius_m)?;
        positive("gear base radius", params.gear_base_radius_m)?;
        positive(
            "pinion bearing stiffness",
            params.pinion_bearing_stiffness_n_per_m,
        )?;
        positive(
            "gear bearing stiffness",
            params.gear_bearing_stiffness_n_per_m,
        )?;
        non_negative(
            "pinion bearing damping",
            params.pinion_bearing_damping_n_s_per_m,
        )?;
        non_negative(
            "gear bearing damping",
            params.gear_bearing_damping_n_s_per_m,
        )?;
        non_negative("mesh damping ratio", params.mesh_damping_ratio)?;
        non_negative("friction coefficient", params.friction_coeff)?;
        positive("pitch point roll position", params.pitch_point_roll_m)?;
        within(
            "friction coefficient",
            params.friction_coeff,
            params.friction_coeff < 1.0,
            "below 1 (lubricated steel flanks run at 0.03 to 0.1)",
        )?;
        let p = &params;
        Ok(Self {
            mass: [
                p.pinion_inertia_kg_m2,
                p.gear_inertia_kg_m2,
                p.pinion_mass_kg,
                p.gear_mass_kg,
                p.pinion_mass_kg,
                p.gear_mass_kg,
            ],
            // The pitch point divides T1 T2 in the ratio r_bp : r_bg (similar triangles).
            line_of_action_length_m: p.pitch_point_roll_m
                * (p.pinion_base_radius_m + p.gear_base_radius_m)
                / p.pinion_base_radius_m,
            params,
        })
    }

    /// The parameters the model was built from.
    #[inline]
    pub fn params(&self) -> &SpurPairParams {
        &self.params
    }

    /// Diagonal of the mass matrix `[I_p, I_g, m_p, m_g, m_p, m_g]`.
    #[inline]
    pub fn mass_diagonal(&self) -> [f64; DOF] {
        self.mass
    }

    /// Diagonal of the bearing stiffness matrix `[0, 0, k_bp, k_bg, k_bp, k_bg]` (N/m).
    pub fn bearing_stiffness_diagonal(&self) -> [f64; DOF] {
        let p = &self.params;
        [
            0.0,
            0.0,
            p.pinion_bearing_stiffness_n_per_m,
            p.gear_bearing_stiffness_n_per_m,
            p.pinion_bearing_stiffness_n_per_m,
            p.gear_bearing_stiffness_n_per_m,
        ]
    }

    /// Diagonal of the bearing damping matrix `[0, 0, c_bp, c_bg, c_bp, c_bg]` (N s/m).
    pub fn bearing_damping_diagonal(&self) -> [f64; DOF] {
        let p = &self.params;
        [
            0.0,
            0.0,
            p.pinion_bearing_damping_n_s_per_m,
            p.gear_bearing_damping_n_s_per_m,
            p.pinion_bearing_damping_n_s_per_m,
            p.gear_bearing_damping_n_s_per_m,
        ]
    }

    /// The mesh projection vector `g`: the deflection is `d = g . q - e` with
    /// `g = [r_bp, -r_bg, 1, -1, 0, 0]`.
    #[inline]
    pub fn mesh_projection(&self) -> [f64; DOF] {
        [
            self.params.pinion_base_radius_m,
            -self.params.gear_base_radius_m,
            1.0,
            -1.0,
            0.0,
            0.0,
        ]
    }

    /// Equivalent torsional mass along the line of action (kg):
    /// `m_e = I_p I_g / (I_p r_bg^2 + I_g r_bp^2)`.
    pub fn equivalent_mass_kg(&self) -> f64 {
        let p = &self.params;
        p.pinion_inertia_kg_m2 * p.gear_inertia_kg_m2
            / (p.pinion_inertia_kg_m2 * p.gear_base_radius_m.powi(2)
                + p.gear_inertia_kg_m2 * p.pinion_base_radius_m.powi(2))
    }

    /// Mesh damping coefficient (N s/m): `c_m = 2 zeta sqrt(k_mean m_e)`.
    pub fn mesh_damping_n_s_per_m(&self, mean_stiffness_n_per_m: f64) -> f64 {
        2.0 * self.params.mesh_damping_ratio
            * (mean_stiffness_n_per_m * self.equivalent_mass_kg()).sqrt()
    }

    /// Length of the line of action between the two base tangent points T1 T2 (m).
    #[inline]
    pub fn line_of_action_length_m(&self) -> f64 {
        self.line_of_action_length_m
    }

    /// Linearised stiffness matrix with mesh stiffness `k` and no friction:
    /// `K = K_b + k g g^T`.
    pub fn stiffness_matrix(&self, mesh_stiffness_n_per_m: f64) -> SMatrix<f64, DOF, DOF> {
        let g = nalgebra::SVector::<f64, DOF>::from(self.mesh_projection());
        SMatrix::<f64, DOF, DOF>::from_diagonal(&self.bearing_stiffness_diagonal().into())
            + g * g.transpose() * mesh_stiffness_n_per_m
    }

    /// Checks that the linearised model with friction is not unstable.
    ///
    /// Friction makes the linearised matrices non-symmetric (`K = K_b + k w g^T`), so symmetry
    /// no longer guarantees stability. The y motion does not feed back into the mesh
    /// deflection, and a scan of mu in [0, 1) and contact rolls from -2 m to 3 m on the seed 000
    /// pair found no growing mode, so for validated parameters this check is a safety net
    /// against a bad stiffness (zero or negative) from an excitation. The check builds the first-order system with mesh
    /// stiffness `k`, mesh damping `c`, extra diagonal stiffness and damping `extra_k`,
    /// `extra_c` (the speed governor) and a single contact at `contact_roll_m`, and returns an
    /// error if any eigenvalue has a real part above `1e-6 max|lambda|` (a growth time constant
    /// a million times the period of the fastest mode; below that the real part is the
    /// rounding of the double zero eigenvalue of the free rotation, of order
    /// `sqrt(eps max|lambda|^2)`).
    pub fn check_linear_stability(
        &self,
        mesh_stiffness_n_per_m: f64,
        mesh_damping_n_s_per_m: f64,
        extra_k: [f64; DOF],
        extra_c: [f64; DOF],
        contact_roll_m: f64,
    ) -> Result<(), DynamicsError> {
        let p = &self.params;
        let lambda = (contact_roll_m - p.pitch_point_roll_m).signum();
        let mu = p.friction_coeff;
        let w = [
            p.pinion_base_radius_m + mu * lambda * contact_roll_m,
            -p.gear_base_radius_m - mu * lambda * (self.line_of_action_length_m - contact_roll_m),
            1.0,
            -1.0,
            mu * lambda,
            -mu * lambda,
        ];
        let g = self.mesh_projection();
        let kb = self.bearing_stiffness_diagonal();
        let cb = self.bearing_damping_diagonal();
        let n = 2 * DOF;
        let mut a = DMatrix::<f64>::zeros(n, n);
        for i in 0..DOF {
            a[(i, DOF + i)] = 1.0;
            for j in 0..DOF {
                let mut k_ij = w[i] * mesh_stiffness_n_per_m * g[j];
                let mut c_ij = w[i] * mesh_damping_n_s_per_m * g[j];
                if i == j {
                    k_ij += kb[i] + extra_k[i];
                    c_ij += cb[i] + extra_c[i];
                }
                a[(DOF + i, j)] = -k_ij / self.mass[i];
                a[(DOF + i, DOF + j)] = -c_ij / self.mass[i];
            }
        }
        let eigenvalues = a.complex_eigenvalues();
        let spectral_radius = eigenvalues.iter().map(|e| e.norm()).fold(0.0, f64::max);
        for eig in eigenvalues.iter() {
            if eig.re > 1e-6 * spectral_radius {
                return Err(DynamicsError::Unstable {
                    mesh_stiffness_n_per_m,
                    friction_coeff: mu,
                    mesh_damping_ratio: p.mesh_damping_ratio,
                    growth_rate_per_s: eig.re,
                    frequency_hz: hz_from_rad_per_s(eig.im.abs()),
                });
            }
        }
        Ok(())
    }
}

/// Undamped natural frequencies (Hz, ascending, six values) of the linearised model with mesh
/// stiffness `k_mean_n_per_m` and no friction: the square roots of the eigenvalues of
/// `M^-1/2 K M^-1/2` over 2 pi, with `K = K_b + k g g^T` and `M = diag(I_p, I_g, m_p, m_g, m_p,
/// m_g)`. The first value is the rigid-body rotation (0 Hz, returned as computed, a few
/// millihertz of rounding at most); the two translations across the line of action are
/// `sqrt(k_b / m) / 2 pi` since friction is left out.
pub fn natural_frequencies_hz(model: &SpurPairModel, k_mean_n_per_m: f64) -> Vec<f64> {
    let k = model.stiffness_matrix(k_mean_n_per_m);
    let m = model.mass_diagonal();
    let scaled = SMatrix::<f64, DOF, DOF>::from_fn(|i, j| k[(i, j)] / (m[i] * m[j]).sqrt());
    let eigen = SymmetricEigen::new(scaled);
    let mut freqs: Vec<f64> = eigen
        .eigenvalues
        .iter()
        .map(|&lambda| hz_from_rad_per_s(lambda.max(0.0).sqrt()))
        .collect();
    freqs.sort_by(f64::total_cmp);
    freqs
}
