//! NA4* and FM4*: the TSA kurtosis metrics against a healthy baseline's variances instead of
//! the run's own.

use crate::features::WindowFeatures;

use super::FeatureSet;

/// Healthy TSA variances of one operating bin (units²), medians over its windows: what NA4*
/// and FM4* divide by.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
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
