//! The checks a baseline read from a file must pass before it judges anything: a baseline
//! edited by hand (a monitored feature deleted from a bin, a negative MAD, quantiles out of
//! order, a feature-table layout of another version) is refused with the key and the value,
//! instead of judging `ok` on what is left.

use crate::features::FEATURE_SCHEMA_VERSION;

use super::{Baseline, RobustStats};

/// A value of a baseline that cannot be right: its key (a JSON path such as
/// `bins[2].features.rms.mad`), the value found and what is expected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{key}` = {value}: {expected}")]
pub struct Invalid {
    /// Where, as a JSON path.
    pub key: String,
    /// The value found.
    pub value: String,
    /// What would be right.
    pub expected: String,
}

fn invalid(key: String, value: impl std::fmt::Display, expected: &str) -> Invalid {
    Invalid {
        key,
        value: value.to_string(),
        expected: expected.to_string(),
    }
}

/// The checks of one feature's statistics at `key`.
fn check_stats(key: &str, s: &RobustStats) -> Result<(), Invalid> {
    let finite = [
        ("median", s.median),
        ("mad", s.mad),
        ("q05", s.q05),
        ("q95", s.q95),
        ("min", s.min),
        ("max", s.max),
    ];
    for (name, v) in finite {
        if !v.is_finite() {
            return Err(invalid(format!("{key}.{name}"), v, "a finite number"));
        }
    }
    if !(s.mad >= 0.0) {
        return Err(invalid(
            format!("{key}.mad"),
            s.mad,
            "a median absolute deviation is never negative",
        ));
    }
    if s.count == 0 {
        return Err(invalid(
            format!("{key}.count"),
            s.count,
            "statistics of at least one window",
        ));
    }
    let order = [
        ("min", s.min, "q05", s.q05),
        ("q05", s.q05, "median", s.median),
        ("median", s.median, "q95", s.q95),
        ("q95", s.q95, "max", s.max),
    ];
    for (a, va, b, vb) in order {
        if !(va <= vb) {
            return Err(invalid(
                format!("{key}.{a}"),
                va,
                &format!("at most `{b}` ({vb}): min <= q05 <= median <= q95 <= max"),
            ));
        }
    }
    Ok(())
}

impl Baseline {
    /// Checks the values a file may hold wrongly (the layout itself is checked by parsing):
    /// settings in range, the feature-table layout of this gearcm, every feature of
    /// `basis.feature_set` present in every bin, statistics finite, MAD not negative,
    /// quantiles in order, sampling rates and window lengths positive.
    pub fn validate(&self) -> Result<(), Invalid> {
        let w = self.speed_bin_rel_width;
        if !(w.is_finite() && w > 0.0 && w < 1.0) {
            return Err(invalid(
                "speed_bin_rel_width".into(),
                w,
                "a relative width between 0 and 1",
            ));
        }
        if let Some(lw) = self.load_bin_width_nm
            && !(lw.is_finite() && lw > 0.0)
        {
            return Err(invalid(
                "load_bin_width_nm".into(),
                lw,
                "a positive load bin width in N·m",
            ));
        }
        let b = &self.basis;
        if b.feature_schema_version != FEATURE_SCHEMA_VERSION {
            return Err(invalid(
                "basis.feature_schema_version".into(),
                b.feature_schema_version,
                &format!(
                    "this gearcm computes feature-table layout {FEATURE_SCHEMA_VERSION}: rebuild the baseline from tables of this gearcm"
                ),
            ));
        }
        for (i, c) in b.channels.iter().enumerate() {
            if let Some(fs) = c.sample_rate_hz
                && !(fs.is_finite() && fs > 0.0)
            {
                return Err(invalid(
                    format!("basis.channels[{i}].sample_rate_hz"),
                    fs,
                    "a positive sampling rate in Hz",
                ));
            }
            if c.window_samples == Some(0) {
                return Err(invalid(
                    format!("basis.channels[{i}].window_samples"),
                    0,
                    "a positive number of samples",
                ));
            }
        }
        for (i, bin) in self.bins.iter().enumerate() {
            for name in &b.feature_set {
                if !bin.features.contains_key(name) {
                    return Err(invalid(
                        format!("bins[{i}].features.{name}"),
                        "missing",
                        &format!(
                            "`basis.feature_set` lists `{name}`, so every bin (here channel `{}`) has its statistics",
                            bin.channel
                        ),
                    ));
                }
            }
            for (name, s) in &bin.features {
                check_stats(&format!("bins[{i}].features.{name}"), s)?;
            }
        }
        Ok(())
    }
}
