//! The inner loop of the sequential GP: the corrected GP solved in a trust region about
//! the iterate, the acceptance test of its step, the next trust radius from the secant
//! curvature along the last step, and the error when the coupled model cannot meet a
//! requirement the GP meets (the module docs of [`super`] give the method).

use super::{
    Counter, FittedCorrections, MAX_TRUST_RADIUS, SequentialSettings, SimulatedDesign,
    simulate_design,
};
use crate::design::problem::{
    DESIGN_VARIABLES, DesignProblem, DesignSolution, DesignVector, TrustRegion,
};
use crate::design::verify::SimulationSettings;
use crate::design::{DesignError, GpError};

/// A step is accepted when the simulated gain is at least this fraction of the
/// corrected model's prediction.
const ACCEPTANCE: f64 = 0.1;

/// A predicted gain below this (in ln U) means the model sees the iterate as optimal.
const NO_PREDICTED_GAIN: f64 = 1e-6;

/// What the inner trust-region loop ends with.
pub(super) struct Step {
    pub(super) solution: DesignSolution,
    /// The accepted design (None: no step gains, the iterate is stationary).
    pub(super) candidate: Option<SimulatedDesign>,
    pub(super) radius: f64,
    pub(super) rejected: usize,
}

/// Solves the corrected GP in the trust region of radius `rho` about `centre` until a
/// step is accepted (module docs), quartering the radius after each rejection.
#[allow(clippy::too_many_arguments)]
pub(super) fn trust_region_step(
    problem: &DesignProblem,
    centre: &SimulatedDesign,
    fitted: &FittedCorrections,
    rho: f64,
    sim: &SimulationSettings,
    s: &SequentialSettings,
    permittivity: Option<f64>,
    counter: &Counter,
) -> Result<Step, DesignError> {
    let mut rho = rho;
    let mut rejected = 0;
    let guess = centre.threshold.map(|t| t.radius);
    loop {
        let region = TrustRegion {
            centre: centre.design,
            radius: rho,
        };
        let solution = solve_corrected(problem, centre, fitted, Some(region))?;
        let candidate = simulate_design(
            problem,
            &solution.design,
            sim,
            s,
            guess,
            permittivity,
            counter,
        )?;
        if acceptable(problem, centre, &candidate, solution.gp_velocity, s) {
            return Ok(Step {
                solution,
                candidate: Some(candidate),
                radius: rho,
                rejected,
            });
        }
        rejected += 1;
        rho *= 0.25;
        if rho < s.min_trust_radius() {
            if centre.ratios(problem).worst() <= 1.0 + s.constraint_tolerance {
                return Ok(Step {
                    solution,
                    candidate: None,
                    radius: rho,
                    rejected,
                });
            }
            return Err(coupled_infeasible(problem, centre, None));
        }
    }
}

/// The corrected GP; when the trust region makes it infeasible (an infeasible iterate
/// that cannot be repaired within it) it is solved without one.
fn solve_corrected(
    problem: &DesignProblem,
    centre: &SimulatedDesign,
    fitted: &FittedCorrections,
    region: Option<TrustRegion>,
) -> Result<DesignSolution, DesignError> {
    let corrected = DesignProblem::with_laws(problem.requirements.clone(), problem.laws)
        .with_corrections(fitted.corrections(region));
    match corrected.solve() {
        Ok(sol) => Ok(sol),
        Err(DesignError::Program(GpError::Infeasible { conflicts })) => {
            if region.is_some() && conflicts.iter().any(|c| c.name.starts_with("trust_region")) {
                return solve_corrected(problem, centre, fitted, None);
            }
            let names = conflicts
                .iter()
                .map(|c| format!("`{}` ({})", c.name, c.label))
                .collect::<Vec<_>>()
                .join("; ");
            Err(coupled_infeasible(problem, centre, Some(names)))
        }
        Err(e) => Err(e),
    }
}

/// Accept a step (module docs)?
fn acceptable(
    problem: &DesignProblem,
    centre: &SimulatedDesign,
    candidate: &SimulatedDesign,
    predicted: f64,
    s: &SequentialSettings,
) -> bool {
    let limit = 1.0 + s.constraint_tolerance;
    let (worst_c, worst_x) = (
        candidate.ratios(problem).worst(),
        centre.ratios(problem).worst(),
    );
    if worst_x > limit {
        return worst_c < worst_x;
    }
    if worst_c > limit {
        return false;
    }
    let u = centre.run.peak_velocity;
    let predicted_gain = (predicted / u).ln();
    let actual_gain = (candidate.run.peak_velocity / u).ln();
    if predicted_gain < NO_PREDICTED_GAIN {
        return actual_gain > -NO_PREDICTED_GAIN.max(0.01 * s.tolerance);
    }
    actual_gain >= ACCEPTANCE * predicted_gain
}

/// The next trust radius from the secant curvature of ln Ū_sim along the last step
/// (module docs): `old` and `new` are the previous and current iterates with their
/// fitted gradients; `rho` the radius of the step between them.
pub(super) fn next_radius(
    rho: f64,
    old: (&DesignVector, &[f64; DESIGN_VARIABLES]),
    new: (&DesignVector, &[f64; DESIGN_VARIABLES]),
    s: &SequentialSettings,
) -> f64 {
    let step: Vec<f64> = old
        .0
        .to_array()
        .iter()
        .zip(new.0.to_array())
        .map(|(a, b)| (b / a).ln())
        .collect();
    let length = step.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let squared: f64 = step.iter().map(|v| v * v).sum();
    if squared == 0.0 {
        return rho;
    }
    let along =
        |g: &[f64; DESIGN_VARIABLES]| -> f64 { g.iter().zip(&step).map(|(g, s)| g * s).sum() };
    let (d_old, d_new) = (along(old.1), along(new.1));
    let curvature = (d_new - d_old) / squared;
    if d_new < 0.0 && curvature < 0.0 {
        // Overshot: the secant's optimum along the step lies at t* < 1 (t = 1 here).
        let t_opt = -d_old / (curvature * squared);
        return ((1.0 - t_opt).abs() * length).clamp(s.min_trust_radius(), rho);
    }
    if d_new > 0.0 && length >= 0.9 * rho {
        return (2.0 * rho).min(MAX_TRUST_RADIUS);
    }
    rho
}

/// The error of requirements the GP meets and the coupled model does not: the worst
/// simulated requirement at the iterate and by how much it fails.
fn coupled_infeasible(
    problem: &DesignProblem,
    centre: &SimulatedDesign,
    conflicts: Option<String>,
) -> DesignError {
    let r = centre.ratios(problem);
    let (name, ratio, what) = match (r.puff, r.inflow) {
        (Some(p), i) if p >= i.unwrap_or(0.0) => (
            "response_time",
            p,
            format!(
                "the simulated puff lasts {} µs against the {} µs bound",
                crate::format::sig(centre.puff_duration() * 1e6, 4),
                crate::format::sig(
                    problem.requirements.max_response_time.unwrap_or(0.0) * 1e6,
                    4
                )
            ),
        ),
        (_, Some(i)) => (
            "damping_ratio",
            i,
            format!(
                "the simulated damping ratio zeta_sim = {} is below zeta_min = {} (the coupled model draws air in above R_o = {} µm)",
                crate::format::sig(centre.simulated_damping_ratio().unwrap_or(f64::NAN), 4),
                crate::format::sig(
                    problem.requirements.min_damping_ratio.unwrap_or(f64::NAN),
                    4
                ),
                crate::format::sig(centre.threshold.map_or(f64::NAN, |t| t.radius) * 1e6, 4)
            ),
        ),
        _ => (
            "velocity",
            1.0,
            "no step improves the simulated design".into(),
        ),
    };
    DesignError::CoupledInfeasible {
        constraint: name.into(),
        excess: ratio - 1.0,
        detail: match conflicts {
            Some(c) => format!("{what}; the corrected GP has no design that meets it with: {c}"),
            None => format!("{what}; no step within the trust region reduces it"),
        },
    }
}
