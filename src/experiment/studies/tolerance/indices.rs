//! Sobol indices of every metric, and of the pass/fail indicator of all requirements,
//! on a Saltelli design; and the ranking of the parameters by influence on the yield.
//!
//! The indicator 1{every requirement met} (a failed run counts 0) is a function of the
//! parameters like any metric; its variance is Y(1 − Y), and its total index S_Ti is the
//! share of that variance that parameter i takes part in: what the yield depends on.
//! Ranking, in order of preference: the indicator's S_Ti; without indices (or when the
//! indicator does not vary over the design) the absolute Pearson correlation of each
//! parameter with the indicator over the yield sample; when no device fails (or none
//! passes), the same measures of the metric of the most failing (else the first)
//! requirement. When failures are rare, the few failing rows of the Saltelli design make
//! the indicator's indices noise (a bootstrap interval wider than
//! [`MAX_INDICATOR_INTERVAL`]); the metric of the most failing requirement ranks then.

use super::compute::{SampleRecord, Yields, records};
use super::nominal::Nominal;
use super::plan::Plan;
use crate::experiment::spec::ToleranceSpec;
use crate::experiment::spec::tolerance::{MetricKey, ToleranceIndicesSpec};
use crate::experiment::{Context, StudyError};
use crate::uq::runner::metric_column;
use crate::uq::sampling::SaltelliDesign;
use crate::uq::sobol::{Bootstrap, SobolIndices, sobol_indices};
use serde::Serialize;

/// Widest bootstrap interval of a total index of the pass/fail indicator at which the
/// indicator ranks the parameters: an interval wider than the whole range [0, 1] of an
/// index says nothing about it.
pub const MAX_INDICATOR_INTERVAL: f64 = 1.0;

/// The indices of one metric (or why they are undefined).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MetricIndices {
    /// The metric.
    pub metric: MetricKey,
    /// S_i and S_Ti with intervals, or why not (no variance, too few usable rows).
    pub indices: Result<SobolIndices, String>,
}

/// The Sobol indices of the study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IndicesResult {
    /// N, the rows of A and B.
    pub base_samples: usize,
    /// N(d + 2) runs.
    pub runs: usize,
    /// Bootstrap resamples.
    pub resamples: usize,
    /// Runs whose evaluation failed, with their inputs.
    pub failures: Vec<SampleRecord>,
    /// One per metric.
    pub metrics: Vec<MetricIndices>,
    /// Of the indicator of every requirement met.
    pub pass: Result<SobolIndices, String>,
}

/// What the parameters are ranked by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RankingMeasure {
    /// Total Sobol index S_Ti.
    TotalIndex,
    /// |Pearson correlation| over the yield sample.
    Correlation,
}

/// The parameters by influence.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Ranking {
    /// The measure.
    pub measure: RankingMeasure,
    /// Of what: None for the pass/fail indicator of every requirement, else a metric.
    pub target: Option<MetricKey>,
    /// The measure per parameter, in the parameters' order.
    pub scores: Vec<f64>,
    /// Parameter indices, most influential first.
    pub order: Vec<usize>,
}

/// Runs the Saltelli design and estimates every index.
pub fn indices(
    ctx: &Context<'_>,
    spec: &ToleranceSpec,
    settings: &ToleranceIndicesSpec,
    plan: &Plan,
    nominal: &Nominal,
) -> Result<IndicesResult, StudyError> {
    let d = plan.keys.len();
    let analysis = |e: crate::uq::UqError| ctx.analysis_error(e.to_string());
    let design = SaltelliDesign::new(
        spec.method,
        settings.base_samples,
        d,
        spec.seed.wrapping_add(1),
    )
    .map_err(analysis)?;
    let values = design
        .runs()
        .to_parameters(&plan.distributions)
        .map_err(analysis)?;
    let outcomes = plan.evaluate(ctx, nominal, &values)?;
    let bootstrap = Bootstrap {
        resamples: settings.bootstrap_resamples,
        level: spec.level,
        seed: spec.seed.wrapping_add(2),
    };
    let estimate = |column: &[Option<f64>]| {
        sobol_indices(&design, column, &bootstrap).map_err(|e| e.to_string())
    };
    let metrics = plan
        .metrics
        .iter()
        .map(|&metric| MetricIndices {
            metric,
            indices: estimate(&metric_column(&outcomes, metric.metric())),
        })
        .collect();
    let indicator: Vec<Option<f64>> = outcomes
        .iter()
        .map(|o| {
            Some(f64::from(u8::from(
                o.as_ref().is_ok_and(|m| plan.passes(m)),
            )))
        })
        .collect();
    Ok(IndicesResult {
        base_samples: settings.base_samples,
        runs: design.run_count(),
        resamples: settings.bootstrap_resamples,
        failures: records(&values, &outcomes)
            .into_iter()
            .filter(|r| r.outcome.is_err())
            .collect(),
        metrics,
        pass: estimate(&indicator),
    })
}

impl IndicesResult {
    /// The indices of `metric`, if they were estimated.
    pub fn of(&self, metric: MetricKey) -> Option<&SobolIndices> {
        self.metrics
            .iter()
            .find(|m| m.metric == metric)
            .and_then(|m| m.indices.as_ref().ok())
    }
}

/// Ranks the parameters (module docs).
pub fn ranking(
    plan: &Plan,
    samples: &[SampleRecord],
    yields: &Yields,
    indices: Option<&IndicesResult>,
) -> Ranking {
    let all = yields.all.proportion;
    let most_failing = (plan.requirements.get(yields.most_failing.unwrap_or(0))).map(|r| r.metric);
    let noisy = |s: &SobolIndices| {
        s.total
            .iter()
            .any(|e| e.upper - e.lower > MAX_INDICATOR_INTERVAL)
    };
    let indicator_is_noise = indices.is_some_and(|i| {
        i.pass.as_ref().is_ok_and(noisy) && most_failing.is_some_and(|m| i.of(m).is_some())
    });
    let target = if all.successes > 0 && all.successes < all.trials && !indicator_is_noise {
        None
    } else {
        most_failing
    };
    let from_indices = indices.and_then(|i| match target {
        None => i.pass.as_ref().ok(),
        Some(m) => i.of(m),
    });
    let (measure, scores) = match from_indices {
        Some(s) => (
            RankingMeasure::TotalIndex,
            s.total.iter().map(|e| e.value).collect(),
        ),
        None => (
            RankingMeasure::Correlation,
            correlations(plan, samples, target),
        ),
    };
    let mut order: Vec<usize> = (0..scores.len()).collect();
    order.sort_by(|&a, &b| scores[b].total_cmp(&scores[a]));
    Ranking {
        measure,
        target,
        scores,
        order,
    }
}

/// |Pearson correlation| of each parameter with the indicator (target None) or a metric.
fn correlations(plan: &Plan, samples: &[SampleRecord], target: Option<MetricKey>) -> Vec<f64> {
    let pairs: Vec<(&[f64], f64)> = samples
        .iter()
        .filter_map(|s| {
            let y = match (target, &s.outcome) {
                (None, Ok(m)) => Some(f64::from(u8::from(plan.passes(m)))),
                (None, Err(_)) => Some(0.0),
                (Some(k), Ok(m)) => k.metric().value(m),
                (Some(_), Err(_)) => None,
            };
            y.filter(|y| y.is_finite())
                .map(|y| (s.inputs.as_slice(), y))
        })
        .collect();
    let ys: Vec<f64> = pairs.iter().map(|p| p.1).collect();
    (0..plan.keys.len())
        .map(|j| {
            let xs: Vec<f64> = pairs.iter().map(|p| p.0[j]).collect();
            pearson(&xs, &ys).abs()
        })
        .collect()
}

/// Pearson's correlation of `x` and `y` (0 when either does not vary).
fn pearson(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len().min(y.len()) as f64;
    if n < 2.0 {
        return 0.0;
    }
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    if sxx > 0.0 && syy > 0.0 {
        sxy / (sxx * syy).sqrt()
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::pearson;

    #[test]
    fn pearson_is_one_for_a_line_and_zero_without_variance() {
        let x = [1.0, 2.0, 3.0, 4.0];
        assert!((pearson(&x, &[3.0, 5.0, 7.0, 9.0]) - 1.0).abs() < 1e-15);
        assert!((pearson(&x, &[9.0, 7.0, 5.0, 3.0]) + 1.0).abs() < 1e-15);
        assert_eq!(pearson(&x, &[2.0; 4]), 0.0);
    }
}
