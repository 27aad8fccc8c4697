//! Figs. 7 and 8: the velocity-optimal orifice radius of the g-scaled pressure-jump
//! device against Eq. 27 (their ratio is the paper's correction factor c = 1.14), and
//! the optimal velocity against g (the paper's Ū_opt ∝ g^(1/3), Eq. 31).
//!
//! At each g the objective is the peak over time of the jet velocity after a voltage
//! step (field fixed, so the deflection scales with g). Its maximum over R_o is
//! bracketed by a coarse sweep of R_o/R_opt(Eq. 27) and refined by golden-section
//! search in log R_o. The same is repeated for other diaphragm damping levels and for
//! the instantaneous-deflection limit that Eq. 29 assumes (rigid diaphragm, cavity
//! started at the pressure of the deflected diaphragm's static equilibrium), because
//! how fast the diaphragm deflects relative to the orifice's time scales changes with g.

mod compute;
mod estimate;
mod figures;
mod quantities;
mod report;

pub use compute::{AnalyticRadii, LogFit, Optimum, OptimumScalingResult, TimeScales, Variant};

use crate::experiment::spec::OptimumScalingSpec;
use crate::experiment::studies::common::sig;

super::study_kind! {
    /// The `optimum_scaling` kind.
    OptimumScaling: OptimumScalingSpec => OptimumScalingResult, table optimum_scaling
}

/// How a variant is named in the legends and the report.
fn label(v: Variant) -> String {
    match v {
        Variant::Dynamic(1.0) => "coupled model, critical damping".into(),
        Variant::Dynamic(f) => format!("coupled model, {} × critical damping", sig(f, 2)),
        Variant::Instantaneous => "instantaneous deflection (Eq. 29 limit)".into(),
    }
}

/// The result-id tag of a sensitivity variant.
fn variant_tag(v: Variant) -> String {
    match v {
        Variant::Dynamic(k) => format!(
            "damping_{}",
            crate::experiment::studies::common::text::decimal_tag(k)
        ),
        Variant::Instantaneous => "instantaneous".into(),
    }
}
