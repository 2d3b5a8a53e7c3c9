//! Seed 000 Table 2 physics with the potential-energy mesh: the dynamic transmission error of
//! the seed pair for pinion shifts 0..0.5 at damping ratios 0.07..0.10.

use gearcm::dynamics::{DteAccumulator, Simulator, SimulatorConfig, SpurPairModel, SpurPairParams};
use gearcm::geometry::PairGeometry;
use gearcm::geometry::examples::seed_000_pair;
use gearcm::signal::{OperatingProfile, SpeedProfile, TorqueProfile};
use gearcm::stiffness::{MeshModel, MeshTable, Quadrature};

/// Pinion speed (rpm) and gear load torque (N m) of the study: mesh frequency 22 x 1000/60 =
/// 366.7 Hz, far below the mesh mode (about 4.3 kHz), so the response is quasi-static plus the
/// ringing at each change of the number of pairs.
const SPEED_RPM: f64 = 1000.0;
const GEAR_TORQUE_NM: f64 = 3000.0;
const FS_HZ: f64 = 20_000.0;

/// DTE peak-to-peak and standard deviation (m) over 0.1..0.3 s of a run.
fn dte_fluctuation(pinion_shift: f64, damping_ratio: f64) -> (f64, f64) {
    let (pair, _) =
        PairGeometry::new(seed_000_pair().with_shifts(Some(pinion_shift), None)).unwrap();
    let mut params = SpurPairParams::seed_000(1e3, damping_ratio, 0.0);
    params.pitch_point_roll_m = pair.pitch_point_m;
    let load_n = GEAR_TORQUE_NM / pair.gear.base_radius_m;
    let model = MeshModel::new(pair, Quadrature::default());
    let table = MeshTable::new(&model, 256, load_n).unwrap();
    let drive = OperatingProfile::new(
        SpeedProfile::Constant {
            speed_rpm: SPEED_RPM,
        },
        TorqueProfile::Constant {
            torque_nm: GEAR_TORQUE_NM,
        },
    )
    .unwrap();
    let mut sim = Simulator::new(
        SpurPairModel::new(params).unwrap(),
        table,
        drive,
        SimulatorConfig::new(FS_HZ),
    )
    .unwrap();
    let mut acc = DteAccumulator::new();
    for i in 0..(0.3 * FS_HZ) as usize {
        let s = sim.step();
        if i as f64 >= 0.1 * FS_HZ {
            acc.push(s.dte_m);
        }
    }
    let st = acc.statistics().unwrap();
    (st.dte_ppv_m, st.dte_std_m)
}

#[test]
fn dte_std_grows_with_positive_pinion_shift_and_damping_lowers_the_fluctuation() {
    // Physics that holds whatever seed 000's Table 2 says: a positive pinion shift lowers the
    // contact ratio and widens the single-pair zone (stiffness::stiffness_std_rises...), so the
    // DTE standard deviation grows with it at every damping ratio; more mesh damping raises
    // neither the standard deviation nor the peak-to-peak. Tolerance on "not raise": 0.5 %, the
    // integrator's convergence bound (dynamics tests).
    //
    // The peak-to-peak is not monotonic in the shift here (`gearcm study dynamics`, same
    // settings: +14.0, +9.5, +0.7, +4.7, +8.2 % against x1 = 0 at zeta 0.07): its quasi-static part F (1/k_min - 1/k_max) even falls slightly
    // (single-pair stiffness +2.6 %, double +3.4 % from x1 0 to 0.5), and the ringing at each
    // change of the number of pairs adds a shift-dependent overshoot. So it is not asserted.
    let shifts = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5];
    let dampings = [0.07, 0.08, 0.09, 0.10];
    let mut grid = vec![vec![(0.0, 0.0); dampings.len()]; shifts.len()];
    for (i, &x) in shifts.iter().enumerate() {
        for (j, &z) in dampings.iter().enumerate() {
            grid[i][j] = dte_fluctuation(x, z);
        }
    }
    for j in 0..dampings.len() {
        for i in 1..shifts.len() {
            let (a, b) = (grid[i - 1][j], grid[i][j]);
            assert!(
                b.1 > a.1,
                "std at x1 {} zeta {}: {} !> {}",
                shifts[i],
                dampings[j],
                b.1,
                a.1
            );
        }
    }
    for (i, row) in grid.iter().enumerate() {
        for j in 1..dampings.len() {
            assert!(
                row[j].0 <= row[j - 1].0 * 1.005,
                "ppv x1 {} zeta {}",
                shifts[i],
                dampings[j]
            );
            assert!(
                row[j].1 <= row[j - 1].1 * 1.005,
                "std x1 {} zeta {}",
                shifts[i],
                dampings[j]
            );
        }
    }
}

/// The seed pair `spec` at 1500 rpm and the study's gear torque, bearing damping 1e3 N s/m,
/// mesh damping ratio 0.07, friction `mu`: its model, mesh table (128 positions per period)
/// and drive.
fn seed_pair_at_1500_rpm(
    spec: gearcm::geometry::PairSpec,
    mu: f64,
) -> (SpurPairModel, MeshTable, OperatingProfile) {
    let (pair, _) = PairGeometry::new(spec).unwrap();
    let mut params = SpurPairParams::seed_000(1e3, 0.07, mu);
    params.pitch_point_roll_m = pair.pitch_point_m;
    let load_n = GEAR_TORQUE_NM / pair.gear.base_radius_m;
    let table = MeshTable::new(&MeshModel::new(pair, Quadrature::default()), 128, load_n).unwrap();
    let drive = OperatingProfile::new(
        SpeedProfile::Constant { speed_rpm: 1500.0 },
        TorqueProfile::Constant {
            torque_nm: GEAR_TORQUE_NM,
        },
    )
    .unwrap();
    (SpurPairModel::new(params).unwrap(), table, drive)
}

/// Housing acceleration (noise-free) of the seed pair at 1500 rpm, 20 kHz, after 0.2 s of
/// start-up, over exactly 20 pinion revolutions (16,000 samples: f_p = 25 Hz falls on bin 20,
/// the mesh frequency 550 Hz on bin 440).
fn housing_signal(spec: gearcm::geometry::PairSpec) -> Vec<f64> {
    use gearcm::signal::{
        Block, ForceMix, SensorNoise, SignalGenerator, StructuralMode, Tachometer, TransferPath,
    };
    let fs = 20_000.0;
    let (model, table, drive) = seed_pair_at_1500_rpm(spec, 0.0);
    let sim = Simulator::new(model, table, drive, SimulatorConfig::new(fs)).unwrap();
    let mode = StructuralMode {
        frequency_hz: 3000.0,
        damping_ratio: 0.05,
        modal_mass_kg: 20.0,
    };
    let mut g = SignalGenerator::new(
        sim,
        ForceMix::pinion_bearing(0.3),
        TransferPath::new(&[mode], fs).unwrap(),
        SensorNoise::new(1e-12, 1).unwrap(),
        Tachometer::new(0.0),
        0.2,
    )
    .unwrap();
    let mut block = Block::default();
    g.next_block(&mut block, 4000);
    g.next_block(&mut block, 16_000);
    block.accel_m_per_s2.clone()
}

/// Amplitude spectrum by a plain FFT (rectangular window: every line sits on a bin).
fn amplitudes(x: &[f64]) -> Vec<f64> {
    let mut planner = realfft::RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(x.len());
    let mut input = x.to_vec();
    let mut out = fft.make_output_vec();
    fft.process(&mut input, &mut out).unwrap();
    out.iter()
        .map(|c| 2.0 * c.norm() / x.len() as f64)
        .collect()
}

#[test]
fn housing_spectrum_has_mesh_lines_and_a_pinion_crack_adds_shaft_sidebands() {
    // A healthy mesh repeats every mesh period: its discrete lines are mesh harmonics h x 550 Hz
    // (bins 440 h). A crack on one pinion tooth repeats once per pinion revolution: it adds
    // lines at 550 h +- k 25 Hz (bins 440 h +- 20 k), the sidebands of the cracked gear's
    // shaft frequency. Only the odd k = 1, 3 (25 and 75 Hz) are counted: the housing signal is
    // sampled from the simulation without an anti-alias filter, and mesh harmonics fold about
    // 20 kHz onto multiples of 40 bins (440 h mod 16,000 is one, as 40 divides 440 and 16,000;
    // harmonics 108 and 110 at 59.4 and 60.5 kHz land on 440 -+ 40), so the even sidebands of
    // a healthy pair carry aliases whose size depends on how the step resolves 60 kHz. No mesh
    // harmonic can land on an odd k. Tolerance: the healthy odd sidebands are leakage, 3e-7 to
    // 3e-6 of their mesh line, the cracked ones 1.4e-2 to 3.5e-2 (factor 10 asked).
    let healthy = amplitudes(&housing_signal(seed_000_pair()));
    let mut cracked_spec = seed_000_pair();
    cracked_spec.faults.push(gearcm::geometry::Fault {
        kind: gearcm::geometry::FaultKind::RootCrack {
            depth_m: 3e-3,
            angle_rad: 45f64.to_radians(),
        },
        member: gearcm::geometry::Member::Pinion,
        tooth: 0,
    });
    let cracked = amplitudes(&housing_signal(cracked_spec));
    // The largest line above 100 Hz of the healthy signal is a mesh harmonic.
    let top = (100..healthy.len())
        .max_by(|&a, &b| healthy[a].total_cmp(&healthy[b]))
        .unwrap();
    assert_eq!(top % 440, 0, "largest line at bin {top}");
    let sidebands = |a: &[f64], h: usize| -> f64 {
        [1, 3]
            .iter()
            .map(|k| a[440 * h - 20 * k] + a[440 * h + 20 * k])
            .sum()
    };
    for h in 1..=3 {
        let (s_h, s_c) = (
            sidebands(&healthy, h) / healthy[440 * h],
            sidebands(&cracked, h) / cracked[440 * h],
        );
        eprintln!("harmonic {h}: sideband ratio healthy {s_h:.2e}, cracked {s_c:.2e}");
        assert!(
            s_c > 10.0 * s_h,
            "harmonic {h}: sideband ratio healthy {s_h:.2e}, cracked {s_c:.2e}"
        );
    }
}

/// DTE and mesh force of the seed pair with a 3 mm crack on pinion tooth 0 (table period one
/// pinion revolution) at 1500 rpm, 20 kHz, friction `mu`, over 0.2 s; through the table itself
/// or through `MeshTable::at` behind a closure.
fn cracked_run(mu: f64, through_closure: bool) -> Vec<(f64, f64)> {
    use gearcm::dynamics::{ClosureMesh, MeshExcitation};
    let mut spec = seed_000_pair();
    spec.faults.push(gearcm::geometry::Fault {
        kind: gearcm::geometry::FaultKind::RootCrack {
            depth_m: 3e-3,
            angle_rad: 45f64.to_radians(),
        },
        member: gearcm::geometry::Member::Pinion,
        tooth: 0,
    });
    let (model, table, drive) = seed_pair_at_1500_rpm(spec, mu);
    // Point samples of the table, as `MeshTable::at` gives them (the default averages the table
    // over a step, which a closure cannot see).
    let mut config = SimulatorConfig::new(20_000.0);
    config.average_table_over_step = false;
    let samples = 4000;
    let collect = |step: &mut dyn FnMut() -> gearcm::dynamics::Sample| {
        (0..samples)
            .map(|_| {
                let s = step();
                (s.dte_m, s.mesh_force_n)
            })
            .collect::<Vec<_>>()
    };
    if through_closure {
        let (mean, max) = (table.mean_n_per_m(), table.max_n_per_m());
        let closure = ClosureMesh::new(move |theta| MeshExcitation::at(&table, theta), mean, max)
            .unwrap()
            .with_pinion_teeth(22);
        let mut sim = Simulator::new(model, closure, drive, config).unwrap();
        collect(&mut || sim.step())
    } else {
        let mut sim = Simulator::new(model, table, drive, config).unwrap();
        collect(&mut || sim.step())
    }
}

#[test]
fn the_simulators_copy_of_a_mesh_table_gives_what_the_table_gives() {
    // The simulator copies a MeshTable (friction terms worked out per row, the angle located
    // from the reference angle off the state's chain). The reference is the table's own
    // `MeshTable::at` behind a ClosureMesh, which the simulator can only call. The two locate
    // the angle with different roundings (a few 1e-16 rad), so the runs agree to rounding
    // (measured: 2e-13 of the DTE range, 7e-13 of the force range over 0.2 s): 1e-9
    // of the DTE and force ranges leaves six orders of margin above that, while a wrong row,
    // fraction or friction term moves them by far more (friction alone: the check below).
    let ours = cracked_run(0.05, false);
    let reference = cracked_run(0.05, true);
    let frictionless = cracked_run(0.0, false);
    let range = |v: &[(f64, f64)], pick: fn(&(f64, f64)) -> f64| {
        let (lo, hi) = v
            .iter()
            .map(pick)
            .fold((f64::MAX, f64::MIN), |(lo, hi), x| (lo.min(x), hi.max(x)));
        hi - lo
    };
    let largest_gap = |a: &[(f64, f64)], b: &[(f64, f64)], pick: fn(&(f64, f64)) -> f64| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (pick(x) - pick(y)).abs())
            .fold(0.0, f64::max)
    };
    for (name, pick) in [
        ("dte", (|s: &(f64, f64)| s.0) as fn(&(f64, f64)) -> f64),
        ("force", |s: &(f64, f64)| s.1),
    ] {
        let scale = range(&reference, pick);
        let gap = largest_gap(&ours, &reference, pick);
        assert!(gap <= 1e-9 * scale, "{name}: gap {gap:e}, range {scale:e}");
        // The comparison can fail: leaving out friction moves the run by more than 1e-4.
        let friction_gap = largest_gap(&frictionless, &reference, pick);
        assert!(
            friction_gap > 1e-4 * scale,
            "{name}: friction gap {friction_gap:e}"
        );
    }
}

/// DTE statistics of `datasets/scenarios/seed000-healthy.toml` at 50 kHz over 0.1..1 s with
/// `config` (as `gearcm simulate` builds the run).
fn seed_healthy_dte(config: SimulatorConfig) -> gearcm::dynamics::DteStatistics {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/datasets/scenarios/seed000-healthy.toml"
    );
    let scenario = gearcm::io::scenario::load_scenario(std::path::Path::new(path)).unwrap();
    let f = &scenario.file;
    let (pair, _) = PairGeometry::new(scenario.gear.spec.clone()).unwrap();
    let ratio = pair.gear.base_radius_m / pair.pinion.base_radius_m;
    let params = SpurPairParams::from_pair(
        &pair,
        f.dynamics.bearing_stiffness_n_per_m,
        f.dynamics.bearing_damping_n_s_per_m,
        f.dynamics.damping_ratio,
        f.dynamics.friction_coeff,
    );
    let drive = OperatingProfile::new(
        SpeedProfile::Constant {
            speed_rpm: f.operating.speed_rpm,
        },
        TorqueProfile::Constant {
            torque_nm: f.operating.torque_nm * ratio,
        },
    )
    .unwrap();
    let mesh = MeshModel::new(pair, Quadrature::default());
    let load_n = mesh.load_from_torque(f.operating.torque_nm);
    let table = MeshTable::new(&mesh, 200, load_n).unwrap();
    let mut sim =
        Simulator::new(SpurPairModel::new(params).unwrap(), table, drive, config).unwrap();
    let mut acc = DteAccumulator::new();
    for i in 0..50_000 {
        let s = sim.step();
        if i >= 5_000 {
            acc.push(s.dte_m);
        }
    }
    acc.statistics().unwrap()
}

#[test]
fn one_step_per_sample_on_the_averaged_table_is_within_half_a_percent_of_sixteen() {
    // The default at 50 kHz: one Fox-Goodwin step per sample on the table averaged over the
    // step. Reference: 16 sub-steps (the statistics of 16 and 32 agree to 2e-4 in
    // `gearcm simulate --substeps`). Measured: standard deviation -0.2 %, peak-to-peak
    // +0.3 %, RMS -0.02 %; the bound is the 0.5 % convergence criterion. The control:
    // the same step on the point-sampled table puts the standard deviation 0.6 % and the
    // peak-to-peak 1.5 % off, beyond it.
    let default = SimulatorConfig::new(50_000.0);
    assert_eq!(default.substeps_override, None);
    let coarse = seed_healthy_dte(default);
    let mut fine_config = default;
    fine_config.substeps_override = Some(16);
    let fine = seed_healthy_dte(fine_config);
    let mut point = default;
    point.average_table_over_step = false;
    let point = seed_healthy_dte(point);
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    for (name, c, f, p) in [
        ("rms", coarse.dte_rms_m, fine.dte_rms_m, point.dte_rms_m),
        ("std", coarse.dte_std_m, fine.dte_std_m, point.dte_std_m),
        ("ppv", coarse.dte_ppv_m, fine.dte_ppv_m, point.dte_ppv_m),
    ] {
        eprintln!(
            "{name}: averaged {:.2e}, point-sampled {:.2e} from 16 sub-steps",
            rel(c, f),
            rel(p, f)
        );
        assert!(rel(c, f) < 5e-3, "{name}: {c} vs {f} at 16 sub-steps");
    }
    assert!(rel(point.dte_ppv_m, fine.dte_ppv_m) > 5e-3);
}
