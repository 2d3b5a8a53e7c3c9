//! `gearcm study detection`: how well the baseline, flags and diagnosis find and tell apart
//! faults and modification deviations on generated logs the baseline never saw.
//!
//! A healthy fleet (the as-designed seed 000 pair at operating points around 1500 rpm and
//! 500 N·m, sensor noise 0.02 to 0.08 m/s²) gives a data-driven baseline. Test logs are drawn
//! with other seeds, operating points and noise levels in the same ranges: healthy logs; root
//! cracks of half the crack range of the pinion tooth or deeper (the range is the deepest crack
//! at 45 degrees that stays on its side of the tooth centreline,
//! [`crate::geometry::ToothProfile::crack_depth_limit_m`]) and shallower ones; spalls; broken
//! teeth; pinion shifts and tip reliefs the design does not have. The study reports the share
//! of each class flagged and the confusion table of the diagnosis.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use serde_json::json;

use crate::baseline::{Baseline, BaselineKind, BaselineOptions, FeatureSet};
use crate::flags::{CompareOptions, Finding, Level};
use crate::geometry::PairGeometry;
use crate::io::scenario::load_scenario;

use super::compare::compare_inputs;
use super::features::{Extracted, InputArgs, extract};
use super::generate::{self, generate};
use super::{CliResult, print_json};

/// True classes of the study.
const CLASSES: &[&str] = &[
    "healthy",
    "crack >= half range",
    "crack < half range",
    "spall",
    "broken tooth",
    "modification",
];

/// Findings, in table order.
const FINDINGS: &[Finding] = &[
    Finding::Healthy,
    Finding::RootCrack,
    Finding::Spall,
    Finding::CrackOrSpall,
    Finding::BrokenTooth,
    Finding::ModificationDeviation,
    Finding::Unclassified,
    Finding::Unanalysed,
];

/// One test set: its class, sweep text body and number of logs.
struct Set {
    class: &'static str,
    name: String,
    body: String,
}

/// Runs the study with a fleet of `fleet_logs` healthy logs; `scale` multiplies the number of
/// test logs (1: 100 healthy, 40 deep cracks).
pub(crate) fn run(
    scenario: &Path,
    out: &Path,
    scale: f64,
    fleet_logs: u32,
    json_out: bool,
) -> CliResult<i32> {
    if fleet_logs < 2 {
        bail!("--fleet-logs {fleet_logs}: the baseline fleet needs at least 2 logs");
    }
    if !(scale.is_finite() && scale > 0.0 && scale <= 10.0) {
        bail!("--scale {scale}: give a factor between 0 and 10 (1: 100 healthy test logs)");
    }
    let loaded = load_scenario(scenario)?;
    let (pair, _) = PairGeometry::new(loaded.gear.spec.clone())
        .with_context(|| format!("{}: the gear pair", scenario.display()))?;
    let limit_mm = pair.pinion.profile.crack_depth_limit_m(45f64.to_radians()) * 1e3;
    let half = 0.5 * limit_mm;
    std::fs::create_dir_all(out)
        .with_context(|| format!("cannot create the folder {}", out.display()))?;
    let base = std::fs::canonicalize(scenario)
        .with_context(|| format!("{}: cannot resolve the path", scenario.display()))?;
    let n = |k: f64| ((k * scale).round() as u32).max(1);
    let op =
        "speed_rpm = [1440.0, 1560.0]\ntorque_nm = [400.0, 600.0]\nnoise_m_per_s2 = [0.02, 0.08]\n";
    let fleet = Set {
        class: "fleet",
        name: "fleet".into(),
        body: format!("seed = 10000\n[random]\ndraws = {fleet_logs}\n{op}"),
    };
    let sets = vec![
        Set {
            class: "healthy",
            name: "healthy".into(),
            body: format!("seed = 20000\n[random]\ndraws = {}\n{op}", n(100.0)),
        },
        Set {
            class: "crack >= half range",
            name: "crack-deep".into(),
            body: format!(
                "seed = 30000\n[random]\ndraws = {}\n{op}fault_kind = [\"root_crack\"]\ncrack_depth_mm = [{half:.3}, {:.3}]\n",
                n(40.0),
                0.95 * limit_mm
            ),
        },
        Set {
            class: "crack < half range",
            name: "crack-shallow".into(),
            body: format!(
                "seed = 40000\n[random]\ndraws = {}\n{op}fault_kind = [\"root_crack\"]\ncrack_depth_mm = [{:.3}, {half:.3}]\n",
                n(20.0),
                0.1 * limit_mm
            ),
        },
        Set {
            class: "spall",
            name: "spall".into(),
            body: format!(
                "seed = 50000\n[random]\ndraws = {}\n{op}fault_kind = [\"spall\"]\nspall_width_mm = [10.0, 40.0]\nspall_length_mm = [1.0, 3.0]\n",
                n(20.0)
            ),
        },
        Set {
            class: "broken tooth",
            name: "broken".into(),
            body: format!(
                "seed = 60000\n[random]\ndraws = {}\n{op}fault_kind = [\"broken_tooth\"]\nlost_height_mm = [1.0, 5.0]\n",
                n(10.0)
            ),
        },
        Set {
            class: "modification",
            name: "shift".into(),
            body: format!(
                "seed = 70000\n[random]\ndraws = {}\n{op}pinion_shift = [0.15, 0.5]\n",
                n(10.0)
            ),
        },
        Set {
            class: "modification",
            name: "relief".into(),
            body: format!(
                "seed = 80000\nrelief_length_mm = 4.0\n[random]\ndraws = {}\n{op}relief_amount_um = [10.0, 30.0]\n",
                n(10.0)
            ),
        },
    ];
    let run_set = |s: &Set| -> CliResult<Vec<PathBuf>> {
        let path = out.join(format!("sweep-{}.toml", s.name));
        let text = format!(
            "# gearcm study detection: {} logs\nname = \"detection-{}\"\nbase = {:?}\nduration_s = 4.0\n{}",
            s.class,
            s.name,
            base.display().to_string(),
            s.body
        );
        std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
        let g = generate(
            &generate::Args {
                sweep: path,
                out: out.join(&s.name),
            },
            json_out,
        )?;
        Ok(g.logs.into_iter().map(|(p, ..)| p).collect())
    };
    let input = InputArgs {
        sample_rate_hz: None,
        gear: None,
        window_s: 1.0,
        shaft_hz: None,
    };
    let fleet_logs = run_set(&fleet)?;
    let settings = super::features::settings(&input, &fleet_logs)?;
    let Extracted { rows, failed, .. } = extract(&fleet_logs, &settings, true);
    if let Some((p, e)) = failed.first() {
        bail!("{}: {e}", p.display());
    }
    let set = FeatureSet::from_rows(&rows);
    let baseline = Baseline::build(
        &set,
        BaselineKind::DataDriven,
        BaselineOptions::default(),
        None,
        vec!["detection study fleet".into()],
    )?;

    let mut confusion: BTreeMap<(&str, &str), u32> = BTreeMap::new();
    let mut flagged: BTreeMap<&str, (u32, u32)> = BTreeMap::new();
    let mut logs_json = Vec::new();
    for s in &sets {
        let logs = run_set(s)?;
        let compared = compare_inputs(&logs, &input, &baseline, CompareOptions::default(), true)?;
        for v in &compared.verdicts {
            let f = v.diagnosis.finding.name();
            *confusion.entry((s.class, f)).or_default() += 1;
            let e = flagged.entry(s.class).or_default();
            e.1 += 1;
            if v.status >= Level::Alert {
                e.0 += 1;
            }
            logs_json.push(json!({
                "file": v.file, "class": s.class, "status": v.status.name(),
                "score": v.score, "finding": f,
            }));
        }
    }
    let rate = |c: &str| {
        flagged
            .get(c)
            .map_or(f64::NAN, |(f, n)| *f as f64 / *n as f64)
    };
    let table: Vec<serde_json::Value> = CLASSES
        .iter()
        .map(|c| {
            let counts: serde_json::Map<String, serde_json::Value> = FINDINGS
                .iter()
                .map(|f| {
                    (
                        f.name().to_string(),
                        json!(confusion.get(&(*c, f.name())).copied().unwrap_or(0)),
                    )
                })
                .collect();
            json!({
                "class": c,
                "logs": flagged.get(c).map_or(0, |x| x.1),
                "flagged": flagged.get(c).map_or(0, |x| x.0),
                "flagged_rate": rate(c),
                "findings": counts,
            })
        })
        .collect();
    if json_out {
        print_json(&json!({
            "crack_range_mm": limit_mm,
            "half_crack_range_mm": half,
            "fleet_logs": fleet_logs.len(),
            "baseline_windows": baseline.windows,
            "classes": table,
            "healthy_flagged_rate": rate("healthy"),
            "deep_crack_flagged_rate": rate("crack >= half range"),
            "logs": logs_json,
        }));
    } else {
        println!(
            "pinion crack range {limit_mm:.2} mm (half: {half:.2} mm); baseline from {} healthy logs ({} windows)",
            fleet_logs.len(),
            baseline.windows
        );
        print!("| class | logs | flagged |");
        for f in FINDINGS {
            print!(" {} |", f.name());
        }
        println!();
        println!("|---|---|---|{}", "---|".repeat(FINDINGS.len()));
        for c in CLASSES {
            let (fl, total) = flagged.get(c).copied().unwrap_or((0, 0));
            print!(
                "| {c} | {total} | {fl} ({:.0} %) |",
                100.0 * fl as f64 / total.max(1) as f64
            );
            for f in FINDINGS {
                print!(
                    " {} |",
                    confusion.get(&(*c, f.name())).copied().unwrap_or(0)
                );
            }
            println!();
        }
    }
    Ok(0)
}
