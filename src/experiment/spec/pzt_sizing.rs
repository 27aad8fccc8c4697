//! The `[pzt_sizing]` table: the PZT sweeps, what is maximised and held fixed, and
//! the sensitivities.

use super::{ExperimentFile, KindTable, RangeSpec};
use crate::experiment::check::Checker;
use serde::{Deserialize, Serialize};

/// What "overall deflection" a `pzt_sizing` study maximises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DeflectionMetric {
    /// Centre deflection w(0).
    Centre,
    /// Swept volume ∫w dA (what pushes gas through the orifice).
    SweptVolume,
}

/// What a `pzt_sizing` study holds fixed while the PZT thickness changes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DriveConstraint {
    /// The field V/t_p (a PZT is limited by the field it sustains before depoling).
    FixedField,
    /// The voltage V (a thinner PZT then sees a larger field).
    FixedVoltage,
}

/// How a `pzt_sizing` study searches the two PZT dimensions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SizingSearch {
    /// t_p at the device's own R_p, and R_p at the device's own t_p.
    OneAtATime,
    /// t_p and R_p together (nested golden-section searches).
    Joint,
}

/// `[pzt_sizing]`: the PZT thickness and radius of largest static deflection
/// (paper, "Model Validation"). Every combination of metric × constraint × search is
/// computed; the `headline_*` fields pick the one compared with the paper.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PztSizingSpec {
    /// PZT thicknesses of the plotted sweeps and of the coarse search, µm.
    pub thickness_um: RangeSpec,
    /// PZT radii of the plotted sweeps and of the coarse search, mm (< R_d).
    pub radius_mm: RangeSpec,
    /// The field of the fixed-field variants, V/µm (scales the deflection only).
    pub field_v_per_um: f64,
    /// The voltage of the fixed-voltage variants, V (scales the deflection only).
    pub voltage_v: f64,
    /// Headline: which deflection is maximised.
    pub headline_metric: DeflectionMetric,
    /// Headline: what is held fixed.
    pub headline_constraint: DriveConstraint,
    /// Headline: one dimension at a time or both together.
    pub headline_search: SizingSearch,
    /// Points of the coarse scan over each range that brackets every inner search
    /// (best R_p at given t_p, best t_p at given R_p) before its golden-section refinement.
    #[serde(default = "default_scan_points")]
    pub scan_points: usize,
    /// Golden-section tolerance on t_p, µm.
    #[serde(default = "default_thickness_tolerance")]
    pub thickness_tolerance_um: f64,
    /// Golden-section tolerance on R_p, mm.
    #[serde(default = "default_radius_tolerance_mm")]
    pub radius_tolerance_mm: f64,
    /// Sensitivity: the headline recomputed on these plate grids (N_d).
    #[serde(default)]
    pub sensitivity_nodes: Vec<usize>,
    /// Sensitivity: the headline recomputed with these effective Poisson ratios of the
    /// laminate in place of the model's D₁₂/D₁₁ (B_e of Eq. 4 rescaled by (1 − ν_e²)).
    #[serde(default)]
    pub sensitivity_poisson_ratios: Vec<f64>,
}

fn default_scan_points() -> usize {
    9
}

fn default_thickness_tolerance() -> f64 {
    0.01
}

fn default_radius_tolerance_mm() -> f64 {
    1e-3
}

impl KindTable for PztSizingSpec {
    fn check(&self, f: &ExperimentFile, c: &mut Checker<'_>) {
        let s = self;
        s.thickness_um
            .check(c, "pzt_sizing.thickness_um", 1e-3, 1e6);
        s.radius_mm.check(c, "pzt_sizing.radius_mm", 1e-6, 1e6);
        c.positive("pzt_sizing.field_v_per_um", Some(s.field_v_per_um));
        c.positive("pzt_sizing.voltage_v", Some(s.voltage_v));
        c.count("pzt_sizing.scan_points", s.scan_points, 3, 10_000);
        c.positive(
            "pzt_sizing.thickness_tolerance_um",
            Some(s.thickness_tolerance_um),
        );
        c.positive(
            "pzt_sizing.radius_tolerance_mm",
            Some(s.radius_tolerance_mm),
        );
        for n in &s.sensitivity_nodes {
            if !(4..=100_000).contains(n) {
                c.push(
                    "pzt_sizing.sensitivity_nodes",
                    format!("has {n}; each must be an integer in [4, 100000]"),
                );
            }
        }
        for nu in &s.sensitivity_poisson_ratios {
            if !(nu.is_finite() && *nu > -1.0 && *nu < 0.5) {
                c.push(
                    "pzt_sizing.sensitivity_poisson_ratios",
                    format!("has {nu}; each must be in (-1, 0.5)"),
                );
            }
        }
        if let Some(rd) = f.device.diaphragm_radius_mm()
            && s.radius_mm.to >= rd
        {
            c.push(
                "pzt_sizing.radius_mm.to",
                format!(
                    "is {}; must be below the diaphragm radius ({rd} mm): a PZT edge on the clamp does no work",
                    s.radius_mm.to
                ),
            );
        }
    }
}
