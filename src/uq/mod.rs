//! The numerical engine of tolerance studies: what fabrication scatter does to a device.
//!
//! * [`distribution`] — a toleranced parameter's distribution (normal or uniform, absolute
//!   or relative to the nominal, truncated to its physical range), sampled by the inverse
//!   CDF of a uniform variate so that Monte Carlo and low-discrepancy designs share one path;
//! * [`sampling`] — seeded unit samples (plain Monte Carlo on PCG64, or an Owen-scrambled
//!   Sobol sequence) and the Saltelli design A, B, A_B^(i) of N(d + 2) runs;
//! * [`sobol`] — first-order (Saltelli 2010) and total (Jansen 1999) Sobol indices with
//!   percentile-bootstrap confidence intervals, verified on the models of [`test_functions`]
//!   (Ishigami, linear) whose indices are known exactly;
//! * [`proportion`] — yields with Wilson and Clopper–Pearson intervals;
//! * [`requirement`] — bounds on a device's metrics and the yield of a set of samples;
//! * [`parameters`] — the toleranceable device parameters by name, with unit, physical range
//!   and get/set on [`Device`](crate::model::device::Device);
//! * [`runner`] — a model evaluated over a sample matrix on every core, with progress,
//!   cancellation, and every failed sample kept with its inputs.
//!
//! The per-sample metrics of an actuator (f₁, ζ, the puff) are in
//! [`analysis::device_metrics`](crate::analysis::device_metrics). Pure computation: no files.

pub mod distribution;
pub mod parameters;
pub mod proportion;
pub mod requirement;
pub mod runner;
pub mod sampling;
pub mod sobol;
pub mod test_functions;

use thiserror::Error;

/// Errors of the tolerance engine. Each names the parameter (or quantity) at fault and the
/// range it must lie in.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum UqError {
    /// A number that must be finite is not.
    #[error("`{parameter}`: {what} = {value} is not a finite number")]
    NonFinite {
        /// The toleranced parameter (or setting).
        parameter: String,
        /// Which of its numbers (`nominal`, `spread`, `lower bound`, …).
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// A spread (σ or half-width) that is not positive.
    #[error("`{parameter}`: the {what} is {value:e}; it must be > 0")]
    NonPositiveSpread {
        /// The toleranced parameter.
        parameter: String,
        /// `standard deviation` or `half-width`.
        what: &'static str,
        /// The spread given (absolute, in the parameter's SI unit).
        value: f64,
    },
    /// A truncation whose lower bound is not below its upper bound.
    #[error(
        "`{parameter}`: truncation bounds reversed or empty: lower {lower:e} >= upper {upper:e}"
    )]
    ReversedBounds {
        /// The toleranced parameter.
        parameter: String,
        /// Lower bound given.
        lower: f64,
        /// Upper bound given.
        upper: f64,
    },
    /// The nominal lies outside the parameter's physical range.
    #[error("`{parameter}`: nominal {value:e} is outside its physical range {range}")]
    NominalOutOfRange {
        /// The parameter.
        parameter: String,
        /// The nominal value.
        value: f64,
        /// The range, e.g. "(0, inf) m".
        range: String,
    },
    /// Truncation to the allowed interval leaves too little of the distribution.
    #[error(
        "`{parameter}`: truncation to [{lower:e}, {upper:e}] keeps only {retained:.3e} of the distribution's probability; at least {minimum:e} must remain (otherwise the samples pile up at a bound and describe the bound, not the process)"
    )]
    NoProbabilityMass {
        /// The toleranced parameter.
        parameter: String,
        /// Effective lower bound.
        lower: f64,
        /// Effective upper bound.
        upper: f64,
        /// Probability inside the bounds.
        retained: f64,
        /// The smallest probability accepted ([`distribution::MIN_RETAINED_MASS`]).
        minimum: f64,
    },
    /// A name that is no toleranceable parameter (or no metric).
    #[error("unknown {kind} `{name}`{}; known: {known}", hint(.nearest))]
    UnknownName {
        /// What was looked up: `toleranced parameter` or `metric`.
        kind: &'static str,
        /// The name given.
        name: String,
        /// The nearest known name, if any is close.
        nearest: Option<&'static str>,
        /// Every known name, comma-separated.
        known: String,
    },
    /// A sample count outside what a method or estimator supports.
    #[error("{what}: {value} is outside the supported range {allowed}")]
    SampleCount {
        /// Which count (e.g. `base samples N of the Saltelli design`).
        what: &'static str,
        /// The count given.
        value: usize,
        /// The supported range and why.
        allowed: String,
    },
    /// A setting outside its range (confidence level, resamples, …).
    #[error("{what} = {value} must be {allowed}")]
    Setting {
        /// The setting.
        what: &'static str,
        /// The value given.
        value: f64,
        /// Its allowed range.
        allowed: &'static str,
    },
    /// A sample matrix whose size overflows or cannot be allocated.
    #[error(
        "{what}: {rows} rows × {columns} columns of f64 cannot be held in memory ({reason}); \
         reduce the sample count or the number of parameters"
    )]
    TooLarge {
        /// Which matrix.
        what: &'static str,
        /// Rows asked for.
        rows: usize,
        /// Columns asked for.
        columns: usize,
        /// Overflow of the element count or the allocator's refusal.
        reason: String,
    },
    /// Outputs that do not match the design they are said to come from.
    #[error("{what}: expected {expected} values, got {got}")]
    Length {
        /// What was measured.
        what: &'static str,
        /// The length the design implies.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// Too few usable outputs for an estimate (every other run failed or gave no value).
    #[error("{what}: only {usable} usable rows of {total}; at least {minimum} are needed")]
    TooFewUsable {
        /// The estimate.
        what: String,
        /// Rows with every output present.
        usable: usize,
        /// Rows in the design.
        total: usize,
        /// Rows needed.
        minimum: usize,
    },
    /// An output with no variance over the design: its indices are 0/0.
    #[error(
        "{what} does not vary over the design (variance {variance:e}): its Sobol indices are undefined"
    )]
    NoVariance {
        /// Which output.
        what: String,
        /// The variance found.
        variance: f64,
    },
    /// The caller asked to stop.
    #[error("cancelled after {done} of {total} samples")]
    Cancelled {
        /// Samples finished.
        done: usize,
        /// Samples asked for.
        total: usize,
    },
}

/// The item of `all` whose `key` is `name`. An unknown name is an error listing the keys,
/// with the one most plausibly meant: a key that `name` extends by a unit suffix (`f1_hz` →
/// `f1`, `d31_pm_per_v` → `d31`: the study files' keys carry units, the engine's do not),
/// else the nearest by [`nearest`](crate::experiment::spelling::nearest)'s edit distance.
fn find_by_key<T: Copy>(
    kind: &'static str,
    name: &str,
    all: &[T],
    key: fn(T) -> &'static str,
) -> Result<T> {
    if let Some(&item) = all.iter().find(|&&item| key(item) == name) {
        return Ok(item);
    }
    let keys: Vec<&'static str> = all.iter().map(|&item| key(item)).collect();
    let lower = name.to_lowercase();
    let nearest = keys
        .iter()
        .copied()
        .filter(|k| lower.starts_with(k) && lower[k.len()..].starts_with('_'))
        .max_by_key(|k| k.len())
        .or_else(|| crate::experiment::spelling::nearest(&lower, keys.iter().copied()));
    Err(UqError::UnknownName {
        kind,
        name: name.to_string(),
        nearest,
        known: keys.join(", "),
    })
}

fn hint(nearest: &Option<&'static str>) -> String {
    nearest.map_or(String::new(), |n| format!(" (did you mean `{n}`?)"))
}

/// Result of the tolerance engine.
pub type Result<T> = std::result::Result<T, UqError>;

/// Checks that `value` is finite.
fn require_finite(parameter: &str, what: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(UqError::NonFinite {
            parameter: parameter.to_string(),
            what,
            value,
        })
    }
}

/// Checks a confidence level lies in (0, 1).
fn require_level(level: f64) -> Result<f64> {
    if level.is_finite() && level > 0.0 && level < 1.0 {
        Ok(level)
    } else {
        Err(UqError::Setting {
            what: "confidence level",
            value: level,
            allowed: "in (0, 1), e.g. 0.95",
        })
    }
}
