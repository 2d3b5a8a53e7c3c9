//! The service's Prometheus metrics (`prometheus-client`, one registry per server), served as
//! OpenMetrics text on `GET /metrics`. Names follow the Prometheus conventions: a
//! `gearcm_serve_` prefix, base units (seconds), counters ending in `_total`.
//!
//! | metric | kind | what |
//! |---|---|---|
//! | `gearcm_serve_files_received_total` | counter | complete inputs taken from the sources |
//! | `gearcm_serve_files_analysed_total` | counter | inputs whose rows are all in the lake |
//! | `gearcm_serve_files_failed_total` | counter | inputs that could not be read |
//! | `gearcm_serve_files_dropped_total{reason}` | counter | inputs not analysed: `duplicate` (content already done), `no_baseline`, `truncated_mcap` |
//! | `gearcm_serve_windows_received_total` | counter | feature windows extracted |
//! | `gearcm_serve_windows_analysed_total` | counter | windows judged and written as flag rows |
//! | `gearcm_serve_windows_dropped_total{reason}` | counter | windows cut short, `partial`: before a gap or at the end of a log (`gearcm features` drops them too) |
//! | `gearcm_serve_window_processing_seconds` | histogram | per window: its log's read, features and comparison time over the log's windows |
//! | `gearcm_serve_backlog_files` | gauge | inputs queued or being analysed |
//! | `gearcm_serve_inputs_pending{reason}` | gauge | inputs seen but not complete: `part`, `growing` |
//! | `gearcm_serve_last_committed_window_timestamp_seconds` | gauge | start (UTC) of the latest window committed to the lake |
//! | `gearcm_serve_baseline_reloads_total{outcome}` | counter | baseline reloads, `ok` or `failed` |
//! | `gearcm_build_info{version}` | info | the gearcm version |
//!
//! `files_analysed_total` and `windows_analysed_total` start from the checkpoint's totals, so
//! they count every input of the lake once across restarts and `windows_analysed_total`
//! equals the flag rows in the lake; the others count since the process started.

use std::sync::atomic::AtomicU64;

use prometheus_client::encoding::EncodeLabelSet;
use prometheus_client::metrics::counter::Counter;
use prometheus_client::metrics::family::Family;
use prometheus_client::metrics::gauge::Gauge;
use prometheus_client::metrics::histogram::{Histogram, exponential_buckets};
use prometheus_client::metrics::info::Info;
use prometheus_client::registry::{Registry, Unit};

/// A `reason` label.
#[derive(Debug, Clone, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct Reason {
    /// Why.
    pub reason: String,
}

/// An `outcome` label.
#[derive(Debug, Clone, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct Outcome {
    /// `ok` or `failed`.
    pub outcome: String,
}

/// The metrics of one server.
#[derive(Debug)]
pub struct Metrics {
    registry: Registry,
    /// Inputs taken.
    pub files_received: Counter,
    /// Inputs analysed.
    pub files_analysed: Counter,
    /// Inputs that failed.
    pub files_failed: Counter,
    /// Inputs dropped, by reason.
    pub files_dropped: Family<Reason, Counter>,
    /// Windows extracted.
    pub windows_received: Counter,
    /// Windows judged and written.
    pub windows_analysed: Counter,
    /// Windows dropped, by reason.
    pub windows_dropped: Family<Reason, Counter>,
    /// Processing time per window (s).
    pub window_processing: Histogram,
    /// Inputs queued or being analysed.
    pub backlog_files: Gauge,
    /// Inputs not complete yet, by reason.
    pub inputs_pending: Family<Reason, Gauge>,
    /// Start of the latest committed window (s since the epoch, UTC).
    pub last_committed_window: Gauge<f64, AtomicU64>,
    /// Baseline reloads, by outcome.
    pub baseline_reloads: Family<Outcome, Counter>,
}

impl Metrics {
    /// A registry with every metric, the analysed counters starting at `analysed_files` and
    /// `analysed_windows` (the checkpoint's totals).
    pub fn new(analysed_files: u64, analysed_windows: u64) -> Self {
        let mut registry = Registry::default();
        let m = Self {
            registry: Registry::default(),
            files_received: Counter::default(),
            files_analysed: Counter::default(),
            files_failed: Counter::default(),
            files_dropped: Family::default(),
            windows_received: Counter::default(),
            windows_analysed: Counter::default(),
            windows_dropped: Family::default(),
            // 1 ms to 65 s: a window of a debug build over a long log to a fast one.
            window_processing: Histogram::new(exponential_buckets(0.001, 2.0, 17)),
            backlog_files: Gauge::default(),
            inputs_pending: Family::default(),
            last_committed_window: Gauge::default(),
            baseline_reloads: Family::default(),
        };
        m.files_analysed.inc_by(analysed_files);
        m.windows_analysed.inc_by(analysed_windows);
        for reason in ["duplicate", "no_baseline", "truncated_mcap"] {
            let _ = m.files_dropped.get_or_create(&reason_label(reason));
        }
        let _ = m.windows_dropped.get_or_create(&reason_label("partial"));
        for reason in ["part", "growing"] {
            let _ = m.inputs_pending.get_or_create(&reason_label(reason));
        }
        let p = "gearcm_serve_";
        registry.register(
            format!("{p}files_received"),
            "Complete inputs taken from the sources",
            m.files_received.clone(),
        );
        registry.register(
            format!("{p}files_analysed"),
            "Inputs whose feature and flag rows are all in the lake",
            m.files_analysed.clone(),
        );
        registry.register(
            format!("{p}files_failed"),
            "Inputs that could not be read",
            m.files_failed.clone(),
        );
        registry.register(
            format!("{p}files_dropped"),
            "Inputs not analysed, by reason",
            m.files_dropped.clone(),
        );
        registry.register(
            format!("{p}windows_received"),
            "Feature windows extracted",
            m.windows_received.clone(),
        );
        registry.register(
            format!("{p}windows_analysed"),
            "Windows judged against a baseline and written as flag rows",
            m.windows_analysed.clone(),
        );
        registry.register(
            format!("{p}windows_dropped"),
            "Windows lost, by reason",
            m.windows_dropped.clone(),
        );
        registry.register_with_unit(
            format!("{p}window_processing"),
            "Processing time per window: its log's read, features and comparison over its windows",
            Unit::Seconds,
            m.window_processing.clone(),
        );
        registry.register(
            format!("{p}backlog_files"),
            "Inputs queued or being analysed",
            m.backlog_files.clone(),
        );
        registry.register(
            format!("{p}inputs_pending"),
            "Inputs seen but not complete yet, by reason",
            m.inputs_pending.clone(),
        );
        registry.register(
            format!("{p}last_committed_window_timestamp_seconds"),
            "Start of the latest window committed to the lake (UTC)",
            m.last_committed_window.clone(),
        );
        registry.register(
            format!("{p}baseline_reloads"),
            "Baseline reloads, by outcome",
            m.baseline_reloads.clone(),
        );
        registry.register(
            "gearcm_build",
            "The gearcm build",
            Info::new(vec![("version".to_string(), crate::VERSION.to_string())]),
        );
        Self { registry, ..m }
    }

    /// The OpenMetrics text of every metric.
    pub fn encode(&self) -> String {
        let mut text = String::new();
        // Writing into a String cannot fail.
        let _ = prometheus_client::encoding::text::encode(&mut text, &self.registry);
        text
    }
}

/// The label of `reason`.
pub fn reason_label(reason: &str) -> Reason {
    Reason {
        reason: reason.to_string(),
    }
}
