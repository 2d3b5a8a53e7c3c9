//! Resources are bounded before they are allocated: sample rates, window lengths and shaft
//! speeds from a file or a flag, gear geometry, and inputs that are not regular files.
//!
//! Each test quotes the command that failed before (a panic "capacity overflow" with exit 101,
//! many GB allocated until the process was killed, a batch blocked forever, a simulation
//! spinning for minutes) and checks what it gives now: a file that breaks a bound is a `failed`
//! entry naming the channel, the key and the value while the other files are read; a flag that
//! breaks one exits 2 before anything is read.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use gearcm::io::mcap::{LogMetadata, LogWriter, LogWriterOptions, vibration_topic};
use gearcm::pipeline::windows::{MAX_SAMPLE_RATE_HZ, MAX_WINDOW_SAMPLES};

use super::support::{fresh_dir, gearcm, json, root, run_in_root, stderr_of};

fn tmp_dir(test: &str) -> PathBuf {
    fresh_dir("bounds", test)
}

fn run(args: &[&std::ffi::OsStr]) -> Output {
    run_in_root(args)
}

fn stderr(out: &Output) -> String {
    stderr_of(out)
}

/// A log of one `/vibration/housing` channel claiming `fs_hz`, holding `samples` samples of a
/// 1 kHz tone (the values do not matter to the bounds; they only need to be finite).
fn write_log(path: &Path, fs_hz: f64, samples: usize) {
    let meta = LogMetadata::new("healthy", 1, "");
    let mut w = LogWriter::create(path, &meta, LogWriterOptions::default()).unwrap();
    let ch = w
        .add_channel(&vibration_topic("housing"), "m/s^2", fs_hz)
        .unwrap();
    let x: Vec<f64> = (0..samples)
        .map(|i| (2.0 * std::f64::consts::PI * 1000.0 * i as f64 / 50_000.0).sin())
        .collect();
    w.write_samples(ch, &x).unwrap();
    w.finish().unwrap();
}

#[test]
fn a_tacho_channel_claiming_an_absurd_rate_is_a_failed_entry() {
    // The shaft speed of a log comes from its /tacho pulse times, which its rate scales: a
    // /tacho claiming 1e300 Hz is refused by the same bound as a vibration channel.
    let dir = tmp_dir("tacho");
    let log = dir.join("tacho-1e300.mcap");
    let meta = LogMetadata::new("healthy", 1, "");
    let mut w = LogWriter::create(&log, &meta, LogWriterOptions::default()).unwrap();
    let vib = w
        .add_channel(&vibration_topic("housing"), "m/s^2", 50_000.0)
        .unwrap();
    let tacho = w
        .add_channel(gearcm::io::mcap::TOPIC_TACHO, "V", 1e300)
        .unwrap();
    w.write_samples(vib, &vec![0.5f64; 100_000]).unwrap();
    let pulses: Vec<f64> = (0..100_000)
        .map(|i| if i % 100 < 5 { 5.0 } else { 0.0 })
        .collect();
    w.write_samples(tacho, &pulses).unwrap();
    w.finish().unwrap();
    let out = run(&[
        "features".as_ref(),
        log.as_os_str(),
        "--out".as_ref(),
        dir.join("f.csv").as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    let err = stderr(&out);
    assert!(
        err.contains("/tacho") && err.contains("sample_rate_hz") && err.contains("1e300"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A good 2 s log at 50 kHz and two claiming 1e300 Hz and 1e9 Hz.
fn logs(dir: &Path) -> [PathBuf; 3] {
    let good = dir.join("good.mcap");
    let huge = dir.join("rate-1e300.mcap");
    let giga = dir.join("rate-1e9.mcap");
    write_log(&good, 50_000.0, 100_000);
    write_log(&huge, 1e300, 4096);
    write_log(&giga, 1e9, 4096);
    [good, huge, giga]
}

/// The `failed` entry of `file` must name the channel, the key and the value.
fn assert_names_rate(entry: &str, file: &str, value: &str) {
    assert!(
        entry.contains(file)
            && entry.contains("/vibration/housing")
            && entry.contains("sample_rate_hz")
            && entry.contains(value),
        "{entry}"
    );
}

#[test]
fn a_log_claiming_an_absurd_rate_is_a_failed_entry_and_the_batch_goes_on() {
    // Before: `gearcm features good.mcap rate-1e300.mcap --out f.csv` panicked with "capacity
    // overflow" (exit 101) and `gearcm features rate-1e9.mcap ...` allocated 8 GB per window.
    let dir = tmp_dir("rate");
    let [good, huge, giga] = logs(&dir);
    let table = dir.join("f.parquet");
    let out = run(&[
        "features".as_ref(),
        good.as_os_str(),
        huge.as_os_str(),
        giga.as_os_str(),
        "--out".as_ref(),
        table.as_os_str(),
        "--json".as_ref(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let j = json(&out);
    // 2 s in windows of 1 s: two rows from the good log, none from the others.
    assert_eq!(j["rows"], 2);
    let failed = j["failed"].as_array().unwrap();
    assert_eq!(failed.len(), 2, "{failed:?}");
    let error_of = |name: &str| {
        failed
            .iter()
            .find(|f| f["file"].as_str().unwrap().ends_with(name))
            .unwrap_or_else(|| panic!("{name} not in {failed:?}"))["error"]
            .as_str()
            .unwrap()
            .to_string()
    };
    assert_names_rate(&error_of("rate-1e300.mcap"), "rate-1e300.mcap", "1e300");
    // 1e9 Hz: finite but above the 1e7 Hz bound.
    assert_names_rate(&error_of("rate-1e9.mcap"), "rate-1e9.mcap", "1000000000");
    const { assert!(MAX_SAMPLE_RATE_HZ < 1e9) };

    // compare and report read logs the same way: the bad logs are listed, the good one judged.
    let baseline = dir.join("b.json");
    let out = run(&[
        "baseline".as_ref(),
        table.as_os_str(),
        "--out".as_ref(),
        baseline.as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let flags = dir.join("flags.csv");
    let out = run(&[
        "compare".as_ref(),
        good.as_os_str(),
        huge.as_os_str(),
        giga.as_os_str(),
        "--baseline".as_ref(),
        baseline.as_os_str(),
        "--out".as_ref(),
        flags.as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(stderr(&out).contains("1e300"), "{}", stderr(&out));
    let report = dir.join("r.html");
    let out = run(&[
        "report".as_ref(),
        good.as_os_str(),
        huge.as_os_str(),
        "--baseline".as_ref(),
        baseline.as_os_str(),
        "--out".as_ref(),
        report.as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(report.is_file());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_window_longer_than_the_bound_at_a_channels_rate_is_a_failed_entry() {
    // `--window-s 100` passes the flag check (at most 3600 s) but at 50 kHz gives 5e6 samples,
    // above the 2^22 = 4,194,304 of MAX_WINDOW_SAMPLES: the file is listed, not allocated.
    let dir = tmp_dir("long-window");
    let good = dir.join("good.mcap");
    write_log(&good, 50_000.0, 100_000);
    const { assert!(100.0 * 50_000.0 > MAX_WINDOW_SAMPLES as f64) };
    let out = run(&[
        "features".as_ref(),
        good.as_os_str(),
        "--window-s".as_ref(),
        "100".as_ref(),
        "--out".as_ref(),
        dir.join("f.csv").as_os_str(),
    ]);
    // No row at all: exit 2, and the reason names the channel, the window and the bound.
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(
        err.contains("/vibration/housing") && err.contains("5000000") && err.contains("4194304"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn flags_that_break_a_bound_exit_2_before_anything_is_read() {
    let dir = tmp_dir("flags");
    let good = dir.join("good.mcap");
    write_log(&good, 50_000.0, 100_000);
    let csv = dir.join("x.csv");
    std::fs::write(&csv, "a\n1\n2\n").unwrap();
    let table = dir.join("t.parquet");
    let baseline = dir.join("b.json");
    for args in [
        vec![
            "features".as_ref(),
            good.as_os_str(),
            "--out".as_ref(),
            table.as_os_str(),
        ],
        vec![
            "baseline".as_ref(),
            table.as_os_str(),
            "--out".as_ref(),
            baseline.as_os_str(),
        ],
    ] {
        let out = run(&args);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {}", stderr(&out));
    }
    let cases: Vec<(Vec<&std::ffi::OsStr>, &str)> = vec![
        // Before: "capacity overflow", exit 101.
        (
            vec![
                "features".as_ref(),
                csv.as_os_str(),
                "--sample-rate-hz".as_ref(),
                "1e300".as_ref(),
            ],
            "--sample-rate-hz",
        ),
        (
            vec![
                "features".as_ref(),
                good.as_os_str(),
                "--window-s".as_ref(),
                "1e300".as_ref(),
            ],
            "--window-s",
        ),
        // Before: many GB allocated until the process was killed.
        (
            vec![
                "features".as_ref(),
                good.as_os_str(),
                "--window-s".as_ref(),
                "1e5".as_ref(),
            ],
            "--window-s",
        ),
        (
            vec![
                "features".as_ref(),
                csv.as_os_str(),
                "--sample-rate-hz".as_ref(),
                "1e6".as_ref(),
                "--window-s".as_ref(),
                "10".as_ref(),
            ],
            "1e7 samples",
        ),
        (
            vec![
                "features".as_ref(),
                good.as_os_str(),
                "--shaft-hz".as_ref(),
                "1e300".as_ref(),
            ],
            "--shaft-hz",
        ),
        (
            vec![
                "compare".as_ref(),
                good.as_os_str(),
                "--baseline".as_ref(),
                baseline.as_os_str(),
                "--window-s".as_ref(),
                "1e300".as_ref(),
            ],
            "--window-s",
        ),
        (
            vec![
                "report".as_ref(),
                good.as_os_str(),
                "--baseline".as_ref(),
                baseline.as_os_str(),
                "--window-s".as_ref(),
                "1e5".as_ref(),
            ],
            "--window-s",
        ),
    ];
    for (mut args, key) in cases {
        let out_name = if args[0] == "report" {
            "r.html"
        } else {
            "f.csv"
        };
        let target = dir.join(out_name);
        args.push("--out".as_ref());
        args.push(target.as_os_str());
        let out = run(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        let err = stderr(&out);
        let key = if key == "1e7 samples" {
            "10000000 samples"
        } else {
            key
        };
        assert!(err.contains(key), "{args:?}: {err}");
        assert!(!target.exists(), "{args:?} wrote {}", target.display());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The seed pair's gear file with `face_width_mm` replaced.
fn gear_with_face_width(dir: &Path, face_width: &str) -> PathBuf {
    let text = std::fs::read_to_string(root().join("datasets/gears/spur-22-133.toml")).unwrap();
    assert!(text.contains("face_width_mm = 70.0"));
    let path = dir.join(format!("face-{face_width}.toml"));
    std::fs::write(
        &path,
        text.replace(
            "face_width_mm = 70.0",
            &format!("face_width_mm = {face_width}"),
        ),
    )
    .unwrap();
    path
}

/// A scenario of one short run on `gear`.
fn scenario_on(dir: &Path, gear: &Path) -> PathBuf {
    let text =
        std::fs::read_to_string(root().join("datasets/scenarios/seed000-healthy.toml")).unwrap();
    let line = text
        .lines()
        .find(|l| l.starts_with("gear_file"))
        .expect("the seed scenario names its gear file");
    let path = dir.join(format!(
        "scenario-{}.toml",
        gear.file_stem().unwrap().to_string_lossy()
    ));
    std::fs::write(
        &path,
        text.replace(
            line,
            &format!("gear_file = {:?}", gear.display().to_string()),
        ),
    )
    .unwrap();
    path
}

#[test]
fn one_plausibility_check_refuses_an_absurd_face_width_in_stiffness_and_simulate() {
    // Before: `gearcm simulate --scenario S.toml --out s.mcap` with face_width_mm = 1e308 spun
    // for minutes in the stability check, and 1e10 mm was accepted by both commands. The seed
    // pair has module 5 mm, so the bound is 100 modules = 500 mm.
    let dir = tmp_dir("face");
    for width in ["1e308", "1e10", "501.0"] {
        let gear = gear_with_face_width(&dir, width);
        let out = run(&["stiffness".as_ref(), "--gear".as_ref(), gear.as_os_str()]);
        assert_eq!(out.status.code(), Some(2), "stiffness {width}");
        let stiffness_err = stderr(&out);
        assert!(
            stiffness_err.contains("face_width_mm") && stiffness_err.contains("500.0 mm"),
            "{stiffness_err}"
        );
        let scenario = scenario_on(&dir, &gear);
        let started = Instant::now();
        let out = run(&[
            "simulate".as_ref(),
            "--scenario".as_ref(),
            scenario.as_os_str(),
            "--out".as_ref(),
            dir.join("s.mcap").as_os_str(),
        ]);
        // Refused while checking the geometry, long before any integration step.
        assert!(started.elapsed() < Duration::from_secs(30));
        assert_eq!(out.status.code(), Some(2), "simulate {width}");
        let simulate_err = stderr(&out);
        assert!(simulate_err.contains("face_width_mm"), "{simulate_err}");
    }
    // 500 mm (100 modules) is still a gear pair.
    let gear = gear_with_face_width(&dir, "500.0");
    let out = run(&["stiffness".as_ref(), "--gear".as_ref(), gear.as_os_str()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[cfg(unix)]
#[test]
fn a_named_pipe_among_the_inputs_is_refused_and_does_not_block_the_batch() {
    // Before: `mkfifo p.mcap; gearcm features good.mcap p.mcap --out f.csv` blocked forever in
    // open(2), waiting for a writer.
    let dir = tmp_dir("fifo");
    let good = dir.join("good.mcap");
    write_log(&good, 50_000.0, 100_000);
    let fifo = dir.join("p.mcap");
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success(), "mkfifo must exist on a Unix test machine");
    let mut child = gearcm()
        .current_dir(root())
        .args(["features".as_ref(), good.as_os_str(), fifo.as_os_str()])
        .args([
            "--out".as_ref(),
            dir.join("f.csv").as_os_str(),
            "--json".as_ref(),
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let started = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if started.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("gearcm features blocked on the FIFO for 60 s");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let j = json(&out);
    assert_eq!(j["rows"], 2);
    let error = j["failed"][0]["error"].as_str().unwrap();
    assert!(
        error.contains("p.mcap") && error.contains("named pipe (FIFO)"),
        "{error}"
    );
    // A FIFO as a feature table of `baseline` is refused the same way.
    let table = dir.join("t.parquet");
    Command::new("mkfifo").arg(&table).status().unwrap();
    let out = run(&[
        "baseline".as_ref(),
        table.as_os_str(),
        "--out".as_ref(),
        dir.join("b.json").as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("named pipe (FIFO)"),
        "{}",
        stderr(&out)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
