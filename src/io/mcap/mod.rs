//! gearcm's MCAP logs: [`LogWriter`] streams sampled channels into a log, [`LogReader`] streams
//! them back out block by block.
//!
//! # Layout of a gearcm log
//!
//! - Every channel carries protobuf messages `gearcm.VibrationBlock` ([`VibrationBlock`]): a
//!   block of consecutive samples of one signal with `first_sample_index` (u64),
//!   `sample_rate_hz` (f64), `unit` (string) and `samples` (packed repeated float). The schema
//!   data is a serialized `google.protobuf.FileDescriptorSet` ([`schema::schema_data`]); the
//!   message text is `src/io/gearcm.proto`.
//! - Topics: `/vibration/<sensor>` for accelerometers ([`vibration_topic`]), `/tacho` for the
//!   tachometer, and for simulations `/dte` and `/mesh_force`. The channel's own metadata holds
//!   `unit` and `sample_rate_hz`, so the channels can be listed without reading a message.
//! - `/tacho` carries a **pulse train** in the same block schema, sampled like the vibration
//!   channels: a once-per-revolution TTL-like signal in volts (`V`), high while the shaft's
//!   marker passes the probe. A sampled pulse train is what a data acquisition system records
//!   beside its accelerometers, so real and simulated logs look alike, and it needs no second
//!   schema; pulse times are recovered from its rising edges.
//! - A block holds [`MIN_BLOCK_LEN`] to [`MAX_BLOCK_LEN`] samples (default
//!   [`DEFAULT_BLOCK_LEN`]); the MCAP `log_time` (and `publish_time`) of a message is the time of
//!   its first sample, [`sample_time_ns`] after the log's start time, in nanoseconds.
//! - One metadata record named `gearcm` ([`METADATA_NAME`]) with `label`, `seed`, `gear` (the
//!   gear file's text), `gearcm_version`, `start_time_ns`, and the caller's extra keys
//!   ([`LogMetadata`]).
//! - lz4-compressed chunks, with chunk, data-section and summary CRCs, message indexes and a
//!   summary section (schemas, channels, statistics, chunk and metadata indexes), readable by
//!   the official Python `mcap` reader (`tests/python/read_mcap.py` checks it).
//!
//! # Memory
//!
//! The writer keeps at most `block_len + MIN_BLOCK_LEN` samples per channel between calls
//! ([`LogWriter::buffered_samples`]), in a buffer of twice that many samples per channel
//! allocated once, plus the mcap crate's state of the open chunk (the lz4
//! stream buffer and the chunk's message index; the compressed bytes go to the file as they
//! come) and one chunk index entry per chunk written (about 100 bytes per MiB of samples). The
//! reader holds one decompressed chunk (about 1 MiB; its CRC is checked before any of its
//! messages is used) and one message at a time, never the whole file.

pub mod analysis;
mod reader;
pub mod schema;
mod writer;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use thiserror::Error;

pub use analysis::{AnalysisError, AnalysisSummary, AnalysisWriter};
pub use reader::{Blocks, ChannelInfo, LogBlock, LogReader};
pub use schema::{SCHEMA_NAME, VibrationBlock};
pub use writer::{ChannelHandle, ChannelSummary, LogSummary, LogWriter, LogWriterOptions};

use crate::io::atomic::{AtomicError, AtomicFile};
use crate::units::ns_from_s;

/// Smallest number of samples in one message, from the public interface.
pub const MIN_BLOCK_LEN: usize = 1024;

/// Largest number of samples in one message, from the public interface.
pub const MAX_BLOCK_LEN: usize = 8192;

/// Samples per message unless the caller chooses otherwise.
pub const DEFAULT_BLOCK_LEN: usize = 4096;

/// Name of the metadata record every gearcm log carries.
pub const METADATA_NAME: &str = "gearcm";

/// Prefix of the vibration topics: `/vibration/<sensor>`.
pub const VIBRATION_TOPIC_PREFIX: &str = "/vibration/";

/// Topic of the tachometer pulse train.
pub const TOPIC_TACHO: &str = "/tacho";

/// Topic of the dynamic transmission error of a simulation (unit `m`).
pub const TOPIC_DTE: &str = "/dte";

/// Topic of the dynamic mesh force of a simulation (unit `N`).
pub const TOPIC_MESH_FORCE: &str = "/mesh_force";

/// Metadata keys the writer sets itself; a caller's extra key may not reuse them.
pub const RESERVED_METADATA_KEYS: [&str; 5] =
    ["label", "seed", "gear", "gearcm_version", "start_time_ns"];

/// The topic of a vibration sensor: `/vibration/<sensor>`.
pub fn vibration_topic(sensor: &str) -> String {
    format!("{VIBRATION_TOPIC_PREFIX}{sensor}")
}

/// Time of sample `sample_index` after the start of its channel, in nanoseconds:
///
/// `t = round(n / f_s · 10⁹)` with `n` the sample index and `f_s` the sampling rate in Hz.
///
/// For a whole-number rate the division is done in integers and is exact (ties round up); for
/// a fractional rate it is done in `f64`, which is exact to the nanosecond for times below
/// about 10¹⁵ ns (11 days).
pub fn sample_time_ns(sample_index: u64, sample_rate_hz: f64) -> u64 {
    if sample_rate_hz.fract() == 0.0 && sample_rate_hz >= 1.0 && sample_rate_hz <= u64::MAX as f64 {
        let rate = sample_rate_hz as u128;
        let numerator = u128::from(sample_index) * 1_000_000_000;
        let ns = (2 * numerator + rate) / (2 * rate);
        u64::try_from(ns).unwrap_or(u64::MAX)
    } else {
        ns_from_s(sample_index as f64 / sample_rate_hz).round() as u64
    }
}

/// A sample type the writer accepts: `f32` as is, `f64` rounded to the nearest `f32`.
pub trait Sample: Copy {
    /// The value as stored in a block (round to nearest, ties to even).
    fn to_f32(self) -> f32;
    /// The value before rounding, for error messages.
    fn to_f64(self) -> f64;
}

impl Sample for f32 {
    fn to_f32(self) -> f32 {
        self
    }
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
}

impl Sample for f64 {
    fn to_f32(self) -> f32 {
        self as f32
    }
    fn to_f64(self) -> f64 {
        self
    }
}

/// The content of the `gearcm` metadata record.
///
/// On writing, `gearcm_version` is this crate's version ([`crate::VERSION`]) unless changed;
/// on reading, it is what the file says.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogMetadata {
    /// The run's label (`healthy`, `root_crack`, ...), as the scenario gives it.
    pub label: String,
    /// The seed of the run's random numbers.
    pub seed: u64,
    /// The text of the gear pair file the run used.
    pub gear: String,
    /// Version of gearcm that wrote the log.
    pub gearcm_version: String,
    /// Further keys of the caller (scenario text, config hash, ...), sorted.
    pub extra: BTreeMap<String, String>,
}

impl LogMetadata {
    /// Metadata with the required keys and no extra key; `gearcm_version` is
    /// [`crate::VERSION`].
    pub fn new(label: impl Into<String>, seed: u64, gear: impl Into<String>) -> Self {
        Self {
            label: label.into(),
            seed,
            gear: gear.into(),
            gearcm_version: crate::VERSION.to_string(),
            extra: BTreeMap::new(),
        }
    }

    /// Adds an extra key (for example `scenario` with the scenario file's text). A key in
    /// [`RESERVED_METADATA_KEYS`] is refused when the log is created.
    pub fn with(mut self, key: impl Into<String>, value: impl Into<String>) -> Self {
        self.extra.insert(key.into(), value.into());
        self
    }
}

/// Errors of MCAP log writing and reading. Every variant names the file it concerns.
#[derive(Debug, Error)]
pub enum McapError {
    /// The output file could not be created or committed.
    #[error(transparent)]
    Atomic(#[from] AtomicError),
    /// Reading the file failed at the operating-system level.
    #[error("cannot read `{path}`: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The mcap crate refused to write a record (for example a full disk).
    #[error("cannot write mcap log `{path}`: {source}")]
    Write {
        /// The file being written.
        path: PathBuf,
        /// The mcap crate's error.
        #[source]
        source: ::mcap::McapError,
    },
    /// The block length is outside what the public interface allows.
    #[error(
        "block length {block_len} is outside {min}..={max} samples per message; choose a length in that range"
    )]
    BlockLen {
        /// The length asked for.
        block_len: usize,
        /// [`MIN_BLOCK_LEN`].
        min: usize,
        /// [`MAX_BLOCK_LEN`].
        max: usize,
    },
    /// A topic that does not start with `/`, is empty after it, or holds white space.
    #[error(
        "topic `{topic}` for `{path}` is not valid: a topic starts with `/`, names something after it and holds no white space (e.g. `/vibration/housing`)"
    )]
    BadTopic {
        /// The file being written.
        path: PathBuf,
        /// The topic given.
        topic: String,
    },
    /// The same topic was added twice.
    #[error("topic `{topic}` was added twice to `{path}`; each channel needs its own topic")]
    DuplicateTopic {
        /// The file being written.
        path: PathBuf,
        /// The topic given twice.
        topic: String,
    },
    /// A channel's unit is empty.
    #[error("channel `{topic}` of `{path}` has an empty unit; give an SI symbol such as `m/s^2`")]
    EmptyUnit {
        /// The file being written.
        path: PathBuf,
        /// The channel's topic.
        topic: String,
    },
    /// A sampling rate that is not a finite positive number.
    #[error(
        "channel `{topic}` of `{path}` has sample rate {sample_rate_hz} Hz; it must be finite and positive"
    )]
    BadSampleRate {
        /// The file being written.
        path: PathBuf,
        /// The channel's topic.
        topic: String,
        /// The rate given.
        sample_rate_hz: f64,
    },
    /// A caller's metadata key collides with one the writer sets itself.
    #[error(
        "metadata key `{key}` for `{path}` is reserved (the writer sets {reserved:?}); use another name"
    )]
    ReservedMetadataKey {
        /// The file being written.
        path: PathBuf,
        /// The key given.
        key: String,
        /// [`RESERVED_METADATA_KEYS`].
        reserved: &'static [&'static str],
    },
    /// A metadata record with the name of the `gearcm` record was added again.
    #[error(
        "metadata record `{name}` was written to `{path}` already; give the extra record another name"
    )]
    DuplicateMetadataRecord {
        /// The file being written.
        path: PathBuf,
        /// The record's name.
        name: String,
    },
    /// A channel handle that this writer did not issue.
    #[error("channel handle {index} is not a channel of `{path}` (it has {channels} channels)")]
    UnknownChannelHandle {
        /// The file being written.
        path: PathBuf,
        /// The handle's index.
        index: usize,
        /// How many channels the writer has.
        channels: usize,
    },
    /// A sample that is NaN or infinite once stored as `f32`.
    #[error(
        "sample {index} of channel `{topic}` in `{path}` is {value}, which is not a finite f32; the signal upstream is broken"
    )]
    NonFiniteSample {
        /// The file being written.
        path: PathBuf,
        /// The channel's topic.
        topic: String,
        /// Index of the sample in its channel.
        index: u64,
        /// The value as given (before rounding to `f32`).
        value: f64,
    },
    /// A channel with samples but fewer than one block's minimum: it cannot be written without
    /// breaking the 1,024-samples-a-message rule.
    #[error(
        "channel `{topic}` of `{path}` has {samples} samples; a channel needs at least {min} samples (one message) or none; lengthen the run"
    )]
    TooFewSamples {
        /// The file being written.
        path: PathBuf,
        /// The channel's topic.
        topic: String,
        /// Samples written to the channel.
        samples: u64,
        /// [`MIN_BLOCK_LEN`].
        min: usize,
    },
    /// A log time beyond `u64` nanoseconds.
    #[error(
        "log time of sample {index} of `{topic}` in `{path}` overflows u64 nanoseconds (start time {start_time_ns} ns); use a smaller start time"
    )]
    TimeOverflow {
        /// The file being written.
        path: PathBuf,
        /// The channel's topic.
        topic: String,
        /// The sample index.
        index: u64,
        /// The log's start time.
        start_time_ns: u64,
    },
    /// The file ends in the middle of a record: it was cut short.
    #[error(
        "`{path}` is truncated: it ends at byte {offset} in the middle of a record (file length {file_len} bytes); the log was cut short while being written or copied"
    )]
    Truncated {
        /// The file.
        path: PathBuf,
        /// Bytes read when the end was found.
        offset: u64,
        /// The file's length.
        file_len: u64,
    },
    /// The file is not a valid MCAP file at some point (bad magic, CRC mismatch, bad record).
    #[error(
        "`{path}` is corrupt near byte {offset} (of {file_len}){after}: {source}",
        after = match last_good { Some(good) => format!(", after {good}"), None => String::new() }
    )]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// Bytes read when the fault was found (the fault lies in the record ending there).
        offset: u64,
        /// The file's length.
        file_len: u64,
        /// The last block read intact before the fault (`topic` and first sample index).
        last_good: Option<String>,
        /// The mcap crate's error.
        #[source]
        source: ::mcap::McapError,
    },
    /// The file uses a feature of the MCAP format this reader does not implement (a chunk
    /// compression other than none, lz4 and zstd): the file may be valid, gearcm cannot read it.
    #[error(
        "`{path}` uses {feature} (near byte {offset}), which gearcm does not read ({supported}): the file is not corrupt, rewrite it with a supported option (e.g. `mcap convert` or the writer's compression setting)"
    )]
    Unsupported {
        /// The file.
        path: PathBuf,
        /// What it uses (`chunk compression "bz2"`).
        feature: String,
        /// What is read instead.
        supported: &'static str,
        /// Bytes read when it was met.
        offset: u64,
    },
    /// A run of zero bytes where a record should start: opcode 0x00 is reserved by the MCAP
    /// specification, so the file was overwritten with zeros there (a chunk zeroed by a failed
    /// write, a sparse copy, a disk fault), not cut short.
    #[error(
        "`{path}` holds zero bytes where a record should start, near byte {offset} (of {file_len}){after}: opcode 0x00 is not a record, so a region of the file was zeroed (failed write, sparse copy or disk fault); the file is full length, not cut short"
    , after = match last_good { Some(good) => format!(", after {good}"), None => String::new() })]
    Zeroed {
        /// The file.
        path: PathBuf,
        /// Bytes read when the zeros were met.
        offset: u64,
        /// The file's length.
        file_len: u64,
        /// The last block read intact before them.
        last_good: Option<String>,
    },
    /// A record runs past the end of a file that ends with the MCAP magic: the file is full
    /// length and a length field inside it is wrong.
    #[error(
        "`{path}` is damaged inside: a record read up to byte {offset} claims more bytes than the file holds ({file_len}), yet the file ends with the MCAP magic, so it is full length: a length field inside it was overwritten"
    )]
    DamagedLength {
        /// The file.
        path: PathBuf,
        /// Bytes read when the end was met.
        offset: u64,
        /// The file's length.
        file_len: u64,
    },
    /// A metadata record longer than the reader accepts.
    #[error(
        "metadata record `{name}` of `{path}` at byte {offset} claims {length} bytes, more than the {limit} bytes accepted"
    )]
    MetadataTooLarge {
        /// The file.
        path: PathBuf,
        /// The record's name.
        name: String,
        /// The record's offset.
        offset: u64,
        /// The record's length.
        length: u64,
        /// The limit.
        limit: u64,
    },
    /// The file has no channel of schema `gearcm.VibrationBlock`.
    #[error(
        "`{path}` has no `gearcm.VibrationBlock` channel; topics found: {}",
        if topics.is_empty() { "none".to_string() } else { topics.join(", ") }
    )]
    NoVibrationChannel {
        /// The file.
        path: PathBuf,
        /// Every topic of the file with its schema name, sorted (`/topic (schema)`).
        topics: Vec<String>,
    },
    /// A channel named `gearcm.VibrationBlock` whose descriptor lacks a field gearcm reads.
    #[error(
        "channel `{topic}` of `{path}` has schema `gearcm.VibrationBlock` but its descriptor does not declare first_sample_index=1 (uint64), sample_rate_hz=2 (double), unit=3 (string) and samples=4 (repeated float)"
    )]
    IncompatibleSchema {
        /// The file.
        path: PathBuf,
        /// The channel's topic.
        topic: String,
    },
    /// A gearcm channel whose metadata lacks `unit` or `sample_rate_hz`, or holds a bad value.
    #[error(
        "channel `{topic}` of `{path}` has channel metadata `{key}` = {value:?}; a gearcm channel needs `unit` (non-empty) and `sample_rate_hz` (a positive number)"
    )]
    BadChannelMetadata {
        /// The file.
        path: PathBuf,
        /// The channel's topic.
        topic: String,
        /// The key missing or wrong.
        key: &'static str,
        /// The value found, if any.
        value: Option<String>,
    },
    /// The `gearcm` metadata record lacks a key or holds a bad value.
    #[error(
        "metadata record `gearcm` of `{path}` has `{key}` = {value:?}; it needs label, seed (an unsigned integer), gear and gearcm_version"
    )]
    BadMetadata {
        /// The file.
        path: PathBuf,
        /// The key missing or wrong.
        key: &'static str,
        /// The value found, if any.
        value: Option<String>,
    },
    /// A message that does not decode as `gearcm.VibrationBlock`.
    #[error(
        "message {sequence} of channel `{topic}` in `{path}` (near byte {offset}) does not decode as gearcm.VibrationBlock: {source}"
    )]
    BadMessage {
        /// The file.
        path: PathBuf,
        /// The channel's topic.
        topic: String,
        /// The message's sequence number.
        sequence: u32,
        /// Bytes read when the message was found.
        offset: u64,
        /// The protobuf decoder's error.
        #[source]
        source: prost::DecodeError,
    },
    /// A block whose unit or sample rate differs from its channel's.
    #[error(
        "block at sample {first_sample_index} of `{topic}` in `{path}` has {field} {found}, but the channel says {expected}"
    )]
    BlockMismatch {
        /// The file.
        path: PathBuf,
        /// The channel's topic.
        topic: String,
        /// The block's first sample index.
        first_sample_index: u64,
        /// `unit` or `sample_rate_hz`.
        field: &'static str,
        /// The channel's value.
        expected: String,
        /// The block's value.
        found: String,
    },
    /// Samples are missing: a block starts after the end of the previous one (or a channel's
    /// first block does not start at 0). Not fatal: the block after the gap comes next.
    #[error(
        "gap in `{topic}` of `{path}`: expected a block at sample {expected_index}, found one at {found_index} ({} samples missing)",
        found_index - expected_index
    )]
    Gap {
        /// The file.
        path: PathBuf,
        /// The channel's topic.
        topic: String,
        /// Where the block should have started.
        expected_index: u64,
        /// Where it starts.
        found_index: u64,
    },
    /// A block starts before the end of the previous one (repeated or reordered samples). Not
    /// fatal: the block comes next.
    #[error(
        "overlap in `{topic}` of `{path}`: expected a block at sample {expected_index}, found one at {found_index} (samples repeated or out of order)"
    )]
    Overlap {
        /// The file.
        path: PathBuf,
        /// The channel's topic.
        topic: String,
        /// Where the block should have started.
        expected_index: u64,
        /// Where it starts.
        found_index: u64,
    },
}

impl McapError {
    /// Whether reading can go on after this error. [`McapError::Gap`] and
    /// [`McapError::Overlap`] are discontinuities: [`Blocks`] yields the block after them next.
    /// Every other error ends the iteration.
    pub fn is_discontinuity(&self) -> bool {
        matches!(self, Self::Gap { .. } | Self::Overlap { .. })
    }
}

/// An lz4-chunked MCAP writer on a temporary file beside `path` (renamed onto `path` when the
/// [`AtomicFile`] is committed), with gearcm's library string; also the temporary path.
pub(crate) fn create_mcap(path: &Path) -> Result<(::mcap::Writer<AtomicFile>, PathBuf), McapError> {
    let file = AtomicFile::create(path)?;
    let temp_path = file.temp_path().to_path_buf();
    let writer = ::mcap::WriteOptions::new()
        .compression(Some(::mcap::Compression::Lz4))
        .library(format!(
            "gearcm/{} {}",
            crate::VERSION,
            ::mcap::LIBRARY_IDENTIFIER
        ))
        .create(file)
        .map_err(|source| McapError::Write {
            path: path.to_path_buf(),
            source,
        })?;
    Ok((writer, temp_path))
}

/// The `gearcm` metadata record: the caller's extra keys, then `label`, `seed`, `gear`,
/// `gearcm_version` and `start_time_ns`.
pub(crate) fn gearcm_record(
    metadata: &LogMetadata,
    start_time_ns: u64,
) -> ::mcap::records::Metadata {
    let mut record = metadata.extra.clone();
    record.insert("label".into(), metadata.label.clone());
    record.insert("seed".into(), metadata.seed.to_string());
    record.insert("gear".into(), metadata.gear.clone());
    record.insert("gearcm_version".into(), metadata.gearcm_version.clone());
    record.insert("start_time_ns".into(), start_time_ns.to_string());
    ::mcap::records::Metadata {
        name: METADATA_NAME.to_string(),
        metadata: record,
    }
}
