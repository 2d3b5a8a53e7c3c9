//! healthy features -> leave-one-file-out scores -> calibrated alert levels: each healthy file
//! is judged against a baseline of the other healthy files built with the same options, and
//! each channel's alert level is the one at most the target fraction of them reach
//! ([`crate::baseline::alert_level`]).

use rayon::prelude::*;

use crate::baseline::{
    Baseline, BaselineKind, BaselineOptions, BuildError, Calibration, ChannelLevels, FeatureSet,
    FileScore, alert_level,
};
use crate::flags::{CompareOptions, compare};

/// Why the levels cannot be calibrated.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum CalibrateError {
    /// A rate outside `0..1`.
    #[error("false_alarm_rate = {0}: a fraction of healthy files from 0 to below 1 (0.05 = 5 %)")]
    Rate(f64),
    /// Fewer than two healthy files.
    #[error(
        "{0} healthy file(s): leave-one-file-out calibration needs at least two (each is judged against the others)"
    )]
    TooFewFiles(usize),
    /// A baseline of the other files cannot be built.
    #[error(transparent)]
    Build(#[from] BuildError),
}

/// A healthy file's channel and its leave-one-out score.
type Scored = (String, String, Option<f64>);

/// The calibrated levels for `rate` from the healthy windows `set` (files by their `file`),
/// baselines built with `options`, windows judged with `compare_options` (fixed levels).
pub fn calibrate(
    set: &FeatureSet,
    options: BaselineOptions,
    rate: f64,
    compare_options: &CompareOptions,
) -> Result<Calibration, CalibrateError> {
    if !(rate.is_finite() && (0.0..1.0).contains(&rate)) {
        return Err(CalibrateError::Rate(rate));
    }
    let mut files: Vec<&str> = Vec::new();
    for r in &set.records {
        if !files.contains(&r.file.as_str()) {
            files.push(&r.file);
        }
    }
    if files.len() < 2 {
        return Err(CalibrateError::TooFewFiles(files.len()));
    }
    let fixed = CompareOptions {
        use_calibration: false,
        ..compare_options.clone()
    };
    let split = |file: &str| -> (FeatureSet, FeatureSet) {
        let (held, rest): (Vec<_>, Vec<_>) =
            set.records.iter().cloned().partition(|r| r.file == file);
        let with = |records| FeatureSet {
            names: set.names.clone(),
            records,
        };
        (with(rest), with(held))
    };
    // (file, channel, score) of every healthy file's channels.
    let scored: Vec<Result<Vec<Scored>, BuildError>> = files
        .par_iter()
        .map(|file| {
            let (rest, held) = split(file);
            let b = Baseline::build(&rest, BaselineKind::DataDriven, options, None, Vec::new())?;
            Ok(compare(&held, &b, &fixed)
                .into_iter()
                .flat_map(|log| log.channels)
                .map(|c| (c.file, c.channel, c.analysed.then_some(c.score)))
                .collect())
        })
        .collect();
    let mut all = Vec::new();
    for s in scored {
        all.extend(s?);
    }
    let mut channels: Vec<String> = all.iter().map(|(_, c, _)| c.clone()).collect();
    channels.sort();
    channels.dedup();
    let mut levels = Vec::new();
    for channel in channels {
        let scores: Vec<FileScore> = all
            .iter()
            .filter(|(_, c, _)| *c == channel)
            .map(|(f, _, s)| FileScore {
                file: f.clone(),
                score: *s,
            })
            .collect();
        let finite: Vec<f64> = scores.iter().filter_map(|s| s.score).collect();
        let Some(alert) = alert_level(&finite, rate) else {
            continue;
        };
        levels.push(ChannelLevels {
            channel,
            alert,
            danger: 2.0 * alert,
            healthy_alerts: finite.iter().filter(|s| **s >= alert).count() as u64,
            scores,
        });
    }
    Ok(Calibration {
        false_alarm_rate: rate,
        channels: levels,
    })
}
