//! `gearcm baseline`, `compare`, `report` and `study detection` from the outside (`demo`:
//! `installed.rs`).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use crate::support::json;

fn gearcm() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gearcm"))
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gearcm-compare-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn run(args: &[&str]) -> Output {
    gearcm().current_dir(root()).args(args).output().unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Two healthy 3 s logs (new seeds) and a 2 mm crack log, their features and a baseline from
/// the healthy ones, built once for all tests. Returns (baseline, crack log, healthy features).
fn fixture() -> (PathBuf, PathBuf, PathBuf) {
    static FIXTURE: std::sync::OnceLock<(PathBuf, PathBuf, PathBuf)> = std::sync::OnceLock::new();
    FIXTURE.get_or_init(build_fixture).clone()
}

fn build_fixture() -> (PathBuf, PathBuf, PathBuf) {
    let mut logs = Vec::new();
    for (name, scenario, seed) in [
        ("h1.mcap", "datasets/scenarios/seed000-healthy.toml", "11"),
        ("h2.mcap", "datasets/scenarios/seed000-healthy.toml", "12"),
        (
            "crack.mcap",
            "datasets/scenarios/seed000-crack-2mm.toml",
            "13",
        ),
    ] {
        let out = tmp(name);
        let o = run(&[
            "simulate",
            "--scenario",
            scenario,
            "--seed",
            seed,
            "--duration-s",
            "3",
            "--out",
            s(&out),
            "--json",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        logs.push(out);
    }
    let features = tmp("healthy.csv");
    let o = run(&[
        "features",
        s(&logs[0]),
        s(&logs[1]),
        "--window-s",
        "0.5",
        "--out",
        s(&features),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let baseline = tmp("baseline.json");
    let o = run(&[
        "baseline",
        s(&features),
        "--gear",
        "datasets/gears/spur-22-133.toml",
        "--out",
        s(&baseline),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j = json(&o);
    // `rows` is the number of windows in the table.
    let rows = j["rows"].as_u64().unwrap();
    let table = std::fs::read_to_string(&features).unwrap();
    assert_eq!(
        rows as usize,
        table.lines().count() - 1,
        "rows = table rows"
    );
    assert_eq!(j["kind"], "data-driven");
    assert_eq!(j["schema_version"], 2);
    (baseline, logs[2].clone(), features)
}

#[test]
fn baseline_compare_and_report_end_to_end() {
    let (baseline, crack, features) = fixture();
    // Fewer than 10 windows per bin: the warning is stated in the baseline.
    let b: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&baseline).unwrap()).unwrap();
    assert_eq!(b["gear"]["pinion_teeth"], 22);
    assert!(!b["bins"].as_array().unwrap().is_empty());

    // The healthy table against itself: nothing flagged; the crack log: flagged, with a
    // diagnosis naming the pinion; --fail-on alert -> exit 1.
    let flags = tmp("flags.parquet");
    let o = run(&[
        "compare",
        s(&features),
        s(&crack),
        "--window-s",
        "0.5",
        "--baseline",
        s(&baseline),
        "--out",
        s(&flags),
        "--fail-on",
        "alert",
        "--json",
    ]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let j = json(&o);
    let logs = j["logs"].as_array().unwrap();
    assert_eq!(
        logs.len(),
        3,
        "two healthy logs (from the table) and the crack log"
    );
    for l in logs {
        for key in ["file", "status", "score", "diagnosis"] {
            assert!(l.get(key).is_some(), "{key} missing in {l}");
        }
        let file = l["file"].as_str().unwrap();
        if file.ends_with("crack.mcap") {
            assert_ne!(l["status"], "ok", "{l}");
            assert_eq!(l["finding"], "root_crack", "{l}");
            assert_eq!(l["gear"], "pinion", "{l}");
        } else {
            assert_eq!(l["status"], "ok", "{l}");
        }
    }
    assert!(flags.is_file());
    // Without --fail-on the exit code is 0.
    let o = run(&[
        "compare",
        s(&crack),
        "--window-s",
        "0.5",
        "--baseline",
        s(&baseline),
        "--out",
        s(&tmp("flags2.csv")),
    ]);
    assert_eq!(o.status.code(), Some(0));

    // The report: one self-contained HTML file.
    let html = tmp("report.html");
    let o = run(&[
        "report",
        s(&crack),
        "--window-s",
        "0.5",
        "--baseline",
        s(&baseline),
        "--out",
        s(&html),
        "--mcap-dir",
        s(&tmp("analysis")),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j = json(&o);
    assert_eq!(j["path"], s(&html));
    let text = std::fs::read_to_string(&html).unwrap();
    assert!(text.contains("id=\"summary\"") && text.contains("crack.mcap"));
    assert!(!text.contains("<script") && !text.contains("http://") && !text.contains("https://"));
    assert_eq!(j["analysis_logs"].as_array().unwrap().len(), 1);
}

#[test]
fn unreadable_input_is_flagged_never_ok() {
    let (baseline, _, _) = fixture();
    let bad = tmp("garbage.mcap");
    std::fs::write(&bad, b"not an mcap file").unwrap();
    let o = run(&[
        "compare",
        s(&bad),
        "--baseline",
        s(&baseline),
        "--out",
        s(&tmp("flags-bad.csv")),
        "--fail-on",
        "alert",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(1));
    let j = json(&o);
    let l = &j["logs"][0];
    assert_eq!(l["status"], "alert");
    assert_eq!(l["analysed"], false);
    assert!(l["diagnosis"].as_str().unwrap().starts_with("Not analysed"));
}

#[test]
fn bad_baselines_and_tables_are_errors_naming_the_file() {
    let (baseline, crack, _) = fixture();
    // Another schema version.
    let text = std::fs::read_to_string(&baseline).unwrap();
    let old = tmp("old-baseline.json");
    std::fs::write(
        &old,
        text.replacen("\"schema_version\": 2", "\"schema_version\": 99", 1),
    )
    .unwrap();
    let o = run(&[
        "compare",
        s(&crack),
        "--baseline",
        s(&old),
        "--out",
        s(&tmp("f.csv")),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("old-baseline.json") && err.contains("99"),
        "{err}"
    );
    // A table without the feature-table columns.
    let t = tmp("not-features.csv");
    std::fs::write(&t, "a,b\n1,2\n").unwrap();
    let o = run(&["baseline", s(&t), "--out", s(&tmp("b2.json"))]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("not-features.csv") && err.contains("`file`"),
        "{err}"
    );
    // A baseline of another gear pair: the 19/48 pair against the seed pair's baseline.
    let o = run(&[
        "compare",
        s(&crack),
        "--gear",
        "datasets/gears/spur-19-48.toml",
        "--baseline",
        s(&baseline),
        "--out",
        s(&tmp("f2.csv")),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("19/48") && err.contains("22/133"), "{err}");
    // No input at all.
    let o = run(&["baseline", "--out", s(&tmp("b3.json"))]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn model_based_baseline_from_the_scenario() {
    let out = tmp("model.json");
    let o = run(&[
        "baseline",
        "--model",
        "--scenario",
        "datasets/scenarios/seed000-healthy.toml",
        "--runs",
        "3",
        "--duration-s",
        "1.1",
        "--window-s",
        "0.5",
        "--out",
        s(&out),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j = json(&o);
    assert_eq!(j["kind"], "model-based");
    // 3 runs x 2 windows of 0.5 s in 1.0 s of log (1.1 s less the 0.1 s transient).
    assert_eq!(j["rows"], 6);
    // 6 windows < 10: stated.
    assert!(!j["warnings"].as_array().unwrap().is_empty());
    let b: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(b["model"]["runs"], "3");
    assert_eq!(b["gear"]["gear_teeth"], 133);
}

/// One row of the detection study's Markdown table.
struct DetectionRow {
    class: String,
    logs: f64,
    flagged: f64,
    /// (finding, count), in the table's column order.
    findings: Vec<(String, f64)>,
}

/// The rows of the detection study's Markdown table.
fn detection_rows(table: &str) -> Vec<DetectionRow> {
    let cells = |l: &str| -> Vec<String> {
        l.trim()
            .trim_matches('|')
            .split('|')
            .map(|c| c.trim().to_string())
            .collect()
    };
    let mut lines = table.lines().filter(|l| l.starts_with('|'));
    let header = cells(lines.next().expect("a table header"));
    lines
        .skip(1)
        .map(|l| {
            let c = cells(l);
            let num = |s: &str| s.split_whitespace().next().unwrap().parse::<f64>().unwrap();
            let findings = header[3..]
                .iter()
                .zip(&c[3..])
                .map(|(h, v)| (h.clone(), num(v)))
                .collect();
            DetectionRow {
                class: c[0].clone(),
                logs: num(&c[1]),
                flagged: num(&c[2]),
                findings,
            }
        })
        .collect()
}

#[test]
fn detection_study_meets_the_acceptance_rates() {
    // The acceptance criteria: at least 95 % of logs with a root crack of half the
    // crack range or deeper flagged, at most 2 % of healthy logs, on seeds, noise levels and
    // operating points the baseline never saw (100 healthy and 40 deep-crack logs at --scale 1).
    // The table printed is also the one of the chapter gearcm::validation::detection.
    let o = run(&["study", "detection"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = String::from_utf8(o.stdout).unwrap();
    crate::validation_docs::check_block("detection", "study detection", &table);
    let rows = detection_rows(&table);
    let row = |class: &str| {
        rows.iter()
            .find(|r| r.class == class)
            .unwrap_or_else(|| panic!("no row {class} in\n{table}"))
    };
    let rate = |class: &str| row(class).flagged / row(class).logs;
    let (healthy, deep) = (rate("healthy"), rate("crack >= half range"));
    assert!(healthy <= 0.02, "healthy flagged {healthy}");
    assert!(deep >= 0.95, "deep cracks flagged {deep}");
    // Cracks, spalls and modification deviations are told apart: each class gets its own
    // finding in at least this share of its logs (bounds of ours on the confusion table, not
    // the issue's). Spalls: 75 %: with three times the logs (`gearcm study detection --scale
    // 3`, 60 spalls) the share named `spall` is 75 %, while one draw of 20 can give 17 of 20,
    // so a bound of 85 % would pass by luck. Cracks and modifications: 85 % (100 % and 98 % at
    // --scale 3).
    for (class, finding, share) in [
        ("crack >= half range", "root_crack", 0.85),
        ("spall", "spall", 0.75),
        ("modification", "modification_deviation", 0.85),
    ] {
        let r = row(class);
        let n = r.logs;
        let right = r.findings.iter().find(|f| f.0 == finding).unwrap().1;
        assert!(
            right / n >= share,
            "{class}: {right} of {n} named {finding}"
        );
    }
}
