//! The PZT-sizing headline numbers: the headline optimum and gain, the fixed-field
//! one-dimensional and joint optima, and the centre/volume check.

use super::{MM, UM};
use super::{PztSizingResult, Search};
use crate::experiment::spec::{DeflectionMetric, DriveConstraint, ExperimentFile, PztSizingSpec};
use crate::experiment::studies::common::quantity::Named;
use crate::output::results::Quantity;

/// The quantities.
pub fn quantities(file: &ExperimentFile, _: &PztSizingSpec, r: &PztSizingResult) -> Vec<Quantity> {
    let id = &file.id;
    let headline = &r.headline;
    let centre_volume_mismatch = r.centre_volume_mismatch;
    // The fixed-field variants (every one is computed; NaN only if one were not).
    let get = |m, search| {
        r.variants.iter().find(|v| {
            v.constraint == DriveConstraint::FixedField && v.metric == m && v.search == search
        })
    };
    let thickness = |m, search| get(m, search).map_or(f64::NAN, |v| v.thickness / UM);
    let radius = |m, search| get(m, search).map_or(f64::NAN, |v| v.radius / MM);
    let (c, v) = (DeflectionMetric::Centre, DeflectionMetric::SweptVolume);
    let n = Named(id);
    vec![
        n.q("optimal_thickness_um", headline.thickness / UM, "µm"),
        n.q("optimal_radius_mm", headline.radius / MM, "mm"),
        n.q("optimum_gain", headline.gain, "-"),
        n.q(
            "thickness_at_actual_radius_um",
            thickness(v, Search::ThicknessOnly),
            "µm",
        ),
        n.q(
            "radius_at_actual_thickness_centre_mm",
            radius(c, Search::RadiusOnly),
            "mm",
        ),
        n.q(
            "radius_at_actual_thickness_volume_mm",
            radius(v, Search::RadiusOnly),
            "mm",
        ),
        n.q(
            "joint_centre_thickness_um",
            thickness(c, Search::Joint),
            "µm",
        ),
        n.q("joint_centre_radius_mm", radius(c, Search::Joint), "mm"),
        n.q(
            "joint_volume_thickness_um",
            thickness(v, Search::Joint),
            "µm",
        ),
        n.q("joint_volume_radius_mm", radius(v, Search::Joint), "mm"),
        n.q("centre_volume_curve_mismatch", centre_volume_mismatch, "-"),
    ]
}
