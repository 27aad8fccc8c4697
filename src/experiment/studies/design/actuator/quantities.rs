//! The `actuator` headline numbers: the optimal sizes, the estimate and its
//! performance, the active constraints' sensitivities, and the two checks.

use super::ActuatorResult;
use crate::experiment::spec::{DesignSpec, ExperimentFile};
use crate::experiment::studies::common::quantity::Named;
use crate::experiment::studies::design::in_study;
use crate::output::results::Quantity;

/// The quantities.
pub fn quantities(file: &ExperimentFile, _: &DesignSpec, r: &ActuatorResult) -> Vec<Quantity> {
    in_study(file, |prefix| prefixed(prefix, r))
}

/// The quantities, ids under `prefix`.
fn prefixed(prefix: &str, r: &ActuatorResult) -> Vec<Quantity> {
    let (sol, n) = (&r.solution, Named(prefix));
    let d = sol.design;
    let perf = sol.performance;
    let mut q = vec![
        n.q("orifice_radius_um", d.orifice_radius * 1e6, "µm"),
        n.q("orifice_length_um", d.orifice_length * 1e6, "µm"),
        n.q("cavity_height_um", d.cavity_height * 1e6, "µm"),
        n.q("diaphragm_radius_um", d.diaphragm_radius * 1e6, "µm"),
        n.q("diaphragm_thickness_um", d.diaphragm_thickness * 1e6, "µm"),
        n.q("velocity_estimate_m_s", sol.gp_velocity, "m/s"),
        n.q("damping_ratio", perf.damping_ratio, "-"),
        n.q("response_time_us", perf.response_time * 1e6, "µs"),
        n.q("mode1_frequency_khz", perf.mode1_frequency_hz * 1e-3, "kHz"),
        n.q("pressure_jump_pa", perf.pressure_jump, "Pa"),
        n.q(
            "slow_root_over_quasi_steady",
            perf.puff_time_slow_root / perf.puff_time_quasi_steady,
            "-",
        ),
    ];
    for c in sol.active() {
        q.push(n.q(&format!("sensitivity.{}", c.name), c.sensitivity, "%/%"));
    }
    if let Some(b) = &r.brute_force {
        let (dv, dx) = r.brute_force_differences(b);
        q.push(n.q("brute_force_velocity_rel_diff", dv, "-"));
        q.push(n.q("brute_force_size_max_rel_diff", dx, "-"));
    }
    if let Some(s) = &r.simulation {
        let perf = r.solution.performance;
        q.extend([
            n.q("simulated_peak_m_s", s.run.peak_velocity, "m/s"),
            n.q("simulated_to_estimate_ratio", s.peak_ratio, "-"),
            n.q(
                "simulated_pressure_jump_ratio",
                s.run.max_pressure_jump / perf.pressure_jump,
                "-",
            ),
            n.q(
                "simulated_min_after_peak_ratio",
                s.run.min_velocity_after_peak / s.run.peak_velocity,
                "-",
            ),
        ]);
        if let Some(t) = s.run.puff_duration {
            q.push(n.q("simulated_puff_duration_us", t * 1e6, "µs"));
        }
        if let Some(t) = r.requirements.max_response_time {
            q.push(n.q("response_time_bound_us", t * 1e6, "µs"));
        }
    }
    q.extend(super::confirmation::quantities(&n, r));
    q.extend(super::knudsen::quantities(&n, r));
    q
}
