//! Mesh-stiffness speed: one mesh period at 1,000 positions and one pinion revolution for the
//! seed 000 pair, including the construction of the tooth tables (what `gearcm stiffness`
//! does per call).
//!
//! Run: `cargo bench --bench stiffness`. Target (issue 2): under 5 ms per mesh period on one
//! core, a revolution (22 mesh periods) in proportion.
//!
//! The seed 001 herringbone sun-planet pair (issue 12): 2 x 100 slices, one mesh period at
//! 1,000 positions, unmodified (`seed001-sun-planet-unmodified.toml`, parallel springs) and with
//! Table 3.2's compound modification and load sharing at 510 N m (`seed001-sun-planet.toml`),
//! the slice tables built outside the loop. Targets: under 20 ms and under 100 ms, quoted as
//! ratios to "mesh period, 1000 positions (tables built)" of the same run.

use criterion::{Criterion, criterion_group, criterion_main};
use gearcm::geometry::{Member, PairGeometry, examples::seed_000_pair};
use gearcm::io::config::load_gear_file;
use gearcm::stiffness::{MeshModel, Quadrature, SlicedMesh};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let (pair, _) = PairGeometry::new(seed_000_pair()).unwrap();
    let load = 200e3 * 0.07;
    c.bench_function("build tooth tables (seed pair)", |b| {
        b.iter(|| MeshModel::new(black_box(pair.clone()), Quadrature::default()))
    });
    c.bench_function("geometry + tables + mesh period, 1000 positions", |b| {
        b.iter(|| {
            let (pair, _) = PairGeometry::new(black_box(seed_000_pair())).unwrap();
            let m = MeshModel::new(pair, Quadrature::default());
            m.mesh_cycle(1000, load).unwrap()
        })
    });
    let model = MeshModel::new(pair, Quadrature::default());
    c.bench_function("mesh period, 1000 positions (tables built)", |b| {
        b.iter(|| model.mesh_cycle(black_box(1000), load).unwrap())
    });
    c.bench_function(
        "pinion revolution, 22 x 1000 positions (tables built)",
        |b| {
            b.iter(|| {
                model
                    .revolution(Member::Pinion, black_box(1000), load)
                    .unwrap()
            })
        },
    );
}

/// The sliced mesh of a seed 001 gear file with 100 slices per helix.
fn herringbone(name: &str) -> SlicedMesh {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("datasets/gears")
        .join(name);
    let spec = load_gear_file(&path).expect("seed 001 gear file").spec;
    let (pair, _) = PairGeometry::new(spec).expect("valid seed 001 pair");
    SlicedMesh::for_pair(pair, Some(100), Quadrature::default()).expect("valid slicing")
}

fn bench_herringbone(c: &mut Criterion) {
    let plain = herringbone("seed001-sun-planet-unmodified.toml");
    let load = plain.load_from_torque(510.0);
    c.bench_function(
        "herringbone 2 x 100 slices, mesh period, 1000 positions, unmodified",
        |b| b.iter(|| plain.mesh_cycle(black_box(1000), load).unwrap()),
    );
    let compound = herringbone("seed001-sun-planet.toml");
    let load = compound.load_from_torque(510.0);
    c.bench_function(
        "herringbone 2 x 100 slices, mesh period, 1000 positions, compound + load sharing",
        |b| b.iter(|| compound.mesh_cycle(black_box(1000), load).unwrap()),
    );
}

criterion_group!(benches, bench, bench_herringbone);
criterion_main!(benches);
