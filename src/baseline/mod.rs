//! Baselines: robust statistics of each feature over healthy windows, per channel and
//! operating bin.
//!
//! - `stats`: the robust statistics of one feature ([`RobustStats`]: median, MAD, quantiles);
//! - `set`: the windows of feature values the baseline is built from ([`FeatureSet`]);
//! - `star`: NA4* and FM4* against the healthy TSA variances of a bin
//!   ([`apply_star_metrics`]);
//! - `conditioned`: the healthy centre and spread of each feature as functions of the load
//!   ([`LoadModel`], built with `--condition load`);
//! - `calibration`: alert levels from the leave-one-file-out scores of the healthy files
//!   ([`Calibration`], [`alert_level`]);
//! - this module: [`Baseline::build`], the operating bins and their look-up.

mod basis;
mod calibration;
mod conditioned;
mod set;
mod star;
mod stats;
mod validate;

pub use basis::{
    ChannelBasis, FeatureBasis, RATE_REL_TOLERANCE, record_rate_hz, record_teeth,
    record_window_samples,
};
pub use calibration::{Calibration, ChannelLevels, FileScore, alert_level};
pub use conditioned::{LoadCurve, LoadModel, LoadNodes, NODE_MIN_WINDOWS, OutsideRange};
pub use set::{FeatureRecord, FeatureSet};
pub use star::{ShaftVariances, apply_star_metrics};
pub use stats::{BaselineError, MAD_TO_SIGMA, RobustStats, Z95, quantile_sorted};
pub use validate::Invalid;

use crate::features::{ColumnRole, FeatureRow, WindowFeatures};

/// Version of the baseline JSON layout; a baseline of another version is refused.
pub const BASELINE_SCHEMA_VERSION: u64 = 2;

/// Fewest windows behind an operating bin before its statistics are trusted (below it the
/// bin is kept with a warning): the MAD of fewer than ten values moves by tens of percent when
/// one value is added.
pub const DEFAULT_MIN_WINDOWS: u64 = 10;

/// Whether feature `name` gets baseline statistics: a [`ColumnRole::Measure`] column of the
/// feature row, or a column the row does not define (a feature of another table). Counts,
/// settings and identification ([`ColumnRole::Bookkeeping`], [`ColumnRole::Identification`])
/// get none.
pub fn has_statistics(name: &str) -> bool {
    FeatureRow::column(name).is_none_or(|c| c.role == ColumnRole::Measure)
}

/// How a baseline was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BaselineKind {
    /// From feature tables of healthy logs.
    DataDriven,
    /// From simulations of the as-designed pair at its operating point.
    ModelBased,
}

impl BaselineKind {
    /// The name used in outputs.
    pub fn name(self) -> &'static str {
        match self {
            BaselineKind::DataDriven => "data-driven",
            BaselineKind::ModelBased => "model-based",
        }
    }
}

/// The gear pair a baseline belongs to.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearIdentity {
    /// Name in the gear file.
    pub name: String,
    /// Pinion teeth.
    pub pinion_teeth: u32,
    /// Gear teeth.
    pub gear_teeth: u32,
}

/// Statistics of one channel in one operating bin.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OperatingBin {
    /// Channel.
    pub channel: String,
    /// Unit of the channel.
    pub unit: String,
    /// Speed bin index `round(ln f / ln(1 + w))` (None: windows without a speed).
    pub speed_bin: Option<i64>,
    /// Lowest and highest shaft frequency seen in the bin (Hz).
    pub shaft_hz_range: Option<[f64; 2]>,
    /// Median shaft frequency of the bin (Hz).
    pub shaft_hz_median: Option<f64>,
    /// Load bin index `round(load / width)` (None: loads not binned).
    pub load_bin: Option<i64>,
    /// Lowest and highest load seen in the bin (N·m).
    pub load_nm_range: Option<[f64; 2]>,
    /// Windows behind the statistics.
    pub windows: u64,
    /// Files behind the statistics.
    pub files: u64,
    /// Robust statistics per feature (features with no finite value are left out).
    pub features: std::collections::BTreeMap<String, RobustStats>,
    /// Healthy TSA variances for NA4* and FM4*.
    pub variances: ShaftVariances,
    /// The features as functions of load (`--condition load` with two or more load nodes);
    /// absent: the pooled `features` hold at every load.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub load_model: Option<LoadModel>,
}

/// Settings of [`Baseline::build`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaselineOptions {
    /// Relative width `w` of a speed bin (0.1: bins 10 % wide).
    pub speed_bin_rel_width: f64,
    /// Width of a load bin (N·m); `None`: all loads in one bin.
    pub load_bin_width_nm: Option<f64>,
    /// Windows a bin needs before its statistics are trusted.
    pub min_windows: u64,
    /// Model each bin's features as functions of the windows' `load` ([`LoadModel`]).
    pub condition_on_load: bool,
}

impl Default for BaselineOptions {
    fn default() -> Self {
        Self {
            speed_bin_rel_width: 0.1,
            load_bin_width_nm: None,
            min_windows: DEFAULT_MIN_WINDOWS,
            condition_on_load: false,
        }
    }
}

/// A baseline: per channel and operating bin, the robust statistics of every feature of
/// healthy windows. Serialised as JSON with [`BASELINE_SCHEMA_VERSION`]; reading refuses a key
/// it does not know (a misspelt or foreign key is an error, not ignored).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Baseline {
    /// Layout version ([`BASELINE_SCHEMA_VERSION`]).
    pub schema_version: u64,
    /// Data-driven or model-based.
    pub kind: BaselineKind,
    /// gearcm version that built it.
    pub gearcm_version: String,
    /// Gear pair, when known.
    pub gear: Option<GearIdentity>,
    /// What it was built from (files, or the scenario of a model-based baseline).
    pub sources: Vec<String>,
    /// Relative width of the speed bins.
    pub speed_bin_rel_width: f64,
    /// Width of the load bins (N·m), if loads are binned.
    pub load_bin_width_nm: Option<f64>,
    /// Windows a bin needs before its statistics are trusted.
    pub min_windows: u64,
    /// Total windows.
    pub windows: u64,
    /// Operating bins.
    pub bins: Vec<OperatingBin>,
    /// Stated warnings (too few windows, features with no value, ...).
    pub warnings: Vec<String>,
    /// How a model-based baseline was simulated (free-form key/value pairs).
    #[serde(default)]
    pub model: std::collections::BTreeMap<String, String>,
    /// The operating variables the bins' statistics follow (`["load"]` with `--condition
    /// load`; the range is each bin's `load_model`); absent: none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub conditioned_on: Vec<String>,
    /// Alert levels calibrated on the healthy files (`--false-alarm-rate`); absent: the
    /// fixed levels of `compare` apply.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub calibration: Option<Calibration>,
    /// What the features depend on (rate, window, tooth counts, feature set and layout):
    /// `compare` judges only windows that match it.
    pub basis: FeatureBasis,
}

/// Why a baseline cannot be built or used.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum BuildError {
    /// No window at all.
    #[error("no feature window to build a baseline from")]
    NoWindows,
    /// A setting out of range.
    #[error("{name} = {value}: {expected}")]
    Setting {
        /// Setting name.
        name: &'static str,
        /// Value given.
        value: f64,
        /// What is expected.
        expected: &'static str,
    },
    /// The windows disagree on what their features depend on.
    #[error("{0}")]
    Basis(String),
    /// The JSON is of another layout version.
    #[error(
        "baseline schema_version {found}, this gearcm reads version {expected}: rebuild the baseline with `gearcm baseline`"
    )]
    SchemaVersion {
        /// Version found.
        found: u64,
        /// Version expected.
        expected: u64,
    },
}

/// Speed bin index of shaft frequency `f_hz` for relative width `w`.
pub fn speed_bin(f_hz: f64, w: f64) -> Option<i64> {
    (f_hz.is_finite() && f_hz > 0.0).then(|| (f_hz.ln() / (1.0 + w).ln()).round() as i64)
}

/// Load bin index of `load_nm` for bin width `width_nm`.
pub fn load_bin(load_nm: Option<f64>, width_nm: Option<f64>) -> Option<i64> {
    match (load_nm, width_nm) {
        (Some(l), Some(w)) if l.is_finite() => Some((l / w).round() as i64),
        _ => None,
    }
}

fn median_of(values: impl Iterator<Item = f64>) -> Option<f64> {
    RobustStats::from_values(&values.collect::<Vec<_>>())
        .ok()
        .map(|s| s.median)
}

impl Baseline {
    /// Builds a baseline of `kind` from healthy windows.
    ///
    /// Windows are grouped by channel, speed bin and load bin; each group's features get
    /// [`RobustStats`]. The healthy TSA variances of a bin are the medians of its windows'
    /// `residual_variance`, `difference_variance` (and `_gear`); NA4* and FM4* of the healthy
    /// windows are then formed against them ([`apply_star_metrics`]) so that they too get
    /// statistics. A bin with fewer than `min_windows` windows is kept and named in
    /// `warnings`.
    pub fn build(
        set: &FeatureSet,
        kind: BaselineKind,
        options: BaselineOptions,
        gear: Option<GearIdentity>,
        sources: Vec<String>,
    ) -> Result<Baseline, BuildError> {
        let w = options.speed_bin_rel_width;
        if !(w.is_finite() && w > 0.0 && w < 1.0) {
            return Err(BuildError::Setting {
                name: "speed_bin_rel_width",
                value: w,
                expected: "a relative width between 0 and 1 (0.1 = bins 10 % wide)",
            });
        }
        if let Some(lw) = options.load_bin_width_nm
            && !(lw.is_finite() && lw > 0.0)
        {
            return Err(BuildError::Setting {
                name: "load_bin_width_nm",
                value: lw,
                expected: "a positive load bin width in N·m",
            });
        }
        if set.records.is_empty() {
            return Err(BuildError::NoWindows);
        }
        type Key = (String, Option<i64>, Option<i64>);
        let key_of = |r: &FeatureRecord| -> Key {
            (
                r.channel.clone(),
                r.shaft_hz.and_then(|f| speed_bin(f, w)),
                load_bin(r.load_nm, options.load_bin_width_nm),
            )
        };
        let mut keys: Vec<Key> = Vec::new();
        let mut members: Vec<Vec<usize>> = Vec::new();
        for (i, r) in set.records.iter().enumerate() {
            let k = key_of(r);
            match keys.iter().position(|x| *x == k) {
                Some(g) => members[g].push(i),
                None => {
                    keys.push(k);
                    members.push(vec![i]);
                }
            }
        }
        let mut bins = Vec::new();
        for ((channel, sb, lb), idx) in keys.into_iter().zip(&members) {
            let recs: Vec<&FeatureRecord> = idx.iter().map(|&i| &set.records[i]).collect();
            let col = |name: &str| -> Vec<f64> {
                recs.iter().map(|r| set.value(r, name)).collect::<Vec<_>>()
            };
            let n = WindowFeatures::NAMES;
            let variances = ShaftVariances {
                pinion_residual: median_of(col(n.residual_variance).into_iter()),
                pinion_difference: median_of(col(n.difference_variance).into_iter()),
                gear_residual: median_of(col(n.residual_variance_gear).into_iter()),
                gear_difference: median_of(col(n.difference_variance_gear).into_iter()),
            };
            let speeds: Vec<f64> = recs.iter().filter_map(|r| r.shaft_hz).collect();
            let loads: Vec<f64> = recs.iter().filter_map(|r| r.load_nm).collect();
            let range = |v: &[f64]| -> Option<[f64; 2]> {
                RobustStats::from_values(v).ok().map(|s| [s.min, s.max])
            };
            let mut files: Vec<&str> = recs.iter().map(|r| r.file.as_str()).collect();
            files.sort_unstable();
            files.dedup();
            bins.push(OperatingBin {
                channel,
                unit: recs[0].unit.clone(),
                speed_bin: sb,
                shaft_hz_range: range(&speeds),
                shaft_hz_median: median_of(speeds.iter().copied()),
                load_bin: lb,
                load_nm_range: range(&loads),
                windows: recs.len() as u64,
                files: files.len() as u64,
                features: Default::default(),
                variances,
                load_model: None,
            });
        }
        // NA4* and FM4* of the healthy windows against their own bin's variances.
        let mut set = set.clone();
        let bin_of: Vec<usize> = {
            let mut v = vec![0; set.records.len()];
            for (b, idx) in members.iter().enumerate() {
                for &i in idx {
                    v[i] = b;
                }
            }
            v
        };
        let var_per_record: Vec<ShaftVariances> =
            bin_of.iter().map(|&b| bins[b].variances).collect();
        apply_star_metrics(&mut set, &var_per_record);
        let mut warnings = Vec::new();
        for (b, idx) in members.iter().enumerate() {
            for (c, name) in set.names.iter().enumerate() {
                if !has_statistics(name) {
                    continue;
                }
                let values: Vec<f64> = idx.iter().map(|&i| set.records[i].values[c]).collect();
                if let Ok(s) = RobustStats::from_values(&values) {
                    bins[b].features.insert(name.clone(), s);
                }
            }
            if options.condition_on_load {
                let note = condition_bin(&set, idx, &mut bins[b]);
                warnings.extend(note);
            }
            let bin = &bins[b];
            if bin.windows < options.min_windows {
                warnings.push(format!(
                    "channel `{}` at {}: {} windows, fewer than the {} a trustworthy baseline needs; its deviations are uncertain",
                    bin.channel,
                    describe_speed(bin),
                    bin.windows,
                    options.min_windows
                ));
            }
        }
        let windows = set.records.len() as u64;
        let basis = FeatureBasis::of_set(
            &set,
            bins.iter()
                .map(|b| b.features.keys().map(String::as_str).collect()),
        )
        .map_err(BuildError::Basis)?;
        Ok(Baseline {
            schema_version: BASELINE_SCHEMA_VERSION,
            kind,
            gearcm_version: env!("CARGO_PKG_VERSION").to_string(),
            gear,
            sources,
            speed_bin_rel_width: w,
            load_bin_width_nm: options.load_bin_width_nm,
            min_windows: options.min_windows,
            windows,
            bins,
            warnings,
            model: Default::default(),
            conditioned_on: if options.condition_on_load {
                vec!["load".to_string()]
            } else {
                Vec::new()
            },
            calibration: None,
            basis,
        })
    }

    /// Checks the layout version of a baseline read from JSON.
    pub fn check_version(&self) -> Result<(), BuildError> {
        if self.schema_version != BASELINE_SCHEMA_VERSION {
            return Err(BuildError::SchemaVersion {
                found: self.schema_version,
                expected: BASELINE_SCHEMA_VERSION,
            });
        }
        Ok(())
    }

    /// The bin for a window of `channel` at `shaft_hz` and `load_nm`: the bin of the same
    /// speed (and load) bin index, else the bin of that channel whose median speed is
    /// nearest, if within one bin width; else the channel's only bin when it has no speed.
    pub fn bin_for(
        &self,
        channel: &str,
        shaft_hz: Option<f64>,
        load_nm: Option<f64>,
    ) -> Option<&OperatingBin> {
        let w = self.speed_bin_rel_width;
        let sb = shaft_hz.and_then(|f| speed_bin(f, w));
        let lb = load_bin(load_nm, self.load_bin_width_nm);
        let same_channel = || self.bins.iter().filter(move |b| b.channel == channel);
        if let Some(b) = same_channel().find(|b| b.speed_bin == sb && b.load_bin == lb) {
            return Some(b);
        }
        match shaft_hz {
            Some(f) => same_channel()
                .filter(|b| b.load_bin == lb || lb.is_none())
                .filter_map(|b| b.shaft_hz_median.map(|m| (b, (f / m).ln().abs())))
                .filter(|(_, d)| *d <= (1.0 + w).ln())
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(b, _)| b),
            None => {
                let mut it = same_channel().filter(|b| b.speed_bin.is_none());
                let first = it.next();
                if it.next().is_none() { first } else { None }
            }
        }
    }
}

/// Gives `bin` (windows `idx` of `set`) its [`LoadModel`] when its windows have loads in one
/// unit at two or more load nodes; otherwise a warning saying why it keeps pooled statistics
/// (none for a single operating point).
fn condition_bin(set: &FeatureSet, idx: &[usize], bin: &mut OperatingBin) -> Option<String> {
    let recs: Vec<&FeatureRecord> = idx.iter().map(|&i| &set.records[i]).collect();
    let without = recs.iter().filter(|r| r.load.is_none()).count();
    if without > 0 {
        return Some(format!(
            "channel `{}` at {}: {without} of {} windows have no load, so its statistics do not follow the load (give the tables' loads with --manifest or --load)",
            bin.channel,
            describe_speed(bin),
            recs.len()
        ));
    }
    let unit = recs[0].load_unit.clone();
    if let Some(other) = recs.iter().find(|r| r.load_unit != unit) {
        return Some(format!(
            "channel `{}` at {}: loads in `{unit}` and `{}`: its statistics do not follow the load",
            bin.channel,
            describe_speed(bin),
            other.load_unit
        ));
    }
    let loads: Vec<f64> = recs.iter().map(|r| r.load.unwrap_or(f64::NAN)).collect();
    let files: Vec<&str> = recs.iter().map(|r| r.file.as_str()).collect();
    let nodes = LoadModel::nodes(&loads, &files)?;
    let mut features = std::collections::BTreeMap::new();
    for (c, name) in set.names.iter().enumerate() {
        if !has_statistics(name) {
            continue;
        }
        let values: Vec<f64> = idx.iter().map(|&i| set.records[i].values[c]).collect();
        if let Some(curve) = LoadModel::curve(&values, &loads, &nodes.of, &nodes.loads) {
            features.insert(name.clone(), curve);
        }
    }
    let lo = loads.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = loads.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    bin.load_model = Some(LoadModel {
        variable: "load".to_string(),
        unit,
        range: [lo, hi],
        nodes: nodes.loads,
        node_windows: nodes.windows,
        node_files: nodes.files,
        features,
    });
    None
}

/// The statistics of feature `name` for a window at `load` in `bin`: the load model's at that
/// load where the bin has one for the feature, else the pooled ones.
pub fn stats_for(bin: &OperatingBin, name: &str, load: Option<f64>) -> Option<RobustStats> {
    if let (Some(m), Some(l)) = (&bin.load_model, load)
        && let Some(curve) = m.features.get(name)
    {
        return Some(curve.stats_at(l));
    }
    bin.features.get(name).copied()
}

/// The speed of a bin in words.
pub fn describe_speed(bin: &OperatingBin) -> String {
    match (bin.shaft_hz_median, bin.shaft_hz_range) {
        (Some(m), Some([lo, hi])) => format!("{m:.2} Hz shaft speed ({lo:.2} to {hi:.2} Hz)"),
        _ => "no speed".to_string(),
    }
}
