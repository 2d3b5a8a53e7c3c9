//! Fuzzing of the parsers that read what users hand gearcm: the MCAP reader, the CSV log
//! reader, the TOML configs (gear, scenario, sweep) and the baseline JSON.
//!
//! # Why not `cargo fuzz`
//!
//! `cargo fuzz` (libFuzzer) needs a nightly toolchain (`-Zsanitizer`, `-Cpasses=sancov`), and
//! CI's fresh machine has only stable, with no way to fetch nightly. `RUSTC_BOOTSTRAP=1` would
//! unlock the nightly flags on stable, but `cargo fuzz` would still have to be installed
//! (`cargo install cargo-fuzz`) and it builds a second, instrumented copy of the crate and all
//! its dependencies (polars among them): the plain debug build of those dependencies took 37
//! minutes on this project's shared two-core machine, and CI has about 60 minutes in all. So the
//! fuzzing runs inside `cargo test` instead, on stable, deterministically: a seeded
//! mutation engine ([`Mutator`], ChaCha8 from a fixed seed) derives inputs from a committed
//! seed corpus (`tests/fuzz/corpus/<target>/`, plus the bundled `datasets/` files for the TOML
//! targets) by bit flips, byte sets, interesting integers written over 1 to 8 bytes,
//! deletions, duplications, insertions of format tokens, truncations and splices of two
//! corpus files. Every input goes to the parser in-process under `catch_unwind`; a panic is a
//! crash, written to `CARGO_TARGET_TMPDIR/fuzz-crashes/<target>/` and failing the test with
//! the count. An error return is the expected outcome for almost every input.
//!
//! What it does not have that libFuzzer has: coverage feedback (inputs are not kept for the
//! new paths they reach). The mutations are format-aware instead (tokens of CSV, TOML and
//! JSON, MCAP opcodes and length fields).
//!
//! # How many executions
//!
//! `cargo test` runs [`CI_EXECUTIONS`] per target: 11 s of wall time for the six targets in
//! the debug test profile on two busy cores (the file-based targets, MCAP, CSV and baseline,
//! take 8 to 11 s each, the TOML ones under 1 s). The long run, done
//! before each release and reported in the README:
//!
//! ```text
//! GEARCM_FUZZ_EXECUTIONS=1000000 cargo test --release --test integration fuzz:: -- --nocapture
//! ```
//!
//! `GEARCM_FUZZ_SEED` changes the seed (default 15) to explore other inputs.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

use gearcm::io::baseline_file::read_baseline;
use gearcm::io::config::parse_gear_file;
use gearcm::io::csv_log::CsvLog;
use gearcm::io::mcap::LogReader;
use gearcm::io::scenario::parse_scenario;
use gearcm::io::source::Source;
use gearcm::io::sweep::parse_sweep;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Executions per target in `cargo test`.
pub const CI_EXECUTIONS: u64 = 3_000;

/// Largest input handed to a parser, in bytes (mutations that grow past it are cut).
const MAX_INPUT_BYTES: usize = 256 * 1024;

/// Tokens inserted by the mutator: the structure of the formats read.
const TOKENS: &[&[u8]] = &[
    b",",
    b";",
    b"\t",
    b"\n",
    b"\r\n",
    b"\"",
    b"\"\"",
    b"=",
    b"[",
    b"]",
    b"[[",
    b"]]",
    b"{",
    b"}",
    b":",
    b".",
    b"-",
    b"+",
    b"e",
    b"e308",
    b"1e308",
    b"-1e308",
    b"nan",
    b"inf",
    b"-inf",
    b"0",
    b"-0",
    b"1",
    b"-1",
    b"4294967296",
    b"18446744073709551615",
    b"9999999999999999999999",
    b"true",
    b"null",
    b"\xef\xbb\xbf",
    b"\x00",
    b"\xff",
    b"\x89MCAP0\r\n",
    b"#",
    b"\"schema_version\": 2",
    b"\"mad\": -1",
    b"teeth = 0",
    b"module_mm = 1e300",
    b"draws = 5",
    b"[random]",
    b"[[grid]]",
    b"duration_s = 0.001",
    b"sample_rate_hz = 1e9",
];

/// Integers written over 1 to 8 bytes (little-endian): sizes, lengths and opcodes that
/// break parsers.
const INTERESTING: &[u64] = &[
    0,
    1,
    2,
    0x06,
    0x0F,
    0x7F,
    0x80,
    0xFF,
    0x100,
    0xFFFF,
    0x1_0000,
    0x7FFF_FFFF,
    0xFFFF_FFFF,
    0x1_0000_0000,
    i64::MAX as u64,
    u64::MAX,
];

/// A seeded mutation engine over a corpus.
pub struct Mutator {
    rng: ChaCha8Rng,
    corpus: Vec<Vec<u8>>,
}

impl Mutator {
    /// A mutator of `corpus` (at least one input) from `seed`.
    pub fn new(seed: u64, corpus: Vec<Vec<u8>>) -> Self {
        assert!(!corpus.is_empty(), "an empty corpus");
        Self {
            rng: ChaCha8Rng::seed_from_u64(seed),
            corpus,
        }
    }

    fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            self.rng.random_range(0..n)
        }
    }

    /// The next input: a corpus file with 1 to 8 mutations (one in 64 unmutated).
    pub fn next_input(&mut self) -> Vec<u8> {
        let pick = self.below(self.corpus.len());
        let mut data = self.corpus[pick].clone();
        if self.below(64) == 0 {
            return data;
        }
        let count = 1 + self.below(8);
        for _ in 0..count {
            self.mutate(&mut data);
        }
        data.truncate(MAX_INPUT_BYTES);
        data
    }

    fn mutate(&mut self, data: &mut Vec<u8>) {
        let len = data.len();
        match self.below(10) {
            0 if len > 0 => {
                let i = self.below(len);
                data[i] ^= 1 << self.below(8);
            }
            1 if len > 0 => {
                let i = self.below(len);
                data[i] = self.rng.random();
            }
            2 if len > 0 => {
                let width = 1 + self.below(8);
                let i = self.below(len);
                let v = INTERESTING[self.below(INTERESTING.len())].to_le_bytes();
                for (k, b) in v.iter().take(width).enumerate() {
                    if i + k < len {
                        data[i + k] = *b;
                    }
                }
            }
            3 if len > 0 => {
                let i = self.below(len);
                let n = 1 + self.below((len - i).min(256));
                data.drain(i..i + n);
            }
            4 if len > 0 => {
                let i = self.below(len);
                let n = 1 + self.below((len - i).min(256));
                let piece = data[i..i + n].to_vec();
                let at = self.below(len + 1);
                data.splice(at..at, piece);
            }
            5 => {
                let token = TOKENS[self.below(TOKENS.len())];
                let at = self.below(len + 1);
                data.splice(at..at, token.iter().copied());
            }
            6 => {
                let n = 1 + self.below(16);
                let bytes: Vec<u8> = (0..n).map(|_| self.rng.random()).collect();
                let at = self.below(len + 1);
                data.splice(at..at, bytes);
            }
            7 if len > 0 => {
                let keep = self.below(len);
                data.truncate(keep);
            }
            8 => {
                // Splice: this input's head with another corpus file's tail.
                let k = self.below(self.corpus.len());
                let other = self.corpus[k].clone();
                let cut = self.below(len + 1);
                let from = self.below(other.len() + 1);
                data.truncate(cut);
                data.extend_from_slice(&other[from..]);
            }
            _ if len > 0 => {
                // Repeat a byte run (long lines, long numbers).
                let i = self.below(len);
                let n = 1 + self.below(4096);
                let b = data[i];
                data.splice(i..i, std::iter::repeat_n(b, n));
            }
            _ => data.push(self.rng.random()),
        }
    }
}

/// Executions per target: `GEARCM_FUZZ_EXECUTIONS`, else [`CI_EXECUTIONS`].
fn executions() -> u64 {
    std::env::var("GEARCM_FUZZ_EXECUTIONS")
        .ok()
        .map(|v| v.parse().expect("GEARCM_FUZZ_EXECUTIONS: a whole number"))
        .unwrap_or(CI_EXECUTIONS)
}

fn seed() -> u64 {
    std::env::var("GEARCM_FUZZ_SEED")
        .ok()
        .map(|v| v.parse().expect("GEARCM_FUZZ_SEED: a whole number"))
        .unwrap_or(15)
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The files of `dirs` (relative to the crate) with extension `ext`, sorted, as bytes.
fn corpus(dirs: &[&str], ext: &str) -> Vec<Vec<u8>> {
    let mut paths = Vec::new();
    for d in dirs {
        for entry in std::fs::read_dir(root().join(d)).unwrap() {
            let p = entry.unwrap().path();
            if p.to_string_lossy().ends_with(ext) {
                paths.push(p);
            }
        }
    }
    paths.sort();
    assert!(!paths.is_empty(), "no {ext} seed in {dirs:?}");
    paths.iter().map(|p| std::fs::read(p).unwrap()).collect()
}

/// A fresh folder for one target's files and crashes.
fn work_dir(target: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("fuzz-{target}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `parse` on `executions()` inputs mutated from `seeds`; fails with the number of
/// crashes (inputs kept in `CARGO_TARGET_TMPDIR/fuzz-crashes/<target>/`).
fn fuzz(target: &str, seeds: Vec<Vec<u8>>, mut parse: impl FnMut(&[u8])) {
    let n = executions();
    let mut m = Mutator::new(seed() ^ fxhash(target), seeds);
    let crashes_dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("fuzz-crashes")
        .join(target);
    let mut crashes = 0u64;
    let start = std::time::Instant::now();
    for i in 0..n {
        let input = m.next_input();
        if catch_unwind(AssertUnwindSafe(|| parse(&input))).is_err() {
            crashes += 1;
            std::fs::create_dir_all(&crashes_dir).unwrap();
            std::fs::write(crashes_dir.join(format!("crash-{i}")), &input).unwrap();
        }
    }
    eprintln!(
        "fuzz {target}: {n} executions, {crashes} crashes, {:.1} s (seed {})",
        start.elapsed().as_secs_f64(),
        seed()
    );
    assert_eq!(
        crashes,
        0,
        "fuzz {target}: {crashes} of {n} inputs panicked; they are in {}",
        crashes_dir.display()
    );
}

/// A stable hash of a target name, so that each target draws its own inputs.
fn fxhash(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
    })
}

#[test]
fn fuzz_mcap_reader() {
    let dir = work_dir("mcap");
    let path = dir.join("input.mcap");
    let seeds = corpus(&["tests/fuzz/corpus/mcap"], ".mcap");
    fuzz("mcap", seeds, |bytes| {
        std::fs::write(&path, bytes).unwrap();
        if let Ok(reader) = LogReader::open(&path) {
            let _ = reader.channels().len();
            if let Ok(blocks) = reader.blocks() {
                for b in blocks {
                    if matches!(&b, Err(e) if !e.is_discontinuity()) {
                        break;
                    }
                }
            }
        }
    });
}

#[test]
fn fuzz_csv_reader() {
    let dir = work_dir("csv");
    let path = dir.join("input.csv");
    let seeds = corpus(&["tests/fuzz/corpus/csv"], ".csv");
    fuzz("csv", seeds, |bytes| {
        std::fs::write(&path, bytes).unwrap();
        if let Ok(mut log) = CsvLog::open(&path) {
            let mut columns = Vec::new();
            while let Ok(n) = log.read_rows(64, &mut columns) {
                if n == 0 {
                    break;
                }
                for c in columns.iter_mut() {
                    c.clear();
                }
            }
            let _ = log.unparsable_channels();
        }
    });
}

#[test]
fn fuzz_gear_toml() {
    let path = Path::new("datasets/gears/fuzz.toml");
    fuzz("gear", corpus(&["datasets/gears"], ".toml"), |bytes| {
        let _ = parse_gear_file(&String::from_utf8_lossy(bytes), path);
    });
}

#[test]
fn fuzz_scenario_toml() {
    // Gear files named by the scenarios come from the bundled datasets (no file system).
    let path = Path::new("datasets/scenarios/fuzz.toml");
    fuzz(
        "scenario",
        corpus(&["datasets/scenarios"], ".toml"),
        |bytes| {
            let _ = parse_scenario(Source::Bundled, &String::from_utf8_lossy(bytes), path);
        },
    );
}

#[test]
fn fuzz_sweep_toml() {
    let path = Path::new("datasets/sweeps/fuzz.toml");
    // A sweep of more points than `MAX_SWEEP_POINTS` is refused before it is expanded, so a
    // mutated `draws = 4000000000` is an error, not an allocation that aborts the process.
    fuzz("sweep", corpus(&["datasets/sweeps"], ".toml"), |bytes| {
        let _ = parse_sweep(Source::Bundled, &String::from_utf8_lossy(bytes), path);
    });
}

#[test]
fn fuzz_baseline_json() {
    let dir = work_dir("baseline");
    let path = dir.join("input.json");
    let seeds = corpus(&["tests/fuzz/corpus/baseline"], ".json");
    fuzz("baseline", seeds, |bytes| {
        std::fs::write(&path, bytes).unwrap();
        let _ = read_baseline(&path);
    });
}

#[test]
fn mutator_is_deterministic_and_mutates() {
    let corpus = vec![b"a,b\n1,2\n".to_vec(), b"x = 1\n".to_vec()];
    let draw = |seed| {
        let mut m = Mutator::new(seed, corpus.clone());
        (0..200).map(|_| m.next_input()).collect::<Vec<_>>()
    };
    assert_eq!(draw(3), draw(3), "the same seed gives the same inputs");
    assert_ne!(draw(3), draw(4));
    let mutated = draw(3).iter().filter(|i| !corpus.contains(i)).count();
    // One in 64 inputs is left unmutated, and a mutation may undo itself: most differ.
    assert!(mutated > 150, "{mutated} of 200 mutated");
}
