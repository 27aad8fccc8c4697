//! The legend of a panel, drawn here rather than by plotters so that it can list markers
//! and bands, and placed in the corner (or edge middle) where it hides the least data.

use super::draw::{BAND_ALPHA, Sizes, err, font};
use crate::figure::SeriesStyle;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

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
/// least data; ties go to the upper right, the conventional place.
pub(super) fn draw_legend<DB: DrawingBackend>(
    plot: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
    covered: &[(i32, i32, f64)],
    sz: &Sizes,
) -> Result<(), String> {
    if entries.is_empty() {
        return Ok(());
    }
    let text = font(sz.legend);
    let g = geometry(plot, entries, &text, sz)?;
    let (bx, by) = placement(plot, &g, covered, sz);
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
    best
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
