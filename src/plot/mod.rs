//! Rendering a [`Figure`] to PNG and SVG with plotters.
//!
//! One drawing routine (`draw`) serves both formats. Rendering always happens in
//! memory; the file variants then write through [`write_atomic`], so a failed
//! render never leaves a half-written image. The in-memory variants are what the
//! viewer's export uses.
//!
//! Text uses the Ubuntu Light font embedded by `epaint_default_fonts`, registered once
//! as plotters' `sans-serif` family: the machine needs no font installed, and the
//! bitmap backend (which panics without a font) always has one. The font covers
//! Latin, Greek, µ, ±, ², ³, subscript digits and maths signs (≤ ≈ − ×), but not
//! superscript minus or subscript letters: write `m s^-1` or `m/s`, and `R_o`.
//!
//! Sizes: a single panel is 1200×800 px, panels of a grid 900×600 px each, with text
//! scaled accordingly ([`RenderOptions`]). Axis ranges, ticks and clipping are in
//! `scale`; any input renders (empty panels show "no data"), nothing panics.

mod canvas;
mod draw;
mod legend;
pub mod png;
pub(crate) mod scale;
mod series;

pub use png::PNG_SIGNATURE;

use crate::figure::Figure;
use crate::output::{OutputError, write_atomic};
use plotters::prelude::{IntoDrawingArea, SVGBackend};
use plotters::style::FontStyle;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Largest image side in pixels; bigger requests are scaled down to fit.
const MAX_SIDE: u32 = 8000;
/// Smallest panel side that still leaves room for axes and labels.
const MIN_PANEL: u32 = 160;

/// Pixel size of the panels and the text scale of a render.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderOptions {
    /// Width and height of each panel, px.
    pub panel_size: (u32, u32),
    /// Multiplier of the default text and line sizes (1.0 suits a 1200×800 panel).
    pub font_scale: f64,
}

impl RenderOptions {
    /// The default size for `fig`: 1200×800 for one panel, 900×600 per panel of a grid.
    pub fn for_figure(fig: &Figure) -> Self {
        let (rows, cols) = fig.effective_layout();
        if rows * cols <= 1 {
            Self {
                panel_size: (1200, 800),
                font_scale: 1.0,
            }
        } else {
            Self {
                panel_size: (900, 600),
                font_scale: 0.95,
            }
        }
    }

    /// Height of the figure title strip (0 without a title), px.
    pub fn title_height(&self, fig: &Figure) -> u32 {
        if fig.title.trim().is_empty() {
            0
        } else {
            (34.0 * self.font_scale.clamp(0.25, 8.0) * 1.9).round() as u32
        }
    }

    /// Total image size for `fig`, px, after limiting every side to a sane range.
    pub fn figure_size(&self, fig: &Figure) -> (u32, u32) {
        let (rows, cols) = fig.effective_layout();
        let (rows, cols) = (
            rows.min(MAX_SIDE as usize) as u32,
            cols.min(MAX_SIDE as usize) as u32,
        );
        let pw = self.panel_size.0.max(MIN_PANEL);
        let ph = self.panel_size.1.max(MIN_PANEL);
        let w = pw.saturating_mul(cols).min(MAX_SIDE);
        let h = ph
            .saturating_mul(rows)
            .saturating_add(self.title_height(fig))
            .min(MAX_SIDE);
        (w, h)
    }
}

/// Registers the embedded font once per process; later calls return the outcome.
pub(super) fn ensure_font() -> Result<(), String> {
    static FONT: OnceLock<Result<(), String>> = OnceLock::new();
    FONT.get_or_init(|| {
        plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            epaint_default_fonts::UBUNTU_LIGHT,
        )
        .map_err(|_| "the embedded font (Ubuntu Light) could not be loaded".to_owned())
    })
    .clone()
}

/// Runs a render, turning a panic inside the plotting library into an error: the
/// inputs are sanitised beforehand, this is only a last line of defence.
fn guarded<T>(f: impl FnOnce() -> Result<T, String>) -> Result<T, String> {
    ensure_font()?;
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => {
            let msg = payload
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".to_owned());
            Err(format!("plotting library panicked: {msg}"))
        }
    }
}

fn plot_error(fig: &Figure, path: PathBuf, message: String) -> OutputError {
    OutputError::Plot {
        path,
        figure: fig.id.clone(),
        message,
    }
}

/// Where an in-memory render would go, for error messages.
fn memory_path(fig: &Figure, ext: &str) -> PathBuf {
    PathBuf::from(format!("<memory>/{}.{ext}", fig.id))
}

/// Room reserved for SVG text beyond the embedded font's width: DejaVu Sans, a
/// common default sans-serif, is about 15 % wider than Ubuntu Light.
const SVG_TEXT_SLACK: f64 = 1.2;

/// Images up to this many pixels are drawn at twice the size and averaged down:
/// plotters' bitmap backend does not anti-alias lines, and jagged curves look cheap.
const SUPERSAMPLE_MAX_PIXELS: u64 = 16_000_000;

fn png_bytes(fig: &Figure, opts: &RenderOptions) -> Result<Vec<u8>, String> {
    let (w, h) = opts.figure_size(fig);
    let k: u32 = if u64::from(w) * u64::from(h) <= SUPERSAMPLE_MAX_PIXELS {
        2
    } else {
        1
    };
    let (cw, ch) = (w * k, h * k);
    guarded(|| {
        with_canvas(cw as usize * ch as usize * 3, |buf| {
            {
                let root = canvas::FastLines::new(buf, (cw, ch))
                    .ok_or_else(|| format!("no {cw}×{ch} canvas"))?
                    .into_drawing_area();
                draw::draw_figure(
                    &root,
                    fig,
                    opts.font_scale * f64::from(k),
                    opts.title_height(fig) * k,
                    1.0,
                )?;
            }
            let rgb = downsample(buf, cw as usize, ch as usize, k as usize);
            png::encode_rgb(w, h, &rgb).ok_or_else(|| format!("cannot encode a {w}×{h} image"))
        })
    })
}

/// Largest canvas a thread keeps for its next render, bytes: `reproduce`'s figures are
/// 27–60 MB at 2×; a larger one (a big custom render) is freed after use.
const KEPT_CANVAS_BYTES: usize = 64 << 20;

thread_local! {
    /// The canvas this thread last rendered on. A fresh buffer per figure paid a page fault
    /// (the kernel zeroing the page) for every 4 KiB of it, ≈ 2 % of a `reproduce` run's
    /// CPU; the next render on the thread reuses the mapped pages.
    static CANVAS: std::cell::RefCell<Vec<u8>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Runs `draw` on this thread's canvas, `len` bytes. Its contents are an earlier figure's
/// pixels: `draw_figure` fills the whole canvas white before it draws.
fn with_canvas<T>(len: usize, draw: impl FnOnce(&mut [u8]) -> T) -> T {
    let mut buf = CANVAS.with(|c| std::mem::take(&mut *c.borrow_mut()));
    buf.resize(len, 0);
    let out = draw(&mut buf);
    if buf.capacity() <= KEPT_CANVAS_BYTES {
        CANVAS.with(|c| *c.borrow_mut() = buf);
    }
    out
}

/// Box-filters an RGB image by an integer factor (rounding half up). Row bands and pixel
/// blocks are walked as slices, and the rounded mean of a block's sum is looked up rather
/// than divided (an integer division per byte was most of the cost): written with indices
/// and divisions it was 12 % of a whole `reproduce` run.
fn downsample(rgb: &[u8], w: usize, h: usize, k: usize) -> Vec<u8> {
    match k {
        0 | 1 => return rgb.to_vec(),
        2 => return halve(rgb, w, h),
        _ => {}
    }
    let (ow, oh) = (w / k, h / k);
    let n = (k * k) as u32;
    let mean: Vec<u8> = (0..=255 * n).map(|sum| ((sum + n / 2) / n) as u8).collect();
    let mut out = Vec::with_capacity(ow * oh * 3);
    let mut sums = vec![0u32; ow * 3];
    for band in rgb.chunks_exact(w * 3 * k).take(oh) {
        sums.fill(0);
        for row in band.chunks_exact(w * 3) {
            for (sum, block) in sums.chunks_exact_mut(3).zip(row.chunks_exact(3 * k)) {
                for pixel in block.chunks_exact(3) {
                    sum[0] += u32::from(pixel[0]);
                    sum[1] += u32::from(pixel[1]);
                    sum[2] += u32::from(pixel[2]);
                }
            }
        }
        out.extend(sums.iter().map(|&sum| mean[sum as usize]));
    }
    out
}

/// [`downsample`] by 2, the factor every figure is drawn at: each pair of rows is summed
/// into a row of u16 first (one contiguous pass the compiler vectorises), then pairs of
/// pixels of that row are averaged. Same rounding as the general filter, (sum + 2)/4;
/// the general path walks 3-byte pixels one at a time and was 3–5 % of a `reproduce` run.
fn halve(rgb: &[u8], w: usize, h: usize) -> Vec<u8> {
    let (ow, oh) = (w / 2, h / 2);
    let mut out = vec![0u8; ow * oh * 3];
    if ow == 0 {
        return out;
    }
    let mut pair_sums = vec![0u16; ow * 6];
    let bands = rgb.chunks_exact(w * 6);
    for (out_row, band) in out.chunks_exact_mut(ow * 3).zip(bands) {
        let (upper, lower) = band.split_at(w * 3);
        for ((sum, &a), &b) in pair_sums.iter_mut().zip(upper).zip(lower) {
            *sum = u16::from(a).wrapping_add(u16::from(b));
        }
        // Wrapping adds: a sum of four bytes and 2 is at most 1022 and cannot wrap, but the
        // compiler cannot see it, and the dev profile's overflow checks (a compare and a
        // branch per add) were half this loop's time.
        let mean = |a: u16, b: u16| (a.wrapping_add(b).wrapping_add(2) >> 2) as u8;
        for (pixel, s) in out_row.chunks_exact_mut(3).zip(pair_sums.chunks_exact(6)) {
            pixel[0] = mean(s[0], s[3]);
            pixel[1] = mean(s[1], s[4]);
            pixel[2] = mean(s[2], s[5]);
        }
    }
    out
}

fn svg_string(fig: &Figure, opts: &RenderOptions) -> Result<String, String> {
    let (w, h) = opts.figure_size(fig);
    // plotters writes integer pixel coordinates; drawing at twice the size inside a
    // viewBox of that size halves the rounding, so curves do not look stepped.
    let k = 2;
    guarded(|| {
        let mut out = String::new();
        {
            let root = SVGBackend::with_string(&mut out, (w * k, h * k)).into_drawing_area();
            draw::draw_figure(
                &root,
                fig,
                opts.font_scale * f64::from(k),
                opts.title_height(fig) * k,
                SVG_TEXT_SLACK,
            )?;
        }
        let drawn = format!("<svg width=\"{}\" height=\"{}\"", w * k, h * k);
        if out.starts_with(&drawn) {
            out.replace_range(..drawn.len(), &format!("<svg width=\"{w}\" height=\"{h}\""));
        }
        Ok(out)
    })
}

/// Renders `fig` as PNG bytes at the default size.
pub fn render_png_bytes(fig: &Figure) -> Result<Vec<u8>, OutputError> {
    render_png_bytes_with(fig, &RenderOptions::for_figure(fig))
}

/// Renders `fig` as PNG bytes with explicit sizes.
pub fn render_png_bytes_with(fig: &Figure, opts: &RenderOptions) -> Result<Vec<u8>, OutputError> {
    png_bytes(fig, opts).map_err(|m| plot_error(fig, memory_path(fig, "png"), m))
}

/// Renders `fig` as an SVG document at the default size.
pub fn render_svg_string(fig: &Figure) -> Result<String, OutputError> {
    render_svg_string_with(fig, &RenderOptions::for_figure(fig))
}

/// Renders `fig` as an SVG document with explicit sizes.
pub fn render_svg_string_with(fig: &Figure, opts: &RenderOptions) -> Result<String, OutputError> {
    svg_string(fig, opts).map_err(|m| plot_error(fig, memory_path(fig, "svg"), m))
}

/// Renders `fig` to a PNG file at `path` (written atomically).
pub fn render_png(fig: &Figure, path: &Path) -> Result<(), OutputError> {
    let bytes = png_bytes(fig, &RenderOptions::for_figure(fig))
        .map_err(|m| plot_error(fig, path.to_path_buf(), m))?;
    write_atomic(path, &bytes)
}

/// Renders `fig` to an SVG file at `path` (written atomically).
pub fn render_svg(fig: &Figure, path: &Path) -> Result<(), OutputError> {
    let svg = svg_string(fig, &RenderOptions::for_figure(fig))
        .map_err(|m| plot_error(fig, path.to_path_buf(), m))?;
    write_atomic(path, svg.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::{downsample, render_png_bytes};
    use crate::figure::{Axis, Figure, Panel, Series};

    fn figure(id: &str, panels: usize, slope: f64) -> Figure {
        let panel = |i: usize| {
            Panel::new(format!("panel {i}"), Axis::linear("x"), Axis::log("y")).with_series(
                Series::line("a", (1..40).map(|j| [j as f64, (slope * j as f64).exp()])),
            )
        };
        let mut fig = Figure::new(id, format!("{id}: {panels} panels"));
        for i in 0..panels {
            fig = fig.with_panel(panel(i));
        }
        fig
    }

    #[test]
    fn a_reused_canvas_leaves_nothing_of_the_figure_before() {
        // Drawn alone, each on a thread of its own (a fresh canvas) …
        let alone = |fig: Figure| {
            std::thread::spawn(move || render_png_bytes(&fig).expect("png"))
                .join()
                .expect("render thread")
        };
        let (big, small) = (figure("big", 4, 0.3), figure("small", 1, -0.1));
        let (big_alone, small_alone) = (alone(big.clone()), alone(small.clone()));
        // … and one after the other on one thread: a smaller canvas after a larger one
        // (stale pixels beyond and within it), then the larger one again.
        let (small_after, big_after) = std::thread::spawn(move || {
            render_png_bytes(&big).expect("png");
            let small_after = render_png_bytes(&small).expect("png");
            (small_after, render_png_bytes(&big).expect("png"))
        })
        .join()
        .expect("render thread");
        assert!(
            small_after == small_alone,
            "the small figure after the big one differs"
        );
        assert!(
            big_after == big_alone,
            "the big figure after the small one differs"
        );
        assert!(small_alone != big_alone);
    }

    /// The box filter by indices, as it was written first.
    fn downsample_by_indices(rgb: &[u8], w: usize, h: usize, k: usize) -> Vec<u8> {
        let (ow, oh) = (w / k, h / k);
        let mut out = vec![0u8; ow * oh * 3];
        let n = (k * k) as u32;
        for oy in 0..oh {
            for ox in 0..ow {
                for c in 0..3 {
                    let mut sum = 0u32;
                    for dy in 0..k {
                        let row = (oy * k + dy) * w;
                        for dx in 0..k {
                            sum += u32::from(rgb[(row + ox * k + dx) * 3 + c]);
                        }
                    }
                    out[(oy * ow + ox) * 3 + c] = ((sum + n / 2) / n) as u8;
                }
            }
        }
        out
    }

    #[test]
    fn downsample_matches_the_box_filter_by_indices() {
        for (w, h, k) in [
            (8, 6, 2),
            (9, 7, 2),
            (1, 3, 2),
            (2, 2, 2),
            (12, 9, 3),
            (5, 5, 1),
        ] {
            let rgb: Vec<u8> = (0..w * h * 3).map(|i| (i * 37 % 251) as u8).collect();
            let expected = if k == 1 {
                rgb.clone()
            } else {
                downsample_by_indices(&rgb, w, h, k)
            };
            assert_eq!(downsample(&rgb, w, h, k), expected, "{w}×{h}, k = {k}");
        }
        // The largest sums: four 255s round to 255, and no u16 sum overflows.
        let white = vec![255u8; 6 * 4 * 3];
        assert_eq!(downsample(&white, 6, 4, 2), vec![255u8; 3 * 2 * 3]);
    }
}
