//! The nominal device of a tolerance study and the step run every sample gets.
//!
//! * From the file's `[device]`: the device, the file's step amplitude (a fixed voltage:
//!   the drive electronics do not follow a sample's PZT thickness), a time step of the
//!   shortest time scale the coupled run must resolve (plate period 1/f₁, Helmholtz
//!   period 2π/ω_n of Eq. 17, puff time constant) over `grid.steps_per_period` (or the
//!   grid's `dt_us`), and a duration of `duration_time_constants` puff time constants
//!   (or `duration_us`). The puff time constant is Eq. 17's slow root, or the envelope
//!   1/λ = R_o²/(3ν) when the cavity oscillates. These are the time scales the design
//!   study's simulated check resolves (`design::verify`), less τ_d, which needs a
//!   design's k_d.
//! * From a design experiment (`design_file`): its optimum and the design study's own
//!   simulated check of it — the same device, step and duration, and its time scales —
//!   resolved with the tolerance file's `grid.steps_per_period` ([`design_nominal`]): the
//!   tolerance study runs thousands of devices, the design one.

use crate::analysis::device_metrics::{StepRun, modal_metrics};
use crate::design::verify::{SimulationSettings, simulate};
use crate::experiment::load::{drive_amplitude, load};
use crate::experiment::spec::{DesignStudy, ToleranceSpec};
use crate::experiment::studies::design::problem;
use crate::experiment::{Context, Experiment, StudyError};
use crate::model::device::Device;
use crate::theory;
use serde::Serialize;
use std::f64::consts::PI;
use std::path::Path;

/// Where the nominal device comes from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum NominalSource {
    /// The file's `[device]` table.
    DeviceTable,
    /// The optimum of a design experiment, by its path.
    Design(String),
}

/// The nominal device and the step run of every sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Nominal {
    /// The nominal device.
    pub device: Device,
    /// The step run (its nodes are used even when no metric needs the run).
    pub run: StepRun,
    /// Where the device comes from.
    pub source: NominalSource,
}

/// The study's nominal (module docs).
pub fn nominal(ctx: &Context<'_>, spec: &ToleranceSpec) -> Result<Nominal, StudyError> {
    let Some(name) = &spec.design_file else {
        return device_nominal(ctx, spec);
    };
    let folder = ctx.experiment.path.parent().unwrap_or(Path::new("."));
    let path = folder.join(name);
    let design = load(&path)
        .map_err(|e| ctx.analysis_error(format!("tolerance.design_file = {name:?}: {e}")))?;
    let (device, run) = design_nominal(&design, ctx.experiment.file.grid.steps_per_period)?;
    refuse_over_limits(ctx, spec, &run)?;
    Ok(Nominal {
        device,
        run,
        source: NominalSource::Design(path.display().to_string()),
    })
}

/// The loader could not count the steps of a design nominal's runs (they are known once
/// the design is solved): with the run in hand, the study is refused here, before any
/// sample runs, when it is over the limits the experiment runs under.
fn refuse_over_limits(
    ctx: &Context<'_>,
    spec: &ToleranceSpec,
    run: &StepRun,
) -> Result<(), StudyError> {
    let file = &ctx.experiment.file;
    let estimate = super::estimate::estimate_for_run(file, spec, run);
    let limits = crate::experiment::estimate::Limits::for_file(file, ctx.experiment.allow_long);
    match estimate.refusal(&limits) {
        Some(why) => Err(StudyError::Refused {
            study: file.id.clone(),
            message: format!("`{}`: {why}", estimate.refusal_field()),
        }),
        None => Ok(()),
    }
}

/// The optimum of a design experiment and the design study's simulated check of it, at
/// `steps_per_time_scale` time steps per shortest time scale: the one place a tolerance
/// study reads a design (the design study's public API).
pub fn design_nominal(
    design: &Experiment,
    steps_per_time_scale: usize,
) -> Result<(Device, StepRun), StudyError> {
    let f = &design.file;
    let analysis = |message: String| StudyError::Analysis {
        study: f.id.clone(),
        message,
    };
    let spec = (f.design.as_ref())
        .filter(|d| d.study == DesignStudy::Actuator)
        .ok_or_else(|| {
            analysis(format!(
                "{} is no `actuator` design study; a tolerance study's design_file must be one",
                design.path.display()
            ))
        })?;
    let p = problem(design)?;
    let sol = p.solve().map_err(|e| analysis(e.to_string()))?;
    let model = |source| StudyError::Model {
        study: f.id.clone(),
        source,
    };
    let device = p.device(&sol.design).map_err(model)?;
    let v = spec.verification.as_ref();
    let settings = SimulationSettings {
        duration_response_times: v.map_or(3.0, |v| v.duration_response_times),
        steps_per_time_scale,
        orifice_nodes: f.grid.orifice_nodes,
        trace_points: 2,
        // The puff window of the design's own check before the confirmation's longer
        // no-inflow window (inflow_periods): the tolerance samples keep their numbers.
        inflow_periods: 0.0,
        max_steps_per_run: None,
    };
    let check = simulate(&p, &sol, &settings).map_err(model)?;
    let run = StepRun {
        amplitude: check.run.voltage,
        dt: check.run.dt,
        duration: check.run.steps as f64 * check.run.dt,
        diaphragm_nodes: f.grid.diaphragm_nodes,
        orifice_nodes: f.grid.orifice_nodes,
    };
    Ok((device, run))
}

/// The `[device]` nominal and its step run (module docs).
fn device_nominal(ctx: &Context<'_>, spec: &ToleranceSpec) -> Result<Nominal, StudyError> {
    let f = &ctx.experiment.file;
    let device = ctx.device()?;
    let (shortest, puff) =
        time_scales(&device, f.grid.diaphragm_nodes).map_err(|e| ctx.model_error(e))?;
    let dt = f
        .grid
        .dt_us
        .map_or(shortest / f.grid.steps_per_period as f64, |us| us * 1e-6);
    let duration = spec
        .duration_us
        .map_or(spec.duration_time_constants * puff, |us| us * 1e-6);
    let run = StepRun {
        amplitude: drive_amplitude(&f.drive, &device),
        dt,
        duration,
        diaphragm_nodes: f.grid.diaphragm_nodes,
        orifice_nodes: f.grid.orifice_nodes,
    };
    Ok(Nominal {
        device,
        run,
        source: NominalSource::DeviceTable,
    })
}

/// The shortest time scale of `device`'s step response and its puff time constant, s.
fn time_scales(device: &Device, diaphragm_nodes: usize) -> crate::error::Result<(f64, f64)> {
    let f1 = modal_metrics(device, diaphragm_nodes)?.f1_hz;
    let (air, o) = (&device.air, &device.orifice);
    let volume = device.cavity_volume();
    let omega_n = theory::orifice_oscillator_natural_frequency(air, o.radius, o.length, volume)?;
    let envelope = 1.0 / theory::viscous_decay_rate(air, o.radius)?;
    let puff = theory::puff_time_constant(air, o.radius, o.length, volume)?.unwrap_or(envelope);
    let shortest = (1.0 / f1).min(2.0 * PI / omega_n).min(puff);
    Ok((shortest, puff))
}
