//! GFD leave-one-load-out with a baseline that follows the load: for each of the four loads,
//! a baseline from the three other healthy files (`--condition load`, loads from the shipped
//! manifest `datasets/gfd/manifest.csv`), then the held-out healthy file and the broken file
//! at that load. These are the commands of the chapter `gearcm::validation::gfd_load`.
//!
//! Asserted: at the extrapolated loads (0 and 90 %, outside the other three) both files are
//! `outside_baseline_range` on every channel, never `ok` and never a deviation; at the
//! interpolated loads (30 and 60 %) both are judged, the broken file is flagged and scores above
//! the healthy one, and so does its channel `a1` (the chapter's table: a1 AUC 1.0 over the two
//! loads). The healthy files are not asserted `ok`: at the fixed alert level 4 they are flagged
//! too (scores 4.12 and 4.04), which the chapter says.
//!
//! Runs when `GEARCM_GFD_DIR` names the folder of the eight GFD `*.csv.gz` files (the NREL/OpenEI
//! "Gearbox Fault Diagnosis Data" set, also on Kaggle); in CI an unset variable or a folder
//! without the files fails (`support::gfd_dir`).

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::support::{GFD_FILES, gfd_dir, json};

fn gearcm(work: &Path, args: &[&str]) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_gearcm"))
        .current_dir(work)
        .args(args)
        .arg("--json")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "gearcm {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    json(&out)
}

/// The shipped manifest's header and the row of `file` (each `features` call gets the
/// manifest of its own input).
fn manifest_of(file: &str) -> String {
    let all = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("datasets/gfd/manifest.csv"),
    )
    .unwrap();
    let mut lines = all.lines();
    let header = lines.next().unwrap();
    let row = lines
        .find(|l| l.starts_with(&format!("{file}.csv.gz,")))
        .unwrap_or_else(|| panic!("{file} not in datasets/gfd/manifest.csv"));
    format!("{header}\n{row}\n")
}

fn log<'a>(compared: &'a serde_json::Value, name: &str) -> &'a serde_json::Value {
    compared["logs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| {
            l["file"]
                .as_str()
                .unwrap()
                .ends_with(&format!("{name}.csv.gz"))
        })
        .unwrap()
}

fn channel<'a>(log: &'a serde_json::Value, name: &str) -> &'a serde_json::Value {
    log["channels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["channel"] == name)
        .unwrap()
}

#[test]
fn leave_one_load_out_interpolates_and_refuses_to_extrapolate() {
    let Some(dir) = gfd_dir("gfd_load") else {
        return;
    };
    let work = std::env::temp_dir().join(format!("gearcm-gfd-load-{}", std::process::id()));
    std::fs::create_dir_all(work.join("gfd")).unwrap();
    for f in GFD_FILES {
        let m = format!("gfd/{f}.manifest.csv");
        std::fs::write(work.join(&m), manifest_of(f)).unwrap();
        let log = dir.join(format!("{f}.csv.gz"));
        gearcm(
            &work,
            &[
                "features",
                log.to_str().unwrap(),
                "--sample-rate-hz",
                "12800",
                "--manifest",
                &m,
                "--out",
                &format!("gfd/{f}.csv"),
            ],
        );
    }
    for held in [0, 30, 60, 90] {
        let mut args: Vec<String> = vec!["baseline".into()];
        for l in [0, 30, 60, 90].into_iter().filter(|l| *l != held) {
            args.push(format!("gfd/h30hz{l}.csv"));
        }
        let b = format!("gfd/b{held}.json");
        args.extend([
            "--condition".into(),
            "load".into(),
            "--out".into(),
            b.clone(),
        ]);
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        gearcm(&work, &a);
        let (h, k) = (format!("h30hz{held}"), format!("b30hz{held}"));
        let c = gearcm(
            &work,
            &[
                "compare",
                &format!("gfd/{h}.csv"),
                &format!("gfd/{k}.csv"),
                "--baseline",
                &b,
                "--out",
                &format!("gfd/f{held}.csv"),
            ],
        );
        let (healthy, broken) = (log(&c, &h), log(&c, &k));
        if held == 0 || held == 90 {
            for l in [healthy, broken] {
                assert_eq!(l["finding"], "outside_baseline_range", "{held} %: {l}");
                assert_eq!(l["status"], "alert");
                for ch in l["channels"].as_array().unwrap() {
                    assert_eq!(ch["finding"], "outside_baseline_range", "{held} %: {ch}");
                    assert_eq!(ch["analysed"], false);
                }
            }
        } else {
            assert_eq!(healthy["analysed"], true);
            assert_eq!(broken["analysed"], true);
            assert_ne!(broken["status"], "ok", "{held} %: {broken}");
            let score = |v: &serde_json::Value| v["score"].as_f64().unwrap();
            assert!(score(broken) > score(healthy), "{held} %");
            assert!(
                score(channel(broken, "a1")) > score(channel(healthy, "a1")),
                "{held} %: a1"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&work);
}
