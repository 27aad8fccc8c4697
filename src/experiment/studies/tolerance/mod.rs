//! Study kind `tolerance`: how many of the devices fabricated to a design work.
//!
//! Each toleranced parameter of the nominal device (the file's `[device]`, or the
//! optimum of a design experiment) is drawn from its distribution (normal or uniform,
//! absolute or relative, truncated; `uq::distribution`) by plain Monte Carlo or an
//! Owen-scrambled Sobol design; every sampled device is measured — f₁ by modal analysis,
//! ζ and the Helmholtz margin by Eqs. 19/20, the puff by the coupled model under the
//! nominal's voltage step (`analysis::device_metrics`) — and checked against the file's
//! requirements. Reported: the yield of each requirement and of all together with its
//! Wilson score interval (`uq::proportion`), the requirement that fails most, every
//! device that the model could not run (a failure of that device, listed with its
//! parameters), first-order and total Sobol indices with bootstrap intervals on a
//! Saltelli design (`uq::sobol`), the parameters ranked by their influence on the yield,
//! and the spread of the dominant parameter that reaches a target yield.
//!
//! Work: `ToleranceSpec::sample_count` devices at most, each one coupled step run of
//! `run.duration / run.dt` steps (none when no metric needs the puff).

mod compute;
mod estimate;
mod figures;
mod indices;
mod labels;
mod nominal;
mod plan;
mod quantities;
mod report;
mod search;

pub use compute::{
    MetricStats, ParameterSummary, SampleRecord, ToleranceResult, YieldEstimate, Yields,
};
pub use indices::{IndicesResult, MetricIndices, Ranking, RankingMeasure};
pub use nominal::{Nominal, NominalSource, design_nominal};
pub use search::{TargetEvaluation, TargetOutcome, TargetSearch};

use crate::experiment::spec::ToleranceSpec;

super::study_kind! {
    /// The `tolerance` kind.
    Tolerance: ToleranceSpec => ToleranceResult, table tolerance, warnings warnings
}
