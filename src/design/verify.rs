//! A design simulated with the full coupled model (plate + cavity + orifice of
//! `model::actuator`) under its voltage step: does it puff without inflow, within the
//! time bound, and how does its peak compare with the GP's linear estimate?
//!
//! * peak: the largest jet velocity Ū (`Sample::jet_velocity`) and its time;
//! * inflow: the smallest Ū after the peak (Helmholtz oscillation makes it negative);
//! * puff duration: the time from the step until Ū, past its peak, has fallen to
//!   Ū_peak/e — the simulated counterpart of τ_d + τ of the response-time requirement
//!   (for a puff-limited device Ū ≈ Ū_peak·e^{−(t − t_peak)/τ}; for a plate-limited one
//!   ω₁²t·e^{−ω₁t} falls to 1/e of its peak at ω₁t = 3.146).
//!
//! # The time grid of a design
//! Δt is the shortest of the plate's mode-1 period, the orifice oscillator's period
//! 2π/ω_n (Eq. 13), the diaphragm's response time and the puff time, over
//! `steps_per_time_scale`. A full run lasts the longest of `duration_response_times`
//! model response times, 1.1 × the response-time bound, and `inflow_periods` periods
//! 2π/ω_n: long enough to show the whole puff, the bound it must meet, and the first
//! inflow lobe of a barely oscillating cavity (it comes ≈ π/α after the peak; Fig. 6
//! uses 4 periods for the same reason). A run that only needs the peak and the puff
//! duration ([`Extent::PuffOnly`]) stops once Ū has fallen to Ū_peak/e after its peak,
//! at least 1.5 × the peak time and two plate periods after the step.
//!
//! A run longer than `max_steps_per_run` time steps (when set) is refused before it
//! starts: a caller sweeping many designs (the Pareto fronts) keeps its cost bounded
//! and reports the designs it could not afford to simulate instead of stalling on one.

use crate::analysis::energy::{EnergyMeter, EnergyTally, dielectric_capacitance};
use crate::analysis::puff::PuffShape;
use crate::design::problem::{DesignProblem, DesignSolution, DesignVector, Performance};
use crate::error::Result;
use crate::model::actuator::{Actuator, Sample, SimulationConfig};
use crate::model::device::Device;
use crate::model::drive::Waveform;
use std::f64::consts::PI;

/// Numerical settings of the simulations.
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
    /// A full run lasts at least this many periods 2π/ω_n of Eq. 13.
    pub inflow_periods: f64,
    /// Most time steps of one run (None: no limit); a longer run is refused with
    /// [`ModelError::StepBudget`](crate::error::ModelError) before it starts.
    pub max_steps_per_run: Option<u64>,
}

/// The time step and the duration of a design's full run, s.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TimeGrid {
    /// Time step Δt.
    pub dt: f64,
    /// Duration of a full run.
    pub duration: f64,
    /// Plate mode-1 period (the shortest a puff-only run lasts is two of them).
    pub plate_period: f64,
}

/// How far a run goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Extent {
    /// The grid's whole duration: inflow, trace and energies.
    Full,
    /// Until the puff duration is known (module docs): peak and duration only.
    PuffOnly,
}

/// What one simulation shows.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PuffRun {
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
    /// Largest mean deflection, m.
    pub max_mean_deflection: f64,
    /// Largest cavity over-pressure P_c − P_a, Pa.
    pub max_pressure_jump: f64,
    /// (t in s, Ū in m/s), down-sampled (full runs only).
    pub trace: Vec<[f64; 2]>,
    /// The energies of the run (full runs with a dielectric capacitance only).
    pub energy: Option<EnergyTally>,
}

impl PuffRun {
    /// min Ū after the peak over the peak: ≥ −ε means no inflow under criterion ε.
    pub fn inflow_ratio(&self) -> f64 {
        self.min_velocity_after_peak / self.peak_velocity
    }
}

/// The optimum's simulated check: the run and the GP estimate it is compared with.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SimulationCheck {
    /// The simulation.
    #[serde(flatten)]
    pub run: PuffRun,
    /// The GP's velocity estimate, m/s.
    pub gp_estimate: f64,
    /// Simulated peak / GP estimate.
    pub peak_ratio: f64,
}

/// The shortest of the plate's period, the orifice oscillator's period, the diaphragm's
/// response time and the puff time: what the time step must resolve.
/// Returns (shortest, Helmholtz period).
pub fn shortest_time_scale(device: &Device, perf: &Performance) -> Result<(f64, f64)> {
    let omega_n = crate::theory::orifice_oscillator_natural_frequency(
        &device.air,
        device.orifice.radius,
        device.orifice.length,
        device.cavity_volume(),
    )?;
    let helmholtz_period = 2.0 * PI / omega_n;
    let shortest = [
        1.0 / perf.mode1_frequency_hz,
        helmholtz_period,
        perf.diaphragm_response_time,
        perf.puff_time_slow_root,
    ]
    .into_iter()
    .filter(|t| *t > 0.0)
    .fold(f64::INFINITY, f64::min);
    Ok((shortest, helmholtz_period))
}

impl SimulationSettings {
    /// The time grid of design `x` (module docs).
    pub fn grid(&self, problem: &DesignProblem, x: &DesignVector) -> Result<TimeGrid> {
        let perf = problem.evaluate(x)?;
        let device = problem.device(x)?;
        let (shortest, helmholtz_period) = shortest_time_scale(&device, &perf)?;
        let bound = problem.requirements.max_response_time.unwrap_or(0.0);
        let duration = (self.duration_response_times * perf.response_time)
            .max(1.1 * bound)
            .max(self.inflow_periods * helmholtz_period);
        Ok(TimeGrid {
            dt: shortest / self.steps_per_time_scale.max(1) as f64,
            duration,
            plate_period: 1.0 / perf.mode1_frequency_hz,
        })
    }
}

/// What a run records besides the puff's shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOptions {
    /// How far it goes.
    pub extent: Extent,
    /// Most points kept in the trace (full runs).
    pub trace_points: usize,
    /// The PZT's free relative permittivity ε₃₃ᵀ/ε₀ for the energies (full runs), if
    /// known: each design's own C_p follows from it
    /// ([`crate::analysis::energy::dielectric_capacitance`]).
    pub permittivity: Option<f64>,
}

/// The steps of a run on `grid`, or the error of a run over `settings`' budget.
fn budgeted_steps(grid: &TimeGrid, settings: &SimulationSettings) -> Result<u64> {
    let total = (grid.duration / grid.dt).round().max(1.0) as u64;
    match settings.max_steps_per_run.filter(|&b| total > b) {
        Some(budget) => Err(crate::error::ModelError::StepBudget {
            steps: total,
            budget,
            dt: grid.dt,
            duration: grid.duration,
        }),
        None => Ok(total),
    }
}

/// Simulates design `x` of `problem` under its voltage step on `grid`.
pub fn run_design(
    problem: &DesignProblem,
    x: &DesignVector,
    grid: &TimeGrid,
    settings: &SimulationSettings,
    options: &RunOptions,
) -> Result<PuffRun> {
    run_design_cancellable(problem, x, grid, settings, options, &|| false)
}

/// [`run_design`], asking `stop` every [`Actuator::poll_interval`] steps whether to go
/// on (a cancelled run ends with [`ModelError::Cancelled`](crate::error::ModelError)).
/// A full run keeps every `stride`-th sample only (at most `trace_points`), so its
/// memory does not grow with the number of steps.
pub fn run_design_cancellable(
    problem: &DesignProblem,
    x: &DesignVector,
    grid: &TimeGrid,
    settings: &SimulationSettings,
    options: &RunOptions,
    stop: &dyn Fn() -> bool,
) -> Result<PuffRun> {
    let total = budgeted_steps(grid, settings)?;
    let r = &problem.requirements;
    let device = problem.device(x)?;
    let mut config = SimulationConfig::new(grid.dt);
    config.diaphragm_nodes = r.diaphragm_nodes;
    config.orifice_nodes = settings.orifice_nodes;
    let voltage = r.drive_field * device.piezo.thickness;
    let drive = Waveform::Step {
        amplitude: voltage,
        start: 0.0,
    };
    let full = options.extent == Extent::Full;
    let mut meter = match (full, options.permittivity) {
        (true, Some(eps)) => {
            let c = dielectric_capacitance(&device, eps);
            Some(EnergyMeter::new(&device, r.diaphragm_nodes, c, voltage)?)
        }
        _ => None,
    };
    let damping = device.diaphragm.damping;
    let pa = device.air.ambient_pressure;
    let mut actuator = Actuator::new(device, config)?;
    let mut shape = PuffShape::new();
    let mut samples: Vec<[f64; 2]> = vec![];
    let (mut max_w, mut max_p) = (0.0_f64, 0.0_f64);
    let mut steps = 0u64;
    // The same samples as keeping all and taking every stride-th (a full run never
    // stops early), without the memory.
    let stride = total.div_ceil(options.trace_points.max(2) as u64).max(1);
    while steps < total {
        if actuator.poll_due() && stop() {
            return Err(crate::error::ModelError::Cancelled {
                time: actuator.sample().time,
            });
        }
        let s: Sample = *actuator.step(&drive)?;
        steps += 1;
        shape.push(s.time, s.jet_velocity);
        max_w = max_w.max(s.mean_deflection);
        max_p = max_p.max(s.cavity_pressure - pa);
        if let Some(m) = meter.as_mut() {
            m.observe(&s, &actuator);
        }
        if full {
            if (steps - 1).is_multiple_of(stride) {
                samples.push([s.time, s.jet_velocity]);
            }
        } else if shape.duration.is_some()
            && s.time >= 1.5 * shape.peak_time
            && s.time >= 2.0 * grid.plate_period
        {
            break;
        }
    }
    Ok(PuffRun {
        dt: grid.dt,
        steps,
        voltage,
        damping,
        peak_velocity: shape.peak,
        peak_time: shape.peak_time,
        min_velocity_after_peak: shape.min_after_peak,
        puff_duration: shape.duration,
        max_mean_deflection: max_w,
        max_pressure_jump: max_p,
        trace: samples,
        energy: meter.map(|m| m.tally()),
    })
}

/// Simulates the solution's design under its voltage step (a full run).
pub fn simulate(
    problem: &DesignProblem,
    solution: &DesignSolution,
    settings: &SimulationSettings,
) -> Result<SimulationCheck> {
    simulate_cancellable(problem, solution, settings, &|| false)
}

/// [`simulate`], polling `stop` inside the run ([`run_design_cancellable`]).
pub fn simulate_cancellable(
    problem: &DesignProblem,
    solution: &DesignSolution,
    settings: &SimulationSettings,
    stop: &dyn Fn() -> bool,
) -> Result<SimulationCheck> {
    let grid = settings.grid(problem, &solution.design)?;
    let options = RunOptions {
        extent: Extent::Full,
        trace_points: settings.trace_points,
        permittivity: None,
    };
    let run = run_design_cancellable(problem, &solution.design, &grid, settings, &options, stop)?;
    Ok(SimulationCheck {
        gp_estimate: solution.gp_velocity,
        peak_ratio: run.peak_velocity / solution.gp_velocity,
        run,
    })
}
