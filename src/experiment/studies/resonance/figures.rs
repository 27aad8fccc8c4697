//! The Fig. 2 figure: the normalised velocity and deflection responses with the
//! measured resonance, the eigenfrequency and the two refined peaks.

use super::ResonanceResult;
use crate::experiment::spec::{ExperimentFile, ResonanceSpec};
use crate::experiment::studies::common::marks::{value_line, value_point};
use crate::experiment::studies::common::sig;
use crate::figure::{Axis, Figure, Panel, Series, SeriesStyle};

/// The figure.
pub fn figures(f: &ExperimentFile, spec: &ResonanceSpec, r: &ResonanceResult) -> Vec<Figure> {
    vec![response(f, spec, r)]
}

/// The frequency response, each curve over its own refined peak.
fn response(f: &ExperimentFile, spec: &ResonanceSpec, r: &ResonanceResult) -> Figure {
    let freqs = &r.frequencies_hz;
    let f_n = r.eigenfrequency_hz();
    let (f_velocity, rate_peak) = r.velocity_peak;
    let (f_deflection, deflection_peak) = r.deflection_peak;
    let normalised = |ys: &[f64], peak: f64| -> Vec<[f64; 2]> {
        freqs.iter().zip(ys).map(|(x, y)| [*x, y / peak]).collect()
    };
    let panel = Panel::new(
        "",
        Axis::linear("drive frequency f (Hz)"),
        Axis::linear("response amplitude / its peak (–)"),
    )
    .with_series(Series::new(
        "volume velocity |dV/dt| (time-domain sweep)",
        normalised(&r.volume_rates, rate_peak),
        SeriesStyle::LineMarkers,
    ))
    .with_series(Series::new(
        "centre deflection |w(0)| (time-domain sweep)",
        normalised(&r.centre_deflections, deflection_peak),
        SeriesStyle::Dashed,
    ))
    .with_marker(value_line(spec.measured_hz, "experiment (Crook et al.):", 4, "Hz").with_color(2))
    .with_marker(value_line(f_n, "eigen-analysis f_n =", 5, "Hz").with_color(4))
    .with_marker(value_point(f_velocity, 1.0, "velocity peak", 5, "Hz").with_color(0))
    .with_marker(value_point(f_deflection, 1.0, "deflection peak", 5, "Hz").with_color(1));
    Figure::single(
        f.id.clone(),
        format!(
            "{} (N_d = {}, Δt = {} µs)",
            f.title,
            f.grid.diaphragm_nodes,
            sig(r.dt * 1e6, 3)
        ),
        panel,
    )
}
