//! The Fig. 2 computation: modal analysis of the plate, a time-domain frequency sweep
//! of the plate in vacuum, the velocity and deflection peaks refined by golden section,
//! and the free ring-down of mode 1.

use crate::analysis::frequency_response::{
    ResponsePoint, ResponseSettings, ring_down_frequency, steady_response,
};
use crate::experiment::load::drive_amplitude;
use crate::experiment::spec::ResonanceSpec;
use crate::experiment::studies::common::{config, modes, par_map, refine_max};
use crate::experiment::{Context, StudyError};
use crate::model::actuator::Environment;
use serde::Serialize;
use std::f64::consts::PI;

/// Every number the Fig. 2 study found (SI units).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResonanceResult {
    /// Drive amplitude, V.
    pub amplitude: f64,
    /// Structural damping d of the plate, N·s/m³.
    pub damping: f64,
    /// Time step of the sweep, s.
    pub dt: f64,
    /// Undamped eigenfrequencies of the modes analysed, Hz (mode 1 first).
    pub mode_frequencies_hz: Vec<f64>,
    /// Damping ratio ζ of mode 1.
    pub damping_ratio: f64,
    /// Critical damping of mode 1, N·s/m³.
    pub critical_damping: f64,
    /// Drive frequencies of the sweep, Hz.
    pub frequencies_hz: Vec<f64>,
    /// Steady volume-velocity amplitude at each, m³/s.
    pub volume_rates: Vec<f64>,
    /// Steady centre-deflection amplitude at each, m.
    pub centre_deflections: Vec<f64>,
    /// Refined velocity-response peak: frequency (Hz) and volume-velocity amplitude (m³/s).
    pub velocity_peak: (f64, f64),
    /// Refined deflection-response peak: frequency (Hz) and centre deflection (m).
    pub deflection_peak: (f64, f64),
    /// Frequency of the free ring-down of mode 1, Hz.
    pub ring_down_hz: f64,
}

impl ResonanceResult {
    /// The undamped eigenfrequency of mode 1, Hz.
    pub fn eigenfrequency_hz(&self) -> f64 {
        self.mode_frequencies_hz[0]
    }
}

/// Runs the Fig. 2 study.
pub fn compute(ctx: &Context<'_>, spec: &ResonanceSpec) -> Result<ResonanceResult, StudyError> {
    let f = &ctx.experiment.file;
    let device = ctx.device()?;
    let modal = modes(
        ctx,
        &device,
        &f.grid,
        spec.modes.min(f.grid.diaphragm_nodes - 1),
    )?;
    let mode = modal.fundamental();
    let f_n = mode.frequency_hz;
    let zeta = mode.damping_ratio;
    let amplitude = drive_amplitude(&f.drive, &device);
    let cfg = config(
        &f.grid,
        1.0 / (f_n * f.grid.steps_per_period as f64),
        Environment::Vacuum,
        ctx.cavity_process()?,
    );
    let settings =
        ResponseSettings::for_decay_rate((zeta * 2.0 * PI * f_n).max(1e-3 * f_n), spec.periods);
    let freqs = spec.sweep_hz.values();
    // Progress: sweep points + refinements + ring-down (`estimate.rs` sets the total).
    let response = par_map(ctx, &freqs, |&hz| {
        steady_response(&device, cfg, amplitude, hz, settings, &|| ctx.cancelled())
            .map_err(|e| ctx.model_error(e))
    })?;
    let rates: Vec<f64> = response.iter().map(|p| p.volume_rate).collect();
    let deflections: Vec<f64> = response.iter().map(|p| p.centre_deflection).collect();
    let eval = |hz: f64, pick: fn(&ResponsePoint) -> f64| {
        ctx.progress.advance(1);
        steady_response(&device, cfg, amplitude, hz, settings, &|| ctx.cancelled())
            .map(|p| pick(&p))
    };
    let velocity_peak = refine_max(ctx, &freqs, &rates, spec.peak_tolerance_hz, |hz| {
        eval(hz, |p| p.volume_rate)
    })?;
    let deflection_peak = refine_max(ctx, &freqs, &deflections, spec.peak_tolerance_hz, |hz| {
        eval(hz, |p| p.centre_deflection)
    })?;
    let ring_down_hz = ring_down_frequency(&device, cfg, 4, &|| ctx.cancelled())
        .map_err(|e| ctx.model_error(e))?;
    ctx.progress.advance(1);
    Ok(ResonanceResult {
        amplitude,
        damping: device.diaphragm.damping,
        dt: cfg.dt,
        mode_frequencies_hz: modal.modes.iter().map(|m| m.frequency_hz).collect(),
        damping_ratio: zeta,
        critical_damping: mode.critical_damping,
        frequencies_hz: freqs,
        volume_rates: rates,
        centre_deflections: deflections,
        velocity_peak,
        deflection_peak,
        ring_down_hz,
    })
}
