//! The work of the `actuator` design study: the conic solves (one, or up to
//! `max_refinements` with the slow-root puff time), the brute force's grid
//! (`points_per_axis`⁵ designs per level, the feasible ones held in memory), and the
//! coupled simulation of the optimum and, with `[design.confirmation]`, the sequential
//! GP's and local search's runs at most, whose time step and duration are those of
//! `design::verify::simulate` at the optimum — found by solving the problem here (a
//! few milliseconds; no simulation runs), its trace held in memory.

use super::super::estimate::{design_solves, solved};
use super::compute::TRACE_POINTS;
use crate::design::PuffTimeModel;
use crate::design::verify::shortest_time_scale;
use crate::experiment::estimate::{
    DESIGN_EVALUATION_S, Estimate, MAX_DURATION_IN_TIME_SCALES, SAMPLE_BYTES, number, step_seconds,
};
use crate::experiment::spec::{DesignSpec, ExperimentFile};
use crate::model::actuator::Environment;
use crate::model::device::Device;

/// Bytes of one feasible grid point of the brute force (velocity and five ln x).
const GRID_POINT_BYTES: f64 = 48.0;

/// The `actuator` estimate.
pub fn estimate(file: &ExperimentFile, _device: &Device, spec: &DesignSpec) -> Estimate {
    let mut e = Estimate::default();
    let solves = match spec.puff_time {
        PuffTimeModel::QuasiSteady => 1.0,
        PuffTimeModel::SlowRoot => spec.max_refinements as f64,
    };
    design_solves(&mut e, solves);
    if let Some(bf) = &spec.brute_force {
        e.driver("design.brute_force.points_per_axis");
        e.driver("design.brute_force.levels");
        let grid = (bf.points_per_axis as f64).powi(5);
        e.work(
            "brute-force design evaluations",
            grid * bf.levels as f64,
            DESIGN_EVALUATION_S,
        );
        e.record("feasible grid points at most", grid, GRID_POINT_BYTES);
    }
    if let Some(v) = &spec.verification {
        let field = "design.verification.duration_response_times";
        if v.duration_response_times > MAX_DURATION_IN_TIME_SCALES {
            e.problem(
                field,
                format!(
                    "is {}; at most {} response times (the rest is the settled state)",
                    number(v.duration_response_times),
                    number(MAX_DURATION_IN_TIME_SCALES)
                ),
            );
        }
        e.driver(field);
        e.driver("design.verification.steps_per_time_scale");
        let run = verification(&mut e, file, v);
        if let (Some(c), Some((steps, step_s, free))) = (&spec.confirmation, run) {
            confirmation(&mut e, c, steps, step_s, free);
        }
    }
    e.set_progress(3.0);
    e
}

/// The simulation of the optimum: its steps (as `verify::simulate`: Δt the shortest of
/// the plate period, the orifice oscillator's period, τ_d and the puff time over the
/// steps per time scale; the duration a multiple of the response time, at least 1.1 ×
/// the bound and `inflow_periods` Helmholtz periods) and its trace (at most
/// [`TRACE_POINTS`] samples). Returns the run's steps, the cost of one of its steps and the number of free sizes,
/// for the confirmation's count.
fn verification(
    e: &mut Estimate,
    file: &ExperimentFile,
    v: &crate::experiment::spec::DesignVerificationSpec,
) -> Option<(f64, f64, usize)> {
    let (duration, steps) = (v.duration_response_times, v.steps_per_time_scale);
    let (problem, solution) = solved(file)?;
    let device = problem.device(&solution.design).ok()?;
    let perf = &solution.performance;
    let (shortest, helmholtz_period) = shortest_time_scale(&device, perf).ok()?;
    let per_scale = steps.unwrap_or(file.grid.steps_per_period).max(1) as f64;
    let dt = shortest / per_scale;
    let bound = problem.requirements.max_response_time.unwrap_or(0.0);
    let t_end = (duration * perf.response_time)
        .max(1.1 * bound)
        .max(v.inflow_periods * helmholtz_period);
    let steps = (t_end / dt).round().max(0.0);
    let r = &problem.requirements;
    let step_s = step_seconds(
        Environment::Coupled,
        r.diaphragm_nodes,
        file.grid.orifice_nodes,
    );
    e.runs("coupled run of the optimum", 1.0, steps, step_s);
    e.record(
        "trace samples of the optimum's run",
        steps.min(TRACE_POINTS as f64),
        SAMPLE_BYTES,
    );
    let free = problem
        .requirements
        .fixed
        .iter()
        .filter(|f| f.is_none())
        .count();
    Some((steps, step_s, free))
}

/// Runs of the sequential GP at most (`design::sequential`): per iteration the centre
/// and a ±h stencil of every free size, and, near an active damping bound, a simulated
/// threshold search at each of them (at most `inflow::MAX_RUNS`: the guess, 8 bracketing
/// and 40 refining runs); then the
/// local search's 3ⁿ − 1 neighbours. Each is counted at the optimum's full run, an upper
/// bound (stencil runs stop once the puff is measured).
fn confirmation(
    e: &mut Estimate,
    spec: &crate::experiment::spec::DesignConfirmationSpec,
    steps: f64,
    step_s: f64,
    free: usize,
) {
    const THRESHOLD_RUNS: f64 = crate::design::sequential::inflow::MAX_RUNS as f64;
    let points = (2 * free + 1) as f64;
    let iterations = spec.max_iterations as f64;
    e.driver("design.confirmation.max_iterations");
    e.runs(
        "sequential-GP runs at most (stencils and threshold searches)",
        iterations * points * (1.0 + THRESHOLD_RUNS),
        steps,
        step_s,
    );
    if spec.local_search_step.is_some() {
        e.runs(
            "local-search neighbours",
            3f64.powi(free as i32) - 1.0,
            steps,
            step_s,
        );
    }
}
