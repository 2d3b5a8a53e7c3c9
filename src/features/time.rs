//! Time-domain condition indicators of one window, in two vectorised passes.

/// Time-domain statistics of the finite samples of one window.
///
/// With `x_i`, `i = 1..N`, the finite samples (NaN and infinite samples are counted in
/// `nonfinite_count` and left out of every sum), `mean = sum x_i / N` and `d_i = x_i - mean`:
///
/// | field | formula |
/// |---|---|
/// | `rms` | `sqrt(sum x_i^2 / N)` (of the raw samples, as paper 000 defines it) |
/// | `sra` | square-root amplitude `(sum sqrt|x_i| / N)^2` |
/// | `ppv` | peak-to-peak value `max x_i - min x_i` |
/// | `peak` | `max |x_i|` |
/// | `crest_factor` | `peak / rms` |
/// | `kurtosis` | Pearson kurtosis `N sum d_i^4 / (sum d_i^2)^2` (3 for a Gaussian, 1.5 for a sine) |
/// | `skewness` | `sqrt(N) sum d_i^3 / (sum d_i^2)^(3/2)` |
/// | `shape_factor` | `rms / (sum |x_i| / N)` |
/// | `impulse_factor` | `peak / (sum |x_i| / N)` |
/// | `clearance_factor` | `peak / sra` |
/// | `std` | population standard deviation `sqrt(sum d_i^2 / N)` |
///
/// Kurtosis and skewness are the biased (population) moment ratios, as
/// `scipy.stats.kurtosis(x, fisher=False, bias=True)` and `scipy.stats.skew(x, bias=True)`.
/// Paper 000 writes `KV = (1/N) sum ((x_i - mean)/sigma)^4`, the same quantity, yet its Table 2
/// lists negative values, which only the excess kurtosis (`KV - 3`) can take: subtract 3 to
/// compare with it. A value that is undefined (no finite sample; zero variance for kurtosis and
/// skewness; a zero denominator) is NaN.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeStats {
    /// Finite samples used `N`.
    pub samples_used: u64,
    /// NaN or infinite samples found and left out.
    pub nonfinite_count: u64,
    /// Arithmetic mean (units).
    pub mean: f64,
    /// Population standard deviation (units).
    pub std: f64,
    /// Root mean square of the raw samples (units).
    pub rms: f64,
    /// Square-root amplitude (units).
    pub sra: f64,
    /// Peak-to-peak value (units).
    pub ppv: f64,
    /// Largest absolute value (units).
    pub peak: f64,
    /// Peak over RMS.
    pub crest_factor: f64,
    /// Pearson kurtosis (3 for a Gaussian).
    pub kurtosis: f64,
    /// Skewness.
    pub skewness: f64,
    /// RMS over mean absolute value.
    pub shape_factor: f64,
    /// Peak over mean absolute value.
    pub impulse_factor: f64,
    /// Peak over SRA.
    pub clearance_factor: f64,
}

/// Lanes of the second pass and of [`even_moments`]: three or four accumulators of eight lanes
/// fit the sixteen SSE2 registers.
const LANES: usize = 8;
/// Lanes of the first pass: its six accumulators of four lanes fit the registers, so that the
/// compiler vectorises the loop (eight lanes spill, and it falls back to scalar code).
const RAW_LANES: usize = 4;

#[derive(Clone, Copy)]
struct RawSums {
    n: u64,
    sum: f64,
    sum_sq: f64,
    sum_abs: f64,
    sum_sqrt_abs: f64,
    min: f64,
    max: f64,
}

/// First pass without masking: plain sums in `RAW_LANES` independent accumulators so that the
/// compiler can keep them in vector registers; two sweeps with few accumulators each vectorise
/// better than one sweep with six.
fn raw_sums_fast(x: &[f64]) -> RawSums {
    const W: usize = RAW_LANES;
    let mut s = [0.0; W];
    let mut q = [0.0; W];
    let mut lo = [f64::INFINITY; W];
    let mut hi = [f64::NEG_INFINITY; W];
    let chunks = x.chunks_exact(W);
    let tail = chunks.remainder();
    for c in chunks {
        for i in 0..W {
            let v = c[i];
            s[i] += v;
            q[i] += v * v;
            lo[i] = if v < lo[i] { v } else { lo[i] };
            hi[i] = if v > hi[i] { v } else { hi[i] };
        }
    }
    let mut a = [0.0; W];
    let mut r = [0.0; W];
    for c in x.chunks_exact(W) {
        for i in 0..W {
            let m = c[i].abs();
            a[i] += m;
            r[i] += m.sqrt();
        }
    }
    for (i, &v) in tail.iter().enumerate() {
        s[i] += v;
        q[i] += v * v;
        let m = v.abs();
        a[i] += m;
        r[i] += m.sqrt();
        lo[i] = if v < lo[i] { v } else { lo[i] };
        hi[i] = if v > hi[i] { v } else { hi[i] };
    }
    RawSums {
        n: x.len() as u64,
        sum: s.iter().sum(),
        sum_sq: q.iter().sum(),
        sum_abs: a.iter().sum(),
        sum_sqrt_abs: r.iter().sum(),
        min: lo.iter().copied().fold(f64::INFINITY, f64::min),
        max: hi.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    }
}

/// First pass with a finiteness mask: non-finite samples add zero and are counted.
fn raw_sums_masked(x: &[f64]) -> (RawSums, u64) {
    let mut s = [0.0; LANES];
    let mut q = [0.0; LANES];
    let mut a = [0.0; LANES];
    let mut r = [0.0; LANES];
    let mut lo = [f64::INFINITY; LANES];
    let mut hi = [f64::NEG_INFINITY; LANES];
    let mut bad = [0u64; LANES];
    for (j, &raw) in x.iter().enumerate() {
        let i = j % LANES;
        let ok = raw.is_finite();
        let v = if ok { raw } else { 0.0 };
        bad[i] += u64::from(!ok);
        s[i] += v;
        q[i] += v * v;
        let m = v.abs();
        a[i] += m;
        r[i] += m.sqrt();
        if ok {
            lo[i] = lo[i].min(v);
            hi[i] = hi[i].max(v);
        }
    }
    let nonfinite: u64 = bad.iter().sum();
    (
        RawSums {
            n: x.len() as u64 - nonfinite,
            sum: s.iter().sum(),
            sum_sq: q.iter().sum(),
            sum_abs: a.iter().sum(),
            sum_sqrt_abs: r.iter().sum(),
            min: lo.iter().copied().fold(f64::INFINITY, f64::min),
            max: hi.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        },
        nonfinite,
    )
}

/// Second pass: central power sums `(sum d^2, sum d^3, sum d^4)` about `mean`, skipping
/// non-finite samples when `masked`.
fn central_sums(x: &[f64], mean: f64, masked: bool) -> (f64, f64, f64) {
    let mut p2 = [0.0; LANES];
    let mut p3 = [0.0; LANES];
    let mut p4 = [0.0; LANES];
    if masked {
        for (j, &v) in x.iter().enumerate() {
            let i = j % LANES;
            let d = if v.is_finite() { v - mean } else { 0.0 };
            let d2 = d * d;
            p2[i] += d2;
            p3[i] += d2 * d;
            p4[i] += d2 * d2;
        }
    } else {
        let chunks = x.chunks_exact(LANES);
        let tail = chunks.remainder();
        for c in chunks {
            for i in 0..LANES {
                let d = c[i] - mean;
                let d2 = d * d;
                p2[i] += d2;
                p3[i] += d2 * d;
                p4[i] += d2 * d2;
            }
        }
        for (i, &v) in tail.iter().enumerate() {
            let d = v - mean;
            let d2 = d * d;
            p2[i] += d2;
            p3[i] += d2 * d;
            p4[i] += d2 * d2;
        }
    }
    (p2.iter().sum(), p3.iter().sum(), p4.iter().sum())
}

/// Time-domain statistics of `x` (see [`TimeStats`] for the definitions).
///
/// Two passes over the slice: raw sums, minimum and maximum, then central moments about the
/// mean (a single pass over raw power sums would lose the kurtosis of a small vibration riding
/// on a large offset to cancellation). NaN and infinite samples are counted and excluded.
///
/// ```
/// let x: Vec<f64> = (0..1000).map(|i| (2.0 * std::f64::consts::PI * i as f64 / 100.0).sin()).collect();
/// let s = gearcm::features::time_stats(&x);
/// assert!((s.crest_factor - 2f64.sqrt()).abs() < 1e-12);
/// assert!((s.kurtosis - 1.5).abs() < 1e-12);
/// ```
pub fn time_stats(x: &[f64]) -> TimeStats {
    let fast = raw_sums_fast(x);
    let (raw, nonfinite, masked) = if (fast.sum + fast.sum_sq).is_finite() {
        (fast, 0, false)
    } else {
        let (raw, nonfinite) = raw_sums_masked(x);
        (raw, nonfinite, nonfinite > 0)
    };
    if raw.n == 0 {
        return TimeStats {
            samples_used: 0,
            nonfinite_count: nonfinite,
            mean: f64::NAN,
            std: f64::NAN,
            rms: f64::NAN,
            sra: f64::NAN,
            ppv: f64::NAN,
            peak: f64::NAN,
            crest_factor: f64::NAN,
            kurtosis: f64::NAN,
            skewness: f64::NAN,
            shape_factor: f64::NAN,
            impulse_factor: f64::NAN,
            clearance_factor: f64::NAN,
        };
    }
    let n = raw.n as f64;
    let mean = raw.sum / n;
    let (s2, s3, s4) = central_sums(x, mean, masked);
    let rms = (raw.sum_sq / n).sqrt();
    let mean_abs = raw.sum_abs / n;
    let sra = (raw.sum_sqrt_abs / n).powi(2);
    let peak = raw.max.abs().max(raw.min.abs());
    let (kurtosis, skewness) = if s2 > 0.0 {
        (n * s4 / (s2 * s2), n.sqrt() * s3 / (s2 * s2.sqrt()))
    } else {
        (f64::NAN, f64::NAN)
    };
    TimeStats {
        samples_used: raw.n,
        nonfinite_count: nonfinite,
        mean,
        std: (s2 / n).sqrt(),
        rms,
        sra,
        ppv: raw.max - raw.min,
        peak,
        crest_factor: ratio(peak, rms),
        kurtosis,
        skewness,
        shape_factor: ratio(rms, mean_abs),
        impulse_factor: ratio(peak, mean_abs),
        clearance_factor: ratio(peak, sra),
    }
}

/// `a / b`, NaN when `b` is zero.
pub(crate) fn ratio(a: f64, b: f64) -> f64 {
    if b == 0.0 { f64::NAN } else { a / b }
}

/// Normalised even central moments of a signal `d` (difference or residual signal).
///
/// With `e_i = d_i - mean(d)`, `N` samples: `variance = sum e^2 / N`,
/// `m4 = sum e^4 / N`, `kurtosis = N sum e^4 / (sum e^2)^2` (FM4 on a difference signal),
/// `m6a = N^2 sum e^6 / (sum e^2)^3` (15 for a Gaussian), `m8a = N^3 sum e^8 / (sum e^2)^4`
/// (105 for a Gaussian). Some public scripts use `N^2` in M8A; that is wrong by a factor `N`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EvenMoments {
    /// `sum e^2 / N` (units²).
    pub variance: f64,
    /// `sum e^4 / N` (units⁴).
    pub m4: f64,
    /// `m4 / variance^2`.
    pub kurtosis: f64,
    /// `m6 / variance^3`.
    pub m6a: f64,
    /// `m8 / variance^4`.
    pub m8a: f64,
}

/// The even moments of `d` (see [`EvenMoments`]); all NaN for an empty or constant signal.
pub fn even_moments(d: &[f64]) -> EvenMoments {
    let n = d.len() as f64;
    if d.is_empty() {
        return EvenMoments {
            variance: f64::NAN,
            m4: f64::NAN,
            kurtosis: f64::NAN,
            m6a: f64::NAN,
            m8a: f64::NAN,
        };
    }
    let mean = crate::spectrum::lane_sum_by(d, |v| v) / n;
    let mut p = [[0.0; 4]; LANES];
    let chunks = d.chunks_exact(LANES);
    let tail = chunks.remainder();
    let acc = |lane: &mut [f64; 4], v: f64| {
        let e = v - mean;
        let e2 = e * e;
        let e4 = e2 * e2;
        lane[0] += e2;
        lane[1] += e4;
        lane[2] += e4 * e2;
        lane[3] += e4 * e4;
    };
    for c in chunks {
        for i in 0..LANES {
            acc(&mut p[i], c[i]);
        }
    }
    for (i, &v) in tail.iter().enumerate() {
        acc(&mut p[i], v);
    }
    let mut s = [0.0; 4];
    for lane in &p {
        for (t, v) in s.iter_mut().zip(lane) {
            *t += v;
        }
    }
    let var = s[0] / n;
    let m4 = s[1] / n;
    if var > 0.0 {
        EvenMoments {
            variance: var,
            m4,
            kurtosis: m4 / (var * var),
            m6a: (s[2] / n) / (var * var * var),
            m8a: (s[3] / n) / (var * var * var * var),
        }
    } else {
        EvenMoments {
            variance: var,
            m4,
            kurtosis: f64::NAN,
            m6a: f64::NAN,
            m8a: f64::NAN,
        }
    }
}
