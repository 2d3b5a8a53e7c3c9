//! Judging logs whose features have no tooth counts (measured data of an unknown gearbox: CSV
//! columns, a shaft speed, no gear file). The verdict must still say what moved and whether the
//! pattern is once per revolution of the shaft or broadband (`flags::diagnosis`).
//!
//! Ground truth by construction: synthetic logs of a shaft at 25 Hz carrying a 22-tooth mesh
//! (550 Hz and its second harmonic) in Gaussian noise. A decaying 2 kHz ring added once every
//! revolution *is* a once-per-revolution event (a local fault on something turning with the
//! shaft); doubling the noise *is* a broadband change. The logs are one-column CSV files, so the
//! feature stage sees only samples, a rate and the shaft speed, as it would a data logger's
//! export of an unknown gearbox.

use std::path::{Path, PathBuf};
use std::process::Command;

const RATE_HZ: f64 = 20_000.0;
const SHAFT_HZ: f64 = 25.0;
const DURATION_S: f64 = 4.0;

fn fresh_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gearcm-no-teeth-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn gearcm(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gearcm"))
        .args(args)
        .output()
        .unwrap()
}

/// What is added to the healthy signal.
#[derive(Clone, Copy)]
enum Change {
    None,
    /// A ring of 2 kHz, amplitude 3, decaying with a 1 ms time constant, once per revolution.
    OncePerRevolution,
    /// The noise's standard deviation doubled (0.3 to 0.6).
    Broadband,
}

/// A synthetic log written as a one-column CSV file; `seed` picks the noise sequence.
fn csv_log(dir: &Path, name: &str, seed: u64, change: Change) -> PathBuf {
    // Gaussian noise by Box-Muller from a 64-bit linear congruential sequence (Knuth's MMIX
    // constants), so the test depends on no generator of the code under test.
    let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut uniform = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    let sigma = if matches!(change, Change::Broadband) {
        0.6
    } else {
        0.3
    };
    let two_pi = 2.0 * std::f64::consts::PI;
    let n = (DURATION_S * RATE_HZ) as usize;
    let mut text = String::from("accel\n");
    for i in 0..n {
        let t = i as f64 / RATE_HZ;
        let mesh_hz = 22.0 * SHAFT_HZ;
        let mut x = (two_pi * mesh_hz * t).sin() + 0.3 * (two_pi * 2.0 * mesh_hz * t + 0.4).sin();
        let g = (-2.0 * uniform().ln()).sqrt() * (two_pi * uniform()).cos();
        x += sigma * g;
        if matches!(change, Change::OncePerRevolution) {
            let since = (t * SHAFT_HZ).fract() / SHAFT_HZ;
            x += 3.0 * (-since / 1e-3).exp() * (two_pi * 2000.0 * since).sin();
        }
        text.push_str(&format!("{x}\n"));
    }
    let out = dir.join(format!("{name}.csv"));
    std::fs::write(&out, text).unwrap();
    out
}

/// Features of a CSV log without tooth counts: the rate and the shaft speed only.
fn features(log: &Path) -> PathBuf {
    let out = log.with_extension("features.csv");
    let o = gearcm(&[
        "features",
        log.to_str().unwrap(),
        "--sample-rate-hz",
        "20000",
        "--shaft-hz",
        "25",
        "--window-s",
        "0.5",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out
}

#[test]
fn without_tooth_counts_the_verdict_says_once_per_revolution_or_broadband() {
    let dir = fresh_dir("rules");
    let fleet: Vec<PathBuf> = (1..=6)
        .map(|seed| {
            features(&csv_log(
                &dir,
                &format!("healthy-{seed}"),
                seed,
                Change::None,
            ))
        })
        .collect();
    let baseline = dir.join("baseline.json");
    let mut args = vec!["baseline"];
    args.extend(fleet.iter().map(|p| p.to_str().unwrap()));
    args.extend(["--out", baseline.to_str().unwrap()]);
    let o = gearcm(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let b: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&baseline).unwrap()).unwrap();
    assert!(
        b["basis"]["channels"][0]["teeth"].is_null(),
        "the features must have no tooth counts: {}",
        b["basis"]["channels"][0]
    );

    let healthy = features(&csv_log(&dir, "healthy-7", 7, Change::None));
    let local = features(&csv_log(&dir, "local-8", 8, Change::OncePerRevolution));
    let broadband = features(&csv_log(&dir, "broadband-9", 9, Change::Broadband));
    let flags = dir.join("flags.csv");
    let o = gearcm(&[
        "compare",
        healthy.to_str().unwrap(),
        local.to_str().unwrap(),
        broadband.to_str().unwrap(),
        "--baseline",
        baseline.to_str().unwrap(),
        "--out",
        flags.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.code() == Some(0) || o.status.code() == Some(1));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let logs = v["logs"].as_array().expect("logs");
    let of = |stem: &str| {
        logs.iter()
            .find(|l| l["file"].as_str().unwrap().contains(stem))
            .unwrap_or_else(|| panic!("no verdict for {stem}: {v}"))
    };
    let h = of("healthy-7");
    assert_eq!(h["status"], "ok", "{h}");
    let k = of("local-8");
    assert_ne!(k["status"], "ok", "{k}");
    assert_eq!(k["finding"], "once_per_revolution", "{k}");
    let text = k["diagnosis"].as_str().unwrap_or_default();
    assert!(
        text.contains("25.0 Hz shaft") && text.contains("cannot be named"),
        "the verdict names the shaft and says the gear is unknown: {text}"
    );
    let b = of("broadband-9");
    assert_ne!(b["status"], "ok", "{b}");
    assert_eq!(b["finding"], "broadband_deviation", "{b}");
    // What moved, its direction and size: the RMS rose (sqrt(0.545 + 0.36) / sqrt(0.545 + 0.09)
    // = 1.19 times the healthy RMS, from the tone and noise powers).
    let evidence = b["evidence"].to_string();
    assert!(evidence.contains("rms rose"), "{evidence}");
    let _ = std::fs::remove_dir_all(&dir);
}
