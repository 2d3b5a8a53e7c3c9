//! The mesh table per helix (`stiffness::HelixTable`): its mean against `gearcm stiffness`,
//! the stagger of a herringbone against a direct computation, and interpolation between rows.

use gearcm::geometry::{PairGeometry, PairSpec};
use gearcm::io::config::load_gear_file;
use gearcm::stiffness::{HelixTable, Quadrature, SlicedMesh};

const POSITIONS: usize = 40;
const SLICES: usize = 20;

fn seed(name: &str) -> PairSpec {
    let path = crate::helical::root().join("datasets/gears").join(name);
    load_gear_file(&path).expect("gear file").spec
}

fn mesh(spec: PairSpec) -> SlicedMesh {
    let (pair, _) = PairGeometry::new(spec).unwrap();
    SlicedMesh::for_pair(pair, Some(SLICES), Quadrature::default()).unwrap()
}

#[test]
fn each_helix_mean_is_the_stiffness_commands_helix_mean() {
    // The compound-modified seed pair at 510 N m: the table's mean per helix against the
    // `helices[h].mean_n_per_m` that `gearcm stiffness` prints for the same slices, positions
    // and torque (the same solver at the same positions: equal to rounding, 1e-12).
    let m = mesh(seed("seed001-sun-planet.toml"));
    let table = HelixTable::new(&m, POSITIONS, m.load_from_torque(510.0)).unwrap();
    let out = crate::support::run_in_root(&[
        "stiffness".as_ref(),
        "--gear".as_ref(),
        "datasets/gears/seed001-sun-planet.toml".as_ref(),
        "--torque-nm".as_ref(),
        "510".as_ref(),
        "--positions".as_ref(),
        POSITIONS.to_string().as_ref(),
        "--slices".as_ref(),
        SLICES.to_string().as_ref(),
        "--json".as_ref(),
    ]);
    assert!(out.status.success(), "{}", crate::support::stderr_of(&out));
    let j = crate::support::json(&out);
    let helices = j["helices"].as_array().unwrap();
    assert_eq!(table.helices(), helices.len());
    for (h, cli) in helices.iter().enumerate() {
        let want = cli["mean_n_per_m"].as_f64().unwrap();
        let got = table.mean_n_per_m(h);
        assert!(
            (got / want - 1.0).abs() < 1e-12,
            "helix {h}: {got} vs {want}"
        );
    }
    // The helices' loads add up to the normal load at every phase (1e-9, as the load map).
    for i in 0..POSITIONS {
        let sum: f64 = (0..2).map(|h| table.rows(h)[i].load_n).sum();
        assert!((sum / table.load_n() - 1.0).abs() < 1e-9, "row {i}: {sum}");
        for h in 0..2 {
            let r = &table.rows(h)[i];
            let shares: f64 = r.contacts[..r.contact_count]
                .iter()
                .map(|c| c.load_share)
                .sum();
            assert!(r.contact_count == 0 || (shares - 1.0).abs() < 1e-9);
        }
    }
}

#[test]
fn a_stagger_of_half_a_period_shifts_the_second_helix_by_half_a_period() {
    // Unmodified seed pair (the helices do not interact then): with stagger 0.5 the second
    // helix's row i must be the unstaggered mesh's second helix evaluated directly (SlicedMesh
    // ::point, no table) half a mesh period later, i.e. at angle (i / N + 0.5) period; the
    // first helix is untouched. Same formulas at the same roll coordinates up to the rounding
    // of the shifted angle: 1e-9.
    let base = seed("seed001-sun-planet-unmodified.toml");
    let mut staggered = base.clone();
    staggered
        .helix
        .as_mut()
        .unwrap()
        .herringbone
        .as_mut()
        .unwrap()
        .stagger_mesh_periods = 0.5;
    let (m0, m5) = (mesh(base), mesh(staggered));
    let load = 1e4;
    let t0 = HelixTable::new(&m0, POSITIONS, load).unwrap();
    let t5 = HelixTable::new(&m5, POSITIONS, load).unwrap();
    let period = t0.period_rad();
    let mut scratch = Default::default();
    let mut ripple = 0.0_f64;
    for i in 0..POSITIONS {
        let direct = m0
            .point(
                period * (i as f64 / POSITIONS as f64 + 0.5),
                load,
                &mut scratch,
            )
            .helix_stiffness_n_per_m[1];
        let got = t5.rows(1)[i].stiffness_n_per_m;
        assert!(
            (got / direct - 1.0).abs() < 1e-9,
            "row {i}: {got} vs {direct}"
        );
        let first = (
            t5.rows(0)[i].stiffness_n_per_m,
            t0.rows(0)[i].stiffness_n_per_m,
        );
        assert!((first.0 / first.1 - 1.0).abs() < 1e-12);
        ripple = ripple.max((t0.rows(1)[i].stiffness_n_per_m / got - 1.0).abs());
    }
    // The shift is visible: the helix's ripple is not flat at this slicing.
    assert!(ripple > 1e-4, "the stagger changed nothing ({ripple:e})");
    // Unmodified: no static transmission error.
    assert!(t5.rows(1).iter().all(|r| r.static_te_m == 0.0));
}

#[test]
fn lookup_interpolates_between_rows_and_wraps_with_the_period() {
    let m = mesh(seed("seed001-sun-planet.toml"));
    let t = HelixTable::new(&m, POSITIONS, m.load_from_torque(510.0)).unwrap();
    let n = POSITIONS as f64;
    for h in 0..2 {
        let r = t.rows(h);
        for i in [0, 7, POSITIONS - 1] {
            let (a, b) = (&r[i], &r[(i + 1) % POSITIONS]);
            // A quarter of the way from row i to row i + 1 (and one period later).
            for phase in [(i as f64 + 0.25) / n, (i as f64 + 0.25) / n + 1.0] {
                let x = t.at(h, phase);
                let want = 0.75 * a.stiffness_n_per_m + 0.25 * b.stiffness_n_per_m;
                assert!((x.stiffness_n_per_m / want - 1.0).abs() < 1e-12);
                let want_te = 0.75 * a.static_te_m + 0.25 * b.static_te_m;
                assert!((x.static_te_m - want_te).abs() < 1e-18);
                assert_eq!(x.contacts, a.contacts);
            }
        }
    }
    // The phase of a pinion angle: one period is one phase unit.
    assert!((t.phase_of(2.25 * t.period_rad()) - 0.25).abs() < 1e-12);
}
