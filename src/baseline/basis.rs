//! What a baseline's features depend on ([`FeatureBasis`]): the feature-table layout, the
//! features that got statistics, and per channel the sampling rate, the window length and the
//! tooth counts the features were computed with. [`FeatureBasis::outside`] says why a window
//! cannot be judged against the baseline.
//!
//! No feature is treated as independent of the sampling rate: a higher rate widens the band
//! the time-domain statistics (RMS, kurtosis, crest factor) integrate over, and with the same
//! window length in seconds it changes the Welch segment, hence the resolution and the level
//! of every spectral line and sideband; the TSA metrics resample each revolution onto a
//! number of points set by the samples per revolution. A window of another rate or length is
//! therefore not judged (and says why) rather than compared on a subset of features.

use std::collections::BTreeMap;

use crate::features::{FEATURE_SCHEMA_VERSION, FeatureRow, WindowFeatures};

use super::set::{FeatureRecord, FeatureSet};

/// Relative difference below which two sampling rates are the same rate (rates are written
/// and read as decimal text, which round-trips an `f64` exactly; the margin covers rates
/// computed by a division).
pub const RATE_REL_TOLERANCE: f64 = 1e-9;

/// What one channel's baseline features were computed from.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChannelBasis {
    /// Channel.
    pub channel: String,
    /// Sampling rate (Hz); `None` when the windows did not record it.
    pub sample_rate_hz: Option<f64>,
    /// Samples per window.
    pub window_samples: Option<u64>,
    /// Window length (s): `window_samples / sample_rate_hz`.
    pub window_s: Option<f64>,
    /// Tooth counts (pinion, gear) the mesh and gear-shaft features used; `None`: the
    /// features are in orders of a detected shaft line (no tooth counts).
    pub teeth: Option<[u32; 2]>,
}

/// What the features of a baseline depend on.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FeatureBasis {
    /// Layout version of the feature table the windows had ([`FEATURE_SCHEMA_VERSION`]).
    pub feature_schema_version: u64,
    /// The features that got statistics in every operating bin, sorted: a bin without one of
    /// them has been edited.
    pub feature_set: Vec<String>,
    /// Per channel, sorted by channel.
    pub channels: Vec<ChannelBasis>,
}

/// The one value of `values` (NaN and missing skipped), or `Err` with two that differ.
fn single<T: PartialEq + Copy>(
    values: impl Iterator<Item = Option<T>>,
) -> Result<Option<T>, (T, T)> {
    let mut one = None;
    for v in values.flatten() {
        match one {
            None => one = Some(v),
            Some(o) if o != v => return Err((o, v)),
            Some(_) => {}
        }
    }
    Ok(one)
}

/// Sampling rate (Hz) of a window, where its row recorded it.
pub fn record_rate_hz(set: &FeatureSet, r: &FeatureRecord) -> Option<f64> {
    Some(set.value(r, FeatureRow::NAMES.sample_rate_hz)).filter(|f| f.is_finite() && *f > 0.0)
}

/// Samples of a window: the finite ones used plus the non-finite ones excluded.
pub fn record_window_samples(set: &FeatureSet, r: &FeatureRecord) -> Option<u64> {
    let n = WindowFeatures::NAMES;
    let used = set.value(r, n.samples_used);
    let excluded = set.value(r, n.nonfinite_count);
    let total = used + if excluded.is_finite() { excluded } else { 0.0 };
    (total.is_finite() && total > 0.0).then_some(total.round() as u64)
}

/// Tooth counts (pinion, gear) a window's features used, from its mesh, pinion and gear shaft
/// frequencies (`f_mesh = z_p f_p = z_g f_g`); `None` without a mesh frequency.
pub fn record_teeth(set: &FeatureSet, r: &FeatureRecord) -> Option<[u32; 2]> {
    let n = WindowFeatures::NAMES;
    let mesh = set.value(r, n.mesh_frequency_hz);
    let fp = set.value(r, n.shaft_frequency_hz);
    let fg = set.value(r, n.gear_shaft_frequency_hz);
    let count = |shaft: f64| {
        let z = mesh / shaft;
        (z.is_finite() && z >= 1.0 && z < f64::from(u32::MAX)).then(|| z.round() as u32)
    };
    Some([count(fp)?, count(fg)?])
}

/// Whether two rates are the same within [`RATE_REL_TOLERANCE`].
fn same_rate(a: f64, b: f64) -> bool {
    (a - b).abs() <= RATE_REL_TOLERANCE * a.abs().max(b.abs())
}

impl FeatureBasis {
    /// The basis of the windows of `set`, whose statistics are the bins' `features`
    /// (`bin_features`: the feature names of each bin). A channel whose windows disagree on
    /// rate, length or tooth counts is an error naming the channel and both values.
    pub fn of_set<'a>(
        set: &FeatureSet,
        bin_features: impl Iterator<Item = Vec<&'a str>>,
    ) -> Result<FeatureBasis, String> {
        let mut by_channel: BTreeMap<&str, Vec<&FeatureRecord>> = BTreeMap::new();
        for r in &set.records {
            by_channel.entry(r.channel.as_str()).or_default().push(r);
        }
        let mut channels = Vec::new();
        for (channel, recs) in by_channel {
            let disagree = |what: &str, a: String, b: String| {
                format!(
                    "channel `{channel}`: the windows have {what} {a} and {b}; a baseline needs one (build one per {what})"
                )
            };
            let rate = single(
                recs.iter()
                    .map(|r| record_rate_hz(set, r).map(f64::to_bits)),
            )
            .map_err(|(a, b)| {
                disagree(
                    "sampling rate (Hz)",
                    f64::from_bits(a).to_string(),
                    f64::from_bits(b).to_string(),
                )
            })?
            .map(f64::from_bits);
            let window = single(recs.iter().map(|r| record_window_samples(set, r)))
                .map_err(|(a, b)| disagree("samples per window", a.to_string(), b.to_string()))?;
            let teeth = single(recs.iter().map(|r| record_teeth(set, r)))
                .map_err(|(a, b)| disagree("tooth counts", format!("{a:?}"), format!("{b:?}")))?;
            channels.push(ChannelBasis {
                channel: channel.to_string(),
                sample_rate_hz: rate,
                window_samples: window,
                window_s: rate.zip(window).map(|(fs, n)| n as f64 / fs),
                teeth,
            });
        }
        let mut common: Option<Vec<&str>> = None;
        for names in bin_features {
            common = Some(match common {
                None => names,
                Some(c) => c.into_iter().filter(|n| names.contains(n)).collect(),
            });
        }
        let mut feature_set: Vec<String> = common
            .unwrap_or_default()
            .into_iter()
            .map(str::to_string)
            .collect();
        feature_set.sort();
        Ok(FeatureBasis {
            feature_schema_version: FEATURE_SCHEMA_VERSION,
            feature_set,
            channels,
        })
    }

    /// The basis of `channel`.
    pub fn channel(&self, channel: &str) -> Option<&ChannelBasis> {
        self.channels.iter().find(|c| c.channel == channel)
    }

    /// Why window `r` of `set` cannot be judged against a baseline of this basis (another
    /// sampling rate, window length or tooth counts than its channel's), `None` when it can
    /// (also for a channel the basis does not know: the operating-bin look-up then says so).
    pub fn outside(&self, set: &FeatureSet, r: &FeatureRecord) -> Option<String> {
        let b = self.channel(&r.channel)?;
        let rate = record_rate_hz(set, r);
        match (rate, b.sample_rate_hz) {
            (Some(fs), Some(bfs)) if !same_rate(fs, bfs) => {
                return Some(format!(
                    "channel `{}` is sampled at {fs} Hz, the baseline's at {bfs} Hz: every feature depends on the rate (bandwidth, Welch resolution, samples per revolution), so it is not judged; build a baseline at {fs} Hz or resample the log to {bfs} Hz",
                    r.channel
                ));
            }
            (None, Some(bfs)) => {
                return Some(format!(
                    "channel `{}`: the window does not record its sampling rate, the baseline's is {bfs} Hz; re-run `gearcm features` to record it",
                    r.channel
                ));
            }
            _ => {}
        }
        if let (Some(n), Some(bn)) = (record_window_samples(set, r), b.window_samples)
            && n != bn
        {
            let secs = |n: u64, fs: Option<f64>| {
                fs.map_or(String::new(), |fs| format!(" ({} s)", n as f64 / fs))
            };
            return Some(format!(
                "channel `{}`: windows of {n} samples{}, the baseline's of {bn}{}: the spectral features depend on the window length; use --window-s {}",
                r.channel,
                secs(n, rate),
                secs(bn, b.sample_rate_hz),
                b.window_s
                    .map_or("of the baseline".to_string(), |w| w.to_string()),
            ));
        }
        // A window without a mesh frequency (no speed found) says nothing of its tooth counts.
        if let (Some(t), Some(bt)) = (record_teeth(set, r), b.teeth)
            && t != bt
        {
            return Some(format!(
                "channel `{}`: the features were computed with {}/{} teeth, the baseline's with {}/{}: the mesh and gear-shaft features are not comparable; give --gear of the baseline's pair",
                r.channel, t[0], t[1], bt[0], bt[1]
            ));
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn single_value_or_the_first_two_that_differ() {
        assert_eq!(single([None, Some(2), Some(2)].into_iter()), Ok(Some(2)));
        assert_eq!(single([Some(1), None, Some(3)].into_iter()), Err((1, 3)));
        assert_eq!(single::<u8>([None].into_iter()), Ok(None));
    }

    #[test]
    fn rates_equal_within_the_tolerance() {
        assert!(same_rate(50_000.0, 50_000.0 * (1.0 + 1e-12)));
        assert!(!same_rate(50_000.0, 100_000.0));
    }
}
