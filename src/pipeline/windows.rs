//! logs -> windows: the samples of one channel cut into windows of `window_s` seconds, each
//! full window handed to the channel's [`Extractor`] as it fills, so memory holds one window
//! per channel whatever the length of the log.
//!
//! The channels of a CSV log share one extractor ([`ChannelWindows::new_shared`] and
//! [`ChannelWindows::push_with`]): an extractor's plans and work buffers are several window
//! lengths, so 10,000 columns with one each would hold 10,000 copies of what one of them
//! needs at a time. Each shared channel keeps only the plot of its last window.
//!
//! A window left shorter at the end of a channel, or before a gap in its sample indices, is
//! dropped and counted; samples that overlap ones already seen are skipped.

use crate::features::{
    Extractor, ExtractorConfig, FeatureError, FeatureRow, Kinematics, RunState, TORQUE_LOAD_UNIT,
};

use super::extract::{ChannelPlot, ExtractError};

/// Fewest samples a window may hold: below this the Welch spectrum has too few bins to be of use.
pub const MIN_WINDOW_SAMPLES: usize = 64;

/// Most samples a window may hold: 2^22 (4,194,304, 84 s at 50 kHz). The extractor keeps a few
/// buffers of this length per channel (window, FFT, spectrum), some 100 MB at the bound; a
/// longer window is refused before anything is allocated.
pub const MAX_WINDOW_SAMPLES: usize = 1 << 22;

/// Highest sample rate a channel may have (Hz): 10 MHz, above any accelerometer or acoustic
/// emission front end of a gearbox. A rate above it (or not finite, or not positive) is refused.
pub const MAX_SAMPLE_RATE_HZ: f64 = 1e7;

/// Longest window `--window-s` may ask for (s): one hour.
pub const MAX_WINDOW_S: f64 = 3600.0;

/// Highest constant pinion shaft speed `--shaft-hz` may give (Hz): 2 kHz, 120,000 rpm.
pub const MAX_SHAFT_HZ: f64 = 2000.0;

/// Checks a sample rate (Hz): finite, positive and at most [`MAX_SAMPLE_RATE_HZ`].
pub fn plausible_sample_rate(sample_rate_hz: f64) -> bool {
    sample_rate_hz.is_finite() && sample_rate_hz > 0.0 && sample_rate_hz <= MAX_SAMPLE_RATE_HZ
}

/// Samples in a window of `window_s` at `sample_rate_hz`, if within
/// `MIN_WINDOW_SAMPLES..=MAX_WINDOW_SAMPLES`; else the rounded count as `f64` (`Err`).
pub fn window_samples(window_s: f64, sample_rate_hz: f64) -> Result<usize, f64> {
    let n = (window_s * sample_rate_hz).round();
    if n >= MIN_WINDOW_SAMPLES as f64 && n <= MAX_WINDOW_SAMPLES as f64 {
        Ok(n as usize)
    } else {
        Err(n)
    }
}

/// The windows of one channel being cut and extracted.
pub struct ChannelWindows {
    /// The channel's name (topic or CSV column).
    pub channel: String,
    /// Unit of its samples.
    pub unit: String,
    /// Its sample rate (Hz).
    pub sample_rate_hz: f64,
    /// Samples per window.
    pub window_len: usize,
    /// Samples of the window being filled.
    buf: Vec<f64>,
    /// Channel sample index of `buf[0]`.
    start_index: u64,
    /// Channel sample index the next sample will have.
    next_index: u64,
    /// The channel's own extractor; `None` when it shares one ([`ChannelWindows::push_with`]).
    extractor: Option<Extractor>,
    /// The last window's spectrum step, spectrum and TSAs, kept when the extractor is shared.
    kept_plot: Option<(f64, Vec<f64>, [Vec<f64>; 2])>,
    run: RunState,
    /// The rows of the full windows so far.
    pub rows: Vec<FeatureRow>,
    /// Time of sample 0 (ns since the Unix epoch), where the log gives it.
    pub start_time_ns: Option<u64>,
    /// Pinion torque of the run (N m), where the log gives it.
    pub load_nm: Option<f64>,
    /// The log's label.
    pub label: String,
    /// Windows dropped (short, before a gap or at the end).
    pub dropped_windows: u64,
    /// Samples in those windows.
    pub dropped_samples: u64,
    /// Samples that were not finite.
    pub nonfinite_samples: u64,
}

impl ChannelWindows {
    /// Windows of `window_s` seconds of a channel of `file`.
    pub fn new(
        file: &str,
        channel: &str,
        unit: &str,
        sample_rate_hz: f64,
        window_s: f64,
    ) -> Result<Self, ExtractError> {
        let mut windows = Self::new_shared(file, channel, unit, sample_rate_hz, window_s)?;
        windows.extractor = Some(windows.new_extractor(file)?);
        Ok(windows)
    }

    /// Windows of a channel without an extractor of its own: its windows go to the one given
    /// to [`ChannelWindows::push_with`] (made by [`ChannelWindows::new_extractor`]).
    pub fn new_shared(
        file: &str,
        channel: &str,
        unit: &str,
        sample_rate_hz: f64,
        window_s: f64,
    ) -> Result<Self, ExtractError> {
        if !plausible_sample_rate(sample_rate_hz) {
            return Err(ExtractError::SampleRate {
                file: file.to_string(),
                channel: channel.to_string(),
                sample_rate_hz,
            });
        }
        let window_len = window_samples(window_s, sample_rate_hz).map_err(|samples| {
            let (file, channel) = (file.to_string(), channel.to_string());
            if samples < MIN_WINDOW_SAMPLES as f64 {
                ExtractError::WindowTooShort {
                    file,
                    channel,
                    window_s,
                    sample_rate_hz,
                    samples: samples as usize,
                }
            } else {
                ExtractError::WindowTooLong {
                    file,
                    channel,
                    window_s,
                    sample_rate_hz,
                    samples,
                }
            }
        })?;
        Ok(Self {
            channel: channel.to_string(),
            unit: unit.to_string(),
            sample_rate_hz,
            window_len,
            buf: Vec::with_capacity(window_len),
            start_index: 0,
            next_index: 0,
            extractor: None,
            kept_plot: None,
            run: RunState::default(),
            rows: Vec::new(),
            start_time_ns: None,
            load_nm: None,
            label: String::new(),
            dropped_windows: 0,
            dropped_samples: 0,
            nonfinite_samples: 0,
        })
    }

    /// An extractor for this channel's rate and window length.
    pub fn new_extractor(&self, file: &str) -> Result<Extractor, ExtractError> {
        Extractor::new(
            self.sample_rate_hz,
            self.window_len,
            ExtractorConfig::for_window(self.sample_rate_hz, self.window_len),
        )
        .map_err(|source| ExtractError::Extractor {
            file: file.to_string(),
            channel: self.channel.clone(),
            source,
        })
    }

    /// Drops the partial window (before a gap or at the end).
    pub fn drop_partial(&mut self) {
        if !self.buf.is_empty() {
            self.dropped_windows += 1;
            self.dropped_samples += self.buf.len() as u64;
            self.buf.clear();
        }
    }

    /// Adds samples whose first has channel index `first_index`, extracted by the channel's
    /// own extractor.
    pub fn push<T: Copy + Into<f64>>(
        &mut self,
        first_index: u64,
        samples: &[T],
        file: &str,
        kin: &Kinematics,
    ) -> Result<(), ExtractError> {
        let Some(mut extractor) = self.extractor.take() else {
            unreachable!("push on windows made by new_shared: use push_with");
        };
        let r = self.push_with(&mut extractor, first_index, samples, file, kin);
        self.extractor = Some(extractor);
        r
    }

    /// Adds samples whose first has channel index `first_index`, extracted by `extractor`
    /// (one of this channel's rate and window length); the plot of each window is kept.
    pub fn push_with<T: Copy + Into<f64>>(
        &mut self,
        extractor: &mut Extractor,
        first_index: u64,
        samples: &[T],
        file: &str,
        kin: &Kinematics,
    ) -> Result<(), ExtractError> {
        let shared = self.extractor.is_none();
        let mut samples = samples;
        if first_index > self.next_index {
            // Gap: the window in progress would span missing samples.
            self.drop_partial();
            self.next_index = first_index;
        } else if first_index < self.next_index {
            // Overlap: skip the samples already seen.
            let skip = ((self.next_index - first_index) as usize).min(samples.len());
            samples = &samples[skip..];
        }
        if self.buf.is_empty() {
            self.start_index = self.next_index;
        }
        for &s in samples {
            self.buf.push(s.into());
            self.next_index += 1;
            if self.buf.len() == self.window_len {
                let window_start_s = self.start_index as f64 / self.sample_rate_hz;
                let features = extractor
                    .extract(&self.buf, window_start_s, kin, &mut self.run)
                    .map_err(|source: FeatureError| ExtractError::Window {
                        file: file.to_string(),
                        channel: self.channel.clone(),
                        window_start_s,
                        source,
                    })?;
                self.nonfinite_samples += features.nonfinite_count;
                self.rows.push(FeatureRow {
                    file: file.to_string(),
                    channel: self.channel.clone(),
                    unit: self.unit.clone(),
                    window_start_s,
                    window_start_utc_us: self
                        .start_time_ns
                        .map(|t0| (t0 / 1000) as i64 + (window_start_s * 1e6).round() as i64),
                    load_nm: self.load_nm,
                    load: self.load_nm,
                    load_unit: if self.load_nm.is_some() {
                        TORQUE_LOAD_UNIT.to_string()
                    } else {
                        String::new()
                    },
                    speed_rpm: features
                        .shaft_frequency_hz
                        .filter(|f| f.is_finite())
                        .map(|f| f * 60.0),
                    asset_id: String::new(),
                    label: self.label.clone(),
                    sample_rate_hz: Some(self.sample_rate_hz),
                    features,
                });
                if shared {
                    let spectrum = extractor.spectrum();
                    self.kept_plot = Some((
                        spectrum.frequency_step_hz,
                        spectrum.amplitude.clone(),
                        [
                            extractor.last_tsa(false).to_vec(),
                            extractor.last_tsa(true).to_vec(),
                        ],
                    ));
                }
                self.buf.clear();
                self.start_index = self.next_index;
            }
        }
        Ok(())
    }

    /// The plot of the last full window, if there was one.
    pub fn plot(&self, teeth: Option<(u32, u32)>) -> Option<ChannelPlot> {
        let last = self.rows.last()?;
        let (frequency_step_hz, amplitude, tsa) = match (&self.extractor, &self.kept_plot) {
            (Some(e), _) => (
                e.spectrum().frequency_step_hz,
                e.spectrum().amplitude.clone(),
                [e.last_tsa(false).to_vec(), e.last_tsa(true).to_vec()],
            ),
            (None, Some((step, amplitude, tsa))) => (*step, amplitude.clone(), tsa.clone()),
            (None, None) => return None,
        };
        Some(ChannelPlot {
            file: last.file.clone(),
            channel: self.channel.clone(),
            unit: self.unit.clone(),
            window_start_s: last.window_start_s,
            frequency_step_hz,
            amplitude,
            tsa,
            shaft_hz: last.features.shaft_frequency_hz,
            gear_shaft_hz: last.features.gear_shaft_frequency_hz,
            mesh_hz: last.features.mesh_frequency_hz,
            teeth,
        })
    }
}
