//! The feature row: one window of one channel, identified, with its [`WindowFeatures`].
//!
//! This is what the feature stage hands to the baseline and flag stages and what the feature
//! table (`io::feature_table`) writes, one row per (file, channel, window).

use super::WindowFeatures;

/// Version of the feature table's layout, written in its `schema_version` column.
pub const FEATURE_SCHEMA_VERSION: u64 = 2;

/// One window of one channel: where it comes from and its features.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FeatureRow {
    /// Source file (as given on the command line).
    pub file: String,
    /// Channel name (MCAP topic or CSV column).
    pub channel: String,
    /// Unit of the channel's samples.
    pub unit: String,
    /// Window start on the run's time axis (s).
    pub window_start_s: f64,
    /// Window start as microseconds since the Unix epoch (UTC), where the log gives its start.
    pub window_start_utc_us: Option<i64>,
    /// Pinion torque of the run (N m), where the log's metadata gives it.
    pub load_nm: Option<f64>,
    /// The log's label (metadata), empty when none.
    pub label: String,
    /// The window's features.
    pub features: WindowFeatures,
}
