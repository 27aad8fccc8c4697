//! Drawing one series of a panel on its [`Canvas`]: lines (solid, dashed, isolated
//! points), markers and bars, clipped in axis space, each recording the pixels it
//! covers so the legend can be placed where it hides the least data.

use super::draw::{BAR_ALPHA, Canvas, err};
use super::scale::clip_polyline;
use crate::figure::{Series, SeriesStyle};
use plotters::element::DashedPathElement;
use plotters::prelude::*;

/// Draws one series; returns whether any of it was visible.
pub(super) fn draw_series<DB: DrawingBackend>(
    c: &Canvas<'_, DB>,
    s: &Series,
    color: RGBColor,
    covered: &mut Vec<(i32, i32, f64)>,
) -> Result<bool, String> {
    let (area, x, y, rect, sz) = (c.area, c.x, c.y, &c.rect, c.sz);
    let pts: Vec<Option<(f64, f64)>> = s
        .points
        .iter()
        .map(|p| x.to_axis(p[0]).zip(y.to_axis(p[1])))
        .collect();
    if s.style == SeriesStyle::Bars {
        return draw_bars(c, s, color, covered);
    }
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

/// Draws a bar series: each bar from 0 (the axis bottom on a log axis) to y, clipped to
/// the visible rectangle; returns whether any bar was visible.
fn draw_bars<DB: DrawingBackend>(
    c: &Canvas<'_, DB>,
    s: &Series,
    color: RGBColor,
    covered: &mut Vec<(i32, i32, f64)>,
) -> Result<bool, String> {
    let (x, y) = (c.x, c.y);
    let half = 0.5 * s.effective_bar_width();
    let base = y.to_axis(0.0).unwrap_or(y.lo()).clamp(y.lo(), y.hi());
    let mut visible = false;
    for p in &s.points {
        let (Some(a), Some(b), Some(top)) = (
            x.to_axis(p[0] - half),
            x.to_axis(p[0] + half),
            y.to_axis(p[1]),
        ) else {
            continue;
        };
        let (a, b) = (a.max(x.lo()), b.min(x.hi()));
        let top = top.clamp(y.lo(), y.hi());
        if a >= b || top == base {
            continue;
        }
        visible = true;
        let corners = [(a, base), (b, top)];
        c.area
            .draw(&Rectangle::new(corners, color.mix(BAR_ALPHA).filled()))
            .map_err(err)?;
        c.area
            .draw(&Rectangle::new(corners, color.stroke_width(c.sz.thin)))
            .map_err(err)?;
        let (p0, p1) = (c.px((a, top.max(base))), c.px((b, top.min(base))));
        for gx in (p0.0..=p1.0).step_by(8) {
            for gy in (p0.1..=p1.1).step_by(8) {
                covered.push((gx, gy, 1.0));
            }
        }
    }
    Ok(visible)
}

/// Records points every few pixels along a segment.
pub(super) fn sample_line(
    covered: &mut Vec<(i32, i32, f64)>,
    a: (i32, i32),
    b: (i32, i32),
    w: f64,
) {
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
