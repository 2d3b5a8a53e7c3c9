//! The command-line interface: argument parsing, output formatting and exit codes.
//!
//! Exit codes: 0 ok, 1 `compare` found a flag at or above `--fail-on`, 2 an error.

use clap::Parser;

/// gearcm: gearbox condition monitoring built on gear physics.
#[derive(Debug, Parser)]
#[command(name = "gearcm", version, about)]
pub struct Cli {}

/// Runs the command line and returns the process exit code.
pub fn main() -> i32 {
    let _cli = Cli::parse();
    0
}
