//! Column tables written as CSV or Parquet (chosen by the file extension), atomically.
//!
//! This is the one place that knows polars: the rest of gearcm builds a [`Table`] of plain
//! vectors.

use std::path::{Path, PathBuf};

use polars::prelude::{
    Column as PlColumn, DataFrame, DataType, ParquetCompression, ParquetReader, ParquetWriter,
    SerReader,
};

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
    /// Signed integers with missing values (written as null).
    OptI64(Vec<Option<i64>>),
    /// Text.
    Str(Vec<String>),
}

impl Column {
    fn len(&self) -> usize {
        match self {
            Column::F64(v) => v.len(),
            Column::U64(v) => v.len(),
            Column::I64(v) => v.len(),
            Column::OptI64(v) => v.len(),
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
    /// Reading a table failed.
    #[error("{path}: cannot read the table: {message}")]
    Read {
        /// The input path.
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

    /// The column named `name`.
    pub fn column(&self, name: &str) -> Option<&Column> {
        self.columns.iter().find(|(n, _)| n == name).map(|(_, c)| c)
    }

    /// Reads a table written by [`Table::write`] (or any Parquet or CSV table): `.parquet` or
    /// `.csv` by the extension. Numeric columns come back as [`Column::F64`] (a null or an
    /// empty CSV field as NaN), text columns as [`Column::Str`]; a CSV column is numeric when
    /// every non-empty field parses as a number.
    pub fn read(path: &Path) -> Result<Table, TableError> {
        if let Some(kind) = super::regular::not_regular(path) {
            return Err(TableError::Read {
                path: path.to_path_buf(),
                message: format!("not a regular file ({kind}): give a file"),
            });
        }
        let extension = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        match extension.as_str() {
            "csv" => Self::read_csv(path),
            "parquet" => Self::read_parquet(path),
            _ => Err(TableError::Format {
                path: path.to_path_buf(),
                extension,
            }),
        }
    }

    fn read_csv(path: &Path) -> Result<Table, TableError> {
        let err = |message: String| TableError::Read {
            path: path.to_path_buf(),
            message,
        };
        let mut r = csv::Reader::from_path(path).map_err(|e| err(e.to_string()))?;
        let names: Vec<String> = r
            .headers()
            .map_err(|e| err(e.to_string()))?
            .iter()
            .map(str::to_string)
            .collect();
        let mut fields: Vec<Vec<String>> = vec![Vec::new(); names.len()];
        for (line, record) in r.records().enumerate() {
            let record = record.map_err(|e| err(format!("record {}: {e}", line + 1)))?;
            if record.len() != names.len() {
                return Err(err(format!(
                    "record {} has {} fields, the header {}",
                    line + 1,
                    record.len(),
                    names.len()
                )));
            }
            for (c, f) in record.iter().enumerate() {
                fields[c].push(f.to_string());
            }
        }
        let mut t = Table::default();
        for (name, values) in names.into_iter().zip(fields) {
            let numeric: Option<Vec<f64>> = values
                .iter()
                .map(|v| {
                    if v.is_empty() {
                        Some(f64::NAN)
                    } else {
                        v.parse::<f64>().ok()
                    }
                })
                .collect();
            let all_empty = values.iter().all(String::is_empty);
            match numeric {
                Some(v) if !all_empty || values.is_empty() => t.push(name, Column::F64(v)),
                _ => t.push(name, Column::Str(values)),
            }
        }
        Ok(t)
    }

    fn read_parquet(path: &Path) -> Result<Table, TableError> {
        let err = |message: String| TableError::Read {
            path: path.to_path_buf(),
            message,
        };
        let pl = |e: polars::error::PolarsError| err(e.to_string());
        let file = std::fs::File::open(path).map_err(|e| err(e.to_string()))?;
        let df = ParquetReader::new(file).finish().map_err(pl)?;
        let mut t = Table::default();
        for c in df.columns() {
            let name = c.name().to_string();
            let dtype = c.dtype();
            if dtype.is_primitive_numeric() || matches!(dtype, DataType::Boolean) {
                let f = c.cast(&DataType::Float64).map_err(pl)?;
                let v = f
                    .f64()
                    .map_err(pl)?
                    .iter()
                    .map(|x| x.unwrap_or(f64::NAN))
                    .collect();
                t.push(name, Column::F64(v));
            } else {
                let s = c.cast(&DataType::String).map_err(pl)?;
                let v = s
                    .str()
                    .map_err(pl)?
                    .iter()
                    .map(|x| x.unwrap_or("").to_string())
                    .collect();
                t.push(name, Column::Str(v));
            }
        }
        Ok(t)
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
                        Column::OptI64(v) => v[row].map_or(String::new(), |x| x.to_string()),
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
                Column::OptI64(v) => PlColumn::new(name.as_str().into(), v.as_slice()),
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
