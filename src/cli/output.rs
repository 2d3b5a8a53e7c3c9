//! Standard output and standard error of every command, written through one place.
//!
//! A reader that stops early (`gearcm study iso | head -1`) closes the pipe, and `println!`
//! would then panic. Commands print with [`outln!`] and [`errln!`] instead. A closed stream
//! ends that stream's output quietly and the command runs on to its usual exit status (0, or 1
//! for a `compare` flag at or above `--fail-on`): every file it writes is still written, the
//! reader chose to stop reading, and a script with `set -o pipefail` keeps the verdict of
//! `compare`. (ripgrep likewise exits quietly with 0 on a closed pipe; dying of SIGPIPE,
//! status 141 in a shell, is the other convention, but it would make gearcm's 0/1/2 depend on
//! how much of the output the reader wanted.)
//!
//! Any other failure to write standard output (a full disk behind `> out.txt`) loses output
//! that was asked for: it is remembered, and [`stdout_error`] lets `main` turn it into exit 2.
//! A failure to write standard error cannot be reported anywhere and is ignored.

use std::fmt;
use std::io::{self, Write};
use std::sync::{Mutex, PoisonError};

/// What has happened to standard output so far.
#[derive(Debug)]
enum Stdout {
    /// Writable.
    Open,
    /// The reader closed the pipe: further output is dropped.
    ReaderGone,
    /// Writing failed otherwise: further output is dropped and the run ends with exit 2.
    Failed(io::Error),
}

/// The state of standard output; the lock also keeps lines of threads whole.
static STDOUT: Mutex<Stdout> = Mutex::new(Stdout::Open);

/// Prints on standard output (as `print!`) through [`write_stdout`].
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::cli::output::write_stdout(format_args!($($arg)*))
    };
}

/// Prints a line on standard output (as `println!`) through [`write_stdout`].
macro_rules! outln {
    () => {
        $crate::cli::output::write_stdout(format_args!("\n"))
    };
    ($($arg:tt)*) => {
        $crate::cli::output::write_stdout(format_args!("{}\n", format_args!($($arg)*)))
    };
}

/// Prints a line on standard error (as `eprintln!`) through [`write_stderr`].
macro_rules! errln {
    ($($arg:tt)*) => {
        $crate::cli::output::write_stderr(format_args!("{}\n", format_args!($($arg)*)))
    };
}

/// Writes to standard output and flushes; after a closed pipe or a failed write, does nothing.
pub(crate) fn write_stdout(text: fmt::Arguments<'_>) {
    let mut state = STDOUT.lock().unwrap_or_else(PoisonError::into_inner);
    if !matches!(*state, Stdout::Open) {
        return;
    }
    let mut out = io::stdout().lock();
    if let Err(e) = out.write_fmt(text).and_then(|()| out.flush()) {
        *state = if e.kind() == io::ErrorKind::BrokenPipe {
            Stdout::ReaderGone
        } else {
            Stdout::Failed(e)
        };
    }
}

/// Writes to standard error; a failed write is ignored (there is nowhere left to say it).
pub(crate) fn write_stderr(text: fmt::Arguments<'_>) {
    let _ = io::stderr().lock().write_fmt(text);
}

/// The error that stopped standard output, other than a closed pipe, if any.
pub(crate) fn stdout_error() -> Option<io::Error> {
    match &*STDOUT.lock().unwrap_or_else(PoisonError::into_inner) {
        Stdout::Failed(e) => Some(io::Error::new(e.kind(), e.to_string())),
        Stdout::Open | Stdout::ReaderGone => None,
    }
}

#[cfg(test)]
mod tests {
    /// Lines of `src/cli/` outside this file that print around this module.
    fn stray_prints() -> Vec<String> {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/cli");
        let mut found = Vec::new();
        let mut stack = vec![dir];
        while let Some(d) = stack.pop() {
            for entry in std::fs::read_dir(&d).unwrap() {
                let path = entry.unwrap().path();
                if path.is_dir() {
                    stack.push(path);
                    continue;
                }
                if path.file_name() == Some(std::ffi::OsStr::new("output.rs")) {
                    continue;
                }
                let text = std::fs::read_to_string(&path).unwrap();
                for (i, line) in text.lines().enumerate() {
                    let code = line.split("//").next().unwrap_or("");
                    if ["println!", "print!(", "eprint!(", "eprintln!"]
                        .iter()
                        .any(|m| code.contains(m))
                    {
                        found.push(format!("{}:{}: {}", path.display(), i + 1, line.trim()));
                    }
                }
            }
        }
        found
    }

    #[test]
    fn every_command_prints_through_this_module() {
        // A `println!` would panic on a closed pipe: `outln!` / `errln!` are the way to print.
        let found = stray_prints();
        assert!(
            found.is_empty(),
            "print with outln!/errln!:\n{}",
            found.join("\n")
        );
    }
}
