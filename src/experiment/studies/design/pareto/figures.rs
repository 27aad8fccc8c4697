//! The Pareto figure: the optimal velocity along both fronts, with the flight design,
//! and the optimal sizes along each; with confirmation, the confirmed designs' simulated
//! velocity and orifice radius next to the GP's (what the coupled model gives vs the GP).

use super::compute::ConfirmedPoint;
use super::{FrontPoint, ParetoResult};
use crate::design::problem::{H, L, RD, RO, TD};
use crate::experiment::spec::{DesignSpec, ExperimentFile};
use crate::experiment::studies::design::result_prefix;
use crate::figure::{Axis, Figure, Marker, Panel, Series};

/// The figure.
pub fn figures(f: &ExperimentFile, _: &DesignSpec, r: &ParetoResult) -> Vec<Figure> {
    vec![fronts(f, &result_prefix(&f.id), r)]
}

/// The 2×2 figure: a, b the fronts; c, d the sizes along them.
fn fronts(f: &ExperimentFile, prefix: &str, r: &ParetoResult) -> Figure {
    let to_us = r.burst_period * 1e6;
    let velocity = |xs: &[f64], front: &[FrontPoint], k: f64| -> Vec<[f64; 2]> {
        xs.iter()
            .zip(front)
            .map(|(x, p)| {
                [
                    x * k,
                    p.solution.as_ref().map_or(f64::NAN, |s| s.gp_velocity),
                ]
            })
            .collect()
    };
    let size = |xs: &[f64], front: &[FrontPoint], k: f64, i: usize| -> Vec<[f64; 2]> {
        xs.iter()
            .zip(front)
            .map(|(x, p)| {
                [
                    x * k,
                    p.solution
                        .as_ref()
                        .map_or(f64::NAN, |s| s.design.to_array()[i] * 1e6),
                ]
            })
            .collect()
    };
    // The confirmed points only (no NaN gaps: unconfirmed points are scattered).
    let confirmed =
        |xs: &[f64], front: &[FrontPoint], k: f64, f: &dyn Fn(&ConfirmedPoint) -> f64| {
            xs.iter()
                .zip(front)
                .filter_map(|(x, p)| p.confirmed.as_ref().map(|c| [x * k, f(c)]))
                .collect::<Vec<_>>()
        };
    let any_confirmed = r
        .time_front
        .iter()
        .chain(&r.zeta_front)
        .any(|p| p.confirmed.is_some());
    let with_confirmed = |p: Panel, xs: &[f64], front: &[FrontPoint], k: f64| {
        if !any_confirmed {
            return p;
        }
        p.with_series(
            Series::markers(
                "confirmed design, simulated U (sequential GP)",
                confirmed(xs, front, k, &|c| c.velocity),
            )
            .with_color(2),
        )
    };
    let base_t = r.base_response_time.unwrap_or(f64::NAN) * 1e6;
    let base_z = r.base_min_damping_ratio.unwrap_or(f64::NAN);
    let sizes_panel = |title: &str, x: Axis, xs: &[f64], front: &[FrontPoint], k: f64| {
        let mut p = Panel::new(title, x, Axis::log("optimal size (µm)"));
        for (i, name) in [(RO, "R_o"), (L, "l"), (H, "H"), (RD, "R_d"), (TD, "t_d")] {
            p = p.with_series(Series::line(name, size(xs, front, k, i)).with_color(i));
        }
        if any_confirmed {
            p = p.with_series(
                Series::markers(
                    "R_o confirmed",
                    confirmed(xs, front, k, &|c| c.design.orifice_radius * 1e6),
                )
                .with_color(RO),
            );
        }
        p
    };
    let panel_a = with_confirmed(
        Panel::new(
            "a) velocity vs response-time bound",
            Axis::log("response-time bound (µs)"),
            Axis::linear("optimal velocity U (m/s)"),
        )
        .with_series(Series::line_markers(
            "Clarabel optimum",
            velocity(&r.times, &r.time_front, to_us),
        ))
        .with_marker(Marker::point(base_t, r.base.gp_velocity, "the flight design").with_color(1)),
        &r.times,
        &r.time_front,
        to_us,
    );
    let panel_b = with_confirmed(
        Panel::new(
            "b) velocity vs minimum damping ratio",
            Axis::linear("minimum damping ratio zeta_min (-)"),
            Axis::linear("optimal velocity U (m/s)"),
        )
        .with_series(Series::line_markers(
            "Clarabel optimum",
            velocity(&r.zetas, &r.zeta_front, 1.0),
        ))
        .with_marker(Marker::vline(1.0, "Helmholtz condition (Eq. 20)"))
        .with_marker(Marker::point(base_z, r.base.gp_velocity, "the flight design").with_color(1)),
        &r.zetas,
        &r.zeta_front,
        1.0,
    );
    let panel_c = sizes_panel(
        "c) sizes along front a",
        Axis::log("response-time bound (µs)"),
        &r.times,
        &r.time_front,
        to_us,
    );
    let panel_d = sizes_panel(
        "d) sizes along front b",
        Axis::linear("minimum damping ratio zeta_min (-)"),
        &r.zetas,
        &r.zeta_front,
        1.0,
    );
    Figure::grid(
        prefix.to_string(),
        f.title.clone(),
        (2, 2),
        vec![panel_a, panel_b, panel_c, panel_d],
    )
}
