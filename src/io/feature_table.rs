//! Feature tables (Parquet or CSV): written from [`FeatureRow`]s as `gearcm features` writes
//! them, and read back into a [`FeatureSet`] for the baseline and flag stages.

use std::path::Path;

use crate::baseline::{FeatureRecord, FeatureSet};
use crate::features::{
    Column as FeatureColumn, FEATURE_SCHEMA_VERSION, FeatureRow, WindowFeatures,
};

use super::table::{Column, Table, TableError};

/// Columns that identify a window rather than measure it.
const ID_COLUMNS: &[&str] = &[
    "file",
    "channel",
    "unit",
    "window_start_s",
    "window_start_utc_us",
    "schema_version",
    "label",
    "load_nm",
];

/// The feature table of `rows`, as `gearcm features` writes it: identification columns, then
/// [`WindowFeatures::columns`].
pub fn table_from_rows(rows: &[FeatureRow]) -> Table {
    let mut t = Table::default();
    t.push(
        "file",
        Column::Str(rows.iter().map(|r| r.file.clone()).collect()),
    );
    t.push(
        "channel",
        Column::Str(rows.iter().map(|r| r.channel.clone()).collect()),
    );
    t.push(
        "unit",
        Column::Str(rows.iter().map(|r| r.unit.clone()).collect()),
    );
    t.push(
        "window_start_s",
        Column::F64(rows.iter().map(|r| r.window_start_s).collect()),
    );
    t.push(
        "window_start_utc_us",
        Column::OptI64(rows.iter().map(|r| r.window_start_utc_us).collect()),
    );
    t.push(
        "load_nm",
        Column::F64(rows.iter().map(|r| r.load_nm.unwrap_or(f64::NAN)).collect()),
    );
    t.push(
        "label",
        Column::Str(rows.iter().map(|r| r.label.clone()).collect()),
    );
    t.push(
        "nonfinite_samples",
        Column::U64(rows.iter().map(|r| r.features.nonfinite_count).collect()),
    );
    t.push(
        "schema_version",
        Column::U64(vec![FEATURE_SCHEMA_VERSION; rows.len()]),
    );
    let per_row: Vec<Vec<(&'static str, FeatureColumn)>> =
        rows.iter().map(|r| r.features.columns()).collect();
    for (c, name) in WindowFeatures::COLUMN_NAMES.iter().enumerate() {
        let first = per_row.first().map(|r| r[c].1);
        let column = match first {
            Some(FeatureColumn::Count(_)) => Column::U64(
                per_row
                    .iter()
                    .map(|r| match r[c].1 {
                        FeatureColumn::Count(v) => v,
                        _ => 0,
                    })
                    .collect(),
            ),
            Some(FeatureColumn::Text(_)) => Column::Str(
                per_row
                    .iter()
                    .map(|r| match r[c].1 {
                        FeatureColumn::Text(s) => s.to_string(),
                        _ => String::new(),
                    })
                    .collect(),
            ),
            _ => Column::F64(
                per_row
                    .iter()
                    .map(|r| match r[c].1 {
                        FeatureColumn::Float(v) => v.unwrap_or(f64::NAN),
                        _ => f64::NAN,
                    })
                    .collect(),
            ),
        };
        t.push(*name, column);
    }
    t
}

/// Whether a `.csv` file is a feature table (a header with `file`, `channel` and
/// `window_start_s`) rather than a CSV log; `false` when it cannot be read.
pub fn is_feature_csv(path: &Path) -> bool {
    let Ok(mut r) = csv::Reader::from_path(path) else {
        return false;
    };
    let Ok(h) = r.headers() else { return false };
    ["file", "channel", "window_start_s"]
        .iter()
        .all(|c| h.iter().any(|x| x == *c))
}

/// Why a feature table cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum FeatureTableError {
    /// The table could not be read.
    #[error(transparent)]
    Table(#[from] TableError),
    /// A required column is missing.
    #[error(
        "{path}: no `{column}` column: not a gearcm feature table (write one with `gearcm features`)"
    )]
    MissingColumn {
        /// The table.
        path: String,
        /// The column.
        column: &'static str,
    },
    /// The table is of another layout version.
    #[error(
        "{path}: schema_version {found}, this gearcm reads feature tables of version {expected}: re-run `gearcm features`"
    )]
    SchemaVersion {
        /// The table.
        path: String,
        /// Version found.
        found: f64,
        /// Version expected.
        expected: u64,
    },
    /// The table has no row.
    #[error("{path}: the feature table has no row")]
    Empty {
        /// The table.
        path: String,
    },
}

/// Reads a feature table into windows; `expected_schema` is the feature-table version this
/// gearcm writes. Every numeric column other than the identification ones becomes a feature;
/// `shaft_frequency_hz` also gives each window's speed and `load_nm` its load.
pub fn read_feature_table(
    path: &Path,
    expected_schema: u64,
) -> Result<FeatureSet, FeatureTableError> {
    let at = path.display().to_string();
    let table = Table::read(path)?;
    table_to_set(&table, &at, expected_schema)
}

/// Converts a table (see [`read_feature_table`]); `at` names it in errors.
pub fn table_to_set(
    table: &Table,
    at: &str,
    expected_schema: u64,
) -> Result<FeatureSet, FeatureTableError> {
    let missing = |column: &'static str| FeatureTableError::MissingColumn {
        path: at.to_string(),
        column,
    };
    let text = |name: &'static str| -> Result<Vec<String>, FeatureTableError> {
        match table.column(name) {
            Some(Column::Str(v)) => Ok(v.clone()),
            Some(Column::F64(v)) => Ok(v.iter().map(|x| x.to_string()).collect()),
            _ => Err(missing(name)),
        }
    };
    let number = |name: &str| -> Option<Vec<f64>> {
        match table.column(name) {
            Some(Column::F64(v)) => Some(v.clone()),
            Some(Column::U64(v)) => Some(v.iter().map(|x| *x as f64).collect()),
            Some(Column::I64(v)) => Some(v.iter().map(|x| *x as f64).collect()),
            Some(Column::OptI64(v)) => {
                Some(v.iter().map(|x| x.map_or(f64::NAN, |x| x as f64)).collect())
            }
            _ => None,
        }
    };
    let files = text("file")?;
    let channels = text("channel")?;
    let units = text("unit").unwrap_or_else(|_| vec![String::new(); files.len()]);
    let starts = number("window_start_s").ok_or_else(|| missing("window_start_s"))?;
    if files.is_empty() {
        return Err(FeatureTableError::Empty {
            path: at.to_string(),
        });
    }
    if let Some(v) = number("schema_version")
        && let Some(found) = v.iter().find(|x| **x != expected_schema as f64)
    {
        return Err(FeatureTableError::SchemaVersion {
            path: at.to_string(),
            found: *found,
            expected: expected_schema,
        });
    }
    let speeds = number("shaft_frequency_hz");
    let loads = number("load_nm");
    let mut names = Vec::new();
    let mut cols = Vec::new();
    for (name, _) in &table.columns {
        if ID_COLUMNS.contains(&name.as_str()) {
            continue;
        }
        if let Some(v) = number(name) {
            names.push(name.clone());
            cols.push(v);
        }
    }
    let records = (0..files.len())
        .map(|i| FeatureRecord {
            file: files[i].clone(),
            channel: channels[i].clone(),
            unit: units[i].clone(),
            window_start_s: starts[i],
            shaft_hz: speeds.as_ref().map(|v| v[i]).filter(|f| f.is_finite()),
            load_nm: loads.as_ref().map(|v| v[i]).filter(|f| f.is_finite()),
            values: cols.iter().map(|c| c[i]).collect(),
        })
        .collect();
    Ok(FeatureSet { names, records })
}
