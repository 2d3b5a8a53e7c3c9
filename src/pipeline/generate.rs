//! sweep -> points -> logs + labels: a labelled data set from a [`SweepPlan`].
//!
//! Points run in parallel (rayon, all cores). A point that fails (bad geometry, sample rate too
//! low, unstable dynamics) is kept as a failed [`PointResult`] with its reason, gets status
//! `failed` in `labels.parquet`, and the others are still written; it is an error only when
//! every point fails. The same sweep file gives the same logs, sample for sample.

use std::path::{Path, PathBuf};

use rayon::prelude::*;

use crate::io::scenario::RunRequest;
use crate::io::sweep::SweepPlan;
use crate::io::table::TableError;

use super::labels::labels_table;
use super::simulate::{RunOutcome, Simulation};
use super::warnings::Warnings;
use super::{Progress, one_line};

/// Name of the labels table in the output folder.
pub const LABELS_FILE: &str = "labels.parquet";

/// Why a sweep gave no data set.
#[derive(Debug, thiserror::Error)]
pub enum GenerateError {
    /// The output folder cannot be made.
    #[error("cannot create the output folder {path}")]
    Folder {
        /// The folder.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The labels table cannot be written.
    #[error("writing {path}")]
    Labels {
        /// The table.
        path: PathBuf,
        /// What went wrong.
        #[source]
        source: TableError,
    },
    /// No point gave a log.
    #[error("{path}: every point of the sweep failed (see the messages above)")]
    AllFailed {
        /// The sweep file.
        path: PathBuf,
        /// Each point's log file name and reason.
        failures: Vec<(String, String)>,
    },
}

/// What one point gave.
#[derive(Debug, Clone)]
pub struct PointResult {
    /// The log's file name in the output folder (`log-0000.mcap`, ...).
    pub file: String,
    /// Its label.
    pub label: String,
    /// Its noise seed.
    pub seed: u64,
    /// The run's outcome, or why the point failed (one line).
    pub outcome: Result<RunOutcome, String>,
}

/// What a sweep gave.
#[derive(Debug, Clone)]
pub struct Generated {
    /// Name of the data set.
    pub name: String,
    /// The output folder.
    pub out: PathBuf,
    /// One result per point, in sweep order.
    pub results: Vec<PointResult>,
    /// `labels.parquet`.
    pub labels_path: PathBuf,
    /// The geometry's warnings, each once.
    pub warnings: Warnings,
}

impl Generated {
    /// The written logs (path and result), in sweep order.
    pub fn logs(&self) -> impl Iterator<Item = (PathBuf, &PointResult, &RunOutcome)> {
        self.results.iter().filter_map(|r| {
            r.outcome
                .as_ref()
                .ok()
                .map(|o| (self.out.join(&r.file), r, o))
        })
    }

    /// The failed points: file name and reason.
    pub fn failures(&self) -> impl Iterator<Item = (&str, &str)> {
        self.results.iter().filter_map(|r| {
            r.outcome
                .as_ref()
                .err()
                .map(|e| (r.file.as_str(), e.as_str()))
        })
    }
}

/// The file name of point `i`'s log.
pub fn log_name(i: usize) -> String {
    format!("log-{i:04}.mcap")
}

/// Runs `run(i, request)` for every point of `plan` in parallel, in sweep order; `Err` holds
/// the one-line reason a point failed. Also returns each point's request (`None` where the
/// point could not make one).
pub fn run_points<T: Send>(
    plan: &SweepPlan,
    progress: &Progress<'_>,
    run: impl Fn(usize, &RunRequest) -> Result<T, String> + Sync,
) -> (Vec<Result<T, String>>, Vec<Option<RunRequest>>) {
    let at = plan.path.display().to_string();
    let requests: Vec<Result<RunRequest, String>> = (0..plan.points.len())
        .map(|i| plan.request(i).map_err(|e| format!("{at}: point {i}: {e}")))
        .collect();
    let results = requests
        .par_iter()
        .enumerate()
        .map(|(i, request)| {
            let result = match request {
                Err(e) => Err(e.clone()),
                Ok(request) => run(i, request).map_err(|e| format!("point {i}: {e}")),
            };
            progress();
            result
        })
        .collect();
    (results, requests.into_iter().map(Result::ok).collect())
}

/// Checks and runs one request into a log at `out`.
pub fn simulate_to_log(request: &RunRequest, out: &Path) -> Result<RunOutcome, String> {
    let plan = request.clone().into_plan().map_err(|e| one_line(&e))?;
    let simulation = Simulation::new(&plan).map_err(|e| one_line(&e))?;
    simulation.write_log(out).map_err(|e| one_line(&e))
}

/// Runs the sweep into `out`: one MCAP log per point and `labels.parquet`.
pub fn generate(
    plan: &SweepPlan,
    out: &Path,
    progress: &Progress<'_>,
) -> Result<Generated, GenerateError> {
    std::fs::create_dir_all(out).map_err(|source| GenerateError::Folder {
        path: out.to_path_buf(),
        source,
    })?;
    let (outcomes, requests) = run_points(plan, progress, |i, request| {
        simulate_to_log(request, &out.join(log_name(i)))
    });
    let mut warnings = Warnings::default();
    let results: Vec<PointResult> = outcomes
        .into_iter()
        .enumerate()
        .map(|(i, outcome)| {
            let request = requests[i].as_ref();
            if let (Ok(o), Some(r)) = (&outcome, request) {
                warnings.add(&r.spec.name, &o.warnings);
            }
            PointResult {
                file: log_name(i),
                label: request.map_or_else(|| plan.base.file.label.clone(), |r| r.label.clone()),
                seed: plan.seed(i),
                outcome,
            }
        })
        .collect();
    let labels_path = out.join(LABELS_FILE);
    labels_table(&plan.points, &results, &requests)
        .write(&labels_path)
        .map_err(|source| GenerateError::Labels {
            path: labels_path.clone(),
            source,
        })?;
    if results.iter().all(|r| r.outcome.is_err()) {
        return Err(GenerateError::AllFailed {
            path: plan.path.clone(),
            failures: results
                .iter()
                .filter_map(|r| r.outcome.clone().err().map(|e| (r.file.clone(), e)))
                .collect(),
        });
    }
    Ok(Generated {
        name: plan.file.name.clone(),
        out: out.to_path_buf(),
        results,
        labels_path,
        warnings,
    })
}
