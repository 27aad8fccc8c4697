//! Requirements on a device's metrics and the yield of a set of samples.
//!
//! A requirement bounds one [`Metric`] (at least, at most, or within an interval, SI
//! values). A sample passes it when the metric was measured and lies in the bound: a metric
//! that could not be measured (a puff that never fell to 1/e within the run) has not been
//! shown to meet it. A sample whose evaluation failed (a diverging run, a device that breaks
//! a coupled range) fails every requirement and is counted in
//! [`YieldReport::failed_samples`]: a device whose model breaks down is not a working device,
//! and the report says how many there were.

use super::proportion::Proportion;
use super::{Result, UqError, find_by_key, require_finite};
use crate::analysis::device_metrics::{DeviceMetrics, Metric};
use std::fmt;

/// The allowed values of a metric.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Bound {
    /// value ≥ this.
    AtLeast(f64),
    /// value ≤ this.
    AtMost(f64),
    /// lower ≤ value ≤ upper.
    Within(f64, f64),
}

impl Bound {
    /// Whether a measured `value` (None: not measured) meets the bound.
    pub fn admits(&self, value: Option<f64>) -> bool {
        let Some(v) = value.filter(|v| !v.is_nan()) else {
            return false;
        };
        match *self {
            Bound::AtLeast(lo) => v >= lo,
            Bound::AtMost(hi) => v <= hi,
            Bound::Within(lo, hi) => lo <= v && v <= hi,
        }
    }
}

/// A bound on one metric.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Requirement {
    /// The metric.
    pub metric: Metric,
    /// Its allowed values (SI).
    pub bound: Bound,
}

impl Requirement {
    /// A checked requirement: finite bounds, an interval's ends in order.
    pub fn new(metric: Metric, bound: Bound) -> Result<Requirement> {
        let key = metric.key();
        match bound {
            Bound::AtLeast(x) | Bound::AtMost(x) => {
                require_finite(key, "bound", x)?;
            }
            Bound::Within(lo, hi) => {
                require_finite(key, "lower bound", lo)?;
                require_finite(key, "upper bound", hi)?;
                if lo > hi {
                    return Err(UqError::ReversedBounds {
                        parameter: key.into(),
                        lower: lo,
                        upper: hi,
                    });
                }
            }
        }
        Ok(Requirement { metric, bound })
    }

    /// Whether `metrics` meets it.
    pub fn passes(&self, metrics: &DeviceMetrics) -> bool {
        self.bound.admits(self.metric.value(metrics))
    }
}

impl fmt::Display for Requirement {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (key, unit) = (self.metric.key(), self.metric.unit());
        match self.bound {
            Bound::AtLeast(x) => write!(f, "{key} >= {x:e} {unit}"),
            Bound::AtMost(x) => write!(f, "{key} <= {x:e} {unit}"),
            Bound::Within(a, b) => write!(f, "{key} in [{a:e}, {b:e}] {unit}"),
        }
    }
}

/// The metric of key `name`; an unknown name gets the nearest key.
pub fn metric_from_key(name: &str) -> Result<Metric> {
    find_by_key("metric", name, &Metric::ALL, Metric::key)
}

/// The yield of each requirement and of all together.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct YieldReport {
    /// Samples passing each requirement, in the order given.
    pub per_requirement: Vec<Proportion>,
    /// Samples passing every requirement.
    pub all: Proportion,
    /// Samples whose evaluation failed (they pass nothing).
    pub failed_samples: u64,
}

impl YieldReport {
    /// The requirement that fails most often (the first of equals), if any fails.
    pub fn most_failing(&self) -> Option<usize> {
        let worst = self
            .per_requirement
            .iter()
            .enumerate()
            .min_by_key(|(_, p)| p.successes)?;
        (worst.1.successes < worst.1.trials).then_some(worst.0)
    }
}

/// Tallies `outcomes` (one per sample, a failure as `Err`) against `requirements`.
pub fn yield_report<F>(
    requirements: &[Requirement],
    outcomes: &[std::result::Result<DeviceMetrics, F>],
) -> Result<YieldReport> {
    let trials = outcomes.len() as u64;
    let mut passes = vec![0u64; requirements.len()];
    let (mut all, mut failed) = (0u64, 0u64);
    for outcome in outcomes {
        let Ok(m) = outcome else {
            failed += 1;
            continue;
        };
        let mut every = true;
        for (count, r) in passes.iter_mut().zip(requirements) {
            if r.passes(m) {
                *count += 1;
            } else {
                every = false;
            }
        }
        all += u64::from(every);
    }
    Ok(YieldReport {
        per_requirement: passes
            .into_iter()
            .map(|x| Proportion::new(x, trials))
            .collect::<Result<_>>()?,
        all: Proportion::new(all, trials)?,
        failed_samples: failed,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::device_metrics::PuffMetrics;

    fn metrics(f1_hz: f64, min_after: f64) -> DeviceMetrics {
        DeviceMetrics {
            f1_hz,
            damping_ratio: 1.0,
            threshold_radius_ratio: 1.0,
            puff: Some(PuffMetrics {
                peak_jet_velocity: 3.0,
                peak_time: 1e-6,
                min_jet_velocity_after_peak: min_after,
                puff_duration: None,
            }),
        }
    }

    #[test]
    fn yields_count_failures_and_unmeasured_metrics_as_not_passing() {
        let reqs = [
            Requirement::new(Metric::F1, Bound::Within(400e3, 450e3)).unwrap(),
            Requirement::new(Metric::MinJetVelocityAfterPeak, Bound::AtLeast(0.0)).unwrap(),
            Requirement::new(Metric::PuffDuration, Bound::AtMost(5.9e-6)).unwrap(),
        ];
        let outcomes: Vec<std::result::Result<DeviceMetrics, ()>> = vec![
            Ok(metrics(420e3, 0.01)),
            Ok(metrics(460e3, 0.01)),
            Ok(metrics(430e3, -0.2)),
            Err(()),
        ];
        let y = yield_report(&reqs[..2], &outcomes).unwrap();
        assert_eq!(y.per_requirement[0], Proportion::new(2, 4).unwrap());
        assert_eq!(y.per_requirement[1], Proportion::new(2, 4).unwrap());
        assert_eq!((y.all.successes, y.failed_samples), (1, 1));
        // No puff fell to 1/e: the duration bound is not shown to hold anywhere.
        let y = yield_report(&reqs, &outcomes).unwrap();
        assert_eq!((y.all.successes, y.most_failing()), (0, Some(2)));
    }

    #[test]
    fn bad_requirements_are_refused() {
        let e = metric_from_key("f1_hz").expect_err("unknown");
        assert!(e.to_string().contains("did you mean `f1`?"), "{e}");
        let e = Requirement::new(Metric::F1, Bound::Within(5.0, 4.0)).expect_err("reversed");
        assert!(
            e.to_string().contains("`f1`") && e.to_string().contains("reversed"),
            "{e}"
        );
        assert!(Requirement::new(Metric::F1, Bound::AtLeast(f64::NAN)).is_err());
    }
}
