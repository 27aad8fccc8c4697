//! The work of the frequency-response study: one coupled run per swept frequency
//! (settling from the slowest free decay, then the measured periods, at the Δt that
//! resolves the drive and both oscillators), the golden-section refinements of the two
//! peaks, the linearity and settling checks, and the linearised models on the fine
//! grid. Refinements and checks are counted at the faster oscillator, where the
//! peaks are. Δt is judged against plate mode 1, the Helmholtz period, the orifice's
//! viscous time and the fastest drive.

use super::compute::resonator;
use crate::experiment::estimate::{
    Estimate, LINEAR_RESPONSE_NODE3_S, MODAL_NODE_S, TimeScales, golden_evaluations, plate_mode,
    step_seconds, time_step,
};
use crate::experiment::spec::{ExperimentFile, FrequencyResponseSpec};
use crate::model::actuator::Environment;
use crate::model::device::Device;
use std::f64::consts::PI;

/// The frequency-response estimate.
pub fn estimate(file: &ExperimentFile, device: &Device, spec: &FrequencyResponseSpec) -> Estimate {
    let mut e = Estimate::default();
    let g = &file.grid;
    let (Some(mode), Ok(res)) = (plate_mode(device, g.diaphragm_nodes), resonator(device)) else {
        return e;
    };
    let f_n = mode.frequency_hz;
    let slowest = (mode.damping_ratio * 2.0 * PI * f_n).min(res.decay);
    let settle = spec.settle_e_folds / slowest;
    let f_fast = f_n.max(res.eq13_hz);
    let range = &spec.frequency_hz;
    let mut scales = TimeScales::of_plate(&mode);
    scales.add_gas(
        &device.air,
        device.orifice.radius,
        device.orifice.length,
        device.cavity_volume(),
        "",
    );
    scales.add_drive(range.to, " at frequency_response.frequency_hz.to");
    // As `Runs::config_at`: the file's Δt, or the drive and both oscillators resolved.
    let dt_at = |hz: f64| time_step(file, 1.0 / (g.steps_per_period as f64 * hz.max(f_fast)));
    let (dt_fast, dt_field) = dt_at(range.to);
    e.check_dt(dt_field, dt_fast, &scales);
    e.drivers_are(&[
        dt_field,
        "frequency_response.frequency_hz.points",
        "frequency_response.settle_e_folds",
        "frequency_response.periods",
        "grid.orifice_nodes",
    ]);
    let periods = spec.periods as f64;
    let steps_at = |hz: f64, settle: f64| (settle + periods / hz) / dt_at(hz).0;
    let step_s = step_seconds(Environment::Coupled, g.diaphragm_nodes, g.orifice_nodes);
    let freqs = range.values();
    let n = freqs.len() as f64;
    let mean = freqs.iter().map(|&hz| steps_at(hz, settle)).sum::<f64>() / n;
    e.runs("coupled sweep runs", n, mean, step_s);
    let ratio = if range.log {
        (range.to / range.from).powf(1.0 / (n - 1.0).max(1.0))
    } else {
        1.0 + (range.to - range.from) / (n - 1.0).max(1.0) / f_fast
    };
    let width = f_fast * (ratio - 1.0 / ratio);
    let refinements = 2.0 * golden_evaluations(width, spec.peak_tolerance_hz);
    e.runs(
        "peak refinements",
        refinements,
        steps_at(f_fast, settle),
        step_s,
    );
    e.runs("linearity runs", 2.0, steps_at(f_fast, settle), step_s);
    if spec.settle_check_factor > 1.0 {
        let longer = settle * spec.settle_check_factor;
        e.runs("settling checks", 2.0, steps_at(f_fast, settle), step_s);
        e.runs(
            "longer settling checks",
            2.0,
            steps_at(f_fast, longer),
            step_s,
        );
    }
    let fine = 8.0 * n;
    let nd = g.diaphragm_nodes as f64;
    let linear_s = LINEAR_RESPONSE_NODE3_S * nd * nd * nd;
    let fine_golden = 5.0 * golden_evaluations(2.0 * width / 8.0, 1e-3 * spec.peak_tolerance_hz);
    e.work("linearised responses", 3.0 * fine + fine_golden, linear_s);
    e.work("modal analysis", 1.0, MODAL_NODE_S * nd);
    // As the progress the study reports: 9 per sweep point, the refinements, 6 more.
    let evaluations = ((0.3 * f_n / spec.peak_tolerance_hz).ln() / 0.48).ceil() + 2.0;
    e.set_progress(9.0 * n + 2.0 * evaluations.max(0.0) + 6.0);
    e
}
