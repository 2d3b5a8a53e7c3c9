//! Report: one self-contained HTML page for maintenance teams.
//!
//! [`render_html`] turns a [`ReportData`] (plain values gathered by the caller from the
//! compare stage) into one HTML5 document:
//!
//! * a header with the title, the generator, the reproducibility note, the baseline and the
//!   thresholds;
//! * `id="summary"`: one table row per log with a status badge (ok green, alert amber, danger
//!   red), its score and the first sentence of its diagnosis;
//! * one `<section class="log">` per log with the diagnosis, the evidence and, per channel, the
//!   trend of robust deviations with the `±alert` and `±danger` lines, the spectrum with its
//!   markers (log amplitude axis), the TSA waveform of each gear and the feature table.
//!
//! The page loads nothing: all CSS sits in one `<style>` element, plots are inline SVG, there
//! is no JavaScript, and every string of the input is HTML-escaped ([`escape`]). Non-finite
//! numbers print as `n/a` in text and are left out of drawings. Spectra are decimated to at
//! most [`MAX_PLOT_POINTS`] points per plot by a peak-preserving rule ([`decimate_max`]), so a
//! 10^5-bin spectrum costs about 30 kB of SVG.
//!
//! The module depends on no other stage: the caller fills the structs.
//!
//! ```
//! use gearcm::report::{BaselineInfo, ReportData, ThresholdInfo, format_number, render_html};
//! let data = ReportData {
//!     title: "Line 3 <gearbox>".into(),
//!     generated_by: format!("gearcm {}", gearcm::VERSION),
//!     generated_note: "seed 7".into(),
//!     baseline: BaselineInfo {
//!         kind: "data-driven".into(),
//!         source: "baseline.json".into(),
//!         gear: "spur 23/47".into(),
//!         windows: 120,
//!         schema_version: 1,
//!     },
//!     thresholds: ThresholdInfo { alert: 4.0, danger: 8.0, persistence_k: 3, persistence_n: 5 },
//!     logs: vec![],
//! };
//! let html = render_html(&data);
//! assert!(html.contains("<h1>Line 3 &lt;gearbox&gt;</h1>") && html.contains("id=\"summary\""));
//! assert_eq!(format_number(12345.0), "12.3e3");
//! assert_eq!(format_number(f64::NAN), "n/a");
//! ```

mod format;
mod html;
mod svg;

pub use format::{escape, format_number};
pub use svg::{MAX_PLOT_POINTS, decimate_max};

/// Everything the report shows.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ReportData {
    /// Page title and heading.
    pub title: String,
    /// Program and version that made the report, e.g. `gearcm 0.1.0`.
    pub generated_by: String,
    /// Free sentence shown in the header: the configuration and seeds that reproduce the report.
    pub generated_note: String,
    /// The baseline the logs were compared with.
    pub baseline: BaselineInfo,
    /// Deviation thresholds and persistence rule of the flags.
    pub thresholds: ThresholdInfo,
    /// One entry per compared log, in the order shown.
    pub logs: Vec<LogReport>,
}

/// Where the baseline came from.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BaselineInfo {
    /// `data-driven` (from healthy logs) or `model-based` (from simulated healthy runs).
    pub kind: String,
    /// The file(s) or run the baseline was built from.
    pub source: String,
    /// The gear pair the baseline belongs to.
    pub gear: String,
    /// Number of feature windows in the baseline.
    pub windows: u64,
    /// Version of the baseline file schema.
    pub schema_version: u64,
}

/// Deviation thresholds on `|z|` and the persistence rule (a level counts when at least
/// `persistence_k` of the last `persistence_n` windows reach it).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ThresholdInfo {
    /// `|z|` from which a window is an alert (dimensionless).
    pub alert: f64,
    /// `|z|` from which a window is a danger (dimensionless).
    pub danger: f64,
    /// Windows out of `persistence_n` that must reach a level.
    pub persistence_k: usize,
    /// Length of the persistence window, in feature windows.
    pub persistence_n: usize,
}

/// The verdict on one log.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LogReport {
    /// The log file.
    pub file: String,
    /// `ok`, `alert` or `danger`.
    pub status: String,
    /// `false` when the log could not be analysed (its status is then `alert`); the report says
    /// so prominently.
    pub analysed: bool,
    /// Score that grows with the deviation (dimensionless).
    pub score: f64,
    /// One-paragraph verdict in plain words.
    pub diagnosis: String,
    /// Evidence sentences behind the verdict.
    pub evidence: Vec<String>,
    /// Per-channel details.
    pub channels: Vec<ChannelReport>,
}

/// The details of one vibration channel of a log.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ChannelReport {
    /// Channel (sensor) name.
    pub channel: String,
    /// Unit of the channel's samples, e.g. `m/s^2`.
    pub unit: String,
    /// `ok`, `alert` or `danger`.
    pub status: String,
    /// Score of the channel (dimensionless).
    pub score: f64,
    /// Deviations of the features over time.
    pub trend: Trend,
    /// Amplitude spectrum with markers, when one was computed.
    pub spectrum: Option<SpectrumPlot>,
    /// Time-synchronous averages, one per shaft.
    pub tsa: Vec<Waveform>,
    /// Deviation of each feature from the baseline.
    pub features: Vec<FeatureDeviation>,
}

/// Robust deviations `z` (dimensionless) of features per window, plotted against time with
/// horizontal lines at `±alert` and `±danger`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Trend {
    /// Start time of each window (s).
    pub window_start_s: Vec<f64>,
    /// One series per feature, `values[i]` belonging to `window_start_s[i]`.
    pub series: Vec<Series>,
}

/// One named series of a trend.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Series {
    /// Feature name.
    pub name: String,
    /// Deviation `z` per window; `None` where the window has no value (a gap in the line).
    pub values: Vec<Option<f64>>,
}

/// An amplitude spectrum with frequency markers.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SpectrumPlot {
    /// Frequency of each bin (Hz), ascending.
    pub frequency_hz: Vec<f64>,
    /// Amplitude of each bin, in `unit`.
    pub amplitude: Vec<f64>,
    /// Unit of the amplitude, e.g. `m/s^2`.
    pub unit: String,
    /// Frequencies to mark.
    pub markers: Vec<Marker>,
}

/// A marked frequency of a spectrum.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Marker {
    /// Marked frequency (Hz).
    pub frequency_hz: f64,
    /// What the frequency is.
    pub kind: MarkerKind,
    /// Text shown with the marker, e.g. `2 f_m`.
    pub label: String,
}

/// The kinds of spectrum marker (drawn in one colour each).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MarkerKind {
    /// The mesh frequency `f_m = z f_shaft`.
    Mesh,
    /// A harmonic `k f_m` of the mesh frequency.
    Harmonic,
    /// A sideband `k f_m ± j f_shaft`.
    Sideband,
    /// A shaft frequency or its harmonic.
    Shaft,
}

/// A time-synchronous average over one shaft revolution.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Waveform {
    /// `pinion` or `gear`.
    pub shaft: String,
    /// Number of teeth of the gear on that shaft, when known (draws tooth-pitch ticks).
    pub teeth: Option<u32>,
    /// TSA over one revolution, equally spaced in angle (channel unit).
    pub samples: Vec<f64>,
}

/// The deviation of one feature from its baseline.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FeatureDeviation {
    /// Feature name.
    pub name: String,
    /// Value in the log (feature units).
    pub value: Option<f64>,
    /// Baseline median (feature units).
    pub baseline_median: Option<f64>,
    /// Baseline robust scale (feature units).
    pub baseline_sigma: Option<f64>,
    /// Robust deviation `z` (dimensionless).
    pub z: Option<f64>,
    /// `ok`, `alert`, `danger` or `n/a`.
    pub level: String,
}

/// Renders the report as one self-contained HTML5 document (see the module docs).
pub fn render_html(data: &ReportData) -> String {
    html::page(data)
}
