//! Reference marks on the figures: the paper's value of a result, looked up in the
//! file's references, and lines and points labelled with their own value.

use super::text::sig;
use crate::experiment::spec::{ExperimentFile, ReferenceSpec};
use crate::figure::Marker;

/// The file's reference for result `name` of its study (`<id>.<name>`), if it gives one.
pub fn reference<'a>(file: &'a ExperimentFile, name: &str) -> Option<&'a ReferenceSpec> {
    let id = format!("{}.{name}", file.id);
    file.references.iter().find(|r| r.id == id)
}

/// A vertical line at `x` labelled with its value: `"{what} {x} {unit}"`, `x` to
/// `digits` significant digits (`value_line(1364.2, "plate mode 1: f_n =", 4, "Hz")`).
pub fn value_line(x: f64, what: &str, digits: usize, unit: &str) -> Marker {
    Marker::vline(x, format!("{what} {} {unit}", sig(x, digits)))
}

/// A point at `(x, y)` labelled with its x value: `"{what} {x} {unit}"`.
pub fn value_point(x: f64, y: f64, what: &str, digits: usize, unit: &str) -> Marker {
    Marker::point(x, y, format!("{what} {} {unit}", sig(x, digits)))
}
