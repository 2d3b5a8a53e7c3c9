//! The once-per-revolution tachometer pulse train: written by a simulation ([`tacho_train`])
//! and read back as rising-edge times ([`pulse_times`]) by the feature stage.

use std::f64::consts::TAU;

use crate::io::mcap::McapError;

use super::source::LogSource;

/// Fraction of a pinion revolution during which the tachometer pulse train is high.
pub const TACHO_DUTY: f64 = 0.05;

/// High level of the tachometer pulse train (V).
pub const TACHO_HIGH_V: f64 = 5.0;

/// Tacho pulse-train levels (fractions of the range between its lowest and highest sample): a
/// rising edge is a crossing of [`TACHO_EDGE_LEVEL`] after the signal was at or below
/// [`TACHO_REARM_LEVEL`], so noise on the high level cannot give a second edge.
pub const TACHO_EDGE_LEVEL: f64 = 0.5;
/// See [`TACHO_EDGE_LEVEL`].
pub const TACHO_REARM_LEVEL: f64 = 0.25;

/// Fraction of a turn `x.rem_euclid(1.0)`, without the long division of `f64::rem_euclid`
/// for `0 <= x < 2^63`: there `x - trunc(x)` is exact (the remainder is representable, as for
/// `fmod`) and truncation is the integer conversion.
#[inline]
fn turn_fraction(x: f64) -> f64 {
    if (0.0..9.2e18).contains(&x) {
        x - (x as i64) as f64
    } else {
        x.rem_euclid(1.0)
    }
}

/// `2^52`: from there on every `f64` is an integer, and below it `(x + 2^52) - 2^52` is `x`
/// rounded to the nearest integer.
const TWO_POW_52: f64 = 4_503_599_627_370_496.0;

/// The tachometer pulse train of a block: high while the pinion's marker (angle 0 mod 2 pi)
/// is within the first [`TACHO_DUTY`] of a revolution, i.e. while the fraction of a turn
/// `turn_fraction(angle / 2 pi) < TACHO_DUTY`.
///
/// When every angle lies in `0 <= angle < 2^52` rad (as in any run), so that every turn count
/// `x = angle / 2 pi` lies in `0 <= x < 2^52`, the fraction is taken without integer conversion
/// or branch, so that the loop vectorises: `n = (x + 2^52) - 2^52` is `x` rounded to the nearest
/// integer (exact: the spacing of `f64` in `[2^52, 2^53)` is 1), `floor(x) = n - 1` if `n > x`
/// else `n`, and `x - floor(x)` is exact, the same value as `turn_fraction`. Otherwise the
/// block is done with `turn_fraction`.
pub fn tacho_train(pinion_angle_rad: &[f64], out: &mut Vec<f64>) {
    let level = |fraction: f64| {
        if fraction < TACHO_DUTY {
            TACHO_HIGH_V
        } else {
            0.0
        }
    };
    out.clear();
    // `angle / 2 pi <= angle` for angle >= 0 (rounding is monotonic), so x < 2^52 too. One pass
    // without an early exit, so that it vectorises.
    let in_range = pinion_angle_rad
        .iter()
        .fold(true, |ok, a| ok & (0.0..TWO_POW_52).contains(a));
    if in_range {
        out.extend(pinion_angle_rad.iter().map(|a| {
            let x = a / TAU;
            let nearest = (x + TWO_POW_52) - TWO_POW_52;
            let floor = if nearest > x { nearest - 1.0 } else { nearest };
            level(x - floor)
        }));
    } else {
        out.extend(
            pinion_angle_rad
                .iter()
                .map(|a| level(turn_fraction(a / TAU))),
        );
    }
}

/// Rising-edge times (s) of a sampled once-per-revolution pulse train.
///
/// A first streamed pass finds the lowest and highest sample, `lo` and `hi`; the second marks an
/// edge where the signal rises through `lo + 0.5 (hi - lo)` after having been at or below
/// `lo + 0.25 (hi - lo)`, at the time interpolated linearly between the two samples either side
/// of the crossing. `None` when the train is flat (no edge can be told).
pub fn pulse_times<S: LogSource>(log: &S, channel: usize) -> Result<Option<Vec<f64>>, McapError> {
    let fs = log.channels()[channel].sample_rate_hz;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    log.for_each_block(
        |c, _, samples| {
            if c == channel {
                for &s in samples {
                    let s = f64::from(s);
                    if s.is_finite() {
                        lo = lo.min(s);
                        hi = hi.max(s);
                    }
                }
            }
            Ok::<(), McapError>(())
        },
        |_| {},
    )?;
    if !(hi > lo) {
        return Ok(None);
    }
    let edge = lo + TACHO_EDGE_LEVEL * (hi - lo);
    let rearm = lo + TACHO_REARM_LEVEL * (hi - lo);
    let mut pulses = Vec::new();
    let mut armed = false;
    let mut prev: Option<(u64, f64)> = None;
    log.for_each_block(
        |c, first_sample_index, samples| {
            if c != channel {
                return Ok(());
            }
            for (k, &s) in samples.iter().enumerate() {
                let i = first_sample_index + k as u64;
                let s = f64::from(s);
                if !s.is_finite() {
                    prev = None;
                    continue;
                }
                if s <= rearm {
                    armed = true;
                }
                if armed && s >= edge {
                    let t = match prev {
                        Some((pi, ps)) if pi + 1 == i && ps < edge => {
                            (pi as f64 + (edge - ps) / (s - ps)) / fs
                        }
                        _ => i as f64 / fs,
                    };
                    if pulses.last().is_none_or(|&p| t > p) {
                        pulses.push(t);
                    }
                    armed = false;
                }
                prev = Some((i, s));
            }
            Ok::<(), McapError>(())
        },
        |_| {},
    )?;
    Ok(Some(pulses))
}

#[cfg(test)]
mod tests {
    use std::f64::consts::TAU;

    use super::{TACHO_DUTY, TACHO_HIGH_V, tacho_train, turn_fraction};
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The pulse train from the standard library's exact remainder, sample by sample.
    fn reference_train(angles: &[f64]) -> Vec<f64> {
        angles
            .iter()
            .map(|a| {
                if (a / TAU).rem_euclid(1.0) < TACHO_DUTY {
                    TACHO_HIGH_V
                } else {
                    0.0
                }
            })
            .collect()
    }

    #[test]
    fn tacho_train_matches_rem_euclid_levels() {
        // Reference: `rem_euclid` (exact) on every sample; the levels must agree everywhere,
        // also where the fraction of a turn sits next to 0 or to TACHO_DUTY.
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let mut angles: Vec<f64> = (0..50_000).map(|_| rng.random_range(0.0..1e6)).collect();
        for k in [0.0, 1.0, 2.0, 1e3, 123_456.0, 1e9, 7e14] {
            for turns in [k, k + TACHO_DUTY] {
                let a = turns * TAU;
                let mut lo = a;
                let mut hi = a;
                for _ in 0..4 {
                    lo = lo.next_down();
                    hi = hi.next_up();
                    // Below 0 (next to turn 0) belongs to the general path, checked below.
                    angles.extend([lo, hi].into_iter().filter(|&x| x >= 0.0));
                }
                angles.push(a);
            }
        }
        angles.extend([0.0, -0.0, 4.5e15, super::TWO_POW_52.next_down()]);
        // All within 0..2^52 rad: this block takes the vectorised path.
        assert!(angles.iter().all(|a| (0.0..super::TWO_POW_52).contains(a)));
        let mut train = Vec::new();
        tacho_train(&angles, &mut train);
        assert_eq!(train, reference_train(&angles));
        // A block with angles outside 0..2^52 rad takes the general path for all its samples.
        let mut odd = angles[..1000].to_vec();
        odd.extend([
            -1.0,
            -TAU * 0.01,
            -1e-300,
            2.8e16,
            1e20,
            f64::NAN,
            f64::INFINITY,
        ]);
        tacho_train(&odd, &mut train);
        assert_eq!(train, reference_train(&odd));
    }

    #[test]
    fn turn_fraction_is_rem_euclid_bit_for_bit() {
        // Reference: the standard library's exact remainder.
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut values: Vec<f64> = (0..100_000).map(|_| rng.random_range(-1e3..1e6)).collect();
        values.extend([
            0.0,
            -0.0,
            1.0,
            3.0f64.next_down(),
            1e17,
            1e19,
            -2.5,
            f64::NAN,
        ]);
        for x in values {
            let (got, expected) = (turn_fraction(x), x.rem_euclid(1.0));
            assert!(
                got.to_bits() == expected.to_bits() || (got.is_nan() && expected.is_nan()),
                "{x}: {got} instead of {expected}"
            );
        }
    }
}
