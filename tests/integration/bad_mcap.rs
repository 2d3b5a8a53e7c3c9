//! MCAP files as other tools write them and as disks damage them (issue 15): zstd chunks are
//! read, an unknown chunk compression is called unsupported (not corrupt), a zeroed chunk in a
//! full-length file is named for what it is (not "truncated"), and the 416 files of the MCAP
//! conformance suite are read or refused cleanly, alone and in one batch with a real log.
//!
//! The conformance files are the MCAP project's (github.com/foxglove/mcap,
//! `tests/conformance/data`, see the folder's README): every valid layout of the format, none
//! with a `gearcm.VibrationBlock` channel, so the one clean outcome for each is "no
//! `gearcm.VibrationBlock` channel" (the reader walked the whole layout and found no channel of
//! gearcm's). The folder comes from `GEARCM_MCAP_CONFORMANCE_DIR` (`.ci/run` sets it to
//! `../shared/datasets/mcap-conformance` beside the clone); unset outside CI the test is skipped,
//! in CI unset or empty is a failure:
//! `GEARCM_MCAP_CONFORMANCE_DIR=/path/to/mcap-conformance cargo test --test integration bad_mcap::`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use gearcm::io::mcap::schema;
use gearcm::io::mcap::{LogReader, McapError, VibrationBlock};
use prost::Message as _;

use crate::support::json;

fn test_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("bad_mcap-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Samples per block and blocks of the handmade logs; rate (Hz).
const BLOCK: usize = 1024;
const BLOCKS: u64 = 8;
const FS_HZ: f64 = 1024.0;

/// A log with gearcm's schema written by the mcap crate itself (not by gearcm's writer) with
/// chunk `compression`: one channel `/vibration/a` of `BLOCKS` blocks, block `k` holding the
/// value `k` in every sample.
fn crate_written_log(path: &Path, compression: Option<mcap::Compression>) {
    let file = std::fs::File::create(path).unwrap();
    let mut writer = mcap::WriteOptions::new()
        .compression(compression)
        .chunk_size(Some(4096))
        .create(std::io::BufWriter::new(file))
        .unwrap();
    let schema_id = writer
        .add_schema("gearcm.VibrationBlock", "protobuf", &schema::schema_data())
        .unwrap();
    let meta = BTreeMap::from([
        ("unit".to_string(), "m/s^2".to_string()),
        ("sample_rate_hz".to_string(), FS_HZ.to_string()),
    ]);
    let channel = writer
        .add_channel(schema_id, "/vibration/a", "protobuf", &meta)
        .unwrap();
    for k in 0..BLOCKS {
        let block = VibrationBlock {
            first_sample_index: k * BLOCK as u64,
            sample_rate_hz: FS_HZ,
            unit: "m/s^2".to_string(),
            samples: vec![k as f32; BLOCK],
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
}

/// Every sample of a log, or the first error that is not a discontinuity.
fn read_all(path: &Path) -> Result<Vec<f32>, McapError> {
    let reader = LogReader::open(path)?;
    let mut samples = Vec::new();
    for block in reader.blocks()? {
        samples.extend(block?.samples);
    }
    Ok(samples)
}

#[test]
fn zstd_compressed_log_is_read() {
    // Before: `gearcm features z.mcap --out f.parquet` on a log with zstd chunks (the official
    // Python writer's default) said "corrupt ... Unsupported compression format `zstd`".
    let dir = test_dir("zstd");
    let path = dir.join("z.mcap");
    crate_written_log(&path, Some(mcap::Compression::Zstd));
    // The samples written: block k holds k.
    let want: Vec<f32> = (0..BLOCKS)
        .flat_map(|k| std::iter::repeat_n(k as f32, BLOCK))
        .collect();
    assert_eq!(read_all(&path).unwrap(), want);
    let out = Command::new(env!("CARGO_BIN_EXE_gearcm"))
        .current_dir(&dir)
        .args(["features", "z.mcap", "--out", "f.csv", "--json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // 8 s at 1,024 Hz in windows of 1 s: 8 rows.
    assert_eq!(json(&out)["rows"], 8);

    // The official Python writer's default (zstd chunks): the fuzz seed written by
    // `tests/fuzz/make_corpus.py` holds 3 blocks of 1,024 samples on `/tacho` and
    // `/vibration/a`.
    let python = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz/corpus/mcap/zstd.mcap");
    let reader = LogReader::open(&python).unwrap();
    let topics: Vec<&str> = reader.channels().iter().map(|c| c.topic.as_str()).collect();
    assert_eq!(topics, ["/tacho", "/vibration/a"]);
    let samples: usize = reader
        .blocks()
        .unwrap()
        .map(|b| b.unwrap().samples.len())
        .sum();
    assert_eq!(samples, 2 * 3 * 1024);
}

/// The bytes of `path` with every length-prefixed string `from` (u32 little-endian length,
/// then the bytes: how MCAP writes a chunk's compression) replaced by `to` of the same length.
fn replace_prefixed(bytes: &[u8], from: &str, to: &str) -> (Vec<u8>, usize) {
    assert_eq!(from.len(), to.len());
    let mut needle = (from.len() as u32).to_le_bytes().to_vec();
    needle.extend_from_slice(from.as_bytes());
    let mut out = bytes.to_vec();
    let mut count = 0;
    let mut i = 0;
    while i + needle.len() <= out.len() {
        if out[i..i + needle.len()] == needle[..] {
            out[i + 4..i + needle.len()].copy_from_slice(to.as_bytes());
            count += 1;
            i += needle.len();
        } else {
            i += 1;
        }
    }
    (out, count)
}

#[test]
fn unknown_chunk_compression_is_unsupported_not_corrupt() {
    // Before: a chunk compressed with a format this build lacks was "corrupt". `gearcm
    // features bz2.mcap --out f.csv` now says the file uses a feature gearcm does not read.
    let dir = test_dir("unsupported");
    let lz4 = dir.join("lz4.mcap");
    crate_written_log(&lz4, Some(mcap::Compression::Lz4));
    let (bytes, count) = replace_prefixed(&std::fs::read(&lz4).unwrap(), "lz4", "bz2");
    assert!(count >= 1, "no chunk compression string found");
    let path = dir.join("bz2.mcap");
    std::fs::write(&path, bytes).unwrap();
    let error = read_all(&path).unwrap_err();
    assert!(
        matches!(&error, McapError::Unsupported { feature, .. } if feature == "chunk compression \"bz2\""),
        "{error:?}"
    );
    let message = error.to_string();
    assert!(
        message.contains("bz2.mcap") && message.contains("not corrupt"),
        "{message}"
    );
}

#[test]
fn zeroed_chunk_in_a_full_length_file_is_named_not_called_truncated() {
    // Before: `gearcm features zeroed.mcap --out f.csv` on a log whose second chunk was
    // overwritten with zeros (same length) said "truncated ... the log was cut short".
    let dir = test_dir("zeroed");
    let plain = dir.join("plain.mcap");
    crate_written_log(&plain, None);
    let mut bytes = std::fs::read(&plain).unwrap();
    let len = bytes.len();
    // Chunk records start with opcode 0x06 (MCAP specification); zero the second one whole:
    // its 9-byte prefix gives its length.
    let starts: Vec<usize> = {
        let mut at = 8; // after the magic
        let mut starts = Vec::new();
        while at + 9 <= len {
            let opcode = bytes[at];
            let record_len = u64::from_le_bytes(bytes[at + 1..at + 9].try_into().unwrap()) as usize;
            if opcode == 0x06 {
                starts.push(at);
            }
            if opcode == 0x0F {
                break; // DataEnd
            }
            at += 9 + record_len;
        }
        starts
    };
    assert!(starts.len() >= 2, "{} chunks", starts.len());
    let (first, second) = (starts[0], starts[1]);
    let second_len =
        9 + u64::from_le_bytes(bytes[second + 1..second + 9].try_into().unwrap()) as usize;
    bytes[second..second + second_len].fill(0);
    assert_eq!(bytes.len(), len);
    let path = dir.join("zeroed.mcap");
    std::fs::write(&path, &bytes).unwrap();
    assert!(first < second);
    let error = read_all(&path).unwrap_err();
    assert!(matches!(error, McapError::Zeroed { .. }), "{error:?}");
    let message = error.to_string();
    assert!(
        message.contains("zeroed.mcap")
            && message.contains("zero bytes")
            && !message.contains("truncated"),
        "{message}"
    );
    // A file that really is cut short is still called truncated.
    let cut = dir.join("cut.mcap");
    std::fs::write(&cut, &bytes[..second]).unwrap();
    assert!(matches!(
        read_all(&cut).unwrap_err(),
        McapError::Truncated { .. }
    ));
}

/// The conformance folder, or `None` (skip) outside CI when unset.
fn conformance_dir() -> Option<PathBuf> {
    let Some(dir) = std::env::var_os("GEARCM_MCAP_CONFORMANCE_DIR") else {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI is set but GEARCM_MCAP_CONFORMANCE_DIR is not: .ci/run must point it at ../shared/datasets/mcap-conformance"
        );
        eprintln!("skipping the MCAP conformance suite: set GEARCM_MCAP_CONFORMANCE_DIR");
        return None;
    };
    Some(PathBuf::from(dir))
}

/// The `.mcap` files under `dir`, sorted.
fn mcap_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "mcap") {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

/// Files of the suite (its README: 208 layouts, each also with padding).
const CONFORMANCE_FILES: usize = 416;

#[test]
fn mcap_conformance_suite_is_read_or_refused_cleanly() {
    let Some(dir) = conformance_dir() else {
        return;
    };
    let files = mcap_files(&dir);
    assert_eq!(
        files.len(),
        CONFORMANCE_FILES,
        "GEARCM_MCAP_CONFORMANCE_DIR={}: expected the suite's {CONFORMANCE_FILES} .mcap files",
        dir.display()
    );
    let mut wrong = Vec::new();
    for f in &files {
        match LogReader::open(f) {
            Err(McapError::NoVibrationChannel { .. }) => {}
            other => wrong.push(format!("{}: {other:?}", f.display())),
        }
    }
    assert!(
        wrong.is_empty(),
        "{} files not read cleanly:\n{}",
        wrong.len(),
        wrong.join("\n")
    );

    // In one batch with a real log: the log gives its rows, every suite file is listed as
    // skipped with the reason, exit 0.
    let work = test_dir("conformance");
    crate_written_log(&work.join("real.mcap"), Some(mcap::Compression::Lz4));
    let mut args: Vec<String> = vec!["features".into(), "real.mcap".into()];
    args.extend(files.iter().map(|f| f.display().to_string()));
    args.extend(["--out", "f.csv", "--json"].map(String::from));
    let out = Command::new(env!("CARGO_BIN_EXE_gearcm"))
        .current_dir(&work)
        .args(&args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = json(&out);
    assert_eq!(v["rows"], BLOCKS);
    let failed = v["failed"].as_array().unwrap();
    assert_eq!(failed.len(), CONFORMANCE_FILES);
    for f in failed {
        let e = f["error"].as_str().unwrap();
        assert!(e.contains("no `gearcm.VibrationBlock` channel"), "{e}");
    }
}
