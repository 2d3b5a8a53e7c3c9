//! Atomic file output: every file gearcm writes goes through [`AtomicFile`].
//!
//! The bytes go to a temporary file in the same folder as the final path (same folder, so the
//! final rename never crosses a file system), the temporary file is flushed and synced, and only
//! then renamed onto the final name. An interrupted or failed run therefore never leaves a
//! half-written file under the final name: either the old file (or none) is there, or the
//! complete new one. Dropping an [`AtomicFile`] without [`AtomicFile::commit`] removes the
//! temporary file.
//!
//! The temporary file is registered with [`super::cleanup`], so a SIGINT or SIGTERM handled by
//! the command line removes it too.
//!
//! What is not promised: that the rename itself survives a power cut (that would need an fsync
//! of the folder, which some platforms do not offer); after such a cut the final name holds the
//! old file or the new one, never a mix.

use std::fs::{self, File};
use std::io::{self, BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use thiserror::Error;

use super::cleanup::{self, Registered};

/// Size of the write buffer in front of the temporary file, in bytes.
const BUFFER_BYTES: usize = 256 * 1024;

/// How many temporary names are tried before giving up (names already taken are skipped).
const MAX_NAME_ATTEMPTS: u32 = 64;

/// Distinguishes temporary files made by one process (threads may write side by side).
static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// What went wrong while writing a file atomically. Each variant names the final path.
#[derive(Debug, Error)]
pub enum AtomicError {
    /// The final path has no file name (it is empty, `..` or ends in a separator).
    #[error("output path `{path}` has no file name: give a file path such as `out/run.mcap`")]
    NoFileName {
        /// The path as given.
        path: PathBuf,
    },
    /// The temporary file could not be created next to the final path.
    #[error(
        "cannot create temporary file `{temp_path}` for `{path}`: {source} (does the folder exist and is it writable?)"
    )]
    Create {
        /// The final path.
        path: PathBuf,
        /// The temporary file that could not be created.
        temp_path: PathBuf,
        /// The operating system's error.
        #[source]
        source: io::Error,
    },
    /// Flushing or syncing the temporary file failed (for example a full disk).
    #[error("cannot finish writing `{path}` (temporary file `{temp_path}`): {source}")]
    Flush {
        /// The final path.
        path: PathBuf,
        /// The temporary file, removed after this error.
        temp_path: PathBuf,
        /// The operating system's error.
        #[source]
        source: io::Error,
    },
    /// Renaming the temporary file onto the final name failed.
    #[error("cannot rename temporary file `{temp_path}` to `{path}`: {source}")]
    Rename {
        /// The final path.
        path: PathBuf,
        /// The temporary file, removed after this error.
        temp_path: PathBuf,
        /// The operating system's error.
        #[source]
        source: io::Error,
    },
}

/// A file being written under a temporary name, renamed onto its final name by
/// [`AtomicFile::commit`].
///
/// It implements [`Write`] and [`Seek`] (writes are buffered), so any writer of the project
/// (MCAP, Parquet, CSV, JSON, HTML) can stream into it. Dropping it without `commit` removes the
/// temporary file and leaves the final path untouched.
///
/// ```
/// use std::io::Write;
/// use gearcm::io::atomic::AtomicFile;
///
/// let dir = std::env::temp_dir().join(format!("gearcm-atomic-doc-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let path = dir.join("out.txt");
///
/// // Ok: written, then renamed onto the final name.
/// let mut file = AtomicFile::create(&path).unwrap();
/// file.write_all(b"hello").unwrap();
/// assert!(!path.exists()); // nothing under the final name before commit
/// file.commit().unwrap();
/// assert_eq!(std::fs::read(&path).unwrap(), b"hello");
///
/// // Err: the folder does not exist.
/// assert!(AtomicFile::create(dir.join("missing").join("out.txt")).is_err());
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
#[derive(Debug)]
pub struct AtomicFile {
    /// `None` once committed (or after a failed commit, when the temporary file is gone).
    inner: Option<BufWriter<File>>,
    temp_path: PathBuf,
    final_path: PathBuf,
    /// The temporary's entry in the signal-cleanup registry, dropped once it is renamed or
    /// removed.
    registered: Option<Registered>,
}

impl AtomicFile {
    /// Creates a temporary file next to `path` (same folder, hidden name
    /// `.<file name>.<pid>.<n>.tmp`). The final path is not touched until
    /// [`commit`](Self::commit).
    pub fn create(path: impl AsRef<Path>) -> Result<Self, AtomicError> {
        let final_path = path.as_ref().to_path_buf();
        let file_name = final_path
            .file_name()
            .ok_or_else(|| AtomicError::NoFileName {
                path: final_path.clone(),
            })?
            .to_string_lossy()
            .into_owned();
        let dir = match final_path.parent() {
            Some(parent) if !parent.as_os_str().is_empty() => parent.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let mut attempt = 0;
        loop {
            let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
            let temp_path = dir.join(format!(".{file_name}.{}.{n}.tmp", std::process::id()));
            match cleanup::create_file(&temp_path) {
                Ok((file, registered)) => {
                    return Ok(Self {
                        inner: Some(BufWriter::with_capacity(BUFFER_BYTES, file)),
                        temp_path,
                        final_path,
                        registered: Some(registered),
                    });
                }
                // A stale file from an earlier run of a process with the same id: try the next.
                Err(err)
                    if err.kind() == io::ErrorKind::AlreadyExists
                        && attempt + 1 < MAX_NAME_ATTEMPTS =>
                {
                    attempt += 1;
                }
                Err(source) => {
                    return Err(AtomicError::Create {
                        path: final_path,
                        temp_path,
                        source,
                    });
                }
            }
        }
    }

    /// The final path, where the file appears on [`commit`](Self::commit).
    pub fn path(&self) -> &Path {
        &self.final_path
    }

    /// The temporary path the bytes are written to until [`commit`](Self::commit).
    pub fn temp_path(&self) -> &Path {
        &self.temp_path
    }

    /// Flushes and syncs the temporary file, then renames it onto the final path (replacing a
    /// file already there). Returns the final path. On error the temporary file is removed and
    /// the final path is left as it was.
    pub fn commit(mut self) -> Result<PathBuf, AtomicError> {
        let Some(writer) = self.inner.take() else {
            // `inner` is only taken here and in `drop`, and `commit` consumes `self`.
            unreachable!("an AtomicFile is committed at most once");
        };
        let synced = writer
            .into_inner()
            .map_err(io::IntoInnerError::into_error)
            .and_then(|file| file.sync_all());
        if let Err(source) = synced {
            // The file handle is closed by now; remove the partial temporary file.
            let _ = fs::remove_file(&self.temp_path);
            self.registered = None;
            return Err(AtomicError::Flush {
                path: self.final_path.clone(),
                temp_path: self.temp_path.clone(),
                source,
            });
        }
        let renamed = fs::rename(&self.temp_path, &self.final_path);
        if let Err(source) = renamed {
            let _ = fs::remove_file(&self.temp_path);
            self.registered = None;
            return Err(AtomicError::Rename {
                path: self.final_path.clone(),
                temp_path: self.temp_path.clone(),
                source,
            });
        }
        self.registered = None;
        Ok(self.final_path.clone())
    }

    fn writer(&mut self) -> io::Result<&mut BufWriter<File>> {
        self.inner
            .as_mut()
            .ok_or_else(|| io::Error::other("atomic file already committed"))
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.writer()?.write(buf)
    }

    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        self.writer()?.write_all(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.writer()?.flush()
    }
}

impl Seek for AtomicFile {
    fn seek(&mut self, pos: SeekFrom) -> io::Result<u64> {
        self.writer()?.seek(pos)
    }

    fn stream_position(&mut self) -> io::Result<u64> {
        self.writer()?.stream_position()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if let Some(writer) = self.inner.take() {
            // Not committed: close the handle (buffered bytes are discarded with it) and remove
            // the temporary file. A failure to remove it cannot be reported from `drop`; the
            // final name is untouched either way.
            drop(writer.into_parts());
            let _ = fs::remove_file(&self.temp_path);
            self.registered = None;
        }
    }
}

/// Writes a whole file atomically: `write` streams into an [`AtomicFile`], which is committed if
/// `write` returns `Ok` and removed otherwise.
///
/// The error type only needs a conversion from [`AtomicError`], so each writer keeps its own
/// error enum.
pub fn write_with<T, E>(
    path: impl AsRef<Path>,
    write: impl FnOnce(&mut AtomicFile) -> Result<T, E>,
) -> Result<T, E>
where
    E: From<AtomicError>,
{
    let mut file = AtomicFile::create(path)?;
    let value = write(&mut file)?;
    file.commit()?;
    Ok(value)
}

/// Writes `bytes` to `path` atomically (for small outputs: JSON, HTML).
pub fn write_bytes(path: impl AsRef<Path>, bytes: &[u8]) -> Result<PathBuf, AtomicError> {
    let mut file = AtomicFile::create(path)?;
    if let Err(source) = file.write_all(bytes) {
        return Err(AtomicError::Flush {
            path: file.path().to_path_buf(),
            temp_path: file.temp_path().to_path_buf(),
            source,
        });
    }
    file.commit()
}
