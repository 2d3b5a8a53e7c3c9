//! The per-window feature extractor: one [`WindowFeatures`] row per window.

use super::FeatureError;
use super::kinematics::{Kinematics, SpeedSource, detect_fundamental, harmonic_sum};
use super::row::WindowFeatures;
use super::time::time_stats;
use super::tsa::{
    KeysTable, MIN_POINTS_PER_REV, OrderSpec, ShaftMetrics, TsaWork, derived_pulse_times,
    shaft_metrics_with, tsa_into,
};
use crate::spectrum::{EnvelopeAnalyzer, EnvelopeSpectrum, FftPlans, Welch, WelchSpectrum};

/// Settings of an [`Extractor`]; [`ExtractorConfig::for_window`] gives the defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct ExtractorConfig {
    /// Welch segment length `M` (samples).
    pub welch_segment_len: usize,
    /// Welch overlap (samples); `M/2` (50 %) by default.
    pub welch_overlap_len: usize,
    /// Shaft orders `1..=S` counted as regular on a TSA (3).
    pub shaft_orders: usize,
    /// Sidebands each side of a mesh harmonic in SER, and half-width of the envelope bands
    /// in shaft orders (6).
    pub sidebands_per_side: usize,
    /// Bins searched each side of a nominal frequency for a line (1).
    pub peak_search_bins: usize,
    /// Closest spacing, in Welch bins, at which sidebands count as resolved (3: the Hann
    /// main lobe is 4 bins wide, and lines three bins apart leave each other's peak and
    /// neighbour bins untouched).
    pub min_sideband_spacing_bins: f64,
    /// Lowest fundamental searched when tacholess (Hz); by default four Welch bins.
    pub tacholess_min_hz: f64,
    /// Points per revolution of every TSA; `None`: the power of two at or above the samples
    /// per revolution (no loss of bandwidth), within `MIN_POINTS_PER_REV..=max_tsa_points_per_rev`.
    pub tsa_points_per_rev: Option<usize>,
    /// Largest TSA length chosen automatically (65,536).
    pub max_tsa_points_per_rev: usize,
}

impl ExtractorConfig {
    /// Defaults for windows of `window_len` samples at `sample_rate_hz`: the Welch segment is
    /// the largest power of two not above half the window (so that at least three half-
    /// overlapping segments are averaged), at least 8.
    pub fn for_window(sample_rate_hz: f64, window_len: usize) -> Self {
        let half = (window_len / 2).max(8);
        let seg = 1usize << (usize::BITS - 1 - half.leading_zeros());
        Self {
            welch_segment_len: seg,
            welch_overlap_len: seg / 2,
            shaft_orders: 3,
            sidebands_per_side: 6,
            peak_search_bins: 1,
            min_sideband_spacing_bins: 3.0,
            tacholess_min_hz: 4.0 * sample_rate_hz / seg as f64,
            tsa_points_per_rev: None,
            max_tsa_points_per_rev: 1 << 16,
        }
    }
}

/// Running mean of a variance over the windows of a run, for NA4 and NB4.
///
/// After the `M`-th window of a run, with `var_j` the variance of the signal of window `j`
/// (residual for NA4, envelope for NB4) and `m4` the fourth central moment of the current one,
/// `NA4 = m4 / ((1/M) sum_{j=1}^{M} var_j)^2` (Zakrajsek, Townsend and Decker 1993, NASA
/// TM-105950): the current window is included, so the first window gives its own kurtosis.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Na4State {
    variance_sum: f64,
    windows: u64,
}

impl Na4State {
    /// A state with no window yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds one window's `variance` and returns `m4 / mean_variance^2`; a non-finite or
    /// non-positive variance is not added and gives `None`.
    pub fn update(&mut self, variance: f64, m4: f64) -> Option<f64> {
        if !(variance.is_finite() && variance > 0.0 && m4.is_finite()) {
            return None;
        }
        self.variance_sum += variance;
        self.windows += 1;
        let mean = self.mean_variance()?;
        Some(m4 / (mean * mean))
    }

    /// Windows added.
    pub fn windows(&self) -> u64 {
        self.windows
    }

    /// Mean variance so far (`None` before the first window).
    pub fn mean_variance(&self) -> Option<f64> {
        (self.windows > 0).then(|| self.variance_sum / self.windows as f64)
    }
}

/// The run-long state of NA4 and NB4 for both shafts of one channel.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RunState {
    /// Pinion residual variance (NA4).
    pub pinion_residual: Na4State,
    /// Pinion envelope variance (NB4).
    pub pinion_envelope: Na4State,
    /// Gear residual variance.
    pub gear_residual: Na4State,
    /// Gear envelope variance.
    pub gear_envelope: Na4State,
}

/// Per-window feature extractor: FFT plans, Welch and envelope analysers and scratch, built
/// once for a sample rate and window length and reused for every window.
pub struct Extractor {
    sample_rate_hz: f64,
    window_len: usize,
    config: ExtractorConfig,
    welch: Welch,
    spectrum: WelchSpectrum,
    envelope: EnvelopeAnalyzer,
    envelope_out: EnvelopeSpectrum,
    plans: FftPlans,
    work: TsaWork,
    pulses: Vec<f64>,
    tsa_buf: Vec<f64>,
    rev_buf: Vec<f64>,
    /// The last window's TSA of the pinion shaft (or detected line) and of the gear shaft.
    last_tsa: [Vec<f64>; 2],
    /// Keys coefficients of the current window, shared by its TSAs.
    keys: KeysTable,
    /// Whether `keys` holds the current window's coefficients.
    keys_ready: bool,
}

impl std::fmt::Debug for Extractor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Extractor")
            .field("sample_rate_hz", &self.sample_rate_hz)
            .field("window_len", &self.window_len)
            .field("config", &self.config)
            .finish_non_exhaustive()
    }
}

/// The speed of one window as resolved from the kinematics.
struct Speed {
    source: &'static str,
    basis: &'static str,
    shaft_hz: Option<f64>,
}

impl Extractor {
    /// An extractor for windows of `window_len` samples at `sample_rate_hz`.
    ///
    /// ```
    /// use gearcm::features::{Extractor, ExtractorConfig};
    /// let ok = Extractor::new(10_000.0, 10_000, ExtractorConfig::for_window(10_000.0, 10_000));
    /// assert!(ok.is_ok());
    /// let mut cfg = ExtractorConfig::for_window(10_000.0, 10_000);
    /// cfg.welch_segment_len = 20_000; // longer than the window
    /// assert!(Extractor::new(10_000.0, 10_000, cfg).is_err());
    /// ```
    pub fn new(
        sample_rate_hz: f64,
        window_len: usize,
        config: ExtractorConfig,
    ) -> Result<Self, FeatureError> {
        if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
            return Err(FeatureError::SampleRate { sample_rate_hz });
        }
        if config.welch_segment_len > window_len {
            return Err(FeatureError::Config {
                name: "welch_segment_len",
                value: config.welch_segment_len as f64,
                expected: "the welch segment must not be longer than the window",
            });
        }
        if let Some(l) = config.tsa_points_per_rev
            && l < MIN_POINTS_PER_REV
        {
            return Err(FeatureError::PointsPerRev {
                points: l,
                min: MIN_POINTS_PER_REV,
            });
        }
        if config.max_tsa_points_per_rev < MIN_POINTS_PER_REV {
            return Err(FeatureError::PointsPerRev {
                points: config.max_tsa_points_per_rev,
                min: MIN_POINTS_PER_REV,
            });
        }
        if !(config.min_sideband_spacing_bins.is_finite()
            && config.min_sideband_spacing_bins >= 0.0)
        {
            return Err(FeatureError::Config {
                name: "min_sideband_spacing_bins",
                value: config.min_sideband_spacing_bins,
                expected: "a finite number of bins, zero or more",
            });
        }
        if !(config.tacholess_min_hz.is_finite() && config.tacholess_min_hz >= 0.0) {
            return Err(FeatureError::Config {
                name: "tacholess_min_hz",
                value: config.tacholess_min_hz,
                expected: "a finite frequency, zero or more",
            });
        }
        let welch = Welch::new(
            sample_rate_hz,
            config.welch_segment_len,
            config.welch_overlap_len,
        )?;
        let envelope = EnvelopeAnalyzer::new(sample_rate_hz, window_len)?;
        Ok(Self {
            sample_rate_hz,
            window_len,
            config,
            welch,
            spectrum: WelchSpectrum::default(),
            envelope,
            envelope_out: EnvelopeSpectrum::default(),
            plans: FftPlans::new(),
            work: TsaWork::default(),
            pulses: Vec::new(),
            tsa_buf: Vec::new(),
            rev_buf: Vec::new(),
            last_tsa: [Vec::new(), Vec::new()],
            keys: KeysTable::default(),
            keys_ready: false,
        })
    }

    /// The settings.
    pub fn config(&self) -> &ExtractorConfig {
        &self.config
    }

    /// The time-synchronous average (one revolution, equally spaced in angle) of the last
    /// window: of the pinion shaft (or detected line) when `gear_shaft` is false, else of the
    /// gear shaft; empty when it could not be formed.
    pub fn last_tsa(&self, gear_shaft: bool) -> &[f64] {
        &self.last_tsa[usize::from(gear_shaft)]
    }

    /// The Welch spectrum of the last window (empty before the first).
    pub fn spectrum(&self) -> &WelchSpectrum {
        &self.spectrum
    }

    /// Number of FFT sizes planned so far for the TSAs (each planned once, then reused).
    pub fn tsa_plan_count(&self) -> usize {
        self.plans.forward_plan_count()
    }

    /// The features of one window.
    ///
    /// `window` holds `window_len` samples whose first is at `window_start_s` on the run's
    /// clock (tacho pulse times are on that clock too); `run` carries the NA4/NB4 variance
    /// means across the windows of one channel of one run (start each channel with
    /// `RunState::default()`). The steps: time-domain statistics; Welch spectrum; the pinion
    /// shaft frequency from the speed source (tacho: mean over the window's pulses; tacholess:
    /// [`detect_fundamental`], then with `z_p` the family is taken as the mesh, the pinion
    /// shaft or the gear shaft, whichever puts the strongest harmonic sum at the mesh);
    /// mesh harmonics, shaft orders, SER (`sum_{k=1}^{6} (A(h f_m - k f_s) + A(h f_m + k f_s))
    /// / A(h f_m)`, each line read by Hann interpolation within `peak_search_bins`); the
    /// envelope spectrum of the band `f_m +- (6 + 1/2) f_p`; the TSA of each shaft and its
    /// metrics.
    pub fn extract(
        &mut self,
        window: &[f64],
        window_start_s: f64,
        kinematics: &Kinematics,
        run: &mut RunState,
    ) -> Result<WindowFeatures, FeatureError> {
        if window.len() != self.window_len {
            return Err(FeatureError::WindowLength {
                len: window.len(),
                expected: self.window_len,
            });
        }
        let fs = self.sample_rate_hz;
        let nyquist = fs / 2.0;
        let fin = |v: f64| v.is_finite().then_some(v);
        self.keys_ready = false;

        let t = time_stats(window);
        let mut f = WindowFeatures {
            samples_used: t.samples_used,
            nonfinite_count: t.nonfinite_count,
            mean: fin(t.mean),
            std: fin(t.std),
            rms: fin(t.rms),
            sra: fin(t.sra),
            ppv: fin(t.ppv),
            peak: fin(t.peak),
            kurtosis: fin(t.kurtosis),
            crest_factor: fin(t.crest_factor),
            skewness: fin(t.skewness),
            shape_factor: fin(t.shape_factor),
            impulse_factor: fin(t.impulse_factor),
            clearance_factor: fin(t.clearance_factor),
            ..WindowFeatures::default()
        };

        self.welch.compute(window, &mut self.spectrum)?;
        f.welch_segments_used = self.spectrum.segments_used as u64;
        f.welch_segments_skipped = self.spectrum.segments_skipped as u64;

        let speed = self.resolve_speed(window_start_s, kinematics);
        f.speed_source = speed.source;
        f.order_basis = speed.basis;
        let Some(f_p) = speed.shaft_hz else {
            return Ok(f);
        };
        f.shaft_frequency_hz = Some(f_p);
        let pinion_basis = speed.basis == "pinion_shaft";
        let (f_m, f_g) = if pinion_basis {
            (
                kinematics.mesh_frequency_hz(f_p),
                kinematics.gear_shaft_hz(f_p),
            )
        } else {
            (None, None)
        };
        f.mesh_frequency_hz = f_m;
        f.gear_shaft_frequency_hz = f_g;

        let r = self.config.peak_search_bins;
        let df = self.spectrum.frequency_step_hz;
        let read = |spec: &WelchSpectrum, hz: f64| -> Option<crate::spectrum::Peak> {
            if hz <= 0.0 || hz >= nyquist {
                None
            } else {
                spec.peak_near(hz, r)
            }
        };
        let shaft_amp: Vec<Option<f64>> = (1..=3)
            .map(|o| read(&self.spectrum, o as f64 * f_p).map(|p| p.amplitude))
            .collect();
        f.shaft_amplitude_o1 = shaft_amp[0];
        f.shaft_amplitude_o2 = shaft_amp[1];
        f.shaft_amplitude_o3 = shaft_amp[2];

        if let Some(f_m) = f_m {
            let mut mesh = [None; 3];
            for (h, slot) in mesh.iter_mut().enumerate() {
                *slot = read(&self.spectrum, (h + 1) as f64 * f_m);
            }
            f.mesh_amplitude_h1 = mesh[0].map(|p| p.amplitude);
            f.mesh_amplitude_h2 = mesh[1].map(|p| p.amplitude);
            f.mesh_amplitude_h3 = mesh[2].map(|p| p.amplitude);
            f.mesh_frequency_h1_hz = mesh[0].map(|p| p.frequency_hz);
            f.mesh_frequency_h2_hz = mesh[1].map(|p| p.frequency_hz);
            f.mesh_frequency_h3_hz = mesh[2].map(|p| p.frequency_hz);
            let nside = self.config.sidebands_per_side;
            let min_spacing = self.config.min_sideband_spacing_bins;
            let ser = |spec: &WelchSpectrum, h: usize, f_s: f64| -> Option<f64> {
                let centre = mesh[h]?;
                if f_s / df < min_spacing || centre.amplitude <= 0.0 {
                    return None;
                }
                let nominal = (h + 1) as f64 * f_m;
                let mut sum = 0.0;
                for k in 1..=nside {
                    for sign in [-1.0, 1.0] {
                        sum += read(spec, nominal + sign * k as f64 * f_s)?.amplitude;
                    }
                }
                Some(sum / centre.amplitude)
            };
            f.ser_h1 = ser(&self.spectrum, 0, f_p);
            f.ser_h2 = ser(&self.spectrum, 1, f_p);
            f.ser_h3 = ser(&self.spectrum, 2, f_p);
            if let Some(f_g) = f_g {
                f.ser_gear_h1 = ser(&self.spectrum, 0, f_g);
                f.ser_gear_h2 = ser(&self.spectrum, 1, f_g);
                f.ser_gear_h3 = ser(&self.spectrum, 2, f_g);
            }

            let half = (self.config.sidebands_per_side as f64 + 0.5) * f_p;
            let (lo, hi) = ((f_m - half).max(0.0), (f_m + half).min(nyquist));
            if f_m < nyquist
                && self
                    .envelope
                    .compute(window, lo, hi, &mut self.envelope_out)
                    .unwrap_or(false)
            {
                let env = &self.envelope_out;
                f.envelope_band_low_hz = Some(env.band_low_hz);
                f.envelope_band_high_hz = Some(env.band_high_hz);
                f.envelope_mean = Some(env.mean);
                let at = |hz: f64| env.peak_near(hz, r).map(|p| p.amplitude);
                f.envelope_amplitude_o1 = at(f_p);
                f.envelope_amplitude_o2 = at(2.0 * f_p);
                f.envelope_amplitude_o3 = at(3.0 * f_p);
                if let Some(f_g) = f_g {
                    f.envelope_amplitude_gear_o1 = at(f_g);
                    f.envelope_amplitude_gear_o2 = at(2.0 * f_g);
                    f.envelope_amplitude_gear_o3 = at(3.0 * f_g);
                }
            }
        }

        // Pinion (or detected-line) TSA; `self.pulses` holds its pulse times from the window's
        // first sample.
        let mesh_p = if pinion_basis {
            kinematics.pinion_teeth().map(|z| z as usize)
        } else {
            None
        };
        self.last_tsa[0].clear();
        self.last_tsa[1].clear();
        if let Some((k, m)) = self.shaft_tsa(window, f_p, mesh_p, None) {
            self.last_tsa[0].extend_from_slice(&self.tsa_buf);
            f.tsa_revolutions = k as u64;
            f.tsa_points_per_rev = m.points_per_rev as u64;
            f.tsa_rms = fin(m.tsa_rms);
            f.fm0 = m.fm0;
            f.fm4 = fin(m.difference.kurtosis);
            f.m6a = fin(m.difference.m6a);
            f.m8a = fin(m.difference.m8a);
            f.energy_ratio = fin(m.energy_ratio);
            f.residual_variance = fin(m.residual.variance);
            f.difference_variance = fin(m.difference.variance);
            f.event_spread = m.event_spread;
            f.na4 = run
                .pinion_residual
                .update(m.residual.variance, m.residual.m4);
            f.nb4 = m
                .envelope
                .and_then(|e| run.pinion_envelope.update(e.variance, e.m4));
            [
                f.sideband_index_h1,
                f.sideband_index_h2,
                f.sideband_index_h3,
            ] = m.sideband_index;
            [
                f.sideband_level_factor_h1,
                f.sideband_level_factor_h2,
                f.sideband_level_factor_h3,
            ] = m.sideband_level_factor;
        }
        if let (Some(f_g), Some(zp), Some(zg)) =
            (f_g, kinematics.pinion_teeth(), kinematics.gear_teeth())
        {
            let ratio = zg as f64 / zp as f64;
            if let Some((k, m)) = self.shaft_tsa(window, f_g, Some(zg as usize), Some(ratio)) {
                self.last_tsa[1].extend_from_slice(&self.tsa_buf);
                f.tsa_revolutions_gear = k as u64;
                f.tsa_points_per_rev_gear = m.points_per_rev as u64;
                f.tsa_rms_gear = fin(m.tsa_rms);
                f.fm0_gear = m.fm0;
                f.fm4_gear = fin(m.difference.kurtosis);
                f.m6a_gear = fin(m.difference.m6a);
                f.m8a_gear = fin(m.difference.m8a);
                f.energy_ratio_gear = fin(m.energy_ratio);
                f.residual_variance_gear = fin(m.residual.variance);
                f.difference_variance_gear = fin(m.difference.variance);
                f.event_spread_gear = m.event_spread;
                f.na4_gear = run.gear_residual.update(m.residual.variance, m.residual.m4);
                f.nb4_gear = m
                    .envelope
                    .and_then(|e| run.gear_envelope.update(e.variance, e.m4));
                [
                    f.sideband_index_gear_h1,
                    f.sideband_index_gear_h2,
                    f.sideband_index_gear_h3,
                ] = m.sideband_index;
                [
                    f.sideband_level_factor_gear_h1,
                    f.sideband_level_factor_gear_h2,
                    f.sideband_level_factor_gear_h3,
                ] = m.sideband_level_factor;
            }
        }
        Ok(f)
    }

    /// Resolves the pinion shaft frequency and fills `self.pulses` with pulse times (s) from the
    /// window's first sample, one per revolution of the shaft (pinion or detected line).
    fn resolve_speed(&mut self, window_start_s: f64, kin: &Kinematics) -> Speed {
        let fs = self.sample_rate_hz;
        let t_last = (self.window_len - 1) as f64 / fs;
        self.pulses.clear();
        let none = |source| Speed {
            source,
            basis: "none",
            shaft_hz: None,
        };
        let (source, basis, f_p) = match kin.speed() {
            SpeedSource::Constant { pinion_shaft_hz } => {
                ("constant", "pinion_shaft", *pinion_shaft_hz)
            }
            SpeedSource::Tacho { pulse_times_s } => {
                let from = pulse_times_s.partition_point(|&p| p < window_start_s);
                let to = pulse_times_s.partition_point(|&p| p <= window_start_s + t_last);
                let inside = &pulse_times_s[from..to];
                if inside.len() < 2 {
                    return none("tacho_insufficient");
                }
                self.pulses
                    .extend(inside.iter().map(|p| p - window_start_s));
                let span = inside[inside.len() - 1] - inside[0];
                return Speed {
                    source: "tacho",
                    basis: "pinion_shaft",
                    shaft_hz: Some((inside.len() - 1) as f64 / span),
                };
            }
            SpeedSource::Tacholess => {
                let Some(line) =
                    detect_fundamental(&self.spectrum, self.config.tacholess_min_hz, fs / 2.0)
                else {
                    return none("none");
                };
                match kin.pinion_teeth() {
                    None => ("tacholess_orders", "detected_line", line.frequency_hz),
                    Some(zp) => {
                        let zp = zp as f64;
                        let mut candidates = vec![(1.0, 1.0 / zp), (zp, 1.0)];
                        if let Some(zg) = kin.gear_teeth() {
                            candidates.push((zg as f64, zp / zg as f64));
                        }
                        // (mesh multiple of the line, pinion frequency per line frequency)
                        let best = candidates
                            .into_iter()
                            .filter(|(q, _)| q * line.frequency_hz < fs / 2.0)
                            .map(|(q, p)| {
                                let extra = (q / 10.0).ceil() as usize;
                                let score =
                                    harmonic_sum(&self.spectrum, q * line.frequency_hz, extra);
                                (score, q, p, extra)
                            })
                            .max_by(|a, b| a.0.total_cmp(&b.0));
                        let Some((_, q, p, extra)) = best else {
                            return none("none");
                        };
                        // Refine from the mesh line: its relative precision is the best.
                        let f_m = self
                            .spectrum
                            .peak_near(q * line.frequency_hz, 1 + extra)
                            .map(|pk| pk.frequency_hz)
                            .unwrap_or(q * line.frequency_hz);
                        ("tacholess", "pinion_shaft", f_m * p / q)
                    }
                }
            }
        };
        let revs = (t_last * f_p).floor() as usize;
        self.pulses.extend((0..=revs).map(|k| k as f64 / f_p));
        Speed {
            source,
            basis,
            shaft_hz: Some(f_p),
        }
    }

    /// The TSA of a shaft turning at `shaft_hz` and its metrics; pulses are `self.pulses`
    /// (`ratio = None`) or derived from them (one every `ratio` of them). `None` when no full
    /// finite revolution fits in the window.
    fn shaft_tsa(
        &mut self,
        window: &[f64],
        shaft_hz: f64,
        mesh_order: Option<usize>,
        ratio: Option<f64>,
    ) -> Option<(usize, ShaftMetrics)> {
        let fs = self.sample_rate_hz;
        let l = match self.config.tsa_points_per_rev {
            Some(l) => l,
            None => ((fs / shaft_hz).ceil() as usize)
                .next_power_of_two()
                .clamp(MIN_POINTS_PER_REV, self.config.max_tsa_points_per_rev),
        };
        self.tsa_buf.resize(l, 0.0);
        self.rev_buf.resize(l, 0.0);
        let derived;
        let pulses: &[f64] = match ratio {
            None => &self.pulses,
            Some(q) => {
                derived = derived_pulse_times(&self.pulses, q);
                &derived
            }
        };
        if !self.keys_ready {
            self.keys.build(window);
            self.keys_ready = true;
        }
        let (used, _) = tsa_into(
            window,
            &self.keys,
            fs,
            pulses,
            &mut self.tsa_buf,
            &mut self.rev_buf,
        );
        if used == 0 {
            return None;
        }
        let spec = OrderSpec {
            mesh_order,
            shaft_orders: self.config.shaft_orders,
            envelope_half_width_orders: self.config.sidebands_per_side,
        };
        let m = shaft_metrics_with(&self.tsa_buf, &spec, &mut self.plans, &mut self.work);
        Some((used, m))
    }
}
