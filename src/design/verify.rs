//! The optimum simulated with the full coupled model (plate + cavity + orifice of
//! `model::actuator`) under the voltage step: does it puff without inflow, within the
//! time bound, and how does its peak compare with the GP's linear estimate?
//!
//! * peak: the largest jet velocity Ū (`Sample::jet_velocity`) and its time;
//! * inflow: the smallest Ū after the peak (Helmholtz oscillation makes it negative);
//! * puff duration: the time from the step until Ū, past its peak, has fallen to
//!   Ū_peak/e — the simulated counterpart of τ_d + τ of the response-time requirement
//!   (for a puff-limited device Ū ≈ Ū_peak·e^{−(t − t_peak)/τ}; for a plate-limited one
//!   ω₁²t·e^{−ω₁t} falls to 1/e of its peak at ω₁t = 3.146).

use crate::design::problem::{DesignProblem, DesignSolution, Performance};
use crate::error::Result;
use crate::model::actuator::{Actuator, SimulationConfig};
use crate::model::device::Device;
use crate::model::drive::Waveform;
use std::f64::consts::PI;

/// Numerical settings of the check.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SimulationSettings {
    /// Simulated time as a multiple of the model's response time τ_d + τ (at least 1.1 ×
    /// the response-time bound).
    pub duration_response_times: f64,
    /// Time steps per shortest time scale (plate period, Helmholtz period, τ_d, τ).
    pub steps_per_time_scale: usize,
    /// Radial nodes of the orifice.
    pub orifice_nodes: usize,
    /// Most points kept in the returned trace.
    pub trace_points: usize,
}

/// What the simulation shows.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SimulationCheck {
    /// Time step, s.
    pub dt: f64,
    /// Steps run.
    pub steps: u64,
    /// Drive step amplitude, V.
    pub voltage: f64,
    /// Structural damping used, N·s/m³.
    pub damping: f64,
    /// Largest Ū, m/s.
    pub peak_velocity: f64,
    /// Its time, s.
    pub peak_time: f64,
    /// Smallest Ū after the peak, m/s (< 0: inflow).
    pub min_velocity_after_peak: f64,
    /// Time from the step to Ū = Ū_peak/e after the peak, s (None: not reached).
    pub puff_duration: Option<f64>,
    /// The GP's velocity estimate, m/s.
    pub gp_estimate: f64,
    /// Simulated peak / GP estimate.
    pub peak_ratio: f64,
    /// Largest mean deflection, m.
    pub max_mean_deflection: f64,
    /// Largest cavity over-pressure P_c − P_a, Pa.
    pub max_pressure_jump: f64,
    /// (t in s, Ū in m/s), down-sampled.
    pub trace: Vec<[f64; 2]>,
}

/// The shortest of the plate's period, the orifice oscillator's period, the diaphragm's
/// response time and the puff time: what the time step must resolve.
pub fn shortest_time_scale(device: &Device, perf: &Performance) -> Result<f64> {
    let omega_n = crate::theory::orifice_oscillator_natural_frequency(
        &device.air,
        device.orifice.radius,
        device.orifice.length,
        device.cavity_volume(),
    )?;
    Ok([
        1.0 / perf.mode1_frequency_hz,
        2.0 * PI / omega_n,
        perf.diaphragm_response_time,
        perf.puff_time_slow_root,
    ]
    .into_iter()
    .fold(f64::INFINITY, f64::min))
}

/// Simulates the solution's design under its voltage step.
pub fn simulate(
    problem: &DesignProblem,
    solution: &DesignSolution,
    settings: &SimulationSettings,
) -> Result<SimulationCheck> {
    simulate_cancellable(problem, solution, settings, &|| false)
}

/// [`simulate`], polling `stop` inside the run ([`Actuator::run_cancellable`]). The
/// puff is measured as the samples come ([`PuffWatch`]): memory does not grow with the
/// number of steps.
pub fn simulate_cancellable(
    problem: &DesignProblem,
    solution: &DesignSolution,
    settings: &SimulationSettings,
    stop: &dyn Fn() -> bool,
) -> Result<SimulationCheck> {
    let r = &problem.requirements;
    let device = problem.device(&solution.design)?;
    let perf = &solution.performance;
    let air = device.air;
    let shortest = shortest_time_scale(&device, perf)?;
    let dt = shortest / settings.steps_per_time_scale.max(1) as f64;
    let mut config = SimulationConfig::new(dt);
    config.diaphragm_nodes = r.diaphragm_nodes;
    config.orifice_nodes = settings.orifice_nodes;
    let voltage = r.drive_field * device.piezo.thickness;
    let drive = Waveform::Step {
        amplitude: voltage,
        start: 0.0,
    };
    let damping = device.diaphragm.damping;
    let mut actuator = Actuator::new(device, config)?;
    // Long enough to show the whole puff and the bound it must meet.
    let t_end = (settings.duration_response_times * perf.response_time)
        .max(1.1 * r.max_response_time.unwrap_or(0.0));
    // The steps `run` takes from t = 0, so that the trace's stride is known up front.
    let steps = (t_end / dt).round().max(0.0) as u64;
    let stride = steps.div_ceil(settings.trace_points.max(2) as u64).max(1);
    let mut watch = PuffWatch::new(stride);
    let mut max_w: f64 = 0.0;
    let mut max_p: f64 = 0.0;
    actuator.run_cancellable(
        &drive,
        t_end,
        &mut |s: &crate::model::actuator::Sample, _: &Actuator| {
            watch.push(s.time, s.jet_velocity);
            max_w = max_w.max(s.mean_deflection);
            max_p = max_p.max(s.cavity_pressure - air.ambient_pressure);
        },
        stop,
    )?;
    let PuffWatch {
        count,
        peak,
        peak_time,
        min_after,
        duration,
        trace,
        ..
    } = watch;
    Ok(SimulationCheck {
        dt,
        steps: count,
        voltage,
        damping,
        peak_velocity: peak,
        peak_time,
        min_velocity_after_peak: min_after,
        puff_duration: duration,
        gp_estimate: solution.gp_velocity,
        peak_ratio: peak / solution.gp_velocity,
        max_mean_deflection: max_w,
        max_pressure_jump: max_p,
        trace,
    })
}

/// The puff of a run, measured sample by sample as a stored history would give it (the
/// same operations in the same order): the first largest Ū and its time, the smallest
/// Ū from the peak on, the first fall to Ū_peak/e after it (linearly interpolated), and
/// every `stride`-th sample for the trace. A higher peak restarts what follows it.
#[derive(Debug, Clone)]
struct PuffWatch {
    stride: u64,
    count: u64,
    peak: f64,
    peak_time: f64,
    min_after: f64,
    duration: Option<f64>,
    previous: Option<(f64, f64)>,
    trace: Vec<[f64; 2]>,
}

impl PuffWatch {
    fn new(stride: u64) -> PuffWatch {
        PuffWatch {
            stride,
            count: 0,
            peak: f64::NEG_INFINITY,
            peak_time: 0.0,
            min_after: f64::INFINITY,
            duration: None,
            previous: None,
            trace: vec![],
        }
    }

    fn push(&mut self, t: f64, u: f64) {
        if self.count.is_multiple_of(self.stride) {
            self.trace.push([t, u]);
        }
        if self.count == 0 {
            // Without a larger sample (all NaN), the peak stays the first one's.
            self.peak_time = t;
        }
        if u > self.peak {
            self.peak = u;
            self.peak_time = t;
            self.min_after = u;
            self.duration = None;
        } else {
            self.min_after = self.min_after.min(u);
            let threshold = self.peak / std::f64::consts::E;
            if let Some((t0, u0)) = self.previous
                && self.duration.is_none()
                && u <= threshold
            {
                // Linear interpolation between the two samples around the crossing.
                self.duration = Some(t0 + (t - t0) * (u0 - threshold) / (u0 - u));
            }
        }
        self.previous = Some((t, u));
        self.count += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stored-history measurement [`PuffWatch`] replaces (the oracle).
    fn stored(
        samples: &[[f64; 2]],
        trace_points: usize,
    ) -> (f64, f64, f64, Option<f64>, Vec<[f64; 2]>) {
        let (i_peak, peak) = samples
            .iter()
            .enumerate()
            .map(|(i, p)| (i, p[1]))
            .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
        let peak_time = samples.get(i_peak).map_or(0.0, |p| p[0]);
        let after = &samples[i_peak.min(samples.len())..];
        let min_after = after.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
        let threshold = peak / std::f64::consts::E;
        let duration = after.windows(2).find(|w| w[1][1] <= threshold).map(|w| {
            let (a, b) = (w[0], w[1]);
            a[0] + (b[0] - a[0]) * (a[1] - threshold) / (a[1] - b[1])
        });
        let stride = samples.len().div_ceil(trace_points.max(2)).max(1);
        let trace = samples.iter().step_by(stride).copied().collect();
        (peak, peak_time, min_after, duration, trace)
    }

    #[test]
    fn the_streamed_puff_equals_the_stored_one() {
        let shapes: [fn(f64) -> f64; 4] = [
            |t| t * (-t).exp() - 0.02 * (3.0 * t).sin() * (-0.3 * t).exp(),
            |t| (t * 2.0).sin() * (1.0 + 0.1 * t),
            |t| -t,
            |t| {
                if t < 1.0 {
                    f64::NAN
                } else {
                    (-(t - 3.0).powi(2)).exp()
                }
            },
        ];
        for shape in shapes {
            for (n, points) in [(5000usize, 800usize), (799, 800), (1, 2), (0, 800)] {
                let samples: Vec<[f64; 2]> = (1..=n)
                    .map(|i| {
                        let t = i as f64 * 0.004;
                        [t, shape(t)]
                    })
                    .collect();
                let stride = (n as u64).div_ceil(points.max(2) as u64).max(1);
                let mut watch = PuffWatch::new(stride);
                for p in &samples {
                    watch.push(p[0], p[1]);
                }
                let (peak, peak_time, min_after, duration, trace) = stored(&samples, points);
                assert_eq!(watch.count, n as u64);
                assert_eq!(watch.peak.to_bits(), peak.to_bits());
                assert_eq!(watch.peak_time.to_bits(), peak_time.to_bits());
                assert_eq!(watch.min_after.to_bits(), min_after.to_bits());
                assert_eq!(watch.duration.map(f64::to_bits), duration.map(f64::to_bits));
                let bits = |t: &[[f64; 2]]| -> Vec<[u64; 2]> {
                    t.iter().map(|p| p.map(f64::to_bits)).collect()
                };
                assert_eq!(bits(&watch.trace), bits(&trace));
            }
        }
    }
}
