//! The spread of the dominant parameter that reaches the target yield.
//!
//! The most influential parameter's spread (σ or half-width) is scaled by s ∈ [0, 1]
//! and the yield of every requirement together re-estimated on the same unit points as
//! the yield sample (common random numbers: the same seed, only that parameter's
//! quantiles change). s = 1 is the yield sample itself; s = 0 holds the parameter at its
//! nominal. If the yield at s = 0 is still below the target, no tolerance of that
//! parameter alone reaches it; otherwise bisection on s (`bisection_steps` halvings)
//! brackets the largest scale whose point estimate meets the target. A truncation in σ
//! scales with the spread; one in units or fractions of the nominal stays.

use super::compute::{YieldEstimate, Yields, yields};
use super::indices::Ranking;
use super::nominal::Nominal;
use super::plan::Plan;
use crate::experiment::spec::ToleranceSpec;
use crate::experiment::spec::tolerance::ToleranceTargetSpec;
use crate::experiment::{Context, StudyError};
use crate::uq::sampling::SampleMatrix;
use serde::Serialize;

/// The yield at one scale of the dominant parameter's spread.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TargetEvaluation {
    /// Scale factor s of the spread.
    pub scale: f64,
    /// The yield of every requirement together.
    pub estimate: YieldEstimate,
}

/// How the search ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TargetOutcome {
    /// The yield sample already meets the target.
    AlreadyMet,
    /// The largest scale found whose yield meets the target (within 2^-steps).
    Reached {
        /// s.
        scale: f64,
        /// The smallest scale found that misses it.
        missed_at: f64,
    },
    /// Even with the parameter held at its nominal the yield misses the target.
    Unreachable,
    /// A scaled tolerance the engine refuses (e.g. a truncation that excludes the nominal).
    Stopped(String),
}

/// The target-yield search.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TargetSearch {
    /// The parameter tightened (index into the parameters).
    pub parameter: usize,
    /// The target yield.
    pub target: f64,
    /// Every evaluation, by increasing scale.
    pub evaluations: Vec<TargetEvaluation>,
    /// How it ended.
    pub outcome: TargetOutcome,
}

/// Runs the search (module docs) on the ranking's first parameter.
#[allow(clippy::too_many_arguments)]
pub fn search(
    ctx: &Context<'_>,
    spec: &ToleranceSpec,
    target: &ToleranceTargetSpec,
    plan: &Plan,
    nominal: &Nominal,
    unit: &SampleMatrix,
    sample_yields: &Yields,
    ranking: &Ranking,
) -> Result<TargetSearch, StudyError> {
    let j = ranking.order.first().copied().unwrap_or(0);
    let goal = target.target_yield;
    let mut evaluations = vec![TargetEvaluation {
        scale: 1.0,
        estimate: sample_yields.all,
    }];
    let mut budget = 1 + target.bisection_steps;
    let mut at = |scale: f64, evaluations: &mut Vec<TargetEvaluation>| {
        budget -= 1;
        let estimate = yield_at(ctx, spec, plan, nominal, unit, j, scale)?;
        if let Ok(estimate) = estimate {
            evaluations.push(TargetEvaluation { scale, estimate });
        }
        Ok::<_, StudyError>(estimate.map(|e| e.value() >= goal))
    };
    let outcome = if sample_yields.all.value() >= goal {
        TargetOutcome::AlreadyMet
    } else {
        match at(0.0, &mut evaluations)? {
            Err(message) => TargetOutcome::Stopped(message),
            Ok(false) => TargetOutcome::Unreachable,
            Ok(true) => {
                let (mut lo, mut hi) = (0.0, 1.0);
                let mut stopped = None;
                for _ in 0..target.bisection_steps {
                    let mid = 0.5 * (lo + hi);
                    match at(mid, &mut evaluations)? {
                        Ok(true) => lo = mid,
                        Ok(false) => hi = mid,
                        Err(message) => {
                            stopped = Some(message);
                            break;
                        }
                    }
                }
                stopped.map_or(
                    TargetOutcome::Reached {
                        scale: lo,
                        missed_at: hi,
                    },
                    TargetOutcome::Stopped,
                )
            }
        }
    };
    // Evaluations the search did not need still count as done for the progress bar.
    ctx.progress.advance((budget * spec.samples) as u64);
    evaluations.sort_by(|a, b| a.scale.total_cmp(&b.scale));
    Ok(TargetSearch {
        parameter: j,
        target: goal,
        evaluations,
        outcome,
    })
}

/// The yield of every requirement with parameter `j`'s spread scaled by `scale`
/// (`Err`: the scaled tolerance is refused).
fn yield_at(
    ctx: &Context<'_>,
    spec: &ToleranceSpec,
    plan: &Plan,
    nominal: &Nominal,
    unit: &SampleMatrix,
    j: usize,
    scale: f64,
) -> Result<Result<YieldEstimate, String>, StudyError> {
    let values = match values_at(plan, nominal, unit, j, scale) {
        Ok(v) => v,
        Err(message) => {
            ctx.progress.advance(spec.samples as u64);
            return Ok(Err(message));
        }
    };
    let outcomes = plan.evaluate(ctx, nominal, &values)?;
    let y = yields(plan, &outcomes, spec.level).map_err(|e| ctx.analysis_error(e))?;
    Ok(Ok(y.all))
}

/// The sample's parameter values with parameter `j` drawn from its scaled distribution
/// (held at the nominal for `scale` = 0).
fn values_at(
    plan: &Plan,
    nominal: &Nominal,
    unit: &SampleMatrix,
    j: usize,
    scale: f64,
) -> Result<SampleMatrix, String> {
    let mut distributions = plan.distributions.clone();
    if scale > 0.0 {
        distributions[j] = plan.scaled(j, nominal, scale).map_err(|e| e.to_string())?;
    }
    let values = unit
        .to_parameters(&distributions)
        .map_err(|e| e.to_string())?;
    if scale > 0.0 {
        return Ok(values);
    }
    let x = plan.keys[j].parameter.get(&nominal.device);
    let rows: Vec<f64> = values
        .iter_rows()
        .flat_map(|r| {
            let mut r = r.to_vec();
            r[j] = x;
            r
        })
        .collect();
    SampleMatrix::from_rows(values.columns(), rows).map_err(|e| e.to_string())
}
