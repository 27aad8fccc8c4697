//! The `simulate` computation: the device and drive of the file, the run (see
//! [`super::run`]), and the metrics of its last period.

use super::run::{Duration, Run, run};
use crate::analysis::cycle::{CycleInput, CycleMetrics, ProfileSeries, cycle_metrics};
use crate::analysis::energy::{Capacitances, capacitances};
use crate::analysis::energy_budget::BudgetMeter;
use crate::experiment::load::drive_amplitude;
use crate::experiment::spec::device::{DeviceExtras, device_extras};
use crate::experiment::spec::drive::waveform_with_table;
use crate::experiment::spec::{SimulateSpec, WaveformKind};
use crate::experiment::studies::common::simulation::{config, modes, resolve_frequency};
use crate::experiment::{Context, StudyError};
use crate::input::waveform_csv::read_waveform_csv;
use crate::model::actuator::{Actuator, Environment};
use crate::model::device::Device;
use crate::theory;
use std::sync::Arc;

/// Everything a `simulate` run found.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SimulateResult {
    /// The device simulated.
    pub device: Device,
    /// Its PZT's electrical constants and its gas's state.
    pub extras: DeviceExtras,
    /// Plate mode 1 (in vacuum), Hz.
    pub plate_hz: f64,
    /// Helmholtz frequency of the cavity and orifice (Eq. 13), Hz.
    pub helmholtz_hz: Option<f64>,
    /// Drive amplitude, V (peak of the table for a tabulated drive).
    pub amplitude_v: f64,
    /// Frequency of the sine (square, burst), Hz.
    pub frequency_hz: Option<f64>,
    /// Repetition period of the drive, s.
    pub period_s: Option<f64>,
    /// Time step, s.
    pub dt_s: f64,
    /// The run.
    pub run: Run,
    /// Metrics of the last period (every step; momentum flux from Ū).
    pub metrics: Option<CycleMetrics>,
    /// Momentum flux per area ρ⟨u²⟩ from the outlet profile at the export samples, Pa.
    pub momentum_flux_per_area_profile: Option<f64>,
    /// Relative change of the peak Ū over the last period.
    pub last_change: Option<f64>,
    /// The PZT's capacitances (the charge uses the laterally clamped one, C_p), F.
    pub capacitances: Capacitances,
    /// The CFD export's files (relative to `cfd/`'s parent), when asked for.
    #[serde(skip)]
    pub cfd: Vec<(std::path::PathBuf, Vec<u8>)>,
}

/// Runs the study.
pub fn compute(ctx: &Context<'_>, spec: &SimulateSpec) -> Result<SimulateResult, StudyError> {
    let f = &ctx.experiment.file;
    let device = ctx.device()?;
    let extras = device_extras(&f.device).map_err(|e| ctx.model_error(e))?;
    let plate_hz = modes(ctx, &device, &f.grid, 1)?.fundamental().frequency_hz;
    let helmholtz_hz = theory::helmholtz_frequency_hz(
        &device.air,
        device.orifice.radius,
        device.orifice.length,
        device.cavity_volume(),
    )
    .ok();
    let dr = &f.drive;
    let Drive {
        table,
        amplitude,
        frequency_hz,
        period_s,
    } = resolve_drive(ctx, &device, plate_hz)?;
    // The fastest time scale the drive imposes sets Δt: the sine's period, the pulse
    // period, or plate mode 1 for a step or a table.
    let resolved = frequency_hz
        .map(|hz| 1.0 / hz)
        .or(period_s)
        .unwrap_or(1.0 / plate_hz);
    let default_dt = resolved / f.grid.steps_per_period as f64;
    let cfg = config(
        &f.grid,
        default_dt,
        Environment::Coupled,
        ctx.cavity_process()?,
    );
    let dt_s = cfg.dt;
    let drive = waveform_with_table(dr, amplitude, frequency_hz.unwrap_or(0.0), table);
    let duration = duration(ctx, spec, period_s, dt_s)?;
    let mut actuator = Actuator::new(device.clone(), cfg).map_err(|e| ctx.model_error(e))?;
    let (caps, mut meter) = energy_meter(ctx, &extras, &actuator, drive.voltage(0.0))?;
    let cancelled = || ctx.progress.cancelled();
    let run = run(
        &mut actuator,
        &drive,
        duration,
        (spec.max_points, spec.cfd_samples),
        Some(&mut meter),
        &cancelled,
    )
    .map_err(|e| ctx.model_error(e))?;
    ctx.check_cancelled()?;
    let (metrics, flux) = match (&run.last_cycle, period_s) {
        (Some(c), Some(_)) => last_cycle_metrics(ctx, &device, &run, c)?,
        _ => (None, None),
    };
    let cfd = if spec.cfd_export {
        super::exports::cfd_export(spec, &run).map_err(|e| ctx.analysis_error(e.to_string()))?
    } else {
        vec![]
    };
    let p = &run.cycle_peaks;
    let last_change = (p.len() >= 2).then(|| {
        let (a, b) = (p[p.len() - 2], p[p.len() - 1]);
        (b - a).abs() / b.abs().max(f64::MIN_POSITIVE)
    });
    Ok(SimulateResult {
        device,
        extras,
        plate_hz,
        helmholtz_hz,
        amplitude_v: amplitude,
        frequency_hz,
        period_s,
        dt_s,
        run,
        metrics,
        momentum_flux_per_area_profile: flux,
        last_change,
        capacitances: caps,
        cfd,
    })
}

/// The PZT's capacitances and the energy meter of `actuator` (at rest), the source
/// jumping to `initial_voltage` at t = 0⁺. The charge's dielectric part is the
/// laterally clamped C_p ([`crate::analysis::energy`] module docs: a bonded layer is
/// free in thickness and held in plane by the plate).
fn energy_meter(
    ctx: &Context<'_>,
    extras: &DeviceExtras,
    actuator: &Actuator,
    initial_voltage: f64,
) -> Result<(Capacitances, BudgetMeter), StudyError> {
    let caps = capacitances(
        actuator.device(),
        extras.piezo.relative_permittivity_free,
        extras.piezo.relative_permittivity_clamped,
        actuator.config().diaphragm_nodes,
    )
    .map_err(|e| ctx.model_error(e))?;
    let meter = BudgetMeter::new(
        actuator,
        caps.laterally_clamped,
        extras.piezo.loss_tangent,
        initial_voltage,
    );
    Ok((caps, meter))
}

/// The drive as the run needs it: the table of a tabulated drive, the amplitude
/// (peak |V| of a table), the sine's frequency and the repetition period.
struct Drive {
    table: Option<Arc<crate::model::drive::WaveformTable>>,
    amplitude: f64,
    frequency_hz: Option<f64>,
    period_s: Option<f64>,
}

fn resolve_drive(ctx: &Context<'_>, device: &Device, plate_hz: f64) -> Result<Drive, StudyError> {
    let f = &ctx.experiment.file;
    let dr = &f.drive;
    let table = match (&dr.waveform, &dr.csv) {
        (WaveformKind::Tabulated, Some(csv)) => {
            let path = crate::experiment::device_file::resolve(&ctx.experiment.path, csv);
            let t = read_waveform_csv(&path).map_err(|e| ctx.analysis_error(e.to_string()))?;
            Some(Arc::new(t))
        }
        _ => None,
    };
    let amplitude = match &table {
        Some(t) => t.volts().iter().fold(0.0f64, |m, v| m.max(v.abs())),
        None => drive_amplitude(dr, device),
    };
    let frequency_hz = match dr.waveform {
        WaveformKind::Sine | WaveformKind::Square | WaveformKind::Burst => {
            Some(match dr.frequency {
                Some(spec) => resolve_frequency(ctx, device, &f.grid, spec, amplitude)?,
                None => plate_hz,
            })
        }
        _ => None,
    };
    let period_s = match dr.waveform {
        WaveformKind::Sine | WaveformKind::Square => frequency_hz.map(|hz| 1.0 / hz),
        WaveformKind::Burst => dr.burst_period_ms.map(|ms| ms * 1e-3),
        WaveformKind::PulseTrain => dr.pulse_period_us.map(|us| us * 1e-6),
        _ => None,
    };
    Ok(Drive {
        table,
        amplitude,
        frequency_hz,
        period_s,
    })
}

/// The run's length in steps, from the table; bounded by
/// [`MAX_STEPS`](crate::experiment::spec::simulate::MAX_STEPS).
fn duration(
    ctx: &Context<'_>,
    spec: &SimulateSpec,
    period_s: Option<f64>,
    dt: f64,
) -> Result<Duration, StudyError> {
    let period_steps = period_s.map(|t| ((t / dt).round() as u64).max(1));
    let (d, total) = match (spec.duration_ms, spec.cycles, period_steps) {
        (Some(ms), _, _) => {
            let n = (ms * 1e-3 / dt).round() as u64;
            (Duration::Steps(n), n as f64)
        }
        (None, Some(count), Some(steps)) => (
            Duration::Cycles { count, steps },
            count as f64 * steps as f64,
        ),
        (None, None, Some(steps)) => (
            Duration::UntilPeriodic {
                steps,
                tolerance: spec.periodic_tolerance,
                max: spec.max_cycles,
            },
            spec.max_cycles as f64 * steps as f64,
        ),
        _ => return Err(ctx.analysis_error("a drive without a period needs duration_ms")),
    };
    let max = crate::experiment::spec::simulate::MAX_STEPS;
    if total > max {
        return Err(ctx.analysis_error(format!(
            "the run would take {total:.3e} steps of {:.4e} s, more than {max:e}: shorten it or coarsen grid.dt_us / steps_per_period",
            dt
        )));
    }
    ctx.progress.set_total(1);
    Ok(d)
}

/// Metrics of the last period at every step, and the momentum flux from the outlet
/// profile at the export samples.
fn last_cycle_metrics(
    ctx: &Context<'_>,
    device: &Device,
    run: &Run,
    c: &super::run::LastCycle,
) -> Result<(Option<CycleMetrics>, Option<f64>), StudyError> {
    // The period actually run (whole steps), so the cut spans it exactly.
    let span = c.times[c.times.len() - 1] - c.times[0];
    let input = |times, jet| cycle_input(device, span, times, jet);
    let m = cycle_metrics(&input(&c.times, &c.jet_velocity))
        .map_err(|e| ctx.analysis_error(e.to_string()))?;
    let times: Vec<f64> = c.export_indices.iter().map(|&i| c.times[i]).collect();
    let jet: Vec<f64> = c
        .export_indices
        .iter()
        .map(|&i| c.jet_velocity[i])
        .collect();
    let flux = if run.radii.len() >= 2 && times.len() >= 2 {
        let mut inp = input(&times, &jet);
        inp.profile = Some(ProfileSeries {
            radii: &run.radii,
            velocity: &c.profiles,
        });
        cycle_metrics(&inp).ok().map(|m| m.momentum_flux_per_area)
    } else {
        None
    };
    Ok((Some(m), flux))
}

/// The metrics' input for a period of length `span` of `device`'s jet.
fn cycle_input<'a>(device: &Device, span: f64, times: &'a [f64], jet: &'a [f64]) -> CycleInput<'a> {
    CycleInput {
        times,
        jet_velocity: jet,
        profile: None,
        orifice_diameter: 2.0 * device.orifice.radius,
        kinematic_viscosity: device.air.kinematic_viscosity,
        density: device.air.ambient_density,
        frequency: 1.0 / span,
    }
}
