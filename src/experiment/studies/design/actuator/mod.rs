//! The `actuator` design study: the full problem (flight-scale requirements), its
//! optimum, active constraints and sensitivities, a brute-force check, and the coupled
//! simulation of the optimum under its voltage step; the design drawn to scale.

mod compute;
mod estimate;
mod figures;
mod quantities;
mod report;

pub use compute::ActuatorResult;

use crate::experiment::spec::DesignSpec;

crate::experiment::studies::study_kind! {
    /// The `actuator` design study.
    Actuator: DesignSpec => ActuatorResult, table design, warnings warnings
}
