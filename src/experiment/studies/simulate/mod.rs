//! `simulate`: one device, one drive, for a duration or until the periodic steady
//! state — the study a designer runs on their own actuator.
//!
//! Any waveform of `[drive]` (sine, step, square, burst, pulse train, a tabulated
//! CSV). The run keeps an evenly decimated time series of every sample column
//! (`time_series.csv`), and the last period at every step with the outlet profile at
//! `cfd_samples` evenly spaced steps; from that period the cycle metrics of
//! [`crate::analysis::cycle`] (peak/RMS Ū, momentum flux, stroke length, Re, Stokes
//! number, L₀/D and Holman et al.'s formation criterion) and the CFD export
//! ([`crate::output::cfd`]). The outlet profile is Eq. 10 applied pointwise to the
//! orifice's inlet profile (see `run.rs`). Every step is metered for the energy budget
//! ([`crate::analysis::energy_budget`]): per period and for the whole run, in
//! `energy_budget.csv`, the quantities, a figure and the report.

mod compute;
mod estimate;
mod exports;
mod figures;
mod quantities;
mod report;
pub mod run;

pub use compute::SimulateResult;
pub use exports::{ENERGY_HEADER, SERIES_HEADER};

use crate::experiment::spec::{ExperimentFile, SimulateSpec};
use crate::experiment::{Context, Export, StudyError};

/// The `simulate` kind.
pub struct Simulate;

impl super::Study for Simulate {
    type Spec = SimulateSpec;
    type Result = SimulateResult;

    fn spec(file: &ExperimentFile) -> Option<&SimulateSpec> {
        file.simulate.as_ref()
    }

    fn compute(ctx: &Context<'_>, spec: &SimulateSpec) -> Result<SimulateResult, StudyError> {
        compute::compute(ctx, spec)
    }

    fn estimate(
        file: &ExperimentFile,
        device: &crate::model::device::Device,
        spec: &SimulateSpec,
    ) -> crate::experiment::estimate::Estimate {
        estimate::estimate(file, device, spec)
    }

    fn figures(
        f: &ExperimentFile,
        s: &SimulateSpec,
        r: &SimulateResult,
    ) -> Vec<crate::figure::Figure> {
        figures::figures(f, s, r)
    }

    fn quantities(
        f: &ExperimentFile,
        s: &SimulateSpec,
        r: &SimulateResult,
    ) -> Vec<crate::output::results::Quantity> {
        quantities::quantities(f, s, r)
    }

    fn report(f: &ExperimentFile, s: &SimulateSpec, r: &SimulateResult) -> String {
        report::report(f, s, r)
    }

    fn warnings(_f: &ExperimentFile, _s: &SimulateSpec, r: &SimulateResult) -> Vec<String> {
        report::warnings(r)
    }

    fn exports(f: &ExperimentFile, s: &SimulateSpec, r: &SimulateResult) -> Vec<Export> {
        exports::exports(f, s, r)
    }
}
