//! The `[design]` sub-tables of the confirmed design: `[design.confirmation]` (the
//! sequential GP with simulation corrections, `design::sequential`), `[design.power]`
//! (the array's power budget).

use crate::design::sequential::SequentialSettings;
use crate::experiment::check::Checker;
use serde::{Deserialize, Serialize};

/// `[design.confirmation]`: the sequential GP (every key has a default).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignConfirmationSpec {
    /// Most iterations.
    #[serde(default = "default_iterations")]
    pub max_iterations: usize,
    /// Relative change of the design and of the simulated velocity that ends it.
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// Step of the central differences, in ln x.
    #[serde(default = "default_stencil_step")]
    pub stencil_step: f64,
    /// Initial trust radius, in ln x.
    #[serde(default = "default_trust_radius")]
    pub trust_radius: f64,
    /// Relative slack on the simulated requirements.
    #[serde(default = "default_constraint_tolerance")]
    pub constraint_tolerance: f64,
    /// Largest trust-region dual at the fixed point (% velocity per % step).
    #[serde(default = "default_kkt_tolerance")]
    pub kkt_tolerance: f64,
    /// `actuator` study: the local search's step in ln x (none: no local search).
    pub local_search_step: Option<f64>,
    /// `actuator` study: confirm the design again with this Knudsen bound in place of the
    /// requirement's, to separate what the bound buys from what the orifice model buys
    /// (none: no comparison).
    pub compare_max_knudsen: Option<f64>,
}

fn default_iterations() -> usize {
    10
}

fn default_tolerance() -> f64 {
    0.005
}

fn default_stencil_step() -> f64 {
    0.02
}

fn default_trust_radius() -> f64 {
    0.1
}

fn default_constraint_tolerance() -> f64 {
    1e-3
}

fn default_kkt_tolerance() -> f64 {
    0.05
}

impl DesignConfirmationSpec {
    /// The core's settings, with the no-inflow criterion ε of `[design.verification]`.
    pub fn settings(&self, inflow_criterion: f64) -> SequentialSettings {
        SequentialSettings {
            max_iterations: self.max_iterations,
            tolerance: self.tolerance,
            stencil_step: self.stencil_step,
            trust_radius: self.trust_radius,
            constraint_tolerance: self.constraint_tolerance,
            inflow_criterion,
            kkt_tolerance: self.kkt_tolerance,
        }
    }

    /// Sensible counts and steps.
    pub fn check(&self, c: &mut Checker<'_>) {
        c.count(
            "design.confirmation.max_iterations",
            self.max_iterations,
            1,
            1000,
        );
        // (name, value, smallest, largest): relative steps and tolerances.
        for (name, v, min, max) in [
            ("tolerance", self.tolerance, 1e-6, 0.1),
            ("stencil_step", self.stencil_step, 1e-4, 0.2),
            ("trust_radius", self.trust_radius, 1e-3, 1.0),
            ("constraint_tolerance", self.constraint_tolerance, 0.0, 0.1),
            ("kkt_tolerance", self.kkt_tolerance, 1e-6, 1.0),
        ] {
            c.within(
                &format!("design.confirmation.{name}"),
                Some(v),
                min,
                max,
                " (a relative step or tolerance)",
            );
        }
        if let Some(step) = self.local_search_step
            && !(step > 0.0 && step <= 0.2)
        {
            c.push(
                "design.confirmation.local_search_step",
                format!("is {step}; must be in (0, 0.2] (a step in ln x)"),
            );
        }
        if let Some(kn) = self.compare_max_knudsen
            && !(kn > 0.0 && kn <= 1.0)
        {
            c.push(
                "design.confirmation.compare_max_knudsen",
                format!("is {kn}; must be in (0, 1] (a Knudsen number)"),
            );
        }
    }
}

/// `[design.power]`: the array's power budget at flight scale.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignPowerSpec {
    /// The library piezoceramic of the device's PZT (its permittivities; its elastic
    /// constants and d31 must be the device's).
    pub piezoceramic: String,
}
