//! Alert levels calibrated on healthy data: the leave-one-file-out scores of the healthy files
//! and the level that at most a given fraction of them reach.
//!
//! Each healthy file is scored against a baseline built from the other healthy files
//! (`pipeline::calibrate`); its channel score is the persistent score `compare` gives. For a
//! target false-alarm rate `R` and the `N` scores of a channel sorted in descending order
//! `d_1 >= d_2 >= ... >= d_N`, at most `m = floor(R N)` files may reach the alert level, so the
//! level is the smallest number above `d_{m+1}` ([`alert_level`]): exactly the `m` highest
//! scores reach it when they are distinct. The danger level is twice the alert level, the
//! ratio of the fixed defaults (4 and 8).

/// The leave-one-out score of one healthy file on one channel.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FileScore {
    /// The healthy file.
    pub file: String,
    /// Its channel score against the baseline of the other files (None: not judged, e.g.
    /// outside their operating range).
    pub score: Option<f64>,
}

/// The calibrated levels of one channel.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ChannelLevels {
    /// The channel.
    pub channel: String,
    /// `|z|` level of an alert.
    pub alert: f64,
    /// `|z|` level of a danger.
    pub danger: f64,
    /// Healthy files whose leave-one-out score reaches `alert`.
    pub healthy_alerts: u64,
    /// The leave-one-out score of every healthy file.
    pub scores: Vec<FileScore>,
}

/// Calibrated alert levels of a baseline.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Calibration {
    /// Target false-alarm rate (fraction of healthy files).
    pub false_alarm_rate: f64,
    /// Per channel (channels with no judged healthy file keep the fixed levels).
    pub channels: Vec<ChannelLevels>,
}

impl Calibration {
    /// The levels of `channel`, if it was calibrated.
    pub fn levels(&self, channel: &str) -> Option<&ChannelLevels> {
        self.channels.iter().find(|c| c.channel == channel)
    }
}

/// The alert level that at most `floor(rate N)` of the `N` finite `scores` reach (`None`
/// without a finite score): the next number above the `(floor(rate N) + 1)`-th largest.
///
/// ```
/// use gearcm::baseline::alert_level;
/// // 20 scores 1..=20, rate 0.1: two may alarm, so the level lies just above the third
/// // largest (18) and only 19 and 20 reach it.
/// let scores: Vec<f64> = (1..=20).map(f64::from).collect();
/// assert_eq!(alert_level(&scores, 0.1), Some(18f64.next_up()));
/// assert_eq!(alert_level(&scores, 0.0), Some(20f64.next_up()));
/// ```
pub fn alert_level(scores: &[f64], rate: f64) -> Option<f64> {
    let mut s: Vec<f64> = scores.iter().copied().filter(|v| v.is_finite()).collect();
    if s.is_empty() {
        return None;
    }
    s.sort_by(|a, b| b.total_cmp(a));
    let m = ((rate * s.len() as f64).floor() as usize).min(s.len() - 1);
    Some(s[m].next_up())
}
