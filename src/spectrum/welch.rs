//! Welch's averaged, modified periodogram.

use super::{Peak, SpectrumError, check_sample_rate, hann_peak, hann_periodic, lane_sum_by};
use realfft::num_complex::Complex;
use realfft::{RealFftPlanner, RealToComplex};
use std::sync::Arc;

/// Welch spectrum estimator for one segment length, holding its FFT plan, window and scratch.
///
/// The input is cut into segments of `M = segment_len` samples that start every
/// `M - overlap_len` samples (trailing samples that do not fill a segment are not used, as in
/// `scipy.signal.welch`). Each segment has its mean removed (`detrend="constant"`), is multiplied
/// by the periodic Hann window `w` and transformed: `X_k = sum_n w[n] (x[n] - mean) e^{-2 pi i k n/M}`.
/// With `P_k` the mean of `|X_k|^2` over the segments used, `S1 = sum w`, `S2 = sum w^2` and
/// `c_k = 2` for `0 < k < M/2` (one-sided doubling), `c_k = 1` at DC and at Nyquist (even `M`):
///
/// - power spectral density `PSD_k = c_k P_k / (fs S2)` in units²/Hz (the ENBW correction:
///   a white noise of variance `s^2` reads `s^2 / (fs/2)`; the sum of `PSD_k fs/M` over bins is
///   the mean square of the windowed signal);
///   this is `scipy.signal.welch(x, fs, window="hann", nperseg=M, noverlap=overlap_len,
///   detrend="constant", scaling="density")`;
/// - peak amplitude spectrum `A_k = sqrt(c_k^2 P_k) / S1`, i.e. `2 sqrt(P_k)/S1` inside the band
///   (the coherent-gain correction: a sine of amplitude `A` on a bin reads `A`); this is
///   `sqrt(c_k Pspec_k)` with `Pspec` from the same call with `scaling="spectrum"`.
///
/// Segments holding a NaN or infinite sample are skipped and counted, never averaged in.
pub struct Welch {
    sample_rate_hz: f64,
    segment_len: usize,
    step_len: usize,
    window: Vec<f64>,
    window_sum: f64,
    window_sq_sum: f64,
    plan: Arc<dyn RealToComplex<f64>>,
    segment: Vec<f64>,
    bins: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

impl std::fmt::Debug for Welch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Welch")
            .field("sample_rate_hz", &self.sample_rate_hz)
            .field("segment_len", &self.segment_len)
            .field("step_len", &self.step_len)
            .finish_non_exhaustive()
    }
}

/// A one-sided Welch spectrum: bin `k` is the frequency `k frequency_step_hz`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WelchSpectrum {
    /// Bin spacing `fs / M` (Hz).
    pub frequency_step_hz: f64,
    /// Power spectral density (units²/Hz), `M/2 + 1` bins; NaN when no segment was usable.
    pub psd: Vec<f64>,
    /// Peak amplitude spectrum (units), `M/2 + 1` bins; NaN when no segment was usable.
    pub amplitude: Vec<f64>,
    /// Segments averaged.
    pub segments_used: usize,
    /// Segments skipped because they held a NaN or infinite sample.
    pub segments_skipped: usize,
}

impl WelchSpectrum {
    /// The frequency of bin `k` (Hz).
    pub fn frequency_hz(&self, k: usize) -> f64 {
        k as f64 * self.frequency_step_hz
    }

    /// The line nearest `frequency_hz`, searched within `radius_bins` bins and Hann-interpolated
    /// (see [`hann_peak`]); `None` beyond the last bin or when no segment was usable.
    pub fn peak_near(&self, frequency_hz: f64, radius_bins: usize) -> Option<Peak> {
        if self.segments_used == 0 {
            return None;
        }
        hann_peak(
            &self.amplitude,
            self.frequency_step_hz,
            frequency_hz,
            radius_bins,
        )
    }
}

impl Welch {
    /// A Welch estimator for segments of `segment_len` samples overlapping by `overlap_len`.
    ///
    /// ```
    /// use gearcm::spectrum::Welch;
    /// assert!(Welch::new(1000.0, 256, 128).is_ok());
    /// assert!(Welch::new(1000.0, 256, 256).is_err()); // overlap must be shorter than a segment
    /// ```
    pub fn new(
        sample_rate_hz: f64,
        segment_len: usize,
        overlap_len: usize,
    ) -> Result<Self, SpectrumError> {
        check_sample_rate(sample_rate_hz)?;
        if segment_len < 4 {
            return Err(SpectrumError::SegmentTooShort {
                len: segment_len,
                min: 4,
            });
        }
        if overlap_len >= segment_len {
            return Err(SpectrumError::Overlap {
                overlap_len,
                segment_len,
            });
        }
        let window = hann_periodic(segment_len);
        let window_sum = window.iter().sum();
        let window_sq_sum = window.iter().map(|w| w * w).sum();
        let plan = RealFftPlanner::<f64>::new().plan_fft_forward(segment_len);
        let scratch = plan.make_scratch_vec();
        Ok(Self {
            sample_rate_hz,
            segment_len,
            step_len: segment_len - overlap_len,
            window,
            window_sum,
            window_sq_sum,
            segment: vec![0.0; segment_len],
            bins: vec![Complex::new(0.0, 0.0); segment_len / 2 + 1],
            scratch,
            plan,
        })
    }

    /// The segment length `M` (samples).
    pub fn segment_len(&self) -> usize {
        self.segment_len
    }

    /// The bin spacing `fs / M` (Hz).
    pub fn frequency_step_hz(&self) -> f64 {
        self.sample_rate_hz / self.segment_len as f64
    }

    /// Number of segments a signal of `len` samples is cut into.
    pub fn segment_count(&self, len: usize) -> usize {
        if len < self.segment_len {
            0
        } else {
            (len - self.segment_len) / self.step_len + 1
        }
    }

    /// The Welch spectrum of `x`, newly allocated. See [`Welch::compute`].
    pub fn spectrum(&mut self, x: &[f64]) -> Result<WelchSpectrum, SpectrumError> {
        let mut out = WelchSpectrum::default();
        self.compute(x, &mut out)?;
        Ok(out)
    }

    /// Computes the Welch spectrum of `x` into `out`, reusing its buffers.
    pub fn compute(&mut self, x: &[f64], out: &mut WelchSpectrum) -> Result<(), SpectrumError> {
        let m = self.segment_len;
        let segments = self.segment_count(x.len());
        if segments == 0 {
            return Err(SpectrumError::InputTooShort {
                len: x.len(),
                segment_len: m,
            });
        }
        let bins = m / 2 + 1;
        out.frequency_step_hz = self.frequency_step_hz();
        out.psd.clear();
        out.psd.resize(bins, 0.0);
        out.amplitude.clear();
        out.amplitude.resize(bins, 0.0);
        out.segments_used = 0;
        out.segments_skipped = 0;
        let power = &mut out.psd;
        for s in 0..segments {
            let seg = &x[s * self.step_len..s * self.step_len + m];
            // Any NaN or infinity makes the sum non-finite (as would values near f64::MAX).
            let sum = lane_sum_by(seg, |v| v);
            if !sum.is_finite() {
                out.segments_skipped += 1;
                continue;
            }
            let mean = sum / m as f64;
            for ((dst, &v), &w) in self.segment.iter_mut().zip(seg).zip(&self.window) {
                *dst = (v - mean) * w;
            }
            self.plan
                .process_with_scratch(&mut self.segment, &mut self.bins, &mut self.scratch)
                .expect("welch buffers are sized from the plan");
            for (p, b) in power.iter_mut().zip(&self.bins) {
                *p += b.norm_sqr();
            }
            out.segments_used += 1;
        }
        if out.segments_used == 0 {
            out.psd.fill(f64::NAN);
            out.amplitude.fill(f64::NAN);
            return Ok(());
        }
        let inv_used = 1.0 / out.segments_used as f64;
        let psd_scale = inv_used / (self.sample_rate_hz * self.window_sq_sum);
        let amp_scale = inv_used / (self.window_sum * self.window_sum);
        let nyquist = if m.is_multiple_of(2) { bins - 1 } else { bins };
        for k in 0..bins {
            let one_sided = k != 0 && k != nyquist;
            let c = if one_sided { 2.0 } else { 1.0 };
            let p = out.psd[k];
            out.amplitude[k] = (c * c * p * amp_scale).sqrt();
            out.psd[k] = c * p * psd_scale;
        }
        Ok(())
    }
}
