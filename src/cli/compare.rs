//! `gearcm compare`: logs or feature tables against a baseline; deviations, flags, a status,
//! score and diagnosis per log.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use serde_json::json;

use crate::baseline::{Baseline, FeatureSet};
use crate::features::FEATURE_SCHEMA_VERSION;
use crate::flags::{
    CompareOptions, Level, LogVerdict, Persistence, Thresholds, compare, unanalysed_log,
};
use crate::io::csv_log::is_csv_path;
use crate::io::feature_table::{is_feature_csv, read_feature_table};
use crate::io::table::{Column, Table};

use super::baseline::read_baseline;
use super::features::{ChannelPlot, Extracted, InputArgs, extract};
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
    /// |z| of an alert.
    #[arg(long, default_value_t = Thresholds::default().alert)]
    pub alert_z: f64,
    /// |z| of a danger.
    #[arg(long, default_value_t = Thresholds::default().danger)]
    pub danger_z: f64,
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

/// What a comparison gave.
pub(crate) struct Compared {
    pub verdicts: Vec<LogVerdict>,
    pub options: CompareOptions,
    /// The last window of each raw-log channel (none for feature tables).
    pub plots: Vec<ChannelPlot>,
}

fn is_table(path: &Path) -> bool {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    ext == "parquet" || (ext == "csv" && is_feature_csv(path))
}

/// Options from the arguments, checked.
pub(crate) fn options(args: &Args) -> CliResult<CompareOptions> {
    let mut o = CompareOptions::default();
    if !(args.alert_z.is_finite() && args.alert_z > 0.0 && args.danger_z > args.alert_z) {
        bail!(
            "--alert-z {} --danger-z {}: thresholds must be positive with danger above alert",
            args.alert_z,
            args.danger_z
        );
    }
    if args.persist_k == 0 || args.persist_n < args.persist_k {
        bail!(
            "--persist-k {} --persist-n {}: need 1 <= k <= n",
            args.persist_k,
            args.persist_n
        );
    }
    o.thresholds.alert = args.alert_z;
    o.thresholds.danger = args.danger_z;
    o.persistence = Persistence {
        k: args.persist_k,
        n: args.persist_n,
    };
    Ok(o)
}

/// Reads inputs (raw logs through the feature extractor, tables as they are) and compares
/// them; inputs that fail are unanalysed logs.
pub(crate) fn compare_inputs(
    inputs: &[PathBuf],
    input: &InputArgs,
    baseline: &Baseline,
    options: CompareOptions,
    quiet: bool,
) -> CliResult<Compared> {
    let (tables, logs): (Vec<&PathBuf>, Vec<&PathBuf>) = inputs.iter().partition(|p| is_table(p));
    let mut set = FeatureSet::default();
    let mut failed: Vec<(String, String)> = Vec::new();
    for t in &tables {
        match read_feature_table(t, FEATURE_SCHEMA_VERSION) {
            Ok(s) => set.merge(s),
            Err(e) => {
                eprintln!("warning: {e}");
                failed.push((t.display().to_string(), e.to_string()));
            }
        }
    }
    let mut plots = Vec::new();
    if let (Some(g), Some(b)) = (&input.gear, &baseline.gear) {
        let id = super::baseline::identity(g)?;
        if (id.pinion_teeth, id.gear_teeth) != (b.pinion_teeth, b.gear_teeth) {
            bail!(
                "--gear {}: {} has {}/{} teeth, the baseline is for {} with {}/{}: build a baseline of this pair",
                g.display(),
                id.name,
                id.pinion_teeth,
                id.gear_teeth,
                b.name,
                b.pinion_teeth,
                b.gear_teeth
            );
        }
    }
    if !logs.is_empty() {
        let logs: Vec<PathBuf> = logs.into_iter().cloned().collect();
        if input.sample_rate_hz.is_none()
            && let Some(csv) = logs.iter().find(|p| is_csv_path(p))
        {
            bail!(
                "{}: a CSV log carries no sampling rate: give --sample-rate-hz",
                csv.display()
            );
        }
        let settings = super::features::settings(input, &logs)?;
        let Extracted {
            mut rows,
            plots: p,
            failed: f,
            files,
        } = extract(&logs, &settings, quiet);
        plots = p;
        // A log of another gear pair (by its metadata) is not judged against this baseline.
        if let Some(b) = &baseline.gear {
            for summary in &files {
                let teeth = (
                    summary["pinion_teeth"].as_u64(),
                    summary["gear_teeth"].as_u64(),
                );
                if let (Some(zp), Some(zg)) = teeth
                    && summary["rows"].as_u64() != Some(0)
                    && (zp, zg) != (u64::from(b.pinion_teeth), u64::from(b.gear_teeth))
                    && let Some(name) = summary["file"].as_str()
                {
                    failed.push((
                        name.to_string(),
                        format!(
                            "the log's gear pair has {zp}/{zg} teeth, the baseline's ({}) {}/{}",
                            b.name, b.pinion_teeth, b.gear_teeth
                        ),
                    ));
                    rows.retain(|r| r.file != name);
                }
            }
        }
        for (p, e) in f {
            failed.push((p.display().to_string(), e));
        }
        for s in &files {
            if s["rows"].as_u64() == Some(0)
                && let Some(name) = s["file"].as_str()
            {
                failed.push((
                    name.to_string(),
                    "the log gave no full feature window (too short for --window-s?)".into(),
                ));
            }
        }
        if !rows.is_empty() {
            set.merge(FeatureSet::from_rows(&rows));
        }
    }
    let mut verdicts = if set.records.is_empty() {
        Vec::new()
    } else {
        compare(&set, baseline, &options)
    };
    for (file, reason) in failed {
        verdicts.push(unanalysed_log(&file, &reason));
    }
    Ok(Compared {
        verdicts,
        options,
        plots,
    })
}

/// The JSON of one log's verdict.
pub(crate) fn verdict_json(v: &LogVerdict) -> serde_json::Value {
    json!({
        "file": v.file,
        "status": v.status.name(),
        "score": v.score,
        "analysed": v.analysed,
        "diagnosis": v.diagnosis.text,
        "finding": v.diagnosis.finding.name(),
        "gear": v.diagnosis.gear,
        "evidence": v.diagnosis.evidence,
        "channels": v.channels.iter().map(|c| json!({
            "channel": c.channel,
            "status": c.status.name(),
            "score": c.score,
            "analysed": c.analysed,
            "windows": c.windows.len(),
            "finding": c.diagnosis.finding.name(),
            "notes": c.notes,
        })).collect::<Vec<_>>(),
    })
}

/// The flag table: one row per (file, channel, window) with the score, levels and the `z` of
/// every monitored feature.
pub(crate) fn flag_table(verdicts: &[LogVerdict], options: &CompareOptions) -> Table {
    let mut file = Vec::new();
    let mut channel = Vec::new();
    let mut start = Vec::new();
    let mut score = Vec::new();
    let mut level = Vec::new();
    let mut persistent = Vec::new();
    let mut pscore = Vec::new();
    let mut status = Vec::new();
    let mut finding = Vec::new();
    let mut z: Vec<Vec<f64>> = vec![Vec::new(); options.monitored.len()];
    for v in verdicts {
        for c in &v.channels {
            for w in &c.windows {
                file.push(v.file.clone());
                channel.push(c.channel.clone());
                start.push(w.window_start_s);
                score.push(w.score);
                level.push(w.level.map_or("n/a", |l| l.name()).to_string());
                persistent.push(w.persistent_level.name().to_string());
                pscore.push(w.persistent_score);
                status.push(c.status.name().to_string());
                finding.push(c.diagnosis.finding.name().to_string());
                for (k, name) in options.monitored.iter().enumerate() {
                    z[k].push(
                        w.deviations
                            .iter()
                            .find(|d| &d.name == name)
                            .and_then(|d| d.z)
                            .unwrap_or(f64::NAN),
                    );
                }
            }
        }
        if v.channels.is_empty() {
            file.push(v.file.clone());
            channel.push(String::new());
            start.push(f64::NAN);
            score.push(f64::NAN);
            level.push("n/a".into());
            persistent.push(v.status.name().into());
            pscore.push(f64::NAN);
            status.push(v.status.name().into());
            finding.push(v.diagnosis.finding.name().into());
            for col in &mut z {
                col.push(f64::NAN);
            }
        }
    }
    let mut t = Table::default();
    t.push("file", Column::Str(file));
    t.push("channel", Column::Str(channel));
    t.push("window_start_s", Column::F64(start));
    t.push("score", Column::F64(score));
    t.push("level", Column::Str(level));
    t.push("persistent_score", Column::F64(pscore));
    t.push("persistent_level", Column::Str(persistent));
    t.push("channel_status", Column::Str(status));
    t.push("finding", Column::Str(finding));
    for (name, col) in options.monitored.iter().zip(z) {
        t.push(format!("z_{name}"), Column::F64(col));
    }
    t
}

/// Exit code for `--fail-on`.
pub(crate) fn exit_code(verdicts: &[LogVerdict], fail_on: Option<FailOn>) -> i32 {
    let threshold = match fail_on {
        None => return 0,
        Some(FailOn::Alert) => Level::Alert,
        Some(FailOn::Danger) => Level::Danger,
    };
    i32::from(verdicts.iter().any(|v| v.status >= threshold))
}

/// Runs `gearcm compare`.
pub(crate) fn run(args: &Args, json_out: bool) -> CliResult<i32> {
    let baseline = read_baseline(&args.baseline)?;
    let options = options(args)?;
    let compared = compare_inputs(&args.inputs, &args.input, &baseline, options, json_out)
        .with_context(|| format!("comparing with {}", args.baseline.display()))?;
    let analysis = match &args.mcap_dir {
        Some(d) => super::report::write_analysis_logs(d, &compared)?,
        None => Vec::new(),
    };
    let Compared {
        verdicts, options, ..
    } = compared;
    let written = flag_table(&verdicts, &options)
        .write(&args.out)
        .with_context(|| format!("writing the flag table {}", args.out.display()))?;
    let code = exit_code(&verdicts, args.fail_on);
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
        for v in &verdicts {
            println!(
                "{:<7} score {:>8.1}  {}  {}",
                v.status.name(),
                v.score,
                v.file,
                v.diagnosis.text
            );
        }
        println!(
            "{} log(s) against the {} baseline {} -> {}",
            verdicts.len(),
            baseline.kind.name(),
            args.baseline.display(),
            written.display()
        );
    }
    Ok(code)
}
