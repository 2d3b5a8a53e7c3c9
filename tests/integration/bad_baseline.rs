//! Verdicts that say when they cannot judge (issue 15): a baseline records what its features
//! depend on (sampling rate, window length, tooth counts, feature set and layout) and `compare`
//! leaves a log outside it unanalysed with the reason; a baseline edited into nonsense (a
//! monitored feature deleted, a negative MAD, an unknown key) is refused on reading, naming the
//! file, the key and the value.
//!
//! Expected values: the statistics of hand-built windows (medians and MADs of small integer
//! sets, worked out in the comments), the rates and window lengths the test itself sets, and
//! the JSON paths of the keys it edits.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use gearcm::baseline::{Baseline, BaselineKind, BaselineOptions, FeatureRecord, FeatureSet};
use gearcm::features::{FeatureRow, WindowFeatures};
use gearcm::io::baseline_file::{read_baseline, write_baseline};

use crate::support::json;

fn test_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("bad_baseline-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn run(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gearcm"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

/// Twelve windows of channel `a` at 25 Hz shaft speed, 50 kHz, 1 s windows: rms 1..=12
/// (median 6.5, MAD 3), kurtosis 3.
fn healthy_set() -> FeatureSet {
    let n = WindowFeatures::NAMES;
    let names = vec![
        n.rms.to_string(),
        n.kurtosis.to_string(),
        n.samples_used.to_string(),
        FeatureRow::NAMES.sample_rate_hz.to_string(),
    ];
    let records = (0..12)
        .map(|i| FeatureRecord {
            file: "h.mcap".into(),
            channel: "a".into(),
            unit: "m/s^2".into(),
            window_start_s: i as f64,
            shaft_hz: Some(25.0),
            load_nm: None,
            load: None,
            load_unit: String::new(),
            values: vec![1.0 + i as f64, 3.0, 50_000.0, 50_000.0],
        })
        .collect();
    FeatureSet { names, records }
}

fn written_baseline(dir: &Path) -> (PathBuf, serde_json::Value) {
    let b = Baseline::build(
        &healthy_set(),
        BaselineKind::DataDriven,
        BaselineOptions::default(),
        None,
        vec!["h.mcap".into()],
    )
    .unwrap();
    // The basis the windows give: 50 kHz, 50,000 samples (1 s), no tooth counts; rms and
    // kurtosis have statistics (samples_used and sample_rate_hz are bookkeeping).
    assert_eq!(b.basis.channels.len(), 1);
    assert_eq!(b.basis.channels[0].sample_rate_hz, Some(50_000.0));
    assert_eq!(b.basis.channels[0].window_samples, Some(50_000));
    assert_eq!(b.basis.channels[0].window_s, Some(1.0));
    assert_eq!(b.basis.feature_set, ["kurtosis", "rms"]);
    assert_eq!(b.bins[0].features["rms"].median, 6.5);
    assert_eq!(b.bins[0].features["rms"].mad, 3.0);
    let path = dir.join("b.json");
    write_baseline(&b, &path).unwrap();
    let value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(
        read_baseline(&path).unwrap(),
        b,
        "a written baseline reads back"
    );
    (path, value)
}

/// The message of reading `value` written to `name`.
fn read_error(dir: &Path, name: &str, value: &serde_json::Value) -> String {
    let path = dir.join(name);
    std::fs::write(&path, serde_json::to_string_pretty(value).unwrap()).unwrap();
    let e = read_baseline(&path).expect_err("an edited baseline must be refused");
    gearcm::pipeline::one_line(&e)
}

#[test]
fn edited_baselines_are_refused_naming_file_key_and_value() {
    // Before: `gearcm compare log.mcap --baseline edited.json --out f.csv` judged `ok` with a
    // baseline whose rms statistics were deleted, whose MAD was negative or which held a key
    // gearcm does not know.
    let dir = test_dir("edited");
    let (_, good) = written_baseline(&dir);

    let mut deleted = good.clone();
    deleted["bins"][0]["features"]
        .as_object_mut()
        .unwrap()
        .remove("rms");
    let e = read_error(&dir, "deleted.json", &deleted);
    assert!(
        e.contains("deleted.json") && e.contains("`bins[0].features.rms` = missing"),
        "{e}"
    );

    let mut negative = good.clone();
    negative["bins"][0]["features"]["kurtosis"]["mad"] = serde_json::json!(-0.5);
    let e = read_error(&dir, "negative.json", &negative);
    assert!(
        e.contains("negative.json")
            && e.contains("`bins[0].features.kurtosis.mad` = -0.5")
            && e.contains("never negative"),
        "{e}"
    );

    let mut unknown = good.clone();
    unknown["bins"][0]["thresholds"] = serde_json::json!({ "rms": 99 });
    let e = read_error(&dir, "unknown.json", &unknown);
    assert!(
        e.contains("unknown.json") && e.contains("unknown field `thresholds`"),
        "{e}"
    );

    let mut top = good.clone();
    top["sample_rate"] = serde_json::json!(100_000);
    let e = read_error(&dir, "top.json", &top);
    assert!(
        e.contains("top.json") && e.contains("unknown field `sample_rate`"),
        "{e}"
    );

    let mut disorder = good.clone();
    disorder["bins"][0]["features"]["rms"]["q95"] = serde_json::json!(0.0);
    let e = read_error(&dir, "disorder.json", &disorder);
    assert!(e.contains("`bins[0].features.rms.median` = 6.5"), "{e}");
}

/// A copy of the bundled healthy scenario at `fs_hz`, 1 s long, written into `dir`.
fn scenario_at(dir: &Path, fs_hz: f64) -> PathBuf {
    let text = std::fs::read_to_string(root().join("datasets/scenarios/seed000-healthy.toml"))
        .unwrap()
        .replace(
            "gear_file = \"../gears/spur-22-133.toml\"",
            &format!(
                "gear_file = {:?}",
                root()
                    .join("datasets/gears/spur-22-133.toml")
                    .display()
                    .to_string()
            ),
        )
        .replace(
            "sample_rate_hz = 50000.0",
            &format!("sample_rate_hz = {fs_hz:.1}"),
        )
        .replace("duration_s = 2.0", "duration_s = 1.0");
    assert!(text.contains(&format!("sample_rate_hz = {fs_hz:.1}")));
    let path = dir.join(format!("healthy-{fs_hz}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn log_at_another_rate_or_window_is_unanalysed_with_the_reason() {
    // Before (issue 15): a healthy log recorded at 100 kHz compared with a 50 kHz baseline was
    // `danger` (score 59, modification_deviation) with no word about the rate:
    //   gearcm simulate --scenario healthy-100k.toml --out h100k.mcap
    //   gearcm baseline --model --scenario healthy-50k.toml --runs 2 --duration-s 1 --window-s 0.5 --out b50k.json
    //   gearcm compare h100k.mcap --window-s 0.5 --baseline b50k.json --out f.csv --json
    let dir = test_dir("rate");
    let s50 = scenario_at(&dir, 50_000.0);
    let s100 = scenario_at(&dir, 100_000.0);
    let sim = |scenario: &Path, out: &str| {
        let o = run(
            &dir,
            &[
                "simulate",
                "--scenario",
                scenario.to_str().unwrap(),
                "--seed",
                "7",
                "--out",
                out,
            ],
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    sim(&s100, "h100k.mcap");
    sim(&s50, "h50k.mcap");
    let o = run(
        &dir,
        &[
            "baseline",
            "--model",
            "--scenario",
            s50.to_str().unwrap(),
            "--runs",
            "2",
            "--duration-s",
            "1",
            "--window-s",
            "0.5",
            "--out",
            "b50k.json",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let b: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("b50k.json")).unwrap()).unwrap();
    // What the baseline recorded: the scenario's rate, 0.5 s = 25,000 samples, the seed
    // pair's 22/133 teeth (from the logs' gear text).
    let ch = &b["basis"]["channels"][0];
    assert_eq!(ch["sample_rate_hz"], 50_000.0);
    assert_eq!(ch["window_samples"], 25_000);
    assert_eq!(ch["teeth"], serde_json::json!([22, 133]));

    let compare = |log: &str, window: &str| {
        let o = run(
            &dir,
            &[
                "compare",
                log,
                "--window-s",
                window,
                "--baseline",
                "b50k.json",
                "--out",
                "f.csv",
                "--json",
            ],
        );
        assert!(
            o.status.code().is_some_and(|c| c <= 1),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        json(&o)["logs"][0].clone()
    };
    let l = compare("h100k.mcap", "0.5");
    assert_eq!(l["analysed"], false, "{l}");
    assert_eq!(l["status"], "alert", "{l}");
    let d = l["diagnosis"].as_str().unwrap();
    assert!(d.contains("100000 Hz") && d.contains("50000 Hz"), "{d}");

    // The same rate in windows of 1 s against windows of 0.5 s: not judged either.
    let l = compare("h50k.mcap", "1");
    assert_eq!(l["analysed"], false, "{l}");
    let d = l["diagnosis"].as_str().unwrap();
    assert!(
        d.contains("50000 samples") && d.contains("25000") && d.contains("--window-s 0.5"),
        "{d}"
    );

    // The matching log is judged.
    let l = compare("h50k.mcap", "0.5");
    assert_eq!(l["analysed"], true, "{l}");
}
