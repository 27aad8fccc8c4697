//! The semantic checks' collector: each table of the spec checks its own ranges and
//! relations (`check` in every [`spec`](super::spec) module) and pushes what is wrong
//! here, located by the field's dotted path in the parsed document, so the line and
//! column are the key's own.

use super::problem::{Problem, locate};
use toml::de::DeTable;

/// Upper end of the frequency ranges a file may give, Hz: far above any physics here,
/// so only a slip of the keyboard reaches it.
pub const BIG: f64 = 1e12;

/// Collects problems while checking.
pub struct Checker<'a> {
    /// The file's text.
    pub text: &'a str,
    /// The parsed document (with spans).
    pub doc: &'a DeTable<'a>,
    /// What is wrong so far.
    pub problems: Vec<Problem>,
}

impl Checker<'_> {
    /// A problem at `field`.
    pub fn push(&mut self, field: impl Into<String>, message: impl Into<String>) {
        let field = field.into();
        let span = locate(self.doc, &field);
        self.problems
            .push(Problem::at(self.text, span, field, message));
    }

    /// An optional number that must be finite and > 0.
    pub fn positive(&mut self, field: &str, v: Option<f64>) {
        if let Some(v) = v
            && !(v.is_finite() && v > 0.0)
        {
            self.push(field, format!("is {v}; must be a finite number > 0"));
        }
    }

    /// An optional number that must be finite and >= 0.
    pub fn non_negative(&mut self, field: &str, v: Option<f64>) {
        if let Some(v) = v
            && !(v.is_finite() && v >= 0.0)
        {
            self.push(field, format!("is {v}; must be a finite number >= 0"));
        }
    }

    /// An optional number in `[min, max]` (finite).
    pub fn within(&mut self, field: &str, v: Option<f64>, min: f64, max: f64, why: &str) {
        if let Some(v) = v
            && !(v.is_finite() && v >= min && v <= max)
        {
            self.push(field, format!("is {v}; must be in [{min}, {max}]{why}"));
        }
    }

    /// Every number of a list finite and > 0 (each problem at the list's field).
    pub fn all_positive(&mut self, field: &str, values: &[f64]) {
        for v in values {
            self.positive(field, Some(*v));
        }
    }

    /// A list that must not be empty: "must list at least one `what`".
    pub fn listed<T>(&mut self, field: &str, items: &[T], what: &str) {
        if items.is_empty() {
            self.push(field, format!("must list at least one {what}"));
        }
    }

    /// A count in `[min, max]`.
    pub fn count(&mut self, field: &str, n: usize, min: usize, max: usize) {
        if !(min..=max).contains(&n) {
            self.push(
                field,
                format!("is {n}; must be an integer in [{min}, {max}]"),
            );
        }
    }

    /// A fraction of Ū_max in (0, 1).
    pub fn fraction_of_peak(&mut self, field: &str, v: f64) {
        if !(v.is_finite() && v > 0.0 && v < 1.0) {
            self.push(
                field,
                format!("is {v}; must be in (0, 1) (a fraction of Ū_max)"),
            );
        }
    }
}
