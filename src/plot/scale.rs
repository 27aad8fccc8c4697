//! Axis scales: ranges fitted to data, tick positions and labels, clipping.
//!
//! Plotters' own coordinates fall short for unattended use: its log axis shows no
//! tick at all for a range of less than one decade, its float ticks compare with an
//! absolute epsilon, and nothing clips what lies outside the plot, so a point far off
//! an explicit range draws over the axes (or rasterises a line millions of pixels
//! long). Here every axis works in *axis space*, the value itself on a linear axis
//! and log10 of it on a log axis, which is linear in pixels; [`AxisScale`] implements
//! plotters' `Ranged` over that space, and all geometry is clipped to the visible
//! rectangle before it reaches plotters.

use crate::figure::Axis;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use std::ops::Range;

/// Largest magnitude considered for ranges; keeps `hi − lo` finite.
const MAX_ABS: f64 = f64::MAX / 4.0;

/// One axis in axis space (log10 of the value on a log axis).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct AxisScale {
    lo: f64,
    hi: f64,
    log: bool,
    /// Category names at 0, 1, 2, …: the only ticks when given.
    categories: Vec<String>,
}

impl AxisScale {
    /// Fits the axis: its explicit range when usable, otherwise the finite (and, on a
    /// log axis, positive) `values` with 5 % padding. Always returns lo < hi.
    pub(crate) fn fit(axis: &Axis, values: impl IntoIterator<Item = f64>) -> Self {
        let (lo, hi, log) = Self::fit_range(axis, values);
        Self {
            lo,
            hi,
            log,
            categories: axis.categories.clone(),
        }
    }

    fn fit_range(axis: &Axis, values: impl IntoIterator<Item = f64>) -> (f64, f64, bool) {
        let log = axis.log;
        let to_axis = |v: f64| axis_value(log, v);
        if let Some((a, b)) = axis.range
            && let (Some(ta), Some(tb)) = (to_axis(a), to_axis(b))
            && !is_degenerate(ta.min(tb), ta.max(tb))
        {
            return (ta.min(tb), ta.max(tb), log);
        }
        let mut bounds: Option<(f64, f64)> = None;
        for t in values.into_iter().filter_map(to_axis) {
            let t = t.clamp(-MAX_ABS, MAX_ABS);
            bounds = Some(bounds.map_or((t, t), |(lo, hi)| (lo.min(t), hi.max(t))));
        }
        let (lo, hi) = match bounds {
            // Nothing to show: a unit range (1 to 10 on a log axis) keeps the axes sane.
            None => (0.0, 1.0),
            Some((lo, hi)) if is_degenerate(lo, hi) => {
                let c = 0.5 * (lo + hi);
                let half = if log {
                    0.3 // a factor of two either way
                } else if c.abs() > 1e-300 {
                    0.1 * c.abs()
                } else {
                    1.0
                };
                (c - half, c + half)
            }
            Some((lo, hi)) => {
                let pad = 0.05 * (hi - lo);
                (lo - pad, hi + pad)
            }
        };
        (lo, hi, log)
    }

    /// Axis-space coordinate of a data value, `None` when it cannot be drawn.
    pub(crate) fn to_axis(&self, v: f64) -> Option<f64> {
        axis_value(self.log, v)
    }

    /// Whether axis-space `t` lies within the visible range (inclusive).
    pub(crate) fn contains(&self, t: f64) -> bool {
        let eps = 1e-9 * (self.hi - self.lo);
        t >= self.lo - eps && t <= self.hi + eps
    }

    pub(crate) fn lo(&self) -> f64 {
        self.lo
    }

    pub(crate) fn hi(&self) -> f64 {
        self.hi
    }

    /// Major ticks (at most about `max_ticks`) as (axis-space position, label).
    pub(crate) fn ticks(&self, max_ticks: usize) -> Vec<(f64, String)> {
        if !self.categories.is_empty() {
            return (self.categories.iter().enumerate())
                .map(|(i, name)| (i as f64, name.clone()))
                .filter(|(t, _)| self.contains(*t))
                .collect();
        }
        let values = self.tick_values(max_ticks.max(2)).0;
        let sci = use_scientific(&values);
        values
            .into_iter()
            .filter_map(|v| Some((self.to_axis(v)?, format_tick(v, sci))))
            .collect()
    }

    /// Minor tick positions in axis space.
    pub(crate) fn minor_ticks(&self, max_ticks: usize) -> Vec<f64> {
        if !self.categories.is_empty() {
            return vec![];
        }
        self.tick_values(max_ticks.max(2))
            .1
            .into_iter()
            .filter_map(|v| self.to_axis(v))
            .collect()
    }

    /// (major, minor) tick values in data space.
    fn tick_values(&self, max_ticks: usize) -> (Vec<f64>, Vec<f64>) {
        if self.log {
            log_ticks(self.lo, self.hi, max_ticks)
        } else {
            linear_ticks(self.lo, self.hi, max_ticks)
        }
    }
}

/// plotters asks for key points twice: bold ones (grid lines with labels, as many as
/// the renderer's `x_labels`/`y_labels`) and "any" ones (the light grid), which get
/// the minor ticks as well.
impl Ranged for AxisScale {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let frac = (value - self.lo) / (self.hi - self.lo);
        let px = f64::from(limit.0) + frac * f64::from(limit.1 - limit.0);
        // Geometry is clipped beforehand; the clamp only guards the cast.
        if px.is_finite() {
            px.round().clamp(-1e7, 1e7) as i32
        } else {
            limit.0
        }
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        let n = hint.bold_points();
        let mut points: Vec<f64> = self.ticks(n).into_iter().map(|(t, _)| t).collect();
        if hint.weight().allow_light_points() {
            points.extend(self.minor_ticks(n));
        }
        points
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

impl AxisScale {
    /// The fitted range in axis space, (lo, hi) with lo < hi (for the viewer's legend
    /// placement, which fits its panels as the renderer does).
    #[cfg(feature = "viewer")]
    pub(crate) fn bounds(&self) -> (f64, f64) {
        (self.lo, self.hi)
    }
}

/// Axis-space coordinate of a value: itself, or log10 of it on a log axis (None where
/// that is undefined or the value is not finite).
pub(crate) fn axis_value(log: bool, v: f64) -> Option<f64> {
    if !v.is_finite() {
        None
    } else if log {
        (v > 0.0).then(|| v.log10())
    } else {
        Some(v)
    }
}

/// A range too narrow to draw ticks on, relative to where it sits.
fn is_degenerate(lo: f64, hi: f64) -> bool {
    let span = hi - lo;
    !span.is_finite() || span <= 0.0 || span <= 1e-9 * lo.abs().max(hi.abs())
}

/// 10^e as exactly as f64 allows (exact for |e| ≤ 22).
fn pow10(e: i32) -> f64 {
    10f64.powi(e)
}

/// `k · m · 10^e` rounded once, so that tick values print as short decimals.
fn scaled(k: i64, m: i64, e: i32) -> f64 {
    let n = (k * m) as f64;
    if e >= 0 { n * pow10(e) } else { n / pow10(-e) }
}

/// Ticks at multiples of 1, 2 or 5 × 10^e, at most `max_ticks` of them.
fn linear_ticks(lo: f64, hi: f64, max_ticks: usize) -> (Vec<f64>, Vec<f64>) {
    let span = hi - lo;
    if !(span > 0.0 && span.is_finite()) {
        return (vec![lo], Vec::new());
    }
    let max_ticks = max_ticks.max(2);
    let mut e = (span / max_ticks as f64).log10().floor() as i32;
    let mut m = 1i64;
    let count = |m: i64, e: i32| {
        let step = scaled(1, m, e);
        (hi / step).floor() - (lo / step).ceil() + 1.0
    };
    // Grow the step 1 → 2 → 5 → 10 until the ticks fit.
    for _ in 0..12 {
        if count(m, e) <= max_ticks as f64 {
            break;
        }
        (m, e) = match m {
            1 => (2, e),
            2 => (5, e),
            _ => (1, e + 1),
        };
    }
    let multiples = |m: i64, e: i32| -> Vec<f64> {
        let step = scaled(1, m, e);
        let k0 = (lo / step).ceil();
        let k1 = (hi / step).floor();
        if !(k0.is_finite() && k1.is_finite()) || k1 - k0 > 1000.0 {
            return Vec::new();
        }
        (k0 as i64..=k1 as i64).map(|k| scaled(k, m, e)).collect()
    };
    let major = multiples(m, e);
    // Minor ticks subdivide a step of 1 or 5 in fifths, a step of 2 in quarters.
    let minor = match m {
        1 => multiples(2, e - 1),
        2 => multiples(5, e - 1),
        _ => multiples(1, e),
    };
    let minor = minor
        .into_iter()
        .filter(|v| !major.iter().any(|t| (t - v).abs() <= 1e-9 * span))
        .collect();
    if major.is_empty() {
        (vec![lo, hi], Vec::new())
    } else {
        (major, minor)
    }
}

/// Log-axis ticks: decades when the range spans three or more, 1-2-5 per decade for
/// shorter ranges, linear ticks on the log scale for a range narrower than a factor
/// of about 2.5 (where 1-2-5 gives fewer than three ticks).
fn log_ticks(lo_t: f64, hi_t: f64, max_ticks: usize) -> (Vec<f64>, Vec<f64>) {
    let within = |v: f64| {
        let t = v.log10();
        t >= lo_t - 1e-9 && t <= hi_t + 1e-9
    };
    let d_lo = lo_t.floor().clamp(-320.0, 320.0) as i32;
    let d_hi = hi_t.ceil().clamp(-320.0, 320.0) as i32;
    let decades: Vec<i32> = (d_lo..=d_hi).filter(|&d| within(pow10(d))).collect();

    let one_two_five: Vec<f64> = (d_lo..=d_hi)
        .flat_map(|d| [1, 2, 5].map(|m| scaled(1, m, d)))
        .filter(|&v| within(v))
        .collect();
    // Two labelled decades are too few to read values off; 1-2-5 is denser.
    let prefer_125 = decades.len() < 3 && one_two_five.len() >= 3;
    if prefer_125 && one_two_five.len() <= max_ticks {
        let minor = (d_lo..=d_hi)
            .flat_map(|d| [3, 4, 6, 7, 8, 9].map(|m| scaled(1, m, d)))
            .filter(|&v| within(v))
            .collect();
        return (one_two_five, minor);
    }
    if decades.len() >= 2 {
        let every = decades.len().div_ceil(max_ticks.max(1)).max(1) as i32;
        let (major, skipped): (Vec<i32>, Vec<i32>) =
            decades.iter().partition(|&&d| d.rem_euclid(every) == 0);
        let major: Vec<f64> = major.into_iter().map(pow10).collect();
        let minor: Vec<f64> = if every == 1 {
            (d_lo..=d_hi)
                .flat_map(|d| (2..=9).map(move |m| scaled(1, m, d)))
                .filter(|&v| within(v))
                .collect()
        } else {
            skipped.into_iter().map(pow10).collect()
        };
        return (major, minor);
    }

    linear_ticks(10f64.powf(lo_t), 10f64.powf(hi_t), max_ticks)
}

/// Scientific notation for the whole axis when plain decimals would be long.
fn use_scientific(values: &[f64]) -> bool {
    let max = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let min_nonzero = values
        .iter()
        .map(|v| v.abs())
        .filter(|&v| v > 0.0)
        .fold(f64::INFINITY, f64::min);
    max >= 1e6 || min_nonzero < 1e-3
}

/// Tick values are already short decimals (see [`scaled`]); Display prints the
/// shortest text that reads back as the same number, so "0.25", not "0.250000001".
fn format_tick(v: f64, sci: bool) -> String {
    let v = if v == 0.0 { 0.0 } else { v }; // no "-0"
    if sci && v != 0.0 {
        let s = format!("{v:e}");
        // Plotting reads better with a proper minus sign.
        s.replace('-', "\u{2212}")
    } else {
        format!("{v}").replace('-', "\u{2212}")
    }
}

/// A clipped segment: its visible start and end, and whether each end was cut.
type Clipped = ((f64, f64), (f64, f64), bool, bool);

/// Where a segment enters and leaves a rectangle (Liang–Barsky).
fn clip_segment(a: (f64, f64), b: (f64, f64), rect: &ClipRect) -> Option<Clipped> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let mut t0 = 0.0f64;
    let mut t1 = 1.0f64;
    for (p, q) in [
        (-dx, a.0 - rect.x0),
        (dx, rect.x1 - a.0),
        (-dy, a.1 - rect.y0),
        (dy, rect.y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let start = if t0 > 0.0 {
        (a.0 + t0 * dx, a.1 + t0 * dy)
    } else {
        a
    };
    let end = if t1 < 1.0 {
        (a.0 + t1 * dx, a.1 + t1 * dy)
    } else {
        b
    };
    Some((start, end, t0 > 0.0, t1 < 1.0))
}

/// The visible rectangle in axis space.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ClipRect {
    pub x0: f64,
    pub x1: f64,
    pub y0: f64,
    pub y1: f64,
}

impl ClipRect {
    pub(crate) fn of(x: &AxisScale, y: &AxisScale) -> Self {
        // A hair of slack so that points exactly on the border survive rounding.
        let (ex, ey) = (1e-9 * (x.hi - x.lo), 1e-9 * (y.hi - y.lo));
        Self {
            x0: x.lo - ex,
            x1: x.hi + ex,
            y0: y.lo - ey,
            y1: y.hi + ey,
        }
    }

    pub(crate) fn contains(&self, p: (f64, f64)) -> bool {
        p.0 >= self.x0 && p.0 <= self.x1 && p.1 >= self.y0 && p.1 <= self.y1
    }
}

/// Clipped pieces of a polyline, in axis space. `None` points (NaN, or non-positive
/// on a log axis) break the line. A piece of a single point is an isolated visible
/// point, returned so the caller can mark it.
pub(crate) fn clip_polyline(
    points: impl IntoIterator<Item = Option<(f64, f64)>>,
    rect: &ClipRect,
) -> Vec<Vec<(f64, f64)>> {
    let mut pieces = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    let mut prev: Option<(f64, f64)> = None;
    let mut prev_alone = false; // prev is a visible point not yet joined to a segment
    let flush = |current: &mut Vec<(f64, f64)>, pieces: &mut Vec<Vec<(f64, f64)>>| {
        if !current.is_empty() {
            pieces.push(std::mem::take(current));
        }
    };
    for p in points {
        let Some(p) = p else {
            if prev_alone && let Some(q) = prev {
                pieces.push(vec![q]);
            }
            flush(&mut current, &mut pieces);
            prev = None;
            prev_alone = false;
            continue;
        };
        match prev {
            None => {
                prev_alone = rect.contains(p);
            }
            Some(q) => {
                prev_alone = false;
                match clip_segment(q, p, rect) {
                    Some((a, b, cut_start, cut_end)) => {
                        if cut_start || current.is_empty() {
                            flush(&mut current, &mut pieces);
                            current.push(a);
                        }
                        current.push(b);
                        if cut_end {
                            flush(&mut current, &mut pieces);
                        }
                    }
                    None => flush(&mut current, &mut pieces),
                }
            }
        }
        prev = Some(p);
    }
    if prev_alone && let Some(q) = prev {
        pieces.push(vec![q]);
    }
    flush(&mut current, &mut pieces);
    pieces
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fit(axis: Axis, values: &[f64]) -> AxisScale {
        AxisScale::fit(&axis, values.iter().copied())
    }

    #[test]
    fn ranges_are_never_empty() {
        for (axis, values) in [
            (Axis::linear("x"), vec![]),
            (Axis::linear("x"), vec![f64::NAN, f64::INFINITY]),
            (Axis::linear("x"), vec![3.0]),
            (Axis::linear("x"), vec![0.0, 0.0]),
            (Axis::linear("x"), vec![-f64::MAX, f64::MAX]),
            (Axis::linear("x"), vec![5e-324]),
            (Axis::log("x"), vec![-1.0, 0.0]),
            (Axis::log("x"), vec![2.0, 2.0]),
            (Axis::linear("x").with_range(1.0, 1.0), vec![]),
            (Axis::log("x").with_range(-1.0, 10.0), vec![0.5]),
        ] {
            let s = fit(axis.clone(), &values);
            assert!(
                s.lo < s.hi && s.lo.is_finite() && s.hi.is_finite(),
                "{axis:?} {s:?}"
            );
            assert!(!s.ticks(8).is_empty(), "{axis:?} {s:?}");
        }
    }

    #[test]
    fn explicit_range_wins_and_padding_is_five_percent() {
        let s = fit(Axis::linear("x").with_range(2.0, 0.0), &[10.0]);
        assert_eq!((s.lo, s.hi), (0.0, 2.0));
        let s = fit(Axis::linear("x"), &[0.0, 10.0]);
        assert!((s.lo + 0.5).abs() < 1e-12 && (s.hi - 10.5).abs() < 1e-12);
    }

    #[test]
    fn linear_ticks_are_short_decimals() {
        let labels: Vec<String> = AxisScale {
            lo: 0.25,
            hi: 0.75,
            log: false,
            categories: vec![],
        }
        .ticks(6)
        .into_iter()
        .map(|(_, l)| l)
        .collect();
        assert_eq!(labels, ["0.3", "0.4", "0.5", "0.6", "0.7"]);
        let (major, _) = linear_ticks(-1.0, 1.0, 5);
        assert_eq!(major, [-1.0, -0.5, 0.0, 0.5, 1.0]);
    }

    #[test]
    fn a_categorical_axis_ticks_its_names_only() {
        let names = vec!["R_o".to_string(), "t_d".to_string(), "H".to_string()];
        let s = fit(Axis::categorical("parameter", names), &[0.0, 2.0]);
        let ticks = s.ticks(8);
        assert_eq!(
            ticks,
            [(0.0, "R_o".into()), (1.0, "t_d".into()), (2.0, "H".into())]
        );
        assert!(s.minor_ticks(8).is_empty());
        assert!((s.lo + 0.6).abs() < 1e-12 && (s.hi - 2.6).abs() < 1e-12);
    }

    #[test]
    fn log_ticks_for_short_and_long_ranges() {
        let (major, minor) = log_ticks(0.0, 3.0, 8);
        assert_eq!(major, [1.0, 10.0, 100.0, 1000.0]);
        assert!(minor.contains(&20.0) && minor.contains(&900.0));
        let (major, _) = log_ticks(0.1f64.log10(), 0.9f64.log10(), 8);
        assert_eq!(major, [0.1, 0.2, 0.5]);
        let (major, _) = log_ticks(2f64.log10(), 3f64.log10(), 6);
        assert!(major.len() >= 2, "{major:?}");
        let (major, _) = log_ticks(-12.0, 12.0, 6);
        assert!(major.len() <= 6, "{major:?}");
    }

    #[test]
    fn clipping_cuts_and_breaks_lines() {
        let rect = ClipRect {
            x0: 0.0,
            x1: 1.0,
            y0: 0.0,
            y1: 1.0,
        };
        let pieces = clip_polyline(
            [
                Some((-1.0, 0.5)),
                Some((0.5, 0.5)),
                Some((2.0, 0.5)),
                Some((3.0, 0.5)),
                Some((0.5, 0.2)),
                None,
                Some((0.7, 0.7)),
                None,
                Some((5.0, 5.0)),
            ],
            &rect,
        );
        assert_eq!(
            pieces,
            vec![
                vec![(0.0, 0.5), (0.5, 0.5), (1.0, 0.5)],
                vec![(1.0, 0.26), (0.5, 0.2)],
                vec![(0.7, 0.7)],
            ]
        );
    }

    #[test]
    fn ticks_use_a_proper_minus_sign() {
        assert_eq!(format_tick(-0.5, false), "\u{2212}0.5");
        assert_eq!(format_tick(2.5e-7, true), "2.5e\u{2212}7");
        assert_eq!(format_tick(-0.0, false), "0");
    }
}
