//! The work of the `helmholtz_orifice` design study: two conic solves per geometry.

use super::super::estimate::design_solves;
use crate::experiment::estimate::Estimate;
use crate::experiment::spec::{DesignSpec, ExperimentFile};
use crate::model::device::Device;

/// The `helmholtz_orifice` estimate.
pub fn estimate(_file: &ExperimentFile, _device: &Device, spec: &DesignSpec) -> Estimate {
    let mut e = Estimate::default();
    let geometries = spec
        .helmholtz
        .as_ref()
        .map_or(0.0, |h| (h.g_um.len() + usize::from(h.crook)) as f64);
    e.driver("design.helmholtz.g_um");
    design_solves(&mut e, 2.0 * geometries);
    e.set_progress(geometries);
    e
}
