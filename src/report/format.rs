//! Text helpers of the report: HTML escaping and number formatting.

/// Escapes a user string for HTML text and for double- or single-quoted attribute values.
///
/// `&` becomes `&amp;`, `<` `&lt;`, `>` `&gt;`, `"` `&quot;` and `'` `&#39;`; every other
/// character is kept. Applied to every string that comes from [`super::ReportData`].
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            other => out.push(other),
        }
    }
    out
}

/// Formats a number for people: three significant digits, an engineering exponent for very
/// large or very small magnitudes, `n/a` for a non-finite value.
///
/// * NaN and ±infinity print as `n/a`; zero prints as `0`.
/// * The value is first rounded to 3 significant digits, giving `r` with decimal exponent
///   `e = floor(log10 |r|)`.
/// * `1e-2 <= |r| < 1e4`: fixed notation with `max(0, 2 - e)` decimals (so integers up to 9999
///   keep all their digits: `1234.6` prints `1235`), trailing zeros after the point removed.
/// * otherwise: engineering notation `m e k` with `k` a multiple of 3 and `1 <= |m| < 1000`
///   holding 3 significant digits, trailing zeros removed: `12345` prints `12.3e3`,
///   `0.000123` prints `123e-6`.
pub fn format_number(value: f64) -> String {
    if !value.is_finite() {
        return "n/a".to_string();
    }
    if value == 0.0 {
        return "0".to_string();
    }
    let rounded = round_significant(value, 3);
    let exponent = decimal_exponent(rounded);
    if (-2..4).contains(&exponent) {
        let decimals = (2 - exponent).max(0) as usize;
        trim_zeros(format!("{value:.decimals$}"))
    } else {
        let eng = exponent.div_euclid(3) * 3;
        let mantissa = rounded / 10f64.powi(eng);
        let decimals = (2 - (exponent - eng)).max(0) as usize;
        format!("{}e{eng}", trim_zeros(format!("{mantissa:.decimals$}")))
    }
}

/// `floor(log10 |value|)` for a finite non-zero value, corrected by one where `log10` of an
/// exact power of ten lands a rounding error on the wrong side of the integer.
fn decimal_exponent(value: f64) -> i32 {
    let magnitude = value.abs();
    let mut exponent = magnitude.log10().floor() as i32;
    if magnitude >= 10f64.powi(exponent + 1) {
        exponent += 1;
    } else if magnitude < 10f64.powi(exponent) {
        exponent -= 1;
    }
    exponent
}

/// `value` rounded to `digits` significant decimal digits (finite, non-zero input).
fn round_significant(value: f64, digits: i32) -> f64 {
    let exponent = decimal_exponent(value);
    let scale = 10f64.powi(digits - 1 - exponent);
    let rounded = (value * scale).round() / scale;
    if rounded.is_finite() { rounded } else { value }
}

/// Removes trailing zeros after a decimal point, and the point itself when nothing follows;
/// `-0` becomes `0`.
fn trim_zeros(text: String) -> String {
    let trimmed = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    };
    if trimmed == "-0" {
        "0".to_string()
    } else {
        trimmed
    }
}

/// A coordinate inside an SVG attribute: one decimal. The callers pass finite values only;
/// a non-finite one (a bug upstream) is written as `0` rather than `NaN`, which would break
/// the drawing.
pub(crate) fn coord(value: f64) -> String {
    if value.is_finite() {
        trim_zeros(format!("{:.1}", value.clamp(-1e6, 1e6)))
    } else {
        "0".to_string()
    }
}
