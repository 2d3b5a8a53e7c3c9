//! `gearcm demo`: the whole pipeline on the bundled defaults.
//!
//! 1. `generate` the healthy fleet (`datasets/sweeps/demo-fleet.toml`) and the logs to check
//!    (`demo-faults.toml`: healthy, cracks, a spall, a broken tooth; `demo-mods.toml`: shift and
//!    relief that differ from design);
//! 2. `features` of the fleet, and a data-driven `baseline` from them;
//! 3. `compare` the logs to check (raw MCAP) with the baseline;
//! 4. `report`: the HTML report, the flag table and one analysis MCAP per log for the
//!    dashboards.
//!
//! Everything is reproducible: the sweeps fix every seed, and each log's metadata holds its
//! scenario, seed and gear file.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, bail};
use serde_json::json;

use crate::baseline::{Baseline, BaselineKind, BaselineOptions, FeatureSet};
use crate::flags::CompareOptions;
use crate::io::feature_table::table_from_rows;

use super::baseline::{identity, write_baseline};
use super::compare::{compare_inputs, flag_table, verdict_json};
use super::features::{Extracted, InputArgs, extract};
use super::generate::{self, generate};
use super::report::{report_data, write_analysis_logs, write_report};
use super::{CliResult, print_json};

/// Arguments of `gearcm demo`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  gearcm demo\n  gearcm demo --out /tmp/demo --json\n\n\
Run from the gearcm checkout (the bundled sweeps are in datasets/sweeps/), or point \
--datasets at that folder."
)]
pub struct Args {
    /// Output folder.
    #[arg(long, default_value = "gearcm-demo")]
    pub out: PathBuf,
    /// The bundled `datasets` folder.
    #[arg(long, default_value = "datasets")]
    pub datasets: PathBuf,
    /// Feature window (s).
    #[arg(long, default_value_t = 1.0)]
    pub window_s: f64,
}

fn step(quiet: bool, t0: Instant, what: &str) {
    if !quiet {
        eprintln!("[{:6.1} s] {what}", t0.elapsed().as_secs_f64());
    }
}

/// Runs `gearcm demo`.
pub(crate) fn run(args: &Args, json_out: bool) -> CliResult<i32> {
    let t0 = Instant::now();
    let sweeps = args.datasets.join("sweeps");
    let sweep = |name: &str| -> CliResult<PathBuf> {
        let p = sweeps.join(name);
        if !p.is_file() {
            bail!(
                "{}: bundled sweep not found: run `gearcm demo` from the gearcm checkout or give --datasets",
                p.display()
            );
        }
        Ok(p)
    };
    let fleet_sweep = sweep("demo-fleet.toml")?;
    let check_sweeps = [sweep("demo-faults.toml")?, sweep("demo-mods.toml")?];
    let gear_file = args.datasets.join("gears/spur-22-133.toml");
    let out = &args.out;
    std::fs::create_dir_all(out)
        .with_context(|| format!("cannot create the output folder {}", out.display()))?;

    step(
        json_out,
        t0,
        "simulating the healthy fleet (demo-fleet.toml)",
    );
    let fleet = generate(
        &generate::Args {
            sweep: fleet_sweep.clone(),
            out: out.join("fleet"),
        },
        json_out,
    )?;
    let mut check_logs = Vec::new();
    for (i, s) in check_sweeps.iter().enumerate() {
        step(
            json_out,
            t0,
            &format!("simulating the logs to check ({})", s.display()),
        );
        let g = generate(
            &generate::Args {
                sweep: s.clone(),
                out: out.join(if i == 0 { "check-faults" } else { "check-mods" }),
            },
            json_out,
        )?;
        check_logs.extend(g.logs.into_iter().map(|(p, ..)| p));
    }

    step(json_out, t0, "extracting the fleet's features");
    let input = InputArgs {
        sample_rate_hz: None,
        gear: None,
        window_s: args.window_s,
        shaft_hz: None,
    };
    let fleet_paths: Vec<PathBuf> = fleet.logs.iter().map(|(p, ..)| p.clone()).collect();
    let settings = super::features::settings(&input, &fleet_paths)?;
    let Extracted { rows, failed, .. } = extract(&fleet_paths, &settings, json_out);
    if let Some((p, e)) = failed.first() {
        bail!("{}: {e}", p.display());
    }
    let table = table_from_rows(&rows);
    let features_path = table
        .write(&out.join("fleet-features.parquet"))
        .context("writing the fleet's feature table")?;
    let set = FeatureSet::from_rows(&rows);

    step(json_out, t0, "building the baseline");
    let baseline = Baseline::build(
        &set,
        BaselineKind::DataDriven,
        BaselineOptions::default(),
        Some(identity(&gear_file)?),
        vec![features_path.display().to_string()],
    )?;
    let baseline_path = write_baseline(&baseline, &out.join("baseline.json"))?;

    step(
        json_out,
        t0,
        "comparing the logs to check with the baseline",
    );
    let compared = compare_inputs(
        &check_logs,
        &input,
        &baseline,
        CompareOptions::default(),
        json_out,
    )?;
    let flags_path = flag_table(&compared.verdicts, &compared.options)
        .write(&out.join("flags.parquet"))
        .context("writing the flag table")?;

    step(json_out, t0, "writing the report and the analysis logs");
    let note = format!(
        "gearcm demo: baseline from {} healthy logs ({}), {} logs checked ({}, {}); every log's metadata holds its scenario, seed and gear file, so the run is reproducible.",
        fleet.logs.len(),
        rel(&fleet_sweep),
        check_logs.len(),
        rel(&check_sweeps[0]),
        rel(&check_sweeps[1]),
    );
    let data = report_data(
        "gearcm demo: seed 000 spur pair 22/133",
        &note,
        &baseline,
        &baseline_path,
        &compared,
    );
    let report = write_report(&data, &out.join("report.html"))?;
    let analysis = write_analysis_logs(&out.join("analysis"), &compared)?;
    let seconds = t0.elapsed().as_secs_f64();
    if json_out {
        print_json(&json!({
            "report": report.display().to_string(),
            "baseline": baseline_path.display().to_string(),
            "flags": flags_path.display().to_string(),
            "fleet_features": features_path.display().to_string(),
            "analysis_logs": analysis.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
            "fleet_logs": fleet.logs.len(),
            "logs": compared.verdicts.iter().map(verdict_json).collect::<Vec<_>>(),
            "seconds": seconds,
        }));
    } else {
        for v in &compared.verdicts {
            println!(
                "{:<7} {:>8.1}  {}  {}",
                v.status.name(),
                v.score,
                v.file,
                v.diagnosis.finding.name()
            );
        }
        println!("report: {}", report.display());
        println!("({seconds:.1} s)");
    }
    Ok(0)
}

fn rel(p: &Path) -> String {
    p.display().to_string()
}
