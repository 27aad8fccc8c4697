//! The `pareto` design study: the optimal velocity against the response-time bound and
//! against ζ_min, each point one Clarabel solve of the flight problem with one
//! requirement changed.

mod compute;
mod confirmed;
mod estimate;
mod figures;
mod front;
mod quantities;
mod report;

pub use compute::{FrontPoint, ParetoResult};

use crate::experiment::spec::DesignSpec;

crate::experiment::studies::study_kind! {
    /// The `pareto` design study.
    Pareto: DesignSpec => ParetoResult, table design
}

/// The flight design's response-time bound, burst periods.
fn base_bound(spec: &DesignSpec) -> f64 {
    spec.requirements
        .max_response_time_burst_periods
        .unwrap_or(f64::NAN)
}
