//! Internal mesh stiffness (an external pinion in a ring): the ring's tooth against the rack's
//! trapezoid it tends to, ISO 6336-1 Method B of the seed 001 planet-ring pair by hand, the
//! sliced planet-ring mean beside ISO and beside the sun-planet pair, and `gearcm stiffness` on
//! the planet-ring gear file.

use std::f64::consts::PI;

use gearcm::geometry::{PairGeometry, PairSpec, ToothProfile, involute, rad_from_deg};
use gearcm::io::config::load_gear_file;
use gearcm::stiffness::{Quadrature, Section, SlicedMesh, ToothTable, iso6336};

const E_PA: f64 = 2.1e11;
const NU: f64 = 0.27;

/// The rack's tooth (straight flanks at `alpha`, half-thickness `h_f - u tan alpha` at the
/// distance `u` from its root) loaded at `u_c` along the line of action, normal to the flank:
/// bending, shear and compression compliance times face width (m^2/N). Bending by Simpson's
/// rule on 20,000 intervals (relative error below 1e-12 for this smooth integrand), shear and
/// compression in closed form, `int du / (2 h) = ln(h_f / h_c) / (2 tan alpha)`.
fn rack_tooth(alpha: f64, h_f: f64, u_c: f64) -> [f64; 3] {
    let (s, c, t) = (alpha.sin(), alpha.cos(), alpha.tan());
    let h = |u: f64| h_f - u * t;
    let h_c = h(u_c);
    let f = |u: f64| {
        let m = (u_c - u) * c - h_c * s;
        m * m * 12.0 / (E_PA * (2.0 * h(u)).powi(3))
    };
    let n = 20_000;
    let step = u_c / n as f64;
    let mut sum = f(0.0) + f(u_c);
    for i in 1..n {
        sum += f(i as f64 * step) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    let bending = sum * step / 3.0;
    let g = E_PA / (2.0 * (1.0 + NU));
    let log = (h_f / h_c).ln() / (2.0 * t);
    [bending, 1.2 * c * c * log / g, s * s * log / E_PA]
}

/// Largest relative difference of the ring tooth's bending, shear and compression terms
/// (z teeth, m 1.5 mm, 20 deg, x 0, h_a* 1, c* 0.25) from the rack's at five contact heights.
fn ring_against_rack(z: u32) -> f64 {
    let (m, alpha) = (1.5e-3, rad_from_deg(20.0));
    let r = m * z as f64 / 2.0;
    let r_b = r * alpha.cos();
    let a2 = PI / (2.0 * z as f64) + involute(alpha);
    let profile = ToothProfile::internal(z, r_b, a2, r - m, r + 1.25 * m);
    let table = ToothTable::new(
        &profile,
        E_PA,
        E_PA / (2.0 * (1.0 + NU)),
        r + 10.0 * m,
        Section::Healthy,
        Quadrature::default(),
    );
    // The rack's tooth: thickness pi m / 2 on the reference line, root 1.25 m outside it.
    let h_f = m * PI / 4.0 + 1.25 * m * alpha.tan();
    let mut worst: f64 = 0.0;
    for d in [-0.8, -0.4, 0.0, 0.4, 0.8] {
        let c = table.compliance(r + d * m);
        let rack = rack_tooth(alpha, h_f, (1.25 - d) * m);
        for (got, want) in [c.bending, c.shear, c.axial].iter().zip(rack) {
            worst = worst.max((got / want - 1.0).abs());
        }
    }
    worst
}

#[test]
fn a_ring_tooth_of_very_many_teeth_is_the_racks_trapezoid() {
    // Limit behaviour: as z grows the ring's involute flanks straighten to the rack's, its load
    // angle phi + psi tends to alpha and its centreline distances to radial ones, all with
    // errors of first order in (tooth height)/(radius). So the largest difference must fall
    // tenfold per tenfold teeth (8..12 allows for the second-order rest) and be small at
    // z = 20,000 (r 15 m, height over radius 2.3e-4: measured 2.6e-3, the largest near the tip,
    // where the bending arm is short; bound 5e-3).
    let [e3, e4, e5] = [2_000, 20_000, 200_000].map(ring_against_rack);
    assert!(e4 < 5e-3, "z 20000: {e4:.3e} from the rack");
    for (coarse, fine) in [(e3, e4), (e4, e5)] {
        let order = coarse / fine;
        assert!((8.0..12.0).contains(&order), "{e3:.3e} {e4:.3e} {e5:.3e}");
    }
}

fn seed(name: &str) -> PairSpec {
    let path = crate::helical::root().join("datasets/gears").join(name);
    load_gear_file(&path).expect("gear file").spec
}

fn unmodified(mut spec: PairSpec) -> PairSpec {
    for g in [&mut spec.pinion, &mut spec.gear] {
        g.tip_relief = None;
        g.root_relief = None;
        g.lead = None;
    }
    spec
}

/// ISO 6336-1:2006 Method B `c_gamma_alpha b` (N/m, transverse) of the seed 001 planet-ring
/// pair by hand: `z_n1 = z1 / (cos^2 beta_b cos beta)`, `z_n2 = infinity` (internal gear), so
/// `q' = 0.04723 + 0.15551/z_n1 - 0.00635 x1 - 0.11654 x1/z_n1 - 0.00193 x2 + 0.00529 x1^2
/// + 0.00182 x2^2`; `c' = C_M C_R C_B cos beta / q'` with `C_M` 0.8, `C_R` 1,
/// `C_B = [1 + 0.5 (1.2 - 1.25)] [1 - 0.02 (20 - 25)] = 1.0725`, scaled by E / 206 GPa;
/// `c_ga = c' (0.75 e_a + 0.25)` with `e_a` by hand; b = 2 x 24 mm.
fn iso_planet_ring_by_hand() -> (f64, f64) {
    let (an, b) = (rad_from_deg(25.0), rad_from_deg(31.9218));
    let at = (an.tan() / b.cos()).atan();
    let bb = (b.tan() * at.cos()).atan();
    let zn1 = 41.0 / (bb.cos().powi(2) * b.cos());
    let (x1, x2) = (0.2077, 0.47);
    let q = 0.04723 + 0.15551 / zn1 - 0.00635 * x1 - 0.11654 * x1 / zn1 - 0.00193 * x2
        + 0.00529 * x1 * x1
        + 0.00182 * x2 * x2;
    let c_b = (1.0 + 0.5 * (1.2 - 1.25)) * (1.0 - 0.02 * (20.0 - 25.0));
    let c1 = 0.8 * c_b * b.cos() / q * E_PA / 206e9;
    let (_, _, e_a) = crate::helical::mesh_by_hand(true);
    let c_ga_b = c1 * (0.75 * e_a + 0.25) * 48.0 * 1e6;
    (c_ga_b, c_ga_b / bb.cos().powi(2))
}

#[test]
fn iso_method_b_of_the_planet_ring_pair_takes_z_n2_infinite() {
    // The code's Method B against the hand formula (same formula: agreement to rounding), and
    // both against issue 12's "8.8e8 transverse, 1.14e9 normal" (two and three significant
    // figures: within half a unit of the last one).
    let (t, n) = iso_planet_ring_by_hand();
    let (pair, _) = PairGeometry::new(seed("seed001-planet-ring.toml")).unwrap();
    let iso = iso6336::method_b_helical(&pair);
    assert!(
        (iso.mesh_n_per_m / t - 1.0).abs() < 1e-9,
        "{} vs {t}",
        iso.mesh_n_per_m
    );
    // By hand: 8.747e8 transverse and 1.1355e9 normal. The issue's figures are "to be
    // checked": its 1.14e9 is this value to three figures, its 8.8e8 0.6 % above it (8.747e8
    // rounds to 8.7e8), so both are checked to 1 %.
    assert!((t / 8.8e8 - 1.0).abs() < 0.01, "{t:.4e}");
    assert!((n / 1.14e9 - 1.0).abs() < 0.01, "{n:.4e}");
}

/// Unmodified sliced transverse mean (N/m) of a seed 001 pair: 40 slices per helix, 100
/// positions of one mesh period (the mean of the unmodified curve converges much faster than
/// its ripple: 40 slices move it by under 0.1 % from 400).
fn sliced_mean_transverse(spec: PairSpec) -> f64 {
    let (pair, _) = PairGeometry::new(unmodified(spec)).unwrap();
    let mesh = SlicedMesh::for_pair(pair, Some(40), Quadrature::default()).unwrap();
    mesh.mesh_cycle(100, 1e4)
        .unwrap()
        .summary()
        .mean_transverse_n_per_m
}

#[test]
fn planet_ring_mean_sits_beside_iso_and_above_the_sun_planet_like_iso() {
    // ISO 6336-1 Method B puts the planet-ring pair (z_n2 infinite, e_a 1.229) 11.8 % above the
    // sun-planet pair (z_n2 finite, e_a 1.191). gearcm's ratio of the two unmodified transverse
    // means must follow within 8 %: ISO's q' is a regression of FE single stiffness to a few
    // per cent, and the two pairs differ in the terms it fits (curvature of the mate, shifts,
    // contact ratio). Measured (400 slices, 200 positions): planet-ring 1.026e9, sun-planet
    // 0.968e9 N/m, ratio 1.060 against ISO's 1.118 (-5.2 %); each stands above ISO (1.17 and
    // 1.24 times), an offset of the transverse-section slices (see validation::helical), not of
    // the internal model.
    //
    // Beside it (not asserted): the seed's dynamics (Table 5.2, issue 13 point 6) imply a
    // planet-ring mean of about 7.95e8 N/m (16.271 kN over 20.473 um), and ISO gives 8.75e8
    // transverse, 1.136e9 normal.
    let (iso_ring, _) = iso_planet_ring_by_hand();
    let (pair_sun, _) = PairGeometry::new(seed("seed001-sun-planet-unmodified.toml")).unwrap();
    let iso_sun = iso6336::method_b_helical(&pair_sun).mesh_n_per_m;
    let ring = sliced_mean_transverse(seed("seed001-planet-ring.toml"));
    let sun = sliced_mean_transverse(seed("seed001-sun-planet-unmodified.toml"));
    let (ours, iso) = (ring / sun, iso_ring / iso_sun);
    assert!(
        (ours / iso - 1.0).abs() < 0.08,
        "planet-ring {ring:.4e}, sun-planet {sun:.4e} N/m: ratio {ours:.4} against ISO's {iso:.4}"
    );
}

#[test]
fn stiffness_cli_computes_the_planet_ring_pair() {
    // The ring file (planet with Table 3.2's compound modification) through `gearcm
    // stiffness`: transverse contact ratio by hand (issue 12 point 1: 1.229), overlap ratio
    // 2.693 per helix, and ISO's value with z_n2 infinite. At 100 N m on the planet the loaded
    // approach stays below the 10 um of relief and lead, so the relieved and crowned ends stay
    // out of contact and both loaded ratios fall below the nominal ones.
    let out = crate::support::run_in_root(&[
        "stiffness".as_ref(),
        "--gear".as_ref(),
        "datasets/gears/seed001-planet-ring.toml".as_ref(),
        "--torque-nm".as_ref(),
        "100".as_ref(),
        "--positions".as_ref(),
        "50".as_ref(),
        "--slices".as_ref(),
        "20".as_ref(),
        "--json".as_ref(),
    ]);
    assert!(out.status.success(), "{}", crate::support::stderr_of(&out));
    let j = crate::support::json(&out);
    let f = |k: &str| j[k].as_f64().unwrap_or_else(|| panic!("key {k} in {j}"));
    assert!(f("max_loaded_te_um") < 10.0, "{}", f("max_loaded_te_um"));
    let (_, _, e_a) = crate::helical::mesh_by_hand(true);
    assert!((f("contact_ratio") - e_a).abs() < 1e-9);
    assert!((f("overlap_ratio") - 2.693).abs() < 5e-4);
    assert!(f("loaded_transverse_contact_ratio") < f("contact_ratio"));
    assert!(f("loaded_overlap_ratio") < f("overlap_ratio"));
    assert!((f("iso6336_mesh_n_per_m") / iso_planet_ring_by_hand().0 - 1.0).abs() < 1e-9);
    assert!(f("mean_n_per_m") > 0.0 && f("max_loaded_te_um") > 0.0);
    // Pinion torque to normal load: T / (r_b1 cos beta_b), r_b1 = m_t z1 cos(alpha_t) / 2.
    let h = crate::helical::hand();
    let r_b1 = h.m_t * 41.0 * h.alpha_t.cos() / 2.0 * 1e-3;
    assert!((f("load_n") / (100.0 / (r_b1 * h.beta_b.cos())) - 1.0).abs() < 1e-9);
}

#[test]
fn the_transverse_slices_stand_above_the_normal_section_that_iso_describes() {
    // Why the unmodified seed pair's transverse mean is 1.24 x ISO 6336-1 (issue 12 point 5):
    // ISO's q' treats a helical tooth as the virtual spur tooth of the normal section
    // (z_n = z / (cos^2 beta_b cos beta), m_n, alpha_n), while gearcm's slices are transverse
    // sections, whose tooth is 1/cos beta = 1.18 times thicker at the same height and so
    // stiffer in bending, shear and foundation.
    //
    // (a) gearcm's own spur model on that virtual pair (z_n 67.3/62.7 rounded to 67/63,
    //     b 48 mm, the seed pair's shifts, h_fi and material) meets ISO's single stiffness
    //     c' b within 10 %, the spread of the spur ISO panel (validation::iso: 0.90..1.06;
    //     measured 0.95);
    // (b) scaled to the helical pair by contact-line length (virtual mean per unit contact
    //     length, k_v / (e_an b), times the helical pair's mean contact length b e_a / cos b_b,
    //     times cos^2 b_b for the transverse direction) it lands inside ISO's -25/+10 % band
    //     (measured 0.91 x ISO), where the transverse slices give 1.24 x.
    let base = unmodified(seed("seed001-sun-planet-unmodified.toml"));
    let (helical, _) = PairGeometry::new(base.clone()).unwrap();
    let iso_helical = iso6336::method_b_helical(&helical).mesh_n_per_m;
    let bb = helical.helix().unwrap().base_helix_angle_rad;
    let e_a = helical.contact_ratio;
    let sliced = sliced_mean_transverse(base.clone());
    let mut virtual_spur = base;
    virtual_spur.helix = None;
    virtual_spur.pinion.teeth = 67;
    virtual_spur.gear.teeth = 63;
    virtual_spur.face_width_m = 48e-3;
    // The bodies keep the helical pair's root-to-bore ratio h_fi (Sainsot's foundation depends
    // on it strongly: the seed's bores on the larger virtual gears would soften them by 17 %).
    for (v, h) in [
        (&mut virtual_spur.pinion, &helical.pinion),
        (&mut virtual_spur.gear, &helical.gear),
    ] {
        let r_f = 1.5e-3 * (v.teeth as f64 / 2.0 - (1.25 - v.shift_coeff));
        v.bore_radius_m = r_f * h.bore_radius_m / h.root_radius_m;
    }
    let (spur, _) = PairGeometry::new(virtual_spur).unwrap();
    let iso_spur = iso6336::method_b(&spur);
    let e_an = spur.contact_ratio;
    let model = gearcm::stiffness::MeshModel::new(spur, Quadrature::default());
    let single = model
        .single_pair_curve(401)
        .iter()
        .map(|p| p.stiffness_n_per_m)
        .fold(0.0, f64::max);
    assert!(
        (single / iso_spur.single_n_per_m - 1.0).abs() < 0.10,
        "{single:.4e} vs {:.4e}",
        iso_spur.single_n_per_m
    );
    let k_v = model.mesh_cycle(400, 1e4).unwrap().summary().mean_n_per_m;
    let estimate = k_v / e_an * e_a / bb.cos() * bb.cos().powi(2);
    let (normal_section, transverse) = (estimate / iso_helical, sliced / iso_helical);
    assert!(
        (0.75..1.10).contains(&normal_section),
        "normal-section estimate {normal_section:.3} x ISO"
    );
    assert!(transverse > 1.2, "transverse slices {transverse:.3} x ISO");
}
