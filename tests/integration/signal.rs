//! Synthetic signatures: transfer path, noise, tachometer, streaming and mesh lines.

use std::f64::consts::TAU;

use gearcm::dynamics::{
    Drive, RectangularMesh, Simulator, SimulatorConfig, SpurPairModel, SpurPairParams,
};
use gearcm::signal::{
    Block, ForceMix, OperatingProfile, SensorNoise, SignalError, SignalGenerator, SpeedProfile,
    StructuralMode, Tachometer, TorqueProfile, TransferPath,
};
use realfft::RealFftPlanner;

const FS: f64 = 50_000.0;

/// Amplitude of the component at `f_hz` by projection on sin and cos over whole periods.
fn amplitude_at(x: &[f64], f_hz: f64) -> f64 {
    let (mut s, mut c) = (0.0, 0.0);
    for (i, v) in x.iter().enumerate() {
        let phase = TAU * f_hz * i as f64 / FS;
        s += v * phase.sin();
        c += v * phase.cos();
    }
    2.0 * (s * s + c * c).sqrt() / x.len() as f64
}

/// Steady amplitude of the path's response to a 1 N sine at `f_hz` (fs / f_hz whole samples).
fn path_gain(path: &mut TransferPath, f_hz: f64) -> f64 {
    let n_settle = 20_000;
    let n = 10_000;
    let mut y = Vec::with_capacity(n);
    for i in 0..n_settle + n {
        let out = path.process((TAU * f_hz * i as f64 / FS).sin());
        if i >= n_settle {
            y.push(out);
        }
    }
    amplitude_at(&y, f_hz)
}

#[test]
fn transfer_path_matches_its_analogue_accelerance() {
    let mode = StructuralMode {
        frequency_hz: 2500.0,
        damping_ratio: 0.05,
        modal_mass_kg: 20.0,
    };
    let mut path = TransferPath::new(&[mode], FS).unwrap();
    // At resonance the pre-warped bilinear filter equals the analogue peak 1/(2 zeta m)
    // = 0.5 m/s^2 per N exactly; the decay time 1/(zeta w) = 1.3 ms is far below the 0.4 s
    // settling, so only rounding remains (1e-9).
    let peak = path_gain(&mut path, 2500.0);
    assert!((peak - 0.5).abs() < 1e-9 * 0.5, "{peak}");
    // Away from resonance the bilinear transform maps digital frequency Omega = 2 pi f / fs to
    // the analogue K tan(Omega/2), K = w_j / tan(w_j / (2 fs)); the analogue accelerance
    // |w^2 / (m (w_j^2 - w^2 + 2 j zeta w_j w))| at that frequency is the closed form.
    let wj = TAU * 2500.0;
    let k = wj / (wj / (2.0 * FS)).tan();
    for f in [500.0, 1250.0, 5000.0, 12_500.0] {
        path.reset();
        let w = k * (TAU * f / FS / 2.0).tan();
        let expected =
            w * w / (20.0 * ((wj * wj - w * w).powi(2) + (2.0 * 0.05 * wj * w).powi(2)).sqrt());
        let got = path_gain(&mut path, f);
        assert!(
            (got - expected).abs() < 1e-9 * expected,
            "{f} Hz: {got} vs {expected}"
        );
    }
    assert!(matches!(
        TransferPath::new(&[], FS),
        Err(SignalError::NoModes)
    ));
}

#[test]
fn sensor_noise_has_its_rms_and_is_reproducible() {
    let n = 200_000;
    let mut noise = SensorNoise::new(0.3, 42).unwrap();
    let x: Vec<f64> = (0..n).map(|_| noise.sample()).collect();
    let rms = (x.iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
    // Standard error of the RMS of N Gaussian samples: sigma / sqrt(2N) = 0.16 % here; 4 of
    // them is 0.63 %.
    assert!(
        (rms - 0.3).abs() < 4.0 * 0.3 / (2.0 * n as f64).sqrt(),
        "{rms}"
    );
    let mean = x.iter().sum::<f64>() / n as f64;
    assert!(mean.abs() < 4.0 * 0.3 / (n as f64).sqrt(), "{mean}");
    let mut again = SensorNoise::new(0.3, 42).unwrap();
    assert!(x.iter().take(100).all(|v| *v == again.sample()));
    let mut other = SensorNoise::new(0.3, 43).unwrap();
    assert!(x.iter().take(100).any(|v| *v != other.sample()));
}

#[test]
fn tachometer_pulses_at_revolution_times() {
    // Constant speed 1500 rpm = 25 rev/s, phase 1 rad: pulses at (2 pi n + 1) / (50 pi).
    // Linear interpolation of a linear angle is exact (rounding, 1e-12 s).
    let omega = 50.0 * std::f64::consts::PI;
    let mut tacho = Tachometer::new(1.0);
    let mut pulses = Vec::new();
    for i in 0..50_000 {
        let t = i as f64 / FS;
        tacho.push(t, omega * t, &mut pulses);
    }
    assert_eq!(pulses.len(), 25);
    for (n, p) in pulses.iter().enumerate() {
        let exact = (TAU * n as f64 + 1.0) / omega;
        assert!((p - exact).abs() < 1e-12, "{p} vs {exact}");
    }
    // Ramp from 600 to 3000 rpm over 1 s: theta = w0 t + a t^2 / 2, pulse n at
    // t = (-w0 + sqrt(w0^2 + 2 a 2 pi n)) / a. Interpolation error bound a dt^2 / (8 w0).
    let profile = OperatingProfile::new(
        SpeedProfile::Ramp {
            start_rpm: 600.0,
            end_rpm: 3000.0,
            duration_s: 1.0,
        },
        TorqueProfile::Constant { torque_nm: 0.0 },
    )
    .unwrap();
    let (w0, a) = (20.0 * std::f64::consts::PI, 80.0 * std::f64::consts::PI);
    let mut tacho = Tachometer::new(0.0);
    let mut pulses = Vec::new();
    for i in 0..50_000 {
        let t = i as f64 / FS;
        tacho.push(t, profile.at(t).pinion_angle_rad, &mut pulses);
    }
    // Revolutions in 1 s: (w0 + a/2) / 2 pi = 30.
    assert_eq!(pulses.len(), 29);
    let bound = a / (FS * FS * 8.0 * w0) + 1e-12;
    for (i, p) in pulses.iter().enumerate() {
        let n = (i + 1) as f64;
        let exact = (-w0 + (w0 * w0 + 2.0 * a * TAU * n).sqrt()) / a;
        assert!((p - exact).abs() < bound, "{p} vs {exact}");
    }
}

#[test]
fn ramp_profile_follows_its_closed_form() {
    let profile = OperatingProfile::new(
        SpeedProfile::Ramp {
            start_rpm: 600.0,
            end_rpm: 3000.0,
            duration_s: 2.0,
        },
        TorqueProfile::Fluctuating {
            mean_nm: 500.0,
            amplitude_nm: 100.0,
            frequency_hz: 2.0,
        },
    )
    .unwrap();
    // 600 rpm = 20 pi rad/s, 3000 rpm = 100 pi rad/s, alpha = 40 pi rad/s^2.
    let s = profile.at(1.0);
    let pi = std::f64::consts::PI;
    assert!((s.pinion_speed_rad_per_s - 60.0 * pi).abs() < 1e-9);
    assert!((s.pinion_angle_rad - (20.0 * pi + 20.0 * pi)).abs() < 1e-9);
    // After the ramp: angle at 2 s = (20 pi + 100 pi) / 2 x 2 = 120 pi, then 100 pi rad/s.
    let s = profile.at(3.0);
    assert!((s.pinion_angle_rad - 220.0 * pi).abs() < 1e-9);
    assert_eq!(s.pinion_accel_rad_per_s2, 0.0);
    // T = 500 + 100 sin(2 pi 2 t) at t = 1/8 s: 600 N m.
    assert!((profile.at(0.125).load_torque_nm - 600.0).abs() < 1e-9);
    assert!(
        OperatingProfile::new(
            SpeedProfile::Constant { speed_rpm: -5.0 },
            TorqueProfile::Constant { torque_nm: 1.0 }
        )
        .unwrap_err()
        .to_string()
        .contains("-5")
    );
}

fn generator(seed: u64) -> SignalGenerator<RectangularMesh, OperatingProfile> {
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
    let sim = Simulator::new(
        SpurPairModel::new(params).unwrap(),
        mesh,
        drive,
        SimulatorConfig::new(FS),
    )
    .unwrap();
    let path = TransferPath::new(
        &[StructuralMode {
            frequency_hz: 3000.0,
            damping_ratio: 0.05,
            modal_mass_kg: 20.0,
        }],
        FS,
    )
    .unwrap();
    SignalGenerator::new(
        sim,
        ForceMix::pinion_bearing(0.3),
        path,
        SensorNoise::new(0.05, seed).unwrap(),
        Tachometer::new(0.0),
        0.1,
    )
    .unwrap()
}

#[test]
fn housing_spectrum_peaks_at_mesh_harmonics() {
    // Mesh frequency z f = 22 x 25 Hz = 550 Hz. The rectangular stiffness is periodic in the
    // mesh period, so every discrete line of the housing signal is a mesh harmonic; the five
    // largest must sit on h x 550 Hz within one bin.
    let mut g = generator(1);
    let mut block = Block::default();
    g.next_block(&mut block, 5000); // start-up transient, 0.1 s
    let n = 1 << 16;
    g.next_block(&mut block, n);
    let x = &block.accel_m_per_s2;
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(n);
    let mut input: Vec<f64> = x
        .iter()
        .enumerate()
        .map(|(i, v)| v * (0.5 - 0.5 * (TAU * i as f64 / n as f64).cos()))
        .collect();
    let mut out = fft.make_output_vec();
    fft.process(&mut input, &mut out).unwrap();
    let mag: Vec<f64> = out.iter().map(|c| c.norm()).collect();
    let bin_hz = FS / n as f64;
    let mut peaks: Vec<(usize, f64)> = (2..mag.len() - 1)
        .filter(|&i| mag[i] > mag[i - 1] && mag[i] >= mag[i + 1])
        .map(|i| (i, mag[i]))
        .collect();
    peaks.sort_by(|a, b| b.1.total_cmp(&a.1));
    for (i, _) in peaks.iter().take(5) {
        let f = *i as f64 * bin_hz;
        let harmonic = (f / 550.0).round();
        assert!(harmonic >= 1.0, "peak at {f} Hz");
        assert!(
            (f - harmonic * 550.0).abs() <= bin_hz,
            "peak at {f} Hz is not a mesh harmonic"
        );
    }
    // One tachometer pulse per revolution: 25 rev/s over 1.31 s.
    let expected = (n as f64 / FS * 25.0).floor() as usize;
    assert!(block.tacho_pulse_times_s.len().abs_diff(expected) <= 1);
}

#[test]
fn blocks_do_not_change_the_signal_and_memory_stays_bounded() {
    // Same seed, blocks of 1000 vs 4000 samples: identical channels (the block size is not
    // part of the physics), and buffers do not grow past the block length.
    let mut a = generator(9);
    let mut b = generator(9);
    let mut block_a = Block::default();
    let mut block_b = Block::default();
    let mut xa = Vec::new();
    let mut xb = Vec::new();
    for _ in 0..8 {
        a.next_block(&mut block_a, 1000);
        xa.extend_from_slice(&block_a.accel_m_per_s2);
    }
    for _ in 0..2 {
        b.next_block(&mut block_b, 4000);
        xb.extend_from_slice(&block_b.accel_m_per_s2);
    }
    assert_eq!(xa, xb);
    let capacity = block_a.dte_m.capacity();
    for _ in 0..50 {
        a.next_block(&mut block_a, 1000);
    }
    assert_eq!(block_a.dte_m.capacity(), capacity);
    assert_eq!(block_a.first_sample_index, 57_000);
}

#[test]
fn stage_by_stage_blocks_equal_the_per_sample_order_bit_for_bit() {
    // A block of one sample runs every stage once per sample, in the order of the signal
    // chain: the per-sample reference. Blocks of 4096 run each stage over the whole block. All
    // channels, the tachometer pulses (three revolutions, with a transient of 0.1 s ending
    // inside the first block) and the DTE statistics must agree bit for bit.
    let n = 9000;
    let mut one = generator(4);
    let mut many = generator(4);
    let mut block = Block::default();
    let mut reference = Block::default();
    for _ in 0..n {
        one.next_block(&mut block, 1);
        reference
            .accel_m_per_s2
            .extend_from_slice(&block.accel_m_per_s2);
        reference.dte_m.extend_from_slice(&block.dte_m);
        reference
            .mesh_force_n
            .extend_from_slice(&block.mesh_force_n);
        reference
            .pinion_angle_rad
            .extend_from_slice(&block.pinion_angle_rad);
        reference
            .tacho_pulse_times_s
            .extend_from_slice(&block.tacho_pulse_times_s);
    }
    let mut blocked = Block::default();
    let mut left = n;
    while left > 0 {
        let len = left.min(4096);
        many.next_block(&mut block, len);
        blocked
            .accel_m_per_s2
            .extend_from_slice(&block.accel_m_per_s2);
        blocked.dte_m.extend_from_slice(&block.dte_m);
        blocked.mesh_force_n.extend_from_slice(&block.mesh_force_n);
        blocked
            .pinion_angle_rad
            .extend_from_slice(&block.pinion_angle_rad);
        blocked
            .tacho_pulse_times_s
            .extend_from_slice(&block.tacho_pulse_times_s);
        left -= len;
    }
    let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(
        bits(&blocked.accel_m_per_s2),
        bits(&reference.accel_m_per_s2)
    );
    assert_eq!(bits(&blocked.dte_m), bits(&reference.dte_m));
    assert_eq!(bits(&blocked.mesh_force_n), bits(&reference.mesh_force_n));
    assert_eq!(
        bits(&blocked.pinion_angle_rad),
        bits(&reference.pinion_angle_rad)
    );
    // 9000 samples at 50 kHz and 25 rev/s: 4 marks after the first angle.
    assert_eq!(reference.tacho_pulse_times_s.len(), 4);
    assert_eq!(
        bits(&blocked.tacho_pulse_times_s),
        bits(&reference.tacho_pulse_times_s)
    );
    let (a, b) = (
        one.dte_statistics().unwrap(),
        many.dte_statistics().unwrap(),
    );
    // 0.1 s of transient: sample i (1-based) is at i T with T = 1 / fs, and counts from 0.1 s
    // on (about 4000 of the 9000 samples).
    let settled = (1..=n).filter(|&i| i as f64 * (1.0 / FS) >= 0.1).count();
    assert!(settled.abs_diff(4000) <= 1);
    assert_eq!(a.samples, settled as u64);
    assert_eq!(format!("{a:?}"), format!("{b:?}"));
}

#[test]
fn block_filtering_equals_sample_filtering_for_several_modes() {
    // Three modes, a force with signed zeros, steps and a chirp: `process_block` must give the
    // bits of `process` sample by sample (the sum over sections in the same order).
    let modes = [
        StructuralMode {
            frequency_hz: 1800.0,
            damping_ratio: 0.03,
            modal_mass_kg: 12.0,
        },
        StructuralMode {
            frequency_hz: 4200.0,
            damping_ratio: 0.08,
            modal_mass_kg: 30.0,
        },
        StructuralMode {
            frequency_hz: 9100.0,
            damping_ratio: 0.02,
            modal_mass_kg: 55.0,
        },
    ];
    let force: Vec<f64> = (0..5000)
        .map(|i| match i {
            0 => -0.0,
            1 => 0.0,
            2..=99 => 250.0,
            _ => 400.0 * (TAU * (100.0 + 0.7 * i as f64) * i as f64 / FS).sin(),
        })
        .collect();
    let mut per_sample = TransferPath::new(&modes, FS).unwrap();
    let expected: Vec<u64> = force
        .iter()
        .map(|&f| per_sample.process(f).to_bits())
        .collect();
    let mut blocked = TransferPath::new(&modes, FS).unwrap();
    let mut got = Vec::new();
    let mut out = Vec::new();
    for chunk in force.chunks(1536) {
        blocked.process_block(chunk, &mut out);
        got.extend(out.iter().map(|v| v.to_bits()));
    }
    assert_eq!(got, expected);
}
