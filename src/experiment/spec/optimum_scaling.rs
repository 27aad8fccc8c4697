//! The `[optimum_scaling]` table (Figs. 7, 8): the scales g and the radius search.

use super::{ExperimentFile, KindTable, RangeSpec};
use crate::experiment::check::Checker;
use serde::{Deserialize, Serialize};

/// `[optimum_scaling]`: Figs. 7 and 8.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptimumScalingSpec {
    /// Scales g, µm.
    pub g_um: Vec<f64>,
    /// Coarse sweep of R_o / R_opt(Eq. 27) before the golden-section refinement.
    pub radius_ratio: RangeSpec,
    /// Relative tolerance of the refined optimum radius.
    #[serde(default = "default_radius_tolerance")]
    pub radius_tolerance: f64,
    /// Damping factors (× critical) of the sensitivity curves.
    #[serde(default)]
    pub sensitivity_damping_factors: Vec<f64>,
    /// Also compute the instantaneous-deflection limit of Eq. 29.
    #[serde(default)]
    pub instantaneous_limit: bool,
    /// Simulated duration in puff time constants (slow root of Eq. 17) at R_opt.
    #[serde(default = "default_puff_durations")]
    pub puff_time_constants: f64,
}

fn default_radius_tolerance() -> f64 {
    1e-3
}

fn default_puff_durations() -> f64 {
    4.0
}

impl KindTable for OptimumScalingSpec {
    fn check(&self, _file: &ExperimentFile, c: &mut Checker<'_>) {
        let s = self;
        c.listed("optimum_scaling.g_um", &s.g_um, "scale");
        c.all_positive("optimum_scaling.g_um", &s.g_um);
        s.radius_ratio
            .check(c, "optimum_scaling.radius_ratio", 1e-3, 1e3);
        c.positive("optimum_scaling.radius_tolerance", Some(s.radius_tolerance));
        c.all_positive(
            "optimum_scaling.sensitivity_damping_factors",
            &s.sensitivity_damping_factors,
        );
        c.positive(
            "optimum_scaling.puff_time_constants",
            Some(s.puff_time_constants),
        );
    }
}
