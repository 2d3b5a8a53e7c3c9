//! `gearcm features`: the feature table of MCAP or CSV logs, one row per (file, channel,
//! window) ([`crate::pipeline::extract`]). A file that cannot be read is listed under `failed`
//! and the others still go into the table.

use std::path::PathBuf;

use anyhow::Context;
use serde_json::json;

use crate::features::FEATURE_SCHEMA_VERSION;
use crate::io::feature_table::table_from_rows;
use crate::pipeline::extract::{Extracted, extract_files};

use super::common::{
    InputArgs, operating, progress_bar, refuse_out_among, say_extracted, settings,
};
use super::{CliResult, print_json};

/// Arguments of `gearcm features`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  gearcm features run.mcap --out features.parquet\n  \
gearcm features logs/*.mcap --gear datasets/gears/spur-22-133.toml --window-s 0.5 --out f.parquet --json\n  \
gearcm features h30hz0.csv.gz --sample-rate-hz 12800 --out f.csv\n  \
gearcm features gfd/*.csv.gz --sample-rate-hz 12800 --manifest datasets/gfd/manifest.csv --out f.csv\n  \
gearcm features bench.csv --sample-rate-hz 20000 --load 40 --load-unit % --out f.parquet\n  \
gearcm features bench.csv --sample-rate-hz 20000 --gear datasets/gears/spur-19-48.toml --shaft-hz 25 --out f.parquet\n\n\
Speed: --shaft-hz (constant pinion speed) if given, else the MCAP /tacho pulse train, else \
detected in each window's spectrum (tacholess). Without tooth counts (--gear, or the gear text \
in an MCAP log's metadata) the features are in orders of the detected shaft line."
)]
pub struct Args {
    /// Input logs: MCAP (`.mcap`, every `/vibration/*` channel) or CSV (`.csv`, `.csv.gz`: one
    /// column per channel, header row).
    #[arg(required = true, num_args = 1..)]
    pub logs: Vec<PathBuf>,
    /// Output feature table (.parquet or .csv).
    #[arg(long)]
    pub out: PathBuf,
    /// How the logs are read.
    #[command(flatten)]
    pub input: InputArgs,
}

/// Runs `gearcm features`.
pub fn run(args: &Args, json_out: bool) -> CliResult<i32> {
    let settings = settings(&args.input, &args.logs)?;
    let mut inputs = args.logs.clone();
    inputs.extend(args.input.gear.clone());
    inputs.extend(args.input.operating.manifest.clone());
    refuse_out_among(&args.out, &inputs)?;
    let bar = progress_bar(
        args.logs.len(),
        "{bar:30} {pos}/{len} files {msg}",
        json_out,
    );
    let points = operating(&args.input.operating, &args.logs)?;
    let mut extracted = extract_files(&args.logs, &settings, &|| bar.inc(1));
    points.apply_rows(&mut extracted.rows);
    bar.finish_and_clear();
    say_extracted(&extracted);
    let Extracted {
        rows,
        files,
        failed,
        ..
    } = extracted;
    let failed: Vec<serde_json::Value> = failed
        .iter()
        .map(|(p, e)| json!({ "file": p, "error": e }))
        .collect();

    if rows.is_empty() {
        let reason = format!(
            "no feature row from {} file(s) ({} failed): nothing written to {}",
            args.logs.len(),
            failed.len(),
            args.out.display()
        );
        if json_out {
            print_json(&json!({
                "rows": 0,
                "files": files,
                "failed": failed,
                "error": reason,
            }));
        }
        errln!("error: {reason}");
        return Ok(2);
    }

    let n_rows = rows.len();
    let table = table_from_rows(&rows);
    let written = table
        .write(&args.out)
        .with_context(|| format!("writing the feature table {}", args.out.display()))?;
    if json_out {
        print_json(&json!({
            "rows": n_rows,
            "files": files,
            "failed": failed,
            "out": written.display().to_string(),
            "columns": table.columns.len(),
            "schema_version": FEATURE_SCHEMA_VERSION,
            "window_s": args.input.window_s,
        }));
    } else {
        outln!(
            "{n_rows} feature rows from {} file(s) ({} failed) -> {}",
            files.len(),
            failed.len(),
            written.display()
        );
    }
    Ok(0)
}
