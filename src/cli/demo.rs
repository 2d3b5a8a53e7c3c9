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
//! The sweeps, scenarios and gear file are the bundled ones compiled into the binary
//! ([`crate::io::bundled`]), so the demo runs from any directory; `--datasets DIR` reads them
//! from DIR instead. Everything is reproducible: the sweeps fix every seed, and each log's
//! metadata holds its scenario, seed and gear file.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, bail};
use serde_json::json;

use crate::baseline::{Baseline, BaselineKind, BaselineOptions, FeatureSet};
use crate::features::OperatingPoints;
use crate::flags::CompareOptions;
use crate::io::baseline_file::write_baseline;
use crate::io::bundled;
use crate::io::config::load_gear_file_from;
use crate::io::feature_table::table_from_rows;
use crate::io::source::Source;
use crate::io::sweep::load_sweep_from;
use crate::pipeline::baseline::gear_identity;
use crate::pipeline::compare::compare_inputs;
use crate::pipeline::extract::{ExtractSettings, extract_files};
use crate::pipeline::flag_table::flag_table;
use crate::pipeline::generate::{Generated, generate};
use crate::pipeline::report::{report_data, write_analysis_logs, write_report};
use crate::pipeline::{Warnings, no_progress};

use super::common::{progress_bar, say_extracted, verdict_json};
use super::{CliResult, print_json, say_warnings};

/// Arguments of `gearcm demo`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  gearcm demo\n  gearcm demo --out /tmp/demo --json\n  \
gearcm datasets export my-datasets && gearcm demo --datasets my-datasets\n\n\
The bundled sweeps (sweeps/demo-fleet.toml, demo-faults.toml, demo-mods.toml), their scenario \
and gear file are compiled into gearcm, so the demo runs from any directory. --datasets DIR \
reads them from DIR instead, laid out as `gearcm datasets export DIR` writes them."
)]
pub struct Args {
    /// Output folder.
    #[arg(long, default_value = "gearcm-demo")]
    pub out: PathBuf,
    /// A datasets folder to read the sweeps from (default: the bundled datasets).
    #[arg(long, value_name = "DIR")]
    pub datasets: Option<PathBuf>,
    /// Feature window (s).
    #[arg(long, default_value_t = 1.0)]
    pub window_s: f64,
}

fn step(quiet: bool, t0: Instant, what: &str) {
    if !quiet {
        errln!("[{:6.1} s] {what}", t0.elapsed().as_secs_f64());
    }
}

/// Generates the sweep `path` of `source` into `out`, with a progress bar unless `quiet`.
fn generate_sweep(source: Source, path: &Path, out: &Path, quiet: bool) -> CliResult<Generated> {
    let plan = load_sweep_from(source, path)?;
    let bar = progress_bar(
        plan.points.len(),
        "{bar:40} {pos}/{len} logs {elapsed} (eta {eta})",
        quiet,
    );
    let generated = generate(&plan, out, &|| bar.inc(1));
    bar.finish_and_clear();
    let g = generated?;
    for (file, e) in g.failures() {
        errln!("error: {file}: {e}");
    }
    Ok(g)
}

/// Runs `gearcm demo`.
pub(crate) fn run(args: &Args, json_out: bool) -> CliResult<i32> {
    let t0 = Instant::now();
    // Bundled files are shown under datasets/, the path they have in the source tree.
    let (source, datasets) = match &args.datasets {
        Some(dir) => (Source::Files, dir.clone()),
        None => (Source::Bundled, PathBuf::from(bundled::ROOT)),
    };
    let sweeps = datasets.join("sweeps");
    let sweep = |name: &str| -> CliResult<PathBuf> {
        let p = sweeps.join(name);
        if !source.is_file(&p) {
            bail!(
                "{}: demo sweep not found in --datasets {}: `gearcm datasets export DIR` writes the bundled ones out",
                p.display(),
                datasets.display()
            );
        }
        Ok(p)
    };
    let fleet_sweep = sweep("demo-fleet.toml")?;
    let check_sweeps = [sweep("demo-faults.toml")?, sweep("demo-mods.toml")?];
    let gear_file = datasets.join("gears/spur-22-133.toml");
    let out = &args.out;
    if !(args.window_s.is_finite() && args.window_s > 0.0) {
        bail!(
            "--window-s {}: the window length must be a finite positive number of seconds",
            args.window_s
        );
    }
    std::fs::create_dir_all(out)
        .with_context(|| format!("cannot create the output folder {}", out.display()))?;
    let mut warnings = Warnings::default();

    step(
        json_out,
        t0,
        "simulating the healthy fleet (demo-fleet.toml)",
    );
    let fleet = generate_sweep(source, &fleet_sweep, &out.join("fleet"), json_out)?;
    warnings.extend(&fleet.warnings);
    let mut check_logs = Vec::new();
    for (i, s) in check_sweeps.iter().enumerate() {
        step(
            json_out,
            t0,
            &format!("simulating the logs to check ({})", s.display()),
        );
        let g = generate_sweep(
            source,
            s,
            &out.join(if i == 0 { "check-faults" } else { "check-mods" }),
            json_out,
        )?;
        warnings.extend(&g.warnings);
        check_logs.extend(g.logs().map(|(p, ..)| p));
    }
    say_warnings(&warnings);

    step(json_out, t0, "extracting the fleet's features");
    let settings = ExtractSettings::windows_of(args.window_s);
    let fleet_paths: Vec<PathBuf> = fleet.logs().map(|(p, ..)| p).collect();
    let extracted = extract_files(&fleet_paths, &settings, &no_progress);
    say_extracted(&extracted);
    if let Some((p, e)) = extracted.failed.first() {
        bail!("{p}: {e}");
    }
    let features_path = table_from_rows(&extracted.rows)
        .write(&out.join("fleet-features.parquet"))
        .context("writing the fleet's feature table")?;
    let set = FeatureSet::from_rows(&extracted.rows);

    step(json_out, t0, "building the baseline");
    let baseline = Baseline::build(
        &set,
        BaselineKind::DataDriven,
        BaselineOptions::default(),
        Some(gear_identity(
            &load_gear_file_from(source, &gear_file)?.spec,
        )),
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
        &settings,
        &OperatingPoints::none(),
        &baseline,
        CompareOptions::default(),
        &no_progress,
    );
    for note in &compared.notes {
        errln!("warning: {note}");
    }
    let flags_path = flag_table(&compared.verdicts, &compared.options)
        .write(&out.join("flags.parquet"))
        .context("writing the flag table")?;

    step(json_out, t0, "writing the report and the analysis logs");
    let note = format!(
        "gearcm demo: baseline from {} healthy logs ({}), {} logs checked ({}, {}); every log's metadata holds its scenario, seed and gear file, so the run is reproducible.",
        fleet_paths.len(),
        fleet_sweep.display(),
        check_logs.len(),
        check_sweeps[0].display(),
        check_sweeps[1].display(),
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
            "fleet_logs": fleet_paths.len(),
            "logs": compared.verdicts.iter().map(verdict_json).collect::<Vec<_>>(),
            "warnings": warnings,
            "seconds": seconds,
        }));
    } else {
        for v in &compared.verdicts {
            outln!(
                "{:<7} {:>8.1}  {}  {}",
                v.status.name(),
                v.score,
                v.file,
                v.diagnosis.finding.name()
            );
        }
        outln!("report: {}", report.display());
        outln!("({seconds:.1} s)");
    }
    Ok(0)
}
