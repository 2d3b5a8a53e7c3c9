//! Compliance of one tooth by the potential-energy method, integrated along the real profile.
//!
//! The tooth is a cantilever of variable section along its centreline `x`, clamped at the root
//! point `x0` (where the profile meets the root circle), loaded at the contact point
//! `(x_c, h_c)` by a unit force along the line of action. The load angle `a1` is the angle
//! between the line of action and the normal to the centreline: `a1 = phi_c - psi_c`, `phi_c` the
//! pressure angle at the contact radius and `psi_c` its polar half angle. With the section
//! thickness `t(x)` (`2 h(x)` for a healthy tooth), `I = t^3 L / 12`, `A = t L`:
//!
//! * bending `1/k_b = int [(x_c - x) cos a1 - h_c sin a1]^2 / (E I) dx`,
//! * shear `1/k_s = int 1.2 cos^2 a1 / (G A) dx`,
//! * axial compression `1/k_a = int sin^2 a1 / (E A) dx`,
//!
//! all from `x0` to `x_c`. With `u = x - x0` and the moments `J_n = int u^n 12/t^3 dx`,
//! `K = int 1/t dx`, the bending term is `[a^2 J0 - 2 a C J1 + C^2 J2] / (E L)` with
//! `a = u_c C - h_c S`, `C = cos a1`, `S = sin a1`: the moments are accumulated once per tooth
//! on Gauss-Legendre panels and each contact position adds only its last partial panel.
//!
//! Seed 000 writes the same integrals in the involute parameter (its equations for `1/k_b`,
//! `1/k_s`, `1/k_a`); integrating in `x` along the generated profile is the same physics and
//! covers the fillet of either root case.
//!
//! Fillet foundation (Sainsot, Velex, Duverger 2004, J. Mech. Des. 126:748-752):
//! `1/k_f = cos^2 a1 / (E L) [L* (u_f/S_f)^2 + M* (u_f/S_f) + P* (1 + Q* tan^2 a1)]`, with the
//! definitions used here:
//! * `u_f`: distance along the centreline from the root circle (radius `r_f`, on the
//!   centreline) to where the line of action crosses the centreline, `x_c - h_c tan a1 - r_f`;
//! * `S_f = 2 r_f theta_f`, the arc thickness of the tooth on the root circle;
//! * `theta_f`: half the angle the tooth subtends at the root circle
//!   ([`ToothProfile::root_half_angle_rad`]), i.e. from the centreline to where the fillet meets
//!   the root circle;
//! * `h_fi = r_f / r_int`, `r_int` the bore radius.
//!
//! A ring's tooth (an internal gear, [`ToothProfile::internal`]) is the same cantilever
//! turned inside out: clamped at its root circle outside, thicker toward the root, loaded at
//! the load angle `a1 = phi_c + psi_c` (see [`ToothTable::compliance`]); its foundation is
//! Sainsot's formula with `h_fi` from [`ring_foundation_ratio`].
//!
//! Seed 000 writes `cos^2 beta` and `tan^2 phi_1` in this formula; both are the load angle `a1`
//! in Sainsot's paper, which is the form used here.

use crate::geometry::ToothProfile;

/// Gauss-Legendre nodes and weights on `[-1, 1]` for `n` points (Golub-Welsch free: Newton on
/// the Legendre polynomial, accurate to machine precision for n <= 64).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut nodes = vec![0.0; n];
    let mut weights = vec![0.0; n];
    for i in 0..n {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 0 { 1.0 } else { p1 };
            let pn1 = if n == 1 { 1.0 } else { p0 };
            dp = n as f64 * (x * pn - pn1) / (x * x - 1.0);
            let dx = pn / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        nodes[i] = x;
        weights[i] = 2.0 / ((1.0 - x * x) * dp * dp);
    }
    (nodes, weights)
}

/// Quadrature settings of the tooth integrals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quadrature {
    /// Gauss-Legendre panels along the fillet.
    pub fillet_panels: usize,
    /// Gauss-Legendre panels along the involute.
    pub involute_panels: usize,
    /// Points per panel.
    pub order: usize,
}

impl Default for Quadrature {
    fn default() -> Self {
        Quadrature {
            fillet_panels: 8,
            involute_panels: 24,
            order: 6,
        }
    }
}

impl Quadrature {
    /// The same settings with twice the points (for convergence checks).
    pub fn doubled(self) -> Quadrature {
        Quadrature {
            fillet_panels: 2 * self.fillet_panels,
            involute_panels: 2 * self.involute_panels,
            order: self.order,
        }
    }
}

/// Section of the tooth: which part of its thickness carries load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Section {
    /// Full thickness `2 h(x)`.
    Healthy,
    /// Root crack on the loaded flank, starting at the 30-degree tangent point of the fillet
    /// ([`ToothProfile::crack_start_point`]): the cracked side carries only `min(h(x), h_q)`
    /// where `h_q = h_start - q sin nu` is the distance from the crack tip to the centreline (the
    /// straight limiting line of Tian 2004 and Wu, Zuo, Parey 2008, J. Sound Vib. 317:608-624,
    /// used by Chen and Shao 2011, Eng. Fail. Anal. 18:2149-2164, for a crack that does not pass
    /// the centreline). The shift of the neutral axis is neglected as in those papers.
    Cracked {
        /// Distance from the crack tip to the centreline (m).
        tip_half_thickness_m: f64,
    },
}

impl Section {
    fn thickness(self, h: f64) -> f64 {
        match self {
            Section::Healthy => 2.0 * h,
            Section::Cracked {
                tip_half_thickness_m,
            } => h + h.min(tip_half_thickness_m),
        }
    }
}

/// Tooth compliance split into its potential-energy terms (m/N for a face width of 1 m, so
/// divide by the face width).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct ToothCompliance {
    /// Bending compliance times face width (m^2/N).
    pub bending: f64,
    /// Shear compliance times face width (m^2/N).
    pub shear: f64,
    /// Axial-compression compliance times face width (m^2/N).
    pub axial: f64,
    /// Fillet-foundation compliance times face width (m^2/N).
    pub foundation: f64,
}

impl ToothCompliance {
    /// Sum of the terms (m^2/N).
    pub fn total(&self) -> f64 {
        self.bending + self.shear + self.axial + self.foundation
    }
}

/// Sainsot's coefficient table `X* = A/theta_f^2 + B h_fi^2 + C h_fi/theta_f + D/theta_f + E h_fi + F`
/// for `L*, M*, P*, Q*` (Sainsot, Velex, Duverger 2004, Table 1).
pub const SAINSOT: [[f64; 6]; 4] = [
    [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
    [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],
    [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
    [
        -6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904,
    ],
];

/// Lower edge of the range of `h_fi` over which Sainsot's coefficients were fitted.
pub const SAINSOT_H_FI_MIN: f64 = 1.4;
/// Upper edge of that range.
pub const SAINSOT_H_FI_MAX: f64 = 7.0;

/// The `h_fi` gearcm puts into Sainsot's formula for a ring's tooth: the mirror of the external
/// body's ratio, rim outer radius over root radius `r_o / r_f`, held inside the fitted range
/// `1.4..7`.
///
/// Sainsot, Velex and Duverger (2004) fitted the foundation of a tooth on an annulus held at its
/// inner circle (the bore), `h_fi = r_f / r_int`; a ring's tooth sits on an annulus held at its
/// outer circle. gearcm takes the mirror image: the ring's tooth on a rim clamped at `r_o`, with
/// the clamped circle's ratio to the root circle `r_o / r_f` in the place of `r_f / r_int`. A
/// thin rim gives a ratio below the fitted range (seed 001's ring: 125 / 113.92 = 1.097); the
/// fit's edge 1.4 is used then, the thinnest body the fit covers. In Sainsot's fit the foundation
/// compliance grows with `h_fi` (a clamped circle nearer the root stiffens the root), so the edge
/// overstates the compliance of a rim clamped at `r_o`. Not modelled: the bending of a thin
/// ring's rim between its supports, a deformation of the whole rim that Chen and Shao 2013
/// (Mech. Mach. Theory 69:1-12) add as a separate spring; a rigidly held ring has none.
pub fn ring_foundation_ratio(root_radius_m: f64, rim_outer_radius_m: f64) -> f64 {
    (rim_outer_radius_m / root_radius_m).clamp(SAINSOT_H_FI_MIN, SAINSOT_H_FI_MAX)
}

/// Evaluates `L*, M*, P*, Q*` for `h_fi = r_f / r_int` and `theta_f` (rad).
pub fn sainsot_coefficients(h_fi: f64, theta_f: f64) -> [f64; 4] {
    SAINSOT.map(|[a, b, c, d, e, f]| {
        a / (theta_f * theta_f) + b * h_fi * h_fi + c * h_fi / theta_f + d / theta_f + e * h_fi + f
    })
}

/// Precomputed beam moments of one tooth (one per distinct tooth: healthy or faulty).
#[derive(Debug, Clone)]
pub struct ToothTable {
    profile: ToothProfile,
    section: Section,
    x0: f64,
    youngs_modulus_pa: f64,
    shear_modulus_pa: f64,
    foundation: [f64; 4],
    root_radius_m: f64,
    root_arc_m: f64,
    /// Panel boundaries on the involute (radius, m).
    radii: Vec<f64>,
    /// Cumulative [J0, J1, J2, K] at each panel boundary (from the root).
    cumulative: Vec<[f64; 4]>,
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

impl ToothTable {
    /// Builds the table for a tooth profile, material constants, bore radius (the rim's outer
    /// radius for a ring's tooth) and section.
    pub fn new(
        profile: &ToothProfile,
        youngs_modulus_pa: f64,
        shear_modulus_pa: f64,
        bore_radius_m: f64,
        section: Section,
        quadrature: Quadrature,
    ) -> ToothTable {
        let (nodes, weights) = gauss_legendre(quadrature.order);
        let (x0, _) = profile.root_point();
        let internal = profile.internal;
        let mut acc = [0.0; 4];
        let integrand = |x: f64, h: f64, dx: f64, acc: &mut [f64; 4], w: f64| {
            let t = section.thickness(h);
            // A ring's tooth runs from its root (outside) inward: the distance from the root is
            // `x0 - x` and the measure `-dx` (the radius falls from root to tip).
            let (u, dx) = if internal {
                (x0 - x, -dx)
            } else {
                (x - x0, dx)
            };
            let inv_i = 12.0 / (t * t * t);
            acc[0] += w * inv_i * dx;
            acc[1] += w * inv_i * u * dx;
            acc[2] += w * inv_i * u * u * dx;
            acc[3] += w * dx / t;
        };
        if profile.has_fillet() {
            let n = quadrature.fillet_panels;
            for p in 0..n {
                let (t0, t1) = (p as f64 / n as f64, (p + 1) as f64 / n as f64);
                let half = 0.5 * (t1 - t0);
                for (&xi, &wi) in nodes.iter().zip(&weights) {
                    let t = t0 + half * (xi + 1.0);
                    let (x, h) = profile.fillet_point(t);
                    // dx/dt by a central difference (the trochoid is smooth; step 1e-6 of the
                    // parameter range gives ~1e-10 relative error).
                    let eps = 1e-6;
                    let (xa, _) = profile.fillet_point((t - eps).max(0.0));
                    let (xb, _) = profile.fillet_point((t + eps).min(1.0));
                    let dxdt = (xb - xa) / ((t + eps).min(1.0) - (t - eps).max(0.0));
                    integrand(x, h, dxdt, &mut acc, wi * half);
                }
            }
        }
        let n = quadrature.involute_panels;
        let r0 = profile.form_radius_m;
        let r1 = profile.tip_radius_m;
        let mut radii = Vec::with_capacity(n + 1);
        let mut cumulative = Vec::with_capacity(n + 1);
        radii.push(r0);
        cumulative.push(acc);
        for p in 0..n {
            let (a, b) = (
                r0 + (r1 - r0) * p as f64 / n as f64,
                r0 + (r1 - r0) * (p + 1) as f64 / n as f64,
            );
            let half = 0.5 * (b - a);
            for (&xi, &wi) in nodes.iter().zip(&weights) {
                let (x, h, dxdr) = profile.involute_point(a + half * (xi + 1.0));
                integrand(x, h, dxdr, &mut acc, wi * half);
            }
            radii.push(b);
            cumulative.push(acc);
        }
        let r_f = profile.root_radius_m;
        let theta_f = profile.root_half_angle_rad;
        let h_fi = if internal {
            ring_foundation_ratio(r_f, bore_radius_m)
        } else {
            r_f / bore_radius_m
        };
        ToothTable {
            profile: profile.clone(),
            section,
            x0,
            youngs_modulus_pa,
            shear_modulus_pa,
            foundation: sainsot_coefficients(h_fi, theta_f),
            root_radius_m: r_f,
            root_arc_m: 2.0 * r_f * theta_f,
            radii,
            cumulative,
            nodes,
            weights,
        }
    }

    /// Compliance terms (times face width) for contact at radius `r_c` on the involute.
    pub fn compliance(&self, contact_radius_m: f64) -> ToothCompliance {
        let p = &self.profile;
        if p.internal {
            return self.internal_compliance(contact_radius_m);
        }
        let r_c =
            contact_radius_m.clamp(self.radii[0], *self.radii.last().unwrap_or(&p.tip_radius_m));
        let (x_c, h_c, _) = p.involute_point(r_c);
        let phi_c = (p.base_radius_m / r_c).min(1.0).acos();
        let psi_c = p.half_angle_involute(r_c);
        let a1 = phi_c - psi_c;
        // Moments up to r_c: cumulative to the panel start plus the partial panel.
        let k = match self.radii.binary_search_by(|r| r.total_cmp(&r_c)) {
            Ok(i) => i.min(self.radii.len() - 1),
            Err(i) => i.saturating_sub(1),
        };
        let mut m = self.cumulative[k];
        let a = self.radii[k];
        if r_c > a {
            let half = 0.5 * (r_c - a);
            for (&xi, &wi) in self.nodes.iter().zip(&self.weights) {
                let (x, h, dxdr) = p.involute_point(a + half * (xi + 1.0));
                let t = self.section.thickness(h);
                let u = x - self.x0;
                let w = wi * half * dxdr;
                let inv_i = 12.0 / (t * t * t);
                m[0] += w * inv_i;
                m[1] += w * inv_i * u;
                m[2] += w * inv_i * u * u;
                m[3] += w / t;
            }
        }
        let u_c = x_c - self.x0;
        self.terms(m, u_c, h_c, a1, x_c - h_c * a1.tan() - self.root_radius_m)
    }

    /// [`Self::compliance`] of a ring's tooth: the panels run from the root circle (outside)
    /// in to the tip circle, the distance from the root is `x0 - x`, the load angle is
    /// `a1 = phi_c + psi_c` (the tooth force has the component `sin a1` along the centreline
    /// toward the root, so it compresses the tooth as on an external gear, and `cos a1` across
    /// it) and the line of action crosses the centreline at `x_c + h_c tan a1`, so
    /// `u_f = r_f - x_c - h_c tan a1`. With those the bending moment at distance `u` from the
    /// root is `(u_c - u) cos a1 - h_c sin a1`, the external tooth's form.
    fn internal_compliance(&self, contact_radius_m: f64) -> ToothCompliance {
        let p = &self.profile;
        let root = self.radii[0];
        let tip = *self.radii.last().unwrap_or(&p.tip_radius_m);
        let r_c = contact_radius_m.clamp(tip, root);
        let (x_c, h_c, _) = p.involute_point(r_c);
        let phi_c = (p.base_radius_m / r_c).min(1.0).acos();
        let psi_c = p.half_angle_involute(r_c);
        let a1 = phi_c + psi_c;
        // The radii fall from the root: the last panel boundary at or outside r_c.
        let k = self
            .radii
            .partition_point(|&r| r >= r_c)
            .saturating_sub(1)
            .min(self.radii.len() - 1);
        let mut m = self.cumulative[k];
        let a = self.radii[k];
        if r_c < a {
            let half = 0.5 * (r_c - a);
            for (&xi, &wi) in self.nodes.iter().zip(&self.weights) {
                let (x, h, dxdr) = p.involute_point(a + half * (xi + 1.0));
                let t = self.section.thickness(h);
                let u = self.x0 - x;
                let w = -(wi * half * dxdr);
                let inv_i = 12.0 / (t * t * t);
                m[0] += w * inv_i;
                m[1] += w * inv_i * u;
                m[2] += w * inv_i * u * u;
                m[3] += w / t;
            }
        }
        let u_c = self.x0 - x_c;
        self.terms(m, u_c, h_c, a1, self.root_radius_m - x_c - h_c * a1.tan())
    }

    /// The four terms from the beam moments `m` up to the contact, the contact's distance from
    /// the root `u_c` and half-thickness `h_c`, the load angle `a1` and the foundation's `u_f`.
    fn terms(&self, m: [f64; 4], u_c: f64, h_c: f64, a1: f64, u_f: f64) -> ToothCompliance {
        let (s, c) = a1.sin_cos();
        let arm = u_c * c - h_c * s;
        let e = self.youngs_modulus_pa;
        let bending = (arm * arm * m[0] - 2.0 * arm * c * m[1] + c * c * m[2]) / e;
        let shear = 1.2 * c * c * m[3] / self.shear_modulus_pa;
        let axial = s * s * m[3] / e;
        let ratio = u_f / self.root_arc_m;
        let [l, mm, pp, q] = self.foundation;
        let foundation =
            c * c / e * (l * ratio * ratio + mm * ratio + pp * (1.0 + q * a1.tan().powi(2)));
        ToothCompliance {
            bending,
            shear,
            axial,
            foundation,
        }
    }

    /// The profile this table was built on.
    pub fn profile(&self) -> &ToothProfile {
        &self.profile
    }
}
