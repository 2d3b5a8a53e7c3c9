//! `gearcm study herringbone` (seed 001 Tables 4.2-4.9): the must-hold trends of issue 12
//! point 5 on the study's own rows, and the command's output.
//!
//! The study runs once (40 slices per helix, 60 positions: cheap in a debug build) and the
//! tests read its rows. The trends are the physics of load sharing, independent of the seed's
//! numbers: a gap that closes later (more relief or lead, a longer zone, a lower order, a
//! lighter load) keeps more of the flank out of contact, so the loaded contact ratio and the
//! tangent stiffness fall; a load that closes every gap gives the unmodified mesh.

use std::sync::OnceLock;

use gearcm::geometry::PairGeometry;
use gearcm::io::config::load_gear_file;
use gearcm::pipeline::herringbone::{HerringboneOptions, HerringboneRow, herringbone_study};
use gearcm::stiffness::{Quadrature, SlicedMesh};

const OPTIONS: HerringboneOptions = HerringboneOptions {
    slices_per_helix: 40,
    positions: 60,
    torque_nm: 510.0,
};

/// The lead tables at 50 N m. gearcm's loaded approach is self-consistent: at 510 N m it
/// exceeds every lead amount of Tables 4.6-4.8 (about 14 um unmodified), so the lead closes
/// and e'_b stays nominal; a longer or larger lead also raises the approach it needs, so the
/// trends of the tables, which the seed computes at one fixed approach (6.0 um), hold where the
/// approach stays below the amount. At 50 N m it stays below 5 um in every row (asserted).
const LIGHT: HerringboneOptions = HerringboneOptions {
    torque_nm: 50.0,
    ..OPTIONS
};

fn spec(name: &str) -> gearcm::geometry::PairSpec {
    let path = crate::helical::root().join("datasets/gears").join(name);
    load_gear_file(&path).expect("gear file").spec
}

fn study(options: HerringboneOptions) -> Vec<HerringboneRow> {
    herringbone_study(&spec("seed001-sun-planet-unmodified.toml"), options, &|| {})
        .expect("study runs")
        .0
}

fn rows() -> &'static [HerringboneRow] {
    static ROWS: OnceLock<Vec<HerringboneRow>> = OnceLock::new();
    ROWS.get_or_init(|| study(OPTIONS))
}

fn light_rows() -> &'static [HerringboneRow] {
    static ROWS: OnceLock<Vec<HerringboneRow>> = OnceLock::new();
    ROWS.get_or_init(|| study(LIGHT))
}

fn table(t: &str) -> Vec<&'static HerringboneRow> {
    rows().iter().filter(|r| r.table == t).collect()
}

fn light_table(t: &str) -> Vec<&'static HerringboneRow> {
    light_rows().iter().filter(|r| r.table == t).collect()
}

/// The rows' e'_a, e'_b, mean and fluctuation.
fn values(r: &HerringboneRow) -> [f64; 4] {
    let g = &r.gearcm;
    [
        g.loaded_transverse_contact_ratio,
        g.loaded_overlap_ratio,
        g.mean_n_per_m,
        g.fluctuation_n_per_m,
    ]
}

/// `k`-th value of each row never falls (`rising`) or never rises along the table, with a
/// slack for the sampling of the loaded extent (one slice in e'_b, one position in e'_a); the
/// first and last row must differ by more than that slack.
fn monotone(rows: &[&HerringboneRow], k: usize, rising: bool, slack: f64) {
    let v: Vec<f64> = rows.iter().map(|r| values(r)[k]).collect();
    for w in v.windows(2) {
        let step = if rising { w[1] - w[0] } else { w[0] - w[1] };
        assert!(step >= -slack, "value {k} of {}: {v:?}", rows[0].table);
    }
    let total = if rising {
        v[v.len() - 1] - v[0]
    } else {
        v[0] - v[v.len() - 1]
    };
    assert!(
        total > slack,
        "value {k} of {} does not move: {v:?}",
        rows[0].table
    );
}

/// e'_a sampling: one position of the mesh period is 1/60 of a base pitch.
const EA_SLACK: f64 = 1.0 / 60.0;
/// e'_b sampling: one slice is 24/40 mm of a helix of overlap ratio 2.693.
const EB_SLACK: f64 = 2.693 / 40.0;

#[test]
fn the_groove_leaves_contact_ratios_and_fluctuation_unchanged() {
    // Issue 12 point 5, within 2 %. gearcm's mean does not move either: it has no gear-body
    // term with the groove (axial_terms is off), so the seed's +6.6 % over 0-40 mm is not
    // matched in sign or size.
    let t = table("4.2");
    let base = values(t[0]);
    for r in &t[1..] {
        for (k, (a, b)) in values(r).iter().zip(base).enumerate() {
            assert!(
                (a / b - 1.0).abs() < 0.02,
                "groove {} mm, value {k}: {a} vs {b}",
                r.value
            );
        }
    }
}

#[test]
fn more_relief_lowers_the_loaded_transverse_ratio_and_the_mean_a_higher_order_raises_them() {
    let amount = table("4.3");
    monotone(&amount, 0, false, EA_SLACK);
    monotone(&amount, 2, false, 0.0);
    let length = table("4.4");
    monotone(&length, 0, false, EA_SLACK);
    monotone(&length, 2, false, 0.0);
    let order = table("4.5");
    monotone(&order, 0, true, EA_SLACK);
    monotone(&order, 2, true, 0.0);
}

#[test]
fn more_lead_lowers_the_loaded_overlap_ratio_and_the_mean_a_higher_order_raises_them() {
    // At 50 N m (see LIGHT), where the approach stays below every lead amount.
    for r in light_rows()
        .iter()
        .filter(|r| r.parameter.starts_with("lead"))
    {
        assert!(r.gearcm.max_loaded_te_m < 5e-6, "{r:?}");
    }
    let amount = light_table("4.6");
    monotone(&amount, 1, false, EB_SLACK);
    monotone(&amount, 2, false, 0.0);
    let length = light_table("4.7");
    monotone(&length, 1, false, EB_SLACK);
    monotone(&length, 2, false, 0.0);
    let order = light_table("4.8");
    monotone(&order, 1, true, EB_SLACK);
    monotone(&order, 2, true, 0.0);
    // The lead study keeps the transverse ratio of the unmodified pair (no profile relief).
    let first = values(amount[0])[0];
    for r in amount.iter().chain(&length).chain(&order) {
        assert!((values(r)[0] - first).abs() <= EA_SLACK, "{r:?}");
    }
    // At 510 N m the approach of every lead row exceeds its amount: the lead closes.
    for r in table("4.6") {
        let delta_um = r.gearcm.max_loaded_te_m * 1e6;
        assert!(delta_um > r.value, "{r:?}");
        assert!(
            (r.gearcm.loaded_overlap_ratio / 2.693 - 1.0).abs() < 5e-4,
            "{r:?}"
        );
    }
}

#[test]
fn torque_raises_the_loaded_transverse_ratio_and_the_mean_until_they_saturate() {
    let torque = table("4.9");
    monotone(&torque, 0, true, EA_SLACK);
    monotone(&torque, 2, true, 0.0);
    // Saturation: the study's baseline (Table 4.3's 12.5 um row, built here from
    // seed001-sun-planet-table43.toml) at a torque whose approach exceeds every gap (2 x
    // 12.5 um at each end of the path) equals the unmodified pair within 0.5 % (issue 12
    // point 4), and the unmodified pair is the study's first row of Table 4.3.
    let (pair, _) = PairGeometry::new(spec("seed001-sun-planet-table43.toml")).unwrap();
    let mesh =
        SlicedMesh::for_pair(pair, Some(OPTIONS.slices_per_helix), Quadrature::default()).unwrap();
    let heavy = mesh
        .mesh_cycle(OPTIONS.positions, mesh.load_from_torque(4000.0))
        .unwrap()
        .summary();
    assert!(heavy.max_loaded_te_m > 25e-6, "{:e}", heavy.max_loaded_te_m);
    let plain = values(table("4.3")[0]);
    assert!((heavy.mean_n_per_m / plain[2] - 1.0).abs() < 5e-3);
    assert!((heavy.loaded_transverse_contact_ratio / plain[0] - 1.0).abs() < 5e-3);
    // ... and every row of Table 4.9 stays at or below it.
    for r in &torque {
        assert!(values(r)[2] <= plain[2] * (1.0 + 1e-9) && values(r)[0] <= plain[0] + EA_SLACK);
    }
}

#[test]
fn the_baseline_row_is_the_table43_gear_file() {
    // The study builds its rows from the unmodified pair; Table 4.3's 12.5 um row must be the
    // shipped baseline file at 510 N m (same solver, same slices and positions: to rounding).
    let (pair, _) = PairGeometry::new(spec("seed001-sun-planet-table43.toml")).unwrap();
    let mesh =
        SlicedMesh::for_pair(pair, Some(OPTIONS.slices_per_helix), Quadrature::default()).unwrap();
    let s = mesh
        .mesh_cycle(OPTIONS.positions, mesh.load_from_torque(510.0))
        .unwrap()
        .summary();
    let row = table("4.3").into_iter().find(|r| r.value == 12.5).unwrap();
    assert!((row.gearcm.mean_n_per_m / s.mean_n_per_m - 1.0).abs() < 1e-12);
}

#[test]
fn study_cli_prints_the_tables_and_json_rows() {
    let out = crate::support::run_in_root(&[
        "study".as_ref(),
        "herringbone".as_ref(),
        "--slices".as_ref(),
        "4".as_ref(),
        "--positions".as_ref(),
        "8".as_ref(),
        "--json".as_ref(),
    ]);
    assert!(out.status.success(), "{}", crate::support::stderr_of(&out));
    let j = crate::support::json(&out);
    let rows = j["rows"].as_array().unwrap();
    // Tables 4.2 (5 rows), 4.3 (5), 4.4 (4), 4.5 (5), 4.6 (6), 4.7 (4), 4.8 (5), 4.9 (6).
    assert_eq!(rows.len(), 40);
    for r in rows {
        for k in ["seed", "gearcm", "difference"] {
            assert!(r[k]["loaded_transverse_contact_ratio"].is_f64(), "{r}");
        }
        assert!(!r["reason"].as_str().unwrap().is_empty());
    }
    let spur = crate::support::run_in_root(&[
        "study".as_ref(),
        "herringbone".as_ref(),
        "--gear".as_ref(),
        "datasets/gears/spur-19-48.toml".as_ref(),
    ]);
    assert_eq!(
        spur.status.code(),
        Some(2),
        "{}",
        crate::support::stderr_of(&spur)
    );
}
