//! Streaming reader of sampled logs stored as CSV: one column per channel, a header row naming
//! the channels, one row per sample instant, optionally gzip-compressed.
//!
//! A file is taken as gzip when its name ends in `.gz` or when it starts with the gzip magic
//! bytes `1f 8b`, whatever its name. [`CsvLog::read_rows`] hands out a bounded number of rows at
//! a time, so a file of any length is read in memory proportional to the block asked for.
//!
//! A cell that does not parse as a number is kept as NaN and counted
//! ([`CsvLog::unparsable_cells`]); a cell that parses to NaN or an infinity (`nan`, `inf`) is
//! kept as is and counted ([`CsvLog::nonfinite_cells`]). A row with the wrong number of cells,
//! a file without a header, or a read error (a truncated or corrupt gzip stream) is an error
//! naming the file and the line.

use std::fs::File;
use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};

use flate2::read::MultiGzDecoder;

/// The two bytes every gzip stream starts with (RFC 1952, section 2.3.1).
pub const GZIP_MAGIC: [u8; 2] = [0x1f, 0x8b];

/// Read buffer in front of the file, in bytes.
const READ_BUFFER_BYTES: usize = 256 * 1024;

/// Why a CSV log cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum CsvLogError {
    /// The file cannot be opened or read (including a corrupt or truncated gzip stream).
    #[error("cannot read `{path}`: {message}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        message: String,
    },
    /// The file holds no header row.
    #[error("`{path}` is empty: a CSV log needs a header row naming its channels")]
    Empty {
        /// The file.
        path: PathBuf,
    },
    /// The header names no channel, or a channel twice, or an empty name.
    #[error("`{path}` has header {header:?}: {expected}")]
    BadHeader {
        /// The file.
        path: PathBuf,
        /// The header as read.
        header: Vec<String>,
        /// What would be right.
        expected: &'static str,
    },
    /// A row with another number of cells than the header.
    #[error(
        "`{path}` line {line} has {cells} cells but the header names {channels} channels; the file is cut short or malformed"
    )]
    RowLength {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: u64,
        /// Cells found.
        cells: usize,
        /// Channels in the header.
        channels: usize,
    },
}

/// An open CSV log, read forward in blocks of rows.
pub struct CsvLog {
    path: PathBuf,
    reader: csv::Reader<Box<dyn Read + Send>>,
    channels: Vec<String>,
    record: csv::StringRecord,
    rows_read: u64,
    nonfinite: Vec<u64>,
    unparsable: Vec<u64>,
    done: bool,
}

impl std::fmt::Debug for CsvLog {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CsvLog")
            .field("path", &self.path)
            .field("channels", &self.channels)
            .field("rows_read", &self.rows_read)
            .finish_non_exhaustive()
    }
}

/// Whether a file is gzip-compressed: its name ends in `.gz` or its first bytes are
/// [`GZIP_MAGIC`].
pub fn is_gzip(path: &Path, first_bytes: &[u8]) -> bool {
    let by_name = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("gz"));
    by_name || first_bytes.starts_with(&GZIP_MAGIC)
}

/// Whether a path names a CSV log (`.csv` or `.csv.gz`, any case).
pub fn is_csv_path(path: &Path) -> bool {
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    name.ends_with(".csv") || name.ends_with(".csv.gz")
}

impl CsvLog {
    /// Opens a log and reads its header row.
    pub fn open(path: impl AsRef<Path>) -> Result<Self, CsvLogError> {
        let path = path.as_ref().to_path_buf();
        let io_err = |e: std::io::Error| CsvLogError::Io {
            path: path.clone(),
            message: e.to_string(),
        };
        let file = File::open(&path).map_err(io_err)?;
        let mut buffered = BufReader::with_capacity(READ_BUFFER_BYTES, file);
        let first = buffered.fill_buf().map_err(io_err)?;
        let gzip = is_gzip(&path, first);
        let input: Box<dyn Read + Send> = if gzip {
            Box::new(MultiGzDecoder::new(buffered))
        } else {
            Box::new(buffered)
        };
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .trim(csv::Trim::All)
            .from_reader(input);
        let mut header = csv::StringRecord::new();
        let got = reader
            .read_record(&mut header)
            .map_err(|e| csv_err(&path, e))?;
        if !got {
            return Err(CsvLogError::Empty { path });
        }
        let channels: Vec<String> = header.iter().map(str::to_string).collect();
        if channels.iter().all(String::is_empty) {
            return Err(CsvLogError::Empty { path });
        }
        if channels.iter().any(String::is_empty) {
            return Err(CsvLogError::BadHeader {
                path,
                header: channels,
                expected: "every column needs a non-empty channel name",
            });
        }
        if channels.iter().any(|c| c.parse::<f64>().is_ok()) {
            return Err(CsvLogError::BadHeader {
                path,
                header: channels,
                expected: "the first row must name the channels (a number is not a name)",
            });
        }
        for (i, c) in channels.iter().enumerate() {
            if channels[..i].contains(c) {
                return Err(CsvLogError::BadHeader {
                    path,
                    header: channels.clone(),
                    expected: "each channel name must appear once",
                });
            }
        }
        let n = channels.len();
        Ok(Self {
            path,
            reader,
            channels,
            record: csv::StringRecord::new(),
            rows_read: 0,
            nonfinite: vec![0; n],
            unparsable: vec![0; n],
            done: false,
        })
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Channel names from the header, in column order.
    pub fn channels(&self) -> &[String] {
        &self.channels
    }

    /// Data rows read so far.
    pub fn rows_read(&self) -> u64 {
        self.rows_read
    }

    /// Per channel: cells read so far that parsed to NaN or an infinity.
    pub fn nonfinite_cells(&self) -> &[u64] {
        &self.nonfinite
    }

    /// Per channel: cells read so far that did not parse as a number (kept as NaN).
    pub fn unparsable_cells(&self) -> &[u64] {
        &self.unparsable
    }

    /// Reads up to `max_rows` rows, appending each channel's values to `columns[channel]`
    /// (`columns` is resized to the channel count; existing contents are kept). Returns the
    /// rows read: 0 at the end of the file.
    pub fn read_rows(
        &mut self,
        max_rows: usize,
        columns: &mut Vec<Vec<f64>>,
    ) -> Result<usize, CsvLogError> {
        let n = self.channels.len();
        columns.resize_with(n, Vec::new);
        let mut rows = 0;
        while rows < max_rows && !self.done {
            let got = self
                .reader
                .read_record(&mut self.record)
                .map_err(|e| csv_err(&self.path, e))?;
            if !got {
                self.done = true;
                break;
            }
            // A blank line (only separators stripped to nothing) is skipped.
            if self.record.len() == 1 && self.record[0].is_empty() && n > 1 {
                continue;
            }
            if self.record.len() != n {
                return Err(CsvLogError::RowLength {
                    path: self.path.clone(),
                    line: self.record.position().map_or(0, |p| p.line()),
                    cells: self.record.len(),
                    channels: n,
                });
            }
            for (c, cell) in self.record.iter().enumerate() {
                let v = match cell.parse::<f64>() {
                    Ok(v) => {
                        if !v.is_finite() {
                            self.nonfinite[c] += 1;
                        }
                        v
                    }
                    Err(_) => {
                        self.unparsable[c] += 1;
                        f64::NAN
                    }
                };
                columns[c].push(v);
            }
            rows += 1;
            self.rows_read += 1;
        }
        Ok(rows)
    }
}

fn csv_err(path: &Path, e: csv::Error) -> CsvLogError {
    CsvLogError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gzip_is_recognised_by_name_or_magic() {
        assert!(is_gzip(Path::new("a.csv.gz"), b"a1,a2"));
        assert!(is_gzip(Path::new("a.csv"), &[0x1f, 0x8b, 8]));
        assert!(!is_gzip(Path::new("a.csv"), b"a1,a2"));
        assert!(is_csv_path(Path::new("x/A.CSV.GZ")));
        assert!(!is_csv_path(Path::new("x/a.mcap")));
    }
}
