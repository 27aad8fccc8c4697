//! Where the viewer puts a panel's legend: the corner of the plot whose legend box would
//! hide the fewest data points (egui_plot's default, the upper right, sits over the
//! Pareto fronts and the decaying responses, which run into that corner), and the text
//! size: a legend with many entries in egui's body text can cover data in every corner of
//! a small plot (Fig. 6 b, eleven entries in a third of the window), and then its small
//! text is used where that uncovers data.
//!
//! The PNG renderer makes the same choice in pixels ([`crate::plot`]'s legend placement,
//! eight candidate positions); egui_plot offers the four corners, and the box's size is
//! estimated from the labels, since the legend is laid out by egui after this choice.

use super::plot::to_plot;
use crate::figure::{Panel, SeriesStyle};
use crate::plot::scale::AxisScale;
use egui::TextStyle;
use egui_plot::Corner;

/// Approximate legend geometry in points for egui's default body text (measured on a
/// screenshot of the viewer): row height, width per character of the longest label, and
/// the swatch and margins around it.
const BODY: LegendMetrics = LegendMetrics {
    row_height: 19.0,
    char_width: 5.5,
    box_padding: 40.0,
};
/// The same for egui's small text (9 points against the body's 12.5, so the body's
/// metrics scaled by 9/12.5; the swatch shrinks with the row).
const SMALL: LegendMetrics = LegendMetrics {
    row_height: 19.0 * 0.72,
    char_width: 5.5 * 0.72,
    box_padding: 40.0 * 0.72,
};
/// Points interpolated on each segment of a line series, so that a line crossing a corner
/// with no data point inside it still counts there.
const POINTS_PER_SEGMENT: usize = 4;

/// A legend's size as a function of its labels, in points.
#[derive(Debug, Clone, Copy)]
struct LegendMetrics {
    row_height: f64,
    char_width: f64,
    box_padding: f64,
}

/// Where a panel's legend goes and in which text style.
#[derive(Debug, Clone, PartialEq)]
pub struct LegendPlacement {
    /// The corner of the plot.
    pub corner: Corner,
    /// Body text, or small text when that covers fewer data points.
    pub text_style: TextStyle,
}

/// The corner of a `width` × `height` (points) plot of `panel` where the legend covers
/// the fewest data points, and its text style: the body text's best corner, unless every
/// corner of a body-text legend covers data and a small-text legend covers fewer points.
/// Ties (and a panel without legend entries or data) go to the upper right, in this
/// order: upper right, upper left, lower right, lower left.
pub fn legend_placement(panel: &Panel, width: f32, height: f32) -> LegendPlacement {
    let body = LegendPlacement {
        corner: Corner::RightTop,
        text_style: TextStyle::Body,
    };
    let labels: Vec<&str> = panel
        .series
        .iter()
        .map(|s| s.name.as_str())
        .chain(panel.markers.iter().map(|m| m.label()))
        .filter(|l| !l.is_empty())
        .collect();
    let points = plot_points(panel);
    if points.is_empty() || labels.is_empty() {
        return body;
    }
    // The axes as the figure renderer fits them (explicit range, or the data padded).
    let fitted = |axis, k: usize| {
        let values = panel
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(move |p| p[k]));
        let (lo, hi) = AxisScale::fit(axis, values).bounds();
        (lo, hi - lo)
    };
    let (x, y) = (fitted(&panel.x, 0), fitted(&panel.y, 1));
    // Each data point in the unit square of the plot.
    let unit: Vec<[f64; 2]> = points
        .iter()
        .map(|&[px, py]| [(px - x.0) / x.1, (py - y.0) / y.1])
        .collect();
    let longest = labels.iter().map(|l| l.chars().count()).max().unwrap_or(0);
    let best = |m: &LegendMetrics| {
        let box_w =
            ((m.box_padding + m.char_width * longest as f64) / f64::from(width.max(1.0))).min(1.0);
        let box_h =
            (m.row_height * (labels.len() as f64 + 0.5) / f64::from(height.max(1.0))).min(1.0);
        best_corner(&unit, box_w, box_h)
    };
    let (corner, covered) = best(&BODY);
    if covered == 0 {
        return LegendPlacement { corner, ..body };
    }
    match best(&SMALL) {
        (small_corner, small_covered) if small_covered < covered => LegendPlacement {
            corner: small_corner,
            text_style: TextStyle::Small,
        },
        _ => LegendPlacement { corner, ..body },
    }
}

/// The corner where a `box_w` × `box_h` box (fractions of the plot) covers the fewest of
/// `unit` (points in the plot's unit square), and how many it covers there; ties go to
/// the first corner of [`legend_placement`]'s order.
fn best_corner(unit: &[[f64; 2]], box_w: f64, box_h: f64) -> (Corner, usize) {
    let covered = |corner: Corner| {
        let (right, top) = match corner {
            Corner::RightTop => (true, true),
            Corner::LeftTop => (false, true),
            Corner::RightBottom => (true, false),
            Corner::LeftBottom => (false, false),
        };
        unit.iter()
            .filter(|&&[u, v]| {
                let in_x = if right { u >= 1.0 - box_w } else { u <= box_w };
                let in_y = if top { v >= 1.0 - box_h } else { v <= box_h };
                in_x && in_y
            })
            .count()
    };
    [
        Corner::RightTop,
        Corner::LeftTop,
        Corner::RightBottom,
        Corner::LeftBottom,
    ]
    .into_iter()
    .map(|c| (c, covered(c)))
    .min_by_key(|&(_, n)| n)
    .unwrap_or((Corner::RightTop, 0))
}

/// Every drawable point of the panel's series in plot coordinates, lines densified.
fn plot_points(panel: &Panel) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    for series in &panel.series {
        let pts: Vec<Option<[f64; 2]>> = series
            .points
            .iter()
            .map(|&[x, y]| Some([to_plot(&panel.x, x)?, to_plot(&panel.y, y)?]))
            .collect();
        let line = matches!(
            series.style,
            SeriesStyle::Line | SeriesStyle::Dashed | SeriesStyle::LineMarkers
        );
        for pair in pts.windows(2) {
            if let [Some(a), Some(b)] = pair
                && line
            {
                for k in 1..POINTS_PER_SEGMENT {
                    let t = k as f64 / POINTS_PER_SEGMENT as f64;
                    out.push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
                }
            }
        }
        out.extend(pts.into_iter().flatten());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figure::{Axis, Series};

    fn panel(points: Vec<[f64; 2]>, style: SeriesStyle) -> Panel {
        let axis = |label: &str| Axis {
            label: label.into(),
            log: false,
            range: None,
            categories: vec![],
        };
        Panel {
            title: String::new(),
            x: axis("x"),
            y: axis("y"),
            series: vec![Series {
                name: "front".into(),
                points,
                style,
                color: None,
                bar_width: None,
            }],
            markers: vec![],
        }
    }

    #[test]
    fn the_legend_avoids_the_corner_the_data_runs_into() {
        // A curve rising into the upper right: the legend goes to the upper left.
        let rising: Vec<[f64; 2]> = (0..=20).map(|i| [i as f64, (i * i) as f64]).collect();
        let p = panel(rising, SeriesStyle::Line);
        assert_eq!(legend_placement(&p, 400.0, 300.0).corner, Corner::LeftTop);
        // Falling from the upper left: the upper right is free, the default.
        let falling: Vec<[f64; 2]> = (0..=20)
            .map(|i| [i as f64, 1.0 / (1.0 + i as f64)])
            .collect();
        let p = panel(falling, SeriesStyle::Line);
        assert_eq!(legend_placement(&p, 400.0, 300.0).corner, Corner::RightTop);
    }

    #[test]
    fn lines_count_between_their_points_and_markers_only_at_them() {
        let two = vec![[0.0, 0.0], [8.0, 4.0]];
        let line = plot_points(&panel(two.clone(), SeriesStyle::Line));
        assert_eq!(line.len(), 2 + POINTS_PER_SEGMENT - 1);
        assert!(
            line.contains(&[4.0, 2.0]),
            "the segment's midpoint: {line:?}"
        );
        assert_eq!(plot_points(&panel(two, SeriesStyle::Markers)).len(), 2);
        // A non-finite point breaks the line: nothing is interpolated across it.
        let broken = vec![[0.0, 0.0], [f64::NAN, 1.0], [8.0, 4.0]];
        assert_eq!(plot_points(&panel(broken, SeriesStyle::Line)).len(), 2);
    }

    #[test]
    fn nothing_to_avoid_keeps_the_default() {
        let p = panel(vec![], SeriesStyle::Line);
        assert_eq!(legend_placement(&p, 400.0, 300.0).corner, Corner::RightTop);
        let mut p = panel(vec![[0.0, 0.0], [1.0, 1.0]], SeriesStyle::Markers);
        p.series[0].name.clear();
        assert_eq!(legend_placement(&p, 400.0, 300.0).corner, Corner::RightTop);
    }

    #[test]
    fn a_crowded_legend_shrinks_to_small_text_where_that_uncovers_data() {
        // One point near each corner, inside a body-text legend of five 20-character labels
        // (0.375 × 0.35 of a 400 × 300 plot) wherever it goes, outside a small-text one.
        let near_corners = vec![[3.2, 3.2], [6.8, 3.2], [3.2, 6.8], [6.8, 6.8]];
        let mut p = panel(near_corners, SeriesStyle::Markers);
        p.x.range = Some((0.0, 10.0));
        p.y.range = Some((0.0, 10.0));
        p.series[0].name = "a label of 20 chars".into();
        for _ in 0..4 {
            p.series.push(Series {
                points: vec![],
                ..p.series[0].clone()
            });
        }
        let placement = legend_placement(&p, 400.0, 300.0);
        assert_eq!(placement.text_style, TextStyle::Small);
        assert_eq!(placement.corner, Corner::RightTop);
        // A roomier plot keeps the body text.
        let roomy = legend_placement(&p, 800.0, 600.0);
        assert_eq!(roomy.text_style, TextStyle::Body);
    }
}
