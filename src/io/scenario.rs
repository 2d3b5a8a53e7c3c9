//! Scenario files: one dynamic run (gear pair, operating point, dynamics, signal, label).
//!
//! ```toml
//! label = "healthy"
//! gear_file = "../gears/spur-22-133.toml"   # relative to the scenario file
//!
//! [operating]
//! speed_rpm = 1500.0          # pinion speed; with speed_end_rpm a linear ramp over the run
//! # speed_end_rpm = 3000.0
//! torque_nm = 500.0           # pinion (input) torque; the gear carries torque_nm z2/z1
//! # fluctuation_nm = 50.0     # optional sinusoidal fluctuation of the pinion torque
//! # fluctuation_hz = 5.0
//!
//! [dynamics]
//! damping_ratio = 0.07        # mesh damping ratio
//! friction_coeff = 0.05
//! bearing_stiffness_n_per_m = 1e10
//! bearing_damping_n_s_per_m = 1e4
//! transient_s = 0.1           # optional: DTE statistics skip this start-up time
//!
//! [signal]
//! duration_s = 2.0
//! sample_rate_hz = 50000.0
//! noise_m_per_s2 = 0.05       # RMS of the white sensor noise
//! seed = 0
//! sensor = "housing"          # optional: topic /vibration/<sensor>
//! sensor_angle_deg = 0.0      # optional: sensor direction from the line of action
//! [[signal.resonance]]        # structural modes of the transfer path, at least one
//! frequency_hz = 3000.0
//! damping_ratio = 0.05
//! modal_mass_kg = 20.0
//! ```
//!
//! Unknown keys are refused. Values are checked where they are used (the dynamics and signal
//! stages name the offending value); this module checks only what they cannot (file paths).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::config::{ConfigError, LoadedGear, load_gear_file_from};
use super::source::{Source, relative_to};

/// What can be wrong with a scenario file.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file cannot be read.
    #[error("{path}: cannot read the file: {source}")]
    Read {
        /// The scenario file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The TOML does not parse or has an unknown or missing key.
    #[error("{path}: {message}")]
    Parse {
        /// The scenario file.
        path: PathBuf,
        /// The TOML parser's message (names the key).
        message: String,
    },
    /// The gear file named by the scenario cannot be loaded.
    #[error("{path}: gear_file = \"{gear_file}\": {source}")]
    Gear {
        /// The scenario file.
        path: PathBuf,
        /// The gear file as written in the scenario.
        gear_file: String,
        /// What went wrong with it.
        #[source]
        source: Box<ConfigError>,
    },
}

/// `[operating]`: the operating point.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct OperatingConfig {
    /// Pinion speed (rpm), at the start of the run for a ramp.
    pub speed_rpm: f64,
    /// Pinion speed at the end of the run (rpm): a linear ramp over the whole duration.
    pub speed_end_rpm: Option<f64>,
    /// Pinion (input) torque (N m).
    pub torque_nm: f64,
    /// Amplitude of a sinusoidal fluctuation of the pinion torque (N m), default 0.
    #[serde(default)]
    pub fluctuation_nm: f64,
    /// Frequency of the fluctuation (Hz), default 0.
    #[serde(default)]
    pub fluctuation_hz: f64,
}

/// `[dynamics]`: parameters of the 6-DOF model.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DynamicsConfig {
    /// Mesh damping ratio zeta (dimensionless).
    pub damping_ratio: f64,
    /// Flank friction coefficient mu (dimensionless).
    pub friction_coeff: f64,
    /// Bearing stiffness of both gears, each direction (N/m).
    pub bearing_stiffness_n_per_m: f64,
    /// Bearing damping of both gears, each direction (N s/m).
    pub bearing_damping_n_s_per_m: f64,
    /// Start-up time skipped by the DTE statistics (s), default 0.1 s.
    #[serde(default = "default_transient_s")]
    pub transient_s: f64,
}

fn default_transient_s() -> f64 {
    0.1
}

/// `[[signal.resonance]]`: one structural mode of the transfer path.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ResonanceConfig {
    /// Natural frequency (Hz).
    pub frequency_hz: f64,
    /// Modal damping ratio (dimensionless).
    pub damping_ratio: f64,
    /// Modal mass seen at the sensor (kg).
    pub modal_mass_kg: f64,
}

/// `[signal]`: what is recorded and how.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SignalConfig {
    /// Length of the run (s).
    pub duration_s: f64,
    /// Sample rate of every channel (Hz).
    pub sample_rate_hz: f64,
    /// RMS of the white sensor noise (m/s^2).
    pub noise_m_per_s2: f64,
    /// Seed of the run's random numbers.
    pub seed: u64,
    /// Sensor name: the vibration topic is `/vibration/<sensor>` (default `housing`).
    #[serde(default = "default_sensor")]
    pub sensor: String,
    /// Sensor direction on the pinion bearing housing from the line of action (deg).
    #[serde(default)]
    pub sensor_angle_deg: f64,
    /// Structural modes of the transfer path.
    pub resonance: Vec<ResonanceConfig>,
}

fn default_sensor() -> String {
    "housing".to_string()
}

/// A whole scenario file.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// The run's label (`healthy`, `root_crack`, ...), written into the log.
    pub label: String,
    /// The gear pair file, relative to the scenario file.
    pub gear_file: String,
    /// Operating point.
    pub operating: OperatingConfig,
    /// Dynamic parameters.
    pub dynamics: DynamicsConfig,
    /// Signal settings.
    pub signal: SignalConfig,
}

/// A scenario read from disk, with its gear file.
#[derive(Debug, Clone)]
pub struct LoadedScenario {
    /// The scenario file.
    pub path: PathBuf,
    /// Its text (written into the log's metadata).
    pub text: String,
    /// Its content.
    pub file: ScenarioFile,
    /// The gear pair file it names.
    pub gear: LoadedGear,
}

/// Parses a scenario's text (`path` is used in messages and to resolve `gear_file`) and loads
/// its gear file from `source`.
pub fn parse_scenario(
    source: Source,
    text: &str,
    path: &Path,
) -> Result<LoadedScenario, ScenarioError> {
    let file: ScenarioFile = toml::from_str(text).map_err(|e| ScenarioError::Parse {
        path: path.to_path_buf(),
        message: e.to_string().trim_end().replace('\n', " "),
    })?;
    let gear_path = relative_to(path, &file.gear_file);
    let gear = load_gear_file_from(source, &gear_path).map_err(|source| ScenarioError::Gear {
        path: path.to_path_buf(),
        gear_file: file.gear_file.clone(),
        source: Box::new(source),
    })?;
    Ok(LoadedScenario {
        path: path.to_path_buf(),
        text: text.to_string(),
        file,
        gear,
    })
}

/// Reads a scenario file and the gear file it names.
pub fn load_scenario(path: &Path) -> Result<LoadedScenario, ScenarioError> {
    load_scenario_from(Source::Files, path)
}

/// Reads a scenario file of `source` (the file system or the bundled datasets) and the gear
/// file it names, from the same source.
pub fn load_scenario_from(source: Source, path: &Path) -> Result<LoadedScenario, ScenarioError> {
    let text = source
        .read_to_string(path)
        .map_err(|e| ScenarioError::Read {
            path: path.to_path_buf(),
            source: e,
        })?;
    parse_scenario(source, &text, path)
}
