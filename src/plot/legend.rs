//! The legend of a panel, drawn here rather than by plotters so that it can list markers
//! and bands, and placed in the corner (or edge middle) where it hides the least data.
//! A legend of many rows that hides some of the series' curves or points wherever it goes
//! (Fig. 6 b: eleven rows beside curves that fill the plot's diagonal) is drawn in
//! [`COMPACT_LEGEND`]-size text where that hides at most half as many of them.

use super::draw::{BAND_ALPHA, Sizes, err, font};
use crate::figure::SeriesStyle;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::ops::Range;

/// Text size of a compact legend, relative to the panel's legend text.
const COMPACT_LEGEND: f64 = 0.8;
/// Rows from which a legend may be compact: a short legend's box is small already, and its
/// smaller text would be harder to read for a few pixels of curve.
const COMPACT_FROM_ROWS: usize = 5;
/// Series samples (one per 4 px of curve on the 2× canvas, or a point) a legend must hide
/// for a compact one to be tried: ≈ 50 px of curve in the final image; a curve that only
/// grazes the box's margin keeps the full-size text.
const COMPACT_FROM_HIDDEN: f64 = 25.0;

/// What a legend row shows next to its text.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Swatch {
    Series(SeriesStyle),
    VLine,
    HLine,
    Band,
    Point,
}

/// One row of a legend.
pub(super) struct LegendEntry {
    pub(super) label: String,
    pub(super) swatch: Swatch,
    pub(super) color: RGBColor,
}

/// The legend box's size and its rows' geometry, px.
struct Geometry {
    row_h: i32,
    pad: i32,
    swatch_w: i32,
    box_w: i32,
    box_h: i32,
}

/// Draws the legend in the corner (or edge middle) of the plot where it covers the
/// least data (`covered`: pixels with weights; `series`: the range of them that are the
/// series' curves and points); ties go to the upper right, the conventional place.
pub(super) fn draw_legend<DB: DrawingBackend>(
    plot: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
    covered: &[(i32, i32, f64)],
    series: Range<usize>,
    sz: &Sizes,
) -> Result<(), String> {
    if entries.is_empty() {
        return Ok(());
    }
    let (sz, g, (bx, by)) = layout(plot, entries, covered, series, sz)?;
    let sz = &sz;
    let text = font(sz.legend);
    let Geometry {
        row_h,
        pad,
        swatch_w,
        box_w,
        box_h,
    } = g;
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
        draw_swatch(plot, e, (x0, x1, cy), sz)?;
        plot.draw_text(
            &e.label,
            &text.pos(Pos::new(HPos::Left, VPos::Center)),
            (x1 + pad, cy),
        )
        .map_err(err)?;
    }
    Ok(())
}

/// The legend's sizes, box and position: at the panel's legend size, unless the box
/// covers series pixels wherever it goes and a compact one covers at most half as many.
fn layout<DB: DrawingBackend>(
    plot: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
    covered: &[(i32, i32, f64)],
    series: Range<usize>,
    sz: &Sizes,
) -> Result<(Sizes, Geometry, (i32, i32)), String> {
    let series_pixels = covered.get(series).unwrap_or_default();
    let laid_out = |sz: Sizes| -> Result<_, String> {
        let g = geometry(plot, entries, &font(sz.legend), &sz)?;
        let at = placement(plot, &g, covered, &sz);
        let hidden = cost(series_pixels, &g, at);
        Ok((sz, g, at, hidden))
    };
    let (sz, g, at, hidden) = laid_out(*sz)?;
    if hidden < COMPACT_FROM_HIDDEN || entries.len() < COMPACT_FROM_ROWS {
        return Ok((sz, g, at));
    }
    let compact = Sizes {
        legend: (sz.legend * COMPACT_LEGEND).round().max(9.0),
        ..sz
    };
    let (c_sz, c_g, c_at, c_hidden) = laid_out(compact)?;
    // Smaller text only where it uncovers most of what the full-size box hides: a box that
    // still lies across a curve gains nothing from it (Fig. 4's legend moves off the
    // coupled curve; the Pareto sizes' stays on R_d's line either way).
    Ok(if c_hidden <= 0.5 * hidden {
        (c_sz, c_g, c_at)
    } else {
        (sz, g, at)
    })
}

/// The box's size from the rows' text.
fn geometry<DB: DrawingBackend>(
    plot: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
    text: &TextStyle<'_>,
    sz: &Sizes,
) -> Result<Geometry, String> {
    let row_h = (sz.legend * 1.35).round() as i32;
    let pad = (sz.legend * 0.5).round() as i32;
    let swatch_w = (sz.legend * 2.2).round() as i32;
    let mut text_w = 0;
    for e in entries {
        let (w, _) = plot.estimate_text_size(&e.label, text).map_err(err)?;
        text_w = text_w.max((f64::from(w) * sz.text_slack).ceil() as i32);
    }
    Ok(Geometry {
        row_h,
        pad,
        swatch_w,
        box_w: pad + swatch_w + pad + text_w + pad,
        box_h: 2 * pad + row_h * entries.len() as i32 - (row_h - sz.legend as i32) / 2,
    })
}

/// The corner or edge middle whose box covers the least data.
fn placement<DB: DrawingBackend>(
    plot: &DrawingArea<DB, Shift>,
    g: &Geometry,
    covered: &[(i32, i32, f64)],
    sz: &Sizes,
) -> (i32, i32) {
    let (box_w, box_h) = (g.box_w, g.box_h);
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
    let mut best = candidates[0];
    let mut best_cost = f64::INFINITY;
    for c in candidates {
        let k = cost(covered, g, c);
        // Strictly better by a margin, so near-ties keep the conventional order.
        if k + 0.5 < best_cost {
            best = c;
            best_cost = k;
        }
    }
    best
}

/// The weight of the `covered` pixels under a box of `g` at `(bx, by)`, with a margin.
fn cost(covered: &[(i32, i32, f64)], g: &Geometry, (bx, by): (i32, i32)) -> f64 {
    let m = 6;
    covered
        .iter()
        .filter(|(cx, cy, _)| {
            *cx >= bx - m && *cx <= bx + g.box_w + m && *cy >= by - m && *cy <= by + g.box_h + m
        })
        .map(|c| c.2)
        .sum()
}

/// The sample of a row's series, marker or band, between x0 and x1 at height cy.
fn draw_swatch<DB: DrawingBackend>(
    plot: &DrawingArea<DB, Shift>,
    e: &LegendEntry,
    (x0, x1, cy): (i32, i32, i32),
    sz: &Sizes,
) -> Result<(), String> {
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
        Swatch::Series(SeriesStyle::Bars) => plot
            .draw(&Rectangle::new(
                [(x0 + half / 2, cy - half), (x1 - half / 2, cy + half)],
                e.color.mix(super::draw::BAR_ALPHA).filled(),
            ))
            .and_then(|()| {
                plot.draw(&Rectangle::new(
                    [(x0 + half / 2, cy - half), (x1 - half / 2, cy + half)],
                    e.color.stroke_width(sz.thin),
                ))
            }),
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
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows(n: usize) -> Vec<LegendEntry> {
        (0..n)
            .map(|i| LegendEntry {
                label: format!("series number {i} of the panel"),
                swatch: Swatch::Series(SeriesStyle::Line),
                color: RGBColor(0, 0, 0),
            })
            .collect()
    }

    /// A 1000 × 800 px plot, its legend laid out over `covered` (all series pixels).
    fn laid_out(entries: &[LegendEntry], covered: &[(i32, i32, f64)]) -> (f64, (i32, i32)) {
        let mut buf = vec![255u8; 1000 * 800 * 3];
        let root = BitMapBackend::with_buffer(&mut buf, (1000, 800)).into_drawing_area();
        let sz = Sizes::new(2.0, 1.0);
        let (chosen, _, at) =
            layout(&root, entries, covered, 0..covered.len(), &sz).expect("layout");
        (chosen.legend / sz.legend, at)
    }

    #[test]
    fn a_long_legend_over_curves_everywhere_is_compact_where_that_uncovers_them() {
        super::super::ensure_font().expect("font");
        let sz = Sizes::new(2.0, 1.0);
        let mut buf = vec![255u8; 1000 * 800 * 3];
        let root = BitMapBackend::with_buffer(&mut buf, (1000, 800)).into_drawing_area();
        let full = geometry(&root, &rows(8), &font(sz.legend), &sz).expect("geometry");
        // A curve along every edge, one box height and width in from it (just inside a
        // full-size box wherever it goes, just outside a compact one), sampled every 4 px.
        let (bw, bh) = (full.box_w - 20, full.box_h - 20);
        let mut curves = vec![];
        for x in (0..1000).step_by(4) {
            curves.push((x, bh, 1.0));
            curves.push((x, 800 - bh, 1.0));
        }
        for y in (0..800).step_by(4) {
            curves.push((bw, y, 1.0));
            curves.push((1000 - bw, y, 1.0));
        }
        let (scale, _) = laid_out(&rows(8), &curves);
        assert!((scale - COMPACT_LEGEND).abs() < 0.05, "text scale {scale}");
        // Four rows: small already, kept at full size however much it covers.
        let (scale, _) = laid_out(&rows(4), &curves);
        assert_eq!(scale, 1.0);
        // Nothing under it: full size, in the upper right (its box is 60 % of the width).
        let (scale, at) = laid_out(&rows(8), &[]);
        assert_eq!(scale, 1.0);
        assert_eq!(
            at,
            (1000 - full.box_w - (sz.margin / 2 + 2), sz.margin / 2 + 2)
        );
    }
}
