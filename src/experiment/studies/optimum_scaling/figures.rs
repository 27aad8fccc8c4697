//! Fig. 7 (optimal radius and correction factor against g, with Eqs. 27 and 20) and
//! Fig. 8 (optimal velocity against g, with the 1/3 law and the local slope).

use super::{OptimumScalingResult, label};
use crate::experiment::spec::{ExperimentFile, OptimumScalingSpec};
use crate::experiment::studies::common::sig;
use crate::figure::{Axis, Figure, Marker, Panel, Series, SeriesStyle};
use crate::theory;

/// Styles of the variants' series: the headline joined, the sensitivities as markers.
const STYLES: [SeriesStyle; 4] = [
    SeriesStyle::LineMarkers,
    SeriesStyle::Markers,
    SeriesStyle::Markers,
    SeriesStyle::Markers,
];

/// Figs. 7 and 8.
pub fn figures(
    f: &ExperimentFile,
    _: &OptimumScalingSpec,
    r: &OptimumScalingResult,
) -> Vec<Figure> {
    vec![radius(f, r), velocity(r)]
}

/// Fig. 7: a) the optimal orifice radius, b) the correction factor.
fn radius(f: &ExperimentFile, r: &OptimumScalingResult) -> Figure {
    let analytic = &r.analytic;
    let mut radius_panel = Panel::new(
        "a) optimal orifice radius",
        Axis::log("scale g (µm)"),
        Axis::log("orifice radius R_o (µm)"),
    )
    .with_series(
        Series::line(
            "Eq. 27 (analytic optimum)",
            analytic.iter().map(|a| [a.g_um, a.eq27_um]),
        )
        .with_color(6),
    )
    .with_series(
        Series::dashed(
            format!("Eq. 27 × {} (paper's c)", theory::PAPER_CORRECTION_FACTOR),
            analytic
                .iter()
                .map(|a| [a.g_um, theory::PAPER_CORRECTION_FACTOR * a.eq27_um]),
        )
        .with_color(5),
    )
    .with_series(
        Series::dashed(
            "Eq. 20 (Helmholtz threshold)",
            analytic.iter().map(|a| [a.g_um, a.eq20_um]),
        )
        // Not 3: the numerical variants below take colours 0–3.
        .with_color(4),
    );
    let mut ratio_panel = Panel::new(
        "b) correction factor c = R_o,opt / Eq. 27",
        Axis::log("scale g (µm)"),
        Axis::linear("c (–)"),
    )
    .with_marker(Marker::hline(
        theory::PAPER_CORRECTION_FACTOR,
        "paper: c = 1.14",
    ));
    for (vi, (v, pv)) in r.variants.iter().zip(&r.optima).enumerate() {
        let style = STYLES[vi.min(STYLES.len() - 1)];
        radius_panel = radius_panel.with_series(
            Series::new(
                format!("numerical: {}", label(*v)),
                pv.iter().map(|o| [o.g * 1e6, o.radius * 1e6]),
                style,
            )
            .with_color(vi),
        );
        ratio_panel = ratio_panel.with_series(
            Series::new(
                label(*v),
                pv.iter().map(|o| [o.g * 1e6, o.radius / o.eq27]),
                SeriesStyle::LineMarkers,
            )
            .with_color(vi),
        );
    }
    Figure::grid(
        f.id.clone(),
        f.title.clone(),
        (1, 2),
        vec![radius_panel, ratio_panel],
    )
}

/// Fig. 8: a) the optimal velocity, b) its local slope.
fn velocity(r: &OptimumScalingResult) -> Figure {
    let g_line: Vec<f64> = r.analytic.iter().map(|a| a.g_um).collect();
    let (slope, intercept) = (r.fits[0].slope, r.fits[0].intercept);
    let third = r.third_intercept;
    let mut vel_panel = Panel::new(
        "a) optimal jet velocity",
        Axis::log("scale g (µm)"),
        Axis::log("optimal peak jet velocity Ū_opt (m/s)"),
    )
    .with_series(
        Series::line(
            "Ū_opt ~ g^(1/3) (Eq. 31)",
            g_line.iter().map(|g| [*g, (third + g.ln() / 3.0).exp()]),
        )
        .with_color(6),
    )
    .with_series(
        Series::dashed(
            format!("least-squares fit: slope {}", sig(slope, 3)),
            g_line
                .iter()
                .map(|g| [*g, (intercept + slope * g.ln()).exp()]),
        )
        .with_color(1),
    );
    let mut slope_panel = Panel::new(
        "b) local slope d ln Ū_opt / d ln g",
        Axis::log("scale g (µm)"),
        Axis::linear("local slope (–)"),
    )
    .with_marker(Marker::hline(1.0 / 3.0, "paper: 1/3"));
    for (vi, (v, pv)) in r.variants.iter().zip(&r.optima).enumerate() {
        let gv: Vec<f64> = pv.iter().map(|o| o.g * 1e6).collect();
        let uv: Vec<f64> = pv.iter().map(|o| o.velocity).collect();
        vel_panel = vel_panel.with_series(
            Series::new(
                format!("numerical: {}", label(*v)),
                gv.iter().zip(&uv).map(|(g, u)| [*g, *u]),
                STYLES[vi.min(3)],
            )
            .with_color(vi),
        );
        let local: Vec<[f64; 2]> = gv
            .windows(2)
            .zip(uv.windows(2))
            .map(|(g, u)| {
                [
                    (g[0] * g[1]).sqrt(),
                    (u[1] / u[0]).ln() / (g[1] / g[0]).ln(),
                ]
            })
            .collect();
        slope_panel = slope_panel
            .with_series(Series::new(label(*v), local, SeriesStyle::LineMarkers).with_color(vi));
    }
    Figure::grid(
        "fig8",
        "Fig. 8: optimal jet velocity vs scale g (pressure-jump device)",
        (1, 2),
        vec![vel_panel, slope_panel],
    )
}
