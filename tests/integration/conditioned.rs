//! Baselines that follow the load (`BaselineOptions::condition_on_load`) and calibrated alert
//! levels, on hand-built feature sets with closed-form answers: a feature exactly linear in
//! load with Gaussian scatter, windows outside the covered range, a single operating point,
//! and the order statistic of the leave-one-file-out scores.

use gearcm::baseline::{Baseline, BaselineKind, BaselineOptions, FeatureRecord, FeatureSet};
use gearcm::flags::{CompareOptions, Finding, Level, compare};
use gearcm::pipeline::calibrate::calibrate;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// Intercept, slope and scatter of the synthetic feature: `rms = A + B load + N(0, SIGMA)`.
const A: f64 = 2.0;
const B: f64 = 0.05;
const SIGMA: f64 = 0.3;

fn record(file: &str, t: f64, load: f64, rms: f64) -> FeatureRecord {
    FeatureRecord {
        file: file.into(),
        channel: "a1".into(),
        unit: "g".into(),
        window_start_s: t,
        shaft_hz: Some(30.0),
        load_nm: None,
        load: Some(load),
        load_unit: "%".into(),
        values: vec![rms],
    }
}

/// Healthy windows: `per_file` windows in each of two files at every load of `loads`.
fn healthy(loads: &[f64], per_file: usize, seed: u64) -> FeatureSet {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let noise = Normal::new(0.0, SIGMA).unwrap();
    let mut set = FeatureSet {
        names: vec!["rms".into()],
        records: Vec::new(),
    };
    for (k, &l) in loads.iter().enumerate() {
        for f in 0..2 {
            for i in 0..per_file {
                let x = A + B * l + noise.sample(&mut rng);
                set.records
                    .push(record(&format!("h{k}-{f}"), i as f64, l, x));
            }
        }
    }
    set
}

fn options() -> CompareOptions {
    CompareOptions {
        monitored: vec!["rms".into()],
        ..CompareOptions::default()
    }
}

fn conditioned(set: &FeatureSet) -> Baseline {
    let options = BaselineOptions {
        condition_on_load: true,
        ..BaselineOptions::default()
    };
    Baseline::build(
        set,
        BaselineKind::DataDriven,
        options,
        None,
        vec!["h".into()],
    )
    .unwrap()
}

#[test]
fn a_feature_linear_in_load_gives_z_scores_of_unit_spread_between_the_healthy_loads() {
    let baseline = conditioned(&healthy(&[0.0, 25.0, 50.0, 75.0, 100.0], 1000, 1));
    let model = baseline.bins[0]
        .load_model
        .as_ref()
        .expect("five load nodes");
    assert_eq!(model.range, [0.0, 100.0]);
    assert_eq!(model.nodes, vec![0.0, 25.0, 50.0, 75.0, 100.0]);
    assert_eq!(baseline.conditioned_on, vec!["load".to_string()]);
    // Test windows at loads the baseline never saw, drawn from the same law with another seed,
    // one file per load so each window is judged on its own.
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let noise = Normal::new(0.0, SIGMA).unwrap();
    let mut test = FeatureSet {
        names: vec!["rms".into()],
        records: Vec::new(),
    };
    let n = 4000;
    for i in 0..n {
        let l = 100.0 * (i as f64 + 0.5) / n as f64;
        let x = A + B * l + noise.sample(&mut rng);
        test.records.push(record("test", i as f64, l, x));
    }
    let verdicts = compare(&test, &baseline, &options());
    let z: Vec<f64> = verdicts[0].channels[0]
        .windows
        .iter()
        .map(|w| w.deviations[0].z.unwrap())
        .collect();
    assert_eq!(z.len(), n);
    let mean = z.iter().sum::<f64>() / n as f64;
    let sd = (z.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
    // Closed form: the residuals about the line are N(0, SIGMA), so z = (x - c(L)) / sigma_hat
    // has unit spread. Tolerance: the scale is estimated from 10,000 healthy windows (relative
    // standard error of a MAD- or quantile-based sigma about 1.2 / sqrt(n) = 1.2 %, the larger
    // of the two taken on each side, +1 to 2 %) and the spread from 4,000 test windows
    // (1 / sqrt(2 n) = 1.1 %): 6 % is over three standard errors.
    assert!((sd - 1.0).abs() < 0.06, "sd(z) = {sd}");
    // The centre: the node medians carry SIGMA * 1.25 / sqrt(2000) = 0.008 of noise, 0.03 sd.
    assert!(mean.abs() < 0.1, "mean(z) = {mean}");
    // A pooled baseline of the same windows sees the load trend as scatter: its z spread is
    // that of the whole 0..100 % range, sqrt(SIGMA^2 + (B 100)^2 / 12) / sigma_pooled, far
    // from the conditioned one's.
    let pooled = Baseline::build(
        &healthy(&[0.0, 25.0, 50.0, 75.0, 100.0], 1000, 1),
        BaselineKind::DataDriven,
        BaselineOptions::default(),
        None,
        vec!["h".into()],
    )
    .unwrap();
    assert!(pooled.bins[0].load_model.is_none());
    let s = pooled.bins[0].features["rms"];
    assert!(s.sigma() > 4.0 * SIGMA, "pooled sigma {}", s.sigma());
}

#[test]
fn windows_outside_the_covered_load_range_are_outside_baseline_range_not_ok() {
    let baseline = conditioned(&healthy(&[20.0, 60.0], 50, 3));
    let mut test = FeatureSet {
        names: vec!["rms".into()],
        records: Vec::new(),
    };
    // At 90 % with a perfectly healthy value of the law: still not judged.
    for i in 0..6 {
        test.records
            .push(record("far", i as f64, 90.0, A + B * 90.0));
    }
    // Inside, at 40 %: the law's own value is ok.
    for i in 0..6 {
        test.records
            .push(record("near", i as f64, 40.0, A + B * 40.0));
    }
    let v = compare(&test, &baseline, &options());
    let far = v.iter().find(|l| l.file == "far").unwrap();
    assert_eq!(far.status, Level::Alert);
    assert!(!far.analysed);
    assert_eq!(far.diagnosis.finding, Finding::OutsideBaselineRange);
    assert_eq!(far.channels[0].outside_range, 6);
    assert!(
        far.diagnosis
            .text
            .contains("load 90 % is outside the baseline's range 20 % to 60 %"),
        "{}",
        far.diagnosis.text
    );
    let near = v.iter().find(|l| l.file == "near").unwrap();
    assert_eq!(near.status, Level::Ok, "{}", near.diagnosis.text);
    assert!(near.analysed);
    // A window without a load, against a baseline that follows the load, is not judged either.
    let mut bare = test.clone();
    bare.records.truncate(6);
    for r in &mut bare.records {
        r.load = None;
    }
    let v = compare(&bare, &baseline, &options());
    assert_eq!(v[0].diagnosis.finding, Finding::OutsideBaselineRange);
}

#[test]
fn a_single_operating_point_gives_the_verdicts_of_the_pooled_baseline() {
    let set = healthy(&[50.0], 30, 4);
    let c = conditioned(&set);
    let p = Baseline::build(
        &set,
        BaselineKind::DataDriven,
        BaselineOptions::default(),
        None,
        vec!["h".into()],
    )
    .unwrap();
    assert!(c.bins[0].load_model.is_none());
    assert_eq!(c.bins, p.bins);
    let mut test = healthy(&[50.0], 10, 5);
    for (i, r) in test.records.iter_mut().enumerate() {
        if i % 3 == 0 {
            r.values[0] += 5.0 * SIGMA;
        }
    }
    assert_eq!(
        compare(&test, &c, &options()),
        compare(&test, &p, &options())
    );
}

/// `files` healthy files of `per_file` windows at 50 %, each with its own offset (a
/// between-file effect) so the leave-one-out scores are distinct.
fn fleet(files: usize, per_file: usize, seed: u64) -> FeatureSet {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let noise = Normal::new(0.0, SIGMA).unwrap();
    let mut set = FeatureSet {
        names: vec!["rms".into()],
        records: Vec::new(),
    };
    for f in 0..files {
        let offset = 0.5 * noise.sample(&mut rng);
        for i in 0..per_file {
            let x = A + offset + noise.sample(&mut rng);
            set.records
                .push(record(&format!("h{f:02}"), i as f64, 50.0, x));
        }
    }
    set
}

#[test]
fn the_calibrated_alert_level_is_the_order_statistic_of_the_leave_one_out_scores() {
    let set = fleet(20, 12, 6);
    let cal = calibrate(&set, BaselineOptions::default(), 0.1, &options()).unwrap();
    let levels = cal.levels("a1").unwrap();
    assert_eq!(levels.scores.len(), 20);
    let mut scores: Vec<f64> = levels.scores.iter().map(|s| s.score.unwrap()).collect();
    // One of them recomputed by hand: file h07 against a baseline of the 19 others.
    let rest = FeatureSet {
        names: set.names.clone(),
        records: set
            .records
            .iter()
            .filter(|r| r.file != "h07")
            .cloned()
            .collect(),
    };
    let held = FeatureSet {
        names: set.names.clone(),
        records: set
            .records
            .iter()
            .filter(|r| r.file == "h07")
            .cloned()
            .collect(),
    };
    let b = Baseline::build(
        &rest,
        BaselineKind::DataDriven,
        BaselineOptions::default(),
        None,
        vec![],
    )
    .unwrap();
    let by_hand = compare(&held, &b, &options())[0].channels[0].score;
    let recorded = levels
        .scores
        .iter()
        .find(|s| s.file == "h07")
        .unwrap()
        .score;
    assert_eq!(recorded, Some(by_hand));
    // N = 20, R = 0.1: floor(R N) = 2 files may alarm, so the level is just above the third
    // largest score, and exactly the two largest reach it.
    scores.sort_by(|a, b| b.total_cmp(a));
    assert!(scores[2] < scores[1], "distinct scores");
    assert_eq!(levels.alert, scores[2].next_up());
    assert_eq!(levels.danger, 2.0 * levels.alert);
    assert_eq!(levels.healthy_alerts, 2);
    // R = 0: no healthy file reaches the level.
    let none = calibrate(&set, BaselineOptions::default(), 0.0, &options()).unwrap();
    assert_eq!(none.levels("a1").unwrap().alert, scores[0].next_up());
    assert_eq!(none.levels("a1").unwrap().healthy_alerts, 0);
    assert!(
        calibrate(
            &fleet(1, 12, 6),
            BaselineOptions::default(),
            0.1,
            &options()
        )
        .is_err()
    );
}

#[test]
fn compare_uses_the_calibrated_levels_unless_told_not_to() {
    let set = fleet(6, 12, 7);
    let mut b = Baseline::build(
        &set,
        BaselineKind::DataDriven,
        BaselineOptions::default(),
        None,
        vec![],
    )
    .unwrap();
    let mut test = fleet(1, 10, 8);
    for r in &mut test.records {
        r.values[0] += 20.0 * SIGMA;
    }
    let fixed = compare(&test, &b, &options())[0].clone();
    assert!(fixed.status >= Level::Alert, "score {}", fixed.score);
    // A calibrated alert level above the score: ok; twice it is the danger level.
    let mut cal = calibrate(&set, BaselineOptions::default(), 0.1, &options()).unwrap();
    cal.channels[0].alert = fixed.score + 1.0;
    cal.channels[0].danger = 2.0 * (fixed.score + 1.0);
    b.calibration = Some(cal);
    assert_eq!(compare(&test, &b, &options())[0].status, Level::Ok);
    let told = CompareOptions {
        use_calibration: false,
        ..options()
    };
    assert_eq!(compare(&test, &b, &told)[0].status, fixed.status);
}
