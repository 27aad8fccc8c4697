//! The tolerance study's report: the yield with its interval and what dominates it, the
//! tolerances, every requirement's yield, the metrics' spread, the Sobol indices, the
//! spread that reaches the target yield, and every device the model could not run.

use super::ToleranceResult;
use super::compute::SampleRecord;
use super::indices::RankingMeasure;
use super::labels::{metric_label, parameter_symbol};
use super::nominal::NominalSource;
use super::search::TargetOutcome;
use crate::experiment::spec::{ExperimentFile, ToleranceSpec};
use crate::experiment::studies::common::sig;
use crate::experiment::studies::common::table::Table;
use crate::uq::distribution::Shape;
use crate::uq::requirement::Bound;
use crate::uq::sampling::SamplingMethod;
use crate::uq::sobol::{IndexEstimate, SobolIndices};
use std::fmt::Write;

/// Failed devices listed in full (all of them are in the result).
const LISTED_FAILURES: usize = 20;

/// The Markdown section.
pub fn report(f: &ExperimentFile, spec: &ToleranceSpec, r: &ToleranceResult) -> String {
    let mut md = headline(r);
    md.push_str(&parameters(r));
    md.push_str(&yields(r));
    md.push_str(&metrics(r));
    md.push_str(&indices(r));
    md.push_str(&target(r));
    md.push_str(&failures(r));
    md.push_str(&numerics(f, spec, r));
    md
}

/// A share as a percentage with `digits` significant digits.
fn pct(x: f64, digits: usize) -> String {
    format!("{} %", sig(100.0 * x, digits))
}

/// The parameter's value in its key's unit.
fn in_unit(r: &ToleranceResult, j: usize, si: f64) -> String {
    let p = &r.parameters[j];
    format!("{} {}", sig(si / p.to_si, 4), p.unit)
        .trim_end()
        .to_string()
}

fn headline(r: &ToleranceResult) -> String {
    let y = &r.yields.all;
    let method = match r.method {
        SamplingMethod::MonteCarlo => "plain Monte Carlo (PCG64)",
        SamplingMethod::Sobol => "an Owen-scrambled Sobol design",
    };
    let source = match &r.nominal.source {
        NominalSource::DeviceTable => "the file's `[device]`".to_string(),
        NominalSource::Design(path) => format!("the optimum of the design experiment `{path}`"),
    };
    let mut md = format!(
        "{} devices drawn by {method} (seed {}) about {source}. **Yield of every requirement together: {} of {} = {}**, \
         Wilson score {} interval [{}, {}] (Wilson 1927: closed form, coverage close to its level even near 0 and 1, where \
         p̂ ± z√(p̂(1 − p̂)/n) collapses). ",
        r.samples.len(),
        r.seed,
        y.proportion.successes,
        y.proportion.trials,
        sig(y.value(), 3),
        pct(r.level, 3),
        sig(y.wilson.lower, 3),
        sig(y.wilson.upper, 3)
    );
    match r.yields.most_failing {
        Some(i) => {
            let e = &r.yields.per_requirement[i];
            let _ = write!(
                md,
                "The requirement failing most is `{}` (yield {}).",
                r.requirements[i].label,
                sig(e.value(), 3)
            );
        }
        None => md.push_str("No requirement fails on any device."),
    }
    let target = match r.ranking.target {
        None => "the pass/fail of every requirement".to_string(),
        Some(k) => format!(
            "{}, the metric of the most failing requirement (the pass/fail indicator varies too little to rank by)",
            metric_label(k)
        ),
    };
    let measure = match r.ranking.measure {
        RankingMeasure::TotalIndex => "total Sobol index S_Ti",
        RankingMeasure::Correlation => {
            "|Pearson correlation| over the yield sample (no indices asked for)"
        }
    };
    let ranked: Vec<String> = (r.ranking.order.iter().take(3))
        .map(|&j| {
            format!(
                "`{}` ({})",
                r.parameters[j].key,
                sig(r.ranking.scores[j], 2)
            )
        })
        .collect();
    let _ = writeln!(
        md,
        " **Dominant tolerances** by {measure} of {target}: {}.\n",
        ranked.join(", ")
    );
    md
}

fn parameters(r: &ToleranceResult) -> String {
    let mut t = Table::new([
        "parameter",
        "nominal",
        "distribution",
        "spread",
        "truncated to",
        "probability kept",
    ]);
    for (j, p) in r.parameters.iter().enumerate() {
        let (shape, what) = match p.shape {
            Shape::Normal => ("normal", "σ"),
            Shape::Uniform => ("uniform", "half-width"),
        };
        let rel = p.scale / p.nominal.abs();
        t.row([
            // `|d31|` would end the Markdown cell.
            format!(
                "`{}` ({})",
                p.key,
                parameter_symbol(p.parameter).replace('|', "\\|")
            ),
            in_unit(r, j, p.nominal),
            shape.to_string(),
            format!("{what} {} ({})", in_unit(r, j, p.scale), pct(rel, 3)),
            format!(
                "[{}, {}]",
                in_unit(r, j, p.bounds.0),
                in_unit(r, j, p.bounds.1)
            ),
            sig(p.retained_mass, 4),
        ]);
    }
    format!(
        "**Tolerances** (each distribution centred on the nominal, truncated to its physical range and the file's truncation):\n\n{t}\n"
    )
}

fn yields(r: &ToleranceResult) -> String {
    let level = pct(r.level, 3);
    let mut t = Table::new([
        "requirement".to_string(),
        "devices meeting it".to_string(),
        "yield".to_string(),
        format!("Wilson {level} interval"),
    ]);
    let rows = r
        .requirements
        .iter()
        .map(|q| q.label.clone())
        .chain(["every requirement".to_string()]);
    for (label, e) in rows.zip(r.yields.per_requirement.iter().chain([&r.yields.all])) {
        t.row([
            format!("`{label}`"),
            format!("{} of {}", e.proportion.successes, e.proportion.trials),
            sig(e.value(), 4),
            format!("[{}, {}]", sig(e.wilson.lower, 4), sig(e.wilson.upper, 4)),
        ]);
    }
    format!(
        "**Yields.** A device meets a requirement when its metric was measured and lies within the bound; a device the model \
         could not run ({} of them) meets none.\n\n{t}\n",
        r.yields.failed_samples
    )
}

fn metrics(r: &ToleranceResult) -> String {
    let mut t = Table::new([
        "metric",
        "nominal",
        "mean",
        "standard deviation",
        "central 95 % of devices",
        "relative to nominal",
    ]);
    for &k in &r.metrics {
        let (Some(s), nominal) = (r.metric_stats(k), r.nominal_value(k)) else {
            t.row([
                metric_label(k),
                "—".into(),
                "no value".into(),
                "—".into(),
                "—".into(),
                "—".into(),
            ]);
            continue;
        };
        let relative = nominal.map_or("—".to_string(), |n| {
            let d = |v: f64| format!("{:+.1} %", 100.0 * (v - n) / n.abs());
            format!("{} … {}", d(s.central_95.0), d(s.central_95.1))
        });
        t.row([
            format!("{} ({} devices)", metric_label(k), s.count),
            nominal.map_or("—".into(), |v| sig(v, 5)),
            sig(s.mean, 5),
            sig(s.sd, 3),
            format!("[{}, {}]", sig(s.central_95.0, 5), sig(s.central_95.1, 5)),
            relative,
        ]);
    }
    format!(
        "**Metrics over the yield sample** (file units; quantiles interpolate between order statistics):\n\n{t}\n"
    )
}

fn index_cell(e: &IndexEstimate) -> String {
    format!(
        "{} [{}, {}]",
        sig(e.value, 2),
        sig(e.lower, 2),
        sig(e.upper, 2)
    )
}

fn index_table(r: &ToleranceResult, s: &SobolIndices) -> String {
    let mut t = Table::new(["parameter", "first order S_i", "total S_Ti"]);
    for (j, p) in r.parameters.iter().enumerate() {
        t.row([
            format!("`{}`", p.key),
            index_cell(&s.first_order[j]),
            index_cell(&s.total[j]),
        ]);
    }
    t.to_string()
}

fn indices(r: &ToleranceResult) -> String {
    let Some(ix) = &r.indices else {
        return String::new();
    };
    let mut md = format!(
        "**Sobol indices** on a Saltelli design of N = {} base rows, {} runs (first order: Saltelli et al. 2010; total: \
         Jansen 1999; {} percentile-bootstrap intervals of {} resamples). {} runs failed; a base row with a failed run is \
         left out of that output's estimates.\n\n",
        ix.base_samples,
        ix.runs,
        pct(r.level, 3),
        ix.resamples,
        ix.failures.len()
    );
    let outputs = std::iter::once(("pass/fail of every requirement".to_string(), &ix.pass)).chain(
        ix.metrics
            .iter()
            .map(|m| (metric_label(m.metric), &m.indices)),
    );
    for (name, s) in outputs {
        match s {
            Ok(s) => {
                let _ = writeln!(
                    md,
                    "*{name}* (variance {}, {} rows used):\n\n{}",
                    sig(s.variance, 3),
                    s.rows_used,
                    index_table(r, s)
                );
            }
            Err(e) => {
                let _ = writeln!(md, "*{name}*: no indices — {e}.\n");
            }
        }
    }
    md
}

fn target(r: &ToleranceResult) -> String {
    let Some(t) = &r.target else {
        return String::new();
    };
    let p = &r.parameters[t.parameter];
    let mut md = format!(
        "**Reaching a yield of {}.** The dominant parameter `{}`'s spread is scaled by s ∈ [0, 1] and the yield re-estimated \
         on the same unit sample (same seed: common random numbers); s = 0 holds it at its nominal; bisection on s. ",
        sig(t.target, 3),
        p.key
    );
    let outcome = match &t.outcome {
        TargetOutcome::AlreadyMet => "The yield sample already meets the target.".to_string(),
        TargetOutcome::Reached { scale, missed_at } => format!(
            "**A spread of {} ({} of the file's, {} of the nominal) reaches it**; {} of the file's misses it.",
            in_unit(r, t.parameter, scale * p.scale),
            sig(*scale, 3),
            pct(scale * p.scale / p.nominal.abs(), 3),
            sig(*missed_at, 3)
        ),
        TargetOutcome::Unreachable => format!(
            "**No tolerance of `{}` alone reaches it**: held at its nominal the yield is still {}; the other tolerances (or the nominal's margins) must change.{}",
            p.key,
            t.evaluations
                .first()
                .map_or("—".into(), |e| sig(e.estimate.value(), 3)),
            margin_needed(r, t.target)
        ),
        TargetOutcome::Stopped(e) => format!("The search stopped: {e}."),
    };
    md.push_str(&outcome);
    let mut table = Table::new(["scale s", "spread", "yield", "Wilson interval"]);
    for e in &t.evaluations {
        table.row([
            sig(e.scale, 3),
            in_unit(r, t.parameter, e.scale * p.scale),
            sig(e.estimate.value(), 4),
            format!(
                "[{}, {}]",
                sig(e.estimate.wilson.lower, 3),
                sig(e.estimate.wilson.upper, 3)
            ),
        ]);
    }
    format!("{md}\n\n{table}\n")
}

/// The margin the nominal would need on the most failing requirement for `target` of
/// the devices to meet it alone, at the file's tolerances: the distance from its bound to
/// the metric's (1 − target) quantile (or target quantile for an upper bound).
fn margin_needed(r: &ToleranceResult, target: f64) -> String {
    let Some(i) = r.yields.most_failing else {
        return String::new();
    };
    let q = &r.requirements[i];
    let (bound, p, shift_sign) = match q.bound {
        Bound::AtLeast(a) => (a, 1.0 - target, 1.0),
        Bound::AtMost(b) => (b, target, -1.0),
        Bound::Within(..) => return String::new(),
    };
    let (Some(quantile), Some(nominal)) =
        (r.metric_quantile(q.metric, p), r.nominal_value(q.metric))
    else {
        return String::new();
    };
    let bound = bound / q.metric.to_si();
    let shift = shift_sign * (bound - quantile);
    if shift <= 0.0 {
        return String::new();
    }
    let unit = match q.metric.unit() {
        "" => String::new(),
        u => format!(" {u}"),
    };
    format!(
        " At the file's tolerances, {} of the devices meet `{}` alone when the nominal's {} moves from {} by {}{unit} ({} of it) away from the bound: its {} quantile over the yield sample is {}.",
        pct(target, 3),
        q.label,
        metric_label(q.metric),
        sig(nominal, 4),
        sig(shift, 3),
        pct(shift / nominal.abs(), 2),
        pct(p, 2),
        sig(quantile, 4)
    )
}

fn failure_rows(r: &ToleranceResult, records: &[&SampleRecord], t: &mut Table) {
    for s in records.iter().take(LISTED_FAILURES) {
        let inputs: Vec<String> = (s.inputs.iter().enumerate())
            .map(|(j, &v)| in_unit(r, j, v))
            .collect();
        let error = s.outcome.as_ref().err().cloned().unwrap_or_default();
        t.row([
            s.index.to_string(),
            inputs.join(", "),
            error.replace('|', "\\|"),
        ]);
    }
}

fn failures(r: &ToleranceResult) -> String {
    let sample: Vec<&SampleRecord> = r.failures().collect();
    let saltelli: Vec<&SampleRecord> = r
        .indices
        .as_ref()
        .map_or(vec![], |i| i.failures.iter().collect());
    if sample.is_empty() && saltelli.is_empty() {
        return "**Failed devices:** none; the model ran every device of the yield sample and of the Saltelli design.\n\n".into();
    }
    let keys: Vec<&str> = r.parameters.iter().map(|p| p.key).collect();
    let mut md = String::new();
    for (what, records) in [("yield sample", &sample), ("Saltelli design", &saltelli)] {
        if records.is_empty() {
            continue;
        }
        let mut t = Table::new(["row", &format!("parameters ({})", keys.join(", ")), "why"]);
        failure_rows(r, records, &mut t);
        let more = records.len().saturating_sub(LISTED_FAILURES);
        let _ = writeln!(
            md,
            "**Failed devices of the {what}: {}** (each counted as failing every requirement){}:\n\n{t}",
            records.len(),
            if more > 0 {
                format!("; the first {LISTED_FAILURES} of them")
            } else {
                String::new()
            }
        );
    }
    md
}

fn numerics(f: &ExperimentFile, spec: &ToleranceSpec, r: &ToleranceResult) -> String {
    let run = &r.nominal.run;
    let steps = (run.duration / run.dt).round();
    let what = if spec.simulates() {
        format!(
            "one coupled run per device: a step of {} V held for {} µs, Δt = {} ns ({} steps), {} plate and {} orifice nodes",
            sig(run.amplitude, 4),
            sig(run.duration * 1e6, 4),
            sig(run.dt * 1e9, 4),
            steps,
            run.diaphragm_nodes,
            run.orifice_nodes
        )
    } else {
        format!(
            "modal analysis and theory only (no metric needs the puff), {} plate nodes",
            run.diaphragm_nodes
        )
    };
    format!(
        "**Numerics:** {what}. The drive is the nominal's voltage for every device (the electronics do not follow a \
         device's PZT thickness). Devices evaluated: {} at most (`{}`).\n",
        spec.sample_count(r.parameters.len()),
        f.id
    )
}

/// Warnings: a Sobol design off a power of two, failed devices, undefined indices.
pub fn warnings(_: &ExperimentFile, spec: &ToleranceSpec, r: &ToleranceResult) -> Vec<String> {
    let mut w = vec![];
    if spec.method == SamplingMethod::Sobol && !spec.samples.is_power_of_two() {
        w.push(format!(
            "tolerance.samples = {} is not a power of 2: a Sobol design is balanced only at powers of 2",
            spec.samples
        ));
    }
    if r.yields.failed_samples > 0 {
        w.push(format!(
            "{} of {} devices could not be run by the model; each counts as failing (listed in the report)",
            r.yields.failed_samples,
            r.samples.len()
        ));
    }
    if let Some(ix) = &r.indices {
        for m in &ix.metrics {
            if let Err(e) = &m.indices {
                w.push(format!("no Sobol indices of {}: {e}", m.metric.name()));
            }
        }
    }
    w
}
