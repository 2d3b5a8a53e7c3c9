//! `gearcm generate`: a labelled data set, many simulated logs plus `labels.parquet`
//! ([`crate::pipeline::generate`]; the sweep file format is [`crate::io::sweep`]).
//!
//! A point that fails is reported on stderr and in the JSON `failed` list, gets status `failed`
//! in `labels.parquet`, and the others are still written. Exit 2 when every point fails (the
//! folder is then left as it was) or another `generate` holds the folder. Logs of an earlier
//! sweep that this run did not write are removed and listed (`removed_stale`).

use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;

use crate::io::sweep::load_sweep;
use crate::pipeline::generate::{GenerateError, generate};

use super::{CliResult, print_json, say_warnings};

/// Arguments of `gearcm generate`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  gearcm generate --sweep datasets/sweeps/small.toml --out data/small\n  \
gearcm generate --sweep datasets/sweeps/seed000-shift.toml --out data/shift --json"
)]
pub struct Args {
    /// Sweep file (TOML).
    #[arg(long)]
    pub sweep: PathBuf,
    /// Output folder: the logs and labels.parquet. Locked for the run; logs of an earlier sweep
    /// there that this run does not write are removed (and listed).
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `gearcm generate`.
pub(crate) fn run(args: &Args, json_out: bool) -> CliResult<i32> {
    let plan = load_sweep(&args.sweep)?;
    let bar = if json_out {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(plan.points.len() as u64)
    };
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {pos}/{len} logs {elapsed} (eta {eta})")
    {
        bar.set_style(style);
    }
    let generated = generate(&plan, &args.out, &|| bar.inc(1));
    bar.finish_and_clear();
    let g = match generated {
        Ok(g) => g,
        Err(e) => {
            if let GenerateError::AllFailed { failures, .. } = &e {
                for (file, reason) in failures {
                    errln!("error: {file}: {reason}");
                }
            }
            return Err(e.into());
        }
    };
    let mut logs = Vec::new();
    for (path, r, o) in g.logs() {
        logs.push(json!({
            "file": path.display().to_string(),
            "label": r.label,
            "seed": r.seed,
            "samples": o.samples,
            "dte_rms_m": o.stats.dte_rms_m,
        }));
    }
    let mut failed = Vec::new();
    for (file, e) in g.failures() {
        errln!("error: {file}: {e}");
        failed.push(json!({ "file": file, "error": e }));
    }
    if !g.removed_stale.is_empty() {
        errln!(
            "warning: removed {} log(s) of an earlier sweep that labels.parquet no longer describes: {}",
            g.removed_stale.len(),
            g.removed_stale.join(", ")
        );
    }
    say_warnings(&g.warnings);
    let ok = logs.len();
    if json_out {
        print_json(&json!({
            "name": g.name,
            "logs": logs,
            "count": ok,
            "failed": failed,
            "points": g.results.len(),
            "labels": g.labels_path.display().to_string(),
            "out": args.out.display().to_string(),
            "warnings": g.warnings,
            "removed_stale": g.removed_stale,
        }));
    } else {
        outln!(
            "{}: {ok} of {} logs written to {}, labels in {}",
            g.name,
            g.results.len(),
            args.out.display(),
            g.labels_path.display()
        );
    }
    Ok(0)
}
