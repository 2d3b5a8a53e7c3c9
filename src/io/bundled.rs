//! The datasets compiled into the binary: every gear file, scenario and sweep of the source
//! tree's `datasets/` folder, the manifest of the GFD files (`gfd/manifest.csv`) and the
//! array-job templates (`jobs/`: Slurm batch scripts, Kubernetes Indexed Jobs).
//!
//! With them `gearcm demo` runs from any directory (an installed binary has no checkout next to
//! it), and `gearcm datasets export DIR` writes them out as a starting point for one's own.
//! Files are named by their path relative to `datasets/` (`gears/spur-22-133.toml`), with `/`
//! as the separator. A test checks that [`FILES`] lists exactly the files of that folder, so the
//! bundle cannot drift from it.
//!
//! Scenarios name their gear file and sweeps their base scenario by a path relative to
//! themselves; [`get_path`] resolves such joined paths (`datasets/sweeps/../scenarios/x.toml`)
//! inside the bundle as the file system would resolve them in an exported copy.

use std::path::{Component, Path, PathBuf};

use super::atomic::{AtomicError, write_bytes};

/// The folder the bundled files appear under in paths and messages: a bundled file is shown as
/// `datasets/<name>`, the path it has in the source tree.
pub const ROOT: &str = "datasets";

/// `(name, text)` pairs of the files under `datasets/`, each compiled in with `include_str!`.
macro_rules! bundle {
    ($($name:literal),* $(,)?) => {
        &[$(($name, include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/datasets/", $name)))),*]
    };
}

/// Every bundled file: its name relative to `datasets/` and its text, sorted by name.
pub const FILES: &[(&str, &str)] = bundle![
    "gears/fzg-c-16-24.toml",
    "gears/hcr-40-60.toml",
    "gears/seed001-planet-ring-unmodified.toml",
    "gears/seed001-planet-ring.toml",
    "gears/seed001-sun-planet-table43.toml",
    "gears/seed001-sun-planet-unmodified.toml",
    "gears/seed001-sun-planet.toml",
    "gears/spur-19-48.toml",
    "gears/spur-22-133-broken.toml",
    "gears/spur-22-133-cracked.toml",
    "gears/spur-22-133-relief.toml",
    "gears/spur-22-133-spall.toml",
    "gears/spur-22-133.toml",
    "gfd/manifest.csv",
    "jobs/kubernetes/features-job.yaml",
    "jobs/kubernetes/generate-job.yaml",
    "jobs/kubernetes/reduce-job.yaml",
    "jobs/slurm/features.sbatch",
    "jobs/slurm/generate.sbatch",
    "jobs/slurm/reduce.sbatch",
    "scenarios/seed000-broken.toml",
    "scenarios/seed000-crack-2mm.toml",
    "scenarios/seed000-healthy-1480rpm.toml",
    "scenarios/seed000-healthy-1523rpm.toml",
    "scenarios/seed000-healthy.toml",
    "scenarios/seed000-spall.toml",
    "sweeps/crack-spall-spread.toml",
    "sweeps/demo-faults.toml",
    "sweeps/demo-fleet.toml",
    "sweeps/demo-mods.toml",
    "sweeps/seed000-faults.toml",
    "sweeps/seed000-random.toml",
    "sweeps/seed000-shift.toml",
    "sweeps/small.toml",
    "systems/lin-parker-1999.toml",
    "systems/seed001-star-modal.toml",
    "systems/seed001-star-unmodified.toml",
    "systems/seed001-star.toml",
];

/// The text of the bundled file `name` (relative to `datasets/`, e.g. `gears/spur-22-133.toml`).
pub fn get(name: &str) -> Option<&'static str> {
    FILES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, text)| *text)
}

/// The text of the bundled file at `path`, a path under [`ROOT`] that may hold `.` and `..`
/// (`datasets/sweeps/../scenarios/seed000-healthy.toml`); `None` when no bundled file is there.
///
/// ```
/// use std::path::Path;
/// use gearcm::io::bundled::get_path;
///
/// let via_sweep = Path::new("datasets/sweeps/../scenarios/seed000-healthy.toml");
/// assert!(get_path(via_sweep).is_some());
/// assert!(get_path(Path::new("datasets/scenarios/no-such.toml")).is_none());
/// assert!(get_path(Path::new("scenarios/seed000-healthy.toml")).is_none()); // not under ROOT
/// ```
pub fn get_path(path: &Path) -> Option<&'static str> {
    let mut parts: Vec<&str> = Vec::new();
    for c in path.components() {
        match c {
            Component::Normal(part) => parts.push(part.to_str()?),
            Component::CurDir => {}
            // `..` above the root leaves the bundle.
            Component::ParentDir => {
                parts.pop()?;
            }
            Component::RootDir | Component::Prefix(_) => return None,
        }
    }
    match parts.split_first() {
        Some((&root, rest)) if root == ROOT => get(&rest.join("/")),
        _ => None,
    }
}

/// Why the bundled files cannot be exported.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// Files to be written exist already and overwriting is off; nothing was written.
    #[error(
        "{first} already exists ({count} of the {total} files to export do); nothing was written",
        first = .existing[0].display(),
        count = .existing.len(),
        total = FILES.len()
    )]
    Exists {
        /// The files that exist, in bundle order (never empty).
        existing: Vec<PathBuf>,
    },
    /// A folder cannot be created.
    #[error("cannot create the folder {path}: {source}")]
    CreateDir {
        /// The folder.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A file cannot be written.
    #[error(transparent)]
    Write(#[from] AtomicError),
}

/// Writes every bundled file into `dir` under its name (`dir/gears/spur-22-133.toml`, ...),
/// creating the folders, each file atomically. Returns the paths written, in [`FILES`] order.
///
/// Unless `overwrite`, existing files are an [`ExportError::Exists`] checked before anything is
/// written, so a refused export leaves `dir` as it was. The exported folder reads as the bundle
/// does: its scenarios and sweeps name each other by the same relative paths.
pub fn export(dir: &Path, overwrite: bool) -> Result<Vec<PathBuf>, ExportError> {
    let paths: Vec<PathBuf> = FILES.iter().map(|(name, _)| dir.join(name)).collect();
    if !overwrite {
        let existing: Vec<PathBuf> = paths.iter().filter(|p| p.exists()).cloned().collect();
        if !existing.is_empty() {
            return Err(ExportError::Exists { existing });
        }
    }
    for (path, (_, text)) in paths.iter().zip(FILES) {
        if let Some(folder) = path.parent() {
            std::fs::create_dir_all(folder).map_err(|source| ExportError::CreateDir {
                path: folder.to_path_buf(),
                source,
            })?;
        }
        write_bytes(path, text.as_bytes())?;
    }
    Ok(paths)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn export_refuses_existing_files_unless_overwriting() {
        let dir = std::env::temp_dir().join(format!("gearcm-bundle-export-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        // One file of the user's own where the export would put the small sweep.
        std::fs::create_dir_all(dir.join("sweeps")).unwrap();
        let own = dir.join("sweeps/small.toml");
        std::fs::write(&own, "mine").unwrap();
        match export(&dir, false) {
            Err(ExportError::Exists { existing }) => assert_eq!(existing, [own.as_path()]),
            other => panic!("expected Exists, got {other:?}"),
        }
        // Refused before writing: the folder holds only the user's file.
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
        assert_eq!(std::fs::read_dir(dir.join("sweeps")).unwrap().count(), 1);
        assert_eq!(std::fs::read_to_string(&own).unwrap(), "mine");
        let written = export(&dir, true).unwrap();
        assert_eq!(written.len(), FILES.len());
        assert_eq!(
            std::fs::read_to_string(&own).unwrap(),
            get("sweeps/small.toml").unwrap()
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn relative_paths_resolve_as_in_the_file_system() {
        assert_eq!(
            get_path(Path::new("datasets/scenarios/../gears/./spur-22-133.toml")),
            get("gears/spur-22-133.toml")
        );
        assert!(get("gears/spur-22-133.toml").is_some());
        // `..` that climbs out of datasets/ and back in is out of the bundle, as an exported
        // copy in another folder would be.
        assert!(get_path(Path::new("../datasets/gears/spur-22-133.toml")).is_none());
        assert!(get_path(Path::new("datasets/../../datasets/gears/spur-22-133.toml")).is_none());
        assert!(get_path(Path::new("/datasets/gears/spur-22-133.toml")).is_none());
    }
}
