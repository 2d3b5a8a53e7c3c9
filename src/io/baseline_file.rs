//! Baseline files: a [`Baseline`] as pretty JSON, written atomically and read back with its
//! schema version checked, no key it does not know (serde's message names the key and the
//! line) and its values validated ([`Baseline::validate`]).

use std::path::{Path, PathBuf};

use crate::baseline::{BASELINE_SCHEMA_VERSION, Baseline};

/// Why a baseline file cannot be written or used.
#[derive(Debug, thiserror::Error)]
pub enum BaselineFileError {
    /// The file cannot be read.
    #[error("{path}: cannot read")]
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The file cannot be written.
    #[error("writing {path}")]
    Write {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        #[source]
        source: super::atomic::AtomicError,
    },
    /// Not JSON, or not a baseline.
    #[error("{path}: {what}")]
    Json {
        /// The file.
        path: PathBuf,
        /// `not JSON`, `not a gearcm baseline`.
        what: &'static str,
        /// The parser's error.
        #[source]
        source: serde_json::Error,
    },
    /// A baseline of another layout.
    #[error(
        "{path}: baseline schema_version {found}, this gearcm reads version {BASELINE_SCHEMA_VERSION}: rebuild it with `gearcm baseline`"
    )]
    Version {
        /// The file.
        path: PathBuf,
        /// The version it has.
        found: u64,
    },
    /// No `schema_version` key.
    #[error("{path}: no schema_version: not a gearcm baseline")]
    NoVersion {
        /// The file.
        path: PathBuf,
    },
    /// A value that cannot be right (a deleted feature, a negative MAD, ...).
    #[error("{path}: {source}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// The key, the value and what is expected.
        #[source]
        source: crate::baseline::Invalid,
    },
    /// No operating bin.
    #[error("{path}: the baseline has no operating bin")]
    Empty {
        /// The file.
        path: PathBuf,
    },
}

/// Writes a baseline as pretty JSON (with a final newline), atomically; returns the path.
pub fn write_baseline(b: &Baseline, out: &Path) -> Result<PathBuf, BaselineFileError> {
    let mut text = serde_json::to_string_pretty(b).map_err(|source| BaselineFileError::Json {
        path: out.to_path_buf(),
        what: "serialising the baseline",
        source,
    })?;
    text.push('\n');
    super::atomic::write_bytes(out, text.as_bytes()).map_err(|source| BaselineFileError::Write {
        path: out.to_path_buf(),
        source,
    })
}

/// Reads and checks a baseline: JSON, schema version, keys, values.
pub fn read_baseline(path: &Path) -> Result<Baseline, BaselineFileError> {
    let text = std::fs::read_to_string(path).map_err(|source| BaselineFileError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let json = |what| {
        let path = path.to_path_buf();
        move |source| BaselineFileError::Json { path, what, source }
    };
    let value: serde_json::Value = serde_json::from_str(&text).map_err(json("not JSON"))?;
    match value.get("schema_version").and_then(|v| v.as_u64()) {
        Some(v) if v == BASELINE_SCHEMA_VERSION => {}
        Some(found) => {
            return Err(BaselineFileError::Version {
                path: path.to_path_buf(),
                found,
            });
        }
        None => {
            return Err(BaselineFileError::NoVersion {
                path: path.to_path_buf(),
            });
        }
    }
    let b: Baseline = serde_json::from_value(value).map_err(json("not a gearcm baseline"))?;
    if b.bins.is_empty() {
        return Err(BaselineFileError::Empty {
            path: path.to_path_buf(),
        });
    }
    b.validate().map_err(|source| BaselineFileError::Invalid {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(b)
}
