//! Study kind `design`: the geometric-programming design optimiser (`crate::design`)
//! run from an experiment file.
//!
//! Three studies (`[design] study = …`):
//! * `helmholtz_orifice` — for fixed geometries (the Crook device and the g-scaled
//!   pressure-jump device at every g of Fig. 7), the orifice radius Clarabel picks under
//!   the Helmholtz limit ζ ≥ ζ_min, against Eq. 20/32, and the velocity-optimal radius
//!   it picks without that limit (max of min(Eq. 26, Eq. 24)), against Eq. 27; their
//!   ratio and the paper's 1.5 of Eq. 33.
//! * `actuator` — the full problem (flight-scale requirements): the optimum, its active
//!   constraints and sensitivities, a brute-force check, and the coupled simulation of
//!   the optimum under its voltage step; the design drawn to scale.
//! * `pareto` — the optimal velocity against the response-time bound and against ζ_min.
//!
//! Result ids are `design.<name>.*` for a study id `design_<name>`.
//!
//! Each design study is a [`Study`](super::Study) of its own, in its own folder of the
//! usual shape; this module picks the one `[design] study` names and holds what they
//! share: the requirements of a file in SI units and the design problem.

pub mod actuator;
mod estimate;
pub mod helmholtz;
pub mod pareto;

pub use estimate::estimate;

use super::run as run_study;
use crate::demands::{FlightConditions, TargetingAssumptions, demands};
use crate::design::problem::{Bounds, DesignProblem, Requirements};
use crate::design::sequential::{self, Confirmation, SequentialSettings};
use crate::design::verify::SimulationSettings;
use crate::design::{DesignError, DesignSolution};
use crate::experiment::load::build_device;
use crate::experiment::spec::{DesignSpec, DesignStudy, ExperimentFile};
use crate::experiment::{Context, Experiment, StudyError, StudyOutput};
use crate::model::device::{DRIVE_FIELD, Device};
use crate::output::results::Quantity;

/// Relative resolution of an optimum (Clarabel's default gap tolerances, in ln U): a
/// dual or a front slope below it is zero.
const SOLVER_RESOLUTION: f64 = 1e-6;

/// Runs the design study the file's `[design]` table names.
pub fn run(ctx: &Context<'_>) -> Result<StudyOutput, StudyError> {
    let spec = ctx
        .experiment
        .file
        .design
        .as_ref()
        .ok_or_else(|| ctx.analysis_error("missing [design] table"))?;
    match spec.study {
        DesignStudy::HelmholtzOrifice => run_study::<helmholtz::HelmholtzOrifice>(ctx),
        DesignStudy::Actuator => run_study::<actuator::Actuator>(ctx),
        DesignStudy::Pareto => run_study::<pareto::Pareto>(ctx),
    }
}

/// Result-id prefix of a study: `design_flight` → `design.flight`.
pub fn result_prefix(study_id: &str) -> String {
    match study_id.strip_prefix("design_") {
        Some(rest) if !rest.is_empty() => format!("design.{rest}"),
        _ => format!("design.{study_id}"),
    }
}

fn analysis(exp: &Experiment, message: impl Into<String>) -> StudyError {
    StudyError::Analysis {
        study: exp.file.id.clone(),
        message: message.into(),
    }
}

fn design_error(exp: &Experiment, e: DesignError) -> StudyError {
    match e {
        DesignError::Model(source) => StudyError::Model {
            study: exp.file.id.clone(),
            source,
        },
        other => analysis(exp, other.to_string()),
    }
}

/// Quantities named under the study's result prefix and filed under its id.
fn in_study(
    file: &ExperimentFile,
    quantities: impl FnOnce(&str) -> Vec<Quantity>,
) -> Vec<Quantity> {
    quantities(&result_prefix(&file.id))
        .into_iter()
        .map(|q| q.in_study(file.id.clone()))
        .collect()
}

/// The requirements of an experiment file, in SI units, for its own device.
pub fn requirements(exp: &Experiment) -> Result<Requirements, StudyError> {
    let f = &exp.file;
    let spec = f
        .design
        .as_ref()
        .ok_or_else(|| analysis(exp, "missing [design] table"))?;
    let template =
        build_device(&f.device, f.grid.diaphragm_nodes).map_err(|source| StudyError::Model {
            study: f.id.clone(),
            source,
        })?;
    requirements_for(exp, spec, template)
}

fn requirements_for(
    exp: &Experiment,
    spec: &DesignSpec,
    mut template: Device,
) -> Result<Requirements, StudyError> {
    let f = &exp.file;
    let model = |source| StudyError::Model {
        study: f.id.clone(),
        source,
    };
    let r = &spec.requirements;
    let flight = flight_demands(spec).map_err(model)?;
    if let Some((flight, _)) = &flight {
        // The gas in the actuator is the flight's air.
        template.air.kinematic_viscosity = flight.kinematic_viscosity;
    }
    let demand = flight.map(|(_, d)| d);
    let wall = |v: Option<f64>| v.zip(demand).map(|(v, d)| v * d.wall_unit);
    let b = &spec.bounds;
    let um = |v: Option<[f64; 2]>| v.map(|[lo, hi]| (lo * 1e-6, hi * 1e-6));
    let ranges = [
        um(b.orifice_radius_um),
        um(b.orifice_length_um),
        um(b.cavity_height_um),
        um(b.diaphragm_radius_um),
        um(b.diaphragm_thickness_um),
    ];
    let bounds = Bounds {
        lower: ranges.map(|r| r.map(|(lo, _)| lo)),
        upper: ranges.map(|r| r.map(|(_, hi)| hi)),
    };
    Ok(Requirements {
        drive_field: f.drive.field_v_per_um.map_or(DRIVE_FIELD, |e| e * 1e6),
        damping_factor: f.device.damping_factor.unwrap_or(1.0),
        diaphragm_nodes: f.grid.diaphragm_nodes,
        min_damping_ratio: r.min_damping_ratio,
        max_orifice_diameter: wall(r.max_orifice_diameter_wall_units),
        max_diaphragm_diameter: wall(r.max_diaphragm_diameter_wall_units),
        max_knudsen: r.max_knudsen,
        max_area_ratio: r.max_area_ratio,
        min_length_to_radius: r.min_length_to_radius,
        max_response_time: r
            .max_response_time_burst_periods
            .zip(demand)
            .map(|(k, d)| k * d.burst_period),
        diaphragm_response_radians: r.diaphragm_response_radians.unwrap_or(0.0),
        min_mode1_frequency: r
            .min_mode1_frequency_burst_multiples
            .zip(demand)
            .map(|(k, d)| k * d.burst_frequency_hz),
        max_deflection_to_thickness: r.max_deflection_to_thickness,
        max_compression: r.max_compression,
        max_drive_voltage: r.max_drive_voltage_v,
        bounds,
        fixed: [None; 5],
        puff_time: spec.puff_time,
        back_pressure: spec.back_pressure,
        inviscid_cap: spec.inviscid_cap,
        max_refinements: spec.max_refinements,
        refinement_tolerance: spec.refinement_tolerance,
        template,
    })
}

/// The flight conditions of `[design.flight]` and the demands of targeted control
/// there (the paper's targeting rules).
pub fn flight_demands(
    spec: &DesignSpec,
) -> crate::error::Result<Option<(FlightConditions, crate::demands::Demands)>> {
    let Some(fl) = &spec.flight else {
        return Ok(None);
    };
    let flight = FlightConditions {
        freestream_velocity: fl.freestream_velocity,
        friction_velocity: fl.friction_velocity,
        kinematic_viscosity: fl.kinematic_viscosity_mm2_per_s * 1e-6,
    };
    Ok(Some((
        flight,
        demands(&flight, &TargetingAssumptions::PAPER)?,
    )))
}

/// The design problem of an experiment file (the `design` binary uses it).
pub fn problem(exp: &Experiment) -> Result<DesignProblem, StudyError> {
    DesignProblem::new(requirements(exp)?).map_err(|e| design_error(exp, e))
}

fn solve(exp: &Experiment, p: &DesignProblem) -> Result<DesignSolution, StudyError> {
    p.solve().map_err(|e| design_error(exp, e))
}

/// The simulation settings of `[design.verification]` (None without it).
pub fn simulation_settings(file: &ExperimentFile, spec: &DesignSpec) -> Option<SimulationSettings> {
    spec.verification.as_ref().map(|v| SimulationSettings {
        duration_response_times: v.duration_response_times,
        steps_per_time_scale: v.steps_per_time_scale.unwrap_or(file.grid.steps_per_period),
        orifice_nodes: file.grid.orifice_nodes,
        trace_points: TRACE_POINTS,
        inflow_periods: v.inflow_periods,
        max_steps_per_run: v.max_steps_per_run,
    })
}

/// Points kept of a simulated puff's trace.
const TRACE_POINTS: usize = 800;

/// The sequential GP's settings of `[design.confirmation]` (None without it).
pub fn sequential_settings(spec: &DesignSpec) -> Option<SequentialSettings> {
    let inflow = spec
        .verification
        .as_ref()
        .map_or(0.0, |v| v.inflow_tolerance);
    spec.confirmation.as_ref().map(|c| c.settings(inflow))
}

/// The sequential GP from the GP optimum `gp` of `p`, when the file asks for it;
/// `permittivity` is the PZT's free relative permittivity, for the runs' energies.
pub(crate) fn confirm(
    exp: &Experiment,
    spec: &DesignSpec,
    p: &DesignProblem,
    gp: &DesignSolution,
    permittivity: Option<f64>,
) -> Result<Option<Confirmation>, StudyError> {
    let (Some(sim), Some(seq)) = (
        simulation_settings(&exp.file, spec),
        sequential_settings(spec),
    ) else {
        return Ok(None);
    };
    sequential::confirm(p, gp, &sim, &seq, permittivity)
        .map(Some)
        .map_err(|e| design_error(exp, e))
}

/// The optimal device of a design experiment: the design confirmed by the sequential
/// GP when the file asks for it (`[design.confirmation]`), else the GP optimum. For a
/// Pareto file, its base (flight) design; a Helmholtz-orifice file has no single
/// design.
pub fn optimal_device(exp: &Experiment) -> Result<Device, StudyError> {
    let spec = exp
        .file
        .design
        .as_ref()
        .ok_or_else(|| analysis(exp, "missing [design] table"))?;
    if spec.study == DesignStudy::HelmholtzOrifice {
        return Err(analysis(
            exp,
            "a helmholtz_orifice study has one orifice per geometry, not one optimal device",
        ));
    }
    let p = problem(exp)?;
    let gp = solve(exp, &p)?;
    let design = match confirm(exp, spec, &p, &gp, None)? {
        Some(c) => c.design.design,
        None => gp.design,
    };
    p.device(&design).map_err(|source| StudyError::Model {
        study: exp.file.id.clone(),
        source,
    })
}
