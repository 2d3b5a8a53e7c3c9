//! The geometry's warnings are said once per command, however many sweeps and runs repeat
//! them, and kept in `warnings` of `--json`.

use std::process::Command;

#[test]
fn the_demo_says_the_seed_pair_fit_range_warning_once() {
    // The seed 000 pinion's half root angle (0.1403 rad) lies outside the 0.01..0.12 rad over
    // which Sainsot's fillet-foundation coefficients were fitted (geometry validation); the demo
    // simulates that pair in three sweeps (fleet, faults, modifications).
    let out = std::env::temp_dir().join(format!("gearcm-warnings-{}", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_gearcm"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["demo", "--out", out.to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert_eq!(stderr.matches("Sainsot").count(), 1, "{stderr}");
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let warnings = j["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), 1, "{j}");
    assert_eq!(warnings[0]["code"], "foundation_range");
    assert!(
        warnings[0]["message"]
            .as_str()
            .unwrap()
            .contains("theta_f = 0.1403 rad")
    );
    let _ = std::fs::remove_dir_all(&out);
}
