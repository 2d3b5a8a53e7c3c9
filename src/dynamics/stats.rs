//! Streaming statistics of the dynamic transmission error (seed 000 definitions).

/// DTE statistics over a run, in the names of the `simulate --json` output.
///
/// With `x_i` the DTE samples after the start-up transient and N their count:
/// - `dte_mean_m` = (1/N) sum x_i
/// - `dte_std_m` = sigma = sqrt((1/N) sum (x_i - mean)^2) (population form, as in the kurtosis)
/// - `dte_rms_m` = sqrt((1/N) sum x_i^2) (static deflection included)
/// - `dte_sra_m` = ((1/N) sum sqrt|x_i|)^2
/// - `dte_ppv_m` = max x_i - min x_i
/// - `dte_kurtosis` = (1/N) sum ((x_i - mean)/sigma)^4 (Pearson: 3 for a Gaussian)
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DteStatistics {
    /// Number of samples N.
    pub samples: u64,
    /// Mean (m).
    pub dte_mean_m: f64,
    /// Standard deviation (m).
    pub dte_std_m: f64,
    /// Root mean square (m).
    pub dte_rms_m: f64,
    /// Square root amplitude (m).
    pub dte_sra_m: f64,
    /// Peak-to-peak value (m).
    pub dte_ppv_m: f64,
    /// Pearson kurtosis (dimensionless).
    pub dte_kurtosis: f64,
}

/// Accumulates [`DteStatistics`] one sample at a time in constant memory (central moments
/// updated with the one-pass formulas of Pebay, Sandia report SAND2008-6212, which avoid the
/// cancellation of raw power sums around a large static deflection).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DteAccumulator {
    n: u64,
    mean: f64,
    m2: f64,
    m3: f64,
    m4: f64,
    sum_sqrt_abs: f64,
    min: f64,
    max: f64,
}

impl Default for DteAccumulator {
    fn default() -> Self {
        Self::new()
    }
}

impl DteAccumulator {
    /// An empty accumulator.
    pub fn new() -> Self {
        Self {
            n: 0,
            mean: 0.0,
            m2: 0.0,
            m3: 0.0,
            m4: 0.0,
            sum_sqrt_abs: 0.0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
        }
    }

    /// Adds one sample `x` (m).
    pub fn push(&mut self, x: f64) {
        let n1 = self.n as f64;
        self.n += 1;
        let n = self.n as f64;
        let delta = x - self.mean;
        let delta_n = delta / n;
        let delta_n2 = delta_n * delta_n;
        let term1 = delta * delta_n * n1;
        self.mean += delta_n;
        self.m4 += term1 * delta_n2 * (n * n - 3.0 * n + 3.0) + 6.0 * delta_n2 * self.m2
            - 4.0 * delta_n * self.m3;
        self.m3 += term1 * delta_n * (n - 2.0) - 3.0 * delta_n * self.m2;
        self.m2 += term1;
        self.sum_sqrt_abs += x.abs().sqrt();
        self.min = self.min.min(x);
        self.max = self.max.max(x);
    }

    /// Number of samples so far.
    pub fn len(&self) -> u64 {
        self.n
    }

    /// Whether no sample was added.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The statistics so far; `None` before the first sample. The kurtosis is NaN for a
    /// constant signal (zero variance).
    pub fn statistics(&self) -> Option<DteStatistics> {
        if self.n == 0 {
            return None;
        }
        let n = self.n as f64;
        let variance = self.m2 / n;
        let sra = self.sum_sqrt_abs / n;
        Some(DteStatistics {
            samples: self.n,
            dte_mean_m: self.mean,
            dte_std_m: variance.sqrt(),
            dte_rms_m: (variance + self.mean * self.mean).sqrt(),
            dte_sra_m: sra * sra,
            dte_ppv_m: self.max - self.min,
            dte_kurtosis: n * self.m4 / (self.m2 * self.m2),
        })
    }
}
