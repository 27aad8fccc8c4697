//! The work of the Fig. 6 study: the sweep's runs (every radius in both environments)
//! and the bisections' (each counted at its bracket's halvings and check, every run at
//! its full duration: a bisection run that decides early stops sooner). Δt is judged
//! against plate mode 1 and the Helmholtz period and viscous time at the ends of the
//! swept radii.

use super::compute::{Plan, Setting, criteria};
use crate::experiment::estimate::{
    Estimate, GasStudy, MODAL_NODE_S, TimeScales, step_seconds, time_step,
};
use crate::experiment::spec::{ExperimentFile, HelmholtzThresholdSpec};
use crate::model::actuator::Environment;
use crate::model::device::Device;
use crate::theory;

/// The Fig. 6 estimate.
pub fn estimate(file: &ExperimentFile, device: &Device, spec: &HelmholtzThresholdSpec) -> Estimate {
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
    let Some(t_h20) = theory::helmholtz_threshold_radius(&air, l, volume)
        .and_then(|r| theory::helmholtz_frequency_hz(&air, r, l, volume))
        .ok()
        .map(|f| 1.0 / f)
    else {
        return e;
    };
    let plate_period = 1.0 / mode.frequency_hz;
    let head = Setting {
        environment: Environment::Coupled,
        periods: spec.helmholtz_periods,
        steps_per_period: g.steps_per_period,
    };
    let plan = Plan::new(spec, head, &criteria(spec));
    let mut scales = TimeScales::of_plate(&mode);
    if let (Some(lo), Some(hi)) = (plan.radii.first(), plan.radii.last()) {
        for (r_um, at) in [
            (lo, " at the smallest radius"),
            (hi, " at the largest radius"),
        ] {
            scales.add_gas(&air, r_um * 1e-6, l, volume, at);
        }
    }
    let (dt, dt_field) = time_step(file, plate_period / g.steps_per_period as f64);
    e.check_dt(dt_field, dt, &scales);
    e.drivers_are(&[
        dt_field,
        "helmholtz_threshold.orifice_radius_um.points",
        "helmholtz_threshold.zoom_radius_um.points",
        "helmholtz_threshold.helmholtz_periods",
        "helmholtz_threshold.sensitivity_steps_per_period",
        "grid.orifice_nodes",
    ]);
    // As `Runner::config`: the file's Δt, or a sensitivity run's own T₁/spp.
    let steps = |s: &Setting| {
        let dt = if s.steps_per_period == g.steps_per_period {
            dt
        } else {
            plate_period / s.steps_per_period as f64
        };
        (s.periods * t_h20 / dt).round()
    };
    let cost = |s: &Setting| step_seconds(s.environment, g.diaphragm_nodes, g.orifice_nodes);
    let per_bisection = plan.per_bisection(spec);
    let sweep = plan.jobs.iter().map(|(_, s)| (*s, 1.0));
    let bisections = plan.tasks.iter().map(|(s, _)| (*s, per_bisection + 1.0));
    for (what, runs) in [
        ("sweep runs", by_setting(sweep)),
        ("bisection runs", by_setting(bisections)),
    ] {
        for (s, count) in runs {
            let what = match s.environment {
                Environment::RigidDiaphragm => format!("{what} (rigid diaphragm)"),
                _ => what.to_string(),
            };
            e.runs(&what, count, steps(&s), cost(&s));
        }
    }
    let n = g.diaphragm_nodes as f64;
    e.work("modal analysis", 1.0, MODAL_NODE_S * n);
    e.set_progress(plan.jobs.len() as f64 + plan.tasks.len() as f64 * (per_bisection + 1.0));
    e.bounded_above(
        "every bisection run is counted at its full duration; a run that sees the \
         criterion decided stops there",
    );
    e
}

/// Run counts summed per setting, in order of first appearance.
fn by_setting(runs: impl Iterator<Item = (Setting, f64)>) -> Vec<(Setting, f64)> {
    let mut out: Vec<(Setting, f64)> = vec![];
    for (s, n) in runs {
        match out.iter_mut().find(|(t, _)| *t == s) {
            Some((_, total)) => *total += n,
            None => out.push((s, n)),
        }
    }
    out
}
