//! gearcm's analysis logs: the results of `gearcm compare` and `gearcm demo` as an MCAP file
//! that Foxglove and Lichtblick plot without any plugin, and the dashboard layouts for them.
//!
//! # Layout of an analysis log
//!
//! Every channel carries JSON messages (`message_encoding = "json"`) described by a JSON Schema
//! (`schema encoding = "jsonschema"`), so a viewer can plot them without protobuf:
//!
//! - `/features/<channel>` ([`features_topic`]), schema `gearcm.WindowFeatures`: one message per
//!   window, `log_time` = window start, a flat object
//!   `{"window_start_s": f64, "score": f64, "level": "ok|alert|danger", <feature>: f64 ...}`.
//!   A feature (or score) that could not be computed is left out of the message. Plot paths look
//!   like `/features/housing.rms`.
//! - `/deviation/<channel>` ([`deviation_topic`]), schema `gearcm.WindowDeviations`: the same
//!   shape with each feature's robust deviation `z = (x − median) / scale` from the baseline
//!   (dimensionless), so a trend plot can draw the alert and danger levels as constant lines.
//! - `/flags` ([`TOPIC_FLAGS`]), schema `foxglove.Log` (the schema of the Foxglove SDK, its six
//!   required fields `timestamp {sec, nsec}`, `level`, `message`, `name`, `file`, `line`): one
//!   message per flag change or diagnosis sentence; `name` is the channel, `level` maps
//!   `ok` → 2 INFO, `alert` → 3 WARNING, `danger` → 4 ERROR ([`log_level`]).
//! - `/spectrum/<channel>` ([`spectrum_topic`]), schema `gearcm.Spectrum`:
//!   `{"frequency_hz": [..], "amplitude": [..], "unit": ".."}`, a window's amplitude spectrum.
//! - `/tsa/<channel>/<shaft>` ([`tsa_topic`], shaft `pinion` or `gear`), schema
//!   `gearcm.TsaWaveform`: `{"angle_deg": [..], "amplitude": [..], "unit": ".."}`, one
//!   revolution of the time-synchronous average at angles `θ_j = 360° · j / L`, `j = 0..L−1`.
//! - One metadata record named `gearcm` with the keys of the vibration logs
//!   ([`LogMetadata`](crate::io::mcap::LogMetadata): `label`, `seed`, `gear`,
//!   `gearcm_version`, `start_time_ns`, the caller's extra keys) and `kind = "analysis"`
//!   ([`ANALYSIS_KIND`]).
//! - `log_time = publish_time = start_time_ns + round(t · 10⁹)` nanoseconds, `t` the time of the
//!   window in seconds from the start of the analysed log.
//! - lz4-compressed chunks and a summary section, written under a temporary name and renamed
//!   onto the final path by [`AnalysisWriter::finish`] ([`crate::io::atomic`]).
//!
//! The JSON Schemas use only what the viewers' schema parser (`parseJsonSchema` of
//! `@foxglove/mcap-support`, the same in Lichtblick) accepts: each property has one `type`
//! (`number`, `integer`, `string`, `object`, `array` with one item `type`) or a `oneOf` of
//! numeric `const`s; a type list such as `["number", "null"]` would make the viewer refuse the
//! whole channel. Hence no `null` is written: a window's missing value is left out, and
//! non-finite values in spectra and waveforms are refused.
//!
//! # Dashboards
//!
//! [`foxglove_layout`] and [`lichtblick_layout`] build the layout files in `dashboards/` from the
//! same topic functions the writer uses; the integration test `dashboards::` checks that the
//! committed files are exactly what these functions return and that every message path in them
//! names a topic and a field that gearcm writes.
//!
//! The module is split by concern: [`topics`] (the contract: names, fields, schemas),
//! [`writer`] ([`AnalysisWriter`]) and [`dashboards`] (the layouts).

pub mod dashboards;
pub mod topics;
pub mod writer;

pub use dashboards::{
    DASHBOARD_AMPLITUDES, DASHBOARD_CHANNELS, DASHBOARD_FEATURES, DASHBOARD_SHAPE, Dashboard,
    dashboard_layout, foxglove_layout, layout_file_text, lichtblick_layout,
};
pub use topics::{
    ANALYSIS_KIND, DEVIATION_SCHEMA_NAME, DEVIATION_TOPIC_PREFIX, FEATURES_SCHEMA_NAME,
    FEATURES_TOPIC_PREFIX, JSON_MESSAGE_ENCODING, JSON_SCHEMA_ENCODING, KIND_METADATA_KEY,
    LEVEL_FIELD, LOG_SCHEMA_NAME, REQUIRED_WINDOW_FIELDS, SCORE_FIELD, SPECTRUM_SCHEMA_NAME,
    SPECTRUM_TOPIC_PREFIX, Shaft, TOPIC_FLAGS, TSA_SCHEMA_NAME, TSA_TOPIC_PREFIX, WINDOW_FIELDS,
    WINDOW_START_FIELD, deviation_topic, features_topic, float_columns, log_level, spectrum_topic,
    tsa_topic,
};
pub use writer::{AnalysisError, AnalysisSummary, AnalysisWriter};
