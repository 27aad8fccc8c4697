//! Where the viewer puts a panel's legend: the corner of the plot whose legend box would
//! hide the fewest data points (egui_plot's default, the upper right, sits over the
//! Pareto fronts and the decaying responses, which run into that corner).
//!
//! The PNG renderer makes the same choice in pixels ([`crate::plot`]'s legend placement,
//! eight candidate positions); egui_plot offers the four corners, and the box's size is
//! estimated from the labels, since the legend is laid out by egui after this choice.

use super::plot::to_plot;
use crate::figure::{Panel, SeriesStyle};
use crate::plot::scale::AxisScale;
use egui_plot::Corner;

/// Approximate legend geometry in points (egui's default body text, measured on a
/// screenshot of the viewer): row height, width
/// per character of the longest label, and the swatch and margins around it.
const ROW_HEIGHT: f64 = 19.0;
const CHAR_WIDTH: f64 = 5.5;
const BOX_PADDING: f64 = 40.0;
/// Points interpolated on each segment of a line series, so that a line crossing a corner
/// with no data point inside it still counts there.
const POINTS_PER_SEGMENT: usize = 4;

/// The corner of a `width` × `height` (points) plot of `panel` where the legend covers
/// the fewest data points; ties (and a panel without legend entries or data) go to the
/// upper right, in this order: upper right, upper left, lower right, lower left.
pub fn legend_corner(panel: &Panel, width: f32, height: f32) -> Corner {
    let labels: Vec<&str> = panel
        .series
        .iter()
        .map(|s| s.name.as_str())
        .chain(panel.markers.iter().map(|m| m.label()))
        .filter(|l| !l.is_empty())
        .collect();
    let points = plot_points(panel);
    if points.is_empty() || labels.is_empty() {
        return Corner::RightTop;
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
    let longest = labels.iter().map(|l| l.chars().count()).max().unwrap_or(0);
    let box_w = ((BOX_PADDING + CHAR_WIDTH * longest as f64) / f64::from(width.max(1.0))).min(1.0);
    let box_h = (ROW_HEIGHT * (labels.len() as f64 + 0.5) / f64::from(height.max(1.0))).min(1.0);
    let covered = |corner: &Corner| {
        let (right, top) = match corner {
            Corner::RightTop => (true, true),
            Corner::LeftTop => (false, true),
            Corner::RightBottom => (true, false),
            Corner::LeftBottom => (false, false),
        };
        points
            .iter()
            .filter(|&&[px, py]| {
                let (u, v) = ((px - x.0) / x.1, (py - y.0) / y.1);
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
    .min_by_key(covered)
    .unwrap_or(Corner::RightTop)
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
        assert_eq!(legend_corner(&p, 400.0, 300.0), Corner::LeftTop);
        // Falling from the upper left: the upper right is free, the default.
        let falling: Vec<[f64; 2]> = (0..=20)
            .map(|i| [i as f64, 1.0 / (1.0 + i as f64)])
            .collect();
        let p = panel(falling, SeriesStyle::Line);
        assert_eq!(legend_corner(&p, 400.0, 300.0), Corner::RightTop);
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
        assert_eq!(legend_corner(&p, 400.0, 300.0), Corner::RightTop);
        let mut p = panel(vec![[0.0, 0.0], [1.0, 1.0]], SeriesStyle::Markers);
        p.series[0].name.clear();
        assert_eq!(legend_corner(&p, 400.0, 300.0), Corner::RightTop);
    }
}
