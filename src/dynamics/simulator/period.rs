//! Exact reduction of the pinion angle by the period of the excitation.

#[cfg(doc)]
use crate::dynamics::MeshExcitation;

/// Exact reduction of a non-negative pinion angle modulo the period P of an excitation
/// ([`MeshExcitation::exact_period_rad`]), with the period count n cached from call to call:
/// the pinion turns a small fraction of a period per step, so n rarely changes and the
/// remainder costs two subtractions instead of a long division.
///
/// Exactness: P is split as `P = P_hi + P_lo` (Veltkamp, each part at most 26 significant
/// bits), so for a whole number `n < 2^26` the products `n P_hi` and `n P_lo` are exact. For
/// `n >= 2` and `n P <= theta < (n + 1) P` the ratio `theta / (n P_hi)` lies in [1/2, 2], so
/// `theta - n P_hi` is exact (Sterbenz); the remainder `theta - n P` is representable (as for
/// `fmod`), so `(theta - n P_hi) - n P_lo` rounds to it exactly. For `n = 1`, `theta - P` is
/// exact by Sterbenz. A remainder is accepted only at least `2^-40 P` away from 0 and P: with a
/// stale count the computed value errs by less than that (a few units in the last place of a
/// few P) while the true value lies outside [0, P), so it cannot be accepted. Near the ends, for
/// a count of `2^26` or more, and for angles below P (negative, NaN) the angle goes unchanged
/// or through `f64::rem_euclid`: the result is always `theta.rem_euclid(P)` for `theta >= 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct PeriodReduction {
    period: f64,
    period_hi: f64,
    period_lo: f64,
    /// Margin 2^-40 P kept from both ends of [0, P).
    margin: f64,
    count_hi: f64,
    count_lo: f64,
}

impl PeriodReduction {
    /// Largest period count reduced without `rem_euclid` (exclusive): 2^26.
    const MAX_COUNT: f64 = 67_108_864.0;

    /// The reduction modulo `period` (rad); `None` unless it is positive and finite.
    pub(super) fn new(period: f64) -> Option<Self> {
        if !(period.is_finite() && period > 0.0) {
            return None;
        }
        // Veltkamp split with the factor 2^27 + 1.
        let t = 134_217_729.0 * period;
        let period_hi = t - (t - period);
        Some(Self {
            period,
            period_hi,
            period_lo: period - period_hi,
            margin: period * 2f64.powi(-40),
            count_hi: 0.0,
            count_lo: 0.0,
        })
    }

    #[inline(always)]
    fn remainder(&self, theta: f64) -> f64 {
        (theta - self.count_hi) - self.count_lo
    }

    #[inline(always)]
    fn accepted(&self, r: f64) -> bool {
        r >= self.margin && r < self.period - self.margin
    }

    /// `theta.rem_euclid(P)` for `theta >= P`, `theta` itself below P.
    #[inline(always)]
    pub(super) fn reduce(&mut self, theta: f64) -> f64 {
        if !(theta >= self.period) {
            return theta;
        }
        let r = self.remainder(theta);
        if self.accepted(r) {
            return r;
        }
        self.reduce_recount(theta)
    }

    #[cold]
    fn reduce_recount(&mut self, theta: f64) -> f64 {
        // Truncation of a positive quotient: the count or one off it.
        let n = (theta / self.period) as u64 as f64;
        if !(n < Self::MAX_COUNT) {
            return theta.rem_euclid(self.period);
        }
        if n == 1.0 {
            (self.count_hi, self.count_lo) = (self.period, 0.0);
        } else {
            (self.count_hi, self.count_lo) = (n * self.period_hi, n * self.period_lo);
        }
        let r = self.remainder(theta);
        if self.accepted(r) {
            r
        } else {
            theta.rem_euclid(self.period)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::PeriodReduction;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The reduction against `f64::rem_euclid` (the standard library's exact `fmod`), bit for
    /// bit: the simulator relies on `at(theta)` and `at(reduced theta)` being identical.
    fn check(reduction: &mut PeriodReduction, theta: f64) {
        let period = reduction.period;
        let expected = if theta >= period {
            theta.rem_euclid(period)
        } else {
            theta
        };
        let got = reduction.reduce(theta);
        assert_eq!(
            got.to_bits(),
            expected.to_bits(),
            "theta {theta:e}: reduced to {got:e}, rem_euclid gives {expected:e}"
        );
    }

    #[test]
    fn period_reduction_is_the_exact_remainder() {
        // The seed pair's mesh period 2 pi / 22, a revolution, and a period just below a power
        // of two (where the Sterbenz bound is tightest).
        for period in [
            std::f64::consts::TAU / 22.0,
            std::f64::consts::TAU,
            2f64.next_down(),
        ] {
            let mut reduction = PeriodReduction::new(period).unwrap();
            let mut rng = ChaCha8Rng::seed_from_u64(3);
            // A slowly advancing angle with small vibration, as in a run (cached count).
            let mut theta = 0.0;
            for _ in 0..200_000 {
                theta += period * rng.random_range(0.0..0.02);
                check(&mut reduction, theta + rng.random_range(-1e-6..1e-6));
            }
            // Random angles over 2^26 periods and beyond (count recomputed or rem_euclid).
            for _ in 0..100_000 {
                check(&mut reduction, period * rng.random_range(0.0..7e7));
            }
            // Angles at and a few units in the last place around whole multiples of the period.
            for n in [1.0, 2.0, 3.0, 1000.0, 65_535.0, 3.3e7, 6.7e7, 6.8e7] {
                let mut x = n * period;
                for _ in 0..4 {
                    x = x.next_down();
                }
                for _ in 0..9 {
                    check(&mut reduction, x);
                    x = x.next_up();
                }
            }
            // Below one period, negative, NaN: unchanged.
            for theta in [0.0, -0.0, 0.5 * period, -1e-9, -3.0 * period, f64::NAN] {
                let got = reduction.reduce(theta);
                assert!(got.to_bits() == theta.to_bits(), "{theta} became {got}");
            }
        }
    }
}
