//! The mode-1 critical damping of the plates a problem's devices were built on, kept per
//! plate: [`DesignProblem::device`](super::DesignProblem::device) damps every device at a
//! multiple of it, and finding it is a modal analysis of the plate (~40 µs). The sequential
//! GP builds many devices on one plate — its threshold searches vary only the orifice, its
//! stencils one size at a time — so most of those analyses repeated an earlier one.

use crate::error::Result as ModelResult;
use crate::model::device::Device;
use crate::model::plate::PlateSpec;
use std::sync::{Mutex, PoisonError};

/// Plates remembered; the oldest is forgotten first. The fronts and the confirmations of a
/// study move through a few plates at a time.
const PLATES_KEPT: usize = 64;

/// Critical damping by plate specification (the solver's whole input, so equal
/// specifications give the same number).
#[derive(Debug, Default)]
pub(crate) struct CriticalDampingCache(Mutex<Vec<(PlateSpec, f64)>>);

impl CriticalDampingCache {
    /// [`Device::critical_damping`] of `device` on `nodes` radial nodes, from the cache
    /// when its plate was met before.
    pub(crate) fn critical_damping(&self, device: &Device, nodes: usize) -> ModelResult<f64> {
        let spec = device.plate_spec(nodes);
        let known = self
            .lock()
            .iter()
            .find(|(s, _)| *s == spec)
            .map(|(_, c)| *c);
        if let Some(c) = known {
            return Ok(c);
        }
        // Computed outside the lock: the two Pareto fronts build devices in parallel.
        let c = device.critical_damping(nodes)?;
        let mut plates = self.lock();
        if plates.len() >= PLATES_KEPT {
            plates.remove(0);
        }
        plates.push((spec, c));
        Ok(c)
    }

    /// Plates remembered.
    #[cfg(test)]
    pub(crate) fn len(&self) -> usize {
        self.lock().len()
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Vec<(PlateSpec, f64)>> {
        // A panic elsewhere cannot leave an entry half-written: entries are pushed whole.
        self.0.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

#[cfg(test)]
mod tests {
    use crate::design::problem::{DesignVector, flight_problem};

    #[test]
    fn devices_on_a_known_plate_are_the_devices_built_afresh() {
        let problem = flight_problem();
        let r = &problem.requirements;
        let centre: Vec<f64> = (0..5)
            .map(
                |i| match (r.fixed[i], r.bounds.lower[i], r.bounds.upper[i]) {
                    (Some(v), _, _) => v,
                    (None, Some(lo), Some(hi)) => (lo * hi).sqrt(),
                    _ => panic!("unbounded size {i}"),
                },
            )
            .collect();
        let x = DesignVector::from_slice(&centre);
        // The orifice and the cavity change, the plate does not: one modal analysis;
        // then another plate, and the first one again.
        let designs = [
            x,
            DesignVector {
                orifice_radius: 1.1 * x.orifice_radius,
                cavity_height: 0.9 * x.cavity_height,
                ..x
            },
            DesignVector {
                orifice_length: 1.2 * x.orifice_length,
                ..x
            },
            DesignVector {
                diaphragm_radius: 1.05 * x.diaphragm_radius,
                ..x
            },
            DesignVector {
                diaphragm_thickness: 0.95 * x.diaphragm_thickness,
                orifice_radius: 0.9 * x.orifice_radius,
                ..x
            },
            x,
        ];
        let plates_after = [1, 1, 1, 2, 3, 3];
        for (design, plates) in designs.iter().zip(plates_after) {
            let device = problem.device(design).expect("device");
            // A problem of its own has met no plate: the device built afresh.
            let fresh = flight_problem().device(design).expect("device");
            assert_eq!(device, fresh, "{design:?}");
            assert!(device.diaphragm.damping > 0.0);
            assert_eq!(problem.plates.len(), plates, "{design:?}");
        }
    }
}
