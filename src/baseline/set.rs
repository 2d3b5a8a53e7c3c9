//! The windows the baseline and flag stages work on: [`FeatureSet`], a table of feature values
//! with their names, built in memory from extracted [`FeatureRow`]s or read from a feature
//! table (`io::feature_table`).

use crate::features::{ColumnRole, ColumnSpec, FeatureRow, ValueKind};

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
    /// Load of the operating point in `load_unit` (the torque in N m for gearcm logs, else a
    /// manifest's or `--load`'s value), the variable a conditioned baseline follows.
    pub load: Option<f64>,
    /// Unit of `load` (empty: none given).
    pub load_unit: String,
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
                load: r.load.filter(|f| f.is_finite()),
                load_unit: r.load_unit.clone(),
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

    /// Gives every window the load `load` in `unit` (an operating point given for a whole
    /// feature table).
    pub fn set_load(&mut self, load: f64, unit: &str) {
        for r in &mut self.records {
            r.load = Some(load);
            r.load_unit = unit.to_string();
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
