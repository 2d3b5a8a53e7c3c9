//! `gearcm simulate`: one dynamic run of a scenario, streamed to an MCAP log.
//!
//! The run: gear file -> [`PairGeometry`] -> [`MeshModel`] -> [`MeshTable`] (stiffness, static
//! TE and contacts over the repetition period at the scenario's load) -> [`SpurPairModel`] and
//! [`Simulator`] driven by an [`OperatingProfile`] -> [`SignalGenerator`] -> [`LogWriter`], one
//! block of [`BLOCK_LEN`] samples at a time, so memory does not grow with the duration.
//! Everything is built and checked before the log is created.

use std::collections::BTreeMap;
use std::f64::consts::TAU;
use std::path::{Path, PathBuf};

use anyhow::Context;
use serde_json::json;

use crate::dynamics::{DteStatistics, Simulator, SimulatorConfig, SpurPairModel, SpurPairParams};
use crate::geometry::{PairGeometry, PairSpec};
use crate::io::mcap::{
    self as log, DEFAULT_BLOCK_LEN, LogMetadata, LogWriter, LogWriterOptions, MIN_BLOCK_LEN,
};
use crate::io::scenario::{ScenarioFile, load_scenario};
use crate::signal::{
    Block, ForceMix, OperatingProfile, SensorNoise, SignalGenerator, SpeedProfile, StructuralMode,
    Tachometer, TorqueProfile, TransferPath,
};
use crate::stiffness::{MeshModel, MeshTable, Quadrature};

use super::{CliResult, print_json};

/// Samples generated and handed to the writer at a time.
pub const BLOCK_LEN: usize = DEFAULT_BLOCK_LEN;

/// Positions per mesh period of the stiffness table.
pub const TABLE_POSITIONS_PER_PERIOD: usize = 200;

/// Highest mesh harmonic the sample rate must resolve: `f_s > 2 * 3 * f_mesh`.
pub const RESOLVED_MESH_HARMONIC: f64 = 3.0;

/// Fraction of a pinion revolution during which the tachometer pulse train is high.
pub const TACHO_DUTY: f64 = 0.05;

/// High level of the tachometer pulse train (V).
pub const TACHO_HIGH_V: f64 = 5.0;

/// Arguments of `gearcm simulate`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  gearcm simulate --scenario datasets/scenarios/seed000-healthy.toml --out healthy.mcap\n  \
gearcm simulate --scenario datasets/scenarios/seed000-healthy.toml --pinion-shift 0.3 --seed 7 --out s03.mcap --json\n  \
gearcm simulate --scenario datasets/scenarios/seed000-crack-2mm.toml --duration-s 1 --out crack.mcap\n  \
gearcm simulate --scenario datasets/scenarios/seed000-healthy.toml --duration-s 2 --substeps 32 --out fine.mcap --json"
)]
pub struct Args {
    /// Scenario file (TOML).
    #[arg(long)]
    pub scenario: PathBuf,
    /// Override the pinion shift coefficient of the gear file.
    #[arg(long, allow_hyphen_values = true)]
    pub pinion_shift: Option<f64>,
    /// Override the gear shift coefficient of the gear file.
    #[arg(long, allow_hyphen_values = true)]
    pub gear_shift: Option<f64>,
    /// Override the mesh damping ratio.
    #[arg(long, allow_hyphen_values = true)]
    pub damping_ratio: Option<f64>,
    /// Override the seed of the sensor noise.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Override the duration (s).
    #[arg(long, allow_hyphen_values = true)]
    pub duration_s: Option<f64>,
    /// Newmark sub-steps per sample instead of the step rule (convergence checks: the DTE
    /// statistics of `--json` at 1, 2, 4, ... sub-steps).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub substeps: Option<u32>,
    /// Newmark beta (gamma is 1/2): 1/12 Fox-Goodwin (the default, 0.0833...), 0.25 average
    /// acceleration.
    #[arg(long)]
    pub newmark_beta: Option<f64>,
    /// Read the mesh table at each step's angle instead of averaging it over the step (the
    /// aliasing comparison of `SimulatorConfig::average_table_over_step`).
    #[arg(long)]
    pub point_sampled_table: bool,
    /// Output MCAP log.
    #[arg(long)]
    pub out: PathBuf,
}

/// Integrator settings that replace the defaults of [`SimulatorConfig::new`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct IntegratorOverrides {
    /// Sub-steps per sample instead of the step rule.
    pub substeps: Option<u32>,
    /// Newmark beta.
    pub newmark_beta: Option<f64>,
    /// Point samples of the mesh table instead of its average over a step.
    pub point_sampled_table: bool,
}

/// Everything one run needs, after overrides: the scenario content, the gear text and spec.
#[derive(Debug, Clone)]
pub(crate) struct RunInput {
    /// Where the scenario came from (for messages).
    pub scenario_path: PathBuf,
    /// The scenario file's text (metadata `scenario`).
    pub scenario_text: String,
    /// The scenario after overrides.
    pub file: ScenarioFile,
    /// The gear file's text (metadata `gear`).
    pub gear_text: String,
    /// The gear pair after overrides.
    pub spec: PairSpec,
    /// What was overridden (metadata `config`, with the resolved scenario).
    pub overrides: serde_json::Value,
    /// Integrator settings.
    pub integrator: IntegratorOverrides,
}

/// What a finished run reports.
#[derive(Debug, Clone)]
pub(crate) struct RunOutcome {
    /// Samples per channel.
    pub samples: u64,
    /// Sample rate (Hz).
    pub sample_rate_hz: f64,
    /// Mesh frequency at the start speed (Hz).
    pub mesh_frequency_hz: f64,
    /// Mesh frequency at the end of the run (Hz).
    pub mesh_frequency_end_hz: f64,
    /// DTE statistics after the transient.
    pub stats: DteStatistics,
    /// Newmark sub-steps per sample.
    pub substeps: u32,
    /// Mean mesh stiffness of the table (N/m).
    pub mean_stiffness_n_per_m: f64,
}

type Generator = SignalGenerator<MeshTable, OperatingProfile>;

/// A checked run, ready to stream.
struct Prepared {
    generator: Generator,
    samples: u64,
    sample_rate_hz: f64,
    mesh_frequency_hz: f64,
    mesh_frequency_end_hz: f64,
    substeps: u32,
    mean_stiffness_n_per_m: f64,
}

/// Builds and checks everything of a run; nothing is written.
fn prepare(input: &RunInput) -> CliResult<Prepared> {
    let at = input.scenario_path.display().to_string();
    let f = &input.file;
    let sig = &f.signal;
    let op = &f.operating;
    let dy = &f.dynamics;
    let fs = sig.sample_rate_hz;
    if !(fs.is_finite() && fs > 0.0) {
        anyhow::bail!("{at}: signal.sample_rate_hz = {fs}: it must be a positive number of Hz");
    }
    let d = sig.duration_s;
    if !(d.is_finite() && d > 0.0) {
        anyhow::bail!("{at}: signal.duration_s = {d}: it must be a positive number of seconds");
    }
    let samples = (d * fs).round() as u64;
    if samples < MIN_BLOCK_LEN as u64 {
        anyhow::bail!(
            "{at}: signal.duration_s = {d} at {fs} Hz gives {samples} samples: a log needs at least one block of {MIN_BLOCK_LEN} samples, so the duration must be at least {:.6} s",
            MIN_BLOCK_LEN as f64 / fs
        );
    }
    if !(dy.transient_s.is_finite() && dy.transient_s >= 0.0 && dy.transient_s < d) {
        anyhow::bail!(
            "{at}: dynamics.transient_s = {}: it must be at least 0 and below the duration {d} s",
            dy.transient_s
        );
    }
    let z1 = f64::from(input.spec.pinion.teeth);
    let top_rpm = op.speed_rpm.max(op.speed_end_rpm.unwrap_or(op.speed_rpm));
    let mesh_frequency_hz = op.speed_rpm / 60.0 * z1;
    let mesh_frequency_end_hz = op.speed_end_rpm.unwrap_or(op.speed_rpm) / 60.0 * z1;
    let top_mesh_hz = top_rpm / 60.0 * z1;
    let needed_hz = 2.0 * RESOLVED_MESH_HARMONIC * top_mesh_hz;
    if fs <= needed_hz {
        anyhow::bail!(
            "{at}: signal.sample_rate_hz = {fs}: it must exceed 2 x 3 x the mesh frequency ({top_mesh_hz} Hz at {top_rpm} rpm) = {needed_hz} Hz so that the third mesh harmonic lies below Nyquist; use at least {} Hz or a lower speed",
            (needed_hz / 1000.0).floor() * 1000.0 + 1000.0
        );
    }

    if !(op.torque_nm > 0.0) {
        anyhow::bail!(
            "{at}: operating.torque_nm = {}: the pinion torque must be positive (the model has no back-flank contact)",
            op.torque_nm
        );
    }
    let (pair, warnings) = PairGeometry::new(input.spec.clone())
        .with_context(|| format!("{at}: gear_file = \"{}\"", f.gear_file))?;
    for w in &warnings {
        // A sweep runs the same geometry many times: each warning is said once per process.
        let text = format!("{at}: {}", w.message);
        if WARNED
            .lock()
            .map(|mut seen| seen.insert(text.clone()))
            .unwrap_or(true)
        {
            tracing::warn!(code = w.code, "{text}");
        }
    }
    let r_bp = pair.pinion.base_radius_m;
    let r_bg = pair.gear.base_radius_m;
    let params = SpurPairParams::from_pair(
        &pair,
        dy.bearing_stiffness_n_per_m,
        dy.bearing_damping_n_s_per_m,
        dy.damping_ratio,
        dy.friction_coeff,
    );
    let model = SpurPairModel::new(params).with_context(|| format!("{at}: [dynamics]"))?;

    // The gear carries the pinion torque times r_bg / r_bp (= z2 / z1).
    let ratio = r_bg / r_bp;
    let speed = match op.speed_end_rpm {
        None => SpeedProfile::Constant {
            speed_rpm: op.speed_rpm,
        },
        Some(end) => SpeedProfile::Ramp {
            start_rpm: op.speed_rpm,
            end_rpm: end,
            duration_s: d,
        },
    };
    let torque = if op.fluctuation_nm == 0.0 {
        TorqueProfile::Constant {
            torque_nm: op.torque_nm * ratio,
        }
    } else {
        TorqueProfile::Fluctuating {
            mean_nm: op.torque_nm * ratio,
            amplitude_nm: op.fluctuation_nm * ratio,
            frequency_hz: op.fluctuation_hz,
        }
    };
    let profile =
        OperatingProfile::new(speed, torque).with_context(|| format!("{at}: [operating]"))?;

    let mesh = MeshModel::new(pair, Quadrature::default());
    let load_n = mesh.load_from_torque(op.torque_nm);
    let table = MeshTable::new(&mesh, TABLE_POSITIONS_PER_PERIOD, load_n)
        .with_context(|| format!("{at}: mesh stiffness table"))?;
    let mean_stiffness_n_per_m = crate::dynamics::MeshExcitation::mean_stiffness_n_per_m(&table);

    let mut config = SimulatorConfig::new(fs);
    config.substeps_override = input.integrator.substeps;
    if let Some(beta) = input.integrator.newmark_beta {
        config.newmark_beta = beta;
    }
    config.average_table_over_step = !input.integrator.point_sampled_table;
    let simulator = Simulator::new(model, table, profile, config)
        .with_context(|| format!("{at}: [dynamics]"))?;
    let substeps = simulator.substeps();
    let modes: Vec<StructuralMode> = sig
        .resonance
        .iter()
        .map(|r| StructuralMode {
            frequency_hz: r.frequency_hz,
            damping_ratio: r.damping_ratio,
            modal_mass_kg: r.modal_mass_kg,
        })
        .collect();
    let path = TransferPath::new(&modes, fs).with_context(|| format!("{at}: signal.resonance"))?;
    let noise = SensorNoise::new(sig.noise_m_per_s2, sig.seed)
        .with_context(|| format!("{at}: signal.noise_m_per_s2"))?;
    let mix = ForceMix::pinion_bearing(sig.sensor_angle_deg.to_radians());
    let generator = SignalGenerator::new(
        simulator,
        mix,
        path,
        noise,
        Tachometer::new(0.0),
        dy.transient_s,
    )
    .with_context(|| format!("{at}: [signal]"))?;
    Ok(Prepared {
        generator,
        samples,
        sample_rate_hz: fs,
        mesh_frequency_hz,
        mesh_frequency_end_hz,
        substeps,
        mean_stiffness_n_per_m,
    })
}

/// Fraction of a turn `x.rem_euclid(1.0)`, without the long division of `f64::rem_euclid`
/// for `0 <= x < 2^63`: there `x - trunc(x)` is exact (the remainder is representable, as for
/// `fmod`) and truncation is the integer conversion.
#[inline]
fn turn_fraction(x: f64) -> f64 {
    if (0.0..9.2e18).contains(&x) {
        x - (x as i64) as f64
    } else {
        x.rem_euclid(1.0)
    }
}

/// `2^52`: from there on every `f64` is an integer, and below it `(x + 2^52) - 2^52` is `x`
/// rounded to the nearest integer.
const TWO_POW_52: f64 = 4_503_599_627_370_496.0;

/// The tachometer pulse train of a block: high while the pinion's marker (angle 0 mod 2 pi)
/// is within the first [`TACHO_DUTY`] of a revolution, i.e. while the fraction of a turn
/// [`turn_fraction`]`(angle / 2 pi) < TACHO_DUTY`.
///
/// When every angle lies in `0 <= angle < 2^52` rad (as in any run), so that every turn count
/// `x = angle / 2 pi` lies in `0 <= x < 2^52`, the fraction is taken without integer conversion
/// or branch, so that the loop vectorises: `n = (x + 2^52) - 2^52` is `x` rounded to the nearest
/// integer (exact: the spacing of `f64` in `[2^52, 2^53)` is 1), `floor(x) = n - 1` if `n > x`
/// else `n`, and `x - floor(x)` is exact, the same value as [`turn_fraction`]. Otherwise the
/// block is done with [`turn_fraction`].
fn tacho_train(pinion_angle_rad: &[f64], out: &mut Vec<f64>) {
    let level = |fraction: f64| {
        if fraction < TACHO_DUTY {
            TACHO_HIGH_V
        } else {
            0.0
        }
    };
    out.clear();
    // `angle / 2 pi <= angle` for angle >= 0 (rounding is monotonic), so x < 2^52 too. One pass
    // without an early exit, so that it vectorises.
    let in_range = pinion_angle_rad
        .iter()
        .fold(true, |ok, a| ok & (0.0..TWO_POW_52).contains(a));
    if in_range {
        out.extend(pinion_angle_rad.iter().map(|a| {
            let x = a / TAU;
            let nearest = (x + TWO_POW_52) - TWO_POW_52;
            let floor = if nearest > x { nearest - 1.0 } else { nearest };
            level(x - floor)
        }));
    } else {
        out.extend(
            pinion_angle_rad
                .iter()
                .map(|a| level(turn_fraction(a / TAU))),
        );
    }
}

/// Geometry warnings already said (text), so a sweep of many runs says each once.
static WARNED: std::sync::Mutex<std::collections::BTreeSet<String>> =
    std::sync::Mutex::new(std::collections::BTreeSet::new());

/// Checks and runs `input`, writing the log to `out` (atomically). Nothing is written when a
/// check fails.
pub(crate) fn execute(input: &RunInput, label: &str, out: &Path) -> CliResult<RunOutcome> {
    let mut prepared = prepare(input)?;
    let fs = prepared.sample_rate_hz;
    let config = json!({ "scenario": input.file, "overrides": input.overrides });
    let metadata = LogMetadata::new(label, input.file.signal.seed, input.gear_text.clone())
        .with("scenario", input.scenario_text.clone())
        .with("config", config.to_string());
    let mut writer = LogWriter::create(out, &metadata, LogWriterOptions::default())
        .with_context(|| format!("writing {}", out.display()))?;
    let topic = log::vibration_topic(&input.file.signal.sensor);
    let ctx = || format!("writing {}", out.display());
    let accel = writer.add_channel(&topic, "m/s^2", fs).with_context(ctx)?;
    let tacho = writer
        .add_channel(log::TOPIC_TACHO, "V", fs)
        .with_context(ctx)?;
    let dte = writer
        .add_channel(log::TOPIC_DTE, "m", fs)
        .with_context(ctx)?;
    let force = writer
        .add_channel(log::TOPIC_MESH_FORCE, "N", fs)
        .with_context(ctx)?;
    let mut block = Block::default();
    let mut train = Vec::with_capacity(BLOCK_LEN);
    let mut done = 0u64;
    while done < prepared.samples {
        let len = (prepared.samples - done).min(BLOCK_LEN as u64) as usize;
        prepared.generator.next_block(&mut block, len);
        tacho_train(&block.pinion_angle_rad, &mut train);
        writer
            .write_samples(accel, &block.accel_m_per_s2)
            .with_context(ctx)?;
        writer.write_samples(tacho, &train).with_context(ctx)?;
        writer.write_samples(dte, &block.dte_m).with_context(ctx)?;
        writer
            .write_samples(force, &block.mesh_force_n)
            .with_context(ctx)?;
        done += len as u64;
    }
    let stats = prepared.generator.dte_statistics().with_context(|| {
        format!(
            "{}: no DTE sample after the start-up transient",
            input.scenario_path.display()
        )
    })?;
    let record = BTreeMap::from([
        ("dte_mean_m".to_string(), stats.dte_mean_m.to_string()),
        ("dte_std_m".to_string(), stats.dte_std_m.to_string()),
        ("dte_rms_m".to_string(), stats.dte_rms_m.to_string()),
        ("dte_sra_m".to_string(), stats.dte_sra_m.to_string()),
        ("dte_ppv_m".to_string(), stats.dte_ppv_m.to_string()),
        ("dte_kurtosis".to_string(), stats.dte_kurtosis.to_string()),
        ("samples".to_string(), stats.samples.to_string()),
    ]);
    writer
        .add_metadata("dte_statistics", record)
        .with_context(ctx)?;
    writer.finish().with_context(ctx)?;
    Ok(RunOutcome {
        samples: prepared.samples,
        sample_rate_hz: fs,
        mesh_frequency_hz: prepared.mesh_frequency_hz,
        mesh_frequency_end_hz: prepared.mesh_frequency_end_hz,
        stats,
        substeps: prepared.substeps,
        mean_stiffness_n_per_m: prepared.mean_stiffness_n_per_m,
    })
}

/// The JSON keys of a run (those of the public interface first).
pub(crate) fn outcome_json(o: &RunOutcome) -> serde_json::Value {
    json!({
        "samples": o.samples,
        "sample_rate_hz": o.sample_rate_hz,
        "mesh_frequency_hz": o.mesh_frequency_hz,
        "mesh_frequency_end_hz": o.mesh_frequency_end_hz,
        "dte_mean_m": o.stats.dte_mean_m,
        "dte_std_m": o.stats.dte_std_m,
        "dte_rms_m": o.stats.dte_rms_m,
        "dte_sra_m": o.stats.dte_sra_m,
        "dte_ppv_m": o.stats.dte_ppv_m,
        "dte_kurtosis": o.stats.dte_kurtosis,
        "dte_samples": o.stats.samples,
        "substeps": o.substeps,
        "mean_mesh_stiffness_n_per_m": o.mean_stiffness_n_per_m,
    })
}

pub(crate) fn run(args: &Args, json_out: bool) -> CliResult<i32> {
    let loaded = load_scenario(&args.scenario)?;
    let mut file = loaded.file.clone();
    if let Some(z) = args.damping_ratio {
        file.dynamics.damping_ratio = z;
    }
    if let Some(s) = args.seed {
        file.signal.seed = s;
    }
    if let Some(d) = args.duration_s {
        file.signal.duration_s = d;
    }
    let spec = loaded
        .gear
        .spec
        .with_shifts(args.pinion_shift, args.gear_shift);
    let input = RunInput {
        scenario_path: args.scenario.clone(),
        scenario_text: loaded.text.clone(),
        file,
        gear_text: loaded.gear.text.clone(),
        spec,
        overrides: json!({
            "pinion_shift": args.pinion_shift,
            "gear_shift": args.gear_shift,
            "damping_ratio": args.damping_ratio,
            "seed": args.seed,
            "duration_s": args.duration_s,
            "substeps": args.substeps,
            "newmark_beta": args.newmark_beta,
            "point_sampled_table": args.point_sampled_table,
        }),
        integrator: IntegratorOverrides {
            substeps: args.substeps,
            newmark_beta: args.newmark_beta,
            point_sampled_table: args.point_sampled_table,
        },
    };
    let _span = tracing::info_span!("simulate", scenario = %args.scenario.display()).entered();
    let label = input.file.label.clone();
    let outcome = execute(&input, &label, &args.out)?;
    let mut out = outcome_json(&outcome);
    out["out"] = json!(args.out.display().to_string());
    out["label"] = json!(label);
    out["seed"] = json!(input.file.signal.seed);
    if json_out {
        print_json(&out);
    } else {
        let s = &outcome.stats;
        println!(
            "{} ({}): {} samples at {} Hz, mesh frequency {:.2} Hz, written to {}",
            label,
            args.scenario.display(),
            outcome.samples,
            outcome.sample_rate_hz,
            outcome.mesh_frequency_hz,
            args.out.display()
        );
        println!(
            "  DTE after the transient: mean {:.4e} m, std {:.4e} m, rms {:.4e} m, sra {:.4e} m, ppv {:.4e} m, kurtosis {:.4}",
            s.dte_mean_m, s.dte_std_m, s.dte_rms_m, s.dte_sra_m, s.dte_ppv_m, s.dte_kurtosis
        );
    }
    Ok(0)
}

#[cfg(test)]
mod tests {
    use std::f64::consts::TAU;

    use super::{TACHO_DUTY, TACHO_HIGH_V, tacho_train, turn_fraction};
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The pulse train from the standard library's exact remainder, sample by sample.
    fn reference_train(angles: &[f64]) -> Vec<f64> {
        angles
            .iter()
            .map(|a| {
                if (a / TAU).rem_euclid(1.0) < TACHO_DUTY {
                    TACHO_HIGH_V
                } else {
                    0.0
                }
            })
            .collect()
    }

    #[test]
    fn tacho_train_matches_rem_euclid_levels() {
        // Reference: `rem_euclid` (exact) on every sample; the levels must agree everywhere,
        // also where the fraction of a turn sits next to 0 or to TACHO_DUTY.
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let mut angles: Vec<f64> = (0..50_000).map(|_| rng.random_range(0.0..1e6)).collect();
        for k in [0.0, 1.0, 2.0, 1e3, 123_456.0, 1e9, 7e14] {
            for turns in [k, k + TACHO_DUTY] {
                let a = turns * TAU;
                let mut lo = a;
                let mut hi = a;
                for _ in 0..4 {
                    lo = lo.next_down();
                    hi = hi.next_up();
                    // Below 0 (next to turn 0) belongs to the general path, checked below.
                    angles.extend([lo, hi].into_iter().filter(|&x| x >= 0.0));
                }
                angles.push(a);
            }
        }
        angles.extend([0.0, -0.0, 4.5e15, super::TWO_POW_52.next_down()]);
        // All within 0..2^52 rad: this block takes the vectorised path.
        assert!(angles.iter().all(|a| (0.0..super::TWO_POW_52).contains(a)));
        let mut train = Vec::new();
        tacho_train(&angles, &mut train);
        assert_eq!(train, reference_train(&angles));
        // A block with angles outside 0..2^52 rad takes the general path for all its samples.
        let mut odd = angles[..1000].to_vec();
        odd.extend([
            -1.0,
            -TAU * 0.01,
            -1e-300,
            2.8e16,
            1e20,
            f64::NAN,
            f64::INFINITY,
        ]);
        tacho_train(&odd, &mut train);
        assert_eq!(train, reference_train(&odd));
    }

    #[test]
    fn turn_fraction_is_rem_euclid_bit_for_bit() {
        // Reference: the standard library's exact remainder.
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut values: Vec<f64> = (0..100_000).map(|_| rng.random_range(-1e3..1e6)).collect();
        values.extend([
            0.0,
            -0.0,
            1.0,
            3.0f64.next_down(),
            1e17,
            1e19,
            -2.5,
            f64::NAN,
        ]);
        for x in values {
            let (got, expected) = (turn_fraction(x), x.rem_euclid(1.0));
            assert!(
                got.to_bits() == expected.to_bits() || (got.is_nan() && expected.is_nan()),
                "{x}: {got} instead of {expected}"
            );
        }
    }
}
