//! Envelope (amplitude demodulation) spectrum of one frequency band.

use super::{
    FftPlans, Peak, SpectrumError, check_sample_rate, hann_peak, hann_periodic, lane_sum_by,
};
use realfft::num_complex::Complex;

/// Envelope analyser for windows of a fixed length, holding the FFT plans and scratch.
///
/// For a window `x[n]`, `n = 0..N-1`, of duration `T = N/fs`, with `X_k` its (rectangular) FFT
/// and the band `k_lo..=k_hi` (bins of `1/T` Hz), the analytic band signal shifted to base band is
///
/// `z_m = (2/N) sum_{k=k_lo}^{k_hi} X_k exp(2 pi i (k - k_c) m / L)`, `m = 0..L-1`,
///
/// with `k_c` the band's centre bin and `L` (a power of two at least four times the band width in
/// bins) the number of envelope samples over `T`. Its magnitude `e_m = |z_m|` is the envelope
/// (a shift in frequency does not change a magnitude): a tone `A cos(2 pi f t)` in the band gives
/// `e = A`, and `A (1 + m cos(2 pi f_s t)) cos(2 pi f_c t)` gives `A (1 + m cos(2 pi f_s t))`.
/// The envelope spectrum is the periodic-Hann-windowed FFT of `e - mean(e)` with the
/// peak-amplitude correction `2 |E_k| / S1` (see the module docs); its bin spacing is `1/T`.
/// The band-pass is an exact zeroing of FFT bins: no phase-distorting filter is involved.
pub struct EnvelopeAnalyzer {
    sample_rate_hz: f64,
    len: usize,
    plans: FftPlans,
    input: Vec<f64>,
    bins: Vec<Complex<f64>>,
    base: Vec<Complex<f64>>,
    env: Vec<f64>,
    env_bins: Vec<Complex<f64>>,
    window: Vec<f64>,
}

impl std::fmt::Debug for EnvelopeAnalyzer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("EnvelopeAnalyzer")
            .field("sample_rate_hz", &self.sample_rate_hz)
            .field("len", &self.len)
            .finish_non_exhaustive()
    }
}

/// The envelope of one band of one window and its spectrum.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EnvelopeSpectrum {
    /// Bin spacing of `amplitude`, `1/T = fs/N` (Hz).
    pub frequency_step_hz: f64,
    /// Envelope samples `e_m` (units), evenly spaced over the window.
    pub envelope: Vec<f64>,
    /// Mean of the envelope (units).
    pub mean: f64,
    /// Peak amplitude spectrum of the envelope with its mean removed (units).
    pub amplitude: Vec<f64>,
    /// The band actually used, lower edge (Hz): the first bin at or above the requested edge.
    pub band_low_hz: f64,
    /// The band actually used, upper edge (Hz).
    pub band_high_hz: f64,
}

impl EnvelopeSpectrum {
    /// The envelope line nearest `frequency_hz`, within `radius_bins`, Hann-interpolated.
    pub fn peak_near(&self, frequency_hz: f64, radius_bins: usize) -> Option<Peak> {
        hann_peak(
            &self.amplitude,
            self.frequency_step_hz,
            frequency_hz,
            radius_bins,
        )
    }
}

impl EnvelopeAnalyzer {
    /// An analyser for windows of `len` samples at `sample_rate_hz`.
    ///
    /// ```
    /// use gearcm::spectrum::EnvelopeAnalyzer;
    /// assert!(EnvelopeAnalyzer::new(1000.0, 1000).is_ok());
    /// assert!(EnvelopeAnalyzer::new(0.0, 1000).is_err());
    /// ```
    pub fn new(sample_rate_hz: f64, len: usize) -> Result<Self, SpectrumError> {
        check_sample_rate(sample_rate_hz)?;
        if len < 8 {
            return Err(SpectrumError::SegmentTooShort { len, min: 8 });
        }
        let mut plans = FftPlans::new();
        plans.forward(len);
        Ok(Self {
            sample_rate_hz,
            len,
            plans,
            input: vec![0.0; len],
            bins: vec![Complex::new(0.0, 0.0); len / 2 + 1],
            base: Vec::new(),
            env: Vec::new(),
            env_bins: Vec::new(),
            window: Vec::new(),
        })
    }

    /// The window length this analyser takes (samples).
    pub fn len(&self) -> usize {
        self.len
    }

    /// Always false: an analyser takes at least 8 samples.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The envelope and envelope spectrum of `x` in the band `low_hz..=high_hz`, into `out`.
    ///
    /// Returns `Ok(true)` with `out` filled; `Ok(false)`, leaving `out` untouched, when `x`
    /// holds a NaN or infinite sample (an envelope through a gap would be invented data). Fails
    /// when `x` is not `len` samples long or the band holds no bin strictly between DC and
    /// Nyquist.
    pub fn compute(
        &mut self,
        x: &[f64],
        low_hz: f64,
        high_hz: f64,
        out: &mut EnvelopeSpectrum,
    ) -> Result<bool, SpectrumError> {
        let n = self.len;
        if x.len() != n {
            return Err(SpectrumError::InputLength {
                len: x.len(),
                expected: n,
            });
        }
        let df = self.sample_rate_hz / n as f64;
        let nyquist_hz = self.sample_rate_hz / 2.0;
        let band_err = SpectrumError::Band {
            low_hz,
            high_hz,
            nyquist_hz,
        };
        if !(low_hz.is_finite() && high_hz.is_finite()) || high_hz < low_hz {
            return Err(band_err);
        }
        let k_lo = ((low_hz / df).ceil().max(1.0)) as usize;
        let k_top = n.div_ceil(2) - 1; // last bin strictly below Nyquist
        let k_hi_f = (high_hz / df).floor();
        if k_hi_f < 1.0 {
            return Err(band_err);
        }
        let k_hi = (k_hi_f as usize).min(k_top);
        if k_lo > k_hi {
            return Err(band_err);
        }
        if x.iter().any(|v| !v.is_finite()) {
            return Ok(false);
        }
        self.input.copy_from_slice(x);
        self.plans.rfft(&mut self.input, &mut self.bins);

        let width = k_hi - k_lo + 1;
        let l = (4 * width).next_power_of_two().max(16);
        let k_c = (k_lo + k_hi) / 2;
        self.base.clear();
        self.base.resize(l, Complex::new(0.0, 0.0));
        let gain = 2.0 / n as f64;
        for k in k_lo..=k_hi {
            let idx = (k as isize - k_c as isize).rem_euclid(l as isize) as usize;
            self.base[idx] = self.bins[k] * gain;
        }
        self.plans.cfft_inverse(&mut self.base);

        out.envelope.clear();
        out.envelope
            .extend(self.base.iter().map(|z| z.norm_sqr().sqrt()));
        let mean = lane_sum_by(&out.envelope, |v| v) / l as f64;
        out.mean = mean;
        if self.window.len() != l {
            self.window = hann_periodic(l);
        }
        let s1: f64 = self.window.iter().sum();
        self.env.clear();
        self.env.extend(
            out.envelope
                .iter()
                .zip(&self.window)
                .map(|(e, w)| (e - mean) * w),
        );
        self.env_bins.clear();
        self.env_bins.resize(l / 2 + 1, Complex::new(0.0, 0.0));
        self.plans.rfft(&mut self.env, &mut self.env_bins);
        out.amplitude.clear();
        out.amplitude
            .extend(self.env_bins.iter().enumerate().map(|(k, b)| {
                let c = if k == 0 || k == l / 2 { 1.0 } else { 2.0 };
                c * b.norm_sqr().sqrt() / s1
            }));
        out.frequency_step_hz = df;
        out.band_low_hz = k_lo as f64 * df;
        out.band_high_hz = k_hi as f64 * df;
        Ok(true)
    }
}
