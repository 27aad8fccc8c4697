//! Drawing a [`Figure`] with egui_plot: the same data the PNG/SVG renderer draws,
//! interactive (zoom, pan, hover read-out, legend toggles).
//!
//! egui_plot has no logarithmic axes, so a log axis is drawn in log10 coordinates with
//! decade grid lines and tick labels and hover values converted back: what the user
//! reads is always the figure's own value in the axis' unit.

use super::legend::legend_placement;
use crate::figure::{Axis, Figure, MARKER_COLOR, Marker, Panel, SeriesStyle, palette_color};
use crate::plot::scale::axis_value;
use egui::{Color32, Role, Ui, WidgetInfo};
use egui_plot::{
    Bar, BarChart, GridInput, GridMark, HLine, Legend, Line, LineStyle, MarkerShape, Plot, Points,
    Span, VLine,
};

fn color(rgb: [u8; 3]) -> Color32 {
    Color32::from_rgb(rgb[0], rgb[1], rgb[2])
}

/// Axis coordinate of a value: log10 on a log axis (None where the log is undefined).
pub(super) fn to_plot(axis: &Axis, v: f64) -> Option<f64> {
    axis_value(axis.log, v)
}

/// The figure's value of a plot coordinate.
fn from_plot(axis: &Axis, v: f64) -> f64 {
    if axis.log { 10f64.powf(v) } else { v }
}

/// A number for reading: 5 significant digits, plain where that is readable.
pub fn format_value(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if v == 0.0 {
        return "0".into();
    }
    if (1e-3..1e6).contains(&a) {
        let digits = (4 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{v:.4e}")
    }
}

/// A log axis' tick label: [`format_value`] where that reads plainly (10⁻³ … 10⁶), and
/// otherwise the short scientific form of a tick's round value, `1e-4`, `2e-5`: the long
/// form `1.0000e-4` beside the plain `0.001` above it read as a change of scale.
fn tick_number(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-3..1e6).contains(&a) {
        return format_value(v);
    }
    let mut exponent = a.log10().floor() as i32;
    let mut mantissa = format_value(v / 10f64.powi(exponent));
    // 10^k from powf can land a hair below the decade: its mantissa rounds to 10.
    if mantissa.trim_start_matches('-') == "10" {
        exponent += 1;
        mantissa = mantissa.replace("10", "1");
    }
    format!("{mantissa}e{exponent}")
}

/// Decade grid of a log axis (in log10 coordinates): lines at every decade, and at
/// 2…9 × each decade when the view spans few decades.
fn log_grid(input: GridInput) -> Vec<GridMark> {
    let (lo, hi) = input.bounds;
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return vec![];
    }
    let span = hi - lo;
    let step = (span / 8.0).ceil().max(1.0);
    let mut marks = vec![];
    let mut d = (lo / step).floor() * step;
    while d <= hi + step {
        // Only marks inside the view: egui_plot draws the label of any mark it is
        // given, even one beyond the axis, where it lands on a neighbouring panel.
        if d >= lo - 1e-9 && d <= hi + 1e-9 {
            marks.push(GridMark {
                value: d,
                step_size: step,
            });
        }
        if span <= 3.0 {
            for k in 2..10 {
                let v = d + (k as f64).log10();
                if v > lo && v < hi {
                    marks.push(GridMark {
                        value: v,
                        step_size: step / 10.0,
                    });
                }
            }
        }
        d += step;
    }
    marks
}

/// Tick label of a log axis.
fn log_tick(mark: GridMark) -> String {
    let v = mark.value;
    if (v - v.round()).abs() < 1e-9 {
        tick_number(10f64.powf(v.round()))
    } else if mark.step_size >= 0.1 - 1e-12 {
        // Sub-decade lines: label 2 and 5 only, so labels never overlap.
        let m = 10f64.powf(v - v.floor()).round();
        if m == 2.0 || m == 5.0 {
            tick_number(10f64.powf(v))
        } else {
            String::new()
        }
    } else {
        String::new()
    }
}

/// Grid marks of a categorical axis: one per category inside the view.
fn category_grid(input: GridInput, categories: usize) -> Vec<GridMark> {
    let (lo, hi) = input.bounds;
    (0..categories)
        .map(|i| i as f64)
        .filter(|&v| v >= lo && v <= hi)
        .map(|value| GridMark {
            value,
            step_size: 1.0,
        })
        .collect()
}

/// Draws every panel of `fig` on its grid in the space available.
pub fn figure_ui(ui: &mut Ui, fig: &Figure, id_salt: &str) {
    let (rows, cols) = fig.effective_layout();
    let spacing = ui.spacing().item_spacing;
    let avail = ui.available_size();
    let width = ((avail.x - spacing.x * (cols as f32 - 1.0)) / cols as f32).max(200.0);
    let height = ((avail.y - spacing.y * (rows as f32 - 1.0)) / rows as f32).max(180.0);
    for r in 0..rows {
        ui.horizontal(|ui| {
            for c in 0..cols {
                let i = r * cols + c;
                if let Some(panel) = fig.panels.get(i) {
                    // Top-down inside the row, so that a panel's title sits above its
                    // plot instead of taking the plot's width beside it.
                    ui.allocate_ui_with_layout(
                        egui::vec2(width, height),
                        egui::Layout::top_down(egui::Align::Min),
                        |ui| {
                            panel_ui(
                                ui,
                                panel,
                                &format!("{id_salt}/{}/{i}", fig.id),
                                width,
                                height,
                            );
                        },
                    );
                }
            }
        });
    }
}

/// One panel: series with a legend, reference marks, axis labels, hover read-out.
pub fn panel_ui(ui: &mut Ui, panel: &Panel, id: &str, width: f32, height: f32) {
    if !panel.title.is_empty() {
        ui.label(egui::RichText::new(&panel.title).strong());
    }
    let title_h = if panel.title.is_empty() { 0.0 } else { 20.0 };
    let (xl, yl) = (panel.x.label.clone(), panel.y.label.clone());
    let plot = panel_plot(panel, id, width, (height - title_h).max(120.0));
    let panel = panel.clone();
    let response = plot.show(ui, move |plot_ui| {
        show_series(plot_ui, &panel);
        show_markers(plot_ui, &panel);
    });
    // The plot is painted; give it a name so screen readers (and UI tests) can find it.
    let description = format!("plot of {yl} against {xl}");
    response
        .response
        .widget_info(|| WidgetInfo::labeled(Role::Image, true, &description));
}

/// The panel's legend, where it hides the fewest data points ([`legend_placement`]).
fn legend(panel: &Panel, width: f32, height: f32) -> Legend {
    let placement = legend_placement(panel, width, height);
    Legend::default()
        .position(placement.corner)
        .text_style(placement.text_style)
}

/// The plot of a panel: size, legend, axis labels and scales, fixed ranges, and the
/// hover read-out in the axes' own units.
fn panel_plot<'a>(panel: &Panel, id: &str, width: f32, height: f32) -> Plot<'a> {
    let x_axis = panel.x.clone();
    let y_axis = panel.y.clone();
    let (xl, yl) = (x_axis.label.clone(), y_axis.label.clone());
    let (hx, hy) = (x_axis.clone(), y_axis.clone());
    let mut plot = Plot::new(id)
        .width(width)
        .height(height)
        .legend(legend(panel, width, height))
        .x_axis_label(xl.clone())
        .y_axis_label(yl.clone())
        .label_formatter(move |pos| {
            let (name, p) = match pos {
                egui_plot::HoverPosition::NearDataPoint {
                    plot_name,
                    position,
                    ..
                } => (*plot_name, position),
                egui_plot::HoverPosition::Elsewhere { position } => ("", position),
            };
            let body = format!(
                "{} = {}\n{} = {}",
                hx.label,
                format_value(from_plot(&hx, p.x)),
                hy.label,
                format_value(from_plot(&hy, p.y))
            );
            Some(if name.is_empty() {
                body
            } else {
                format!("{name}\n{body}")
            })
        });
    if x_axis.log {
        plot = plot
            .x_grid_spacer(log_grid)
            .x_axis_formatter(|m, _| log_tick(m));
    }
    if !x_axis.categories.is_empty() {
        let (n, names) = (x_axis.categories.len(), x_axis.clone());
        plot = plot
            .x_grid_spacer(move |input| category_grid(input, n))
            .x_axis_formatter(move |m, _| names.category_at(m.value).unwrap_or("").to_string());
    }
    if y_axis.log {
        plot = plot
            .y_grid_spacer(log_grid)
            .y_axis_formatter(|m, _| log_tick(m));
    }
    if let Some((a, b)) = x_axis.range
        && let (Some(a), Some(b)) = (to_plot(&x_axis, a), to_plot(&x_axis, b))
    {
        plot = plot.default_x_bounds(a.min(b), a.max(b));
    }
    if let Some((a, b)) = y_axis.range
        && let (Some(a), Some(b)) = (to_plot(&y_axis, a), to_plot(&y_axis, b))
    {
        plot = plot.default_y_bounds(a.min(b), a.max(b));
    }
    plot
}

/// The series: lines broken at non-finite points, and markers.
fn show_series(plot_ui: &mut egui_plot::PlotUi<'_>, panel: &Panel) {
    for (si, series) in panel.series.iter().enumerate() {
        let c = color(palette_color(panel.series_color_index(si)));
        let pts: Vec<Option<[f64; 2]>> = series
            .points
            .iter()
            .map(|&[x, y]| Some([to_plot(&panel.x, x)?, to_plot(&panel.y, y)?]))
            .collect();
        let name = series.name.clone();
        if series.style == SeriesStyle::Bars {
            let width = series.effective_bar_width();
            let bars = pts
                .iter()
                .flatten()
                .map(|&[x, y]| Bar::new(x, y).width(width).fill(c.gamma_multiply(0.6)))
                .collect();
            plot_ui.bar_chart(BarChart::new(name, bars).color(c));
            continue;
        }
        let line = matches!(
            series.style,
            SeriesStyle::Line | SeriesStyle::Dashed | SeriesStyle::LineMarkers
        );
        if line {
            // Non-finite points break the line: one egui line per finite run, all
            // under the same legend entry.
            for run in pts.split(|p| p.is_none()) {
                let run: Vec<[f64; 2]> = run.iter().flatten().copied().collect();
                if run.is_empty() {
                    continue;
                }
                let mut l = Line::new(name.clone(), run).color(c).width(2.0);
                if series.style == SeriesStyle::Dashed {
                    l = l.style(LineStyle::dashed_loose());
                }
                plot_ui.line(l);
            }
        }
        if matches!(
            series.style,
            SeriesStyle::Markers | SeriesStyle::LineMarkers
        ) {
            let run: Vec<[f64; 2]> = pts.iter().flatten().copied().collect();
            plot_ui.points(
                Points::new(name.clone(), run)
                    .color(c)
                    .radius(3.0)
                    .shape(MarkerShape::Circle)
                    .filled(true),
            );
        }
    }
}

/// The reference lines, bands and points.
fn show_markers(plot_ui: &mut egui_plot::PlotUi<'_>, panel: &Panel) {
    for m in &panel.markers {
        let c = color(m.color().map_or(MARKER_COLOR, palette_color));
        match m {
            Marker::VLine { x, label, .. } => {
                if let Some(x) = to_plot(&panel.x, *x) {
                    plot_ui.vline(
                        VLine::new(label.clone(), x)
                            .color(c)
                            .style(LineStyle::dashed_dense())
                            .width(1.5),
                    );
                }
            }
            Marker::HLine { y, label, .. } => {
                if let Some(y) = to_plot(&panel.y, *y) {
                    plot_ui.hline(
                        HLine::new(label.clone(), y)
                            .color(c)
                            .style(LineStyle::dashed_dense())
                            .width(1.0),
                    );
                }
            }
            Marker::VBand {
                x0,
                x1,
                label,
                color: pick,
            } => {
                if let (Some(a), Some(b)) = (to_plot(&panel.x, *x0), to_plot(&panel.x, *x1)) {
                    let base = pick.map_or([150, 150, 150], palette_color);
                    plot_ui.span(
                        Span::new(label.clone(), a.min(b)..=a.max(b))
                            .fill(Color32::from_rgba_unmultiplied(
                                base[0], base[1], base[2], 50,
                            ))
                            .border_color(color(base))
                            .border_width(0.5),
                    );
                }
            }
            Marker::Point { x, y, label, .. } => {
                if let (Some(x), Some(y)) = (to_plot(&panel.x, *x), to_plot(&panel.y, *y)) {
                    plot_ui.points(
                        Points::new(label.clone(), vec![[x, y]])
                            .color(c)
                            .radius(5.0)
                            .shape(MarkerShape::Diamond)
                            .filled(true),
                    );
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_read_plainly() {
        assert_eq!(format_value(1366.04), "1366");
        assert_eq!(format_value(0.51), "0.51");
        assert_eq!(format_value(2.5e-7), "2.5000e-7");
        assert_eq!(format_value(0.0), "0");
    }

    #[test]
    fn log_axes_label_decades() {
        let marks = log_grid(GridInput {
            bounds: (-1.0, 1.0),
            base_step_size: 0.01,
        });
        assert!(marks.iter().any(|m| m.value == 0.0));
        let labels: Vec<String> = marks.iter().map(|m| log_tick(*m)).collect();
        assert!(labels.contains(&"1".to_string()));
        assert!(labels.contains(&"10".to_string()));
        assert!(labels.contains(&"0.2".to_string()) || labels.contains(&"2".to_string()));
        // No mark outside the view (its label would land beside the axis).
        let marks = log_grid(GridInput {
            bounds: (-0.1, 2.8),
            base_step_size: 0.01,
        });
        assert!(marks.iter().all(|m| m.value >= -0.1 && m.value <= 2.8));
        assert!(marks.iter().any(|m| m.value == 2.0));
    }

    #[test]
    fn small_and_large_decades_read_short() {
        let labels: Vec<String> = (-9..=8)
            .map(|k| tick_number(10f64.powf(k as f64)))
            .collect();
        assert_eq!(
            labels,
            [
                "1e-9", "1e-8", "1e-7", "1e-6", "1e-5", "1e-4", "0.001", "0.01", "0.1", "1", "10",
                "100", "1000", "10000", "100000", "1e6", "1e7", "1e8"
            ]
        );
        assert_eq!(tick_number(2e-5), "2e-5");
        assert_eq!(tick_number(10f64.powf(2f64.log10() - 5.0)), "2e-5");
        assert_eq!(tick_number(5e7), "5e7");
        assert_eq!(tick_number(-3e-6), "-3e-6");
        // Just below a decade (powf's rounding) still reads as that decade.
        assert_eq!(tick_number(0.999_999_999_999_9e-4), "1e-4");
    }
}
