//! The demands computation: the flight-scale demands of the file's conditions and
//! rules (`crate::demands`), the Knudsen number of the orifices, and the demands over
//! the friction-velocity sweep.

use crate::demands::{
    CONTINUUM_KNUDSEN_LIMIT, Demands, FlightConditions, FlowRegime, TargetingAssumptions, demands,
    knudsen_number, orifice_flow_regime,
};
use crate::experiment::spec::DemandsSpec;
use crate::experiment::{Context, StudyError};
use crate::model::air::Air;
use serde::Serialize;

const UM: f64 = 1e-6;

/// Every number the demands study found (SI units).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DemandsResult {
    /// The demands at the file's flight conditions.
    pub demands: Demands,
    /// The gas's mean free path, m.
    pub mean_free_path: f64,
    /// The smallest orifice diameter in the continuum regime (Kn = 0.01), m.
    pub continuum_diameter: f64,
    /// Kn of the largest orifice that targets single streaks.
    pub kn_max_orifice: f64,
    /// Kn of a 10 µm orifice (the paper's "order of 10 µm").
    pub kn_10um: f64,
    /// The flow regime of the largest orifice.
    pub regime: FlowRegime,
    /// (D µm, Kn) over the file's orifice diameters.
    pub knudsen: Vec<[f64; 2]>,
    /// Kn of each marked orifice.
    pub marked_knudsen: Vec<f64>,
    /// The demands at each friction velocity of the sweep (m/s), if the file has one.
    pub scaling: Option<Vec<(f64, Demands)>>,
}

/// The flight conditions of a `[demands]` table (SI).
pub fn flight_conditions(spec: &DemandsSpec) -> FlightConditions {
    FlightConditions {
        freestream_velocity: spec.freestream_velocity,
        friction_velocity: spec.friction_velocity,
        kinematic_viscosity: spec.kinematic_viscosity_mm2_per_s * 1e-6,
    }
}

/// The targeting rules of a `[demands]` table.
pub fn targeting(spec: &DemandsSpec) -> TargetingAssumptions {
    TargetingAssumptions {
        streak_spacing_wall_units: spec.streak_spacing_wall_units,
        streak_length_per_spacing: spec.streak_length_per_spacing,
        max_orifice_diameter_wall_units: spec.max_orifice_diameter_wall_units,
        burst_angular_frequency_wall_units: spec.burst_angular_frequency_wall_units,
        burst_periods_per_actuation: spec.burst_periods_per_actuation,
    }
}

/// The gas of a `[demands]` table: the paper's air with the file's mean free path.
pub fn air(spec: &DemandsSpec) -> Air {
    Air {
        mean_free_path: spec.mean_free_path_um * UM,
        ..Air::PAPER
    }
}

/// Runs the demands study.
pub fn compute(ctx: &Context<'_>, spec: &DemandsSpec) -> Result<DemandsResult, StudyError> {
    let flight = flight_conditions(spec);
    let rules = targeting(spec);
    let gas = air(spec);
    let me = |e| ctx.model_error(e);
    let d = demands(&flight, &rules).map_err(me)?;
    let kn = |diameter: f64| knudsen_number(&gas, diameter).map_err(me);
    let continuum_diameter = gas.mean_free_path / CONTINUUM_KNUDSEN_LIMIT;
    let kn_max_orifice = kn(d.max_orifice_diameter)?;
    let kn_10um = kn(10.0 * UM)?;
    let knudsen = spec
        .orifice_diameter_um
        .values()
        .iter()
        .map(|&dm| Ok([dm, knudsen_number(&gas, dm * UM)?]))
        .collect::<Result<Vec<[f64; 2]>, _>>()
        .map_err(me)?;
    let marked_knudsen = spec
        .marked_orifices
        .iter()
        .map(|m| kn(m.diameter_um * UM))
        .collect::<Result<Vec<f64>, _>>()?;
    let scaling = match &spec.friction_velocity_sweep {
        Some(sweep) => Some(
            sweep
                .values()
                .iter()
                .map(|&v| {
                    let flight = FlightConditions {
                        friction_velocity: v,
                        ..flight_conditions(spec)
                    };
                    demands(&flight, &rules).map(|d| (v, d))
                })
                .collect::<Result<Vec<(f64, Demands)>, _>>()
                .map_err(me)?,
        ),
        None => None,
    };
    ctx.progress.advance(1);
    Ok(DemandsResult {
        regime: orifice_flow_regime(&gas, d.max_orifice_diameter).map_err(me)?,
        demands: d,
        mean_free_path: gas.mean_free_path,
        continuum_diameter,
        kn_max_orifice,
        kn_10um,
        knudsen,
        marked_knudsen,
        scaling,
    })
}
