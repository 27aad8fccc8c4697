//! The tolerance study's headline numbers: the yields with the Wilson interval of the
//! yield of every requirement together, the failed devices, the parameters' influence,
//! the spread that reaches the target yield, and each metric's nominal and spread.

use super::ToleranceResult;
use super::indices::RankingMeasure;
use super::search::TargetOutcome;
use crate::experiment::spec::tolerance::RequirementEntry;
use crate::experiment::spec::{ExperimentFile, ToleranceSpec};
use crate::experiment::studies::common::quantity::Named;
use crate::output::results::Quantity;

/// A requirement's part of a result id: its metric's file name, or `no_inflow`.
pub fn requirement_tag(r: &RequirementEntry) -> &'static str {
    if r.label.starts_with("no_inflow") {
        "no_inflow"
    } else {
        r.metric.name()
    }
}

/// The quantities.
pub fn quantities(file: &ExperimentFile, _: &ToleranceSpec, r: &ToleranceResult) -> Vec<Quantity> {
    let q = Named(&file.id);
    let all = &r.yields.all;
    let mut out = vec![
        q.q("yield", all.value(), "-"),
        q.q("yield_lower", all.wilson.lower, "-"),
        q.q("yield_upper", all.wilson.upper, "-"),
    ];
    for (req, y) in r.requirements.iter().zip(&r.yields.per_requirement) {
        out.push(q.q(&format!("yield_{}", requirement_tag(req)), y.value(), "-"));
    }
    out.push(q.q("failed_samples", r.yields.failed_samples as f64, "-"));
    let measure = match r.ranking.measure {
        RankingMeasure::TotalIndex => "total_index",
        RankingMeasure::Correlation => "abs_correlation",
    };
    for &j in &r.ranking.order {
        let key = r.parameters[j].key;
        out.push(q.q(&format!("{measure}_{key}"), r.ranking.scores[j], "-"));
    }
    if let Some(t) = &r.target {
        let p = &r.parameters[t.parameter];
        match &t.outcome {
            TargetOutcome::Reached { scale, .. } => {
                out.push(q.q("target_spread_scale", *scale, "-"));
                out.push(q.q(
                    &format!("target_spread_{}", p.key),
                    scale * p.scale / p.to_si,
                    p.unit,
                ));
            }
            TargetOutcome::Unreachable => {
                if let Some(e) = t.evaluations.first() {
                    out.push(q.q("target_yield_parameter_fixed", e.estimate.value(), "-"));
                }
            }
            TargetOutcome::AlreadyMet | TargetOutcome::Stopped(_) => {}
        }
    }
    for &k in &r.metrics {
        let unit = if k.unit().is_empty() { "-" } else { k.unit() };
        let name = k.name();
        if let Some(v) = r.nominal_value(k) {
            out.push(q.q(&format!("nominal_{name}"), v, unit));
        }
        if let Some(s) = r.metric_stats(k) {
            out.push(q.q(&format!("{name}_mean"), s.mean, unit));
            out.push(q.q(&format!("{name}_sd"), s.sd, unit));
            out.push(q.q(&format!("{name}_p2_5"), s.central_95.0, unit));
            out.push(q.q(&format!("{name}_p97_5"), s.central_95.1, unit));
        }
    }
    out
}
