//! The feature row (`gearcm::features::FeatureRow`) and its hand-off to the baseline stage.
//!
//! Expected values come from the feature table itself: the rows are written as Parquet with
//! `io::feature_table::table_from_rows` and read back with `read_feature_table` (the path of
//! `gearcm baseline TABLE.parquet`), and the in-memory `FeatureSet::from_rows` must give the
//! same names and the same values bit for bit (NaN for NaN): both carry the same f64s, no
//! arithmetic lies between them, so the tolerance is zero.

use std::path::{Path, PathBuf};

use gearcm::baseline::FeatureSet;
use gearcm::features::{
    Extractor, ExtractorConfig, FEATURE_SCHEMA_VERSION, FeatureRow, Kinematics, RunState,
    SpeedSource,
};
use gearcm::io::feature_table::{read_feature_table, table_from_rows};

fn test_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("feature-row-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Rows of two channels, three windows each, of a 20 Hz pinion (20 teeth) mesh tone with a
/// shaft-order sideband; the second channel has a NaN sample so that counts differ.
pub(crate) fn sample_rows() -> Vec<FeatureRow> {
    let (fs, n, f_p) = (10_240.0, 4_096, 20.0);
    let kin = Kinematics::new(
        Some(20),
        Some(33),
        SpeedSource::Constant {
            pinion_shaft_hz: f_p,
        },
    )
    .unwrap();
    let mut rows = Vec::new();
    for (c, channel) in ["/vibration/a", "/vibration/b"].iter().enumerate() {
        let mut ex = Extractor::new(fs, n, ExtractorConfig::for_window(fs, n)).unwrap();
        let mut run = RunState::default();
        for w in 0..3 {
            let t0 = (w * n) as f64 / fs;
            let mut x: Vec<f64> = (0..n)
                .map(|i| {
                    let t = t0 + i as f64 / fs;
                    let a =
                        1.0 + 0.1 * (c as f64 + 1.0) * (2.0 * std::f64::consts::PI * f_p * t).sin();
                    a * (2.0 * std::f64::consts::PI * 20.0 * f_p * t).sin()
                })
                .collect();
            if c == 1 {
                x[17] = f64::NAN;
            }
            let features = ex.extract(&x, t0, &kin, &mut run).unwrap();
            rows.push(FeatureRow {
                file: "run.mcap".into(),
                channel: channel.to_string(),
                unit: "m/s^2".into(),
                window_start_s: t0,
                window_start_utc_us: Some(1_700_000_000_000_000 + (t0 * 1e6).round() as i64),
                load_nm: (c == 0).then_some(250.0),
                label: "healthy".into(),
                features,
            });
        }
    }
    rows
}

/// Same f64 or both NaN.
fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

fn assert_same_set(got: &FeatureSet, want: &FeatureSet) {
    assert_eq!(got.names, want.names);
    assert_eq!(got.records.len(), want.records.len());
    for (g, w) in got.records.iter().zip(&want.records) {
        assert_eq!(
            (&g.file, &g.channel, &g.unit, g.window_start_s.to_bits()),
            (&w.file, &w.channel, &w.unit, w.window_start_s.to_bits())
        );
        assert_eq!(g.shaft_hz.map(f64::to_bits), w.shaft_hz.map(f64::to_bits));
        assert_eq!(g.load_nm.map(f64::to_bits), w.load_nm.map(f64::to_bits));
        for ((name, a), b) in got.names.iter().zip(&g.values).zip(&w.values) {
            assert!(
                same(*a, *b),
                "{} {}: {a} in memory, {b} from the table",
                g.channel,
                name
            );
        }
    }
}

#[test]
fn in_memory_feature_set_equals_the_parquet_round_trip() {
    let rows = sample_rows();
    let path = test_dir("round-trip").join("features.parquet");
    table_from_rows(&rows).write(&path).unwrap();
    let from_table = read_feature_table(&path, FEATURE_SCHEMA_VERSION).unwrap();
    let in_memory = FeatureSet::from_rows(&rows);
    assert_same_set(&in_memory, &from_table);
}

#[test]
fn merging_sets_aligns_columns_by_name() {
    let rows = sample_rows();
    let mut set = FeatureSet::from_rows(&rows[..3]);
    let mut more = FeatureSet::from_rows(&rows[3..]);
    // Drop `rms` from the second set and add a column only it has.
    let rms = more.index("rms").unwrap();
    more.names.remove(rms);
    for r in &mut more.records {
        r.values.remove(rms);
    }
    let extra = more.ensure("only_in_more");
    for r in &mut more.records {
        r.values[extra] = 7.0;
    }
    set.merge(more);
    let whole = FeatureSet::from_rows(&rows);
    assert_eq!(set.records.len(), 6);
    let (rms_all, extra_all) = (
        set.index("rms").unwrap(),
        set.index("only_in_more").unwrap(),
    );
    for (i, r) in set.records.iter().enumerate() {
        let want_rms = if i < 3 {
            whole.value(&whole.records[i], "rms")
        } else {
            f64::NAN
        };
        assert!(same(r.values[rms_all], want_rms), "record {i} rms");
        assert!(same(
            r.values[extra_all],
            if i < 3 { f64::NAN } else { 7.0 }
        ));
    }
}
