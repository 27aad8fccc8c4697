//! Headline numbers named under one prefix: `Named("fig5").q("peak_time_us", t, "µs")`
//! is the quantity `fig5.peak_time_us`.

use crate::output::results::Quantity;

/// Quantities named `<prefix>.<name>`.
#[derive(Debug, Clone, Copy)]
pub struct Named<'a>(pub &'a str);

impl Named<'_> {
    /// The quantity `<prefix>.<name>`.
    pub fn q(&self, name: &str, value: f64, unit: &str) -> Quantity {
        Quantity::new(format!("{}.{name}", self.0), value, unit)
    }
}
