//! Nothing already written is lost: an output that is one of the inputs is refused, a
//! `generate` folder is locked and its labels describe exactly the logs beside them, a sweep
//! too large or with a range that cannot be drawn is refused before anything is made, and
//! SIGINT or SIGTERM removes the temporaries.
//!
//! Each test quotes the command that lost data before.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use gearcm::io::mcap::{LogMetadata, LogWriter, LogWriterOptions, vibration_topic};
use gearcm::io::sweep::MAX_SWEEP_POINTS;

use super::support::{files_under, fresh_dir, gearcm, json, root, run_in_root, stderr_of};

fn tmp_dir(test: &str) -> PathBuf {
    fresh_dir("no-loss", test)
}

fn run(args: &[&std::ffi::OsStr]) -> Output {
    run_in_root(args)
}

fn stderr(out: &Output) -> String {
    stderr_of(out)
}

/// A CSV log of one channel: 4096 samples of a tone at 256 Hz sampled at 4096 Hz.
fn write_csv(path: &Path) {
    let mut text = String::from("a\n");
    for i in 0..4096 {
        let x = (2.0 * std::f64::consts::PI * 256.0 * i as f64 / 4096.0).sin();
        text.push_str(&format!("{x}\n"));
    }
    std::fs::write(path, text).unwrap();
}

#[cfg(unix)]
#[test]
fn an_output_that_is_one_of_the_inputs_is_refused_through_links_too() {
    // Before: `gearcm features in.csv --sample-rate-hz 4096 --out in.csv` replaced the log
    // by its feature table with exit 0, and `gearcm baseline f.parquet --out f.parquet` wrote
    // JSON under the Parquet name.
    let dir = tmp_dir("out-is-input");
    let csv = dir.join("in.csv");
    write_csv(&csv);
    let before = std::fs::read(&csv).unwrap();
    let features = |out: &Path| {
        run(&[
            "features".as_ref(),
            csv.as_os_str(),
            "--sample-rate-hz".as_ref(),
            "4096".as_ref(),
            "--window-s".as_ref(),
            "0.5".as_ref(),
            "--out".as_ref(),
            out.as_os_str(),
        ])
    };
    let link = dir.join("link.csv");
    std::os::unix::fs::symlink(&csv, &link).unwrap();
    let hard = dir.join("hard.csv");
    std::fs::hard_link(&csv, &hard).unwrap();
    for out_path in [&csv, &link, &hard, &dir.join(".").join("in.csv")] {
        let out = features(out_path);
        assert_eq!(out.status.code(), Some(2), "{}", out_path.display());
        let err = stderr(&out);
        assert!(
            err.contains("--out") && err.contains("in.csv") && err.contains("same file"),
            "{err}"
        );
        assert_eq!(
            std::fs::read(&csv).unwrap(),
            before,
            "the input was changed"
        );
    }
    // Another path is written as before.
    let table = dir.join("f.parquet");
    assert_eq!(features(&table).status.code(), Some(0));
    let table_bytes = std::fs::read(&table).unwrap();
    let out = run(&[
        "baseline".as_ref(),
        table.as_os_str(),
        "--out".as_ref(),
        table.as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert_eq!(std::fs::read(&table).unwrap(), table_bytes);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A sweep on the seed scenario: 0.2 s logs at the speeds given (30000 rpm fails: 50 kHz is
/// below the rate its 11 kHz mesh needs, as in `simulate::generate_writes_logs_...`).
fn sweep(dir: &Path, name: &str, speeds: &str) -> PathBuf {
    let path = dir.join(format!("{name}.toml"));
    let base = root().join("datasets/scenarios/seed000-healthy.toml");
    std::fs::write(
        &path,
        format!(
            "name = \"{name}\"\nbase = \"{}\"\nseed = 5\nduration_s = 0.2\n\n[grid]\nspeed_rpm = [{speeds}]\n",
            base.display()
        ),
    )
    .unwrap();
    path
}

fn generate(sweep: &Path, out: &Path) -> Output {
    run(&[
        "generate".as_ref(),
        "--sweep".as_ref(),
        sweep.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--json".as_ref(),
    ])
}

#[test]
fn generate_keeps_labels_that_describe_the_logs_beside_them() {
    let dir = tmp_dir("generate");
    let out = dir.join("data");
    let two = sweep(&dir, "two", "1500.0, 1400.0");
    let first = generate(&two, &out);
    assert_eq!(first.status.code(), Some(0), "{}", stderr(&first));
    let labels = out.join("labels.parquet");
    let good_labels = std::fs::read(&labels).unwrap();
    let logs_before = std::fs::read(out.join("log-0001.mcap")).unwrap();

    // Before: a rerun in which every point fails replaced the good labels.parquet (every row
    // `failed`) while the old logs stayed. Now the folder is left as it was.
    let failing = sweep(&dir, "failing", "30000.0, 31000.0");
    let rerun = generate(&failing, &out);
    assert_eq!(rerun.status.code(), Some(2));
    assert!(
        stderr(&rerun).contains("left as it was"),
        "{}",
        stderr(&rerun)
    );
    assert_eq!(std::fs::read(&labels).unwrap(), good_labels);
    assert_eq!(
        std::fs::read(out.join("log-0001.mcap")).unwrap(),
        logs_before
    );
    assert_eq!(
        files_under(&out),
        ["labels.parquet", "log-0000.mcap", "log-0001.mcap"]
    );

    // Before: a smaller sweep into the same folder left log-0001.mcap of the earlier sweep
    // beside labels that do not mention it. Now it is removed and named.
    let one = sweep(&dir, "one", "1450.0");
    let smaller = generate(&one, &out);
    assert_eq!(smaller.status.code(), Some(0), "{}", stderr(&smaller));
    let j = json(&smaller);
    assert_eq!(j["removed_stale"], serde_json::json!(["log-0001.mcap"]));
    assert_eq!(files_under(&out), ["labels.parquet", "log-0000.mcap"]);

    // A point that fails now does not keep its earlier log either.
    let mixed = sweep(&dir, "mixed", "1500.0, 30000.0");
    assert_eq!(generate(&two, &out).status.code(), Some(0));
    let j = json(&generate(&mixed, &out));
    assert_eq!(j["removed_stale"], serde_json::json!(["log-0001.mcap"]));
    assert_eq!(files_under(&out), ["labels.parquet", "log-0000.mcap"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_second_generate_into_a_locked_folder_is_refused() {
    // Before: two `gearcm generate --out data` at once mislabelled each other's logs. The lock
    // is a flock on the folder; this test holds it as a running generate would.
    let dir = tmp_dir("lock");
    let out = dir.join("data");
    std::fs::create_dir_all(&out).unwrap();
    let held = std::fs::File::open(&out).unwrap();
    held.try_lock().unwrap();
    let two = sweep(&dir, "two", "1500.0, 1400.0");
    let refused = generate(&two, &out);
    assert_eq!(refused.status.code(), Some(2));
    assert!(
        stderr(&refused).contains("another gearcm generate"),
        "{}",
        stderr(&refused)
    );
    assert!(files_under(&out).is_empty());
    drop(held);
    assert_eq!(generate(&two, &out).status.code(), Some(0));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_sweep_too_large_or_with_a_range_that_cannot_be_drawn_is_refused_at_once() {
    let dir = tmp_dir("sweep-bounds");
    let base = root().join("datasets/scenarios/seed000-healthy.toml");
    let write = |name: &str, body: &str| {
        let path = dir.join(format!("{name}.toml"));
        std::fs::write(
            &path,
            format!(
                "name = \"{name}\"\nbase = \"{}\"\nseed = 1\n{body}",
                base.display()
            ),
        )
        .unwrap();
        path
    };
    let thousand: Vec<String> = (0..1000).map(|i| format!("{}.0", 1000 + i)).collect();
    let shifts: Vec<String> = (0..1000)
        .map(|i| format!("{}", i as f64 / 2000.0))
        .collect();
    let cases = [
        // Before: panicked in the uniform draw.
        (
            write("nan", "[random]\ndraws = 2\nspeed_rpm = [nan, 2000.0]\n"),
            vec!["random.speed_rpm", "NaN"],
        ),
        (
            write("inf", "[random]\ndraws = 2\ntorque_nm = [0.0, inf]\n"),
            vec!["random.torque_nm", "inf"],
        ),
        (
            write(
                "wide",
                "[random]\ndraws = 2\ntorque_nm = [-1.7e308, 1.7e308]\n",
            ),
            vec!["random.torque_nm"],
        ),
        // Before: aborted allocating 896 GB.
        (
            write("draws", "[random]\ndraws = 4000000000\n"),
            vec!["4000000000 points", "at most 100000"],
        ),
        (
            write("replicates", "[grid]\nreplicates = 4000000000\n"),
            vec!["4000000000 points"],
        ),
        // Before: took 6 GB before the first log was written.
        (
            write(
                "grid",
                &format!(
                    "[grid]\nspeed_rpm = [{}]\npinion_shift = [{}]\n",
                    thousand.join(", "),
                    shifts.join(", ")
                ),
            ),
            vec!["1000000 points", "grid 1000 x 1000"],
        ),
    ];
    const { assert!(MAX_SWEEP_POINTS == 100_000) };
    for (path, needles) in cases {
        let started = Instant::now();
        let out = generate(&path, &dir.join("out"));
        assert!(
            started.elapsed() < Duration::from_secs(20),
            "{}",
            path.display()
        );
        assert_eq!(
            out.status.code(),
            Some(2),
            "{}: {}",
            path.display(),
            stderr(&out)
        );
        let err = stderr(&out);
        for n in needles {
            assert!(err.contains(n), "{}: {n} not in {err}", path.display());
        }
        assert!(!dir.join("out").join("labels.parquet").exists());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Hidden temporaries (`.name.pid.n.tmp`, `.gearcm-staging-pid`) anywhere under `dir`.
fn temporaries(dir: &Path) -> Vec<String> {
    let mut found = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let path = e.unwrap().path();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            if name.ends_with(".tmp") || name.starts_with(".gearcm-staging") {
                found.push(path.display().to_string());
            }
            if path.is_dir() {
                stack.push(path);
            }
        }
    }
    found
}

/// Starts `args`, waits until a temporary appears under `dir`, sends `signal` (`INT`, `TERM`)
/// and returns the exit code.
fn interrupt(args: &[&std::ffi::OsStr], dir: &Path, signal: &str) -> Option<i32> {
    let mut child = gearcm()
        .current_dir(root())
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = Instant::now();
    while temporaries(dir).is_empty() {
        if let Some(status) = child.try_wait().unwrap() {
            panic!("{args:?} ended ({status}) before writing a temporary");
        }
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "{args:?}: no temporary after 120 s"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let sent = Command::new("kill")
        .arg(format!("-{signal}"))
        .arg(child.id().to_string())
        .status()
        .unwrap();
    assert!(sent.success());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(&format!("stopped by SIG{signal}")), "{err}");
    out.status.code()
}

#[cfg(unix)]
#[test]
fn sigint_and_sigterm_remove_the_temporaries_and_exit_130_and_143() {
    // Before: `gearcm simulate --scenario S --duration-s 600 --out long.mcap` stopped with
    // Ctrl-C left `.long.mcap.<pid>.0.tmp` (75-460 MB seen).
    let dir = tmp_dir("signals");
    let log = dir.join("long.mcap");
    let code = interrupt(
        &[
            "simulate".as_ref(),
            "--scenario".as_ref(),
            "datasets/scenarios/seed000-healthy.toml".as_ref(),
            "--duration-s".as_ref(),
            "600".as_ref(),
            "--out".as_ref(),
            log.as_os_str(),
        ],
        &dir,
        "INT",
    );
    assert_eq!(code, Some(130));
    assert!(temporaries(&dir).is_empty(), "{:?}", temporaries(&dir));
    assert!(!log.exists());

    // generate: the staging folder and the logs being written in it go too.
    let out = dir.join("data");
    let sweep = sweep(&dir, "long", "1500.0, 1400.0");
    let text = std::fs::read_to_string(&sweep)
        .unwrap()
        .replace("duration_s = 0.2", "duration_s = 600.0");
    std::fs::write(&sweep, text).unwrap();
    let code = interrupt(
        &[
            "generate".as_ref(),
            "--sweep".as_ref(),
            sweep.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
        ],
        &dir,
        "TERM",
    );
    assert_eq!(code, Some(143));
    assert!(temporaries(&dir).is_empty(), "{:?}", temporaries(&dir));
    assert!(files_under(&out).is_empty(), "{:?}", files_under(&out));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[cfg(unix)]
#[test]
fn sigint_during_features_exits_130_and_writes_nothing() {
    // `gearcm features a.mcap ... --out f.parquet` stopped with Ctrl-C while reading six
    // 60 s logs: exit 130, no table and no temporary.
    let dir = tmp_dir("signals-features");
    let meta = LogMetadata::new("healthy", 1, "");
    let mut logs = Vec::new();
    for k in 0..6 {
        let path = dir.join(format!("long-{k}.mcap"));
        let mut w = LogWriter::create(&path, &meta, LogWriterOptions::default()).unwrap();
        let ch = w
            .add_channel(&vibration_topic("housing"), "m/s^2", 50_000.0)
            .unwrap();
        let x: Vec<f64> = (0..3_000_000u64)
            .map(|i| ((i * 7919) % 1000) as f64 / 1000.0)
            .collect();
        w.write_samples(ch, &x).unwrap();
        w.finish().unwrap();
        logs.push(path);
    }
    let table = dir.join("f.parquet");
    let mut child = gearcm()
        .current_dir(root())
        .arg("features")
        .args(&logs)
        .args(["--window-s", "0.05", "--out"])
        .arg(&table)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(300));
    assert!(
        child.try_wait().unwrap().is_none(),
        "features of 18e6 samples ended within 300 ms: give it more to read"
    );
    let sent = Command::new("kill")
        .arg("-INT")
        .arg(child.id().to_string())
        .status()
        .unwrap();
    assert!(sent.success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130), "{}", stderr(&out));
    assert!(!table.exists());
    assert!(temporaries(&dir).is_empty(), "{:?}", temporaries(&dir));
    std::fs::remove_dir_all(&dir).unwrap();
}
