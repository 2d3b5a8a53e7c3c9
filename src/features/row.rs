//! The feature row: the one definition of the feature table's columns.
//!
//! A [`FeatureRow`] is one window of one channel: its identification (file, channel, unit,
//! window start, load, label, ...) and its [`WindowFeatures`]. Both are declared here once,
//! field by field, each with its [`ColumnRole`]; everything else is derived from them:
//!
//! - the columns of the feature table, in order ([`FeatureRow::schema`], written by
//!   `io::feature_table`);
//! - the baseline's feature set (`baseline::FeatureSet::from_rows`: the columns that are not
//!   [`ColumnRole::Identification`] and hold numbers) and which of them get baseline
//!   statistics ([`ColumnRole::Measure`]);
//! - the names every later stage uses: [`WindowFeatures::NAMES`] and [`FeatureRow::NAMES`]
//!   give each column's name as a field (`WindowFeatures::NAMES.na4` is `"na4"`), so the
//!   monitored-feature list, the diagnosis, the analysis-log topics and the dashboards name
//!   features through the compiler instead of spelling them again.

/// Version of the feature table's layout, written in its `schema_version` column. Version 4
/// added each channel's `sample_rate_hz` after `nonfinite_samples`; version 3 the operating
/// point of each window (`load`, `load_unit`, `speed_rpm`, `asset_id`) after `load_nm`;
/// version 2 renamed the head's count of non-finite samples.
pub const FEATURE_SCHEMA_VERSION: u64 = 4;

/// What a column of the feature table is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnRole {
    /// Identifies the window (where and when it comes from, its load and label, the layout
    /// version): not a feature.
    Identification,
    /// Describes how the window was computed (sample, segment and revolution counts, the speed
    /// source, the envelope band, which follows the speed): kept with the features but given no
    /// baseline statistics.
    Bookkeeping,
    /// A measured quantity or condition indicator: the baseline gives it robust statistics.
    Measure,
}

/// The type of a column's values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValueKind {
    /// A number or nothing ([`FeatureValue::Float`]).
    Float,
    /// A count ([`FeatureValue::Count`]).
    Count,
    /// Text ([`FeatureValue::Text`]).
    Text,
    /// A UTC time in microseconds or nothing ([`FeatureValue::UtcMicros`]).
    UtcMicros,
}

/// One value of a feature row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FeatureValue<'a> {
    /// A number, `None` where it cannot be computed (written as a null).
    Float(Option<f64>),
    /// A count.
    Count(u64),
    /// Text (a label from a fixed set for the features, documented on its field).
    Text(&'a str),
    /// Microseconds since the Unix epoch (UTC), `None` where unknown (written as a null).
    UtcMicros(Option<i64>),
}

impl FeatureValue<'_> {
    /// The value as a number (NaN for a missing one), `None` for text.
    pub fn as_f64(&self) -> Option<f64> {
        match *self {
            FeatureValue::Float(v) => Some(v.unwrap_or(f64::NAN)),
            FeatureValue::Count(n) => Some(n as f64),
            FeatureValue::UtcMicros(t) => Some(t.map_or(f64::NAN, |t| t as f64)),
            FeatureValue::Text(_) => None,
        }
    }
}

/// One column of the feature table: its name, role and value type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ColumnSpec {
    /// Column name (unit-suffixed where the value has a unit).
    pub name: &'static str,
    /// What the column is for.
    pub role: ColumnRole,
    /// Type of its values.
    pub kind: ValueKind,
}

/// A field type of [`WindowFeatures`]: its [`ValueKind`] and value.
trait Cell {
    const KIND: ValueKind;
    fn value(&self) -> FeatureValue<'_>;
}

impl Cell for Option<f64> {
    const KIND: ValueKind = ValueKind::Float;
    fn value(&self) -> FeatureValue<'_> {
        FeatureValue::Float(*self)
    }
}

impl Cell for u64 {
    const KIND: ValueKind = ValueKind::Count;
    fn value(&self) -> FeatureValue<'_> {
        FeatureValue::Count(*self)
    }
}

impl Cell for &'static str {
    const KIND: ValueKind = ValueKind::Text;
    fn value(&self) -> FeatureValue<'_> {
        FeatureValue::Text(self)
    }
}

/// The [`ColumnRole`] of a `[role]` marker; no marker is [`ColumnRole::Measure`].
macro_rules! column_role {
    () => {
        ColumnRole::Measure
    };
    (bookkeeping) => {
        ColumnRole::Bookkeeping
    };
    (identification) => {
        ColumnRole::Identification
    };
}

macro_rules! window_features {
    ($( $(#[doc = $doc:literal])+ $([$role:ident])? $name:ident : $ty:ty ),+ $(,)?) => {
        /// The features of one window of one channel: the feature columns of a [`FeatureRow`].
        ///
        /// Unsuffixed gear metrics (`fm0`, `ser_h1`, ...) are those of the pinion shaft (the
        /// shaft whose speed is given); `_gear` ones those of the gear shaft. Frequencies are
        /// in Hz, amplitudes in the unit of the channel, variances in its square. A value is
        /// `None` where it cannot be computed: no finite sample, no speed, no tooth count, a
        /// line above Nyquist or sidebands the Welch resolution cannot separate.
        #[derive(Debug, Clone, PartialEq, Default)]
        pub struct WindowFeatures {
            $( $(#[doc = $doc])+ pub $name: $ty, )+
        }

        /// The column name of each field of [`WindowFeatures`], as a field of the same name
        /// ([`WindowFeatures::NAMES`]).
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub struct WindowFeatureNames {
            $( #[doc = concat!("`", stringify!($name), "`")] pub $name: &'static str, )+
        }

        impl WindowFeatures {
            /// The name of every column: `WindowFeatures::NAMES.rms` is `"rms"`.
            pub const NAMES: WindowFeatureNames = WindowFeatureNames {
                $( $name: stringify!($name), )+
            };

            /// The feature columns, in table order.
            pub const COLUMNS: &'static [ColumnSpec] = &[$(ColumnSpec {
                name: stringify!($name),
                role: column_role!($($role)?),
                kind: <$ty as Cell>::KIND,
            }),+];

            /// `(column name, value)` pairs, one per field, in the order of
            /// [`WindowFeatures::COLUMNS`].
            pub fn columns(&self) -> Vec<(&'static str, FeatureValue<'_>)> {
                vec![$((stringify!($name), Cell::value(&self.$name))),+]
            }
        }
    };
}

window_features! {
    /// Finite samples used.
    [bookkeeping] samples_used: u64,
    /// NaN or infinite samples found and excluded.
    [bookkeeping] nonfinite_count: u64,
    /// Mean (units).
    mean: Option<f64>,
    /// Population standard deviation (units).
    std: Option<f64>,
    /// Root mean square (units).
    rms: Option<f64>,
    /// Square-root amplitude `(mean sqrt|x|)^2` (units).
    sra: Option<f64>,
    /// Peak-to-peak value (units).
    ppv: Option<f64>,
    /// Largest absolute value (units).
    peak: Option<f64>,
    /// Pearson kurtosis (3 for a Gaussian).
    kurtosis: Option<f64>,
    /// Peak over RMS.
    crest_factor: Option<f64>,
    /// Skewness.
    skewness: Option<f64>,
    /// RMS over mean absolute value.
    shape_factor: Option<f64>,
    /// Peak over mean absolute value.
    impulse_factor: Option<f64>,
    /// Peak over SRA.
    clearance_factor: Option<f64>,
    /// Welch segments averaged.
    [bookkeeping] welch_segments_used: u64,
    /// Welch segments skipped for non-finite samples.
    [bookkeeping] welch_segments_skipped: u64,
    /// How the speed was found: `constant`, `tacho`, `tacho_insufficient` (fewer than two
    /// pulses in the window), `tacholess` (detected in the spectrum and matched to the mesh
    /// through the tooth counts), `tacholess_orders` (detected without tooth counts: the
    /// "shaft" is the strongest harmonic family and features are in its orders) or `none`.
    [bookkeeping] speed_source: &'static str,
    /// What `shaft_frequency_hz` is: `pinion_shaft`, `detected_line` or `none`.
    [bookkeeping] order_basis: &'static str,
    /// Pinion shaft frequency `f_p`, or the detected line (Hz).
    shaft_frequency_hz: Option<f64>,
    /// Gear shaft frequency `f_p z_p / z_g` (Hz).
    gear_shaft_frequency_hz: Option<f64>,
    /// Mesh frequency `z_p f_p` (Hz).
    mesh_frequency_hz: Option<f64>,
    /// Welch amplitude at the mesh frequency (units).
    mesh_amplitude_h1: Option<f64>,
    /// Welch amplitude at twice the mesh frequency (units).
    mesh_amplitude_h2: Option<f64>,
    /// Welch amplitude at three times the mesh frequency (units).
    mesh_amplitude_h3: Option<f64>,
    /// Measured (interpolated) frequency of the first mesh harmonic (Hz).
    mesh_frequency_h1_hz: Option<f64>,
    /// Measured frequency of the second mesh harmonic (Hz).
    mesh_frequency_h2_hz: Option<f64>,
    /// Measured frequency of the third mesh harmonic (Hz).
    mesh_frequency_h3_hz: Option<f64>,
    /// Welch amplitude at shaft order 1 (units).
    shaft_amplitude_o1: Option<f64>,
    /// Welch amplitude at shaft order 2 (units).
    shaft_amplitude_o2: Option<f64>,
    /// Welch amplitude at shaft order 3 (units).
    shaft_amplitude_o3: Option<f64>,
    /// Sideband energy ratio at the first mesh harmonic, pinion-shaft sidebands.
    ser_h1: Option<f64>,
    /// Sideband energy ratio at the second mesh harmonic, pinion-shaft sidebands.
    ser_h2: Option<f64>,
    /// Sideband energy ratio at the third mesh harmonic, pinion-shaft sidebands.
    ser_h3: Option<f64>,
    /// Sideband energy ratio at the first mesh harmonic, gear-shaft sidebands.
    ser_gear_h1: Option<f64>,
    /// Sideband energy ratio at the second mesh harmonic, gear-shaft sidebands.
    ser_gear_h2: Option<f64>,
    /// Sideband energy ratio at the third mesh harmonic, gear-shaft sidebands.
    ser_gear_h3: Option<f64>,
    /// Sideband index at mesh harmonic 1 on the pinion TSA (units).
    sideband_index_h1: Option<f64>,
    /// Sideband index at mesh harmonic 2 on the pinion TSA (units).
    sideband_index_h2: Option<f64>,
    /// Sideband index at mesh harmonic 3 on the pinion TSA (units).
    sideband_index_h3: Option<f64>,
    /// Sideband index at mesh harmonic 1 on the gear TSA (units).
    sideband_index_gear_h1: Option<f64>,
    /// Sideband index at mesh harmonic 2 on the gear TSA (units).
    sideband_index_gear_h2: Option<f64>,
    /// Sideband index at mesh harmonic 3 on the gear TSA (units).
    sideband_index_gear_h3: Option<f64>,
    /// Sideband level factor at mesh harmonic 1 on the pinion TSA.
    sideband_level_factor_h1: Option<f64>,
    /// Sideband level factor at mesh harmonic 2 on the pinion TSA.
    sideband_level_factor_h2: Option<f64>,
    /// Sideband level factor at mesh harmonic 3 on the pinion TSA.
    sideband_level_factor_h3: Option<f64>,
    /// Sideband level factor at mesh harmonic 1 on the gear TSA.
    sideband_level_factor_gear_h1: Option<f64>,
    /// Sideband level factor at mesh harmonic 2 on the gear TSA.
    sideband_level_factor_gear_h2: Option<f64>,
    /// Sideband level factor at mesh harmonic 3 on the gear TSA.
    sideband_level_factor_gear_h3: Option<f64>,
    /// Lower edge of the envelope band around the mesh frequency (Hz).
    [bookkeeping] envelope_band_low_hz: Option<f64>,
    /// Upper edge of the envelope band (Hz).
    [bookkeeping] envelope_band_high_hz: Option<f64>,
    /// Mean of the band envelope (units).
    envelope_mean: Option<f64>,
    /// Envelope-spectrum amplitude at pinion shaft order 1 (units).
    envelope_amplitude_o1: Option<f64>,
    /// Envelope-spectrum amplitude at pinion shaft order 2 (units).
    envelope_amplitude_o2: Option<f64>,
    /// Envelope-spectrum amplitude at pinion shaft order 3 (units).
    envelope_amplitude_o3: Option<f64>,
    /// Envelope-spectrum amplitude at gear shaft order 1 (units).
    envelope_amplitude_gear_o1: Option<f64>,
    /// Envelope-spectrum amplitude at gear shaft order 2 (units).
    envelope_amplitude_gear_o2: Option<f64>,
    /// Envelope-spectrum amplitude at gear shaft order 3 (units).
    envelope_amplitude_gear_o3: Option<f64>,
    /// Revolutions in the pinion TSA.
    [bookkeeping] tsa_revolutions: u64,
    /// Points per revolution of the pinion TSA.
    [bookkeeping] tsa_points_per_rev: u64,
    /// RMS of the pinion TSA (units).
    tsa_rms: Option<f64>,
    /// FM0 of the pinion TSA.
    fm0: Option<f64>,
    /// FM4: kurtosis of the pinion difference signal.
    fm4: Option<f64>,
    /// M6A of the pinion difference signal.
    m6a: Option<f64>,
    /// M8A of the pinion difference signal.
    m8a: Option<f64>,
    /// NA4: pinion residual fourth moment over the squared run-mean residual variance.
    na4: Option<f64>,
    /// NB4: the same on the pinion TSA's envelope around the mesh order.
    nb4: Option<f64>,
    /// NA4*: residual fourth moment over the squared baseline residual variance. The
    /// extractor leaves it `None` (a null column in the feature table): it needs a baseline,
    /// and the baseline and flag stages form it (`baseline::apply_star_metrics`).
    na4_star: Option<f64>,
    /// FM4*: difference fourth moment over the squared baseline difference variance (formed
    /// like `na4_star`, by the baseline and flag stages).
    fm4_star: Option<f64>,
    /// RMS(difference) / RMS(regular) of the pinion TSA.
    energy_ratio: Option<f64>,
    /// Variance of the pinion residual signal (units², for baselines).
    residual_variance: Option<f64>,
    /// Variance of the pinion difference signal (units², for baselines).
    difference_variance: Option<f64>,
    /// Revolutions in the gear TSA.
    [bookkeeping] tsa_revolutions_gear: u64,
    /// Points per revolution of the gear TSA.
    [bookkeeping] tsa_points_per_rev_gear: u64,
    /// RMS of the gear TSA (units).
    tsa_rms_gear: Option<f64>,
    /// FM0 of the gear TSA.
    fm0_gear: Option<f64>,
    /// FM4 of the gear TSA.
    fm4_gear: Option<f64>,
    /// M6A of the gear TSA.
    m6a_gear: Option<f64>,
    /// M8A of the gear TSA.
    m8a_gear: Option<f64>,
    /// NA4 of the gear TSA.
    na4_gear: Option<f64>,
    /// NB4 of the gear TSA.
    nb4_gear: Option<f64>,
    /// NA4* of the gear TSA (formed like `na4_star`).
    na4_star_gear: Option<f64>,
    /// FM4* of the gear TSA (formed like `na4_star`).
    fm4_star_gear: Option<f64>,
    /// Energy ratio of the gear TSA.
    energy_ratio_gear: Option<f64>,
    /// Variance of the gear residual signal (units²).
    residual_variance_gear: Option<f64>,
    /// Variance of the gear difference signal (units²).
    difference_variance_gear: Option<f64>,
    /// Reach of the pinion difference signal's strongest event into the neighbouring tooth
    /// pitches ([`crate::features::event_spread`]): 0.28 to 0.33 for simulated root cracks,
    /// 0.06 to 0.18 for spalls.
    event_spread: Option<f64>,
    /// The same on the gear shaft.
    event_spread_gear: Option<f64>,
}

macro_rules! row_head {
    ($( $(#[doc = $doc:literal])+ [$role:ident] $name:ident : $kind:ident = |$r:ident| $value:expr ),+ $(,)?) => {
        /// The name of each identification column of a [`FeatureRow`] (the columns before its
        /// [`WindowFeatures`]), as a field of the same name ([`FeatureRow::NAMES`]).
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub struct FeatureRowNames {
            $( $(#[doc = $doc])+ pub $name: &'static str, )+
        }

        impl FeatureRow {
            /// The names of the columns before the features: `FeatureRow::NAMES.file` is
            /// `"file"`.
            pub const NAMES: FeatureRowNames = FeatureRowNames {
                $( $name: stringify!($name), )+
            };

            /// The columns before the features, in table order.
            pub const HEAD: &'static [ColumnSpec] = &[$(ColumnSpec {
                name: stringify!($name),
                role: column_role!($role),
                kind: ValueKind::$kind,
            }),+];

            /// `(column name, value)` of the columns before the features.
            fn head(&self) -> Vec<(&'static str, FeatureValue<'_>)> {
                vec![$((stringify!($name), {
                    let $r = self;
                    FeatureValue::$kind($value)
                })),+]
            }
        }
    };
}

/// One window of one channel: where it comes from and its features; one row of the feature
/// table.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FeatureRow {
    /// Source file (as given on the command line).
    pub file: String,
    /// Channel name (MCAP topic or CSV column).
    pub channel: String,
    /// Unit of the channel's samples.
    pub unit: String,
    /// Window start on the run's time axis (s).
    pub window_start_s: f64,
    /// Window start as microseconds since the Unix epoch (UTC), where the log gives its start.
    pub window_start_utc_us: Option<i64>,
    /// Pinion torque of the run (N m), where the log's metadata gives it.
    pub load_nm: Option<f64>,
    /// Load of the operating point in [`FeatureRow::load_unit`]: the torque of a gearcm log
    /// (N m), or the value a manifest or `--load` gives (a percentage, kW, ...).
    pub load: Option<f64>,
    /// Unit of [`FeatureRow::load`] (empty when there is no load).
    pub load_unit: String,
    /// Shaft speed of the window (rpm): measured (tacho, `--shaft-hz`, tacholess detection)
    /// where known, else the manifest's.
    pub speed_rpm: Option<f64>,
    /// The machine the log comes from (a manifest's `asset_id`), empty when unknown.
    pub asset_id: String,
    /// The log's label (metadata), empty when none.
    pub label: String,
    /// Sampling rate of the channel (Hz), which the features depend on (bandwidth, Welch
    /// resolution, samples per window); `None` only for rows built by hand.
    pub sample_rate_hz: Option<f64>,
    /// The window's features.
    pub features: WindowFeatures,
}

row_head! {
    /// Source file.
    [identification] file: Text = |r| &r.file,
    /// Channel name.
    [identification] channel: Text = |r| &r.channel,
    /// Unit of the channel.
    [identification] unit: Text = |r| &r.unit,
    /// Window start on the run's time axis (s).
    [identification] window_start_s: Float = |r| Some(r.window_start_s),
    /// Window start, microseconds since the Unix epoch (UTC); null where unknown.
    [identification] window_start_utc_us: UtcMicros = |r| r.window_start_utc_us,
    /// Pinion torque of the run (N m); null where unknown.
    [identification] load_nm: Float = |r| r.load_nm,
    /// Load of the operating point, in `load_unit`; null where unknown.
    [identification] load: Float = |r| r.load,
    /// Unit of `load` (`N m` for gearcm logs, else as the manifest or `--load-unit` says).
    [identification] load_unit: Text = |r| &r.load_unit,
    /// Shaft speed of the window (rpm): measured where known, else the manifest's; null where
    /// unknown.
    [identification] speed_rpm: Float = |r| r.speed_rpm,
    /// The machine the log comes from; empty when unknown.
    [identification] asset_id: Text = |r| &r.asset_id,
    /// The log's label.
    [identification] label: Text = |r| &r.label,
    /// NaN or infinite samples of the window (the `nonfinite_count` feature, kept under this
    /// name by the table's layout version 2).
    [bookkeeping] nonfinite_samples: Count = |r| r.features.nonfinite_count,
    /// Sampling rate of the channel (Hz): baselines record it and `compare` judges only
    /// windows of the rate (and length) of the baseline's (layout version 3).
    [bookkeeping] sample_rate_hz: Float = |r| r.sample_rate_hz,
    /// [`FEATURE_SCHEMA_VERSION`].
    [identification] schema_version: Count = |_r| FEATURE_SCHEMA_VERSION,
}

impl FeatureRow {
    /// Every column of the feature table, in order: [`FeatureRow::HEAD`], then
    /// [`WindowFeatures::COLUMNS`].
    pub fn schema() -> impl Iterator<Item = &'static ColumnSpec> {
        Self::HEAD.iter().chain(WindowFeatures::COLUMNS)
    }

    /// The column named `name`, if the feature table has one.
    pub fn column(name: &str) -> Option<&'static ColumnSpec> {
        Self::schema().find(|c| c.name == name)
    }

    /// `(column name, value)` of every column, in the order of [`FeatureRow::schema`].
    pub fn values(&self) -> Vec<(&'static str, FeatureValue<'_>)> {
        let mut v = self.head();
        v.extend(self.features.columns());
        v
    }
}
