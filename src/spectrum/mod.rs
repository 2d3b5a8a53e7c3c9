//! Spectra of one window of samples: FFT plans reused across windows, the Welch amplitude
//! spectrum and power spectral density, Hann-interpolated peak reading and the envelope spectrum
//! of a frequency band.
//!
//! Everything here takes slices of `f64` samples at a known `sample_rate_hz` and returns plain
//! structs. Conventions used throughout:
//!
//! - The window is the *periodic* Hann window `w[n] = 0.5 - 0.5 cos(2 pi n / M)`, `n = 0..M-1`
//!   (the one `scipy.signal.get_window("hann", M)` returns), with sums `S1 = sum w[n] = M/2` and
//!   `S2 = sum w[n]^2 = 3M/8`.
//! - One-sided spectra: bin `k` is the frequency `k fs / M` (Hz), `k = 0..=M/2`.
//! - Amplitudes are *peak* amplitudes: a sine `A sin(2 pi f t)` with `f` on a bin reads `A`.

mod envelope;
mod fft;
mod welch;

pub use envelope::{EnvelopeAnalyzer, EnvelopeSpectrum};
pub use fft::FftPlans;
pub use welch::{Welch, WelchSpectrum};

/// What went wrong in a spectral computation, with the offending values.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpectrumError {
    /// The sample rate is not a finite positive number.
    #[error("sample rate is {sample_rate_hz} Hz: it must be finite and positive")]
    SampleRate {
        /// The rejected sample rate (Hz).
        sample_rate_hz: f64,
    },
    /// A segment or window length that cannot be transformed.
    #[error("segment length is {len} samples: it must be at least {min}")]
    SegmentTooShort {
        /// The rejected length (samples).
        len: usize,
        /// The smallest accepted length (samples).
        min: usize,
    },
    /// The overlap is not shorter than the segment.
    #[error(
        "overlap is {overlap_len} samples for segments of {segment_len}: it must be shorter than the segment"
    )]
    Overlap {
        /// The rejected overlap (samples).
        overlap_len: usize,
        /// The segment length (samples).
        segment_len: usize,
    },
    /// The input is shorter than one segment.
    #[error(
        "input has {len} samples, fewer than one segment of {segment_len}: give a longer window or a shorter segment"
    )]
    InputTooShort {
        /// Samples given.
        len: usize,
        /// Samples needed for one segment.
        segment_len: usize,
    },
    /// The input length differs from the length the analyser was built for.
    #[error("input has {len} samples but the analyser was built for {expected}")]
    InputLength {
        /// Samples given.
        len: usize,
        /// Samples expected.
        expected: usize,
    },
    /// A frequency band that is empty, reversed or outside `(0, fs/2)`.
    #[error("band {low_hz} Hz to {high_hz} Hz is empty or outside 0 to {nyquist_hz} Hz")]
    Band {
        /// Lower edge (Hz).
        low_hz: f64,
        /// Upper edge (Hz).
        high_hz: f64,
        /// Half the sample rate (Hz).
        nyquist_hz: f64,
    },
}

/// `sum f(v_i)` accumulated in eight independent lanes, so that the compiler can keep them in
/// vector registers (a single running sum is bound by the latency of one addition per element).
#[inline]
pub(crate) fn lane_sum_by(v: &[f64], f: impl Fn(f64) -> f64) -> f64 {
    const W: usize = 8;
    let mut acc = [0.0; W];
    let chunks = v.chunks_exact(W);
    let tail: f64 = chunks.remainder().iter().map(|&x| f(x)).sum();
    for c in chunks {
        for i in 0..W {
            acc[i] += f(c[i]);
        }
    }
    acc.iter().sum::<f64>() + tail
}

/// Smallest and largest value, in eight lanes (NaN-free input assumed).
#[inline]
pub(crate) fn lane_min_max(v: &[f64]) -> (f64, f64) {
    const W: usize = 8;
    let mut lo = [f64::INFINITY; W];
    let mut hi = [f64::NEG_INFINITY; W];
    let chunks = v.chunks_exact(W);
    let tail = chunks.remainder();
    for c in chunks {
        for i in 0..W {
            lo[i] = if c[i] < lo[i] { c[i] } else { lo[i] };
            hi[i] = if c[i] > hi[i] { c[i] } else { hi[i] };
        }
    }
    let mut a = lo.iter().copied().fold(f64::INFINITY, f64::min);
    let mut b = hi.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    for &x in tail {
        a = a.min(x);
        b = b.max(x);
    }
    (a, b)
}

/// Checks that a sample rate is finite and positive.
pub(crate) fn check_sample_rate(sample_rate_hz: f64) -> Result<(), SpectrumError> {
    if sample_rate_hz.is_finite() && sample_rate_hz > 0.0 {
        Ok(())
    } else {
        Err(SpectrumError::SampleRate { sample_rate_hz })
    }
}

/// The periodic Hann window of length `len`: `w[n] = 0.5 - 0.5 cos(2 pi n / len)`.
///
/// Its sum is `len/2` and the sum of its squares `3 len/8` (for `len >= 2`); its equivalent noise
/// bandwidth is `len S2 / S1^2 = 1.5` bins.
pub fn hann_periodic(len: usize) -> Vec<f64> {
    let m = len as f64;
    (0..len)
        .map(|n| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * n as f64 / m).cos())
        .collect()
}

/// A spectral line read from a Hann-windowed amplitude spectrum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Interpolated frequency of the line (Hz).
    pub frequency_hz: f64,
    /// Interpolated peak amplitude of the line (units of the signal).
    pub amplitude: f64,
}

/// Magnitude of the Hann window's spectrum at `delta` bins from a tone, normalised to 1 at 0:
/// `W(delta) = |sin(pi delta) / (pi delta (1 - delta^2))|` (large-`M` form).
fn hann_response(delta: f64) -> f64 {
    if delta.abs() < 1e-9 {
        return 1.0;
    }
    let pd = std::f64::consts::PI * delta;
    (pd.sin() / (pd * (1.0 - delta * delta))).abs()
}

/// Reads the spectral line nearest `frequency_hz` from a Hann-windowed amplitude spectrum.
///
/// `amplitude[k]` is the peak-amplitude spectrum at `k frequency_step_hz`. The largest bin `k`
/// within `radius_bins` of the nominal bin is taken, then the two-bin Hann interpolation of
/// Grandke (1983, IEEE Trans. Instrum. Meas. 32(2) 350-355) refines it: with `alpha` the ratio of
/// the larger neighbour to the peak bin, the offset is `delta = (2 alpha - 1)/(alpha + 1)` bins
/// (towards that neighbour) and the amplitude `A_k / W(delta)` with
/// `W(delta) = sin(pi delta)/(pi delta (1 - delta^2))`. A tone exactly on a bin has
/// `alpha = 1/2`, `delta = 0`, and reads its exact amplitude; between bins the Hann scalloping
/// loss (up to 1.42 dB) is undone. Tones closer than three bins to each other bias each other.
///
/// Returns `None` when the nominal frequency is negative, not finite or beyond the last bin.
pub fn hann_peak(
    amplitude: &[f64],
    frequency_step_hz: f64,
    frequency_hz: f64,
    radius_bins: usize,
) -> Option<Peak> {
    if !frequency_hz.is_finite() || frequency_hz < 0.0 || amplitude.is_empty() {
        return None;
    }
    let nominal = (frequency_hz / frequency_step_hz).round();
    let last = amplitude.len() - 1;
    if nominal > last as f64 {
        return None;
    }
    let nominal = nominal as usize;
    let lo = nominal.saturating_sub(radius_bins);
    let hi = (nominal + radius_bins).min(last);
    let mut k = lo;
    for i in lo..=hi {
        if amplitude[i] > amplitude[k] {
            k = i;
        }
    }
    let a_k = amplitude[k];
    if a_k.is_nan() || a_k <= 0.0 {
        return Some(Peak {
            frequency_hz: k as f64 * frequency_step_hz,
            amplitude: a_k.max(0.0),
        });
    }
    let left = if k > 0 { amplitude[k - 1] } else { 0.0 };
    let right = if k < last { amplitude[k + 1] } else { 0.0 };
    let (alpha, sign) = if right >= left {
        (right / a_k, 1.0)
    } else {
        (left / a_k, -1.0)
    };
    // alpha is at most 1 (k is the local maximum); delta then lies in [-1/2, 1/2].
    let delta = ((2.0 * alpha - 1.0) / (alpha + 1.0)).clamp(0.0, 0.5) * sign;
    Some(Peak {
        frequency_hz: (k as f64 + delta) * frequency_step_hz,
        amplitude: a_k / hann_response(delta),
    })
}
