//! Where gear, scenario and sweep files are read from: the file system or the datasets bundled
//! into the binary ([`super::bundled`]).
//!
//! The loaders take a [`Source`] and a path. Files name one another by paths relative to
//! themselves (a scenario's `gear_file`, a sweep's `base`); [`relative_to`] joins such a path to
//! the naming file's folder the same way for both sources, so a bundled scenario finds its
//! bundled gear file exactly as an exported copy finds the exported one.

use std::io;
use std::path::{Path, PathBuf};

use super::bundled;

/// Where the loaders read files from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Source {
    /// The file system: paths as given, relative to the working directory.
    #[default]
    Files,
    /// The bundled datasets: paths under [`bundled::ROOT`] (`datasets/gears/spur-22-133.toml`),
    /// whatever the working directory holds.
    Bundled,
}

impl Source {
    /// The text of the file at `path`.
    ///
    /// A path that names no bundled file is a [`io::ErrorKind::NotFound`] error saying so.
    pub fn read_to_string(self, path: &Path) -> io::Result<String> {
        match self {
            Source::Files => std::fs::read_to_string(path),
            Source::Bundled => bundled::get_path(path).map(str::to_string).ok_or_else(|| {
                io::Error::new(
                    io::ErrorKind::NotFound,
                    "no such bundled file (`gearcm datasets export DIR` writes out the bundled ones)",
                )
            }),
        }
    }

    /// Whether `path` names a file of this source.
    pub fn is_file(self, path: &Path) -> bool {
        match self {
            Source::Files => path.is_file(),
            Source::Bundled => bundled::get_path(path).is_some(),
        }
    }
}

/// The path that `relative`, written in the file `file`, names: `relative` joined to `file`'s
/// folder (no normalisation, so messages show the path as the user would build it).
///
/// ```
/// use std::path::Path;
/// use gearcm::io::source::relative_to;
///
/// let scenario = Path::new("datasets/scenarios/seed000-healthy.toml");
/// assert_eq!(
///     relative_to(scenario, "../gears/spur-22-133.toml"),
///     Path::new("datasets/scenarios/../gears/spur-22-133.toml")
/// );
/// assert_eq!(relative_to(Path::new("s.toml"), "g.toml"), Path::new("g.toml"));
/// ```
pub fn relative_to(file: &Path, relative: &str) -> PathBuf {
    file.parent()
        .unwrap_or_else(|| Path::new("."))
        .join(relative)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bundled_scenario_finds_its_bundled_gear_file() {
        // The bundled healthy scenario names "../gears/spur-22-133.toml" (its own text says so);
        // resolved in the bundle it is the bundled gear file, byte for byte.
        let scenario = Path::new("datasets/scenarios/seed000-healthy.toml");
        let text = Source::Bundled.read_to_string(scenario).unwrap();
        assert!(text.contains("gear_file = \"../gears/spur-22-133.toml\""));
        let gear = relative_to(scenario, "../gears/spur-22-133.toml");
        assert_eq!(
            Source::Bundled.read_to_string(&gear).unwrap(),
            bundled::get("gears/spur-22-133.toml").unwrap()
        );
    }

    #[test]
    fn a_missing_bundled_file_is_not_found() {
        let e = Source::Bundled
            .read_to_string(Path::new("datasets/gears/none.toml"))
            .unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::NotFound);
        assert!(!Source::Bundled.is_file(Path::new("datasets/gears/none.toml")));
        assert!(Source::Bundled.is_file(Path::new("datasets/sweeps/demo-fleet.toml")));
    }
}
