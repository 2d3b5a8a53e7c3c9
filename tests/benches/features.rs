//! Throughput of the feature extraction on the committed gear signal, in samples per second on
//! one core. The numpy/scipy reference doing the same work on the same data is
//! `tests/python/features_bench.py`; run both in the same session to compare:
//!
//! ```text
//! cargo bench --bench features
//! python3 tests/python/features_bench.py
//! ```
//!
//! - `time_stats`: the time-domain set over the whole 65,536-sample signal.
//! - `full_set`: [`Extractor::extract`] over its four windows of 16,384 samples (time domain,
//!   Welch with 8,192-sample segments, mesh harmonics and sidebands, envelope spectrum, pinion
//!   and gear TSA with all gear metrics), constant pinion speed 25 Hz, 22/133 teeth.
//! - `full_set_tacholess`: the same with the speed detected in each window's spectrum.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use gearcm::features::{Extractor, ExtractorConfig, Kinematics, RunState, SpeedSource, time_stats};
use std::hint::black_box;

const SAMPLE_RATE_HZ: f64 = 20_480.0;
const WINDOW: usize = 16_384;

fn gear_signal() -> Vec<f64> {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/features/gear.f64");
    std::fs::read(path)
        .expect("committed test signal tests/data/features/gear.f64")
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

fn bench(c: &mut Criterion) {
    let x = gear_signal();
    let mut group = c.benchmark_group("features");
    group.throughput(Throughput::Elements(x.len() as u64));
    group.bench_function("time_stats", |b| b.iter(|| time_stats(black_box(&x))));

    for (name, speed) in [
        (
            "full_set",
            SpeedSource::Constant {
                pinion_shaft_hz: 25.0,
            },
        ),
        ("full_set_tacholess", SpeedSource::Tacholess),
    ] {
        let kin = Kinematics::new(Some(22), Some(133), speed).unwrap();
        let mut ex = Extractor::new(
            SAMPLE_RATE_HZ,
            WINDOW,
            ExtractorConfig::for_window(SAMPLE_RATE_HZ, WINDOW),
        )
        .unwrap();
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut run = RunState::default();
                for (w, window) in x.chunks_exact(WINDOW).enumerate() {
                    let start_s = (w * WINDOW) as f64 / SAMPLE_RATE_HZ;
                    black_box(
                        ex.extract(black_box(window), start_s, &kin, &mut run)
                            .unwrap(),
                    );
                }
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
