//! The local monomials of the sequential GP, fitted at an iterate from a stencil of
//! coupled simulations.
//!
//! For every free size x_i the design is simulated at x·e^{±h} in that size (puff-only
//! runs on the iterate's own time grid, so that the stencil differs from the centre
//! only by the size, not by Δt or the duration). Each ratio r = simulated / GP estimate
//! is then the monomial r(x) = r(x⁰)·Π (x_i/x⁰_i)^{a_i} with a_i the central difference
//! of ln r in ln x_i: exact in value at x⁰ and, to O(h²), in gradient. Ratios:
//! * Ū_sim/Ū_26 and Ū_sim/Ū_24, one per velocity estimate, so that each corrected
//!   estimate matches the simulated peak in value and gradient wherever the GP's
//!   min(Eq. 26, Eq. 24) switches branch (a single ratio of the min would be blind to
//!   the simulated optimum at the kink);
//! * t_puff/(τ + τ_d), the simulated puff duration over the GP's response time;
//! * ζ_sim/ζ = (R_th/R_20)³ (see [`super::inflow`]), whose exponents need the threshold
//!   at every stencil point: they are computed only when the requirement is within
//!   reach of a step (`near_active`), otherwise the ratio is held constant, which
//!   changes nothing at a point where the constraint is inactive.

use super::inflow::threshold;
use super::{Counter, SequentialSettings, SimulatedDesign};
use crate::design::problem::{
    Corrections, DESIGN_VARIABLES, DesignProblem, DesignVector, LocalMonomial, RO, TrustRegion,
};
use crate::design::verify::{Extent, PuffRun, RunOptions, SimulationSettings, run_design};
use crate::error::Result;
use crate::theory;
use rayon::prelude::*;

/// The corrections fitted at one iterate.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FittedCorrections {
    /// Ū_sim/Ū_26: the viscous estimate (Eq. 26 with Eq. 29) corrected.
    pub viscous: LocalMonomial,
    /// Ū_sim/Ū_24, with the inviscid cap.
    pub inviscid: Option<LocalMonomial>,
    /// t_puff/(τ + τ_d), with a response-time bound.
    pub puff: Option<LocalMonomial>,
    /// ζ_sim/ζ = (R_th/R_20)³, with a damping-ratio requirement.
    pub inflow: Option<LocalMonomial>,
    /// ∂ ln Ū_sim/∂ ln x_i (0 for fixed sizes).
    pub velocity_gradient: [f64; DESIGN_VARIABLES],
    /// Simulations the fit took.
    pub simulations: usize,
}

impl FittedCorrections {
    /// The factors on the GP's constraints (corrected form m·g ≤ 1), and the trust
    /// region.
    pub fn corrections(&self, trust_region: Option<TrustRegion>) -> Corrections {
        let mut factors = vec![("viscous_velocity".to_string(), self.viscous.inverse())];
        if let Some(m) = &self.inviscid {
            factors.push(("inviscid_velocity".into(), m.inverse()));
        }
        if let Some(m) = &self.puff {
            factors.push(("response_time".into(), *m));
            factors.push(("response_time_envelope".into(), *m));
        }
        if let Some(m) = &self.inflow {
            factors.push(("damping_ratio".into(), m.inverse()));
        }
        Corrections {
            factors,
            trust_region,
        }
    }
}

/// What a stencil point gives: the puff and the GP's estimates there.
struct StencilPoint {
    run: PuffRun,
    viscous: f64,
    inviscid: f64,
    response_time: f64,
}

/// The free sizes (not fixed).
pub(super) fn free_sizes(problem: &DesignProblem) -> Vec<usize> {
    (0..DESIGN_VARIABLES)
        .filter(|&i| problem.requirements.fixed[i].is_none())
        .collect()
}

/// `x` with size `i` scaled by e^{step}.
pub(super) fn moved(x: &DesignVector, i: usize, step: f64) -> DesignVector {
    let mut a = x.to_array();
    a[i] *= step.exp();
    DesignVector::from_slice(&a)
}

/// Eq. 20's threshold radius for the cavity and orifice length of `x`, m.
pub(super) fn eq20_radius(problem: &DesignProblem, x: &DesignVector) -> Result<f64> {
    let air = problem.requirements.template.air;
    let volume = theory::cylindrical_cavity_volume(x.diaphragm_radius, x.cavity_height)?;
    theory::helmholtz_threshold_radius(&air, x.orifice_length, volume)
}

/// The local monomials at `centre` (module docs); `near_active` asks for the
/// inflow ratio's exponents.
// A little over 80 lines: the stencil, its runs in parallel and the least-squares
// fit of every corrected quantity in one place.
pub(super) fn fit(
    problem: &DesignProblem,
    centre: &SimulatedDesign,
    sim: &SimulationSettings,
    s: &SequentialSettings,
    near_active: bool,
    counter: &Counter,
) -> Result<FittedCorrections> {
    let runs0 = counter.get();
    let x0 = centre.design;
    let h = s.stencil_step;
    let free = free_sizes(problem);
    let jobs: Vec<(usize, f64)> = free.iter().flat_map(|&i| [(i, h), (i, -h)]).collect();
    let options = RunOptions {
        extent: Extent::PuffOnly,
        trace_points: 0,
        permittivity: None,
    };
    let points: Vec<StencilPoint> = jobs
        .par_iter()
        .map(|&(i, step)| {
            let x = moved(&x0, i, step);
            let perf = problem.evaluate(&x)?;
            counter.add(1);
            Ok(StencilPoint {
                run: run_design(problem, &x, &centre.grid, sim, &options)?,
                viscous: perf.viscous_velocity,
                inviscid: perf.inviscid_velocity,
                response_time: perf.response_time,
            })
        })
        .collect::<Result<_>>()?;
    let perf0 = &centre.performance;
    let u0 = centre.run.peak_velocity;
    let t0 = centre.puff_duration();
    // Central differences of ln f in every free ln x_i.
    let slope = |f: &dyn Fn(&StencilPoint) -> f64| -> [f64; DESIGN_VARIABLES] {
        let mut a = [0.0; DESIGN_VARIABLES];
        for (k, &i) in free.iter().enumerate() {
            let (up, down) = (&points[2 * k], &points[2 * k + 1]);
            a[i] = (f(up).ln() - f(down).ln()) / (2.0 * h);
        }
        a
    };
    let gradient = slope(&|p| p.run.peak_velocity);
    let viscous = LocalMonomial {
        ratio: u0 / perf0.viscous_velocity,
        centre: x0,
        exponents: slope(&|p| p.run.peak_velocity / p.viscous),
    };
    let inviscid = problem.requirements.inviscid_cap.then(|| LocalMonomial {
        ratio: u0 / perf0.inviscid_velocity,
        centre: x0,
        exponents: slope(&|p| p.run.peak_velocity / p.inviscid),
    });
    let window = centre.grid.duration;
    let puff = problem
        .requirements
        .max_response_time
        .map(|_| LocalMonomial {
            ratio: t0 / perf0.response_time,
            centre: x0,
            exponents: slope(&|p| p.run.puff_duration.unwrap_or(window) / p.response_time),
        });
    let inflow = match (&centre.threshold, problem.requirements.min_damping_ratio) {
        (Some(t), Some(_)) => Some(inflow_monomial(
            problem,
            &x0,
            t.radius,
            sim,
            s,
            near_active,
            counter,
        )?),
        _ => None,
    };
    Ok(FittedCorrections {
        viscous,
        inviscid,
        puff,
        inflow,
        velocity_gradient: gradient,
        simulations: counter.get() - runs0,
    })
}

/// (R_th/R_20)³ about `x0`, its exponents from the thresholds at the stencil points of
/// every free size but R_o (the threshold does not depend on R_o) when `near_active`.
fn inflow_monomial(
    problem: &DesignProblem,
    x0: &DesignVector,
    radius: f64,
    sim: &SimulationSettings,
    s: &SequentialSettings,
    near_active: bool,
    counter: &Counter,
) -> Result<LocalMonomial> {
    let ratio = (radius / eq20_radius(problem, x0)?).powi(3);
    if !near_active {
        return Ok(LocalMonomial::constant(ratio, *x0));
    }
    let h = s.stencil_step;
    let free: Vec<usize> = free_sizes(problem)
        .into_iter()
        .filter(|&i| i != RO)
        .collect();
    let jobs: Vec<(usize, f64)> = free.iter().flat_map(|&i| [(i, h), (i, -h)]).collect();
    let logs: Vec<f64> = jobs
        .par_iter()
        .map(|&(i, step)| {
            let x = moved(x0, i, step);
            // The GP's scaling of the threshold is the best guess of where it moved.
            let guess = radius * eq20_radius(problem, &x)? / eq20_radius(problem, x0)?;
            let t = threshold(problem, &x, sim, s.inflow_criterion, guess, counter)?;
            Ok(3.0 * (t.radius / eq20_radius(problem, &x)?).ln())
        })
        .collect::<Result<_>>()?;
    let mut exponents = [0.0; DESIGN_VARIABLES];
    for (k, &i) in free.iter().enumerate() {
        exponents[i] = (logs[2 * k] - logs[2 * k + 1]) / (2.0 * h);
    }
    Ok(LocalMonomial {
        ratio,
        centre: *x0,
        exponents,
    })
}
