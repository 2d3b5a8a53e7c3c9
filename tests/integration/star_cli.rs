//! `gearcm modes` and `gearcm phasing` on system files, and the system file's bad input.

use std::ffi::OsStr;

use crate::support::{fresh_dir, json, reference_python, root, run_in_root, stderr_of};

fn run(args: &[&str]) -> std::process::Output {
    let args: Vec<&OsStr> = args.iter().map(OsStr::new).collect();
    run_in_root(&args)
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// Circular distance of two phases in mesh periods.
fn phase_distance(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(1.0);
    d.min(1.0 - d)
}

#[test]
fn modes_of_lin_parker_file_match_their_table() {
    let out = run(&[
        "modes",
        "--system",
        "datasets/systems/lin-parker-1999.toml",
        "--json",
    ]);
    assert!(out.status.success(), "{}", stderr_of(&out));
    let v = json(&out);
    assert_eq!(v["dof"], 32);
    let f = floats(&v["frequencies_hz"]);
    assert_eq!(f.len(), 24);
    assert_eq!(floats(&v["axial_frequencies_hz"]).len(), 8);
    // Lin and Parker 1999 Table 2, N = 5 (REFERENCES §4); 0.1 % as in star_modes.rs.
    let modes = v["modes"].as_array().unwrap();
    let find = |kind: &str, hz: f64| {
        modes.iter().find(|m| {
            m["kind"] == kind && (m["frequency_hz"].as_f64().unwrap() - hz).abs() <= 1e-3 * hz
        })
    };
    for (kind, hz, multiplicity) in [
        ("rotational", 14253.1, 1),
        ("translational", 710.0, 2),
        ("planet", 5963.8, 2),
    ] {
        let m = find(kind, hz).unwrap_or_else(|| panic!("no {kind} mode at {hz} Hz: {v}"));
        assert_eq!(m["multiplicity"], multiplicity, "{m}");
    }
    assert!(modes.iter().any(|m| m["kind"] == "rigid"), "{v}");
    // The text output lists the same groups.
    let out = run(&["modes", "--system", "datasets/systems/lin-parker-1999.toml"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("translational"), "{text}");
}

#[test]
fn modes_of_the_seed_star_have_twenty_eight_dof() {
    // The modal twin of seed001-star.toml (constant meshes): 4 (N + 2) = 28 frequencies with
    // the herringbone's 7 axial ones among them; N - 1 = 4 planet axial modes at
    // sqrt((k_sp + k_pr) sin²β_b + k_pz)/m_p)/2π, the file's values (see its comments).
    let out = run(&[
        "modes",
        "--system",
        "datasets/systems/seed001-star-modal.toml",
        "--json",
    ]);
    assert!(out.status.success(), "{}", stderr_of(&out));
    let v = json(&out);
    assert_eq!(v["dof"], 28);
    assert_eq!(floats(&v["frequencies_hz"]).len(), 28);
    assert_eq!(floats(&v["axial_frequencies_hz"]).len(), 7);
    let text =
        std::fs::read_to_string(root().join("datasets/systems/seed001-star-modal.toml")).unwrap();
    let value = |key: &str| -> f64 {
        let line = text
            .lines()
            .find(|l| l.starts_with(key))
            .unwrap_or_else(|| panic!("{key}"));
        line.split('=')
            .nth(1)
            .unwrap()
            .split('#')
            .next()
            .unwrap()
            .trim()
            .parse()
            .unwrap()
    };
    let sin_b = value("base_helix_angle_deg").to_radians().sin();
    let planet_mass = text
        .split("[planet]")
        .nth(1)
        .unwrap()
        .lines()
        .find(|l| l.starts_with("mass_kg"))
        .map(|l| {
            l.split('=')
                .nth(1)
                .unwrap()
                .split('#')
                .next()
                .unwrap()
                .trim()
                .parse::<f64>()
                .unwrap()
        })
        .unwrap();
    let k_pz = text
        .split("[planet]")
        .nth(1)
        .unwrap()
        .lines()
        .find(|l| l.starts_with("axial_stiffness_n_per_m"))
        .map(|l| {
            l.split('=')
                .nth(1)
                .unwrap()
                .split('#')
                .next()
                .unwrap()
                .trim()
                .parse::<f64>()
                .unwrap()
        })
        .unwrap();
    let k_ax = (value("sun_planet_stiffness_n_per_m") + value("planet_ring_stiffness_n_per_m"))
        * sin_b
        * sin_b;
    let closed = ((k_ax + k_pz) / planet_mass).sqrt() / (2.0 * std::f64::consts::PI);
    let axial = v["modes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["kind"] == "axial" && m["multiplicity"] == 4)
        .unwrap_or_else(|| panic!("no planet axial mode of multiplicity 4: {v}"));
    let f = axial["frequency_hz"].as_f64().unwrap();
    assert!((f - closed).abs() < 1e-9 * closed, "{f} against {closed}");
}

#[test]
fn phasing_of_the_seed_star() {
    let out = run(&[
        "phasing",
        "--system",
        "datasets/systems/seed001-star.toml",
        "--json",
    ]);
    assert!(out.status.success(), "{}", stderr_of(&out));
    let v = json(&out);
    // Parker and Lin 2004: frac(z_s psi_i/2pi) = frac(8.8 (i - 1)) and frac(-z_r psi_i/2pi) =
    // frac(-25.2 (i - 1)) for z_s = 44, z_r = 126, psi_i = 72 (i - 1) deg.
    let ours = [0.0, 0.8, 0.6, 0.4, 0.2];
    // Seed 001 Table 5.1 prints sun-planet 0, 0.527, 0.211, 0.739, 0.423 (planet-ring 0.248
    // above each): neither rule. Its own printed formula's term 2 (i - 1) r_bs (2pi/5)/p_bt =
    // 2 (i - 1) z_s/5 = 17.6 (i - 1) gives 0, 0.6, 0.2, 0.8, 0.4 (a factor 2 too many).
    let seed_table = [0.0, 0.527, 0.211, 0.739, 0.423];
    let seed_formula: Vec<f64> = (0..5).map(|i| (17.6 * i as f64).rem_euclid(1.0)).collect();
    let sp = floats(&v["sun_planet"]);
    let pr = floats(&v["planet_ring"]);
    for i in 0..5 {
        assert!(phase_distance(sp[i], ours[i]) < 1e-9, "{sp:?}");
        assert!(phase_distance(pr[i], ours[i]) < 1e-9, "{pr:?}");
    }
    assert!(
        seed_table
            .iter()
            .zip(&sp)
            .skip(1)
            .all(|(s, g)| phase_distance(*s, *g) > 0.05)
    );
    assert!(
        seed_formula
            .iter()
            .zip(&sp)
            .skip(1)
            .all(|(s, g)| phase_distance(*s, *g) > 0.05)
    );
    for (f, want) in seed_formula.iter().zip([0.0, 0.6, 0.2, 0.8, 0.4]) {
        assert!(phase_distance(*f, want) < 1e-9);
    }
    // The hand estimate (issue 13): approaches 3.115 and 2.862 mm (printed to the micrometre,
    // so 0.5 um) and gamma_rs within 0.08 of 0 for the odd planet (41 teeth).
    let i = &v["ring_to_sun_inputs"];
    assert!(
        (i["sun_mesh_approach_mm"].as_f64().unwrap() - 3.115).abs() < 5e-4,
        "{i}"
    );
    assert!(
        (i["ring_mesh_approach_mm"].as_f64().unwrap() - 2.862).abs() < 5e-4,
        "{i}"
    );
    let rs = v["ring_to_sun"].as_f64().unwrap();
    assert!(phase_distance(rs, 0.0) < 0.08, "{rs}");
    assert_eq!(v["sun_planet_stagger"], 0.0);
    // Assembly: 170/5 = 34; centre distances 75.501 and 75.499 mm (within 0.01 mm); planets
    // 2 a_w sin 36 deg = 88.8 mm apart against a tip diameter of 76.1 mm.
    let a = &v["assembly"];
    assert_eq!(a["tooth_sum"], 170);
    assert!(
        (a["planet_tip_diameter_mm"].as_f64().unwrap() - 76.1).abs() < 0.05,
        "{a}"
    );
    let clearance = a["adjacency_clearance_mm"].as_f64().unwrap();
    assert!((clearance - (88.8 - 76.1)).abs() < 0.1, "{a}");
    // An independent implementation from the gear data alone:
    // `python3 tests/python/star_phasing.py` (standard library only); same formulas, so
    // agreement to rounding (1e-9).
    if let Some(python) = reference_python("phasing_of_the_seed_star") {
        let script = std::process::Command::new(python)
            .arg(root().join("tests/python/star_phasing.py"))
            .output()
            .unwrap();
        assert!(script.status.success(), "{}", stderr_of(&script));
        let r: serde_json::Value = serde_json::from_slice(&script.stdout).unwrap();
        for (key, got) in [
            ("ring_to_sun", rs),
            (
                "sun_mesh_approach_mm",
                i["sun_mesh_approach_mm"].as_f64().unwrap(),
            ),
            (
                "ring_mesh_approach_mm",
                i["ring_mesh_approach_mm"].as_f64().unwrap(),
            ),
            ("base_pitch_mm", i["base_pitch_mm"].as_f64().unwrap()),
            (
                "sun_planet_centre_distance_mm",
                a["sun_planet_centre_distance_mm"].as_f64().unwrap(),
            ),
            (
                "planet_ring_centre_distance_mm",
                a["planet_ring_centre_distance_mm"].as_f64().unwrap(),
            ),
        ] {
            let want = r[key].as_f64().unwrap();
            assert!(
                (got - want).abs() < 1e-9,
                "{key}: {got} against the script's {want}"
            );
        }
    }
}

/// Writes a system file into a fresh folder, runs `args` with it and returns stderr.
fn bad(test: &str, text: &str, command: &str) -> String {
    let dir = fresh_dir("star_cli", test);
    let path = dir.join("system.toml");
    std::fs::write(&path, text).unwrap();
    let out = run(&[command, "--system", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2), "{test}: {}", stderr_of(&out));
    let err = stderr_of(&out);
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{test}: not one line: {err}"
    );
    assert!(err.contains("system.toml"), "{test}: {err}");
    err
}

fn seed_star_with(edit: impl Fn(String) -> String) -> String {
    let text = std::fs::read_to_string(root().join("datasets/systems/seed001-star.toml")).unwrap();
    let gears = root().join("datasets/gears");
    let gears = gears.to_str().unwrap();
    edit(text.replace("../gears", gears))
}

#[test]
fn bad_system_files_name_the_file_key_and_value() {
    let e = bad(
        "unknown",
        &seed_star_with(|t| t.replace("planets = 5", "planets = 5\nplanet_count = 5")),
        "phasing",
    );
    assert!(e.contains("planet_count"), "{e}");
    let e = bad(
        "spacing",
        &seed_star_with(|t| t.replace("planets = 5", "planets = 4")),
        "phasing",
    );
    assert!(
        e.contains("planets = 4") && e.contains("170/4") && e.contains("[2, 5, 10]"),
        "{e}"
    );
    let e = bad(
        "angles",
        &seed_star_with(|t| {
            t.replace(
                "planets = 5",
                "planets = 5\nplanet_angles_deg = [0, 72, 142, 216, 288]",
            )
        }),
        "phasing",
    );
    assert!(
        e.contains("planet_angles_deg") && e.contains("planet 3") && e.contains("0.0556"),
        "{e}"
    );
    let e = bad(
        "count",
        &seed_star_with(|t| t.replace("planets = 5", "planets = 13")),
        "phasing",
    );
    assert!(e.contains("planets = 13"), "{e}");
    let e = bad(
        "carrier",
        &seed_star_with(|t| {
            t + "\n[carrier]\nplanet_radius_mm = 75.5\nmass_kg = 1\ninertia_kg_m2 = 1\nradial_stiffness_n_per_m = 1e8\naxial_stiffness_n_per_m = 1e8\ntorsional_stiffness_n_m_per_rad = 0\n"
        }),
        "phasing",
    );
    assert!(e.contains("carrier"), "{e}");
    let e = bad(
        "mixed",
        &seed_star_with(|t| {
            t.replace("[sun]", "[mesh]\nsun_planet_stiffness_n_per_m = 1e9\nplanet_ring_stiffness_n_per_m = 1e9\ntransverse_pressure_angle_deg = 29\nbase_helix_angle_deg = 28\nherringbone = true\n\n[sun]")
        }),
        "phasing",
    );
    assert!(
        e.contains("mesh") && e.contains("exclude each other"),
        "{e}"
    );
    let e = bad(
        "stiffness",
        &seed_star_with(|t| {
            t.replacen(
                "radial_stiffness_n_per_m = 1e8",
                "radial_stiffness_n_per_m = 0.0",
                1,
            )
        }),
        "phasing",
    );
    assert!(e.contains("sun.radial_stiffness_n_per_m = 0"), "{e}");
    let e = bad(
        "damping",
        &seed_star_with(|t| t.replace("[ring]\n", "[ring]\nradial_damping_n_s_per_m = -1.0\n")),
        "phasing",
    );
    assert!(e.contains("ring.radial_damping_n_s_per_m = -1"), "{e}");
    let e = bad(
        "gear_file",
        &seed_star_with(|t| t.replace("seed001-planet-ring.toml", "no-such-file.toml")),
        "phasing",
    );
    assert!(
        e.contains("planet_ring_gear_file") && e.contains("no-such-file.toml"),
        "{e}"
    );
    // Modal keys: a constant-mesh file with a non-positive mass; phasing of one (no teeth).
    let modal =
        std::fs::read_to_string(root().join("datasets/systems/lin-parker-1999.toml")).unwrap();
    let e = bad(
        "mass",
        &modal.replacen("mass_kg = 0.4", "mass_kg = -0.4", 1),
        "modes",
    );
    assert!(e.contains("sun.mass_kg = -0.4"), "{e}");
    let e = bad("phasing_constant", &modal, "phasing");
    assert!(e.contains("phasing needs the teeth"), "{e}");
    let e = bad(
        "no_carrier",
        &modal[..modal.find("[carrier]").unwrap()],
        "modes",
    );
    assert!(e.contains("carrier = (missing)"), "{e}");
    // Modes of a system with gear files need its mesh tables.
    let e = bad("modes_gears", &seed_star_with(|t| t), "modes");
    assert!(
        e.contains("sun_planet_gear_file") && e.contains("constant meshes"),
        "{e}"
    );
}
