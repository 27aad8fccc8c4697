//! Typed errors of the physics core.
//!
//! Every input path of the library returns one of these instead of panicking: a bad
//! parameter names itself and the range it must lie in, and a simulation that leaves
//! the physical state space says when and how.

use thiserror::Error;

/// Errors raised by the model: invalid inputs and non-physical simulation states.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// A parameter is outside its allowed range (or not finite).
    #[error("invalid parameter `{name}` = {value:e}: must be {allowed}")]
    InvalidParameter {
        /// Parameter name as the user knows it (e.g. `orifice_radius`).
        name: &'static str,
        /// The offending value (SI units).
        value: f64,
        /// Human-readable allowed range, e.g. "> 0 and <= diaphragm_radius".
        allowed: String,
    },
    /// A simulation reached a non-finite or non-physical state.
    #[error("simulation diverged at t = {} s: {what}", short(*time))]
    Diverged {
        /// Simulated time at which the state became invalid, s.
        time: f64,
        /// What went wrong (e.g. "cavity density is negative").
        what: String,
    },
    /// A linear system could not be factored (singular or not positive definite).
    #[error("linear solver failed: {0}")]
    Singular(String),
    /// The caller asked a run to stop ([`Actuator::run_cancellable`]) and it did, at
    /// simulated time `time`, s.
    ///
    /// [`Actuator::run_cancellable`]: crate::model::actuator::Actuator::run_cancellable
    #[error("simulation cancelled at t = {} s", short(*time))]
    Cancelled {
        /// Simulated time at which the run stopped, s.
        time: f64,
    },
    /// A run would take more time steps than its caller's budget allows; it was not
    /// started.
    #[error(
        "the run needs {steps} time steps (Δt = {} s over {} s), over the budget of {budget} steps per run",
        short(*dt),
        short(*duration)
    )]
    StepBudget {
        /// Steps the run would take.
        steps: u64,
        /// The budget.
        budget: u64,
        /// Its time step, s.
        dt: f64,
        /// Its duration, s.
        duration: f64,
    },
}

/// A number to 6 significant digits in exponent form (`1.6e-4`, not
/// `1.5999999999999999e-4`), for messages.
pub fn short(x: f64) -> String {
    let rounded = format!("{x:.5e}").parse::<f64>().unwrap_or(x);
    format!("{rounded:e}")
}

/// Shorthand result type of the physics core.
pub type Result<T> = std::result::Result<T, ModelError>;

/// Checks that `value` is finite and strictly positive.
pub fn require_positive(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ModelError::InvalidParameter {
            name,
            value,
            allowed: "finite and > 0".into(),
        })
    }
}

/// Checks that `value` is finite and not negative.
pub fn require_non_negative(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ModelError::InvalidParameter {
            name,
            value,
            allowed: "finite and >= 0".into(),
        })
    }
}

/// Checks that a grid size lies in `[min, max]`.
pub fn require_grid(name: &'static str, n: usize, min: usize, max: usize) -> Result<usize> {
    if (min..=max).contains(&n) {
        Ok(n)
    } else {
        Err(ModelError::InvalidParameter {
            name,
            value: n as f64,
            allowed: format!("an integer in [{min}, {max}]"),
        })
    }
}
