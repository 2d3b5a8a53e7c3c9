//! Time-synchronous averaging (TSA) and the gear signals and metrics derived from it.

use super::FeatureError;
use super::time::{EvenMoments, even_moments, ratio};
use crate::spectrum::{FftPlans, lane_min_max, lane_sum_by};
use realfft::num_complex::Complex;

/// A time-synchronous average: one revolution of a shaft on `L` equal angles.
#[derive(Debug, Clone, PartialEq)]
pub struct Tsa {
    /// The averaged revolution, `L` samples at angles `2 pi j / L`, `j = 0..L-1`, from the pulse.
    pub signal: Vec<f64>,
    /// Revolutions averaged `K`.
    pub revolutions_used: usize,
    /// Revolutions left out because a sample they need is NaN or infinite.
    pub revolutions_skipped: usize,
}

/// Keys' cubic convolution kernel with `a = -1/2` (Catmull-Rom) at position `u` (in samples).
///
/// For `u = i + mu`, `0 <= mu < 1`, the value is
/// `x[i-1] (-mu^3 + 2mu^2 - mu)/2 + x[i] (3mu^3 - 5mu^2 + 2)/2 + x[i+1] (-3mu^3 + 4mu^2 + mu)/2`
/// `+ x[i+2] (mu^3 - mu^2)/2`; it passes through the samples and reproduces quadratics exactly.
/// Indices outside the slice are clamped to its ends.
#[cold]
#[inline(never)]
fn keys_cubic(x: &[f64], u: f64) -> f64 {
    let fl = u.floor();
    let i = fl as isize;
    let n = x.len() as isize;
    let at = |k: isize| x[k.clamp(0, n - 1) as usize];
    keys_weights(u - fl, at(i - 1), at(i), at(i + 1), at(i + 2))
}

/// The Keys (`a = -1/2`) combination of four neighbouring samples at fraction `mu`, in Horner
/// form: `b + mu (c - a)/2 + mu^2 (a - 5b/2 + 2c - d/2) + mu^3 ((d - a)/2 + 3(b - c)/2)`.
#[inline(always)]
fn keys_weights(mu: f64, a: f64, b: f64, c: f64, d: f64) -> f64 {
    keys_horner(mu, keys_coefficients(a, b, c, d))
}

/// The polynomial coefficients `[b, (c - a)/2, a - 5b/2 + 2c - d/2, (d - a)/2 + 3(b - c)/2]` of
/// the Keys cubic between the middle samples `b` and `c`.
#[inline(always)]
fn keys_coefficients(a: f64, b: f64, c: f64, d: f64) -> [f64; 4] {
    let c1 = 0.5 * (c - a);
    let c2 = a - 2.5 * b + 2.0 * c - 0.5 * d;
    let c3 = 0.5 * (d - a) + 1.5 * (b - c);
    [b, c1, c2, c3]
}

/// `k0 + mu (k1 + mu (k2 + mu k3))`.
#[inline(always)]
fn keys_horner(mu: f64, [k0, k1, k2, k3]: [f64; 4]) -> f64 {
    k0 + mu * (k1 + mu * (k2 + mu * k3))
}

/// The Keys coefficients of every sample interval of one signal, computed once and shared by
/// the revolutions of every TSA of that signal: entry `i - 1` holds those of `[i, i + 1]`
/// (samples `i - 1 ..= i + 2`), `i = 1 ..= n - 3`. The same expressions as [`keys_weights`], so
/// the resampled values are bit-identical to evaluating the taps point by point.
#[derive(Debug, Default)]
pub(crate) struct KeysTable {
    coefficients: Vec<[f64; 4]>,
}

impl KeysTable {
    /// Fills the table for `x` (empty when `x` has fewer than four samples).
    pub(crate) fn build(&mut self, x: &[f64]) {
        self.coefficients.clear();
        let m = x.len().saturating_sub(3);
        if m == 0 {
            return;
        }
        let (a, b, c, d) = (&x[..m], &x[1..m + 1], &x[2..m + 2], &x[3..m + 3]);
        self.coefficients.extend(
            a.iter()
                .zip(b)
                .zip(c)
                .zip(d)
                .map(|(((&a, &b), &c), &d)| keys_coefficients(a, b, c, d)),
        );
    }
}

/// The Keys interpolation of `x` at position `u >= 0` from its coefficient table (see
/// [`resample_revolution`]).
#[inline(always)]
fn keys_at(x: &[f64], coefficients: &[[f64; 4]], u: f64) -> f64 {
    const MAGIC: f64 = 4_503_599_627_370_496.0; // 2^52
    const MANTISSA: u64 = (1 << 52) - 1;
    let rounded = u + MAGIC;
    let t = rounded - MAGIC;
    let up = t > u;
    let floor = if up { t - 1.0 } else { t };
    let i = (rounded.to_bits() & MANTISSA) as usize - up as usize;
    match coefficients.get(i.wrapping_sub(1)) {
        Some(&c) => keys_horner(u - floor, c),
        None => keys_cubic(x, u),
    }
}

/// Resamples one revolution: `rev[j]` at sample position `u0 + j du` (`u0 >= 0`); `table` is
/// the [`KeysTable`] of `x`.
///
/// Positions come from a float counter (no slow usize-to-float conversion), four at a time so
/// that their evaluations overlap. The floor `i` of a position `u` comes from the bits of
/// `u + 2^52`, which holds `u` rounded to the nearest integer in its low mantissa bits (exact
/// for `0 <= u < 2^51`), less one where that rounded up: the same `i` and `mu = u - i` as a
/// truncating cast, without the cast's saturation checks. Where a tap is missing (`i < 1` or
/// `i + 2 >= n`) [`keys_cubic`] clamps the indices.
fn resample_revolution(x: &[f64], table: &KeysTable, u0: f64, du: f64, rev: &mut [f64]) {
    let coefficients: &[[f64; 4]] = if table.coefficients.len() + 3 == x.len() {
        &table.coefficients
    } else {
        &[]
    };
    const W: usize = 4;
    let mut chunks = rev.chunks_exact_mut(W);
    let mut jf = 0.0;
    for chunk in &mut chunks {
        for (q, r) in chunk.iter_mut().enumerate() {
            *r = keys_at(x, coefficients, u0 + (jf + q as f64) * du);
        }
        jf += W as f64;
    }
    for r in chunks.into_remainder() {
        *r = keys_at(x, coefficients, u0 + jf * du);
        jf += 1.0;
    }
}

pub(crate) fn check_pulses(pulse_times_s: &[f64]) -> Result<(), FeatureError> {
    if pulse_times_s.len() < 2 {
        return Err(FeatureError::TooFewPulses {
            count: pulse_times_s.len(),
        });
    }
    for (i, w) in pulse_times_s.windows(2).enumerate() {
        if !(w[0].is_finite() && w[1].is_finite() && w[1] > w[0]) {
            return Err(FeatureError::PulseOrder {
                index: i + 1,
                previous_s: w[0],
                time_s: w[1],
            });
        }
    }
    Ok(())
}

/// Accumulates the TSA of `x` into `out` (its length is `L`), using `rev` (length `L`) as
/// scratch, with `table` the [`KeysTable`] of `x`; returns `(used, skipped)`. `out` is NaN when
/// no revolution was usable.
pub(crate) fn tsa_into(
    x: &[f64],
    table: &KeysTable,
    sample_rate_hz: f64,
    pulse_times_s: &[f64],
    out: &mut [f64],
    rev: &mut [f64],
) -> (usize, usize) {
    let l = out.len();
    out.fill(0.0);
    if x.is_empty() {
        out.fill(f64::NAN);
        return (0, 0);
    }
    let t_last = (x.len() - 1) as f64 / sample_rate_hz;
    let (mut used, mut skipped) = (0, 0);
    for w in pulse_times_s.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        if t0 < 0.0 || t1 > t_last {
            continue;
        }
        let u0 = t0 * sample_rate_hz;
        let du = (t1 - t0) * sample_rate_hz / l as f64;
        resample_revolution(x, table, u0, du, rev);
        // A NaN or infinity anywhere in the revolution makes its sum non-finite.
        if lane_sum_by(rev, |v| v).is_finite() {
            for (o, r) in out.iter_mut().zip(rev.iter()) {
                *o += r;
            }
            used += 1;
        } else {
            skipped += 1;
        }
    }
    if used == 0 {
        out.fill(f64::NAN);
    } else {
        let inv = 1.0 / used as f64;
        out.iter_mut().for_each(|o| *o *= inv);
    }
    (used, skipped)
}

/// Time-synchronous average of `x` over the revolutions marked by `pulse_times_s`.
///
/// `x[n]` is sampled at `t = n / fs` (s, the first sample at 0); `pulse_times_s` are strictly
/// increasing times of one pulse per revolution of the shaft under test, on the same clock. Each
/// revolution `[t_k, t_{k+1}]` lying within the samples is resampled at the `L = points_per_rev`
/// times `t_k + (j/L)(t_{k+1} - t_k)` (the speed taken as constant within a revolution) by
/// Keys' cubic convolution (Catmull-Rom, `a = -1/2`; Keys 1981, IEEE Trans. ASSP 29(6)):
/// exact at the samples and third-order accurate. On a unit sinusoid of `w = 2 pi f / fs`
/// rad/sample its error is `w^3 mu (1 - mu)(1 - 2 mu)/6 + O(w^4)` at fraction `mu` between
/// samples, at most about `w^3 / (36 sqrt 3)` (0.4 % at `fs/10`), where linear interpolation
/// reaches `w^2 / 8` (4.9 %).
/// The `K` revolutions are then averaged: `tsa[j] = (1/K) sum_k x_k(j)`. Components that are
/// not synchronous with the shaft fall by about `sqrt(K)` in amplitude (noise) or more
/// (a line at a fractional order).
///
/// Revolutions that need a NaN or infinite sample are skipped and counted.
///
/// ```
/// use gearcm::features::tsa;
/// let fs = 1000.0;
/// let x: Vec<f64> = (0..1000).map(|n| (2.0 * std::f64::consts::PI * 10.0 * n as f64 / fs).sin()).collect();
/// let pulses: Vec<f64> = (0..10).map(|k| k as f64 * 0.1).collect();
/// let avg = tsa(&x, fs, &pulses, 100).unwrap();
/// assert_eq!(avg.revolutions_used, 9);
/// assert!(tsa(&x, fs, &[0.5], 100).is_err()); // one pulse marks no revolution
/// ```
pub fn tsa(
    x: &[f64],
    sample_rate_hz: f64,
    pulse_times_s: &[f64],
    points_per_rev: usize,
) -> Result<Tsa, FeatureError> {
    if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
        return Err(FeatureError::SampleRate { sample_rate_hz });
    }
    if points_per_rev < MIN_POINTS_PER_REV {
        return Err(FeatureError::PointsPerRev {
            points: points_per_rev,
            min: MIN_POINTS_PER_REV,
        });
    }
    check_pulses(pulse_times_s)?;
    let mut signal = vec![0.0; points_per_rev];
    let mut rev = vec![0.0; points_per_rev];
    let mut table = KeysTable::default();
    table.build(x);
    let (used, skipped) = tsa_into(
        x,
        &table,
        sample_rate_hz,
        pulse_times_s,
        &mut signal,
        &mut rev,
    );
    if used == 0 {
        return Err(FeatureError::NoRevolution {
            samples: x.len(),
            duration_s: x.len() as f64 / sample_rate_hz,
            skipped,
        });
    }
    Ok(Tsa {
        signal,
        revolutions_used: used,
        revolutions_skipped: skipped,
    })
}

/// The fewest points per revolution a TSA accepts.
pub const MIN_POINTS_PER_REV: usize = 16;

/// Pulse times of a second shaft derived from the pulses of the first.
///
/// `pulse_times_s` mark one revolution of the first shaft each; the second shaft turns once every
/// `ratio` revolutions of the first (for the gear of a pair driven by a pinion with one pulse per
/// pinion revolution, `ratio = z_gear / z_pinion`). The first shaft's angle is taken as linear in
/// time between its pulses; the second shaft's pulses are at first-shaft revolutions
/// `0, ratio, 2 ratio, ...` counted from the first pulse, as far as the pulses reach.
pub fn derived_pulse_times(pulse_times_s: &[f64], ratio: f64) -> Vec<f64> {
    let mut out = Vec::new();
    if pulse_times_s.len() < 2 || !(ratio.is_finite() && ratio > 0.0) {
        return out;
    }
    let last = (pulse_times_s.len() - 1) as f64;
    let mut j = 0usize;
    loop {
        let p = j as f64 * ratio;
        if p > last + 1e-12 {
            break;
        }
        let i = (p.floor() as usize).min(pulse_times_s.len() - 2);
        let frac = p - i as f64;
        out.push(pulse_times_s[i] + frac * (pulse_times_s[i + 1] - pulse_times_s[i]));
        j += 1;
    }
    out
}

/// Which orders of a one-revolution TSA are regular, and which are the mesh sidebands.
///
/// On the FFT of an `L`-point TSA of one revolution, bin `k` is shaft order `k`. With `z` the
/// tooth count of the gear on the shaft (`mesh_order`) and `S = shaft_orders`:
///
/// - regular signal: orders `1..=S` and the mesh orders `h z`, `h >= 1`, kept; all else zeroed;
/// - residual signal: the TSA with DC, orders `1..=S` and the mesh orders zeroed;
/// - difference signal: the residual with the first-order sidebands `h z - 1`, `h z + 1` zeroed too.
///
/// Zeroing exact bins keeps every other order untouched, in amplitude and phase. Without a
/// tooth count (`mesh_order = None`) only DC and orders `1..=S` are removed: the difference
/// signal is then the residual, and mesh-based metrics are not computed.
/// `S = 3` by default (unbalance, misalignment and bent-shaft orders); the literature varies
/// (Lebold et al. 2000 keep "the shaft frequency and its harmonics" without a number).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OrderSpec {
    /// Tooth count of the gear on the shaft under test, if known (its mesh order).
    pub mesh_order: Option<usize>,
    /// Shaft orders `1..=S` counted as regular.
    pub shaft_orders: usize,
    /// Sideband orders on each side of the primary mesh order used for the NB4 envelope band.
    pub envelope_half_width_orders: usize,
}

impl Default for OrderSpec {
    fn default() -> Self {
        Self {
            mesh_order: None,
            shaft_orders: 3,
            envelope_half_width_orders: 6,
        }
    }
}

/// The gear-condition metrics of one shaft's TSA.
///
/// With `tsa` the TSA, `A(k) = 2 |X_k| / L` the amplitude of order `k` on its FFT, `z` the mesh
/// order, `d` the difference, `r` the residual and `g` the regular signal (see [`OrderSpec`]):
///
/// - `fm0 = (max tsa - min tsa) / sum_{h: h z <= L/2} A(h z)` (Stewart 1977; all mesh harmonics
///   below the TSA's Nyquist order);
/// - `fm4 = kurtosis(d)`, `m6a = N^2 sum d^6 / (sum d^2)^3`, `m8a = N^3 sum d^8/(sum d^2)^4`
///   (mean removed; see [`EvenMoments`]);
/// - `energy_ratio = rms(d) / rms(g)`;
/// - `sideband_index[h-1] = (A(h z - 1) + A(h z + 1)) / 2` and
///   `sideband_level_factor[h-1] = (A(h z - 1) + A(h z + 1)) / std(tsa)`, `h = 1, 2, 3`;
/// - the residual's and the band envelope's variance and fourth moment, from which NA4 and NB4
///   are formed over a run ([`super::Na4State`]).
///
/// The envelope is `|b + i H(b)|` with `b` the TSA band-passed (by bin zeroing) to orders
/// `z - W ..= z + W` (`W = envelope_half_width_orders`) and `H` the Hilbert transform.
#[derive(Debug, Clone, PartialEq)]
pub struct ShaftMetrics {
    /// Points per revolution `L`.
    pub points_per_rev: usize,
    /// RMS of the TSA (units).
    pub tsa_rms: f64,
    /// Population standard deviation of the TSA (units).
    pub tsa_std: f64,
    /// FM0; `None` without a mesh order.
    pub fm0: Option<f64>,
    /// Moments of the difference signal (FM4 = `difference.kurtosis`).
    pub difference: EvenMoments,
    /// Moments of the residual signal.
    pub residual: EvenMoments,
    /// Moments of the band envelope; `None` without a mesh order.
    pub envelope: Option<EvenMoments>,
    /// RMS of the difference over RMS of the regular signal.
    pub energy_ratio: f64,
    /// Mesh harmonic amplitudes `A(h z)`, `h = 1, 2, 3`, on the TSA (units).
    pub mesh_amplitude: [Option<f64>; 3],
    /// Sideband index per mesh harmonic (units).
    pub sideband_index: [Option<f64>; 3],
    /// Sideband level factor per mesh harmonic.
    pub sideband_level_factor: [Option<f64>; 3],
    /// Extent of the strongest event of the difference signal ([`event_spread`]); `None`
    /// without a mesh order.
    pub event_spread: Option<f64>,
}

/// Buffers reused between calls of [`shaft_metrics_with`].
#[derive(Debug, Default)]
pub(crate) struct TsaWork {
    input: Vec<f64>,
    bins: Vec<Complex<f64>>,
    masked: Vec<Complex<f64>>,
    regular: Vec<f64>,
    residual: Vec<f64>,
    difference: Vec<f64>,
    band: Vec<f64>,
    quadrature: Vec<f64>,
    classes: Vec<OrderClass>,
}

/// The regular, residual and difference signals of a one-revolution TSA (see [`OrderSpec`]).
#[derive(Debug, Clone, PartialEq)]
pub struct GearSignals {
    /// Regular signal (units).
    pub regular: Vec<f64>,
    /// Residual signal (units).
    pub residual: Vec<f64>,
    /// Difference signal (units).
    pub difference: Vec<f64>,
}

/// The regular, residual and difference signals of `tsa` (allocating; see [`OrderSpec`]).
pub fn gear_signals(tsa: &[f64], spec: &OrderSpec) -> GearSignals {
    let mut plans = FftPlans::new();
    let mut work = TsaWork::default();
    split_orders(tsa, spec, &mut plans, &mut work);
    GearSignals {
        regular: work.regular,
        residual: work.residual,
        difference: work.difference,
    }
}

/// The metrics of `tsa` (allocating; see [`ShaftMetrics`]).
pub fn shaft_metrics(tsa: &[f64], spec: &OrderSpec) -> ShaftMetrics {
    let mut plans = FftPlans::new();
    let mut work = TsaWork::default();
    shaft_metrics_with(tsa, spec, &mut plans, &mut work)
}

/// Class of each order bin: regular, first-order mesh sideband, or other (see [`OrderSpec`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum OrderClass {
    Other,
    Regular,
    Sideband,
}

/// Fills `classes` (one per bin `0..nb`) for `spec`, stepping through the mesh orders.
fn classify_orders(nb: usize, spec: &OrderSpec, classes: &mut Vec<OrderClass>) {
    classes.clear();
    classes.resize(nb, OrderClass::Other);
    if let Some(z) = spec.mesh_order {
        for m in (z..nb).step_by(z) {
            for k in [m - 1, m + 1] {
                if k > 0 && k < nb {
                    classes[k] = OrderClass::Sideband;
                }
            }
        }
        for m in (z..nb).step_by(z) {
            classes[m] = OrderClass::Regular;
        }
    }
    for class in classes.iter_mut().take(spec.shaft_orders + 1).skip(1) {
        *class = OrderClass::Regular;
    }
    classes[0] = OrderClass::Other;
}

/// Fills `work.bins` with the TSA spectrum and `work.regular/residual/difference`.
///
/// Two inverse transforms: the regular signal `g` and the sideband signal `s` are synthesised
/// from their bins; the residual is `tsa - mean - g` and the difference `residual - s`, which
/// equal the bin-zeroed inverses exactly in exact arithmetic (the transform is linear) and to
/// round-off in floating point.
fn split_orders(tsa: &[f64], spec: &OrderSpec, plans: &mut FftPlans, work: &mut TsaWork) {
    let l = tsa.len();
    let nb = l / 2 + 1;
    work.input.clear();
    work.input.extend_from_slice(tsa);
    work.bins.resize(nb, Complex::new(0.0, 0.0));
    plans.rfft(&mut work.input, &mut work.bins);
    classify_orders(nb, spec, &mut work.classes);
    let scale = 1.0 / l as f64;
    let zero = Complex::new(0.0, 0.0);
    for (class, out) in [
        (OrderClass::Regular, &mut work.regular),
        (OrderClass::Sideband, &mut work.difference),
    ] {
        work.masked.clear();
        work.masked.extend(
            work.bins
                .iter()
                .zip(&work.classes)
                .map(|(&b, &c)| if c == class { b * scale } else { zero }),
        );
        out.resize(l, 0.0);
        plans.irfft(&mut work.masked, out);
    }
    let mean = work.bins[0].re * scale;
    work.residual.clear();
    work.residual
        .extend(tsa.iter().zip(&work.regular).map(|(&x, &g)| x - mean - g));
    // `difference` holds the sideband signal until here.
    for (d, &r) in work.difference.iter_mut().zip(&work.residual) {
        *d = r - *d;
    }
}

/// The metrics of `tsa`, reusing FFT plans and buffers.
pub(crate) fn shaft_metrics_with(
    tsa: &[f64],
    spec: &OrderSpec,
    plans: &mut FftPlans,
    work: &mut TsaWork,
) -> ShaftMetrics {
    let l = tsa.len();
    split_orders(tsa, spec, plans, work);
    let nb = l / 2 + 1;
    let amp = |k: usize| -> Option<f64> {
        if k == 0 || k >= nb {
            return None;
        }
        let c = if l.is_multiple_of(2) && k == l / 2 {
            1.0
        } else {
            2.0
        };
        Some(c * work.bins[k].norm_sqr().sqrt() / l as f64)
    };
    let n = l as f64;
    let mean = lane_sum_by(tsa, |v| v) / n;
    let tsa_rms = (lane_sum_by(tsa, |v| v * v) / n).sqrt();
    let tsa_std = (lane_sum_by(tsa, |v| (v - mean) * (v - mean)) / n).sqrt();
    let (lo, hi) = lane_min_max(tsa);
    let difference = even_moments(&work.difference);
    let residual = even_moments(&work.residual);
    let regular_rms = (lane_sum_by(&work.regular, |v| v * v) / n).sqrt();
    let energy_ratio = ratio(difference.variance.sqrt(), regular_rms);

    let mut fm0 = None;
    let mut mesh_amplitude = [None; 3];
    let mut sideband_index = [None; 3];
    let mut sideband_level_factor = [None; 3];
    let mut envelope = None;
    if let Some(z) = spec.mesh_order {
        let sum_mesh: f64 = (1..)
            .map(|h| h * z)
            .take_while(|&k| k < nb)
            .filter_map(amp)
            .sum();
        if sum_mesh > 0.0 {
            fm0 = Some((hi - lo) / sum_mesh);
        }
        for h in 1..=3 {
            mesh_amplitude[h - 1] = amp(h * z);
            if let (Some(a), Some(b)) = (amp(h * z - 1), amp(h * z + 1)) {
                sideband_index[h - 1] = Some((a + b) / 2.0);
                sideband_level_factor[h - 1] = (tsa_std > 0.0).then(|| (a + b) / tsa_std);
            }
        }
        let top = if l.is_multiple_of(2) { nb - 2 } else { nb - 1 };
        let k_lo = z.saturating_sub(spec.envelope_half_width_orders).max(1);
        let k_hi = (z + spec.envelope_half_width_orders).min(top);
        if k_lo <= k_hi {
            let scale = 1.0 / n;
            let zero = Complex::new(0.0, 0.0);
            for quad in [false, true] {
                work.masked.clear();
                work.masked
                    .extend(work.bins.iter().enumerate().map(|(k, &b)| {
                        if (k_lo..=k_hi).contains(&k) {
                            // The Hilbert transform multiplies positive frequencies by -i.
                            if quad {
                                Complex::new(b.im, -b.re) * scale
                            } else {
                                b * scale
                            }
                        } else {
                            zero
                        }
                    }));
                let out = if quad {
                    &mut work.quadrature
                } else {
                    &mut work.band
                };
                out.resize(l, 0.0);
                plans.irfft(&mut work.masked, out);
            }
            for (b, q) in work.band.iter_mut().zip(&work.quadrature) {
                *b = (*b * *b + q * q).sqrt();
            }
            envelope = Some(even_moments(&work.band));
        }
    }
    ShaftMetrics {
        points_per_rev: l,
        tsa_rms,
        tsa_std,
        fm0,
        difference,
        residual,
        envelope,
        energy_ratio,
        mesh_amplitude,
        sideband_index,
        sideband_level_factor,
        event_spread: spec
            .mesh_order
            .and_then(|z| event_spread(&work.difference, z)),
    }
}

/// How far the strongest event of a difference signal `d` (one revolution of a gear with `z`
/// teeth, `L` points) reaches beyond one tooth pitch: `max(E_-1 - b, E_+1 - b, 0) / (E_0 - b)`.
///
/// The energy `d^2` is smoothed over an eighth of a pitch (`P = L / z` points, boxcar,
/// circular) to find the event centre `c`; the revolution is cut into `z` pitch windows with
/// window 0 centred on `c`; `E_k` is the energy of window `k`, and `b` the median window energy
/// (the background a local fault, one or two windows wide, leaves untouched).
///
/// A root crack weakens its tooth over the whole engagement (the contact ratio, about 1.6
/// pitches), so the stiffness changes at both ends and the difference signal has a second event
/// in a neighbouring pitch; a spall only weakens contact where it crosses the spall, one event.
/// On the logs of `datasets/sweeps/crack-spall-spread.toml` (seed pair, 1500 rpm, 1 s windows,
/// per-log medians): 0.28 to 0.33 for 2 to 6 mm cracks, 0.06 to 0.18 for 10 x 1 to 40 x 3 mm
/// spalls, 0.002 healthy. When the fault is weak against the background the measure tends to the
/// background's own value (about 0.8 for a healthy pair) and says nothing. `None` when `L < 2 z`
/// or the main window holds no energy above the background.
pub fn event_spread(d: &[f64], z: usize) -> Option<f64> {
    let l = d.len();
    if z < 3 || l < 2 * z {
        return None;
    }
    let p = l as f64 / z as f64;
    let w = ((p / 8.0).round() as usize).max(1);
    // Circular running mean of d^2 over w points, centred.
    let e: Vec<f64> = d.iter().map(|x| x * x).collect();
    let half = w / 2;
    let mut sum: f64 = (0..w).map(|j| e[(j + l - half) % l]).sum();
    let mut best = (f64::NEG_INFINITY, 0usize);
    for i in 0..l {
        if sum > best.0 {
            best = (sum, i);
        }
        // Slide the window [i - half, i - half + w) one step.
        sum += e[(i + w - half) % l] - e[(i + l - half) % l];
    }
    let c = best.1 as f64;
    let mut windows = vec![0.0; z];
    for (i, &ei) in e.iter().enumerate() {
        let mut pos = i as f64 - c;
        if pos > l as f64 / 2.0 {
            pos -= l as f64;
        } else if pos <= -(l as f64) / 2.0 {
            pos += l as f64;
        }
        let k = ((pos + p / 2.0) / p).floor() as i64;
        windows[k.rem_euclid(z as i64) as usize] += ei;
    }
    let mut sorted = windows.clone();
    sorted.sort_by(f64::total_cmp);
    let b = if z % 2 == 1 {
        sorted[z / 2]
    } else {
        0.5 * (sorted[z / 2 - 1] + sorted[z / 2])
    };
    let main = windows[0] - b;
    if !(main.is_finite() && main > 0.0) {
        return None;
    }
    let next = (windows[1] - b).max(windows[z - 1] - b).max(0.0);
    Some(next / main)
}
