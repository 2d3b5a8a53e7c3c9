//! Speed of the spur pair dynamics: 10 s of the seed 000 pair at 50 kHz.
//!
//! Run: `cargo bench --bench dynamics`. Realtime factor = 10 s / measured time per iteration.
//! The scipy reference on the same equations and scenario:
//! `python tests/python/dynamics_reference.py bench --duration-s 10`.

use std::f64::consts::TAU;
use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use gearcm::dynamics::{
    RectangularMesh, Simulator, SimulatorConfig, SpurPairModel, SpurPairParams,
};
use gearcm::signal::{
    Block, ForceMix, OperatingProfile, SensorNoise, SignalGenerator, SpeedProfile, StructuralMode,
    Tachometer, TorqueProfile, TransferPath,
};

const FS: f64 = 50_000.0;
const DURATION_S: f64 = 10.0;

/// The `rectangular_friction` scenario of tests/python/dynamics_reference.py: seed 000 pair,
/// bearing damping 1e4 N s/m, zeta 0.07, mu 0.05, contact ratio 1.6 with 1.2e9 / 1.8e9 N/m,
/// 1500 rpm, 1000 N m.
fn simulator(max_period_error: Option<f64>) -> Simulator<RectangularMesh, OperatingProfile> {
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
    if let Some(e) = max_period_error {
        config.max_period_error = e;
    }
    Simulator::new(SpurPairModel::new(params).unwrap(), mesh, drive, config).unwrap()
}

fn bench(c: &mut Criterion) {
    let samples = (DURATION_S * FS) as usize;
    let mut group = c.benchmark_group("seed000_10s_50khz");
    group.sample_size(10);
    group.throughput(Throughput::Elements(samples as u64));
    for (name, error) in [
        ("simulator_default", None),
        ("simulator_period_error_1pct", Some(0.01)),
        ("simulator_period_error_4pct", Some(0.04)),
        ("simulator_period_error_20pct", Some(0.2)),
    ] {
        eprintln!(
            "{name}: {} sub-steps per sample",
            simulator(error).substeps()
        );
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut sim = simulator(error);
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
                simulator(None),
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

criterion_group!(benches, bench);
criterion_main!(benches);
