//! The design the coupled model confirms (issue 9): the sequential GP with simulation
//! corrections (`microjet::design::sequential`), the local search that verifies it,
//! the simulated requirements it meets, the errors of requirements only the GP meets,
//! and the array's power budget (`microjet::design::power`).
//!
//! * Flight scale: converges in ≤ 10 iterations; the simulated Ū at the final design is
//!   within 0.5 % of the corrected model's prediction; no inflow and the puff within the
//!   burst-time bound on the simulated curve; no feasible neighbour at ±2 % in any
//!   combination of the sizes faster by more than 0.5 %; the KKT check passes.
//! * A tighter burst-time bound becomes active in simulation (the GP's own estimate
//!   leaves it inactive), and a bound the coupled model cannot meet ends with the
//!   constraint that fails and by how much; so does an iteration limit too small.
//! * The sequential GP's velocity-optimal orifices of the g-scaled devices reproduce
//!   the numerical optimum of Fig. 7 (its c(g) curve) within 1 %.
//! * Power: the capacitance against the parallel-plate closed form ε·πR_p²/t_p; the
//!   simulated supply energy of a step against C_eff·V² (and the stored half).

use microjet::analysis::energy::{VACUUM_PERMITTIVITY, capacitances, disc_capacitance};
use microjet::experiment::studies::design::actuator::{ActuatorResult, compute_result};
use microjet::experiment::{self, Experiment};
use microjet::library::materials::piezoceramic;

use crate::support::{experiment_path, load_experiment, quantity_value, run_study, short_pareto};

/// The flight file with `from` replaced by `to`.
fn flight_variant(from: &str, to: &str) -> Result<Experiment, experiment::ExperimentError> {
    let path = experiment_path("design_flight.toml");
    let text = std::fs::read_to_string(&path).expect("file");
    assert!(text.contains(from), "{from} not in the file");
    experiment::parse(&text.replace(from, to), &path)
}

fn flight() -> ActuatorResult {
    compute_result(&load_experiment("design_flight.toml")).expect("confirmed")
}

#[test]
fn flight_design_is_confirmed_and_verified_optimal_by_the_coupled_model() {
    let r = flight();
    let c = r.confirmation.as_ref().expect("confirmation");
    let d = &c.design;
    let iterations = c.iterations.len() - 1;
    eprintln!(
        "{iterations} iterations, {} runs: U_sim {} (GP optimum {}), predicted {}",
        c.simulations,
        d.run.peak_velocity,
        c.iterations[0].simulated_velocity,
        c.predicted_velocity
    );
    assert!((1..=10).contains(&iterations), "{iterations} iterations");
    let prediction = (c.predicted_velocity / d.run.peak_velocity - 1.0).abs();
    assert!(prediction < 0.005, "prediction off by {prediction}");
    // The corrected design is no slower in simulation than the GP optimum.
    assert!(d.run.peak_velocity >= c.iterations[0].simulated_velocity);
    // No inflow on the simulated curve (criterion ε = 0 of the file) ...
    assert!(d.run.min_velocity_after_peak >= -c.inflow_criterion * d.run.peak_velocity);
    assert!(
        d.run.min_velocity_after_peak >= 0.0,
        "{}",
        d.run.min_velocity_after_peak
    );
    // ... and the puff within the burst-time bound.
    let bound = r.requirements.max_response_time.expect("bound");
    let puff = d.run.puff_duration.expect("the puff ends in the run");
    assert!(puff <= bound, "puff {puff:e} s > {bound:e} s");
    assert!(c.kkt.passed, "{:?}", c.kkt);
    let l = r.local_search.as_ref().expect("local search");
    eprintln!(
        "local search: {} feasible of {}, best gain {}",
        l.feasible, l.neighbours, l.best_gain
    );
    assert_eq!(l.neighbours, 3usize.pow(5) - 1);
    assert!(
        l.feasible > 0,
        "no feasible neighbour: the search shows nothing"
    );
    assert!(
        l.confirms(0.005),
        "a neighbour is faster by {}",
        l.best_gain
    );
}

#[test]
fn a_burst_time_bound_the_gp_leaves_inactive_is_met_on_the_simulated_curve() {
    // 0.075 burst periods = 1.77 µs: the GP optimum's own estimate τ + τ_d meets it
    // nearly, its simulated puff (2.1 µs) does not.
    let exp = flight_variant(
        "max_response_time_burst_periods = 0.25",
        "max_response_time_burst_periods = 0.075",
    )
    .expect("valid");
    let r = compute_result(&exp).expect("confirmed");
    let c = r.confirmation.as_ref().expect("confirmation");
    let bound = r.requirements.max_response_time.expect("bound");
    let first = c.iterations[0].puff_duration;
    assert!(
        first > 1.1 * bound,
        "the GP optimum already meets it: {first:e} s"
    );
    let puff = c.design.puff_duration();
    assert!(
        puff <= bound * (1.0 + 1e-3) && puff > 0.99 * bound,
        "confirmed puff {puff:e} s against {bound:e} s: the simulated bound should be active"
    );
    assert!(c.iterations.len() - 1 <= 10);
    assert!((c.predicted_velocity / c.design.run.peak_velocity - 1.0).abs() < 0.005);
}

#[test]
fn requirements_only_the_gp_meets_end_with_the_failing_constraint() {
    let exp = flight_variant(
        "max_response_time_burst_periods = 0.25",
        "max_response_time_burst_periods = 0.065",
    )
    .expect("valid");
    let message = compute_result(&exp)
        .expect_err("coupled-infeasible")
        .to_string();
    eprintln!("{message}");
    assert!(message.contains("design_flight"), "{message}");
    assert!(
        message.contains("the coupled model cannot meet `"),
        "{message}"
    );
    assert!(
        message.contains("% over its bound in simulation"),
        "{message}"
    );

    let exp = flight_variant("tolerance = 0.005", "tolerance = 0.005\nmax_iterations = 1")
        .expect("valid");
    let message = compute_result(&exp).expect_err("not converged").to_string();
    assert!(
        message.contains("the sequential GP did not converge in 1 iterations"),
        "{message}"
    );
}

/// The `[design.confirmation]` table of the flight file.
const CONFIRMATION: &str = "[design.confirmation]
# The sequential GP: the GP optimum corrected by coupled simulations until the coupled model
# confirms it (design and simulated velocity change by < 0.5 %); then a local search of every
# neighbour at +-2 % in each free size.
tolerance = 0.005
local_search_step = 0.02
";

/// The `[design.verification]` table of the flight file.
const VERIFICATION: &str = "[design.verification]
duration_response_times = 3.0
# The outlet velocity of Eq. 10 may dip below zero for an instant at the step itself; after the
# peak any negative value counts as inflow.
inflow_tolerance = 0.0
";

#[test]
fn bad_confirmation_tables_are_named_in_the_file() {
    let cases = [
        (
            "local_search_step = 0.02",
            "local_search_step = 0.5",
            "design.confirmation.local_search_step",
        ),
        (
            "tolerance = 0.005",
            "tolerance = 0.5",
            "design.confirmation.tolerance",
        ),
        (
            VERIFICATION,
            "",
            "`design.confirmation`: the sequential GP simulates: it needs a [design.verification] table",
        ),
        (
            CONFIRMATION,
            "",
            "[design.power] works on the confirmed design",
        ),
    ];
    for (from, to, field) in cases {
        let e = flight_variant(from, to).expect_err("invalid");
        let message = e.to_string();
        assert!(message.contains(field), "{from} -> {to}: {message}");
    }
    // A ceramic the library does not have, or not the device's PZT: a clear error, no
    // partial result.
    for (name, what) in [("pzt_5x", "pzt_5x"), ("pzt_5h", "not the device's PZT")] {
        let exp = flight_variant(
            "piezoceramic = \"pzt_5a\"",
            &format!("piezoceramic = \"{name}\""),
        )
        .expect("valid");
        let message = compute_result(&exp).expect_err("bad ceramic").to_string();
        assert!(
            message.contains("design.power.piezoceramic") && message.contains(what),
            "{message}"
        );
    }
}

#[test]
fn power_budget_meets_the_parallel_plate_and_step_energy_closed_forms() {
    let r = flight();
    let p = r.power.as_ref().expect("power budget");
    let (_, pzt) = piezoceramic("pzt_5a").expect("library");
    let c = r.confirmation.as_ref().expect("confirmation");
    let exp = load_experiment("design_flight.toml");
    let problem = microjet::experiment::studies::design::problem(&exp).expect("problem");
    let device = problem.device(&c.design.design).expect("device");
    let (rp, tp) = (device.piezo.radius, device.piezo.thickness);
    let free =
        pzt.relative_permittivity_free * VACUUM_PERMITTIVITY * std::f64::consts::PI * rp * rp / tp;
    assert!((p.capacitances.free / free - 1.0).abs() < 1e-12);
    assert!((disc_capacitance(1.0, 2.0, 4.0) - std::f64::consts::PI).abs() < 1e-15);
    let caps = capacitances(&device, pzt.relative_permittivity_free, None, 20).expect("caps");
    assert_eq!(
        caps,
        capacitances(&device, pzt.relative_permittivity_free, None, 20).unwrap()
    );
    assert!(caps.laterally_clamped < caps.effective && caps.effective < caps.free);
    // A held step, run until the plate has settled: the supply gave C_eff·V², half of
    // it stored (the run's cavity has vented: its gas work is a small part).
    let e = p.energy;
    let settled = (e.supply / p.step_energy - 1.0).abs();
    eprintln!(
        "supply {} J, C_eff V^2 {} J ({settled:e})",
        e.supply, p.step_energy
    );
    assert!(settled < 2e-3, "supply / C_eff V^2 - 1 = {settled}");
    assert!((p.stored_energy / p.step_energy - 0.5).abs() < 1e-15);
    assert!(e.jet_kinetic > 0.0 && e.jet_kinetic < e.gas_work && e.gas_work < e.piezo_work);
    assert!(p.fraction > 0.0 && p.fraction < 1e-3, "{}", p.fraction);
    let tau_w = device.air.ambient_density * 10.0 * 10.0;
    assert!((p.wall_shear_stress / tau_w - 1.0).abs() < 1e-12);
    assert!((p.drag_power / (tau_w * 300.0) - 1.0).abs() < 1e-12);
}

#[test]
fn sequential_gp_reproduces_the_numerical_optimum_of_fig7_within_one_percent() {
    // The c(g) curve two ways: fig7's golden-section search of the simulated peak over
    // R_o, and the sequential GP from Clarabel's velocity-optimal orifice (Eq. 27).
    let fig7 = run_study(&load_experiment("fig7_fig8_optimum_scaling.toml"));
    let design = run_study(&load_experiment("design_helmholtz.toml"));
    let tags = [
        ("g1um", "g1p000um"),
        ("g2p5um", "g2p500um"),
        ("g6p25um", "g6p250um"),
        ("g25um", "g25p00um"),
        ("g62p5um", "g62p50um"),
        ("g250um", "g250p0um"),
        ("g625um", "g625p0um"),
    ];
    for (fig7_tag, design_tag) in tags {
        let direct = quantity_value(&fig7, &format!("fig7.correction_factor_{fig7_tag}"));
        let confirmed = quantity_value(
            &design,
            &format!("design.helmholtz.confirmed_correction_factor_{design_tag}"),
        );
        let error = (confirmed / direct - 1.0).abs();
        eprintln!("{fig7_tag}: c = {direct} (Fig. 7), {confirmed} (sequential GP): {error:.2e}");
        assert!(error < 0.01, "{fig7_tag}: c {confirmed} against {direct}");
        let iterations = quantity_value(
            &design,
            &format!("design.helmholtz.confirmed_iterations_{design_tag}"),
        );
        assert!(
            (1.0..=10.0).contains(&iterations),
            "{fig7_tag}: {iterations} iterations"
        );
    }
}

/// The slip design's Knudsen comparison (`compare_max_knudsen = 0.01`): the design it
/// confirms keeps Kn = λ/(2R_o) ≤ 0.01, and relaxing the bound to 0.1 does not lower the
/// confirmed velocity (beyond the sequential GP's tolerance).
#[test]
fn slip_design_splits_its_gain_between_the_bound_and_the_slip() {
    let r = compute_result(&load_experiment("design_flight_slip.toml")).expect("confirmed");
    let k = r.knudsen_comparison.as_ref().expect("comparison");
    let c = r.confirmation.as_ref().expect("confirmation");
    assert_eq!(k.max_knudsen, 0.01);
    let problem = microjet::design::DesignProblem::new(r.requirements.clone()).expect("problem");
    let kn = problem.evaluate(&k.design).expect("evaluate").knudsen;
    assert!(kn <= 0.01 * (1.0 + 1e-6), "Kn = {kn}");
    let relaxed = c.design.run.peak_velocity;
    assert!(
        relaxed >= k.velocity * (1.0 - 0.005),
        "{relaxed} vs {}",
        k.velocity
    );
    // The GP optimum is a plain vertex (as many independent active constraints as
    // unknowns). At the sequential GP's fixed point both corrected velocity estimates equal
    // the simulated velocity by construction, so both are active beside the others: more
    // active constraints than unknowns, duals not unique, and the report says so.
    let gp = r.solution.dual_rank;
    assert!(gp.unique() && gp.active == gp.unknowns, "{gp:?}");
    let fixed = c.solution.dual_rank;
    assert!(
        !fixed.unique() && fixed.active > fixed.unknowns,
        "{fixed:?}"
    );
    for name in ["viscous_velocity", "inviscid_velocity"] {
        assert!(
            c.solution.constraint(name).is_some_and(|k| k.active),
            "{name}"
        );
    }
    let note = microjet::design::report::degenerate_note(&c.solution).expect("a note");
    assert!(
        note.contains(&format!("{} constraints are active", fixed.active)),
        "{note}"
    );
    assert!(microjet::design::report::degenerate_note(&r.solution).is_none());
}

/// The `design` binary's slip option of `design_flight` (a Maxwell-slip wall, σ = 1,
/// under Kn ≤ 0.1 and under the file's 0.01) is what `design_flight_slip.toml` confirms
/// as a file: the same designs and simulated velocities, to the round-off of two
/// identical computations; a file whose orifice already slips has no slip option.
#[test]
fn the_slip_option_of_design_flight_is_the_slip_study() {
    use microjet::experiment::studies::design::actuator::slip_option;
    let option = slip_option(&load_experiment("design_flight.toml"))
        .expect("confirmed")
        .expect("a no-slip design has a slip option");
    let slip = compute_result(&load_experiment("design_flight_slip.toml")).expect("confirmed");
    let c = slip.confirmation.as_ref().expect("confirmation");
    let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-9;
    assert_eq!(option.relaxed.max_knudsen, 0.1);
    assert!(close(option.relaxed.velocity, c.design.run.peak_velocity));
    assert!(close(
        option.relaxed.design.orifice_radius,
        c.design.design.orifice_radius
    ));
    let at_file = option
        .at_file_bound
        .as_ref()
        .expect("the file's Kn bound is 0.01");
    let k = slip.knudsen_comparison.as_ref().expect("comparison");
    assert_eq!(at_file.max_knudsen, 0.01);
    assert!(close(at_file.velocity, k.velocity), "{at_file:?} vs {k:?}");
    // The slip physics alone raises the velocity at the same Kn bound.
    let base = compute_result(&load_experiment("design_flight.toml")).expect("confirmed");
    let u0 = base
        .confirmation
        .as_ref()
        .expect("confirmed")
        .design
        .run
        .peak_velocity;
    assert!(at_file.velocity > u0 * 1.01, "{} vs {u0}", at_file.velocity);
    assert!(
        slip_option(&load_experiment("design_flight_slip.toml"))
            .expect("runs")
            .is_none()
    );
}

/// The Pareto fronts' continuation (`sequential::confirm_from`): started at a confirmed
/// fixed point, the sequential GP stays there (the same sizes to the conic solver's
/// resolution, ~1e-9: its one corrected solve lands there; one iteration, fewer runs); started from the flight design for a neighbouring problem (ζ_min = 1.2
/// instead of 1), it reaches that problem's design from its own GP optimum to within the
/// sequential GP's tolerance, with fewer coupled runs.
#[test]
fn a_warm_start_reaches_the_same_fixed_point_with_fewer_runs() {
    use microjet::design::DesignProblem;
    use microjet::design::sequential::{WarmStart, confirm, confirm_from};
    use microjet::experiment::studies::design::{
        problem, sequential_settings, simulation_settings,
    };
    let exp = load_experiment("design_flight.toml");
    let spec = exp.file.design.as_ref().expect("[design]");
    let sim = simulation_settings(&exp.file, spec).expect("verification");
    let seq = sequential_settings(spec).expect("confirmation");
    let p = problem(&exp).expect("problem");
    let gp = p.solve().expect("optimum");
    let cold = confirm(&p, &gp, &sim, &seq, None).expect("confirmed");
    let warm = WarmStart::from_confirmed(&cold);
    let again = confirm_from(&p, &gp, Some(&warm), &sim, &seq, None).expect("confirmed");
    for (a, b) in again
        .design
        .design
        .to_array()
        .iter()
        .zip(cold.design.design.to_array())
    {
        assert!((a / b - 1.0).abs() < 1e-8, "{a} vs {b}");
    }
    assert_eq!(again.iterations.len() - 1, 1);
    assert!(again.simulations < cold.simulations);
    let mut req = p.requirements.clone();
    req.min_damping_ratio = Some(1.2);
    let q = DesignProblem::with_laws(req, p.laws);
    let gp_q = q.solve().expect("optimum");
    let from_gp = confirm(&q, &gp_q, &sim, &seq, None).expect("confirmed");
    let continued = confirm_from(&q, &gp_q, Some(&warm), &sim, &seq, None).expect("confirmed");
    let (u_gp, u_warm) = (
        from_gp.design.run.peak_velocity,
        continued.design.run.peak_velocity,
    );
    assert!(
        (u_warm / u_gp - 1.0).abs() < seq.tolerance,
        "{u_warm} vs {u_gp}"
    );
    assert!(
        continued.simulations < from_gp.simulations,
        "{} vs {} runs",
        continued.simulations,
        from_gp.simulations
    );
}

/// The Pareto study's nesting rule (`pareto/front.rs`) on a short response-time sweep
/// across the edge of what the coupled model meets (1.18–2.36 µs, 5 bounds): the bounds
/// it meets are confirmed, the loosest it cannot meet is attempted (the sequential GP's
/// "cannot meet" verdict, with its runs), the tighter one is reported not attempted
/// (0 runs) with that looser bound named; every point's runs are in the table.
#[test]
fn a_bound_tighter_than_one_the_coupled_model_cannot_meet_is_not_attempted() {
    let exp = short_pareto((0.05, 0.1, 5), (0.5, 1.0, 2));
    let out = run_study(&exp);
    let q = |id: &str| quantity_value(&out, &format!("design.pareto.{id}"));
    assert_eq!(q("confirmed_points"), 5.0);
    assert_eq!(q("unconfirmed_points"), 2.0);
    assert_eq!(q("not_attempted_points"), 1.0);
    assert!(q("other_coupled_runs") > 0.0);
    assert!(q("confirmed_max_puff_to_bound") <= 1.0 + 1e-3);
    // The response-time table's unconfirmed rows: (bound, reason, runs).
    let rows: Vec<(&str, &str, usize)> = out
        .report
        .lines()
        .filter(|l| l.contains("| unconfirmed: "))
        .map(|l| {
            let cells: Vec<&str> = l.split('|').map(str::trim).collect();
            let runs = cells[cells.len() - 2].parse().expect("a run count");
            (cells[1], cells[3], runs)
        })
        .collect();
    assert_eq!(rows.len(), 2, "{rows:?}");
    let (tight, looser) = (rows[0], rows[1]);
    assert!(
        looser.1.contains("cannot meet `response_time`") && looser.2 > 0,
        "{looser:?}"
    );
    assert_eq!(
        tight.1,
        format!(
            "unconfirmed: not attempted: the looser bound {} µs could not be met (an \
             inference: a tighter bound admits a subset of the designs)",
            looser.0
        )
    );
    assert_eq!(tight.2, 0);
}
