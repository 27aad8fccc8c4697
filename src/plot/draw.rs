//! Drawing a [`Figure`] on any plotters backend.
//!
//! Generic over the backend so that the PNG and the SVG of a figure come from the
//! same code and cannot drift apart. Geometry is clipped in axis space (see
//! `scale`) before it reaches plotters; text sizes scale with the panel so a 2×2
//! grid stays as readable as a single panel. The legend is drawn here rather than by
//! plotters so that it can include markers and bands, and so that it can be placed
//! where it hides the least data.

use super::scale::{AxisScale, ClipRect, clip_polyline};
use crate::figure::{Figure, MARKER_COLOR, Marker, Panel, Series, SeriesStyle, palette_color};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Font family registered by `super::ensure_font`.
const FAMILY: &str = "sans-serif";
/// Grey of bands without a colour of their own.
const BAND_GREY: [u8; 3] = [120, 120, 120];
const BAND_ALPHA: f64 = 0.18;

/// Pixel sizes of one panel's text and strokes, from the font scale.
#[derive(Debug, Clone, Copy)]
struct Sizes {
    title: f64,
    caption: f64,
    desc: f64,
    tick: f64,
    legend: f64,
    line: u32,
    /// Axis, grid and border strokes: one pixel of the final image.
    thin: u32,
    point: i32,
    margin: i32,
    tick_mark: i32,
    dash: f64,
    gap: f64,
    /// Factor on measured text widths. An SVG viewer draws text in its own
    /// sans-serif, often wider than the embedded font used for measuring, so SVG
    /// layouts reserve more room.
    text_slack: f64,
}

impl Sizes {
    fn new(scale: f64, text_slack: f64) -> Self {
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

fn font(size: f64) -> TextStyle<'static> {
    (FAMILY, size).into_font().color(&BLACK)
}

fn err<E: std::fmt::Display>(e: E) -> String {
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
        .flat_map(|s| s.points.iter().map(|p| p[0]))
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
    for m in &panel.markers {
        match m {
            Marker::HLine { y, .. } => v.push(*y),
            Marker::Point { x: px, y, .. } if visible(*px) => v.push(*y),
            _ => {}
        }
    }
    v
}

/// What a legend row shows next to its text.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Swatch {
    Series(SeriesStyle),
    VLine,
    HLine,
    Band,
    Point,
}

struct LegendEntry {
    label: String,
    swatch: Swatch,
    color: RGBColor,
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

    let rect = ClipRect::of(&x, &y);
    let area = chart.plotting_area();
    let mut legend: Vec<LegendEntry> = Vec::new();
    // Pixels covered by data, for placing the legend: (x, y, weight).
    let mut covered: Vec<(i32, i32, f64)> = Vec::new();
    let px = |p: (f64, f64)| area.map_coordinate(&p);

    // Legend rows of bands, with their marker index: bands are drawn first (they are
    // background) but listed among the other markers, after the series.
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
        area.draw(&Rectangle::new(
            [(a, y.lo()), (b, y.hi())],
            color.mix(BAND_ALPHA).filled(),
        ))
        .map_err(err)?;
        for edge in [a, b] {
            area.draw(&PathElement::new(
                vec![(edge, y.lo()), (edge, y.hi())],
                color.mix(0.45).stroke_width(sz.thin),
            ))
            .map_err(err)?;
        }
        let (p0, p1) = (px((a, y.hi())), px((b, y.lo())));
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

    let mut any_data = false;
    for (i, s) in panel.series.iter().enumerate() {
        let color = rgb(palette_color(panel.series_color_index(i)));
        any_data |= draw_series(area, s, &x, &y, &rect, color, sz, &mut covered)?;
        if !s.name.is_empty() {
            legend.push(LegendEntry {
                label: s.name.clone(),
                swatch: Swatch::Series(s.style),
                color,
            });
        }
    }

    let mut band_entries = band_entries.into_iter().peekable();
    for (mi, m) in panel.markers.iter().enumerate() {
        if band_entries.peek().is_some_and(|(i, _)| *i == mi) {
            legend.extend(band_entries.next().map(|(_, e)| e));
            continue;
        }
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
                    continue;
                };
                area.draw(&dashed((t, y.lo()), (t, y.hi()))).map_err(err)?;
                sample_line(&mut covered, px((t, y.lo())), px((t, y.hi())), 1.0);
                Swatch::VLine
            }
            Marker::HLine { y: my, .. } => {
                let Some(t) = y.to_axis(*my).filter(|t| y.contains(*t)) else {
                    continue;
                };
                area.draw(&dashed((x.lo(), t), (x.hi(), t))).map_err(err)?;
                sample_line(&mut covered, px((x.lo(), t)), px((x.hi(), t)), 1.0);
                Swatch::HLine
            }
            Marker::Point { x: mx, y: my, .. } => {
                let Some(p) = x.to_axis(*mx).zip(y.to_axis(*my)) else {
                    continue;
                };
                if !rect.contains(p) {
                    continue;
                }
                area.draw(&Cross::new(p, sz.point + 3, color.stroke_width(sz.line)))
                    .map_err(err)?;
                let c = px(p);
                for d in [-8, 0, 8] {
                    covered.push((c.0 + d, c.1, 1.0));
                    covered.push((c.0, c.1 + d, 1.0));
                }
                Swatch::Point
            }
            Marker::VBand { .. } => continue,
        };
        if !m.label().is_empty() {
            legend.push(LegendEntry {
                label: m.label().to_owned(),
                swatch,
                color,
            });
        }
    }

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
    draw_legend(&plot, &legend, &covered, sz)
}

/// Draws one series; returns whether any of it was visible.
#[allow(clippy::too_many_arguments)]
fn draw_series<DB: DrawingBackend>(
    area: &DrawingArea<DB, Cartesian2d<AxisScale, AxisScale>>,
    s: &Series,
    x: &AxisScale,
    y: &AxisScale,
    rect: &ClipRect,
    color: RGBColor,
    sz: &Sizes,
    covered: &mut Vec<(i32, i32, f64)>,
) -> Result<bool, String> {
    let pts: Vec<Option<(f64, f64)>> = s
        .points
        .iter()
        .map(|p| x.to_axis(p[0]).zip(y.to_axis(p[1])))
        .collect();
    let line_style = color.stroke_width(sz.line);
    let mut visible = false;
    if s.style != SeriesStyle::Markers {
        for piece in clip_polyline(pts.iter().copied(), rect) {
            visible = true;
            let pixels: Vec<(i32, i32)> = piece.iter().map(|p| area.map_coordinate(p)).collect();
            for w in pixels.windows(2) {
                sample_line(covered, w[0], w[1], 1.0);
            }
            if piece.len() == 1 {
                // An isolated point of a line would otherwise be invisible.
                area.draw(&Circle::new(piece[0], sz.point - 1, color.filled()))
                    .map_err(err)?;
                covered.push((pixels[0].0, pixels[0].1, 1.0));
            } else if s.style == SeriesStyle::Dashed {
                area.draw(&DashedPathElement::new(piece, sz.dash, sz.gap, line_style))
                    .map_err(err)?;
            } else {
                area.draw(&PathElement::new(piece, line_style))
                    .map_err(err)?;
            }
        }
    }
    if matches!(s.style, SeriesStyle::Markers | SeriesStyle::LineMarkers) {
        for p in pts.iter().flatten().filter(|p| rect.contains(**p)) {
            visible = true;
            area.draw(&Circle::new(*p, sz.point, color.filled()))
                .map_err(err)?;
            let c = area.map_coordinate(p);
            covered.push((c.0, c.1, 1.0));
        }
    }
    Ok(visible)
}

/// Records points every few pixels along a segment.
fn sample_line(covered: &mut Vec<(i32, i32, f64)>, a: (i32, i32), b: (i32, i32), w: f64) {
    let (dx, dy) = (f64::from(b.0 - a.0), f64::from(b.1 - a.1));
    let n = (dx.hypot(dy) / 4.0).ceil().clamp(1.0, 4000.0) as i32;
    for k in 0..=n {
        let t = f64::from(k) / f64::from(n);
        covered.push((
            a.0 + (t * dx).round() as i32,
            a.1 + (t * dy).round() as i32,
            w,
        ));
    }
}

/// Draws the legend in the corner (or edge middle) of the plot where it covers the
/// least data; ties go to the upper right, the conventional place.
fn draw_legend<DB: DrawingBackend>(
    plot: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
    covered: &[(i32, i32, f64)],
    sz: &Sizes,
) -> Result<(), String> {
    if entries.is_empty() {
        return Ok(());
    }
    let text = font(sz.legend);
    let row_h = (sz.legend * 1.35).round() as i32;
    let pad = (sz.legend * 0.5).round() as i32;
    let swatch_w = (sz.legend * 2.2).round() as i32;
    let mut text_w = 0;
    for e in entries {
        let (w, _) = plot.estimate_text_size(&e.label, &text).map_err(err)?;
        text_w = text_w.max((f64::from(w) * sz.text_slack).ceil() as i32);
    }
    let box_w = pad + swatch_w + pad + text_w + pad;
    let box_h = 2 * pad + row_h * entries.len() as i32 - (row_h - sz.legend as i32) / 2;
    let (w, h) = plot.dim_in_pixel();
    let (w, h) = (w as i32, h as i32);
    let inset = sz.margin / 2 + 2;
    let left = inset;
    let right = (w - box_w - inset).max(0);
    let center = ((w - box_w) / 2).max(0);
    let top = inset;
    let bottom = (h - box_h - inset).max(0);
    let middle = ((h - box_h) / 2).max(0);
    let candidates = [
        (right, top),
        (left, top),
        (right, bottom),
        (left, bottom),
        (center, top),
        (center, bottom),
        (right, middle),
        (left, middle),
    ];
    let cost = |(bx, by): (i32, i32)| -> f64 {
        let m = 6;
        covered
            .iter()
            .filter(|(cx, cy, _)| {
                *cx >= bx - m && *cx <= bx + box_w + m && *cy >= by - m && *cy <= by + box_h + m
            })
            .map(|c| c.2)
            .sum()
    };
    let mut best = candidates[0];
    let mut best_cost = f64::INFINITY;
    for c in candidates {
        let k = cost(c);
        // Strictly better by a margin, so near-ties keep the conventional order.
        if k + 0.5 < best_cost {
            best = c;
            best_cost = k;
        }
    }
    let (bx, by) = best;

    plot.draw(&Rectangle::new(
        [(bx, by), (bx + box_w, by + box_h)],
        WHITE.mix(0.92).filled(),
    ))
    .map_err(err)?;
    plot.draw(&Rectangle::new(
        [(bx, by), (bx + box_w, by + box_h)],
        BLACK.mix(0.35).stroke_width(sz.thin),
    ))
    .map_err(err)?;

    for (i, e) in entries.iter().enumerate() {
        let cy = by + pad + row_h * i as i32 + sz.legend as i32 / 2;
        let x0 = bx + pad;
        let x1 = x0 + swatch_w;
        let xm = (x0 + x1) / 2;
        let line = e.color.stroke_width(sz.line);
        let half = (sz.legend * 0.45) as i32;
        let dash_style = e.color.stroke_width(sz.line.saturating_sub(1).max(1));
        let dash = sz.dash * 0.7;
        let gap = sz.gap * 0.7;
        match e.swatch {
            Swatch::Series(SeriesStyle::Line) => {
                plot.draw(&PathElement::new(vec![(x0, cy), (x1, cy)], line))
            }
            Swatch::Series(SeriesStyle::Dashed) => plot.draw(&DashedPathElement::new(
                vec![(x0, cy), (x1, cy)],
                dash,
                gap,
                line,
            )),
            Swatch::Series(SeriesStyle::Markers) => {
                plot.draw(&Circle::new((xm, cy), sz.point, e.color.filled()))
            }
            Swatch::Series(SeriesStyle::LineMarkers) => plot
                .draw(&PathElement::new(vec![(x0, cy), (x1, cy)], line))
                .and_then(|()| plot.draw(&Circle::new((xm, cy), sz.point, e.color.filled()))),
            Swatch::VLine => plot.draw(&DashedPathElement::new(
                vec![(xm, cy - half - 2), (xm, cy + half + 2)],
                dash,
                gap,
                dash_style,
            )),
            Swatch::HLine => plot.draw(&DashedPathElement::new(
                vec![(x0, cy), (x1, cy)],
                dash,
                gap,
                dash_style,
            )),
            Swatch::Band => plot
                .draw(&Rectangle::new(
                    [(x0, cy - half), (x1, cy + half)],
                    e.color.mix(BAND_ALPHA * 1.5).filled(),
                ))
                .and_then(|()| {
                    plot.draw(&Rectangle::new(
                        [(x0, cy - half), (x1, cy + half)],
                        e.color.mix(0.45).stroke_width(sz.thin),
                    ))
                }),
            Swatch::Point => plot.draw(&Cross::new(
                (xm, cy),
                sz.point + 3,
                e.color.stroke_width(sz.line),
            )),
        }
        .map_err(err)?;
        plot.draw_text(
            &e.label,
            &text.pos(Pos::new(HPos::Left, VPos::Center)),
            (x1 + pad, cy),
        )
        .map_err(err)?;
    }
    Ok(())
}
