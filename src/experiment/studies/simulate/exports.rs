//! The `simulate` data files, in `<output>/<id>/`: `time_series.csv` (every column of
//! the model's sample, SI, shortest round-trip decimals), `energy_budget.csv` (the
//! energy budget per period, [`ENERGY_HEADER`]) and, when the table asks for
//! it, `cfd/` — the CFD boundary-condition export of the last period
//! ([`crate::output::cfd`]: OpenFOAM `uniformFixedValue` and
//! `timeVaryingMappedFixedValue` plus CSV, jet along +z, outlet plane z = 0).

use super::SimulateResult;
use super::run::Run;
use crate::analysis::energy_budget::EnergyBudget;
use crate::experiment::Export;
use crate::experiment::spec::{ExperimentFile, SimulateSpec};
use crate::output::cfd::{CfdError, CfdOptions, CfdSeries, cfd_files};
use crate::output::csv::format_f64;
use std::fmt::Write;
use std::path::PathBuf;

/// Header of `time_series.csv`, one column per field of the model's sample.
pub const SERIES_HEADER: &str = "t_s,voltage_v,jet_velocity_m_per_s,inlet_velocity_m_per_s,mass_flow_kg_per_s,cavity_pressure_pa,cavity_density_kg_per_m3,centre_deflection_m,mean_deflection_m,swept_volume_m3,swept_volume_rate_m3_per_s";

/// The export directory.
pub fn exports(f: &ExperimentFile, spec: &SimulateSpec, r: &SimulateResult) -> Vec<Export> {
    let mut files = vec![(
        PathBuf::from("time_series.csv"),
        series_csv(f, r).into_bytes(),
    )];
    if let Some(csv) = energy_csv(r) {
        files.push((PathBuf::from("energy_budget.csv"), csv.into_bytes()));
    }
    if spec.cfd_export {
        files.extend(r.cfd.iter().cloned());
    }
    vec![Export {
        dir: f.id.clone(),
        files,
    }]
}

fn series_csv(f: &ExperimentFile, r: &SimulateResult) -> String {
    let mut csv = format!(
        "# {}: {} (device: {}), every {}th step of Δt = {} s\n{SERIES_HEADER}\n",
        f.id,
        f.title,
        r.device.name,
        series_stride(r),
        format_f64(r.dt_s)
    );
    for s in &r.run.series {
        let row = [
            s.time,
            s.voltage,
            s.jet_velocity,
            s.inlet_velocity,
            s.mass_flow,
            s.cavity_pressure,
            s.cavity_density,
            s.centre_deflection,
            s.mean_deflection,
            s.swept_volume,
            s.swept_volume_rate,
        ];
        let cells: Vec<String> = row.iter().map(|v| format_f64(*v)).collect();
        let _ = writeln!(csv, "{}", cells.join(","));
    }
    csv
}

/// Header of `energy_budget.csv`: the period (0 for the whole run from rest), then
/// every term of [`EnergyBudget`] (J; stored energies as their change), the link
/// residuals (J) and the PZT's extremes.
pub const ENERGY_HEADER: &str = "period,supply_j,dielectric_loss_j,switching_loss_j,dielectric_energy_change_j,piezo_work_j,plate_energy_change_j,plate_damping_j,gas_work_j,cavity_energy_change_j,cavity_outflow_j,orifice_inflow_j,orifice_kinetic_energy_change_j,orifice_dissipation_j,orifice_compressibility_work_j,jet_kinetic_j,jet_kinetic_out_j,jet_kinetic_mean_j,closure_electrical_j,closure_plate_j,closure_cavity_j,closure_interface_j,closure_orifice_j,closure_total_j,peak_charge_c,peak_current_a,rms_current_a";

/// The energy budget per period and of the whole run, one row each (None without a
/// meter).
fn energy_csv(r: &SimulateResult) -> Option<String> {
    let total = r.run.energy?;
    let mut csv = format!(
        "# {}: energy budget per period (row 0: the whole run from rest), J\n{ENERGY_HEADER}\n",
        r.device.name
    );
    let mut row = |period: usize, b: &EnergyBudget, extremes: [f64; 3]| {
        let c = b.closures();
        let mut cells = vec![period.to_string()];
        cells.extend(
            [
                b.supply,
                b.dielectric_loss,
                b.switching_loss,
                b.dielectric_energy,
                b.piezo_work,
                b.plate_energy,
                b.plate_damping,
                b.gas_work,
                b.cavity_energy,
                b.cavity_outflow,
                b.orifice_inflow,
                b.orifice_kinetic_energy,
                b.orifice_dissipation,
                b.orifice_compressibility_work,
                b.jet_kinetic,
                b.jet_kinetic_out,
                b.jet_kinetic_mean,
                c.electrical,
                c.plate,
                c.cavity,
                c.interface,
                c.orifice,
                c.total,
            ]
            .iter()
            .chain(&extremes)
            .map(|v| format_f64(*v)),
        );
        let _ = writeln!(csv, "{}", cells.join(","));
    };
    row(0, &total, [f64::NAN; 3]);
    for (i, p) in r.run.period_energy.iter().enumerate() {
        row(
            i + 1,
            &p.budget,
            [p.peak_charge, p.peak_current, p.rms_current],
        );
    }
    Some(csv)
}

/// Steps between rows of the series (its decimation stride).
pub fn series_stride(r: &SimulateResult) -> u64 {
    let s = &r.run.series;
    if s.len() < 2 {
        return 1;
    }
    ((s[1].time - s[0].time) / r.dt_s).round().max(1.0) as u64
}

/// The CFD export of the last period, under `cfd/` (empty without a period: the
/// loader allows the export only for periodic drives).
pub fn cfd_export(spec: &SimulateSpec, run: &Run) -> Result<Vec<(PathBuf, Vec<u8>)>, CfdError> {
    let Some(c) = &run.last_cycle else {
        return Ok(vec![]);
    };
    let times: Vec<f64> = c.export_indices.iter().map(|&i| c.times[i]).collect();
    let mean: Vec<f64> = c
        .export_indices
        .iter()
        .map(|&i| c.jet_velocity[i])
        .collect();
    let series = CfdSeries {
        times: &times,
        mean_velocity: &mean,
        radii: &run.radii,
        profiles: &c.profiles,
    };
    let options = CfdOptions {
        patch: spec.cfd_patch.clone(),
        ..CfdOptions::default()
    };
    Ok(cfd_files(&series, &options)?
        .into_iter()
        .map(|(p, b)| (PathBuf::from("cfd").join(p), b))
        .collect())
}
