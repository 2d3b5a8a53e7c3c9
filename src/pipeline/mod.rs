//! The one module that knows the order of the stages. It takes checked plans from `io` and
//! hands each stage's product to the next, in memory where it can; it knows nothing of
//! argument parsing and prints nothing (progress goes through a callback, warnings are
//! returned).
//!
//! ```text
//! scenario -> plan -> simulate               io::scenario::RunRequest::into_plan, simulate::Simulation
//!                                            (write_log to MCAP, or record in memory)
//! sweep -> points -> logs + labels           io::sweep::load_sweep, generate::generate
//! gear pair -> stiffness curve               stiffness::mesh_stiffness
//! system file -> train -> modes, phasing     train::train_modes, train::phasing_json
//! herringbone pair -> Tables 4.2-4.9          herringbone::herringbone_study
//! logs -> windows -> features                extract::extract_files / extract_log (windows, tacho)
//! features -> baseline                       baseline::model_baseline (simulated in memory)
//! logs or features + baseline -> verdicts    compare::compare_inputs, compare::verdicts
//! one log + baseline -> rows and verdict      judge::judge_file (the service's unit of work)
//! verdicts -> report and analysis logs       report::report_data, write_report, write_analysis_logs;
//!                                            flag_table::flag_table
//! ```
//!
//! `detection::detection_study` chains them all in memory (sweeps -> runs -> features ->
//! baseline -> verdicts).

pub mod baseline;
pub mod calibrate;
pub mod compare;
pub mod detection;
pub mod extract;
pub mod flag_table;
pub mod generate;
pub mod herringbone;
pub mod inputs;
pub mod judge;
pub mod labels;
mod log_thread;
pub mod manufacturing;
pub mod output_lock;
pub mod recording;
pub mod report;
pub mod shard;
pub mod shard_features;
pub mod shard_generate;
pub mod simulate;
pub mod source;
pub mod stiffness;
pub mod tacho;
pub mod train;
pub mod warnings;
pub mod windows;

pub use generate::{Generated, PointResult, generate};
pub use recording::Recording;
pub use simulate::{RunOutcome, SimulateError, Simulation};
pub use source::LogSource;
pub use warnings::Warnings;

/// Called once per finished unit of long work (a simulated point, an extracted file), from any
/// thread: a progress bar's `inc(1)`, or nothing.
pub type Progress<'a> = dyn Fn() + Sync + 'a;

/// No progress report.
pub fn no_progress() {}

/// An error and its causes on one line, outermost first, joined by `": "`. A cause whose text
/// its parent's message already ends with (`"{path}: cannot read the file: {source}"`) is said
/// once.
pub fn one_line(e: &(dyn std::error::Error + 'static)) -> String {
    let mut line = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        let text = s.to_string();
        if !line.ends_with(&text) {
            line.push_str(": ");
            line.push_str(&text);
        }
        source = s.source();
    }
    line.replace('\n', " ")
}

#[cfg(test)]
mod tests {
    use super::one_line;

    /// An error whose message quotes its cause, as `io::scenario::ScenarioError::Read` does.
    #[derive(Debug, thiserror::Error)]
    #[error("s.toml: cannot read the file: {source}")]
    struct Quoting {
        #[source]
        source: std::io::Error,
    }

    /// An error whose message leaves its cause to the chain.
    #[derive(Debug, thiserror::Error)]
    #[error("run 3")]
    struct Plain {
        #[source]
        source: Quoting,
    }

    #[test]
    fn a_cause_is_said_once_whether_or_not_its_parent_quotes_it() {
        let e = Plain {
            source: Quoting {
                source: std::io::Error::other("no such file"),
            },
        };
        // Written out by hand: each message once, outermost first.
        assert_eq!(
            one_line(&e),
            "run 3: s.toml: cannot read the file: no such file"
        );
    }
}
