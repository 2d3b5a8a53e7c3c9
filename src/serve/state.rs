//! The service's state per asset (the verdicts of its logs, latest last) and the inputs that
//! could not be analysed, as the HTTP API shows them.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::flags::{Finding, Level, LogVerdict};
use crate::pipeline::compare::verdict_json;

/// The NAMUR NE 107 status signal (the OPC UA device health word) of a verdict: ok → Normal,
/// alert → Maintenance required, danger → Failure, a modification deviation → Out of
/// specification, unanalysed → Check function.
pub fn health_word(status: &str, finding: &str, analysed: bool) -> &'static str {
    if !analysed || finding == Finding::Unanalysed.name() {
        return "Check function";
    }
    if finding == Finding::ModificationDeviation.name() && status != Level::Ok.name() {
        return "Out of specification";
    }
    match status {
        "ok" => "Normal",
        "danger" => "Failure",
        _ => "Maintenance required",
    }
}

/// One log's verdict as the service keeps it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VerdictEntry {
    /// The log.
    pub file: String,
    /// Its asset.
    pub asset: String,
    /// Its content id.
    pub content: String,
    /// `ok`, `alert` or `danger`.
    pub status: String,
    /// The NE 107 health word ([`health_word`]).
    pub health: String,
    /// Its score.
    pub score: f64,
    /// Whether it was judged.
    pub analysed: bool,
    /// The finding (`healthy`, `root_crack`, ...).
    pub finding: String,
    /// The diagnosis sentence.
    pub diagnosis: String,
    /// Start of its first window (s since the epoch, UTC; None: the log has no start time).
    pub first_window_utc_s: Option<f64>,
    /// Start of its last window.
    pub last_window_utc_s: Option<f64>,
    /// Windows judged.
    pub windows: u64,
    /// The verdict as `gearcm compare --json` lists it.
    pub verdict: serde_json::Value,
}

impl VerdictEntry {
    /// The entry of `verdict` of the log whose windows start at `window_starts_utc_us`.
    pub fn new(
        verdict: &LogVerdict,
        asset: &str,
        content: &str,
        window_starts_utc_us: &[i64],
        windows: u64,
    ) -> Self {
        let s = |us: i64| us as f64 * 1e-6;
        Self {
            file: verdict.file.clone(),
            asset: asset.to_string(),
            content: content.to_string(),
            status: verdict.status.name().to_string(),
            health: health_word(
                verdict.status.name(),
                verdict.diagnosis.finding.name(),
                verdict.analysed,
            )
            .to_string(),
            // The score of an unanalysed log is 0 (flags::compare); JSON has no NaN.
            score: if verdict.score.is_finite() {
                verdict.score
            } else {
                0.0
            },
            analysed: verdict.analysed,
            finding: verdict.diagnosis.finding.name().to_string(),
            diagnosis: verdict.diagnosis.text.clone(),
            first_window_utc_s: window_starts_utc_us.iter().min().map(|&t| s(t)),
            last_window_utc_s: window_starts_utc_us.iter().max().map(|&t| s(t)),
            windows,
            verdict: verdict_json(verdict),
        }
    }
}

/// An input that is not analysed (yet): why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InputProblem {
    /// The input (relative to the inbox).
    pub file: String,
    /// `part`, `growing`, `truncated_mcap`, `failed`, `no_baseline`.
    pub kind: String,
    /// The reason, one line.
    pub reason: String,
}

/// What the service knows.
#[derive(Debug, Default)]
pub struct ServiceState {
    /// Verdicts per asset, in order of their last window (then file).
    pub assets: BTreeMap<String, Vec<VerdictEntry>>,
    /// Inputs that failed or were refused, by file.
    pub problems: BTreeMap<String, InputProblem>,
    /// Inputs seen but not complete, by file.
    pub pending: BTreeMap<String, InputProblem>,
    /// Whether the first full scan of every source has ended.
    pub scanned: bool,
    /// When the checkpoint was last written (s since the epoch, UTC).
    pub last_checkpoint_utc_s: Option<f64>,
}

impl ServiceState {
    /// Adds a verdict (replacing one of the same content).
    pub fn add(&mut self, entry: VerdictEntry) {
        let list = self.assets.entry(entry.asset.clone()).or_default();
        list.retain(|e| e.content != entry.content);
        list.push(entry);
        list.sort_by(|a, b| {
            let t = |e: &VerdictEntry| e.last_window_utc_s.unwrap_or(f64::NEG_INFINITY);
            t(a).total_cmp(&t(b)).then_with(|| a.file.cmp(&b.file))
        });
    }

    /// The latest verdict of each asset.
    pub fn latest(&self) -> Vec<&VerdictEntry> {
        self.assets.values().filter_map(|l| l.last()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::health_word;

    #[test]
    fn health_words_follow_ne_107() {
        // The mapping of issue 17 (NAMUR NE 107 status signals as the OPC UA health word).
        assert_eq!(health_word("ok", "healthy", true), "Normal");
        assert_eq!(
            health_word("alert", "root_crack", true),
            "Maintenance required"
        );
        assert_eq!(health_word("danger", "broken_tooth", true), "Failure");
        assert_eq!(
            health_word("alert", "modification_deviation", true),
            "Out of specification"
        );
        assert_eq!(health_word("alert", "unanalysed", false), "Check function");
    }
}
