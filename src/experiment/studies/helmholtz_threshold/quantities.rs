//! The Fig. 6 headline numbers: the bisected threshold, the linear theories' and the
//! rigid diaphragm's, the sensitivities, and the step's dip.

use super::HelmholtzThresholdResult;
use crate::experiment::spec::{ExperimentFile, HelmholtzThresholdSpec};
use crate::experiment::studies::common::text::{exponent_tag, id_number};
use crate::output::results::Quantity;

/// The quantities.
pub fn quantities(
    file: &ExperimentFile,
    spec: &HelmholtzThresholdSpec,
    r: &HelmholtzThresholdResult,
) -> Vec<Quantity> {
    let id = &file.id;
    let (head, eps_head) = (r.head, r.epsilon());
    let mut quantities = vec![
        Quantity::new(format!("{id}.helmholtz_threshold_um"), r.headline, "µm"),
        Quantity::new(format!("{id}.eq20_threshold_um"), r.eq20_um, "µm"),
        Quantity::new(format!("{id}.exact_linear_threshold_um"), r.exact_um, "µm"),
        Quantity::new(
            format!("{id}.eq17_criterion_threshold_um"),
            r.eq17_um(eps_head),
            "µm",
        ),
        Quantity::new(format!("{id}.pressure_jump_pa"), r.pressure_jump, "Pa"),
    ];
    if spec.rigid_diaphragm {
        quantities.push(Quantity::new(
            format!("{id}.rigid_threshold_um"),
            r.find(r.rigid(), eps_head).unwrap_or(f64::NAN),
            "µm",
        ));
    }
    for &e in r.epsilons.iter().skip(1) {
        quantities.push(Quantity::new(
            format!("{id}.threshold_eps_{}_um", exponent_tag(e)),
            r.find(head, e).unwrap_or(f64::NAN),
            "µm",
        ));
    }
    for t in &r.thresholds {
        if t.setting.periods != head.periods {
            quantities.push(Quantity::new(
                format!("{id}.threshold_periods_{}_um", id_number(t.setting.periods)),
                r.find(t.setting, eps_head).unwrap_or(f64::NAN),
                "µm",
            ));
        }
        if t.setting.steps_per_period != head.steps_per_period {
            quantities.push(Quantity::new(
                format!("{id}.threshold_steps_{}_um", t.setting.steps_per_period),
                r.find(t.setting, eps_head).unwrap_or(f64::NAN),
                "µm",
            ));
        }
    }
    quantities.push(Quantity::new(
        format!("{id}.step_dip_velocity"),
        r.step_dip(),
        "m/s",
    ));
    quantities
}
