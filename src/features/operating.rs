//! The operating point of a log: its load (in a unit of the user's choosing), shaft speed,
//! machine, label and start time, as a manifest or `--load` gives them, and how they reach the
//! feature rows of that log.

use super::FeatureRow;

/// Unit of the load of a gearcm log: the pinion torque of its scenario.
pub const TORQUE_LOAD_UNIT: &str = "N m";

/// The operating point of one input; `None` and empty fields leave the log's own values.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct OperatingPoint {
    /// Load in [`OperatingPoint::load_unit`].
    pub load: Option<f64>,
    /// Unit of the load (`%`, `N m`, `kW`, ...; empty: not said).
    pub load_unit: String,
    /// Nominal shaft speed (rpm), used for windows whose speed is not measured.
    pub speed_rpm: Option<f64>,
    /// The machine the log comes from.
    pub asset_id: String,
    /// The log's label (`healthy`, ...), replacing the log's own.
    pub label: Option<String>,
    /// Start of the log, microseconds since the Unix epoch (UTC).
    pub start_time_utc_us: Option<i64>,
}

impl OperatingPoint {
    /// Sets the operating point on one row of its log: load and unit, the speed of a window
    /// whose speed was not measured, the asset, the label and the window's UTC start.
    pub fn apply(&self, row: &mut FeatureRow) {
        if let Some(l) = self.load {
            row.load = Some(l);
            row.load_unit = self.load_unit.clone();
        }
        if row.speed_rpm.is_none() {
            row.speed_rpm = self.speed_rpm;
        }
        if !self.asset_id.is_empty() {
            row.asset_id = self.asset_id.clone();
        }
        if let Some(label) = &self.label {
            row.label = label.clone();
        }
        if let Some(t0) = self.start_time_utc_us {
            row.window_start_utc_us = Some(t0 + (row.window_start_s * 1e6).round() as i64);
        }
    }
}

/// The operating points of the inputs of one call, by input (its path as given on the command
/// line); an input without one keeps what its log says.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct OperatingPoints {
    by_input: Vec<(String, OperatingPoint)>,
}

impl OperatingPoints {
    /// No operating point given: every log keeps its own.
    pub fn none() -> Self {
        Self::default()
    }

    /// `point` for each of `inputs`.
    pub fn uniform(inputs: impl IntoIterator<Item = String>, point: &OperatingPoint) -> Self {
        Self {
            by_input: inputs.into_iter().map(|i| (i, point.clone())).collect(),
        }
    }

    /// Adds the operating point of `input`.
    pub fn insert(&mut self, input: String, point: OperatingPoint) {
        self.by_input.push((input, point));
    }

    /// The operating point of `input` (its path as given), if one was given.
    pub fn get(&self, input: &str) -> Option<&OperatingPoint> {
        self.by_input
            .iter()
            .find(|(i, _)| i == input)
            .map(|(_, p)| p)
    }

    /// Sets each row's operating point from its log's (`file`), where one was given.
    pub fn apply_rows(&self, rows: &mut [FeatureRow]) {
        if self.by_input.is_empty() {
            return;
        }
        for row in rows {
            if let Some(p) = self.get(&row.file) {
                p.apply(row);
            }
        }
    }
}
