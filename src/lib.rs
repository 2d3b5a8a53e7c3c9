//! gearcm: gearbox condition monitoring built on gear physics.
//!
//! The modules are the stages of the pipeline and depend on each other in one direction only:
//!
//! ```text
//! geometry -> stiffness -> dynamics -> signal -> spectrum -> features -> baseline -> flags -> report
//! ```
//!
//! `io` (TOML configs, CSV, Parquet, MCAP) and `cli` sit at the edges. Everything inside the
//! numeric modules is SI (m, kg, s, N, N/m, rad, Hz); configuration files use engineering units
//! with a unit suffix on each key (`module_mm`, `speed_rpm`); [`units`] converts between the two.
//! [`range`] holds the input checks (finite, positive, within a range) the numeric stages share.

pub mod baseline;
pub mod cli;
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

/// The version written into every generated file's metadata.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
