//! The `simulate` headline numbers: the cycle metrics of the last period, Holman et
//! al.'s formation verdict (1 = a jet forms), the periodic-state criterion, the
//! extremes of the run, the PZT's capacitances and the energy budget.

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
    out.extend(energy_quantities(r).into_iter().map(|(n, v, u)| q(n, v, u)));
    out
}

/// The PZT's capacitances, and the energy budget of the last period (of the whole run
/// without a period) with its powers, efficiencies and the closure of the whole chain.
fn energy_quantities(r: &SimulateResult) -> Vec<(&'static str, f64, &'static str)> {
    let c = &r.capacitances;
    let mut out = vec![
        ("pzt_capacitance_free_nf", c.free * 1e9, "nF"),
        (
            "pzt_capacitance_dielectric_nf",
            c.laterally_clamped * 1e9,
            "nF",
        ),
        ("pzt_capacitance_effective_nf", c.effective * 1e9, "nF"),
    ];
    let last = r.run.period_energy.last();
    let Some(b) = last.map(|p| p.budget).or(r.run.energy) else {
        return out;
    };
    let uj = |x: f64| x * 1e6;
    out.extend([
        ("energy_electrical_uj", uj(b.electrical_input()), "µJ"),
        ("energy_dielectric_loss_uj", uj(b.dielectric_loss), "µJ"),
        ("energy_piezo_work_uj", uj(b.piezo_work), "µJ"),
        ("energy_damping_uj", uj(b.plate_damping), "µJ"),
        ("energy_gas_work_uj", uj(b.gas_work), "µJ"),
        (
            "energy_orifice_dissipation_uj",
            uj(b.orifice_dissipation),
            "µJ",
        ),
        ("energy_jet_kinetic_out_uj", uj(b.jet_kinetic_out), "µJ"),
        ("energy_jet_kinetic_net_uj", uj(b.jet_kinetic), "µJ"),
        (
            "efficiency_electromechanical",
            b.electromechanical_efficiency(),
            "-",
        ),
        ("efficiency_overall", b.overall_efficiency(), "-"),
        (
            "energy_closure_relative",
            b.closures().total / b.electrical_input(),
            "-",
        ),
    ]);
    if let (Some(p), Some(period)) = (last, r.period_s) {
        out.extend([
            (
                "electrical_power_mw",
                b.electrical_input() / period * 1e3,
                "mW",
            ),
            ("jet_power_mw", b.jet_kinetic_out / period * 1e3, "mW"),
            ("peak_charge_uc", p.peak_charge * 1e6, "µC"),
            ("peak_current_ma", p.peak_current * 1e3, "mA"),
            ("rms_current_ma", p.rms_current * 1e3, "mA"),
        ]);
    }
    out
}
