//! Baseline statistics and deviation flags: closed forms and the persistence rule.

use gearcm::baseline::{MAD_TO_SIGMA, RobustStats, quantile_sorted};
use gearcm::flags::{Level, Persistence, Thresholds};
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};

#[test]
fn quantiles_match_numpy_type_7() {
    // numpy.quantile([1, 2, 3, 4], [0.05, 0.5, 0.95]) = [1.15, 2.5, 3.85] (linear, type 7):
    // h = (n - 1) p = 0.15, 1.5, 2.85.
    let x = [1.0, 2.0, 3.0, 4.0];
    for (p, q) in [
        (0.05, 1.15),
        (0.5, 2.5),
        (0.95, 3.85),
        (0.0, 1.0),
        (1.0, 4.0),
    ] {
        assert!((quantile_sorted(&x, p) - q).abs() < 1e-12, "p {p}");
    }
}

#[test]
fn mad_sigma_estimates_a_gaussian_standard_deviation() {
    // 1.4826 = 1 / Phi^-1(0.75) (Phi^-1(0.75) = 0.6744897501960817). For N = 100,000 draws of
    // N(5, 2^2) the MAD-based sigma has a standard error of about 1.167 sigma / sqrt(N)
    // (asymptotic efficiency 36.8 %), 0.0074: 5 standard errors = 0.037.
    assert!((MAD_TO_SIGMA * 0.674_489_750_196_081_7 - 1.0).abs() < 1e-12);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let normal = Normal::new(5.0, 2.0).unwrap();
    let x: Vec<f64> = (0..100_000).map(|_| normal.sample(&mut rng)).collect();
    let s = RobustStats::from_values(&x).unwrap();
    assert!((s.sigma() - 2.0).abs() < 0.037, "{}", s.sigma());
    assert!((s.median - 5.0).abs() < 5.0 * 1.2533 * 2.0 / (1e5f64).sqrt());
}

#[test]
fn deviation_levels_and_persistence() {
    let base = RobustStats::from_values(&[10.0; 11]).unwrap();
    // median 10, MAD 0 and q05 = q95 = 10 -> the scale is the 1 % floor of the median, 0.1.
    let t = Thresholds::default();
    assert!((t.deviation(10.5, &base) - 5.0).abs() < 1e-12);
    assert_eq!(t.level(t.deviation(10.5, &base)), Some(Level::Alert));
    assert_eq!(
        t.level(t.deviation(9.0, &base)),
        Some(Level::Danger),
        "two-sided"
    );
    assert_eq!(t.level(f64::NAN), None);
    // The tail term: for [9, 10, 10, 10, 11] (sorted) the type-7 quantiles are
    // q05 = 9 + 0.2 (10 - 9) = 9.2 and q95 = 10 + 0.8 (11 - 10) = 10.8, the MAD is 0, so both
    // sides scale by 0.8 / 1.6448536 = 0.486366 (above the 0.1 floor).
    let skew = RobustStats::from_values(&[9.0, 10.0, 11.0, 10.0, 10.0]).unwrap();
    assert!((t.deviation(10.5, &skew) - 0.5 / (0.8 / 1.644_853_626_951_472)).abs() < 1e-12);
    assert!((t.deviation(9.0, &skew) + 1.0 / (0.8 / 1.644_853_626_951_472)).abs() < 1e-12);
    // A long upper tail widens only the upper side: for [1 x 19, 11, 21] (n = 21) the median
    // is 1, the MAD 0, q05 = 1 and q95 (h = 20 x 0.95 = 19, the 20th value) = 11.
    let mut tail = vec![1.0; 19];
    tail.extend([11.0, 21.0]);
    let tail = RobustStats::from_values(&tail).unwrap();
    let up = 10.0 / 1.644_853_626_951_472; // (q95 - median) / z95 = 6.0796
    assert!((t.scale_toward(5.0, &tail) - up).abs() < 1e-12);
    // Below the median only the 1 % floor (0.01) remains.
    assert!((t.scale_toward(0.5, &tail) - 0.01).abs() < 1e-15);
    // 3 of the last 5: a lone spike is not reported, three in five windows are.
    let o = Some(Level::Ok);
    let a = Some(Level::Alert);
    let d = Some(Level::Danger);
    let p = Persistence::default();
    assert_eq!(p.apply(&[o, d, o, o, o]), vec![Level::Ok; 5]);
    assert_eq!(
        p.apply(&[a, o, a, None, d, o]),
        // Window 4 sees a, a, d among its last five; window 5 sees only a, d (two of five).
        vec![
            Level::Ok,
            Level::Ok,
            Level::Ok,
            Level::Ok,
            Level::Alert,
            Level::Ok
        ]
    );
    assert_eq!(
        p.apply(&[d, d, d]),
        vec![Level::Ok, Level::Ok, Level::Danger]
    );
}
