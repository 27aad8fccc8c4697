//! The `simulate` headline numbers: the cycle metrics of the last period, Holman et
//! al.'s formation verdict (1 = a jet forms), the periodic-state criterion, and the
//! extremes of the run.

use super::SimulateResult;
use crate::experiment::spec::{ExperimentFile, SimulateSpec};
use crate::output::results::Quantity;

/// The quantities.
pub fn quantities(f: &ExperimentFile, _: &SimulateSpec, r: &SimulateResult) -> Vec<Quantity> {
    let id = &f.id;
    let q = |name: &str, v: f64, unit: &str| Quantity::new(format!("{id}.{name}"), v, unit);
    let s = &r.run.series;
    let max = s
        .iter()
        .map(|x| x.jet_velocity)
        .fold(f64::NEG_INFINITY, f64::max);
    let min = s
        .iter()
        .map(|x| x.jet_velocity)
        .fold(f64::INFINITY, f64::min);
    let mut out = vec![
        q("run_peak_velocity_m_per_s", max, "m/s"),
        q("run_min_velocity_m_per_s", min, "m/s"),
        q("steps", r.run.steps as f64, "-"),
        q("dt_us", r.dt_s * 1e6, "µs"),
        q("plate_mode1_hz", r.plate_hz, "Hz"),
    ];
    if let Some(hz) = r.helmholtz_hz {
        out.push(q("helmholtz_hz", hz, "Hz"));
    }
    if let Some(hz) = r.frequency_hz {
        out.push(q("drive_frequency_hz", hz, "Hz"));
    }
    if let Some(converged) = r.run.converged {
        out.push(q("periodic", f64::from(u8::from(converged)), "1 = yes"));
    }
    if r.run.cycles > 0 {
        out.push(q("cycles", f64::from(r.run.cycles), "-"));
    }
    if let Some(change) = r.last_change {
        out.push(q("last_cycle_change", change, "-"));
    }
    if let Some(m) = &r.metrics {
        out.extend([
            q("peak_velocity_m_per_s", m.peak_velocity, "m/s"),
            q("min_velocity_m_per_s", m.min_velocity, "m/s"),
            q("rms_velocity_m_per_s", m.rms_velocity, "m/s"),
            q("momentum_flux_per_area_pa", m.momentum_flux_per_area, "Pa"),
            q("momentum_flux_n", m.momentum_flux, "N"),
            q("stroke_length_mm", m.stroke_length * 1e3, "mm"),
            q("stroke_velocity_m_per_s", m.stroke_velocity, "m/s"),
            q("reynolds", m.reynolds, "-"),
            q("stokes", m.stokes, "-"),
            q("stroke_ratio", m.stroke_ratio, "-"),
            q("inverse_strouhal", m.inverse_strouhal, "-"),
            q("jet_forms", f64::from(u8::from(m.jet_forms)), "1 = yes"),
        ]);
    }
    if let Some(flux) = r.momentum_flux_per_area_profile {
        out.push(q("momentum_flux_per_area_profile_pa", flux, "Pa"));
    }
    out
}
