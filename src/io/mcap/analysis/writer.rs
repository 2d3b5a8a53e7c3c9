//! [`AnalysisWriter`]: writes an analysis log, atomically, one message at a time.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use ::mcap::Writer;
use ::mcap::records::MessageHeader;
use serde_json::{Map, Value, json};
use thiserror::Error;

use super::topics::{
    ANALYSIS_KIND, DEVIATION_SCHEMA_NAME, FEATURES_SCHEMA_NAME, JSON_MESSAGE_ENCODING,
    JSON_SCHEMA_ENCODING, KIND_METADATA_KEY, LEVEL_FIELD, LOG_SCHEMA_NAME, SCORE_FIELD,
    SPECTRUM_SCHEMA_NAME, Shaft, TOPIC_FLAGS, TSA_SCHEMA_NAME, WINDOW_FIELDS, WINDOW_START_FIELD,
    deviation_topic, features_topic, log_level, log_schema, spectrum_schema, spectrum_topic,
    tsa_schema, tsa_topic, window_schema,
};
use crate::flags::Level;
use crate::io::atomic::AtomicFile;
use crate::io::mcap::{LogMetadata, McapError, RESERVED_METADATA_KEYS, create_mcap, gearcm_record};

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

/// Writes an analysis log (see the [module docs](super) for its layout).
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
        object.insert(WINDOW_START_FIELD.into(), Value::from(window_start_s));
        if score.is_finite() {
            object.insert(SCORE_FIELD.into(), Value::from(score));
        }
        object.insert(LEVEL_FIELD.into(), Value::from(level.name()));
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
