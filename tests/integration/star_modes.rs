//! The general lumped-parameter system (`gearcm::dynamics::system`) and the trains built on it
//! (`gearcm::dynamics::train`): Lin and Parker's planetary (1999), the star structure's closed
//! forms and the spur pair against the 6-DOF model's own frequencies.

use gearcm::dynamics::system::{
    Body, Direction, DofSet, MeshCoupling, MeshEnd, MeshStiffness, StiffnessLevel, Support, System,
};
use gearcm::dynamics::train::{
    Arrangement, MemberParams, ModeKind, Train, TrainMesh, TrainModes, TrainSpec,
};
use gearcm::dynamics::{SpurPairModel, SpurPairParams, natural_frequencies_hz};

/// A member of Lin and Parker's Table 1 in θ coordinates: I = (I/r²) r², torsional
/// k_θ = k_u r², bearings 1e8 N/m (axial too: the planar paper has none, and with a base helix
/// of 0 the axial DOF decouple and are reported apart).
fn lp_member(radius_m: f64, mass_kg: f64, i_over_r2_kg: f64, k_u_n_per_m: f64) -> MemberParams {
    MemberParams {
        radius_m,
        mass_kg,
        inertia_kg_m2: i_over_r2_kg * radius_m * radius_m,
        radial_stiffness_n_per_m: 1e8,
        axial_stiffness_n_per_m: 1e8,
        torsional_stiffness_n_m_per_rad: k_u_n_per_m * radius_m * radius_m,
        radial_damping_n_s_per_m: 0.0,
        axial_damping_n_s_per_m: 0.0,
        torsional_damping_n_m_s_per_rad: 0.0,
    }
}

/// Lin and Parker 1999, Table 1 (REFERENCES §4): masses sun 0.4, ring 2.35, carrier 5.43,
/// planet 0.66 kg; I/r² 0.39, 3.0, 6.29, 0.61 kg; base diameters 77.4, 275.0, 100.3 mm and the
/// carrier's planet circle 176.8 mm; k_sp = k_rp = 5e8 N/m; ring torsional 1e9 N/m, sun and
/// carrier 0; pressure angles 24.6 deg.
fn lin_parker(planets: usize, arrangement: Arrangement) -> TrainSpec {
    let mesh = TrainMesh {
        stiffness: MeshStiffness::Constant(5e8),
        pressure_angle_rad: 24.6f64.to_radians(),
        damping_n_s_per_m: 0.0,
    };
    TrainSpec {
        name: format!("Lin and Parker 1999, N = {planets}"),
        arrangement,
        planet_angles_rad: (0..planets)
            .map(|i| 2.0 * std::f64::consts::PI * i as f64 / planets as f64)
            .collect(),
        base_helix_angle_rad: 0.0,
        herringbone: false,
        sun_planet: mesh.clone(),
        planet_ring: mesh,
        sun: lp_member(77.4e-3 / 2.0, 0.4, 0.39, 0.0),
        ring: lp_member(275.0e-3 / 2.0, 2.35, 3.0, 1e9),
        planet: lp_member(100.3e-3 / 2.0, 0.66, 0.61, 0.0),
        carrier: (arrangement == Arrangement::Planetary)
            .then(|| lp_member(176.8e-3 / 2.0, 5.43, 6.29, 0.0)),
    }
}

/// (frequency, multiplicity) of the groups of `kind`.
fn of_kind(modes: &TrainModes, kind: ModeKind) -> Vec<(f64, usize)> {
    modes
        .groups
        .iter()
        .filter(|g| g.kind == kind)
        .map(|g| (g.frequency_hz, g.multiplicity))
        .collect()
}

/// Asserts each computed frequency within 0.1 % of the published one (the paper prints five
/// significant figures, 0.01 % or better; 0.1 % is the criterion) with the multiplicity.
fn assert_published(got: &[(f64, usize)], published: &[f64], multiplicity: usize, what: &str) {
    assert_eq!(
        got.len(),
        published.len(),
        "{what}: {got:?} against {published:?}"
    );
    for (&(f, m), &p) in got.iter().zip(published) {
        assert_eq!(m, multiplicity, "{what}: {f} Hz appears {m} times: {got:?}");
        assert!(
            (f - p).abs() <= 1e-3 * p,
            "{what}: {f} Hz against the published {p} Hz: {got:?}"
        );
    }
}

/// Lin and Parker's planet modes (N - 3 times each): the same for every N, and for the star
/// arrangement, since the central members are at rest in them.
const LP_PLANET_MODES_HZ: [f64; 3] = [1808.2, 5963.8, 6981.7];

#[test]
fn lin_parker_five_planets_all_frequencies_and_multiplicities() {
    let train = Train::build(&lin_parker(5, Arrangement::Planetary)).unwrap();
    let modes = train.modes(StiffnessLevel::Mean).unwrap();
    // 3 (N + 3) = 24 planar frequencies; the 8 axial ones apart.
    assert_eq!(modes.frequencies_hz.len(), 24);
    assert_eq!(modes.axial_frequencies_hz.len(), 8);
    let rigid = of_kind(&modes, ModeKind::Rigid);
    assert_eq!(rigid.len(), 1, "{:?}", modes.groups);
    assert!(rigid[0].0 < 1e-3, "{rigid:?}");
    assert_eq!(rigid[0].1, 1);
    assert_published(
        &of_kind(&modes, ModeKind::Rotational),
        &[1567.4, 2006.1, 2614.8, 8065.4, 14253.1],
        1,
        "rotational",
    );
    assert_published(
        &of_kind(&modes, ModeKind::Translational),
        &[710.0, 1072.0, 1888.1, 2425.3, 7382.4, 11172.3],
        2,
        "translational",
    );
    assert_published(
        &of_kind(&modes, ModeKind::Planet),
        &LP_PLANET_MODES_HZ,
        2,
        "planet",
    );
}

#[test]
fn lin_parker_three_and_four_planets() {
    // N = 3: the published rotational frequencies (REFERENCES §4: 0, 1475.7, 1930.3, 2658.3,
    // 7462.8, 11775.3), six translational pairs (3 (N + 3) = 18 = 6 + 12) and no planet mode.
    let modes = Train::build(&lin_parker(3, Arrangement::Planetary))
        .unwrap()
        .modes(StiffnessLevel::Mean)
        .unwrap();
    assert_eq!(modes.frequencies_hz.len(), 18);
    assert_eq!(of_kind(&modes, ModeKind::Rigid).len(), 1);
    assert_published(
        &of_kind(&modes, ModeKind::Rotational),
        &[1475.7, 1930.3, 2658.3, 7462.8, 11775.3],
        1,
        "rotational, N = 3",
    );
    let translational = of_kind(&modes, ModeKind::Translational);
    assert_eq!(translational.len(), 6, "{translational:?}");
    assert!(translational.iter().all(|&(_, m)| m == 2));
    assert!(of_kind(&modes, ModeKind::Planet).is_empty());
    // N = 4: 21 frequencies = 6 rotational + 6 pairs + 3 planet modes once each, at the
    // N-independent published planet frequencies. (Our references print no other N = 4 value.)
    let modes = Train::build(&lin_parker(4, Arrangement::Planetary))
        .unwrap()
        .modes(StiffnessLevel::Mean)
        .unwrap();
    assert_eq!(modes.frequencies_hz.len(), 21);
    assert_eq!(of_kind(&modes, ModeKind::Rigid).len(), 1);
    assert_eq!(of_kind(&modes, ModeKind::Rotational).len(), 5);
    let translational = of_kind(&modes, ModeKind::Translational);
    assert_eq!(translational.len(), 6, "{translational:?}");
    assert!(translational.iter().all(|&(_, m)| m == 2));
    assert_published(
        &of_kind(&modes, ModeKind::Planet),
        &LP_PLANET_MODES_HZ,
        1,
        "planet, N = 4",
    );
}

#[test]
fn star_structure_of_identical_equally_spaced_planets() {
    // Carrier fixed, planets on fixed pins, Lin and Parker's members otherwise: 3 (N + 2) = 21
    // planar DOF for N = 5 = 5 rotational singles (the ring's torsional spring leaves no rigid
    // mode) + 5 translational pairs + 3 planet frequencies N - 3 = 2 times each, the latter at
    // Lin and Parker's planet frequencies (the carrier is at rest in them in both arrangements).
    for planets in [4, 5, 6] {
        let modes = Train::build(&lin_parker(planets, Arrangement::Star))
            .unwrap()
            .modes(StiffnessLevel::Mean)
            .unwrap();
        assert_eq!(modes.frequencies_hz.len(), 3 * (planets + 2));
        assert!(of_kind(&modes, ModeKind::Rigid).is_empty());
        let rotational = of_kind(&modes, ModeKind::Rotational);
        assert_eq!(rotational.len(), 5, "N = {planets}: {:?}", modes.groups);
        assert!(rotational.iter().all(|&(_, m)| m == 1));
        let translational = of_kind(&modes, ModeKind::Translational);
        assert_eq!(translational.len(), 5, "N = {planets}: {:?}", modes.groups);
        assert!(translational.iter().all(|&(_, m)| m == 2));
        assert_published(
            &of_kind(&modes, ModeKind::Planet),
            &LP_PLANET_MODES_HZ,
            planets - 3,
            &format!("star planet modes, N = {planets}"),
        );
    }
}

#[test]
fn herringbone_star_axial_modes_decouple_at_the_closed_form() {
    // Symmetric herringbone halves (each half the stiffness, opposite axial senses): the
    // transverse-axial coupling terms of the halves cancel, so every mode is either purely
    // axial or purely transverse, and the planets' axial modes with sun and ring at rest are
    // sqrt((k_sp sin²β_b + k_pr sin²β_b + k_pz)/m_p)/2π, N - 1 times.
    let beta_b = 29.5f64.to_radians();
    let mut spec = lin_parker(5, Arrangement::Star);
    spec.base_helix_angle_rad = beta_b;
    spec.herringbone = true;
    spec.planet.axial_stiffness_n_per_m = 2e8;
    let train = Train::build(&spec).unwrap();
    let modes = train.modes(StiffnessLevel::Mean).unwrap();
    // 4 (N + 2) = 28 DOF, all listed; the 7 axial ones also apart.
    assert_eq!(modes.frequencies_hz.len(), 28);
    assert_eq!(modes.axial_frequencies_hz.len(), 7);
    let k_ax = 5e8 * beta_b.sin().powi(2);
    let closed = ((k_ax + k_ax + 2e8) / 0.66f64).sqrt() / (2.0 * std::f64::consts::PI);
    let axial = of_kind(&modes, ModeKind::Axial);
    let planet_axial: Vec<_> = axial.iter().filter(|&&(_, m)| m == 4).collect();
    assert_eq!(planet_axial.len(), 1, "{axial:?}");
    // Rounding only: 1e-9 relative.
    assert!(
        (planet_axial[0].0 - closed).abs() < 1e-9 * closed,
        "{} against {closed}",
        planet_axial[0].0
    );
    // Decoupled: each mode's energy is all axial or all transverse (to rounding).
    let coords = train.system.coordinates();
    let mass = train.system.mass_matrix();
    for c in 0..modes.modes.frequencies_hz.len() {
        let (mut z, mut total) = (0.0, 0.0);
        for (i, &(_, dof)) in coords.iter().enumerate() {
            let e = mass[(i, i)] * modes.modes.shapes[(i, c)].powi(2);
            total += e;
            if dof == gearcm::dynamics::system::Dof::Z {
                z += e;
            }
        }
        let share = z / total;
        assert!(
            !(1e-12..=1.0 - 1e-12).contains(&share),
            "mode {c}: axial share {share}"
        );
    }
}

#[test]
fn spur_pair_on_the_general_system_matches_the_six_dof_model() {
    // The seed 000 pair (SpurPairParams::seed_000) at a mesh stiffness of 1.64e9 N/m (seed
    // 000 Table 3) as two planar bodies: bearings in x and y, one coupling along x with lever
    // arms r_bp and -r_bg, so δ = x_p - x_g + r_bp θ_p - r_bg θ_g, the 6-DOF model's d.
    let params = SpurPairParams::seed_000(1e3, 0.07, 0.05);
    let model = SpurPairModel::new(params).unwrap();
    let k_mesh = 1.64e9;
    let expected = natural_frequencies_hz(&model, k_mesh);
    let mut system = System::new();
    let pinion = system
        .add_body(
            Body::new("pinion", params.pinion_mass_kg, params.pinion_inertia_kg_m2)
                .with_dofs(DofSet::PLANAR),
        )
        .unwrap();
    let gear = system
        .add_body(
            Body::new("gear", params.gear_mass_kg, params.gear_inertia_kg_m2)
                .with_dofs(DofSet::PLANAR),
        )
        .unwrap();
    for (body, k) in [
        (pinion, params.pinion_bearing_stiffness_n_per_m),
        (gear, params.gear_bearing_stiffness_n_per_m),
    ] {
        for d in [Direction::X, Direction::Y] {
            system
                .add_support(Support::to_ground("bearing", body, d, k, 0.0))
                .unwrap();
        }
    }
    system
        .add_mesh(MeshCoupling {
            name: "mesh".into(),
            ends: [
                MeshEnd {
                    body: pinion,
                    lever_arm_m: params.pinion_base_radius_m,
                },
                MeshEnd {
                    body: gear,
                    lever_arm_m: -params.gear_base_radius_m,
                },
            ],
            transverse_direction_rad: 0.0,
            base_helix_angle_rad: 0.0,
            axial_sense: 1.0,
            stiffness: MeshStiffness::Constant(k_mesh),
            phase: 0.0,
            damping_n_s_per_m: 0.0,
        })
        .unwrap();
    assert_eq!(system.dof_count(), 6);
    let got = system.modes(StiffnessLevel::Mean).unwrap().frequencies_hz;
    // The rigid rotation: below 1e-3 Hz in both (rounding of a zero eigenvalue).
    assert!(got[0] < 1e-3 && expected[0] < 1e-3, "{got:?} {expected:?}");
    for (g, e) in got.iter().zip(&expected).skip(1) {
        assert!(
            (g - e).abs() <= 1e-9 * e,
            "{g} against {e}: {got:?} {expected:?}"
        );
    }
    // The projection is the 6-DOF model's g = [r_bp, -r_bg, 1, -1, 0, 0] in its own order
    // (ours: pinion x, y, θ, gear x, y, θ).
    let g = system.mesh_projection(0);
    let want = [
        1.0,
        0.0,
        params.pinion_base_radius_m,
        -1.0,
        0.0,
        -params.gear_base_radius_m,
    ];
    for (a, b) in g.iter().zip(want) {
        assert_eq!(*a, b);
    }
}

#[test]
fn supports_between_bodies_and_torsion_assemble_as_springs_in_series() {
    // Two masses in a chain along x: ground -k1- A -k2- B. Closed form of the 2-DOF chain:
    // ω² = (k1 + k2)/2m_A + k2/2m_B ± sqrt(((k1 + k2)/2m_A + k2/2m_B)² - k1 k2/(m_A m_B)).
    let (k1, k2, ma, mb) = (3e6, 1e6, 2.0, 0.5);
    let mut s = System::new();
    let a = s
        .add_body(
            Body::new("a", ma, 0.0).with_dofs(DofSet::of(&[gearcm::dynamics::system::Dof::X])),
        )
        .unwrap();
    let b = s
        .add_body(
            Body::new("b", mb, 0.0).with_dofs(DofSet::of(&[gearcm::dynamics::system::Dof::X])),
        )
        .unwrap();
    s.add_support(Support::to_ground("k1", a, Direction::X, k1, 0.0))
        .unwrap();
    s.add_support(Support {
        name: "k2".into(),
        body: gearcm::dynamics::system::Attachment::centre(b),
        other: Some(gearcm::dynamics::system::Attachment::centre(a)),
        direction: Direction::X,
        stiffness: k2,
        damping: 5.0,
    })
    .unwrap();
    let half = (k1 + k2) / (2.0 * ma) + k2 / (2.0 * mb);
    let root = (half * half - k1 * k2 / (ma * mb)).sqrt();
    let f = |w2: f64| w2.sqrt() / (2.0 * std::f64::consts::PI);
    let got = s.modes(StiffnessLevel::Mean).unwrap().frequencies_hz;
    for (g, e) in got.iter().zip([f(half - root), f(half + root)]) {
        assert!((g - e).abs() < 1e-12 * e, "{g} {e}");
    }
    // Damping assembles like stiffness: c [[1, -1], [-1, 1]] from the one damped support.
    let c = s.damping_matrix();
    assert_eq!((c[(0, 0)], c[(0, 1)], c[(1, 1)]), (5.0, -5.0, 5.0));
    // A support on a DOF neither body has is refused, as is a non-unit direction.
    let err = s
        .add_support(Support::to_ground("kz", a, Direction::Z, 1e6, 0.0))
        .unwrap_err();
    assert!(
        err.to_string().contains("kz: acts on no degree of freedom"),
        "{err}"
    );
    let err = s
        .add_support(Support::to_ground(
            "skew",
            a,
            Direction::Translation([1.0, 1.0, 0.0]),
            1e6,
            0.0,
        ))
        .unwrap_err();
    assert!(err.to_string().contains("1.414"), "{err}");
}
