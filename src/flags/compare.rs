//! Comparing windows of features with a baseline: deviations, window levels, persistence and a
//! status and score per channel and per log.
//!
//! For every window of a channel the operating bin of the baseline is found
//! ([`Baseline::bin_for`]) and each monitored feature gets its robust deviation `z`
//! ([`Thresholds::deviation`]). The window's score is `s_i = max_f |z_f|`. The persistent score
//! after window `i` is the `k`-th largest of `s_{i-n+1} .. s_i`: it reaches a threshold exactly
//! when at least `k` of the last `n` windows do (the [`Persistence`] rule), so the channel's
//! **score** (the largest persistent score) grows with the deviation and its **status** is the
//! level of that score. A run with fewer than `k` windows uses `k = windows` and says so.
//!
//! A channel is *unanalysed* when it has no window, no window with a matching baseline bin or no
//! monitored feature that could be computed; its status is then `alert` (never `ok`: a log that
//! could not be judged must not pass), with the reason.

use crate::baseline::{
    Baseline, FeatureSet, OperatingBin, RobustStats, ShaftVariances, apply_star_metrics,
    describe_speed, stats_for,
};

use crate::features::{WindowFeatureNames, WindowFeatures};

use super::diagnosis::{Diagnosis, diagnose_channel, diagnose_log};
use super::{Level, Persistence, Thresholds};

/// The feature names, from the row definition.
const N: WindowFeatureNames = WindowFeatures::NAMES;

/// Features judged against the baseline by default: the time-domain level and shape, the mesh
/// harmonics, the sideband ratios and the TSA metrics of both shafts. Features that follow the
/// speed (frequencies) or the run length (counts) are not judged.
pub const MONITORED: &[&str] = &[
    N.rms,
    N.kurtosis,
    N.crest_factor,
    N.mesh_amplitude_h1,
    N.mesh_amplitude_h2,
    N.mesh_amplitude_h3,
    N.ser_h1,
    N.ser_h2,
    N.ser_h3,
    N.ser_gear_h1,
    N.ser_gear_h2,
    N.ser_gear_h3,
    N.fm0,
    N.fm4,
    N.na4,
    N.m6a,
    N.energy_ratio,
    N.envelope_amplitude_o1,
    N.fm0_gear,
    N.fm4_gear,
    N.na4_gear,
    N.m6a_gear,
    N.energy_ratio_gear,
    N.envelope_amplitude_gear_o1,
];

/// Features the diagnosis reads by value (their healthy value says nothing about a fault's
/// kind, so they are not judged against the baseline).
pub const SHAPE_FEATURES: &[&str] = &[N.event_spread, N.event_spread_gear];

/// Settings of a comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct CompareOptions {
    /// Deviation thresholds.
    pub thresholds: Thresholds,
    /// Persistence rule.
    pub persistence: Persistence,
    /// Features judged.
    pub monitored: Vec<String>,
    /// Use the alert and danger levels the baseline calibrated for each channel
    /// ([`crate::baseline::Calibration`]) instead of `thresholds.alert` and `danger`, where it
    /// has them.
    pub use_calibration: bool,
}

impl Default for CompareOptions {
    fn default() -> Self {
        Self {
            thresholds: Thresholds::default(),
            persistence: Persistence::default(),
            monitored: MONITORED.iter().map(|s| s.to_string()).collect(),
            use_calibration: true,
        }
    }
}

/// One feature of one window against the baseline.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Deviation {
    /// Feature name.
    pub name: String,
    /// Value in the window (None: not computed).
    pub value: Option<f64>,
    /// Baseline median.
    pub median: f64,
    /// Scale the deviation divides by.
    pub scale: f64,
    /// Robust deviation `z` (None: no value).
    pub z: Option<f64>,
}

/// One window's verdict.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct WindowVerdict {
    /// Window start (s).
    pub window_start_s: f64,
    /// Shaft frequency of the window (Hz).
    pub shaft_hz: Option<f64>,
    /// Index of the baseline bin used (None: no matching bin).
    pub bin: Option<usize>,
    /// Load of the window's operating point (in the unit of its feature table).
    pub load: Option<f64>,
    /// Why the window lies outside the operating range of a baseline that follows the load
    /// (None: inside, or the baseline does not follow the load).
    pub outside: Option<String>,
    /// Deviation of each monitored feature (in the order of [`CompareOptions::monitored`]).
    pub deviations: Vec<Deviation>,
    /// `max |z|` (NaN: nothing judged).
    pub score: f64,
    /// Level of this window alone (None: not judged).
    pub level: Option<Level>,
    /// Persistent score after this window.
    pub persistent_score: f64,
    /// Persistent level after this window.
    pub persistent_level: Level,
}

/// Verdict of one channel of one log.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ChannelVerdict {
    /// Source file.
    pub file: String,
    /// Channel.
    pub channel: String,
    /// Unit.
    pub unit: String,
    /// Whether the channel could be judged.
    pub analysed: bool,
    /// Windows outside the operating range of a baseline that follows the load.
    pub outside_range: usize,
    /// Why not, or a caveat on the judgement.
    pub notes: Vec<String>,
    /// Windows in time order.
    pub windows: Vec<WindowVerdict>,
    /// Status: `ok`, `alert` or `danger` (`alert` when unanalysed).
    pub status: Level,
    /// Largest persistent score (0 when unanalysed).
    pub score: f64,
    /// Median deviation of each monitored feature over the judged windows, with the median
    /// value and the baseline median (None: no window had it).
    pub typical: Vec<Deviation>,
    /// Median over the run's windows of the shape features ([`SHAPE_FEATURES`]) the diagnosis
    /// reads as values, not as deviations.
    pub shape: std::collections::BTreeMap<String, f64>,
    /// Persistence actually used (`k` lowered to the window count for short runs).
    pub persistence: Persistence,
    /// The diagnosis.
    pub diagnosis: Diagnosis,
}

/// Verdict of one log: the worst of its channels.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LogVerdict {
    /// Source file.
    pub file: String,
    /// Worst channel status (`alert` when no channel could be judged).
    pub status: Level,
    /// Largest channel score.
    pub score: f64,
    /// Whether at least one channel was judged.
    pub analysed: bool,
    /// Channels.
    pub channels: Vec<ChannelVerdict>,
    /// The diagnosis of the log (that of its worst channel, with the others' agreement).
    pub diagnosis: Diagnosis,
}

/// `k`-th largest of `values` (NaN counts as not reaching anything).
fn kth_largest(values: &[f64], k: usize) -> f64 {
    let mut v: Vec<f64> = values
        .iter()
        .map(|x| if x.is_nan() { f64::NEG_INFINITY } else { *x })
        .collect();
    v.sort_by(|a, b| b.total_cmp(a));
    v.get(k.saturating_sub(1))
        .copied()
        .filter(|x| x.is_finite())
        .unwrap_or(0.0)
}

fn median(values: &[f64]) -> Option<f64> {
    RobustStats::from_values(values).ok().map(|s| s.median)
}

/// Compares every (file, channel) run of `set` with `baseline`; logs in first-seen order.
///
/// NA4* and FM4* of the windows are formed against the healthy variances of each window's bin
/// ([`apply_star_metrics`]) before the comparison.
pub fn compare(set: &FeatureSet, baseline: &Baseline, options: &CompareOptions) -> Vec<LogVerdict> {
    let mut set = set.clone();
    let bins: Vec<Option<usize>> = set
        .records
        .iter()
        .map(|r| {
            baseline
                .bin_for(&r.channel, r.shaft_hz, r.load_nm)
                .map(|b| bin_index(baseline, b))
        })
        .collect();
    let variances: Vec<ShaftVariances> = bins
        .iter()
        .map(|b| b.map(|b| baseline.bins[b].variances).unwrap_or_default())
        .collect();
    apply_star_metrics(&mut set, &variances);
    let columns: Vec<Option<usize>> = options.monitored.iter().map(|m| set.index(m)).collect();

    let mut logs: Vec<LogVerdict> = Vec::new();
    for run in set.runs() {
        let first = &set.records[run[0]];
        let own = channel_options(baseline, &first.channel, options);
        let options = &own;
        let mut windows = Vec::with_capacity(run.len());
        for &i in &run {
            let r = &set.records[i];
            let bin = bins[i];
            let mut deviations = Vec::new();
            let mut score = f64::NAN;
            let outside = bin.and_then(|b| {
                let m = baseline.bins[b].load_model.as_ref()?;
                m.check(r.load, &r.load_unit).err().map(|w| m.describe(&w))
            });
            if let Some(b) = bin
                && outside.is_none()
            {
                let stats = &baseline.bins[b];
                for (name, col) in options.monitored.iter().zip(&columns) {
                    let Some(s) = stats_for(stats, name, r.load) else {
                        continue;
                    };
                    let s = &s;
                    let value = col.map(|c| r.values[c]).filter(|v| v.is_finite());
                    let z = value.map(|v| options.thresholds.deviation(v, s));
                    if let Some(z) = z
                        && (score.is_nan() || z.abs() > score)
                    {
                        score = z.abs();
                    }
                    deviations.push(Deviation {
                        name: name.clone(),
                        value,
                        median: s.median,
                        scale: value.map_or(options.thresholds.scale(s), |v| {
                            options.thresholds.scale_toward(v, s)
                        }),
                        z,
                    });
                }
            }
            windows.push(WindowVerdict {
                window_start_s: r.window_start_s,
                shaft_hz: r.shaft_hz,
                bin,
                load: r.load,
                outside,
                deviations,
                score,
                level: options.thresholds.level(score),
                persistent_score: 0.0,
                persistent_level: Level::Ok,
            });
        }
        let mut shape = std::collections::BTreeMap::new();
        for name in SHAPE_FEATURES {
            if let Some(c) = set.index(name) {
                let v: Vec<f64> = run.iter().map(|&i| set.records[i].values[c]).collect();
                if let Some(m) = median(&v) {
                    shape.insert(name.to_string(), m);
                }
            }
        }
        let channel = judge_channel(
            first.file.clone(),
            first.channel.clone(),
            first.unit.clone(),
            windows,
            shape,
            baseline,
            options,
        );
        match logs.iter_mut().find(|l| l.file == channel.file) {
            Some(l) => l.channels.push(channel),
            None => logs.push(LogVerdict {
                file: channel.file.clone(),
                status: Level::Ok,
                score: 0.0,
                analysed: false,
                channels: vec![channel],
                diagnosis: Diagnosis::default(),
            }),
        }
    }
    for log in &mut logs {
        finish_log(log);
    }
    logs
}

/// The options a channel is judged with: the baseline's calibrated levels for it when it has
/// them and `options.use_calibration`, else `options` as they are.
pub fn channel_options(
    baseline: &Baseline,
    channel: &str,
    options: &CompareOptions,
) -> CompareOptions {
    let mut own = options.clone();
    if options.use_calibration
        && let Some(levels) = baseline
            .calibration
            .as_ref()
            .and_then(|c| c.levels(channel))
    {
        own.thresholds.alert = levels.alert;
        own.thresholds.danger = levels.danger;
    }
    own
}

/// A log whose file could not be read or gave no window: unanalysed, status `alert`.
pub fn unanalysed_log(file: &str, reason: &str) -> LogVerdict {
    let mut log = LogVerdict {
        file: file.to_string(),
        status: Level::Alert,
        score: 0.0,
        analysed: false,
        channels: Vec::new(),
        diagnosis: Diagnosis::default(),
    };
    log.diagnosis = Diagnosis::unanalysed(reason);
    log
}

fn bin_index(baseline: &Baseline, bin: &OperatingBin) -> usize {
    baseline
        .bins
        .iter()
        .position(|b| std::ptr::eq(b, bin))
        .expect("the bin comes from this baseline")
}

fn judge_channel(
    file: String,
    channel: String,
    unit: String,
    mut windows: Vec<WindowVerdict>,
    shape: std::collections::BTreeMap<String, f64>,
    baseline: &Baseline,
    options: &CompareOptions,
) -> ChannelVerdict {
    let mut notes = Vec::new();
    let judged = windows.iter().filter(|w| !w.score.is_nan()).count();
    let no_bin = windows.iter().filter(|w| w.bin.is_none()).count();
    let outside_range = windows.iter().filter(|w| w.outside.is_some()).count();
    let mut persistence = options.persistence;
    if judged > 0 && judged < persistence.k {
        notes.push(format!(
            "only {judged} judged window(s): persistence lowered from {} of {} to {judged} of {}",
            persistence.k, persistence.n, persistence.n
        ));
        persistence.k = judged;
    }
    if no_bin > 0 {
        let speeds: Vec<f64> = windows
            .iter()
            .filter(|w| w.bin.is_none())
            .filter_map(|w| w.shaft_hz)
            .collect();
        let at = median(&speeds).map_or("no detected speed".to_string(), |f| {
            format!("{f:.2} Hz shaft speed")
        });
        let known: Vec<String> = baseline
            .bins
            .iter()
            .filter(|b| b.channel == channel)
            .map(describe_speed)
            .collect();
        notes.push(format!(
            "{no_bin} of {} windows have no baseline bin (at {at}; the baseline has {} for this channel)",
            windows.len(),
            if known.is_empty() {
                "no bin".to_string()
            } else {
                known.join(", ")
            }
        ));
    }
    if let Some(why) = windows.iter().find_map(|w| w.outside.as_ref()) {
        notes.push(format!(
            "{outside_range} of {} windows outside the baseline's operating range ({why})",
            windows.len()
        ));
    }
    let scores: Vec<f64> = windows.iter().map(|w| w.score).collect();
    let mut best = 0.0f64;
    for i in 0..windows.len() {
        let start = (i + 1).saturating_sub(persistence.n);
        let p = if persistence.k == 0 {
            0.0
        } else {
            kth_largest(&scores[start..=i], persistence.k)
        };
        windows[i].persistent_score = p;
        windows[i].persistent_level = options.thresholds.level(p).unwrap_or(Level::Ok);
        best = best.max(p);
    }
    // Typical deviation per feature: medians over the judged windows.
    let mut typical = Vec::new();
    for name in &options.monitored {
        let devs: Vec<&Deviation> = windows
            .iter()
            .flat_map(|w| w.deviations.iter().filter(|d| &d.name == name))
            .collect();
        if devs.is_empty() {
            continue;
        }
        let zs: Vec<f64> = devs.iter().filter_map(|d| d.z).collect();
        let vals: Vec<f64> = devs.iter().filter_map(|d| d.value).collect();
        typical.push(Deviation {
            name: name.clone(),
            value: median(&vals),
            median: median(&devs.iter().map(|d| d.median).collect::<Vec<_>>()).unwrap_or(f64::NAN),
            scale: median(&devs.iter().map(|d| d.scale).collect::<Vec<_>>()).unwrap_or(f64::NAN),
            z: median(&zs),
        });
    }
    let analysed = judged > 0;
    let status = if analysed {
        options.thresholds.level(best).unwrap_or(Level::Ok)
    } else {
        if windows.is_empty() {
            notes.push("no feature window".to_string());
        } else if no_bin == windows.len() {
            notes.push("no window matches an operating bin of the baseline".to_string());
        } else if outside_range == 0 {
            notes.push("no monitored feature could be computed in any window".to_string());
        }
        Level::Alert
    };
    let mut verdict = ChannelVerdict {
        file,
        channel,
        unit,
        analysed,
        outside_range,
        notes,
        windows,
        status,
        score: if analysed { best } else { 0.0 },
        typical,
        shape,
        persistence,
        diagnosis: Diagnosis::default(),
    };
    verdict.diagnosis = diagnose_channel(&verdict, baseline, options);
    verdict
}

fn finish_log(log: &mut LogVerdict) {
    log.analysed = log.channels.iter().any(|c| c.analysed);
    log.status = log
        .channels
        .iter()
        .map(|c| c.status)
        .max()
        .unwrap_or(Level::Alert);
    log.score = log.channels.iter().map(|c| c.score).fold(0.0, f64::max);
    log.diagnosis = diagnose_log(log);
}
