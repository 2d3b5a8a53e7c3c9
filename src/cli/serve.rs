//! `gearcm serve`: the condition-monitoring service ([`crate::serve`]): watches an inbox,
//! writes the feature and flag lake, answers on HTTP.

use std::path::PathBuf;

use crate::serve::config::{FileConfig, ServeConfig};

use super::CliResult;

/// Arguments of `gearcm serve`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  gearcm serve --inbox inbox --baseline baseline.json --lake lake\n  \
gearcm serve --inbox inbox --baseline b.json --lake lake --listen 127.0.0.1:0\n  \
gearcm serve --config serve.toml --settle-s 5\n\n\
Drop logs (.mcap; .csv/.csv.gz with sample_rate_hz) into INBOX/<asset>/ (a file directly in \
the inbox is the asset of its name up to the first dot). A file is read once complete: not a \
*.part name, unchanged for --settle-s, and (MCAP) ending with the MCAP footer. Rows go to \
LAKE/{features,flags}/asset_id=<asset>/date=<yyyy-mm-dd>/part-serve-<content>-<k>.parquet, the \
checkpoint to LAKE/_serve/. The bound address is printed as one JSON line on stdout, \
{\"listen\": \"127.0.0.1:PORT\"}. Endpoints: /healthz /readyz /metrics /api/v1/status \
/api/v1/assets /api/v1/assets/{asset}/verdicts?since=S and POST /api/v1/baselines/reload \
(or SIGHUP). SIGTERM or Ctrl-C: stop intake, drain, exit 0 within --shutdown-timeout-s; a \
second signal exits at once. Flags override the --config file's keys; its unknown keys are \
errors."
)]
pub struct Args {
    /// A TOML file of settings (keys as the flags with `_`: inbox, lake, baseline, listen,
    /// poll_interval_s, settle_s, shutdown_timeout_s, queue_files, workers, window_s,
    /// sample_rate_hz, shaft_hz, gear, alert_z, danger_z, persist_k, persist_n, and a
    /// `[baselines]` table of per-asset baseline files).
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// The folder the loggers drop logs into.
    #[arg(long, value_name = "DIR")]
    pub inbox: Option<PathBuf>,
    /// The default baseline (JSON from `gearcm baseline`).
    #[arg(long, value_name = "FILE")]
    pub baseline: Option<PathBuf>,
    /// The lake folder.
    #[arg(long, value_name = "DIR")]
    pub lake: Option<PathBuf>,
    /// HTTP address [default: 127.0.0.1:8080]; port 0 takes a free port.
    #[arg(long, value_name = "ADDR")]
    pub listen: Option<String>,
    /// The polling period of the inbox (s) [default: 1].
    #[arg(long)]
    pub poll_interval_s: Option<f64>,
    /// A file is complete once unchanged this long (s) [default: 2].
    #[arg(long)]
    pub settle_s: Option<f64>,
    /// On SIGTERM, exit within this (s) [default: 25].
    #[arg(long)]
    pub shutdown_timeout_s: Option<f64>,
    /// Files waiting for a worker at most [default: 2 x workers].
    #[arg(long)]
    pub queue_files: Option<usize>,
    /// Files analysed at once [default: the CPUs].
    #[arg(long)]
    pub workers: Option<usize>,
    /// Feature window (s) [default: 1].
    #[arg(long)]
    pub window_s: Option<f64>,
    /// Sampling rate of CSV logs (Hz).
    #[arg(long)]
    pub sample_rate_hz: Option<f64>,
    /// Constant pinion shaft speed (Hz) instead of the tacho.
    #[arg(long)]
    pub shaft_hz: Option<f64>,
    /// Gear pair file (TOML) giving the tooth counts.
    #[arg(long)]
    pub gear: Option<PathBuf>,
}

/// Runs `gearcm serve`.
pub fn run(args: &Args) -> CliResult<i32> {
    let file = match &args.config {
        Some(p) => FileConfig::read(p)?,
        None => FileConfig::default(),
    };
    let flags = FileConfig {
        inbox: args.inbox.clone(),
        lake: args.lake.clone(),
        baseline: args.baseline.clone(),
        listen: args.listen.clone(),
        poll_interval_s: args.poll_interval_s,
        settle_s: args.settle_s,
        shutdown_timeout_s: args.shutdown_timeout_s,
        queue_files: args.queue_files,
        workers: args.workers,
        window_s: args.window_s,
        sample_rate_hz: args.sample_rate_hz,
        shaft_hz: args.shaft_hz,
        gear: args.gear.clone(),
        ..FileConfig::default()
    };
    let config = ServeConfig::from_file(file.overridden_by(flags))?;
    let code = crate::serve::run(config, |addr| {
        outln!("{}", serde_json::json!({ "listen": addr.to_string() }));
    })?;
    Ok(code)
}
