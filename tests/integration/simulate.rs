//! `gearcm simulate` and `gearcm generate` from the outside: JSON keys and statistics,
//! reproducibility, bad inputs, sweeps with labels, and the official Python MCAP reader.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use gearcm::io::mcap::LogReader;
use polars::prelude::*;

fn gearcm() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gearcm"))
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn test_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("simulate-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const HEALTHY: &str = "datasets/scenarios/seed000-healthy.toml";

fn simulate(scenario: &Path, out: &Path, extra: &[&str]) -> Output {
    gearcm()
        .current_dir(root())
        .arg("simulate")
        .arg("--scenario")
        .arg(scenario)
        .arg("--out")
        .arg(out)
        .args(extra)
        .arg("--json")
        .output()
        .unwrap()
}

fn json_of(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("exactly one JSON object on stdout")
}

#[test]
fn simulate_json_has_the_interface_keys_and_quasi_static_mean() {
    let dir = test_dir("keys");
    let log = dir.join("h.mcap");
    let v = json_of(&simulate(
        Path::new(HEALTHY),
        &log,
        &["--duration-s", "0.5"],
    ));
    // The public interface (README `gearcm simulate`): the keys `simulate --json` must print.
    for key in [
        "samples",
        "sample_rate_hz",
        "mesh_frequency_hz",
        "dte_mean_m",
        "dte_std_m",
        "dte_rms_m",
        "dte_sra_m",
        "dte_ppv_m",
        "dte_kurtosis",
    ] {
        assert!(v[key].is_number(), "{key} missing or not a number: {v}");
    }
    // Closed forms from the scenario: 0.5 s at 50 kHz; mesh frequency z1 n / 60 = 22 x 1500 / 60.
    assert_eq!(v["samples"], 25_000);
    assert_eq!(v["sample_rate_hz"], 50_000.0);
    assert_eq!(v["mesh_frequency_hz"], 550.0);
    let f = |k: &str| v[k].as_f64().unwrap();
    // Identity of the definitions (population moments): rms^2 = mean^2 + std^2, to rounding.
    let rms2 = f("dte_mean_m").powi(2) + f("dte_std_m").powi(2);
    assert!((f("dte_rms_m").powi(2) - rms2).abs() <= 1e-9 * rms2, "{v}");
    assert!(f("dte_ppv_m") >= 2.0 * f("dte_std_m"), "{v}");

    // Quasi-static reference from the stiffness stage alone (no integrator): the mesh curve of
    // `gearcm stiffness --torque-nm 500` over one mesh period, DTE_qs = F / k(theta) with
    // F = T_p / r_bp, r_bp = m z1 cos(20 deg) / 2. At 550 Hz, far below the mesh mode (about
    // 4.3 kHz, see SimulatorConfig docs), the mean mesh force equals F (torque balance) and the
    // mean deflection differs from mean(F/k) only by the correlation of the force ripple with
    // the compliance; measured 0.3 % here, so 1 % bounds it with margin while a wrong load
    // (for example the gear torque instead of the pinion torque: a factor 133/22) fails.
    let curve = dir.join("k.csv");
    let st = gearcm()
        .current_dir(root())
        .args([
            "stiffness",
            "--gear",
            "datasets/gears/spur-22-133.toml",
            "--torque-nm",
            "500",
            "--positions",
            "1000",
            "--out",
        ])
        .arg(&curve)
        .output()
        .unwrap();
    assert!(st.status.success());
    let text = std::fs::read_to_string(&curve).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "mesh_stiffness_n_per_m")
        .unwrap();
    let r_bp = 5e-3 * 22.0 * 20f64.to_radians().cos() / 2.0;
    let force_n = 500.0 / r_bp;
    let qs: Vec<f64> = lines
        .map(|l| force_n / l.split(',').nth(col).unwrap().parse::<f64>().unwrap())
        .collect();
    let qs_mean = qs.iter().sum::<f64>() / qs.len() as f64;
    let rel = (f("dte_mean_m") - qs_mean).abs() / qs_mean;
    assert!(
        rel < 0.01,
        "dte_mean_m {} vs quasi-static {qs_mean}",
        f("dte_mean_m")
    );
}

#[test]
fn same_scenario_and_seed_give_bit_identical_logs() {
    let dir = test_dir("repro");
    let (a, b, c) = (dir.join("a.mcap"), dir.join("b.mcap"), dir.join("c.mcap"));
    let args = ["--duration-s", "0.3", "--seed", "42"];
    json_of(&simulate(Path::new(HEALTHY), &a, &args));
    json_of(&simulate(Path::new(HEALTHY), &b, &args));
    json_of(&simulate(
        Path::new(HEALTHY),
        &c,
        &["--duration-s", "0.3", "--seed", "43"],
    ));
    let bytes = |p: &Path| std::fs::read(p).unwrap();
    assert!(
        bytes(&a) == bytes(&b),
        "two runs with seed 42 differ byte for byte"
    );
    // Another seed changes the sensor noise, so the file must change.
    assert!(
        bytes(&a) != bytes(&c),
        "seed 43 gave the same log as seed 42"
    );
}

/// A scenario in `dir` made from the healthy one by `edit`, with the gear file path absolute.
fn scenario_variant(dir: &Path, name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let text = std::fs::read_to_string(root().join(HEALTHY)).unwrap();
    let gear = root().join("datasets/gears/spur-22-133.toml");
    let text = text.replace(
        "gear_file = \"../gears/spur-22-133.toml\"",
        &format!("gear_file = \"{}\"", gear.display()),
    );
    let path = dir.join(name);
    std::fs::write(&path, edit(text)).unwrap();
    path
}

fn assert_rejected(out: &Output, log: &Path, words: &[&str]) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    for w in words {
        assert!(stderr.contains(w), "stderr lacks {w:?}: {stderr}");
    }
    assert!(out.stdout.is_empty(), "stdout must stay empty on error");
    // Nothing written: neither the log nor a temporary file beside it.
    let dir = log.parent().unwrap();
    let names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !n.ends_with(".toml"))
        .collect();
    assert!(names.is_empty(), "output left behind: {names:?}");
}

#[test]
fn bad_scenarios_exit_2_naming_key_and_value_and_write_nothing() {
    let dir = test_dir("bad");
    let log = dir.join("out.mcap");

    let unknown = scenario_variant(&dir, "unknown.toml", |t| {
        t.replace("speed_rpm = 1500.0", "speed_rmp = 1500.0")
    });
    assert_rejected(
        &simulate(&unknown, &log, &[]),
        &log,
        &["unknown.toml", "speed_rmp"],
    );

    let missing = scenario_variant(&dir, "missing.toml", |t| {
        t.replace("spur-22-133.toml\"", "no-such-gear.toml\"")
    });
    assert_rejected(
        &simulate(&missing, &log, &[]),
        &log,
        &["missing.toml", "no-such-gear.toml"],
    );

    // 22 teeth at 1500 rpm mesh at 550 Hz: the third harmonic (1650 Hz) needs fs > 3300 Hz.
    let slow = scenario_variant(&dir, "slow.toml", |t| {
        t.replace("sample_rate_hz = 50000.0", "sample_rate_hz = 3000.0")
            .replace("frequency_hz = 7500.0", "frequency_hz = 1200.0")
            .replace("frequency_hz = 3000.0", "frequency_hz = 1000.0")
    });
    assert_rejected(
        &simulate(&slow, &log, &[]),
        &log,
        &["slow.toml", "sample_rate_hz = 3000", "3300"],
    );

    // 0.01 s at 50 kHz is 500 samples, under one block of 1024.
    assert_rejected(
        &simulate(Path::new(HEALTHY), &log, &["--duration-s", "0.01"]),
        &log,
        &["duration_s = 0.01", "1024"],
    );

    // A negative damping ratio: the dynamics stage names the value.
    assert_rejected(
        &simulate(Path::new(HEALTHY), &log, &["--damping-ratio", "-0.1"]),
        &log,
        &["mesh damping ratio is -0.1"],
    );

    // A Newmark beta outside (0, 1/2]: named with its value, nothing written.
    assert_rejected(
        &simulate(Path::new(HEALTHY), &log, &["--newmark-beta", "0.7"]),
        &log,
        &["Newmark beta is 0.7", "(0, 1/2]"],
    );
}

#[test]
fn a_diverging_run_stops_with_the_sample_and_leaves_no_file() {
    // At 10 kHz the seed pair's highest mode (9.97 kHz) is at omega h = 6.26; Newmark with
    // gamma 1/2 is stable only for omega h <= 1/sqrt(1/4 - beta) = 2.0 at beta 0.001, so one
    // sub-step per sample diverges within a few dozen samples. The log is written on a second
    // thread: its error (the first non-finite sample, named with its channel) must still reach
    // the user, with exit 2 and nothing under the log's name or beside it.
    // `gearcm simulate --scenario S --out run.mcap --substeps 1 --newmark-beta 0.001`
    let dir = test_dir("diverging");
    let scenario = scenario_variant(&dir, "fast.toml", |t| {
        t.replace("sample_rate_hz = 50000.0", "sample_rate_hz = 10000.0")
            .replace("frequency_hz = 7500.0", "frequency_hz = 4500.0")
    });
    let log = dir.join("run.mcap");
    let out = simulate(
        &scenario,
        &log,
        &[
            "--substeps",
            "1",
            "--newmark-beta",
            "0.001",
            "--duration-s",
            "1",
        ],
    );
    assert_rejected(
        &out,
        &log,
        &["/vibration/housing", "not a finite f32", "run.mcap"],
    );
}

#[test]
fn integrator_flags_set_the_step_and_are_recorded() {
    // The default for the seed pair at 50 kHz is one Fox-Goodwin step per sample (the highest
    // mode, 9.97 kHz, at omega h = 1.25: period error 0.6 %, under the 1 % rule; two steps
    // would be needed for beta 1/4 at 4 %, four at 1 %). `--substeps` replaces the rule, and
    // the statistics converge: 1 and 8 sub-steps agree to the 0.5 % of the convergence
    // criterion on the RMS.
    let dir = test_dir("integrator");
    let log = dir.join("run.mcap");
    let default = json_of(&simulate(
        Path::new(HEALTHY),
        &log,
        &["--duration-s", "0.5"],
    ));
    assert_eq!(default["substeps"], 1);
    let fine = json_of(&simulate(
        Path::new(HEALTHY),
        &log,
        &[
            "--duration-s",
            "0.5",
            "--substeps",
            "8",
            "--newmark-beta",
            "0.25",
        ],
    ));
    assert_eq!(fine["substeps"], 8);
    let (a, b) = (
        default["dte_rms_m"].as_f64().unwrap(),
        fine["dte_rms_m"].as_f64().unwrap(),
    );
    assert!((a - b).abs() < 5e-3 * b, "rms {a} vs {b}");
    // Recorded in the log's metadata with the other overrides.
    let bytes = std::fs::read(&log).unwrap();
    let text = String::from_utf8_lossy(&bytes);
    assert!(
        text.contains("\"substeps\":8") && text.contains("\"newmark_beta\":0.25"),
        "overrides not in the metadata"
    );
    // Point samples of the table instead of its average over the step: the DTE standard
    // deviation moves (0.8 % over 2 s in `gearcm simulate --json`; more than 0.1 % asked), and
    // the flag is recorded.
    let point = json_of(&simulate(
        Path::new(HEALTHY),
        &log,
        &["--duration-s", "0.5", "--point-sampled-table"],
    ));
    let (a, p) = (
        default["dte_std_m"].as_f64().unwrap(),
        point["dte_std_m"].as_f64().unwrap(),
    );
    eprintln!("std averaged {a}, point-sampled {p}");
    assert!((a - p).abs() > 1e-3 * a, "std {a} vs {p}");
    let bytes = std::fs::read(&log).unwrap();
    assert!(String::from_utf8_lossy(&bytes).contains("\"point_sampled_table\":true"));
}

fn read_labels(path: &Path) -> DataFrame {
    ParquetReader::new(std::fs::File::open(path).unwrap())
        .finish()
        .unwrap()
}

#[test]
fn generate_writes_logs_and_labels_and_reports_a_bad_point() {
    let dir = test_dir("generate");
    let sweep = dir.join("tiny.toml");
    let base = root().join(HEALTHY);
    // 2 shifts x 2 speeds; 30000 rpm meshes at 11 kHz, so 50 kHz is below 2 x 3 x 11 kHz and
    // those two points must fail while the other two are written.
    std::fs::write(
        &sweep,
        format!(
            "name = \"tiny\"\nbase = \"{}\"\nseed = 5\nduration_s = 0.2\n\n[grid]\n\
             pinion_shift = [0.0, 0.2]\nspeed_rpm = [1500.0, 30000.0]\n",
            base.display()
        ),
    )
    .unwrap();
    let run = |out: &Path| {
        gearcm()
            .arg("generate")
            .arg("--sweep")
            .arg(&sweep)
            .arg("--out")
            .arg(out)
            .arg("--json")
            .output()
            .unwrap()
    };
    let out_a = dir.join("a");
    let output = run(&out_a);
    let v = json_of(&output);
    let logs = v["logs"].as_array().unwrap();
    assert_eq!(logs.len(), 2, "{v}");
    let failed = v["failed"].as_array().unwrap();
    assert_eq!(failed.len(), 2, "{v}");
    for f in failed {
        assert!(
            f["error"].as_str().unwrap().contains("sample_rate_hz"),
            "{f}"
        );
    }
    assert!(String::from_utf8_lossy(&output.stderr).contains("log-0001.mcap"));

    let df = read_labels(&out_a.join("labels.parquet"));
    assert_eq!(df.height(), 4);
    let strs = |name: &str| -> Vec<String> {
        let ca = df.column(name).unwrap().str().unwrap();
        (0..ca.len())
            .map(|i| ca.get(i).unwrap_or("").to_string())
            .collect()
    };
    let f64s = |name: &str| -> Vec<f64> {
        let ca = df.column(name).unwrap().f64().unwrap();
        (0..ca.len())
            .map(|i| ca.get(i).unwrap_or(f64::NAN))
            .collect()
    };
    // Grid order: pinion shift outer, speed inner; seeds 5, 6, 7, 8.
    assert_eq!(
        strs("file"),
        [
            "log-0000.mcap",
            "log-0001.mcap",
            "log-0002.mcap",
            "log-0003.mcap"
        ]
    );
    assert_eq!(strs("status"), ["ok", "failed", "ok", "failed"]);
    assert_eq!(strs("label"), ["healthy"; 4]);
    assert_eq!(f64s("pinion_shift"), [0.0, 0.0, 0.2, 0.2]);
    assert_eq!(f64s("speed_rpm"), [1500.0, 30000.0, 1500.0, 30000.0]);
    let seed_col = df.column("seed").unwrap().u64().unwrap();
    let seeds: Vec<u64> = (0..seed_col.len())
        .map(|i| seed_col.get(i).unwrap())
        .collect();
    assert_eq!(seeds, [5, 6, 7, 8]);
    assert!(out_a.join("log-0000.mcap").exists());
    assert!(!out_a.join("log-0001.mcap").exists());

    // The same sweep gives the same logs, byte for byte.
    let out_b = dir.join("b");
    json_of(&run(&out_b));
    for name in ["log-0000.mcap", "log-0002.mcap"] {
        assert!(
            std::fs::read(out_a.join(name)).unwrap() == std::fs::read(out_b.join(name)).unwrap(),
            "{name} differs between two runs of the same sweep"
        );
    }
}

#[test]
fn python_reader_reads_a_simulated_log() {
    let Some(python) = crate::support::reference_python("python_reader_reads_a_simulated_log")
    else {
        return;
    };
    let dir = test_dir("python");
    let log = dir.join("sim.mcap");
    let v = json_of(&simulate(
        Path::new(HEALTHY),
        &log,
        &["--duration-s", "0.25", "--seed", "9"],
    ));
    let script = root().join("tests/python/read_mcap.py");
    let output = Command::new(&python)
        .arg(&script)
        .arg(&log)
        .arg("--samples")
        .output()
        .unwrap_or_else(|e| panic!("cannot run {python}: {e}"));
    assert!(
        output.status.success(),
        "read_mcap.py failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let seen: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let meta = &seen["metadata"]["gearcm"];
    assert_eq!(meta["label"], "healthy");
    assert_eq!(meta["seed"], "9");
    assert_eq!(
        meta["gear"].as_str().unwrap(),
        std::fs::read_to_string(root().join("datasets/gears/spur-22-133.toml")).unwrap()
    );
    assert_eq!(meta["gearcm_version"], env!("CARGO_PKG_VERSION"));

    // What gearcm wrote, read back by gearcm's reader, against what the official reader saw.
    let reader = LogReader::open(&log).unwrap();
    let mut written: Vec<Vec<u32>> = vec![Vec::new(); reader.channels().len()];
    for block in reader.blocks().unwrap() {
        let block = block.unwrap();
        written[block.channel].extend(block.samples.iter().map(|s| s.to_bits()));
    }
    let topics = seen["topics"].as_object().unwrap();
    for topic in ["/vibration/housing", "/tacho", "/dte", "/mesh_force"] {
        let t = &topics[topic];
        // 0.25 s at 50 kHz.
        assert_eq!(t["samples"].as_u64().unwrap(), 12_500, "{topic}");
        assert_eq!(v["samples"], 12_500);
        assert_eq!(
            t["sample_rates_hz"],
            serde_json::json!([50_000.0]),
            "{topic}"
        );
        let bits: Vec<u32> = serde_json::from_value(t["samples_f32_bits"].clone()).unwrap();
        let index = reader.channel_index(topic).unwrap();
        assert!(bits == written[index], "{topic}: samples differ");
    }
}
