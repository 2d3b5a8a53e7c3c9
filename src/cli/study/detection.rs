//! `gearcm study detection`: how well the baseline, flags and diagnosis find and tell apart
//! faults and modification deviations on generated runs the baseline never saw
//! ([`crate::pipeline::detection`]: every run simulated and extracted in memory). Prints the
//! share of each class flagged and the confusion table of the diagnosis.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::bail;
use serde_json::json;

use crate::flags::{Finding, Level};
use crate::io::scenario::load_scenario;
use crate::pipeline::detection::{LoadSpread, detection_study};

use super::super::common::progress_bar;
use super::super::{CliResult, print_json, say_warnings};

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

/// Runs the study with a fleet of `fleet_logs` healthy runs; `scale` multiplies the number of
/// test runs (1: 100 healthy, 40 deep cracks).
pub(crate) fn run(
    scenario: &Path,
    scale: f64,
    fleet_logs: u32,
    loads: Option<LoadSpread>,
    json_out: bool,
) -> CliResult<i32> {
    if fleet_logs < 2 {
        bail!("--fleet-logs {fleet_logs}: the baseline fleet needs at least 2 logs");
    }
    if !(scale.is_finite() && scale > 0.0 && scale <= 10.0) {
        bail!("--scale {scale}: give a factor between 0 and 10 (1: 100 healthy test logs)");
    }
    let loaded = load_scenario(scenario)?;
    let bar = progress_bar(0, "{pos} runs {elapsed}", json_out);
    let study = detection_study(&loaded, scale, fleet_logs, loads, &|| bar.inc(1));
    bar.finish_and_clear();
    let study = study?;
    for s in &study.skipped {
        errln!("error: {s}");
    }
    say_warnings(&study.warnings);
    let limit_mm = study.crack_range_mm;
    let half = 0.5 * limit_mm;
    let baseline = &study.baseline;
    let mut confusion: BTreeMap<(&str, &str), u32> = BTreeMap::new();
    let mut flagged: BTreeMap<&str, (u32, u32)> = BTreeMap::new();
    let mut logs_json = Vec::new();
    for (class, v) in study.verdicts.iter().map(|(c, v)| (*c, v)) {
        let f = v.diagnosis.finding.name();
        *confusion.entry((class, f)).or_default() += 1;
        let e = flagged.entry(class).or_default();
        e.1 += 1;
        if v.status >= Level::Alert {
            e.0 += 1;
        }
        logs_json.push(json!({
            "file": v.file, "class": class, "status": v.status.name(),
            "score": v.score, "finding": f,
        }));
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
            "fleet_logs": study.fleet_logs,
            "warnings": study.warnings,
            "baseline_windows": baseline.windows,
            "classes": table,
            "healthy_flagged_rate": rate("healthy"),
            "deep_crack_flagged_rate": rate("crack >= half range"),
            "logs": logs_json,
        }));
    } else {
        outln!(
            "pinion crack range {limit_mm:.2} mm (half: {half:.2} mm); baseline from {} healthy logs ({} windows)",
            study.fleet_logs,
            baseline.windows
        );
        out!("| class | logs | flagged |");
        for f in FINDINGS {
            out!(" {} |", f.name());
        }
        outln!();
        outln!("|---|---|---|{}", "---|".repeat(FINDINGS.len()));
        for c in CLASSES {
            let (fl, total) = flagged.get(c).copied().unwrap_or((0, 0));
            out!(
                "| {c} | {total} | {fl} ({:.0} %) |",
                100.0 * fl as f64 / total.max(1) as f64
            );
            for f in FINDINGS {
                out!(
                    " {} |",
                    confusion.get(&(*c, f.name())).copied().unwrap_or(0)
                );
            }
            outln!();
        }
    }
    Ok(0)
}
