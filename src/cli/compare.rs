//! `gearcm compare`: logs or feature tables against a baseline; deviations, flags, a status,
//! score and diagnosis per log ([`crate::pipeline::compare`]).

use std::path::PathBuf;

use anyhow::Context;
use serde_json::json;

use crate::flags::{CompareOptions, Level, LogVerdict, Persistence};
use crate::io::baseline_file::read_baseline;
use crate::pipeline::compare::{compare_inputs, is_table};
use crate::pipeline::flag_table::flag_table;
use crate::pipeline::judge::compare_options;
use crate::pipeline::report::write_analysis_logs;

use super::common::{
    InputArgs, check_gear, operating, progress_bar, refuse_out_among, settings, verdict_json,
};
use super::{CliResult, print_json};

/// Arguments of `gearcm compare`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  gearcm compare run.mcap --baseline baseline.json --out flags.parquet\n  \
gearcm compare features.parquet --baseline baseline.json --out flags.csv --fail-on danger --json\n  \
gearcm compare logs/*.mcap --baseline b.json --window-s 1 --out flags.parquet --fail-on alert\n\n\
Inputs: raw logs (.mcap; .csv/.csv.gz CSV logs with --sample-rate-hz) are read with the same \
options as `gearcm features`; feature tables (.parquet, or a .csv whose header has file, \
channel and window_start_s) are used as they are. Exit 1 when a log reaches --fail-on; a log \
that cannot be analysed is `alert`, never `ok`."
)]
pub struct Args {
    /// Logs or feature tables.
    #[arg(required = true, num_args = 1..)]
    pub inputs: Vec<PathBuf>,
    /// Baseline JSON (from `gearcm baseline`).
    #[arg(long)]
    pub baseline: PathBuf,
    /// Output flag table (.parquet or .csv): one row per (file, channel, window).
    #[arg(long)]
    pub out: PathBuf,
    /// Exit with code 1 when a log's status reaches this level.
    #[arg(long, value_enum)]
    pub fail_on: Option<FailOn>,
    /// |z| of an alert [default: the baseline's calibrated level of each channel, else 4].
    /// Given, it replaces the calibrated levels.
    #[arg(long)]
    pub alert_z: Option<f64>,
    /// |z| of a danger [default: the calibrated level, else 8].
    #[arg(long)]
    pub danger_z: Option<f64>,
    /// Persistence: windows of the last --persist-n that must reach a level.
    #[arg(long, default_value_t = Persistence::default().k)]
    pub persist_k: usize,
    /// Persistence: length of the sliding window of windows.
    #[arg(long, default_value_t = Persistence::default().n)]
    pub persist_n: usize,
    /// How raw logs are read.
    #[command(flatten)]
    pub input: InputArgs,
    /// Also write one analysis MCAP log per input into this folder (for the dashboards).
    #[arg(long)]
    pub mcap_dir: Option<PathBuf>,
}

/// `--fail-on` levels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FailOn {
    /// Fail on alert or danger.
    Alert,
    /// Fail on danger.
    Danger,
}

/// Options from the arguments, checked.
fn options(args: &Args) -> CliResult<CompareOptions> {
    compare_options(args.alert_z, args.danger_z, args.persist_k, args.persist_n)
        .map_err(anyhow::Error::msg)
}

/// Exit code for `--fail-on`.
fn exit_code(verdicts: &[LogVerdict], fail_on: Option<FailOn>) -> i32 {
    let threshold = match fail_on {
        None => return 0,
        Some(FailOn::Alert) => Level::Alert,
        Some(FailOn::Danger) => Level::Danger,
    };
    i32::from(verdicts.iter().any(|v| v.status >= threshold))
}

/// Runs `gearcm compare`.
pub(crate) fn run(args: &Args, json_out: bool) -> CliResult<i32> {
    let mut inputs = args.inputs.clone();
    inputs.push(args.baseline.clone());
    inputs.extend(args.input.gear.clone());
    inputs.extend(args.input.operating.manifest.clone());
    refuse_out_among(&args.out, &inputs)?;
    if let Some(d) = &args.mcap_dir {
        refuse_out_among(d, &inputs)?;
    }
    let baseline = read_baseline(&args.baseline)?;
    let options = options(args)?;
    let context = || format!("comparing with {}", args.baseline.display());
    check_gear(&args.input, &baseline).with_context(context)?;
    let logs: Vec<&PathBuf> = args.inputs.iter().filter(|p| !is_table(p)).collect();
    let settings = settings(&args.input, &logs).with_context(context)?;
    let bar = progress_bar(
        args.inputs.len(),
        "{bar:30} {pos}/{len} files {msg}",
        json_out,
    );
    let points = operating(&args.input.operating, &args.inputs)?;
    let compared = compare_inputs(
        &args.inputs,
        &settings,
        &points,
        &baseline,
        options,
        &|| bar.inc(1),
    );
    bar.finish_and_clear();
    for note in &compared.notes {
        errln!("warning: {note}");
    }
    let analysis = match &args.mcap_dir {
        Some(d) => write_analysis_logs(d, &compared)?,
        None => Vec::new(),
    };
    let verdicts = &compared.verdicts;
    let written = flag_table(verdicts, &compared.options)
        .write(&args.out)
        .with_context(|| format!("writing the flag table {}", args.out.display()))?;
    let code = exit_code(verdicts, args.fail_on);
    if json_out {
        print_json(&json!({
            "logs": verdicts.iter().map(verdict_json).collect::<Vec<_>>(),
            "baseline": args.baseline.display().to_string(),
            "baseline_kind": baseline.kind.name(),
            "out": written.display().to_string(),
            "exit_code": code,
            "analysis_logs": analysis.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
        }));
    } else {
        for v in verdicts {
            outln!(
                "{:<7} score {:>8.1}  {}  {}",
                v.status.name(),
                v.score,
                v.file,
                v.diagnosis.text
            );
        }
        outln!(
            "{} log(s) against the {} baseline {} -> {}",
            verdicts.len(),
            baseline.kind.name(),
            args.baseline.display(),
            written.display()
        );
    }
    Ok(code)
}
