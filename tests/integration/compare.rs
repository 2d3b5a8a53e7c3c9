//! Baselines per operating bin, NA4*/FM4* against healthy variances, and the comparison:
//! closed forms on hand-built feature sets.

use gearcm::baseline::{
    Baseline, BaselineKind, BaselineOptions, FeatureRecord, FeatureSet, ShaftVariances,
    apply_star_metrics, speed_bin,
};
use gearcm::flags::{CompareOptions, Finding, Level, compare};

fn record(file: &str, channel: &str, t: f64, shaft_hz: f64, values: Vec<f64>) -> FeatureRecord {
    FeatureRecord {
        file: file.into(),
        channel: channel.into(),
        unit: "m/s^2".into(),
        window_start_s: t,
        shaft_hz: Some(shaft_hz),
        load_nm: None,
        load: None,
        load_unit: String::new(),
        values,
    }
}

#[test]
fn bins_are_per_channel_and_speed_with_their_own_statistics() {
    // Speed bins of 10 %: round(ln f / ln 1.1); ln 25 / ln 1.1 = 33.77 -> 34, ln 30 / ln 1.1 =
    // 35.69 -> 36, ln 25.5 / ln 1.1 = 33.98 -> 34 (same bin as 25 Hz).
    assert_eq!(speed_bin(25.0, 0.1), Some(34));
    assert_eq!(speed_bin(30.0, 0.1), Some(36));
    assert_eq!(speed_bin(25.5, 0.1), Some(34));
    let mut set = FeatureSet {
        names: vec!["rms".into(), "fm4".into()],
        records: Vec::new(),
    };
    // Channel a at 25 Hz: rms 1..=11 (median 6, MAD 3); at 30 Hz: rms 100 x 12.
    for i in 0..11 {
        set.records
            .push(record("f1", "a", i as f64, 25.0, vec![1.0 + i as f64, 3.0]));
    }
    for i in 0..12 {
        set.records
            .push(record("f2", "a", i as f64, 30.0, vec![100.0, f64::NAN]));
    }
    // Channel b: only 3 windows (fewer than the 10 a trusted bin needs).
    for i in 0..3 {
        set.records
            .push(record("f1", "b", i as f64, 25.0, vec![5.0, 3.0]));
    }
    let b = Baseline::build(
        &set,
        BaselineKind::DataDriven,
        BaselineOptions::default(),
        None,
        vec![],
    )
    .unwrap();
    assert_eq!(b.bins.len(), 3);
    let a25 = b.bin_for("a", Some(25.3), None).unwrap();
    assert_eq!(a25.windows, 11);
    assert_eq!(a25.features["rms"].median, 6.0);
    assert_eq!(a25.features["rms"].mad, 3.0);
    let a30 = b.bin_for("a", Some(30.0), None).unwrap();
    assert_eq!(a30.features["rms"].median, 100.0);
    assert!(
        !a30.features.contains_key("fm4"),
        "a feature with no finite value has no statistics"
    );
    // 27.5 Hz is bin 35, absent; nearest median is 25 or 30 Hz, ln(30/27.5) = 0.087 < ln 1.1
    // = 0.095: the 30 Hz bin is used. 40 Hz is beyond one bin width of both: none.
    assert_eq!(
        b.bin_for("a", Some(27.5), None).unwrap().shaft_hz_median,
        Some(30.0)
    );
    assert!(b.bin_for("a", Some(40.0), None).is_none());
    assert!(b.bin_for("c", Some(25.0), None).is_none());
    assert_eq!(b.warnings.len(), 1, "{:?}", b.warnings);
    assert!(b.warnings[0].contains("channel `b`") && b.warnings[0].contains("3 windows"));
}

#[test]
fn star_metrics_use_the_healthy_variances() {
    // One run, two windows. Window residual variances 2 and 4, NA4 as the extractor writes it
    // (m4 / running-mean-variance^2): window 1 m4 = 12 -> NA4 = 12 / 2^2 = 3; window 2 m4 = 45
    // -> mean variance 3, NA4 = 45 / 9 = 5. With a healthy residual variance of 1.5 the NA4*
    // are 12 / 2.25 = 5.333 and 45 / 2.25 = 20. FM4 = 4 with difference variance 3 against a
    // healthy 2: FM4* = m4 / 2^2 = 4 * 3^2 / 2^2 = 9.
    let names = ["na4", "residual_variance", "fm4", "difference_variance"];
    let mut set = FeatureSet {
        names: names.iter().map(|s| s.to_string()).collect(),
        records: vec![
            record("f", "a", 0.0, 25.0, vec![3.0, 2.0, 4.0, 3.0]),
            record("f", "a", 1.0, 25.0, vec![5.0, 4.0, 4.0, 3.0]),
        ],
    };
    let h = ShaftVariances {
        pinion_residual: Some(1.5),
        pinion_difference: Some(2.0),
        gear_residual: None,
        gear_difference: None,
    };
    apply_star_metrics(&mut set, &[h, h]);
    let na4s: Vec<f64> = set
        .records
        .iter()
        .map(|r| set.value(r, "na4_star"))
        .collect();
    assert!((na4s[0] - 12.0 / 2.25).abs() < 1e-12 && (na4s[1] - 20.0).abs() < 1e-12);
    assert!((set.value(&set.records[0], "fm4_star") - 9.0).abs() < 1e-12);
    assert!(set.value(&set.records[0], "na4_star_gear").is_nan());
}

/// `fm4`, `rms` and the kinematics columns of a 22/133 pair, from which the baseline records its
/// tooth counts (`f_mesh = 22 f_pinion = 133 f_gear`): the diagnosis names a gear only when the
/// features have tooth counts.
fn fm4_rms_names() -> Vec<String> {
    [
        "fm4",
        "rms",
        "mesh_frequency_hz",
        "shaft_frequency_hz",
        "gear_shaft_frequency_hz",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect()
}

/// A window of [`fm4_rms_names`] at pinion speed `shaft_hz`.
fn fm4_rms(file: &str, channel: &str, t: f64, shaft_hz: f64, fm4: f64, rms: f64) -> FeatureRecord {
    let kinematics = [22.0 * shaft_hz, shaft_hz, 22.0 * shaft_hz / 133.0];
    let mut values = vec![fm4, rms];
    values.extend(kinematics);
    record(file, channel, t, shaft_hz, values)
}

fn healthy_set(windows: usize) -> FeatureSet {
    // fm4 alternating 3.0 / 3.2 (median 3.1, MAD 0.1, sigma 0.148), rms 1.
    let mut set = FeatureSet {
        names: fm4_rms_names(),
        records: Vec::new(),
    };
    for i in 0..windows {
        let fm4 = if i % 2 == 0 { 3.0 } else { 3.2 };
        set.records
            .push(fm4_rms("h", "a", i as f64, 25.0, fm4, 1.0));
    }
    set
}

#[test]
fn a_persistent_deviation_is_flagged_and_a_lone_spike_is_not() {
    let b = Baseline::build(
        &healthy_set(40),
        BaselineKind::DataDriven,
        BaselineOptions::default(),
        None,
        vec![],
    )
    .unwrap();
    let o = CompareOptions::default();
    // Scale of fm4: max(1.4826 x 0.1, (q95 - median)/1.645 = 0.1/1.645, 1 % of 3.1) = 0.148.
    // fm4 = 3.1 + 20 x 0.14826 = 6.065 gives z = 20 (danger).
    let mut test = FeatureSet {
        names: fm4_rms_names(),
        records: Vec::new(),
    };
    for i in 0..5 {
        test.records
            .push(fm4_rms("crack", "a", i as f64, 25.0, 6.065_2, 1.0));
    }
    // One spike in five windows: window score 20 once, 0 elsewhere -> persistent score 0.
    for i in 0..5 {
        let v = if i == 2 { 6.065_2 } else { 3.1 };
        test.records
            .push(fm4_rms("spike", "a", i as f64, 25.0, v, 1.0));
    }
    let v = compare(&test, &b, &o);
    assert_eq!(v.len(), 2);
    assert_eq!(v[0].status, Level::Danger);
    assert!((v[0].score - 20.0).abs() < 0.01, "{}", v[0].score);
    assert_eq!(v[0].diagnosis.finding, Finding::CrackOrSpall);
    assert_eq!(v[0].diagnosis.gear, Some("pinion"));
    assert_eq!(v[1].status, Level::Ok);
    assert_eq!(v[1].score, 0.0);
}

#[test]
fn a_log_that_cannot_be_judged_is_never_ok() {
    let b = Baseline::build(
        &healthy_set(40),
        BaselineKind::DataDriven,
        BaselineOptions::default(),
        None,
        vec![],
    )
    .unwrap();
    let o = CompareOptions::default();
    let mut test = FeatureSet {
        names: fm4_rms_names(),
        records: Vec::new(),
    };
    // 60 Hz: no bin within one width of 25 Hz; "b": a channel the baseline does not have;
    // all-NaN features at the baseline's speed.
    test.records.push(fm4_rms("fast", "a", 0.0, 60.0, 3.1, 1.0));
    test.records
        .push(fm4_rms("other", "b", 0.0, 25.0, 3.1, 1.0));
    test.records
        .push(fm4_rms("nan", "a", 0.0, 25.0, f64::NAN, f64::NAN));
    for v in compare(&test, &b, &o) {
        assert!(!v.analysed, "{}", v.file);
        assert_eq!(v.status, Level::Alert, "{}", v.file);
        assert_eq!(v.diagnosis.finding, Finding::Unanalysed);
        assert!(
            v.diagnosis.text.starts_with("Not analysed"),
            "{}",
            v.diagnosis.text
        );
    }
}

#[test]
fn event_spread_measures_the_reach_into_the_next_pitch() {
    use gearcm::features::event_spread;
    // L = 220 points, z = 22: pitch P = 10 points; the smoothing window round(P/8) = 1 point
    // leaves d^2 as it is. Three unit samples at 100..=102 (energy 3, centre at the first
    // maximum, 100; window 0 spans 95..=104) and one sample of 1 at 110 (window 1, 105..=114):
    // the other 20 windows are empty, so the median background is 0 and the spread 1/3.
    let mut d = vec![0.0; 220];
    d[100] = 1.0;
    d[101] = 1.0;
    d[102] = 1.0;
    d[110] = 1.0;
    assert!((event_spread(&d, 22).unwrap() - 1.0 / 3.0).abs() < 1e-12);
    // The same reach before the event (window -1, 85..=94).
    d[110] = 0.0;
    d[90] = 0.5;
    assert!((event_spread(&d, 22).unwrap() - 0.25 / 3.0).abs() < 1e-12);
    // One event within one pitch: 0. No energy: None.
    d[90] = 0.0;
    assert_eq!(event_spread(&d, 22), Some(0.0));
    assert_eq!(event_spread(&[0.0; 220], 22), None);
    // A uniform background b per window is removed: adding 0.1 to every sample adds the same
    // energy to each window except where the events sit; here every sample of a quiet window
    // has energy 0.01 (window energy 0.1), window 0 holds 3 x 1.21 + 7 x 0.01 = 3.7.
    let mut e = vec![0.1; 220];
    e[100..=102].fill(1.1);
    let got = event_spread(&e, 22).unwrap();
    assert!(got.abs() < 1e-12, "{got}");
}
