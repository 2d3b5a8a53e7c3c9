//! The inputs of a batch named once each: a path given twice, or two paths of one file (`a.mcap`
//! and `./a.mcap`, a link and its target), would give every row of that file twice, so the
//! stages read each file once and say which inputs they left out.

use std::path::{Path, PathBuf};

/// The inputs to read, in the order given, and one line per input left out as a repeat.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct UniqueInputs {
    /// Indices into the given paths of the first naming of each file.
    pub keep: Vec<usize>,
    /// One line per repeat: which input names the same file as which.
    pub repeats: Vec<String>,
}

/// The identity of a file: its canonical path where it exists, else the path as given.
fn identity(path: &Path) -> PathBuf {
    std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf())
}

/// Which of `paths` to read: each file once, at its first naming.
///
/// ```
/// use gearcm::pipeline::inputs::unique_inputs;
///
/// let inputs = unique_inputs(&["Cargo.toml", "src/../Cargo.toml", "README.md", "Cargo.toml"]);
/// assert_eq!(inputs.keep, vec![0, 2]);
/// assert_eq!(inputs.repeats.len(), 2);
/// assert!(inputs.repeats[0].starts_with("src/../Cargo.toml"));
/// ```
pub fn unique_inputs(paths: &[impl AsRef<Path>]) -> UniqueInputs {
    let mut seen: std::collections::HashMap<PathBuf, usize> = Default::default();
    let mut out = UniqueInputs::default();
    for (i, p) in paths.iter().enumerate() {
        let p = p.as_ref();
        match seen.get(&identity(p)) {
            Some(&first) => out.repeats.push(format!(
                "{} names the same file as input {} ({}): read once, its rows are not repeated",
                p.display(),
                first + 1,
                paths[first].as_ref().display()
            )),
            None => {
                seen.insert(identity(p), i);
                out.keep.push(i);
            }
        }
    }
    out
}
