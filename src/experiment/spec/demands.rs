//! The `[demands]` table: flight conditions and the wall-unit rules of targeted
//! control.

use super::{ExperimentFile, KindTable, RangeSpec};
use crate::experiment::check::Checker;
use serde::{Deserialize, Serialize};

/// An orifice marked on the Knudsen-number figure of a `demands` study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MarkedOrifice {
    /// Legend text.
    pub label: String,
    /// Orifice diameter, µm.
    pub diameter_um: f64,
}

/// `[demands]`: flight conditions and the wall-unit rules of targeted control
/// (paper, "Demands of Targeted Control"), evaluated by `crate::demands`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DemandsSpec {
    /// Freestream velocity, m/s.
    pub freestream_velocity: f64,
    /// Friction velocity v*, m/s.
    pub friction_velocity: f64,
    /// Kinematic viscosity, mm²/s.
    pub kinematic_viscosity_mm2_per_s: f64,
    /// Mean spanwise streak spacing, wall units ν/v*.
    pub streak_spacing_wall_units: f64,
    /// Streak length as a multiple of the spacing.
    pub streak_length_per_spacing: f64,
    /// Largest orifice diameter that targets single streaks, wall units.
    pub max_orifice_diameter_wall_units: f64,
    /// Burst angular frequency in wall units ω⁺ = ων/v*² (the paper's "f⁺"; see
    /// `crate::demands` for why it is read as angular).
    pub burst_angular_frequency_wall_units: f64,
    /// Burst periods between two firings of one device.
    pub burst_periods_per_actuation: f64,
    /// Mean free path of air λ, µm (Eq. 6).
    pub mean_free_path_um: f64,
    /// Orifice diameters of the Knudsen-number figure, µm.
    pub orifice_diameter_um: RangeSpec,
    /// Orifices marked on the Knudsen-number figure.
    #[serde(default)]
    pub marked_orifices: Vec<MarkedOrifice>,
    /// Friction velocities of the scaling figure, m/s (None: no scaling figure).
    pub friction_velocity_sweep: Option<RangeSpec>,
}

impl KindTable for DemandsSpec {
    fn check(&self, _file: &ExperimentFile, c: &mut Checker<'_>) {
        let s = self;
        for (name, v) in [
            ("demands.freestream_velocity", s.freestream_velocity),
            ("demands.friction_velocity", s.friction_velocity),
            (
                "demands.kinematic_viscosity_mm2_per_s",
                s.kinematic_viscosity_mm2_per_s,
            ),
            (
                "demands.streak_spacing_wall_units",
                s.streak_spacing_wall_units,
            ),
            (
                "demands.streak_length_per_spacing",
                s.streak_length_per_spacing,
            ),
            (
                "demands.max_orifice_diameter_wall_units",
                s.max_orifice_diameter_wall_units,
            ),
            (
                "demands.burst_angular_frequency_wall_units",
                s.burst_angular_frequency_wall_units,
            ),
            (
                "demands.burst_periods_per_actuation",
                s.burst_periods_per_actuation,
            ),
            ("demands.mean_free_path_um", s.mean_free_path_um),
        ] {
            c.positive(name, Some(v));
        }
        s.orifice_diameter_um
            .check(c, "demands.orifice_diameter_um", 1e-9, 1e9);
        if !s.orifice_diameter_um.log {
            c.push(
                "demands.orifice_diameter_um.log",
                "the Knudsen-number figure is log-log: set log = true",
            );
        }
        for (i, m) in s.marked_orifices.iter().enumerate() {
            c.positive(
                &format!("demands.marked_orifices[{i}].diameter_um"),
                Some(m.diameter_um),
            );
        }
        if let Some(r) = &s.friction_velocity_sweep {
            r.check(c, "demands.friction_velocity_sweep", 1e-9, 1e6);
        }
    }
}
