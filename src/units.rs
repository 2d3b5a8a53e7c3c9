//! Unit conversions between the engineering units of config files and reports (mm, um, deg, rpm)
//! and the SI units inside the code (m, rad, rad/s, Hz, s).
//!
//! Names read right to left: `m_from_mm(module_mm)` gives metres from millimetres. Use these
//! instead of inline factors, so that each conversion is written once.
//!
//! Each function performs exactly one fixed floating-point expression, given in its doc. Outputs
//! are pinned byte for byte, and two spellings of the same conversion do not round alike:
//! `x * 1e-3` and `x / 1000.0` differ for `x = 9`, `x * PI / 180.0` and `x.to_radians()` (which
//! multiplies by the rounded constant `PI / 180`) differ for `x = 3`. Changing an expression here
//! changes generated files; the tests below pin each one to bits computed outside this crate.

use std::f64::consts::{PI, TAU};

/// Radians from degrees: `deg * PI / 180.0`.
#[inline]
pub const fn rad_from_deg(deg: f64) -> f64 {
    deg * PI / 180.0
}

/// Degrees from radians: `rad * 180.0 / PI`.
#[inline]
pub const fn deg_from_rad(rad: f64) -> f64 {
    rad * 180.0 / PI
}

/// Metres from millimetres: `mm * 1e-3`.
#[inline]
pub const fn m_from_mm(mm: f64) -> f64 {
    mm * 1e-3
}

/// Millimetres from metres: `m * 1e3`.
#[inline]
pub const fn mm_from_m(m: f64) -> f64 {
    m * 1e3
}

/// Metres from micrometres: `um * 1e-6`.
#[inline]
pub const fn m_from_um(um: f64) -> f64 {
    um * 1e-6
}

/// Micrometres from metres: `m * 1e6`.
#[inline]
pub const fn um_from_m(m: f64) -> f64 {
    m * 1e6
}

/// Revolutions per second (Hz) from revolutions per minute: `rpm / 60.0`.
#[inline]
pub const fn hz_from_rpm(rpm: f64) -> f64 {
    rpm / 60.0
}

/// Angular speed (rad/s) from revolutions per minute: `rpm * TAU / 60.0`.
#[inline]
pub const fn rad_per_s_from_rpm(rpm: f64) -> f64 {
    rpm * TAU / 60.0
}

/// Angular frequency (rad/s) from frequency (Hz): `TAU * hz`.
#[inline]
pub const fn rad_per_s_from_hz(hz: f64) -> f64 {
    TAU * hz
}

/// Frequency (Hz) from angular frequency (rad/s): `rad_per_s / TAU`.
#[inline]
pub const fn hz_from_rad_per_s(rad_per_s: f64) -> f64 {
    rad_per_s / TAU
}

/// Nanoseconds from seconds, unrounded: `s * 1e9`.
#[inline]
pub const fn ns_from_s(s: f64) -> f64 {
    s * 1e9
}

/// Stiffness in N/m from N/um: `n_per_um * 1e6`.
#[inline]
pub const fn n_per_m_from_n_per_um(n_per_um: f64) -> f64 {
    n_per_um * 1e6
}

#[cfg(test)]
mod tests {
    use super::*;

    // Exact values: each input and result is a closed form that the expression reaches with no
    // rounding left over (checked bit for bit, so the tolerance is zero).
    #[test]
    fn closed_forms_are_exact() {
        assert_eq!(rad_from_deg(180.0), PI);
        assert_eq!(rad_from_deg(90.0), PI / 2.0);
        assert_eq!(rad_from_deg(0.0), 0.0);
        assert_eq!(deg_from_rad(PI), 180.0);
        assert_eq!(deg_from_rad(PI / 2.0), 90.0);
        assert_eq!(m_from_mm(70.0), 0.07);
        assert_eq!(mm_from_m(0.005), 5.0);
        assert_eq!(m_from_um(4.0), 4e-6);
        assert_eq!(um_from_m(3e-5), 30.0);
        assert_eq!(hz_from_rpm(1500.0), 25.0);
        assert_eq!(rad_per_s_from_rpm(1500.0), 50.0 * PI);
        assert_eq!(rad_per_s_from_hz(50.0), 100.0 * PI);
        assert_eq!(hz_from_rad_per_s(100.0 * PI), 50.0);
        assert_eq!(ns_from_s(1.5), 1.5e9);
    }

    // The bits of each expression at an input where the other common spelling rounds the other
    // way, from IEEE-754 binary64 arithmetic in CPython 3 (`math.pi`, `2 * math.pi`), e.g.
    // `python3 -c "import math; print((3.0 * math.pi / 180).hex())"`. The other spelling's
    // value is given beside it to show that the pin can tell the two apart.
    #[test]
    fn each_expression_is_pinned_to_its_bits() {
        let bits = |x: f64| x.to_bits();
        // 3.0 * math.pi / 180 -> 0x1.acee9f37bebd5p-5; 3.0 * (math.pi / 180) ends in ...bd6.
        assert_eq!(bits(rad_from_deg(3.0)), 0x3fa_acee9f37bebd5);
        assert_ne!(rad_from_deg(3.0), 3.0_f64.to_radians());
        // (15 / 7) * 180 / math.pi -> 0x1.eb1b4f7b406afp+6 = 122.77667038517642; with
        // (180 / math.pi) it is 122.7766703851764.
        assert_eq!(bits(deg_from_rad(15.0 / 7.0)), 0x405_eb1b4f7b406af);
        // 9 * 1e-3 -> 0x1.26e978d4fdf3cp-7 = 0.009000000000000001; 9 / 1000 is 0.009.
        assert_eq!(bits(m_from_mm(9.0)), 0x3f8_26e978d4fdf3c);
        assert_ne!(m_from_mm(9.0), 0.009);
        // (43 / 1000) * 1e3 -> 43.0 exactly; (43 / 1000) / 1e-3 is 42.99999999999999.
        assert_eq!(mm_from_m(43.0 / 1000.0), 43.0);
        // 5 * 1e-6 -> 0x1.4f8b588e368f0p-18 = 4.9999999999999996e-06; 5 / 1e6 is 5e-06.
        assert_eq!(bits(m_from_um(5.0)), 0x3ed_4f8b588e368f0);
        assert_ne!(m_from_um(5.0), 5e-6);
        // (15 * 1e-6) * 1e6 -> 0x1.dffffffffffffp+3 = 14.999999999999998.
        assert_eq!(bits(um_from_m(15.0 * 1e-6)), 0x402_dffffffffffff);
        // 23 / 60 -> 0x1.8888888888889p-2 = 0.38333333333333336; 23 * (1 / 60) is ...333.
        assert_eq!(bits(hz_from_rpm(23.0)), 0x3fd_8888888888889);
        // 7 * tau / 60 -> 0x1.7750cb50c6e5bp-1 = 0.7330382858376184; 7 * (tau / 60) is ...183.
        assert_eq!(bits(rad_per_s_from_rpm(7.0)), 0x3fe_7750cb50c6e5b);
        // 60 * tau / 60 -> 0x1.921fb54442d17p+2, one ulp below tau itself.
        assert_eq!(bits(rad_per_s_from_rpm(60.0)), TAU.to_bits() - 1);
        // 19 / tau -> 0x1.83109825f9e1bp+1 = 3.0239439187460113; 19 * (1 / tau) is ...118.
        assert_eq!(bits(hz_from_rad_per_s(19.0)), 0x400_83109825f9e1b);
        // 1.0 * 1e9 is 1e9 exactly; 1.0 / 1e-9 is 999999999.9999999.
        assert_eq!(ns_from_s(1.0), 1e9);
        // tau * 19 -> 0x1.dd85a7410f58cp+6 (a product commutes, so only the factor is pinned).
        assert_eq!(bits(rad_per_s_from_hz(19.0)), 0x405_dd85a7410f58c);
        // 14 * 1e6 -> 14000000.0 exactly.
        assert_eq!(n_per_m_from_n_per_um(14.0), 14e6);
    }
}
