//! A representative simulation of a study's device and drive, watched step by step
//! through the core's [`Observer`](crate::model::actuator::Observer) and decimated: the time histories (Ū, P_c, centre and
//! mean deflection, voltage) and the evolving profiles w(r) and u₁(r).
//!
//! A study's figures hold what it measured (peaks, sweeps), not how the actuator moved
//! on the way; a sink that wants to *show* the motion (rerun) runs one simulation of the
//! same device and drive itself, so no study has to know about any sink. The run is
//! chosen from the experiment file alone, by rules that hold for every kind:
//!
//! * environment: the bare plate in vacuum for a `resonance` study (the physics that
//!   study measures), the coupled actuator otherwise;
//! * drive: the file's waveform and amplitude; a sine runs at the file's frequency (a
//!   named resonance is resolved as the studies do), or at the plate's undamped
//!   eigenfrequency when the file sweeps the frequency instead of fixing it;
//! * time step: the file's `dt_us`, else the shortest period of interest (plate mode 1,
//!   Helmholtz Eq. 13, the drive) over `steps_per_period`;
//! * duration: [`TraceSettings::sine_periods`] drive periods, or for a step
//!   [`TraceSettings::step_time_scales`] times the slowest time scale (plate period,
//!   plate decay 1/(ζω₁), Helmholtz period, the puff time constant of Eq. 17).

use crate::experiment::load::{drive_amplitude, waveform};
use crate::experiment::spec::{StudyKind, WaveformKind};
use crate::experiment::studies::common::{config, modes, resolve_frequency};
use crate::experiment::{Context, Experiment, NoProgress, StudyError};
use crate::model::actuator::{Actuator, Environment, Sample, SimulationConfig};
use crate::model::drive::Waveform;
use crate::model::modal::Mode;
use crate::theory;
use std::f64::consts::PI;

/// How much of the representative run is kept, and how long it is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraceSettings {
    /// Most time samples kept (evenly strided); enough for a smooth line.
    pub max_samples: usize,
    /// Most profile frames kept; each frame is two short arrays.
    pub max_frames: usize,
    /// Duration of a sine-driven run, in drive periods: long enough to see the
    /// start-up transient give way to the periodic state of a damped plate.
    pub sine_periods: f64,
    /// Duration of a step-driven run, in multiples of the slowest time scale.
    pub step_time_scales: f64,
    /// Upper bound on time steps, so that a stiff device cannot stall a recording; the
    /// run is cut (and says so) rather than coarsened.
    pub max_steps: u64,
}

impl Default for TraceSettings {
    fn default() -> Self {
        TraceSettings {
            max_samples: 2000,
            max_frames: 150,
            sine_periods: 8.0,
            step_time_scales: 4.0,
            max_steps: 200_000,
        }
    }
}

/// What the representative run is.
#[derive(Debug, Clone)]
pub struct RunPlan {
    /// Numerical settings (environment, Δt, grids).
    pub config: SimulationConfig,
    /// The drive.
    pub waveform: Waveform,
    /// Simulated duration, s.
    pub duration: f64,
    /// A sentence saying what was run and why (for the recording's notes).
    pub description: String,
}

/// The profiles at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileFrame {
    /// Time, s.
    pub time: f64,
    /// Diaphragm deflection w at [`Trace::diaphragm_radii`], m (edge included).
    pub deflection: Vec<f64>,
    /// Orifice inlet velocity u₁ at [`Trace::orifice_radii`], m/s (empty in vacuum).
    pub orifice_velocity: Vec<f64>,
}

/// The decimated record of a representative run.
#[derive(Debug, Clone)]
pub struct Trace {
    /// The run.
    pub plan: RunPlan,
    /// Time samples, every `sample_stride`-th step.
    pub samples: Vec<Sample>,
    /// Profile frames, every `frame_stride`-th step.
    pub frames: Vec<ProfileFrame>,
    /// Plate node radii, m (axis to clamped edge).
    pub diaphragm_radii: Vec<f64>,
    /// Orifice node radii, m (axis to wall); empty in vacuum.
    pub orifice_radii: Vec<f64>,
    /// Ambient pressure, Pa (to show P_c − P_a).
    pub ambient_pressure: f64,
    /// True when [`TraceSettings::max_steps`] cut the run short.
    pub truncated: bool,
}

/// Chooses the representative run of `experiment` (rules in the module doc).
pub fn plan(experiment: &Experiment, settings: &TraceSettings) -> Result<RunPlan, StudyError> {
    let ctx = Context {
        experiment,
        progress: &NoProgress,
    };
    let f = &experiment.file;
    let device = ctx.device()?;
    let mode = modes(&ctx, &device, &f.grid, 1)?.fundamental().clone();
    let f_plate = mode.frequency_hz;
    let environment = if f.kind == StudyKind::Resonance {
        Environment::Vacuum
    } else {
        Environment::Coupled
    };
    let amplitude = drive_amplitude(&f.drive, &device);
    let drive_hz = match (f.drive.waveform, f.drive.frequency) {
        (WaveformKind::Step | WaveformKind::PulseTrain | WaveformKind::Tabulated, _) => None,
        (WaveformKind::Sine | WaveformKind::Square | WaveformKind::Burst, None) => Some(f_plate),
        (WaveformKind::Sine | WaveformKind::Square | WaveformKind::Burst, Some(spec)) => {
            Some(resolve_frequency(&ctx, &device, &f.grid, spec, amplitude)?)
        }
    };
    let volume = device.cavity_volume();
    let (r_o, l) = (device.orifice.radius, device.orifice.length);
    let air = device.air;
    let coupled = environment == Environment::Coupled;
    let f_helmholtz = if coupled {
        theory::helmholtz_frequency_hz(&air, r_o, l, volume).ok()
    } else {
        None
    };
    let fastest = [Some(f_plate), f_helmholtz, drive_hz]
        .into_iter()
        .flatten()
        .fold(0.0f64, f64::max);
    let cfg = config(
        &f.grid,
        1.0 / (fastest * f.grid.steps_per_period as f64),
        environment,
        ctx.cavity_process()?,
    );
    let (duration, why) = match drive_hz {
        Some(hz) => sine_duration(settings, hz, f.drive.frequency.is_none()),
        None => {
            let puff = if coupled {
                theory::puff_time_constant(&air, r_o, l, volume)
                    .ok()
                    .flatten()
            } else {
                None
            };
            step_duration(settings, &mode, f_helmholtz, puff)
        }
    };
    let description = format!(
        "Representative run of `{}`: {} ({:?}), {:.3} V, {why}; Δt = {:.4} µs, N_d = {}, N_o = {}, R_o = {:.4} mm.",
        f.id,
        device.name,
        environment,
        amplitude,
        cfg.dt * 1e6,
        cfg.diaphragm_nodes,
        cfg.orifice_nodes,
        r_o * 1e3
    );
    Ok(RunPlan {
        config: cfg,
        waveform: waveform(&f.drive, amplitude, drive_hz.unwrap_or(f_plate)),
        duration,
        description,
    })
}

/// A sine run's duration, s, and why: a number of periods at `hz`.
fn sine_duration(settings: &TraceSettings, hz: f64, swept: bool) -> (f64, String) {
    (
        settings.sine_periods / hz,
        format!(
            "{} periods of a {:.4} kHz sine{}",
            settings.sine_periods,
            hz * 1e-3,
            if swept {
                " (the plate's eigenfrequency: the file sweeps the frequency)"
            } else {
                ""
            }
        ),
    )
}

/// A step run's duration, s, and why: a multiple of the slowest of the plate's period
/// and decay time, the Helmholtz period and the puff time constant.
fn step_duration(
    settings: &TraceSettings,
    mode: &Mode,
    f_helmholtz: Option<f64>,
    puff: Option<f64>,
) -> (f64, String) {
    let f_plate = mode.frequency_hz;
    let plate_decay = if mode.damping_ratio > 0.0 {
        1.0 / (mode.damping_ratio * 2.0 * PI * f_plate)
    } else {
        0.0
    };
    let slowest = [
        Some(1.0 / f_plate),
        Some(plate_decay),
        f_helmholtz.map(|h| 1.0 / h),
        puff,
    ]
    .into_iter()
    .flatten()
    .fold(0.0f64, f64::max);
    (
        settings.step_time_scales * slowest,
        format!(
            "{} × the slowest time scale ({:.4} µs) after a voltage step",
            settings.step_time_scales,
            slowest * 1e6
        ),
    )
}

/// Runs the representative simulation of `experiment` and keeps a decimated record.
pub fn record(experiment: &Experiment, settings: &TraceSettings) -> Result<Trace, StudyError> {
    record_cancellable(experiment, settings, &|| false)
}

/// [`record`], polling `stop` inside the run (a true answer ends it with
/// `StudyError::Cancelled`).
pub fn record_cancellable(
    experiment: &Experiment,
    settings: &TraceSettings,
    stop: &dyn Fn() -> bool,
) -> Result<Trace, StudyError> {
    let ctx = Context {
        experiment,
        progress: &NoProgress,
    };
    let mut plan = plan(experiment, settings)?;
    let device = ctx.device()?;
    let ambient_pressure = device.air.ambient_pressure;
    let mut actuator = Actuator::new(device, plan.config).map_err(|e| ctx.model_error(e))?;
    let wanted = (plan.duration / plan.config.dt).round().max(1.0) as u64;
    let steps = wanted.min(settings.max_steps);
    let truncated = steps < wanted;
    if truncated {
        plan.duration = steps as f64 * plan.config.dt;
        plan.description.push_str(&format!(
            " Cut to {steps} steps ({:.4} µs) of the {wanted} the rule asks for.",
            plan.duration * 1e6
        ));
    }
    let sample_stride = steps.div_ceil(settings.max_samples.max(1) as u64).max(1);
    let frame_stride = steps.div_ceil(settings.max_frames.max(1) as u64).max(1);
    let diaphragm_radii = actuator.deflection_profile().0;
    let orifice_radii = actuator
        .orifice()
        .map(|o| o.radii().to_vec())
        .unwrap_or_default();
    let frame_of = |a: &Actuator| ProfileFrame {
        time: a.time(),
        deflection: a.deflection_profile().1,
        orifice_velocity: a.orifice().map(|o| o.profile()).unwrap_or_default(),
    };
    let mut samples = vec![*actuator.sample()];
    let mut frames = vec![frame_of(&actuator)];
    let mut step = 0u64;
    let mut observer = |sample: &Sample, a: &Actuator| {
        step += 1;
        if step.is_multiple_of(sample_stride) || step == steps {
            samples.push(*sample);
        }
        if step.is_multiple_of(frame_stride) || step == steps {
            frames.push(frame_of(a));
        }
    };
    actuator
        .run_cancellable(
            &plan.waveform,
            steps as f64 * plan.config.dt,
            &mut observer,
            stop,
        )
        .map_err(|e| ctx.model_error(e))?;
    Ok(Trace {
        plan,
        samples,
        frames,
        diaphragm_radii,
        orifice_radii,
        ambient_pressure,
        truncated,
    })
}
