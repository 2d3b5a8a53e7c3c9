//! gearcm: gearbox condition monitoring built on gear physics.
//!
//! The modules are the stages of the pipeline and depend on each other in one direction only:
//!
//! ```text
//! geometry -> stiffness -> dynamics -> signal -> spectrum -> features -> baseline -> flags -> report
//! ```
//!
//! `io` (TOML configs, CSV, Parquet, MCAP), `cli` and [`serve`] (the service: sources, lake sink,
//! HTTP) sit at the edges. Everything inside the
//! numeric modules is SI (m, kg, s, N, N/m, rad, Hz); configuration files use engineering units
//! with a unit suffix on each key (`module_mm`, `speed_rpm`); [`units`] converts between the two.
//! [`range`] holds the input checks (finite, positive, within a range) the numeric stages share.
//! [`pipeline`] is the one module that knows the order of the stages; each stage can be run from
//! Rust without the command line.
//!
//! # Quick start
//!
//! One second of the seed 000 pair simulated, its features extracted and compared with a
//! baseline of two other healthy seconds, all in memory:
//!
//! ```
//! use std::path::Path;
//!
//! use gearcm::baseline::{Baseline, BaselineKind, BaselineOptions, FeatureSet};
//! use gearcm::flags::CompareOptions;
//! use gearcm::io::scenario::load_scenario;
//! use gearcm::pipeline::Simulation;
//! use gearcm::pipeline::compare::verdicts;
//! use gearcm::pipeline::extract::{ExtractSettings, extract_log};
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("datasets/scenarios/seed000-healthy.toml");
//! let loaded = load_scenario(&scenario)?;
//! let windows = ExtractSettings::windows_of(0.25);
//!
//! // scenario -> plan -> simulate -> windows -> features, for noise seeds 1, 2 and 3.
//! let features = |seed: u64| -> Result<FeatureSet, Box<dyn std::error::Error>> {
//!     let mut run = loaded.request();
//!     run.scenario.signal.duration_s = 1.0;
//!     run.scenario.signal.seed = seed;
//!     let (recording, _dte) = Simulation::new(&run.into_plan()?)?.record(&format!("seed-{seed}"))?;
//!     Ok(FeatureSet::from_rows(&extract_log(&recording, &windows)?.rows))
//! };
//! let mut healthy = features(1)?;
//! healthy.merge(features(2)?);
//!
//! // features -> baseline
//! let baseline = Baseline::build(
//!     &healthy,
//!     BaselineKind::DataDriven,
//!     BaselineOptions::default(),
//!     None,
//!     vec!["seeds 1 and 2".into()],
//! )?;
//! assert_eq!(baseline.windows, 8); // 2 runs of 1 s in windows of 0.25 s
//!
//! // features + baseline -> verdicts
//! let judged = verdicts(&features(3)?, Vec::new(), &baseline, &CompareOptions::default());
//! assert_eq!(judged.len(), 1);
//! assert!(judged[0].analysed && judged[0].score.is_finite());
//! # Ok(())
//! # }
//! ```

pub mod baseline;
pub mod cli;
pub mod design;
pub mod dynamics;
pub mod features;
pub mod flags;
pub mod geometry;
pub mod range;
pub mod report;
pub mod signal;
pub mod spectrum;
pub mod stiffness;
pub mod units;

pub mod io;
pub mod pipeline;
pub mod serve;

pub mod validation;

/// The version written into every generated file's metadata.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
