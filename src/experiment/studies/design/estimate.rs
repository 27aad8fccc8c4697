//! What the three design studies' estimates share: the cost of conic solves, the
//! problem of a file solved once (the `actuator` study's simulated check needs the
//! optimum's time scales), and the pick of the study `[design] study` names.

use super::{actuator, helmholtz, pareto, problem};
use crate::design::DesignSolution;
use crate::design::problem::DesignProblem;
use crate::experiment::Experiment;
use crate::experiment::estimate::{DESIGN_SOLVE_S, Estimate};
use crate::experiment::spec::{DesignStudy, ExperimentFile};
use crate::experiment::studies::estimate as estimate_of;
use crate::model::device::Device;

/// The estimate of the design study the file's `[design]` table names.
pub fn estimate(file: &ExperimentFile, device: &Device) -> Option<Estimate> {
    match file.design.as_ref()?.study {
        DesignStudy::HelmholtzOrifice => estimate_of::<helmholtz::HelmholtzOrifice>(file, device),
        DesignStudy::Actuator => estimate_of::<actuator::Actuator>(file, device),
        DesignStudy::Pareto => estimate_of::<pareto::Pareto>(file, device),
    }
}

/// `count` conic solves of the design problem.
pub(super) fn design_solves(e: &mut Estimate, count: f64) {
    e.work("conic solves", count, DESIGN_SOLVE_S);
}

/// The file's design problem and its optimum (None when it has none: the study then
/// fails on its own, before anything is simulated).
pub(super) fn solved(file: &ExperimentFile) -> Option<(DesignProblem, DesignSolution)> {
    let exp = Experiment {
        path: "estimate".into(),
        file: file.clone(),
        allow_long: false,
    };
    let p = problem(&exp).ok()?;
    let s = p.solve().ok()?;
    Some((p, s))
}
