//! The model-based baseline and the detection study run simulate -> extract in memory: what a
//! run kept in memory gives the feature stage is what its MCAP log gives, and neither command
//! writes a file it was not asked for (not even in the temporary folder).

use std::path::{Path, PathBuf};
use std::process::Command;

use gearcm::io::scenario::load_scenario;
use gearcm::pipeline::Simulation;
use gearcm::pipeline::baseline::simulate_features;
use gearcm::pipeline::extract::{ExtractSettings, extract_file};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn fresh_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gearcm-in-memory-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn a_run_kept_in_memory_gives_the_features_of_its_log() {
    // Reference: the same run written to an MCAP log and read back by the feature stage (the
    // path `gearcm simulate` + `gearcm features` takes). Every row must be the same, value for
    // value (compared through their Debug text, so that NaN features compare equal), but its
    // `file`.
    let loaded = load_scenario(&root().join("datasets/scenarios/seed000-crack-2mm.toml")).unwrap();
    let mut request = loaded.request();
    request.scenario.signal.duration_s = 0.6;
    let settings = ExtractSettings::windows_of(0.25);
    let (in_memory, _) = simulate_features(request.clone(), "in-memory", &settings).unwrap();

    let dir = fresh_dir("same-features");
    let log = dir.join("run.mcap");
    let plan = request.into_plan().unwrap();
    Simulation::new(&plan).unwrap().write_log(&log).unwrap();
    let from_log = extract_file(&log, &settings).unwrap();

    assert_eq!(in_memory.rows.len(), 2, "0.6 s gives two windows of 0.25 s");
    assert_eq!(in_memory.rows.len(), from_log.rows.len());
    for (a, b) in in_memory.rows.iter().zip(&from_log.rows) {
        let mut a = a.clone();
        a.file = b.file.clone();
        assert_eq!(format!("{a:?}"), format!("{b:?}"));
    }
    assert_eq!(
        in_memory.summary["pinion_teeth"],
        from_log.summary["pinion_teeth"]
    );
    assert_eq!(
        in_memory.summary["details"]["tacho"],
        from_log.summary["details"]["tacho"]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn model_baseline_and_detection_study_write_nothing_but_their_output() {
    let tmpdir = fresh_dir("tmpdir");
    let cwd = fresh_dir("cwd");
    let scenario = root().join("datasets/scenarios/seed000-healthy.toml");
    let gearcm = |args: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_gearcm"))
            .current_dir(&cwd)
            .env("TMPDIR", &tmpdir)
            .args(args)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        o
    };
    gearcm(&[
        "baseline",
        "--model",
        "--scenario",
        scenario.to_str().unwrap(),
        "--runs",
        "2",
        "--duration-s",
        "0.6",
        "--window-s",
        "0.25",
        "--out",
        "b.json",
    ]);
    assert_eq!(entries(&tmpdir), Vec::<String>::new());
    assert_eq!(entries(&cwd), ["b.json"]);
    std::fs::remove_file(cwd.join("b.json")).unwrap();

    // The study at its smallest: 2 fleet runs and one to five runs of each class.
    let o = gearcm(&[
        "study",
        "detection",
        "--scenario",
        scenario.to_str().unwrap(),
        "--scale",
        "0.05",
        "--fleet-logs",
        "2",
        "--json",
    ]);
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // 5 healthy, 2 deep cracks, 1 shallow, 1 spall, 1 broken tooth, 1 + 1 modifications.
    assert_eq!(j["logs"].as_array().unwrap().len(), 12, "{j}");
    assert_eq!(j["fleet_logs"], 2);
    assert_eq!(entries(&tmpdir), Vec::<String>::new());
    assert_eq!(entries(&cwd), Vec::<String>::new());
    let _ = std::fs::remove_dir_all(&tmpdir);
    let _ = std::fs::remove_dir_all(&cwd);
}
