//! What a tolerance study measures of one device: the cheap metrics by modal analysis and
//! theory, and the puff by the coupled model under a voltage step.
//!
//! * f₁: the plate's fundamental mode on the study's grid ([`fundamental_mode`]);
//! * ζ: the damping ratio of the cavity–orifice oscillator of Eqs. 17/19,
//!   ζ = (3ν/R_o²)/√(3πR_o²kT/(4lV)) ([`theory::damping_ratio`]); ζ ≥ 1 is Eq. 20;
//! * R_o/R_Eq.20, with R_Eq.20 = (12ν²lV/(πkT))^(1/6) the threshold radius of Eq. 20, and
//!   its reciprocal the Helmholtz margin R_Eq.20/R_o, ≥ 1 when the orifice is at or below
//!   the threshold (no Helmholtz oscillation: the sense of a requirement
//!   `helmholtz_margin >= 1`). The margin equals ζ^(1/3), since ζ ∝ R_o⁻³ and ζ = 1 at
//!   R_Eq.20;
//! * the puff ([`PuffShape`]): peak Ū, the smallest Ū after the peak (≥ 0: no inflow), and
//!   the puff duration, step to Ū = Ū_peak/e — the design study's measures.
//!
//! A run that diverges returns its [`ModelError`]: the caller counts the sample as failed
//! with its parameters ([`uq::runner`](crate::uq::runner) does), never drops it.

use crate::analysis::puff::PuffShape;
use crate::error::{ModelError, Result};
use crate::model::actuator::{Actuator, Sample, SimulationConfig};
use crate::model::device::Device;
use crate::model::drive::Waveform;
use crate::model::modal::fundamental_mode;
use crate::model::plate::Plate;
use crate::theory;

/// The coupled run of each sample: a step of `amplitude` V at t = 0, held for `duration`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StepRun {
    /// Step amplitude, V.
    pub amplitude: f64,
    /// Time step, s.
    pub dt: f64,
    /// Simulated time, s.
    pub duration: f64,
    /// Radial nodes of the plate.
    pub diaphragm_nodes: usize,
    /// Radial nodes of the orifice.
    pub orifice_nodes: usize,
}

/// The puff under the step.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PuffMetrics {
    /// Largest jet velocity Ū, m/s.
    pub peak_jet_velocity: f64,
    /// Its time after the step, s.
    pub peak_time: f64,
    /// Smallest Ū after the peak, m/s (< 0: inflow).
    pub min_jet_velocity_after_peak: f64,
    /// Step to Ū = Ū_peak/e after the peak, s (None: not reached within the run).
    pub puff_duration: Option<f64>,
}

/// Every metric of one device.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DeviceMetrics {
    /// Fundamental plate frequency f₁, Hz.
    pub f1_hz: f64,
    /// ζ of Eq. 19.
    pub damping_ratio: f64,
    /// R_o / R_Eq.20 (Eq. 20's threshold radius).
    pub threshold_radius_ratio: f64,
    /// The puff (None when only the cheap metrics were asked for).
    pub puff: Option<PuffMetrics>,
}

/// A metric by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Metric {
    /// f₁, Hz.
    F1,
    /// ζ of Eq. 19.
    DampingRatio,
    /// R_o / R_Eq.20.
    ThresholdRadiusRatio,
    /// R_Eq.20 / R_o (≥ 1: no Helmholtz oscillation).
    HelmholtzMargin,
    /// Peak Ū, m/s.
    PeakJetVelocity,
    /// Smallest Ū after the peak, m/s.
    MinJetVelocityAfterPeak,
    /// Step to Ū = Ū_peak/e, s.
    PuffDuration,
}

impl Metric {
    /// Every metric.
    pub const ALL: [Metric; 7] = [
        Metric::F1,
        Metric::DampingRatio,
        Metric::ThresholdRadiusRatio,
        Metric::HelmholtzMargin,
        Metric::PeakJetVelocity,
        Metric::MinJetVelocityAfterPeak,
        Metric::PuffDuration,
    ];

    /// The canonical key (no unit: values are SI).
    pub fn key(self) -> &'static str {
        match self {
            Metric::F1 => "f1",
            Metric::DampingRatio => "damping_ratio",
            Metric::ThresholdRadiusRatio => "threshold_radius_ratio",
            Metric::HelmholtzMargin => "helmholtz_margin",
            Metric::PeakJetVelocity => "peak_jet_velocity",
            Metric::MinJetVelocityAfterPeak => "min_jet_velocity_after_peak",
            Metric::PuffDuration => "puff_duration",
        }
    }

    /// SI unit.
    pub fn unit(self) -> &'static str {
        match self {
            Metric::F1 => "Hz",
            Metric::DampingRatio | Metric::ThresholdRadiusRatio | Metric::HelmholtzMargin => "-",
            Metric::PeakJetVelocity | Metric::MinJetVelocityAfterPeak => "m/s",
            Metric::PuffDuration => "s",
        }
    }

    /// Whether it needs the coupled run (the others come from modal analysis and theory).
    pub fn needs_simulation(self) -> bool {
        matches!(
            self,
            Metric::PeakJetVelocity | Metric::MinJetVelocityAfterPeak | Metric::PuffDuration
        )
    }

    /// Its value in `m` (None: not measured — no run, or no crossing within it).
    pub fn value(self, m: &DeviceMetrics) -> Option<f64> {
        match self {
            Metric::F1 => Some(m.f1_hz),
            Metric::DampingRatio => Some(m.damping_ratio),
            Metric::ThresholdRadiusRatio => Some(m.threshold_radius_ratio),
            Metric::HelmholtzMargin => Some(1.0 / m.threshold_radius_ratio),
            Metric::PeakJetVelocity => m.puff.map(|p| p.peak_jet_velocity),
            Metric::MinJetVelocityAfterPeak => m.puff.map(|p| p.min_jet_velocity_after_peak),
            Metric::PuffDuration => m.puff.and_then(|p| p.puff_duration),
        }
    }
}

/// f₁, ζ and R_o/R_Eq.20 of `device` on a plate grid of `diaphragm_nodes` nodes.
pub fn modal_metrics(device: &Device, diaphragm_nodes: usize) -> Result<DeviceMetrics> {
    device.validate()?;
    let plate = Plate::new(device.plate_spec(diaphragm_nodes))?;
    let f1_hz = fundamental_mode(&plate)?.frequency_hz;
    let (air, o) = (&device.air, &device.orifice);
    let volume = device.cavity_volume();
    let damping_ratio = theory::damping_ratio(air, o.radius, o.length, volume)?;
    let threshold = theory::helmholtz_threshold_radius(air, o.length, volume)?;
    Ok(DeviceMetrics {
        f1_hz,
        damping_ratio,
        threshold_radius_ratio: o.radius / threshold,
        puff: None,
    })
}

/// Every metric of `device`: [`modal_metrics`] and the puff of the coupled run `run`.
pub fn device_metrics(device: &Device, run: &StepRun) -> Result<DeviceMetrics> {
    let mut metrics = modal_metrics(device, run.diaphragm_nodes)?;
    metrics.puff = Some(step_puff(device, run)?);
    Ok(metrics)
}

/// The puff of `device` under the step of `run`, with the paper's isothermal cavity:
/// the design, tolerance and UQ studies that rank devices by these metrics assume it
/// (a device file's `cavity_process` reaches the studies that simulate one device's
/// motion, not these).
pub fn step_puff(device: &Device, run: &StepRun) -> Result<PuffMetrics> {
    let mut config = SimulationConfig::new(run.dt);
    config.diaphragm_nodes = run.diaphragm_nodes;
    config.orifice_nodes = run.orifice_nodes;
    let mut actuator = Actuator::new(device.clone(), config)?;
    let drive = Waveform::Step {
        amplitude: run.amplitude,
        start: 0.0,
    };
    let mut puff = PuffShape::new();
    actuator.run(&drive, run.duration, &mut |s: &Sample, _: &Actuator| {
        puff.push(s.time, s.jet_velocity)
    })?;
    if !puff.peak.is_finite() {
        return Err(ModelError::InvalidParameter {
            name: "duration",
            value: run.duration,
            allowed: format!("at least one time step ({:e} s)", run.dt),
        });
    }
    Ok(PuffMetrics {
        peak_jet_velocity: puff.peak,
        peak_time: puff.peak_time,
        min_jet_velocity_after_peak: puff.min_after_peak,
        puff_duration: puff.duration,
    })
}
