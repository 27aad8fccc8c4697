//! Numbers as the reports and figure labels write them, and the tags that turn a
//! parameter value into part of a result id.

pub use crate::format::sig;

/// `x` to `digits` significant digits with an explicit sign (`+1.2`, `−0.35`, the
/// minus a true minus sign).
pub fn signed(x: f64, digits: usize) -> String {
    let s = sig(x.abs(), digits);
    if x < 0.0 {
        format!("−{s}")
    } else {
        format!("+{s}")
    }
}

/// The relative difference of `x` from `reference` in %, one decimal, explicit sign
/// with a true minus (`+1.2 %`, `−0.4 %`).
pub fn percent_from(x: f64, reference: f64) -> String {
    let v = 100.0 * (x - reference) / reference;
    format!("{}{:.1} %", if v < 0.0 { "−" } else { "+" }, v.abs())
}

/// The values to 3 significant digits, comma-separated, or "none".
pub fn list_or_none(values: &[f64]) -> String {
    if values.is_empty() {
        "none".to_string()
    } else {
        values
            .iter()
            .map(|v| sig(*v, 3))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// `3.8` → `3_8`, for result ids (every `.` and `-` becomes `_`).
pub fn id_number(x: f64) -> String {
    format!("{x}").replace(['.', '-'], "_")
}

/// `1e-4` → `1e_4`, for result ids.
pub fn exponent_tag(x: f64) -> String {
    format!("{x:e}").replace(['.', '-'], "_")
}

/// Shortest decimal form to 4 significant digits ("2.5", "625"), with the point
/// spelled "p" so that result ids keep a single "." between study and name.
pub fn decimal_tag(x: f64) -> String {
    let mut s = sig(x, 4);
    if s.contains('.') {
        s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    s.replace('.', "p")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn g_tags_are_short_and_dot_free() {
        assert_eq!(decimal_tag(1.0), "1");
        assert_eq!(decimal_tag(2.5), "2p5");
        assert_eq!(decimal_tag(625.0), "625");
        assert_eq!(decimal_tag(1000.0), "1000");
        assert_eq!(decimal_tag(0.25), "0p25");
    }
}
