//! The `actuator` computation: Clarabel's optimum of the file's design problem, the
//! brute-force check on a zooming log-grid, the coupled simulation of the optimum under
//! its voltage step, the sequential GP that confirms the design in simulation, the
//! local search around it, and the array's power budget.

use crate::design::DesignSolution;
use crate::design::brute::{BruteForceResult, BruteForceSettings, brute_force_cancellable};
use crate::design::power::{PowerBudget, power_budget};
use crate::design::problem::{DesignProblem, Requirements};
use crate::design::sequential::Confirmation;
use crate::design::sequential::local::{LocalSearch, local_search};
use crate::design::verify::{SimulationCheck, simulate_cancellable};
use crate::experiment::spec::DesignSpec;
use crate::experiment::studies::design::{
    confirm, design_error, flight_demands, problem, sequential_settings, simulation_settings, solve,
};
use crate::experiment::{Context, StudyError};
use crate::library::materials::{PiezoProperties, piezoceramic};
use serde::Serialize;

/// Most samples kept of the optimum's simulated puff (the figure's trace).
pub const TRACE_POINTS: usize = 800;

/// Every number the actuator design study found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ActuatorResult {
    /// The requirements the optimum meets (SI units).
    pub requirements: Requirements,
    /// Clarabel's optimum: iteration 0 of the sequential GP.
    pub solution: DesignSolution,
    /// The brute-force check, if the file asks for it.
    pub brute_force: Option<BruteForceResult>,
    /// The coupled simulation of the GP optimum, if the file asks for it.
    pub simulation: Option<SimulationCheck>,
    /// The design the coupled model confirms (the sequential GP), if asked.
    pub confirmation: Option<Confirmation>,
    /// The local search around the confirmed design, if asked.
    pub local_search: Option<LocalSearch>,
    /// The array's power budget, if asked.
    pub power: Option<PowerBudget>,
    /// The design confirmed with `compare_max_knudsen` as the Knudsen bound, if asked.
    pub knudsen_comparison: Option<KnudsenComparison>,
}

/// The confirmed design of the same model under another Knudsen bound.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KnudsenComparison {
    /// The Knudsen bound it was confirmed with.
    pub max_knudsen: f64,
    /// Its sizes.
    pub design: crate::design::problem::DesignVector,
    /// Its simulated peak velocity, m/s.
    pub velocity: f64,
    /// Iterations of its sequential GP.
    pub iterations: usize,
}

impl KnudsenComparison {
    /// The design `c` confirmed under the Knudsen bound `max_knudsen`.
    pub fn of(max_knudsen: f64, c: &Confirmation) -> KnudsenComparison {
        KnudsenComparison {
            max_knudsen,
            design: c.design.design,
            velocity: c.design.run.peak_velocity,
            iterations: c.iterations.len() - 1,
        }
    }
}

/// The file's problem confirmed again with the Knudsen bound `kn` (`compare_max_knudsen`).
fn knudsen_comparison(
    ctx: &Context<'_>,
    spec: &DesignSpec,
    p: &DesignProblem,
    kn: f64,
) -> Result<Option<KnudsenComparison>, StudyError> {
    let exp = ctx.experiment;
    let mut req = p.requirements.clone();
    req.max_knudsen = Some(kn);
    let q = DesignProblem::with_laws(req, p.laws);
    let gp = solve(exp, &q)?;
    Ok(confirm(exp, spec, &q, &gp, None)?.map(|c| KnudsenComparison::of(kn, &c)))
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

/// The piezoceramic of `[design.power]`, checked against the device's PZT.
fn power_ceramic(
    ctx: &Context<'_>,
    spec: &DesignSpec,
    p: &DesignProblem,
) -> Result<Option<(String, PiezoProperties)>, StudyError> {
    let Some(power) = &spec.power else {
        return Ok(None);
    };
    let (material, piezo) = piezoceramic(&power.piezoceramic)
        .map_err(|e| ctx.analysis_error(format!("design.power.piezoceramic: {e}")))?;
    let device = &p.requirements.template.piezo;
    if material != device.material || piezo.d31 != device.d31 {
        return Err(ctx.analysis_error(format!(
            "design.power.piezoceramic: `{}` is not the device's PZT (E = {} GPa, d31 = {} pm/V against the device's {} GPa, {} pm/V)",
            power.piezoceramic,
            material.youngs_modulus * 1e-9,
            piezo.d31 * 1e12,
            device.material.youngs_modulus * 1e-9,
            device.d31 * 1e12
        )));
    }
    Ok(Some((power.piezoceramic.clone(), piezo)))
}

/// The brute-force cross-check of the GP optimum, when the file asks for one.
fn brute_force(
    ctx: &Context<'_>,
    spec: &DesignSpec,
    p: &DesignProblem,
) -> Result<Option<BruteForceResult>, StudyError> {
    let Some(bf) = &spec.brute_force else {
        return Ok(None);
    };
    let settings = BruteForceSettings {
        points_per_axis: bf.points_per_axis,
        levels: bf.levels,
        shrink: bf.shrink,
    };
    let stop = || ctx.cancelled();
    match brute_force_cancellable(p, &settings, &stop) {
        Ok(b) => Ok(Some(b)),
        Err(crate::design::DesignError::Cancelled) => {
            Err(StudyError::Cancelled(ctx.experiment.file.id.clone()))
        }
        Err(e) => Err(design_error(ctx.experiment, e)),
    }
}

/// The array's power budget of the confirmed design, when the file names a ceramic.
fn power(
    ctx: &Context<'_>,
    spec: &DesignSpec,
    p: &DesignProblem,
    confirmation: Option<&Confirmation>,
    ceramic: Option<&(String, PiezoProperties)>,
) -> Result<Option<PowerBudget>, StudyError> {
    let (Some(c), Some((name, piezo))) = (confirmation, ceramic) else {
        return Ok(None);
    };
    let (flight, demands) = flight_demands(spec)
        .map_err(|e| ctx.model_error(e))?
        .ok_or_else(|| ctx.analysis_error("the power budget needs [design.flight]"))?;
    let device = p.device(&c.design.design).map_err(|e| ctx.model_error(e))?;
    power_budget(
        &device,
        (name, piezo),
        p.requirements.diaphragm_nodes,
        &c.design.run,
        &demands,
        &flight,
    )
    .map(Some)
    .map_err(|e| ctx.model_error(e))
}

/// Runs the actuator design study.
pub fn compute(ctx: &Context<'_>, spec: &DesignSpec) -> Result<ActuatorResult, StudyError> {
    let exp = ctx.experiment;
    let f = &exp.file;
    ctx.progress.set_total(5);
    let p = problem(exp)?;
    let sol = solve(exp, &p)?;
    ctx.progress.advance(1);
    let brute_force = brute_force(ctx, spec, &p)?;
    ctx.progress.advance(1);
    let sim = simulation_settings(f, spec);
    let stop = || ctx.cancelled();
    let simulation = match &sim {
        Some(settings) => {
            Some(simulate_cancellable(&p, &sol, settings, &stop).map_err(|e| ctx.model_error(e))?)
        }
        None => None,
    };
    ctx.progress.advance(1);
    ctx.check_cancelled()?;
    let ceramic = power_ceramic(ctx, spec, &p)?;
    // The runs' energies: each design's own C_p from the ceramic's permittivity.
    let permittivity = ceramic
        .as_ref()
        .map(|(_, piezo)| piezo.relative_permittivity_free);
    let confirmation = confirm(exp, spec, &p, &sol, permittivity)?;
    ctx.progress.advance(1);
    let local_search = match (
        &confirmation,
        &sim,
        sequential_settings(spec),
        spec.confirmation.as_ref().and_then(|c| c.local_search_step),
    ) {
        (Some(c), Some(sim), Some(seq), Some(step)) => {
            Some(local_search(&p, c, sim, &seq, step).map_err(|e| ctx.model_error(e))?)
        }
        _ => None,
    };
    let power = power(ctx, spec, &p, confirmation.as_ref(), ceramic.as_ref())?;
    let knudsen_comparison = match spec
        .confirmation
        .as_ref()
        .and_then(|c| c.compare_max_knudsen)
    {
        Some(kn) => knudsen_comparison(ctx, spec, &p, kn)?,
        None => None,
    };
    ctx.progress.advance(1);
    Ok(ActuatorResult {
        requirements: p.requirements.clone(),
        solution: sol,
        brute_force,
        simulation,
        confirmation,
        local_search,
        power,
        knudsen_comparison,
    })
}
