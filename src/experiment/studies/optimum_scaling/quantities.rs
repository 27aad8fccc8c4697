//! The Figs. 7–8 headline numbers: the correction factor at every g, its mean and
//! spread, the variants' factors, the optimal radii and the velocity exponents.

use super::{OptimumScalingResult, variant_tag};
use crate::experiment::spec::{ExperimentFile, OptimumScalingSpec};
use crate::experiment::studies::common::text::decimal_tag;
use crate::output::results::Quantity;

/// The quantities (the exponents are `fig8.*`, in this study).
pub fn quantities(
    file: &ExperimentFile,
    _: &OptimumScalingSpec,
    r: &OptimumScalingResult,
) -> Vec<Quantity> {
    let id = file.id.as_str();
    let main = &r.optima[0];
    let mut quantities = vec![];
    for o in main {
        let tag = decimal_tag(o.g * 1e6);
        quantities.push(Quantity::new(
            format!("{id}.correction_factor_g{tag}um"),
            o.correction_factor(),
            "-",
        ));
    }
    let last = main[main.len() - 1];
    quantities.push(Quantity::new(
        format!("{id}.correction_factor"),
        last.correction_factor(),
        "-",
    ));
    let (mean, spread) = correction_factor_spread(r);
    quantities.push(Quantity::new(
        format!("{id}.correction_factor_mean"),
        mean,
        "-",
    ));
    quantities.push(Quantity::new(
        format!("{id}.correction_factor_spread"),
        spread,
        "-",
    ));
    for (v, pv) in r.variants.iter().zip(&r.optima).skip(1) {
        let o = pv.last().unwrap_or(&last);
        quantities.push(Quantity::new(
            format!("{id}.correction_factor_{}", variant_tag(*v)),
            o.correction_factor(),
            "-",
        ));
    }
    for o in main {
        quantities.push(Quantity::new(
            format!("{id}.optimal_radius_um_g{}um", decimal_tag(o.g * 1e6)),
            o.radius * 1e6,
            "µm",
        ));
    }
    quantities
        .push(Quantity::new("fig8.velocity_scaling_exponent", r.fits[0].slope, "-").in_study(id));
    for (v, fit) in r.variants.iter().zip(&r.fits).skip(1) {
        quantities.push(
            Quantity::new(
                format!("fig8.velocity_scaling_exponent_{}", variant_tag(*v)),
                fit.slope,
                "-",
            )
            .in_study(id),
        );
    }
    quantities
}

/// Mean and spread (max − min) of the correction factor over g, critical damping.
pub fn correction_factor_spread(r: &OptimumScalingResult) -> (f64, f64) {
    let cs: Vec<f64> = r.optima[0].iter().map(|o| o.correction_factor()).collect();
    let mean = cs.iter().sum::<f64>() / cs.len() as f64;
    let spread = cs.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - cs.iter().copied().fold(f64::INFINITY, f64::min);
    (mean, spread)
}
