//! Deviation flags: robust two-sided deviation of a feature from its baseline, two levels and
//! a persistence rule.
//!
//! * Deviation `z = (x - median) / scale`, two-sided (a drop is as much a deviation as a
//!   rise), with `scale = max(1.4826 MAD, tail, floor)` where `tail` is the 5-95 % quantile
//!   distance on the side of `x` over 1.645 ([`Thresholds::scale_toward`]). The floor keeps a
//!   baseline with zero spread (identical windows) from turning any difference into an
//!   infinite deviation: it is a fraction of `|median|` plus an absolute floor.
//! * Levels: `|z| >= alert` is an alert, `|z| >= danger` a danger (defaults 4 and 8: for
//!   Gaussian data `P(|z| >= 4) = 6.3e-5` per window).
//! * Persistence: a level is reported only when at least `k` of the last `n` windows reach it,
//!   so a single spike does not raise a flag.

pub mod compare;
pub mod diagnosis;

pub use compare::{
    ChannelVerdict, CompareOptions, Deviation, LogVerdict, MONITORED, SHAPE_FEATURES,
    WindowVerdict, compare, unanalysed_log,
};
pub use diagnosis::{Diagnosis, Finding};

use crate::baseline::RobustStats;

pub use crate::baseline::Z95;

/// Flag level, ordered.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Level {
    /// Within the baseline.
    Ok,
    /// Beyond the alert threshold.
    Alert,
    /// Beyond the danger threshold.
    Danger,
}

impl Level {
    /// The name used in outputs (`ok`, `alert`, `danger`).
    pub fn name(self) -> &'static str {
        match self {
            Level::Ok => "ok",
            Level::Alert => "alert",
            Level::Danger => "danger",
        }
    }
}

/// Thresholds on `|z|` and the scale floor.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Thresholds {
    /// `|z|` from which a window is an alert.
    pub alert: f64,
    /// `|z|` from which a window is a danger.
    pub danger: f64,
    /// Relative scale floor (fraction of `|median|`).
    pub relative_floor: f64,
    /// Absolute scale floor (feature units).
    pub absolute_floor: f64,
}

impl Default for Thresholds {
    fn default() -> Self {
        Thresholds {
            alert: 4.0,
            danger: 8.0,
            relative_floor: 0.01,
            absolute_floor: 1e-12,
        }
    }
}

impl Thresholds {
    /// Robust deviation `z` of `x` from `baseline`, with the scale of the side `x` lies on
    /// ([`Thresholds::scale_toward`]).
    pub fn deviation(&self, x: f64, baseline: &RobustStats) -> f64 {
        (x - baseline.median) / self.scale_toward(x, baseline)
    }

    /// The scale a deviation of `x` divides by: on the side of the median `x` lies on,
    /// `max(1.4826 MAD, (q95 - median) / 1.645 (above) or (median - q05) / 1.645 (below),
    /// relative_floor |median|, absolute_floor)`.
    ///
    /// For Gaussian data the MAD and the quantile terms estimate the same standard deviation;
    /// for the skewed, heavy-tailed healthy distributions of kurtosis-type metrics (FM4, M6A,
    /// sideband ratios) the quantile term of the long side is larger, so their healthy tail
    /// does not raise flags while a drop below the short side still does.
    pub fn scale_toward(&self, x: f64, baseline: &RobustStats) -> f64 {
        let tail = if x >= baseline.median {
            (baseline.q95 - baseline.median) / Z95
        } else {
            (baseline.median - baseline.q05) / Z95
        };
        self.scale(baseline)
            .max(if tail.is_finite() { tail } else { 0.0 })
    }

    /// The symmetric part of the scale: `max(1.4826 MAD, relative_floor |median|,
    /// absolute_floor)`.
    pub fn scale(&self, baseline: &RobustStats) -> f64 {
        baseline
            .sigma()
            .max(self.relative_floor * baseline.median.abs())
            .max(self.absolute_floor)
    }

    /// Level of one window from its deviation (NaN deviation: `None`, the window could not be
    /// judged).
    pub fn level(&self, z: f64) -> Option<Level> {
        if z.is_nan() {
            None
        } else if z.abs() >= self.danger {
            Some(Level::Danger)
        } else if z.abs() >= self.alert {
            Some(Level::Alert)
        } else {
            Some(Level::Ok)
        }
    }
}

/// `k` of the last `n` windows must reach a level before it is reported.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Persistence {
    /// Windows that must reach the level.
    pub k: usize,
    /// Length of the sliding window of windows.
    pub n: usize,
}

impl Default for Persistence {
    fn default() -> Self {
        Persistence { k: 3, n: 5 }
    }
}

impl Persistence {
    /// Persistent level after each window of `levels` (in time order): the highest level that
    /// at least `k` of the last `n` windows reach (windows that could not be judged count as
    /// not reaching any level).
    pub fn apply(&self, levels: &[Option<Level>]) -> Vec<Level> {
        let mut out = Vec::with_capacity(levels.len());
        for i in 0..levels.len() {
            let start = (i + 1).saturating_sub(self.n);
            let recent = &levels[start..=i];
            let reach = |l: Level| recent.iter().filter(|x| x.is_some_and(|x| x >= l)).count();
            out.push(if reach(Level::Danger) >= self.k {
                Level::Danger
            } else if reach(Level::Alert) >= self.k {
                Level::Alert
            } else {
                Level::Ok
            });
        }
        out
    }
}
