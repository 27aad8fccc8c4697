//! The Pareto headline numbers: the flight design's velocity, its duals against the
//! fronts' slopes, and the velocity the Helmholtz limit costs.

use super::ParetoResult;
use super::base_bound;
use crate::experiment::spec::{DesignSpec, ExperimentFile};
use crate::experiment::studies::design::in_study;
use crate::output::results::Quantity;

/// The quantities.
pub fn quantities(file: &ExperimentFile, spec: &DesignSpec, r: &ParetoResult) -> Vec<Quantity> {
    in_study(file, |prefix| prefixed(prefix, r, base_bound(spec)))
}

/// The quantities, ids under `prefix`; `k_base` is the flight design's response-time
/// bound in burst periods.
fn prefixed(prefix: &str, r: &ParetoResult, k_base: f64) -> Vec<Quantity> {
    let mut q = vec![
        Quantity::new(
            format!("{prefix}.base_velocity_m_s"),
            r.base.gp_velocity,
            "m/s",
        ),
        Quantity::new(
            format!("{prefix}.response_time_dual"),
            r.dual("response_time"),
            "%/%",
        ),
        Quantity::new(
            format!("{prefix}.response_time_front_slope"),
            r.time_slope(k_base),
            "%/%",
        ),
        Quantity::new(
            format!("{prefix}.damping_ratio_dual"),
            r.dual("damping_ratio"),
            "%/%",
        ),
        Quantity::new(
            format!("{prefix}.damping_ratio_front_slope"),
            r.zeta_slope(),
            "%/%",
        ),
        Quantity::new(
            format!("{prefix}.helmholtz_limit_velocity_cost"),
            r.helmholtz_cost(),
            "-",
        ),
    ];
    q.extend(super::confirmed::quantities(prefix, r));
    q
}
