//! Numbers as people read them in summaries: at most ten significant digits, no `-0`,
//! no 300-digit decimals. CSV and JSON keep every bit; only text uses this.

/// The significant digits [`short`] keeps.
pub const SHORT_DIGITS: usize = 10;

/// `x` with at most [`SHORT_DIGITS`] significant digits, trailing zeros dropped; in
/// scientific notation below 1e-4 or from 1e15 on in magnitude; `-0` as `0`; `inf`,
/// `-inf` and `NaN` as Rust prints them.
///
/// ```text
/// 14.999999999999998 → 15      0.2679491924311227 → 0.2679491924
/// 1e-300 → 1e-300              -0.0 → 0      123456789012345680000 → 1.23456789e20
/// ```
///
/// ```
/// use trigrasp::output::short;
/// assert_eq!(short(14.999999999999998), "15");
/// assert_eq!(short(0.2679491924311227), "0.2679491924");
/// assert_eq!(short(1e-300), "1e-300");
/// assert_eq!(short(-0.0), "0");
/// assert_eq!(short(2.5e20), "2.5e20");
/// assert_eq!(short(0.1), "0.1");
/// assert_eq!(short(f64::INFINITY), "inf");
/// ```
pub fn short(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() {
        return x.to_string();
    }
    let a = x.abs();
    if !(1e-4..1e15).contains(&a) {
        let s = format!("{:.*e}", SHORT_DIGITS - 1, x);
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        return format!("{}e{exponent}", trim(mantissa));
    }
    let decimals = (SHORT_DIGITS as i32 - 1 - a.log10().floor() as i32).max(0) as usize;
    let s = trim(&format!("{x:.decimals$}")).to_string();
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// Drops trailing zeros after a decimal point, and the point itself.
fn trim(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}
