//! The Fig. 6 figure: a) the minimum jet velocity over the swept radii with the
//! thresholds; b) the inflow ratio near the onset against the linear theories.

use super::HelmholtzThresholdResult;
use super::report::HEADLINE;
use crate::experiment::spec::{ExperimentFile, HelmholtzThresholdSpec};
use crate::experiment::studies::common::marks::{reference, value_line};
use crate::experiment::studies::common::puff::PuffTracker;
use crate::figure::{Axis, Figure, Marker, Panel, Series};

/// The figure.
pub fn figures(
    f: &ExperimentFile,
    spec: &HelmholtzThresholdSpec,
    r: &HelmholtzThresholdResult,
) -> Vec<Figure> {
    vec![threshold(f, spec, r)]
}

/// The two panels side by side (b only with zoomed radii).
fn threshold(
    f: &ExperimentFile,
    spec: &HelmholtzThresholdSpec,
    r: &HelmholtzThresholdResult,
) -> Figure {
    let m = Markers {
        r20: r.eq20_um,
        r_exact: r.exact_um,
        headline: r.headline,
        rigid: r.find(r.rigid(), r.epsilon()),
        paper: reference(f, HEADLINE).map(|p| p.paper),
    };
    let mut panels = vec![minimum_panel(spec, r, &m)];
    if let Some(b) = inflow_panel(spec, r, &m) {
        panels.push(b);
    }
    let n = panels.len();
    Figure::grid(f.id.clone(), f.title.clone(), (1, n), panels)
}

/// The threshold markers drawn on the figure, µm.
struct Markers {
    r20: f64,
    r_exact: f64,
    headline: f64,
    rigid: Option<f64>,
    paper: Option<f64>,
}

/// The points of a sweep at the radii `xs`, as (R_o, y).
fn on(pts: &[(f64, PuffTracker)], xs: &[f64], y: fn(&PuffTracker) -> f64) -> Vec<[f64; 2]> {
    pts.iter()
        .filter(|(r, _)| xs.contains(r))
        .map(|(r, p)| [*r, y(p)])
        .collect()
}

/// Eq. 20, the bisected threshold and the paper's; with `all`, also the exact
/// resonator's and the rigid diaphragm's.
fn threshold_markers(panel: Panel, m: &Markers, criterion: f64, all: bool) -> Panel {
    let mut p = panel
        .with_marker(value_line(m.r20, "Eq. 20:", 4, "µm").with_color(6))
        .with_marker(
            value_line(
                m.headline,
                &format!("bisected threshold (ε = {criterion:e}):"),
                4,
                "µm",
            )
            .with_color(0),
        );
    if let Some(paper) = m.paper {
        p = p.with_marker(value_line(paper, "paper:", 3, "µm").with_color(1));
    }
    if all {
        p = p.with_marker(value_line(m.r_exact, "exact linear resonator:", 4, "µm").with_color(2));
        if let Some(r) = m.rigid {
            p = p.with_marker(value_line(r, "rigid-diaphragm threshold:", 4, "µm").with_color(4));
        }
    }
    p
}

/// a) the minimum jet velocity after the peak (and over all time).
fn minimum_panel(
    spec: &HelmholtzThresholdSpec,
    r: &HelmholtzThresholdResult,
    m: &Markers,
) -> Panel {
    let (coupled, rigid, coarse) = (&r.coupled_sweep, &r.rigid_sweep, &r.coarse);
    let mut a = Panel::new(
        "a) minimum jet velocity",
        Axis::linear("orifice radius R_o (µm)"),
        Axis::linear("minimum mean velocity Ū_min (m/s)"),
    )
    .with_series(
        Series::line_markers(
            "simulated, min over t > t_peak (0 while Ū stays > 0)",
            on(coupled, coarse, |p| p.min_after.min(0.0)),
        )
        .with_color(0),
    )
    .with_series(
        Series::dashed(
            "simulated, min over all t (step dip included)",
            on(coupled, coarse, |p| p.min_after.min(p.min_before)),
        )
        .with_color(5),
    );
    if !rigid.is_empty() {
        a = a.with_series(
            Series::markers(
                "rigid diaphragm from ΔP of Eq. 29, t > t_peak",
                on(rigid, coarse, |p| p.min_after.min(0.0)),
            )
            .with_color(4),
        );
    }
    threshold_markers(
        a.with_marker(Marker::hline(0.0, "Ū = 0")),
        m,
        spec.criterion,
        false,
    )
}

/// b) the inflow ratio after the puff near the onset, on a log axis.
fn inflow_panel(
    spec: &HelmholtzThresholdSpec,
    r: &HelmholtzThresholdResult,
    m: &Markers,
) -> Option<Panel> {
    let theory = r.inflow_theory.as_ref()?;
    let (coupled, rigid, zoom) = (&r.coupled_sweep, &r.rigid_sweep, &r.zoom);
    let positive = |v: f64| if v > 0.0 { v } else { f64::NAN };
    let mut b = Panel::new(
        "b) inflow after the puff, near the onset",
        Axis::linear("orifice radius R_o (µm)"),
        Axis::log("inflow ratio -min(Ū, t > t_peak) / Ū_max").with_range(1e-8, 1.0),
    )
    .with_series(
        Series::line_markers(
            "simulated, compliant diaphragm",
            on(coupled, zoom, |p| p.inflow_ratio())
                .into_iter()
                .map(|[x, y]| [x, positive(y)]),
        )
        .with_color(0),
    );
    if !rigid.is_empty() {
        b = b.with_series(
            Series::markers(
                "simulated, rigid diaphragm",
                on(rigid, zoom, |p| p.inflow_ratio())
                    .into_iter()
                    .map(|[x, y]| [x, positive(y)]),
            )
            .with_color(4),
        );
    }
    b = b
        .with_series(
            Series::dashed("Eq. 17 oscillator: exp(-πζ/√(1-ζ²))", theory.eq17.clone())
                .with_color(6),
        )
        .with_series(
            Series::dashed("exact linear resonator: exp(-πλ/α)", theory.exact.clone())
                .with_color(2),
        );
    let others: Vec<String> = r.epsilons[1..].iter().map(|e| format!("{e:e}")).collect();
    for (i, &e) in r.epsilons.iter().enumerate() {
        let label = match i {
            0 => format!("criterion ε = {e:e} (headline)"),
            1 => format!("ε = {} (sensitivity)", others.join(", ")),
            _ => String::new(),
        };
        b = b.with_marker(Marker::hline(e, label).with_color(if i == 0 { 3 } else { 5 }));
    }
    Some(threshold_markers(b, m, spec.criterion, true))
}
