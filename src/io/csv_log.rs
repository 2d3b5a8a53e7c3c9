//! Streaming reader of sampled logs stored as CSV: one column per channel, a header row naming
//! the channels, one row per sample instant, optionally gzip-compressed.
//!
//! A file is taken as gzip when its name ends in `.gz` or when it starts with the gzip magic
//! bytes `1f 8b`, whatever its name. [`CsvLog::read_rows`] hands out a bounded number of rows at
//! a time, so a file of any length is read in memory proportional to the block asked for.
//!
//! The delimiter is found in the header row: of `,`, `;`, tab and `|`, the one it holds most
//! often outside quotes (none of them: one channel, `,`); two of them equally often is an error
//! saying so. With `;` or tab as delimiter a cell with a decimal comma (`0,25`) is read as
//! `0.25`, as spreadsheets of comma-decimal locales write it. A leading UTF-8 byte-order mark is
//! skipped.
//!
//! A cell that does not parse as a number is kept as NaN and counted
//! ([`CsvLog::unparsable_cells`]), and the first such cell of each channel is kept as a short
//! excerpt ([`CsvLog::first_unparsable`]), so a channel none of whose cells parse can be named
//! ([`CsvLog::unparsable_channels`]); a cell that parses to NaN or an infinity (`nan`, `inf`) is
//! kept as is and counted ([`CsvLog::nonfinite_cells`]). A row with the wrong number of cells,
//! a file without a header, a header line longer than [`MAX_HEADER_BYTES`], or a read error (a
//! truncated or corrupt gzip stream) is an error naming the file and the line. Messages quote at
//! most [`EXCERPT_CHARS`] characters of the file (and the first [`EXCERPT_NAMES`] channel names),
//! so a malformed file of any size gives a message of a line or two.

use std::fs::File;
use std::io::{BufRead, BufReader, Cursor, Read};
use std::path::{Path, PathBuf};

use flate2::read::MultiGzDecoder;

/// The two bytes every gzip stream starts with (RFC 1952, section 2.3.1).
pub const GZIP_MAGIC: [u8; 2] = [0x1f, 0x8b];

/// Read buffer in front of the file, in bytes.
const READ_BUFFER_BYTES: usize = 256 * 1024;

/// Longest header row read, in bytes (4 MiB: some 400,000 channel names of ten characters). A
/// longer first line is not a header (a file of one huge line, or binary data) and is refused
/// before it is held in memory.
pub const MAX_HEADER_BYTES: usize = 4 * 1024 * 1024;

/// Characters of a cell or line quoted in a message.
pub const EXCERPT_CHARS: usize = 60;

/// Channel names quoted in a message about the header.
pub const EXCERPT_NAMES: usize = 6;

/// The delimiters looked for in the header row, in the order that wins a tie with none.
pub const DELIMITERS: [u8; 4] = [b',', b';', b'\t', b'|'];

/// The first [`EXCERPT_CHARS`] characters of `text`, quoted, with its length when cut.
pub fn excerpt(text: &str) -> String {
    let mut chars = text.char_indices();
    match chars.nth(EXCERPT_CHARS) {
        None => format!("{text:?}"),
        Some((cut, _)) => format!("{:?}... ({} bytes)", &text[..cut], text.len()),
    }
}

/// The first [`EXCERPT_NAMES`] names of a header, each cut by [`excerpt`], and how many there are.
pub fn excerpt_names(names: &[String]) -> String {
    let shown: Vec<String> = names
        .iter()
        .take(EXCERPT_NAMES)
        .map(|n| excerpt(n))
        .collect();
    if names.len() > EXCERPT_NAMES {
        format!("[{}, ...] ({} names)", shown.join(", "), names.len())
    } else {
        format!("[{}]", shown.join(", "))
    }
}

/// A delimiter as written in messages.
fn delimiter_name(d: u8) -> &'static str {
    match d {
        b',' => "`,`",
        b';' => "`;`",
        b'\t' => "tab",
        b'|' => "`|`",
        _ => "another byte",
    }
}

/// The delimiter of a header line: the one of [`DELIMITERS`] it holds most often outside
/// double quotes, `,` when it holds none; `Err` with the two counts when two tie.
pub fn detect_delimiter(header: &[u8]) -> Result<u8, String> {
    let mut counts = [0usize; DELIMITERS.len()];
    let mut quoted = false;
    for &b in header {
        if b == b'"' {
            quoted = !quoted;
        } else if !quoted && let Some(k) = DELIMITERS.iter().position(|&d| d == b) {
            counts[k] += 1;
        }
    }
    let best = (0..DELIMITERS.len())
        .max_by_key(|&k| (counts[k], usize::MAX - k))
        .unwrap_or(0);
    if counts[best] == 0 {
        return Ok(b',');
    }
    if let Some(tie) = (0..DELIMITERS.len()).find(|&k| k != best && counts[k] == counts[best]) {
        return Err(format!(
            "the header row holds {} {} and {} {}: the delimiter is ambiguous (write the file with one delimiter, or quote the names)",
            counts[best],
            delimiter_name(DELIMITERS[best]),
            counts[tie],
            delimiter_name(DELIMITERS[tie]),
        ));
    }
    Ok(DELIMITERS[best])
}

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
    #[error("`{path}` has header {}: {expected}", excerpt_names(header))]
    BadHeader {
        /// The file.
        path: PathBuf,
        /// The header as read.
        header: Vec<String>,
        /// What would be right.
        expected: String,
    },
    /// The first line is longer than [`MAX_HEADER_BYTES`].
    #[error(
        "`{path}`: the first line is longer than {MAX_HEADER_BYTES} bytes, so it is not a header row naming channels; it starts {start}"
    )]
    HeaderTooLong {
        /// The file.
        path: PathBuf,
        /// The line's start ([`excerpt`]).
        start: String,
    },
    /// The delimiter cannot be told from the header.
    #[error("`{path}`: {reason}")]
    Delimiter {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: String,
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
    delimiter: u8,
    record: csv::StringRecord,
    rows_read: u64,
    nonfinite: Vec<u64>,
    unparsable: Vec<u64>,
    first_unparsable: Vec<Option<String>>,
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
    /// Opens a log and reads its header row (at most [`MAX_HEADER_BYTES`]), which also gives
    /// the delimiter ([`detect_delimiter`]).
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
        let mut input: Box<dyn BufRead + Send> = if gzip {
            Box::new(BufReader::with_capacity(
                READ_BUFFER_BYTES,
                MultiGzDecoder::new(buffered),
            ))
        } else {
            Box::new(buffered)
        };
        let mut line = Vec::new();
        (&mut input)
            .take(MAX_HEADER_BYTES as u64 + 1)
            .read_until(b'\n', &mut line)
            .map_err(io_err)?;
        if line.len() > MAX_HEADER_BYTES {
            let start = String::from_utf8_lossy(&line[..EXCERPT_CHARS * 4]);
            return Err(CsvLogError::HeaderTooLong {
                path,
                start: excerpt(&start),
            });
        }
        let header_bytes = line.strip_prefix(b"\xef\xbb\xbf").unwrap_or(&line);
        let delimiter =
            detect_delimiter(header_bytes).map_err(|reason| CsvLogError::Delimiter {
                path: path.clone(),
                reason,
            })?;
        let builder = || {
            let mut b = csv::ReaderBuilder::new();
            b.has_headers(false)
                .flexible(true)
                .delimiter(delimiter)
                .trim(csv::Trim::All);
            b
        };
        let mut header = csv::StringRecord::new();
        let got = builder()
            .from_reader(Cursor::new(header_bytes))
            .read_record(&mut header)
            .map_err(|e| csv_err(&path, e))?;
        if !got {
            return Err(CsvLogError::Empty { path });
        }
        let reader = builder().from_reader(Box::new(input) as Box<dyn Read + Send>);
        let channels: Vec<String> = header.iter().map(str::to_string).collect();
        if channels.iter().all(String::is_empty) {
            return Err(CsvLogError::Empty { path });
        }
        let bad = |expected: String| CsvLogError::BadHeader {
            path: path.clone(),
            header: channels.clone(),
            expected,
        };
        if let Some(i) = channels.iter().position(String::is_empty) {
            return Err(bad(format!(
                "every column needs a non-empty channel name (column {} has none)",
                i + 1
            )));
        }
        if let Some(c) = channels.iter().find(|c| c.parse::<f64>().is_ok()) {
            return Err(bad(format!(
                "the first row must name the channels (a number is not a name: {})",
                excerpt(c)
            )));
        }
        let mut seen = std::collections::HashSet::with_capacity(channels.len());
        if let Some(c) = channels.iter().find(|c| !seen.insert(c.as_str())) {
            return Err(bad(format!(
                "each channel name must appear once ({} appears twice)",
                excerpt(c)
            )));
        }
        let n = channels.len();
        Ok(Self {
            path,
            reader,
            channels,
            delimiter,
            record: csv::StringRecord::new(),
            rows_read: 0,
            nonfinite: vec![0; n],
            unparsable: vec![0; n],
            first_unparsable: vec![None; n],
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

    /// Per channel: the first cell that did not parse, as an [`excerpt`].
    pub fn first_unparsable(&self) -> &[Option<String>] {
        &self.first_unparsable
    }

    /// Indices of the channels none of whose cells read so far parsed (none before a row is
    /// read).
    pub fn unparsable_channels(&self) -> Vec<usize> {
        if self.rows_read == 0 {
            return Vec::new();
        }
        (0..self.channels.len())
            .filter(|&c| self.unparsable[c] == self.rows_read)
            .collect()
    }

    /// The delimiter found in the header row.
    pub fn delimiter(&self) -> char {
        self.delimiter as char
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
                    // The data reader starts after the header line.
                    line: self.record.position().map_or(0, |p| p.line() + 1),
                    cells: self.record.len(),
                    channels: n,
                });
            }
            let decimal_comma = self.delimiter != b',';
            for (c, cell) in self.record.iter().enumerate() {
                let v = match parse_cell(cell, decimal_comma) {
                    Some(v) => {
                        if !v.is_finite() {
                            self.nonfinite[c] += 1;
                        }
                        v
                    }
                    None => {
                        self.unparsable[c] += 1;
                        if self.first_unparsable[c].is_none() {
                            self.first_unparsable[c] = Some(excerpt(cell));
                        }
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

/// A cell as a number; with `decimal_comma`, a cell with one `,` and no `.` is read with the
/// comma as decimal point.
fn parse_cell(cell: &str, decimal_comma: bool) -> Option<f64> {
    match cell.parse::<f64>() {
        Ok(v) => Some(v),
        Err(_) if decimal_comma && !cell.contains('.') && cell.matches(',').count() == 1 => {
            cell.replacen(',', ".", 1).parse().ok()
        }
        Err(_) => None,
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
