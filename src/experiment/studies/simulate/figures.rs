//! The `simulate` figure: Ū and Ū₁, the drive voltage, the cavity pressure and the
//! centre deflection over the run; and, for a periodic drive, the outlet profile at
//! eight phases of the last period.

use super::SimulateResult;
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
            "outlet profile over the last period",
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
            format!("{}: outlet profile u₂(r) at eight phases", f.title),
            panel,
        ));
    }
    figures
}
