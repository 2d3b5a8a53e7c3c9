//! The command-line interface: argument parsing, output formatting and exit codes.
//!
//! Exit codes: 0 ok, 1 `compare` found a flag at or above `--fail-on`, 2 an error (a one-line
//! reason on stderr naming the file and the value), 130 and 143 stopped by SIGINT and SIGTERM
//! (the temporaries removed, see `signals`). With `--json` a command prints exactly one
//! JSON object on stdout; logs and progress go to stderr. Commands print through `output`
//! (`outln!`, `errln!`), so a reader that closes the pipe early ends the output quietly.

#[macro_use]
mod output;

mod baseline;
mod common;
mod compare;
mod datasets;
mod demo;
mod design;
mod features;
mod generate;
mod merge;
mod modes;
mod phasing;
mod report;
mod serve;
mod shard;
mod signals;
mod simulate;
mod stiffness;
mod study;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// gearcm: gearbox condition monitoring built on gear physics.
#[derive(Debug, Parser)]
#[command(
    name = "gearcm",
    version,
    about = "Gearbox condition monitoring built on gear physics",
    long_about = "gearcm models the mesh of a spur gear pair (involute geometry with profile shift, \
rack-generated fillets, relief and crowning, tooth faults) and computes its time-varying mesh \
stiffness by the potential-energy method.",
    after_help = "Examples:\n  gearcm stiffness --gear datasets/gears/spur-22-133.toml\n  \
gearcm stiffness --gear datasets/gears/spur-22-133.toml --pinion-shift 0.3 --out k.csv\n  \
gearcm stiffness --gear datasets/gears/spur-22-133-cracked.toml --revolution --json\n  \
gearcm study shift --gear datasets/gears/spur-22-133.toml\n  \
gearcm simulate --scenario datasets/scenarios/seed000-healthy.toml --out healthy.mcap\n  \
gearcm generate --sweep datasets/sweeps/small.toml --out data/small\n  \
gearcm features healthy.mcap --out features.parquet\n  \
gearcm baseline features.parquet --out baseline.json\n  \
gearcm features logs --shard-index 0 --shard-count 4 --out lake\n  \
gearcm merge lake && gearcm baseline lake/features --out baseline.json\n  \
gearcm compare run.mcap --baseline baseline.json --out flags.parquet --fail-on danger\n  \
gearcm report run.mcap --baseline baseline.json --out report.html\n  \
gearcm demo\n  \
gearcm datasets export my-datasets\n  \
gearcm design slip --gear datasets/gears/seed001-sun-planet.toml\n  \
gearcm modes --system datasets/systems/seed001-star-modal.toml\n  \
gearcm phasing --system datasets/systems/seed001-star.toml"
)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Print exactly one JSON object on stdout (messages go to stderr).
    #[arg(long, global = true)]
    json: bool,
    /// More log output on stderr (-v info, -vv debug).
    #[arg(short, long, global = true, action = clap::ArgAction::Count)]
    verbose: u8,
    /// Worker threads for the commands that run files or points in parallel (generate,
    /// features, baseline, compare, report); default: one per core. Outputs do not depend on
    /// it (e.g. `gearcm --threads 1 generate --sweep S --out D`).
    #[arg(long, global = true, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=1024))]
    threads: Option<u16>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Mesh stiffness over one mesh period or one revolution.
    Stiffness(stiffness::Args),
    /// Feature table of MCAP or CSV logs, one row per (file, channel, window).
    Features(features::Args),
    /// Parameter studies that reproduce the source papers' tables.
    Study(study::Args),
    /// One dynamic run of a scenario, streamed to an MCAP log.
    Simulate(simulate::Args),
    /// A labelled data set: many simulated logs plus labels.parquet.
    Generate(generate::Args),
    /// Healthy baseline from feature tables (data-driven) or simulations (model-based).
    Baseline(baseline::Args),
    /// Checks a sharded run's lake: every shard's _SUCCESS marker and files.
    Merge(merge::Args),
    /// Logs or feature tables against a baseline: flags, status, score and diagnosis.
    Compare(compare::Args),
    /// Self-contained HTML report of logs against a baseline.
    Report(report::Args),
    /// The whole pipeline on the bundled defaults: fleet, baseline, compare, report.
    Demo(demo::Args),
    /// The bundled gear files, scenarios and sweeps: `export DIR` writes them out.
    Datasets(datasets::Args),
    /// Design calculators of seed 001 on a gear file: specific sliding and heat flux,
    /// modification amounts.
    Design(design::Args),
    /// Natural frequencies and mode families of a gear train (system file).
    Modes(modes::Args),
    /// Mesh phases of a train's planets (system file with gear files).
    Phasing(phasing::Args),
    /// Run the condition-monitoring service: watch an inbox, keep verdicts current, write the lake, answer on HTTP.
    Serve(serve::Args),
}

/// An error for the user: the message names the file and the value.
pub(crate) type CliResult<T> = Result<T, anyhow::Error>;

/// Prints a JSON object on stdout (the one line `--json` promises).
pub(crate) fn print_json(value: &serde_json::Value) {
    outln!("{value}");
}

/// Runs the command line and returns the process exit status.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // Help and version (status 0) or a usage error (status 2). A closed pipe under
            // `gearcm --help | head -1` is nothing to report.
            let _ = e.print();
            return ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2));
        }
    };
    init_tracing(cli.verbose);
    if let Some(threads) = cli.threads
        && let Err(e) = rayon::ThreadPoolBuilder::new()
            .num_threads(usize::from(threads))
            .build_global()
    {
        errln!("error: --threads {threads}: {e}");
        return ExitCode::from(2);
    }
    // The service handles its own signals (drain on the first, reload on SIGHUP).
    if !matches!(cli.command, Command::Serve(_))
        && let Err(e) = signals::install()
    {
        // Without the handler an interrupt may leave temporaries; the command still runs.
        tracing::warn!("cannot handle SIGINT/SIGTERM: {e}");
    }
    let result = match &cli.command {
        Command::Stiffness(args) => stiffness::run(args, cli.json),
        Command::Study(args) => study::run(args, cli.json),
        Command::Simulate(args) => simulate::run(args, cli.json),
        Command::Generate(args) => generate::run(args, cli.json),
        Command::Features(args) => features::run(args, cli.json),
        Command::Baseline(args) => baseline::run(args, cli.json),
        Command::Merge(args) => merge::run(args, cli.json),
        Command::Compare(args) => compare::run(args, cli.json),
        Command::Report(args) => report::run(args, cli.json),
        Command::Demo(args) => demo::run(args, cli.json),
        Command::Datasets(args) => datasets::run(args, cli.json),
        Command::Design(args) => design::run(args, cli.json),
        Command::Modes(args) => modes::run(args, cli.json),
        Command::Phasing(args) => phasing::run(args, cli.json),
        Command::Serve(args) => serve::run(args),
    };
    let code = match result {
        Ok(code) => code,
        Err(e) => {
            // One line: the chain of contexts, outermost first.
            errln!("error: {}", crate::pipeline::one_line(e.as_ref()));
            2
        }
    };
    if let Some(e) = output::stdout_error() {
        errln!("error: writing the standard output: {e}");
        return ExitCode::from(2);
    }
    ExitCode::from(u8::try_from(code).unwrap_or(2))
}

fn init_tracing(verbose: u8) {
    let level = match verbose {
        0 => "warn",
        1 => "info",
        _ => "debug",
    };
    let filter = tracing_subscriber::EnvFilter::try_from_env("GEARCM_LOG")
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new(level));
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_ansi(std::io::IsTerminal::is_terminal(&std::io::stderr()))
        .with_target(false)
        .try_init();
}

/// Says each of a command's geometry warnings once, on stderr.
pub(crate) fn say_warnings(warnings: &crate::pipeline::Warnings) {
    for w in warnings.iter() {
        tracing::warn!(code = %w.code, "{}", w.message);
    }
}
