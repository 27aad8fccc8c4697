//! The `simulate` figure: Ū and Ū₁, the drive voltage, the cavity pressure and the
//! centre deflection over the run; and, for a periodic drive, the outlet profile at
//! eight phases of the last period; the energy budget (bars of its terms over the
//! last period, and the main terms period by period).

use super::SimulateResult;
use crate::analysis::energy_budget::EnergyBudget;
use crate::experiment::spec::{ExperimentFile, SimulateSpec};
use crate::figure::{Axis, Figure, Panel, Series};

/// The figures.
pub fn figures(f: &ExperimentFile, _: &SimulateSpec, r: &SimulateResult) -> Vec<Figure> {
    let s = &r.run.series;
    let t_ms = |i: usize| s[i].time * 1e3;
    let line = |name: &str, y: &dyn Fn(usize) -> f64| {
        Series::line(name, (0..s.len()).map(|i| [t_ms(i), y(i)]))
    };
    let time = || Axis::linear("t (ms)");
    let p_a = r.device.air.ambient_pressure;
    let panels = vec![
        Panel::new("jet velocity", time(), Axis::linear("velocity (m/s)"))
            .with_series(line("Ū (outlet)", &|i| s[i].jet_velocity))
            .with_series(line("Ū₁ (inlet)", &|i| s[i].inlet_velocity)),
        Panel::new("drive", time(), Axis::linear("V (V)"))
            .with_series(line("V", &|i| s[i].voltage)),
        Panel::new("cavity", time(), Axis::linear("P_c − P_a (Pa)"))
            .with_series(line("P_c − P_a", &|i| s[i].cavity_pressure - p_a)),
        Panel::new("diaphragm", time(), Axis::linear("deflection (µm)"))
            .with_series(line("w(0)", &|i| s[i].centre_deflection * 1e6))
            .with_series(line("w mean (ΔV/πR_d²)", &|i| {
                s[i].mean_deflection * 1e6
            })),
    ];
    let mut figures = vec![Figure::grid(f.id.clone(), f.title.clone(), (2, 2), panels)];
    if let Some(c) = &r.run.last_cycle
        && r.run.radii.len() >= 2
        && c.profiles.len() >= 8
    {
        let mut panel = Panel::new(
            "outlet profile u₂(r) at eight phases of the last period",
            Axis::linear("r (µm)"),
            Axis::linear("u₂ (m/s)"),
        );
        let n = c.profiles.len() - 1;
        for k in 0..8 {
            let j = k * n / 8;
            let phase = (c.times[c.export_indices[j]] - c.times[0])
                / (c.times[c.times.len() - 1] - c.times[0]);
            panel = panel.with_series(Series::line(
                format!("t/T = {:.3}", phase),
                r.run
                    .radii
                    .iter()
                    .zip(&c.profiles[j])
                    .map(|(r, u)| [r * 1e6, *u]),
            ));
        }
        figures.push(Figure::single(
            format!("{}_profile", f.id),
            // The file's title alone: with a suffix it overran the single figure's width.
            f.title.clone(),
            panel,
        ));
    }
    figures.extend(energy_figure(f, r));
    figures
}

/// The energy budget: a bar of each term over the last period (or the whole run for
/// a drive without a period), and the main terms period by period.
fn energy_figure(f: &ExperimentFile, r: &SimulateResult) -> Option<Figure> {
    let (budget, what) = match (r.run.period_energy.last(), r.run.energy) {
        (Some(p), _) => (p.budget, "last period"),
        (None, Some(b)) => (b, "whole run"),
        _ => return None,
    };
    let terms = budget_terms(&budget);
    let names: Vec<String> = terms.iter().map(|(n, _)| n.to_string()).collect();
    let bars = Series::bars(
        "energy",
        terms
            .iter()
            .enumerate()
            .map(|(i, (_, e))| [i as f64, e * 1e6]),
        0.7,
    );
    let mut panels = vec![
        Panel::new(
            format!("energy budget, {what}"),
            Axis::categorical("term", names),
            Axis::linear("energy (µJ)"),
        )
        .with_series(bars),
    ];
    let periods = &r.run.period_energy;
    if periods.len() >= 2 {
        let line = |name: &str, e: &dyn Fn(&EnergyBudget) -> f64| {
            Series::line(
                name,
                periods
                    .iter()
                    .enumerate()
                    .map(|(i, p)| [(i + 1) as f64, e(&p.budget) * 1e6]),
            )
        };
        panels.push(
            Panel::new(
                "energy per period",
                Axis::linear("period"),
                Axis::linear("energy (µJ)"),
            )
            .with_series(line("electrical input", &|b| b.electrical_input()))
            .with_series(line("piezo work", &|b| b.piezo_work))
            .with_series(line("damping", &|b| b.plate_damping))
            .with_series(line("work on the gas", &|b| b.gas_work))
            .with_series(line("orifice dissipation", &|b| b.orifice_dissipation))
            .with_series(line("jet kinetic energy out", &|b| b.jet_kinetic_out)),
        );
    }
    let cols = panels.len();
    Some(Figure::grid(
        format!("{}_energy", f.id),
        f.title.clone(),
        (1, cols),
        panels,
    ))
}

/// The budget's terms in the order of the chain source → jet, J, with labels short
/// enough for the bars: electrical input, dielectric loss, piezo work, damping, change of
/// the plate's energy, work on the gas, orifice (viscous) dissipation, compressibility
/// terms' work, jet kinetic energy out.
pub fn budget_terms(b: &EnergyBudget) -> [(&'static str, f64); 9] {
    [
        ("electric", b.electrical_input()),
        ("tan δ", b.dielectric_loss),
        ("piezo", b.piezo_work),
        ("damping", b.plate_damping),
        ("ΔE plate", b.plate_energy),
        ("gas", b.gas_work),
        ("viscous", b.orifice_dissipation),
        ("compress.", b.orifice_compressibility_work),
        ("jet out", b.jet_kinetic_out),
    ]
}
