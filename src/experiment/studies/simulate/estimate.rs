//! The work of a `simulate` study: one coupled run of `cycles` periods, `duration_ms`,
//! or (until periodic) at most `max_cycles` periods, at the Δt `compute` takes (the
//! file's, or the sine's / pulse's / plate mode 1's period over `steps_per_period`);
//! the recorded series is bounded by `max_points` (the decimation keeps < 2×) and the
//! last period at every step plus `cfd_samples` profiles. A named drive frequency is
//! counted at the plate's eigenfrequency (the deflection peak is below it, so Δt is
//! not underestimated); its golden-section search is not counted (a few vacuum runs).

use crate::experiment::estimate::{Estimate, TimeScales, plate_mode, step_seconds, time_step};
use crate::experiment::spec::{ExperimentFile, SimulateSpec, WaveformKind};
use crate::model::actuator::{Environment, Sample};
use crate::model::device::Device;

/// The simulate estimate.
pub fn estimate(file: &ExperimentFile, device: &Device, spec: &SimulateSpec) -> Estimate {
    let mut e = Estimate::default();
    let g = &file.grid;
    let dr = &file.drive;
    let Some(mode) = plate_mode(device, g.diaphragm_nodes) else {
        return e;
    };
    let f_n = mode.frequency_hz;
    let frequency = match (dr.waveform, dr.frequency) {
        (
            WaveformKind::Sine | WaveformKind::Square | WaveformKind::Burst,
            Some(crate::experiment::spec::FrequencySpec::Hz(hz)),
        ) => Some(hz),
        (WaveformKind::Sine | WaveformKind::Square | WaveformKind::Burst, _) => Some(f_n),
        _ => None,
    };
    let period = match dr.waveform {
        WaveformKind::Sine | WaveformKind::Square => frequency.map(|hz| 1.0 / hz),
        WaveformKind::Burst => dr.burst_period_ms.map(|ms| ms * 1e-3),
        WaveformKind::PulseTrain => dr.pulse_period_us.map(|us| us * 1e-6),
        _ => None,
    };
    let resolved = frequency.map(|hz| 1.0 / hz).or(period).unwrap_or(1.0 / f_n);
    let (dt, dt_field) = time_step(file, resolved / g.steps_per_period as f64);
    let mut scales = TimeScales::default();
    scales.add_plate(&mode);
    scales.add_gas(
        &device.air,
        device.orifice.radius,
        device.orifice.length,
        device.cavity_volume(),
        "",
    );
    if let Some(hz) = frequency {
        scales.add_drive(hz, " at drive.frequency");
    }
    e.check_dt(dt_field, dt, &scales);
    let (duration, field) = match (spec.duration_ms, spec.cycles, period) {
        (Some(ms), _, _) => (ms * 1e-3, "simulate.duration_ms"),
        (None, Some(n), Some(t)) => (f64::from(n) * t, "simulate.cycles"),
        (None, None, Some(t)) => (f64::from(spec.max_cycles) * t, "simulate.max_cycles"),
        _ => (0.0, "simulate.duration_ms"),
    };
    e.check_duration(field, duration, &scales);
    for f in [
        dt_field,
        field,
        "grid.diaphragm_nodes",
        "grid.orifice_nodes",
    ] {
        e.driver(f);
    }
    let steps = duration / dt;
    e.runs(
        "coupled run",
        1.0,
        steps,
        step_seconds(Environment::Coupled, g.diaphragm_nodes, g.orifice_nodes),
    );
    let sample = std::mem::size_of::<Sample>() as f64;
    e.record(
        "decimated time series",
        2.0 * spec.max_points as f64,
        sample,
    );
    let period_steps = period.map_or(0.0, |t| t / dt);
    e.record("last period at every step (t, Ū)", period_steps, 16.0);
    e.record(
        "outlet profiles of the export",
        spec.cfd_samples as f64,
        8.0 * g.orifice_nodes as f64,
    );
    e.set_progress(1.0);
    e
}
