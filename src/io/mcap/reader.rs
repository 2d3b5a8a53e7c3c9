//! Streaming reader of gearcm MCAP logs, built on the mcap crate's sans-io readers.
//!
//! [`LogReader::open`] reads only the summary section at the end of the file (schemas,
//! channels, statistics, metadata index) and the metadata records it points to. A file without a
//! readable summary (written by a recorder that did not finish) is scanned once from the start
//! instead, which also pins down where a truncated or corrupt file goes wrong.
//! [`LogReader::blocks`] then streams the data section from the start, one decompressed chunk
//! and one message at a time, so a 1 GB log is read in a few MB of memory.

use std::collections::{BTreeMap, HashMap};
use std::fs::File;
use std::io::{self, BufReader, Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

use ::mcap::records::{Record, op};
use ::mcap::sans_io::{
    LinearReadEvent, LinearReader, LinearReaderOptions, SummaryReadEvent, SummaryReader,
    SummaryReaderOptions,
};
use prost::Message as _;

use super::schema::{self, MESSAGE_ENCODING, SCHEMA_ENCODING, SCHEMA_NAME, VibrationBlock};
use super::{LogMetadata, METADATA_NAME, McapError, RESERVED_METADATA_KEYS};

/// Largest record, and largest chunk (compressed or not), the reader accepts, in bytes. gearcm
/// messages are about 33 kB and its chunks about 1 MiB; the limit stops a corrupt length field
/// from asking for an allocation the size of the file.
const RECORD_LENGTH_LIMIT: usize = 256 * 1024 * 1024;

/// Largest metadata record read from the summary's metadata index, in bytes.
const METADATA_LENGTH_LIMIT: u64 = 64 * 1024 * 1024;

/// Read buffer in front of the file, in bytes.
const READ_BUFFER_BYTES: usize = 256 * 1024;

/// MCAP records start with an opcode (1 byte) and a length (8 bytes).
const RECORD_PREFIX_BYTES: usize = 9;

/// One `gearcm.VibrationBlock` channel of a log.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelInfo {
    /// The channel's topic (`/vibration/<sensor>`, `/tacho`, `/dte`, `/mesh_force`).
    pub topic: String,
    /// Unit of the samples.
    pub unit: String,
    /// Sampling rate, in Hz.
    pub sample_rate_hz: f64,
    /// Name of the channel's schema (`gearcm.VibrationBlock`).
    pub schema_name: String,
    /// Messages in the channel, from the summary statistics (or the scan of a file without
    /// summary); `None` when the file does not say.
    pub message_count: Option<u64>,
}

/// One block of samples of one channel, in the order of the file.
#[derive(Debug, Clone, PartialEq)]
pub struct LogBlock {
    /// Index of the channel in [`LogReader::channels`].
    pub channel: usize,
    /// Index of the first sample in its channel.
    pub first_sample_index: u64,
    /// MCAP `log_time` of the message: time of the first sample, in nanoseconds.
    pub log_time_ns: u64,
    /// The samples.
    pub samples: Vec<f32>,
}

/// A log opened for reading: its channels and metadata, and [`blocks`](Self::blocks) to stream
/// the samples.
#[derive(Debug, Clone)]
pub struct LogReader {
    path: PathBuf,
    file_len: u64,
    /// gearcm channels sorted by topic, with their mcap channel ids in `mcap_ids`.
    channels: Vec<ChannelInfo>,
    mcap_ids: Vec<u16>,
    other_topics: Vec<String>,
    metadata_records: BTreeMap<String, BTreeMap<String, String>>,
    metadata: Option<LogMetadata>,
    start_time_ns: Option<u64>,
}

/// Schemas, channels and metadata records gathered from the summary or a scan.
#[derive(Default)]
struct Directory {
    /// Schema id -> (name, encoding, data).
    schemas: HashMap<u16, (String, String, Vec<u8>)>,
    /// Channel id -> (topic, schema id, message encoding, channel metadata).
    channels: BTreeMap<u16, (String, u16, String, BTreeMap<String, String>)>,
    metadata_records: BTreeMap<String, BTreeMap<String, String>>,
    message_counts: Option<BTreeMap<u16, u64>>,
}

impl LogReader {
    /// Opens a log: reads its summary (or scans a file without one), lists its
    /// `gearcm.VibrationBlock` channels and parses its `gearcm` metadata record.
    ///
    /// Errors: [`McapError::Truncated`] (cut short), [`McapError::Zeroed`] (zero bytes where a
    /// record starts), [`McapError::DamagedLength`] (full length, a length field wrong) or
    /// [`McapError::Corrupt`] (with the byte offset) for a damaged file,
    /// [`McapError::Unsupported`] for a chunk compression other than lz4 and zstd, [`McapError::NoVibrationChannel`] (naming the topics found) for an MCAP
    /// file without gearcm channels, [`McapError::BadMetadata`] for a `gearcm` record that lacks
    /// a required key.
    pub fn open(path: impl AsRef<Path>) -> Result<Self, McapError> {
        let path = path.as_ref().to_path_buf();
        let io_err = |source| McapError::Io {
            path: path.clone(),
            source,
        };
        let mut file = File::open(&path).map_err(io_err)?;
        let file_len = file.metadata().map_err(io_err)?.len();
        let directory = match read_summary(&mut file, file_len) {
            Ok(Some(summary)) => directory_from_summary(&path, &mut file, file_len, summary)?,
            // No summary, or one that cannot be read: scan the file from the start, which
            // either recovers the directory or says where the file is damaged.
            Ok(None) | Err(_) => {
                file.seek(SeekFrom::Start(0)).map_err(io_err)?;
                scan(&path, file, file_len)?
            }
        };
        Self::from_directory(path, file_len, directory)
    }

    fn from_directory(
        path: PathBuf,
        file_len: u64,
        directory: Directory,
    ) -> Result<Self, McapError> {
        let mut gearcm = Vec::new();
        let mut other_topics = Vec::new();
        for (&id, (topic, schema_id, message_encoding, metadata)) in &directory.channels {
            let schema = directory.schemas.get(schema_id);
            let is_gearcm = schema.is_some_and(|(name, encoding, _)| {
                name == SCHEMA_NAME && encoding == SCHEMA_ENCODING
            }) && message_encoding == MESSAGE_ENCODING;
            if !is_gearcm {
                let schema_name = schema.map_or("no schema", |(name, _, _)| name.as_str());
                other_topics.push(format!("{topic} ({schema_name})"));
                continue;
            }
            let Some((_, _, data)) = schema else {
                unreachable!("a gearcm channel has a schema");
            };
            if !schema::is_compatible_schema(data) {
                return Err(McapError::IncompatibleSchema {
                    path,
                    topic: topic.clone(),
                });
            }
            let bad = |key, value: Option<&String>| McapError::BadChannelMetadata {
                path: path.clone(),
                topic: topic.clone(),
                key,
                value: value.cloned(),
            };
            let unit = match metadata.get("unit") {
                Some(unit) if !unit.trim().is_empty() => unit.clone(),
                other => return Err(bad("unit", other)),
            };
            let rate = metadata.get("sample_rate_hz");
            let sample_rate_hz = match rate.map(|r| r.parse::<f64>()) {
                Some(Ok(fs)) if fs.is_finite() && fs > 0.0 => fs,
                _ => return Err(bad("sample_rate_hz", rate)),
            };
            let message_count = directory
                .message_counts
                .as_ref()
                .map(|counts| counts.get(&id).copied().unwrap_or(0));
            gearcm.push((
                ChannelInfo {
                    topic: topic.clone(),
                    unit,
                    sample_rate_hz,
                    schema_name: SCHEMA_NAME.to_string(),
                    message_count,
                },
                id,
            ));
        }
        other_topics.sort();
        if gearcm.is_empty() {
            return Err(McapError::NoVibrationChannel {
                path,
                topics: other_topics,
            });
        }
        gearcm.sort_by(|a, b| a.0.topic.cmp(&b.0.topic));
        let (channels, mcap_ids) = gearcm.into_iter().unzip();

        let (metadata, start_time_ns) = match directory.metadata_records.get(METADATA_NAME) {
            Some(record) => {
                let (metadata, start) = parse_metadata(&path, record)?;
                (Some(metadata), start)
            }
            None => (None, None),
        };
        Ok(Self {
            path,
            file_len,
            channels,
            mcap_ids,
            other_topics,
            metadata_records: directory.metadata_records,
            metadata,
            start_time_ns,
        })
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The `gearcm.VibrationBlock` channels, sorted by topic. [`LogBlock::channel`] indexes this.
    pub fn channels(&self) -> &[ChannelInfo] {
        &self.channels
    }

    /// Index in [`channels`](Self::channels) of the channel with this topic.
    pub fn channel_index(&self, topic: &str) -> Option<usize> {
        self.channels.iter().position(|c| c.topic == topic)
    }

    /// Topics of the file that are not gearcm channels, as `topic (schema name)`, sorted.
    pub fn other_topics(&self) -> &[String] {
        &self.other_topics
    }

    /// The parsed `gearcm` metadata record, `None` if the file has none (a log written by
    /// another tool with gearcm's schema).
    pub fn metadata(&self) -> Option<&LogMetadata> {
        self.metadata.as_ref()
    }

    /// Time of sample 0, in nanoseconds, from the `gearcm` record's `start_time_ns`.
    pub fn start_time_ns(&self) -> Option<u64> {
        self.start_time_ns
    }

    /// Every metadata record of the file by name, as written (including `gearcm`).
    pub fn metadata_records(&self) -> &BTreeMap<String, BTreeMap<String, String>> {
        &self.metadata_records
    }

    /// Streams the samples of every channel from the start of the file, in file order; each
    /// channel's blocks come in sample order. CRCs of chunks, data section and summary are
    /// checked as they go by.
    pub fn blocks(&self) -> Result<Blocks, McapError> {
        let file = File::open(&self.path).map_err(|source| McapError::Io {
            path: self.path.clone(),
            source,
        })?;
        let ids = self
            .mcap_ids
            .iter()
            .enumerate()
            .map(|(index, &id)| (id, index))
            .collect();
        Ok(Blocks {
            path: self.path.clone(),
            file_len: self.file_len,
            file: BufReader::with_capacity(READ_BUFFER_BYTES, file),
            reader: LinearReader::new_with_options(reader_options()),
            offset: 0,
            ids,
            channels: self.channels.clone(),
            next_index: vec![0; self.channels.len()],
            held: None,
            last_good: None,
            done: false,
        })
    }
}

/// Iterator over the blocks of a log ([`LogReader::blocks`]).
///
/// Yields `Ok(block)` in file order. A gap or overlap in a channel's sample indices is yielded
/// as `Err(McapError::Gap)` or `Err(McapError::Overlap)` just before the block that shows it,
/// and reading goes on ([`McapError::is_discontinuity`]); any other error is yielded once and
/// ends the iteration.
pub struct Blocks {
    path: PathBuf,
    file_len: u64,
    file: BufReader<File>,
    reader: LinearReader,
    /// Bytes handed to the sans-io reader so far.
    offset: u64,
    /// mcap channel id -> index in `channels`.
    ids: HashMap<u16, usize>,
    channels: Vec<ChannelInfo>,
    /// Per channel: the index the next block should start at.
    next_index: Vec<u64>,
    /// A block held back while its discontinuity is reported.
    held: Option<LogBlock>,
    /// The last block read intact: (channel, first sample index).
    last_good: Option<(usize, u64)>,
    done: bool,
}

impl Blocks {
    /// Bytes of the file read so far.
    pub fn bytes_read(&self) -> u64 {
        self.offset
    }

    fn fail(&mut self, error: McapError) -> Option<Result<LogBlock, McapError>> {
        self.done = true;
        Some(Err(error))
    }

    fn last_good(&self) -> Option<String> {
        self.last_good.map(|(channel, first)| {
            format!(
                "the block of `{}` at sample {first}",
                self.channels[channel].topic
            )
        })
    }
}

impl Iterator for Blocks {
    type Item = Result<LogBlock, McapError>;

    fn next(&mut self) -> Option<Self::Item> {
        if let Some(block) = self.held.take() {
            return Some(Ok(block));
        }
        if self.done {
            return None;
        }
        loop {
            let event = match self.reader.next_event() {
                None => {
                    self.done = true;
                    return None;
                }
                Some(Ok(event)) => event,
                Some(Err(source)) => {
                    let error = stream_error(
                        &self.path,
                        self.offset,
                        self.file_len,
                        self.last_good(),
                        source,
                    );
                    return self.fail(error);
                }
            };
            let (opcode, data) = match event {
                LinearReadEvent::ReadRequest(need) => {
                    if let Err(error) =
                        feed(&mut self.reader, &mut self.file, need, &mut self.offset)
                    {
                        let error = McapError::Io {
                            path: self.path.clone(),
                            source: error,
                        };
                        return self.fail(error);
                    }
                    continue;
                }
                LinearReadEvent::Record { opcode, data } => (opcode, data),
            };
            if opcode == ZERO_OPCODE {
                let error = McapError::Zeroed {
                    path: self.path.clone(),
                    offset: self.offset,
                    file_len: self.file_len,
                    last_good: self.last_good(),
                };
                return self.fail(error);
            }
            if opcode != op::MESSAGE {
                continue;
            }
            let (header, payload) = match ::mcap::parse_record(opcode, data) {
                Ok(Record::Message { header, data }) => (header, data),
                Ok(_) => unreachable!("a record with the message opcode parses as a message"),
                Err(source) => {
                    let error = McapError::Corrupt {
                        path: self.path.clone(),
                        offset: self.offset,
                        file_len: self.file_len,
                        last_good: self.last_good(),
                        source,
                    };
                    return self.fail(error);
                }
            };
            let Some(&channel) = self.ids.get(&header.channel_id) else {
                continue;
            };
            let info = &self.channels[channel];
            let block = match VibrationBlock::decode(payload.as_ref()) {
                Ok(block) => block,
                Err(source) => {
                    let error = McapError::BadMessage {
                        path: self.path.clone(),
                        topic: info.topic.clone(),
                        sequence: header.sequence,
                        offset: self.offset,
                        source,
                    };
                    return self.fail(error);
                }
            };
            let mismatch = if block.unit != info.unit {
                Some(("unit", info.unit.clone(), block.unit.clone()))
            } else if block.sample_rate_hz != info.sample_rate_hz {
                Some((
                    "sample_rate_hz",
                    info.sample_rate_hz.to_string(),
                    block.sample_rate_hz.to_string(),
                ))
            } else {
                None
            };
            if let Some((field, expected, found)) = mismatch {
                let error = McapError::BlockMismatch {
                    path: self.path.clone(),
                    topic: info.topic.clone(),
                    first_sample_index: block.first_sample_index,
                    field,
                    expected,
                    found,
                };
                return self.fail(error);
            }
            let expected_index = self.next_index[channel];
            let found_index = block.first_sample_index;
            self.next_index[channel] = found_index + block.samples.len() as u64;
            self.last_good = Some((channel, found_index));
            let block = LogBlock {
                channel,
                first_sample_index: found_index,
                log_time_ns: header.log_time,
                samples: block.samples,
            };
            let topic = || self.channels[channel].topic.clone();
            let discontinuity = if found_index > expected_index {
                Some(McapError::Gap {
                    path: self.path.clone(),
                    topic: topic(),
                    expected_index,
                    found_index,
                })
            } else if found_index < expected_index {
                Some(McapError::Overlap {
                    path: self.path.clone(),
                    topic: topic(),
                    expected_index,
                    found_index,
                })
            } else {
                None
            };
            return match discontinuity {
                Some(error) => {
                    self.held = Some(block);
                    Some(Err(error))
                }
                None => Some(Ok(block)),
            };
        }
    }
}

/// Options of every linear read: all CRCs checked, a chunk's CRC before any of its messages is
/// yielded (so a corrupt chunk yields no garbage block; this buffers one decompressed chunk,
/// about 1 MiB for gearcm's logs), record and chunk lengths bounded.
fn reader_options() -> LinearReaderOptions {
    LinearReaderOptions::default()
        .with_prevalidate_chunk_crcs(true)
        .with_validate_data_section_crc(true)
        .with_validate_summary_section_crc(true)
        .with_record_length_limit(RECORD_LENGTH_LIMIT)
}

/// Reads up to `need` bytes from `file` into the sans-io reader (0 bytes tells it the file
/// ended) and counts them in `offset`.
fn feed(
    reader: &mut LinearReader,
    file: &mut impl Read,
    need: usize,
    offset: &mut u64,
) -> io::Result<()> {
    let buf = reader.insert(need);
    let read = loop {
        match file.read(buf) {
            Ok(read) => break read,
            Err(err) if err.kind() == io::ErrorKind::Interrupted => {}
            Err(err) => return Err(err),
        }
    };
    reader.notify_read(read);
    *offset += read as u64;
    Ok(())
}

/// The compressions a chunk may use that this build reads.
const SUPPORTED_COMPRESSIONS: &str = "chunks uncompressed, lz4 or zstd";

/// Whether the file ends with the MCAP magic (so it was not cut short).
fn ends_with_magic(path: &Path, file_len: u64) -> bool {
    let magic = ::mcap::MAGIC;
    if file_len < magic.len() as u64 {
        return false;
    }
    let mut tail = vec![0; magic.len()];
    File::open(path)
        .and_then(|mut f| {
            f.seek(SeekFrom::Start(file_len - magic.len() as u64))?;
            f.read_exact(&mut tail)
        })
        .is_ok_and(|()| tail == magic)
}

/// A streaming read error as gearcm's error: an early end of a file that lacks its closing
/// magic is a truncated file, of one that has it a damaged length; an unknown compression is
/// unsupported; anything else corrupt.
fn stream_error(
    path: &Path,
    offset: u64,
    file_len: u64,
    last_good: Option<String>,
    source: ::mcap::McapError,
) -> McapError {
    match source {
        ::mcap::McapError::UnexpectedEof if ends_with_magic(path, file_len) => {
            McapError::DamagedLength {
                path: path.to_path_buf(),
                offset,
                file_len,
            }
        }
        ::mcap::McapError::UnexpectedEof => McapError::Truncated {
            path: path.to_path_buf(),
            offset,
            file_len,
        },
        ::mcap::McapError::UnsupportedCompression(name) => McapError::Unsupported {
            path: path.to_path_buf(),
            feature: format!("chunk compression {name:?}"),
            supported: SUPPORTED_COMPRESSIONS,
            offset,
        },
        source => McapError::Corrupt {
            path: path.to_path_buf(),
            offset,
            file_len,
            last_good,
            source,
        },
    }
}

/// Opcode 0x00: reserved by the MCAP specification, never a record; what zeroed bytes read as.
const ZERO_OPCODE: u8 = 0x00;

/// The summary section, `Ok(None)` if the footer says there is none.
fn read_summary(file: &mut File, file_len: u64) -> Result<Option<::mcap::Summary>, io::Error> {
    let options = SummaryReaderOptions::default()
        .with_file_size(file_len)
        .with_record_length_limit(RECORD_LENGTH_LIMIT);
    let mut reader = SummaryReader::new_with_options(options);
    while let Some(event) = reader.next_event() {
        match event.map_err(io::Error::other)? {
            SummaryReadEvent::ReadRequest(need) => {
                let read = file.read(reader.insert(need))?;
                reader.notify_read(read);
            }
            SummaryReadEvent::SeekRequest(to) => {
                let position = file.seek(to)?;
                reader.notify_seeked(position);
            }
        }
    }
    Ok(reader.finish())
}

/// Schemas, channels and metadata from a summary; the metadata records are read at the offsets
/// of the metadata index.
fn directory_from_summary(
    path: &Path,
    file: &mut File,
    file_len: u64,
    summary: ::mcap::Summary,
) -> Result<Directory, McapError> {
    let mut directory = Directory {
        message_counts: summary
            .stats
            .as_ref()
            .map(|stats| stats.channel_message_counts.clone()),
        ..Default::default()
    };
    for (&id, schema) in &summary.schemas {
        directory.schemas.insert(
            id,
            (
                schema.name.clone(),
                schema.encoding.clone(),
                schema.data.to_vec(),
            ),
        );
    }
    for (&id, channel) in &summary.channels {
        directory.channels.insert(
            id,
            (
                channel.topic.clone(),
                channel.schema.as_ref().map_or(0, |schema| schema.id),
                channel.message_encoding.clone(),
                channel.metadata.clone(),
            ),
        );
    }
    for index in &summary.metadata_indexes {
        if index.length > METADATA_LENGTH_LIMIT {
            return Err(McapError::MetadataTooLarge {
                path: path.to_path_buf(),
                name: index.name.clone(),
                offset: index.offset,
                length: index.length,
                limit: METADATA_LENGTH_LIMIT,
            });
        }
        let corrupt = |source| McapError::Corrupt {
            path: path.to_path_buf(),
            offset: index.offset,
            file_len,
            last_good: None,
            source,
        };
        let mut buf = vec![0; index.length as usize];
        let read = file
            .seek(SeekFrom::Start(index.offset))
            .and_then(|_| file.read_exact(&mut buf));
        if let Err(source) = read {
            return Err(corrupt(::mcap::McapError::Io(source)));
        }
        if buf.len() < RECORD_PREFIX_BYTES || buf[0] != op::METADATA {
            return Err(corrupt(::mcap::McapError::BadIndex));
        }
        match ::mcap::parse_record(op::METADATA, &buf[RECORD_PREFIX_BYTES..]) {
            Ok(Record::Metadata(metadata)) => {
                directory
                    .metadata_records
                    .insert(metadata.name, metadata.metadata);
            }
            Ok(_) => unreachable!("a record with the metadata opcode parses as metadata"),
            Err(source) => return Err(corrupt(source)),
        }
    }
    Ok(directory)
}

/// Scans a whole file from the start for schemas, channels, metadata and message counts,
/// checking every CRC on the way.
fn scan(path: &Path, file: File, file_len: u64) -> Result<Directory, McapError> {
    let mut file = BufReader::with_capacity(READ_BUFFER_BYTES, file);
    let mut reader = LinearReader::new_with_options(reader_options());
    let mut offset = 0;
    let mut directory = Directory::default();
    let mut counts = BTreeMap::new();
    let mut past_data_end = false;
    while let Some(event) = reader.next_event() {
        let event = event.map_err(|source| stream_error(path, offset, file_len, None, source))?;
        let (opcode, data) = match event {
            LinearReadEvent::ReadRequest(need) => {
                feed(&mut reader, &mut file, need, &mut offset).map_err(|source| {
                    McapError::Io {
                        path: path.to_path_buf(),
                        source,
                    }
                })?;
                continue;
            }
            LinearReadEvent::Record { opcode, data } => (opcode, data),
        };
        if opcode == ZERO_OPCODE {
            return Err(McapError::Zeroed {
                path: path.to_path_buf(),
                offset,
                file_len,
                last_good: None,
            });
        }
        if opcode == op::DATA_END {
            past_data_end = true;
        }
        if past_data_end
            || !matches!(
                opcode,
                op::SCHEMA | op::CHANNEL | op::METADATA | op::MESSAGE
            )
        {
            continue;
        }
        let record = ::mcap::parse_record(opcode, data).map_err(|source| McapError::Corrupt {
            path: path.to_path_buf(),
            offset,
            file_len,
            last_good: None,
            source,
        })?;
        match record {
            Record::Schema { header, data } => {
                directory
                    .schemas
                    .insert(header.id, (header.name, header.encoding, data.into_owned()));
            }
            Record::Channel(channel) => {
                directory.channels.insert(
                    channel.id,
                    (
                        channel.topic,
                        channel.schema_id,
                        channel.message_encoding,
                        channel.metadata,
                    ),
                );
            }
            Record::Metadata(metadata) => {
                directory
                    .metadata_records
                    .insert(metadata.name, metadata.metadata);
            }
            Record::Message { header, .. } => {
                *counts.entry(header.channel_id).or_insert(0) += 1;
            }
            _ => {}
        }
    }
    directory.message_counts = Some(counts);
    Ok(directory)
}

/// The `gearcm` metadata record as [`LogMetadata`] and the start time.
fn parse_metadata(
    path: &Path,
    record: &BTreeMap<String, String>,
) -> Result<(LogMetadata, Option<u64>), McapError> {
    let bad = |key, value: Option<&String>| McapError::BadMetadata {
        path: path.to_path_buf(),
        key,
        value: value.cloned(),
    };
    let get = |key| record.get(key).ok_or_else(|| bad(key, None));
    let seed_text = get("seed")?;
    let seed = seed_text
        .parse::<u64>()
        .map_err(|_| bad("seed", Some(seed_text)))?;
    let start_time_ns = match record.get("start_time_ns") {
        Some(text) => Some(
            text.parse::<u64>()
                .map_err(|_| bad("start_time_ns", Some(text)))?,
        ),
        None => None,
    };
    let extra = record
        .iter()
        .filter(|(key, _)| !RESERVED_METADATA_KEYS.contains(&key.as_str()))
        .map(|(key, value)| (key.clone(), value.clone()))
        .collect();
    let metadata = LogMetadata {
        label: get("label")?.clone(),
        seed,
        gear: get("gear")?.clone(),
        gearcm_version: get("gearcm_version")?.clone(),
        extra,
    };
    Ok((metadata, start_time_ns))
}
