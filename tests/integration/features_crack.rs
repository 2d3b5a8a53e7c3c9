//! Issue 4 on generated logs: a pinion root crack raises FM4, NA4 and SER of the pinion
//! (the cracked gear) above the healthy values at the same operating point.

use std::path::PathBuf;
use std::process::Command;

fn gearcm(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_gearcm"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .arg("--json")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn root_crack_raises_fm4_na4_and_ser_of_the_cracked_gear() {
    // Physics: a cracked pinion tooth softens the mesh once per pinion revolution, which puts
    // an impulse in the pinion TSA's difference signal (FM4 and NA4 rise above the healthy
    // level) and pinion-shaft sidebands around the mesh harmonic (SER rises). Same scenario
    // (1500 rpm, 500 N m, same seed and noise) but for the 2 mm crack on pinion tooth 0.
    let dir = std::env::temp_dir().join(format!("gearcm-crack-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = |n: &str| -> PathBuf { dir.join(n) };
    let (h, c, f) = (p("healthy.mcap"), p("cracked.mcap"), p("features.csv"));
    gearcm(&[
        "simulate",
        "--scenario",
        "datasets/scenarios/seed000-healthy.toml",
        "--out",
        h.to_str().unwrap(),
    ]);
    gearcm(&[
        "simulate",
        "--scenario",
        "datasets/scenarios/seed000-crack-2mm.toml",
        "--out",
        c.to_str().unwrap(),
    ]);
    gearcm(&[
        "features",
        h.to_str().unwrap(),
        c.to_str().unwrap(),
        "--out",
        f.to_str().unwrap(),
    ]);
    let mut reader = csv::Reader::from_path(&f).unwrap();
    let header = reader.headers().unwrap().clone();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("{name}"))
    };
    let (file, channel, fm4, na4, ser) = (
        col("file"),
        col("channel"),
        col("fm4"),
        col("na4"),
        col("ser_h1"),
    );
    let mut values: Vec<(bool, [f64; 3])> = Vec::new();
    for r in reader.records() {
        let r = r.unwrap();
        if !r[channel].starts_with("/vibration/") {
            continue;
        }
        let v = |i: usize| r[i].parse::<f64>().unwrap();
        values.push((r[file].contains("cracked"), [v(fm4), v(na4), v(ser)]));
    }
    let healthy: Vec<_> = values.iter().filter(|v| !v.0).map(|v| v.1).collect();
    let cracked: Vec<_> = values.iter().filter(|v| v.0).map(|v| v.1).collect();
    assert!(!healthy.is_empty() && healthy.len() == cracked.len());
    for (h, c) in healthy.iter().zip(&cracked) {
        assert!(c[0] > h[0], "fm4 {} vs healthy {}", c[0], h[0]);
        assert!(c[1] > h[1], "na4 {} vs healthy {}", c[1], h[1]);
        assert!(c[2] > h[2], "ser_h1 {} vs healthy {}", c[2], h[2]);
    }
}
