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
//!   `datasets/scenarios/seed000-healthy.toml`, through the pipeline's own calls
//!   (`pipeline::simulate::build_simulator`, `pipeline::Simulation`): the simulator alone on
//!   the potential-energy mesh table of `datasets/gears/spur-22-133.toml` (default and
//!   previous integrator), all channels (housing acceleration through the transfer path with
//!   noise, tacho train, DTE, mesh force) streamed, and all channels written to an MCAP log in
//!   the temporary directory (`Simulation::write_log`, which writes on a second thread: on one
//!   core, `taskset -c 0`, that costs the thread's hand-over, on two the writing overlaps the
//!   simulation). The table and the log's set-up are built inside each iteration, as in the
//!   command.

use std::f64::consts::TAU;
use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use gearcm::dynamics::{
    RectangularMesh, Simulator, SimulatorConfig, SpurPairModel, SpurPairParams,
};
use gearcm::io::scenario::{IntegratorSettings, LoadedScenario, RunRequest, load_scenario};
use gearcm::pipeline::simulate::build_simulator;
use gearcm::pipeline::{SimulateError, Simulation};
use gearcm::signal::{
    Block, ForceMix, OperatingProfile, SensorNoise, SignalGenerator, SpeedProfile, StructuralMode,
    Tachometer, TorqueProfile, TransferPath,
};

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

fn seed_scenario() -> LoadedScenario {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("datasets/scenarios/seed000-healthy.toml");
    load_scenario(&path).unwrap()
}

/// The run of `gearcm simulate` on `scenario` for [`DURATION_S`]; with `previous_default` the
/// integrator before the averaged table (average acceleration, two sub-steps per sample: what
/// the 4 % period-error rule of [`average_acceleration`] gives for the seed pair at 50 kHz,
/// and the table point-sampled).
fn seed_request(scenario: &LoadedScenario, previous_default: bool) -> RunRequest {
    let mut request = scenario.request();
    request.scenario.signal.duration_s = DURATION_S;
    if previous_default {
        request.integrator = IntegratorSettings {
            substeps: Some(2),
            newmark_beta: Some(0.25),
            point_sampled_table: true,
        };
    }
    request
}

fn bench_mesh_table(c: &mut Criterion) {
    let samples = (DURATION_S * FS) as usize;
    let scenario = seed_scenario();
    let (request, previous) = (
        seed_request(&scenario, false),
        seed_request(&scenario, true),
    );
    let plan = request.clone().into_plan().unwrap();
    let out: PathBuf =
        std::env::temp_dir().join(format!("gearcm-bench-dynamics-{}.mcap", std::process::id()));
    eprintln!(
        "mesh table chain: {} sub-steps per sample ({} for average acceleration)",
        build_simulator(&request, FS).unwrap().simulator.substeps(),
        build_simulator(&previous, FS).unwrap().simulator.substeps()
    );
    let mut group = c.benchmark_group("seed000_mesh_table_10s_50khz");
    group.sample_size(10);
    group.throughput(Throughput::Elements(samples as u64));
    for (name, request) in [
        ("table_and_simulator", &request),
        ("table_and_simulator_average_acceleration", &previous),
    ] {
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut sim = build_simulator(request, FS).unwrap().simulator;
                let mut acc = 0.0;
                for _ in 0..samples {
                    acc += sim.step().dte_m;
                }
                black_box(acc)
            })
        });
    }
    group.bench_function("all_channels", |b| {
        b.iter(|| {
            let outcome = Simulation::new(&plan)
                .unwrap()
                .stream(|block, train| {
                    black_box((block, train));
                    Ok::<(), SimulateError>(())
                })
                .unwrap();
            black_box(outcome.stats.dte_rms_m)
        })
    });
    group.bench_function("all_channels_mcap", |b| {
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
