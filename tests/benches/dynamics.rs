//! Speed of the spur pair dynamics: 10 s of the seed 000 pair at 50 kHz.
//!
//! Run: `cargo bench --bench dynamics`. Realtime factor = 10 s / measured time per iteration.
//! The scipy reference on the same equations and scenario:
//! `python tests/python/dynamics_reference.py bench --duration-s 10`.
//!
//! Two groups:
//! - `seed000_10s_50khz`: the rectangular-wave mesh of the scipy reference (simulator alone with
//!   the default integrator and with the previous one, average acceleration at two sub-steps,
//!   and the signal generator on it).
//! - `seed000_mesh_table_10s_50khz`: the chain `gearcm simulate` runs on
//!   `datasets/scenarios/seed000-healthy.toml` (potential-energy [`MeshTable`] of
//!   `datasets/gears/spur-22-133.toml`, built with the same constructors as
//!   `src/pipeline/simulate.rs`): the simulator alone (default and previous integrator), all channels (housing acceleration through the
//!   transfer path with noise, tacho train, DTE, mesh force), and all channels written to an
//!   MCAP log in the temporary directory. The table and the log's set-up are built inside each
//!   iteration, as in the command. `simulate_write_log` is the command's own path
//!   (`pipeline::Simulation::write_log`), whose log is written on a second thread: on one core
//!   (`taskset -c 0`) it shows the thread's overhead, on two the overlap.

use std::f64::consts::TAU;
use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use gearcm::dynamics::{
    RectangularMesh, Simulator, SimulatorConfig, SpurPairModel, SpurPairParams,
};
use gearcm::geometry::PairGeometry;
use gearcm::io::mcap::{self as log, DEFAULT_BLOCK_LEN, LogMetadata, LogWriter, LogWriterOptions};
use gearcm::io::scenario::{LoadedScenario, load_scenario};
use gearcm::pipeline::Simulation;
use gearcm::signal::{
    Block, ForceMix, OperatingProfile, SensorNoise, SignalGenerator, SpeedProfile, StructuralMode,
    Tachometer, TorqueProfile, TransferPath,
};
use gearcm::stiffness::{MeshModel, MeshTable, Quadrature};

const FS: f64 = 50_000.0;
const DURATION_S: f64 = 10.0;

/// The `rectangular_friction` scenario of tests/python/dynamics_reference.py: seed 000 pair,
/// bearing damping 1e4 N s/m, zeta 0.07, mu 0.05, contact ratio 1.6 with 1.2e9 / 1.8e9 N/m,
/// 1500 rpm, 1000 N m.
fn simulator(previous_default: bool) -> Simulator<RectangularMesh, OperatingProfile> {
    let params = SpurPairParams::seed_000(1e4, 0.07, 0.05);
    let pb = TAU * params.pinion_base_radius_m / 22.0;
    let mesh = RectangularMesh::new(
        22,
        1.6,
        1.2e9,
        1.8e9,
        params.pinion_base_radius_m,
        params.pitch_point_roll_m - 0.8 * pb,
    )
    .unwrap();
    let drive = OperatingProfile::new(
        SpeedProfile::Constant { speed_rpm: 1500.0 },
        TorqueProfile::Constant { torque_nm: 1000.0 },
    )
    .unwrap();
    let mut config = SimulatorConfig::new(FS);
    if previous_default {
        average_acceleration(&mut config);
    }
    Simulator::new(SpurPairModel::new(params).unwrap(), mesh, drive, config).unwrap()
}

fn bench(c: &mut Criterion) {
    let samples = (DURATION_S * FS) as usize;
    let mut group = c.benchmark_group("seed000_10s_50khz");
    group.sample_size(10);
    group.throughput(Throughput::Elements(samples as u64));
    for (name, previous) in [
        ("simulator_default", false),
        ("simulator_average_acceleration", true),
    ] {
        eprintln!(
            "{name}: {} sub-steps per sample",
            simulator(previous).substeps()
        );
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut sim = simulator(previous);
                let mut acc = 0.0;
                for _ in 0..samples {
                    acc += sim.step().dte_m;
                }
                black_box(acc)
            })
        });
    }
    group.bench_function("signal_generator", |b| {
        b.iter(|| {
            let path = TransferPath::new(
                &[StructuralMode {
                    frequency_hz: 3000.0,
                    damping_ratio: 0.05,
                    modal_mass_kg: 20.0,
                }],
                FS,
            )
            .unwrap();
            let mut g = SignalGenerator::new(
                simulator(false),
                ForceMix::pinion_bearing(0.3),
                path,
                SensorNoise::new(0.05, 1).unwrap(),
                Tachometer::new(0.0),
                0.1,
            )
            .unwrap();
            let mut block = Block::default();
            let mut left = samples;
            while left > 0 {
                let n = left.min(4096);
                g.next_block(&mut block, n);
                left -= n;
            }
            black_box(g.dte_statistics())
        })
    });
    group.finish();
}

/// The integrator before the averaged table, for the side-by-side figures: average
/// acceleration (beta 1/4) at 4 % period error on the highest mode (two sub-steps per sample
/// for the seed pair at 50 kHz), the table point-sampled.
fn average_acceleration(config: &mut SimulatorConfig) {
    config.newmark_beta = 0.25;
    config.max_period_error = 0.04;
    config.average_table_over_step = false;
}

/// Positions per mesh period of the table, as `gearcm simulate` (`TABLE_POSITIONS_PER_PERIOD`).
const TABLE_POSITIONS_PER_PERIOD: usize = 200;
/// Tachometer duty and level, as `gearcm simulate` (`TACHO_DUTY`, `TACHO_HIGH_V`).
const TACHO_DUTY: f64 = 0.05;
const TACHO_HIGH_V: f64 = 5.0;

fn seed_scenario() -> LoadedScenario {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("datasets/scenarios/seed000-healthy.toml");
    load_scenario(&path).unwrap()
}

/// The simulator of `gearcm simulate` for `scenario` (constant speed and torque, as in the
/// healthy seed scenario).
fn table_simulator(
    scenario: &LoadedScenario,
    previous_default: bool,
) -> Simulator<MeshTable, OperatingProfile> {
    let f = &scenario.file;
    let (op, dy) = (&f.operating, &f.dynamics);
    let (pair, _warnings) = PairGeometry::new(scenario.gear.spec.clone()).unwrap();
    let ratio = pair.gear.base_radius_m / pair.pinion.base_radius_m;
    let params = SpurPairParams::from_pair(
        &pair,
        dy.bearing_stiffness_n_per_m,
        dy.bearing_damping_n_s_per_m,
        dy.damping_ratio,
        dy.friction_coeff,
    );
    let model = SpurPairModel::new(params).unwrap();
    assert!(op.speed_end_rpm.is_none() && op.fluctuation_nm == 0.0);
    let profile = OperatingProfile::new(
        SpeedProfile::Constant {
            speed_rpm: op.speed_rpm,
        },
        TorqueProfile::Constant {
            torque_nm: op.torque_nm * ratio,
        },
    )
    .unwrap();
    let mesh = MeshModel::new(pair, Quadrature::default());
    let load_n = mesh.load_from_torque(op.torque_nm);
    let table = MeshTable::new(&mesh, TABLE_POSITIONS_PER_PERIOD, load_n).unwrap();
    let mut config = SimulatorConfig::new(FS);
    if previous_default {
        average_acceleration(&mut config);
    }
    Simulator::new(model, table, profile, config).unwrap()
}

/// The signal generator of `gearcm simulate` for `scenario`.
fn table_generator(scenario: &LoadedScenario) -> SignalGenerator<MeshTable, OperatingProfile> {
    let sig = &scenario.file.signal;
    let modes: Vec<StructuralMode> = sig
        .resonance
        .iter()
        .map(|r| StructuralMode {
            frequency_hz: r.frequency_hz,
            damping_ratio: r.damping_ratio,
            modal_mass_kg: r.modal_mass_kg,
        })
        .collect();
    SignalGenerator::new(
        table_simulator(scenario, false),
        ForceMix::pinion_bearing(gearcm::units::rad_from_deg(sig.sensor_angle_deg)),
        TransferPath::new(&modes, FS).unwrap(),
        SensorNoise::new(sig.noise_m_per_s2, sig.seed).unwrap(),
        Tachometer::new(0.0),
        scenario.file.dynamics.transient_s,
    )
    .unwrap()
}

/// `x.rem_euclid(1.0)` as `gearcm simulate` computes it (`turn_fraction`).
fn turn_fraction(x: f64) -> f64 {
    if (0.0..9.2e18).contains(&x) {
        x - (x as i64) as f64
    } else {
        x.rem_euclid(1.0)
    }
}

/// The tachometer pulse train of `gearcm simulate`.
fn tacho_train(block: &Block, out: &mut Vec<f64>) {
    out.clear();
    out.extend(block.pinion_angle_rad.iter().map(|a| {
        if turn_fraction(a / TAU) < TACHO_DUTY {
            TACHO_HIGH_V
        } else {
            0.0
        }
    }));
}

/// All channels of `samples` samples, block by block as `gearcm simulate`, written to an MCAP
/// log at `out` when given.
fn run_channels(scenario: &LoadedScenario, samples: usize, out: Option<&Path>) -> f64 {
    let mut g = table_generator(scenario);
    let mut writer = out.map(|path| {
        let metadata = LogMetadata::new(
            "bench",
            scenario.file.signal.seed,
            scenario.gear.text.clone(),
        )
        .with("scenario", scenario.text.clone());
        let mut w = LogWriter::create(path, &metadata, LogWriterOptions::default()).unwrap();
        let topic = log::vibration_topic(&scenario.file.signal.sensor);
        let handles = [
            w.add_channel(&topic, "m/s^2", FS).unwrap(),
            w.add_channel(log::TOPIC_TACHO, "V", FS).unwrap(),
            w.add_channel(log::TOPIC_DTE, "m", FS).unwrap(),
            w.add_channel(log::TOPIC_MESH_FORCE, "N", FS).unwrap(),
        ];
        (w, handles)
    });
    let mut block = Block::default();
    let mut train = Vec::with_capacity(DEFAULT_BLOCK_LEN);
    let mut left = samples;
    while left > 0 {
        let n = left.min(DEFAULT_BLOCK_LEN);
        g.next_block(&mut block, n);
        tacho_train(&block, &mut train);
        if let Some((w, [accel, tacho, dte, force])) = writer.as_mut() {
            w.write_samples(*accel, &block.accel_m_per_s2).unwrap();
            w.write_samples(*tacho, &train).unwrap();
            w.write_samples(*dte, &block.dte_m).unwrap();
            w.write_samples(*force, &block.mesh_force_n).unwrap();
        } else {
            black_box((&block, &train));
        }
        left -= n;
    }
    if let Some((w, _)) = writer {
        w.finish().unwrap();
    }
    g.dte_statistics().unwrap().dte_rms_m
}

fn bench_mesh_table(c: &mut Criterion) {
    let samples = (DURATION_S * FS) as usize;
    let scenario = seed_scenario();
    let out: PathBuf =
        std::env::temp_dir().join(format!("gearcm-bench-dynamics-{}.mcap", std::process::id()));
    eprintln!(
        "mesh table chain: {} sub-steps per sample ({} for average acceleration)",
        table_simulator(&scenario, false).substeps(),
        table_simulator(&scenario, true).substeps()
    );
    let mut group = c.benchmark_group("seed000_mesh_table_10s_50khz");
    group.sample_size(10);
    group.throughput(Throughput::Elements(samples as u64));
    for (name, previous) in [
        ("table_and_simulator", false),
        ("table_and_simulator_average_acceleration", true),
    ] {
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut sim = table_simulator(&scenario, previous);
                let mut acc = 0.0;
                for _ in 0..samples {
                    acc += sim.step().dte_m;
                }
                black_box(acc)
            })
        });
    }
    group.bench_function("all_channels", |b| {
        b.iter(|| black_box(run_channels(&scenario, samples, None)))
    });
    group.bench_function("all_channels_mcap", |b| {
        b.iter(|| black_box(run_channels(&scenario, samples, Some(&out))))
    });
    // `gearcm simulate` itself: the pipeline's run with its writer thread.
    let mut request = scenario.request();
    request.scenario.signal.duration_s = DURATION_S;
    let plan = request.into_plan().unwrap();
    group.bench_function("simulate_write_log", |b| {
        b.iter(|| {
            let outcome = Simulation::new(&plan).unwrap().write_log(&out).unwrap();
            black_box(outcome.stats.dte_rms_m)
        })
    });
    group.finish();
    let _ = std::fs::remove_file(&out);
}

criterion_group!(benches, bench, bench_mesh_table);
criterion_main!(benches);
