//! Checks on the paths of inputs and outputs before anything is opened.
//!
//! Inputs read in a batch must be regular files: opening a named pipe (FIFO) blocks until a
//! writer appears, and a device may never end, so one such input would hold up every other.
//! [`not_regular`] tells what a path is when it is not a regular file; the readers refuse it
//! before opening it. [`same_file`] tells whether an output path is an input (through links
//! too), so a command can refuse to write over what it reads.

use std::path::Path;

/// `None` when `path` is a regular file (through symbolic links) or does not exist (the
/// reader's own error names that); else what it is: `named pipe (FIFO)`, `folder`, `socket`,
/// `character device`, `block device` or `not a regular file`.
pub fn not_regular(path: &Path) -> Option<String> {
    let meta = std::fs::metadata(path).ok()?;
    let kind = meta.file_type();
    if kind.is_file() {
        return None;
    }
    Some(describe(&kind).to_string())
}

/// Whether `a` and `b` name the same existing file: the same device and inode on Unix (hard
/// and symbolic links included), the same canonical path elsewhere. `false` when either does
/// not exist.
pub fn same_file(a: &Path, b: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        match (std::fs::metadata(a), std::fs::metadata(b)) {
            (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
            _ => false,
        }
    }
    #[cfg(not(unix))]
    {
        match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
            (Ok(x), Ok(y)) => x == y,
            _ => false,
        }
    }
}

#[cfg(unix)]
fn describe(kind: &std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if kind.is_dir() {
        "folder"
    } else if kind.is_fifo() {
        "named pipe (FIFO)"
    } else if kind.is_socket() {
        "socket"
    } else if kind.is_char_device() {
        "character device"
    } else if kind.is_block_device() {
        "block device"
    } else {
        "not a regular file"
    }
}

#[cfg(not(unix))]
fn describe(kind: &std::fs::FileType) -> &'static str {
    if kind.is_dir() {
        "folder"
    } else {
        "not a regular file"
    }
}

#[cfg(test)]
mod tests {
    use super::{not_regular, same_file};

    #[test]
    fn a_folder_is_named_a_file_passes_and_links_are_the_same_file() {
        let dir = std::env::temp_dir().join(format!("gearcm-regular-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("a.txt");
        std::fs::write(&file, b"x").unwrap();
        assert_eq!(not_regular(&dir).as_deref(), Some("folder"));
        assert_eq!(not_regular(&file), None);
        assert_eq!(not_regular(&dir.join("missing")), None);
        // A hard link is the same file under another name; another file is not.
        let link = dir.join("b.txt");
        std::fs::hard_link(&file, &link).unwrap();
        let other = dir.join("c.txt");
        std::fs::write(&other, b"x").unwrap();
        assert!(same_file(&file, &link));
        assert!(same_file(&file, &dir.join(".").join("a.txt")));
        assert!(!same_file(&file, &other));
        assert!(!same_file(&file, &dir.join("missing")));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
