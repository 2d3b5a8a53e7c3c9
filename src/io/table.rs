//! Column tables written as CSV or Parquet (chosen by the file extension), atomically.
//!
//! This is the one place that knows polars: the rest of gearcm builds a [`Table`] of plain
//! vectors.

use std::path::{Path, PathBuf};

use polars::prelude::{Column as PlColumn, DataFrame, ParquetCompression, ParquetWriter};

use super::atomic::{AtomicError, write_with};

/// One column of a table.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    /// Floating-point values (NaN marks a missing value; it is written as null).
    F64(Vec<f64>),
    /// Unsigned integers.
    U64(Vec<u64>),
    /// Signed integers.
    I64(Vec<i64>),
    /// Text.
    Str(Vec<String>),
}

impl Column {
    fn len(&self) -> usize {
        match self {
            Column::F64(v) => v.len(),
            Column::U64(v) => v.len(),
            Column::I64(v) => v.len(),
            Column::Str(v) => v.len(),
        }
    }
}

/// A table of named columns of equal length.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    /// Columns in output order.
    pub columns: Vec<(String, Column)>,
}

/// Why a table cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    /// The extension is neither `.csv` nor `.parquet`.
    #[error("{path}: unknown table format `{extension}`: use a .csv or .parquet file name")]
    Format {
        /// The output path.
        path: PathBuf,
        /// The extension found.
        extension: String,
    },
    /// Columns of different lengths.
    #[error("column `{name}` has {len} rows, the table has {rows}")]
    Ragged {
        /// Column name.
        name: String,
        /// Its length.
        len: usize,
        /// The first column's length.
        rows: usize,
    },
    /// Atomic output failed.
    #[error(transparent)]
    Atomic(#[from] AtomicError),
    /// CSV writing failed.
    #[error("{path}: cannot write CSV: {message}")]
    Csv {
        /// The output path.
        path: PathBuf,
        /// The error.
        message: String,
    },
    /// Parquet writing failed.
    #[error("{path}: cannot write Parquet: {message}")]
    Parquet {
        /// The output path.
        path: PathBuf,
        /// The error.
        message: String,
    },
}

impl Table {
    /// Appends a column.
    pub fn push(&mut self, name: impl Into<String>, column: Column) {
        self.columns.push((name.into(), column));
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |(_, c)| c.len())
    }

    fn check(&self) -> Result<(), TableError> {
        let rows = self.rows();
        for (name, c) in &self.columns {
            if c.len() != rows {
                return Err(TableError::Ragged {
                    name: name.clone(),
                    len: c.len(),
                    rows,
                });
            }
        }
        Ok(())
    }

    /// Writes the table to `path`: `.csv` or `.parquet` (zstd-compressed), atomically.
    pub fn write(&self, path: &Path) -> Result<PathBuf, TableError> {
        self.check()?;
        let extension = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        match extension.as_str() {
            "csv" => self.write_csv(path),
            "parquet" => self.write_parquet(path),
            _ => Err(TableError::Format {
                path: path.to_path_buf(),
                extension,
            }),
        }
    }

    fn write_csv(&self, path: &Path) -> Result<PathBuf, TableError> {
        let csv_err = |e: csv::Error| TableError::Csv {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        write_with(path, |file| {
            let mut w = csv::Writer::from_writer(file);
            w.write_record(self.columns.iter().map(|(n, _)| n.as_str()))
                .map_err(csv_err)?;
            let mut record: Vec<String> = Vec::with_capacity(self.columns.len());
            for row in 0..self.rows() {
                record.clear();
                for (_, c) in &self.columns {
                    record.push(match c {
                        Column::F64(v) if v[row].is_nan() => String::new(),
                        // Shortest representation that round-trips (Rust's Display for f64).
                        Column::F64(v) => v[row].to_string(),
                        Column::U64(v) => v[row].to_string(),
                        Column::I64(v) => v[row].to_string(),
                        Column::Str(v) => v[row].clone(),
                    });
                }
                w.write_record(&record).map_err(csv_err)?;
            }
            w.flush().map_err(|e| TableError::Csv {
                path: path.to_path_buf(),
                message: e.to_string(),
            })?;
            Ok(path.to_path_buf())
        })
    }

    fn write_parquet(&self, path: &Path) -> Result<PathBuf, TableError> {
        let pq_err = |e: polars::error::PolarsError| TableError::Parquet {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        let columns: Vec<PlColumn> = self
            .columns
            .iter()
            .map(|(name, c)| match c {
                Column::F64(v) => PlColumn::new(
                    name.as_str().into(),
                    v.iter()
                        .map(|x| if x.is_nan() { None } else { Some(*x) })
                        .collect::<Vec<Option<f64>>>(),
                ),
                Column::U64(v) => PlColumn::new(name.as_str().into(), v.as_slice()),
                Column::I64(v) => PlColumn::new(name.as_str().into(), v.as_slice()),
                Column::Str(v) => PlColumn::new(
                    name.as_str().into(),
                    v.iter().map(String::as_str).collect::<Vec<&str>>(),
                ),
            })
            .collect();
        let mut df = DataFrame::new(self.rows(), columns).map_err(pq_err)?;
        write_with(path, |file| {
            ParquetWriter::new(file)
                .with_compression(ParquetCompression::Snappy)
                .finish(&mut df)
                .map_err(pq_err)?;
            Ok(path.to_path_buf())
        })
    }
}
