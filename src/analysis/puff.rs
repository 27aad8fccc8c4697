//! The puff of a pressure-jump actuator: the jet velocity after a voltage step.
//!
//! [`puff_peak`] runs the coupled model from rest under a held step and returns the
//! largest jet velocity and when it occurs. It stops once the diaphragm has settled
//! (`settle_time`) and the velocity has fallen below its running maximum: after that
//! nothing drives the flow any more, so the first peak is the maximum (an overdamped
//! puff decays monotonically; a Helmholtz oscillation decays from its first swing).

use crate::error::Result;
use crate::model::actuator::{Actuator, Environment, SimulationConfig};
use crate::model::device::Device;
use crate::model::drive::Waveform;

/// Peak of one puff.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PuffPeak {
    /// Largest jet velocity Ū, m/s.
    pub jet_max: f64,
    /// Time of the peak, s.
    pub time_of_max: f64,
    /// Time simulated, s.
    pub simulated: f64,
}

/// Runs a step of `amplitude` V (or, with `environment = RigidDiaphragm`, the free
/// response from `config.initial_cavity_pressure`) until the peak is past.
pub fn puff_peak(
    device: &Device,
    config: SimulationConfig,
    amplitude: f64,
    settle_time: f64,
    max_time: f64,
) -> Result<PuffPeak> {
    let mut actuator = Actuator::new(device.clone(), config)?;
    let drive = if config.environment == Environment::RigidDiaphragm {
        Waveform::Off
    } else {
        Waveform::Step {
            amplitude,
            start: 0.0,
        }
    };
    let mut peak = PuffPeak {
        jet_max: f64::NEG_INFINITY,
        time_of_max: 0.0,
        simulated: 0.0,
    };
    loop {
        let s = *actuator.step(&drive)?;
        if s.jet_velocity > peak.jet_max {
            peak.jet_max = s.jet_velocity;
            peak.time_of_max = s.time;
        }
        peak.simulated = s.time;
        let past_peak =
            s.jet_velocity < (1.0 - 1e-3) * peak.jet_max && s.time > 1.2 * peak.time_of_max;
        if (s.time >= settle_time && past_peak) || s.time >= max_time {
            return Ok(peak);
        }
    }
}
