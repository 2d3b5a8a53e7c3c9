//! The involute function and its inverse.

/// `inv a = tan a - a`, the involute function (rad).
pub fn involute(alpha_rad: f64) -> f64 {
    alpha_rad.tan() - alpha_rad
}

/// Inverse of the involute function by Newton iteration: the angle `a` (rad) with `inv a = value`.
///
/// Converges to machine precision for `0 <= value < 1.0` (pressure angles up to 60 degrees).
pub fn involute_inverse(value: f64) -> f64 {
    // Starting point from the series inv a ~ a^3/3 (good for small angles), then Newton on
    // f(a) = tan a - a - value, f'(a) = tan^2 a.
    let mut a = (3.0 * value).cbrt().min(1.2);
    for _ in 0..50 {
        let t = a.tan();
        let f = t - a - value;
        let step = f / (t * t).max(1e-300);
        a -= step;
        if step.abs() < 1e-15 {
            break;
        }
    }
    a
}
