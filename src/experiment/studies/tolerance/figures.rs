//! The tolerance study's figures, in the file's units:
//!
//! * `<id>` — a histogram of every metric over the yield sample, the requirements'
//!   bounds and the nominal marked;
//! * `<id>.yield` — the yield of each requirement and of all together with their Wilson
//!   intervals, and (with a target) the yield against the dominant parameter's spread;
//! * `<id>.scatter` — the yield sample over the two most influential parameters,
//!   coloured by pass and fail;
//! * `<id>.indices` — first-order and total Sobol indices with their intervals, one
//!   panel for the pass/fail indicator and one per metric (with `[tolerance.indices]`).

use super::ToleranceResult;
use super::labels::{
    metric_label, metric_symbol, parameter_label, parameter_symbol, requirement_symbol,
};
use crate::experiment::spec::tolerance::MetricKey;
use crate::experiment::spec::{ExperimentFile, ToleranceSpec};
use crate::experiment::studies::common::sig;
use crate::figure::{Axis, Figure, Marker, Panel, Series};
use crate::uq::requirement::Bound;
use crate::uq::sobol::{IndexEstimate, SobolIndices};

/// Palette entries: pass, fail, model failure, nominal.
const PASS: usize = 2;
const FAIL: usize = 1;
const MODEL_FAILED: usize = 6;

/// The figures (module docs).
pub fn figures(file: &ExperimentFile, _: &ToleranceSpec, r: &ToleranceResult) -> Vec<Figure> {
    let mut figures = vec![histograms(file, r), yields(file, r), scatter(file, r)];
    if let Some(f) = indices(file, r) {
        figures.push(f);
    }
    figures
}

/// Columns of a grid of `n` panels.
fn columns(n: usize) -> usize {
    match n {
        0..=1 => 1,
        2 | 4 => 2,
        _ => 3,
    }
}

/// Bars of a histogram of `values`: about √n bins (8 to 40) over their range.
pub fn histogram(values: &[f64]) -> Option<(Vec<[f64; 2]>, f64)> {
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !(lo.is_finite() && hi.is_finite()) {
        return None;
    }
    if hi - lo <= 1e-12 * lo.abs().max(1e-300) {
        let width = (0.01 * lo.abs()).max(1e-12);
        return Some((vec![[lo, values.len() as f64]], width));
    }
    let bins = ((values.len() as f64).sqrt().ceil() as usize).clamp(8, 40);
    let width = (hi - lo) / bins as f64;
    let mut counts = vec![0usize; bins];
    for v in values {
        counts[(((v - lo) / width) as usize).min(bins - 1)] += 1;
    }
    let bars = (counts.iter().enumerate())
        .map(|(i, &c)| [lo + (i as f64 + 0.5) * width, c as f64])
        .collect();
    Some((bars, width))
}

/// The bounds of every requirement on `metric`, in the file's unit.
fn bound_markers(r: &ToleranceResult, metric: MetricKey) -> Vec<Marker> {
    let mut marks = vec![];
    for req in r.requirements.iter().filter(|q| q.metric == metric) {
        let s = metric.to_si();
        let ends = match req.bound {
            Bound::AtLeast(a) => vec![a],
            Bound::AtMost(b) => vec![b],
            Bound::Within(a, b) => vec![a, b],
        };
        for (i, x) in ends.into_iter().enumerate() {
            let label = if i == 0 {
                req.label.clone()
            } else {
                String::new()
            };
            marks.push(Marker::vline(x / s, label).with_color(FAIL));
        }
    }
    marks
}

fn histograms(file: &ExperimentFile, r: &ToleranceResult) -> Figure {
    let n = r.samples.len();
    let panels: Vec<Panel> = r
        .metrics
        .iter()
        .map(|&k| {
            let values = r.metric_values(k);
            let mut panel = Panel::new(
                format!("{} of {} devices", metric_symbol(k), values.len()),
                Axis::linear(metric_label(k)),
                Axis::linear("devices"),
            );
            if let Some((bars, width)) = histogram(&values) {
                panel = panel.with_series(Series::bars("", bars, width).with_color(0));
            }
            if let Some(v) = k.metric().value(&r.nominal_metrics) {
                let x = v / k.to_si();
                panel = panel.with_marker(Marker::vline(x, format!("nominal {}", sig(x, 4))));
            }
            bound_markers(r, k)
                .into_iter()
                .fold(panel, Panel::with_marker)
        })
        .collect();
    let cols = columns(panels.len());
    Figure::grid(
        file.id.clone(),
        format!("{}: metrics of {n} devices", file.title),
        (panels.len().div_ceil(cols), cols),
        panels,
    )
}

/// Interval whiskers at `xs`, one segment each, broken by NaN.
fn whiskers(name: &str, xs: &[f64], intervals: &[(f64, f64)], color: usize) -> Series {
    let points = xs
        .iter()
        .zip(intervals)
        .flat_map(|(&x, &(a, b))| [[x, a], [x, b], [f64::NAN, f64::NAN]]);
    Series::line(name, points).with_color(color)
}

fn yields(file: &ExperimentFile, r: &ToleranceResult) -> Figure {
    let y = &r.yields;
    let mut names: Vec<String> = r
        .requirements
        .iter()
        .map(|q| requirement_symbol(q).to_string())
        .collect();
    names.push("all".into());
    let estimates: Vec<_> = y.per_requirement.iter().chain([&y.all]).collect();
    let xs: Vec<f64> = (0..estimates.len()).map(|i| i as f64).collect();
    let bars: Vec<[f64; 2]> = xs
        .iter()
        .zip(&estimates)
        .map(|(&x, e)| [x, e.value()])
        .collect();
    let intervals: Vec<(f64, f64)> = estimates
        .iter()
        .map(|e| (e.wilson.lower, e.wilson.upper))
        .collect();
    let level = sig(100.0 * r.level, 3);
    let bar_panel = Panel::new(
        format!("yield of {} devices", r.samples.len()),
        Axis::categorical("requirement", names),
        // Room above the bars for the legend.
        Axis::linear("yield").with_range(0.0, 1.3),
    )
    .with_series(Series::bars("yield", bars, 0.6).with_color(PASS))
    .with_series(whiskers(
        &format!("Wilson {level} % interval"),
        &xs,
        &intervals,
        MODEL_FAILED,
    ));
    let mut panels = vec![bar_panel];
    if let Some(t) = &r.target {
        let p = &r.parameters[t.parameter];
        let points: Vec<[f64; 2]> = t
            .evaluations
            .iter()
            .map(|e| [e.scale, e.estimate.value()])
            .collect();
        let ranges: Vec<(f64, f64)> = t
            .evaluations
            .iter()
            .map(|e| (e.estimate.wilson.lower, e.estimate.wilson.upper))
            .collect();
        let scales: Vec<f64> = t.evaluations.iter().map(|e| e.scale).collect();
        let panel = Panel::new(
            format!("tightening {}", p.key),
            Axis::linear(format!("spread of {} / its file value", p.key)),
            Axis::linear("yield of every requirement"),
        )
        .with_series(Series::line_markers("yield (same unit sample)", points).with_color(0))
        .with_series(whiskers(
            &format!("Wilson {level} % interval"),
            &scales,
            &ranges,
            MODEL_FAILED,
        ))
        .with_marker(
            Marker::hline(t.target, format!("target {}", sig(t.target, 3))).with_color(FAIL),
        );
        let panel = match t.outcome {
            super::search::TargetOutcome::Reached { scale, .. } => panel.with_marker(
                Marker::vline(scale, format!("reached at {}", sig(scale, 3))),
            ),
            _ => panel,
        };
        panels.push(panel);
    }
    let n = panels.len();
    Figure::grid(
        format!("{}.yield", file.id),
        format!("{}: yield", file.title),
        (1, n),
        panels,
    )
}

fn scatter(file: &ExperimentFile, r: &ToleranceResult) -> Figure {
    let order = &r.ranking.order;
    let (i, j) = (order.first().copied().unwrap_or(0), order.get(1).copied());
    let pi = &r.parameters[i];
    let x_of = |s: &[f64]| s[i] / pi.to_si;
    // One parameter: the metric of the most failing requirement on the y axis.
    let y_metric = r
        .yields
        .most_failing
        .or(if r.requirements.is_empty() {
            None
        } else {
            Some(0)
        })
        .map(|q| r.requirements[q].metric)
        .unwrap_or(r.metrics[0]);
    let (y_label, y_nominal) = match j {
        Some(j) => {
            let pj = &r.parameters[j];
            (
                parameter_label(key_parameter(r, j), pj.unit),
                pj.nominal / pj.to_si,
            )
        }
        None => (
            metric_label(y_metric),
            y_metric
                .metric()
                .value(&r.nominal_metrics)
                .unwrap_or(f64::NAN)
                / y_metric.to_si(),
        ),
    };
    let mut groups: [Vec<[f64; 2]>; 3] = Default::default();
    for s in &r.samples {
        let y = match (j, &s.outcome) {
            (Some(j), _) => Some(s.inputs[j] / r.parameters[j].to_si),
            (None, Ok(m)) => y_metric.metric().value(m).map(|v| v / y_metric.to_si()),
            (None, Err(_)) => Some(f64::NAN),
        };
        let group = match &s.outcome {
            Ok(m) if r.passes(m) => 0,
            Ok(_) => 1,
            Err(_) => 2,
        };
        groups[group].push([x_of(&s.inputs), y.unwrap_or(f64::NAN)]);
    }
    let [pass, fail, failed] = groups;
    let by = match r.ranking.measure {
        super::indices::RankingMeasure::TotalIndex => "total Sobol index",
        super::indices::RankingMeasure::Correlation => "|correlation|",
    };
    let mut panel = Panel::new(
        format!("pass and fail over the two most influential tolerances (by {by})"),
        Axis::linear(parameter_label(key_parameter(r, i), pi.unit)),
        Axis::linear(y_label),
    )
    .with_series(
        Series::markers(format!("meets every requirement ({})", pass.len()), pass).with_color(PASS),
    )
    .with_series(
        Series::markers(format!("fails one or more ({})", fail.len()), fail).with_color(FAIL),
    );
    if !failed.is_empty() {
        panel = panel.with_series(
            Series::markers(format!("model failed ({})", failed.len()), failed)
                .with_color(MODEL_FAILED),
        );
    }
    let panel = panel.with_marker(Marker::point(pi.nominal / pi.to_si, y_nominal, "nominal"));
    Figure::single(
        format!("{}.scatter", file.id),
        format!("{}: pass and fail", file.title),
        panel,
    )
}

fn key_parameter(r: &ToleranceResult, j: usize) -> crate::uq::parameters::DeviceParameter {
    r.parameters[j].parameter
}

/// First-order and total indices of one output as grouped bars with whiskers.
fn index_panel(title: String, names: &[String], s: &SobolIndices, level: &str) -> Panel {
    let d = names.len();
    let pos = |offset: f64| -> Vec<f64> { (0..d).map(|i| i as f64 + offset).collect() };
    let (x1, xt) = (pos(-0.18), pos(0.18));
    let bars = |xs: &[f64], e: &[IndexEstimate]| -> Vec<[f64; 2]> {
        xs.iter().zip(e).map(|(&x, e)| [x, e.value]).collect()
    };
    let ci =
        |e: &[IndexEstimate]| -> Vec<(f64, f64)> { e.iter().map(|e| (e.lower, e.upper)).collect() };
    let low = s
        .first_order
        .iter()
        .chain(&s.total)
        .map(|e| e.lower)
        .fold(0.0, f64::min);
    let high = s
        .first_order
        .iter()
        .chain(&s.total)
        .map(|e| e.upper)
        .fold(1.0, f64::max);
    Panel::new(
        title,
        Axis::categorical("parameter", names.to_vec()),
        Axis::linear("Sobol index").with_range(low.min(0.0) - 0.02, high.max(1.0) + 0.05),
    )
    .with_series(Series::bars("first order S_i", bars(&x1, &s.first_order), 0.34).with_color(0))
    .with_series(Series::bars("total S_Ti", bars(&xt, &s.total), 0.34).with_color(FAIL))
    .with_series(whiskers(
        &format!("bootstrap {level} % intervals"),
        &x1,
        &ci(&s.first_order),
        MODEL_FAILED,
    ))
    .with_series(whiskers("", &xt, &ci(&s.total), MODEL_FAILED))
}

fn indices(file: &ExperimentFile, r: &ToleranceResult) -> Option<Figure> {
    let ix = r.indices.as_ref()?;
    let names: Vec<String> = (0..r.parameters.len())
        .map(|j| parameter_symbol(key_parameter(r, j)).to_string())
        .collect();
    let level = sig(100.0 * r.level, 3);
    let mut panels = vec![];
    if let Ok(s) = &ix.pass {
        panels.push(index_panel(
            "pass/fail of every requirement".into(),
            &names,
            s,
            &level,
        ));
    }
    for m in &ix.metrics {
        if let Ok(s) = &m.indices {
            panels.push(index_panel(metric_label(m.metric), &names, s, &level));
        }
    }
    if panels.is_empty() {
        return None;
    }
    let cols = columns(panels.len());
    Some(Figure::grid(
        format!("{}.indices", file.id),
        format!("{}: Sobol indices ({} runs)", file.title, ix.runs),
        (panels.len().div_ceil(cols), cols),
        panels,
    ))
}

#[cfg(test)]
mod tests {
    use super::histogram;

    #[test]
    fn a_histogram_counts_every_value_once() {
        let values: Vec<f64> = (0..100).map(|i| f64::from(i) * 0.1).collect();
        let (bars, width) = histogram(&values).expect("bars");
        assert_eq!(bars.len(), 10);
        assert!((width - 0.99).abs() < 1e-12);
        assert_eq!(bars.iter().map(|b| b[1]).sum::<f64>(), 100.0);
        let (one, _) = histogram(&[2.0, 2.0]).expect("a bar");
        assert_eq!(one, [[2.0, 2.0]]);
        assert!(histogram(&[]).is_none());
    }
}
