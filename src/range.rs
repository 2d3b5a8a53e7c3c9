//! Range checks on the scalar inputs of the numeric stages, and the one error they give.
//!
//! [`crate::dynamics::DynamicsError`] and [`crate::signal::SignalError`] both carry a
//! [`RangeError`] for a value that is not finite, not positive, negative or out of its range,
//! so a bad sample rate reads the same wherever it is caught.

/// A scalar input outside the values it may take.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RangeError {
    /// A quantity that must be positive is zero or negative.
    #[error("{name} is {value}: it must be positive")]
    NonPositive {
        /// What the value is.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A quantity that must not be negative is negative.
    #[error("{name} is {value}: it must not be negative")]
    Negative {
        /// What the value is.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A quantity is NaN or infinite.
    #[error("{name} is {value}: it must be a finite number")]
    NotFinite {
        /// What the value is.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A quantity lies outside its range.
    #[error("{name} is {value}: it must be {expected}")]
    OutOfRange {
        /// What the value is.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// The allowed range.
        expected: &'static str,
    },
}

/// `value` if it is finite, else [`RangeError::NotFinite`].
pub fn finite(name: &'static str, value: f64) -> Result<f64, RangeError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(RangeError::NotFinite { name, value })
    }
}

/// `value` if it is finite and above zero; [`RangeError::NotFinite`] for NaN and infinities,
/// [`RangeError::NonPositive`] for zero and below.
///
/// ```
/// use gearcm::range::{RangeError, positive};
/// assert_eq!(positive("sample rate", 50_000.0), Ok(50_000.0));
/// assert_eq!(positive("sample rate", 0.0), Err(RangeError::NonPositive { name: "sample rate", value: 0.0 }));
/// assert!(matches!(positive("sample rate", f64::NAN), Err(RangeError::NotFinite { .. })));
/// ```
pub fn positive(name: &'static str, value: f64) -> Result<f64, RangeError> {
    if finite(name, value)? > 0.0 {
        Ok(value)
    } else {
        Err(RangeError::NonPositive { name, value })
    }
}

/// `value` if it is finite and not below zero; [`RangeError::NotFinite`] for NaN and
/// infinities, [`RangeError::Negative`] below zero.
///
/// ```
/// use gearcm::range::{RangeError, non_negative};
/// assert_eq!(non_negative("damping", 0.0), Ok(0.0));
/// assert_eq!(non_negative("damping", -1.0), Err(RangeError::Negative { name: "damping", value: -1.0 }));
/// ```
pub fn non_negative(name: &'static str, value: f64) -> Result<f64, RangeError> {
    if finite(name, value)? < 0.0 {
        Err(RangeError::Negative { name, value })
    } else {
        Ok(value)
    }
}

/// `value` if `ok`, else [`RangeError::OutOfRange`] saying what `expected` is.
pub fn within(
    name: &'static str,
    value: f64,
    ok: bool,
    expected: &'static str,
) -> Result<f64, RangeError> {
    if ok {
        Ok(value)
    } else {
        Err(RangeError::OutOfRange {
            name,
            value,
            expected,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // The edges of each check: infinities and NaN are never in range, -0.0 is not negative,
    // and the smallest positive number is positive.
    #[test]
    fn edges_of_each_check() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for check in [finite, positive, non_negative] {
                assert!(matches!(check("x", bad), Err(RangeError::NotFinite { .. })));
            }
        }
        assert_eq!(
            non_negative("x", -0.0).map(f64::to_bits),
            Ok((-0.0f64).to_bits())
        );
        assert_eq!(positive("x", f64::MIN_POSITIVE), Ok(f64::MIN_POSITIVE));
        assert!(matches!(
            positive("x", -0.0),
            Err(RangeError::NonPositive { .. })
        ));
        assert!(matches!(
            non_negative("x", -1e-300),
            Err(RangeError::Negative { .. })
        ));
        let err = within("Newmark beta", 0.7, false, "in (0, 1/2]").unwrap_err();
        assert_eq!(
            err.to_string(),
            "Newmark beta is 0.7: it must be in (0, 1/2]"
        );
    }
}
