//! Baselines: robust statistics of each feature over healthy windows.
//!
//! For the values `x_1..x_n` of one feature (one channel, one operating bin), with NaN and
//! infinite values excluded and counted:
//!
//! * median `m`, and the quantiles by linear interpolation between order statistics (type 7 of
//!   Hyndman and Fan 1996, numpy's default);
//! * median absolute deviation `MAD = median |x_i - m|` and its normal-consistent scale
//!   `sigma = 1.4826 MAD` (1.4826 = 1 / Phi^-1(3/4), so that `sigma` estimates the standard
//!   deviation of Gaussian data);
//! * the number of windows behind them.

use crate::features::{ColumnRole, ColumnSpec, FeatureRow, ValueKind, WindowFeatures};

/// `1 / Phi^-1(3/4)`: makes the MAD a consistent estimator of a Gaussian standard deviation.
pub const MAD_TO_SIGMA: f64 = 1.482_602_218_505_602;

/// Robust summary of one feature's healthy values.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RobustStats {
    /// Number of finite values used.
    pub count: u64,
    /// Number of NaN or infinite values excluded.
    pub nonfinite: u64,
    /// Median.
    pub median: f64,
    /// Median absolute deviation from the median.
    pub mad: f64,
    /// 5 % quantile.
    pub q05: f64,
    /// 95 % quantile.
    pub q95: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
}

/// Why robust statistics cannot be formed.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum BaselineError {
    /// No finite value.
    #[error(
        "no finite value among {total} (all NaN or infinite): nothing to build a baseline from"
    )]
    Empty {
        /// Values given.
        total: usize,
    },
}

/// Quantile `p` in `0..=1` of sorted finite values (linear interpolation, type 7).
pub fn quantile_sorted(sorted: &[f64], p: f64) -> f64 {
    let n = sorted.len();
    if n == 1 {
        return sorted[0];
    }
    let h = (n - 1) as f64 * p.clamp(0.0, 1.0);
    let i = h.floor() as usize;
    let f = h - i as f64;
    if i + 1 >= n {
        sorted[n - 1]
    } else {
        sorted[i] + f * (sorted[i + 1] - sorted[i])
    }
}

impl RobustStats {
    /// Robust statistics of `values` (NaN and infinite values are excluded and counted).
    ///
    /// ```
    /// use gearcm::baseline::RobustStats;
    /// let s = RobustStats::from_values(&[1.0, 2.0, 3.0, 4.0, 100.0, f64::NAN]).unwrap();
    /// assert_eq!((s.median, s.mad, s.count, s.nonfinite), (3.0, 1.0, 5, 1));
    /// assert!(RobustStats::from_values(&[f64::NAN]).is_err());
    /// ```
    pub fn from_values(values: &[f64]) -> Result<RobustStats, BaselineError> {
        let mut finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
        if finite.is_empty() {
            return Err(BaselineError::Empty {
                total: values.len(),
            });
        }
        finite.sort_by(f64::total_cmp);
        let median = quantile_sorted(&finite, 0.5);
        let mut dev: Vec<f64> = finite.iter().map(|v| (v - median).abs()).collect();
        dev.sort_by(f64::total_cmp);
        Ok(RobustStats {
            count: finite.len() as u64,
            nonfinite: (values.len() - finite.len()) as u64,
            median,
            mad: quantile_sorted(&dev, 0.5),
            q05: quantile_sorted(&finite, 0.05),
            q95: quantile_sorted(&finite, 0.95),
            min: finite[0],
            max: finite[finite.len() - 1],
        })
    }

    /// Normal-consistent robust scale `1.4826 MAD`.
    pub fn sigma(&self) -> f64 {
        MAD_TO_SIGMA * self.mad
    }
}

/// Version of the baseline JSON layout; a baseline of another version is refused.
pub const BASELINE_SCHEMA_VERSION: u64 = 1;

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

/// One window of one channel as the baseline and flag stages see it: identification and the
/// feature values in the order of [`FeatureSet::names`] (NaN where missing).
#[derive(Debug, Clone, PartialEq)]
pub struct FeatureRecord {
    /// Source file.
    pub file: String,
    /// Channel name.
    pub channel: String,
    /// Unit of the channel.
    pub unit: String,
    /// Window start on the run's time axis (s).
    pub window_start_s: f64,
    /// Pinion shaft (or detected line) frequency of the window (Hz), the speed coordinate of
    /// the operating bin.
    pub shaft_hz: Option<f64>,
    /// Load of the window (N·m) where the log says, the load coordinate of the operating bin.
    pub load_nm: Option<f64>,
    /// Feature values, aligned with [`FeatureSet::names`].
    pub values: Vec<f64>,
}

/// Windows of feature values with their column names.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FeatureSet {
    /// Feature names.
    pub names: Vec<String>,
    /// Windows.
    pub records: Vec<FeatureRecord>,
}

impl FeatureSet {
    /// The windows of extracted feature rows, in memory: every column of
    /// [`FeatureRow::schema`] that holds numbers and does not identify the window, in table
    /// order (what reading the feature table back with `io::feature_table` gives).
    pub fn from_rows(rows: &[FeatureRow]) -> FeatureSet {
        let in_set =
            |c: &ColumnSpec| c.role != ColumnRole::Identification && c.kind != ValueKind::Text;
        let keep: Vec<bool> = FeatureRow::schema().map(in_set).collect();
        let names = FeatureRow::schema()
            .filter(|c| in_set(c))
            .map(|c| c.name.to_string())
            .collect();
        let records = rows
            .iter()
            .map(|r| FeatureRecord {
                file: r.file.clone(),
                channel: r.channel.clone(),
                unit: r.unit.clone(),
                window_start_s: r.window_start_s,
                shaft_hz: r.features.shaft_frequency_hz.filter(|f| f.is_finite()),
                load_nm: r.load_nm.filter(|f| f.is_finite()),
                values: r
                    .values()
                    .iter()
                    .zip(&keep)
                    .filter(|(_, keep)| **keep)
                    .filter_map(|((_, v), _)| v.as_f64())
                    .collect(),
            })
            .collect();
        FeatureSet { names, records }
    }

    /// Appends the windows of `more`, aligning the feature columns by name (a column one side
    /// lacks is NaN there).
    pub fn merge(&mut self, more: FeatureSet) {
        if self.names.is_empty() && self.records.is_empty() {
            *self = more;
            return;
        }
        let idx: Vec<usize> = more.names.iter().map(|n| self.ensure(n)).collect();
        let width = self.names.len();
        for r in more.records {
            let mut values = vec![f64::NAN; width];
            for (k, v) in r.values.into_iter().enumerate() {
                values[idx[k]] = v;
            }
            self.records.push(FeatureRecord { values, ..r });
        }
    }

    /// Column index of feature `name`.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// Value of feature `name` in `record` (NaN when the feature is absent).
    pub fn value(&self, record: &FeatureRecord, name: &str) -> f64 {
        self.index(name).map_or(f64::NAN, |i| record.values[i])
    }

    /// Adds a feature column (NaN everywhere) if it is absent and returns its index.
    pub fn ensure(&mut self, name: &str) -> usize {
        if let Some(i) = self.index(name) {
            return i;
        }
        self.names.push(name.to_string());
        for r in &mut self.records {
            r.values.push(f64::NAN);
        }
        self.names.len() - 1
    }

    /// Windows grouped by (file, channel), each group in time order; groups in first-seen order.
    pub fn runs(&self) -> Vec<Vec<usize>> {
        let mut keys: Vec<(&str, &str)> = Vec::new();
        let mut groups: Vec<Vec<usize>> = Vec::new();
        for (i, r) in self.records.iter().enumerate() {
            let key = (r.file.as_str(), r.channel.as_str());
            match keys.iter().position(|k| *k == key) {
                Some(g) => groups[g].push(i),
                None => {
                    keys.push(key);
                    groups.push(vec![i]);
                }
            }
        }
        for g in &mut groups {
            g.sort_by(|&a, &b| {
                self.records[a]
                    .window_start_s
                    .total_cmp(&self.records[b].window_start_s)
            });
        }
        groups
    }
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
pub struct GearIdentity {
    /// Name in the gear file.
    pub name: String,
    /// Pinion teeth.
    pub pinion_teeth: u32,
    /// Gear teeth.
    pub gear_teeth: u32,
}

/// Healthy TSA variances of one operating bin (units²), medians over its windows: what NA4*
/// and FM4* divide by.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct ShaftVariances {
    /// Pinion residual-signal variance.
    pub pinion_residual: Option<f64>,
    /// Pinion difference-signal variance.
    pub pinion_difference: Option<f64>,
    /// Gear residual-signal variance.
    pub gear_residual: Option<f64>,
    /// Gear difference-signal variance.
    pub gear_difference: Option<f64>,
}

/// Statistics of one channel in one operating bin.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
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
}

impl Default for BaselineOptions {
    fn default() -> Self {
        Self {
            speed_bin_rel_width: 0.1,
            load_bin_width_nm: None,
            min_windows: DEFAULT_MIN_WINDOWS,
        }
    }
}

/// A baseline: per channel and operating bin, the robust statistics of every feature of
/// healthy windows. Serialised as JSON with [`BASELINE_SCHEMA_VERSION`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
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

/// The speed of a bin in words.
pub fn describe_speed(bin: &OperatingBin) -> String {
    match (bin.shaft_hz_median, bin.shaft_hz_range) {
        (Some(m), Some([lo, hi])) => format!("{m:.2} Hz shaft speed ({lo:.2} to {hi:.2} Hz)"),
        _ => "no speed".to_string(),
    }
}

/// Fills the `na4_star`, `fm4_star`, `na4_star_gear` and `fm4_star_gear` columns of `set`
/// against healthy variances, one [`ShaftVariances`] per record.
///
/// With the window's difference-signal variance `var_d` and kurtosis `FM4 = m4_d / var_d²`,
/// `FM4* = m4_d / var_d,healthy² = FM4 (var_d / var_d,healthy)²`. NA4 of window `M` of a run is
/// `m4_r / (mean_{j<=M} var_r,j)²` (the running mean of [`crate::features::Na4State`]), so
/// `m4_r = NA4 · mean²` is recovered from the run's `residual_variance` column in time order and
/// `NA4* = m4_r / var_r,healthy²` (Decker, Handschuh and Zakrajsek 1994: the healthy variance
/// replaces the running mean). A missing input leaves NaN.
pub fn apply_star_metrics(set: &mut FeatureSet, variances: &[ShaftVariances]) {
    struct Shaft {
        na4: Option<usize>,
        fm4: Option<usize>,
        res: Option<usize>,
        dif: Option<usize>,
        na4_star: usize,
        fm4_star: usize,
        gear: bool,
    }
    let n = WindowFeatures::NAMES;
    let mut shafts = Vec::new();
    for (na4, fm4, res, dif, na4_star, fm4_star, gear) in [
        (
            n.na4,
            n.fm4,
            n.residual_variance,
            n.difference_variance,
            n.na4_star,
            n.fm4_star,
            false,
        ),
        (
            n.na4_gear,
            n.fm4_gear,
            n.residual_variance_gear,
            n.difference_variance_gear,
            n.na4_star_gear,
            n.fm4_star_gear,
            true,
        ),
    ] {
        shafts.push(Shaft {
            na4: set.index(na4),
            fm4: set.index(fm4),
            res: set.index(res),
            dif: set.index(dif),
            na4_star: set.ensure(na4_star),
            fm4_star: set.ensure(fm4_star),
            gear,
        });
    }
    for run in set.runs() {
        for s in &shafts {
            let mut sum = 0.0;
            let mut n = 0u64;
            for &i in &run {
                let v = &variances[i];
                let (hr, hd) = if s.gear {
                    (v.gear_residual, v.gear_difference)
                } else {
                    (v.pinion_residual, v.pinion_difference)
                };
                let r = &mut set.records[i];
                let res = s.res.map_or(f64::NAN, |c| r.values[c]);
                if res.is_finite() && res > 0.0 {
                    sum += res;
                    n += 1;
                }
                let na4 = s.na4.map_or(f64::NAN, |c| r.values[c]);
                r.values[s.na4_star] = match hr {
                    Some(h) if h > 0.0 && n > 0 && na4.is_finite() => {
                        let mean = sum / n as f64;
                        na4 * mean * mean / (h * h)
                    }
                    _ => f64::NAN,
                };
                let fm4 = s.fm4.map_or(f64::NAN, |c| r.values[c]);
                let dif = s.dif.map_or(f64::NAN, |c| r.values[c]);
                r.values[s.fm4_star] = match hd {
                    Some(h) if h > 0.0 => fm4 * (dif / h).powi(2),
                    _ => f64::NAN,
                };
            }
        }
    }
}
