//! File units to SI by shifting the decimal point, not by multiplying.
//!
//! `diaphragm_thickness_um = 100` means 100 × 10⁻⁶ m exactly; `100.0 * 1e-6` is
//! 9.999999999999999e-5 in floating point, one ulp below the 1e-4 the paper's device
//! is written with. The conversion here rewrites the shortest decimal of the value
//! (`100`) with its exponent shifted (`100e-6`) and parses that: the double nearest to
//! the decimal number the file means, so a device file reproduces the model's own
//! constants bit for bit.

/// `value` × 10^`exp10`, correctly rounded from `value`'s shortest decimal form.
pub fn si(value: f64, exp10: i32) -> f64 {
    if !value.is_finite() {
        return value * 10f64.powi(exp10);
    }
    // `{:e}` is the shortest round-trip form, e.g. "1.27e1".
    let text = format!("{value:e}");
    let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
    let exponent: i32 = exponent.parse().unwrap_or(0);
    format!("{mantissa}e{}", exponent + exp10)
        .parse()
        .unwrap_or(value * 10f64.powi(exp10))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimal_shift_is_exact_where_multiplication_is_not() {
        assert_eq!(si(100.0, -6).to_bits(), 1e-4f64.to_bits());
        assert_ne!((100.0f64 * 1e-6).to_bits(), 1e-4f64.to_bits());
        assert_eq!(si(12.7, -3), 12.7e-3);
        assert_eq!(si(110.0, 9), 110e9);
        assert_eq!(si(171.0, -12), 171e-12);
        assert_eq!(si(-0.25, 3), -250.0);
        assert_eq!(si(0.0, -3), 0.0);
        assert!(si(f64::NAN, -3).is_nan());
        assert_eq!(si(f64::INFINITY, -3), f64::INFINITY);
    }
}
