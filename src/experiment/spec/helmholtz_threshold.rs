//! The `[helmholtz_threshold]` table (Fig. 6): the swept radii, the oscillation
//! criterion and its sensitivities.

use super::{ExperimentFile, KindTable, RangeSpec, WaveformKind};
use crate::experiment::check::Checker;
use serde::{Deserialize, Serialize};

/// `[helmholtz_threshold]`: Fig. 6.
///
/// Every run lasts `helmholtz_periods` periods of Eq. 13 at Eq. 20's threshold radius,
/// the slowest oscillation that matters for the onset; the time step is the plate's
/// mode-1 period over `grid.steps_per_period` unless the grid gives one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HelmholtzThresholdSpec {
    /// Orifice radii plotted, µm.
    pub orifice_radius_um: RangeSpec,
    /// Finer radii near the onset, µm: the inflow-ratio panel and the brackets of the
    /// bisections (None: the bisections are bracketed by `orifice_radius_um`).
    #[serde(default)]
    pub zoom_radius_um: Option<RangeSpec>,
    /// Inflow counts as Helmholtz oscillation when, after the velocity peak,
    /// Ū < −criterion·Ū_max.
    pub criterion: f64,
    /// Other criteria reported for sensitivity.
    #[serde(default)]
    pub sensitivity_criteria: Vec<f64>,
    /// Simulated duration in Helmholtz periods (Eq. 13) at Eq. 20's threshold radius.
    #[serde(default = "default_helmholtz_periods")]
    pub helmholtz_periods: f64,
    /// Other durations (same unit) reported for sensitivity.
    #[serde(default)]
    pub sensitivity_helmholtz_periods: Vec<f64>,
    /// Other `grid.steps_per_period` reported for sensitivity.
    #[serde(default)]
    pub sensitivity_steps_per_period: Vec<usize>,
    /// Bisection tolerance (final bracket width), µm.
    #[serde(default = "default_bisection_um")]
    pub bisection_tolerance_um: f64,
    /// Also simulate the rigid-diaphragm cavity released from Eq. 29's pressure jump.
    #[serde(default = "default_rigid_diaphragm")]
    pub rigid_diaphragm: bool,
}

fn default_rigid_diaphragm() -> bool {
    true
}

fn default_helmholtz_periods() -> f64 {
    4.0
}

fn default_bisection_um() -> f64 {
    0.05
}

impl KindTable for HelmholtzThresholdSpec {
    fn check(&self, f: &ExperimentFile, c: &mut Checker<'_>) {
        let s = self;
        s.orifice_radius_um
            .check(c, "helmholtz_threshold.orifice_radius_um", 1e-3, 1e9);
        if let Some(z) = &s.zoom_radius_um {
            z.check(c, "helmholtz_threshold.zoom_radius_um", 1e-3, 1e9);
        }
        c.fraction_of_peak("helmholtz_threshold.criterion", s.criterion);
        for v in &s.sensitivity_criteria {
            c.fraction_of_peak("helmholtz_threshold.sensitivity_criteria", *v);
        }
        for v in std::iter::once(&s.helmholtz_periods).chain(&s.sensitivity_helmholtz_periods) {
            if !(v.is_finite() && *v > 0.0 && *v <= 1000.0) {
                c.push(
                    "helmholtz_threshold.helmholtz_periods",
                    format!("is {v}; must be in (0, 1000]"),
                );
            }
        }
        for n in &s.sensitivity_steps_per_period {
            c.count(
                "helmholtz_threshold.sensitivity_steps_per_period",
                *n,
                10,
                1_000_000,
            );
        }
        c.positive(
            "helmholtz_threshold.bisection_tolerance_um",
            Some(s.bisection_tolerance_um),
        );
        f.drive.require_waveform(
            c,
            WaveformKind::Step,
            "a helmholtz_threshold study drives a pressure jump",
        );
    }
}
