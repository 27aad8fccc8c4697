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
/// response from `config.initial_cavity_pressure`) until the peak is past. `stop` is
/// polled every [`Actuator::poll_interval`] steps ([`ModelError::Cancelled`] when true).
///
/// [`ModelError::Cancelled`]: crate::error::ModelError::Cancelled
pub fn puff_peak(
    device: &Device,
    config: SimulationConfig,
    amplitude: f64,
    settle_time: f64,
    max_time: f64,
    stop: &dyn Fn() -> bool,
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
        if actuator.poll_due() && stop() {
            return Err(crate::error::ModelError::Cancelled {
                time: actuator.time(),
            });
        }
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

/// The shape of a puff measured online, one sample at a time (no history kept): the
/// largest Ū and its time, the smallest Ū after it (< 0: inflow), and the puff duration,
/// the time from the step (t = 0) until Ū, past its peak, has fallen to Ū_peak/e (linear
/// interpolation between the two samples around the crossing; the measure of the design
/// study's simulated check). A later, higher peak restarts the bookkeeping after it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PuffShape {
    /// Largest jet velocity Ū, m/s.
    pub peak: f64,
    /// Its time, s.
    pub peak_time: f64,
    /// Smallest Ū from the peak on, m/s.
    pub min_after_peak: f64,
    /// Time from the step to Ū = Ū_peak/e after the peak, s (None: not reached).
    pub duration: Option<f64>,
    /// The previous sample (t, Ū).
    previous: (f64, f64),
}

impl Default for PuffShape {
    fn default() -> Self {
        PuffShape::new()
    }
}

impl PuffShape {
    /// Nothing seen yet.
    pub fn new() -> PuffShape {
        PuffShape {
            peak: f64::NEG_INFINITY,
            peak_time: 0.0,
            min_after_peak: f64::INFINITY,
            duration: None,
            previous: (0.0, 0.0),
        }
    }

    /// Takes the next sample (times increasing).
    pub fn push(&mut self, time: f64, jet_velocity: f64) {
        let u = jet_velocity;
        if u > self.peak {
            self.peak = u;
            self.peak_time = time;
            self.min_after_peak = u;
            self.duration = None;
        } else {
            self.min_after_peak = self.min_after_peak.min(u);
            let level = self.peak / std::f64::consts::E;
            if self.duration.is_none() && u <= level {
                let (t0, u0) = self.previous;
                self.duration = Some(t0 + (time - t0) * (u0 - level) / (u0 - u));
            }
        }
        self.previous = (time, u);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_e_folding_duration_of_an_exponential_puff_is_found_to_interpolation_accuracy() {
        // Ū = t/τ₁ up to the peak 1 at τ₁, then (1 + c)e^{−(t−τ₁)/τ₂} − c, which crosses 1/e
        // at τ₁ + τ₂·ln((1 + c)/(1/e + c)) and tends to −c (inflow).
        let dt = 1e-9;
        let (tau1, tau2, c) = (1000.0 * dt, 3e-6, 0.01);
        let u = |t: f64| {
            if t <= tau1 {
                t / tau1
            } else {
                (1.0 + c) * (-(t - tau1) / tau2).exp() - c
            }
        };
        let mut puff = PuffShape::new();
        for k in 1..=20_000 {
            let t = k as f64 * dt;
            puff.push(t, u(t));
        }
        assert_eq!((puff.peak, puff.peak_time), (1.0, tau1));
        let expected = tau1 + tau2 * ((1.0 + c) / (1.0 / std::f64::consts::E + c)).ln();
        let duration = puff.duration.expect("crossed");
        assert!(
            (duration - expected).abs() < 1e-3 * dt,
            "{duration} vs {expected}"
        );
        assert_eq!(puff.min_after_peak, u(20_000.0 * dt));
    }
}
