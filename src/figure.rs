//! A figure as plain data: panels, axes, series and annotation markers.
//!
//! This is the contract between the studies that produce numbers and every sink that
//! shows them: the plotters renderer (`crate::plot`), the CSV writer (`crate::output::csv`)
//! and the egui viewer all read the same [`Figure`]. It deliberately knows nothing about
//! any plotting library, so a sink can change without touching a study, and it is
//! serde-serialisable so a figure can be stored and reloaded as it was drawn.
//!
//! Values are in the units written in the axis label (mm, µs, m/s, ...): the conversion
//! from the SI units of the physics core happens when a study builds its figure.
//!
//! ```
//! use microjet::figure::{Axis, Figure, Marker, Panel, Series};
//!
//! let panel = Panel::new(
//!     "",
//!     Axis::linear("orifice radius R_o (mm)"),
//!     Axis::linear("maximum mean velocity Ū_max (m/s)"),
//! )
//! .with_series(Series::line("numerical", vec![[0.3, 40.0], [0.5, 60.0], [0.7, 55.0]]))
//! .with_series(Series::dashed("incompressible", vec![[0.3, 90.0], [0.5, 62.0], [0.7, 35.0]]))
//! .with_marker(Marker::vband(0.45, 0.55, "experiment 0.5 ± 0.05 mm"))
//! .with_marker(Marker::vline(0.51, "paper 0.51 mm"));
//! let fig = Figure::single("fig3", "Maximum jet velocity vs orifice radius", panel);
//! assert_eq!(fig.layout, (1, 1));
//! ```

use serde::{Deserialize, Serialize};

/// Colour-blind-friendly palette (Okabe & Ito, 2008), as sRGB bytes.
///
/// Ordered so that the first colours are the most distinct on white paper; yellow is
/// last because it is hard to see as a thin line. Every sink indexes this same table, so
/// a series keeps its colour between the PNG, the SVG and the viewer.
pub const PALETTE: [[u8; 3]; 8] = [
    [0, 114, 178],   // blue
    [213, 94, 0],    // vermillion
    [0, 158, 115],   // bluish green
    [204, 121, 167], // reddish purple
    [230, 159, 0],   // orange
    [86, 180, 233],  // sky blue
    [0, 0, 0],       // black
    [240, 228, 66],  // yellow
];

/// Colour of palette entry `index`, wrapping around so that any index is valid.
pub fn palette_color(index: usize) -> [u8; 3] {
    PALETTE[index % PALETTE.len()]
}

/// Colour of markers that do not choose one: a dark grey that reads as "reference"
/// rather than as another data series.
pub const MARKER_COLOR: [u8; 3] = [60, 60, 60];

/// A whole figure: a title and one or more panels laid out on a grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Figure {
    /// Stable identifier, also the file stem of the outputs (e.g. `fig3`).
    pub id: String,
    /// Title drawn above all panels.
    pub title: String,
    /// Panels in reading order: left to right, then top to bottom.
    pub panels: Vec<Panel>,
    /// Grid as `(rows, cols)`. A grid too small for the panels is grown by the
    /// renderers (see [`Figure::effective_layout`]) rather than dropping panels.
    pub layout: (usize, usize),
}

/// One set of axes with its curves and annotations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Panel {
    /// Caption above the panel (e.g. "a) R_o = 3.8 µm"); may be empty.
    pub title: String,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// Data series, drawn in order (later ones on top).
    pub series: Vec<Series>,
    /// Reference lines, bands and points.
    #[serde(default)]
    pub markers: Vec<Marker>,
}

/// An axis: its label (with unit), scale and optional fixed range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// Label including the unit, e.g. "orifice radius R_o (mm)".
    pub label: String,
    /// Logarithmic (base 10) scale; non-positive values are then not drawn.
    #[serde(default)]
    pub log: bool,
    /// Fixed `(min, max)`; `None` fits the data with a little padding.
    #[serde(default, deserialize_with = "nullable::range")]
    pub range: Option<(f64, f64)>,
    /// Names of the categories at x = 0, 1, 2, …: the axis' only ticks (a bar chart
    /// over parameters); empty for a numeric axis.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub categories: Vec<String>,
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SeriesStyle {
    /// Solid line through the points.
    #[default]
    Line,
    /// Dashed line through the points.
    Dashed,
    /// Unconnected point markers.
    Markers,
    /// Solid line with a marker on each point.
    LineMarkers,
    /// Vertical bars from 0 to y, centred on x, [`Series::bar_width`] wide (a histogram's
    /// counts, a set of indices).
    Bars,
}

/// A named sequence of `[x, y]` points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// Legend text; an empty name keeps the series out of the legend.
    pub name: String,
    /// Points in drawing order. Non-finite points are kept in the data (the CSV writes
    /// them) but break the line when drawn. JSON has no NaN: they are written as
    /// `null` and read back as NaN.
    #[serde(deserialize_with = "nullable::points")]
    pub points: Vec<[f64; 2]>,
    /// Line / marker style.
    #[serde(default)]
    pub style: SeriesStyle,
    /// Palette index ([`PALETTE`]); `None` uses the series' position in its panel, so
    /// the n-th series has the same colour in every panel.
    #[serde(default)]
    pub color: Option<usize>,
    /// Width of each bar of a [`SeriesStyle::Bars`] series, in x units (None: 0.8 of the
    /// smallest spacing of its x values).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bar_width: Option<f64>,
}

/// An annotation drawn over the data, each with its legend label.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Marker {
    /// Vertical line at `x` (e.g. the paper's optimum, "paper 0.51 mm").
    VLine {
        /// Position on the x axis.
        #[serde(deserialize_with = "nullable::float")]
        x: f64,
        /// Legend label.
        label: String,
        /// Palette index; `None` is [`MARKER_COLOR`].
        #[serde(default)]
        color: Option<usize>,
    },
    /// Horizontal line at `y` (e.g. zero velocity).
    HLine {
        /// Position on the y axis.
        #[serde(deserialize_with = "nullable::float")]
        y: f64,
        /// Legend label.
        label: String,
        /// Palette index; `None` is [`MARKER_COLOR`].
        #[serde(default)]
        color: Option<usize>,
    },
    /// Shaded vertical band from `x0` to `x1` (e.g. an experimental range).
    VBand {
        /// One edge of the band.
        #[serde(deserialize_with = "nullable::float")]
        x0: f64,
        /// The other edge of the band.
        #[serde(deserialize_with = "nullable::float")]
        x1: f64,
        /// Legend label.
        label: String,
        /// Palette index; `None` is a neutral grey.
        #[serde(default)]
        color: Option<usize>,
    },
    /// A single labelled point (e.g. a computed optimum).
    Point {
        /// x coordinate.
        #[serde(deserialize_with = "nullable::float")]
        x: f64,
        /// y coordinate.
        #[serde(deserialize_with = "nullable::float")]
        y: f64,
        /// Legend label.
        label: String,
        /// Palette index; `None` is [`MARKER_COLOR`].
        #[serde(default)]
        color: Option<usize>,
    },
}

impl Figure {
    /// An empty figure on a 1×1 grid; add panels with [`Figure::with_panel`].
    pub fn new(id: impl Into<String>, title: impl Into<String>) -> Self {
        Self {
            id: id.into(),
            title: title.into(),
            panels: Vec::new(),
            layout: (1, 1),
        }
    }

    /// A figure of exactly one panel.
    pub fn single(id: impl Into<String>, title: impl Into<String>, panel: Panel) -> Self {
        Self {
            panels: vec![panel],
            ..Self::new(id, title)
        }
    }

    /// A figure of several panels on a `(rows, cols)` grid.
    pub fn grid(
        id: impl Into<String>,
        title: impl Into<String>,
        layout: (usize, usize),
        panels: Vec<Panel>,
    ) -> Self {
        Self {
            panels,
            layout,
            ..Self::new(id, title)
        }
    }

    /// Appends a panel, growing the layout by a row if the grid is full.
    pub fn with_panel(mut self, panel: Panel) -> Self {
        self.panels.push(panel);
        self.layout = self.effective_layout();
        self
    }

    /// Sets the `(rows, cols)` grid.
    pub fn with_layout(mut self, rows: usize, cols: usize) -> Self {
        self.layout = (rows, cols);
        self
    }

    /// The grid the renderers use: the requested one when it holds every panel,
    /// otherwise as many extra rows as needed (a zero dimension counts as one).
    pub fn effective_layout(&self) -> (usize, usize) {
        let cols = self.layout.1.max(1);
        let rows = self.layout.0.max(1);
        let needed_rows = self.panels.len().div_ceil(cols);
        (rows.max(needed_rows), cols)
    }

    /// Total number of points over all panels and series.
    pub fn point_count(&self) -> usize {
        self.panels
            .iter()
            .flat_map(|p| &p.series)
            .map(|s| s.points.len())
            .sum()
    }
}

impl Panel {
    /// A panel without data.
    pub fn new(title: impl Into<String>, x: Axis, y: Axis) -> Self {
        Self {
            title: title.into(),
            x,
            y,
            series: Vec::new(),
            markers: Vec::new(),
        }
    }

    /// Appends a series.
    pub fn with_series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// Appends a marker.
    pub fn with_marker(mut self, marker: Marker) -> Self {
        self.markers.push(marker);
        self
    }

    /// Palette index of series `index` of this panel (its own choice, else its position).
    pub fn series_color_index(&self, index: usize) -> usize {
        self.series
            .get(index)
            .and_then(|s| s.color)
            .unwrap_or(index)
    }
}

impl Axis {
    /// A linear axis fitted to the data.
    pub fn linear(label: impl Into<String>) -> Self {
        Self {
            label: label.into(),
            log: false,
            range: None,
            categories: Vec::new(),
        }
    }

    /// A linear axis of named categories at 0, 1, 2, …, ranged to show them all.
    pub fn categorical(label: impl Into<String>, names: Vec<String>) -> Self {
        let n = names.len().max(1) as f64;
        Self {
            categories: names,
            ..Self::linear(label).with_range(-0.6, n - 0.4)
        }
    }

    /// The category name at `x` (within a quarter of its position), if any.
    pub fn category_at(&self, x: f64) -> Option<&str> {
        let i = x.round();
        if (x - i).abs() > 0.25 || i < 0.0 {
            return None;
        }
        self.categories.get(i as usize).map(String::as_str)
    }

    /// A base-10 logarithmic axis fitted to the (positive) data.
    pub fn log(label: impl Into<String>) -> Self {
        Self {
            log: true,
            ..Self::linear(label)
        }
    }

    /// Fixes the range to `min..max`.
    pub fn with_range(mut self, min: f64, max: f64) -> Self {
        self.range = Some((min, max));
        self
    }
}

impl Series {
    /// A series of `points` drawn in `style`.
    pub fn new(
        name: impl Into<String>,
        points: impl IntoIterator<Item = [f64; 2]>,
        style: SeriesStyle,
    ) -> Self {
        Self {
            name: name.into(),
            points: points.into_iter().collect(),
            style,
            color: None,
            bar_width: None,
        }
    }

    /// Bars of heights y centred on x, `width` wide (x units).
    pub fn bars(
        name: impl Into<String>,
        points: impl IntoIterator<Item = [f64; 2]>,
        width: f64,
    ) -> Self {
        Self {
            bar_width: Some(width),
            ..Self::new(name, points, SeriesStyle::Bars)
        }
    }

    /// The width of this series' bars: its own, else 0.8 of the smallest spacing of its
    /// finite x values (1 for a single bar).
    pub fn effective_bar_width(&self) -> f64 {
        if let Some(w) = self.bar_width.filter(|w| w.is_finite() && *w > 0.0) {
            return w;
        }
        let mut xs: Vec<f64> = self
            .points
            .iter()
            .map(|p| p[0])
            .filter(|x| x.is_finite())
            .collect();
        xs.sort_by(f64::total_cmp);
        let spacing = xs
            .windows(2)
            .map(|w| w[1] - w[0])
            .filter(|d| *d > 0.0)
            .fold(f64::INFINITY, f64::min);
        if spacing.is_finite() {
            0.8 * spacing
        } else {
            1.0
        }
    }

    /// A solid line.
    pub fn line(name: impl Into<String>, points: impl IntoIterator<Item = [f64; 2]>) -> Self {
        Self::new(name, points, SeriesStyle::Line)
    }

    /// A dashed line.
    pub fn dashed(name: impl Into<String>, points: impl IntoIterator<Item = [f64; 2]>) -> Self {
        Self::new(name, points, SeriesStyle::Dashed)
    }

    /// Unconnected markers.
    pub fn markers(name: impl Into<String>, points: impl IntoIterator<Item = [f64; 2]>) -> Self {
        Self::new(name, points, SeriesStyle::Markers)
    }

    /// A line with markers.
    pub fn line_markers(
        name: impl Into<String>,
        points: impl IntoIterator<Item = [f64; 2]>,
    ) -> Self {
        Self::new(name, points, SeriesStyle::LineMarkers)
    }

    /// Zips separate x and y slices (the shorter one sets the length).
    pub fn from_xy(name: impl Into<String>, xs: &[f64], ys: &[f64], style: SeriesStyle) -> Self {
        Self::new(name, xs.iter().zip(ys).map(|(&x, &y)| [x, y]), style)
    }

    /// Picks palette entry `index`.
    pub fn with_color(mut self, index: usize) -> Self {
        self.color = Some(index);
        self
    }
}

impl Marker {
    /// Vertical line at `x`.
    pub fn vline(x: f64, label: impl Into<String>) -> Self {
        Self::VLine {
            x,
            label: label.into(),
            color: None,
        }
    }

    /// Horizontal line at `y`.
    pub fn hline(y: f64, label: impl Into<String>) -> Self {
        Self::HLine {
            y,
            label: label.into(),
            color: None,
        }
    }

    /// Shaded band between `x0` and `x1`.
    pub fn vband(x0: f64, x1: f64, label: impl Into<String>) -> Self {
        Self::VBand {
            x0,
            x1,
            label: label.into(),
            color: None,
        }
    }

    /// Band `center ± half_width`, the usual way an experimental value is quoted.
    pub fn vband_around(center: f64, half_width: f64, label: impl Into<String>) -> Self {
        Self::vband(center - half_width, center + half_width, label)
    }

    /// A labelled point.
    pub fn point(x: f64, y: f64, label: impl Into<String>) -> Self {
        Self::Point {
            x,
            y,
            label: label.into(),
            color: None,
        }
    }

    /// Picks palette entry `index`.
    pub fn with_color(mut self, index: usize) -> Self {
        match &mut self {
            Self::VLine { color, .. }
            | Self::HLine { color, .. }
            | Self::VBand { color, .. }
            | Self::Point { color, .. } => *color = Some(index),
        }
        self
    }

    /// The legend label.
    pub fn label(&self) -> &str {
        match self {
            Self::VLine { label, .. }
            | Self::HLine { label, .. }
            | Self::VBand { label, .. }
            | Self::Point { label, .. } => label,
        }
    }

    /// The chosen palette index, if any.
    pub fn color(&self) -> Option<usize> {
        match self {
            Self::VLine { color, .. }
            | Self::HLine { color, .. }
            | Self::VBand { color, .. }
            | Self::Point { color, .. } => *color,
        }
    }
}

/// Reading back what serde_json writes for non-finite numbers (`null`), so that a
/// figure holding a NaN (a diverged run) can still be stored and reloaded.
mod nullable {
    use serde::{Deserialize, Deserializer};

    pub fn float<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
    }

    pub fn points<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<[f64; 2]>, D::Error> {
        let raw = Vec::<[Option<f64>; 2]>::deserialize(d)?;
        Ok(raw
            .into_iter()
            .map(|[x, y]| [x.unwrap_or(f64::NAN), y.unwrap_or(f64::NAN)])
            .collect())
    }

    pub fn range<'de, D: Deserializer<'de>>(d: D) -> Result<Option<(f64, f64)>, D::Error> {
        let raw = Option::<(Option<f64>, Option<f64>)>::deserialize(d)?;
        Ok(raw.map(|(a, b)| (a.unwrap_or(f64::NAN), b.unwrap_or(f64::NAN))))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_grows_to_hold_every_panel() {
        let p = || Panel::new("", Axis::linear("x"), Axis::linear("y"));
        let fig = Figure::grid("f", "t", (1, 2), vec![p(), p(), p()]);
        assert_eq!(fig.effective_layout(), (2, 2));
        let fig = Figure::grid("f", "t", (0, 0), vec![p(), p()]);
        assert_eq!(fig.effective_layout(), (2, 1));
        let fig = Figure::new("f", "t").with_panel(p()).with_panel(p());
        assert_eq!(fig.layout, (2, 1));
    }

    #[test]
    fn json_round_trip() {
        let fig = Figure::single(
            "f",
            "t",
            Panel::new(
                "a",
                Axis::log("x (mm)").with_range(0.1, 10.0),
                Axis::linear("y"),
            )
            .with_series(Series::markers("s", vec![[1.0, 2.0]]).with_color(3))
            .with_marker(Marker::vband_around(0.5, 0.05, "band"))
            .with_marker(Marker::point(1.0, 2.0, "p").with_color(1)),
        );
        let json = serde_json::to_string(&fig).expect("serialise");
        let back: Figure = serde_json::from_str(&json).expect("parse");
        assert_eq!(back, fig);
    }

    #[test]
    fn non_finite_values_survive_json() {
        let fig = Figure::single(
            "f",
            "t",
            Panel::new(
                "",
                Axis::linear("x").with_range(f64::NAN, 1.0),
                Axis::linear("y"),
            )
            .with_series(Series::line(
                "s",
                vec![[f64::NAN, 1.0], [2.0, f64::INFINITY]],
            ))
            .with_marker(Marker::vline(f64::NAN, "v")),
        );
        let json = serde_json::to_string(&fig).expect("serialise");
        let back: Figure = serde_json::from_str(&json).expect("parse");
        let p = &back.panels[0];
        assert!(p.series[0].points[0][0].is_nan());
        assert!(p.series[0].points[1][1].is_nan(), "inf is stored as null");
        assert!(p.x.range.is_some_and(|(a, b)| a.is_nan() && b == 1.0));
        assert!(matches!(p.markers[0], Marker::VLine { x, .. } if x.is_nan()));
    }
}
