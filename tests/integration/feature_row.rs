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
    SpeedSource, WindowFeatures,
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
                load: (c == 0).then_some(250.0),
                load_unit: if c == 0 { "N m".into() } else { String::new() },
                speed_rpm: Some(1500.0),
                asset_id: "gearbox-7".into(),
                label: "healthy".into(),
                sample_rate_hz: Some(fs),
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
        assert_eq!(
            (g.load.map(f64::to_bits), &g.load_unit),
            (w.load.map(f64::to_bits), &w.load_unit)
        );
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

/// The string literals of Rust source `text` (comments and doc comments left out): the text
/// between the quotes of `"..."`, `b"..."` and `r#"..."#`, escapes kept as written.
fn string_literals(text: &str) -> Vec<String> {
    let s = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < s.len() {
        match s[i] {
            b'/' if s.get(i + 1) == Some(&b'/') => {
                while i < s.len() && s[i] != b'\n' {
                    i += 1;
                }
            }
            b'/' if s.get(i + 1) == Some(&b'*') => {
                let mut depth = 1;
                i += 2;
                while i < s.len() && depth > 0 {
                    if s[i] == b'/' && s.get(i + 1) == Some(&b'*') {
                        depth += 1;
                        i += 1;
                    } else if s[i] == b'*' && s.get(i + 1) == Some(&b'/') {
                        depth -= 1;
                        i += 1;
                    }
                    i += 1;
                }
            }
            b'r' if matches!(s.get(i + 1), Some(b'#') | Some(b'"'))
                && (i == 0 || !(s[i - 1].is_ascii_alphanumeric() || s[i - 1] == b'_')) =>
            {
                let mut j = i + 1;
                while s.get(j) == Some(&b'#') {
                    j += 1;
                }
                if s.get(j) != Some(&b'"') {
                    i += 1;
                    continue;
                }
                let hashes = j - i - 1;
                let close: Vec<u8> = std::iter::once(b'"')
                    .chain(std::iter::repeat_n(b'#', hashes))
                    .collect();
                let start = j + 1;
                let end = text[start..]
                    .find(std::str::from_utf8(&close).unwrap())
                    .map_or(s.len(), |k| start + k);
                out.push(text[start..end].to_string());
                i = end + close.len();
            }
            b'"' => {
                let start = i + 1;
                let mut j = start;
                while j < s.len() && s[j] != b'"' {
                    j += if s[j] == b'\\' { 2 } else { 1 };
                }
                out.push(text[start..j.min(s.len())].to_string());
                i = j + 1;
            }
            b'\'' => {
                // A char literal ('x', '\n', '"') or a lifetime ('a).
                if s.get(i + 1) == Some(&b'\\') {
                    i += 3;
                    while i < s.len() && s[i] != b'\'' {
                        i += 1;
                    }
                    i += 1;
                } else if s.get(i + 2) == Some(&b'\'') {
                    i += 3;
                } else {
                    i += 1;
                }
            }
            _ => i += 1,
        }
    }
    out
}

#[test]
fn string_literals_are_found_outside_comments() {
    let text = r##"
        // "in a line comment"
        /* "in a block /* nested */ comment" */
        let a = "plain \" escaped";
        let b = r#"raw "quoted""#;
        let c = '"'; let e = '\''; let d: &'static str = "after a char";
    "##;
    assert_eq!(
        string_literals(text),
        vec![
            r#"plain \" escaped"#.to_string(),
            r#"raw "quoted""#.to_string(),
            "after a char".to_string(),
        ]
    );
}

/// The names a literal spells: the whole literal, or each part of a format string made of
/// name characters and placeholders (`"na4{suffix}"` spells `na4`).
fn spelled_names(literal: &str) -> Vec<&str> {
    if !literal
        .bytes()
        .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b"_{}".contains(&b))
    {
        return Vec::new();
    }
    let mut names = Vec::new();
    let mut depth = 0;
    let mut start = 0;
    for (k, b) in literal.bytes().enumerate() {
        match b {
            b'{' => {
                if depth == 0 && k > start {
                    names.push(&literal[start..k]);
                }
                depth += 1;
            }
            b'}' => {
                depth -= 1;
                start = k + 1;
            }
            _ => {}
        }
    }
    if depth == 0 && start < literal.len() {
        names.push(&literal[start..]);
    }
    names
}

/// Words the CLI and the pipeline use as keys of their own JSON output (or of another table)
/// for another quantity than the feature-table column of that name; nowhere else may a column
/// name be spelled.
const OTHER_QUANTITIES: &[(&str, &str)] = &[
    (
        "mesh_frequency_hz",
        "the mesh frequency of a simulated operating point (simulate and generate outcomes)",
    ),
    ("rms", "a DTE statistic of `gearcm study dynamics`"),
    ("sra", "a DTE statistic of `gearcm study dynamics`"),
    ("ppv", "a DTE statistic of `gearcm study dynamics`"),
    ("kurtosis", "a DTE statistic of `gearcm study dynamics`"),
    (
        "nonfinite_samples",
        "a channel's count in the `gearcm features --json` file summary",
    ),
    (
        "speed_source",
        "a file's speed source in the `gearcm features --json` file summary",
    ),
    (
        "order_basis",
        "a file's order basis in the `gearcm features --json` file summary",
    ),
    ("window_start_s", "a column of the flag table"),
    ("mean", "a `--mesh-stiffness` level of `gearcm modes`"),
];

/// The source files under `dir`, recursively.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn no_feature_name_is_spelled_outside_the_row_definition() {
    // The feature columns, and the identification columns that only the feature table has
    // (`file`, `channel`, `unit`, `label` and `schema_version` are also keys of the MCAP
    // metadata, the analysis-log schemas and the CLI's JSON, for other things).
    let head = FeatureRow::NAMES;
    let mut names: Vec<&str> = WindowFeatures::COLUMNS.iter().map(|c| c.name).collect();
    names.extend([
        head.window_start_s,
        head.window_start_utc_us,
        head.load_nm,
        head.nonfinite_samples,
    ]);
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    files.sort();
    assert!(files.len() > 40, "{} source files under src/", files.len());
    let mut found = Vec::new();
    for file in &files {
        let rel = file.strip_prefix(&src).unwrap();
        let edge = rel.starts_with("cli") || rel.starts_with("pipeline");
        let text = std::fs::read_to_string(file).unwrap();
        for literal in string_literals(&text) {
            for name in spelled_names(&literal) {
                let other = edge && OTHER_QUANTITIES.iter().any(|(n, _)| *n == name);
                if names.contains(&name) && !other {
                    found.push(format!("src/{}: \"{literal}\"", rel.display()));
                }
            }
        }
    }
    assert!(
        found.is_empty(),
        "feature-table column names spelled as strings (name them through \
         WindowFeatures::NAMES or FeatureRow::NAMES):\n{}",
        found.join("\n")
    );
}

#[test]
fn the_stages_name_only_columns_of_the_row() {
    use gearcm::baseline::has_statistics;
    use gearcm::features::{ColumnRole, ValueKind};
    use gearcm::flags::{MONITORED, SHAPE_FEATURES};
    use gearcm::io::mcap::analysis::{
        DASHBOARD_AMPLITUDES, DASHBOARD_FEATURES, DASHBOARD_SHAPE, WINDOW_FIELDS,
        WINDOW_START_FIELD, float_columns,
    };

    let schema: Vec<_> = FeatureRow::schema().collect();
    let column = |name: &str| {
        schema
            .iter()
            .find(|c| c.name == name)
            .unwrap_or_else(|| panic!("`{name}` is not a column of the feature row"))
    };
    // The table is the schema, column for column.
    let rows = sample_rows();
    let table = table_from_rows(&rows);
    let table_names: Vec<&str> = table.columns.iter().map(|(n, _)| n.as_str()).collect();
    let schema_names: Vec<&str> = schema.iter().map(|c| c.name).collect();
    assert_eq!(table_names, schema_names);
    let mut unique = schema_names.clone();
    unique.sort_unstable();
    unique.dedup();
    assert_eq!(unique.len(), schema_names.len(), "column names are unique");
    // The baseline's feature set: the numeric columns that do not identify the window.
    let set = FeatureSet::from_rows(&rows);
    for name in &set.names {
        let c = column(name);
        assert_ne!(c.role, ColumnRole::Identification, "{name}");
        assert_ne!(c.kind, ValueKind::Text, "{name}");
    }
    let expected = schema
        .iter()
        .filter(|c| c.role != ColumnRole::Identification && c.kind != ValueKind::Text)
        .count();
    assert_eq!(set.names.len(), expected);
    // Statistics for the measures only (and for columns of other tables).
    for c in &schema {
        assert_eq!(
            has_statistics(c.name),
            c.role == ColumnRole::Measure,
            "{}",
            c.name
        );
    }
    assert!(has_statistics("a_column_of_another_tool"));
    // What the flags judge and read, and what the analysis logs and dashboards carry.
    for name in MONITORED.iter().chain(SHAPE_FEATURES) {
        assert_eq!(column(name).role, ColumnRole::Measure, "{name}");
        assert_eq!(column(name).kind, ValueKind::Float, "{name}");
    }
    let floats: Vec<&str> = float_columns(&rows[0].features)
        .into_iter()
        .map(|(n, _)| n)
        .collect();
    for name in DASHBOARD_FEATURES
        .iter()
        .chain(&DASHBOARD_AMPLITUDES)
        .chain(&DASHBOARD_SHAPE)
    {
        assert!(floats.contains(name), "dashboard feature {name}");
        assert!(
            MONITORED.contains(name),
            "dashboard feature {name} is in the analysis logs"
        );
    }
    let mut panels: Vec<&str> = DASHBOARD_AMPLITUDES
        .iter()
        .chain(&DASHBOARD_SHAPE)
        .copied()
        .collect();
    let mut deviation = DASHBOARD_FEATURES.to_vec();
    panels.sort_unstable();
    deviation.sort_unstable();
    assert_eq!(
        panels, deviation,
        "the deviation panel plots the features of the other two"
    );
    assert_eq!(WINDOW_START_FIELD, column(WINDOW_START_FIELD).name);
    for field in WINDOW_FIELDS {
        assert!(
            !WindowFeatures::COLUMNS.iter().any(|c| c.name == field),
            "window field {field} is not a feature"
        );
    }
}
