//! The study kinds, one folder each, all of one shape:
//!
//! * `compute.rs` — the physics: runs the model and returns the kind's result, a
//!   serialisable struct holding every number the study found (no formatting, no
//!   figure types);
//! * `estimate.rs` — the work `compute` will do, from the spec and the device alone
//!   ([`Estimate`]): what the loader and [`run`] hold to the limits before anything runs;
//! * `figures.rs`, `report.rs`, `quantities.rs` — pure functions of that result (and
//!   the experiment file): the figures, the Markdown section and its warnings, the
//!   headline numbers;
//! * `mod.rs` — the kind's [`Study`] impl, joining them.
//!
//! [`run`] turns any [`Study`] into the [`StudyOutput`] the pipeline, the viewer and the
//! tests take; [`run_kind`] picks the kind of a file. What several studies share lives
//! in [`common`]. ARCHITECTURE.md lists the steps to add a kind.

pub mod common;
pub mod crossing;
pub mod demands;
pub mod design;
pub mod frequency_response;
pub mod helmholtz_threshold;
pub mod optimum_scaling;
pub mod pzt_sizing;
pub mod resonance;
pub mod simulate;
pub mod step_response;
pub mod tolerance;

use crate::experiment::estimate::Estimate;
use crate::experiment::spec::{ExperimentFile, StudyKind};
use crate::experiment::{Context, Export, StudyError, StudyOutput};
use crate::figure::Figure;
use crate::model::device::Device;
use crate::output::results::Quantity;
use serde::Serialize;

/// A kind of study: the table it reads, what it computes, and how its result is shown.
///
/// Only [`compute`](Study::compute) runs the model; the presentation functions get the
/// finished result and may not fail, so a result can be shown again (or differently)
/// without simulating anything. [`estimate`](Study::estimate) says beforehand how much
/// work `compute` will be, so that no file runs unannounced for hours.
pub trait Study {
    /// The kind's table in the experiment file.
    type Spec;
    /// Every number the study found.
    type Result: Serialize;

    /// The kind's table of `file`, if it has one.
    fn spec(file: &ExperimentFile) -> Option<&Self::Spec>;

    /// Runs the model: the only part that simulates, reports progress and may fail.
    fn compute(ctx: &Context<'_>, spec: &Self::Spec) -> Result<Self::Result, StudyError>;

    /// The work `compute` will do (time steps, simulations, recorded samples and their
    /// memory, the progress total) and the problems of its time step and durations
    /// against `device`'s time scales, from the spec alone: no simulation runs.
    /// `device` is the file's own, already built by the loader.
    fn estimate(file: &ExperimentFile, device: &Device, spec: &Self::Spec) -> Estimate;

    /// The figures, the study's main figure first (`figures/<id>.png`).
    fn figures(file: &ExperimentFile, spec: &Self::Spec, result: &Self::Result) -> Vec<Figure>;

    /// The headline numbers (compared with the file's references by the caller).
    fn quantities(file: &ExperimentFile, spec: &Self::Spec, result: &Self::Result)
    -> Vec<Quantity>;

    /// Markdown for REPORT.md: choices made, sensitivities, misses.
    fn report(file: &ExperimentFile, spec: &Self::Spec, result: &Self::Result) -> String;

    /// Numerical and physical warnings about the result.
    fn warnings(_file: &ExperimentFile, _spec: &Self::Spec, _result: &Self::Result) -> Vec<String> {
        Vec::new()
    }

    /// Data files beyond the figures (none for most kinds).
    fn exports(_file: &ExperimentFile, _spec: &Self::Spec, _result: &Self::Result) -> Vec<Export> {
        Vec::new()
    }
}

/// Implements [`Study`] for a kind whose folder has the usual shape: `compute::compute`,
/// `estimate::estimate`, `figures::figures`, `quantities::quantities` and
/// `report::report` (and, when a
/// warnings function is named, `report::<that>`), each with the signature of the trait
/// method it stands for. `table` is the kind's field of [`ExperimentFile`].
///
/// ```text
/// study_kind! {
///     /// The `resonance` kind.
///     Resonance: ResonanceSpec => ResonanceResult, table resonance
/// }
/// ```
macro_rules! study_kind {
    ($(#[$doc:meta])* $kind:ident: $spec:ty => $result:ty, table $table:ident $(, warnings $warnings:ident)?) => {
        $(#[$doc])*
        pub struct $kind;

        impl $crate::experiment::studies::Study for $kind {
            type Spec = $spec;
            type Result = $result;

            fn spec(file: &$crate::experiment::spec::ExperimentFile) -> Option<&$spec> {
                file.$table.as_ref()
            }

            fn compute(
                ctx: &$crate::experiment::Context<'_>,
                spec: &$spec,
            ) -> Result<$result, $crate::experiment::StudyError> {
                compute::compute(ctx, spec)
            }

            fn estimate(
                file: &$crate::experiment::spec::ExperimentFile,
                device: &$crate::model::device::Device,
                spec: &$spec,
            ) -> $crate::experiment::estimate::Estimate {
                estimate::estimate(file, device, spec)
            }

            fn figures(
                file: &$crate::experiment::spec::ExperimentFile,
                spec: &$spec,
                result: &$result,
            ) -> Vec<$crate::figure::Figure> {
                figures::figures(file, spec, result)
            }

            fn quantities(
                file: &$crate::experiment::spec::ExperimentFile,
                spec: &$spec,
                result: &$result,
            ) -> Vec<$crate::output::results::Quantity> {
                quantities::quantities(file, spec, result)
            }

            fn report(
                file: &$crate::experiment::spec::ExperimentFile,
                spec: &$spec,
                result: &$result,
            ) -> String {
                report::report(file, spec, result)
            }

            $(
                fn warnings(
                    file: &$crate::experiment::spec::ExperimentFile,
                    spec: &$spec,
                    result: &$result,
                ) -> Vec<String> {
                    report::$warnings(file, spec, result)
                }
            )?
        }
    };
}
use study_kind;

/// Computes a study of kind `S` and shows its result.
pub fn run<S: Study>(ctx: &Context<'_>) -> Result<StudyOutput, StudyError> {
    let file = &ctx.experiment.file;
    let spec = S::spec(file)
        .ok_or_else(|| ctx.analysis_error(format!("missing [{}] table", file.kind.name())))?;
    let result = S::compute(ctx, spec)?;
    Ok(output::<S>(file, spec, &result))
}

/// The output of a finished study: every presentation function applied to `result`.
pub fn output<S: Study>(file: &ExperimentFile, spec: &S::Spec, result: &S::Result) -> StudyOutput {
    StudyOutput {
        figures: S::figures(file, spec, result),
        quantities: S::quantities(file, spec, result),
        report: S::report(file, spec, result),
        warnings: S::warnings(file, spec, result),
        exports: S::exports(file, spec, result),
    }
}

/// Runs the study of the file's kind.
pub fn run_kind(ctx: &Context<'_>) -> Result<StudyOutput, StudyError> {
    match ctx.experiment.file.kind {
        StudyKind::Resonance => run::<resonance::Resonance>(ctx),
        StudyKind::Crossing => run::<crossing::Crossing>(ctx),
        StudyKind::StepResponse => run::<step_response::StepResponse>(ctx),
        StudyKind::HelmholtzThreshold => run::<helmholtz_threshold::HelmholtzThreshold>(ctx),
        StudyKind::OptimumScaling => run::<optimum_scaling::OptimumScaling>(ctx),
        StudyKind::PztSizing => run::<pzt_sizing::PztSizing>(ctx),
        StudyKind::FrequencyResponse => run::<frequency_response::FrequencyResponse>(ctx),
        StudyKind::Demands => run::<demands::Demands>(ctx),
        StudyKind::Design => design::run(ctx),
        StudyKind::Tolerance => run::<tolerance::Tolerance>(ctx),
        StudyKind::Simulate => run::<simulate::Simulate>(ctx),
    }
}

/// The estimate of a study of kind `S` (None without the kind's table).
pub fn estimate<S: Study>(file: &ExperimentFile, device: &Device) -> Option<Estimate> {
    S::spec(file).map(|spec| S::estimate(file, device, spec))
}

/// The estimate of the file's study (None without its kind's table, which the loader
/// reports on its own).
pub fn estimate_kind(file: &ExperimentFile, device: &Device) -> Option<Estimate> {
    match file.kind {
        StudyKind::Resonance => estimate::<resonance::Resonance>(file, device),
        StudyKind::Crossing => estimate::<crossing::Crossing>(file, device),
        StudyKind::StepResponse => estimate::<step_response::StepResponse>(file, device),
        StudyKind::HelmholtzThreshold => {
            estimate::<helmholtz_threshold::HelmholtzThreshold>(file, device)
        }
        StudyKind::OptimumScaling => estimate::<optimum_scaling::OptimumScaling>(file, device),
        StudyKind::PztSizing => estimate::<pzt_sizing::PztSizing>(file, device),
        StudyKind::FrequencyResponse => {
            estimate::<frequency_response::FrequencyResponse>(file, device)
        }
        StudyKind::Demands => estimate::<demands::Demands>(file, device),
        StudyKind::Design => design::estimate(file, device),
        StudyKind::Tolerance => estimate::<tolerance::Tolerance>(file, device),
        StudyKind::Simulate => estimate::<simulate::Simulate>(file, device),
    }
}
