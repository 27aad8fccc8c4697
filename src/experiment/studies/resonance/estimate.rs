//! The work of the Fig. 2 study: one vacuum run per sweep point (settling, then the
//! measured periods), the two golden-section refinements, the ring-down, and the dense
//! modal analysis; Δt against the plate's mode 1 and the fastest swept drive.

use crate::experiment::estimate::{
    Estimate, MODAL_NODE_S, TimeScales, plate_mode, step_seconds, time_step,
};
use crate::experiment::spec::{ExperimentFile, ResonanceSpec};
use crate::model::actuator::Environment;
use crate::model::device::Device;
use std::f64::consts::PI;

/// Golden-section evaluations of the two refinements: ~2·log_φ(range/tol), the count
/// the progress bar runs to.
fn refinement_evaluations(spec: &ResonanceSpec) -> f64 {
    let per_peak = ((spec.sweep_hz.to - spec.sweep_hz.from) / spec.peak_tolerance_hz)
        .log(1.618)
        .ceil();
    2.0 * if per_peak.is_finite() {
        per_peak.max(0.0)
    } else {
        0.0
    }
}

/// The Fig. 2 estimate.
pub fn estimate(file: &ExperimentFile, device: &Device, spec: &ResonanceSpec) -> Estimate {
    let mut e = Estimate::default();
    let g = &file.grid;
    let Some(mode) = plate_mode(device, g.diaphragm_nodes) else {
        return e;
    };
    let f_n = mode.frequency_hz;
    let mut scales = TimeScales::of_plate(&mode);
    scales.add_drive(spec.sweep_hz.to, " at resonance.sweep_hz.to");
    let (dt, dt_field) = time_step(file, 1.0 / (f_n * g.steps_per_period as f64));
    e.check_dt(dt_field, dt, &scales);
    e.drivers_are(&[
        dt_field,
        "resonance.sweep_hz.points",
        "resonance.periods",
        "grid.diaphragm_nodes",
    ]);
    // As `compute`: settle for e^-12 of the slowest decay, then `periods` periods.
    let settle = 12.0 / (mode.damping_ratio * 2.0 * PI * f_n).max(1e-3 * f_n);
    let periods = spec.periods as f64;
    let step_s = step_seconds(Environment::Vacuum, g.diaphragm_nodes, 0);
    let freqs = spec.sweep_hz.values();
    let mean_steps = freqs
        .iter()
        .map(|hz| (settle + periods / hz) / dt)
        .sum::<f64>()
        / freqs.len() as f64;
    e.runs("sweep points", freqs.len() as f64, mean_steps, step_s);
    let refinements = refinement_evaluations(spec);
    e.runs(
        "peak refinements",
        refinements,
        (settle + periods / f_n) / dt,
        step_s,
    );
    e.runs("ring-down", 1.0, 5.5 / f_n / dt, step_s);
    let n = g.diaphragm_nodes as f64;
    e.work("modal analysis", 1.0, MODAL_NODE_S * n);
    e.set_progress(freqs.len() as f64 + refinements + 1.0);
    e
}
