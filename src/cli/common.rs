//! What several subcommands share: the input flags of the feature stage, their check, the
//! verdict JSON and progress bars. Subcommand files import this module, never each other.

use std::path::{Path, PathBuf};

use anyhow::bail;
use indicatif::{ProgressBar, ProgressStyle};

use crate::baseline::{Baseline, GearIdentity};
use crate::features::{OperatingPoint, OperatingPoints};
use crate::geometry::Member;
use crate::io::config::load_gear_file;
use crate::io::csv_log::is_csv_path;
use crate::io::manifest::read_manifest;
use crate::io::regular::same_file;
use crate::pipeline::baseline::gear_identity;
use crate::pipeline::extract::{ExtractSettings, Extracted};

use super::CliResult;

pub use crate::pipeline::stiffness::DEFAULT_LINE_LOAD_N_PER_M;

/// How logs are read into features (shared by `features`, `compare` and `report`).
#[derive(Debug, Clone, clap::Args)]
pub struct InputArgs {
    /// Sampling rate of CSV logs (Hz, at most 1e7); required for CSV, ignored for MCAP (which
    /// stores it).
    #[arg(long)]
    pub sample_rate_hz: Option<f64>,
    /// Gear pair file (TOML) giving the tooth counts. Default: the gear text in an MCAP log's
    /// `gearcm` metadata, else none.
    #[arg(long)]
    pub gear: Option<PathBuf>,
    /// Window length (s), at most 3600 s and 4,194,304 samples at the channel's rate.
    #[arg(long, default_value_t = 1.0)]
    pub window_s: f64,
    /// Constant pinion shaft speed (Hz, revolutions per second, at most 2000); overrides the
    /// tacho.
    #[arg(long)]
    pub shaft_hz: Option<f64>,
    /// The operating point of each input.
    #[command(flatten)]
    pub operating: OperatingArgs,
}

/// The operating point of the inputs (shared by `features`, `baseline`, `compare` and
/// `report`): a manifest, or one load for all.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct OperatingArgs {
    /// Operating-point manifest (CSV, header `file,load` plus any of `load_unit`,
    /// `speed_rpm`, `asset_id`, `label`, `start_time_utc`): one row per input, matched by the
    /// path as given or by the file name.
    #[arg(long, conflicts_with = "load")]
    pub manifest: Option<PathBuf>,
    /// One load for every input of the call, in --load-unit.
    #[arg(long, allow_hyphen_values = true)]
    pub load: Option<f64>,
    /// Unit of --load (`%`, `N m`, `kW`, ...).
    #[arg(long, requires = "load")]
    pub load_unit: Option<String>,
}

/// `--condition` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Condition {
    /// Pool every load of a bin.
    None,
    /// Follow the load.
    Load,
}

/// The operating points of `inputs` from `--manifest` or `--load` (none: each log keeps its
/// own).
pub(crate) fn operating(args: &OperatingArgs, inputs: &[PathBuf]) -> CliResult<OperatingPoints> {
    if let Some(m) = &args.manifest {
        return Ok(read_manifest(m)?.assign(inputs)?);
    }
    match args.load {
        Some(l) if !l.is_finite() => bail!("--load {l}: the load must be a finite number"),
        Some(l) => Ok(OperatingPoints::uniform(
            inputs.iter().map(|p| p.display().to_string()),
            &OperatingPoint {
                load: Some(l),
                load_unit: args.load_unit.clone().unwrap_or_default(),
                ..OperatingPoint::default()
            },
        )),
        None => Ok(OperatingPoints::none()),
    }
}

/// The feature-stage settings of the flags, checked against the logs to read.
pub(crate) fn settings(input: &InputArgs, logs: &[impl AsRef<Path>]) -> CliResult<ExtractSettings> {
    let mut settings =
        ExtractSettings::checked(input.window_s, input.sample_rate_hz, None, input.shaft_hz)?;
    if input.sample_rate_hz.is_none()
        && let Some(csv) = logs.iter().find(|p| is_csv_path(p.as_ref()))
    {
        bail!(
            "{}: a CSV log carries no sampling rate: give --sample-rate-hz",
            csv.as_ref().display()
        );
    }
    if let Some(path) = &input.gear {
        let g = load_gear_file(path)?;
        settings.teeth = Some((g.spec.pinion.teeth, g.spec.gear.teeth));
    }
    Ok(settings)
}

/// Refuses an output path that is one of the inputs (the same file, through links too): writing
/// it would destroy the input.
pub(crate) fn refuse_out_among(out: &Path, inputs: &[impl AsRef<Path>]) -> CliResult<()> {
    if let Some(input) = inputs.iter().find(|i| same_file(out, i.as_ref())) {
        bail!(
            "--out {}: that is the input {} (the same file): writing it would destroy the input; choose another output path",
            out.display(),
            input.as_ref().display()
        );
    }
    Ok(())
}

/// The identity of a gear file.
pub(crate) fn identity(path: &Path) -> CliResult<GearIdentity> {
    Ok(gear_identity(&load_gear_file(path)?.spec))
}

/// Refuses `--gear` of another pair than the baseline's.
pub(crate) fn check_gear(input: &InputArgs, baseline: &Baseline) -> CliResult<()> {
    if let (Some(g), Some(b)) = (&input.gear, &baseline.gear) {
        let id = identity(g)?;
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
    Ok(())
}

/// Says on stderr what the feature stage skipped and the discontinuities it met.
pub(crate) fn say_extracted(extracted: &Extracted) {
    for d in &extracted.discontinuities {
        errln!("warning: {d}");
    }
    for (file, e) in &extracted.failed {
        errln!("warning: skipped {file}: {e}");
    }
    for w in &extracted.warnings {
        errln!("warning: {w}");
    }
}

/// A progress bar of `len` units (hidden when `quiet`).
pub(crate) fn progress_bar(len: usize, template: &str, quiet: bool) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len as u64);
    bar.set_style(
        ProgressStyle::with_template(template).unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}

pub(crate) use crate::pipeline::compare::verdict_json;

/// A gear of the pair on the command line.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum MemberArg {
    /// The pinion.
    Pinion,
    /// The gear.
    Gear,
}

impl From<MemberArg> for Member {
    fn from(m: MemberArg) -> Member {
        match m {
            MemberArg::Pinion => Member::Pinion,
            MemberArg::Gear => Member::Gear,
        }
    }
}
