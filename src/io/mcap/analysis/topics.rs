//! The topic contract of an analysis log: topic and schema names, the fields of the window
//! messages and the JSON Schemas of every channel (see the [module docs](super)).

use serde_json::{Map, Value, json};

use crate::features::{FeatureRow, FeatureValue, WindowFeatures};
use crate::flags::Level;

/// Prefix of the per-window feature topics: `/features/<channel>`.
pub const FEATURES_TOPIC_PREFIX: &str = "/features/";

/// Prefix of the per-window deviation topics: `/deviation/<channel>`.
pub const DEVIATION_TOPIC_PREFIX: &str = "/deviation/";

/// Topic of the flag log (schema `foxglove.Log`).
pub const TOPIC_FLAGS: &str = "/flags";

/// Prefix of the spectrum topics: `/spectrum/<channel>`.
pub const SPECTRUM_TOPIC_PREFIX: &str = "/spectrum/";

/// Prefix of the TSA waveform topics: `/tsa/<channel>/<shaft>`.
pub const TSA_TOPIC_PREFIX: &str = "/tsa/";

/// MCAP message encoding of every analysis channel.
pub const JSON_MESSAGE_ENCODING: &str = "json";

/// MCAP schema encoding of every analysis channel: the schema data is a JSON Schema.
pub const JSON_SCHEMA_ENCODING: &str = "jsonschema";

/// Schema name of `/features/<channel>`.
pub const FEATURES_SCHEMA_NAME: &str = "gearcm.WindowFeatures";

/// Schema name of `/deviation/<channel>`.
pub const DEVIATION_SCHEMA_NAME: &str = "gearcm.WindowDeviations";

/// Schema name of `/flags`: Foxglove's log message, which both viewers' Log panels read.
pub const LOG_SCHEMA_NAME: &str = "foxglove.Log";

/// Schema name of `/spectrum/<channel>`.
pub const SPECTRUM_SCHEMA_NAME: &str = "gearcm.Spectrum";

/// Schema name of `/tsa/<channel>/<shaft>`.
pub const TSA_SCHEMA_NAME: &str = "gearcm.TsaWaveform";

/// Metadata key that tells an analysis log from a vibration log.
pub const KIND_METADATA_KEY: &str = "kind";

/// Value of [`KIND_METADATA_KEY`] in an analysis log.
pub const ANALYSIS_KIND: &str = "analysis";

/// Field of a window message: the window start (s), the feature table's column of that name.
pub const WINDOW_START_FIELD: &str = FeatureRow::NAMES.window_start_s;

/// Field of a window message: the window's deviation score (dimensionless).
pub const SCORE_FIELD: &str = "score";

/// Field of a window message: the window's flag level (`ok`, `alert`, `danger`).
pub const LEVEL_FIELD: &str = "level";

/// Fields of every `/features/<channel>` and `/deviation/<channel>` message besides its
/// features (`score` is left out where it is not finite); a feature may not take one of these
/// names.
pub const WINDOW_FIELDS: [&str; 3] = [WINDOW_START_FIELD, SCORE_FIELD, LEVEL_FIELD];

/// Fields every `/features/<channel>` and `/deviation/<channel>` message has (the schema's
/// `required`).
pub const REQUIRED_WINDOW_FIELDS: [&str; 2] = [WINDOW_START_FIELD, LEVEL_FIELD];

/// A shaft whose time-synchronous average is logged.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Shaft {
    /// The pinion (driving) shaft.
    Pinion,
    /// The gear (driven) shaft.
    Gear,
}

impl Shaft {
    /// Both shafts, pinion first.
    pub const ALL: [Shaft; 2] = [Shaft::Pinion, Shaft::Gear];

    /// The name used in topics (`pinion`, `gear`).
    pub fn name(self) -> &'static str {
        match self {
            Shaft::Pinion => "pinion",
            Shaft::Gear => "gear",
        }
    }
}

/// The feature topic of a channel: `/features/<channel>`.
pub fn features_topic(channel: &str) -> String {
    format!("{FEATURES_TOPIC_PREFIX}{channel}")
}

/// The deviation topic of a channel: `/deviation/<channel>`.
pub fn deviation_topic(channel: &str) -> String {
    format!("{DEVIATION_TOPIC_PREFIX}{channel}")
}

/// The spectrum topic of a channel: `/spectrum/<channel>`.
pub fn spectrum_topic(channel: &str) -> String {
    format!("{SPECTRUM_TOPIC_PREFIX}{channel}")
}

/// The TSA waveform topic of a channel and shaft: `/tsa/<channel>/<shaft>`.
pub fn tsa_topic(channel: &str, shaft: Shaft) -> String {
    format!("{TSA_TOPIC_PREFIX}{channel}/{}", shaft.name())
}

/// The numeric columns of a feature-table row as `(name, value)` pairs, in the order of
/// [`WindowFeatures::COLUMNS`], for
/// [`AnalysisWriter::write_features`](super::AnalysisWriter::write_features) (counts such as
/// `samples_used` and text columns are left out).
pub fn float_columns(features: &WindowFeatures) -> Vec<(&'static str, Option<f64>)> {
    features
        .columns()
        .into_iter()
        .filter_map(|(name, value)| match value {
            FeatureValue::Float(value) => Some((name, value)),
            FeatureValue::Count(_) | FeatureValue::Text(_) | FeatureValue::UtcMicros(_) => None,
        })
        .collect()
}

/// Foxglove log level of a flag level: `ok` → 2 (INFO), `alert` → 3 (WARNING), `danger` → 4
/// (ERROR), the values of `foxglove.LogLevel`.
pub fn log_level(level: Level) -> u8 {
    match level {
        Level::Ok => 2,
        Level::Alert => 3,
        Level::Danger => 4,
    }
}

/// JSON Schema of a number.
fn number_schema(description: &str) -> Value {
    json!({ "type": "number", "description": description })
}

/// JSON Schema of `/features/<channel>` or `/deviation/<channel>` with the given features.
pub(super) fn window_schema(title: &str, features: &[String]) -> Value {
    let what = if title == DEVIATION_SCHEMA_NAME {
        "robust deviation z from the baseline (dimensionless)"
    } else {
        "feature value (unit of the feature-table column)"
    };
    let mut properties = Map::new();
    properties.insert(
        WINDOW_START_FIELD.into(),
        json!({ "type": "number", "description": "start of the window (s)" }),
    );
    properties.insert(
        SCORE_FIELD.into(),
        number_schema("deviation score of the window (dimensionless)"),
    );
    properties.insert(
        LEVEL_FIELD.into(),
        json!({
            "type": "string",
            "enum": [Level::Ok.name(), Level::Alert.name(), Level::Danger.name()],
            "description": "flag level of the window",
        }),
    );
    for name in features {
        properties.insert(name.clone(), number_schema(what));
    }
    json!({
        "title": title,
        "description": "one analysis window of one channel",
        "type": "object",
        "properties": properties,
        "required": REQUIRED_WINDOW_FIELDS,
    })
}

/// JSON Schema of `foxglove.Log`: the six required fields as the Foxglove SDK defines them,
/// except that `level` is declared `"type": "integer"` (0..=5) instead of the SDK's `oneOf` of
/// named constants, which older releases of the viewers' JSON Schema parser reject.
pub(super) fn log_schema() -> Value {
    json!({
        "title": LOG_SCHEMA_NAME,
        "description": "A log message",
        "type": "object",
        "properties": {
            "timestamp": {
                "type": "object",
                "title": "time",
                "properties": {
                    "sec": { "type": "integer", "minimum": 0 },
                    "nsec": { "type": "integer", "minimum": 0, "maximum": 999_999_999 },
                },
                "description": "Timestamp of log message",
            },
            "level": {
                "type": "integer",
                "minimum": 0,
                "maximum": 5,
                "description": "Log level (foxglove.LogLevel: 0 UNKNOWN, 1 DEBUG, 2 INFO, 3 WARNING, 4 ERROR, 5 FATAL)",
            },
            "message": { "type": "string", "description": "Log message" },
            "name": { "type": "string", "description": "Process or node name" },
            "file": { "type": "string", "description": "Filename" },
            "line": { "type": "integer", "minimum": 0, "description": "Line number in the file" },
        },
        "required": ["timestamp", "level", "message", "name", "file", "line"],
    })
}

/// JSON Schema of `/spectrum/<channel>`.
pub(super) fn spectrum_schema() -> Value {
    json!({
        "title": SPECTRUM_SCHEMA_NAME,
        "description": "amplitude spectrum of one window",
        "type": "object",
        "properties": {
            "frequency_hz": {
                "type": "array",
                "items": { "type": "number" },
                "description": "frequency of each bin (Hz)",
            },
            "amplitude": {
                "type": "array",
                "items": { "type": "number" },
                "description": "amplitude of each bin (unit)",
            },
            "unit": { "type": "string", "description": "unit of the amplitudes" },
        },
        "required": ["frequency_hz", "amplitude", "unit"],
    })
}

/// JSON Schema of `/tsa/<channel>/<shaft>`.
pub(super) fn tsa_schema() -> Value {
    json!({
        "title": TSA_SCHEMA_NAME,
        "description": "one revolution of a shaft's time-synchronous average",
        "type": "object",
        "properties": {
            "angle_deg": {
                "type": "array",
                "items": { "type": "number" },
                "description": "shaft angle from the once-per-revolution pulse (deg)",
            },
            "amplitude": {
                "type": "array",
                "items": { "type": "number" },
                "description": "averaged signal at each angle (unit)",
            },
            "unit": { "type": "string", "description": "unit of the amplitudes" },
        },
        "required": ["angle_deg", "amplitude", "unit"],
    })
}
