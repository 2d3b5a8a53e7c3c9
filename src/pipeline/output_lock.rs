//! The lock of an output folder: one `gearcm generate` at a time writes into a folder.
//!
//! The lock is an advisory `flock` on the folder itself (no lock file is left behind), taken
//! without waiting: a second run into the same folder is refused with
//! [`GenerateError::Locked`] instead of mixing its logs and labels with the first's. The
//! operating system releases it when the process ends, however it ends.

use std::fs::{File, TryLockError};
use std::path::Path;

use super::generate::GenerateError;

/// A held lock of an output folder, released when dropped.
#[derive(Debug)]
pub struct OutputLock {
    _folder: File,
}

impl OutputLock {
    /// Locks the existing folder `path`, or says that another process holds it.
    pub fn acquire(path: &Path) -> Result<Self, GenerateError> {
        let folder_err = |source| GenerateError::Folder {
            path: path.to_path_buf(),
            source,
        };
        let folder = File::open(path).map_err(folder_err)?;
        match folder.try_lock() {
            Ok(()) => Ok(Self { _folder: folder }),
            Err(TryLockError::WouldBlock) => Err(GenerateError::Locked {
                path: path.to_path_buf(),
            }),
            Err(TryLockError::Error(e)) => Err(folder_err(e)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::OutputLock;
    use crate::pipeline::generate::GenerateError;

    #[test]
    fn a_second_lock_of_a_folder_is_refused_until_the_first_is_released() {
        let dir = std::env::temp_dir().join(format!("gearcm-lock-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let first = OutputLock::acquire(&dir).unwrap();
        // flock locks belong to the open file description: a second open is refused.
        assert!(matches!(
            OutputLock::acquire(&dir),
            Err(GenerateError::Locked { .. })
        ));
        drop(first);
        assert!(OutputLock::acquire(&dir).is_ok());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
