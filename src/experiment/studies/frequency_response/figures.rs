//! The frequency-response figure: a) the time-domain sweep with the two oscillators'
//! frequencies and the refined peaks; b) the linearised models that show what the
//! coupling does.

use super::FrequencyResponseResult;
use super::Peak;
use super::compute::LinearPoint;
use crate::experiment::spec::{ExperimentFile, FrequencyResponseSpec};
use crate::experiment::studies::common::marks::{value_line, value_point};
use crate::experiment::studies::common::sig;
use crate::figure::{Axis, Figure, Marker, Panel, Series};

/// The figure.
pub fn figures(
    f: &ExperimentFile,
    spec: &FrequencyResponseSpec,
    r: &FrequencyResponseResult,
) -> Vec<Figure> {
    vec![response(f, spec, r)]
}

/// The two panels, one above the other.
fn response(
    f: &ExperimentFile,
    spec: &FrequencyResponseSpec,
    r: &FrequencyResponseResult,
) -> Figure {
    let top = sweep_panel(r);
    let bottom = linear_panel(spec, r);
    Figure::grid(
        f.id.clone(),
        format!(
            "{}: R_o = {} mm, {} V",
            f.title,
            sig(r.sizes.0 * 1e3, 3),
            sig(r.amplitude, 3)
        ),
        (2, 1),
        vec![top, bottom],
    )
}

/// A refined peak, labelled with its frequency.
fn peak_point(p: Peak, what: &str) -> Marker {
    value_point(p.frequency, p.value, what, 4, "Hz")
}

/// a) the coupled actuator in the time domain.
fn sweep_panel(r: &FrequencyResponseResult) -> Panel {
    let (freqs, fine, res) = (&r.frequencies, &r.fine, &r.resonator);
    let f_n = r.plate.0;
    let jet: Vec<f64> = r.sweep.iter().map(|p| p.jet_velocity).collect();
    let col = |pick: fn(&LinearPoint) -> f64| -> Vec<f64> { r.linear.iter().map(pick).collect() };
    let pts = |xs: &[f64], ys: &[f64]| -> Vec<[f64; 2]> {
        xs.iter().zip(ys).map(|(x, y)| [*x, *y]).collect()
    };
    let max_y = jet
        .iter()
        .chain(&r.diaphragm)
        .chain(r.sweep.iter().map(|p| &p.jet_velocity_max))
        .cloned()
        .fold(0.0, f64::max);
    let mut top = Panel::new(
        format!(
            "a) coupled actuator, time-domain runs ({} frequencies, each settled {} ms)",
            freqs.len(),
            sig(r.settle * 1e3, 3)
        ),
        Axis::log("drive frequency f (Hz)"),
        // Headroom above the curves keeps the legend off the data.
        Axis::linear("velocity amplitude (m/s)").with_range(0.0, 2.1 * max_y),
    )
    .with_series(
        Series::line_markers(
            "peak jet velocity max_t U (time domain)",
            pts(
                freqs,
                &r.sweep
                    .iter()
                    .map(|p| p.jet_velocity_max)
                    .collect::<Vec<_>>(),
            ),
        )
        .with_color(0),
    )
    .with_series(
        Series::line("jet fundamental |U_1| (time domain)", pts(freqs, &jet)).with_color(1),
    )
    .with_series(
        Series::dashed(
            "jet fundamental, linearised coupled model",
            pts(fine, &col(|p| p.coupled_jet)),
        )
        .with_color(6),
    )
    .with_series(
        Series::line(
            "diaphragm volume velocity / orifice area (time domain)",
            pts(freqs, &r.diaphragm),
        )
        .with_color(2),
    )
    .with_marker(value_line(f_n, "plate mode 1: f_n =", 4, "Hz").with_color(2))
    .with_marker(value_line(res.eq13_hz, "Helmholtz, Eq. 13:", 4, "Hz").with_color(4))
    .with_marker(peak_point(r.main_peak, "jet peak").with_color(1));
    if let Some(p) = r.diaphragm_peak {
        top = top.with_marker(peak_point(p, "diaphragm peak").with_color(2));
    }
    top
}

/// b) the linearised models: coupled, one-way, and the plate in vacuum.
fn linear_panel(spec: &FrequencyResponseSpec, r: &FrequencyResponseResult) -> Panel {
    let (fine, res) = (&r.fine, &r.resonator);
    let (f_lo, f_hi) = (spec.frequency_hz.from, spec.frequency_hz.to);
    let col = |pick: fn(&LinearPoint) -> f64| -> Vec<f64> { r.linear.iter().map(pick).collect() };
    let positive = |ys: Vec<f64>| -> Vec<[f64; 2]> {
        fine.iter()
            .zip(ys)
            .filter(|(_, y)| *y > 0.0)
            .map(|(x, y)| [*x, y])
            .collect()
    };
    let min_y = col(|p| p.coupled_jet)
        .into_iter()
        .chain(col(|p| p.oneway_jet))
        .filter(|y| *y > 0.0)
        .fold(f64::MAX, f64::min);
    let max_lin = col(|p| p.oneway_jet)
        .into_iter()
        .chain(col(|p| p.coupled_diaphragm))
        .fold(0.0, f64::max);
    let mut bottom = Panel::new(
        "b) linearised models: what the coupling does",
        Axis::log("drive frequency f (Hz)"),
        // Two decades below the data hold the legend.
        Axis::log("velocity amplitude (m/s)").with_range(min_y * 1e-3, 2.0 * max_lin),
    )
    .with_series(Series::line("jet, coupled", positive(col(|p| p.coupled_jet))).with_color(6))
    .with_series(
        Series::dashed(
            "jet, one-way: vacuum plate drives the resonator (no back-reaction)",
            positive(col(|p| p.oneway_jet)),
        )
        .with_color(1),
    )
    .with_series(
        Series::line(
            "diaphragm volume velocity / orifice area, coupled",
            positive(col(|p| p.coupled_diaphragm)),
        )
        .with_color(2),
    )
    .with_series(
        Series::dashed(
            "diaphragm volume velocity / orifice area, plate in vacuum",
            positive(col(|p| p.vacuum_diaphragm)),
        )
        .with_color(0),
    );
    if let Some((hz, _)) = res.eq21 {
        bottom = bottom
            .with_marker(value_line(hz, "Helmholtz, Eq. 21 (damped):", 4, "Hz").with_color(4));
    }
    if let Some((hz, _)) = res.exact {
        bottom =
            bottom.with_marker(value_line(hz, "exact linear resonator:", 4, "Hz").with_color(5));
    }
    for hz in [r.lumped.lower, r.lumped.upper] {
        bottom =
            bottom.with_marker(value_line(hz, "lumped 2-oscillator modes:", 4, "Hz").with_color(3));
    }
    if let Some(hz) = r.mode2_hz.filter(|hz| *hz >= f_lo && *hz <= f_hi) {
        bottom = bottom.with_marker(value_line(hz, "plate mode 2:", 4, "Hz"));
    }
    bottom
}
