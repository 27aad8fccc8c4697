//! A swept range (`{ from, to, points, log }`), the one shape every sweep of every
//! study is written in, and its checks.

use crate::experiment::check::Checker;
use serde::{Deserialize, Serialize};

/// A swept range.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RangeSpec {
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of points (≥ 2).
    pub points: usize,
    /// Logarithmic spacing.
    #[serde(default)]
    pub log: bool,
}

impl RangeSpec {
    /// The values of the range.
    pub fn values(&self) -> Vec<f64> {
        let n = self.points.max(2);
        (0..n)
            .map(|i| {
                let s = i as f64 / (n - 1) as f64;
                if self.log {
                    (self.from.ln() + s * (self.to.ln() - self.from.ln())).exp()
                } else {
                    self.from + s * (self.to - self.from)
                }
            })
            .collect()
    }

    /// Ends within `[min, max]`, increasing, 2–10 000 points, positive when logarithmic.
    pub fn check(&self, c: &mut Checker<'_>, field: &str, min: f64, max: f64) {
        let r = self;
        for (name, v) in [("from", r.from), ("to", r.to)] {
            // A log range from 0 gets the log message below, not this one too.
            let log_start = r.log && name == "from" && v <= 0.0;
            let in_range = v.is_finite() && v >= min && v <= max;
            if !(log_start || in_range) {
                c.push(
                    format!("{field}.{name}"),
                    format!("is {v}; must be in [{min}, {max}]"),
                );
            }
        }
        if r.from >= r.to {
            c.push(
                format!("{field}.to"),
                format!("is {}; must be greater than `from` ({})", r.to, r.from),
            );
        }
        c.count(&format!("{field}.points"), r.points, 2, 10_000);
        if r.log && r.from <= 0.0 {
            c.push(
                format!("{field}.from"),
                format!(
                    "is {}; must be > 0 on a logarithmic range (and in [{min}, {max}])",
                    r.from
                ),
            );
        }
    }
}
