//! The binary from the outside: `--json` keys, exit codes, output files.

use std::path::{Path, PathBuf};
use std::process::Command;

fn gearcm() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gearcm"))
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gearcm-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn stiffness_json_has_the_interface_keys() {
    // The public interface (README `gearcm stiffness`): the keys `--json` must print.
    let out = gearcm()
        .current_dir(root())
        .args([
            "stiffness",
            "--gear",
            "datasets/gears/spur-22-133.toml",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    for key in [
        "mean_n_per_m",
        "std_n_per_m",
        "min_n_per_m",
        "max_n_per_m",
        "contact_ratio",
        "operating_pressure_angle_deg",
        "centre_distance_mm",
    ] {
        assert!(v[key].is_number(), "{key}");
    }
    // Closed form for the standard pair: a = m (z1 + z2) / 2 = 387.5 mm at 20 degrees.
    assert!((v["centre_distance_mm"].as_f64().unwrap() - 387.5).abs() < 1e-9);
}

#[test]
fn stiffness_writes_csv_and_parquet_curves() {
    for ext in ["csv", "parquet"] {
        let path = tmp(&format!("k.{ext}"));
        let out = gearcm()
            .current_dir(root())
            .args([
                "stiffness",
                "--gear",
                "datasets/gears/spur-22-133.toml",
                "--positions",
                "50",
                "--revolution",
                "--out",
            ])
            .arg(&path)
            .arg("--json")
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        // 50 positions per mesh period over 22 mesh periods of the pinion revolution.
        assert_eq!(v["positions"], 50 * 22);
        assert!(path.exists());
        if ext == "csv" {
            let text = std::fs::read_to_string(&path).unwrap();
            let mut lines = text.lines();
            let header = lines.next().unwrap();
            assert!(
                header.starts_with("pinion_angle_deg,mesh_stiffness_n_per_m"),
                "{header}"
            );
            assert!(header.contains("pair0_load_share"));
            assert_eq!(lines.count(), 1100);
        }
    }
}

#[test]
fn bad_input_exits_2_naming_the_file_and_value() {
    let missing = gearcm()
        .args(["stiffness", "--gear", "no/such/gear.toml"])
        .output()
        .unwrap();
    assert_eq!(missing.status.code(), Some(2));
    let err = String::from_utf8_lossy(&missing.stderr);
    assert!(
        err.contains("no/such/gear.toml") && err.lines().count() == 1,
        "{err}"
    );
    let bad = gearcm()
        .current_dir(root())
        .args([
            "stiffness",
            "--gear",
            "datasets/gears/spur-22-133.toml",
            "--pinion-shift",
            "-0.5",
        ])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains("spur-22-133.toml") && err.contains("tip interference"),
        "{err}"
    );
    assert!(!Path::new("k.csv").exists());
}
