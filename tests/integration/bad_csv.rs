//! CSV logs as people have them, and inputs named twice (issue 15): each test writes the file
//! it needs, runs the command quoted in its comment and checks what the user gets.
//!
//! Expected values: closed forms of the tones written (the RMS of `A sin` over whole periods is
//! `A / sqrt 2`), counts of what was written, and the limits documented in
//! `gearcm::io::csv_log` (`MAX_HEADER_BYTES`, `EXCERPT_CHARS`).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use crate::support::json;

fn gearcm() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gearcm"))
}

fn test_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("bad_csv-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn run(dir: &Path, args: &[&str]) -> Output {
    gearcm().current_dir(dir).args(args).output().unwrap()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Sample rate of the tones (Hz) and their frequency (Hz): 50 whole periods per second.
const FS_HZ: f64 = 1000.0;
const TONE_HZ: f64 = 50.0;
const AMPLITUDE: f64 = 2.0;

/// `A sin(2 pi f n / fs)` at sample `n`.
fn tone(n: usize) -> f64 {
    AMPLITUDE * (2.0 * std::f64::consts::PI * TONE_HZ * n as f64 / FS_HZ).sin()
}

/// A CSV of `rows` samples: channels `a` (the tone) and `b` (twice the tone), with the
/// delimiter `d`, decimal commas if `comma_decimals`.
fn tone_csv(path: &Path, rows: usize, d: char, comma_decimals: bool) {
    let mut text = format!("a{d}b\n");
    for n in 0..rows {
        let cell = |v: f64| {
            let s = format!("{v:.17e}");
            if comma_decimals {
                s.replace('.', ",")
            } else {
                s
            }
        };
        writeln!(text, "{}{d}{}", cell(tone(n)), cell(2.0 * tone(n))).unwrap();
    }
    std::fs::write(path, text).unwrap();
}

/// The `rms` of every row of a feature CSV, by channel.
fn rms_by_channel(path: &Path) -> Vec<(String, f64)> {
    let mut r = csv::Reader::from_path(path).unwrap();
    let h = r.headers().unwrap().clone();
    let at = |name: &str| h.iter().position(|c| c == name).unwrap();
    let (c, rms) = (at("channel"), at("rms"));
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            (rec[c].to_string(), rec[rms].parse().unwrap())
        })
        .collect()
}

#[test]
fn semicolon_csv_is_read_with_its_delimiter_and_decimal_commas() {
    // Before: `gearcm features semi.csv --sample-rate-hz 1000 --out f.csv` read the header
    // `a;b` as one channel named "a;b" and every cell as unparsable: rows of null features and
    // no warning.
    let dir = test_dir("semicolon");
    // Closed form: 2 windows of 1 s of whole periods; RMS of A sin = A / sqrt 2 (channel b:
    // 2A / sqrt 2). Cells carry 17 significant digits, sums run over 1,000 samples: 1e-12.
    let want = |ch: &str| AMPLITUDE / 2f64.sqrt() * if ch == "a" { 1.0 } else { 2.0 };
    for (name, d, comma) in [
        ("semi.csv", ';', false),
        ("semi-comma.csv", ';', true),
        ("tab.csv", '\t', true),
    ] {
        tone_csv(&dir.join(name), 2000, d, comma);
        let out = run(
            &dir,
            &[
                "features",
                name,
                "--sample-rate-hz",
                "1000",
                "--out",
                "f.csv",
                "--json",
            ],
        );
        assert!(out.status.success(), "{name}: {}", stderr(&out));
        let v = json(&out);
        assert_eq!(v["rows"], 4, "{name}");
        assert_eq!(v["files"][0]["details"]["delimiter"], d.to_string());
        assert_eq!(
            v["files"][0]["details"]["unparsable_cells"],
            serde_json::json!([0, 0]),
            "{name}"
        );
        for (ch, rms) in rms_by_channel(&dir.join("f.csv")) {
            assert!((rms / want(&ch) - 1.0).abs() < 1e-12, "{name} {ch}: {rms}");
        }
    }
}

#[test]
fn csv_with_two_delimiters_equally_often_is_refused_with_the_reason() {
    // `gearcm features mixed.csv --sample-rate-hz 1000 --out f.csv`: header `a,b;c` holds one
    // `,` and one `;`.
    let dir = test_dir("mixed");
    std::fs::write(dir.join("mixed.csv"), "a,b;c\n1,2;3\n").unwrap();
    let out = run(
        &dir,
        &[
            "features",
            "mixed.csv",
            "--sample-rate-hz",
            "1000",
            "--out",
            "f.csv",
        ],
    );
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    let e = stderr(&out);
    assert!(e.contains("mixed.csv"), "{e}");
    assert!(e.contains("1 `,` and 1 `;`"), "{e}");
    assert!(e.contains("ambiguous"), "{e}");
    assert!(!dir.join("f.csv").exists());
}

#[test]
fn channel_whose_cells_all_fail_to_parse_is_flagged_and_gives_no_rows() {
    // `gearcm features flagged.csv --sample-rate-hz 1000 --out f.csv --json`: channel `note`
    // holds text only. Before: 2 rows of null features for `note`, and no word.
    let dir = test_dir("unparsable");
    let mut text = String::from("a,note\n");
    for n in 0..2000 {
        writeln!(text, "{:.17e},n/a", tone(n)).unwrap();
    }
    std::fs::write(dir.join("flagged.csv"), &text).unwrap();
    let out = run(
        &dir,
        &[
            "features",
            "flagged.csv",
            "--sample-rate-hz",
            "1000",
            "--out",
            "f.csv",
            "--json",
        ],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let v = json(&out);
    assert_eq!(v["rows"], 2, "only channel `a` gives rows");
    let details = &v["files"][0]["details"];
    assert_eq!(details["unparsable_channels"], serde_json::json!(["note"]));
    assert_eq!(details["unparsable_cells"], serde_json::json!([0, 2000]));
    let e = stderr(&out);
    assert!(
        e.contains("channel `note`")
            && e.contains("none of its 2000 cells")
            && e.contains("\"n/a\""),
        "{e}"
    );
    let channels: Vec<String> = rms_by_channel(&dir.join("f.csv"))
        .into_iter()
        .map(|(c, _)| c)
        .collect();
    assert_eq!(channels, ["a", "a"]);

    // A file none of whose cells parse is a failed file with the reason, and exit 2.
    std::fs::write(dir.join("words.csv"), "x,y\nfoo,bar\nbaz,qux\n").unwrap();
    let out = run(
        &dir,
        &[
            "features",
            "words.csv",
            "--sample-rate-hz",
            "1000",
            "--out",
            "g.csv",
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    let e = stderr(&out);
    assert!(
        e.contains("words.csv")
            && e.contains("no cell of any channel parses")
            && e.contains("\"foo\""),
        "{e}"
    );
}

#[test]
fn single_line_csv_of_100_mb_gives_a_message_of_one_line() {
    // Before: `gearcm features line.csv --sample-rate-hz 1000 --out f.csv` on one line of
    // 100 MB of numbers printed a 175 MB message (the whole header, quoted).
    let dir = test_dir("line");
    let cell = "0.123456789,";
    let line = cell.repeat(100_000_000 / cell.len());
    std::fs::write(dir.join("line.csv"), &line).unwrap();
    drop(line);
    let out = run(
        &dir,
        &[
            "features",
            "line.csv",
            "--sample-rate-hz",
            "1000",
            "--out",
            "f.csv",
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    let e = stderr(&out);
    // One warning and one error line, each quoting at most EXCERPT_CHARS (60) characters of
    // the file: well under 2 kB.
    assert!(e.len() < 2000, "{} bytes of message", e.len());
    assert!(
        e.contains("line.csv") && e.contains("longer than 4194304 bytes"),
        "{e}"
    );
    assert!(e.contains("\"0.123456789,0.123456789,"), "{e}");

    // A header of 1 MB of numbers (under the header limit): the message quotes the first
    // number and the first names, not the header.
    let header = cell.repeat(1_000_000 / cell.len());
    std::fs::write(dir.join("numbers.csv"), format!("{header}x\n1\n")).unwrap();
    let out = run(
        &dir,
        &[
            "features",
            "numbers.csv",
            "--sample-rate-hz",
            "1000",
            "--out",
            "f.csv",
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    let e = stderr(&out);
    assert!(e.len() < 2000, "{} bytes of message", e.len());
    assert!(e.contains("a number is not a name: \"0.123456789\""), "{e}");
    assert!(e.contains("(83334 names)"), "{e}");
}

/// Peak resident memory (KiB) of a command, from GNU time's `%M`; `None` (and the test skips)
/// when `/usr/bin/time` is missing outside CI; in CI it is a failure (`.ci/run` installs it).
fn peak_rss_kib(dir: &Path, args: &[&str]) -> Option<(Output, u64)> {
    let time = Path::new("/usr/bin/time");
    if !time.is_file() {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI is set but /usr/bin/time is missing: .ci/run installs the `time` package"
        );
        eprintln!("skipping the peak-memory check: no /usr/bin/time");
        return None;
    }
    let report = dir.join("time.txt");
    let out = Command::new(time)
        .arg("-f")
        .arg("%M")
        .arg("-o")
        .arg(&report)
        .arg(env!("CARGO_BIN_EXE_gearcm"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    let kib = std::fs::read_to_string(&report)
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    Some((out, kib))
}

#[test]
fn csv_of_ten_thousand_columns_reads_in_memory_proportional_to_what_is_kept() {
    // `/usr/bin/time -v gearcm features wide.csv --sample-rate-hz 1000 --window-s 1 --out
    // f.parquet`: 10,000 channels of 1,200 samples (one window of 1,000 each, 200 left over),
    // 54 MB. Before: 721 MB peak (release build of the commit before issue 15 part B): blocks
    // of 8,192 rows of every channel, and one extractor per channel.
    let dir = test_dir("wide");
    let channels = 10_000;
    let rows = 1_200;
    // Cells: one decimal in -9.9..9.9 from a fixed table (what they are does not matter).
    let cells: Vec<String> = (0..4096)
        .map(|k| format!("{:.1}", ((k * 37) % 199) as f64 / 10.0 - 9.9))
        .collect();
    let mut text = String::with_capacity(channels * rows * 5);
    let names: Vec<String> = (0..channels).map(|c| format!("c{c}")).collect();
    text.push_str(&names.join(","));
    text.push('\n');
    for n in 0..rows {
        for c in 0..channels {
            if c > 0 {
                text.push(',');
            }
            text.push_str(&cells[(n * 7 + c) % cells.len()]);
        }
        text.push('\n');
    }
    std::fs::write(dir.join("wide.csv"), &text).unwrap();
    drop(text);
    let args = [
        "features",
        "wide.csv",
        "--sample-rate-hz",
        "1000",
        "--window-s",
        "1",
        "--out",
        "f.parquet",
        "--json",
    ];
    let Some((out, kib)) = peak_rss_kib(&dir, &args) else {
        return;
    };
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(json(&out)["rows"], channels);
    eprintln!("peak RSS {kib} KiB for {channels} channels");
    // What is kept: per channel one window of 1,000 f64 (80 MB in all) and one feature row
    // (about 1.5 kB: 15 MB), one block of at most 2^20 cells (8 MiB), one extractor, then the
    // table written. 300 MiB leaves room for the allocator and the Parquet writer and is well
    // under the 721 MB before (167 MB measured with this build's debug binary).
    assert!(kib < 300 * 1024, "peak RSS {kib} KiB");
}

#[test]
fn an_input_given_twice_is_read_once_and_said() {
    // Before: `gearcm features t.csv t.csv ./t.csv --sample-rate-hz 1000 --out f.csv` wrote
    // every row three times.
    let dir = test_dir("twice");
    tone_csv(&dir.join("t.csv"), 2000, ',', false);
    let out = run(
        &dir,
        &[
            "features",
            "t.csv",
            "t.csv",
            "./t.csv",
            "--sample-rate-hz",
            "1000",
            "--out",
            "f.csv",
            "--json",
        ],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    // 2 channels x 2 windows, once.
    assert_eq!(json(&out)["rows"], 4);
    assert_eq!(rms_by_channel(&dir.join("f.csv")).len(), 4);
    let e = stderr(&out);
    assert_eq!(
        e.matches("names the same file as input 1 (t.csv)").count(),
        2,
        "{e}"
    );
}
