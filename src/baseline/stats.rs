//! Robust statistics of one feature over healthy windows.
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

/// `1 / Phi^-1(3/4)`: makes the MAD a consistent estimator of a Gaussian standard deviation.
pub const MAD_TO_SIGMA: f64 = 1.482_602_218_505_602;

/// `Phi^-1(0.95)`: the 95 % quantile of a standard Gaussian, 1.645 standard deviations.
pub const Z95: f64 = 1.644_853_626_951_472_2;

/// Robust summary of one feature's healthy values.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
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
