//! The sequential GP with simulation corrections: the design that is optimal under the
//! coupled model, not under the GP's linear estimates.
//!
//! # The iteration
//! From the GP optimum x⁰ (iteration 0), every iteration k:
//! 1. simulates x^k with the coupled model (a full run: peak Ū, puff duration, inflow)
//!    and, with a damping-ratio requirement, finds its simulated Helmholtz threshold
//!    ([`inflow`]);
//! 2. fits every ratio "simulated / GP estimate" as a local monomial about x^k from a
//!    stencil of coupled runs, in parallel ([`fit`]): the velocity (one ratio per
//!    estimate, Eq. 26 and Eq. 24), the puff duration (against the GP's τ + τ_d) and the
//!    simulated damping ratio (against ζ);
//! 3. folds them into the GP — U ≤ m_26·Ū_26, U ≤ m_24·Ū_24, m_T·(τ + τ_d) ≤ T,
//!    ζ_min ≤ m_ζ·ζ, each still a posynomial constraint — adds a trust region
//!    |ln(x/x^k)| ≤ ρ, and re-solves with Clarabel (`trust.rs`);
//! 4. simulates the new design and accepts it when the simulated velocity rose by at
//!    least a tenth of what the corrected model predicted and every simulated
//!    requirement holds (to `constraint_tolerance`); otherwise ρ is quartered and the
//!    GP solved again. From an infeasible x^k (the GP optimum may fail in simulation) a
//!    step is accepted when it lowers the worst simulated violation.
//!
//! It stops when an accepted step changes the design and the simulated velocity by less
//! than `tolerance` (relative) and the corrected model's prediction at the new design is
//! within `tolerance` of its simulation.
//!
//! **Why the fixed point is optimal.** Each fitted monomial equals its ratio at x^k in
//! value and (to O(h²), h the stencil step) in gradient, so each corrected constraint
//! equals the simulated one to first order there. At a fixed point x* (the new design
//! is x^k) the corrected GP's KKT conditions at x* are therefore those of the problem
//! with the simulated constraints: x* is a KKT point of the simulated problem, provided
//! the trust region is not what holds the step (its duals zero). That is checked: the
//! largest trust-region dual of the last solve must be below `kkt_tolerance` (% velocity
//! per % of step), i.e. the model sees no direction in which a longer step would gain.
//!
//! **The trust region** is a globalisation, not part of the model: with the velocity
//! log-linear in the sizes, a direction in which the simulated optimum is interior (no
//! requirement active) would otherwise run to a bound. After each accepted step the
//! curvature of ln Ū_sim along the step, from the change of the fitted gradients (a
//! secant), sizes the next radius: when the step overshot the simulated optimum along
//! its direction, ρ becomes the secant estimate of the distance back; when it was held
//! by ρ and could have gone further, ρ doubles (up to `MAX_TRUST_RADIUS`).

pub mod fit;
pub mod inflow;
pub mod local;
mod trust;

pub use fit::FittedCorrections;
pub use inflow::Threshold;

use crate::design::DesignError;
use crate::design::problem::{
    ConstraintKind, DESIGN_VARIABLES, DesignProblem, DesignSolution, DesignVector, Performance,
};
use crate::design::verify::{
    Extent, PuffRun, RunOptions, SimulationSettings, TimeGrid, run_design,
};
use std::sync::atomic::{AtomicUsize, Ordering};
use trust::{next_radius, trust_region_step};

/// Largest trust radius, in ln x (a factor e^0.5 = 1.65 per step).
pub const MAX_TRUST_RADIUS: f64 = 0.5;

/// Settings of the sequential GP.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SequentialSettings {
    /// Most iterations (GP solves with accepted steps).
    pub max_iterations: usize,
    /// Relative change of the design and of the simulated velocity that ends it.
    pub tolerance: f64,
    /// Step h of the central differences, in ln x.
    pub stencil_step: f64,
    /// Initial trust radius ρ, in ln x.
    pub trust_radius: f64,
    /// Relative slack allowed on the simulated requirements (puff time, no inflow).
    pub constraint_tolerance: f64,
    /// No inflow: min Ū after the peak ≥ −ε·Ū_peak.
    pub inflow_criterion: f64,
    /// Largest trust-region dual at the fixed point (% velocity per % step).
    pub kkt_tolerance: f64,
}

impl SequentialSettings {
    /// The smallest trust radius tried before the iterate is declared stationary.
    pub fn min_trust_radius(&self) -> f64 {
        0.25 * self.tolerance
    }

    fn validate(&self) -> Result<(), DesignError> {
        let bad = |what: &str| Err(DesignError::Refinement(format!("sequential GP: {what}")));
        if self.max_iterations == 0 {
            return bad("max_iterations must be at least 1");
        }
        for (name, v) in [
            ("tolerance", self.tolerance),
            ("stencil_step", self.stencil_step),
            ("trust_radius", self.trust_radius),
            ("kkt_tolerance", self.kkt_tolerance),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(&format!("{name} = {v} must be positive"));
            }
        }
        if !(self.constraint_tolerance >= 0.0 && self.inflow_criterion >= 0.0) {
            return bad("constraint_tolerance and inflow_criterion must be >= 0");
        }
        Ok(())
    }
}

/// Counts coupled simulations across threads.
#[derive(Debug, Default)]
pub struct Counter(AtomicUsize);

impl Counter {
    /// Adds `n` runs.
    pub fn add(&self, n: usize) {
        self.0.fetch_add(n, Ordering::Relaxed);
    }

    /// Runs so far.
    pub fn get(&self) -> usize {
        self.0.load(Ordering::Relaxed)
    }
}

/// A design with its coupled simulation.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SimulatedDesign {
    /// The sizes.
    pub design: DesignVector,
    /// The GP's physical evaluation.
    pub performance: Performance,
    /// Its time grid.
    pub grid: TimeGrid,
    /// The full run.
    pub run: PuffRun,
    /// The simulated Helmholtz threshold (with a damping-ratio requirement).
    pub threshold: Option<Threshold>,
}

/// Simulated value / bound of the requirements the GP only estimates (≤ 1: met).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct SimulatedRatios {
    /// Simulated puff duration / response-time bound.
    pub puff: Option<f64>,
    /// ζ_min / ζ_sim.
    pub inflow: Option<f64>,
}

impl SimulatedRatios {
    /// The largest ratio (0 without any).
    pub fn worst(&self) -> f64 {
        self.puff.into_iter().chain(self.inflow).fold(0.0, f64::max)
    }
}

impl SimulatedDesign {
    /// The simulated puff duration, or the run's length when Ū never fell to Ū_peak/e.
    pub fn puff_duration(&self) -> f64 {
        self.run.puff_duration.unwrap_or(self.grid.duration)
    }

    /// ζ_sim = ζ·(R_th/R_o)³ ([`inflow`]).
    pub fn simulated_damping_ratio(&self) -> Option<f64> {
        self.threshold.map(|t| {
            self.performance.damping_ratio * (t.radius / self.design.orifice_radius).powi(3)
        })
    }

    /// The simulated requirements of `problem` at this design.
    pub fn ratios(&self, problem: &DesignProblem) -> SimulatedRatios {
        let r = &problem.requirements;
        SimulatedRatios {
            puff: r.max_response_time.map(|t| self.puff_duration() / t),
            inflow: r
                .min_damping_ratio
                .zip(self.simulated_damping_ratio())
                .map(|(z, zs)| z / zs),
        }
    }
}

/// One iteration: an iterate, its simulation and the corrections fitted there.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Iteration {
    /// 0 for the GP optimum.
    pub index: usize,
    /// The sizes.
    pub design: DesignVector,
    /// The GP's own estimate min(Eq. 26, Eq. 24) there, m/s.
    pub gp_velocity: f64,
    /// What the GP that chose it predicted (iteration 0: the GP; later: corrected), m/s.
    pub predicted_velocity: f64,
    /// Simulated peak Ū, m/s.
    pub simulated_velocity: f64,
    /// Simulated puff duration, s.
    pub puff_duration: f64,
    /// min Ū after the peak / Ū_peak.
    pub inflow_ratio: f64,
    /// The simulated Helmholtz threshold radius, m.
    pub threshold_radius: Option<f64>,
    /// ζ_sim.
    pub simulated_damping_ratio: Option<f64>,
    /// The simulated requirements.
    pub ratios: SimulatedRatios,
    /// The corrections fitted here (None for the last iterate).
    pub corrections: Option<FittedCorrections>,
    /// The trust radius of the accepted step from here.
    pub trust_radius: Option<f64>,
    /// Steps from here rejected before one was accepted.
    pub rejected_steps: usize,
}

impl Iteration {
    fn new(index: usize, d: &SimulatedDesign, predicted: f64, problem: &DesignProblem) -> Self {
        Iteration {
            index,
            design: d.design,
            gp_velocity: d.performance.velocity,
            predicted_velocity: predicted,
            simulated_velocity: d.run.peak_velocity,
            puff_duration: d.puff_duration(),
            inflow_ratio: d.run.inflow_ratio(),
            threshold_radius: d.threshold.map(|t| t.radius),
            simulated_damping_ratio: d.simulated_damping_ratio(),
            ratios: d.ratios(problem),
            corrections: None,
            trust_radius: None,
            rejected_steps: 0,
        }
    }
}

/// The check that the fixed point is a KKT point of the simulated problem.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct KktCheck {
    /// Largest trust-region dual of the last corrected GP (% velocity per % step).
    pub trust_region_dual: f64,
    /// The bound it must stay below.
    pub tolerance: f64,
    /// trust_region_dual ≤ tolerance.
    pub passed: bool,
}

/// The confirmed design.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Confirmation {
    /// Every iterate, the GP optimum first.
    pub iterations: Vec<Iteration>,
    /// The confirmed design, simulated (full run with its trace).
    pub design: SimulatedDesign,
    /// The last corrected GP: active constraints and duals at the fixed point.
    pub solution: DesignSolution,
    /// The corrected model's prediction at the confirmed design, m/s.
    pub predicted_velocity: f64,
    /// Relative change of the design and of the simulated velocity in the last step.
    pub last_change: (f64, f64),
    /// The KKT check.
    pub kkt: KktCheck,
    /// Coupled simulations run.
    pub simulations: usize,
    /// The no-inflow criterion ε it was confirmed with (min Ū after the peak ≥ −ε·Ū_peak).
    pub inflow_criterion: f64,
}

impl Confirmation {
    /// The simulated requirements at the confirmed design.
    pub fn ratios(&self, problem: &DesignProblem) -> SimulatedRatios {
        self.design.ratios(problem)
    }
}

/// Simulates design `x`: a full run and, with a damping-ratio requirement, its
/// threshold from `guess` (m; default the design's own R_o).
pub fn simulate_design(
    problem: &DesignProblem,
    x: &DesignVector,
    sim: &SimulationSettings,
    s: &SequentialSettings,
    guess: Option<f64>,
    permittivity: Option<f64>,
    counter: &Counter,
) -> crate::error::Result<SimulatedDesign> {
    let performance = problem.evaluate(x)?;
    let grid = sim.grid(problem, x)?;
    let options = RunOptions {
        extent: Extent::Full,
        trace_points: sim.trace_points,
        permittivity,
    };
    counter.add(1);
    let run = run_design(problem, x, &grid, sim, &options)?;
    let threshold = match problem.requirements.min_damping_ratio {
        Some(_) => Some(inflow::threshold(
            problem,
            x,
            sim,
            s.inflow_criterion,
            guess.unwrap_or(x.orifice_radius),
            counter,
        )?),
        None => None,
    };
    Ok(SimulatedDesign {
        design: *x,
        performance,
        grid,
        run,
        threshold,
    })
}

/// Where a sequential GP starts instead of its GP optimum: a design confirmed for a
/// neighbouring problem (a Pareto front's previous point), and that design's simulated
/// Helmholtz threshold as the first guess of the threshold search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WarmStart {
    /// The starting sizes (within the problem's bounds).
    pub design: DesignVector,
    /// Its simulated threshold radius, m, when it has one.
    pub threshold_radius: Option<f64>,
}

impl WarmStart {
    /// The warm start from a confirmed design.
    pub fn from_confirmed(c: &Confirmation) -> WarmStart {
        WarmStart {
            design: c.design.design,
            threshold_radius: c.design.threshold.map(|t| t.radius),
        }
    }
}

/// Runs the sequential GP from the GP optimum `gp` of `problem` (module docs).
/// `permittivity` is the PZT's free relative permittivity ε₃₃ᵀ/ε₀, for the energies of the runs.
pub fn confirm(
    problem: &DesignProblem,
    gp: &DesignSolution,
    sim: &SimulationSettings,
    s: &SequentialSettings,
    permittivity: Option<f64>,
) -> Result<Confirmation, DesignError> {
    confirm_from(problem, gp, None, sim, s, permittivity)
}

/// [`confirm`], started from `start` when given (iteration 0 is then that design, its
/// prediction the uncorrected GP's velocity there). The fixed point it reaches is a KKT
/// point of the simulated problem as from the GP optimum; where the simulated problem
/// has several, a warm start finds the one near `start`.
pub fn confirm_from(
    problem: &DesignProblem,
    gp: &DesignSolution,
    start: Option<&WarmStart>,
    sim: &SimulationSettings,
    s: &SequentialSettings,
    permittivity: Option<f64>,
) -> Result<Confirmation, DesignError> {
    let counter = Counter::default();
    confirm_counted(problem, gp, start, sim, s, permittivity, &counter)
}

/// [`confirm_from`], its coupled runs added to `counter` whatever the outcome (so that a
/// caller can tell what a design the coupled model cannot meet cost). With a fresh
/// counter, [`Confirmation::simulations`] is that count.
// A little over 80 lines: the iteration loop of the module docs (solve, simulate,
// fit, accept or shrink, test convergence) kept in one place.
pub fn confirm_counted(
    problem: &DesignProblem,
    gp: &DesignSolution,
    start: Option<&WarmStart>,
    sim: &SimulationSettings,
    s: &SequentialSettings,
    permittivity: Option<f64>,
    counter: &Counter,
) -> Result<Confirmation, DesignError> {
    s.validate()?;
    let mut centre = first_iterate(problem, gp, start, sim, s, permittivity, counter)?;
    let mut iterations = vec![first_iteration(problem, gp, start, &centre)];
    let mut rho = s.trust_radius;
    let mut previous: Option<(DesignVector, [f64; DESIGN_VARIABLES], f64)> = None;
    for k in 1..=s.max_iterations {
        let near = centre
            .ratios(problem)
            .inflow
            .is_some_and(|r| r.ln() > -6.0 * rho - 2.0 * s.stencil_step);
        let fitted = fit::fit(problem, &centre, sim, s, near, counter)?;
        if let Some((x_prev, g_prev, rho_prev)) = previous {
            rho = next_radius(
                rho_prev,
                (&x_prev, &g_prev),
                (&centre.design, &fitted.velocity_gradient),
                s,
            );
        }
        let step = trust_region_step(
            problem,
            &centre,
            &fitted,
            rho,
            sim,
            s,
            permittivity,
            counter,
        )?;
        let last = iterations.last_mut().expect("iteration 0");
        last.corrections = Some(fitted.clone());
        last.trust_radius = Some(step.radius);
        last.rejected_steps = step.rejected;
        let Some(candidate) = step.candidate else {
            // No step gains anything: the iterate itself is the fixed point.
            let predicted = centre.run.peak_velocity;
            return Ok(finish(
                iterations,
                centre,
                step.solution,
                predicted,
                (0.0, 0.0),
                s,
                counter,
            ));
        };
        let change = relative_change(&centre, &candidate);
        let predicted = step.solution.gp_velocity;
        iterations.push(Iteration::new(k, &candidate, predicted, problem));
        previous = Some((centre.design, fitted.velocity_gradient, step.radius));
        let prediction_error = (predicted / candidate.run.peak_velocity).ln().abs();
        let feasible = candidate.ratios(problem).worst() <= 1.0 + s.constraint_tolerance;
        centre = candidate;
        if change.0 < s.tolerance
            && change.1 < s.tolerance
            && prediction_error < s.tolerance
            && feasible
        {
            return Ok(finish(
                iterations,
                centre,
                step.solution,
                predicted,
                change,
                s,
                counter,
            ));
        }
        rho = step.radius;
    }
    let last = &iterations[iterations.len() - 1];
    let before = &iterations[iterations.len().saturating_sub(2)];
    Err(DesignError::NotConverged {
        iterations: s.max_iterations,
        design_change: design_change(&before.design, &last.design),
        velocity_change: (last.simulated_velocity / before.simulated_velocity)
            .ln()
            .abs(),
    })
}

/// Iteration 0's record: a warm start's prediction is the uncorrected GP's velocity there.
fn first_iteration(
    problem: &DesignProblem,
    gp: &DesignSolution,
    start: Option<&WarmStart>,
    centre: &SimulatedDesign,
) -> Iteration {
    let predicted = match start {
        Some(_) => centre.performance.velocity,
        None => gp.gp_velocity,
    };
    Iteration::new(0, centre, predicted, problem)
}

/// Iteration 0 simulated: the GP optimum, or the warm start with its threshold guess.
fn first_iterate(
    problem: &DesignProblem,
    gp: &DesignSolution,
    start: Option<&WarmStart>,
    sim: &SimulationSettings,
    s: &SequentialSettings,
    permittivity: Option<f64>,
    counter: &Counter,
) -> crate::error::Result<SimulatedDesign> {
    let (x0, guess) = start.map_or((gp.design, None), |w| (w.design, w.threshold_radius));
    simulate_design(problem, &x0, sim, s, guess, permittivity, counter)
}

fn finish(
    iterations: Vec<Iteration>,
    design: SimulatedDesign,
    solution: DesignSolution,
    predicted_velocity: f64,
    last_change: (f64, f64),
    s: &SequentialSettings,
    counter: &Counter,
) -> Confirmation {
    let dual = solution
        .constraints
        .iter()
        .filter(|c| c.kind == ConstraintKind::TrustRegion)
        .map(|c| c.sensitivity.abs())
        .fold(0.0, f64::max);
    Confirmation {
        iterations,
        design,
        solution,
        predicted_velocity,
        last_change,
        kkt: KktCheck {
            trust_region_dual: dual,
            tolerance: s.kkt_tolerance,
            passed: dual <= s.kkt_tolerance,
        },
        simulations: counter.get(),
        inflow_criterion: s.inflow_criterion,
    }
}

/// Largest |ln(x'/x)| over the sizes.
pub fn design_change(a: &DesignVector, b: &DesignVector) -> f64 {
    a.to_array()
        .iter()
        .zip(b.to_array())
        .map(|(x, y)| (y / x).ln().abs())
        .fold(0.0, f64::max)
}

fn relative_change(a: &SimulatedDesign, b: &SimulatedDesign) -> (f64, f64) {
    (
        design_change(&a.design, &b.design),
        (b.run.peak_velocity / a.run.peak_velocity).ln().abs(),
    )
}
