//! The PZT-sizing figures: the normalised deflection against t_p and R_p with the
//! paper's optima, and the two ridges of the 2-D objective that cross at the joint
//! optimum.

use super::{MM, PAPER_OPTIMUM as PAPER, UM};
use super::{PztSizingResult, constraint_name, metric_name};
use crate::experiment::spec::{
    DeflectionMetric, DriveConstraint, ExperimentFile, PztSizingSpec, SizingSearch,
};
use crate::experiment::studies::common::marks::{value_line, value_point};
use crate::experiment::studies::common::sig;
use crate::experiment::studies::pzt_sizing::{Optimum, Search, Variant, voltage};
use crate::figure::{Axis, Figure, Marker, Panel, Series};

/// `ys` over their maximum against `xs` × `scale`.
fn normalised(xs: &[f64], ys: Vec<f64>, scale: f64) -> Vec<[f64; 2]> {
    let m = ys.iter().cloned().fold(f64::MIN, f64::max);
    xs.iter().zip(ys).map(|(x, y)| [x * scale, y / m]).collect()
}

/// The headline point's legend text.
fn headline_label(spec: &PztSizingSpec, r: &PztSizingResult) -> String {
    let headline = &r.headline;
    format!(
        "headline: {}, {}, {}",
        constraint_name(headline.constraint),
        metric_name(headline.metric),
        match spec.headline_search {
            SizingSearch::Joint => "joint",
            SizingSearch::OneAtATime => "one at a time",
        }
    )
}

/// The main figure (a: against t_p, b: against R_p) and the ridges.
pub fn figures(f: &ExperimentFile, spec: &PztSizingSpec, r: &PztSizingResult) -> Vec<Figure> {
    let main = Figure::grid(
        f.id.clone(),
        format!("{} (static, N_d = {})", f.title, f.grid.diaphragm_nodes),
        (2, 1),
        vec![thickness_panel(spec, r), radius_panel(spec, r)],
    );
    vec![main, ridges(f, spec, r)]
}

/// A normalised deflection panel: its curves (legend, points; solid and dashed in
/// turn, colours 0–3), the paper's optimum band, the actual PZT and the headline.
fn deflection_panel(
    title: String,
    x_label: &str,
    curves: Vec<(String, Vec<[f64; 2]>)>,
    paper: Marker,
    (actual, headline, headline_label): (f64, f64, String),
    unit: &str,
) -> Panel {
    let mut panel = Panel::new(
        title,
        Axis::linear(x_label),
        // Headroom above the curves keeps the legend off the data.
        Axis::linear("deflection / its maximum (-)").with_range(0.0, 1.9),
    );
    for (i, (name, points)) in curves.into_iter().enumerate() {
        let series = if i % 2 == 0 {
            Series::line(name, points)
        } else {
            Series::dashed(name, points)
        };
        panel = panel.with_series(series.with_color(i));
    }
    panel
        .with_marker(paper)
        .with_marker(value_line(actual, "actual PZT", 3, unit))
        .with_marker(
            value_point(headline, 1.0, &format!("{headline_label}:"), 4, unit).with_color(6),
        )
}

/// a) the deflection against the PZT thickness.
fn thickness_panel(spec: &PztSizingSpec, r: &PztSizingResult) -> Panel {
    let (ff, fv) = (DriveConstraint::FixedField, DriveConstraint::FixedVoltage);
    let (t_um, r_mm) = (r.actual.0 / UM, r.actual.1 / MM);
    let ts = &r.thicknesses;
    // Per-volt values at every thickness, at the constraint's drive, normalised.
    let driven = |c, per_volt: &mut dyn Iterator<Item = f64>| {
        let ys = ts
            .iter()
            .zip(per_volt)
            .map(|(&t, v)| voltage(spec, c, t) * v)
            .collect();
        normalised(ts, ys, 1.0 / UM)
    };
    let volume_at_actual = || r.at_actual_radius.iter().map(|p| p.swept_volume);
    let curves = vec![
        (
            format!(
                "fixed field, R_p = {} mm (centre = swept volume)",
                sig(r_mm, 3)
            ),
            driven(ff, &mut volume_at_actual()),
        ),
        (
            format!(
                "fixed voltage, R_p = {} mm (centre = swept volume)",
                sig(r_mm, 3)
            ),
            driven(fv, &mut volume_at_actual()),
        ),
        (
            "fixed field, best R_p at each t_p: swept volume".to_string(),
            driven(ff, &mut r.ridge_volume.iter().map(|o| o.value)),
        ),
        (
            "fixed field, best R_p at each t_p: centre deflection".to_string(),
            driven(ff, &mut r.ridge_centre.iter().map(|o| o.value)),
        ),
    ];
    deflection_panel(
        format!(
            "a) vs PZT thickness (R_d = {} mm, t_d = {} µm)",
            sig(r.diaphragm.0 / MM, 3),
            sig(r.diaphragm.1 / UM, 3)
        ),
        "PZT thickness t_p (µm)",
        curves,
        Marker::vband_around(
            PAPER.thickness_um,
            PAPER.thickness_half_um,
            format!(
                "paper optimum {} ± {} µm",
                PAPER.thickness_um, PAPER.thickness_half_um
            ),
        )
        .with_color(4),
        (t_um, r.headline.thickness / UM, headline_label(spec, r)),
        "µm",
    )
}

/// b) the deflection against the PZT radius.
fn radius_panel(spec: &PztSizingSpec, r: &PztSizingResult) -> Panel {
    let (t_um, r_mm) = (r.actual.0 / UM, r.actual.1 / MM);
    let (rs, at_actual_t, t_ridge) = (&r.radii, &r.at_actual_thickness, &r.thickness_ridge);
    let over_radius = |ys: Vec<f64>| normalised(rs, ys, 1.0 / MM);
    let constraint = constraint_name(spec.headline_constraint);
    let curves = vec![
        (
            format!(
                "t_p = {} µm: swept volume (either constraint)",
                sig(t_um, 3)
            ),
            over_radius(at_actual_t.iter().map(|r| r.swept_volume).collect()),
        ),
        (
            format!(
                "t_p = {} µm: centre deflection (either constraint)",
                sig(t_um, 3)
            ),
            over_radius(at_actual_t.iter().map(|r| r.centre).collect()),
        ),
        (
            format!("{constraint}, best t_p at each R_p: swept volume"),
            over_radius(t_ridge.iter().map(|o| o[1].value).collect()),
        ),
        (
            format!("{constraint}, best t_p at each R_p: centre deflection"),
            over_radius(t_ridge.iter().map(|o| o[0].value).collect()),
        ),
    ];
    deflection_panel(
        "b) vs PZT radius".to_string(),
        "PZT radius R_p (mm)",
        curves,
        Marker::vband_around(
            PAPER.radius_mm,
            PAPER.radius_half_mm,
            format!(
                "paper optimum {} ± {} mm",
                PAPER.radius_mm, PAPER.radius_half_mm
            ),
        )
        .with_color(4),
        (r_mm, r.headline.radius / MM, headline_label(spec, r)),
        "mm",
    )
}

/// A joint optimum, labelled with its metric and both dimensions.
fn joint_marker(v: &Variant) -> Marker {
    Marker::point(
        v.thickness / UM,
        v.radius / MM,
        format!(
            "joint optimum, {}: ({} µm, {} mm)",
            metric_name(v.metric),
            sig(v.thickness / UM, 4),
            sig(v.radius / MM, 4)
        ),
    )
}

/// The paper's optimum and the actual PZT as points of the (t_p, R_p) plane.
fn with_the_two_pzts(panel: Panel, t_um: f64, r_mm: f64) -> Panel {
    panel
        .with_marker(
            Marker::point(
                PAPER.thickness_um,
                PAPER.radius_mm,
                format!(
                    "paper optimum ({} µm, {} mm)",
                    PAPER.thickness_um, PAPER.radius_mm
                ),
            )
            .with_color(4),
        )
        .with_marker(
            Marker::point(
                t_um,
                r_mm,
                format!("actual PZT ({} µm, {} mm)", sig(t_um, 3), sig(r_mm, 3)),
            )
            .with_color(6),
        )
}

/// The two ridges of the 2-D objective, which meet at the joint optimum.
fn ridges(f: &ExperimentFile, spec: &PztSizingSpec, r: &PztSizingResult) -> Figure {
    let (t_um, r_mm) = (r.actual.0 / UM, r.actual.1 / MM);
    let (ts, rs, t_ridge) = (&r.thicknesses, &r.radii, &r.thickness_ridge);
    let joint = |m: DeflectionMetric| {
        r.variants.iter().find(|v| {
            v.constraint == spec.headline_constraint && v.metric == m && v.search == Search::Joint
        })
    };
    let best_radius = |ridge: &[Optimum]| -> Vec<[f64; 2]> {
        ts.iter()
            .zip(ridge)
            .map(|(&t, o)| [t / UM, o.x / MM])
            .collect()
    };
    let mut ridge = Panel::new(
        "",
        Axis::linear("PZT thickness t_p (µm)"),
        Axis::linear("PZT radius R_p (mm)"),
    )
    .with_series(
        Series::line(
            "best R_p at each t_p: swept volume",
            best_radius(&r.ridge_volume),
        )
        .with_color(0),
    )
    .with_series(
        Series::dashed(
            "best R_p at each t_p: centre deflection",
            best_radius(&r.ridge_centre),
        )
        .with_color(1),
    )
    .with_series(
        Series::line(
            format!(
                "best t_p at each R_p ({}; centre and swept volume alike)",
                constraint_name(spec.headline_constraint)
            ),
            rs.iter()
                .zip(t_ridge)
                .filter(|(_, o)| !o[1].at_bound)
                .map(|(&r, o)| [o[1].x / UM, r / MM]),
        )
        .with_color(2),
    );
    ridge = with_the_two_pzts(ridge, t_um, r_mm);
    for (m, color) in [
        (DeflectionMetric::SweptVolume, 0),
        (DeflectionMetric::Centre, 1),
    ] {
        if let Some(v) = joint(m) {
            ridge = ridge.with_marker(joint_marker(v).with_color(color));
        }
    }
    Figure::single(
        format!("{}_ridge", f.id),
        format!(
            "PZT sizing: the joint optimum is where the two ridges cross ({})",
            constraint_name(spec.headline_constraint)
        ),
        ridge,
    )
}
