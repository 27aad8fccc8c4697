//! The work of the `pareto` design study: one conic solve per point of each front and
//! the base problem's.

use super::super::estimate::design_solves;
use crate::experiment::estimate::Estimate;
use crate::experiment::spec::{DesignSpec, ExperimentFile};
use crate::model::device::Device;

/// The `pareto` estimate.
pub fn estimate(_file: &ExperimentFile, _device: &Device, spec: &DesignSpec) -> Estimate {
    let mut e = Estimate::default();
    let points = spec.pareto.as_ref().map_or(0.0, |p| {
        (p.response_time_burst_periods.points + p.min_damping_ratio.points) as f64
    });
    e.driver("design.pareto.response_time_burst_periods.points");
    e.driver("design.pareto.min_damping_ratio.points");
    design_solves(&mut e, 1.0 + points);
    e.set_progress(points);
    e
}
