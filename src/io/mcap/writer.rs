//! Streaming writer of gearcm MCAP logs.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use ::mcap::Writer;
use ::mcap::records::{MessageHeader, Metadata};
use prost::Message as _;

use super::schema::{self, MESSAGE_ENCODING, SCHEMA_ENCODING, SCHEMA_NAME, VibrationBlock};
use super::{
    DEFAULT_BLOCK_LEN, LogMetadata, MAX_BLOCK_LEN, METADATA_NAME, MIN_BLOCK_LEN, McapError,
    RESERVED_METADATA_KEYS, Sample, create_mcap, gearcm_record, sample_time_ns,
};
use crate::io::atomic::AtomicFile;

/// Options of a [`LogWriter`]: samples per message and the log's start time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LogWriterOptions {
    block_len: usize,
    start_time_ns: u64,
}

impl Default for LogWriterOptions {
    /// [`DEFAULT_BLOCK_LEN`] samples per message, start time 0 ns.
    fn default() -> Self {
        Self {
            block_len: DEFAULT_BLOCK_LEN,
            start_time_ns: 0,
        }
    }
}

impl LogWriterOptions {
    /// Options with `block_len` samples per message (within [`MIN_BLOCK_LEN`]..=
    /// [`MAX_BLOCK_LEN`]) and the time of sample 0, `start_time_ns`, in nanoseconds (for
    /// example since the Unix epoch).
    ///
    /// ```
    /// use gearcm::io::mcap::LogWriterOptions;
    /// assert!(LogWriterOptions::new(4096, 0).is_ok());
    /// assert!(LogWriterOptions::new(512, 0).is_err()); // under 1,024 samples a message
    /// ```
    pub fn new(block_len: usize, start_time_ns: u64) -> Result<Self, McapError> {
        if !(MIN_BLOCK_LEN..=MAX_BLOCK_LEN).contains(&block_len) {
            return Err(McapError::BlockLen {
                block_len,
                min: MIN_BLOCK_LEN,
                max: MAX_BLOCK_LEN,
            });
        }
        Ok(Self {
            block_len,
            start_time_ns,
        })
    }

    /// Samples per full message.
    pub fn block_len(&self) -> usize {
        self.block_len
    }

    /// Time of sample 0 of every channel, in nanoseconds.
    pub fn start_time_ns(&self) -> u64 {
        self.start_time_ns
    }
}

/// A channel of a [`LogWriter`], returned by [`LogWriter::add_channel`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ChannelHandle(usize);

/// What [`LogWriter::finish`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct LogSummary {
    /// The final path of the log.
    pub path: PathBuf,
    /// The channels in the order they were added.
    pub channels: Vec<ChannelSummary>,
    /// Length of the file, in bytes.
    pub file_bytes: u64,
}

/// One channel of a finished log.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelSummary {
    /// The channel's topic.
    pub topic: String,
    /// Samples written.
    pub samples: u64,
    /// Messages written.
    pub messages: u64,
}

/// The state of one channel: its samples not yet written and its counters.
struct ChannelState {
    mcap_id: u16,
    topic: String,
    /// Samples waiting for a message; `pending[0]` has index `next_index`.
    pending: Vec<f32>,
    next_index: u64,
    sequence: u32,
    /// Reused message, so that writing a block allocates nothing.
    block: VibrationBlock,
}

/// Streams sampled channels into a gearcm MCAP log.
///
/// The log is written to a temporary file next to `path` and renamed onto `path` by
/// [`finish`](Self::finish); dropping the writer without `finish` removes the temporary file
/// and leaves nothing under `path`. Samples are buffered per channel and written in messages of
/// `block_len` samples; the buffer never holds more than `block_len + MIN_BLOCK_LEN` samples a
/// channel, so memory does not grow with the length of the log.
///
/// The last message of a channel takes the remainder, merged with the message before it when
/// the remainder alone would be shorter than [`MIN_BLOCK_LEN`] (and split into two halves if
/// the merged one would exceed [`MAX_BLOCK_LEN`]), so every message holds 1,024 to 8,192
/// samples. A channel with 1 to 1,023 samples in total cannot satisfy that and makes `finish`
/// fail with [`McapError::TooFewSamples`].
///
/// ```
/// use gearcm::io::mcap::{LogMetadata, LogReader, LogWriter, LogWriterOptions};
///
/// let dir = std::env::temp_dir().join(format!("gearcm-mcap-doc-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let path = dir.join("run.mcap");
/// let metadata = LogMetadata::new("healthy", 7, "name = \"pair\"\n");
/// let mut log = LogWriter::create(&path, &metadata, LogWriterOptions::default()).unwrap();
/// let accel = log.add_channel("/vibration/housing", "m/s^2", 25_600.0).unwrap();
/// log.write_samples(accel, &vec![0.5_f64; 10_000]).unwrap();
/// assert!(log.add_channel("no-slash", "m", 1.0).is_err()); // Err: a topic starts with '/'
/// log.finish().unwrap();
///
/// let reader = LogReader::open(&path).unwrap();
/// assert_eq!(reader.channels()[0].topic, "/vibration/housing");
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub struct LogWriter {
    /// `None` once finished (or handed to `drop`).
    writer: Option<Writer<AtomicFile>>,
    path: PathBuf,
    temp_path: PathBuf,
    schema_id: u16,
    options: LogWriterOptions,
    channels: Vec<ChannelState>,
    metadata_names: Vec<String>,
    /// Reused encoding buffer of one message.
    encoded: Vec<u8>,
}

impl LogWriter {
    /// Creates a log at `path` (written under a temporary name until [`finish`](Self::finish))
    /// and writes its `gearcm` metadata record: `label`, `seed`, `gear`, `gearcm_version`,
    /// `start_time_ns` and the caller's extra keys.
    pub fn create(
        path: impl AsRef<Path>,
        metadata: &LogMetadata,
        options: LogWriterOptions,
    ) -> Result<Self, McapError> {
        let path = path.as_ref().to_path_buf();
        if let Some(key) = metadata
            .extra
            .keys()
            .find(|key| RESERVED_METADATA_KEYS.contains(&key.as_str()))
        {
            return Err(McapError::ReservedMetadataKey {
                path,
                key: key.clone(),
                reserved: &RESERVED_METADATA_KEYS,
            });
        }
        let (mut writer, temp_path) = create_mcap(&path)?;
        let write_err = |source| McapError::Write {
            path: path.clone(),
            source,
        };
        let schema_id = writer
            .add_schema(SCHEMA_NAME, SCHEMA_ENCODING, &schema::schema_data())
            .map_err(write_err)?;

        writer
            .write_metadata(&gearcm_record(metadata, options.start_time_ns))
            .map_err(write_err)?;

        Ok(Self {
            writer: Some(writer),
            path,
            temp_path,
            schema_id,
            options,
            channels: Vec::new(),
            metadata_names: vec![METADATA_NAME.to_string()],
            encoded: Vec::with_capacity(options.block_len * 5 + 64),
        })
    }

    /// The final path of the log.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The temporary file the log is written to until [`finish`](Self::finish).
    pub fn temp_path(&self) -> &Path {
        &self.temp_path
    }

    /// The writer's options.
    pub fn options(&self) -> LogWriterOptions {
        self.options
    }

    /// Adds a channel: `topic` (`/vibration/<sensor>`, `/tacho`, `/dte`, `/mesh_force`, ...),
    /// the unit of its samples (an SI symbol) and its sampling rate in Hz. The unit and rate go
    /// into every message and into the channel's metadata.
    pub fn add_channel(
        &mut self,
        topic: &str,
        unit: &str,
        sample_rate_hz: f64,
    ) -> Result<ChannelHandle, McapError> {
        let valid_topic =
            topic.len() > 1 && topic.starts_with('/') && !topic.chars().any(char::is_whitespace);
        if !valid_topic {
            return Err(McapError::BadTopic {
                path: self.path.clone(),
                topic: topic.to_string(),
            });
        }
        if self.channels.iter().any(|channel| channel.topic == topic) {
            return Err(McapError::DuplicateTopic {
                path: self.path.clone(),
                topic: topic.to_string(),
            });
        }
        if unit.trim().is_empty() {
            return Err(McapError::EmptyUnit {
                path: self.path.clone(),
                topic: topic.to_string(),
            });
        }
        if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
            return Err(McapError::BadSampleRate {
                path: self.path.clone(),
                topic: topic.to_string(),
                sample_rate_hz,
            });
        }
        // `Display` of f64 prints the shortest decimal that parses back to the same value.
        let metadata = BTreeMap::from([
            ("unit".to_string(), unit.to_string()),
            ("sample_rate_hz".to_string(), sample_rate_hz.to_string()),
        ]);
        let schema_id = self.schema_id;
        let mcap_id = self
            .writer_mut()
            .add_channel(schema_id, topic, MESSAGE_ENCODING, &metadata)
            .map_err(|source| McapError::Write {
                path: self.path.clone(),
                source,
            })?;
        self.channels.push(ChannelState {
            mcap_id,
            topic: topic.to_string(),
            pending: Vec::with_capacity(self.options.block_len + MIN_BLOCK_LEN),
            next_index: 0,
            sequence: 0,
            block: VibrationBlock {
                first_sample_index: 0,
                sample_rate_hz,
                unit: unit.to_string(),
                samples: Vec::with_capacity(MAX_BLOCK_LEN),
            },
        });
        Ok(ChannelHandle(self.channels.len() - 1))
    }

    /// Appends samples to a channel (`f32` as is, `f64` rounded to the nearest `f32`) and writes
    /// every full message. A sample that is not finite as `f32` is refused with
    /// [`McapError::NonFiniteSample`] and nothing of the call is kept.
    pub fn write_samples<S: Sample>(
        &mut self,
        channel: ChannelHandle,
        samples: &[S],
    ) -> Result<(), McapError> {
        let Some(state) = self.channels.get(channel.0) else {
            return Err(McapError::UnknownChannelHandle {
                path: self.path.clone(),
                index: channel.0,
                channels: self.channels.len(),
            });
        };
        // One pass without an early exit (it vectorises); the position only when one is bad.
        let any_bad = samples
            .iter()
            .fold(false, |bad, s| bad | !s.to_f32().is_finite());
        if let Some(position) = any_bad
            .then(|| samples.iter().position(|s| !s.to_f32().is_finite()))
            .flatten()
        {
            return Err(McapError::NonFiniteSample {
                path: self.path.clone(),
                topic: state.topic.clone(),
                index: state.next_index + state.pending.len() as u64 + position as u64,
                value: samples[position].to_f64(),
            });
        }
        let block_len = self.options.block_len;
        // A full message is written only once MIN_BLOCK_LEN samples follow it, so that the
        // channel's last message can always be made at least MIN_BLOCK_LEN long.
        let capacity = block_len + MIN_BLOCK_LEN;
        let mut rest = samples;
        while !rest.is_empty() {
            let state = &mut self.channels[channel.0];
            let room = capacity - state.pending.len();
            let (now, later) = rest.split_at(room.min(rest.len()));
            state.pending.extend(now.iter().map(|s| s.to_f32()));
            rest = later;
            if state.pending.len() == capacity {
                self.emit(channel.0, block_len)?;
            }
        }
        Ok(())
    }

    /// Samples held in memory, not yet written, over all channels. Never more than
    /// `channels · (block_len + MIN_BLOCK_LEN)`.
    pub fn buffered_samples(&self) -> usize {
        self.channels.iter().map(|c| c.pending.len()).sum()
    }

    /// Adds a further metadata record (for example run statistics known only at the end). Its
    /// name must differ from `gearcm` and from records added before.
    pub fn add_metadata(
        &mut self,
        name: &str,
        metadata: BTreeMap<String, String>,
    ) -> Result<(), McapError> {
        if self.metadata_names.iter().any(|n| n == name) {
            return Err(McapError::DuplicateMetadataRecord {
                path: self.path.clone(),
                name: name.to_string(),
            });
        }
        let record = Metadata {
            name: name.to_string(),
            metadata,
        };
        self.writer_mut()
            .write_metadata(&record)
            .map_err(|source| McapError::Write {
                path: self.path.clone(),
                source,
            })?;
        self.metadata_names.push(name.to_string());
        Ok(())
    }

    /// Writes every channel's remaining samples, the summary section and the footer, then
    /// renames the temporary file onto the final path.
    pub fn finish(mut self) -> Result<LogSummary, McapError> {
        for index in 0..self.channels.len() {
            let remaining = self.channels[index].pending.len();
            if remaining == 0 {
                continue;
            }
            if remaining < MIN_BLOCK_LEN {
                // Every earlier message left at least MIN_BLOCK_LEN samples behind it, so the
                // channel has fewer than MIN_BLOCK_LEN samples in all.
                let channel = &self.channels[index];
                return Err(McapError::TooFewSamples {
                    path: self.path.clone(),
                    topic: channel.topic.clone(),
                    samples: channel.next_index + remaining as u64,
                    min: MIN_BLOCK_LEN,
                });
            }
            if remaining <= MAX_BLOCK_LEN {
                self.emit(index, remaining)?;
            } else {
                // remaining > MAX_BLOCK_LEN >= 2 MIN_BLOCK_LEN: both halves are long enough,
                // and each is at most (block_len + MIN_BLOCK_LEN) / 2 < MAX_BLOCK_LEN.
                self.emit(index, remaining / 2)?;
                self.emit(index, remaining - remaining / 2)?;
            }
        }
        let Some(mut writer) = self.writer.take() else {
            unreachable!("the mcap writer is only taken by finish (which consumes self) or drop");
        };
        let path = self.path.clone();
        writer.finish().map_err(|source| McapError::Write {
            path: path.clone(),
            source,
        })?;
        let file = writer.into_inner();
        let path = file.commit()?;
        let file_bytes = std::fs::metadata(&path)
            .map_err(|source| McapError::Io {
                path: path.clone(),
                source,
            })?
            .len();
        let channels = self
            .channels
            .iter()
            .map(|c| ChannelSummary {
                topic: c.topic.clone(),
                samples: c.next_index,
                messages: u64::from(c.sequence),
            })
            .collect();
        Ok(LogSummary {
            path,
            channels,
            file_bytes,
        })
    }

    fn writer_mut(&mut self) -> &mut Writer<AtomicFile> {
        match self.writer.as_mut() {
            Some(writer) => writer,
            None => unreachable!("the mcap writer is present until finish or drop"),
        }
    }

    /// Writes the first `n` pending samples of channel `index` as one message.
    fn emit(&mut self, index: usize, n: usize) -> Result<(), McapError> {
        let start_time_ns = self.options.start_time_ns;
        let Some(writer) = self.writer.as_mut() else {
            unreachable!("the mcap writer is present until finish or drop");
        };
        let state = &mut self.channels[index];
        let first = state.next_index;
        let log_time = start_time_ns
            .checked_add(sample_time_ns(first, state.block.sample_rate_hz))
            .ok_or_else(|| McapError::TimeOverflow {
                path: self.path.clone(),
                topic: state.topic.clone(),
                index: first,
                start_time_ns,
            })?;
        state.block.first_sample_index = first;
        state.block.samples.clear();
        state.block.samples.extend_from_slice(&state.pending[..n]);
        self.encoded.clear();
        if state.block.encode(&mut self.encoded).is_err() {
            // A Vec grows as needed; `encode` only fails on a buffer of fixed size.
            unreachable!("encoding into a Vec cannot run out of space");
        }
        let header = MessageHeader {
            channel_id: state.mcap_id,
            sequence: state.sequence,
            log_time,
            publish_time: log_time,
        };
        writer
            .write_to_known_channel(&header, &self.encoded)
            .map_err(|source| McapError::Write {
                path: self.path.clone(),
                source,
            })?;
        state.pending.drain(..n);
        state.next_index += n as u64;
        state.sequence += 1;
        Ok(())
    }
}

impl Drop for LogWriter {
    fn drop(&mut self) {
        if let Some(writer) = self.writer.take() {
            // Not finished: skip the summary (`into_inner` does not finish the file) and drop
            // the temporary file, which removes it.
            drop(writer.into_inner());
        }
    }
}
