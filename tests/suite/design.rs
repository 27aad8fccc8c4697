//! Verification of the design optimiser (`microjet::design`).
//!
//! * The diaphragm laws are exact monomials of the plate solver (deflection, pressure
//!   compliance, mode-1 frequency, critical damping) at sizes other than the reference.
//! * Every GP constraint equals its physical formula (theory.rs, demands.rs, the plate
//!   solver) and its exponents equal finite-difference log-derivatives of that formula.
//! * Clarabel's optimum agrees with a brute-force log-grid search of the same model
//!   within 1 % in velocity and in every size (quasi-steady and exact slow-root models).
//! * The duals are the finite-difference sensitivities of the optimum.
//! * The optimum, simulated with the coupled model under its voltage step, puffs
//!   without inflow and within the response-time bound.
//! * Infeasible requirements are reported with the conflicting constraints by name.
//! * The Helmholtz-orifice study reproduces Eqs. 20, 27 and the ratio of Eq. 33, and
//!   the Pareto fronts are monotone.

use microjet::design::brute::{BruteForceSettings, brute_force};
use microjet::design::plate_law::{PlateLaws, plate_response};
use microjet::design::problem::{ConstraintKind, DESIGN_VARIABLES, DesignVector, RD, S, TD, U};
use microjet::design::verify::{SimulationSettings, simulate};
use microjet::design::{DesignError, DesignProblem, GpError, PuffTimeModel, Requirements};
use microjet::experiment::{self, NoProgress, studies};

use crate::support::{experiment_path, load_experiment, quantity_value, short_pareto};

fn flight_requirements() -> Requirements {
    studies::design::requirements(&load_experiment("design_flight.toml")).expect("requirements")
}

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

#[test]
fn plate_laws_are_exact_monomials_of_the_solver() {
    let req = flight_requirements();
    let nodes = req.diaphragm_nodes;
    let laws = PlateLaws::from_solver(&req.template, nodes).expect("laws");
    for (r, t) in [
        (75e-6, 1.0e-6),
        (20e-6, 3.0e-6),
        (500e-6, 0.7e-6),
        (12.7e-3, 0.1e-3),
    ] {
        let solver = plate_response(&req.template, r, t, nodes).expect("solver");
        let law = laws.predict(r, t);
        for (what, a, b) in [
            (
                "mean deflection",
                solver.mean_deflection_per_field.abs(),
                law.mean_deflection_per_field,
            ),
            (
                "centre deflection",
                solver.centre_deflection_per_field.abs(),
                law.centre_deflection_per_field,
            ),
            (
                "pressure compliance",
                solver.mean_deflection_per_pressure.abs(),
                law.mean_deflection_per_pressure,
            ),
            (
                "mode-1 frequency",
                solver.mode1_frequency_hz,
                law.mode1_frequency_hz,
            ),
            (
                "critical damping",
                solver.critical_damping,
                law.critical_damping,
            ),
        ] {
            assert!(
                rel(a, b) < 1e-9,
                "{what} at R_d = {r:e}, t_d = {t:e}: solver {a:e}, law {b:e}"
            );
        }
    }
}

/// Sample points (R_o, l, H, R_d, t_d, U, s) spread over the design space.
fn sample_points() -> Vec<Vec<f64>> {
    vec![
        vec![4e-6, 9e-6, 3e-6, 60e-6, 1.2e-6, 5.0, 1e-6],
        vec![10e-6, 30e-6, 20e-6, 200e-6, 3e-6, 0.7, 4e-6],
        vec![2.5e-6, 50e-6, 2e-6, 30e-6, 0.6e-6, 20.0, 0.3e-6],
    ]
}

fn check_constraints_against_physics(puff_time: PuffTimeModel) {
    let mut req = flight_requirements();
    req.puff_time = puff_time;
    let template = req.template.clone();
    let nodes = req.diaphragm_nodes;
    let problem = DesignProblem::new(req).expect("problem");
    let n = problem.n();
    // The physical ratio of a constraint at x, with the plate from the solver itself.
    let physical = |c: &microjet::design::problem::DesignConstraint, x: &[f64]| -> f64 {
        let d = DesignVector::from_slice(x);
        let plate = plate_response(&template, x[RD], x[TD], nodes).expect("plate");
        let perf = problem.evaluate_with_plate(&d, &plate).expect("physics");
        (c.physical)(&perf, x)
    };
    let mut checked = 0;
    for point in sample_points() {
        let x = &point[..n];
        for c in problem.constraints() {
            if !c.gp_exact {
                assert_eq!(
                    puff_time,
                    PuffTimeModel::SlowRoot,
                    "`{}` is not exact in the quasi-steady model",
                    c.name
                );
                continue;
            }
            let value = c.gp.eval(x);
            let phys = physical(c, x);
            assert!(
                rel(value, phys) < 1e-8,
                "`{}`: GP {value:e}, physics {phys:e}",
                c.name
            );
            let gradient = c.gp.log_gradient(x);
            let h: f64 = 1e-4;
            for i in 0..n {
                let mut up = x.to_vec();
                let mut down = x.to_vec();
                up[i] *= h.exp();
                down[i] *= (-h).exp();
                let fd = (physical(c, &up).ln() - physical(c, &down).ln()) / (2.0 * h);
                assert!(
                    (fd - gradient[i]).abs() < 1e-6,
                    "`{}`: d ln g / d ln x_{i}: GP {}, finite difference {fd}",
                    c.name,
                    gradient[i]
                );
                // A monomial's log-gradient is its exponent vector.
                if c.gp.terms.len() == 1 {
                    assert_eq!(gradient[i], c.gp.terms[0].exponents[i]);
                }
            }
            checked += 1;
        }
    }
    assert!(checked >= 3 * 20, "only {checked} constraint checks");
}

#[test]
fn gp_constraints_equal_their_physical_formulas_with_exact_exponents() {
    check_constraints_against_physics(PuffTimeModel::QuasiSteady);
    check_constraints_against_physics(PuffTimeModel::SlowRoot);
}

fn assert_agrees_with_brute_force(problem: &DesignProblem, settings: &BruteForceSettings) {
    let sol = problem.solve().expect("solvable");
    let b = brute_force(problem, settings).expect("grid");
    let dv = rel(b.velocity, sol.gp_velocity);
    eprintln!(
        "brute force: {} designs, U = {} vs Clarabel {} (rel. diff {dv:.2e})",
        b.evaluations, b.velocity, sol.gp_velocity
    );
    assert!(
        dv < 0.01,
        "velocity: grid {} vs GP {}",
        b.velocity,
        sol.gp_velocity
    );
    // The GP is optimal: no feasible grid point beats it beyond round-off.
    assert!(b.velocity <= sol.gp_velocity * (1.0 + 1e-6));
    let gp = sol.design.to_array();
    for (i, (a, g)) in b.design.to_array().iter().zip(gp).enumerate() {
        assert!(
            rel(*a, g) < 0.01,
            "{}: grid {a:e} vs GP {g:e}",
            microjet::design::problem::VARIABLE_NAMES[i]
        );
    }
}

fn grid() -> BruteForceSettings {
    let env = |k: &str, d: f64| {
        std::env::var(k)
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(d)
    };
    BruteForceSettings {
        points_per_axis: env("BF_N", 9.0) as usize,
        levels: env("BF_L", 30.0) as usize,
        shrink: env("BF_S", 0.7),
    }
}

#[test]
fn brute_force_agrees_with_clarabel_quasi_steady() {
    let problem = DesignProblem::new(flight_requirements()).expect("problem");
    assert_agrees_with_brute_force(&problem, &grid());
}

#[test]
fn brute_force_agrees_with_clarabel_exact_slow_root_with_an_active_time_limit() {
    let mut req = flight_requirements();
    req.puff_time = PuffTimeModel::SlowRoot;
    // Tight enough for the time limit to bind (the flight bound, 5.9 us, does not).
    req.max_response_time = Some(1.0e-6);
    // Away from zeta = 1, where the slow root has a square-root cusp,
    // tau = zeta^2 (1 + sqrt(1 - 1/zeta^2))/lambda, that no grid can approach closely.
    req.min_damping_ratio = Some(1.3);
    let problem = DesignProblem::new(req).expect("problem");
    let sol = problem.solve().expect("solvable");
    let c = sol.constraint("response_time").expect("time constraint");
    assert!(c.active, "the time limit should bind: ratio {}", c.ratio);
    assert!(
        sol.gp_solves > 2,
        "the refinement took {} GPs",
        sol.gp_solves
    );
    // Each condensed step is conservative, so the optimum meets the exact limit.
    assert!(sol.performance.response_time <= 1.0e-6 * (1.0 + 1e-6));
    assert_agrees_with_brute_force(&problem, &grid());
    // The exact model allows more than the quasi-steady bound on the same limit.
    let mut qs = problem.requirements.clone();
    qs.puff_time = PuffTimeModel::QuasiSteady;
    let qs = DesignProblem::new(qs)
        .expect("problem")
        .solve()
        .expect("solvable");
    assert!(sol.gp_velocity > qs.gp_velocity);
}

#[test]
fn duals_are_finite_difference_sensitivities() {
    let req = flight_requirements();
    let base = DesignProblem::new(req.clone()).expect("problem");
    let sol = base.solve().expect("solvable");
    let delta = 1e-4;
    let mut checked = 0;
    for c in sol.active() {
        let relaxed = DesignProblem::with_laws(req.clone(), base.laws)
            .with_relaxation(&c.name, delta)
            .solve()
            .expect("relaxed");
        let fd = (relaxed.gp_velocity / sol.gp_velocity).ln() / delta;
        assert!(
            (fd - c.sensitivity).abs() < 1e-3,
            "`{}`: dual {} vs finite difference {fd}",
            c.name,
            c.sensitivity
        );
        checked += 1;
    }
    assert!(checked >= 3, "only {checked} active constraints");
}

/// The simulated check of the flight optimum: three response times at 200 steps per
/// time scale, the paper's 20 orifice points, no step budget.
fn puff_settings() -> SimulationSettings {
    SimulationSettings {
        duration_response_times: 3.0,
        steps_per_time_scale: 200,
        orifice_nodes: 20,
        trace_points: 100,
        inflow_periods: 4.0,
        max_steps_per_run: None,
    }
}

#[test]
fn simulated_optimum_puffs_without_inflow_within_the_bound() {
    let problem = DesignProblem::new(flight_requirements()).expect("problem");
    let sol = problem.solve().expect("solvable");
    let settings = puff_settings();
    let s = simulate(&problem, &sol, &settings).expect("simulation");
    let bound = problem.requirements.max_response_time.expect("bound");
    eprintln!(
        "simulated peak {} m/s at {} us, GP estimate {} m/s, ratio {}; min after peak {} m/s; \
         duration {:?} us (bound {} us)",
        s.run.peak_velocity,
        s.run.peak_time * 1e6,
        s.gp_estimate,
        s.peak_ratio,
        s.run.min_velocity_after_peak,
        s.run.puff_duration.map(|t| t * 1e6),
        bound * 1e6
    );
    assert!(
        s.run.min_velocity_after_peak >= 0.0,
        "inflow after the peak: {} m/s",
        s.run.min_velocity_after_peak
    );
    let duration = s
        .run
        .puff_duration
        .expect("the puff ends within the simulation");
    assert!(duration <= bound, "puff {duration:e} s > bound {bound:e} s");
    // The estimate assumes an instantaneous deflection: an upper bound of the peak.
    assert!(
        s.peak_ratio > 0.2 && s.peak_ratio <= 1.0,
        "simulated / estimate = {}",
        s.peak_ratio
    );
}

/// A run over the step budget is refused before it starts, naming its steps and the
/// budget; at the budget exactly it runs.
#[test]
fn a_run_over_the_step_budget_is_refused() {
    let problem = DesignProblem::new(flight_requirements()).expect("problem");
    let sol = problem.solve().expect("solvable");
    let mut settings = puff_settings();
    let steps = simulate(&problem, &sol, &settings)
        .expect("simulation")
        .run
        .steps;
    settings.max_steps_per_run = Some(steps);
    assert_eq!(
        simulate(&problem, &sol, &settings)
            .expect("at the budget")
            .run
            .steps,
        steps
    );
    settings.max_steps_per_run = Some(steps - 1);
    match simulate(&problem, &sol, &settings) {
        Err(e @ microjet::error::ModelError::StepBudget { .. }) => {
            let text = e.to_string();
            assert!(text.contains(&format!("{steps} time steps")), "{text}");
            assert!(text.contains(&format!("budget of {}", steps - 1)), "{text}");
        }
        other => panic!("expected a step-budget error, got {other:?}"),
    }
}

fn conflict_names(e: &DesignError) -> Vec<String> {
    match e {
        DesignError::Program(GpError::Infeasible { conflicts }) => {
            conflicts.iter().map(|c| c.name.clone()).collect()
        }
        other => panic!("expected infeasible requirements, got {other}"),
    }
}

#[test]
fn infeasible_requirements_name_the_conflicting_constraints() {
    // 2R_o <= 5 um against the continuum limit Kn <= 0.01 (2R_o >= 6.5 um).
    let mut req = flight_requirements();
    req.max_orifice_diameter = Some(5e-6);
    let e = DesignProblem::new(req)
        .expect("problem")
        .solve()
        .expect_err("infeasible");
    let message = e.to_string();
    eprintln!("{message}");
    let mut names = conflict_names(&e);
    names.sort();
    assert_eq!(names, ["knudsen", "orifice_diameter"], "{message}");
    assert!(message.contains("Knudsen") && message.contains("orifice diameter"));

    // A response time no diaphragm of the allowed sizes can meet: a posynomial conflict.
    let mut req = flight_requirements();
    req.max_response_time = Some(0.1e-6);
    let e = DesignProblem::new(req)
        .expect("problem")
        .solve()
        .expect_err("infeasible");
    eprintln!("{e}");
    let names = conflict_names(&e);
    assert!(
        names.iter().any(|n| n.starts_with("response_time")),
        "{names:?}"
    );
    assert!(names.len() <= 6, "not narrowed: {names:?}");
}

#[test]
fn bad_requirement_values_are_named_in_the_file() {
    let path = experiment_path("design_flight.toml");
    let text = std::fs::read_to_string(&path).expect("file");
    let bad = text
        .replace("max_area_ratio = 0.1", "max_area_ratio = 1.5")
        .replace(
            "orifice_radius_um = [2.0, 100.0]",
            "orifice_radius_um = [100.0, 2.0]",
        );
    let e = experiment::parse(&bad, &path).expect_err("invalid");
    let message = e.to_string();
    assert!(
        message.contains("design.requirements.max_area_ratio"),
        "{message}"
    );
    assert!(
        message.contains("design.bounds.orifice_radius_um"),
        "{message}"
    );
}

#[test]
fn helmholtz_orifice_study_reproduces_eqs_20_27_and_33() {
    let exp = load_experiment("design_helmholtz.toml");
    let out = experiment::run(&exp, &NoProgress).expect("study");
    let q = |id: &str| {
        out.quantities
            .iter()
            .find(|q| q.id == id)
            .unwrap_or_else(|| panic!("no {id}"))
            .value
    };
    assert!(out.warnings.is_empty(), "{:?}", out.warnings);
    assert!(
        (q("design.helmholtz.optimum_to_helmholtz_ratio") - (64.0f64 / 12.0).powf(1.0 / 6.0)).abs()
            < 1e-6
    );
    let r = q("design.helmholtz.velocity_optimum_to_helmholtz_ratio");
    assert!((r - 1.5).abs() < 0.05, "Eq. 33 ratio {r}");
    // Fig. 6: the Helmholtz threshold of the g = 625 um device is 430 um.
    let r625 = q("design.helmholtz.helmholtz_radius_g625p0um_um");
    assert!((r625 - 430.0).abs() < 0.01 * 430.0, "{r625} um");
}

#[test]
fn pareto_fronts_are_monotone() {
    let mut exp = load_experiment("design_pareto.toml");
    if let Some(d) = exp.file.design.as_mut() {
        // The GP fronts only (confirmation: the next test).
        d.confirmation = None;
        if let Some(p) = d.pareto.as_mut() {
            p.response_time_burst_periods.points = 12;
            p.min_damping_ratio.points = 12;
        }
    }
    let out = experiment::run(&exp, &NoProgress).expect("study");
    let fig = &out.figures[0];
    let front = |panel: usize| -> Vec<[f64; 2]> {
        fig.panels[panel].series[0]
            .points
            .iter()
            .copied()
            .filter(|p| p[1].is_finite())
            .collect()
    };
    let time_front = front(0);
    let zeta_front = front(1);
    assert!(time_front.len() >= 8 && zeta_front.len() >= 8);
    for w in time_front.windows(2) {
        assert!(
            w[1][1] >= w[0][1] * (1.0 - 1e-7),
            "a longer time allowance lowered U: {w:?}"
        );
    }
    for w in zeta_front.windows(2) {
        assert!(
            w[1][1] <= w[0][1] * (1.0 + 1e-7),
            "a looser Helmholtz margin lowered U: {w:?}"
        );
    }
}

/// The confirmed fronts: every confirmed point holds in simulation (no inflow, the puff
/// within its bound, the simulated Helmholtz margin), and at zeta_min = 1 with the flight
/// bound (the flight problem itself) the confirmed design is design_flight's.
#[test]
fn pareto_points_are_confirmed_in_simulation() {
    let exp = short_pareto((0.25, 1.0, 2), (0.5, 1.0, 2));
    let out = experiment::run(&exp, &NoProgress).expect("study");
    let q = |id: &str| quantity_value(&out, &format!("design.pareto.{id}"));
    assert_eq!(q("confirmed_points"), 4.0);
    assert_eq!(q("unconfirmed_points"), 0.0);
    assert!(q("confirmed_min_inflow_ratio") >= 0.0);
    assert!(q("confirmed_max_puff_to_bound") <= 1.0 + 1e-3);
    assert!(q("confirmed_max_zeta_min_to_zeta_sim") <= 1.0 + 1e-3);
    let flight =
        experiment::run(&load_experiment("design_flight.toml"), &NoProgress).expect("flight");
    let u_flight = quantity_value(&flight, "design.flight.confirmed.simulated_peak_m_s");
    // Panel b's confirmed series (after the GP front): its point at zeta_min = 1.
    let confirmed = &out.figures[0].panels[1].series[1].points;
    let at_one = confirmed
        .iter()
        .find(|p| p[0] == 1.0)
        .expect("zeta_min = 1 confirmed");
    assert!(
        rel(at_one[1], u_flight) < 1e-9,
        "{} vs {u_flight}",
        at_one[1]
    );
    // At the flight bound (0.25 burst periods) of front a, the same design.
    let a = &out.figures[0].panels[0].series[1].points;
    assert!(rel(a[0][1], u_flight) < 1e-9, "{} vs {u_flight}", a[0][1]);
}

#[test]
fn gp_design_vector_round_trips_and_model_constraints_hold_at_the_optimum() {
    let problem = DesignProblem::new(flight_requirements()).expect("problem");
    let sol = problem.solve().expect("solvable");
    let arr = sol.design.to_array();
    assert_eq!(DesignVector::from_slice(&arr), sol.design);
    assert_eq!(arr.len(), DESIGN_VARIABLES);
    // U is the estimate at the optimum (one of the two model constraints is tight).
    assert!(rel(sol.gp_velocity, sol.performance.velocity) < 1e-6);
    assert!(
        sol.constraints
            .iter()
            .filter(|c| c.kind == ConstraintKind::Model)
            .any(|c| c.active)
    );
    let _ = (U, S);
}

/// A stop request ends the brute force inside its grid (every few thousand points), not
/// after it: asked to stop from the first point, no level completes.
#[test]
fn a_stop_request_ends_the_brute_force_inside_its_grid() {
    use microjet::design::DesignError;
    use microjet::design::brute::brute_force_cancellable;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let problem = DesignProblem::new(flight_requirements()).expect("problem");
    let asked = AtomicUsize::new(0);
    let stop = || {
        asked.fetch_add(1, Ordering::Relaxed);
        true
    };
    let e = brute_force_cancellable(&problem, &grid(), &stop).expect_err("stopped");
    assert_eq!(e, DesignError::Cancelled);
    assert!(asked.load(Ordering::Relaxed) >= 1);
    let never = brute_force_cancellable(&problem, &grid(), &|| false).expect("runs");
    assert_eq!(never, brute_force(&problem, &grid()).expect("runs"));
}
