//! The `helmholtz_orifice` figure: the radii against g with Eqs. 20/32 and 27, and
//! their ratio against the paper's 1.5 and the model's (64/12)^(1/6).

use super::{HelmholtzOrificeResult, HelmholtzRow};
use crate::experiment::spec::{DesignSpec, ExperimentFile};
use crate::experiment::studies::common::sig;
use crate::experiment::studies::design::result_prefix;
use crate::figure::{Axis, Figure, Marker, Panel, Series};

/// The figure.
pub fn figures(f: &ExperimentFile, _: &DesignSpec, r: &HelmholtzOrificeResult) -> Vec<Figure> {
    vec![radii(f, &result_prefix(&f.id), r)]
}

/// The radii and the ratio of the pressure-jump geometries (the Crook device has no g).
fn radii(f: &ExperimentFile, prefix: &str, r: &HelmholtzOrificeResult) -> Figure {
    let (c, model_ratio) = (r.correction_factor, r.model_ratio);
    let scaled: Vec<(f64, &HelmholtzRow)> = r
        .rows
        .iter()
        .filter_map(|row| row.g_um.map(|g| (g, row)))
        .collect();
    let pts = |pick: &dyn Fn(&HelmholtzRow) -> f64| -> Vec<[f64; 2]> {
        scaled.iter().map(|(g, r)| [*g, pick(r) * 1e6]).collect()
    };
    let radii = Panel::new(
        "a) orifice radius vs scale g",
        Axis::log("scale g (µm)"),
        Axis::log("orifice radius R_o (µm)"),
    )
    .with_series(Series::line("Eq. 20/32 (Helmholtz condition)", pts(&|r| r.eq20)).with_color(0))
    .with_series(Series::line("Eq. 27 (velocity optimum)", pts(&|r| r.eq27)).with_color(1))
    .with_series(
        Series::dashed(
            format!("c x Eq. 27, c = {}", sig(c, 3)),
            pts(&|r| c * r.eq27),
        )
        .with_color(3),
    )
    .with_series(Series::markers("Clarabel, zeta >= zeta_min", pts(&|r| r.helmholtz)).with_color(0))
    .with_series(
        Series::markers("Clarabel, no Helmholtz limit", pts(&|r| r.optimal)).with_color(1),
    );
    let ratio_pts = |k: f64| -> Vec<[f64; 2]> {
        scaled
            .iter()
            .map(|(g, r)| [*g, k * r.optimal / r.helmholtz])
            .collect()
    };
    let ratio = Panel::new(
        "b) velocity-optimal / Helmholtz-limited radius",
        Axis::log("scale g (µm)"),
        Axis::linear("radius ratio (-)").with_range(1.0, 1.7),
    )
    .with_series(
        Series::markers(
            "Clarabel: velocity-optimal / Helmholtz-limited",
            ratio_pts(1.0),
        )
        .with_color(0),
    )
    .with_series(
        Series::markers(
            format!("c x Clarabel ratio (c = {})", sig(c, 3)),
            ratio_pts(c),
        )
        .with_color(3),
    )
    .with_marker(Marker::hline(1.5, "paper, Eq. 33: 1.5").with_color(1))
    .with_marker(Marker::hline(model_ratio, "(64/12)^(1/6) = 1.322"));
    Figure::grid(
        prefix.to_string(),
        f.title.clone(),
        (1, 2),
        vec![radii, ratio],
    )
}
