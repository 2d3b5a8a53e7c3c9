//! Streaming writer of gearcm MCAP logs.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use ::mcap::Writer;
use ::mcap::records::{MessageHeader, Metadata};
use prost::encoding::{WireType, encode_key, encode_varint};

use super::schema::{self, MESSAGE_ENCODING, SCHEMA_ENCODING, SCHEMA_NAME};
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

/// Samples a channel's buffer holds, in units of `block_len + MIN_BLOCK_LEN` (the most a
/// channel keeps between calls). Room beyond one such unit lets several messages be cut from
/// the buffer before what is left of it has to be moved back to its start.
const BUFFER_UNITS: usize = 2;

/// Bytes before the first pending sample of a channel's buffer kept free for the fields that
/// precede the samples in a message: field 1 (key and a varint of up to 10 bytes), the
/// channel's fixed fields 2 and 3, and the key and length varint of field 4.
fn head_room(fixed_fields: &[u8]) -> usize {
    1 + 10 + fixed_fields.len() + 1 + 10
}

/// Fields 2 (`sample_rate_hz`, fixed64) and 3 (`unit`, length-delimited) of every
/// `gearcm.VibrationBlock` of a channel, encoded once, as `prost` encodes them: a field that
/// holds its default (0.0, "") is left out, as proto3 has it.
fn encode_fixed_fields(sample_rate_hz: f64, unit: &str) -> Vec<u8> {
    let mut out = Vec::with_capacity(1 + 8 + 1 + 10 + unit.len());
    if sample_rate_hz != 0.0 {
        encode_key(2, WireType::SixtyFourBit, &mut out);
        out.extend_from_slice(&sample_rate_hz.to_le_bytes());
    }
    if !unit.is_empty() {
        encode_key(3, WireType::LengthDelimited, &mut out);
        encode_varint(unit.len() as u64, &mut out);
        out.extend_from_slice(unit.as_bytes());
    }
    out
}

/// Appends to `out` what precedes the samples in the encoding of a `gearcm.VibrationBlock` of
/// `n` samples starting at `first_sample_index`: field 1 (left out when 0), the channel's
/// `fixed_fields` ([`encode_fixed_fields`]) and the key and byte length (`4 n`) of the packed
/// field 4 (left out when `n` is 0). Followed by the `n` samples as little-endian `f32`
/// ([`encode_samples`]), this is byte for byte what `prost::Message::encode` writes for the
/// same block: fields in number order, proto3 defaults omitted, `repeated float` packed.
fn encode_block_head(first_sample_index: u64, fixed_fields: &[u8], n: usize, out: &mut Vec<u8>) {
    if first_sample_index != 0 {
        encode_key(1, WireType::Varint, out);
        encode_varint(first_sample_index, out);
    }
    out.extend_from_slice(fixed_fields);
    if n > 0 {
        encode_key(4, WireType::LengthDelimited, out);
        encode_varint(4 * n as u64, out);
    }
}

/// Writes `samples` rounded to `f32` into `out` (`4 samples.len()` bytes) as little-endian
/// `f32`, the packed encoding of a `repeated float`. In the same pass checks that every value
/// is finite as `f32`; if one is not, returns the position of the first such sample (and `out`
/// holds garbage).
fn encode_samples<S: Sample>(samples: &[S], out: &mut [u8]) -> Result<(), usize> {
    debug_assert_eq!(out.len(), 4 * samples.len());
    // No early exit, so that the loop vectorises; the position is searched only on failure.
    let mut bad = false;
    for (bytes, sample) in out.chunks_exact_mut(4).zip(samples) {
        let value = sample.to_f32();
        bad |= !value.is_finite();
        bytes.copy_from_slice(&value.to_le_bytes());
    }
    if !bad {
        return Ok(());
    }
    match samples.iter().position(|s| !s.to_f32().is_finite()) {
        Some(position) => Err(position),
        None => unreachable!("the pass above found a sample that is not finite"),
    }
}

/// Position of the first sample that is not finite as `f32`, if any.
fn first_non_finite<S: Sample>(samples: &[S]) -> Option<usize> {
    // One pass without an early exit (it vectorises); the position only when one is bad.
    let any_bad = samples
        .iter()
        .fold(false, |bad, s| bad | !s.to_f32().is_finite());
    any_bad
        .then(|| samples.iter().position(|s| !s.to_f32().is_finite()))
        .flatten()
}

/// The state of one channel: its samples not yet written and its counters.
///
/// The pending samples sit in `buffer` already encoded as the packed field 4 of a message
/// (little-endian `f32`), from byte `start` on. A message is cut from their front by writing
/// its preceding fields into the bytes just before `start` (samples already written, or the
/// head room) and handing that one slice to the mcap writer; `start` then moves past the
/// message's samples. Only when the samples of a call do not fit behind the pending ones is
/// what is pending moved back to the start of the buffer.
struct ChannelState {
    mcap_id: u16,
    topic: String,
    sample_rate_hz: f64,
    /// Fields 2 and 3 of every message of the channel ([`encode_fixed_fields`]).
    fixed_fields: Vec<u8>,
    /// Free bytes kept before the samples ([`head_room`]); `start >= head` always.
    head: usize,
    /// `head` bytes, then room for `BUFFER_UNITS · (block_len + MIN_BLOCK_LEN)` samples.
    buffer: Vec<u8>,
    /// Byte offset in `buffer` of the first pending sample, the one of index `next_index`.
    start: usize,
    /// Samples pending (not yet written), from `start` on.
    pending: usize,
    next_index: u64,
    sequence: u32,
}

impl ChannelState {
    /// Samples the buffer holds at most.
    fn buffer_samples(&self) -> usize {
        (self.buffer.len() - self.head) / 4
    }

    /// Encodes `samples` behind the pending ones (at most `buffer_samples() - pending`), moving
    /// the pending samples to the start of the buffer first if they would not fit. A sample not
    /// finite as `f32` leaves the pending samples as they were and gives its position.
    fn append<S: Sample>(&mut self, samples: &[S]) -> Result<(), usize> {
        let mut end = self.start + 4 * self.pending;
        if end + 4 * samples.len() > self.buffer.len() {
            self.buffer.copy_within(self.start..end, self.head);
            self.start = self.head;
            end = self.start + 4 * self.pending;
        }
        encode_samples(samples, &mut self.buffer[end..end + 4 * samples.len()])?;
        self.pending += samples.len();
        Ok(())
    }
}

/// Streams sampled channels into a gearcm MCAP log.
///
/// The log is written to a temporary file next to `path` and renamed onto `path` by
/// [`finish`](Self::finish); dropping the writer without `finish` removes the temporary file
/// and leaves nothing under `path`. Samples are buffered per channel and written in messages of
/// `block_len` samples; between calls no more than `block_len + MIN_BLOCK_LEN` samples a channel
/// are pending, in a buffer of twice that size allocated once, so memory does not grow with the
/// length of the log. The samples are encoded once, straight into that buffer, as the packed
/// field of the messages they will be written in.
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
    /// Reused buffer of the fields before the samples of one message.
    head: Vec<u8>,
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
            head: Vec::new(),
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
        let fixed_fields = encode_fixed_fields(sample_rate_hz, unit);
        let head = head_room(&fixed_fields);
        let samples = BUFFER_UNITS * (self.options.block_len + MIN_BLOCK_LEN);
        self.channels.push(ChannelState {
            mcap_id,
            topic: topic.to_string(),
            sample_rate_hz,
            fixed_fields,
            head,
            buffer: vec![0; head + 4 * samples],
            start: head,
            pending: 0,
            next_index: 0,
            sequence: 0,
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
        let non_finite =
            |path: &Path, state: &ChannelState, position: usize| McapError::NonFiniteSample {
                path: path.to_path_buf(),
                topic: state.topic.clone(),
                index: state.next_index + state.pending as u64 + position as u64,
                value: samples[position].to_f64(),
            };
        // Samples that fit in the buffer are checked while they are encoded into it; more are
        // checked first, since part of them is written before the rest is encoded.
        if samples.len() > state.buffer_samples() - state.pending
            && let Some(position) = first_non_finite(samples)
        {
            return Err(non_finite(&self.path, state, position));
        }
        let block_len = self.options.block_len;
        // A full message is written only once MIN_BLOCK_LEN samples follow it, so that the
        // channel's last message can always be made at least MIN_BLOCK_LEN long.
        let capacity = block_len + MIN_BLOCK_LEN;
        let mut rest = samples;
        while !rest.is_empty() {
            let state = &mut self.channels[channel.0];
            // pending < capacity here and the buffer holds 2 capacity: room for a sample at least.
            let room = state.buffer_samples() - state.pending;
            let (now, later) = rest.split_at(room.min(rest.len()));
            if let Err(position) = state.append(now) {
                // Only reachable on the first pass with all of `samples` (the others were
                // checked): nothing of the call was kept.
                return Err(non_finite(&self.path, &self.channels[channel.0], position));
            }
            rest = later;
            while self.channels[channel.0].pending >= capacity {
                self.emit(channel.0, block_len)?;
            }
        }
        Ok(())
    }

    /// Samples held in memory, not yet written, over all channels. Never more than
    /// `channels · (block_len + MIN_BLOCK_LEN)`.
    pub fn buffered_samples(&self) -> usize {
        self.channels.iter().map(|c| c.pending).sum()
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
            let remaining = self.channels[index].pending;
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
        debug_assert!(n <= state.pending);
        let first = state.next_index;
        let log_time = start_time_ns
            .checked_add(sample_time_ns(first, state.sample_rate_hz))
            .ok_or_else(|| McapError::TimeOverflow {
                path: self.path.clone(),
                topic: state.topic.clone(),
                index: first,
                start_time_ns,
            })?;
        self.head.clear();
        encode_block_head(first, &state.fixed_fields, n, &mut self.head);
        // start >= state.head >= self.head.len(): the bytes before `start` are free.
        let begin = state.start - self.head.len();
        let end = state.start + 4 * n;
        state.buffer[begin..state.start].copy_from_slice(&self.head);
        let header = MessageHeader {
            channel_id: state.mcap_id,
            sequence: state.sequence,
            log_time,
            publish_time: log_time,
        };
        writer
            .write_to_known_channel(&header, &state.buffer[begin..end])
            .map_err(|source| McapError::Write {
                path: self.path.clone(),
                source,
            })?;
        state.pending -= n;
        state.start = if state.pending == 0 { state.head } else { end };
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

#[cfg(test)]
mod tests {
    use prost::Message as _;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::{encode_block_head, encode_fixed_fields, encode_samples, head_room};
    use crate::io::mcap::VibrationBlock;

    /// The hand encoding of a block: its head, then its samples.
    fn hand_encoded<S: super::Sample>(first: u64, rate: f64, unit: &str, samples: &[S]) -> Vec<u8> {
        let fixed = encode_fixed_fields(rate, unit);
        let mut out = Vec::new();
        encode_block_head(first, &fixed, samples.len(), &mut out);
        assert!(
            out.len() <= head_room(&fixed),
            "head longer than the room kept for it"
        );
        let at = out.len();
        out.resize(at + 4 * samples.len(), 0);
        encode_samples(samples, &mut out[at..]).unwrap();
        out
    }

    #[test]
    fn hand_encoding_is_prost_encoding() {
        // Reference: prost's derived `Message::encode` of the same `VibrationBlock`, an
        // independent implementation of the protobuf encoding. Exact byte equality.
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut pool: Vec<f32> = Vec::new();
        while pool.len() < 8192 {
            let value = f32::from_bits(rng.random::<u32>());
            if value.is_finite() {
                pool.push(value);
            }
        }
        pool[..6].copy_from_slice(&[0.0, -0.0, f32::MIN_POSITIVE, 1e-45, f32::MAX, f32::MIN]);
        let long_unit = "m".repeat(200); // length varint of two bytes
        // Lengths 0 and 1, around the one-to-two-byte length varint (4 n = 128 at n = 32), the
        // two-to-three-byte one (4 n = 16,384 at n = 4,096), and the block limits.
        let lens = [0, 1, 2, 31, 32, 33, 1024, 4095, 4096, 8192];
        // 0 leaves field 1 out; 127 / 128 and 2^35 cross varint lengths; u64::MAX takes 10.
        let firsts = [0, 1, 127, 128, 300, 1 << 35, u64::MAX];
        // 0.0 and -0.0 are proto3 defaults (left out); NaN is not (prost compares with 0.0).
        let rates = [25_600.0, 1.0, 0.0, -0.0, f64::NAN, 1e-300];
        let units = ["m/s^2", "", "V", long_unit.as_str()];
        for &n in &lens {
            for &first in &firsts {
                for &rate in &rates {
                    for &unit in &units {
                        let block = VibrationBlock {
                            first_sample_index: first,
                            sample_rate_hz: rate,
                            unit: unit.to_string(),
                            samples: pool[..n].to_vec(),
                        };
                        assert_eq!(
                            hand_encoded(first, rate, unit, &pool[..n]),
                            block.encode_to_vec(),
                            "n {n}, first {first}, rate {rate}, unit {unit:?}"
                        );
                    }
                }
            }
        }
        // f64 samples are rounded to f32 as `as` rounds (to nearest, ties to even).
        let wide: Vec<f64> = (0..777).map(|_| rng.random_range(-1e3..1e3)).collect();
        let block = VibrationBlock {
            first_sample_index: 4096,
            sample_rate_hz: 51_200.0,
            unit: "N".into(),
            samples: wide.iter().map(|&v| v as f32).collect(),
        };
        assert_eq!(
            hand_encoded(4096, 51_200.0, "N", &wide),
            block.encode_to_vec()
        );
    }

    #[test]
    fn encode_samples_gives_the_first_non_finite_position() {
        // Expected: the position where the bad values were put.
        let mut samples = vec![1.0_f64; 100];
        samples[70] = f64::NAN;
        samples[41] = 1e39; // beyond f32::MAX: infinite as f32
        samples[90] = f64::NEG_INFINITY;
        let mut out = vec![0; 400];
        assert_eq!(encode_samples(&samples, &mut out), Err(41));
        assert_eq!(encode_samples(&[f32::INFINITY], &mut out[..4]), Err(0));
        assert_eq!(encode_samples::<f32>(&[], &mut out[..0]), Ok(()));
    }
}
