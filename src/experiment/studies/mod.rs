//! The study kinds, one folder each, all of one shape:
//!
//! * `compute.rs` — the physics: runs the model and returns the kind's result, a
//!   serialisable struct holding every number the study found (no formatting, no
//!   figure types);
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

use crate::experiment::spec::{ExperimentFile, StudyKind};
use crate::experiment::{Context, Export, StudyError, StudyOutput};
use crate::figure::Figure;
use crate::output::results::Quantity;
use serde::Serialize;

/// A kind of study: the table it reads, what it computes, and how its result is shown.
///
/// Only [`compute`](Study::compute) runs the model; the presentation functions get the
/// finished result and may not fail, so a result can be shown again (or differently)
/// without simulating anything. A kind whose work is worth bounding in advance (the
/// "estimated work" of steps, simulations or samples a spec needs) gets that as one
/// more function of the spec here, beside `compute`.
pub trait Study {
    /// The kind's table in the experiment file.
    type Spec;
    /// Every number the study found.
    type Result: Serialize;

    /// The kind's table of `file`, if it has one.
    fn spec(file: &ExperimentFile) -> Option<&Self::Spec>;

    /// Runs the model: the only part that simulates, reports progress and may fail.
    fn compute(ctx: &Context<'_>, spec: &Self::Spec) -> Result<Self::Result, StudyError>;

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
/// `figures::figures`, `quantities::quantities` and `report::report` (and, when a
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
        StudyKind::Simulate => run::<simulate::Simulate>(ctx),
    }
}
