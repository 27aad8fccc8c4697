//! The `actuator` report: the optimum and its constraints, the puff-time model, the
//! brute-force check and the simulated check; and the warnings of the simulation.

use super::ActuatorResult;
use crate::design::report;
use crate::design::verify::SimulationCheck;
use crate::experiment::spec::{DesignBruteForceSpec, DesignSpec, ExperimentFile};
use crate::experiment::studies::common::sig;
use std::fmt::Write;

/// The Markdown section.
pub fn report(_: &ExperimentFile, spec: &DesignSpec, r: &ActuatorResult) -> String {
    let mut md = optimum(r);
    if let (Some(bf), Some(b)) = (&spec.brute_force, &r.brute_force) {
        brute_force(&mut md, bf, r, b);
    }
    if let (Some(v), Some(s)) = (&spec.verification, &r.simulation) {
        let inflow = s.run.min_velocity_after_peak < -v.inflow_tolerance * s.run.peak_velocity;
        simulated_check(&mut md, r, s, inflow);
    }
    super::confirmation::report(&mut md, spec, r);
    super::knudsen::report(&mut md, r);
    md
}

/// The optimum, its constraints and sensitivities, and the puff-time model.
fn optimum(r: &ActuatorResult) -> String {
    let sol = &r.solution;
    let perf = sol.performance;
    let mut md = String::new();
    let _ = writeln!(
        md,
        "Clarabel's optimum ({} GP solve(s), puff time model `{:?}`, back pressure {}, inviscid cap {}). \
         Drive: a voltage step at {} V/um across the PZT; damping {} x critical of mode 1.\n",
        sol.gp_solves,
        sol.puff_time_model,
        r.requirements.back_pressure,
        r.requirements.inviscid_cap,
        sig(r.requirements.drive_field * 1e-6, 3),
        sig(r.requirements.damping_factor, 3)
    );
    md.push_str(&report::design_markdown(sol));
    if r.requirements.back_pressure {
        let _ = writeln!(
            md,
            "\nThe cavity's back pressure on the diaphragm (cavity stiffness / plate stiffness kappa = {}) lowers the \
             pressure jump, and the estimate, by 1/(1 + kappa) = {} against Eq. 29 with the free deflection; the GP \
             keeps it exactly (a posynomial). The drive field enters linearly: the estimate scales with it, and so do \
             both deflection limits.",
            sig(perf.back_pressure_ratio, 3),
            sig(1.0 / (1.0 + perf.back_pressure_ratio), 3)
        );
    }
    md.push_str("\n**Constraints** (value / bound = 1 on the bound; sensitivity = dual: % more velocity per % relaxation of the bound; lower bounds relax downwards)\n\n");
    md.push_str(&report::constraints_markdown(sol));
    md.push('\n');
    for s in report::sensitivity_sentences(sol) {
        let _ = writeln!(md, "- {s}");
    }
    {
        let slow = perf.puff_time_slow_root;
        let _ = writeln!(
            md,
            "\nPuff time at the optimum: quasi-steady 8 nu l V/(pi R_o^4 kT) = {} µs, exact slow root of Eq. 17 = {} µs \
             (ratio {}; zeta = {}). The quasi-steady form is the one a single GP can use exactly; it over-states the \
             slow root by {} % here (tau/tau_qs = 1/(2 zeta^2 (1 - sqrt(1 - 1/zeta^2))), 1/2 at zeta = 1), so with \
             `puff_time = \"quasi_steady\"` the time limit is conservative by that much. {}",
            sig(perf.puff_time_quasi_steady * 1e6, 4),
            sig(slow * 1e6, 4),
            sig(slow / perf.puff_time_quasi_steady, 4),
            sig(perf.damping_ratio, 4),
            sig(100.0 * (perf.puff_time_quasi_steady / slow - 1.0), 3),
            match sol.constraint("response_time") {
                Some(c) if c.active => "The time limit is active here, so the exact model \
                    (`puff_time = \"slow_root\"`, a sequence of condensed GPs) would allow a faster design."
                    .to_string(),
                Some(c) => format!(
                    "The time limit is not active (the response time is {} of the bound), so the \
                     approximation does not move this optimum.",
                    sig(c.ratio, 3)
                ),
                None => String::new(),
            }
        );
    }
    md
}

/// The brute-force check.
fn brute_force(
    md: &mut String,
    bf: &DesignBruteForceSpec,
    r: &ActuatorResult,
    b: &crate::design::brute::BruteForceResult,
) {
    let (dv, dx) = r.brute_force_differences(b);
    let _ = writeln!(
        md,
        "\n**Brute force** over a zooming log-grid of the same model ({} points per axis, {} levels, {} designs, \
         last spacing {:.1e} in ln x), evaluated with the physical formulas of theory.rs: velocity {} m/s \
         (relative difference {:.1e}), largest relative size difference {:.1e}.",
        bf.points_per_axis,
        bf.levels,
        b.evaluations,
        b.final_spacing,
        sig(b.velocity, 5),
        dv,
        dx
    );
}

/// The simulated check and why its peak is below the estimate.
fn simulated_check(md: &mut String, r: &ActuatorResult, s: &SimulationCheck, inflow: bool) {
    let perf = r.solution.performance;
    let bound = r.requirements.max_response_time;
    let _ = writeln!(
        md,
        "\n**Simulated check** (coupled model, step of {} V, damping {} N s/m^3, dt = {} ns, {} steps): peak U = {} m/s \
         at t = {} µs, {} x the GP's linear estimate {} m/s; smallest U after the peak {} m/s ({} of the peak: {}); \
         puff duration (step to U = peak/e) {} µs against the bound {} µs.\n\n\
         Why the peak is lower than the estimate: the estimate is Eq. 26 with the pressure jump of an \
         instantaneous deflection (Eq. 29). The simulated cavity pressure peaks at {} Pa, {} of that jump, because \
         the diaphragm takes tau_d = {} µs to deflect while the orifice drains the cavity with the time constant \
         {} µs (tau_d/tau = {}): at flight scale the mode-1 frequency requirement, not the orifice, sets the pace. \
         This is the paper's caution that the estimates are linear, instantaneous-deflection theory; the ratio is \
         the correction a designer applies to the GP's velocity, and the response-time requirement (which does \
         include tau_d) is met with room to spare.",
        sig(s.run.voltage, 3),
        sig(s.run.damping, 3),
        sig(s.run.dt * 1e9, 3),
        s.run.steps,
        sig(s.run.peak_velocity, 4),
        sig(s.run.peak_time * 1e6, 3),
        sig(s.peak_ratio, 3),
        sig(s.gp_estimate, 4),
        sig(s.run.min_velocity_after_peak, 3),
        sig(s.run.min_velocity_after_peak / s.run.peak_velocity, 2),
        if inflow { "inflow" } else { "no inflow" },
        s.run.puff_duration.map_or("—".into(), |t| sig(t * 1e6, 3)),
        bound.map_or("—".into(), |t| sig(t * 1e6, 3)),
        sig(s.run.max_pressure_jump, 4),
        sig(s.run.max_pressure_jump / perf.pressure_jump, 3),
        sig(perf.diaphragm_response_time * 1e6, 3),
        sig(perf.puff_time_slow_root * 1e6, 3),
        sig(perf.diaphragm_response_time / perf.puff_time_slow_root, 3)
    );
}

/// The warnings of the simulated check: inflow after the peak, a puff longer than the
/// response-time bound.
pub fn warnings(_: &ExperimentFile, spec: &DesignSpec, r: &ActuatorResult) -> Vec<String> {
    let mut warnings = vec![];
    let (Some(v), Some(s)) = (&spec.verification, &r.simulation) else {
        return warnings;
    };
    let bound = r.requirements.max_response_time;
    let inflow = s.run.min_velocity_after_peak < -v.inflow_tolerance * s.run.peak_velocity;
    if inflow {
        warnings.push(format!(
            "the simulated optimum draws air in after its peak (min U = {} m/s): Helmholtz oscillation",
            sig(s.run.min_velocity_after_peak, 3)
        ));
    }
    if let (Some(t), Some(b)) = (s.run.puff_duration, bound)
        && t > b
    {
        warnings.push(format!(
            "the simulated puff lasts {} µs, longer than the {} µs bound",
            sig(t * 1e6, 3),
            sig(b * 1e6, 3)
        ));
    }
    warnings
}
