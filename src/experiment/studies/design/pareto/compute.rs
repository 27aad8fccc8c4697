//! The Pareto computation: the flight problem solved once as given and again along two
//! sweeps, of the response-time bound and of ζ_min (infeasible points kept with their
//! reason); with `[design.confirmation]` every feasible point is confirmed by the
//! coupled model (the sequential GP, continued along each front from the previous
//! confirmed point), points it cannot meet kept with their reason, and bounds tighter than
//! one it cannot meet not attempted (the nesting rule of `front.rs`).

use super::front::{Sweep, front};
use crate::design::DesignSolution;
use crate::design::problem::{DesignProblem, Requirements};
use crate::experiment::spec::DesignSpec;
use crate::experiment::studies::common::sig;
use crate::experiment::studies::design::{
    SOLVER_RESOLUTION, design_error, requirements, sequential_settings, simulation_settings, solve,
};
use crate::experiment::{Context, StudyError};
use serde::Serialize;

/// Every number the Pareto study found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParetoResult {
    /// The flight design (the file's requirements).
    pub base: DesignSolution,
    /// Its response-time bound (s) and ζ_min.
    pub base_response_time: Option<f64>,
    /// See `base_response_time`.
    pub base_min_damping_ratio: Option<f64>,
    /// The burst period the response-time bounds are counted in, s.
    pub burst_period: f64,
    /// The response-time bounds of the first sweep, burst periods.
    pub times: Vec<f64>,
    /// The optimum at each (None: infeasible, with Clarabel's reason).
    pub time_front: Vec<FrontPoint>,
    /// The ζ_min of the second sweep.
    pub zetas: Vec<f64>,
    /// The optimum at each.
    pub zeta_front: Vec<FrontPoint>,
}

/// One point of a front: the optimum, or why there is none.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrontPoint {
    /// The optimum, when the requirements are feasible.
    pub solution: Option<DesignSolution>,
    /// Clarabel's infeasibility certificate, in words, when they are not.
    pub infeasible: Option<String>,
    /// The design the coupled model confirms from the optimum (`[design.confirmation]`).
    pub confirmed: Option<ConfirmedPoint>,
    /// Why the sequential GP found none (requirements only the GP meets, or no
    /// convergence), when it failed.
    pub unconfirmed: Option<String>,
    /// Every coupled run spent on the point, confirmed or not (a failed warm start's, the
    /// cold fallback's, a discarded cold start of the bisection); 0 for a point not
    /// attempted (inferred from a looser bound, see `front.rs`), None without confirmation.
    pub runs: Option<usize>,
}

/// A front point confirmed by the sequential GP, with what its simulated curve shows
/// (as for `design_flight`: the peak, no inflow, the puff against its bound).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConfirmedPoint {
    /// The confirmed sizes.
    pub design: crate::design::problem::DesignVector,
    /// Their simulated peak velocity, m/s.
    pub velocity: f64,
    /// The smallest simulated Ū after the peak / the peak (no inflow: ≥ −ε).
    pub inflow_ratio: f64,
    /// The simulated puff duration (step to Ū_peak/e), s.
    pub puff_duration: f64,
    /// Simulated puff duration / response-time bound (≤ 1 + slack: met).
    pub puff_ratio: Option<f64>,
    /// ζ_min / ζ_sim (≤ 1 + slack: no inflow at ζ_min's margin).
    pub damping_ratio: Option<f64>,
    /// Iterations of the sequential GP.
    pub iterations: usize,
    /// Coupled simulations of the sequential GP that confirmed it (a failed warm start's
    /// runs before the fallback are not counted).
    pub simulations: usize,
    /// Whether it started from the previous point's confirmed design (else from its own
    /// GP optimum).
    pub warm_started: bool,
}

impl ParetoResult {
    /// The base design's dual of constraint `name` (0 when inactive or absent).
    pub fn dual(&self, name: &str) -> f64 {
        self.base.constraint(name).map_or(0.0, |c| c.sensitivity)
    }

    /// The front's log-slope d ln U / d ln x at `at`: the chord of the feasible
    /// points around it (0 below the solver's resolution).
    pub fn slope(xs: &[f64], front: &[FrontPoint], at: f64) -> f64 {
        let pts: Vec<(f64, f64)> = xs
            .iter()
            .zip(front)
            .filter_map(|(x, p)| p.solution.as_ref().map(|s| (x.ln(), s.gp_velocity.ln())))
            .collect();
        let i = pts
            .windows(2)
            .position(|w| w[0].0 <= at.ln() && at.ln() <= w[1].0);
        let chord = i.map_or(f64::NAN, |i| {
            (pts[i + 1].1 - pts[i].1) / (pts[i + 1].0 - pts[i].0)
        });
        // Two solves agree to ~1e-9 in ln U: a smaller chord slope is a flat front.
        if chord.abs() < SOLVER_RESOLUTION {
            0.0
        } else {
            chord
        }
    }

    /// The slope of the response-time front at the flight design's bound (`k_base`
    /// burst periods).
    pub fn time_slope(&self, k_base: f64) -> f64 {
        Self::slope(&self.times, &self.time_front, k_base)
    }

    /// The slope of the ζ_min front at the flight design's ζ_min.
    pub fn zeta_slope(&self) -> f64 {
        Self::slope(
            &self.zetas,
            &self.zeta_front,
            self.base_min_damping_ratio.unwrap_or(f64::NAN),
        )
    }

    /// The feasible (ζ_min, velocity) points of the ζ_min front.
    pub fn feasible_zetas(&self) -> Vec<(f64, f64)> {
        self.zetas
            .iter()
            .zip(&self.zeta_front)
            .filter_map(|(z, p)| p.solution.as_ref().map(|s| (*z, s.gp_velocity)))
            .collect()
    }

    /// Every front point of both sweeps, the response-time front first.
    pub fn points(&self) -> impl Iterator<Item = &FrontPoint> {
        self.time_front.iter().chain(&self.zeta_front)
    }

    /// Every confirmed point of both fronts with its GP optimum.
    pub fn confirmed(&self) -> impl Iterator<Item = (&DesignSolution, &ConfirmedPoint)> {
        self.points()
            .filter_map(|p| p.solution.as_ref().zip(p.confirmed.as_ref()))
    }

    /// The velocity the flight design's Helmholtz limit costs against the most
    /// oscillating design swept (a fraction).
    pub fn helmholtz_cost(&self) -> f64 {
        self.feasible_zetas()
            .first()
            .map_or(f64::NAN, |first| 1.0 - self.base.gp_velocity / first.1)
    }
}

/// Runs the Pareto study.
pub fn compute(ctx: &Context<'_>, spec: &DesignSpec) -> Result<ParetoResult, StudyError> {
    let exp = ctx.experiment;
    let sweeps = spec
        .pareto
        .as_ref()
        .ok_or_else(|| ctx.analysis_error("missing [design.pareto] table"))?;
    let base = requirements(exp)?;
    let burst_period = match (
        base.max_response_time,
        spec.requirements.max_response_time_burst_periods,
    ) {
        (Some(t), Some(k)) => t / k,
        _ => {
            return Err(ctx.analysis_error(
                "the Pareto front needs max_response_time_burst_periods (and [design.flight])",
            ));
        }
    };
    let base_problem = DesignProblem::new(base.clone()).map_err(|e| design_error(exp, e))?;
    let base_sol = solve(exp, &base_problem)?;
    let laws = base_problem.laws;
    let times = sweeps.response_time_burst_periods.values();
    let zetas = sweeps.min_damping_ratio.values();
    ctx.progress.set_total((times.len() + zetas.len()) as u64);
    let sim = simulation_settings(&exp.file, spec);
    let seq = sequential_settings(spec);
    let confirmation = sim.as_ref().zip(seq.as_ref());
    let with = |edit: &dyn Fn(&mut Requirements, f64), values: &[f64]| -> Vec<Requirements> {
        values
            .iter()
            .map(|&v| {
                let mut r = base.clone();
                edit(&mut r, v);
                r
            })
            .collect()
    };
    let time_reqs = with(&|r, k| r.max_response_time = Some(k * burst_period), &times);
    let zeta_reqs = with(&|r, z| r.min_damping_ratio = Some(z), &zetas);
    // Ranges increase (checked): the response-time sweep starts at its tightest bound,
    // the zeta_min sweep at its loosest.
    let time_bound = |i: usize| format!("{} µs", sig(times[i] * burst_period * 1e6, 3));
    let zeta_bound = |i: usize| format!("zeta_min = {}", sig(zetas[i], 3));
    let time_sweep = Sweep {
        tighter_first: true,
        bound: &time_bound,
    };
    let zeta_sweep = Sweep {
        tighter_first: false,
        bound: &zeta_bound,
    };
    let (time_front, zeta_front) = rayon::join(
        || front(ctx, &time_reqs, laws, confirmation, &time_sweep),
        || front(ctx, &zeta_reqs, laws, confirmation, &zeta_sweep),
    );
    let (time_front, zeta_front) = (time_front?, zeta_front?);
    Ok(ParetoResult {
        base: base_sol,
        base_response_time: base.max_response_time,
        base_min_damping_ratio: base.min_damping_ratio,
        burst_period,
        times,
        time_front,
        zetas,
        zeta_front,
    })
}
