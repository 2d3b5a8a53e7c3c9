//! The operating point of inputs from the outside: `--manifest` and `--load` on `features`
//! (the `load`, `load_unit`, `speed_rpm`, `asset_id`, label and UTC columns) and the errors of
//! bad manifests, which name the manifest, the line and the value and write nothing.
//!
//! The input is the committed `tests/data/features_cli/tone.csv.gz` (two channels `flawed` and
//! `tone`, two windows of 1 s at 1000 Hz; see `features_cli`).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn tone_csv() -> PathBuf {
    root().join("tests/data/features_cli/tone.csv.gz")
}

fn tmp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gearcm-operating-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn features(extra: &[&str], out: &Path) -> Output {
    let tone = tone_csv();
    let mut args: Vec<&std::ffi::OsStr> = vec![
        "features".as_ref(),
        tone.as_os_str(),
        "--sample-rate-hz".as_ref(),
        "1000".as_ref(),
        "--out".as_ref(),
        out.as_os_str(),
    ];
    args.extend(extra.iter().map(|a| std::ffi::OsStr::new(*a)));
    Command::new(env!("CARGO_BIN_EXE_gearcm"))
        .current_dir(root())
        .args(args)
        .output()
        .unwrap()
}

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

#[test]
fn a_manifest_gives_every_window_its_operating_point() {
    let dir = tmp_dir("manifest");
    let manifest = dir.join("m.csv");
    // Matched by file name; the start time is 2024-05-01T12:00:00Z = 1714564800 s after the
    // epoch (`date -u -d 2024-05-01T12:00:00Z +%s`).
    std::fs::write(
        &manifest,
        "file,load,load_unit,speed_rpm,asset_id,label,start_time_utc\n\
         tone.csv.gz,40,%,1500,gearbox-7,healthy,2024-05-01T12:00:00Z\n",
    )
    .unwrap();
    let out = dir.join("f.csv");
    let o = features(&["--manifest", manifest.to_str().unwrap()], &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rows = read_csv(&out);
    assert_eq!(rows.len(), 4);
    for r in &rows {
        assert_eq!(r["load"].parse::<f64>().unwrap(), 40.0);
        assert_eq!(r["load_unit"], "%");
        assert_eq!(r["asset_id"], "gearbox-7");
        assert_eq!(r["label"], "healthy");
        assert_eq!(r["schema_version"], "4");
        // No tacho, no --shaft-hz and no tooth counts: the tone's line is what tacholess
        // detection finds, so the speed is measured where it finds one and the manifest's
        // 1500 rpm only where it does not.
        let speed: f64 = r["speed_rpm"].parse().unwrap();
        let shaft: Option<f64> = r["shaft_frequency_hz"].parse().ok();
        match shaft {
            Some(f) if f.is_finite() => assert_eq!(speed, f * 60.0),
            _ => assert_eq!(speed, 1500.0),
        }
        let t: f64 = r["window_start_s"].parse().unwrap();
        let utc: i64 = r["window_start_utc_us"].parse().unwrap();
        assert_eq!(utc, 1_714_564_800_000_000 + (t * 1e6) as i64);
    }
}

#[test]
fn load_sets_one_load_and_shaft_hz_the_measured_speed() {
    let dir = tmp_dir("load");
    let out = dir.join("f.csv");
    let o = features(
        &["--load", "55.5", "--load-unit", "kW", "--shaft-hz", "2"],
        &out,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for r in read_csv(&out) {
        assert_eq!(r["load"].parse::<f64>().unwrap(), 55.5);
        assert_eq!(r["load_unit"], "kW");
        // --shaft-hz 2: 2 rev/s = 120 rpm, exact in f64.
        assert_eq!(r["speed_rpm"].parse::<f64>().unwrap(), 120.0);
        assert_eq!(r["load_nm"], "");
    }
}

#[test]
fn bad_manifests_name_the_manifest_the_line_and_the_value_and_write_nothing() {
    let dir = tmp_dir("bad");
    let out = dir.join("f.csv");
    std::fs::write(&out, "kept").unwrap();
    let cases: [(&str, &str, &[&str]); 6] = [
        (
            "file,load\ntone.csv.gz,heavy\n",
            "line 2",
            &["load", "`heavy`"],
        ),
        (
            "file,load\ntone.csv.gz,1\ntone.csv.gz,2\n",
            "line 3",
            &["already given on line 2"],
        ),
        (
            "file,load\ntone.csv.gz,1\nother.csv,2\n",
            "line 3",
            &["`other.csv`", "matches no input"],
        ),
        ("file,load\n", "no row for the input", &["tone.csv.gz"]),
        (
            "file,load,torque\ntone.csv.gz,1,2\n",
            "line 1",
            &["unknown manifest column `torque`"],
        ),
        (
            "file,load,start_time_utc\ntone.csv.gz,1,yesterday\n",
            "line 2",
            &["start_time_utc", "`yesterday`"],
        ),
    ];
    for (i, (text, at, words)) in cases.iter().enumerate() {
        let manifest = dir.join(format!("m{i}.csv"));
        std::fs::write(&manifest, text).unwrap();
        let o = features(&["--manifest", manifest.to_str().unwrap()], &out);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "case {i} passed");
        assert!(err.contains(manifest.to_str().unwrap()), "case {i}: {err}");
        assert!(err.contains(at), "case {i}: {err}");
        for w in *words {
            assert!(err.contains(w), "case {i}: `{w}` not in {err}");
        }
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "kept", "case {i}");
    }
}
