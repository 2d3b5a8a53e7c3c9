//! The gear pair and shaft speed known for a window, and tacholess speed detection.

use super::FeatureError;
use super::tsa::check_pulses;
use crate::spectrum::{WelchSpectrum, hann_peak};

/// How the pinion shaft speed is known.
#[derive(Debug, Clone, PartialEq)]
pub enum SpeedSource {
    /// The pinion shaft turns at a constant frequency (Hz).
    Constant {
        /// Pinion shaft rotation frequency `f_p` (Hz).
        pinion_shaft_hz: f64,
    },
    /// A tachometer gives one pulse per pinion revolution.
    Tacho {
        /// Pulse times (s) on the run's clock (the run's first sample at 0), strictly increasing.
        pulse_times_s: Vec<f64>,
    },
    /// Neither: the speed is detected in each window's spectrum.
    Tacholess,
}

/// The gear pair (when known) and the source of the pinion shaft speed.
///
/// The pinion carries `z_p` teeth and turns at `f_p`; the gear carries `z_g` teeth and turns at
/// `f_g = f_p z_p / z_g`; the mesh frequency is `f_m = z_p f_p` (Hz). Without `z_p` the mesh
/// is unknown and the features are given in orders of the shaft (or of a detected line).
#[derive(Debug, Clone, PartialEq)]
pub struct Kinematics {
    pinion_teeth: Option<u32>,
    gear_teeth: Option<u32>,
    speed: SpeedSource,
}

/// The fewest teeth accepted: with fewer, the sidebands `h z +- 1` coincide with mesh orders.
pub const MIN_TEETH: u32 = 3;

impl Kinematics {
    /// Validated kinematics: tooth counts at least [`MIN_TEETH`], a constant speed finite and
    /// positive, tacho pulses finite and strictly increasing (at least two).
    ///
    /// ```
    /// use gearcm::features::{Kinematics, SpeedSource};
    /// let ok = Kinematics::new(Some(22), Some(133), SpeedSource::Constant { pinion_shaft_hz: 25.0 });
    /// assert!(ok.is_ok());
    /// let bad = Kinematics::new(Some(22), Some(133), SpeedSource::Constant { pinion_shaft_hz: -1.0 });
    /// assert!(bad.is_err());
    /// ```
    pub fn new(
        pinion_teeth: Option<u32>,
        gear_teeth: Option<u32>,
        speed: SpeedSource,
    ) -> Result<Self, FeatureError> {
        for (member, teeth) in [("pinion", pinion_teeth), ("gear", gear_teeth)] {
            if let Some(t) = teeth
                && t < MIN_TEETH
            {
                return Err(FeatureError::Teeth {
                    member,
                    teeth: t,
                    min: MIN_TEETH,
                });
            }
        }
        match &speed {
            SpeedSource::Constant { pinion_shaft_hz } => {
                if !(pinion_shaft_hz.is_finite() && *pinion_shaft_hz > 0.0) {
                    return Err(FeatureError::ShaftSpeed {
                        pinion_shaft_hz: *pinion_shaft_hz,
                    });
                }
            }
            SpeedSource::Tacho { pulse_times_s } => check_pulses(pulse_times_s)?,
            SpeedSource::Tacholess => {}
        }
        Ok(Self {
            pinion_teeth,
            gear_teeth,
            speed,
        })
    }

    /// Pinion tooth count `z_p`, if known.
    pub fn pinion_teeth(&self) -> Option<u32> {
        self.pinion_teeth
    }

    /// Gear tooth count `z_g`, if known.
    pub fn gear_teeth(&self) -> Option<u32> {
        self.gear_teeth
    }

    /// The speed source.
    pub fn speed(&self) -> &SpeedSource {
        &self.speed
    }

    /// Mesh frequency `z_p f_p` (Hz) for a pinion shaft frequency, when `z_p` is known.
    pub fn mesh_frequency_hz(&self, pinion_shaft_hz: f64) -> Option<f64> {
        self.pinion_teeth.map(|z| z as f64 * pinion_shaft_hz)
    }

    /// Gear shaft frequency `f_p z_p / z_g` (Hz), when both tooth counts are known.
    pub fn gear_shaft_hz(&self, pinion_shaft_hz: f64) -> Option<f64> {
        match (self.pinion_teeth, self.gear_teeth) {
            (Some(zp), Some(zg)) => Some(pinion_shaft_hz * zp as f64 / zg as f64),
            _ => None,
        }
    }
}

/// A harmonic family found in an amplitude spectrum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DetectedLine {
    /// Interpolated frequency of the family's fundamental (Hz).
    pub frequency_hz: f64,
    /// Its interpolated amplitude (units).
    pub amplitude: f64,
    /// Its amplitude over the median amplitude of the searched band.
    pub prominence: f64,
}

/// Lowest prominence (line amplitude over the band's median amplitude) of a detected line:
/// 10, i.e. 20 dB above the spectral floor.
pub const MIN_PROMINENCE: f64 = 10.0;

/// Harmonics summed in the harmonic-sum search.
const SEARCH_HARMONICS: usize = 3;

/// The strongest harmonic family of a Hann amplitude spectrum between `min_hz` and `max_hz`.
///
/// For each bin `k` in the band the score is the harmonic sum
/// `s(k) = sum_{h=1}^{3} max_{|j - h k| <= h/2} A_j` (harmonics past the last bin add nothing);
/// the best `k` is refined by Hann interpolation ([`hann_peak`]). The line is kept only when
/// its amplitude is at least [`MIN_PROMINENCE`] times the median amplitude of the band.
pub fn detect_fundamental(
    spectrum: &WelchSpectrum,
    min_hz: f64,
    max_hz: f64,
) -> Option<DetectedLine> {
    let a = &spectrum.amplitude;
    let df = spectrum.frequency_step_hz;
    if spectrum.segments_used == 0 || a.len() < 8 {
        return None;
    }
    let last = a.len() - 1;
    let k_min = ((min_hz / df).ceil() as usize).max(1);
    let k_max = ((max_hz / df).floor() as usize).min(last);
    if k_min >= k_max {
        return None;
    }
    let mut best = (k_min, f64::NEG_INFINITY);
    for k in k_min..=k_max {
        let mut s = 0.0;
        for h in 1..=SEARCH_HARMONICS {
            let c = h * k;
            if c > last {
                break;
            }
            let r = h / 2;
            let hi = (c + r).min(last);
            s += a[c - r..=hi].iter().copied().fold(0.0, f64::max);
        }
        if s > best.1 {
            best = (k, s);
        }
    }
    let mut band: Vec<f64> = a[k_min..=k_max].to_vec();
    let mid = band.len() / 2;
    let median = *band.select_nth_unstable_by(mid, f64::total_cmp).1;
    let peak = hann_peak(a, df, best.0 as f64 * df, 0)?;
    let prominence = if median > 0.0 {
        peak.amplitude / median
    } else {
        f64::INFINITY
    };
    (prominence >= MIN_PROMINENCE).then_some(DetectedLine {
        frequency_hz: peak.frequency_hz,
        amplitude: peak.amplitude,
        prominence,
    })
}

/// Sum of the amplitudes of harmonics 1..=3 of `f_hz` read within a search radius growing with
/// the harmonic number (`1 + h * extra` bins).
pub(crate) fn harmonic_sum(spectrum: &WelchSpectrum, f_hz: f64, extra: usize) -> f64 {
    (1..=SEARCH_HARMONICS)
        .filter_map(|h| spectrum.peak_near(h as f64 * f_hz, 1 + h * extra))
        .map(|p| p.amplitude)
        .sum()
}
