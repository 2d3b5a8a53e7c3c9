//! `gearcm features` from the outside: inputs (CSV, CSV.gz, MCAP), the `--json` keys, the
//! columns of the table, failed files, non-finite samples, the tacho speed.
//!
//! The committed input `tests/data/features_cli/tone.csv.gz` is written by
//! `python3 tests/python/make_features_cli_csv.py` (its docstring gives the closed forms used
//! below).
//!
//! The real-data test runs only when `GEARCM_GFD_DIR` names a folder of the GFD `*.csv.gz`
//! files (the NREL/OpenEI "Gearbox Fault Diagnosis Data" set, also on Kaggle as
//! brjapon/gearbox-fault-diagnosis, or `datasets/gfd/` of the MIT-licensed GitHub repository
//! kokikwbt/predictive-maintenance; `.ci/run` sets the variable), e.g.
//! `GEARCM_GFD_DIR=path/to/gfd cargo test --test integration features_cli::`.

use std::collections::HashMap;
use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use gearcm::io::mcap::{LogMetadata, LogWriter, LogWriterOptions, TOPIC_TACHO, vibration_topic};
use polars::prelude::{ParquetReader, SerReader};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

fn gearcm() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gearcm"))
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn tone_csv() -> PathBuf {
    root().join("tests/data/features_cli/tone.csv.gz")
}

fn tmp_dir(test: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("gearcm-features-cli-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn run(args: &[&std::ffi::OsStr]) -> Output {
    gearcm().current_dir(root()).args(args).output().unwrap()
}

fn json_of(out: &Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "stdout is not one JSON object ({e}): {:?}; stderr: {}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
    })
}

/// A CSV feature table as rows of `column -> cell`.
fn read_csv(path: &Path) -> Vec<HashMap<String, String>> {
    let mut r = csv::Reader::from_path(path).unwrap();
    let headers = r.headers().unwrap().clone();
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            headers
                .iter()
                .zip(rec.iter())
                .map(|(h, v)| (h.to_string(), v.to_string()))
                .collect()
        })
        .collect()
}

fn num(row: &HashMap<String, String>, key: &str) -> f64 {
    row[key]
        .parse()
        .unwrap_or_else(|_| panic!("{key} = {:?}", row[key]))
}

/// Amplitude of the committed tone, from `make_features_cli_csv.py`.
const TONE_AMPLITUDE: f64 = 2.0;

#[test]
fn csv_gz_gives_rows_per_channel_and_window_with_closed_form_rms() {
    let dir = tmp_dir("csv");
    let out_path = dir.join("f.csv");
    let out = run(&[
        "features".as_ref(),
        tone_csv().as_os_str(),
        "--sample-rate-hz".as_ref(),
        "1000".as_ref(),
        "--out".as_ref(),
        out_path.as_os_str(),
        "--json".as_ref(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = json_of(&out);
    // 2.5 s at 1 kHz in 1 s windows: 2 full windows per channel (the 0.5 s tail is dropped),
    // 2 channels: 4 rows.
    assert_eq!(v["rows"], 4);
    assert!(v["files"].is_array());
    assert_eq!(v["files"].as_array().unwrap().len(), 1);
    assert_eq!(v["failed"].as_array().unwrap().len(), 0);
    let ch = &v["files"][0]["channels"];
    for c in ch.as_array().unwrap() {
        assert_eq!(c["dropped_windows"], 1, "{c}");
        assert_eq!(c["dropped_samples"], 500, "{c}");
    }
    // The file holds one `nan`, one `inf` and one `oops` in column `flawed`.
    let details = &v["files"][0]["details"];
    assert_eq!(details["nonfinite_cells"], serde_json::json!([0, 2]));
    assert_eq!(details["unparsable_cells"], serde_json::json!([0, 1]));

    let rows = read_csv(&out_path);
    assert_eq!(rows.len(), 4);
    // Sorted by (file, channel, window_start_s): `flawed` before `tone`.
    let order: Vec<(String, f64)> = rows
        .iter()
        .map(|r| (r["channel"].clone(), num(r, "window_start_s")))
        .collect();
    assert_eq!(
        order,
        vec![
            ("flawed".into(), 0.0),
            ("flawed".into(), 1.0),
            ("tone".into(), 0.0),
            ("tone".into(), 1.0)
        ]
    );
    // Closed form: 50 whole periods per window, RMS = A / sqrt 2. The cells carry 17
    // significant digits and the sums run over 1,000 samples in f64: 1e-12 relative is ample.
    let rms = TONE_AMPLITUDE / 2f64.sqrt();
    for r in &rows[2..] {
        assert!((num(r, "rms") / rms - 1.0).abs() < 1e-12, "{}", r["rms"]);
        assert_eq!(num(r, "nonfinite_samples"), 0.0);
    }
    // Window 0 of `flawed`: three non-finite samples excluded, each where the tone is zero, so
    // the RMS over the 997 others is A / sqrt 2 * sqrt(1000 / 997).
    assert_eq!(num(&rows[0], "nonfinite_samples"), 3.0);
    assert!((num(&rows[0], "rms") / (rms * (1000.0f64 / 997.0).sqrt()) - 1.0).abs() < 1e-12);
    assert_eq!(num(&rows[1], "nonfinite_samples"), 0.0);
    for r in &rows {
        assert_eq!(r["unit"], "unknown");
        assert_eq!(r["sample_rate_hz"], "1000");
        assert_eq!(r["schema_version"], "4");
        assert!(r["file"].ends_with("tone.csv.gz"));
    }
}

#[test]
fn parquet_table_has_the_interface_columns() {
    let dir = tmp_dir("parquet");
    let out_path = dir.join("f.parquet");
    let gear = root().join("datasets/gears/spur-22-133.toml");
    let out = run(&[
        "features".as_ref(),
        tone_csv().as_os_str(),
        "--sample-rate-hz".as_ref(),
        "1000".as_ref(),
        "--gear".as_ref(),
        gear.as_os_str(),
        "--shaft-hz".as_ref(),
        "2".as_ref(),
        "--out".as_ref(),
        out_path.as_os_str(),
        "--json".as_ref(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let df = ParquetReader::new(File::open(&out_path).unwrap())
        .finish()
        .unwrap();
    assert_eq!(df.height(), 4);
    let names: Vec<String> = df
        .get_column_names()
        .iter()
        .map(|n| n.to_string())
        .collect();
    // The public interface (README, `gearcm features` columns): the columns that must exist.
    for c in [
        "file",
        "channel",
        "unit",
        "window_start_s",
        "rms",
        "sra",
        "ppv",
        "peak",
        "kurtosis",
        "crest_factor",
        "skewness",
        "mesh_frequency_hz",
        "mesh_amplitude_h1",
        "mesh_amplitude_h2",
        "mesh_amplitude_h3",
        "ser_h1",
        "ser_h2",
        "ser_h3",
        "fm0",
        "fm4",
        "na4",
        "m6a",
        "m8a",
        "energy_ratio",
        "schema_version",
        "speed_source",
        "nonfinite_samples",
        "load_nm",
        "load",
        "load_unit",
        "speed_rpm",
        "asset_id",
    ] {
        assert!(
            names.iter().any(|n| n == c),
            "missing column {c}: {names:?}"
        );
    }
    // --shaft-hz 2 with a 22-tooth pinion: f_m = z_p f_p = 44 Hz (closed form, exact in f64).
    let fm = df
        .column("mesh_frequency_hz")
        .unwrap()
        .f64()
        .unwrap()
        .get(0);
    assert_eq!(fm, Some(44.0));
    let src = df.column("speed_source").unwrap().str().unwrap().get(0);
    assert_eq!(src, Some("constant"));
}

#[test]
fn csv_without_sample_rate_is_refused() {
    let dir = tmp_dir("norate");
    let out = run(&[
        "features".as_ref(),
        tone_csv().as_os_str(),
        "--out".as_ref(),
        dir.join("f.csv").as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--sample-rate-hz") && err.contains("tone.csv.gz"),
        "{err}"
    );
}

#[test]
fn gzip_is_detected_by_magic_bytes_under_a_plain_csv_name() {
    let dir = tmp_dir("magic");
    let renamed = dir.join("tone.csv");
    std::fs::copy(tone_csv(), &renamed).unwrap();
    let out = run(&[
        "features".as_ref(),
        renamed.as_os_str(),
        "--sample-rate-hz".as_ref(),
        "1000".as_ref(),
        "--out".as_ref(),
        dir.join("f.csv").as_os_str(),
        "--json".as_ref(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(json_of(&out)["rows"], 4);
}

#[test]
fn corrupt_truncated_and_empty_files_are_listed_and_the_good_one_processed() {
    let dir = tmp_dir("corrupt");
    let bytes = std::fs::read(tone_csv()).unwrap();
    let truncated = dir.join("truncated.csv.gz");
    std::fs::write(&truncated, &bytes[..bytes.len() / 2]).unwrap();
    let empty = dir.join("empty.csv");
    std::fs::write(&empty, b"").unwrap();
    let corrupt = dir.join("corrupt.mcap");
    std::fs::write(&corrupt, b"this is not an mcap file at all, only text").unwrap();
    let out_path = dir.join("f.csv");
    let out = run(&[
        "features".as_ref(),
        tone_csv().as_os_str(),
        truncated.as_os_str(),
        empty.as_os_str(),
        corrupt.as_os_str(),
        "--sample-rate-hz".as_ref(),
        "1000".as_ref(),
        "--out".as_ref(),
        out_path.as_os_str(),
        "--json".as_ref(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = json_of(&out);
    assert_eq!(v["rows"], 4, "only the good file's rows");
    let failed: Vec<String> = v["failed"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| {
            assert!(!f["error"].as_str().unwrap().is_empty());
            f["file"].as_str().unwrap().to_string()
        })
        .collect();
    assert_eq!(failed.len(), 3, "{failed:?}");
    for bad in [&truncated, &empty, &corrupt] {
        assert!(failed.contains(&bad.display().to_string()), "{failed:?}");
    }
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("truncated.csv.gz") && err.contains("corrupt.mcap"),
        "{err}"
    );
    assert_eq!(read_csv(&out_path).len(), 4);

    // Only bad files: exit 2, the JSON still lists them, no table written.
    let none_path = dir.join("none.csv");
    let out = run(&[
        "features".as_ref(),
        empty.as_os_str(),
        corrupt.as_os_str(),
        "--sample-rate-hz".as_ref(),
        "1000".as_ref(),
        "--out".as_ref(),
        none_path.as_os_str(),
        "--json".as_ref(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let v = json_of(&out);
    assert_eq!(v["rows"], 0);
    assert_eq!(v["failed"].as_array().unwrap().len(), 2);
    assert!(!none_path.exists());
}

/// Sampling rate of the simulated MCAP log (Hz).
const FS_HZ: f64 = 10_000.0;
/// Pinion shaft speed of the log (Hz): 400 samples per revolution.
const SHAFT_HZ: f64 = 25.0;
/// Pinion teeth of datasets/gears/spur-22-133.toml.
const PINION_TEETH: f64 = 22.0;
/// Tone amplitude (m/s^2) and noise standard deviation (m/s^2).
const TONE_A: f64 = 1.0;
const NOISE_SIGMA: f64 = 0.3;

/// A 2.5 s log: `/vibration/housing` = A sin(2 pi f_m t) + N(0, sigma^2) at the mesh frequency
/// f_m = 22 f_p, and `/tacho`, 5 V while the pinion's phase `frac(f_p t)` is below 0.05 (the
/// marker passing the probe), 0 V otherwise. The gear file's text goes into the metadata.
fn write_log(path: &Path, shaft_hz: f64) {
    let gear = std::fs::read_to_string(root().join("datasets/gears/spur-22-133.toml")).unwrap();
    let meta = LogMetadata::new("healthy", 7, gear);
    let mut w = LogWriter::create(path, &meta, LogWriterOptions::default()).unwrap();
    let vib = w
        .add_channel(&vibration_topic("housing"), "m/s^2", FS_HZ)
        .unwrap();
    let tacho = w.add_channel(TOPIC_TACHO, "V", FS_HZ).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(20_261_213);
    let noise = Normal::new(0.0, NOISE_SIGMA).unwrap();
    let n = (2.5 * FS_HZ) as usize;
    let f_m = PINION_TEETH * shaft_hz;
    let x: Vec<f64> = (0..n)
        .map(|i| {
            TONE_A * (2.0 * std::f64::consts::PI * f_m * i as f64 / FS_HZ).sin()
                + noise.sample(&mut rng)
        })
        .collect();
    let t: Vec<f64> = (0..n)
        .map(|i| {
            if (i as f64 * shaft_hz / FS_HZ).fract() < 0.05 {
                5.0
            } else {
                0.0
            }
        })
        .collect();
    w.write_samples(vib, &x).unwrap();
    w.write_samples(tacho, &t).unwrap();
    w.finish().unwrap();
}

#[test]
fn mcap_log_with_tacho_gives_rms_and_tacho_speed() {
    let dir = tmp_dir("mcap");
    let log = dir.join("run.mcap");
    write_log(&log, SHAFT_HZ);
    let out_path = dir.join("f.csv");
    let out = run(&[
        "features".as_ref(),
        log.as_os_str(),
        "--out".as_ref(),
        out_path.as_os_str(),
        "--json".as_ref(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = json_of(&out);
    // 2.5 s in 1 s windows: 2 rows of the one vibration channel (/tacho is not a feature row).
    assert_eq!(v["rows"], 2);
    let f = &v["files"][0];
    assert_eq!(f["speed_source"], "tacho");
    assert_eq!(f["teeth_from"], "log metadata");
    assert_eq!(f["pinion_teeth"], 22);
    let rows = read_csv(&out_path);
    assert_eq!(rows.len(), 2);
    // Expected RMS: sqrt(A^2/2 + sigma^2) (550 whole tone periods per window; tone and noise
    // uncorrelated). Tolerance: the mean square of N = 10,000 samples has standard error
    // sqrt(4 (A^2/2) sigma^2 + 2 sigma^4) / sqrt(N) = 0.0044 on 0.59, 0.37 % on the RMS; 1.5 %
    // is four standard errors (f32 storage adds 1e-7).
    let expected = (TONE_A * TONE_A / 2.0 + NOISE_SIGMA * NOISE_SIGMA).sqrt();
    for r in &rows {
        assert_eq!(r["channel"], "/vibration/housing");
        assert_eq!(r["unit"], "m/s^2");
        assert_eq!(r["speed_source"], "tacho");
        let rms = num(r, "rms");
        assert!(
            (rms / expected - 1.0).abs() < 0.015,
            "rms {rms} vs {expected}"
        );
        // Pulses every 400 samples exactly: the speed over a window is 25 Hz to rounding, and
        // the mesh frequency z_p f_p = 550 Hz.
        assert!((num(r, "shaft_frequency_hz") - SHAFT_HZ).abs() < 1e-9);
        assert!((num(r, "mesh_frequency_hz") - PINION_TEETH * SHAFT_HZ).abs() < 1e-6);
    }
    assert_eq!(num(&rows[1], "window_start_s"), 1.0);
}

#[test]
fn tacho_edges_between_samples_give_the_speed_to_a_sample() {
    // 23.7 Hz: revolutions start between samples. Each rising edge is placed at the first
    // sample after the true start (minus half a sample, the interpolation at the mid level of
    // a one-sample step), so each pulse time is off by less than one sample, 1/fs = 0.1 ms.
    // Over a window the speed is (n - 1) / span with span >= 21 revolutions = 0.886 s, so its
    // relative error is below 1e-4 / 0.886 = 1.13e-4; the bound 1.2e-4 is that.
    let shaft_hz = 23.7;
    let dir = tmp_dir("subsample");
    let log = dir.join("run.mcap");
    write_log(&log, shaft_hz);
    let out_path = dir.join("f.csv");
    let out = run(&[
        "features".as_ref(),
        log.as_os_str(),
        "--out".as_ref(),
        out_path.as_os_str(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows = read_csv(&out_path);
    assert_eq!(rows.len(), 2);
    for r in &rows {
        assert_eq!(r["speed_source"], "tacho");
        let f = num(r, "shaft_frequency_hz");
        assert!((f / shaft_hz - 1.0).abs() < 1.2e-4, "{f} vs {shaft_hz}");
    }
}

#[test]
fn mcap_without_vibration_channel_names_the_topics() {
    let dir = tmp_dir("novib");
    let log = dir.join("tacho-only.mcap");
    let meta = LogMetadata::new("healthy", 1, "");
    let mut w = LogWriter::create(&log, &meta, LogWriterOptions::default()).unwrap();
    let tacho = w.add_channel(TOPIC_TACHO, "V", FS_HZ).unwrap();
    w.write_samples(tacho, &vec![0.0f64; 4096]).unwrap();
    w.finish().unwrap();
    let out = run(&[
        "features".as_ref(),
        log.as_os_str(),
        "--out".as_ref(),
        dir.join("f.csv").as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("/tacho") && err.contains("tacho-only.mcap"),
        "{err}"
    );
}

#[test]
fn gfd_real_data_opt_in() {
    // Opt-in outside CI: GEARCM_GFD_DIR (see the module docs); CI sets it and fails without it.
    let Some(dir) = crate::support::gfd_dir("features_cli::gfd_real_data_opt_in") else {
        return;
    };
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().ends_with(".csv.gz"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no *.csv.gz in {}", dir.display());
    let out_dir = tmp_dir("gfd");
    let out_path = out_dir.join("gfd.parquet");
    let mut args: Vec<&std::ffi::OsStr> = vec!["features".as_ref()];
    args.extend(files.iter().map(|p| p.as_os_str()));
    // The sampling rate is not documented (datasets/gfd/README.md); 12.8 kHz is only its
    // inference, and the checks below hold for any rate: shapes and finiteness, not physics.
    args.extend([
        "--sample-rate-hz".as_ref(),
        "12800".as_ref(),
        "--out".as_ref(),
        out_path.as_os_str(),
        "--json".as_ref(),
    ]);
    let out = run(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = json_of(&out);
    assert_eq!(v["failed"].as_array().unwrap().len(), 0);
    assert_eq!(v["files"].as_array().unwrap().len(), files.len());
    for f in v["files"].as_array().unwrap() {
        // Columns a1..a4: four accelerometers (README).
        assert_eq!(f["channels"].as_array().unwrap().len(), 4, "{f}");
        assert!(f["rows"].as_u64().unwrap() > 0, "{f}");
    }
    let df = ParquetReader::new(File::open(&out_path).unwrap())
        .finish()
        .unwrap();
    assert_eq!(df.height() as u64, v["rows"].as_u64().unwrap());
    let rms = df.column("rms").unwrap().f64().unwrap();
    assert!((0..rms.len()).all(|i| rms.get(i).is_some_and(|r| r.is_finite() && r > 0.0)));

    // Tacholess detection without tooth counts. datasets/gfd/README.md: "A spectral look
    // suggests a shaft line at about 0.0023 cycles/sample with mesh-like lines at 32, 64 and 96
    // times it (so roughly 12.8 kHz sampling if that line is the 30 Hz shaft)". At the
    // 12,800 Hz given above that line is 0.0023 * 12800 = 29.44 Hz; the README's "about" has
    // two significant digits, so 2 % (28.85 to 30.03 Hz) is asserted. The mesh-like line
    // (32 times it, about 950 Hz) is what the detector must not return. For every file and
    // channel the median over its 1 s windows must lie in that band.
    let file = df.column("file").unwrap().str().unwrap();
    let channel = df.column("channel").unwrap().str().unwrap();
    let source = df.column("speed_source").unwrap().str().unwrap();
    let shaft = df.column("shaft_frequency_hz").unwrap().f64().unwrap();
    let mut by_channel: HashMap<(String, String), Vec<f64>> = HashMap::new();
    for i in 0..df.height() {
        assert_eq!(source.get(i), Some("tacholess_orders"), "row {i}");
        by_channel
            .entry((
                file.get(i).unwrap().to_string(),
                channel.get(i).unwrap().to_string(),
            ))
            .or_default()
            .push(shaft.get(i).unwrap_or(f64::NAN));
    }
    assert_eq!(by_channel.len(), 4 * files.len());
    let readme_hz = 0.0023 * 12_800.0;
    for ((file, channel), mut f) in by_channel {
        f.sort_by(f64::total_cmp);
        let median = f[f.len() / 2];
        assert!(
            (median / readme_hz - 1.0).abs() <= 0.02,
            "{file} {channel}: median detected line {median} Hz, windows {f:?}"
        );
    }
}
