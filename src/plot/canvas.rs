//! The bitmap backend the PNG figures are drawn on: plotters' `BitMapBackend` with one
//! shortcut, the same pixels bit for bit.
//!
//! plotters draws a line wider than one pixel as a four-vertex polygon and rasterises it
//! one scanline at a time (per scanline a vector allocated, the edges cloned and sorted and
//! three draw calls). The mesh's grid and axis lines are such lines — two pixels wide on
//! the 2× supersampled canvas, hundreds of them per figure, most along the whole plotting
//! area — and they were ≈ 7 % of a `reproduce` run's CPU. An axis-aligned wide line is a
//! rectangle, so [`FastLines`] writes exactly the pixels plotters' scan would write, with
//! plotters' per-pixel blend, straight into the buffer. Every other call goes to a
//! `BitMapBackend` on the same buffer, made for the call (it is a reference and a size).
//! The tests compare both backends on every short axis-aligned line of widths 1–5, 9 and
//! 12 at the figures' opacities, near and across the image border.

use plotters::prelude::BitMapBackend;
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};

/// A `BitMapBackend`'s RGB buffer, with axis-aligned wide lines written directly.
pub(super) struct FastLines<'a> {
    buf: &'a mut [u8],
    size: (u32, u32),
}

type Fallible = Result<(), DrawingErrorKind<BitMapError>>;
type BitMapError = <BitMapBackend<'static> as DrawingBackend>::ErrorType;

impl<'a> FastLines<'a> {
    /// The backend on `buf`, RGB rows of `size.0` pixels; `None` when `buf` is too short
    /// (where `BitMapBackend::with_buffer` would panic).
    pub(super) fn new(buf: &'a mut [u8], size: (u32, u32)) -> Option<Self> {
        let len = (size.0 as usize)
            .checked_mul(size.1 as usize)?
            .checked_mul(3)?;
        (buf.len() >= len).then_some(Self { buf, size })
    }

    /// plotters' own backend on the buffer, for everything but the shortcut.
    fn bitmap(&mut self) -> BitMapBackend<'_> {
        BitMapBackend::with_buffer(self.buf, self.size)
    }
}

/// The pixels `[x0, x1) × [y0, y1)` that plotters fills for a wide axis-aligned line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Cover {
    x0: i32,
    y0: i32,
    x1: i32,
    y1: i32,
    /// plotters fills it column by column (its scan runs along x), not row by row.
    columns: bool,
}

/// What `plotters_backend::rasterizer::draw_line` fills for a line `width` ≥ 2 px wide from
/// `from` to `to`, when the line is axis-aligned, of non-zero length and its cover lies
/// inside an image of `size`; `None` otherwise (the caller then lets plotters draw it).
///
/// plotters offsets both ends by ±width/2 normal to the line (truncating to integers) and
/// fills that polygon with `rasterizer::fill_polygon`: its scan runs along the longer side
/// of the bounding box, one scanline per integer coordinate from the low to the high edge,
/// and on each it fills the run between the two edges, both ends included. On the last
/// scanline both edges end, and the run is skipped when it is longer than one pixel.
fn wide_line_cover(
    from: BackendCoord,
    to: BackendCoord,
    width: u32,
    size: (u32, u32),
) -> Option<Cover> {
    if width < 2 || (from.0 != to.0) == (from.1 != to.1) {
        return None;
    }
    // rasterizer::draw_line's vertices, with its arithmetic.
    let v = (i64::from(to.0 - from.0), i64::from(to.1 - from.1));
    let l = ((v.0 * v.0 + v.1 * v.1) as f64).sqrt();
    let v = (v.0 as f64 / l, v.1 as f64 / l);
    let r = f64::from(width) / 2.0;
    let normal = [(v.1 * r, -v.0 * r), (-v.1 * r, v.0 * r)];
    let shift = |p: BackendCoord, t: (f64, f64)| {
        ((f64::from(p.0) + t.0) as i32, (f64::from(p.1) + t.1) as i32)
    };
    let corners = [
        shift(from, normal[0]),
        shift(from, normal[1]),
        shift(to, normal[0]),
        shift(to, normal[1]),
    ];
    let xs = corners.map(|c| c.0);
    let ys = corners.map(|c| c.1);
    let (xa, xb) = (*xs.iter().min()?, *xs.iter().max()?);
    let (ya, yb) = (*ys.iter().min()?, *ys.iter().max()?);
    let (span_x, span_y) = (i64::from(xb) - i64::from(xa), i64::from(yb) - i64::from(ya));
    if span_x == 0 || span_y == 0 {
        return None; // plotters draws a degenerate polygon as a line
    }
    let columns = span_x > span_y;
    let last_skipped = |run: i64| i32::from(run <= 1);
    let cover = if columns {
        Cover {
            x0: xa,
            y0: ya,
            x1: xb.checked_add(last_skipped(span_y))?,
            y1: yb.checked_add(1)?,
            columns,
        }
    } else {
        Cover {
            x0: xa,
            y0: ya,
            x1: xb.checked_add(1)?,
            y1: yb.checked_add(last_skipped(span_x))?,
            columns,
        }
    };
    let inside = cover.x0 >= 0
        && cover.y0 >= 0
        && i64::from(cover.x1) <= i64::from(size.0)
        && i64::from(cover.y1) <= i64::from(size.1);
    inside.then_some(cover)
}

/// Longest row plotters blends pixel by pixel: `blend_rect_fast` blends a longer run eight
/// pixels at a time with a formula that rounds differently. A cover filled row by row is
/// written here only when its rows are this short (a wide line's rows are its width);
/// columns are plotters' one-pixel runs, always per pixel.
const PER_PIXEL_RUN: i32 = 8;

/// plotters' per-pixel blend (`plotters_bitmap`'s `blend`): `a` is ⌊256·alpha⌋, and the
/// step towards the new value is rounded towards the old one.
fn blend(prev: &mut u8, new: u8, a: u64) {
    if new > *prev {
        *prev += (u64::from(new - *prev) * a / 256) as u8;
    } else {
        *prev -= (u64::from(*prev - new) * a / 256) as u8;
    }
}

/// Writes `cover` as plotters' scan does: opaque pixels set, translucent ones blended once
/// per pixel. `false` (nothing written) for a row-wise translucent cover with rows longer
/// than [`PER_PIXEL_RUN`].
fn fill_cover(buf: &mut [u8], width: u32, cover: Cover, color: BackendColor) -> bool {
    let per_pixel = cover.columns || cover.x1 - cover.x0 <= PER_PIXEL_RUN;
    if color.alpha < 1.0 && !per_pixel {
        return false;
    }
    let (r, g, b) = color.rgb;
    let row_len = width as usize * 3;
    let (x0, x1) = (cover.x0 as usize * 3, cover.x1 as usize * 3);
    let rows = (cover.y0 as usize..cover.y1 as usize)
        .map(|y| y * row_len)
        .map(|start| start + x0..start + x1);
    if color.alpha >= 1.0 {
        for row in rows {
            for pixel in buf[row].chunks_exact_mut(3) {
                pixel.copy_from_slice(&[r, g, b]);
            }
        }
        return true;
    }
    // blend_rect_fast's weight; the cover's alpha is in (0, 1).
    let a = (256.0 * color.alpha.clamp(0.0, 1.0)).floor() as u64;
    let pixels = (cover.x1 - cover.x0) as usize * (cover.y1 - cover.y0) as usize;
    if pixels < LOOKUP_MIN_PIXELS {
        for row in rows {
            for pixel in buf[row].chunks_exact_mut(3) {
                blend(&mut pixel[0], r, a);
                blend(&mut pixel[1], g, a);
                blend(&mut pixel[2], b, a);
            }
        }
        return true;
    }
    // At one colour and weight the blend is a map of the old byte: three tables of it.
    let table = |new: u8| -> [u8; 256] {
        std::array::from_fn(|old| {
            let mut byte = old as u8;
            blend(&mut byte, new, a);
            byte
        })
    };
    let (tr, tg, tb) = (table(r), table(g), table(b));
    for row in rows {
        for pixel in buf[row].chunks_exact_mut(3) {
            pixel[0] = tr[usize::from(pixel[0])];
            pixel[1] = tg[usize::from(pixel[1])];
            pixel[2] = tb[usize::from(pixel[2])];
        }
    }
    true
}

/// Smallest translucent cover blended through lookup tables (768 blends to build them): a
/// grid line is thousands of pixels, a tick mark a few dozen.
const LOOKUP_MIN_PIXELS: usize = 256;

impl DrawingBackend for FastLines<'_> {
    type ErrorType = BitMapError;

    fn get_size(&self) -> (u32, u32) {
        self.size
    }

    fn ensure_prepared(&mut self) -> Fallible {
        self.bitmap().ensure_prepared()
    }

    fn present(&mut self) -> Fallible {
        self.bitmap().present()
    }

    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Fallible {
        self.bitmap().draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Fallible {
        let color = style.color();
        // Translucent or opaque, not invisible (plotters draws nothing) nor out of range.
        if color.alpha > 0.0 && color.alpha <= 1.0 {
            let cover = wide_line_cover(from, to, style.stroke_width(), self.size);
            if let Some(cover) = cover
                && fill_cover(self.buf, self.size.0, cover, color)
            {
                return Ok(());
            }
        }
        self.bitmap().draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Fallible {
        self.bitmap()
            .draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Fallible {
        self.bitmap().draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Fallible {
        self.bitmap().draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Fallible {
        self.bitmap().fill_polygon(vert, style)
    }

    fn draw_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &TStyle,
        pos: BackendCoord,
    ) -> Fallible {
        self.bitmap().draw_text(text, style, pos)
    }

    // estimate_text_size: the trait's default (the font's layout), as BitMapBackend's.

    fn blit_bitmap(&mut self, pos: BackendCoord, size: (u32, u32), src: &[u8]) -> Fallible {
        self.bitmap().blit_bitmap(pos, size, src)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::style::{Color, RGBColor};

    const SIZE: (u32, u32) = (24, 20);

    /// A canvas of varied bytes, so that a pixel blended twice, or with the other rounding,
    /// differs from one blended once.
    fn canvas(size: (u32, u32)) -> Vec<u8> {
        (0..size.0 * size.1 * 3)
            .map(|i| (i * 89 % 253) as u8)
            .collect()
    }

    fn drawn(fast: bool, from: BackendCoord, to: BackendCoord, width: u32, alpha: f64) -> Vec<u8> {
        drawn_on(SIZE, fast, from, to, width, alpha)
    }

    fn drawn_on(
        size: (u32, u32),
        fast: bool,
        from: BackendCoord,
        to: BackendCoord,
        width: u32,
        alpha: f64,
    ) -> Vec<u8> {
        let style = Color::stroke_width(&RGBColor(30, 200, 90).mix(alpha), width);
        let mut buf = canvas(size);
        {
            if fast {
                FastLines::new(&mut buf, size)
                    .unwrap()
                    .draw_line(from, to, &style)
                    .unwrap();
            } else {
                BitMapBackend::with_buffer(&mut buf, size)
                    .draw_line(from, to, &style)
                    .unwrap();
            }
        }
        buf
    }

    #[test]
    fn axis_aligned_lines_match_plotters_pixel_for_pixel() {
        // The mesh's opacities (0.04, 0.16), bands' edges (0.45), bars (0.6), opaque, and
        // the edge cases of plotters' alpha handling.
        let alphas = [0.04, 0.16, 0.45, 0.6, 0.999, 1.0, 0.0];
        let starts = [0, 1, 2, 5, 11, 19, 22, 23];
        let mut shortcuts = 0;
        for width in [1, 2, 3, 4, 5, 9, 12] {
            for alpha in alphas {
                for &x in &starts {
                    for &y in &starts[..7] {
                        for len in -13..=13 {
                            for to in [(x + len, y), (x, y + len)] {
                                let from = (x, y);
                                shortcuts +=
                                    usize::from(wide_line_cover(from, to, width, SIZE).is_some());
                                assert_eq!(
                                    drawn(true, from, to, width, alpha),
                                    drawn(false, from, to, width, alpha),
                                    "{from:?} → {to:?}, width {width}, alpha {alpha}"
                                );
                            }
                        }
                    }
                }
            }
        }
        // The comparison covered the shortcut, not only the fall-back to plotters.
        assert!(shortcuts > 10_000, "{shortcuts} lines took the shortcut");
    }

    #[test]
    fn long_lines_blended_through_tables_match_plotters() {
        let size = (300, 260);
        for width in [2, 3] {
            for alpha in [0.04, 0.16, 0.45, 0.6] {
                for (from, to) in [
                    ((5, 9), (290, 9)),
                    ((280, 30), (7, 30)),
                    ((40, 3), (40, 250)),
                ] {
                    let cover = wide_line_cover(from, to, width, size).expect("a cover");
                    let pixels = (cover.x1 - cover.x0) * (cover.y1 - cover.y0);
                    assert!(pixels as usize >= LOOKUP_MIN_PIXELS);
                    assert_eq!(
                        drawn_on(size, true, from, to, width, alpha),
                        drawn_on(size, false, from, to, width, alpha),
                        "{from:?} → {to:?}, width {width}, alpha {alpha}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_cover_of_a_grid_line() {
        // Two pixels wide along x: rows y−1…y+1, the last column left out (plotters' scan).
        let cover = wide_line_cover((3, 10), (20, 10), 2, SIZE);
        assert_eq!(
            cover,
            Some(Cover {
                x0: 3,
                y0: 9,
                x1: 20,
                y1: 12,
                columns: true
            })
        );
        // Along y, drawn upwards: columns x−1…x+1, the last row left out.
        let cover = wide_line_cover((7, 18), (7, 2), 2, SIZE);
        assert_eq!(
            cover,
            Some(Cover {
                x0: 6,
                y0: 2,
                x1: 9,
                y1: 18,
                columns: false
            })
        );
        // Thin, diagonal, zero-length and border-crossing lines are left to plotters.
        assert_eq!(wide_line_cover((3, 10), (20, 10), 1, SIZE), None);
        assert_eq!(wide_line_cover((3, 10), (20, 12), 2, SIZE), None);
        assert_eq!(wide_line_cover((3, 10), (3, 10), 2, SIZE), None);
        assert_eq!(wide_line_cover((3, 0), (20, 0), 2, SIZE), None);
        assert_eq!(wide_line_cover((3, 5), (30, 5), 2, SIZE), None);
    }
}
