//! Features (src/spectrum, src/features): closed forms, an independent numpy/scipy reference and
//! the error cases.
//!
//! The reference is `tests/data/features/reference.json`, written with the test signals
//! `tests/data/features/*.f64` (raw little-endian float64) by
//! `python3 tests/python/features_reference.py` (numpy 2.4.6, scipy 1.17.1, pinned in
//! `tests/python/requirements.txt`).

use gearcm::baseline::{FeatureSet, ShaftVariances, apply_star_metrics};
use gearcm::features::{
    Extractor, ExtractorConfig, FeatureError, FeatureRow, FeatureValue, Kinematics, Na4State,
    OrderSpec, RunState, SpeedSource, WindowFeatures, detect_fundamental, even_moments,
    gear_signals, shaft_metrics, time_stats, tsa,
};
use gearcm::spectrum::{EnvelopeAnalyzer, EnvelopeSpectrum, Welch, hann_peak};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use std::f64::consts::{PI, SQRT_2};

/// Tolerances of this file, each with the reason for its size.
mod tolerance {
    /// Closed forms evaluated on whole periods of exactly sampled signals: only round-off
    /// (sums of at most ~1e5 terms of size 1, relative error below 1e5 * 1.1e-16).
    pub const ROUNDOFF: f64 = 1e-10;
    /// Rust against numpy for the time-domain set: both sum the same numbers in different
    /// orders; recursive summation of n = 8,192 terms per lane has relative error at most
    /// n u = 9e-13, ratios of three sums at most three times that; 1e-11 leaves a factor 3.
    pub const TIME_VS_NUMPY: f64 = 1e-11;
    /// Rust against scipy for the Welch spectrum, relative to the largest bin: FFT round-off is
    /// O(u log2 M) of the largest bin (1e-15); pocketfft and RustFFT order their operations
    /// differently. 1e-9 is far below any window, scaling or segmenting error (>= 1e-3).
    pub const WELCH_VS_SCIPY: f64 = 1e-9;
    /// Rust against the numpy/scipy re-implementation of the full set (features_bench.py):
    /// the same formulas in float64, with FFTs (pocketfft, RustFFT) and sums in different
    /// orders (1e-13 relative on the lines); Hann interpolation and the moment ratios amplify
    /// that by a few units at most. 1e-9 still catches any change of definition.
    pub const FULL_VS_NUMPY: f64 = 1e-9;
    /// Statistical tests: five standard errors (a false alarm once in 1.7 million runs; the
    /// seeds are fixed, so a pass is reproducible).
    pub const SIGMAS: f64 = 5.0;
}

fn gaussian(n: usize, sigma: f64, seed: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let normal = Normal::new(0.0, sigma).unwrap();
    (0..n).map(|_| normal.sample(&mut rng)).collect()
}

fn assert_rel(got: f64, want: f64, tol: f64, what: &str) {
    let err = (got - want).abs() / want.abs().max(f64::MIN_POSITIVE);
    assert!(
        err <= tol,
        "{what}: got {got}, want {want}, relative error {err:e} > {tol:e}"
    );
}

fn assert_abs(got: f64, want: f64, tol: f64, what: &str) {
    let err = (got - want).abs();
    assert!(
        err <= tol,
        "{what}: got {got}, want {want}, error {err:e} > {tol:e}"
    );
}

fn some(v: Option<f64>, what: &str) -> f64 {
    v.unwrap_or_else(|| panic!("{what} is None"))
}

fn data_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/features")
}

fn load_signal(file: &str) -> Vec<f64> {
    let bytes = std::fs::read(data_dir().join(file)).expect("committed test signal");
    bytes
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

fn load_reference() -> serde_json::Value {
    let text = std::fs::read_to_string(data_dir().join("reference.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// `A sin(2 pi n / P)` over `periods` whole periods.
fn sine(amplitude: f64, period: usize, periods: usize) -> Vec<f64> {
    (0..period * periods)
        .map(|n| amplitude * (2.0 * PI * n as f64 / period as f64).sin())
        .collect()
}

// ---------------------------------------------------------------- time domain: closed forms

#[test]
fn sine_time_stats_match_closed_forms() {
    let (a, p) = (2.5, 1024);
    let s = time_stats(&sine(a, p, 16));
    // Closed forms of a sine sampled on whole periods (P a multiple of 4, so the samples hit
    // the crests): RMS A/sqrt 2, peak A, PPV 2A, crest sqrt 2, kurtosis 3/8 / (1/2)^2 = 1.5,
    // skewness 0 (odd symmetry).
    let tol = tolerance::ROUNDOFF;
    assert_rel(s.rms, a / SQRT_2, tol, "rms");
    assert_rel(s.peak, a, tol, "peak");
    assert_rel(s.ppv, 2.0 * a, tol, "ppv");
    assert_rel(s.crest_factor, SQRT_2, tol, "crest");
    assert_rel(s.kurtosis, 1.5, tol, "kurtosis");
    assert_abs(s.skewness, 0.0, tol, "skewness");
    // Mean |x| of the sampled sine: (1/P) sum_n |sin(2 pi n/P)| = 2 cot(pi/P) / P exactly
    // (sum of sines in arithmetic progression), so shape = (A/sqrt 2)/(2A cot(pi/P)/P) and
    // impulse = A/(2A cot(pi/P)/P); as P grows they tend to pi/(2 sqrt 2) and pi/2.
    let mean_abs = a * 2.0 / (p as f64 * (PI / p as f64).tan());
    assert_rel(s.shape_factor, a / SQRT_2 / mean_abs, tol, "shape");
    assert_rel(s.impulse_factor, a / mean_abs, tol, "impulse");
    // SRA: (mean sqrt|A sin|)^2 -> A (Gamma(3/4) / (sqrt(pi) Gamma(5/4)))^2 = 0.581816... A in the
    // continuum. Gamma(3/4) = 1.2254167024651776, Gamma(5/4) = 0.9064024770554771 (DLMF 5.4).
    // The sampled mean misses the continuum by the generalised Euler-Maclaurin term of the
    // |theta|^(1/2) zeros (Navot 1961): -2 zeta(-1/2) h^(3/2) per zero, two zeros a period,
    // h = 2 pi/P: a relative SRA error of 1.7e-4 here; tolerance 2.5e-4.
    let e = 1.225_416_702_465_177_6 / (PI.sqrt() * 0.906_402_477_055_477);
    assert_rel(s.sra, a * e * e, 2.5e-4, "sra");
    assert_rel(s.clearance_factor, 1.0 / (e * e), 2.5e-4, "clearance");
    assert_eq!(s.samples_used, (16 * p) as u64);
    assert_eq!(s.nonfinite_count, 0);
}

#[test]
fn gaussian_noise_kurtosis_is_three_within_five_standard_errors() {
    let n = 1_000_000;
    let s = time_stats(&gaussian(n, 1.7, 11));
    // Sample kurtosis of N Gaussian samples: mean 3, standard error sqrt(24/N); skewness: mean
    // 0, standard error sqrt(6/N) (Kendall and Stuart, Advanced Theory of Statistics I, 12.19).
    let se_k = (24.0 / n as f64).sqrt();
    let se_s = (6.0 / n as f64).sqrt();
    assert_abs(s.kurtosis, 3.0, tolerance::SIGMAS * se_k, "kurtosis");
    assert_abs(s.skewness, 0.0, tolerance::SIGMAS * se_s, "skewness");
    // RMS of zero-mean noise is sigma; the sample variance has relative standard error
    // sqrt(2/N), so the RMS sqrt(1/(2N)).
    assert_rel(
        s.rms,
        1.7,
        tolerance::SIGMAS * (0.5 / n as f64).sqrt(),
        "rms",
    );
}

#[test]
fn large_offset_does_not_spoil_kurtosis() {
    // A unit sine riding on 1e6: the two-pass central moments keep kurtosis 1.5. Storing
    // 1e6 + sin rounds each sample by up to ulp(1e6)/2 = 5.8e-11, so the moments move by a
    // few 1e-10; raw power sums would lose all digits (1e24 against 0.375).
    let x: Vec<f64> = sine(1.0, 1024, 16).into_iter().map(|v| v + 1e6).collect();
    let s = time_stats(&x);
    assert_abs(s.kurtosis, 1.5, 1e-8, "kurtosis");
    assert_abs(s.skewness, 0.0, 1e-8, "skewness");
    assert_rel(s.mean, 1e6, tolerance::ROUNDOFF, "mean");
}

#[test]
fn nonfinite_samples_are_counted_and_excluded() {
    let clean = gaussian(10_000, 1.0, 12);
    let mut dirty = Vec::with_capacity(clean.len() + 30);
    for (i, &v) in clean.iter().enumerate() {
        dirty.push(v);
        match i % 400 {
            7 => dirty.push(f64::NAN),
            123 => dirty.push(f64::INFINITY),
            301 => dirty.push(f64::NEG_INFINITY),
            _ => {}
        }
    }
    let inserted = dirty.len() - clean.len();
    assert_eq!(inserted, 75);
    let a = time_stats(&clean);
    let b = time_stats(&dirty);
    assert_eq!(b.nonfinite_count, inserted as u64);
    assert_eq!(b.samples_used, clean.len() as u64);
    // Same finite values, only the lane each lands in differs: round-off only.
    let tol = tolerance::ROUNDOFF;
    for (what, x, y) in [
        ("rms", a.rms, b.rms),
        ("sra", a.sra, b.sra),
        ("ppv", a.ppv, b.ppv),
        ("peak", a.peak, b.peak),
        ("kurtosis", a.kurtosis, b.kurtosis),
        ("crest", a.crest_factor, b.crest_factor),
        ("shape", a.shape_factor, b.shape_factor),
        ("impulse", a.impulse_factor, b.impulse_factor),
        ("clearance", a.clearance_factor, b.clearance_factor),
    ] {
        assert_rel(y, x, tol, what);
    }
    assert_abs(b.skewness, a.skewness, tol, "skewness");
    // All non-finite: nothing to average, and it says so.
    let none = time_stats(&[f64::NAN, f64::INFINITY]);
    assert_eq!(none.samples_used, 0);
    assert_eq!(none.nonfinite_count, 2);
    assert!(none.rms.is_nan() && none.kurtosis.is_nan());
}

// ---------------------------------------------------------- agreement with numpy and scipy

#[test]
fn time_stats_match_numpy_scipy_reference() {
    let reference = load_reference();
    let signals = reference["signals"].as_object().unwrap();
    assert_eq!(signals.len(), 4);
    for (name, entry) in signals {
        let x = load_signal(entry["file"].as_str().unwrap());
        assert_eq!(x.len() as u64, entry["samples"].as_u64().unwrap());
        let s = time_stats(&x);
        let t = &entry["time"];
        assert_eq!(
            s.samples_used,
            t["samples_used"].as_u64().unwrap(),
            "{name}"
        );
        assert_eq!(
            s.nonfinite_count,
            t["nonfinite_count"].as_u64().unwrap(),
            "{name}"
        );
        let want = |k: &str| t[k].as_f64().unwrap();
        let tol = tolerance::TIME_VS_NUMPY;
        for (k, got) in [
            ("rms", s.rms),
            ("sra", s.sra),
            ("ppv", s.ppv),
            ("peak", s.peak),
            ("std", s.std),
            ("crest_factor", s.crest_factor),
            ("kurtosis", s.kurtosis),
            ("shape_factor", s.shape_factor),
            ("impulse_factor", s.impulse_factor),
            ("clearance_factor", s.clearance_factor),
        ] {
            assert_rel(got, want(k), tol, &format!("{name} {k}"));
        }
        // Mean and skewness can be near zero: compare against the scale they are sums of
        // (the standard deviation, and 1 for the dimensionless skewness).
        assert_abs(
            s.mean,
            want("mean"),
            tol * s.rms.max(s.std),
            &format!("{name} mean"),
        );
        assert_abs(
            s.skewness,
            want("skewness"),
            tol,
            &format!("{name} skewness"),
        );
    }
}

#[test]
fn welch_matches_scipy_reference() {
    let reference = load_reference();
    let fs = reference["sample_rate_hz"].as_f64().unwrap();
    let mut checked = 0;
    for (name, entry) in reference["signals"].as_object().unwrap() {
        let Some(w) = entry.get("welch") else {
            continue;
        };
        let x = load_signal(entry["file"].as_str().unwrap());
        let m = w["nperseg"].as_u64().unwrap() as usize;
        let overlap = w["noverlap"].as_u64().unwrap() as usize;
        let mut welch = Welch::new(fs, m, overlap).unwrap();
        let spec = welch.spectrum(&x).unwrap();
        assert_rel(
            spec.frequency_step_hz,
            w["frequency_step_hz"].as_f64().unwrap(),
            1e-15,
            "df",
        );
        assert_eq!(spec.segments_used, (x.len() - m) / (m - overlap) + 1);
        for key in ["psd", "amplitude"] {
            let want: Vec<f64> = w[key]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            let got = if key == "psd" {
                &spec.psd
            } else {
                &spec.amplitude
            };
            assert_eq!(got.len(), want.len(), "{name} {key} bins");
            let scale = want.iter().copied().fold(0.0, f64::max);
            for (k, (g, r)) in got.iter().zip(&want).enumerate() {
                assert_abs(
                    *g,
                    *r,
                    tolerance::WELCH_VS_SCIPY * scale,
                    &format!("{name} {key} bin {k}"),
                );
            }
        }
        checked += 1;
    }
    assert_eq!(checked, 3);
}

#[test]
fn full_set_matches_numpy_reimplementation() {
    // reference.json "gear_windows": every window of the gear signal through
    // tests/python/features_bench.py's `full_set` (numpy/scipy, written independently of the
    // Rust code from the same definitions), NA4/NB4 accumulated over the run of four windows.
    let reference = load_reference();
    let fs = reference["sample_rate_hz"].as_f64().unwrap();
    let g = &reference["gear_windows"];
    let n = g["window_len"].as_u64().unwrap() as usize;
    let windows = g["windows"].as_array().unwrap();
    assert_eq!(windows.len(), 4);
    let x = load_signal("gear.f64");
    let mut ex = Extractor::new(fs, n, ExtractorConfig::for_window(fs, n)).unwrap();
    let kin = Kinematics::new(
        Some(22),
        Some(133),
        SpeedSource::Constant {
            pinion_shaft_hz: 25.0,
        },
    )
    .unwrap();
    let mut run = RunState::default();
    let mut compared = 0;
    for (i, want) in windows.iter().enumerate() {
        let f = ex
            .extract(&x[i * n..(i + 1) * n], (i * n) as f64 / fs, &kin, &mut run)
            .unwrap();
        let cols = f.columns();
        for (key, value) in want.as_object().unwrap() {
            let got = cols
                .iter()
                .find(|(name, _)| name == key)
                .unwrap_or_else(|| panic!("no column {key}"))
                .1;
            match got {
                FeatureValue::Float(v) => assert_rel(
                    some(v, key),
                    value.as_f64().unwrap(),
                    tolerance::FULL_VS_NUMPY,
                    &format!("window {i} {key}"),
                ),
                FeatureValue::Count(v) => {
                    assert_eq!(v, value.as_u64().unwrap(), "window {i} {key}")
                }
                FeatureValue::Text(t) => panic!("{key} is text {t}"),
                FeatureValue::UtcMicros(t) => panic!("{key} is a time {t:?}"),
            }
            compared += 1;
        }
    }
    assert!(compared >= 4 * 40, "compared {compared} values");
}

// ------------------------------------------------------------------------ spectrum: closed forms

#[test]
fn welch_reads_on_bin_sine_amplitude_and_parseval() {
    let (fs, m, a) = (1000.0, 1024, 3.0);
    let f = 100.0 * fs / m as f64; // on bin 100
    let x: Vec<f64> = (0..8 * m)
        .map(|n| a * (2.0 * PI * f * n as f64 / fs + 0.4).sin())
        .collect();
    let spec = Welch::new(fs, m, m / 2).unwrap().spectrum(&x).unwrap();
    // Coherent-gain correction: a sine on a bin reads its amplitude.
    assert_rel(spec.amplitude[100], a, tolerance::ROUNDOFF, "amplitude");
    // ENBW correction: the PSD integrates to the mean square A^2/2 (Parseval; the periodic
    // Hann leaves an on-bin tone in bins 99..=101 only).
    let power: f64 = spec.psd.iter().sum::<f64>() * spec.frequency_step_hz;
    assert_rel(power, a * a / 2.0, tolerance::ROUNDOFF, "parseval");
    let peak = spec.peak_near(f, 1).unwrap();
    assert_rel(peak.amplitude, a, tolerance::ROUNDOFF, "peak amplitude");
    assert_rel(peak.frequency_hz, f, tolerance::ROUNDOFF, "peak frequency");
}

#[test]
fn hann_interpolation_recovers_an_off_bin_tone() {
    // A tone 0.3 bin off: the bin itself reads W(0.3) = sin(0.3 pi)/(0.3 pi (1 - 0.09)) = 0.943
    // of the amplitude (scalloping); the two-bin Hann interpolation recovers it. Its formula is
    // the large-M limit; for M = 4096 and a line 100 bins from DC the residual errors (O(1/M)
    // in the kernel, the negative-frequency image leaking about 1/(2 * 100)^3) stay below 1e-5.
    let (fs, m, a) = (4096.0, 4096, 1.0);
    let f = 100.3;
    let x: Vec<f64> = (0..m)
        .map(|n| a * (2.0 * PI * f * n as f64 / fs).cos())
        .collect();
    let spec = Welch::new(fs, m, 0).unwrap().spectrum(&x).unwrap();
    let pd = 0.3 * PI;
    assert_rel(
        spec.amplitude[100],
        pd.sin() / (pd * 0.91),
        1e-3,
        "scalloped bin",
    );
    let p = hann_peak(&spec.amplitude, spec.frequency_step_hz, f, 1).unwrap();
    assert_rel(p.amplitude, a, 1e-5, "interpolated amplitude");
    assert_abs(p.frequency_hz, f, 1e-4, "interpolated frequency");
}

#[test]
fn envelope_spectrum_reads_modulation_depth() {
    // x = A (1 + m cos(2 pi f_s t)) cos(2 pi f_c t): the envelope is A (1 + m cos(2 pi f_s t)),
    // so its mean is A and its spectrum reads A m at f_s and nothing at 2 f_s (all tones on bins
    // of the 1 s window: exact up to round-off).
    let (fs, n) = (8192.0, 8192);
    let (a, m, f_c, f_s) = (2.0, 0.4, 1000.0, 25.0);
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            a * (1.0 + m * (2.0 * PI * f_s * t).cos()) * (2.0 * PI * f_c * t + 0.3).cos()
        })
        .collect();
    let mut env = EnvelopeAnalyzer::new(fs, n).unwrap();
    let mut out = EnvelopeSpectrum::default();
    assert!(env.compute(&x, f_c - 162.5, f_c + 162.5, &mut out).unwrap());
    assert_rel(out.mean, a, tolerance::ROUNDOFF, "envelope mean");
    let p1 = out.peak_near(f_s, 1).unwrap();
    assert_rel(p1.amplitude, a * m, tolerance::ROUNDOFF, "envelope line");
    let p2 = out.peak_near(2.0 * f_s, 1).unwrap();
    assert_abs(p2.amplitude, 0.0, tolerance::ROUNDOFF, "no second harmonic");
    // A gap in the window: no envelope rather than an invented one.
    let mut gap = x.clone();
    gap[10] = f64::NAN;
    assert!(!env.compute(&gap, 900.0, 1100.0, &mut out).unwrap());
}

// --------------------------------------------------------------------------------- TSA

#[test]
fn tsa_attenuates_asynchronous_noise_by_sqrt_k() {
    // fs/f_shaft = 1000 samples per revolution and L = 1000: the TSA samples the input exactly,
    // so tsa[j] is the mean of K independent N(0, 1) samples, with variance 1/K. The sample
    // variance of L such values has relative standard error sqrt(2/L), the std sqrt(1/(2L)).
    let (fs, l) = (10_000.0, 1000);
    for k in [25usize, 400] {
        let x = gaussian(k * l + 1, 1.0, 13 + k as u64);
        let pulses: Vec<f64> = (0..=k).map(|r| r as f64 * 0.1).collect();
        let avg = tsa(&x, fs, &pulses, l).unwrap();
        assert_eq!(avg.revolutions_used, k);
        let n = l as f64;
        let mean = avg.signal.iter().sum::<f64>() / n;
        let std = (avg.signal.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
        assert_rel(
            std * (k as f64).sqrt(),
            1.0,
            tolerance::SIGMAS * (1.0 / (2.0 * n)).sqrt(),
            &format!("sqrt(K) std, K = {k}"),
        );
    }
}

#[test]
fn tsa_resampling_error_is_within_the_keys_bound() {
    // A shaft at 9.7 Hz sampled at 10 kHz (1030.9 samples a revolution) resampled to L = 1024:
    // interpolation at fractional positions. Order 50 is 485 Hz, w = 2 pi 485/1e4 = 0.305
    // rad/sample: Keys' kernel errs by at most w^3/(36 sqrt 3) (leading term; the next is
    // O(w^4), a few per cent of it here): tolerance 1.25 times that.
    let (fs, f_shaft, l, order) = (10_000.0, 9.7, 1024, 50.0);
    let n = 30_000;
    let x: Vec<f64> = (0..n)
        .map(|i| (2.0 * PI * order * f_shaft * i as f64 / fs + 0.2).cos())
        .collect();
    let pulses: Vec<f64> = (0..=29).map(|r| r as f64 / f_shaft).collect();
    let avg = tsa(&x, fs, &pulses, l).unwrap();
    assert_eq!(avg.revolutions_used, 29);
    let w = 2.0 * PI * order * f_shaft / fs;
    let bound = 1.25 * w.powi(3) / (36.0 * 3f64.sqrt());
    for (j, v) in avg.signal.iter().enumerate() {
        let exact = (2.0 * PI * order * j as f64 / l as f64 + 0.2).cos();
        assert_abs(*v, exact, bound, &format!("tsa point {j}"));
    }
}

/// A one-revolution test signal on `L` points: a sum of `(order, amplitude, phase)` cosines.
fn orders_signal(l: usize, parts: &[(usize, f64, f64)]) -> Vec<f64> {
    (0..l)
        .map(|j| {
            let th = 2.0 * PI * j as f64 / l as f64;
            parts
                .iter()
                .map(|&(o, a, ph)| a * (o as f64 * th + ph).cos())
                .sum()
        })
        .collect()
}

/// `E[(c cos u + b cos v)^(2n)]` for two cosines whose frequency combinations up to order 2n
/// never cancel: `sum_j C(2n, 2j) c^(2j) b^(2n-2j) E cos^(2j) E cos^(2n-2j)`, with
/// `E cos^(2j) = C(2j, j)/4^j`.
fn two_tone_moment(c: f64, b: f64, two_n: u32) -> f64 {
    let binom =
        |n: u32, k: u32| -> f64 { (0..k).map(|i| (n - i) as f64 / (i + 1) as f64).product() };
    let ecos = |p: u32| binom(p, p / 2) / 4f64.powi(p as i32 / 2);
    (0..=two_n / 2)
        .map(|j| {
            let p = 2 * j;
            binom(two_n, p)
                * c.powi(p as i32)
                * b.powi((two_n - p) as i32)
                * ecos(p)
                * ecos(two_n - p)
        })
        .sum()
}

#[test]
fn order_zeroing_splits_regular_residual_and_difference() {
    // L = 512, z = 20: order 1 and mesh orders 20, 40 are regular; 19 and 21 are first-order
    // sidebands (residual only); 7 and 45 survive into the difference signal.
    let l = 512;
    let regular = [(1, 0.7, 0.1), (20, 2.0, 0.0), (40, 0.6, 0.3)];
    let sidebands = [(19, 0.25, 0.5), (21, 0.25, 0.9)];
    let rest = [(7, 1.0, 0.5), (45, 0.5, 0.0)];
    let all: Vec<_> = regular
        .iter()
        .chain(&sidebands)
        .chain(&rest)
        .copied()
        .collect();
    let x = orders_signal(l, &all);
    let spec = OrderSpec {
        mesh_order: Some(20),
        ..OrderSpec::default()
    };
    let g = gear_signals(&x, &spec);
    let residual: Vec<_> = sidebands.iter().chain(&rest).copied().collect();
    let tol = tolerance::ROUNDOFF;
    for (what, got, want) in [
        ("regular", &g.regular, orders_signal(l, &regular)),
        ("residual", &g.residual, orders_signal(l, &residual)),
        ("difference", &g.difference, orders_signal(l, &rest)),
    ] {
        for (j, (a, b)) in got.iter().zip(&want).enumerate() {
            assert_abs(*a, *b, tol, &format!("{what}[{j}]"));
        }
    }
    let m = shaft_metrics(&x, &spec);
    let (c, b) = (1.0, 0.5);
    let var_d = (c * c + b * b) / 2.0;
    // FM4, M6A, M8A of c cos 7t + b cos 45t: no sum of up to eight terms +-7 and +-45 cancels
    // (7a = -45b has no solution with |a| + |b| <= 8 but 0) or aliases on 512 points (such sums
    // stay within +-360), so the moments are the two-tone closed forms. (On 256 points
    // 6 * 45 - 2 * 7 = 256 would alias into M8A.)
    assert_rel(m.difference.variance, var_d, tol, "difference variance");
    assert_rel(
        m.difference.kurtosis,
        two_tone_moment(c, b, 4) / var_d.powi(2),
        tol,
        "fm4",
    );
    assert_rel(
        m.difference.m6a,
        two_tone_moment(c, b, 6) / var_d.powi(3),
        tol,
        "m6a",
    );
    assert_rel(
        m.difference.m8a,
        two_tone_moment(c, b, 8) / var_d.powi(4),
        tol,
        "m8a",
    );
    let var_reg = (0.7f64.powi(2) + 4.0 + 0.36) / 2.0;
    assert_rel(
        m.energy_ratio,
        (var_d / var_reg).sqrt(),
        tol,
        "energy ratio",
    );
    // FM0 = PPV(tsa) / (A(20) + A(40)); SI = (A(19) + A(21))/2; SLF = (A(19) + A(21))/std.
    let ppv = x.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - x.iter().copied().fold(f64::INFINITY, f64::min);
    assert_rel(some(m.fm0, "fm0"), ppv / 2.6, tol, "fm0");
    let std = (all.iter().map(|p| p.1 * p.1).sum::<f64>() / 2.0).sqrt();
    assert_rel(some(m.sideband_index[0], "si"), 0.25, tol, "sideband index");
    assert_rel(
        some(m.sideband_level_factor[0], "slf"),
        0.5 / std,
        tol,
        "sideband level factor",
    );
    assert_abs(
        some(m.sideband_index[1], "si h2"),
        0.0,
        tol,
        "no sidebands at h2",
    );
    assert_rel(
        some(m.mesh_amplitude[1], "A(40)"),
        0.6,
        tol,
        "mesh amplitude h2",
    );
    assert_rel(m.tsa_std, std, tol, "tsa std");
}

#[test]
fn fm4_m6a_m8a_of_gaussian_noise_are_3_15_105() {
    // Normalised moments of N Gaussian samples: 3, 15, 105 with standard errors from the delta
    // method, sqrt(24/N), sqrt(6120/N) and sqrt(1663200/N) (Var(x^6) - 90 Cov(x^6, x^2)
    // + 2025 Var(x^2) = 10170 - 8100 + 4050; likewise 2016000 - 705600 + 352800 for M8A;
    // checked against 2,000 numpy replicates of N = 1e4: 81 and 1331 observed against 78 and
    // 1290).
    let n = 1_000_000;
    let m = even_moments(&gaussian(n, 0.3, 14));
    let se = |v: f64| tolerance::SIGMAS * (v / n as f64).sqrt();
    assert_abs(m.kurtosis, 3.0, se(24.0), "fm4");
    assert_abs(m.m6a, 15.0, se(6120.0), "m6a");
    assert_abs(m.m8a, 105.0, se(1_663_200.0), "m8a");

    // Through the order split: the difference signal of Gaussian noise is Gaussian (bin zeroing
    // is a linear map), so the same closed forms hold with N = L = 65536 points. (About 30 % of
    // the bins are zeroed, which correlates neighbouring points; the standard errors are those
    // of independent samples, slightly optimistic, and five of them still leave margin.)
    let l = 65_536;
    let x = gaussian(l, 1.0, 15);
    let spec = OrderSpec {
        mesh_order: Some(20),
        ..OrderSpec::default()
    };
    let d = shaft_metrics(&x, &spec).difference;
    let se_l = |v: f64| tolerance::SIGMAS * (v / l as f64).sqrt();
    assert_abs(d.kurtosis, 3.0, se_l(24.0), "fm4 of difference");
    assert_abs(d.m6a, 15.0, se_l(6120.0), "m6a of difference");
    assert_abs(d.m8a, 105.0, se_l(1_663_200.0), "m8a of difference");
}

#[test]
fn na4_follows_the_run_mean_variance() {
    // Residual signals that are sines of amplitude a: variance a^2/2, fourth moment 3 a^4/8.
    // Windows 1, 1, 1, 2: NA4 after the first is 1.5 (its own kurtosis) and after the fourth
    // (3 * 16/8) / ((3 * 0.5 + 2)/4)^2 = 6 / 0.765625.
    let mut state = Na4State::new();
    let mut last = None;
    for (i, a) in [1.0, 1.0, 1.0, 2.0].into_iter().enumerate() {
        let m = even_moments(&sine(a, 256, 4));
        last = state.update(m.variance, m.m4);
        if i == 0 {
            assert_rel(some(last, "na4"), 1.5, tolerance::ROUNDOFF, "first window");
        }
    }
    assert_rel(
        some(last, "na4"),
        6.0 / 0.765625,
        tolerance::ROUNDOFF,
        "fourth window",
    );
    assert_eq!(state.windows(), 4);
    assert_eq!(state.update(f64::NAN, 1.0), None);
    assert_eq!(state.windows(), 4);
}

// --------------------------------------------------------------------------- extractor

/// Cosines `(frequency_hz, amplitude, phase)` sampled at `fs`.
fn tones(fs: f64, n: usize, parts: &[(f64, f64, f64)]) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            parts
                .iter()
                .map(|&(f, a, ph)| a * (2.0 * PI * f * t + ph).cos())
                .sum()
        })
        .collect()
}

#[test]
fn amplitude_modulated_mesh_gives_its_sideband_energy_ratio() {
    // fs 8192 Hz, Welch segments of 8192 (1 Hz bins), window 32768. Pinion 21 Hz, z_p = 20,
    // z_g = 70: mesh 420 Hz, gear 6 Hz. Every line is on a bin, and any two lines are at least
    // three bins apart (gear sidebands at +-6k, pinion at +-21k: closest |18 - 21| = 3), so the
    // periodic Hann leaves each line's bin and its neighbours to itself and every line reads its
    // exact amplitude: SER_h = sum_k (a_k^- + a_k^+) / A_h exactly.
    let (fs, n) = (8192.0, 32_768);
    let (f_p, f_g, f_m) = (21.0, 6.0, 420.0);
    let mesh = [1.0, 0.6, 0.3];
    let mut parts = Vec::new();
    let mut want_ser = [0.0; 3];
    let mut want_ser_gear = [0.0; 3];
    for h in 0..3 {
        let centre = (h + 1) as f64 * f_m;
        parts.push((centre, mesh[h], 0.3 * h as f64));
        for k in 1..=6 {
            let kf = k as f64;
            let (lo, hi) = (0.08 / kf * (1.0 + 0.2 * h as f64), 0.05 / kf);
            parts.push((centre - kf * f_p, lo, 0.1 * kf));
            parts.push((centre + kf * f_p, hi, 0.2 * kf));
            want_ser[h] += (lo + hi) / mesh[h];
            let (glo, ghi) = (0.03 / kf, 0.02 / kf * (1.0 + 0.1 * h as f64));
            parts.push((centre - kf * f_g, glo, 0.7 * kf));
            parts.push((centre + kf * f_g, ghi, 0.4 * kf));
            want_ser_gear[h] += (glo + ghi) / mesh[h];
        }
    }
    let x = tones(fs, n, &parts);
    let mut cfg = ExtractorConfig::for_window(fs, n);
    cfg.welch_segment_len = 8192;
    cfg.welch_overlap_len = 4096;
    let mut ex = Extractor::new(fs, n, cfg).unwrap();
    let kin = Kinematics::new(
        Some(20),
        Some(70),
        SpeedSource::Constant {
            pinion_shaft_hz: f_p,
        },
    )
    .unwrap();
    let f = ex.extract(&x, 0.0, &kin, &mut RunState::default()).unwrap();
    let tol = 1e-9; // round-off of 8192-point FFTs relative to lines 100 times smaller
    for (h, (ser, ser_g)) in [
        (f.ser_h1, f.ser_gear_h1),
        (f.ser_h2, f.ser_gear_h2),
        (f.ser_h3, f.ser_gear_h3),
    ]
    .into_iter()
    .enumerate()
    {
        assert_rel(
            some(ser, "ser"),
            want_ser[h],
            tol,
            &format!("ser h{}", h + 1),
        );
        assert_rel(
            some(ser_g, "ser gear"),
            want_ser_gear[h],
            tol,
            &format!("ser gear h{}", h + 1),
        );
    }
    assert_rel(
        some(f.mesh_amplitude_h2, "A2"),
        0.6,
        tol,
        "mesh amplitude h2",
    );
    assert_rel(
        some(f.mesh_frequency_h3_hz, "f3"),
        1260.0,
        tol,
        "mesh frequency h3",
    );
    assert_eq!(f.mesh_frequency_hz, Some(f_m));
    assert_eq!(f.gear_shaft_frequency_hz, Some(f_g));
    assert_eq!(f.speed_source, "constant");
}

#[test]
fn extractor_gear_metrics_match_closed_forms() {
    // fs 10240 Hz, window 1 s, pinion 20 Hz: 512 samples a revolution, TSA of L = 512 points on
    // the samples themselves, 19 whole revolutions (pulses at 0, 0.05, ..., 0.95 s; the next
    // revolution would end after the last sample). Pinion orders: 1 (a1), mesh 20 (am),
    // sidebands 19 and 21 (s), and 7 (c) and 45 (b) which survive into the difference signal.
    let (fs, n, f_p) = (10_240.0, 10_240, 20.0);
    let (a1, am, s, c, b) = (0.4, 2.0, 0.3, 1.0, 0.5);
    let parts = [
        (f_p, a1, 0.2),
        (20.0 * f_p, am, 0.0),
        (19.0 * f_p, s, 0.0),
        (21.0 * f_p, s, 0.2),
        (7.0 * f_p, c, 0.5),
        (45.0 * f_p, b, 0.0),
    ];
    let x = tones(fs, n, &parts);
    let var_res = (2.0 * s * s + c * c + b * b) / 2.0;
    let var_d = (c * c + b * b) / 2.0;
    let mut ex = Extractor::new(fs, n, ExtractorConfig::for_window(fs, n)).unwrap();
    let kin = Kinematics::new(
        Some(20),
        None,
        SpeedSource::Constant {
            pinion_shaft_hz: f_p,
        },
    )
    .unwrap();
    let f = ex.extract(&x, 0.0, &kin, &mut RunState::default()).unwrap();
    // The TSA points sit within 1e-12 samples of the samples: round-off only, but through
    // Keys weights of that size: 1e-9 relative.
    let tol = 1e-9;
    assert_eq!(f.tsa_revolutions, 19);
    assert_eq!(f.tsa_points_per_rev, 512);
    assert_rel(
        some(f.residual_variance, "var r"),
        var_res,
        tol,
        "residual variance",
    );
    assert_rel(
        some(f.difference_variance, "var d"),
        var_d,
        tol,
        "difference variance",
    );
    assert_rel(
        some(f.fm4, "fm4"),
        two_tone_moment(c, b, 4) / var_d.powi(2),
        tol,
        "fm4",
    );
    assert_rel(
        some(f.m6a, "m6a"),
        two_tone_moment(c, b, 6) / var_d.powi(3),
        tol,
        "m6a",
    );
    assert_rel(
        some(f.m8a, "m8a"),
        two_tone_moment(c, b, 8) / var_d.powi(4),
        tol,
        "m8a",
    );
    assert_rel(
        some(f.energy_ratio, "er"),
        (var_d / ((a1 * a1 + am * am) / 2.0)).sqrt(),
        tol,
        "energy ratio",
    );
    let rev: Vec<f64> = tones(512.0 * f_p, 512, &parts);
    let ppv = rev.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - rev.iter().copied().fold(f64::INFINITY, f64::min);
    assert_rel(some(f.fm0, "fm0"), ppv / am, tol, "fm0");
    let std = (parts.iter().map(|p| p.1 * p.1).sum::<f64>() / 2.0).sqrt();
    assert_rel(some(f.sideband_index_h1, "si"), s, tol, "sideband index");
    assert_rel(
        some(f.sideband_level_factor_h1, "slf"),
        2.0 * s / std,
        tol,
        "sideband level factor",
    );
    // NA4* and FM4* need a baseline: the extractor leaves them out, the baseline stage forms
    // them. One window: the run mean is this window's variance; a healthy residual variance of
    // twice it gives NA4* = NA4 / 4. FM4* against the window's own difference variance is FM4.
    assert_eq!((f.na4_star, f.fm4_star), (None, None));
    let row = FeatureRow {
        features: f.clone(),
        ..FeatureRow::default()
    };
    let mut set = FeatureSet::from_rows(&[row]);
    let healthy = ShaftVariances {
        pinion_residual: Some(2.0 * var_res),
        pinion_difference: Some(var_d),
        ..ShaftVariances::default()
    };
    apply_star_metrics(&mut set, &[healthy]);
    let n = WindowFeatures::NAMES;
    let na4 = some(f.na4, "na4");
    let star = |name| set.value(&set.records[0], name);
    assert_rel(star(n.na4_star), na4 / 4.0, tol, "na4*");
    assert_rel(star(n.fm4_star), some(f.fm4, "fm4"), tol, "fm4*");
    assert!(
        star(n.na4_star_gear).is_nan(),
        "no gear baseline: no gear NA4*"
    );
    // Welch (segments of 4096, 2.5 Hz bins): all lines on bins, 8 bins apart.
    assert_rel(some(f.mesh_amplitude_h1, "A1"), am, tol, "mesh amplitude");
    assert_rel(
        some(f.mesh_frequency_h1_hz, "f1"),
        400.0,
        tol,
        "mesh frequency",
    );
    assert_rel(
        some(f.shaft_amplitude_o1, "shaft"),
        a1,
        tol,
        "shaft order 1",
    );
    assert_rel(some(f.ser_h1, "ser"), 2.0 * s / am, tol, "ser h1");
    // No gear tooth count: no gear metrics.
    assert_eq!(f.gear_shaft_frequency_hz, None);
    assert_eq!(f.fm4_gear, None);
    assert_eq!(f.tsa_revolutions_gear, 0);
}

#[test]
fn speed_sources_agree_on_the_committed_gear_signal() {
    // tests/data/features/gear.f64: pinion 25 Hz, z_p 22, z_g 133 (reference.json "gear"),
    // mesh 550 Hz, fs 20480 Hz. Windows of 16384 samples: Welch segments of 8192, 2.5 Hz bins,
    // the mesh on bin 220.
    let reference = load_reference();
    let fs = reference["sample_rate_hz"].as_f64().unwrap();
    let g = &reference["gear"];
    let f_p = g["pinion_hz"].as_f64().unwrap();
    let zp = g["pinion_teeth"].as_u64().unwrap() as u32;
    let zg = g["gear_teeth"].as_u64().unwrap() as u32;
    let x = load_signal("gear.f64");
    let n = 16_384;
    let mut ex = Extractor::new(fs, n, ExtractorConfig::for_window(fs, n)).unwrap();
    let start = 2 * n;
    let window = &x[start..start + n];
    let t0 = start as f64 / fs;

    let constant = Kinematics::new(
        Some(zp),
        Some(zg),
        SpeedSource::Constant {
            pinion_shaft_hz: f_p,
        },
    )
    .unwrap();
    // One pulse per pinion revolution, on the run clock, over the whole signal.
    let pulses: Vec<f64> = (0..)
        .map(|k| 0.013 + k as f64 / f_p)
        .take_while(|&t| t < x.len() as f64 / fs)
        .collect();
    let tacho = Kinematics::new(
        Some(zp),
        Some(zg),
        SpeedSource::Tacho {
            pulse_times_s: pulses.clone(),
        },
    )
    .unwrap();
    let tacholess = Kinematics::new(Some(zp), Some(zg), SpeedSource::Tacholess).unwrap();
    let orders_only = Kinematics::new(None, None, SpeedSource::Tacholess).unwrap();

    let mut run = RunState::default();
    let fc = ex.extract(window, t0, &constant, &mut run).unwrap();
    let ft = ex
        .extract(window, t0, &tacho, &mut RunState::default())
        .unwrap();
    let fl = ex
        .extract(window, t0, &tacholess, &mut RunState::default())
        .unwrap();
    let fo = ex
        .extract(window, t0, &orders_only, &mut RunState::default())
        .unwrap();

    assert_eq!(fc.speed_source, "constant");
    assert_eq!(ft.speed_source, "tacho");
    assert_eq!(fl.speed_source, "tacholess");
    assert_eq!(fo.speed_source, "tacholess_orders");
    assert_eq!(fo.order_basis, "detected_line");
    // Tacho: pulse spacing exactly 1/f_p (mean over the window's pulses).
    assert_rel(
        some(ft.shaft_frequency_hz, "tacho f"),
        f_p,
        1e-12,
        "tacho speed",
    );
    // Pulses inside the window: those in [t0, t0 + (n-1)/fs], revolutions one fewer.
    let inside = pulses
        .iter()
        .filter(|&&t| t >= t0 && t <= t0 + (n - 1) as f64 / fs)
        .count();
    assert_eq!(ft.tsa_revolutions, (inside - 1) as u64);
    // Tacholess: the mesh line sits on bin 220, but the gear sidebands (amplitude 0.05,
    // 1.65 bins away) leak W(0.65) * 0.05 = 0.038 into its neighbour bins, moving the
    // interpolation ratio alpha by up to that and the offset (2 alpha - 1)/(alpha + 1) by up
    // to 2 * 0.038/1.5 = 0.05 bin: 0.127 Hz on the mesh, 0.127/22 Hz on the shaft.
    let bias_hz = 0.05 * 2.5;
    assert_abs(
        some(fl.shaft_frequency_hz, "tacholess f"),
        f_p,
        bias_hz / zp as f64,
        "tacholess speed",
    );
    // Without tooth counts the detected line is the pinion shaft, not the mesh: the pinion
    // sidebands (550 +- 25 Hz) and the comb of the once-per-rev impulse (multiples of 25 Hz
    // around 3 kHz) are explained by 25 Hz and not by 550 Hz (the subharmonic check of
    // `detect_fundamental`). Each line it fits is biased by at most the 0.05 bin of the mesh
    // line above (the others lie further from their neighbours), and a least-squares fit of
    // lines `F_i = h_i f + e_i` errs by `|sum w h e| / sum w h^2 <= max |e_i|`: 0.125 Hz.
    assert_abs(
        some(fo.shaft_frequency_hz, "line"),
        f_p,
        bias_hz,
        "detected line",
    );
    assert_eq!(fo.mesh_frequency_hz, None);
    assert_eq!(fo.fm0, None);
    // Speed known three ways: the same mesh amplitude to the precision of the speed.
    let a = some(fc.mesh_amplitude_h1, "A constant");
    assert_rel(
        some(ft.mesh_amplitude_h1, "A tacho"),
        a,
        1e-12,
        "tacho mesh amplitude",
    );
    assert_rel(
        some(fl.mesh_amplitude_h1, "A tacholess"),
        a,
        1e-6,
        "tacholess mesh amplitude",
    );
    // The generator's mesh amplitude is 1 with (1 + 0.2 cos)(1 + 0.1 cos) modulation: the
    // carrier line keeps amplitude 1.
    assert_rel(a, 1.0, 0.01, "mesh amplitude from the generator");
    // Pinion SER from the generator: modulation 0.2 puts 0.1 on each first sideband (and
    // 0.01 of cross terms at +-f_p +- f_g, not on the pinion sideband bins): SER_h1 ~ 0.2; the
    // once-per-rev impulse adds its own lines at multiples of 25 Hz, so only a band is asserted.
    let ser = some(fc.ser_h1, "ser");
    assert!((0.2..0.3).contains(&ser), "ser_h1 = {ser}");
    // Gear sidebands at 4.1 Hz are 1.65 bins apart: not resolved, so not reported.
    assert_eq!(fc.ser_gear_h1, None);
    assert!(fc.fm4.is_some() && fc.fm4_gear.is_some() && fc.nb4.is_some());
}

#[test]
fn fft_plans_are_made_once_per_size() {
    let reference = load_reference();
    let fs = reference["sample_rate_hz"].as_f64().unwrap();
    let x = load_signal("gear.f64");
    let n = 16_384;
    let mut ex = Extractor::new(fs, n, ExtractorConfig::for_window(fs, n)).unwrap();
    let kin = Kinematics::new(
        Some(22),
        Some(133),
        SpeedSource::Constant {
            pinion_shaft_hz: 25.0,
        },
    )
    .unwrap();
    let mut run = RunState::default();
    ex.extract(&x[..n], 0.0, &kin, &mut run).unwrap();
    let after_one = ex.tsa_plan_count();
    // Pinion (1024 points) and gear (8192 points) TSA sizes.
    assert_eq!(after_one, 2);
    for w in 1..4 {
        let f = ex
            .extract(&x[w * n..(w + 1) * n], (w * n) as f64 / fs, &kin, &mut run)
            .unwrap();
        assert!(f.na4.is_some());
    }
    assert_eq!(ex.tsa_plan_count(), after_one);
    assert_eq!(run.pinion_residual.windows(), 4);
}

#[test]
fn nonfinite_samples_skip_segments_and_revolutions() {
    let fs = 10_240.0;
    let n = 10_240;
    let mut x = gaussian(n, 1.0, 16);
    x[100] = f64::NAN;
    x[5000] = f64::INFINITY;
    let mut ex = Extractor::new(fs, n, ExtractorConfig::for_window(fs, n)).unwrap();
    let kin = Kinematics::new(
        Some(20),
        None,
        SpeedSource::Constant {
            pinion_shaft_hz: 20.0,
        },
    )
    .unwrap();
    let f = ex.extract(&x, 0.0, &kin, &mut RunState::default()).unwrap();
    assert_eq!(f.nonfinite_count, 2);
    assert_eq!(f.samples_used, (n - 2) as u64);
    // Segments of 4096 every 2048 samples: 4 segments; sample 100 is in segment 0, sample
    // 5000 in segments 1 and 2 (2048..6144, 4096..8192): one clean segment is left.
    assert_eq!(f.welch_segments_used + f.welch_segments_skipped, 4);
    assert_eq!(f.welch_segments_skipped, 3);
    // 19 revolutions of 512 samples; sample 100 (rev 0) and 5000 (rev 9) each spoil one, and
    // the cubic kernel's reach (one sample either side) spoils no other here.
    assert_eq!(f.tsa_revolutions, 17);
    assert!(f.rms.unwrap().is_finite() && f.fm4.unwrap().is_finite());
    // Envelope through a gap: not computed.
    assert_eq!(f.envelope_mean, None);
}

// ------------------------------------------------------------------------- errors and schema

#[test]
fn invalid_inputs_are_rejected_with_their_values() {
    let e = Kinematics::new(Some(2), None, SpeedSource::Tacholess).unwrap_err();
    assert!(matches!(e, FeatureError::Teeth { teeth: 2, .. }));
    let e = Kinematics::new(
        None,
        None,
        SpeedSource::Constant {
            pinion_shaft_hz: f64::NAN,
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("NaN Hz"));
    let e = Kinematics::new(
        None,
        None,
        SpeedSource::Tacho {
            pulse_times_s: vec![0.0, 0.2, 0.1],
        },
    )
    .unwrap_err();
    assert!(matches!(e, FeatureError::PulseOrder { index: 2, .. }));
    assert!(matches!(
        tsa(&[0.0; 100], 100.0, &[0.0], 32),
        Err(FeatureError::TooFewPulses { count: 1 })
    ));
    assert!(matches!(
        tsa(&[0.0; 100], 100.0, &[0.0, 2.0], 32),
        Err(FeatureError::NoRevolution { samples: 100, .. })
    ));
    assert!(matches!(
        tsa(&[0.0; 100], 100.0, &[0.0, 0.5], 4),
        Err(FeatureError::PointsPerRev { points: 4, .. })
    ));
    assert!(Extractor::new(-1.0, 1000, ExtractorConfig::for_window(1.0, 1000)).is_err());
    let mut ex = Extractor::new(1000.0, 1000, ExtractorConfig::for_window(1000.0, 1000)).unwrap();
    let kin = Kinematics::new(None, None, SpeedSource::Tacholess).unwrap();
    let e = ex
        .extract(&[0.0; 999], 0.0, &kin, &mut RunState::default())
        .unwrap_err();
    assert!(matches!(
        e,
        FeatureError::WindowLength {
            len: 999,
            expected: 1000
        }
    ));
    assert!(Welch::new(1000.0, 256, 256).is_err());
    assert!(
        Welch::new(1000.0, 256, 0)
            .unwrap()
            .spectrum(&[0.0; 100])
            .is_err()
    );
}

#[test]
fn columns_cover_the_interface_feature_table() {
    // The public interface (README, `gearcm features` columns): the feature columns that must exist.
    let required = [
        "rms",
        "sra",
        "ppv",
        "peak",
        "kurtosis",
        "crest_factor",
        "skewness",
        "mesh_frequency_hz",
        "mesh_amplitude_h1",
        "mesh_amplitude_h2",
        "mesh_amplitude_h3",
        "ser_h1",
        "ser_h2",
        "ser_h3",
        "fm0",
        "fm4",
        "na4",
        "m6a",
        "m8a",
        "energy_ratio",
    ];
    let names: Vec<&str> = WindowFeatures::COLUMNS.iter().map(|c| c.name).collect();
    for r in required {
        assert!(names.contains(&r), "missing column {r}");
    }
    let default = WindowFeatures::default();
    let cols = default.columns();
    assert_eq!(cols.len(), names.len());
    for ((name, _), want) in cols.iter().zip(&names) {
        assert_eq!(name, want);
    }
    let mut sorted = names.to_vec();
    sorted.sort_unstable();
    sorted.dedup();
    assert_eq!(sorted.len(), names.len(), "column names are unique");
    let row = WindowFeatures {
        rms: Some(1.5),
        speed_source: "tacho",
        samples_used: 7,
        ..WindowFeatures::default()
    };
    let cols = row.columns();
    let get = |k: &str| cols.iter().find(|(n, _)| *n == k).unwrap().1;
    assert_eq!(get("rms"), FeatureValue::Float(Some(1.5)));
    assert_eq!(get("speed_source"), FeatureValue::Text("tacho"));
    assert_eq!(get("samples_used"), FeatureValue::Count(7));
    assert_eq!(get("fm4"), FeatureValue::Float(None));
}

/// `sum a_i sin(2 pi f_i t + 0.4 i)` over `(f_i, a_i)` plus white Gaussian noise of `sigma`,
/// `n` samples at `fs`.
fn tones_in_noise(fs: f64, n: usize, tones: &[(f64, f64)], sigma: f64, seed: u64) -> Vec<f64> {
    let noise = gaussian(n, sigma, seed);
    (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            tones
                .iter()
                .enumerate()
                .map(|(j, &(f, a))| a * (2.0 * PI * f * t + 0.4 * j as f64).sin())
                .sum::<f64>()
                + noise[i]
        })
        .collect()
}

/// Tacholess setting of the GFD files (datasets/gfd/README.md): 1 s windows at 12.8 kHz give
/// Welch segments of 4096 samples, bins of 3.125 Hz, fundamentals searched from four bins.
const TL_FS_HZ: f64 = 12_800.0;
const TL_N: usize = 12_800;

#[test]
fn tacholess_finds_the_shaft_under_strong_mesh_harmonics() {
    // Closed form: a shaft line of amplitude 0.1 at f_s = 29.75 Hz (9.52 bins, off-bin), mesh
    // lines of amplitude 1 and 0.5 at 32 f_s and 64 f_s, white noise sigma 0.05 (Welch floor
    // about sigma sqrt(6/M) = 0.0019, so the shaft line stands 34 dB above it). The harmonic
    // sum of the mesh family is ten times that of the shaft line; the detector must still
    // return the shaft, within one Welch bin (3.125 Hz), for every seed.
    let f_s = 29.75;
    let cfg = ExtractorConfig::for_window(TL_FS_HZ, TL_N);
    let df = TL_FS_HZ / cfg.welch_segment_len as f64;
    assert_eq!(df, 3.125);
    let kin = Kinematics::new(None, None, SpeedSource::Tacholess).unwrap();
    for seed in 0..4 {
        let x = tones_in_noise(
            TL_FS_HZ,
            TL_N,
            &[(f_s, 0.1), (32.0 * f_s, 1.0), (64.0 * f_s, 0.5)],
            0.05,
            100 + seed,
        );
        let spec = Welch::new(TL_FS_HZ, cfg.welch_segment_len, cfg.welch_overlap_len)
            .unwrap()
            .spectrum(&x)
            .unwrap();
        let line = detect_fundamental(&spec, cfg.tacholess_min_hz, TL_FS_HZ / 2.0)
            .expect("a line is detected");
        assert_abs(line.frequency_hz, f_s, df, "detected shaft");
        assert_eq!(line.lines_matched, 3, "{line:?}");
        assert_eq!(line.strongest_harmonic, 32, "{line:?}");
        // Through the extractor: no tooth counts, so the features are in orders of that line.
        let mut ex = Extractor::new(TL_FS_HZ, TL_N, cfg.clone()).unwrap();
        let f = ex.extract(&x, 0.0, &kin, &mut RunState::default()).unwrap();
        assert_eq!(f.speed_source, "tacholess_orders");
        assert_abs(
            some(f.shaft_frequency_hz, "shaft"),
            f_s,
            df,
            "extractor shaft",
        );
    }
}

#[test]
fn tacholess_does_not_invent_a_subharmonic_of_a_pure_mesh_family() {
    // "Inventing a subharmonic" means returning f_m / k (k >= 2) for a spectrum whose lines
    // are all harmonics of f_m: here f_m = 952 Hz, 2 f_m, 3 f_m (amplitudes 1, 0.5, 0.25) and
    // white noise, nothing in between. Every f_m / k explains the same three lines, so no
    // evidence favours it; the detector must return f_m within one Welch bin (3.125 Hz;
    // f_m / 2 is 152 bins away).
    let f_m = 952.0;
    let cfg = ExtractorConfig::for_window(TL_FS_HZ, TL_N);
    let df = TL_FS_HZ / cfg.welch_segment_len as f64;
    let mut welch = Welch::new(TL_FS_HZ, cfg.welch_segment_len, cfg.welch_overlap_len).unwrap();
    for seed in 0..4 {
        let x = tones_in_noise(
            TL_FS_HZ,
            TL_N,
            &[(f_m, 1.0), (2.0 * f_m, 0.5), (3.0 * f_m, 0.25)],
            0.05,
            200 + seed,
        );
        let spec = welch.spectrum(&x).unwrap();
        let line = detect_fundamental(&spec, cfg.tacholess_min_hz, TL_FS_HZ / 2.0)
            .expect("a line is detected");
        assert_abs(line.frequency_hz, f_m, df, "mesh fundamental");
        assert_eq!(line.lines_matched, 3, "{line:?}");
    }
    // Noise alone holds no line: with the five Welch segments of a window a noise bin passes
    // four times the median amplitude with probability below 1e-20 (MIN_LINE_PROMINENCE).
    let noise = gaussian(TL_N, 1.0, 300);
    let spec = welch.spectrum(&noise).unwrap();
    assert_eq!(spec.segments_used, 5);
    assert_eq!(
        detect_fundamental(&spec, cfg.tacholess_min_hz, TL_FS_HZ / 2.0),
        None
    );
}
