//! `gearcm report`: the self-contained HTML report of logs compared with a baseline, and the
//! analysis MCAP logs the dashboards show ([`crate::pipeline::report`]).

use std::path::PathBuf;

use serde_json::json;

use crate::flags::CompareOptions;
use crate::io::baseline_file::read_baseline;
use crate::pipeline::compare::{compare_inputs, is_table};
use crate::pipeline::report::{report_data, write_analysis_logs, write_report};

use super::common::{InputArgs, check_gear, operating, progress_bar, refuse_out_among, settings};
use super::{CliResult, print_json};

/// Arguments of `gearcm report`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  gearcm report logs/*.mcap --baseline baseline.json --out report.html\n  \
gearcm report run.mcap --baseline b.json --out r.html --mcap-dir analysis --json\n\n\
The report is one HTML file with no external resource (open it anywhere, offline). Raw logs \
give the spectrum and TSA plots; feature tables give the trends and tables only."
)]
pub struct Args {
    /// The `compare` options and inputs.
    #[command(flatten)]
    pub compare: ReportCompareArgs,
    /// Output HTML file.
    #[arg(long)]
    pub out: PathBuf,
    /// Title of the report.
    #[arg(long, default_value = "gearcm condition report")]
    pub title: String,
    /// Also write one analysis MCAP log per input into this folder (for the dashboards).
    #[arg(long)]
    pub mcap_dir: Option<PathBuf>,
}

/// Inputs and comparison settings of `report` (as `compare`, without `--out`/`--fail-on`).
#[derive(Debug, clap::Args)]
pub struct ReportCompareArgs {
    /// Logs or feature tables.
    #[arg(required = true, num_args = 1..)]
    pub inputs: Vec<PathBuf>,
    /// Baseline JSON (from `gearcm baseline`).
    #[arg(long)]
    pub baseline: PathBuf,
    /// How raw logs are read.
    #[command(flatten)]
    pub input: InputArgs,
}

/// Runs `gearcm report`.
pub(crate) fn run(args: &Args, json_out: bool) -> CliResult<i32> {
    let a = &args.compare;
    let mut inputs = a.inputs.clone();
    inputs.push(a.baseline.clone());
    inputs.extend(a.input.gear.clone());
    inputs.extend(a.input.operating.manifest.clone());
    refuse_out_among(&args.out, &inputs)?;
    let baseline = read_baseline(&a.baseline)?;
    check_gear(&a.input, &baseline)?;
    let logs: Vec<&PathBuf> = a.inputs.iter().filter(|p| !is_table(p)).collect();
    let settings = settings(&a.input, &logs)?;
    let bar = progress_bar(a.inputs.len(), "{bar:30} {pos}/{len} files {msg}", json_out);
    let points = operating(&a.input.operating, &a.inputs)?;
    let compared = compare_inputs(
        &a.inputs,
        &settings,
        &points,
        &baseline,
        CompareOptions::default(),
        &|| bar.inc(1),
    );
    bar.finish_and_clear();
    for note in &compared.notes {
        errln!("warning: {note}");
    }
    let note = format!(
        "{} input(s) compared with {}; every simulated log says its seed and scenario in its metadata.",
        a.inputs.len(),
        a.baseline.display()
    );
    let data = report_data(&args.title, &note, &baseline, &a.baseline, &compared);
    let path = write_report(&data, &args.out)?;
    let analysis = match &args.mcap_dir {
        Some(d) => write_analysis_logs(d, &compared)?,
        None => Vec::new(),
    };
    if json_out {
        print_json(&json!({
            "path": path.display().to_string(),
            "logs": compared.verdicts.len(),
            "analysis_logs": analysis.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
        }));
    } else {
        outln!(
            "report of {} log(s) -> {}",
            compared.verdicts.len(),
            path.display()
        );
    }
    Ok(0)
}
