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
//! - One metadata record named `gearcm` with the keys of the vibration logs ([`LogMetadata`]:
//!   `label`, `seed`, `gear`, `gearcm_version`, `start_time_ns`, the caller's extra keys) and
//!   `kind = "analysis"` ([`ANALYSIS_KIND`]).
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

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use ::mcap::Writer;
use ::mcap::records::MessageHeader;
use serde_json::{Map, Value, json};
use thiserror::Error;

use super::{
    LogMetadata, McapError, RESERVED_METADATA_KEYS, create_mcap, gearcm_record, vibration_topic,
};
use crate::features::{Column, WindowFeatures};
use crate::flags::{Level, Thresholds};
use crate::io::atomic::AtomicFile;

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

/// Fields of every `/features/<channel>` and `/deviation/<channel>` message besides its
/// features (`score` is left out where it is not finite); a feature may not take one of these
/// names.
pub const WINDOW_FIELDS: [&str; 3] = ["window_start_s", "score", "level"];

/// Fields every `/features/<channel>` and `/deviation/<channel>` message has (the schema's
/// `required`).
pub const REQUIRED_WINDOW_FIELDS: [&str; 2] = ["window_start_s", "level"];

/// Features the dashboards plot, all columns of the feature table
/// ([`crate::features::WindowFeatures::COLUMN_NAMES`]).
pub const DASHBOARD_FEATURES: [&str; 6] = [
    "rms",
    "kurtosis",
    "fm4",
    "na4",
    "ser_h1",
    "mesh_amplitude_h1",
];

/// Channels of the committed dashboards: the vibration sensor of the bundled scenarios
/// (`sensor = "housing"` in `datasets/scenarios/*.toml`, also the scenario default).
pub const DASHBOARD_CHANNELS: [&str; 1] = ["housing"];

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
/// [`WindowFeatures::COLUMN_NAMES`], for [`AnalysisWriter::write_features`] (counts such as
/// `samples_used` and text columns are left out).
pub fn float_columns(features: &WindowFeatures) -> Vec<(&'static str, Option<f64>)> {
    features
        .columns()
        .into_iter()
        .filter_map(|(name, value)| match value {
            Column::Float(value) => Some((name, value)),
            Column::Count(_) | Column::Text(_) => None,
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

/// Errors of analysis log writing. Every variant names the file it concerns.
#[derive(Debug, Error)]
pub enum AnalysisError {
    /// Creating, writing or committing the MCAP file failed.
    #[error(transparent)]
    Mcap(#[from] McapError),
    /// A channel name that would not make a clean topic and message path.
    #[error(
        "channel name `{channel}` for `{path}` is not valid: use letters, digits, `_` and `-` only (e.g. `housing`)"
    )]
    BadChannel {
        /// The file being written.
        path: PathBuf,
        /// The name given.
        channel: String,
    },
    /// A feature name that is not an identifier, or that takes a name of [`WINDOW_FIELDS`].
    #[error(
        "feature name `{name}` on `{topic}` of `{path}` is not valid: use an identifier (letters, digits, `_`, not starting with a digit) other than {reserved:?}"
    )]
    BadFeatureName {
        /// The file being written.
        path: PathBuf,
        /// The topic.
        topic: String,
        /// The name given.
        name: String,
        /// [`WINDOW_FIELDS`].
        reserved: &'static [&'static str],
    },
    /// The same feature name twice in one window.
    #[error("feature `{name}` is given twice for one window of `{topic}` in `{path}`")]
    DuplicateFeature {
        /// The file being written.
        path: PathBuf,
        /// The topic.
        topic: String,
        /// The name given twice.
        name: String,
    },
    /// A window whose feature names differ from those of the channel's first window (its schema).
    #[error(
        "a window of `{topic}` in `{path}` has features {found:?}, but the channel's first window had {expected:?}; every window of a channel needs the same features"
    )]
    FeatureSetChanged {
        /// The file being written.
        path: PathBuf,
        /// The topic.
        topic: String,
        /// The sorted names of the first window.
        expected: Vec<String>,
        /// The sorted names of this window.
        found: Vec<String>,
    },
    /// A time that is negative, NaN or infinite, or beyond `u64` nanoseconds after the start.
    #[error(
        "time {time_s} s on `{topic}` of `{path}` is not a finite time from 0 s that fits u64 nanoseconds after the start time {start_time_ns} ns"
    )]
    BadTime {
        /// The file being written.
        path: PathBuf,
        /// The topic.
        topic: String,
        /// The time given, in seconds.
        time_s: f64,
        /// The log's start time.
        start_time_ns: u64,
    },
    /// Two arrays of one message with different lengths, or an empty one.
    #[error(
        "`{topic}` of `{path}`: {what} has {first} values and {second} values; they must be equally long and not empty"
    )]
    LengthMismatch {
        /// The file being written.
        path: PathBuf,
        /// The topic.
        topic: String,
        /// The two arrays (`frequency_hz and amplitude`).
        what: &'static str,
        /// Length of the first array.
        first: usize,
        /// Length of the second array.
        second: usize,
    },
    /// A value of a spectrum or waveform that is NaN or infinite (JSON has no such number).
    #[error(
        "{what} value {index} on `{topic}` of `{path}` is {value}; only finite values can be logged (skip a spectrum or waveform that could not be computed)"
    )]
    NonFinite {
        /// The file being written.
        path: PathBuf,
        /// The topic.
        topic: String,
        /// The array (`frequency_hz`, `amplitude`).
        what: &'static str,
        /// Index of the value.
        index: usize,
        /// The value.
        value: f64,
    },
    /// An empty unit.
    #[error("`{topic}` of `{path}` has an empty unit; give an SI symbol such as `m/s^2`")]
    EmptyUnit {
        /// The file being written.
        path: PathBuf,
        /// The topic.
        topic: String,
    },
    /// A caller's metadata key that the writer sets itself.
    #[error(
        "metadata key `{key}` for `{path}` is reserved (the writer sets {reserved:?} and `kind`); use another name"
    )]
    ReservedMetadataKey {
        /// The file being written.
        path: PathBuf,
        /// The key given.
        key: String,
        /// [`RESERVED_METADATA_KEYS`].
        reserved: &'static [&'static str],
    },
}

/// What [`AnalysisWriter::finish`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalysisSummary {
    /// The final path of the log.
    pub path: PathBuf,
    /// Every topic written with its message count, sorted by topic.
    pub topics: Vec<(String, u64)>,
    /// Length of the file, in bytes.
    pub file_bytes: u64,
}

/// One channel of the log.
struct ChannelState {
    mcap_id: u16,
    sequence: u32,
    /// Sorted feature names of a features or deviation channel (its schema's properties).
    features: Option<Vec<String>>,
}

/// Writes an analysis log (see the [module docs](self) for its layout).
///
/// Channels are created on their first message. The log is written to a temporary file next to
/// `path` and renamed onto `path` by [`finish`](Self::finish); dropping the writer without
/// `finish` leaves nothing under `path`. The writer holds one message at a time and the mcap
/// crate's open chunk, so memory does not grow with the number of windows.
///
/// ```
/// use gearcm::flags::Level;
/// use gearcm::io::mcap::LogMetadata;
/// use gearcm::io::mcap::analysis::{AnalysisWriter, Shaft};
///
/// let dir = std::env::temp_dir().join(format!("gearcm-analysis-doc-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let path = dir.join("analysis.mcap");
/// let metadata = LogMetadata::new("healthy", 7, "name = \"pair\"\n");
/// let mut log = AnalysisWriter::create(&path, &metadata, 0).unwrap();
/// log.write_features("housing", 0.0, 1.2, Level::Ok, &[("rms", Some(0.8)), ("fm4", None)])
///     .unwrap();
/// log.write_flag(0.0, Level::Ok, "housing", "within the baseline").unwrap();
/// log.write_tsa("housing", Shaft::Pinion, 0.0, &[0.0, 1.0, 0.0, -1.0], "m/s^2").unwrap();
/// // Err: the second window of a channel needs the features of the first.
/// assert!(log.write_features("housing", 1.0, 1.0, Level::Ok, &[("rms", Some(0.8))]).is_err());
/// let summary = log.finish().unwrap();
/// assert_eq!(summary.topics.len(), 3);
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub struct AnalysisWriter {
    /// `None` once finished (or handed to `drop`).
    writer: Option<Writer<AtomicFile>>,
    path: PathBuf,
    start_time_ns: u64,
    /// Topic -> channel.
    channels: BTreeMap<String, ChannelState>,
    /// Message counts by topic.
    counts: BTreeMap<String, u64>,
}

impl AnalysisWriter {
    /// Creates an analysis log at `path` (written under a temporary name until
    /// [`finish`](Self::finish)) and writes its `gearcm` metadata record: `label`, `seed`,
    /// `gear`, `gearcm_version`, `start_time_ns`, `kind = "analysis"` and the caller's extra
    /// keys. `start_time_ns` is the time of `t = 0` of the analysed log, in nanoseconds (the
    /// `start_time_ns` of its own metadata, 0 for a simulation).
    pub fn create(
        path: impl AsRef<Path>,
        metadata: &LogMetadata,
        start_time_ns: u64,
    ) -> Result<Self, AnalysisError> {
        let path = path.as_ref().to_path_buf();
        if let Some(key) = metadata.extra.keys().find(|key| {
            RESERVED_METADATA_KEYS.contains(&key.as_str()) || key.as_str() == KIND_METADATA_KEY
        }) {
            return Err(AnalysisError::ReservedMetadataKey {
                path,
                key: key.clone(),
                reserved: &RESERVED_METADATA_KEYS,
            });
        }
        let (mut writer, _) = create_mcap(&path)?;
        let mut record = gearcm_record(metadata, start_time_ns);
        record
            .metadata
            .insert(KIND_METADATA_KEY.into(), ANALYSIS_KIND.into());
        writer
            .write_metadata(&record)
            .map_err(|source| McapError::Write {
                path: path.clone(),
                source,
            })?;
        Ok(Self {
            writer: Some(writer),
            path,
            start_time_ns,
            channels: BTreeMap::new(),
            counts: BTreeMap::new(),
        })
    }

    /// The final path of the log.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Writes one window of a channel's features to `/features/<channel>` at `log_time` = the
    /// window start: `window_start_s` (s, from the start of the analysed log), the window's
    /// `score` (the deviation score of `gearcm compare`, dimensionless), its flag `level` and
    /// each `(feature name, value)`. A `None` or non-finite value, and a non-finite score, are
    /// left out of the message (the plot shows a gap).
    ///
    /// Every window of a channel must carry the same feature names (in any order): the first
    /// window fixes the channel's JSON Schema.
    pub fn write_features(
        &mut self,
        channel: &str,
        window_start_s: f64,
        score: f64,
        level: Level,
        values: &[(&str, Option<f64>)],
    ) -> Result<(), AnalysisError> {
        let topic = features_topic(channel);
        self.write_window(
            channel,
            topic,
            FEATURES_SCHEMA_NAME,
            window_start_s,
            score,
            level,
            values,
        )
    }

    /// Writes one window's robust deviations `z` (dimensionless, one per feature) to
    /// `/deviation/<channel>`, in the shape of [`write_features`](Self::write_features).
    pub fn write_deviations(
        &mut self,
        channel: &str,
        window_start_s: f64,
        score: f64,
        level: Level,
        deviations: &[(&str, Option<f64>)],
    ) -> Result<(), AnalysisError> {
        let topic = deviation_topic(channel);
        self.write_window(
            channel,
            topic,
            DEVIATION_SCHEMA_NAME,
            window_start_s,
            score,
            level,
            deviations,
        )
    }

    /// Writes one line of the flag log to `/flags` (schema `foxglove.Log`) at `time_s` (s, from
    /// the start of the analysed log): `level` as a Foxglove log level ([`log_level`]),
    /// `message` as the text, `channel` as the `name`; `file` is empty and `line` 0.
    pub fn write_flag(
        &mut self,
        time_s: f64,
        level: Level,
        channel: &str,
        message: &str,
    ) -> Result<(), AnalysisError> {
        self.check_channel(channel)?;
        let topic = TOPIC_FLAGS.to_string();
        let log_time = self.log_time(&topic, time_s)?;
        let payload = json!({
            "timestamp": {
                "sec": log_time / 1_000_000_000,
                "nsec": log_time % 1_000_000_000,
            },
            "level": log_level(level),
            "message": message,
            "name": channel,
            "file": "",
            "line": 0,
        });
        self.write_message(topic, LOG_SCHEMA_NAME, log_schema, None, log_time, &payload)
    }

    /// Writes a window's amplitude spectrum to `/spectrum/<channel>` at `time_s`: the
    /// frequencies (Hz), the amplitudes (in `unit`) and the unit. Every value must be finite
    /// ([`AnalysisError::NonFinite`]): a spectrum that could not be computed is not logged.
    pub fn write_spectrum(
        &mut self,
        channel: &str,
        time_s: f64,
        frequency_hz: &[f64],
        amplitude: &[f64],
        unit: &str,
    ) -> Result<(), AnalysisError> {
        self.check_channel(channel)?;
        let topic = spectrum_topic(channel);
        if frequency_hz.len() != amplitude.len() || frequency_hz.is_empty() {
            return Err(AnalysisError::LengthMismatch {
                path: self.path.clone(),
                topic,
                what: "frequency_hz and amplitude",
                first: frequency_hz.len(),
                second: amplitude.len(),
            });
        }
        self.check_finite(&topic, "frequency_hz", frequency_hz)?;
        self.check_finite(&topic, "amplitude", amplitude)?;
        self.check_unit(&topic, unit)?;
        let log_time = self.log_time(&topic, time_s)?;
        let payload = json!({
            "frequency_hz": numbers(frequency_hz),
            "amplitude": numbers(amplitude),
            "unit": unit,
        });
        let metadata = BTreeMap::from([("unit".to_string(), unit.to_string())]);
        self.write_message(
            topic,
            SPECTRUM_SCHEMA_NAME,
            spectrum_schema,
            Some(metadata),
            log_time,
            &payload,
        )
    }

    /// Writes one revolution of a shaft's time-synchronous average to `/tsa/<channel>/<shaft>`
    /// at `time_s`: `samples` (in `unit`, `L` of them, all finite) at the angles
    /// `θ_j = 360° · j / L` from the once-per-revolution pulse.
    pub fn write_tsa(
        &mut self,
        channel: &str,
        shaft: Shaft,
        time_s: f64,
        samples: &[f64],
        unit: &str,
    ) -> Result<(), AnalysisError> {
        self.check_channel(channel)?;
        let topic = tsa_topic(channel, shaft);
        if samples.is_empty() {
            return Err(AnalysisError::LengthMismatch {
                path: self.path.clone(),
                topic,
                what: "angle_deg and amplitude",
                first: 0,
                second: 0,
            });
        }
        self.check_finite(&topic, "amplitude", samples)?;
        self.check_unit(&topic, unit)?;
        let log_time = self.log_time(&topic, time_s)?;
        let points = samples.len() as f64;
        let angle_deg: Vec<f64> = (0..samples.len())
            .map(|j| 360.0 * j as f64 / points)
            .collect();
        let payload = json!({
            "angle_deg": numbers(&angle_deg),
            "amplitude": numbers(samples),
            "unit": unit,
        });
        let metadata = BTreeMap::from([
            ("unit".to_string(), unit.to_string()),
            ("shaft".to_string(), shaft.name().to_string()),
        ]);
        self.write_message(
            topic,
            TSA_SCHEMA_NAME,
            tsa_schema,
            Some(metadata),
            log_time,
            &payload,
        )
    }

    /// Writes the summary section and the footer, then renames the temporary file onto the
    /// final path.
    pub fn finish(mut self) -> Result<AnalysisSummary, AnalysisError> {
        let Some(mut writer) = self.writer.take() else {
            unreachable!("the mcap writer is only taken by finish (which consumes self) or drop");
        };
        writer.finish().map_err(|source| McapError::Write {
            path: self.path.clone(),
            source,
        })?;
        let path = writer.into_inner().commit().map_err(McapError::from)?;
        let file_bytes = std::fs::metadata(&path)
            .map_err(|source| McapError::Io {
                path: path.clone(),
                source,
            })?
            .len();
        let topics = self
            .counts
            .iter()
            .map(|(topic, &count)| (topic.clone(), count))
            .collect();
        Ok(AnalysisSummary {
            path,
            topics,
            file_bytes,
        })
    }

    /// Shared body of the features and deviation writers.
    fn write_window(
        &mut self,
        channel: &str,
        topic: String,
        schema_name: &'static str,
        window_start_s: f64,
        score: f64,
        level: Level,
        values: &[(&str, Option<f64>)],
    ) -> Result<(), AnalysisError> {
        self.check_channel(channel)?;
        let mut names: Vec<String> = Vec::with_capacity(values.len());
        for &(name, _) in values {
            if !is_identifier(name) || WINDOW_FIELDS.contains(&name) {
                return Err(AnalysisError::BadFeatureName {
                    path: self.path.clone(),
                    topic,
                    name: name.to_string(),
                    reserved: &WINDOW_FIELDS,
                });
            }
            names.push(name.to_string());
        }
        names.sort();
        if let Some(pair) = names.windows(2).find(|pair| pair[0] == pair[1]) {
            return Err(AnalysisError::DuplicateFeature {
                path: self.path.clone(),
                topic,
                name: pair[0].clone(),
            });
        }
        if let Some(expected) = self.channels.get(&topic).and_then(|c| c.features.as_ref())
            && *expected != names
        {
            return Err(AnalysisError::FeatureSetChanged {
                path: self.path.clone(),
                expected: expected.clone(),
                topic,
                found: names,
            });
        }
        let log_time = self.log_time(&topic, window_start_s)?;
        let mut object = Map::new();
        object.insert("window_start_s".into(), Value::from(window_start_s));
        if score.is_finite() {
            object.insert("score".into(), Value::from(score));
        }
        object.insert("level".into(), Value::from(level.name()));
        for &(name, value) in values {
            if let Some(value) = value.filter(|v| v.is_finite()) {
                object.insert(name.to_string(), Value::from(value));
            }
        }
        let payload = Value::Object(object);
        let title = schema_name;
        let schema_names = names.clone();
        let make_schema = move || window_schema(title, &schema_names);
        let metadata = BTreeMap::from([("channel".to_string(), channel.to_string())]);
        self.write_message_with(
            topic,
            schema_name,
            make_schema,
            Some(metadata),
            Some(names),
            log_time,
            &payload,
        )
    }

    fn check_channel(&self, channel: &str) -> Result<(), AnalysisError> {
        let valid = !channel.is_empty()
            && channel
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
        if valid {
            Ok(())
        } else {
            Err(AnalysisError::BadChannel {
                path: self.path.clone(),
                channel: channel.to_string(),
            })
        }
    }

    fn check_finite(
        &self,
        topic: &str,
        what: &'static str,
        xs: &[f64],
    ) -> Result<(), AnalysisError> {
        match xs.iter().position(|x| !x.is_finite()) {
            Some(index) => Err(AnalysisError::NonFinite {
                path: self.path.clone(),
                topic: topic.to_string(),
                what,
                index,
                value: xs[index],
            }),
            None => Ok(()),
        }
    }

    fn check_unit(&self, topic: &str, unit: &str) -> Result<(), AnalysisError> {
        if unit.trim().is_empty() {
            Err(AnalysisError::EmptyUnit {
                path: self.path.clone(),
                topic: topic.to_string(),
            })
        } else {
            Ok(())
        }
    }

    /// `start_time_ns + round(time_s · 10⁹)`, refusing negative, non-finite and overflowing
    /// times.
    fn log_time(&self, topic: &str, time_s: f64) -> Result<u64, AnalysisError> {
        let ns = time_s * 1e9;
        let offset = (ns.is_finite() && ns >= 0.0 && ns < u64::MAX as f64).then(|| ns.round());
        offset
            .and_then(|ns| self.start_time_ns.checked_add(ns as u64))
            .ok_or_else(|| AnalysisError::BadTime {
                path: self.path.clone(),
                topic: topic.to_string(),
                time_s,
                start_time_ns: self.start_time_ns,
            })
    }

    fn write_message(
        &mut self,
        topic: String,
        schema_name: &str,
        make_schema: fn() -> Value,
        metadata: Option<BTreeMap<String, String>>,
        log_time: u64,
        payload: &Value,
    ) -> Result<(), AnalysisError> {
        self.write_message_with(
            topic,
            schema_name,
            make_schema,
            metadata,
            None,
            log_time,
            payload,
        )
    }

    /// Writes `payload` on `topic`, adding the schema and channel on the topic's first message.
    fn write_message_with(
        &mut self,
        topic: String,
        schema_name: &str,
        make_schema: impl FnOnce() -> Value,
        metadata: Option<BTreeMap<String, String>>,
        features: Option<Vec<String>>,
        log_time: u64,
        payload: &Value,
    ) -> Result<(), AnalysisError> {
        let path = self.path.clone();
        let write_err = |source| McapError::Write {
            path: path.clone(),
            source,
        };
        let Some(writer) = self.writer.as_mut() else {
            unreachable!("the mcap writer is present until finish or drop");
        };
        if !self.channels.contains_key(&topic) {
            let schema = make_schema().to_string();
            let schema_id = writer
                .add_schema(schema_name, JSON_SCHEMA_ENCODING, schema.as_bytes())
                .map_err(write_err)?;
            let mcap_id = writer
                .add_channel(
                    schema_id,
                    &topic,
                    JSON_MESSAGE_ENCODING,
                    &metadata.unwrap_or_default(),
                )
                .map_err(write_err)?;
            self.channels.insert(
                topic.clone(),
                ChannelState {
                    mcap_id,
                    sequence: 0,
                    features,
                },
            );
        }
        let Some(state) = self.channels.get_mut(&topic) else {
            unreachable!("the channel was added above");
        };
        let header = MessageHeader {
            channel_id: state.mcap_id,
            sequence: state.sequence,
            log_time,
            publish_time: log_time,
        };
        let bytes = payload.to_string();
        writer
            .write_to_known_channel(&header, bytes.as_bytes())
            .map_err(write_err)?;
        state.sequence = state.sequence.wrapping_add(1);
        *self.counts.entry(topic).or_insert(0) += 1;
        Ok(())
    }
}

impl Drop for AnalysisWriter {
    fn drop(&mut self) {
        if let Some(writer) = self.writer.take() {
            // Not finished: drop the temporary file (`into_inner` does not finish the file).
            drop(writer.into_inner());
        }
    }
}

/// Whether `name` is an identifier a message path can name without quoting:
/// `[A-Za-z_][A-Za-z0-9_]*`.
fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// A JSON array of (finite) numbers.
fn numbers(xs: &[f64]) -> Value {
    Value::Array(xs.iter().map(|&x| Value::from(x)).collect())
}

/// JSON Schema of a number.
fn number_schema(description: &str) -> Value {
    json!({ "type": "number", "description": description })
}

/// JSON Schema of `/features/<channel>` or `/deviation/<channel>` with the given features.
fn window_schema(title: &str, features: &[String]) -> Value {
    let what = if title == DEVIATION_SCHEMA_NAME {
        "robust deviation z from the baseline (dimensionless)"
    } else {
        "feature value (unit of the feature-table column)"
    };
    let mut properties = Map::new();
    properties.insert(
        "window_start_s".into(),
        json!({ "type": "number", "description": "start of the window (s)" }),
    );
    properties.insert(
        "score".into(),
        number_schema("deviation score of the window (dimensionless)"),
    );
    properties.insert(
        "level".into(),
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
fn log_schema() -> Value {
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
fn spectrum_schema() -> Value {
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
fn tsa_schema() -> Value {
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

// ---------------------------------------------------------------------------------------------
// Dashboard layouts
// ---------------------------------------------------------------------------------------------

/// A viewer whose layout file gearcm generates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Dashboard {
    /// Foxglove (layout format of Foxglove Studio's open source `studio-base`).
    Foxglove,
    /// Lichtblick (the fork of Foxglove Studio, `suite-base`).
    Lichtblick,
}

impl Dashboard {
    /// Both viewers.
    pub const ALL: [Dashboard; 2] = [Dashboard::Foxglove, Dashboard::Lichtblick];

    /// File name of the committed layout in `dashboards/`.
    pub fn file_name(self) -> &'static str {
        match self {
            Dashboard::Foxglove => "foxglove-gearcm.json",
            Dashboard::Lichtblick => "lichtblick-gearcm.json",
        }
    }

    /// The panel-config key of a user-chosen panel title (`PANEL_TITLE_CONFIG_KEY` of each
    /// viewer's `util/layout.ts`).
    pub fn title_key(self) -> &'static str {
        match self {
            Dashboard::Foxglove => "foxglovePanelTitle",
            Dashboard::Lichtblick => "lichtblickPanelTitle",
        }
    }

    /// The layout for these channels ([`foxglove_layout`], [`lichtblick_layout`]).
    pub fn layout(self, channels: &[&str]) -> Value {
        dashboard_layout(self, channels)
    }
}

/// The Foxglove layout for `channels` (import it with "Import from file…" in the Layouts
/// menu). See [`dashboard_layout`] for the panels.
pub fn foxglove_layout(channels: &[&str]) -> Value {
    dashboard_layout(Dashboard::Foxglove, channels)
}

/// The Lichtblick layout for `channels`. See [`dashboard_layout`] for the panels.
pub fn lichtblick_layout(channels: &[&str]) -> Value {
    dashboard_layout(Dashboard::Lichtblick, channels)
}

/// The text of a layout file: pretty-printed JSON with a final newline (what
/// `dashboards/*.json` hold).
pub fn layout_file_text(layout: &Value) -> String {
    let mut text = serde_json::to_string_pretty(layout)
        .unwrap_or_else(|_| unreachable!("a serde_json::Value always serializes"));
    text.push('\n');
    text
}

/// Per channel, left column: feature trends (`rms`, `mesh_amplitude_h1`; `kurtosis`, `fm4`,
/// `na4`, `ser_h1` from `/features/<ch>`), the robust deviations `z` of the same features from
/// `/deviation/<ch>` with reference lines at ±alert and ±danger of the default thresholds
/// ([`Thresholds::default`], 4 and 8) and the window's score, and the flag level of each window
/// (State Transitions on `/features/<ch>.level`); right column: the latest spectrum (XY plot of
/// `amplitude[:]` over `frequency_hz[:]`), the pinion and gear TSA waveforms (over
/// `angle_deg[:]`) and the latest vibration block (`/vibration/<ch>.samples[:]` over its index,
/// from the vibration log opened beside the analysis log). Below all channels: the Log panel on
/// `/flags`. Several channels go into one tab each.
///
/// The format is the `LayoutData` of both viewers: `configById` (panel id `Type!name` → config),
/// `layout` (a binary tree of `{direction, first, second, splitPercentage}` splits),
/// `globalVariables`, `userNodes`, `playbackConfig`. Panel configs follow `PlotConfig`
/// (`paths`, `xAxisVal`, `xAxisPath`), the Log panel's `Config` (`topicToRender`,
/// `minLogLevel`, `searchTerms`) and `StateTransitionConfig` (`paths`, `isSynced`).
pub fn dashboard_layout(app: Dashboard, channels: &[&str]) -> Value {
    let mut config_by_id = Map::new();
    let mut channel_trees = Vec::with_capacity(channels.len());
    for &channel in channels {
        channel_trees.push(channel_panels(app, channel, &mut config_by_id));
    }
    let flags_id = "RosOut!flags".to_string();
    config_by_id.insert(
        flags_id.clone(),
        json!({
            app.title_key(): "Flag log",
            "topicToRender": TOPIC_FLAGS,
            "minLogLevel": 1,
            "searchTerms": [],
        }),
    );
    let body = match channel_trees.len() {
        0 => None,
        1 => channel_trees.pop(),
        _ => {
            let tabs: Vec<Value> = channels
                .iter()
                .zip(channel_trees)
                .map(|(channel, layout)| json!({ "title": channel, "layout": layout }))
                .collect();
            let tab_id = "Tab!channels".to_string();
            config_by_id.insert(tab_id.clone(), json!({ "activeTabIdx": 0, "tabs": tabs }));
            Some(Value::from(tab_id))
        }
    };
    let layout = match body {
        Some(body) => split("column", body, Value::from(flags_id), 80.0),
        None => Value::from(flags_id),
    };
    json!({
        "configById": config_by_id,
        "globalVariables": {},
        "userNodes": {},
        "playbackConfig": { "speed": 1.0 },
        "layout": layout,
    })
}

/// Adds the panels of one channel to `config_by_id` and returns their layout tree.
fn channel_panels(app: Dashboard, channel: &str, config_by_id: &mut Map<String, Value>) -> Value {
    let features = features_topic(channel);
    let deviation = deviation_topic(channel);
    let spectrum = spectrum_topic(channel);
    let vibration = vibration_topic(channel);
    let thresholds = Thresholds::default();
    let title = |text: &str| format!("{channel}: {text}");
    let field = |topic: &str, name: &str| format!("{topic}.{name}");

    let mut left = Vec::new();
    let mut right = Vec::new();
    let mut add = |column: &mut Vec<Value>, id: String, config: Value| {
        config_by_id.insert(id.clone(), config);
        column.push(Value::from(id));
    };

    let amplitude_paths: Vec<Value> = ["rms", "mesh_amplitude_h1"]
        .iter()
        .map(|name| series(&field(&features, name), name, None))
        .collect();
    add(
        &mut left,
        format!("Plot!{channel}-amplitudes"),
        time_plot(app, &title("rms and mesh amplitude"), amplitude_paths),
    );
    let shape_paths: Vec<Value> = ["kurtosis", "fm4", "na4", "ser_h1"]
        .iter()
        .map(|name| series(&field(&features, name), name, None))
        .collect();
    add(
        &mut left,
        format!("Plot!{channel}-shape"),
        time_plot(app, &title("kurtosis, FM4, NA4, SER"), shape_paths),
    );
    let mut deviation_paths: Vec<Value> = DASHBOARD_FEATURES
        .iter()
        .map(|name| series(&field(&deviation, name), &format!("z {name}"), None))
        .collect();
    deviation_paths.push(series(&field(&deviation, "score"), "score", None));
    for (value, label, color) in [
        (thresholds.alert, "alert", "#f5a623"),
        (-thresholds.alert, "alert", "#f5a623"),
        (thresholds.danger, "danger", "#d0021b"),
        (-thresholds.danger, "danger", "#d0021b"),
    ] {
        deviation_paths.push(series(&value.to_string(), label, Some(color)));
    }
    add(
        &mut left,
        format!("Plot!{channel}-deviation"),
        time_plot(
            app,
            &title("deviation z from the baseline"),
            deviation_paths,
        ),
    );
    add(
        &mut left,
        format!("StateTransitions!{channel}-level"),
        json!({
            app.title_key(): title("flag level"),
            "paths": [series(&field(&features, "level"), "level", None)],
            "isSynced": true,
        }),
    );

    add(
        &mut right,
        format!("Plot!{channel}-spectrum"),
        xy_plot(
            app,
            &title("latest spectrum (Hz)"),
            &field(&spectrum, "frequency_hz[:]"),
            &field(&spectrum, "amplitude[:]"),
            "amplitude",
        ),
    );
    for shaft in Shaft::ALL {
        let topic = tsa_topic(channel, shaft);
        add(
            &mut right,
            format!("Plot!{channel}-tsa-{}", shaft.name()),
            xy_plot(
                app,
                &title(&format!("TSA of the {} shaft (deg)", shaft.name())),
                &field(&topic, "angle_deg[:]"),
                &field(&topic, "amplitude[:]"),
                shaft.name(),
            ),
        );
    }
    add(
        &mut right,
        format!("Plot!{channel}-vibration"),
        json!({
            app.title_key(): title("latest vibration block (sample index)"),
            "paths": [series(&field(&vibration, "samples[:]"), "acceleration", None)],
            "showXAxisLabels": true,
            "showYAxisLabels": true,
            "showLegend": true,
            "legendDisplay": "floating",
            "showPlotValuesInLegend": false,
            "isSynced": false,
            "xAxisVal": "index",
            "sidebarDimension": 240,
        }),
    );
    split("row", stack("column", left), stack("column", right), 50.0)
}

/// One series of a Plot or State Transitions panel (`PlotPath`): a message path, or a number
/// for a reference line.
fn series(value: &str, label: &str, color: Option<&str>) -> Value {
    let mut path = json!({
        "value": value,
        "enabled": true,
        "timestampMethod": "receiveTime",
        "label": label,
    });
    if let (Some(color), Value::Object(map)) = (color, &mut path) {
        map.insert("color".into(), Value::from(color));
    }
    path
}

/// A time-series Plot panel synced with the other time-series panels.
fn time_plot(app: Dashboard, title: &str, paths: Vec<Value>) -> Value {
    json!({
        app.title_key(): title,
        "paths": paths,
        "showXAxisLabels": true,
        "showYAxisLabels": true,
        "showLegend": true,
        "legendDisplay": "floating",
        "showPlotValuesInLegend": true,
        "isSynced": true,
        "xAxisVal": "timestamp",
        "sidebarDimension": 240,
    })
}

/// An XY Plot panel of the message at playback time: `y_path` over `x_path`
/// (`xAxisVal = "currentCustom"`).
fn xy_plot(app: Dashboard, title: &str, x_path: &str, y_path: &str, label: &str) -> Value {
    json!({
        app.title_key(): title,
        "paths": [series(y_path, label, None)],
        "xAxisVal": "currentCustom",
        "xAxisPath": { "value": x_path, "enabled": true },
        "showXAxisLabels": true,
        "showYAxisLabels": true,
        "showLegend": true,
        "legendDisplay": "floating",
        "showPlotValuesInLegend": false,
        "isSynced": false,
        "sidebarDimension": 240,
    })
}

/// A split of the mosaic tree.
fn split(direction: &str, first: Value, second: Value, percentage: f64) -> Value {
    json!({
        "direction": direction,
        "first": first,
        "second": second,
        "splitPercentage": percentage,
    })
}

/// Panels stacked in `direction` with equal shares: `n` panels give a first split at `100/n` %.
fn stack(direction: &str, mut items: Vec<Value>) -> Value {
    match items.len() {
        0 => Value::Null,
        1 => items.remove(0),
        n => {
            let first = items.remove(0);
            let percentage = (1000.0 / n as f64).round() / 10.0;
            split(direction, first, stack(direction, items), percentage)
        }
    }
}
