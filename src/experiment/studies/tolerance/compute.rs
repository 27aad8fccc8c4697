//! The tolerance computation: the yield sample (every device's inputs and metrics or
//! failure), the yield of each requirement and of all together with Wilson intervals,
//! the Sobol indices, the ranking of the parameters, and the target-yield search.
//!
//! Seeds: the yield sample uses the file's `seed`, the Saltelli design `seed + 1`, the
//! bootstrap `seed + 2`; the target search reuses the yield sample's unit points (common
//! random numbers), so its yields differ only by the tightened parameter.

use super::indices::{IndicesResult, Ranking, indices, ranking};
use super::nominal::{Nominal, nominal};
use super::plan::Plan;
use super::search::{TargetSearch, search};
use crate::analysis::device_metrics::DeviceMetrics;
use crate::error::ModelError;
use crate::experiment::spec::ToleranceSpec;
use crate::experiment::spec::tolerance::{MetricKey, RequirementEntry};
use crate::experiment::{Context, StudyError};
use crate::uq::distribution::Shape;
use crate::uq::parameters::DeviceParameter;
use crate::uq::proportion::{Interval, Proportion};
use crate::uq::requirement::yield_report;
use crate::uq::runner::Outcomes;
use crate::uq::sampling::{SampleMatrix, SamplingMethod, unit_samples};
use serde::Serialize;

/// Every number the tolerance study found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ToleranceResult {
    /// The nominal device and the step run.
    pub nominal: Nominal,
    /// The nominal's metrics.
    pub nominal_metrics: DeviceMetrics,
    /// The toleranced parameters.
    pub parameters: Vec<ParameterSummary>,
    /// Metrics measured.
    pub metrics: Vec<MetricKey>,
    /// The requirements.
    pub requirements: Vec<RequirementEntry>,
    /// Sample design.
    pub method: SamplingMethod,
    /// Seed of the yield sample.
    pub seed: u64,
    /// Confidence level of every interval.
    pub level: f64,
    /// Every device of the yield sample, in order.
    pub samples: Vec<SampleRecord>,
    /// The yields.
    pub yields: Yields,
    /// Sobol indices, if asked for.
    pub indices: Option<IndicesResult>,
    /// The parameters by influence.
    pub ranking: Ranking,
    /// The target-yield search, if asked for.
    pub target: Option<TargetSearch>,
}

/// A toleranced parameter's distribution.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParameterSummary {
    /// The engine's parameter.
    pub parameter: DeviceParameter,
    /// The file's key.
    pub key: &'static str,
    /// Unit of the key.
    pub unit: &'static str,
    /// SI value of one unit.
    pub to_si: f64,
    /// Nominal value, SI.
    pub nominal: f64,
    /// Normal or uniform.
    pub shape: Shape,
    /// σ or half-width, SI.
    pub scale: f64,
    /// Effective truncation, SI.
    pub bounds: (f64, f64),
    /// Probability of the untruncated distribution kept.
    pub retained_mass: f64,
}

/// One device of a sample: its parameter values (SI, in the parameters' order) and its
/// metrics, or why it failed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SampleRecord {
    /// Row of its design.
    pub index: usize,
    /// Parameter values, SI.
    pub inputs: Vec<f64>,
    /// Metrics, or the model's error.
    pub outcome: Result<DeviceMetrics, String>,
}

/// A yield and its interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct YieldEstimate {
    /// Devices passing and devices in all.
    pub proportion: Proportion,
    /// Wilson score interval at the study's level.
    pub wilson: Interval,
}

impl YieldEstimate {
    /// The yield and its Wilson interval at `level`.
    pub fn new(proportion: Proportion, level: f64) -> Result<YieldEstimate, String> {
        let wilson = proportion.wilson(level).map_err(|e| e.to_string())?;
        Ok(YieldEstimate { proportion, wilson })
    }

    /// The point estimate.
    pub fn value(&self) -> f64 {
        self.proportion.fraction()
    }
}

/// The yields of the yield sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Yields {
    /// One per requirement, in the file's order.
    pub per_requirement: Vec<YieldEstimate>,
    /// Every requirement together.
    pub all: YieldEstimate,
    /// Devices whose evaluation failed (they pass nothing).
    pub failed_samples: u64,
    /// The requirement failing most often, if any fails.
    pub most_failing: Option<usize>,
}

/// Runs the tolerance study.
pub fn compute(ctx: &Context<'_>, spec: &ToleranceSpec) -> Result<ToleranceResult, StudyError> {
    let nominal = nominal(ctx, spec)?;
    let plan = Plan::new(ctx, spec, &nominal)?;
    let d = plan.keys.len();
    ctx.progress.set_total(spec.sample_count(d) as u64 + 1);
    let nominal_metrics = nominal_metrics(ctx, &plan, &nominal)?;
    ctx.progress.advance(1);
    let unit = unit_samples(spec.method, spec.samples, d, spec.seed)
        .map_err(|e| ctx.analysis_error(e.to_string()))?;
    let values = unit
        .to_parameters(&plan.distributions)
        .map_err(|e| ctx.analysis_error(e.to_string()))?;
    let outcomes = plan.evaluate(ctx, &nominal, &values)?;
    let yields = yields(&plan, &outcomes, spec.level).map_err(|e| ctx.analysis_error(e))?;
    let samples = records(&values, &outcomes);
    let indices = match &spec.indices {
        Some(i) => Some(indices(ctx, spec, i, &plan, &nominal)?),
        None => None,
    };
    let ranking = ranking(&plan, &samples, &yields, indices.as_ref());
    let target = match &spec.target {
        Some(t) => Some(search(
            ctx, spec, t, &plan, &nominal, &unit, &yields, &ranking,
        )?),
        None => None,
    };
    Ok(ToleranceResult {
        parameters: summaries(&plan, &nominal),
        nominal,
        nominal_metrics,
        metrics: plan.metrics.clone(),
        requirements: plan.requirements.clone(),
        method: spec.method,
        seed: spec.seed,
        level: spec.level,
        samples,
        yields,
        indices,
        ranking,
        target,
    })
}

/// The nominal device's metrics (its failure fails the study: nothing scatters about a
/// device the model cannot run).
fn nominal_metrics(
    ctx: &Context<'_>,
    plan: &Plan,
    nominal: &Nominal,
) -> Result<DeviceMetrics, StudyError> {
    use crate::analysis::device_metrics::{device_metrics, modal_metrics};
    let m = if plan.simulates {
        device_metrics(&nominal.device, &nominal.run)
    } else {
        modal_metrics(&nominal.device, nominal.run.diaphragm_nodes)
    };
    m.map_err(|e| ctx.model_error(e))
}

fn summaries(plan: &Plan, nominal: &Nominal) -> Vec<ParameterSummary> {
    plan.keys
        .iter()
        .zip(&plan.distributions)
        .map(|(k, d)| ParameterSummary {
            parameter: k.parameter,
            key: k.key,
            unit: k.unit,
            to_si: k.to_si,
            nominal: k.parameter.get(&nominal.device),
            shape: d.shape(),
            scale: d.scale(),
            bounds: d.bounds(),
            retained_mass: d.retained_mass(),
        })
        .collect()
}

/// The yields of `outcomes` against the plan's requirements, with Wilson intervals.
pub fn yields(
    plan: &Plan,
    outcomes: &Outcomes<DeviceMetrics, ModelError>,
    level: f64,
) -> Result<Yields, String> {
    let report = yield_report(&plan.engine, outcomes).map_err(|e| e.to_string())?;
    let per_requirement = report
        .per_requirement
        .iter()
        .map(|p| YieldEstimate::new(*p, level))
        .collect::<Result<_, _>>()?;
    Ok(Yields {
        per_requirement,
        all: YieldEstimate::new(report.all, level)?,
        failed_samples: report.failed_samples,
        most_failing: report.most_failing(),
    })
}

/// Every row with its outcome.
pub fn records(
    values: &SampleMatrix,
    outcomes: &Outcomes<DeviceMetrics, ModelError>,
) -> Vec<SampleRecord> {
    values
        .iter_rows()
        .zip(outcomes)
        .enumerate()
        .map(|(index, (inputs, o))| SampleRecord {
            index,
            inputs: inputs.to_vec(),
            outcome: o.as_ref().map(|m| *m).map_err(|f| f.error.to_string()),
        })
        .collect()
}

impl ToleranceResult {
    /// Values of `metric` over the yield sample in the file's unit (failed or unmeasured
    /// devices left out).
    pub fn metric_values(&self, metric: MetricKey) -> Vec<f64> {
        self.samples
            .iter()
            .filter_map(|s| s.outcome.as_ref().ok())
            .filter_map(|m| metric.metric().value(m))
            .map(|v| v / metric.to_si())
            .collect()
    }

    /// Whether `m` meets every requirement.
    pub fn passes(&self, m: &DeviceMetrics) -> bool {
        (self.requirements.iter()).all(|q| q.bound.admits(q.metric.metric().value(m)))
    }

    /// The failed devices of the yield sample.
    pub fn failures(&self) -> impl Iterator<Item = &SampleRecord> {
        self.samples.iter().filter(|s| s.outcome.is_err())
    }
}

/// Summary statistics of a metric over the yield sample, in the file's unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetricStats {
    /// Devices with a value.
    pub count: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub sd: f64,
    /// 2.5 % and 97.5 % quantiles (linear interpolation between order statistics).
    pub central_95: (f64, f64),
}

impl ToleranceResult {
    /// The statistics of `metric` (None without any value).
    pub fn metric_stats(&self, metric: MetricKey) -> Option<MetricStats> {
        let v = self.sorted_values(metric)?;
        let n = v.len() as f64;
        let mean = v.iter().sum::<f64>() / n;
        let ss: f64 = v.iter().map(|x| (x - mean).powi(2)).sum();
        let sd = if v.len() > 1 {
            (ss / (n - 1.0)).sqrt()
        } else {
            0.0
        };
        Some(MetricStats {
            count: v.len(),
            mean,
            sd,
            central_95: (quantile(&v, 0.025), quantile(&v, 0.975)),
        })
    }

    /// The `p` quantile of `metric` over the yield sample, file unit (None without values).
    pub fn metric_quantile(&self, metric: MetricKey, p: f64) -> Option<f64> {
        self.sorted_values(metric).map(|v| quantile(&v, p))
    }

    fn sorted_values(&self, metric: MetricKey) -> Option<Vec<f64>> {
        let mut v = self.metric_values(metric);
        v.sort_by(f64::total_cmp);
        (!v.is_empty()).then_some(v)
    }

    /// The nominal's value of `metric` in the file's unit.
    pub fn nominal_value(&self, metric: MetricKey) -> Option<f64> {
        metric
            .metric()
            .value(&self.nominal_metrics)
            .map(|v| v / metric.to_si())
    }
}

/// The `p` quantile of the sorted, non-empty `v`, interpolating linearly between order
/// statistics (Hyndman & Fan's type 7, as R and NumPy by default).
fn quantile(v: &[f64], p: f64) -> f64 {
    let h = p.clamp(0.0, 1.0) * (v.len() - 1) as f64;
    let (i, frac) = (h.floor() as usize, h - h.floor());
    let next = v[(i + 1).min(v.len() - 1)];
    v[i] + frac * (next - v[i])
}
