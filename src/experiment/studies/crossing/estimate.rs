//! The work of the Figs. 3–4 study. Every periodic run is counted at `max_cycles`
//! drive periods (the most it may take; most settle in a few tens), every model as
//! crossing once (the usual case; the bisections' count depends on the result), and a
//! named drive frequency at the plate's eigenfrequency. Δt is judged against plate
//! mode 1, the drive periods and the Helmholtz period and viscous time at the ends of
//! the swept range (not the stiff-cavity model's, whose Helmholtz mode is the
//! incompressible limit it stands for, not a motion to resolve).

use super::compute::CROSSING_REL_TOL;
use crate::experiment::estimate::{
    Estimate, MODAL_NODE_S, TimeScales, golden_evaluations, plate_mode, step_seconds, time_step,
};
use crate::experiment::spec::{
    CrossingParameter, CrossingSpec, ExperimentFile, FrequencySpec, IncompressibleModel,
    NamedFrequency,
};
use crate::model::actuator::Environment;
use crate::model::device::Device;
use crate::model::modal::Mode;
use std::f64::consts::PI;

/// The Figs. 3–4 estimate.
pub fn estimate(file: &ExperimentFile, device: &Device, spec: &CrossingSpec) -> Estimate {
    let mut e = Estimate::default();
    let g = &file.grid;
    let Some(mode) = plate_mode(device, g.diaphragm_nodes) else {
        return e;
    };
    let f_n = mode.frequency_hz;
    let frequency = match file.drive.frequency {
        Some(FrequencySpec::Hz(hz)) => hz,
        _ => f_n,
    };
    let (dt, dt_field) = time_step(file, 1.0 / (frequency * g.steps_per_period as f64));
    e.check_dt(dt_field, dt, &scales(device, &mode, spec, frequency));
    e.drivers_are(&[
        dt_field,
        "crossing.max_cycles",
        "crossing.range_mm.points",
        "grid.orifice_nodes",
        "grid.diaphragm_nodes",
    ]);
    e.bounded_above(
        "every periodic run is counted at crossing.max_cycles; a run stops once its cycles \
         repeat to crossing.cycle_tolerance, most within a few cycles",
    );
    let coupled = step_seconds(Environment::Coupled, g.diaphragm_nodes, g.orifice_nodes);
    let periodic_steps = spec.max_cycles as f64 / (frequency * dt);
    let stiff = spec
        .incompressible
        .contains(&IncompressibleModel::StiffCavity);
    let per_point = 1.0 + f64::from(u8::from(stiff));
    let points = spec.range_mm.points as f64;
    e.runs(
        "coupled periodic runs (sweep)",
        points * per_point,
        periodic_steps,
        coupled,
    );
    let bisection = bisection_evaluations(spec);
    let models = spec.incompressible.len() as f64;
    e.runs(
        "coupled periodic runs (bisections)",
        models * bisection * per_point,
        periodic_steps,
        coupled,
    );
    let alternatives =
        (spec.sensitivity_frequencies.len() + spec.sensitivity_fields_v_per_um.len()) as f64;
    // Per alternative drive: the headline gap, up to 6 widenings of both ends, then the
    // bisection of a ×1.25 bracket.
    let near = 13.0 + (1.25f64.ln() / (1.0 + CROSSING_REL_TOL).ln()).log2().ceil() + 1.0;
    let headline_stiff = spec.headline == IncompressibleModel::StiffCavity;
    e.runs(
        "coupled periodic runs (drive sensitivity)",
        alternatives * near * (1.0 + f64::from(u8::from(headline_stiff))),
        periodic_steps,
        coupled,
    );
    let vacuum = step_seconds(Environment::Vacuum, g.diaphragm_nodes, 0);
    e.runs(
        "vacuum periodic runs",
        1.0 + alternatives,
        periodic_steps,
        vacuum,
    );
    frequency_resolutions(&mut e, file, spec, &mode);
    e.set_progress(points + 1.0 + alternatives + models);
    e
}

/// Plate mode 1, the drive periods and the gas at both ends of the swept range.
fn scales(device: &Device, mode: &Mode, spec: &CrossingSpec, frequency: f64) -> TimeScales {
    let mut scales = TimeScales::of_plate(mode);
    scales.add_drive(frequency, "");
    for f in &spec.sensitivity_frequencies {
        if let FrequencySpec::Hz(hz) = f {
            scales.add_drive(*hz, " (crossing.sensitivity_frequencies)");
        }
    }
    for (x_mm, end) in [
        (spec.range_mm.from, "crossing.range_mm.from"),
        (spec.range_mm.to, "crossing.range_mm.to"),
    ] {
        let mut d = device.clone();
        match spec.parameter {
            CrossingParameter::OrificeRadius => d.orifice.radius = x_mm * 1e-3,
            CrossingParameter::CavityHeight => d.cavity_height = x_mm * 1e-3,
        }
        scales.add_gas(
            &d.air,
            d.orifice.radius,
            d.orifice.length,
            d.cavity_volume(),
            &format!(" at {end}"),
        );
    }
    scales
}

/// Evaluations of one bisection: from one grid interval (the widest, relative) down to
/// `CROSSING_REL_TOL` in log x, plus its first end.
fn bisection_evaluations(spec: &CrossingSpec) -> f64 {
    let r = &spec.range_mm;
    let n = (r.points.max(2) - 1) as f64;
    let ratio = if r.log {
        (r.to / r.from).powf(1.0 / n)
    } else {
        (r.from + (r.to - r.from) / n) / r.from
    };
    let halvings = (ratio.ln() / (1.0 + CROSSING_REL_TOL).ln()).log2().ceil();
    if halvings.is_finite() {
        halvings.max(0.0) + 1.0
    } else {
        1.0
    }
}

/// The modal analyses of every resolved frequency and, for a deflection-peak
/// drive, its golden-section search of vacuum responses.
fn frequency_resolutions(
    e: &mut Estimate,
    file: &ExperimentFile,
    spec: &CrossingSpec,
    mode: &Mode,
) {
    let g = &file.grid;
    let f_n = mode.frequency_hz;
    let named = std::iter::once(file.drive.frequency.unwrap_or(FrequencySpec::Hz(f_n)))
        .chain(spec.sensitivity_frequencies.iter().copied());
    let mut resolutions = 0.0;
    let mut peaks = 0.0;
    for f in named {
        resolutions += 1.0;
        if f == FrequencySpec::Named(NamedFrequency::DeflectionPeak) {
            peaks += 1.0;
        }
    }
    let n = g.diaphragm_nodes as f64;
    e.work("modal analyses", resolutions, MODAL_NODE_S * n);
    // As `resolve_frequency`: settle e^-12 of the plate's decay, 4 periods, Δt = T₁/spp.
    let decay = (mode.damping_ratio * 2.0 * PI * f_n).max(1e-3 * f_n);
    let (dt, _) = time_step(file, 1.0 / (f_n * g.steps_per_period as f64));
    e.runs(
        "vacuum responses (deflection peak)",
        peaks * golden_evaluations(0.55 * f_n, 1e-4 * f_n),
        (12.0 / decay + 4.0 / f_n) / dt,
        step_seconds(Environment::Vacuum, g.diaphragm_nodes, 0),
    );
}
