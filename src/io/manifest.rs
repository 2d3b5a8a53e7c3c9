//! Operating-point manifests: a CSV file giving each input of a call its load (and optionally
//! its load unit, shaft speed, machine, label and start time).
//!
//! ```text
//! file,load,load_unit,speed_rpm,asset_id,label,start_time_utc
//! h30hz0.csv.gz,0,%,1800,spectraquest,healthy,2011-06-01T10:00:00Z
//! ```
//!
//! `file` and `load` are required; the other columns are optional and their cells may be empty.
//! A row's `file` matches an input by the path as given on the command line, or else by the
//! input's file name. Every input must have exactly one row and every row must match an
//! input; a duplicate row, a row that matches no input or several, an unknown column and a cell
//! that does not parse are errors naming the manifest, the line and the value.

use std::path::{Path, PathBuf};

use crate::features::{OperatingPoint, OperatingPoints};

/// The columns a manifest may have.
pub const MANIFEST_COLUMNS: [&str; 7] = [
    "file",
    "load",
    "load_unit",
    "speed_rpm",
    "asset_id",
    "label",
    "start_time_utc",
];

/// Why a manifest cannot be used.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ManifestError {
    /// The file cannot be read or is not CSV.
    #[error("{path}: cannot read the manifest: {reason}")]
    Read {
        /// The manifest.
        path: String,
        /// Why.
        reason: String,
    },
    /// A required column is missing.
    #[error(
        "{path}: the manifest has no `{column}` column (header `file,load` plus any of load_unit, speed_rpm, asset_id, label, start_time_utc)"
    )]
    MissingColumn {
        /// The manifest.
        path: String,
        /// The column.
        column: &'static str,
    },
    /// A column the manifest format does not have.
    #[error("{path}: line 1: unknown manifest column `{column}` (the columns are {known})")]
    UnknownColumn {
        /// The manifest.
        path: String,
        /// The column.
        column: String,
        /// The known columns.
        known: String,
    },
    /// A cell that does not parse.
    #[error("{path}: line {line}: {column} `{value}`: {expected}")]
    Cell {
        /// The manifest.
        path: String,
        /// Line in the file (1 is the header).
        line: u64,
        /// The column.
        column: &'static str,
        /// The cell.
        value: String,
        /// What is expected.
        expected: &'static str,
    },
    /// Two rows for the same file.
    #[error("{path}: line {line}: file `{file}` is already given on line {first}")]
    Duplicate {
        /// The manifest.
        path: String,
        /// Line of the second row.
        line: u64,
        /// Line of the first row.
        first: u64,
        /// The file.
        file: String,
    },
    /// A row that matches no input.
    #[error("{path}: line {line}: file `{file}` matches no input of this call")]
    Unmatched {
        /// The manifest.
        path: String,
        /// Line of the row.
        line: u64,
        /// The file.
        file: String,
    },
    /// A row whose file name matches several inputs.
    #[error(
        "{path}: line {line}: file `{file}` matches {count} inputs by file name ({inputs}): give the path as on the command line"
    )]
    Ambiguous {
        /// The manifest.
        path: String,
        /// Line of the row.
        line: u64,
        /// The file.
        file: String,
        /// How many inputs.
        count: usize,
        /// Their paths.
        inputs: String,
    },
    /// An input no row names.
    #[error("{path}: no row for the input `{input}`: every input needs its operating point")]
    Missing {
        /// The manifest.
        path: String,
        /// The input.
        input: String,
    },
}

/// One row of a manifest.
#[derive(Debug, Clone, PartialEq)]
pub struct ManifestRow {
    /// Line in the file.
    pub line: u64,
    /// The `file` cell.
    pub file: String,
    /// Its operating point.
    pub point: OperatingPoint,
}

/// A manifest read from a file.
#[derive(Debug, Clone, PartialEq)]
pub struct Manifest {
    /// The manifest's path (for errors).
    pub path: String,
    /// Its rows, in file order.
    pub rows: Vec<ManifestRow>,
}

/// Reads a manifest (see the module documentation).
pub fn read_manifest(path: &Path) -> Result<Manifest, ManifestError> {
    let at = path.display().to_string();
    let read = |e: csv::Error| ManifestError::Read {
        path: at.clone(),
        reason: e.to_string(),
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(read)?;
    let header = reader.headers().map_err(read)?.clone();
    for h in header.iter() {
        if !MANIFEST_COLUMNS.contains(&h) {
            return Err(ManifestError::UnknownColumn {
                path: at.clone(),
                column: h.to_string(),
                known: MANIFEST_COLUMNS.join(", "),
            });
        }
    }
    let col = |name: &str| header.iter().position(|h| h == name);
    let file_col = col("file").ok_or_else(|| ManifestError::MissingColumn {
        path: at.clone(),
        column: "file",
    })?;
    let load_col = col("load").ok_or_else(|| ManifestError::MissingColumn {
        path: at.clone(),
        column: "load",
    })?;
    let mut rows: Vec<ManifestRow> = Vec::new();
    for record in reader.records() {
        let record = record.map_err(read)?;
        let line = record.position().map_or(0, |p| p.line());
        let cell = |c: Option<usize>| c.and_then(|c| record.get(c)).unwrap_or("").to_string();
        let bad = |column: &'static str, value: &str, expected: &'static str| ManifestError::Cell {
            path: at.clone(),
            line,
            column,
            value: value.to_string(),
            expected,
        };
        let file = cell(Some(file_col));
        if file.is_empty() {
            return Err(bad("file", "", "the path or file name of an input"));
        }
        let load_text = cell(Some(load_col));
        let load = load_text
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| bad("load", &load_text, "a finite number"))?;
        let speed_text = cell(col("speed_rpm"));
        let speed_rpm = if speed_text.is_empty() {
            None
        } else {
            Some(
                speed_text
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite() && *v > 0.0)
                    .ok_or_else(|| bad("speed_rpm", &speed_text, "a positive number of rpm"))?,
            )
        };
        let time_text = cell(col("start_time_utc"));
        let start_time_utc_us = if time_text.is_empty() {
            None
        } else {
            Some(parse_rfc3339_us(&time_text).ok_or_else(|| {
                bad(
                    "start_time_utc",
                    &time_text,
                    "an RFC 3339 time such as 2024-05-01T12:00:00Z",
                )
            })?)
        };
        let label = col("label")
            .map(|c| cell(Some(c)))
            .filter(|l| !l.is_empty());
        if let Some(first) = rows.iter().find(|r| r.file == file) {
            return Err(ManifestError::Duplicate {
                path: at.clone(),
                line,
                first: first.line,
                file,
            });
        }
        rows.push(ManifestRow {
            line,
            file,
            point: OperatingPoint {
                load: Some(load),
                load_unit: cell(col("load_unit")),
                speed_rpm,
                asset_id: cell(col("asset_id")),
                label,
                start_time_utc_us,
            },
        });
    }
    Ok(Manifest { path: at, rows })
}

impl Manifest {
    /// The operating point of each of `inputs`: each row matched to the input of the same path
    /// as given, else of the same file name. An input without a row, a row without an input
    /// and a row matching several inputs by name are errors.
    pub fn assign(&self, inputs: &[PathBuf]) -> Result<OperatingPoints, ManifestError> {
        let names: Vec<String> = inputs.iter().map(|p| p.display().to_string()).collect();
        let mut owner: Vec<Option<usize>> = vec![None; inputs.len()];
        for (r, row) in self.rows.iter().enumerate() {
            let exact: Vec<usize> = (0..inputs.len())
                .filter(|&i| names[i] == row.file)
                .collect();
            let by_name: Vec<usize> = if exact.is_empty() {
                (0..inputs.len())
                    .filter(|&i| {
                        inputs[i]
                            .file_name()
                            .is_some_and(|n| n.to_string_lossy() == row.file.as_str())
                    })
                    .collect()
            } else {
                exact
            };
            match by_name.as_slice() {
                [] => {
                    return Err(ManifestError::Unmatched {
                        path: self.path.clone(),
                        line: row.line,
                        file: row.file.clone(),
                    });
                }
                [i] => {
                    if let Some(first) = owner[*i] {
                        return Err(ManifestError::Duplicate {
                            path: self.path.clone(),
                            line: row.line,
                            first: self.rows[first].line,
                            file: names[*i].clone(),
                        });
                    }
                    owner[*i] = Some(r);
                }
                many => {
                    return Err(ManifestError::Ambiguous {
                        path: self.path.clone(),
                        line: row.line,
                        file: row.file.clone(),
                        count: many.len(),
                        inputs: many
                            .iter()
                            .map(|&i| names[i].as_str())
                            .collect::<Vec<_>>()
                            .join(", "),
                    });
                }
            }
        }
        let mut points = OperatingPoints::none();
        for (i, o) in owner.iter().enumerate() {
            match o {
                Some(r) => points.insert(names[i].clone(), self.rows[*r].point.clone()),
                None => {
                    return Err(ManifestError::Missing {
                        path: self.path.clone(),
                        input: names[i].clone(),
                    });
                }
            }
        }
        Ok(points)
    }
}

/// Microseconds since the Unix epoch of an RFC 3339 time (`2024-05-01T12:00:00Z`,
/// `2024-05-01T12:00:00.250+02:00`); `None` when it does not parse.
pub fn parse_rfc3339_us(text: &str) -> Option<i64> {
    let b = text.as_bytes();
    if b.len() < 20 || b[4] != b'-' || b[7] != b'-' || !matches!(b[10], b'T' | b't' | b' ') {
        return None;
    }
    if b[13] != b':' || b[16] != b':' {
        return None;
    }
    let num = |r: std::ops::Range<usize>| -> Option<i64> {
        let s = text.get(r)?;
        s.bytes()
            .all(|c| c.is_ascii_digit())
            .then(|| s.parse().ok())?
    };
    let (y, mo, d) = (num(0..4)?, num(5..7)?, num(8..10)?);
    let (h, mi, s) = (num(11..13)?, num(14..16)?, num(17..19)?);
    let days_in = [
        31,
        28 + i64::from(is_leap(y)),
        31,
        30,
        31,
        30,
        31,
        31,
        30,
        31,
        30,
        31,
    ];
    if !(1..=12).contains(&mo) || d < 1 || d > days_in[(mo - 1) as usize] || h > 23 || mi > 59 {
        return None;
    }
    if s > 60 {
        return None;
    }
    let mut rest = &text[19..];
    let mut micros = 0i64;
    if let Some(frac) = rest.strip_prefix('.') {
        let digits = frac.bytes().take_while(u8::is_ascii_digit).count();
        if digits == 0 {
            return None;
        }
        let f = &frac[..digits];
        let padded: String = f.chars().chain(std::iter::repeat('0')).take(6).collect();
        micros = padded.parse().ok()?;
        rest = &frac[digits..];
    }
    let offset_s = match rest {
        "Z" | "z" => 0,
        _ => {
            let ob = rest.as_bytes();
            if ob.len() != 6 || !matches!(ob[0], b'+' | b'-') || ob[3] != b':' {
                return None;
            }
            let oh: i64 = rest.get(1..3)?.parse().ok()?;
            let om: i64 = rest.get(4..6)?.parse().ok()?;
            if oh > 23 || om > 59 {
                return None;
            }
            let sign = if ob[0] == b'-' { -1 } else { 1 };
            sign * (oh * 3600 + om * 60)
        }
    };
    let days = days_from_civil(y, mo, d);
    Some((days * 86_400 + h * 3600 + mi * 60 + s - offset_s) * 1_000_000 + micros)
}

fn is_leap(y: i64) -> bool {
    (y % 4 == 0 && y % 100 != 0) || y % 400 == 0
}

/// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant, "chrono-Compatible
/// Low-Level Date Algorithms", `days_from_civil`).
fn days_from_civil(y: i64, m: i64, d: i64) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (m + 9) % 12;
    let doy = (153 * mp + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rfc3339_times_against_unix_seconds() {
        // `date -u -d 2024-05-01T12:00:00Z +%s` = 1714564800; 2000-03-01 (after a leap day of a
        // year divisible by 400) = 951868800.
        assert_eq!(
            parse_rfc3339_us("2024-05-01T12:00:00Z"),
            Some(1_714_564_800_000_000)
        );
        assert_eq!(
            parse_rfc3339_us("2024-05-01T14:00:00.25+02:00"),
            Some(1_714_564_800_250_000)
        );
        assert_eq!(
            parse_rfc3339_us("2000-03-01T00:00:00Z"),
            Some(951_868_800_000_000)
        );
        assert_eq!(parse_rfc3339_us("1970-01-01T00:00:00Z"), Some(0));
        for bad in [
            "2024-02-30T00:00:00Z",
            "2024-05-01 12:00",
            "2024-05-01T12:00:00",
            "yesterday",
        ] {
            assert_eq!(parse_rfc3339_us(bad), None, "{bad}");
        }
    }
}
