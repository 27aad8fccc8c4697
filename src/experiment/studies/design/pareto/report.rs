//! The Pareto report: the solves, the duals against the fronts' slopes, the first
//! infeasible point of each sweep, and the price of the Helmholtz limit.

use super::{ParetoResult, base_bound};
use crate::experiment::spec::{DesignSpec, ExperimentFile};
use crate::experiment::studies::common::sig;
use std::fmt::Write;

/// The Markdown section.
pub fn report(_: &ExperimentFile, spec: &DesignSpec, r: &ParetoResult) -> String {
    let k_base = base_bound(spec);
    let infeasible_t = r.time_front.iter().filter(|p| p.solution.is_none()).count();
    let infeasible_z = r.zeta_front.iter().filter(|p| p.solution.is_none()).count();
    let base_z = r.base_min_damping_ratio.unwrap_or(f64::NAN);
    let mut md = format!(
        "Each point is one Clarabel solve of the flight problem with one requirement changed ({} + {} solves; \
         {} and {} infeasible, left as gaps). Burst period {} µs.\n\n\
         At the flight design the dual of the response-time bound is {} and the front's log-slope there is {}; \
         the dual of zeta_min is {} and the front's log-slope is {} (duals are -d ln U/d ln bound for lower \
         bounds, so the zeta front falls with that slope). Between grid points the slopes are chords, so they \
         agree with the duals only where the front is smooth.\n",
        r.times.len(),
        r.zetas.len(),
        infeasible_t,
        infeasible_z,
        sig(r.burst_period * 1e6, 4),
        sig(r.dual("response_time"), 3),
        sig(r.time_slope(k_base), 3),
        sig(r.dual("damping_ratio"), 3),
        sig(r.zeta_slope(), 3),
    );
    for (what, xs, front, unit) in [
        (
            "response-time bound",
            &r.times,
            &r.time_front,
            "burst periods",
        ),
        ("zeta_min", &r.zetas, &r.zeta_front, ""),
    ] {
        if let Some((x, msg)) = xs
            .iter()
            .zip(front.iter())
            .find_map(|(x, p)| p.infeasible.as_ref().map(|w| (x, w)))
        {
            let _ = writeln!(
                md,
                "
First infeasible point of the {what} sweep ({} {unit}): {msg}.",
                sig(*x, 3)
            );
        }
    }
    let feasible_z = r.feasible_zetas();
    let cost = r.helmholtz_cost();
    if let (Some(first), Some(last)) = (feasible_z.first(), feasible_z.last()) {
        let _ = writeln!(
            md,
            "\nFrom zeta_min = {} to {} (the feasible range swept) the optimal velocity estimate falls from {} to {} m/s. \
             Against the most oscillating design swept, the Helmholtz limit of the flight design (zeta_min = {}) costs {} % \
             of the velocity: the price of a puff without inflow.",
            sig(first.0, 3),
            sig(last.0, 3),
            sig(first.1, 4),
            sig(last.1, 4),
            sig(base_z, 3),
            sig(100.0 * cost, 3)
        );
    }
    md.push_str(&super::confirmed::report(r));
    md
}
