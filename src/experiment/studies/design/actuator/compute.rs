//! The `actuator` computation: Clarabel's optimum of the file's design problem, the
//! brute-force check on a zooming log-grid, and the coupled simulation of the optimum
//! under its voltage step.

use crate::design::DesignSolution;
use crate::design::brute::{BruteForceResult, BruteForceSettings, brute_force};
use crate::design::problem::Requirements;
use crate::design::verify::{SimulationCheck, SimulationSettings, simulate_cancellable};
use crate::experiment::spec::DesignSpec;
use crate::experiment::studies::design::{design_error, problem, solve};
use crate::experiment::{Context, StudyError};
use serde::Serialize;

/// Most samples kept of the optimum's simulated puff (the figure's trace).
pub const TRACE_POINTS: usize = 800;

/// Every number the actuator design study found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ActuatorResult {
    /// The requirements the optimum meets (SI units).
    pub requirements: Requirements,
    /// Clarabel's optimum.
    pub solution: DesignSolution,
    /// The brute-force check, if the file asks for it.
    pub brute_force: Option<BruteForceResult>,
    /// The coupled simulation of the optimum, if the file asks for it.
    pub simulation: Option<SimulationCheck>,
}

impl ActuatorResult {
    /// The brute force's relative velocity difference and largest relative size
    /// difference from Clarabel's optimum.
    pub fn brute_force_differences(&self, b: &BruteForceResult) -> (f64, f64) {
        let sol = &self.solution;
        let dv = (b.velocity / sol.gp_velocity - 1.0).abs();
        let dx = b
            .design
            .to_array()
            .iter()
            .zip(sol.design.to_array())
            .map(|(a, b)| (a / b - 1.0).abs())
            .fold(0.0, f64::max);
        (dv, dx)
    }
}

/// Runs the actuator design study.
pub fn compute(ctx: &Context<'_>, spec: &DesignSpec) -> Result<ActuatorResult, StudyError> {
    let exp = ctx.experiment;
    let f = &exp.file;
    ctx.progress.set_total(3);
    let p = problem(exp)?;
    let sol = solve(exp, &p)?;
    ctx.progress.advance(1);
    let brute_force = match &spec.brute_force {
        Some(bf) => {
            let settings = BruteForceSettings {
                points_per_axis: bf.points_per_axis,
                levels: bf.levels,
                shrink: bf.shrink,
            };
            Some(brute_force(&p, &settings).map_err(|e| design_error(exp, e))?)
        }
        None => None,
    };
    ctx.progress.advance(1);
    let simulation = match &spec.verification {
        Some(v) => {
            let settings = SimulationSettings {
                duration_response_times: v.duration_response_times,
                steps_per_time_scale: v.steps_per_time_scale.unwrap_or(f.grid.steps_per_period),
                orifice_nodes: f.grid.orifice_nodes,
                trace_points: TRACE_POINTS,
            };
            let stop = || ctx.cancelled();
            Some(simulate_cancellable(&p, &sol, &settings, &stop).map_err(|e| ctx.model_error(e))?)
        }
        None => None,
    };
    ctx.progress.advance(1);
    Ok(ActuatorResult {
        requirements: p.requirements.clone(),
        solution: sol,
        brute_force,
        simulation,
    })
}
