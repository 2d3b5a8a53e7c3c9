//! The one module that knows the order of the stages. It takes checked plans from `io` and
//! hands each stage's product to the next, in memory where it can; it knows nothing of
//! argument parsing and prints nothing (progress goes through a callback, warnings are
//! returned).
//!
//! ```text
//! scenario -> plan -> simulate               io::scenario::RunRequest::into_plan, simulate::Simulation
//!                                            (write_log to MCAP, or record in memory)
//! sweep -> points -> logs + labels           io::sweep::load_sweep, generate::generate
//! logs -> windows -> features                extract::extract_files / extract_log (windows, tacho)
//! features -> baseline                       baseline::model_baseline (simulated in memory)
//! logs or features + baseline -> verdicts    compare::compare_inputs, compare::verdicts
//! verdicts -> report and analysis logs       report::report_data, write_report, write_analysis_logs;
//!                                            flag_table::flag_table
//! ```
//!
//! `detection::detection_study` chains them all in memory (sweeps -> runs -> features ->
//! baseline -> verdicts).

pub mod baseline;
pub mod compare;
pub mod detection;
pub mod extract;
pub mod flag_table;
pub mod generate;
pub mod labels;
pub mod recording;
pub mod report;
pub mod simulate;
pub mod source;
pub mod tacho;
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

/// An error and its causes on one line, outermost first, joined by `": "`.
pub fn one_line(e: &(dyn std::error::Error + 'static)) -> String {
    let mut parts = vec![e.to_string()];
    let mut source = e.source();
    while let Some(s) = source {
        parts.push(s.to_string());
        source = s.source();
    }
    parts.join(": ").replace('\n', " ")
}
