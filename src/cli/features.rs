//! `gearcm features`: the feature table of MCAP or CSV logs, one row per (file, channel,
//! window).
//!
//! Each file is streamed: blocks of samples go into one window buffer per channel, and a full
//! window of `--window-s` seconds goes to the channel's [`Extractor`]; a window left shorter at
//! the end of a channel (or before a gap in an MCAP channel) is dropped and counted. Files are
//! processed in parallel. A file that cannot be read is listed under `failed` and the others
//! still go into the table.

use std::path::{Path, PathBuf};

use anyhow::{Context, anyhow, bail};
use rayon::prelude::*;
use serde_json::json;

use crate::features::{
    Extractor, ExtractorConfig, FEATURE_SCHEMA_VERSION, FeatureRow, Kinematics, RunState,
    SpeedSource,
};
use crate::io::config::{load_gear_file, parse_gear_file};
use crate::io::csv_log::{CsvLog, is_csv_path};
use crate::io::feature_table::table_from_rows;
use crate::io::mcap::{LogReader, TOPIC_TACHO, VIBRATION_TOPIC_PREFIX};

use super::{CliResult, print_json};

/// Rows of a CSV log read at a time.
const CSV_BLOCK_ROWS: usize = 8192;

/// Fewest samples a window may hold: below this the Welch spectrum has too few bins to be of use.
pub const MIN_WINDOW_SAMPLES: usize = 64;

/// Unit written for CSV channels, whose files carry none.
pub const CSV_UNIT: &str = "unknown";

/// Tacho pulse-train levels (fractions of the range between its lowest and highest sample): a
/// rising edge is a crossing of [`TACHO_EDGE_LEVEL`] after the signal was at or below
/// [`TACHO_REARM_LEVEL`], so noise on the high level cannot give a second edge.
const TACHO_EDGE_LEVEL: f64 = 0.5;
const TACHO_REARM_LEVEL: f64 = 0.25;

/// Arguments of `gearcm features`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  gearcm features run.mcap --out features.parquet\n  \
gearcm features logs/*.mcap --gear datasets/gears/spur-22-133.toml --window-s 0.5 --out f.parquet --json\n  \
gearcm features h30hz0.csv.gz --sample-rate-hz 12800 --out f.csv\n  \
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

/// How logs are read into features (shared by `features` and `compare`).
#[derive(Debug, Clone, clap::Args)]
pub struct InputArgs {
    /// Sampling rate of CSV logs (Hz); required for CSV, ignored for MCAP (which stores it).
    #[arg(long)]
    pub sample_rate_hz: Option<f64>,
    /// Gear pair file (TOML) giving the tooth counts. Default: the gear text in an MCAP log's
    /// `gearcm` metadata, else none.
    #[arg(long)]
    pub gear: Option<PathBuf>,
    /// Window length (s).
    #[arg(long, default_value_t = 1.0)]
    pub window_s: f64,
    /// Constant pinion shaft speed (Hz, revolutions per second); overrides the tacho.
    #[arg(long)]
    pub shaft_hz: Option<f64>,
}

/// What one file gave.
struct FileOutcome {
    rows: Vec<FeatureRow>,
    plots: Vec<ChannelPlot>,
    summary: serde_json::Value,
}

/// The last window of a channel as the report draws it: its Welch amplitude spectrum, the
/// TSA of each shaft and the frequencies to mark.
#[derive(Debug, Clone)]
pub(crate) struct ChannelPlot {
    pub(crate) file: String,
    pub(crate) channel: String,
    pub(crate) unit: String,
    pub(crate) window_start_s: f64,
    pub(crate) frequency_step_hz: f64,
    pub(crate) amplitude: Vec<f64>,
    /// TSA of the pinion shaft (or detected line) and of the gear shaft (empty: none).
    pub(crate) tsa: [Vec<f64>; 2],
    pub(crate) shaft_hz: Option<f64>,
    pub(crate) gear_shaft_hz: Option<f64>,
    pub(crate) mesh_hz: Option<f64>,
    pub(crate) teeth: Option<(u32, u32)>,
}

impl ChannelWindows {
    /// The plot of the last full window, if there was one.
    fn plot(&self, teeth: Option<(u32, u32)>) -> Option<ChannelPlot> {
        let last = self.rows.last()?;
        let spectrum = self.extractor.spectrum();
        Some(ChannelPlot {
            file: last.file.clone(),
            channel: self.channel.clone(),
            unit: self.unit.clone(),
            window_start_s: last.window_start_s,
            frequency_step_hz: spectrum.frequency_step_hz,
            amplitude: spectrum.amplitude.clone(),
            tsa: [
                self.extractor.last_tsa(false).to_vec(),
                self.extractor.last_tsa(true).to_vec(),
            ],
            shaft_hz: last.features.shaft_frequency_hz,
            gear_shaft_hz: last.features.gear_shaft_frequency_hz,
            mesh_hz: last.features.mesh_frequency_hz,
            teeth,
        })
    }
}

/// Settings shared by every file.
pub(crate) struct Settings {
    window_s: f64,
    sample_rate_hz: Option<f64>,
    teeth: Option<(u32, u32)>,
    shaft_hz: Option<f64>,
}

/// Settings shared by every file, checked.
pub(crate) fn settings(input: &InputArgs, logs: &[PathBuf]) -> CliResult<Settings> {
    if !(input.window_s.is_finite() && input.window_s > 0.0) {
        bail!(
            "--window-s {}: the window length must be a finite positive number of seconds",
            input.window_s
        );
    }
    if let Some(fs) = input.sample_rate_hz
        && !(fs.is_finite() && fs > 0.0)
    {
        bail!("--sample-rate-hz {fs}: the sampling rate must be a finite positive number of Hz");
    }
    if let Some(f) = input.shaft_hz
        && !(f.is_finite() && f > 0.0)
    {
        bail!("--shaft-hz {f}: the shaft speed must be a finite positive number of Hz");
    }
    if input.sample_rate_hz.is_none()
        && let Some(csv) = logs.iter().find(|p| is_csv_path(p))
    {
        bail!(
            "{}: a CSV log carries no sampling rate: give --sample-rate-hz",
            csv.display()
        );
    }
    let teeth = match &input.gear {
        Some(path) => {
            let g = load_gear_file(path)?;
            Some((g.spec.pinion.teeth, g.spec.gear.teeth))
        }
        None => None,
    };
    Ok(Settings {
        window_s: input.window_s,
        sample_rate_hz: input.sample_rate_hz,
        teeth,
        shaft_hz: input.shaft_hz,
    })
}

/// What a set of files gave: rows sorted by (file, channel, window), per-file summaries and
/// the files that failed (with the reason).
pub(crate) struct Extracted {
    pub(crate) rows: Vec<FeatureRow>,
    pub(crate) plots: Vec<ChannelPlot>,
    pub(crate) files: Vec<serde_json::Value>,
    pub(crate) failed: Vec<(PathBuf, String)>,
}

/// Extracts the features of `logs` in parallel, with a progress bar unless `quiet`; a file
/// that fails is reported on stderr and listed, the others are kept.
pub(crate) fn extract(logs: &[PathBuf], settings: &Settings, quiet: bool) -> Extracted {
    let bar = if quiet {
        indicatif::ProgressBar::hidden()
    } else {
        let bar = indicatif::ProgressBar::new(logs.len() as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} files {msg}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    };
    let outcomes: Vec<Result<FileOutcome, anyhow::Error>> = logs
        .par_iter()
        .map(|path| {
            let r = process_file(path, settings);
            bar.inc(1);
            r
        })
        .collect();
    bar.finish_and_clear();
    let mut rows = Vec::new();
    let mut plots = Vec::new();
    let mut files = Vec::new();
    let mut failed = Vec::new();
    for (path, outcome) in logs.iter().zip(outcomes) {
        match outcome {
            Ok(o) => {
                rows.extend(o.rows);
                plots.extend(o.plots);
                files.push(o.summary);
            }
            Err(e) => {
                let msg = one_line(&e);
                eprintln!("warning: skipped {}: {msg}", path.display());
                failed.push((path.clone(), msg));
            }
        }
    }
    rows.sort_by(|a, b| {
        a.file
            .cmp(&b.file)
            .then_with(|| a.channel.cmp(&b.channel))
            .then_with(|| a.window_start_s.total_cmp(&b.window_start_s))
    });
    Extracted {
        rows,
        plots,
        files,
        failed,
    }
}

/// Runs `gearcm features`.
pub fn run(args: &Args, json_out: bool) -> CliResult<i32> {
    let settings = settings(&args.input, &args.logs)?;
    let Extracted {
        rows,
        files,
        failed,
        ..
    } = extract(&args.logs, &settings, json_out);
    let failed: Vec<serde_json::Value> = failed
        .iter()
        .map(|(p, e)| json!({ "file": p.display().to_string(), "error": e }))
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
        eprintln!("error: {reason}");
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
        println!(
            "{n_rows} feature rows from {} file(s) ({} failed) -> {}",
            files.len(),
            failed.len(),
            written.display()
        );
    }
    Ok(0)
}

/// The error and its causes on one line.
fn one_line(e: &anyhow::Error) -> String {
    e.chain()
        .map(|c| c.to_string())
        .collect::<Vec<_>>()
        .join(": ")
        .replace('\n', " ")
}

/// The windows of one channel being cut and extracted.
struct ChannelWindows {
    channel: String,
    unit: String,
    sample_rate_hz: f64,
    window_len: usize,
    /// Samples of the window being filled.
    buf: Vec<f64>,
    /// Channel sample index of `buf[0]`.
    start_index: u64,
    /// Channel sample index the next sample will have.
    next_index: u64,
    extractor: Extractor,
    run: RunState,
    rows: Vec<FeatureRow>,
    /// Time of sample 0 (ns since the Unix epoch), where the log gives it.
    start_time_ns: Option<u64>,
    load_nm: Option<f64>,
    label: String,
    dropped_windows: u64,
    dropped_samples: u64,
    nonfinite_samples: u64,
}

impl ChannelWindows {
    fn new(channel: &str, unit: &str, sample_rate_hz: f64, window_s: f64) -> CliResult<Self> {
        let window_len = (window_s * sample_rate_hz).round() as usize;
        if window_len < MIN_WINDOW_SAMPLES {
            bail!(
                "channel `{channel}`: --window-s {window_s} at {sample_rate_hz} Hz gives {window_len} samples; a window needs at least {MIN_WINDOW_SAMPLES}"
            );
        }
        let extractor = Extractor::new(
            sample_rate_hz,
            window_len,
            ExtractorConfig::for_window(sample_rate_hz, window_len),
        )
        .with_context(|| format!("channel `{channel}`"))?;
        Ok(Self {
            channel: channel.to_string(),
            unit: unit.to_string(),
            sample_rate_hz,
            window_len,
            buf: Vec::with_capacity(window_len),
            start_index: 0,
            next_index: 0,
            extractor,
            run: RunState::default(),
            rows: Vec::new(),
            start_time_ns: None,
            load_nm: None,
            label: String::new(),
            dropped_windows: 0,
            dropped_samples: 0,
            nonfinite_samples: 0,
        })
    }

    /// Drops the partial window (before a gap or at the end).
    fn drop_partial(&mut self) {
        if !self.buf.is_empty() {
            self.dropped_windows += 1;
            self.dropped_samples += self.buf.len() as u64;
            self.buf.clear();
        }
    }

    /// Adds samples whose first has channel index `first_index`.
    fn push<T: Copy + Into<f64>>(
        &mut self,
        first_index: u64,
        samples: &[T],
        file: &str,
        kin: &Kinematics,
    ) -> CliResult<()> {
        let mut samples = samples;
        if first_index > self.next_index {
            // Gap: the window in progress would span missing samples.
            self.drop_partial();
            self.next_index = first_index;
        } else if first_index < self.next_index {
            // Overlap: skip the samples already seen.
            let skip = ((self.next_index - first_index) as usize).min(samples.len());
            samples = &samples[skip..];
        }
        if self.buf.is_empty() {
            self.start_index = self.next_index;
        }
        for &s in samples {
            self.buf.push(s.into());
            self.next_index += 1;
            if self.buf.len() == self.window_len {
                let window_start_s = self.start_index as f64 / self.sample_rate_hz;
                let features = self
                    .extractor
                    .extract(&self.buf, window_start_s, kin, &mut self.run)
                    .with_context(|| {
                        format!(
                            "{file}: channel `{}` window at {window_start_s} s",
                            self.channel
                        )
                    })?;
                self.nonfinite_samples += features.nonfinite_count;
                self.rows.push(FeatureRow {
                    file: file.to_string(),
                    channel: self.channel.clone(),
                    unit: self.unit.clone(),
                    window_start_s,
                    window_start_utc_us: self
                        .start_time_ns
                        .map(|t0| (t0 / 1000) as i64 + (window_start_s * 1e6).round() as i64),
                    load_nm: self.load_nm,
                    label: self.label.clone(),
                    features,
                });
                self.buf.clear();
                self.start_index = self.next_index;
            }
        }
        Ok(())
    }
}

/// Reads one file into rows.
fn process_file(path: &Path, settings: &Settings) -> CliResult<FileOutcome> {
    if is_csv_path(path) {
        process_csv(path, settings)
    } else {
        process_mcap(path, settings)
    }
}

/// The tooth counts of kinematics, when both are known.
fn kin_teeth(kin: &Kinematics) -> Option<(u32, u32)> {
    Some((kin.pinion_teeth()?, kin.gear_teeth()?))
}

/// The kinematics of a file and a word on where they came from.
fn kinematics(
    settings: &Settings,
    teeth: Option<(u32, u32)>,
    pulses: Option<Vec<f64>>,
) -> CliResult<Kinematics> {
    let (zp, zg) = match teeth {
        Some((p, g)) => (Some(p), Some(g)),
        None => (None, None),
    };
    let speed = match (settings.shaft_hz, pulses) {
        (Some(f), _) => SpeedSource::Constant { pinion_shaft_hz: f },
        (None, Some(p)) if p.len() >= 2 => SpeedSource::Tacho { pulse_times_s: p },
        _ => SpeedSource::Tacholess,
    };
    Ok(Kinematics::new(zp, zg, speed)?)
}

/// The JSON summary of one file.
fn summary(
    file: &str,
    format: &str,
    channels: &[ChannelWindows],
    kin: &Kinematics,
    teeth_from: &str,
    extra: serde_json::Value,
) -> serde_json::Value {
    let speed = match kin.speed() {
        SpeedSource::Constant { .. } => "constant",
        SpeedSource::Tacho { .. } => "tacho",
        SpeedSource::Tacholess => "tacholess",
    };
    let basis = if kin.pinion_teeth().is_some() {
        "mesh known from the tooth counts"
    } else {
        "no tooth counts: order-domain features of the shaft (or of a detected shaft line); mesh columns are null"
    };
    let rows: usize = channels.iter().map(|c| c.rows.len()).sum();
    json!({
        "file": file,
        "format": format,
        "rows": rows,
        "channels": channels.iter().map(|c| json!({
            "channel": c.channel,
            "unit": c.unit,
            "sample_rate_hz": c.sample_rate_hz,
            "window_samples": c.window_len,
            "rows": c.rows.len(),
            "dropped_windows": c.dropped_windows,
            "dropped_samples": c.dropped_samples,
            "nonfinite_samples": c.nonfinite_samples,
        })).collect::<Vec<_>>(),
        "speed_source": speed,
        "pinion_teeth": kin.pinion_teeth(),
        "gear_teeth": kin.gear_teeth(),
        "teeth_from": teeth_from,
        "order_basis": basis,
        "details": extra,
    })
}

fn process_csv(path: &Path, settings: &Settings) -> CliResult<FileOutcome> {
    let file = path.display().to_string();
    let fs = settings.sample_rate_hz.ok_or_else(|| {
        anyhow!("{file}: a CSV log carries no sampling rate: give --sample-rate-hz")
    })?;
    let mut log = CsvLog::open(path)?;
    let kin = kinematics(settings, settings.teeth, None)?;
    let mut channels = log
        .channels()
        .iter()
        .map(|c| ChannelWindows::new(c, CSV_UNIT, fs, settings.window_s))
        .collect::<CliResult<Vec<_>>>()
        .with_context(|| file.clone())?;
    let mut columns: Vec<Vec<f64>> = Vec::new();
    loop {
        for c in columns.iter_mut() {
            c.clear();
        }
        let first = log.rows_read();
        let n = log.read_rows(CSV_BLOCK_ROWS, &mut columns)?;
        if n == 0 {
            break;
        }
        for (ch, col) in channels.iter_mut().zip(&columns) {
            ch.push(first, col, &file, &kin)?;
        }
    }
    if log.rows_read() == 0 {
        bail!("{file}: the CSV log has a header but no data row");
    }
    for ch in channels.iter_mut() {
        ch.drop_partial();
    }
    let extra = json!({
        "rows_read": log.rows_read(),
        "unparsable_cells": log.unparsable_cells(),
        "nonfinite_cells": log.nonfinite_cells(),
    });
    let teeth_from = if settings.teeth.is_some() {
        "--gear"
    } else {
        "none"
    };
    let summary = summary(&file, "csv", &channels, &kin, teeth_from, extra);
    let plots = channels
        .iter()
        .filter_map(|c| c.plot(kin_teeth(&kin)))
        .collect();
    let rows = channels.into_iter().flat_map(|c| c.rows).collect();
    Ok(FileOutcome {
        rows,
        plots,
        summary,
    })
}

/// Rising-edge times (s) of a sampled once-per-revolution pulse train.
///
/// A first streamed pass finds the lowest and highest sample, `lo` and `hi`; the second marks an
/// edge where the signal rises through `lo + 0.5 (hi - lo)` after having been at or below
/// `lo + 0.25 (hi - lo)`, at the time interpolated linearly between the two samples either side
/// of the crossing. `None` when the train is flat (no edge can be told).
fn tacho_pulses(reader: &LogReader, channel: usize) -> CliResult<Option<Vec<f64>>> {
    let fs = reader.channels()[channel].sample_rate_hz;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for block in reader.blocks()? {
        let block = match block {
            Ok(b) => b,
            Err(e) if e.is_discontinuity() => continue,
            Err(e) => return Err(e.into()),
        };
        if block.channel != channel {
            continue;
        }
        for &s in &block.samples {
            let s = f64::from(s);
            if s.is_finite() {
                lo = lo.min(s);
                hi = hi.max(s);
            }
        }
    }
    if !(hi > lo) {
        return Ok(None);
    }
    let edge = lo + TACHO_EDGE_LEVEL * (hi - lo);
    let rearm = lo + TACHO_REARM_LEVEL * (hi - lo);
    let mut pulses = Vec::new();
    let mut armed = false;
    let mut prev: Option<(u64, f64)> = None;
    for block in reader.blocks()? {
        let block = match block {
            Ok(b) => b,
            Err(e) if e.is_discontinuity() => continue,
            Err(e) => return Err(e.into()),
        };
        if block.channel != channel {
            continue;
        }
        for (k, &s) in block.samples.iter().enumerate() {
            let i = block.first_sample_index + k as u64;
            let s = f64::from(s);
            if !s.is_finite() {
                prev = None;
                continue;
            }
            if s <= rearm {
                armed = true;
            }
            if armed && s >= edge {
                let t = match prev {
                    Some((pi, ps)) if pi + 1 == i && ps < edge => {
                        (pi as f64 + (edge - ps) / (s - ps)) / fs
                    }
                    _ => i as f64 / fs,
                };
                if pulses.last().is_none_or(|&p| t > p) {
                    pulses.push(t);
                }
                armed = false;
            }
            prev = Some((i, s));
        }
    }
    Ok(Some(pulses))
}

/// The pinion torque (N m) of a gearcm simulation, from the `config` key of its metadata
/// (`{"scenario": {"operating": {"torque_nm": ...}}}`); `None` for other logs.
fn metadata_torque_nm(extra: &std::collections::BTreeMap<String, String>) -> Option<f64> {
    let config: serde_json::Value = serde_json::from_str(extra.get("config")?).ok()?;
    config["scenario"]["operating"]["torque_nm"]
        .as_f64()
        .filter(|t| t.is_finite())
}

fn process_mcap(path: &Path, settings: &Settings) -> CliResult<FileOutcome> {
    let file = path.display().to_string();
    let reader = LogReader::open(path)?;
    let vib: Vec<usize> = reader
        .channels()
        .iter()
        .enumerate()
        .filter(|(_, c)| c.topic.starts_with(VIBRATION_TOPIC_PREFIX))
        .map(|(i, _)| i)
        .collect();
    if vib.is_empty() {
        let mut topics: Vec<String> = reader.channels().iter().map(|c| c.topic.clone()).collect();
        topics.extend(reader.other_topics().iter().cloned());
        bail!(
            "{file}: no `{VIBRATION_TOPIC_PREFIX}*` channel; topics found: {}",
            if topics.is_empty() {
                "none".to_string()
            } else {
                topics.join(", ")
            }
        );
    }
    let (teeth, teeth_from) = match settings.teeth {
        Some(t) => (Some(t), "--gear".to_string()),
        None => match reader.metadata().filter(|m| !m.gear.trim().is_empty()) {
            Some(m) => match parse_gear_file(&m.gear, path) {
                Ok(spec) => (
                    Some((spec.pinion.teeth, spec.gear.teeth)),
                    "log metadata".to_string(),
                ),
                Err(e) => (
                    None,
                    format!("none (the log's gear text does not parse: {e})"),
                ),
            },
            None => (None, "none".to_string()),
        },
    };
    let mut tacho_note = "no /tacho channel".to_string();
    let pulses = match (settings.shaft_hz, reader.channel_index(TOPIC_TACHO)) {
        (Some(_), _) => {
            tacho_note = "--shaft-hz given: /tacho not used".to_string();
            None
        }
        (None, Some(t)) => {
            let p = tacho_pulses(&reader, t).with_context(|| format!("{file}: {TOPIC_TACHO}"))?;
            tacho_note = match &p {
                None => "/tacho is flat: no pulse found".to_string(),
                Some(p) if p.len() < 2 => format!("/tacho holds {} pulse(s): too few", p.len()),
                Some(p) => format!("/tacho: {} pulses", p.len()),
            };
            p
        }
        (None, None) => None,
    };
    let kin = kinematics(settings, teeth, pulses).with_context(|| file.clone())?;
    let mut channels = vib
        .iter()
        .map(|&i| {
            let c = &reader.channels()[i];
            ChannelWindows::new(&c.topic, &c.unit, c.sample_rate_hz, settings.window_s)
        })
        .collect::<CliResult<Vec<_>>>()
        .with_context(|| file.clone())?;
    let load_nm = reader.metadata().and_then(|m| metadata_torque_nm(&m.extra));
    let label = reader
        .metadata()
        .map(|m| m.label.clone())
        .unwrap_or_default();
    for ch in channels.iter_mut() {
        ch.start_time_ns = reader.start_time_ns();
        ch.load_nm = load_nm;
        ch.label = label.clone();
    }
    // Index in `channels` of each reader channel, for the vibration ones.
    let mut slot = vec![None; reader.channels().len()];
    for (k, &i) in vib.iter().enumerate() {
        slot[i] = Some(k);
    }
    let mut discontinuities = Vec::new();
    for block in reader.blocks()? {
        let block = match block {
            Ok(b) => b,
            Err(e) if e.is_discontinuity() => {
                discontinuities.push(e.to_string());
                continue;
            }
            Err(e) => return Err(e.into()),
        };
        if let Some(k) = slot[block.channel] {
            channels[k].push(block.first_sample_index, &block.samples, &file, &kin)?;
        }
    }
    for ch in channels.iter_mut() {
        ch.drop_partial();
    }
    for d in &discontinuities {
        eprintln!("warning: {d}");
    }
    let extra = json!({
        "tacho": tacho_note,
        "discontinuities": discontinuities,
    });
    let summary = summary(&file, "mcap", &channels, &kin, &teeth_from, extra);
    let plots = channels
        .iter()
        .filter_map(|c| c.plot(kin_teeth(&kin)))
        .collect();
    let rows = channels.into_iter().flat_map(|c| c.rows).collect();
    Ok(FileOutcome {
        rows,
        plots,
        summary,
    })
}
