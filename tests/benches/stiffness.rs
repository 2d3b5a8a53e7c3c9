//! Mesh-stiffness speed: one mesh period at 1,000 positions and one pinion revolution for the
//! seed 000 pair, including the construction of the tooth tables (what `gearcm stiffness`
//! does per call).
//!
//! Run: `cargo bench --bench stiffness`. Target (issue 2): under 5 ms per mesh period on one
//! core, a revolution (22 mesh periods) in proportion.

use criterion::{Criterion, criterion_group, criterion_main};
use gearcm::geometry::{Member, PairGeometry, examples::seed_000_pair};
use gearcm::stiffness::{MeshModel, Quadrature};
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

criterion_group!(benches, bench);
criterion_main!(benches);
