//! The structural path from bearing forces to housing acceleration.

use super::SignalError;
use crate::dynamics::Sample;
use crate::range::{positive, within};
use crate::units::rad_per_s_from_hz;

/// One structural resonance of the housing seen from the sensor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StructuralMode {
    /// Natural frequency f_j (Hz).
    pub frequency_hz: f64,
    /// Modal damping ratio zeta_j (dimensionless).
    pub damping_ratio: f64,
    /// Modal mass m_j seen at the sensor (kg): far above resonance one newton gives 1/m_j m/s^2.
    pub modal_mass_kg: f64,
}

/// Weights of the four bearing force components in the force that drives the housing
/// (dimensionless): for a sensor on the pinion bearing housing at angle psi from the line of
/// action, `pinion_along = cos psi`, `pinion_across = sin psi`, gear weights 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceMix {
    /// Weight of the pinion bearing force along the line of action.
    pub pinion_along: f64,
    /// Weight of the pinion bearing force across the line of action.
    pub pinion_across: f64,
    /// Weight of the gear bearing force along the line of action.
    pub gear_along: f64,
    /// Weight of the gear bearing force across the line of action.
    pub gear_across: f64,
}

impl ForceMix {
    /// Sensor on the pinion bearing housing, measuring at `angle_rad` from the line of action.
    pub fn pinion_bearing(angle_rad: f64) -> Self {
        Self {
            pinion_along: angle_rad.cos(),
            pinion_across: angle_rad.sin(),
            gear_along: 0.0,
            gear_across: 0.0,
        }
    }

    /// The weighted force of `sample` (N).
    #[inline]
    pub fn force_n(&self, sample: &Sample) -> f64 {
        self.pinion_along * sample.pinion_bearing_force_n[0]
            + self.pinion_across * sample.pinion_bearing_force_n[1]
            + self.gear_along * sample.gear_bearing_force_n[0]
            + self.gear_across * sample.gear_bearing_force_n[1]
    }
}

/// A second-order section `y = b0 x + b1 x1 + b2 x2 - a1 y1 - a2 y2` (direct form II
/// transposed).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
    s1: f64,
    s2: f64,
}

impl Biquad {
    #[inline]
    fn process(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.s1;
        self.s1 = self.b[1] * x - self.a[0] * y + self.s2;
        self.s2 = self.b[2] * x - self.a[1] * y;
        y
    }
}

/// Bearing force (N) to housing acceleration (m/s^2) through parallel structural modes.
///
/// Each mode is the accelerance of a single-degree-of-freedom oscillator driven by force,
/// `H_j(s) = s^2 / (m_j (s^2 + 2 zeta_j omega_j s + omega_j^2))`, `omega_j = 2 pi f_j`: zero at
/// DC, `1/(2 zeta_j m_j)` in magnitude at resonance, `1/m_j` far above it. The path is the sum
/// of the modes. Each is discretised by the bilinear transform with pre-warping at its own
/// resonance, `s = K (1 - z^-1)/(1 + z^-1)`, `K = omega_j / tan(omega_j T / 2)`, so the digital
/// filter has the analogue resonance frequency and peak exactly; away from it the digital
/// frequency Omega maps to the analogue `K tan(Omega / 2)`. The result is
/// `b = K^2 [1, -2, 1] / (m_j a_0)`, `a = [2 (omega_j^2 - K^2), K^2 - 2 zeta_j omega_j K +
/// omega_j^2] / a_0`, `a_0 = K^2 + 2 zeta_j omega_j K + omega_j^2`.
#[derive(Debug, Clone, PartialEq)]
pub struct TransferPath {
    sections: Vec<Biquad>,
    modes: Vec<StructuralMode>,
    sample_rate_hz: f64,
}

impl TransferPath {
    /// A path through `modes` (at least one) at sample rate `sample_rate_hz`. Each mode needs a
    /// frequency below the Nyquist frequency, a damping ratio in (0, 1) and a positive modal
    /// mass.
    ///
    /// ```
    /// use gearcm::signal::{StructuralMode, TransferPath};
    /// let mode = StructuralMode { frequency_hz: 3000.0, damping_ratio: 0.05, modal_mass_kg: 20.0 };
    /// assert!(TransferPath::new(&[mode], 50_000.0).is_ok());
    /// let too_high = StructuralMode { frequency_hz: 30_000.0, ..mode };
    /// assert!(TransferPath::new(&[too_high], 50_000.0).is_err());
    /// ```
    pub fn new(modes: &[StructuralMode], sample_rate_hz: f64) -> Result<Self, SignalError> {
        positive("sample rate", sample_rate_hz)?;
        if modes.is_empty() {
            return Err(SignalError::NoModes);
        }
        let t = 1.0 / sample_rate_hz;
        let mut sections = Vec::with_capacity(modes.len());
        for mode in modes {
            let nyquist = 0.5 * sample_rate_hz;
            if !(mode.frequency_hz.is_finite()
                && mode.frequency_hz > 0.0
                && mode.frequency_hz < nyquist)
            {
                return Err(SignalError::ModeAboveNyquist {
                    frequency_hz: mode.frequency_hz,
                    nyquist_hz: nyquist,
                });
            }
            within(
                "structural damping ratio",
                mode.damping_ratio,
                mode.damping_ratio > 0.0 && mode.damping_ratio < 1.0,
                "between 0 and 1, exclusive",
            )?;
            positive("modal mass", mode.modal_mass_kg)?;
            let w = rad_per_s_from_hz(mode.frequency_hz);
            let k = w / (w * t / 2.0).tan();
            let z = mode.damping_ratio;
            let a0 = k * k + 2.0 * z * w * k + w * w;
            let gain = k * k / (mode.modal_mass_kg * a0);
            sections.push(Biquad {
                b: [gain, -2.0 * gain, gain],
                a: [
                    2.0 * (w * w - k * k) / a0,
                    (k * k - 2.0 * z * w * k + w * w) / a0,
                ],
                s1: 0.0,
                s2: 0.0,
            });
        }
        Ok(Self {
            sections,
            modes: modes.to_vec(),
            sample_rate_hz,
        })
    }

    /// The modes of the path.
    pub fn modes(&self) -> &[StructuralMode] {
        &self.modes
    }

    /// The sample rate the filter was designed for (Hz).
    pub fn sample_rate_hz(&self) -> f64 {
        self.sample_rate_hz
    }

    /// Filters one force sample (N) and returns the housing acceleration (m/s^2).
    #[inline]
    pub fn process(&mut self, force_n: f64) -> f64 {
        self.sections.iter_mut().map(|s| s.process(force_n)).sum()
    }

    /// Filters a block of force samples (N) and replaces `accel_m_per_s2` with the housing
    /// acceleration (m/s^2), bit for bit what [`TransferPath::process`] gives sample by sample:
    /// each section runs over the whole block in turn and the sections' outputs are summed in
    /// the same order. (`Iterator::sum` of floats starts from -0.0, which leaves the first
    /// term unchanged, so the first section's output is the start of the sum.)
    pub fn process_block(&mut self, force_n: &[f64], accel_m_per_s2: &mut Vec<f64>) {
        accel_m_per_s2.clear();
        let (first, rest) = self
            .sections
            .split_first_mut()
            .expect("a path has at least one mode (checked by TransferPath::new)");
        accel_m_per_s2.extend(force_n.iter().map(|&x| first.process(x)));
        for section in rest {
            for (y, &x) in accel_m_per_s2.iter_mut().zip(force_n) {
                *y += section.process(x);
            }
        }
    }

    /// Magnitude of the analogue accelerance at `frequency_hz` (m/s^2 per N), the design target:
    /// `|sum_j (j omega)^2 / (m_j (omega_j^2 - omega^2 + 2 j zeta_j omega_j omega))|`.
    pub fn analogue_magnitude(&self, frequency_hz: f64) -> f64 {
        let w = rad_per_s_from_hz(frequency_hz);
        let (mut re, mut im) = (0.0, 0.0);
        for mode in &self.modes {
            let wj = rad_per_s_from_hz(mode.frequency_hz);
            let (dr, di) = (wj * wj - w * w, 2.0 * mode.damping_ratio * wj * w);
            let scale = -w * w / (mode.modal_mass_kg * (dr * dr + di * di));
            re += scale * dr;
            im -= scale * di;
        }
        (re * re + im * im).sqrt()
    }

    /// Clears the filter memory.
    pub fn reset(&mut self) {
        for s in &mut self.sections {
            s.s1 = 0.0;
            s.s2 = 0.0;
        }
    }
}
