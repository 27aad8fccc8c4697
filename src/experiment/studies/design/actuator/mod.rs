//! The `actuator` design study: the full problem (flight-scale requirements), its
//! optimum, active constraints and sensitivities, a brute-force check, and the coupled
//! simulation of the optimum under its voltage step; the design drawn to scale.

mod compute;
mod confirmation;
mod estimate;
mod figures;
mod knudsen;
mod quantities;
mod report;
mod slip_option;

pub use compute::{ActuatorResult, KnudsenComparison};
pub use slip_option::{SLIP_OPTION_ACCOMMODATION, SlipOption, slip_option};

use crate::experiment::spec::DesignSpec;

crate::experiment::studies::study_kind! {
    /// The `actuator` design study.
    Actuator: DesignSpec => ActuatorResult, table design, warnings warnings
}

/// The actuator study's numbers for `experiment` (the `design` binary prints them).
pub fn compute_result(
    experiment: &crate::experiment::Experiment,
) -> Result<ActuatorResult, crate::experiment::StudyError> {
    let spec = experiment
        .file
        .design
        .as_ref()
        .filter(|s| s.study == crate::experiment::spec::DesignStudy::Actuator)
        .ok_or_else(|| crate::experiment::StudyError::Analysis {
            study: experiment.file.id.clone(),
            message: "needs a [design] table with study = \"actuator\"".into(),
        })?;
    let ctx = crate::experiment::Context {
        experiment,
        progress: &crate::experiment::NoProgress,
    };
    compute::compute(&ctx, spec)
}
