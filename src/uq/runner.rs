//! A model evaluated over every row of a sample matrix, in parallel.
//!
//! Rows are spread over rayon's pool (every core). Each finished row advances the caller's
//! [`Progress`] by one (the caller sets the total: a study knows all its phases); a
//! cancellation request stops the rows not yet started and returns
//! [`UqError::Cancelled`]. A row whose model fails is kept, in place, as a
//! [`SampleFailure`] with its index, its inputs and the error: nothing is dropped, and the
//! outcome of row i is always at index i, whatever the order the threads ran in.

use super::parameters::{DeviceParameter, apply};
use super::sampling::SampleMatrix;
use super::{Result, UqError};
use crate::analysis::device_metrics::{
    DeviceMetrics, Metric, StepRun, device_metrics, modal_metrics,
};
use crate::error::ModelError;
use crate::experiment::Progress;
use crate::model::device::Device;
use rayon::prelude::*;
use std::fmt;
use std::sync::atomic::{AtomicUsize, Ordering};

/// A sample whose evaluation failed, with what it was evaluated at.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleFailure<E> {
    /// Row of the sample matrix.
    pub index: usize,
    /// The row's values.
    pub inputs: Vec<f64>,
    /// What went wrong.
    pub error: E,
}

impl<E: fmt::Display> fmt::Display for SampleFailure<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let inputs: Vec<String> = self.inputs.iter().map(|x| format!("{x:e}")).collect();
        write!(
            f,
            "sample {} at [{}]: {}",
            self.index,
            inputs.join(", "),
            self.error
        )
    }
}

/// The outcome of every row, in row order.
pub type Outcomes<T, E> = Vec<std::result::Result<T, SampleFailure<E>>>;

/// Evaluates `model` at every row of `samples` on every core (module docs).
pub fn evaluate<T, E, F>(
    samples: &SampleMatrix,
    progress: &dyn Progress,
    model: F,
) -> Result<Outcomes<T, E>>
where
    T: Send,
    E: Send,
    F: Fn(&[f64]) -> std::result::Result<T, E> + Sync,
{
    let total = samples.rows();
    let done = AtomicUsize::new(0);
    let outcomes = (0..total)
        .into_par_iter()
        .map(|index| {
            if progress.cancelled() {
                return Err(UqError::Cancelled {
                    done: done.load(Ordering::Relaxed),
                    total,
                });
            }
            let inputs = samples.row(index);
            let outcome = model(inputs).map_err(|error| SampleFailure {
                index,
                inputs: inputs.to_vec(),
                error,
            });
            done.fetch_add(1, Ordering::Relaxed);
            progress.advance(1);
            Ok(outcome)
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(outcomes)
}

/// The metrics of `nominal` with `parameters` set to each row of `samples` (SI values):
/// every metric with a `run`, the modal and theory ones alone without.
pub fn evaluate_devices(
    nominal: &Device,
    parameters: &[DeviceParameter],
    samples: &SampleMatrix,
    run: Option<&StepRun>,
    diaphragm_nodes: usize,
    progress: &dyn Progress,
) -> Result<Outcomes<DeviceMetrics, ModelError>> {
    if parameters.len() != samples.columns() {
        return Err(UqError::Length {
            what: "toleranced parameters (one per sample column)",
            expected: samples.columns(),
            got: parameters.len(),
        });
    }
    evaluate(samples, progress, |values| {
        let device = apply(nominal, parameters, values)?;
        match run {
            Some(run) => device_metrics(&device, run),
            None => modal_metrics(&device, diaphragm_nodes),
        }
    })
}

/// The values of `metric` over `outcomes`, in row order: None for a failed sample or an
/// unmeasured metric (what [`sobol_indices`](super::sobol::sobol_indices) takes).
pub fn metric_column<E>(outcomes: &Outcomes<DeviceMetrics, E>, metric: Metric) -> Vec<Option<f64>> {
    outcomes
        .iter()
        .map(|o| o.as_ref().ok().and_then(|m| metric.value(m)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::{CancelFlag, NoProgress};
    use std::sync::atomic::AtomicBool;

    #[test]
    fn failures_stay_in_place_with_their_inputs() {
        let samples = SampleMatrix::from_rows(2, (0..200).map(f64::from).collect()).unwrap();
        let out = evaluate(&samples, &NoProgress, |x| {
            if x[0] as usize % 10 == 4 {
                Err(format!("bad {}", x[0]))
            } else {
                Ok(x[0] + x[1])
            }
        })
        .expect("not cancelled");
        assert_eq!(out.len(), 100);
        for (i, o) in out.iter().enumerate() {
            match o {
                Ok(v) => assert_eq!(*v, (4 * i + 1) as f64),
                Err(f) => {
                    assert_eq!((f.index, f.inputs.as_slice()), (i, samples.row(i)));
                    assert_eq!(f.error, format!("bad {}", 2 * i));
                }
            }
        }
        assert_eq!(out.iter().filter(|o| o.is_err()).count(), 20);
    }

    #[test]
    fn a_cancel_request_stops_the_evaluation() {
        let samples = SampleMatrix::from_rows(1, vec![0.0; 64]).unwrap();
        let flag = CancelFlag(AtomicBool::new(false));
        let e = evaluate(&samples, &flag, |_| {
            flag.0.store(true, Ordering::Relaxed);
            Ok::<_, ()>(())
        })
        .expect_err("cancelled");
        assert!(matches!(e, UqError::Cancelled { total: 64, .. }), "{e}");
    }
}
