//! The `simulate` study and device files end to end: a device file is its preset, a
//! tabulated sine reproduces the sine run at the interpolation's second order, and
//! the exports (time series, CFD) read back to the run's numbers.

use crate::support::{experiment_path, load_experiment, quantity_value, run_study};
use microjet::experiment::load::build_device;
use microjet::experiment::{StudyOutput, parse};
use std::f64::consts::PI;
use std::path::Path;

/// A `simulate` experiment of the Crook device, its `[drive]` given.
fn crook_simulate(drive: &str, simulate: &str) -> String {
    format!(
        "id = \"sim\"\ntitle = \"t\"\nkind = \"simulate\"\n[device]\nfile = \"devices/crook.toml\"\n\
         [drive]\n{drive}\n[grid]\ndiaphragm_nodes = 20\norifice_nodes = 20\nsteps_per_period = 100\n\
         [simulate]\n{simulate}\n"
    )
}

fn export_file<'a>(out: &'a StudyOutput, name: &str) -> &'a str {
    let (_, bytes) = out.exports[0]
        .files
        .iter()
        .find(|(p, _)| p == Path::new(name))
        .unwrap_or_else(|| panic!("no {name}"));
    std::str::from_utf8(bytes).expect("utf-8")
}

/// Column `col` of a CSV's data rows (after `#` comments and the header).
fn column(csv: &str, col: usize) -> Vec<f64> {
    csv.lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| {
            l.split(',')
                .nth(col)
                .expect("cell")
                .parse()
                .expect("number")
        })
        .collect()
}

#[test]
fn an_experiment_naming_the_crook_device_file_builds_the_preset_bit_for_bit() {
    let path = experiment_path("sim.toml");
    let by_file =
        parse(&crook_simulate("waveform = \"sine\"", "cycles = 1"), &path).expect("loads");
    let by_preset = parse(
        &crook_simulate("waveform = \"sine\"", "cycles = 1")
            .replace("file = \"devices/crook.toml\"", "preset = \"crook\""),
        &path,
    )
    .expect("loads");
    let a = build_device(&by_file.file.device, 20).expect("builds");
    let b = build_device(&by_preset.file.device, 20).expect("builds");
    assert_eq!(a, b);
    assert_eq!(a, microjet::model::device::Device::crook());
}

/// Max |Ū_table − Ū_sine| over a run of 3 periods, with the sine tabulated at
/// `per_period` samples per period.
fn tabulated_error(dir: &Path, per_period: usize) -> (f64, f64) {
    let f = 1356.1;
    let n = 3 * per_period;
    let mut csv = String::from("t_s,voltage_v\n");
    for i in 0..=n + 10 {
        let t = i as f64 / (per_period as f64 * f);
        csv.push_str(&format!("{t:e},{:e}\n", 20.0 * (2.0 * PI * f * t).sin()));
    }
    std::fs::write(dir.join("sine.csv"), csv).expect("written");
    let path = dir.join("sim.toml");
    let sine = format!("waveform = \"sine\"\namplitude_v = 20.0\nfrequency = {f}");
    let table = "waveform = \"tabulated\"\ncsv = \"sine.csv\"";
    let duration = format!("duration_ms = {}", 3.0 / f * 1e3);
    let run = |drive: &str| {
        let text = crook_simulate(drive, &duration)
            .replace("file = \"devices/crook.toml\"", "preset = \"crook\"")
            .replace("steps_per_period = 100", "dt_us = 2.0");
        std::fs::write(&path, text).expect("written");
        let out = run_study(&microjet::experiment::load(&path).expect("loads"));
        column(export_file(&out, "time_series.csv"), 2)
    };
    let (a, b) = (run(&sine), run(table));
    assert_eq!(a.len(), b.len());
    let peak = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let err = a
        .iter()
        .zip(&b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    (err, peak)
}

#[test]
fn a_tabulated_sine_reproduces_the_sine_run_at_second_order() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let (coarse, peak) = tabulated_error(dir.path(), 25);
    let (fine, _) = tabulated_error(dir.path(), 50);
    let order = (coarse / fine).log2();
    println!(
        "tabulated vs sine: max |ΔŪ| {coarse:.3e}, {fine:.3e} m/s (peak {peak:.3} m/s), order {order:.2}"
    );
    assert!(fine / peak < 2e-3, "{fine} vs peak {peak}");
    assert!((1.7..2.4).contains(&order), "order {order}");
}

#[test]
fn the_burst_example_exports_its_series_and_last_period_for_cfd() {
    let exp = load_experiment("simulate_burst_pressure_jump.toml");
    let out = run_study(&exp);
    let id = &exp.file.id;
    let series = export_file(&out, "time_series.csv");
    assert!(series.contains(microjet::experiment::studies::simulate::SERIES_HEADER));
    let jet = column(series, 2);
    let peak = jet.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v));
    // The series is decimated, the quantity is over it: the same numbers, bit for bit.
    assert_eq!(
        peak,
        quantity_value(&out, &format!("{id}.run_peak_velocity_m_per_s"))
    );
    let cfd = export_file(&out, "cfd/jet_mean_velocity.csv");
    let (t, u) = (column(cfd, 0), column(cfd, 1));
    assert_eq!(
        t.len(),
        exp.file.simulate.as_ref().expect("table").cfd_samples
    );
    let period = exp.file.drive.burst_period_ms.expect("burst") * 1e-3;
    let dt = quantity_value(&out, &format!("{id}.dt_us")) * 1e-6;
    assert_eq!(t[0], 0.0);
    assert!(
        (t[t.len() - 1] - period).abs() <= dt,
        "{} vs {period}",
        t[t.len() - 1]
    );
    let cycle_peak = quantity_value(&out, &format!("{id}.peak_velocity_m_per_s"));
    let export_peak = u.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v));
    assert!(
        export_peak <= cycle_peak && export_peak > 0.9 * cycle_peak,
        "{export_peak} vs {cycle_peak}"
    );
    // The profile's mean at each export time is the exported Ū (Eq. 10 pointwise).
    let profile = export_file(&out, "cfd/jet_profile.csv");
    let rows: Vec<Vec<f64>> = profile
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').map(|c| c.parse().expect("number")).collect())
        .collect();
    let first: Vec<&Vec<f64>> = rows.iter().filter(|r| r[0] == t[100]).collect();
    let radii: Vec<f64> = first.iter().map(|r| r[1]).collect();
    let values: Vec<f64> = first.iter().map(|r| r[2]).collect();
    let mean = microjet::model::orifice::cross_section_mean(&radii, &values);
    assert!(
        (mean - u[100]).abs() <= 1e-9 * cycle_peak.abs().max(1e-12),
        "{mean} vs {}",
        u[100]
    );
}

#[test]
fn a_jet_whose_kinetic_energy_the_model_does_not_charge_is_flagged() {
    // The helium device's jet carries more kinetic energy out than the plate does work
    // on the gas (overall efficiency > 1): Eq. 11 has no exit loss, and the study says so.
    let exp = load_experiment("simulate_stainless_helium.toml");
    let out = run_study(&exp);
    let id = &exp.file.id;
    let jet = quantity_value(&out, &format!("{id}.energy_jet_kinetic_out_uj"));
    let gas = quantity_value(&out, &format!("{id}.energy_gas_work_uj"));
    assert!(jet > gas, "{jet} vs {gas}");
    let flagged: Vec<_> = out
        .warnings
        .iter()
        .filter(|w| w.contains("[jet_energy_unpaid]"))
        .collect();
    assert_eq!(flagged.len(), 1, "{:?}", out.warnings);
    assert!(
        flagged[0].contains(&format!("{:.3} ×", jet / gas)),
        "{}",
        flagged[0]
    );
}
