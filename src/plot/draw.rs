//! Drawing a [`Figure`] on any plotters backend.
//!
//! Generic over the backend so that the PNG and the SVG of a figure come from the
//! same code and cannot drift apart. Geometry is clipped in axis space (see
//! `scale`) before it reaches plotters; text sizes scale with the panel so a 2×2
//! grid stays as readable as a single panel. The legend is drawn here rather than by
//! plotters so that it can include markers and bands, and so that it can be placed
//! where it hides the least data.

use super::legend::{LegendEntry, Swatch, draw_legend};
use super::scale::{AxisScale, ClipRect};
use super::series::{draw_series, sample_line};
use crate::figure::{Figure, MARKER_COLOR, Marker, Panel, SeriesStyle, palette_color};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Font family registered by `super::ensure_font`.
const FAMILY: &str = "sans-serif";
/// Grey of bands without a colour of their own.
const BAND_GREY: [u8; 3] = [120, 120, 120];
pub(super) const BAND_ALPHA: f64 = 0.18;
/// Fill opacity of bars: overlapping bars of two series stay readable.
pub(super) const BAR_ALPHA: f64 = 0.6;

/// Pixel sizes of one panel's text and strokes, from the font scale.
#[derive(Debug, Clone, Copy)]
pub(super) struct Sizes {
    pub(super) title: f64,
    pub(super) caption: f64,
    pub(super) desc: f64,
    pub(super) tick: f64,
    pub(super) legend: f64,
    pub(super) line: u32,
    /// Axis, grid and border strokes: one pixel of the final image.
    pub(super) thin: u32,
    pub(super) point: i32,
    pub(super) margin: i32,
    pub(super) tick_mark: i32,
    pub(super) dash: f64,
    pub(super) gap: f64,
    /// Factor on measured text widths. An SVG viewer draws text in its own
    /// sans-serif, often wider than the embedded font used for measuring, so SVG
    /// layouts reserve more room.
    pub(super) text_slack: f64,
}

impl Sizes {
    pub(super) fn new(scale: f64, text_slack: f64) -> Self {
        let s = scale.clamp(0.25, 16.0);
        let px = |v: f64| (v * s).round().max(1.0);
        Self {
            title: px(34.0).max(12.0),
            caption: px(28.0).max(11.0),
            desc: px(24.0).max(10.0),
            tick: px(20.0).max(9.0),
            legend: px(21.0).max(9.0),
            line: px(3.0) as u32,
            thin: px(1.0) as u32,
            point: px(5.0) as i32,
            margin: px(14.0) as i32,
            tick_mark: px(6.0) as i32,
            dash: px(12.0),
            gap: px(7.0),
            text_slack: text_slack.clamp(1.0, 2.0),
        }
    }
}

fn rgb(c: [u8; 3]) -> RGBColor {
    RGBColor(c[0], c[1], c[2])
}

pub(super) fn font(size: f64) -> TextStyle<'static> {
    (FAMILY, size).into_font().color(&BLACK)
}

pub(super) fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Draws the whole figure on `root`: a title strip `title_h` pixels high (if the
/// figure has a title), then the panel grid; text sizes are scaled by `font_scale`,
/// room for text by `text_slack` (see `Sizes::text_slack`).
pub(crate) fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    font_scale: f64,
    title_h: u32,
    text_slack: f64,
) -> Result<(), String> {
    let sizes = Sizes::new(font_scale, text_slack);
    root.fill(&WHITE).map_err(err)?;
    let body = if fig.title.trim().is_empty() {
        root.clone()
    } else {
        let (top, body) = root.split_vertically(title_h as i32);
        let (w, h) = top.dim_in_pixel();
        top.draw_text(
            fig.title.trim(),
            &font(sizes.title).pos(Pos::new(HPos::Center, VPos::Center)),
            (w as i32 / 2, h as i32 / 2 + 2),
        )
        .map_err(err)?;
        body
    };
    let (_, cols) = fig.effective_layout();
    let cells = body.split_evenly(fig.effective_layout());
    let mut layouts = Vec::with_capacity(fig.panels.len());
    for (panel, cell) in fig.panels.iter().zip(&cells) {
        layouts.push(PanelLayout::new(cell, panel, &sizes)?);
    }
    let n = layouts.len();
    for i in 0..n {
        let y_area = (i % cols..n).step_by(cols).map(|j| layouts[j].y_area).max();
        let x_area = (i / cols * cols..n.min(i / cols * cols + cols))
            .map(|j| layouts[j].x_area)
            .max();
        layouts[i].y_area = y_area.unwrap_or(layouts[i].y_area);
        layouts[i].x_area = x_area.unwrap_or(layouts[i].x_area);
    }
    for ((panel, cell), layout) in fig.panels.iter().zip(&cells).zip(layouts) {
        draw_panel(cell, panel, &sizes, layout)?;
    }
    root.present().map_err(err)
}

/// The x values the panel shows (points and markers), for fitting the x axis.
fn x_values(panel: &Panel) -> Vec<f64> {
    let mut v: Vec<f64> = panel
        .series
        .iter()
        .flat_map(|s| {
            // A bar's edges, not only its centre, must be inside the axis.
            let half = match s.style {
                SeriesStyle::Bars => 0.5 * s.effective_bar_width(),
                _ => 0.0,
            };
            s.points
                .iter()
                .flat_map(move |p| [p[0] - half, p[0] + half])
        })
        .collect();
    for m in &panel.markers {
        match m {
            Marker::VLine { x, .. } | Marker::Point { x, .. } => v.push(*x),
            Marker::VBand { x0, x1, .. } => v.extend([*x0, *x1]),
            Marker::HLine { .. } => {}
        }
    }
    v
}

/// The y values of points inside the visible x range, so that a zoomed x axis also
/// zooms y onto what is shown.
fn y_values(panel: &Panel, x: &AxisScale) -> Vec<f64> {
    let visible = |px: f64| x.to_axis(px).is_some_and(|t| x.contains(t));
    let mut v: Vec<f64> = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter())
        .filter(|p| visible(p[0]))
        .map(|p| p[1])
        .collect();
    if panel.series.iter().any(|s| s.style == SeriesStyle::Bars) && !panel.y.log {
        v.push(0.0); // bars stand on zero
    }
    for m in &panel.markers {
        match m {
            Marker::HLine { y, .. } => v.push(*y),
            Marker::Point { x: px, y, .. } if visible(*px) => v.push(*y),
            _ => {}
        }
    }
    v
}

fn marker_color(m: &Marker) -> RGBColor {
    match (m.color(), m) {
        (Some(i), _) => rgb(palette_color(i)),
        (None, Marker::VBand { .. }) => rgb(BAND_GREY),
        (None, _) => rgb(MARKER_COLOR),
    }
}

/// Axes, ticks and label-area sizes of one panel, computed before drawing so that
/// panels sharing a grid column (row) can share the y (x) label width and line up.
struct PanelLayout {
    x: AxisScale,
    y: AxisScale,
    n_x: usize,
    n_y: usize,
    x_ticks: Vec<(f64, String)>,
    y_ticks: Vec<(f64, String)>,
    x_area: i32,
    y_area: i32,
    right_margin: i32,
}

impl PanelLayout {
    fn new<DB: DrawingBackend>(
        cell: &DrawingArea<DB, Shift>,
        panel: &Panel,
        sz: &Sizes,
    ) -> Result<Self, String> {
        let x = AxisScale::fit(&panel.x, x_values(panel));
        let y = AxisScale::fit(&panel.y, y_values(panel, &x));

        let (cell_w, cell_h) = cell.dim_in_pixel();
        let n_x = ((f64::from(cell_w) / (sz.tick * 7.0)) as usize).clamp(3, 10);
        let n_y = ((f64::from(cell_h) / (sz.tick * 4.5)) as usize).clamp(3, 10);
        let x_ticks = x.ticks(n_x);
        let y_ticks = y.ticks(n_y);

        let tick_font = font(sz.tick);
        let text_w = |s: &str| {
            cell.estimate_text_size(s, &tick_font)
                .map(|(w, _)| (f64::from(w) * sz.text_slack).ceil() as i32)
                .map_err(err)
        };
        let mut y_tick_w = 0;
        for (_, l) in &y_ticks {
            y_tick_w = y_tick_w.max(text_w(l)?);
        }
        let last_x_tick_w = match x_ticks.last() {
            Some((_, l)) => text_w(l)?,
            None => 0,
        };
        let label_dist = sz.tick_mark * 2;
        let desc_room = |label: &str| {
            if label.trim().is_empty() {
                0
            } else {
                (sz.desc * 1.35) as i32
            }
        };
        Ok(Self {
            n_x,
            n_y,
            x_area: label_dist + sz.tick as i32 + desc_room(&panel.x.label) + sz.margin / 2,
            y_area: label_dist + y_tick_w + desc_room(&panel.y.label) + sz.margin / 2,
            // The last x label is centred on the axis end and must not be cut off.
            right_margin: sz.margin.max(last_x_tick_w / 2 + sz.margin / 2),
            x,
            y,
            x_ticks,
            y_ticks,
        })
    }
}

fn draw_panel<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    panel: &Panel,
    sz: &Sizes,
    layout: PanelLayout,
) -> Result<(), String> {
    let (x, y) = (layout.x.clone(), layout.y.clone());
    let chart = panel_chart(cell, panel, sz, layout)?;
    let canvas = Canvas {
        area: chart.plotting_area(),
        rect: ClipRect::of(&x, &y),
        x: &x,
        y: &y,
        sz,
    };
    let mut legend: Vec<LegendEntry> = Vec::new();
    // Pixels covered by data, for placing the legend: (x, y, weight).
    let mut covered: Vec<(i32, i32, f64)> = Vec::new();
    // Bands are drawn first (they are background) but listed among the other markers,
    // after the series.
    let band_entries = draw_bands(&canvas, panel, &mut covered)?;
    let series_start = covered.len();
    let mut any_data = false;
    for (i, s) in panel.series.iter().enumerate() {
        let color = rgb(palette_color(panel.series_color_index(i)));
        any_data |= draw_series(&canvas, s, color, &mut covered)?;
        if !s.name.is_empty() {
            legend.push(LegendEntry {
                label: s.name.clone(),
                swatch: Swatch::Series(s.style),
                color,
            });
        }
    }
    let series = series_start..covered.len();
    draw_markers(&canvas, panel, band_entries, &mut covered, &mut legend)?;
    let area = canvas.area;
    let (xr, yr) = area.get_pixel_range();
    let plot = area.strip_coord_spec();
    if !any_data && panel.markers.is_empty() {
        let (w, h) = plot.dim_in_pixel();
        plot.draw_text(
            "no data",
            &font(sz.desc)
                .color(&RGBColor(130, 130, 130))
                .pos(Pos::new(HPos::Center, VPos::Center)),
            (w as i32 / 2, h as i32 / 2),
        )
        .map_err(err)?;
    }
    let covered: Vec<(i32, i32, f64)> = covered
        .into_iter()
        .map(|(cx, cy, w)| (cx - xr.start, cy - yr.start, w))
        .collect();
    draw_legend(&plot, &legend, &covered, series, sz)
}

/// Where a panel's data is drawn: the plotting area, its axes, the clip rectangle in
/// axis space and the sizes.
pub(super) struct Canvas<'a, DB: DrawingBackend> {
    pub(super) area: &'a DrawingArea<DB, Cartesian2d<AxisScale, AxisScale>>,
    pub(super) x: &'a AxisScale,
    pub(super) y: &'a AxisScale,
    pub(super) rect: ClipRect,
    pub(super) sz: &'a Sizes,
}

impl<DB: DrawingBackend> Canvas<'_, DB> {
    pub(super) fn px(&self, p: (f64, f64)) -> (i32, i32) {
        self.area.map_coordinate(&p)
    }
}

/// The panel's chart: margins, caption, and the mesh with its ticks and axis labels.
fn panel_chart<'a, DB: DrawingBackend>(
    cell: &'a DrawingArea<DB, Shift>,
    panel: &Panel,
    sz: &Sizes,
    layout: PanelLayout,
) -> Result<ChartContext<'a, DB, Cartesian2d<AxisScale, AxisScale>>, String> {
    let PanelLayout {
        x,
        y,
        n_x,
        n_y,
        x_ticks,
        y_ticks,
        x_area,
        y_area,
        right_margin,
    } = layout;
    let tick_font = font(sz.tick);

    let mut builder = ChartBuilder::on(cell);
    builder
        .margin_top(sz.margin)
        .margin_bottom(sz.margin / 2)
        .margin_left(sz.margin / 2)
        .margin_right(right_margin)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area);
    if !panel.title.trim().is_empty() {
        builder.caption(panel.title.trim(), font(sz.caption));
    }
    let mut chart = builder
        .build_cartesian_2d(x.clone(), y.clone())
        .map_err(err)?;

    let label_of = |ticks: &[(f64, String)], span: f64, t: f64| {
        ticks
            .iter()
            .find(|(p, _)| (p - t).abs() <= 1e-6 * span)
            .map(|(_, l)| l.clone())
            .unwrap_or_default()
    };
    let fmt_x = |t: &f64| label_of(&x_ticks, x.hi() - x.lo(), *t);
    let fmt_y = |t: &f64| label_of(&y_ticks, y.hi() - y.lo(), *t);
    let mut mesh = chart.configure_mesh();
    mesh.x_labels(n_x)
        .y_labels(n_y)
        .x_label_formatter(&fmt_x)
        .y_label_formatter(&fmt_y)
        .label_style(tick_font.clone())
        .axis_desc_style(font(sz.desc))
        .bold_line_style(BLACK.mix(0.16).stroke_width(sz.thin))
        .light_line_style(BLACK.mix(0.04).stroke_width(sz.thin))
        .axis_style(BLACK.stroke_width(sz.thin))
        .set_all_tick_mark_size(sz.tick_mark);
    if !panel.x.label.trim().is_empty() {
        mesh.x_desc(panel.x.label.trim());
    }
    if !panel.y.label.trim().is_empty() {
        mesh.y_desc(panel.y.label.trim());
    }
    mesh.draw().map_err(err)?;
    Ok(chart)
}

/// Draws the bands (background); returns their legend rows with their marker index.
fn draw_bands<DB: DrawingBackend>(
    c: &Canvas<'_, DB>,
    panel: &Panel,
    covered: &mut Vec<(i32, i32, f64)>,
) -> Result<Vec<(usize, LegendEntry)>, String> {
    let (x, y, sz) = (c.x, c.y, c.sz);
    let mut band_entries: Vec<(usize, LegendEntry)> = Vec::new();
    for (mi, m) in panel.markers.iter().enumerate() {
        let Marker::VBand { x0, x1, label, .. } = m else {
            continue;
        };
        let (Some(a), Some(b)) = (x.to_axis(*x0), x.to_axis(*x1)) else {
            continue;
        };
        let (a, b) = (a.min(b).max(x.lo()), a.max(b).min(x.hi()));
        if a > b {
            continue;
        }
        let color = marker_color(m);
        c.area
            .draw(&Rectangle::new(
                [(a, y.lo()), (b, y.hi())],
                color.mix(BAND_ALPHA).filled(),
            ))
            .map_err(err)?;
        for edge in [a, b] {
            c.area
                .draw(&PathElement::new(
                    vec![(edge, y.lo()), (edge, y.hi())],
                    color.mix(0.45).stroke_width(sz.thin),
                ))
                .map_err(err)?;
        }
        let (p0, p1) = (c.px((a, y.hi())), c.px((b, y.lo())));
        for gx in (p0.0..=p1.0).step_by(12) {
            for gy in (p0.1..=p1.1).step_by(12) {
                covered.push((gx, gy, 0.05));
            }
        }
        if !label.is_empty() {
            band_entries.push((
                mi,
                LegendEntry {
                    label: label.clone(),
                    swatch: Swatch::Band,
                    color,
                },
            ));
        }
    }
    Ok(band_entries)
}

/// Draws the lines and points of the markers; every marker's legend row (the bands'
/// in their place among them) joins `legend`.
fn draw_markers<DB: DrawingBackend>(
    c: &Canvas<'_, DB>,
    panel: &Panel,
    band_entries: Vec<(usize, LegendEntry)>,
    covered: &mut Vec<(i32, i32, f64)>,
    legend: &mut Vec<LegendEntry>,
) -> Result<(), String> {
    let mut band_entries = band_entries.into_iter().peekable();
    for (mi, m) in panel.markers.iter().enumerate() {
        if band_entries.peek().is_some_and(|(i, _)| *i == mi) {
            legend.extend(band_entries.next().map(|(_, e)| e));
            continue;
        }
        let Some(swatch) = draw_marker(c, m, covered)? else {
            continue;
        };
        if !m.label().is_empty() {
            legend.push(LegendEntry {
                label: m.label().to_owned(),
                swatch,
                color: marker_color(m),
            });
        }
    }
    Ok(())
}

/// Draws one line or point marker (None when it is off the axes, or a band).
fn draw_marker<DB: DrawingBackend>(
    c: &Canvas<'_, DB>,
    m: &Marker,
    covered: &mut Vec<(i32, i32, f64)>,
) -> Result<Option<Swatch>, String> {
    let (x, y, sz, area) = (c.x, c.y, c.sz, c.area);
    let color = marker_color(m);
    let dashed = |from: (f64, f64), to: (f64, f64)| {
        DashedPathElement::new(
            vec![from, to],
            sz.dash,
            sz.gap,
            color.stroke_width(sz.line.saturating_sub(1).max(1)),
        )
    };
    let swatch = match m {
        Marker::VLine { x: mx, .. } => {
            let Some(t) = x.to_axis(*mx).filter(|t| x.contains(*t)) else {
                return Ok(None);
            };
            area.draw(&dashed((t, y.lo()), (t, y.hi()))).map_err(err)?;
            sample_line(covered, c.px((t, y.lo())), c.px((t, y.hi())), 1.0);
            Swatch::VLine
        }
        Marker::HLine { y: my, .. } => {
            let Some(t) = y.to_axis(*my).filter(|t| y.contains(*t)) else {
                return Ok(None);
            };
            area.draw(&dashed((x.lo(), t), (x.hi(), t))).map_err(err)?;
            sample_line(covered, c.px((x.lo(), t)), c.px((x.hi(), t)), 1.0);
            Swatch::HLine
        }
        Marker::Point { x: mx, y: my, .. } => {
            let Some(p) = x.to_axis(*mx).zip(y.to_axis(*my)) else {
                return Ok(None);
            };
            if !c.rect.contains(p) {
                return Ok(None);
            }
            area.draw(&Cross::new(p, sz.point + 3, color.stroke_width(sz.line)))
                .map_err(err)?;
            let cp = c.px(p);
            for d in [-8, 0, 8] {
                covered.push((cp.0 + d, cp.1, 1.0));
                covered.push((cp.0, cp.1 + d, 1.0));
            }
            Swatch::Point
        }
        Marker::VBand { .. } => return Ok(None),
    };
    Ok(Some(swatch))
}
