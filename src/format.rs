//! Number formatting shared by every text the suite writes (reports, tables, messages):
//! a leaf module, so the design optimiser, the studies and the sinks use one rule without
//! depending on each other.

/// `x` with `digits` significant digits, in plain decimal form.
pub fn sig(x: f64, digits: usize) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".into();
    }
    let mag = x.abs().log10().floor() as i32;
    let decimals = (digits as i32 - 1 - mag).max(0) as usize;
    format!("{x:.decimals$}")
}
