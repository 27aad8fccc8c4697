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

/// One front as drawn: its swept values (scaled by `k` on the x axis) and its points.
struct Front<'a> {
    xs: &'a [f64],
    points: &'a [FrontPoint],
    k: f64,
    /// Whether any point of either front was confirmed (the confirmed series are drawn).
    confirmation: bool,
}

impl Front<'_> {
    /// (x·k, f(GP optimum)), NaN at infeasible points (gaps).
    fn gp(&self, f: &dyn Fn(&crate::design::DesignSolution) -> f64) -> Vec<[f64; 2]> {
        self.xs
            .iter()
            .zip(self.points)
            .map(|(x, p)| [x * self.k, p.solution.as_ref().map_or(f64::NAN, f)])
            .collect()
    }

    /// (x·k, f(confirmed design)) of the confirmed points only (unconfirmed ones are
    /// left out, not gaps: the series are markers).
    fn confirmed(&self, f: &dyn Fn(&ConfirmedPoint) -> f64) -> Vec<[f64; 2]> {
        self.xs
            .iter()
            .zip(self.points)
            .filter_map(|(x, p)| p.confirmed.as_ref().map(|c| [x * self.k, f(c)]))
            .collect()
    }

    /// A velocity panel: the GP front, then (with confirmation) the confirmed one.
    fn velocity_panel(&self, title: &str, x: Axis) -> Panel {
        let p = Panel::new(title, x, Axis::linear("optimal velocity U (m/s)")).with_series(
            Series::line_markers("Clarabel optimum", self.gp(&|s| s.gp_velocity)),
        );
        if !self.confirmation {
            return p;
        }
        p.with_series(
            Series::markers(
                "confirmed design, simulated U (sequential GP)",
                self.confirmed(&|c| c.velocity),
            )
            .with_color(2),
        )
    }

    /// The sizes along the GP front, and the confirmed R_o.
    fn sizes_panel(&self, title: &str, x: Axis) -> Panel {
        let mut p = Panel::new(title, x, Axis::log("optimal size (µm)"));
        for (i, name) in [(RO, "R_o"), (L, "l"), (H, "H"), (RD, "R_d"), (TD, "t_d")] {
            let line = self.gp(&|s| s.design.to_array()[i] * 1e6);
            p = p.with_series(Series::line(name, line).with_color(i));
        }
        if self.confirmation {
            let ro = self.confirmed(&|c| c.design.orifice_radius * 1e6);
            p = p.with_series(Series::markers("R_o confirmed", ro).with_color(RO));
        }
        p
    }
}

/// The 2×2 figure: a, b the fronts; c, d the sizes along them.
fn fronts(f: &ExperimentFile, prefix: &str, r: &ParetoResult) -> Figure {
    let confirmation = r.points().any(|p| p.confirmed.is_some());
    let time = Front {
        xs: &r.times,
        points: &r.time_front,
        k: r.burst_period * 1e6,
        confirmation,
    };
    let zeta = Front {
        xs: &r.zetas,
        points: &r.zeta_front,
        k: 1.0,
        confirmation,
    };
    let base_t = r.base_response_time.unwrap_or(f64::NAN) * 1e6;
    let base_z = r.base_min_damping_ratio.unwrap_or(f64::NAN);
    let flight = |x: f64| Marker::point(x, r.base.gp_velocity, "the flight design").with_color(1);
    let time_axis = || Axis::log("response-time bound (µs)");
    let zeta_axis = || Axis::linear("minimum damping ratio zeta_min (-)");
    let panel_a = time
        .velocity_panel("a) velocity vs response-time bound", time_axis())
        .with_marker(flight(base_t));
    let panel_b = zeta
        .velocity_panel("b) velocity vs minimum damping ratio", zeta_axis())
        .with_marker(Marker::vline(1.0, "Helmholtz condition (Eq. 20)"))
        .with_marker(flight(base_z));
    let panel_c = time.sizes_panel("c) sizes along front a", time_axis());
    let panel_d = zeta.sizes_panel("d) sizes along front b", zeta_axis());
    Figure::grid(
        prefix.to_string(),
        f.title.clone(),
        (2, 2),
        vec![panel_a, panel_b, panel_c, panel_d],
    )
}
