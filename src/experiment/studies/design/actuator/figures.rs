//! The `actuator` figures: the optimum drawn to scale (with a confirmation, the
//! confirmed design too: it is the one the coupled model vouches for, and its sizes
//! differ from the GP's), and the simulated puff against the GP's estimate and the
//! response-time bound.

use super::ActuatorResult;
use crate::design::problem::{DesignVector, Performance};
use crate::design::verify::SimulationCheck;
use crate::experiment::spec::{DesignSpec, ExperimentFile};
use crate::experiment::studies::common::marks::{value_line, value_point};
use crate::experiment::studies::common::sig;
use crate::experiment::studies::design::result_prefix;
use crate::figure::{Axis, Figure, Marker, Panel, Series};

/// The design to scale, and the simulated puff when the file asks for the simulation.
pub fn figures(f: &ExperimentFile, _: &DesignSpec, r: &ActuatorResult) -> Vec<Figure> {
    let prefix = result_prefix(&f.id);
    let mut figures = vec![layout(&prefix, r)];
    if let Some(s) = &r.simulation {
        figures.push(puff(f, &prefix, r, s));
    }
    if let Some(c) = &r.confirmation {
        figures.push(super::confirmation::convergence_figure(
            &prefix, &f.title, r, c,
        ));
    }
    if let Some(p) = &r.power {
        figures.push(super::confirmation::power_figure(&prefix, &f.title, p));
    }
    figures
}

/// Cross-section of the design drawn to scale (µm): PZT, diaphragm, cavity, lid with
/// the orifice, and the clamping walls; the whole device and the orifice region. With a
/// confirmation, a second row draws the confirmed design the same way.
fn layout(id: &str, r: &ActuatorResult) -> Figure {
    let gp = Drawing::new(r, &r.solution.design, &r.solution.performance);
    let Some(c) = &r.confirmation else {
        return Figure::grid(
            id.to_string(),
            "The Clarabel optimum drawn to scale",
            (2, 1),
            gp.sections(
                "a) the whole device, to scale",
                "b) the orifice region, to scale",
            )
            .to_vec(),
        );
    };
    let confirmed = Drawing::new(r, &c.design.design, &c.design.performance);
    let mut panels = gp
        .sections(
            &format!(
                "a) the Clarabel (GP) optimum, to scale: GP estimate {} m/s, simulated {} m/s",
                sig(r.solution.gp_velocity, 4),
                sig(c.iterations[0].simulated_velocity, 4)
            ),
            "b) the GP optimum's orifice region, to scale",
        )
        .to_vec();
    panels.extend(confirmed.sections(
        &format!(
            "c) the confirmed design (sequential GP), to scale: simulated {} m/s",
            sig(c.design.run.peak_velocity, 4)
        ),
        "d) the confirmed design's orifice region, to scale",
    ));
    Figure::grid(
        id.to_string(),
        "The Clarabel optimum and the design the coupled model confirms, drawn to scale",
        (2, 2),
        panels,
    )
}

/// The optimum's sizes as drawn, µm.
struct Drawing {
    ro: f64,
    l: f64,
    h: f64,
    rd: f64,
    td: f64,
    rp: f64,
    tp: f64,
    /// Where the walls end.
    outer: f64,
    /// The PZT's underside and the lid's top.
    bottom: f64,
    top: f64,
}

/// A closed rectangle.
fn rect(x0: f64, x1: f64, y0: f64, y1: f64) -> Vec<[f64; 2]> {
    vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]
}

impl Drawing {
    /// The sizes `d` (with their PZT, from `perf`) of `r`'s problem.
    fn new(r: &ActuatorResult, d: &DesignVector, perf: &Performance) -> Drawing {
        let u = 1e6;
        let (ro, l, h, rd, td) = (
            d.orifice_radius * u,
            d.orifice_length * u,
            d.cavity_height * u,
            d.diaphragm_radius * u,
            d.diaphragm_thickness * u,
        );
        let (rp, tp) = (perf.piezo_radius * u, perf.piezo_thickness * u);
        // Walls out to half the array pitch when one is required, else a tenth of R_d.
        let outer = r
            .requirements
            .max_diaphragm_diameter
            .map_or(1.1 * rd, |pitch| (0.5 * pitch * u).max(1.05 * rd));
        Drawing {
            ro,
            l,
            h,
            rd,
            td,
            rp,
            tp,
            outer,
            bottom: -td - tp,
            top: h + l,
        }
    }

    /// The outlines in drawing order: legend (empty: none), polygon, dashed, colour.
    fn parts(&self) -> Vec<(String, Vec<[f64; 2]>, bool, usize)> {
        let (ro, l, h, rd, td) = (self.ro, self.l, self.h, self.rd, self.td);
        let (rp, tp, outer, bottom, top) = (self.rp, self.tp, self.outer, self.bottom, self.top);
        vec![
            (
                format!("PZT: R_p = {} µm, t_p = {} µm", sig(rp, 3), sig(tp, 3)),
                rect(-rp, rp, bottom, -td),
                false,
                1,
            ),
            (
                format!(
                    "diaphragm: R_d = {} µm, t_d = {} µm",
                    sig(rd, 3),
                    sig(td, 3)
                ),
                rect(-rd, rd, -td, 0.0),
                false,
                0,
            ),
            (
                format!("cavity: H = {} µm", sig(h, 3)),
                rect(-rd, rd, 0.0, h),
                true,
                5,
            ),
            (
                format!("lid: l = {} µm, orifice R_o = {} µm", sig(l, 3), sig(ro, 3)),
                rect(ro, outer, h, top),
                false,
                6,
            ),
            (String::new(), rect(-outer, -ro, h, top), false, 6),
            ("walls".into(), rect(rd, outer, bottom, h), false, 2),
            (String::new(), rect(-outer, -rd, bottom, h), false, 2),
        ]
    }

    /// The whole device (with the legend) and the orifice region, captioned.
    fn sections(&self, whole: &str, zoom: &str) -> [Panel; 2] {
        let zoom_half = (6.0 * self.ro)
            .max(1.6 * (self.top - self.bottom))
            .min(1.1 * self.outer);
        [
            self.section(whole, 1.1 * self.outer, true),
            self.section(zoom, zoom_half, false),
        ]
    }

    /// A panel `2 half_width` wide around the axis; with `legend`, the parts named.
    fn section(&self, caption: &str, half_width: f64, legend: bool) -> Panel {
        let mut panel = Panel::new(
            caption,
            Axis::linear("radial position r (µm)"),
            Axis::linear("height above the diaphragm (µm)"),
        );
        for (name, outline, dashed, color) in self.parts() {
            let name = if legend { name } else { String::new() };
            let series = if dashed {
                Series::dashed(name, outline)
            } else {
                Series::line(name, outline)
            };
            panel = panel.with_series(series.with_color(color));
        }
        panel = panel.with_marker(Marker::vline(0.0, if legend { "axis" } else { "" }));
        // Equal um per pixel on both axes: the plot area of a default panel is about
        // 1.55 times wider than high once the axes and the caption are drawn.
        let height = 2.0 * half_width / 1.55;
        let y_mid = 0.5 * (self.bottom + self.top);
        panel.x.range = Some((-half_width, half_width));
        panel.y.range = Some((y_mid - 0.5 * height, y_mid + 0.5 * height));
        panel
    }
}

/// The simulated puff of the optimum.
fn puff(f: &ExperimentFile, prefix: &str, r: &ActuatorResult, s: &SimulationCheck) -> Figure {
    let sol = &r.solution;
    let bound = r.requirements.max_response_time;
    let trace: Vec<[f64; 2]> = s.run.trace.iter().map(|[t, u]| [t * 1e6, *u]).collect();
    let mut panel = Panel::new(
        "",
        Axis::linear("time after the step t (µs)"),
        Axis::linear("jet velocity U (m/s)"),
    )
    .with_series(Series::line("coupled simulation", trace))
    .with_marker(
        Marker::hline(
            sol.gp_velocity,
            format!("GP estimate {} m/s", sig(sol.gp_velocity, 3)),
        )
        .with_color(1),
    )
    .with_marker(Marker::hline(0.0, "U = 0"));
    if let Some(b) = bound {
        panel =
            panel.with_marker(value_line(b * 1e6, "response-time bound", 3, "µs").with_color(3));
    }
    if let Some(t) = s.run.puff_duration {
        panel = panel.with_marker(
            value_point(
                t * 1e6,
                s.run.peak_velocity / std::f64::consts::E,
                "U = peak/e at",
                3,
                "µs",
            )
            .with_color(2),
        );
    }
    Figure::single(
        format!("{prefix}.puff"),
        format!("{}: simulated puff of the optimum", f.title),
        panel,
    )
}
