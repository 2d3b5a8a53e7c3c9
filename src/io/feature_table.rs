//! Feature tables (Parquet or CSV, as `gearcm features` writes them) read into a
//! [`FeatureSet`] for the baseline and flag stages.

use std::path::Path;

use crate::baseline::{FeatureRecord, FeatureSet};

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
