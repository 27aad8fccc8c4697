//! The Figs. 3–4 figure: the numerical and incompressible peak velocities on log axes,
//! the experiment's band, the paper's crossing and the reproduced one.

use super::{CrossingResult, parameter_names};
use crate::experiment::spec::{CrossingSpec, ExperimentFile, IncompressibleModel};
use crate::experiment::studies::common::marks::value_point;
use crate::experiment::studies::common::sig;
use crate::experiment::studies::crossing::CrossingPoint;
use crate::figure::{Axis, Figure, Marker, Panel, Series, SeriesStyle};

/// How a model is named in the legend and the report.
pub fn model_name(m: IncompressibleModel) -> &'static str {
    match m {
        IncompressibleModel::Vacuum => "incompressible, free (vacuum) diaphragm dV/dt",
        IncompressibleModel::Coupled => "incompressible, coupled run's own dV/dt",
        IncompressibleModel::StiffCavity => "incompressible cavity (stiff-gas limit)",
    }
}

/// The figure.
pub fn figures(f: &ExperimentFile, spec: &CrossingSpec, r: &CrossingResult) -> Vec<Figure> {
    vec![velocities(f, spec, r)]
}

/// Peak velocity against the swept size.
fn velocities(f: &ExperimentFile, spec: &CrossingSpec, r: &CrossingResult) -> Figure {
    let (param_label, _, _) = parameter_names(spec.parameter);
    let xs: Vec<f64> = r.points.iter().map(|p| p.x_mm).collect();
    let mut panel = Panel::new(
        "",
        Axis::log(param_label),
        Axis::log("peak jet velocity Ū_max (m/s)"),
    )
    .with_series(Series::from_xy(
        "numerical (compressible model)",
        &xs,
        &r.points.iter().map(|p| p.numerical).collect::<Vec<_>>(),
        SeriesStyle::LineMarkers,
    ));
    for m in &spec.incompressible {
        let ys: Vec<f64> = r.points.iter().map(|p| p.incompressible(*m)).collect();
        let style = if *m == spec.headline {
            SeriesStyle::Dashed
        } else {
            SeriesStyle::Line
        };
        let name = if *m == spec.headline {
            format!("{} — headline", model_name(*m))
        } else {
            model_name(*m).to_string()
        };
        panel = panel.with_series(Series::from_xy(name, &xs, &ys, style));
    }
    if let Some([centre, half]) = spec.experiment_mm {
        panel = panel.with_marker(Marker::vband_around(
            centre,
            half,
            format!("experiment (Crook et al.): {centre} ± {half} mm"),
        ));
    }
    let headline_id = super::headline_id(f, spec);
    if let Some(p) = f.references.iter().find(|p| p.id == headline_id) {
        panel = panel.with_marker(Marker::vline(
            p.paper,
            format!("paper's crossing: {} mm", p.paper),
        ));
    }
    let headline = r.headline;
    let headline_y = r
        .points
        .iter()
        .min_by(|a, b| {
            (a.x_mm - headline)
                .abs()
                .total_cmp(&(b.x_mm - headline).abs())
        })
        .map_or(f64::NAN, |p| p.incompressible(spec.headline));
    panel = panel.with_marker(
        value_point(
            headline,
            interpolate(&r.points, headline, spec.headline).unwrap_or(headline_y),
            "reproduced crossing:",
            3,
            "mm",
        )
        .with_color(4),
    );
    Figure::single(
        f.id.clone(),
        format!(
            "{} (f = {} Hz, {} V)",
            f.title,
            sig(r.frequency, 5),
            sig(r.amplitude, 3)
        ),
        panel,
    )
}

/// Linear interpolation (in log x) of an incompressible curve at x.
fn interpolate(points: &[CrossingPoint], x: f64, model: IncompressibleModel) -> Option<f64> {
    points.windows(2).find_map(|w| {
        (w[0].x_mm <= x && x <= w[1].x_mm).then(|| {
            let s = (x / w[0].x_mm).ln() / (w[1].x_mm / w[0].x_mm).ln();
            let (a, b) = (w[0].incompressible(model), w[1].incompressible(model));
            (a.ln() + s * (b.ln() - a.ln())).exp()
        })
    })
}
