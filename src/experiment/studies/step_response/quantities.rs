//! The Fig. 5 headline numbers: the thresholds of Eqs. 20 and the exact resonator, and
//! per radius the puff, the inflow, the verdict and the measured oscillation.

use super::StepResponseResult;
use crate::experiment::spec::{ExperimentFile, StepResponseSpec};
use crate::experiment::studies::common::quantity::Named;
use crate::experiment::studies::common::text::id_number;
use crate::output::results::Quantity;
use std::f64::consts::PI;

/// The quantities.
pub fn quantities(
    file: &ExperimentFile,
    spec: &StepResponseSpec,
    r: &StepResponseResult,
) -> Vec<Quantity> {
    let n = Named(&file.id);
    let mut quantities = vec![
        n.q(
            "eq20_threshold_radius_um",
            r.eq20_threshold_radius * 1e6,
            "µm",
        ),
        n.q(
            "exact_linear_threshold_radius_um",
            r.exact_threshold_radius * 1e6,
            "µm",
        ),
    ];
    let mut oscillating = vec![];
    for run in &r.radii {
        let tag = id_number(spec_radius(spec, run.radius));
        let at =
            |name: &str, value: f64, unit: &str| n.q(&format!("{name}_ro_{tag}um"), value, unit);
        if run.oscillates {
            oscillating.push(run.radius * 1e6);
        }
        quantities.extend([
            at("peak_velocity", run.puff.peak, "m/s"),
            at("peak_time_us", run.puff.peak_time * 1e6, "µs"),
            at(
                "puff_duration_us",
                run.puff_duration.map_or(f64::NAN, |d| d * 1e6),
                "µs",
            ),
            at("min_velocity", run.puff.min_after, "m/s"),
            at(
                "inflow_fraction",
                run.inflow_volume / run.outflow_volume,
                "-",
            ),
            at("oscillates", if run.oscillates { 1.0 } else { 0.0 }, "-"),
        ]);
        if let Some(o) = &run.oscillation {
            quantities.extend([
                at(
                    "oscillation_frequency_khz",
                    o.angular_frequency / (2.0 * PI) * 1e-3,
                    "kHz",
                ),
                at("oscillation_decay_per_ms", o.decay_rate * 1e-3, "1/ms"),
            ]);
        }
    }
    quantities.push(n.q("oscillating_radii_count", oscillating.len() as f64, "-"));
    quantities.push(n.q(
        "smallest_oscillating_radius_um",
        oscillating.first().copied().unwrap_or(f64::NAN),
        "µm",
    ));
    quantities
}

/// The radius as the file wrote it (µm), for ids: avoids 3.8000000000000003.
fn spec_radius(spec: &StepResponseSpec, radius: f64) -> f64 {
    spec.orifice_radii_um
        .iter()
        .copied()
        .min_by(|a, b| {
            (a * 1e-6 - radius)
                .abs()
                .total_cmp(&(b * 1e-6 - radius).abs())
        })
        .unwrap_or(radius * 1e6)
}
