//! MCAP log I/O (`gearcm::io::mcap`) and atomic output (`gearcm::io::atomic`).
//!
//! Expected values come from the public interface (gearcm's log contract, README `gearcm simulate`: topics, schema name, 1,024 to
//! 8,192 samples a message, log_time = time of the first sample, metadata keys), closed forms
//! (sample times n / f_s), the protobuf encoding specification (hand-encoded bytes), the samples
//! the test itself wrote (round trips are identities), and the official Python `mcap` reader
//! (`tests/python/read_mcap.py`, run by `python_reader_reads_gearcm_log`).

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use gearcm::io::atomic::{self, AtomicError, AtomicFile};
use gearcm::io::mcap::schema::{self, PROTO_TEXT};
use gearcm::io::mcap::{
    self as log, LogBlock, LogMetadata, LogReader, LogWriter, LogWriterOptions, McapError,
    VibrationBlock,
};
use prost::Message as _;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A fresh, empty folder for one test under Cargo's per-target temporary folder.
fn test_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("mcap_io-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Files in a folder, sorted (to see that no temporary file is left behind).
fn files_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// `n` finite f32 values with random bit patterns (every sign, exponent and mantissa, so
/// subnormals and -0.0 occur too), from a fixed seed.
fn random_finite_f32(seed: u64, n: usize) -> Vec<f32> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let value = f32::from_bits(rng.random::<u32>());
        if value.is_finite() {
            out.push(value);
        }
    }
    out
}

fn metadata() -> LogMetadata {
    LogMetadata::new(
        "healthy",
        42,
        "name = \"seed 000 spur pair 22/133\"\n[pair]\nmodule_mm = 5.0\n",
    )
}

/// Every block of a log, in file order; panics on any error.
fn all_blocks(reader: &LogReader) -> Vec<LogBlock> {
    reader
        .blocks()
        .unwrap()
        .collect::<Result<Vec<_>, _>>()
        .unwrap()
}

/// The samples of one channel, concatenated.
fn channel_samples(reader: &LogReader, topic: &str) -> Vec<f32> {
    let index = reader.channel_index(topic).unwrap();
    all_blocks(reader)
        .into_iter()
        .filter(|block| block.channel == index)
        .flat_map(|block| block.samples)
        .collect()
}

fn bits(samples: &[f32]) -> Vec<u32> {
    samples.iter().map(|s| s.to_bits()).collect()
}

#[test]
fn round_trip_is_bit_exact() {
    let dir = test_dir("round_trip");
    let path = dir.join("run.mcap");
    // Expected: the f32 samples exactly as written (a round trip is the identity); the f64
    // samples rounded to the nearest f32 (IEEE 754 round-to-nearest-even, which Rust's `as`
    // implements). 50,017 samples: not a multiple of any block length.
    let accel = random_finite_f32(1, 50_017);
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let dte_m: Vec<f64> = (0..30_001).map(|_| rng.random_range(-1e-5..1e-5)).collect();
    let edge = [
        0.0_f32,
        -0.0,
        f32::MIN_POSITIVE,
        -f32::MAX,
        f32::MAX,
        1e-45,
        -1e-45,
    ];
    let mut edges = Vec::new();
    while edges.len() < 2048 {
        edges.extend_from_slice(&edge);
    }

    let mut writer = LogWriter::create(&path, &metadata(), LogWriterOptions::default()).unwrap();
    let a = writer
        .add_channel("/vibration/housing", "m/s^2", 25_600.0)
        .unwrap();
    let d = writer.add_channel(log::TOPIC_DTE, "m", 25_600.0).unwrap();
    let e = writer
        .add_channel("/vibration/edge", "m/s^2", 25_600.0)
        .unwrap();
    // Uneven pieces, so that the buffering across calls is exercised.
    for piece in accel.chunks(3_333) {
        writer.write_samples(a, piece).unwrap();
    }
    writer.write_samples(d, &dte_m).unwrap();
    writer.write_samples(e, &edges).unwrap();
    let summary = writer.finish().unwrap();
    assert_eq!(summary.path, path);

    let reader = LogReader::open(&path).unwrap();
    assert_eq!(
        bits(&channel_samples(&reader, "/vibration/housing")),
        bits(&accel)
    );
    let expected_dte: Vec<f32> = dte_m.iter().map(|&x| x as f32).collect();
    assert_eq!(
        bits(&channel_samples(&reader, log::TOPIC_DTE)),
        bits(&expected_dte)
    );
    assert_eq!(
        bits(&channel_samples(&reader, "/vibration/edge")),
        bits(&edges)
    );

    // Channel list: topics sorted, units and rates as added, the schema of the interface.
    let topics: Vec<&str> = reader.channels().iter().map(|c| c.topic.as_str()).collect();
    assert_eq!(topics, ["/dte", "/vibration/edge", "/vibration/housing"]);
    for channel in reader.channels() {
        assert_eq!(channel.schema_name, "gearcm.VibrationBlock");
        assert_eq!(channel.sample_rate_hz, 25_600.0);
    }
    assert_eq!(reader.channels()[0].unit, "m");
    assert_eq!(reader.channels()[2].unit, "m/s^2");
    assert_eq!(files_in(&dir), ["run.mcap"]);
}

/// Block lengths of one channel of `n` samples written with `block_len`.
fn block_lens(dir: &Path, block_len: usize, n: usize) -> Vec<usize> {
    let path = dir.join(format!("b{block_len}-n{n}.mcap"));
    let options = LogWriterOptions::new(block_len, 0).unwrap();
    let mut writer = LogWriter::create(&path, &metadata(), options).unwrap();
    let channel = writer
        .add_channel("/vibration/a", "m/s^2", 10_000.0)
        .unwrap();
    let samples: Vec<f32> = (0..n).map(|i| i as f32).collect();
    writer.write_samples(channel, &samples).unwrap();
    writer.finish().unwrap();
    let reader = LogReader::open(&path).unwrap();
    let blocks = all_blocks(&reader);
    // The blocks tile the channel: each starts where the previous one ended.
    let mut next = 0;
    for block in &blocks {
        assert_eq!(block.first_sample_index, next);
        next += block.samples.len() as u64;
    }
    assert_eq!(next, n as u64);
    blocks.iter().map(|b| b.samples.len()).collect()
}

#[test]
fn block_lengths_stay_within_interface_limits() {
    let dir = test_dir("block_lengths");
    // The log contract: 1,024 to 8,192 samples a message, for every block including the last.
    for block_len in [1024, 3000, 4096, 7168, 7169, 8192] {
        for n in [
            1024, 1025, 4095, 4096, 5119, 5120, 8192, 8193, 16_383, 50_000, 100_017,
        ] {
            let lens = block_lens(&dir, block_len, n);
            assert!(
                lens.iter().all(|len| (1024..=8192).contains(len)),
                "block_len {block_len}, n {n}: {lens:?}"
            );
        }
    }
    // The documented rule, worked by hand: full blocks of 4,096 while at least 1,024 samples
    // follow; the rest forms the last block.
    // 50,000 = 11 · 4,096 + 4,944, and 4,944 >= 1,024: eleven full blocks and one of 4,944.
    let mut expected = vec![4096; 11];
    expected.push(4944);
    assert_eq!(block_lens(&dir, 4096, 50_000), expected);
    // 4,096 + 1,000: the 1,000 alone would be too short, so one block of 5,096.
    assert_eq!(block_lens(&dir, 4096, 5096), vec![5096]);
    // 8,192 + 1,000 = 9,192 > 8,192: split in two halves of 4,596.
    assert_eq!(block_lens(&dir, 8192, 9192), vec![4596, 4596]);
}

#[test]
fn too_few_samples_is_an_error_and_leaves_no_file() {
    let dir = test_dir("too_few");
    let path = dir.join("short.mcap");
    let mut writer = LogWriter::create(&path, &metadata(), LogWriterOptions::default()).unwrap();
    let channel = writer
        .add_channel("/vibration/a", "m/s^2", 10_000.0)
        .unwrap();
    // 1,023 samples: one fewer than the interface's minimum message.
    writer.write_samples(channel, &[0.25_f32; 1023]).unwrap();
    match writer.finish() {
        Err(McapError::TooFewSamples { samples, min, .. }) => {
            assert_eq!((samples, min), (1023, 1024));
        }
        other => panic!("expected TooFewSamples, got {other:?}"),
    }
    assert_eq!(files_in(&dir), Vec::<String>::new());
}

#[test]
fn log_time_is_time_of_first_sample() {
    let dir = test_dir("log_time");
    let path = dir.join("times.mcap");
    // A start time in Unix nanoseconds (2023-11-14T22:13:20Z).
    let start_ns = 1_700_000_000_000_000_000;
    let options = LogWriterOptions::new(4096, start_ns).unwrap();
    let mut writer = LogWriter::create(&path, &metadata(), options).unwrap();
    let fast = writer
        .add_channel("/vibration/a", "m/s^2", 25_600.0)
        .unwrap();
    let odd = writer
        .add_channel("/vibration/b", "m/s^2", 3_000.0)
        .unwrap();
    writer.write_samples(fast, &vec![1.0_f32; 40_960]).unwrap();
    writer.write_samples(odd, &vec![1.0_f32; 40_960]).unwrap();
    writer.finish().unwrap();

    let reader = LogReader::open(&path).unwrap();
    assert_eq!(reader.start_time_ns(), Some(start_ns));
    let blocks = all_blocks(&reader);
    let a = reader.channel_index("/vibration/a").unwrap();
    for block in &blocks {
        let expected = if block.channel == a {
            // 4,096 samples at 25,600 Hz last 0.16 s = 160,000,000 ns exactly, so block k
            // starts k · 160,000,000 ns after the start.
            start_ns + block.first_sample_index / 4096 * 160_000_000
        } else {
            // At 3,000 Hz, sample n is at n / 3,000 s = n · 10⁹ / 3,000 ns, not a whole number
            // of ns for most n: round half up by adding 1,500 before the integer division.
            start_ns + (block.first_sample_index * 1_000_000_000 + 1_500) / 3_000
        };
        assert_eq!(
            block.log_time_ns, expected,
            "block at {}",
            block.first_sample_index
        );
    }
    assert_eq!(blocks.len(), 20);
    // Cross-check of the rounding rule on one value worked by hand: sample 4,096 at 3,000 Hz is
    // at 1.365333... s, i.e. 1,365,333,333.3 ns, rounded to 1,365,333,333 ns.
    assert_eq!(log::sample_time_ns(4096, 3_000.0), 1_365_333_333);
}

#[test]
fn metadata_record_holds_the_interface_keys() {
    let dir = test_dir("metadata");
    let path = dir.join("meta.mcap");
    // Multi-line text with non-ASCII characters and the largest seed: stored and read verbatim.
    let gear = "name = \"pair 22/133 — Zahnräder\"\n[pair]\nmodule_mm = 5.0\n";
    let written = LogMetadata::new("root_crack", u64::MAX, gear)
        .with("scenario", "speed_rpm = 1500\n")
        .with("config_hash", "0123abcd");
    let options = LogWriterOptions::new(4096, 5).unwrap();
    let mut writer = LogWriter::create(&path, &written, options).unwrap();
    let channel = writer
        .add_channel("/vibration/a", "m/s^2", 20_000.0)
        .unwrap();
    writer.write_samples(channel, &[0.0_f32; 2048]).unwrap();
    writer
        .add_metadata(
            "gearcm_stats",
            BTreeMap::from([("dte_rms_m".into(), "1e-6".into())]),
        )
        .unwrap();
    assert!(matches!(
        writer.add_metadata("gearcm", BTreeMap::new()),
        Err(McapError::DuplicateMetadataRecord { .. })
    ));
    writer.finish().unwrap();

    let reader = LogReader::open(&path).unwrap();
    assert_eq!(reader.metadata(), Some(&written));
    // The log contract (README `gearcm simulate`): a record named `gearcm` with at least label, seed, gear, gearcm_version.
    let record = &reader.metadata_records()["gearcm"];
    assert_eq!(record["label"], "root_crack");
    assert_eq!(record["seed"], "18446744073709551615"); // u64::MAX = 2^64 - 1
    assert_eq!(record["gear"], gear);
    // The version from Cargo.toml, as Cargo passes it to this test.
    assert_eq!(record["gearcm_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(record["start_time_ns"], "5");
    assert_eq!(record["scenario"], "speed_rpm = 1500\n");
    assert_eq!(
        reader.metadata_records()["gearcm_stats"]["dte_rms_m"],
        "1e-6"
    );

    // A caller's key may not hide a required one.
    let clash = LogMetadata::new("x", 1, "").with("seed", "7");
    let other = dir.join("clash.mcap");
    assert!(matches!(
        LogWriter::create(&other, &clash, LogWriterOptions::default()),
        Err(McapError::ReservedMetadataKey { key, .. }) if key == "seed"
    ));
}

/// A small finished log of two channels, returned with its bytes.
fn small_log(dir: &Path) -> (PathBuf, Vec<u8>) {
    let path = dir.join("whole.mcap");
    let mut writer = LogWriter::create(&path, &metadata(), LogWriterOptions::default()).unwrap();
    let a = writer
        .add_channel("/vibration/a", "m/s^2", 20_000.0)
        .unwrap();
    let b = writer.add_channel(log::TOPIC_TACHO, "V", 20_000.0).unwrap();
    writer
        .write_samples(a, &random_finite_f32(3, 300_000))
        .unwrap();
    writer
        .write_samples(b, &random_finite_f32(4, 300_000))
        .unwrap();
    writer.finish().unwrap();
    let bytes = std::fs::read(&path).unwrap();
    (path, bytes)
}

/// Opens a log and reads every block; the first error other than a discontinuity.
fn read_error(path: &Path) -> Option<McapError> {
    let reader = match LogReader::open(path) {
        Ok(reader) => reader,
        Err(error) => return Some(error),
    };
    let blocks = match reader.blocks() {
        Ok(blocks) => blocks,
        Err(error) => return Some(error),
    };
    blocks
        .filter_map(Result::err)
        .find(|e| !e.is_discontinuity())
}

#[test]
fn truncated_file_is_an_error_naming_file_and_offset() {
    let dir = test_dir("truncated");
    let (_, bytes) = small_log(&dir);
    let len = bytes.len();
    // Cut points: empty, inside the magic, inside the header, in the middle of the data, one
    // byte before the end. Expected: `Truncated` with the offset where reading stopped, which
    // is the length of the cut file (every byte was read before the end was noticed).
    for cut in [0, 5, 20, len / 3, len / 2, len - 1] {
        let path = dir.join(format!("cut-{cut}.mcap"));
        std::fs::write(&path, &bytes[..cut]).unwrap();
        match read_error(&path) {
            Some(McapError::Truncated {
                path: p,
                offset,
                file_len,
            }) => {
                assert_eq!(p, path);
                assert_eq!(offset, cut as u64, "cut at {cut}");
                assert_eq!(file_len, cut as u64);
            }
            other => panic!("cut at {cut} of {len}: expected Truncated, got {other:?}"),
        }
        let message = read_error(&path).unwrap().to_string();
        assert!(message.contains(&path.display().to_string()), "{message}");
    }
}

#[test]
fn corrupt_chunk_is_an_error_and_yields_no_garbage() {
    let dir = test_dir("corrupt");
    let (path, bytes) = small_log(&dir);
    let intact = LogReader::open(&path).unwrap();
    let intact_blocks = all_blocks(&intact);
    // Flip one byte at several places inside the data section (the summary, at the end, stays
    // intact, so `open` succeeds and the damage shows while streaming).
    for at in [bytes.len() / 4, bytes.len() / 2, bytes.len() * 3 / 4] {
        let mut damaged = bytes.clone();
        damaged[at] ^= 0x5A;
        let damaged_path = dir.join(format!("flip-{at}.mcap"));
        std::fs::write(&damaged_path, &damaged).unwrap();
        let reader = LogReader::open(&damaged_path).unwrap();
        let mut good = Vec::new();
        let mut error = None;
        for item in reader.blocks().unwrap() {
            match item {
                Ok(block) => good.push(block),
                Err(e) => {
                    error = Some(e);
                    break;
                }
            }
        }
        match error {
            Some(McapError::Corrupt {
                path: p, offset, ..
            }) => {
                assert_eq!(p, damaged_path);
                // The fault is found in the chunk holding byte `at`, so no later than the end
                // of the file and not before the byte itself.
                assert!(offset as usize > at && offset as usize <= damaged.len());
            }
            other => panic!("flip at {at}: expected Corrupt, got {other:?}"),
        }
        // Every block yielded before the error is one of the intact file's (chunk CRCs are
        // checked before a chunk's messages are used).
        assert_eq!(good[..], intact_blocks[..good.len()], "flip at {at}");
    }
}

/// Writes a log with gearcm's schema directly through the mcap crate, with blocks of 1,024
/// samples starting at the given indices on one channel `/vibration/a`.
fn handmade_log(path: &Path, starts: &[u64], channel_metadata: bool) {
    let file = std::fs::File::create(path).unwrap();
    let mut writer = mcap::WriteOptions::new()
        .compression(Some(mcap::Compression::Lz4))
        .create(std::io::BufWriter::new(file))
        .unwrap();
    let schema_id = writer
        .add_schema("gearcm.VibrationBlock", "protobuf", &schema::schema_data())
        .unwrap();
    let mut meta = BTreeMap::new();
    if channel_metadata {
        meta.insert("unit".to_string(), "m/s^2".to_string());
        meta.insert("sample_rate_hz".to_string(), "1024".to_string());
    }
    let channel = writer
        .add_channel(schema_id, "/vibration/a", "protobuf", &meta)
        .unwrap();
    for (sequence, &first) in starts.iter().enumerate() {
        let block = VibrationBlock {
            first_sample_index: first,
            sample_rate_hz: 1024.0,
            unit: "m/s^2".to_string(),
            samples: vec![first as f32; 1024],
        };
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: sequence as u32,
            log_time: first * 1_000_000_000 / 1024,
            publish_time: 0,
        };
        writer
            .write_to_known_channel(&header, &block.encode_to_vec())
            .unwrap();
    }
    writer.finish().unwrap();
}

#[test]
fn gap_is_reported_and_reading_goes_on() {
    let dir = test_dir("gap");
    let path = dir.join("gap.mcap");
    // Blocks of 1,024 at 0, 1,024, then 4,096 (2,048 samples missing), then 5,120.
    handmade_log(&path, &[0, 1024, 4096, 5120], true);
    let reader = LogReader::open(&path).unwrap();
    let items: Vec<_> = reader.blocks().unwrap().collect();
    assert_eq!(items.len(), 5, "four blocks and one gap: {items:?}");
    let firsts: Vec<u64> = items
        .iter()
        .filter_map(|item| item.as_ref().ok().map(|b| b.first_sample_index))
        .collect();
    assert_eq!(firsts, [0, 1024, 4096, 5120]);
    match &items[2] {
        Err(McapError::Gap {
            path: p,
            topic,
            expected_index,
            found_index,
        }) => {
            assert_eq!(p, &path);
            assert_eq!(topic, "/vibration/a");
            // The block after 1,024 should start at 1,024 + 1,024 = 2,048.
            assert_eq!((*expected_index, *found_index), (2048, 4096));
            let message = items[2].as_ref().unwrap_err().to_string();
            assert!(message.contains("2048 samples missing"), "{message}");
        }
        other => panic!("expected a gap before the block at 4096, got {other:?}"),
    }

    // A channel whose first block is not at sample 0 lost its beginning; a block that starts
    // inside the previous one is an overlap.
    let late = dir.join("late.mcap");
    handmade_log(&late, &[2048, 3072, 3584], true);
    let reader = LogReader::open(&late).unwrap();
    let errors: Vec<McapError> = reader.blocks().unwrap().filter_map(Result::err).collect();
    assert!(matches!(
        errors[0],
        McapError::Gap {
            expected_index: 0,
            found_index: 2048,
            ..
        }
    ));
    assert!(matches!(
        errors[1],
        McapError::Overlap {
            expected_index: 4096,
            found_index: 3584,
            ..
        }
    ));
    assert_eq!(errors.len(), 2);
}

#[test]
fn file_without_gearcm_channel_names_the_topics_found() {
    let dir = test_dir("foreign");
    let path = dir.join("foreign.mcap");
    let file = std::fs::File::create(&path).unwrap();
    let mut writer = mcap::Writer::new(std::io::BufWriter::new(file)).unwrap();
    let schema_id = writer.add_schema("foo.Imu", "jsonschema", b"{}").unwrap();
    let imu = writer
        .add_channel(schema_id, "/imu", "json", &BTreeMap::new())
        .unwrap();
    writer
        .add_channel(0, "/log", "json", &BTreeMap::new())
        .unwrap();
    let header = mcap::records::MessageHeader {
        channel_id: imu,
        sequence: 0,
        log_time: 0,
        publish_time: 0,
    };
    writer.write_to_known_channel(&header, b"{}").unwrap();
    writer.finish().unwrap();
    drop(writer);

    match LogReader::open(&path) {
        Err(error @ McapError::NoVibrationChannel { .. }) => {
            let McapError::NoVibrationChannel { topics, .. } = &error else {
                unreachable!()
            };
            assert_eq!(topics, &["/imu (foo.Imu)", "/log (no schema)"]);
            let message = error.to_string();
            assert!(
                message.contains("/imu") && message.contains("foreign.mcap"),
                "{message}"
            );
        }
        other => panic!("expected NoVibrationChannel, got {other:?}"),
    }

    // Not an MCAP file at all: a structured error at byte 8 (the magic), not a panic.
    let csv = dir.join("log.csv");
    std::fs::write(&csv, "t,accel\n0,1.0\n0.1,2.0\n").unwrap();
    assert!(matches!(
        LogReader::open(&csv),
        Err(McapError::Corrupt {
            offset: 8,
            source: mcap::McapError::BadMagic,
            ..
        })
    ));
}

#[test]
fn file_without_summary_is_scanned() {
    let dir = test_dir("no_summary");
    let path = dir.join("nosummary.mcap");
    let file = std::fs::File::create(&path).unwrap();
    let mut writer = mcap::WriteOptions::new()
        .compression(Some(mcap::Compression::Lz4))
        .emit_summary_records(false)
        .emit_summary_offsets(false)
        .emit_statistics(false)
        .emit_chunk_indexes(false)
        .emit_metadata_indexes(false)
        .create(std::io::BufWriter::new(file))
        .unwrap();
    let schema_id = writer
        .add_schema("gearcm.VibrationBlock", "protobuf", &schema::schema_data())
        .unwrap();
    let meta = BTreeMap::from([
        ("unit".to_string(), "V".to_string()),
        ("sample_rate_hz".to_string(), "2048".to_string()),
    ]);
    let channel = writer
        .add_channel(schema_id, "/tacho", "protobuf", &meta)
        .unwrap();
    writer
        .write_metadata(&mcap::records::Metadata {
            name: "gearcm".into(),
            metadata: BTreeMap::from([
                ("label".into(), "healthy".into()),
                ("seed".into(), "9".into()),
                ("gear".into(), "g".into()),
                ("gearcm_version".into(), "0.0.0".into()),
            ]),
        })
        .unwrap();
    for k in 0..3_u64 {
        let block = VibrationBlock {
            first_sample_index: k * 2048,
            sample_rate_hz: 2048.0,
            unit: "V".into(),
            samples: vec![k as f32; 2048],
        };
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: k as u32,
            log_time: k * 1_000_000_000,
            publish_time: 0,
        };
        writer
            .write_to_known_channel(&header, &block.encode_to_vec())
            .unwrap();
    }
    writer.finish().unwrap();
    drop(writer);

    let reader = LogReader::open(&path).unwrap();
    // Three messages written above; the scan counts them, the metadata is found in the data.
    assert_eq!(reader.channels()[0].message_count, Some(3));
    assert_eq!(reader.channels()[0].unit, "V");
    assert_eq!(reader.metadata().unwrap().seed, 9);
    assert_eq!(channel_samples(&reader, "/tacho").len(), 3 * 2048);
}

#[test]
fn dropped_writer_leaves_no_file() {
    let dir = test_dir("dropped");
    let path = dir.join("run.mcap");
    std::fs::write(&path, b"old contents").unwrap();
    {
        let mut writer =
            LogWriter::create(&path, &metadata(), LogWriterOptions::default()).unwrap();
        let channel = writer
            .add_channel("/vibration/a", "m/s^2", 1_000.0)
            .unwrap();
        writer
            .write_samples(channel, &vec![1.0_f32; 100_000])
            .unwrap();
        assert!(writer.temp_path().exists());
        assert_eq!(writer.temp_path().parent(), path.parent());
        // Dropped here without finish, as on an error or a panic upstream.
    }
    // The earlier file under the final name is untouched, and the temporary file is gone.
    assert_eq!(std::fs::read(&path).unwrap(), b"old contents");
    assert_eq!(files_in(&dir), ["run.mcap"]);
}

#[test]
fn writer_memory_stays_bounded_and_data_reaches_the_disk() {
    let dir = test_dir("bounded");
    let path = dir.join("long.mcap");
    let block_len = 4096;
    let options = LogWriterOptions::new(block_len, 0).unwrap();
    let mut writer = LogWriter::create(&path, &metadata(), options).unwrap();
    let a = writer
        .add_channel("/vibration/a", "m/s^2", 50_000.0)
        .unwrap();
    let b = writer
        .add_channel("/vibration/b", "m/s^2", 50_000.0)
        .unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let piece: Vec<f32> = (0..100_000).map(|_| rng.random::<f32>()).collect();
    // Bound from the writer's design: at most block_len + 1,024 samples held per channel.
    let bound = 2 * (block_len + 1024);
    let mut written = 0_usize;
    for round in 0..40 {
        // Pieces of 1, 777 and 100,000 samples.
        for len in [1, 777, 100_000] {
            writer.write_samples(a, &piece[..len]).unwrap();
            writer.write_samples(b, &piece[..len]).unwrap();
            written += 2 * len;
            assert!(writer.buffered_samples() <= bound, "round {round}");
        }
    }
    // 8,062,240 samples = 32 MB of f32 so far. Uniform random f32 mantissas do not compress
    // (lz4 gains little), so if the log streams to disk the temporary file already holds most
    // of them: at least half, allowing for the open chunk (1 MiB) and the write buffer.
    let on_disk = std::fs::metadata(writer.temp_path()).unwrap().len() as usize;
    assert!(
        on_disk > written * 4 / 2,
        "{on_disk} bytes on disk after {written} samples"
    );
    writer.finish().unwrap();
}

#[test]
fn writer_refuses_bad_input() {
    let dir = test_dir("bad_input");
    let path = dir.join("bad.mcap");
    let mut writer = LogWriter::create(&path, &metadata(), LogWriterOptions::default()).unwrap();
    assert!(matches!(
        writer.add_channel("vibration/a", "m/s^2", 1.0),
        Err(McapError::BadTopic { .. })
    ));
    assert!(matches!(
        writer.add_channel("/vibration/a b", "m/s^2", 1.0),
        Err(McapError::BadTopic { .. })
    ));
    assert!(matches!(
        writer.add_channel("/vibration/a", " ", 1.0),
        Err(McapError::EmptyUnit { .. })
    ));
    for rate in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            writer.add_channel("/vibration/a", "m/s^2", rate),
            Err(McapError::BadSampleRate { .. })
        ));
    }
    let channel = writer.add_channel("/vibration/a", "m/s^2", 1.0).unwrap();
    assert!(matches!(
        writer.add_channel("/vibration/a", "m/s^2", 1.0),
        Err(McapError::DuplicateTopic { .. })
    ));
    // 1e39 exceeds f32::MAX (3.4e38): rounding gives infinity, which is refused like NaN.
    match writer.write_samples(channel, &[1.0_f64, 2.0, 1e39]) {
        Err(McapError::NonFiniteSample { index, value, .. }) => {
            assert_eq!((index, value), (2, 1e39));
        }
        other => panic!("expected NonFiniteSample, got {other:?}"),
    }
    assert!(writer.write_samples(channel, &[f32::NAN]).is_err());
    // Nothing of a refused call was kept.
    assert_eq!(writer.buffered_samples(), 0);
    for block_len in [0, 1023, 8193] {
        assert!(matches!(
            LogWriterOptions::new(block_len, 0),
            Err(McapError::BlockLen {
                min: 1024,
                max: 8192,
                ..
            })
        ));
    }
}

/// Parsed field of `gearcm.proto`: (label, type, name, number).
type ProtoField = (String, String, String, i32);

/// A small parser for the subset of protobuf text that `gearcm.proto` uses: `syntax`,
/// `package`, one `message` of scalar fields with optional `repeated`. Returns (syntax,
/// package, message name, fields). It fails loudly on anything else, such as field options.
fn parse_proto(text: &str) -> (String, String, String, Vec<ProtoField>) {
    let code: String = text
        .lines()
        .map(|line| line.split("//").next().unwrap().trim())
        .collect::<Vec<_>>()
        .join(" ");
    let mut syntax = String::new();
    let mut package = String::new();
    let mut message = String::new();
    let mut fields = Vec::new();
    let mut rest = code.as_str();
    while let Some(end) = rest.find(['{', ';', '}']) {
        let statement = rest[..end].trim();
        let delimiter = &rest[end..end + 1];
        rest = &rest[end + 1..];
        let words: Vec<&str> = statement.split_whitespace().collect();
        match (delimiter, words.as_slice()) {
            (";", ["syntax", "=", value]) => syntax = value.trim_matches('"').to_string(),
            (";", ["package", value]) => package = value.to_string(),
            ("{", ["message", name]) => message = name.to_string(),
            (";", ["repeated", ty, name, "=", number]) => fields.push((
                "repeated".to_string(),
                ty.to_string(),
                name.to_string(),
                number.parse().unwrap(),
            )),
            (";", [ty, name, "=", number]) => fields.push((
                "optional".to_string(),
                ty.to_string(),
                name.to_string(),
                number.parse().unwrap(),
            )),
            ("}", []) => {}
            _ => panic!("unexpected statement in gearcm.proto: {statement:?}{delimiter}"),
        }
    }
    (syntax, package, message, fields)
}

#[test]
fn proto_text_matches_descriptor() {
    use prost_types::field_descriptor_proto::{Label, Type};
    let (syntax, package, message, fields) = parse_proto(PROTO_TEXT);
    let set = schema::file_descriptor_set();
    assert_eq!(set.file.len(), 1);
    let file = &set.file[0];
    assert_eq!(file.name(), "gearcm.proto");
    assert_eq!(file.syntax(), syntax);
    assert_eq!(file.package(), package);
    assert_eq!(file.message_type.len(), 1);
    let descriptor = &file.message_type[0];
    // The log contract's schema name is package.message.
    assert_eq!(format!("{package}.{message}"), "gearcm.VibrationBlock");
    assert_eq!(descriptor.name(), message);
    assert_eq!(descriptor.field.len(), fields.len());
    for (field, (label, ty, name, number)) in descriptor.field.iter().zip(&fields) {
        assert_eq!(field.name(), name);
        assert_eq!(field.number(), *number);
        let expected_type = match ty.as_str() {
            "uint64" => Type::Uint64,
            "double" => Type::Double,
            "string" => Type::String,
            "float" => Type::Float,
            other => panic!("type {other} not expected in gearcm.proto"),
        };
        assert_eq!(field.r#type(), expected_type, "{name}");
        let expected_label = if label == "repeated" {
            Label::Repeated
        } else {
            Label::Optional
        };
        assert_eq!(field.label(), expected_label, "{name}");
        // No explicit options: in proto3 a repeated float is packed by default.
        assert!(field.options.is_none());
    }
    // The log contract's minimum fields, as the text declares them.
    let declared: Vec<(&str, &str)> = fields
        .iter()
        .map(|(l, t, n, _)| {
            (
                n.as_str(),
                if l == "repeated" {
                    "repeated float"
                } else {
                    t.as_str()
                },
            )
        })
        .collect();
    assert_eq!(
        declared,
        [
            ("first_sample_index", "uint64"),
            ("sample_rate_hz", "double"),
            ("unit", "string"),
            ("samples", "repeated float"),
        ]
    );
    assert!(schema::is_compatible_schema(&schema::schema_data()));
}

#[test]
fn message_encoding_is_packed_protobuf() {
    // Hand-encoded from the protobuf encoding specification: key = (field << 3) | wire type.
    // 08 01: field 1 varint, 1. 11 + 8 bytes: field 2 fixed64, 1.0 = 0x3FF0000000000000 (LE).
    // 1A 01 6D: field 3 length-delimited, "m". 22 08 + 8 bytes: field 4 length-delimited
    // (packed), floats 1.0 = 0x3F800000 and -2.0 = 0xC0000000 (LE).
    let expected: Vec<u8> = vec![
        0x08, 0x01, // first_sample_index = 1
        0x11, 0, 0, 0, 0, 0, 0, 0xF0, 0x3F, // sample_rate_hz = 1.0
        0x1A, 0x01, 0x6D, // unit = "m"
        0x22, 0x08, 0, 0, 0x80, 0x3F, 0, 0, 0, 0xC0, // samples = [1.0, -2.0], packed
    ];
    let block = VibrationBlock {
        first_sample_index: 1,
        sample_rate_hz: 1.0,
        unit: "m".into(),
        samples: vec![1.0, -2.0],
    };
    assert_eq!(block.encode_to_vec(), expected);
}

#[test]
fn written_messages_are_prost_encodings_of_the_samples() {
    // Reference: prost's `Message::encode`, an implementation of the protobuf encoding
    // independent of the writer's (which encodes the samples straight into its buffer). Every
    // message in the file must be byte for byte prost's encoding of the block it decodes to,
    // and the blocks of a channel must hold, in order and bit for bit, the samples written
    // (f64 rounded to nearest f32 by `as`), without those of the calls refused.
    let dir = test_dir("prost_bytes");
    let path = dir.join("run.mcap");
    // 8,192 samples a message: up to 9,215 left at the end, so a final split occurs; the
    // writer's buffer holds 2 (8,192 + 1,024) = 18,432 samples, so 25,000 exceeds it.
    let block_len = 8192;
    let options = LogWriterOptions::new(block_len, 0).unwrap();
    let mut writer = LogWriter::create(&path, &metadata(), options).unwrap();
    let long_unit = format!("m/s^2{}", "_".repeat(150)); // a two-byte length varint
    let a = writer
        .add_channel("/vibration/a", "m/s^2", 25_600.0)
        .unwrap();
    let b = writer.add_channel("/dte", &long_unit, 1_000.5).unwrap();
    // 65,868 = 1,024 + 7 * 8,192 + 7,500: 8,524 samples left at the end (two messages of 4,262);
    // 30,000 leaves 5,424 (one message).
    let samples_a = random_finite_f32(21, 65_868);
    let mut rng = ChaCha8Rng::seed_from_u64(22);
    let samples_b: Vec<f64> = (0..30_000).map(|_| rng.random_range(-1e-4..1e-4)).collect();
    let pieces = [1, 777, 4096, 10_240, 25_000, 5000, 18_431];
    let (mut at_a, mut at_b) = (0, 0);
    for round in 0.. {
        let len = pieces[round % pieces.len()];
        if at_a == samples_a.len() && at_b == samples_b.len() {
            break;
        }
        let end_a = (at_a + len).min(samples_a.len());
        writer.write_samples(a, &samples_a[at_a..end_a]).unwrap();
        at_a = end_a;
        if round == 3 {
            // Refused calls, one larger than the buffer and one within it: the index is the
            // bad sample's in its channel, and nothing of either call is kept.
            let held = writer.buffered_samples();
            for (len, bad_at) in [(25_000, 24_321), (100, 7)] {
                let mut bad = samples_b[..len].to_vec();
                bad[bad_at] = f64::NAN;
                match writer.write_samples(b, &bad) {
                    Err(McapError::NonFiniteSample { index, .. }) => {
                        assert_eq!(index, (at_b + bad_at) as u64);
                    }
                    other => panic!("expected NonFiniteSample, got {other:?}"),
                }
                assert_eq!(writer.buffered_samples(), held);
            }
        }
        let end_b = (at_b + len).min(samples_b.len());
        writer.write_samples(b, &samples_b[at_b..end_b]).unwrap();
        at_b = end_b;
    }
    writer.finish().unwrap();

    let bytes = std::fs::read(&path).unwrap();
    let mut read: BTreeMap<String, (Vec<f32>, Vec<usize>)> = BTreeMap::new();
    for message in mcap::MessageStream::new(&bytes).unwrap() {
        let message = message.unwrap();
        let block = VibrationBlock::decode(&message.data[..]).unwrap();
        assert_eq!(block.encode_to_vec(), message.data.as_ref());
        let (samples, lens) = read.entry(message.channel.topic.clone()).or_default();
        assert_eq!(block.first_sample_index, samples.len() as u64);
        lens.push(block.samples.len());
        samples.extend(block.samples);
    }
    let expected_b: Vec<f32> = samples_b.iter().map(|&v| v as f32).collect();
    assert_eq!(bits(&read["/vibration/a"].0), bits(&samples_a));
    assert_eq!(bits(&read["/dte"].0), bits(&expected_b));
    // Message lengths from the rules of `LogWriter`: full messages, then the remainder
    // (8,524 is over 8,192, so it is halved).
    assert_eq!(
        read["/vibration/a"].1,
        [[8192; 7].as_slice(), &[4262, 4262]].concat()
    );
    assert_eq!(read["/dte"].1, [[8192; 3].as_slice(), &[5424]].concat());
}

#[test]
fn python_reader_reads_gearcm_log() {
    let Some(python) = crate::support::reference_python("python_reader_reads_gearcm_log") else {
        return;
    };
    let dir = test_dir("python");
    let path = dir.join("sim.mcap");
    let start_ns = 1_700_000_000_123_456_789;
    let fs = 25_600.0;
    let n = 60_000;
    let options = LogWriterOptions::new(4096, start_ns).unwrap();
    let written = LogMetadata::new("spall", 1234, "name = \"pair\"\n").with("scenario", "s");
    let mut writer = LogWriter::create(&path, &written, options).unwrap();
    let channels = [
        ("/vibration/housing", "m/s^2", random_finite_f32(10, n)),
        ("/vibration/bearing", "m/s^2", random_finite_f32(11, n)),
        (log::TOPIC_TACHO, "V", random_finite_f32(12, n)),
        (log::TOPIC_DTE, "m", random_finite_f32(13, n)),
        (log::TOPIC_MESH_FORCE, "N", random_finite_f32(14, n)),
    ];
    for (topic, unit, samples) in &channels {
        let handle = writer.add_channel(topic, unit, fs).unwrap();
        writer.write_samples(handle, samples).unwrap();
    }
    writer.finish().unwrap();

    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/python/read_mcap.py");
    let proto = concat!(env!("CARGO_MANIFEST_DIR"), "/src/io/gearcm.proto");
    let output = Command::new(&python)
        .arg(script)
        .arg(&path)
        .arg("--samples")
        .arg("--proto")
        .arg(proto)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {python}: {e}"));
    assert!(
        output.status.success(),
        "read_mcap.py failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let seen: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();

    // The log contract: lz4 (or zstd) chunks with a summary section; CRCs checked by the reader.
    assert_eq!(seen["chunk_compressions"], serde_json::json!(["lz4"]));
    assert_eq!(seen["summary_crc"]["present"], true);
    assert_eq!(seen["summary_crc"]["matches"], true);
    assert!(seen["records_streamed"].as_u64().unwrap() > 0);
    // protoc (from grpcio-tools) compiles src/io/gearcm.proto to the very descriptor set the
    // log carries as its schema data, which gearcm builds by hand.
    assert_eq!(seen["proto"]["schemas"], 1);
    assert_eq!(seen["proto"]["equal"], true);
    assert_eq!(seen["proto"]["bytes_equal"], true);
    let meta = &seen["metadata"]["gearcm"];
    assert_eq!(meta["label"], "spall");
    assert_eq!(meta["seed"], "1234");
    assert_eq!(meta["gear"], "name = \"pair\"\n");
    assert_eq!(meta["gearcm_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(meta["scenario"], "s");

    let topics = seen["topics"].as_object().unwrap();
    assert_eq!(topics.len(), channels.len());
    for (topic, unit, samples) in &channels {
        let t = &topics[*topic];
        assert_eq!(t["schema_name"], "gearcm.VibrationBlock", "{topic}");
        assert_eq!(t["schema_encoding"], "protobuf");
        assert_eq!(t["message_encoding"], "protobuf");
        assert_eq!(t["type_name"], "gearcm.VibrationBlock");
        assert_eq!(t["units"], serde_json::json!([unit]));
        assert_eq!(t["sample_rates_hz"], serde_json::json!([fs]));
        assert_eq!(t["channel_metadata"]["unit"], *unit);
        assert_eq!(t["samples"].as_u64().unwrap(), n as u64);
        assert_eq!(
            t["reserialized_equal"], true,
            "{topic}: not canonical packed protobuf"
        );
        let lens: Vec<u64> = serde_json::from_value(t["block_lens"].clone()).unwrap();
        let firsts: Vec<u64> = serde_json::from_value(t["first_sample_indices"].clone()).unwrap();
        let times: Vec<u64> = serde_json::from_value(t["log_times_ns"].clone()).unwrap();
        let mut next = 0;
        for ((len, first), time) in lens.iter().zip(&firsts).zip(&times) {
            assert!((1024..=8192).contains(len), "{topic}: block of {len}");
            assert_eq!(*first, next);
            next += len;
            // 4,096 samples at 25,600 Hz = 0.16 s: sample n is at n · 10⁹ / 25,600 ns, a
            // whole number of ns (n · 390,625 / 10) for n a multiple of 4,096.
            assert_eq!(*time, start_ns + first * 1_000_000_000 / 25_600, "{topic}");
        }
        let python_bits: Vec<u32> = serde_json::from_value(t["samples_f32_bits"].clone()).unwrap();
        assert_eq!(python_bits, bits(samples), "{topic}: samples differ");
    }
}

#[test]
fn atomic_file_commits_or_leaves_nothing() {
    let dir = test_dir("atomic");
    let path = dir.join("out.json");

    // Committed: the bytes appear under the final name, the temporary file is gone.
    let mut file = AtomicFile::create(&path).unwrap();
    file.write_all(b"{\"rows\": 1}").unwrap();
    let temp = file.temp_path().to_path_buf();
    assert_eq!(
        temp.parent(),
        path.parent(),
        "temporary file in the same folder"
    );
    assert!(temp.exists() && !path.exists());
    assert_eq!(file.commit().unwrap(), path);
    assert_eq!(std::fs::read(&path).unwrap(), b"{\"rows\": 1}");
    assert!(!temp.exists());

    // Dropped: the old file stays as it was.
    let mut file = AtomicFile::create(&path).unwrap();
    file.write_all(b"half").unwrap();
    drop(file);
    assert_eq!(std::fs::read(&path).unwrap(), b"{\"rows\": 1}");
    assert_eq!(files_in(&dir), ["out.json"]);

    // write_with: an error inside removes the temporary file and keeps the old file.
    #[derive(Debug)]
    enum TestError {
        Atomic,
        Inside,
    }
    impl From<AtomicError> for TestError {
        fn from(_: AtomicError) -> Self {
            TestError::Atomic
        }
    }
    let result: Result<(), TestError> = atomic::write_with(&path, |f| {
        f.write_all(b"partial").unwrap();
        Err(TestError::Inside)
    });
    assert!(matches!(result, Err(TestError::Inside)));
    assert_eq!(std::fs::read(&path).unwrap(), b"{\"rows\": 1}");
    assert_eq!(files_in(&dir), ["out.json"]);

    atomic::write_bytes(&path, b"new").unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), b"new");

    // A folder that does not exist: an error naming the path, no panic.
    let missing = dir.join("no-such-folder").join("x.csv");
    let error = AtomicFile::create(&missing).unwrap_err();
    assert!(matches!(error, AtomicError::Create { .. }));
    assert!(error.to_string().contains("no-such-folder"));
    assert_eq!(files_in(&dir), ["out.json"]);
}

/// Peak resident memory of this process so far, in bytes (`VmHWM` of `/proc/self/status`).
fn peak_rss_bytes() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    let line = status.lines().find(|l| l.starts_with("VmHWM:")).unwrap();
    let kib: u64 = line.split_whitespace().nth(1).unwrap().parse().unwrap();
    kib * 1024
}

/// Opt-in, because it writes and reads a 1.08 GB file (12 s here): set
/// `GEARCM_BIG_TEST=1` and run it alone, so that the peak memory is this test's:
/// `GEARCM_BIG_TEST=1 cargo test --test integration mcap_io::one_gigabyte -- --nocapture`.
/// Linux only (it reads `/proc/self/status`).
#[test]
fn one_gigabyte_log_streams_in_bounded_memory() {
    if std::env::var_os("GEARCM_BIG_TEST").is_none() {
        eprintln!("skipping one_gigabyte_log_streams_in_bounded_memory: set GEARCM_BIG_TEST=1");
        return;
    }
    let dir = test_dir("one_gigabyte");
    let path = dir.join("big.mcap");
    // 4 channels of 2^26 samples: 268,435,456 f32 = 1,073,741,824 bytes of samples, random so
    // that lz4 cannot shrink them and the file is as large.
    let channels = 4;
    let per_channel = 1_usize << 26;
    let piece = 1 << 16;
    let mut writer = LogWriter::create(&path, &metadata(), LogWriterOptions::default()).unwrap();
    let handles: Vec<_> = (0..channels)
        .map(|c| {
            writer
                .add_channel(&format!("/vibration/s{c}"), "m/s^2", 51_200.0)
                .unwrap()
        })
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let mut buffer = vec![0.0_f32; piece];
    // Order-independent fingerprint of everything written: wrapping sum of the f32 bit patterns.
    let mut written_sum = 0_u64;
    for _ in 0..per_channel / piece {
        for &handle in &handles {
            for value in buffer.iter_mut() {
                *value = rng.random::<f32>();
                written_sum = written_sum.wrapping_add(u64::from(value.to_bits()));
            }
            writer.write_samples(handle, &buffer).unwrap();
        }
    }
    writer.finish().unwrap();
    let file_bytes = std::fs::metadata(&path).unwrap().len();
    let after_write = peak_rss_bytes();

    let reader = LogReader::open(&path).unwrap();
    let mut read_samples = 0_u64;
    let mut read_sum = 0_u64;
    for block in reader.blocks().unwrap() {
        let block = block.unwrap();
        read_samples += block.samples.len() as u64;
        for value in &block.samples {
            read_sum = read_sum.wrapping_add(u64::from(value.to_bits()));
        }
    }
    let after_read = peak_rss_bytes();
    std::fs::remove_file(&path).unwrap();
    eprintln!(
        "file {file_bytes} bytes; peak RSS after writing {after_write} bytes, after reading {after_read} bytes"
    );
    assert!(file_bytes > 1_000_000_000);
    assert_eq!(read_samples, (channels * per_channel) as u64);
    assert_eq!(read_sum, written_sum);
    // Bound: the writer holds 4 buffers of 2 · (4,096 + 1,024) samples, the mcap crate's chunk state and
    // 256 KiB of write buffer; the reader one decompressed chunk (~1 MiB) and one message; the
    // test binary itself starts at about 10 MB. 128 MiB leaves room for the allocator and is an
    // eighth of the file: a reader or writer that kept the log in memory would exceed it.
    assert!(
        after_read < 128 * 1024 * 1024,
        "peak RSS {after_read} bytes"
    );
}
