//! The local search that verifies a confirmed design: every neighbour x·e^{±δ} in any
//! combination of the free sizes (3ⁿ − 1 designs), simulated with the coupled model,
//! none of which may be feasible and faster by more than the sequential GP's
//! tolerance.
//!
//! A neighbour is feasible when it meets every requirement the GP states exactly (the
//! physical form of each requirement and bound, to `EXACT_SLACK`) and the simulated
//! ones: its simulated puff within the bound, and no inflow — when the no-inflow
//! requirement is within reach of the search (ln(ζ_sim/ζ_min) < 6δ) its simulated
//! threshold is found for every distinct set of the other sizes; otherwise its full
//! run must show no inflow (min Ū after the peak ≥ −ε·Ū_peak).

use super::fit::free_sizes;
use super::inflow::threshold;
use super::{Confirmation, Counter, SequentialSettings, SimulatedRatios};
use crate::design::problem::{DesignProblem, DesignVector};
use crate::design::verify::{Extent, RunOptions, SimulationSettings, run_design};
use crate::error::Result;
use rayon::prelude::*;

/// Relative slack on the GP's exact requirements of a neighbour: the confirmed design
/// meets its active ones to the solver's resolution, not exactly.
const EXACT_SLACK: f64 = 1e-6;

/// Constraints the simulation decides, left out of the exact check.
const SIMULATED: [&str; 5] = [
    "viscous_velocity",
    "inviscid_velocity",
    "response_time",
    "response_time_envelope",
    "damping_ratio",
];

/// What the local search found.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LocalSearch {
    /// The step δ in ln x.
    pub step: f64,
    /// Neighbours simulated.
    pub neighbours: usize,
    /// Of those, feasible.
    pub feasible: usize,
    /// Largest ln(Ū_neighbour/Ū_confirmed) over the feasible ones (−∞ without any).
    pub best_gain: f64,
    /// That neighbour.
    pub best: Option<DesignVector>,
    /// Coupled simulations run.
    pub simulations: usize,
}

impl LocalSearch {
    /// No feasible neighbour faster by more than `tolerance` (relative).
    pub fn confirms(&self, tolerance: f64) -> bool {
        self.best_gain <= tolerance
    }
}

/// Searches the 3ⁿ − 1 neighbours of the confirmed design at step `step`.
pub fn local_search(
    problem: &DesignProblem,
    confirmed: &Confirmation,
    sim: &SimulationSettings,
    s: &SequentialSettings,
    step: f64,
) -> Result<LocalSearch> {
    let counter = Counter::default();
    let centre = &confirmed.design;
    let free = free_sizes(problem);
    let neighbours: Vec<DesignVector> = (0..3usize.pow(free.len() as u32))
        .map(|mut code| {
            let mut x = centre.design.to_array();
            for &i in &free {
                x[i] *= (step * ((code % 3) as f64 - 1.0)).exp();
                code /= 3;
            }
            DesignVector::from_slice(&x)
        })
        .filter(|x| x != &centre.design)
        .collect();
    let near = centre
        .ratios(problem)
        .inflow
        .is_some_and(|r| r.ln() > -6.0 * step);
    let options = RunOptions {
        extent: Extent::Full,
        trace_points: 2,
        permittivity: None,
    };
    let results: Vec<Option<f64>> = neighbours
        .par_iter()
        .map(|x| -> Result<Option<f64>> {
            if !meets_exact_requirements(problem, x)? {
                return Ok(None);
            }
            let grid = sim.grid(problem, x)?;
            counter.add(1);
            let run = run_design(problem, x, &grid, sim, &options)?;
            let perf = problem.evaluate(x)?;
            let r = &problem.requirements;
            let puff = r
                .max_response_time
                .map(|t| run.puff_duration.unwrap_or(grid.duration) / t);
            let inflow = match (r.min_damping_ratio, near) {
                (Some(z), true) => {
                    let guess = centre.threshold.map_or(x.orifice_radius, |t| t.radius);
                    let t = threshold(problem, x, sim, s.inflow_criterion, guess, &counter)?;
                    Some(z / (perf.damping_ratio * (t.radius / x.orifice_radius).powi(3)))
                }
                (Some(_), false) => {
                    (run.inflow_ratio() < -s.inflow_criterion).then_some(f64::INFINITY)
                }
                (None, _) => None,
            };
            let ratios = SimulatedRatios { puff, inflow };
            Ok((ratios.worst() <= 1.0 + s.constraint_tolerance)
                .then(|| (run.peak_velocity / centre.run.peak_velocity).ln()))
        })
        .collect::<Result<_>>()?;
    let (mut best_gain, mut best) = (f64::NEG_INFINITY, None);
    for (x, gain) in neighbours.iter().zip(&results) {
        if let Some(g) = gain
            && *g > best_gain
        {
            best_gain = *g;
            best = Some(*x);
        }
    }
    Ok(LocalSearch {
        step,
        neighbours: neighbours.len(),
        feasible: results.iter().filter(|g| g.is_some()).count(),
        best_gain,
        best,
        simulations: counter.get(),
    })
}

/// Every requirement and bound the GP states exactly, in its physical form.
fn meets_exact_requirements(problem: &DesignProblem, x: &DesignVector) -> Result<bool> {
    let perf = problem.evaluate(x)?;
    let point = problem.consistent_point(&perf);
    Ok(problem
        .constraints()
        .iter()
        .filter(|c| c.kind.is_design_requirement() && !SIMULATED.contains(&c.name.as_str()))
        .all(|c| {
            let v = (c.physical)(&perf, &point);
            if c.equality {
                (v - 1.0).abs() <= EXACT_SLACK
            } else {
                v <= 1.0 + EXACT_SLACK
            }
        }))
}
