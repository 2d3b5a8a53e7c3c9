//! The `gearcm` binary: a thin shell over [`gearcm::cli`].

use std::process::ExitCode;

fn main() -> ExitCode {
    gearcm::cli::main()
}
