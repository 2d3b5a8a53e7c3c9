//! Gear-pair files (TOML, engineering units with unit-suffixed keys) and their conversion to
//! the SI [`PairSpec`] the library works with.
//!
//! Unknown keys are errors (a misspelt key must not silently fall back to a default).

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::fault::FaultConfig;
use super::source::Source;
use crate::geometry::{GearSpec, LeadCrowning, Material, PairSpec, Relief, RootModel};
use crate::units::{m_from_mm, m_from_um, rad_from_deg};

/// Why a configuration file cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The file cannot be read.
    #[error("{path}: cannot read the file: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The TOML is malformed or has unknown or mistyped keys.
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// What the parser said (names the key and line).
        message: String,
    },
    /// A value is not acceptable.
    #[error("{path}: {key} = {value}: {expected}")]
    Value {
        /// The file.
        path: PathBuf,
        /// The key.
        key: String,
        /// The offending value as written.
        value: String,
        /// What would be right.
        expected: String,
    },
}

/// `[pair]` of a gear file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PairConfig {
    /// Module (mm); the normal module for helical gears.
    pub module_mm: f64,
    /// Pressure angle (deg).
    pub pressure_angle_deg: f64,
    /// Face width (mm).
    pub face_width_mm: f64,
    /// Addendum coefficient of the basic rack.
    #[serde(default = "one")]
    pub addendum_coeff: f64,
    /// Clearance coefficient of the basic rack.
    #[serde(default = "quarter")]
    pub clearance_coeff: f64,
    /// Helix angle (deg); only 0 (spur) is modelled.
    #[serde(default)]
    pub helix_angle_deg: f64,
    /// Herringbone gear (not modelled yet).
    #[serde(default)]
    pub herringbone: bool,
    /// Groove width of a herringbone gear (mm).
    pub groove_width_mm: Option<f64>,
    /// Rack tip radius as a multiple of the module (default: the largest that fits).
    pub cutter_tip_radius_coeff: Option<f64>,
    /// Apply tip shortening (default false).
    #[serde(default)]
    pub tip_shortening: bool,
    /// Fillet model: `trochoid` (default) or `straight_below_base`.
    #[serde(default)]
    pub root_model: RootModel,
}

fn one() -> f64 {
    1.0
}
fn quarter() -> f64 {
    0.25
}
fn two() -> f64 {
    2.0
}

/// `[pinion.relief]`, `[pinion.root_relief]` (and the gear's).
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReliefConfig {
    /// Relief amount at the end of the zone (um).
    pub amount_um: f64,
    /// Length of the zone along the line of action (mm).
    pub length_mm: f64,
    /// Curve order (default 2, parabolic).
    #[serde(default = "two")]
    pub order: f64,
}

/// `[pinion.lead]` (and the gear's): lead crowning.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LeadConfig {
    /// Crowning amount at each face end (um).
    pub amount_um: f64,
    /// Length of each crowned end zone (mm); absent: the whole face from its centre.
    pub length_mm: Option<f64>,
    /// Curve order (default 2).
    #[serde(default = "two")]
    pub order: f64,
    /// Circular arc instead of a power law.
    #[serde(default)]
    pub circular_arc: bool,
}

/// `[pinion]` / `[gear]` of a gear file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearConfig {
    /// Number of teeth.
    pub teeth: u32,
    /// Shift coefficient.
    #[serde(default)]
    pub shift_coeff: f64,
    /// Bore (rim inner) radius (mm).
    pub bore_radius_mm: f64,
    /// Young's modulus (Pa).
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio.
    pub poisson_ratio: f64,
    /// Density (kg/m^3).
    pub density_kg_per_m3: f64,
    /// Mass (kg), derived when absent.
    pub mass_kg: Option<f64>,
    /// Polar inertia (kg m^2), derived when absent.
    pub inertia_kg_m2: Option<f64>,
    /// Tip relief.
    pub relief: Option<ReliefConfig>,
    /// Root relief.
    pub root_relief: Option<ReliefConfig>,
    /// Lead crowning.
    pub lead: Option<LeadConfig>,
}

/// A whole gear file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearFile {
    /// Name of the pair.
    pub name: String,
    /// Basic data.
    pub pair: PairConfig,
    /// Gear 1, the driving pinion.
    pub pinion: GearConfig,
    /// Gear 2.
    pub gear: GearConfig,
    /// Tooth faults.
    #[serde(default)]
    pub fault: Vec<FaultConfig>,
}

/// A gear file read from disk: its text (written into generated metadata) and its SI spec.
#[derive(Debug, Clone)]
pub struct LoadedGear {
    /// The file path.
    pub path: PathBuf,
    /// The file's text.
    pub text: String,
    /// The spec in SI units.
    pub spec: PairSpec,
}

/// Reads and converts a gear file.
pub fn load_gear_file(path: &Path) -> Result<LoadedGear, ConfigError> {
    load_gear_file_from(Source::Files, path)
}

/// Reads and converts a gear file of `source` (the file system or the bundled datasets).
pub fn load_gear_file_from(source: Source, path: &Path) -> Result<LoadedGear, ConfigError> {
    let text = source.read_to_string(path).map_err(|e| ConfigError::Read {
        path: path.to_path_buf(),
        source: e,
    })?;
    let spec = parse_gear_file(&text, path)?;
    Ok(LoadedGear {
        path: path.to_path_buf(),
        text,
        spec,
    })
}

/// Parses a gear file's text (`path` is used in messages only).
pub fn parse_gear_file(text: &str, path: &Path) -> Result<PairSpec, ConfigError> {
    let file: GearFile = toml::from_str(text).map_err(|e| ConfigError::Parse {
        path: path.to_path_buf(),
        message: e.to_string().trim_end().replace('\n', " "),
    })?;
    file.into_spec(path)
}

impl GearFile {
    /// Converts to SI and checks what the geometry cannot check (units, kinds, keys).
    pub fn into_spec(self, path: &Path) -> Result<PairSpec, ConfigError> {
        let value_err = |key: &str, value: String, expected: &str| ConfigError::Value {
            path: path.to_path_buf(),
            key: key.to_string(),
            value,
            expected: expected.to_string(),
        };
        if self.pair.helix_angle_deg != 0.0 || self.pair.herringbone {
            return Err(value_err(
                if self.pair.herringbone {
                    "pair.herringbone"
                } else {
                    "pair.helix_angle_deg"
                },
                if self.pair.herringbone {
                    "true".into()
                } else {
                    self.pair.helix_angle_deg.to_string()
                },
                "gearcm models spur pairs (helix_angle_deg = 0); helical and herringbone slicing is not built yet",
            ));
        }
        let relief = |r: Option<ReliefConfig>| {
            r.map(|r| Relief {
                amount_m: m_from_um(r.amount_um),
                length_m: m_from_mm(r.length_mm),
                order: r.order,
            })
        };
        let gear = |g: GearConfig| GearSpec {
            teeth: g.teeth,
            shift_coeff: g.shift_coeff,
            bore_radius_m: m_from_mm(g.bore_radius_mm),
            material: Material {
                youngs_modulus_pa: g.youngs_modulus_pa,
                poisson_ratio: g.poisson_ratio,
                density_kg_per_m3: g.density_kg_per_m3,
            },
            mass_kg: g.mass_kg,
            inertia_kg_m2: g.inertia_kg_m2,
            tip_relief: relief(g.relief),
            root_relief: relief(g.root_relief),
            lead: g.lead.map(|l| LeadCrowning {
                amount_m: m_from_um(l.amount_um),
                length_m: l.length_mm.map(m_from_mm),
                order: l.order,
                circular_arc: l.circular_arc,
            }),
        };
        let faults = self
            .fault
            .iter()
            .enumerate()
            .map(|(i, f)| {
                f.to_fault(&format!("fault[{i}]"))
                    .map_err(|e| value_err(&e.key, e.value, &e.expected))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(PairSpec {
            name: self.name,
            module_m: m_from_mm(self.pair.module_mm),
            pressure_angle_rad: rad_from_deg(self.pair.pressure_angle_deg),
            face_width_m: m_from_mm(self.pair.face_width_mm),
            addendum_coeff: self.pair.addendum_coeff,
            clearance_coeff: self.pair.clearance_coeff,
            cutter_tip_radius_coeff: self.pair.cutter_tip_radius_coeff,
            tip_shortening: self.pair.tip_shortening,
            root_model: self.pair.root_model,
            pinion: gear(self.pinion),
            gear: gear(self.gear),
            faults,
        })
    }
}
