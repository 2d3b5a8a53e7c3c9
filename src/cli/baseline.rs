//! `gearcm baseline`: the healthy baseline, from feature tables of healthy logs (data-driven) or
//! from simulations of the as-designed pair at its operating point (model-based).

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use serde_json::json;

use crate::baseline::{
    Baseline, BaselineKind, BaselineOptions, DEFAULT_MIN_WINDOWS, FeatureSet, GearIdentity,
};
use crate::features::FEATURE_SCHEMA_VERSION;
use crate::io::config::load_gear_file;
use crate::io::feature_table::read_feature_table;
use crate::io::scenario::load_scenario;

use super::features::{Extracted, InputArgs, extract};
use super::simulate::{RunInput, execute};
use super::{CliResult, print_json};

/// Arguments of `gearcm baseline`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  gearcm baseline healthy.parquet --out baseline.json\n  \
gearcm baseline fleet/*.parquet --gear datasets/gears/spur-22-133.toml --speed-bin-pct 5 --out b.json --json\n  \
gearcm baseline --model --scenario datasets/scenarios/seed000-healthy.toml --out model-baseline.json\n\n\
Data-driven: the feature tables (from `gearcm features`) of healthy logs only. Model-based \
(--model): gearcm simulates the scenario's as-designed pair (with its intended modifications) \
--runs times with new noise seeds and the operating point drawn within --speed-spread-pct and \
--load-spread-pct, and takes the statistics of those windows."
)]
pub struct Args {
    /// Feature tables (.parquet or .csv) of healthy logs.
    #[arg(num_args = 0..)]
    pub tables: Vec<PathBuf>,
    /// Output baseline (JSON).
    #[arg(long)]
    pub out: PathBuf,
    /// Width of a speed bin, in percent of the speed.
    #[arg(long, default_value_t = 10.0)]
    pub speed_bin_pct: f64,
    /// Width of a load bin (N m); default: loads are not binned.
    #[arg(long)]
    pub load_bin_nm: Option<f64>,
    /// Windows an operating bin needs before its statistics are trusted (fewer: a warning).
    #[arg(long, default_value_t = DEFAULT_MIN_WINDOWS)]
    pub min_windows: u64,
    /// Gear pair file the baseline is for (recorded, and checked by `compare`).
    #[arg(long)]
    pub gear: Option<PathBuf>,
    /// Model-based: simulate the scenario instead of reading tables.
    #[arg(long, requires = "scenario")]
    pub model: bool,
    /// Scenario of the model-based baseline (its gear file is the as-designed pair).
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Model-based: simulated runs.
    #[arg(long, default_value_t = 8)]
    pub runs: u32,
    /// Model-based: duration of each run (s); default the scenario's.
    #[arg(long)]
    pub duration_s: Option<f64>,
    /// Model-based: feature window (s).
    #[arg(long, default_value_t = 1.0)]
    pub window_s: f64,
    /// Model-based: speeds drawn within +- this percentage of the scenario's.
    #[arg(long, default_value_t = 3.0)]
    pub speed_spread_pct: f64,
    /// Model-based: loads drawn within +- this percentage of the scenario's.
    #[arg(long, default_value_t = 15.0)]
    pub load_spread_pct: f64,
}

/// Runs `gearcm baseline`.
pub(crate) fn run(args: &Args, json_out: bool) -> CliResult<i32> {
    let options = BaselineOptions {
        speed_bin_rel_width: args.speed_bin_pct / 100.0,
        load_bin_width_nm: args.load_bin_nm,
        min_windows: args.min_windows,
    };
    let (baseline, rows) = if args.model {
        if !args.tables.is_empty() {
            bail!(
                "--model builds the baseline from simulations: give either feature tables or --model --scenario, not both ({} given)",
                args.tables[0].display()
            );
        }
        let scenario = args.scenario.as_deref().expect("clap requires --scenario");
        model_baseline(args, scenario, options, json_out)?
    } else {
        if args.tables.is_empty() {
            bail!(
                "no feature table given: `gearcm baseline TABLE.parquet... --out B.json` (or --model --scenario S.toml)"
            );
        }
        let mut set = FeatureSet::default();
        for t in &args.tables {
            let s = read_feature_table(t, FEATURE_SCHEMA_VERSION)?;
            set.merge(s);
        }
        let gear = match &args.gear {
            Some(g) => Some(identity(g)?),
            None => None,
        };
        let sources = args
            .tables
            .iter()
            .map(|p| p.display().to_string())
            .collect();
        let rows = set.records.len();
        let b = Baseline::build(&set, BaselineKind::DataDriven, options, gear, sources)?;
        (b, rows)
    };
    let written = write_baseline(&baseline, &args.out)?;
    for w in &baseline.warnings {
        eprintln!("warning: {w}");
    }
    if json_out {
        print_json(&json!({
            "rows": rows,
            "bins": baseline.bins.len(),
            "kind": baseline.kind.name(),
            "schema_version": baseline.schema_version,
            "warnings": baseline.warnings,
            "out": written.display().to_string(),
        }));
    } else {
        println!(
            "{} baseline from {rows} windows in {} operating bin(s) -> {}",
            baseline.kind.name(),
            baseline.bins.len(),
            written.display()
        );
    }
    Ok(0)
}

/// The identity of a gear file.
pub(crate) fn identity(path: &Path) -> CliResult<GearIdentity> {
    let g = load_gear_file(path)?;
    Ok(GearIdentity {
        name: g.spec.name.clone(),
        pinion_teeth: g.spec.pinion.teeth,
        gear_teeth: g.spec.gear.teeth,
    })
}

/// Writes a baseline as pretty JSON, atomically.
pub(crate) fn write_baseline(b: &Baseline, out: &Path) -> CliResult<PathBuf> {
    let mut text = serde_json::to_string_pretty(b).context("serialising the baseline")?;
    text.push('\n');
    crate::io::atomic::write_bytes(out, text.as_bytes())
        .with_context(|| format!("writing {}", out.display()))
}

/// Reads and checks a baseline.
pub(crate) fn read_baseline(path: &Path) -> CliResult<Baseline> {
    let at = path.display();
    let text = std::fs::read_to_string(path).with_context(|| format!("{at}: cannot read"))?;
    let value: serde_json::Value =
        serde_json::from_str(&text).with_context(|| format!("{at}: not JSON"))?;
    match value.get("schema_version").and_then(|v| v.as_u64()) {
        Some(v) if v == crate::baseline::BASELINE_SCHEMA_VERSION => {}
        Some(v) => bail!(
            "{at}: baseline schema_version {v}, this gearcm reads version {}: rebuild it with `gearcm baseline`",
            crate::baseline::BASELINE_SCHEMA_VERSION
        ),
        None => bail!("{at}: no schema_version: not a gearcm baseline"),
    }
    let b: Baseline =
        serde_json::from_value(value).with_context(|| format!("{at}: not a gearcm baseline"))?;
    if b.bins.is_empty() {
        bail!("{at}: the baseline has no operating bin");
    }
    Ok(b)
}

/// Simulates the scenario `args.runs` times and builds the model-based baseline.
fn model_baseline(
    args: &Args,
    scenario: &Path,
    options: BaselineOptions,
    quiet: bool,
) -> CliResult<(Baseline, usize)> {
    if args.runs == 0 {
        bail!("--runs 0: a model-based baseline needs at least one simulated run");
    }
    for (name, v) in [
        ("--speed-spread-pct", args.speed_spread_pct),
        ("--load-spread-pct", args.load_spread_pct),
    ] {
        if !(v.is_finite() && (0.0..50.0).contains(&v)) {
            bail!("{name} {v}: the spread must be a percentage from 0 to 50");
        }
    }
    let loaded = load_scenario(scenario)?;
    let dir = tempdir_near(&args.out)?;
    // Removes the simulated logs however this function ends.
    struct Cleanup(PathBuf);
    impl Drop for Cleanup {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
    let _cleanup = Cleanup(dir.clone());
    let mut paths = Vec::new();
    let base_seed = loaded.file.signal.seed;
    for i in 0..args.runs {
        let mut file = loaded.file.clone();
        // Evenly spread operating points (a deterministic low-discrepancy sequence: the
        // golden-ratio fractions of i), so the baseline covers the whole band.
        let u = ((i as f64 + 0.5) * 0.618_033_988_749_895).fract() * 2.0 - 1.0;
        let v = ((i as f64 + 0.5) * 0.754_877_666_246_693).fract() * 2.0 - 1.0;
        file.operating.speed_rpm *= 1.0 + u * args.speed_spread_pct / 100.0;
        file.operating.speed_end_rpm = None;
        file.operating.torque_nm *= 1.0 + v * args.load_spread_pct / 100.0;
        file.signal.seed = base_seed.wrapping_add(1 + i as u64);
        if let Some(d) = args.duration_s {
            file.signal.duration_s = d;
        }
        let input = RunInput {
            scenario_path: scenario.to_path_buf(),
            scenario_text: loaded.text.clone(),
            file,
            gear_text: loaded.gear.text.clone(),
            spec: loaded.gear.spec.clone(),
            overrides: json!({ "model_baseline_run": i }),
            integrator: Default::default(),
        };
        let out = dir.join(format!("model-{i:03}.mcap"));
        execute(&input, "healthy", &out)
            .with_context(|| format!("{}: model-based run {i}", scenario.display()))?;
        paths.push(out);
    }
    let settings = super::features::settings(
        &InputArgs {
            sample_rate_hz: None,
            gear: None,
            window_s: args.window_s,
            shaft_hz: None,
        },
        &paths,
    )?;
    let Extracted { rows, failed, .. } = extract(&paths, &settings, quiet);
    if let Some((p, e)) = failed.first() {
        bail!("{}: {e}", p.display());
    }
    let set = FeatureSet::from_rows(&rows);
    let gear = GearIdentity {
        name: loaded.gear.spec.name.clone(),
        pinion_teeth: loaded.gear.spec.pinion.teeth,
        gear_teeth: loaded.gear.spec.gear.teeth,
    };
    let mut b = Baseline::build(
        &set,
        BaselineKind::ModelBased,
        options,
        Some(gear),
        vec![scenario.display().to_string()],
    )?;
    b.model
        .insert("scenario".into(), scenario.display().to_string());
    b.model.insert("runs".into(), args.runs.to_string());
    b.model.insert(
        "speed_rpm".into(),
        format!(
            "{} +- {} %",
            loaded.file.operating.speed_rpm, args.speed_spread_pct
        ),
    );
    b.model.insert(
        "torque_nm".into(),
        format!(
            "{} +- {} %",
            loaded.file.operating.torque_nm, args.load_spread_pct
        ),
    );
    b.model.insert(
        "seeds".into(),
        format!("{} + 1 ..= {}", base_seed, args.runs),
    );
    b.model.insert("window_s".into(), args.window_s.to_string());
    Ok((b, rows.len()))
}

/// A fresh temporary folder beside `out` (removed by the caller).
fn tempdir_near(out: &Path) -> CliResult<PathBuf> {
    let parent = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let dir = parent.join(format!(".gearcm-model-{}", std::process::id()));
    std::fs::create_dir_all(&dir)
        .with_context(|| format!("cannot create the temporary folder {}", dir.display()))?;
    Ok(dir)
}
