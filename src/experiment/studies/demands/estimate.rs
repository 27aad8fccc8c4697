//! The work of the demands study: closed-form formulas on a few hundred points, nothing
//! worth bounding; its progress is one unit.

use crate::experiment::estimate::Estimate;
use crate::experiment::spec::{DemandsSpec, ExperimentFile};
use crate::model::device::Device;

/// The demands estimate: no simulation, one progress unit.
pub fn estimate(_file: &ExperimentFile, _device: &Device, _spec: &DemandsSpec) -> Estimate {
    let mut e = Estimate::default();
    e.set_progress(1.0);
    e
}
