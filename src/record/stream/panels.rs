//! A study's figures as rerun entities: one path per panel, one per series and per
//! reference mark, each on the panel's timeline (`time` for a time axis, a sequence
//! timeline named after the swept parameter otherwise).

use super::{
    RecordCounts, RecordError, Recorder, StudyLayout, TIME_TIMELINE, VLINE_DOTS, rgb, serialization,
};
use crate::figure::{Figure, MARKER_COLOR, Marker, Panel, SeriesStyle, palette_color};
use crate::record::names::{SweepTimeline, slug, split_unit, time_axis_scale};
use rerun::components::MarkerShape;
use rerun::{BarChart, Color, Scalars, SeriesLines, SeriesPoints, TimeColumn};
use std::collections::HashSet;

/// How a series is drawn in rerun: lines of a width, or points of a shape and size.
enum Style {
    Lines(f32),
    Points(MarkerShape, f32),
}

/// Names made unique within a panel: a repeated one gets `_2`, `_3`, …
#[derive(Default)]
struct Unique(HashSet<String>);

impl Unique {
    fn name(&mut self, s: String) -> String {
        let mut name = s.clone();
        let mut k = 2;
        while !self.0.insert(name.clone()) {
            name = format!("{s}_{k}");
            k += 1;
        }
        name
    }
}

impl Recorder {
    pub(super) fn record_figure(
        &mut self,
        base: &str,
        fig: &Figure,
        layout: &mut StudyLayout,
        counts: &mut RecordCounts,
    ) -> Result<(), RecordError> {
        let mut used = std::collections::HashSet::new();
        for (pi, panel) in fig.panels.iter().enumerate() {
            let mut name = if panel.title.trim().is_empty() {
                slug(split_unit(&panel.y.label).0)
            } else {
                slug(&panel.title)
            };
            if !used.insert(name.clone()) {
                name = format!("{name}_{pi}");
                used.insert(name.clone());
            }
            let origin = format!("{base}/{name}");
            let axis = PanelAxis::of(panel);
            let what = if panel.title.trim().is_empty() {
                format!("{} vs {}", panel.y.label, panel.x.label)
            } else {
                format!("{}: {} vs {}", panel.title, panel.y.label, panel.x.label)
            };
            // Titles are cut to the view's width: the timeline to pick goes first.
            let (title, timeline) = match &axis {
                PanelAxis::Sweep(t) => (format!("[timeline: {}] {what}", t.name), t.name.clone()),
                PanelAxis::Time(_) => (what.clone(), TIME_TIMELINE.to_string()),
            };
            let bars = self.record_panel(&origin, panel, &axis, counts)?;
            // A panel of bars alone is a bar chart; its marks have no view to show on.
            if bars.len() < panel.series.len() {
                layout
                    .panels
                    .push((format!("{}: {title}", layout.id), origin.clone(), timeline));
            }
            for (bar_title, path) in bars {
                let view = format!("{}: {what}: {bar_title}", layout.id);
                layout.bar_charts.push((view, path));
            }
        }
        Ok(())
    }

    /// Logs a panel; returns its bar series' (legend, entity path), logged as bar charts.
    fn record_panel(
        &self,
        origin: &str,
        panel: &Panel,
        axis: &PanelAxis,
        counts: &mut RecordCounts,
    ) -> Result<Vec<(String, String)>, RecordError> {
        let mut unique = Unique::default();
        let bars = self.record_series(origin, panel, axis, &mut unique, counts)?;
        if bars.len() < panel.series.len() {
            self.record_marks(origin, panel, axis, &mut unique, counts)?;
        }
        Ok(bars)
    }

    /// A bar series as one static bar chart over its x values.
    fn log_bars(
        &self,
        path: &str,
        series: &crate::figure::Series,
        color: Color,
        counts: &mut RecordCounts,
    ) -> Result<(), RecordError> {
        let finite: Vec<[f64; 2]> = (series.points.iter().copied())
            .filter(|[x, y]| x.is_finite() && y.is_finite())
            .collect();
        let width = series.effective_bar_width() as f32;
        self.rec.log_static(
            path,
            &BarChart::new(finite.iter().map(|p| p[1]).collect::<Vec<f64>>())
                .with_abscissa(finite.iter().map(|p| p[0]).collect::<Vec<f64>>())
                .with_widths(vec![width; finite.len()])
                .with_color(color),
        )?;
        counts.series += 1;
        counts.scalars += finite.len();
        Ok(())
    }

    /// Every series of a panel, named by its legend (the y label when it has none); bar
    /// series as bar charts, returned as (legend, path).
    fn record_series(
        &self,
        origin: &str,
        panel: &Panel,
        axis: &PanelAxis,
        unique: &mut Unique,
        counts: &mut RecordCounts,
    ) -> Result<Vec<(String, String)>, RecordError> {
        let mut bars = vec![];
        let (y_name, y_unit) = split_unit(&panel.y.label);
        for (si, series) in panel.series.iter().enumerate() {
            let label = if series.name.trim().is_empty() {
                panel.y.label.clone()
            } else {
                series.name.clone()
            };
            let path = format!("{origin}/{}", unique.name(slug(&label)));
            let color = rgb(palette_color(panel.series_color_index(si)));
            if series.style == SeriesStyle::Bars {
                self.log_bars(&path, series, color, counts)?;
                bars.push((label, path));
                continue;
            }
            let display = match y_unit {
                Some(u) if !label.contains(u) => format!("{label} [{y_name}, {u}]"),
                _ => label,
            };
            let style = match series.style {
                SeriesStyle::Markers => Style::Points(MarkerShape::Circle, 3.0),
                SeriesStyle::Dashed => Style::Lines(1.0),
                _ => Style::Lines(2.0),
            };
            let points = series.points.iter().copied();
            self.log_series(&path, axis, (display, color, style), points, counts)?;
        }
        Ok(bars)
    }

    /// The panel's reference marks: horizontal lines across the data's x extent,
    /// vertical lines and bands as dotted columns over its y extent, points.
    fn record_marks(
        &self,
        origin: &str,
        panel: &Panel,
        axis: &PanelAxis,
        unique: &mut Unique,
        counts: &mut RecordCounts,
    ) -> Result<(), RecordError> {
        let extent = data_extent(panel);
        for marker in &panel.markers {
            let color = rgb(marker.color().map_or(MARKER_COLOR, palette_color));
            let path = format!(
                "{origin}/{}",
                unique.name(format!("ref_{}", slug(marker.label())))
            );
            let Some((points, line)) = mark_points(marker, extent) else {
                continue;
            };
            let name = format!("reference: {}", marker.label());
            let is_point = matches!(marker, Marker::Point { .. });
            let style = match (line, is_point) {
                (true, _) => Style::Lines(1.0),
                (false, true) => Style::Points(MarkerShape::Diamond, 5.0),
                (false, false) => Style::Points(MarkerShape::Circle, 1.5),
            };
            self.log_series(&path, axis, (name, color, style), points, counts)?;
        }
        Ok(())
    }

    /// Logs a series' legend, colour and style at `path`, then sends its finite points.
    fn log_series(
        &self,
        path: &str,
        axis: &PanelAxis,
        (name, color, style): (String, Color, Style),
        points: impl IntoIterator<Item = [f64; 2]>,
        counts: &mut RecordCounts,
    ) -> Result<(), RecordError> {
        match style {
            Style::Lines(width) => self.rec.log_static(
                path,
                &SeriesLines::new()
                    .with_names([name])
                    .with_colors([color])
                    .with_widths([width]),
            )?,
            Style::Points(shape, size) => self.rec.log_static(
                path,
                &SeriesPoints::new()
                    .with_names([name])
                    .with_colors([color])
                    .with_markers([shape])
                    .with_marker_sizes([size]),
            )?,
        }
        let points: Vec<[f64; 2]> = points
            .into_iter()
            .filter(|[x, y]| x.is_finite() && y.is_finite())
            .collect();
        counts.scalars += self.send_points(path, axis, &points)?;
        counts.series += 1;
        Ok(())
    }

    /// Sends `[x, y]` points of one series on the panel's timeline; returns how many.
    fn send_points(
        &self,
        path: &str,
        axis: &PanelAxis,
        points: &[[f64; 2]],
    ) -> Result<usize, RecordError> {
        if points.is_empty() {
            return Ok(0);
        }
        let index = match axis {
            PanelAxis::Time(seconds_per_unit) => TimeColumn::new_duration_secs(
                TIME_TIMELINE,
                points.iter().map(|p| p[0] * seconds_per_unit),
            ),
            PanelAxis::Sweep(t) => {
                let ticks: Vec<i64> = points.iter().map(|p| t.tick(p[0])).collect();
                // A sweep timeline is named after its axis label, never empty.
                let name = rerun::TimelineName::try_new(&t.name)
                    .unwrap_or_else(|_| rerun::TimelineName::from("swept parameter"));
                TimeColumn::new_sequence(name, ticks)
            }
        };
        let values = Scalars::new(points.iter().map(|p| p[1]));
        self.rec.send_columns(
            path,
            [index],
            values.columns_of_unit_batches().map_err(serialization)?,
        )?;
        Ok(points.len())
    }
}

/// The x and y extent of a panel's finite data, (x_min, x_max, y_min, y_max); None
/// when it has none.
fn data_extent(panel: &Panel) -> Option<(f64, f64, f64, f64)> {
    let xs = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p[0]))
        .filter(|x| x.is_finite());
    let (x_min, x_max) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    let ys = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p[1]))
        .filter(|y| y.is_finite());
    let (y_min, y_max) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
        (a.min(y), b.max(y))
    });
    (x_min <= x_max && y_min <= y_max).then_some((x_min, x_max, y_min, y_max))
}

/// The points that show a reference mark on a time-series view, and whether they are
/// joined: a horizontal line across the data's x extent, a vertical line (or a band's
/// two) as dots over its y extent, a point. None for a line or band without data.
fn mark_points(
    marker: &Marker,
    extent: Option<(f64, f64, f64, f64)>,
) -> Option<(Vec<[f64; 2]>, bool)> {
    if let Marker::Point { x, y, .. } = *marker {
        return Some((vec![[x, y]], false));
    }
    let (x_min, x_max, y_min, y_max) = extent?;
    let vertical = |x: f64| -> Vec<[f64; 2]> {
        (0..VLINE_DOTS)
            .map(|i| {
                let s = i as f64 / (VLINE_DOTS - 1) as f64;
                [x, y_min + s * (y_max - y_min)]
            })
            .collect()
    };
    match *marker {
        Marker::HLine { y, .. } => Some((vec![[x_min, y], [x_max, y]], true)),
        Marker::VLine { x, .. } => Some((vertical(x), false)),
        Marker::VBand { x0, x1, .. } => {
            let mut p = vertical(x0);
            p.extend(vertical(x1));
            Some((p, false))
        }
        Marker::Point { .. } => None,
    }
}

/// How a panel's x axis maps onto rerun's timelines.
#[derive(Debug, Clone)]
pub(super) enum PanelAxis {
    /// A time axis: x × this factor is seconds on [`TIME_TIMELINE`].
    Time(f64),
    /// A swept parameter: its own sequence timeline.
    Sweep(SweepTimeline),
}

impl PanelAxis {
    pub(super) fn of(panel: &Panel) -> PanelAxis {
        match time_axis_scale(&panel.x.label) {
            Some(scale) => PanelAxis::Time(scale),
            None => {
                let xs: Vec<f64> = panel
                    .series
                    .iter()
                    .flat_map(|s| s.points.iter().map(|p| p[0]))
                    .collect();
                PanelAxis::Sweep(SweepTimeline::for_axis(&panel.x.label, &xs))
            }
        }
    }
}
