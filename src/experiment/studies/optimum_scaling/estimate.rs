//! The work of the Figs. 7–8 study: at every scale g and diaphragm variant, one puff
//! run per coarse radius ratio and per golden-section evaluation, each counted at its
//! longest (`puff_peak` stops once the peak is past, usually much sooner), with the
//! time step and duration `objective` gives it. Δt is judged at every g against the
//! plate's mode 1 and the Helmholtz period and viscous time over the searched radii.

use super::compute::{Variant, variants};
use crate::experiment::estimate::{
    Estimate, MODAL_NODE_S, TimeScales, golden_evaluations, number, plate_mode, step_seconds,
    time_step,
};
use crate::experiment::load::build_device;
use crate::experiment::spec::{ExperimentFile, OptimumScalingSpec};
use crate::model::actuator::Environment;
use crate::model::device::Device;
use crate::theory;

/// The Figs. 7–8 estimate.
pub fn estimate(file: &ExperimentFile, _device: &Device, spec: &OptimumScalingSpec) -> Estimate {
    let mut e = Estimate::default();
    let g = &file.grid;
    let variants = variants(spec);
    let dt_field = time_step(file, f64::NAN).1;
    e.drivers_are(&[
        dt_field,
        "optimum_scaling.g_um",
        "optimum_scaling.radius_ratio.points",
        "optimum_scaling.puff_time_constants",
        "grid.orifice_nodes",
    ]);
    let ratios = spec.radius_ratio.values();
    let r = &spec.radius_ratio;
    let spacing = (r.to / r.from).ln() / (r.points.max(2) - 1) as f64;
    let evaluations =
        ratios.len() as f64 + golden_evaluations(2.0 * spacing, spec.radius_tolerance);
    // (runs, steps) of the coupled and the rigid-diaphragm variants.
    let mut totals = [(0.0, 0.0); 2];
    for &g_um in &spec.g_um {
        for &variant in &variants {
            let Some(steps) = scale_steps(file, spec, g_um, variant, &ratios, &mut e) else {
                continue;
            };
            let t = &mut totals[usize::from(variant == Variant::Instantaneous)];
            t.0 += evaluations;
            t.1 += evaluations * steps;
        }
    }
    for ((runs, steps), (what, environment)) in totals.into_iter().zip([
        ("puff runs", Environment::Coupled),
        ("rigid-diaphragm puff runs", Environment::RigidDiaphragm),
    ]) {
        let cost = step_seconds(environment, g.diaphragm_nodes, g.orifice_nodes);
        e.runs(what, runs, steps / f64::max(runs, 1.0), cost);
    }
    let n = g.diaphragm_nodes as f64;
    let analyses = (variants.len() + 1) as f64 * spec.g_um.len() as f64;
    e.work("modal analyses", analyses, MODAL_NODE_S * n);
    e.set_progress((variants.len() * spec.g_um.len()) as f64);
    e
}

/// The most steps of one puff run at scale `g_um` for `variant` over the coarse
/// `ratios` of Eq. 27's radius (as `objective` sets them), with Δt judged there (for
/// the critical-damping variant); None when the scale's device cannot be built.
fn scale_steps(
    file: &ExperimentFile,
    spec: &OptimumScalingSpec,
    g_um: f64,
    variant: Variant,
    ratios: &[f64],
    e: &mut Estimate,
) -> Option<f64> {
    let mut dspec = file.device.clone();
    dspec.g_um = Some(g_um);
    let damping = match variant {
        Variant::Dynamic(factor) => {
            dspec.damping_factor = Some(factor * dspec.damping_factor.unwrap_or(1.0));
            factor.min(1.0)
        }
        Variant::Instantaneous => 1.0,
    };
    let device = build_device(&dspec, file.grid.diaphragm_nodes).ok()?;
    let mode = plate_mode(&device, file.grid.diaphragm_nodes)?;
    let plate_period = 1.0 / mode.frequency_hz;
    let air = device.air;
    let (l, v) = (device.orifice.length, device.cavity_volume());
    let eq27 = theory::optimal_orifice_radius(&air, l, v).ok()?;
    let settle = 5.0 * plate_period / damping;
    let at = format!(" at g = {} µm", number(g_um));
    let mut most: f64 = 0.0;
    for k in ratios {
        let r = k * eq27;
        let mut scales = TimeScales::of_plate(&mode);
        let t_h = scales.add_gas(
            &air,
            r,
            l,
            v,
            &format!("{at}, R_o = {} µm", number(r * 1e6)),
        );
        let (dt, _) = time_step(
            file,
            plate_period.min(t_h) / file.grid.steps_per_period as f64,
        );
        let tau = theory::puff_time_constant(&air, r, l, v)
            .ok()
            .flatten()
            .unwrap_or(t_h);
        let max_time = settle + spec.puff_time_constants * tau.max(t_h);
        most = most.max(max_time / dt);
        if variant == Variant::Dynamic(1.0) && e.problems.is_empty() {
            e.check_dt(time_step(file, f64::NAN).1, dt, &scales);
        }
    }
    Some(most)
}
