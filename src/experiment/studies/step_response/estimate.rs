//! The work of the Fig. 5 study: one coupled run per radius of the duration `compute`
//! chooses, at its time step; memory: each radius's plotted series (≤ `max_points`)
//! and, at most, the rise candidates (`stream::RISE_CAP`) of the runs in parallel. Δt
//! is judged against plate mode 1 and every radius's Helmholtz period and viscous time;
//! an explicit `duration_us` against the same scales and the puff time constants.

use super::stream::{RISE_CANDIDATE_BYTES, RISE_CAP};
use crate::experiment::estimate::{
    Estimate, GasStudy, MODAL_NODE_S, SAMPLE_BYTES, TimeScales, number, step_seconds, time_step,
};
use crate::experiment::spec::{ExperimentFile, StepResponseSpec};
use crate::model::actuator::Environment;
use crate::model::device::Device;
use crate::theory;

/// The Fig. 5 estimate.
pub fn estimate(file: &ExperimentFile, device: &Device, spec: &StepResponseSpec) -> Estimate {
    let mut e = Estimate::default();
    let g = &file.grid;
    let Some(GasStudy {
        mode,
        air,
        length: l,
        volume,
    }) = GasStudy::of(file, device)
    else {
        return e;
    };
    let mut scales = TimeScales::of_plate(&mode);
    // As `compute`: Δt from the shortest of the plate's and the radii's Helmholtz
    // periods, the duration from the longest puff time constant or Helmholtz periods.
    let mut shortest = 1.0 / mode.frequency_hz;
    let mut longest: f64 = 0.0;
    for &r_um in &spec.orifice_radii_um {
        let r = r_um * 1e-6;
        let at = format!(" at R_o = {} µm", number(r_um));
        let t_h = scales.add_gas(&air, r, l, volume, &at);
        shortest = shortest.min(t_h);
        longest = longest.max(spec.helmholtz_periods * t_h);
        if let Ok(Some(tau)) = theory::puff_time_constant(&air, r, l, volume) {
            longest = longest.max(spec.puff_time_constants * tau);
        }
    }
    let (dt, dt_field) = time_step(file, shortest / g.steps_per_period as f64);
    e.check_dt(dt_field, dt, &scales);
    let duration = match spec.duration_us {
        Some(us) => {
            e.check_duration("step_response.duration_us", us * 1e-6, &scales);
            e.driver("step_response.duration_us");
            us * 1e-6
        }
        None => {
            e.driver("step_response.puff_time_constants");
            e.driver("step_response.helmholtz_periods");
            longest
        }
    };
    e.drivers_are(&[
        dt_field,
        "step_response.orifice_radii_um",
        "grid.orifice_nodes",
        "step_response.max_points",
    ]);
    let steps = (duration / dt).round().max(1.0);
    let radii = spec.orifice_radii_um.len() as f64;
    let step_s = step_seconds(Environment::Coupled, g.diaphragm_nodes, g.orifice_nodes);
    e.runs("coupled runs (one per radius)", radii, steps, step_s);
    let stride = ((steps + 1.0) / spec.max_points as f64).ceil().max(1.0);
    e.record(
        "plotted samples",
        radii * ((steps + 1.0) / stride).ceil(),
        SAMPLE_BYTES,
    );
    // Rise candidates live as long as their run: as many at once as runs in parallel.
    let at_once = radii.min(rayon::current_num_threads() as f64);
    e.record(
        "rise candidates at most",
        at_once * steps.min(RISE_CAP as f64),
        RISE_CANDIDATE_BYTES,
    );
    let n = g.diaphragm_nodes as f64;
    e.work("modal analysis", 1.0, MODAL_NODE_S * n);
    e.set_progress(radii);
    e
}
