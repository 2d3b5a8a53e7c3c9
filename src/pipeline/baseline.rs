//! features -> baseline: the data-driven baseline of healthy feature rows, and the model-based
//! one, which simulates the as-designed pair and extracts its features in memory (no log is
//! written).

use rayon::prelude::*;

use crate::baseline::{
    Baseline, BaselineKind, BaselineOptions, BuildError, FeatureSet, GearIdentity,
};
use crate::geometry::PairSpec;
use crate::io::scenario::{LoadedScenario, RunRequest, ScenarioError};

use super::extract::{ExtractError, ExtractSettings, Extracted, LogFeatures, extract_log};
use super::simulate::{SimulateError, Simulation};
use super::warnings::Warnings;
use super::{Progress, one_line};

/// Why a baseline cannot be built.
#[derive(Debug, thiserror::Error)]
pub enum BaselineStageError {
    /// A model-based baseline of no run.
    #[error("runs = 0: a model-based baseline needs at least one simulated run")]
    NoRuns,
    /// A simulated run cannot be made.
    #[error("{path}: model-based run {run}: {reason}")]
    Run {
        /// The scenario.
        path: String,
        /// The run's index.
        run: u32,
        /// Why (one line).
        reason: String,
    },
    /// A log's features cannot be extracted.
    #[error("{file}: {reason}")]
    Extract {
        /// The log.
        file: String,
        /// Why (one line).
        reason: String,
    },
    /// The statistics cannot be built.
    #[error(transparent)]
    Build(#[from] BuildError),
}

/// The identity of a gear pair, recorded in a baseline and checked by `compare`.
pub fn gear_identity(spec: &PairSpec) -> GearIdentity {
    GearIdentity {
        name: spec.name.clone(),
        pinion_teeth: spec.pinion.teeth,
        gear_teeth: spec.gear.teeth,
    }
}

/// The simulations of a model-based baseline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelRuns {
    /// Simulated runs.
    pub runs: u32,
    /// Duration of each run (s); `None`: the scenario's.
    pub duration_s: Option<f64>,
    /// Feature window (s).
    pub window_s: f64,
    /// Speeds drawn within +- this percentage of the scenario's.
    pub speed_spread_pct: f64,
    /// Loads drawn within +- this percentage of the scenario's.
    pub load_spread_pct: f64,
}

/// Run `i` of a model-based baseline: the operating point from a low-discrepancy sequence
/// (the golden-ratio fractions of i, so the runs cover the whole band), noise seed
/// `seed + 1 + i`, label `healthy`.
fn model_run(loaded: &LoadedScenario, runs: &ModelRuns, i: u32) -> RunRequest {
    let mut request = loaded.request();
    let file = &mut request.scenario;
    let u = ((i as f64 + 0.5) * 0.618_033_988_749_895).fract() * 2.0 - 1.0;
    let v = ((i as f64 + 0.5) * 0.754_877_666_246_693).fract() * 2.0 - 1.0;
    file.operating.speed_rpm *= 1.0 + u * runs.speed_spread_pct / 100.0;
    file.operating.speed_end_rpm = None;
    file.operating.torque_nm *= 1.0 + v * runs.load_spread_pct / 100.0;
    file.signal.seed = loaded.file.signal.seed.wrapping_add(1 + i as u64);
    if let Some(d) = runs.duration_s {
        file.signal.duration_s = d;
    }
    request.label = "healthy".into();
    request.overrides = serde_json::json!({ "model_baseline_run": i });
    request
}

/// Simulates `request` and extracts its features in memory, as if its log `name` had been
/// written and read back.
pub fn simulate_features(
    request: RunRequest,
    name: &str,
    settings: &ExtractSettings,
) -> Result<(LogFeatures, super::RunOutcome), SimulateOrExtract> {
    let plan = request.into_plan()?;
    let (recording, outcome) = Simulation::new(&plan)?.record(name)?;
    let features = extract_log(&recording, settings)?;
    Ok((features, outcome))
}

/// Why a run kept in memory gave no features.
#[derive(Debug, thiserror::Error)]
pub enum SimulateOrExtract {
    /// The run's plan.
    #[error(transparent)]
    Plan(#[from] ScenarioError),
    /// The simulation.
    #[error(transparent)]
    Simulate(#[from] SimulateError),
    /// The extraction.
    #[error(transparent)]
    Extract(#[from] ExtractError),
}

/// What a model-based baseline gave.
#[derive(Debug, Clone)]
pub struct ModelBaseline {
    /// The baseline.
    pub baseline: Baseline,
    /// Feature windows it was built from.
    pub rows: usize,
    /// The geometry's warnings, each once.
    pub warnings: Warnings,
}

/// The model-based baseline of `loaded`'s as-designed pair: `runs.runs` simulations at
/// operating points spread around the scenario's, each extracted in memory, in parallel;
/// `progress` is called as each run ends.
pub fn model_baseline(
    loaded: &LoadedScenario,
    runs: &ModelRuns,
    options: BaselineOptions,
    progress: &Progress<'_>,
) -> Result<ModelBaseline, BaselineStageError> {
    if runs.runs == 0 {
        return Err(BaselineStageError::NoRuns);
    }
    let at = loaded.path.display().to_string();
    let settings = ExtractSettings::windows_of(runs.window_s);
    let names: Vec<String> = (0..runs.runs).map(|i| format!("model-{i:03}")).collect();
    let results: Vec<Result<(LogFeatures, super::RunOutcome), SimulateOrExtract>> = (0..runs.runs)
        .into_par_iter()
        .map(|i| {
            let r = simulate_features(model_run(loaded, runs, i), &names[i as usize], &settings);
            progress();
            r
        })
        .collect();
    let mut warnings = Warnings::default();
    let mut outcomes = Vec::new();
    for (i, r) in results.into_iter().enumerate() {
        match r {
            Ok((features, outcome)) => {
                warnings.add(&loaded.gear.spec.name, &outcome.warnings);
                outcomes.push(Ok(features));
            }
            Err(SimulateOrExtract::Extract(e)) => outcomes.push(Err(e)),
            Err(e) => {
                return Err(BaselineStageError::Run {
                    path: at,
                    run: i as u32,
                    reason: one_line(&e),
                });
            }
        }
    }
    let extracted = Extracted::gather(&names, outcomes);
    if let Some((file, reason)) = extracted.failed.first() {
        return Err(BaselineStageError::Extract {
            file: file.clone(),
            reason: reason.clone(),
        });
    }
    let set = FeatureSet::from_rows(&extracted.rows);
    let mut baseline = Baseline::build(
        &set,
        BaselineKind::ModelBased,
        options,
        Some(gear_identity(&loaded.gear.spec)),
        vec![at.clone()],
    )?;
    let model = &mut baseline.model;
    model.insert("scenario".into(), at);
    model.insert("runs".into(), runs.runs.to_string());
    model.insert(
        "speed_rpm".into(),
        format!(
            "{} +- {} %",
            loaded.file.operating.speed_rpm, runs.speed_spread_pct
        ),
    );
    model.insert(
        "torque_nm".into(),
        format!(
            "{} +- {} %",
            loaded.file.operating.torque_nm, runs.load_spread_pct
        ),
    );
    model.insert(
        "seeds".into(),
        format!("{} + 1 ..= {}", loaded.file.signal.seed, runs.runs),
    );
    model.insert("window_s".into(), runs.window_s.to_string());
    Ok(ModelBaseline {
        baseline,
        rows: extracted.rows.len(),
        warnings,
    })
}
