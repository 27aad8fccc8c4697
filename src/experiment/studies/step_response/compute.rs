//! The Fig. 5 computation: one coupled run from rest per orifice radius under a step
//! held afterwards, with the time step from the shortest time scale and the duration
//! from the slowest; per radius the puff, its duration, the volumes out and back in,
//! and the oscillation after it against Eq. 21 and the exact linear resonator.

use super::stream::{RISE_CAP, StepRecord};
use crate::closed_form::helmholtz::{oscillating_root, threshold_radius};
use crate::complex::Complex;
use crate::experiment::load::{drive_amplitude, waveform};
use crate::experiment::spec::StepResponseSpec;
use crate::experiment::studies::common::puff::PuffTracker;
use crate::experiment::studies::common::{config, modes, par_map};
use crate::experiment::{Context, StudyError};
use crate::model::actuator::{Actuator, Environment, Sample, SimulationConfig};
use crate::model::air::Air;
use crate::model::device::Device;
use crate::model::drive::Waveform;
use crate::theory::{self, DampedOscillation};
use serde::Serialize;

/// Every number the Fig. 5 study found (SI units).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepResponseResult {
    /// Drive step, V.
    pub amplitude: f64,
    /// PZT thickness, m.
    pub piezo_thickness: f64,
    /// Diaphragm thickness (the scale g of the pressure-jump device), m.
    pub diaphragm_thickness: f64,
    /// Plate damping d, N·s/m³.
    pub damping: f64,
    /// Mode-1 eigenfrequency of the plate, Hz.
    pub plate_frequency_hz: f64,
    /// Time step, s.
    pub dt: f64,
    /// Simulated duration, s, and its number of steps.
    pub duration: f64,
    /// Steps of each run.
    pub steps: usize,
    /// Every `stride`-th step is kept in the plotted series.
    pub stride: usize,
    /// The largest radius, m, and its Helmholtz period (Eq. 13), s.
    pub largest_radius: (f64, f64),
    /// Eq. 20's threshold radius, m.
    pub eq20_threshold_radius: f64,
    /// The exact linear resonator's threshold radius, m.
    pub exact_threshold_radius: f64,
    /// The velocity-optimal radius of Eq. 27 × the paper's correction factor, m.
    pub velocity_optimal_radius: f64,
    /// One run per radius, in the file's order.
    pub radii: Vec<RadiusRun>,
}

/// Everything measured on one radius.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RadiusRun {
    /// Orifice radius, m.
    pub radius: f64,
    /// Decimated (t µs, Ū m/s) for the figure and the CSV.
    pub points: Vec<[f64; 2]>,
    /// The puff's peak and the extremes around it.
    pub puff: PuffTracker,
    /// How long Ū stays above `puff_level`·Ū_max, s (None: it does not fall back).
    pub puff_duration: Option<f64>,
    /// Volume pushed out, m³.
    pub outflow_volume: f64,
    /// Volume drawn back in after the peak, m³.
    pub inflow_volume: f64,
    /// ζ of Eq. 17 at this radius.
    pub damping_ratio: f64,
    /// Whether the file's criterion calls the flow after the puff an oscillation.
    pub oscillates: bool,
    /// The oscillation measured after the peak, with the theory it is compared with
    /// (only where the radius oscillates and two lobes are measurable).
    pub oscillation: Option<Oscillation>,
    /// Pressure evaluations per time step of the coupling.
    pub evaluations_per_step: f64,
    /// The device's own warnings at this radius.
    pub device_warnings: Vec<String>,
}

/// A measured oscillation after the puff and the two linear theories of it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Oscillation {
    /// Measured angular frequency α, rad/s.
    pub angular_frequency: f64,
    /// Measured decay rate λ, 1/s.
    pub decay_rate: f64,
    /// Lobes the measurement used.
    pub lobes: usize,
    /// Eq. 21 (rigid diaphragm, parabolic profile), if it oscillates.
    pub eq21: Option<DampedOscillation>,
    /// The exact linear resonator's root s = −λ + iα (rigid, Womersley profile).
    pub exact: Option<Complex>,
    /// The Womersley number R_o√(α/ν) of the exact root, when both theories exist.
    pub womersley: Option<f64>,
}

/// The device, drive and numerics of every run.
struct Runs<'a> {
    ctx: &'a Context<'a>,
    spec: &'a StepResponseSpec,
    base: Device,
    drive: Waveform,
    cfg: SimulationConfig,
    duration: f64,
    stride: usize,
}

/// Runs the Fig. 5 study.
pub fn compute(
    ctx: &Context<'_>,
    spec: &StepResponseSpec,
) -> Result<StepResponseResult, StudyError> {
    let f = &ctx.experiment.file;
    let base = ctx.device()?;
    let f_plate = modes(ctx, &base, &f.grid, 1)?.fundamental().frequency_hz;
    let air = base.air;
    let (l, volume) = (base.orifice.length, base.cavity_volume());
    let amplitude = drive_amplitude(&f.drive, &base);
    let me = |e| ctx.model_error(e);

    let radii: Vec<f64> = spec.orifice_radii_um.iter().map(|r| r * 1e-6).collect();
    let helmholtz_period = |r: f64| -> Result<f64, StudyError> {
        Ok(1.0 / theory::helmholtz_frequency_hz(&air, r, l, volume).map_err(me)?)
    };
    let mut shortest = 1.0 / f_plate;
    let mut longest: f64 = 0.0;
    for &r in &radii {
        let t_h = helmholtz_period(r)?;
        shortest = shortest.min(t_h);
        longest = longest.max(spec.helmholtz_periods * t_h);
        if let Some(tau) = theory::puff_time_constant(&air, r, l, volume).map_err(me)? {
            longest = longest.max(spec.puff_time_constants * tau);
        }
    }
    let duration = spec.duration_us.map_or(longest, |us| us * 1e-6);
    let cfg = config(
        &f.grid,
        shortest / f.grid.steps_per_period as f64,
        Environment::Coupled,
        ctx.cavity_process()?,
    );
    let steps = (duration / cfg.dt).round().max(1.0) as usize;
    let stride = (steps + 1).div_ceil(spec.max_points).max(1);
    let runs = Runs {
        ctx,
        spec,
        drive: waveform(&f.drive, amplitude, 0.0),
        base: base.clone(),
        cfg,
        duration,
        stride,
    };

    let results = par_map(ctx, &radii, |&radius| runs.run(radius))?;
    let largest = radii.iter().cloned().fold(0.0, f64::max);
    let largest_radius = (largest, helmholtz_period(largest)?);
    Ok(StepResponseResult {
        amplitude,
        piezo_thickness: base.piezo.thickness,
        diaphragm_thickness: base.diaphragm.thickness,
        damping: base.diaphragm.damping,
        plate_frequency_hz: f_plate,
        dt: cfg.dt,
        duration,
        steps,
        stride,
        largest_radius,
        eq20_threshold_radius: theory::helmholtz_threshold_radius(&air, l, volume).map_err(me)?,
        exact_threshold_radius: threshold_radius(&air, l, volume).map_err(me)?,
        velocity_optimal_radius: theory::optimal_orifice_radius_with_factor(
            &air,
            l,
            volume,
            theory::PAPER_CORRECTION_FACTOR,
        )
        .map_err(me)?,
        radii: results,
    })
}

impl Runs<'_> {
    /// One run at `radius` (m), measured on the full-rate stream ([`StepRecord`]).
    fn run(&self, radius: f64) -> Result<RadiusRun, StudyError> {
        let me = |e| self.ctx.model_error(e);
        let mut device = self.base.clone();
        device.orifice.radius = radius;
        let mut actuator = Actuator::new(device.clone(), self.cfg).map_err(me)?;
        let mut record = StepRecord::new(radius, self.stride, self.spec.puff_level, LOBE_FLOOR);
        record.push(0.0, actuator.sample().jet_velocity);
        actuator
            .run_cancellable(
                &self.drive,
                self.duration,
                &mut |s: &Sample, _: &Actuator| record.push(s.time, s.jet_velocity),
                &|| self.ctx.cancelled(),
            )
            .map_err(me)?;
        let puff = record.puff;
        let air = device.air;
        let (l, volume) = (device.orifice.length, device.cavity_volume());
        let oscillates = puff.oscillates(self.spec.criterion);
        let oscillation = match record.oscillation() {
            Some(m) if oscillates => {
                Some(compare_oscillation(&air, radius, l, volume, m).map_err(me)?)
            }
            _ => None,
        };
        let mut device_warnings: Vec<String> =
            device.warnings().into_iter().map(|w| w.message).collect();
        if record.rise_truncated() {
            device_warnings.push(format!(
                "the puff rose through more than {RISE_CAP} time steps: its duration is not measured (raise grid.dt_us)"
            ));
        }
        Ok(RadiusRun {
            radius,
            puff_duration: record.puff_duration(),
            outflow_volume: record.outflow,
            inflow_volume: record.inflow,
            points: record.points,
            puff,
            damping_ratio: theory::damping_ratio(&air, radius, l, volume).map_err(me)?,
            oscillates,
            oscillation,
            evaluations_per_step: actuator.evaluations_per_step(),
            device_warnings,
        })
    }
}

/// A measured oscillation (α, λ, lobes) with Eq. 21 and the exact resonator seeded
/// from it.
fn compare_oscillation(
    air: &Air,
    radius: f64,
    l: f64,
    volume: f64,
    (alpha, lambda, lobes): (f64, f64, usize),
) -> crate::error::Result<Oscillation> {
    let eq21 = theory::damped_helmholtz_oscillation(air, radius, l, volume)?;
    let exact = eq21.and_then(|o| {
        oscillating_root(
            air,
            radius,
            l,
            volume,
            Complex::new(-o.decay_rate, o.angular_frequency),
        )
    });
    let womersley = exact
        .zip(eq21)
        .map(|(e, _)| radius * (e.im / air.kinematic_viscosity).sqrt());
    Ok(Oscillation {
        angular_frequency: alpha,
        decay_rate: lambda,
        lobes,
        eq21,
        exact,
        womersley,
    })
}

/// Lobes smaller than this fraction of Ū_max are not used to measure the oscillation:
/// the history there is at the level of the pressure iteration's tolerance.
const LOBE_FLOOR: f64 = 1e-6;
