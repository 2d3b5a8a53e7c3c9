//! `--threads N`: the worker count changes the speed, never the output.

use std::path::{Path, PathBuf};
use std::process::Command;

fn gearcm() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gearcm"))
}

fn fresh(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("threads-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The files of `dir`, sorted by name, with their bytes.
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    out.sort();
    out
}

fn run(cwd: &Path, args: &[&str]) {
    let out = gearcm().current_dir(cwd).args(args).output().unwrap();
    assert!(
        out.status.success(),
        "gearcm {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn one_and_two_threads_give_the_same_bytes() {
    // `gearcm --threads N generate --sweep datasets/sweeps/small.toml --out D` and
    // `gearcm --threads N features --window-s 0.25 log-*.mcap --out F.parquet` in D for N = 1 and 2: the four logs,
    // labels.parquet and the feature table are byte for byte the same (points and files are
    // independent, and results are kept in input order).
    let dir = fresh("same");
    let mut sets = Vec::new();
    for n in ["1", "2"] {
        let out = dir.join(format!("set-{n}"));
        let out_s = out.to_str().unwrap();
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        run(
            root,
            &[
                "--threads",
                n,
                "generate",
                "--sweep",
                "datasets/sweeps/small.toml",
                "--out",
                out_s,
            ],
        );
        let mut logs: Vec<String> = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|p| p.ends_with(".mcap"))
            .collect();
        logs.sort();
        assert_eq!(logs.len(), 4, "the small sweep has four points");
        let table = dir.join(format!("features-{n}.parquet"));
        // Windows of 0.25 s: the logs are 0.5 s long.
        let mut args = vec!["--threads", n, "features", "--window-s", "0.25"];
        args.extend(logs.iter().map(String::as_str));
        args.extend(["--out", table.to_str().unwrap()]);
        // Run in the set's folder so that the tables' `file` column names the same files.
        run(&out, &args);
        sets.push((files(&out), std::fs::read(&table).unwrap()));
    }
    let names = |set: &[(String, Vec<u8>)]| set.iter().map(|f| f.0.clone()).collect::<Vec<_>>();
    assert_eq!(names(&sets[0].0), names(&sets[1].0));
    for ((name, a), (_, b)) in sets[0].0.iter().zip(&sets[1].0) {
        assert!(a == b, "{name} differs between --threads 1 and 2");
    }
    assert!(sets[0].1 == sets[1].1, "feature tables differ");
}

#[test]
fn a_thread_count_out_of_range_is_a_usage_error() {
    // `gearcm --threads 0 features x.csv --out f.parquet`: clap refuses it before anything
    // runs.
    let out = gearcm()
        .args(["--threads", "0", "features", "x.csv", "--out", "f.parquet"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("--threads") && stderr.contains('0'),
        "{stderr}"
    );
}
