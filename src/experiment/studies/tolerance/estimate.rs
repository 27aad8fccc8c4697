//! The work of a tolerance study, for the estimate hook (`experiment::estimate`):
//! `ToleranceSpec::sample_count` devices at most (the yield sample, N(d + 2) runs of the
//! Saltelli design, 1 + `bisection_steps` re-evaluations of the yield sample by the
//! target search), each one mode-1 analysis and, when a metric needs the puff, one
//! coupled step run; plus the nominal once. Nothing is recorded over time: a run keeps
//! its puff's running peak and minimum ([`PuffShape`](crate::analysis::puff::PuffShape)),
//! so the memory is one record per device (its inputs and metrics) and one Sobol column
//! per metric.
//!
//! The step run is `nominal.rs`'s: for a `[device]` nominal, Δt is the shortest of the
//! plate period 1/f₁, the Helmholtz period 2π/ω_n of Eq. 17 and the puff time constant
//! over `grid.steps_per_period` (or `grid.dt_us`), the duration `duration_time_constants`
//! puff time constants (or `duration_us`); both are judged against the device's time
//! scales. For a `design_file` nominal they are the design study's simulated check of its
//! optimum, known only once the design is solved and the file's folder is known (the
//! hook gets neither): [`estimate`] then counts the runs with no steps and says so, and
//! the caller that has loaded the design passes its run to [`estimate_for_run`].

use crate::analysis::device_metrics::StepRun;
use crate::experiment::estimate::{
    Estimate, MODAL_NODE_S, TimeScales, plate_mode, step_seconds, time_step,
};
use crate::experiment::spec::{ExperimentFile, ToleranceSpec};
use crate::model::actuator::Environment;
use crate::model::device::Device;
use crate::theory;

/// Bytes of one device's record: its d inputs and about ten metrics (f64 each).
fn record_bytes(parameters: usize) -> f64 {
    8.0 * (parameters as f64 + 10.0)
}

/// The tolerance estimate (module docs).
pub fn estimate(file: &ExperimentFile, device: &Device, spec: &ToleranceSpec) -> Estimate {
    if spec.design_file.is_some() {
        let mut e = counts(file, spec, None);
        e.parts.push(
            "steps per device: the design's simulated check, known once the design is solved"
                .into(),
        );
        return e;
    }
    let g = &file.grid;
    let Some(mode) = plate_mode(device, g.diaphragm_nodes) else {
        return counts(file, spec, None);
    };
    let (air, o) = (&device.air, &device.orifice);
    let volume = device.cavity_volume();
    let mut scales = TimeScales::default();
    scales.add_plate(&mode);
    scales.add_gas(air, o.radius, o.length, volume, "");
    // As `nominal::time_scales`: the puff time constant is the slow root of Eq. 17, or
    // the envelope 1/λ = R_o²/(3ν) when the cavity oscillates.
    let envelope = theory::viscous_decay_rate(air, o.radius).map_or(f64::NAN, |l| 1.0 / l);
    let puff = theory::puff_time_constant(air, o.radius, o.length, volume)
        .ok()
        .flatten()
        .unwrap_or(envelope);
    scales.add("puff time constant", puff, false);
    let omega_n = theory::orifice_oscillator_natural_frequency(air, o.radius, o.length, volume)
        .unwrap_or(f64::NAN);
    let shortest = (1.0 / mode.frequency_hz)
        .min(2.0 * std::f64::consts::PI / omega_n)
        .min(puff);
    let (dt, dt_field) = time_step(file, shortest / g.steps_per_period as f64);
    let duration = spec
        .duration_us
        .map_or(spec.duration_time_constants * puff, |us| us * 1e-6);
    let run = StepRun {
        amplitude: 0.0, // not a cost
        dt,
        duration,
        diaphragm_nodes: g.diaphragm_nodes,
        orifice_nodes: g.orifice_nodes,
    };
    let mut e = estimate_for_run(file, spec, &run);
    e.check_dt(dt_field, dt, &scales);
    e.driver(dt_field);
    let field = if spec.duration_us.is_some() {
        "tolerance.duration_us"
    } else {
        "tolerance.duration_time_constants"
    };
    e.check_duration(field, duration, &scales);
    e.driver(field);
    e
}

/// The estimate once the step run of every device is known (a design's check).
pub fn estimate_for_run(file: &ExperimentFile, spec: &ToleranceSpec, run: &StepRun) -> Estimate {
    counts(file, spec, Some(run))
}

/// The devices, their runs and records; no steps without `run`.
fn counts(file: &ExperimentFile, spec: &ToleranceSpec, run: Option<&StepRun>) -> Estimate {
    let mut e = Estimate::default();
    let d = spec.parameters.entries().len();
    let devices = spec.sample_count(d) as f64;
    for field in ["tolerance.samples", "tolerance.indices.base_samples"] {
        e.driver(field);
    }
    if spec.target.is_some() {
        e.driver("tolerance.target.bisection_steps");
    }
    // The nominal's own run, then every device's.
    let total = devices + 1.0;
    let n = file.grid.diaphragm_nodes as f64;
    e.work(
        "mode-1 analyses (subspace iteration)",
        total,
        MODAL_NODE_S * n,
    );
    if spec.simulates() {
        let steps = run.map_or(0.0, |r| (r.duration / r.dt).round().max(1.0));
        let (nd, no) = run.map_or((file.grid.diaphragm_nodes, file.grid.orifice_nodes), |r| {
            (r.diaphragm_nodes, r.orifice_nodes)
        });
        let step_s = step_seconds(Environment::Coupled, nd, no);
        e.runs("coupled step runs (one per device)", total, steps, step_s);
        e.driver("grid.orifice_nodes");
    }
    let saltelli = spec
        .indices
        .map_or(0.0, |i| (i.base_samples * (d + 2)) as f64);
    // The yield sample's records are kept; a Saltelli design's outcomes until its
    // indices are estimated, with one column per metric (and the pass/fail indicator).
    let metrics = spec.metric_keys().len() as f64 + 1.0;
    e.record(
        "device records of the yield sample",
        spec.samples as f64,
        record_bytes(d),
    );
    e.record(
        "device records of the Saltelli design",
        saltelli,
        record_bytes(d),
    );
    e.record("Sobol columns (one per metric)", saltelli * metrics, 16.0);
    e.set_progress(total);
    e
}
