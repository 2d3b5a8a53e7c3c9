//! A reader that closes the pipe early (`gearcm study iso | head -1`) ends gearcm quietly: no
//! panic message, the command's usual exit status (0 here).
//!
//! Each test gives gearcm a standard output whose read end is closed before gearcm starts, so
//! every write fails with a broken pipe. That is the worst case of `| head -1` (which closes
//! after the first line) and, unlike a real `head`, it does not depend on timing.

use std::path::PathBuf;
use std::process::{Command, Output, Stdio};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs gearcm from the checkout with a standard output nobody reads.
fn with_closed_stdout(args: &[&str]) -> Output {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    Command::new(env!("CARGO_BIN_EXE_gearcm"))
        .current_dir(root())
        .args(args)
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .unwrap()
}

/// Quiet: no panic and no error on stderr, and the usual exit status 0.
fn assert_quiet(args: &[&str]) {
    let out = with_closed_stdout(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "gearcm {args:?}: {stderr}");
    assert!(!stderr.contains("error"), "gearcm {args:?}: {stderr}");
    assert_eq!(out.status.code(), Some(0), "gearcm {args:?}: {stderr}");
}

#[test]
fn study_iso_into_a_closed_pipe_ends_quietly() {
    assert_quiet(&["study", "iso"]);
}

#[test]
fn help_into_a_closed_pipe_ends_quietly() {
    assert_quiet(&["--help"]);
}

#[test]
fn features_json_into_a_closed_pipe_ends_quietly() {
    let dir = std::env::temp_dir().join(format!("gearcm-closed-pipe-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let table = dir.join("tone.parquet");
    assert_quiet(&[
        "features",
        "tests/data/features_cli/tone.csv.gz",
        "--sample-rate-hz",
        "1000",
        "--out",
        table.to_str().unwrap(),
        "--json",
    ]);
    // The closed pipe cost only the printed summary: the table is written.
    assert!(table.is_file());
    std::fs::remove_dir_all(&dir).unwrap();
}
