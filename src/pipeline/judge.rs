//! one log + baseline -> feature rows and its verdict: the unit of work of `gearcm serve`, the
//! same stages `gearcm features` and `gearcm compare` chain over many logs
//! ([`super::extract::extract_file`], [`super::compare::judgeable`], [`super::compare::verdicts`]).
//!
//! A log is judged on its own: the persistence rule runs over the windows of each (file,
//! channel), as in `gearcm compare`, so judging logs one at a time gives the verdicts of
//! judging them together.

use std::path::Path;

use crate::baseline::Baseline;
use crate::features::FeatureRow;
use crate::flags::{CompareOptions, LogVerdict, Persistence, Thresholds, unanalysed_log};

use super::compare::{judgeable, verdicts};
use super::extract::{
    ChannelPlot, ExtractError, ExtractSettings, Extracted, LogFeatures, extract_file,
};

/// What one log gave.
#[derive(Debug, Clone)]
pub struct Judged {
    /// Its feature rows (channel by channel, in window order), `file` and `asset_id` set.
    pub rows: Vec<FeatureRow>,
    /// Its verdict.
    pub verdict: LogVerdict,
    /// The last window of each channel, as the report draws it.
    pub plots: Vec<ChannelPlot>,
    /// Windows cut short (before a gap or at the end of the log), over all channels.
    pub dropped_windows: u64,
    /// Gaps and overlaps met, one line each.
    pub discontinuities: Vec<String>,
}

/// The compare options of thresholds and a persistence rule, checked: `alert_z`, `danger_z`
/// given replace the baseline's calibrated levels (both absent: the calibrated ones, else
/// [`Thresholds::default`]); `1 <= k <= n`. The messages name the command-line flags.
pub fn compare_options(
    alert_z: Option<f64>,
    danger_z: Option<f64>,
    persist_k: usize,
    persist_n: usize,
) -> Result<CompareOptions, String> {
    let mut o = CompareOptions::default();
    let alert = alert_z.unwrap_or(Thresholds::default().alert);
    let danger = danger_z.unwrap_or(Thresholds::default().danger);
    if !(alert.is_finite() && alert > 0.0 && danger > alert) {
        return Err(format!(
            "--alert-z {alert} --danger-z {danger}: thresholds must be positive with danger above alert"
        ));
    }
    if persist_k == 0 || persist_n < persist_k {
        return Err(format!(
            "--persist-k {persist_k} --persist-n {persist_n}: need 1 <= k <= n"
        ));
    }
    o.use_calibration = alert_z.is_none() && danger_z.is_none();
    o.thresholds.alert = alert;
    o.thresholds.danger = danger;
    o.persistence = Persistence {
        k: persist_k,
        n: persist_n,
    };
    Ok(o)
}

/// Reads the log `path` under the name `name` (its rows' and verdict's `file`), gives its rows
/// the asset `asset` and judges it against `baseline`. A log that cannot be read is the error;
/// a log that is read but cannot be judged (no full window, another gear pair, outside the
/// baseline's basis) is an unanalysed verdict, as in `gearcm compare`.
pub fn judge_file(
    path: &Path,
    name: &str,
    asset: &str,
    settings: &ExtractSettings,
    baseline: &Baseline,
    options: &CompareOptions,
) -> Result<Judged, ExtractError> {
    let mut log: LogFeatures = extract_file(path, settings)?;
    log.name = name.to_string();
    for row in &mut log.rows {
        row.file = name.to_string();
        row.asset_id = asset.to_string();
    }
    let dropped_windows = log.summary["channels"]
        .as_array()
        .map(|cs| {
            cs.iter()
                .filter_map(|c| c["dropped_windows"].as_u64())
                .sum()
        })
        .unwrap_or(0);
    let discontinuities = log.discontinuities.clone();
    let extracted = Extracted::gather(&[name.to_string()], vec![Ok(log)]);
    let rows = extracted.rows.clone();
    let plots = extracted.plots.clone();
    let (set, failed) = judgeable(extracted, baseline);
    // One log in, one verdict out: `verdicts` gives each input log exactly one.
    let verdict = verdicts(&set, failed, baseline, options)
        .into_iter()
        .next()
        .unwrap_or_else(|| unanalysed_log(name, "the log gave no verdict"));
    Ok(Judged {
        rows,
        verdict,
        plots,
        dropped_windows,
        discontinuities,
    })
}
