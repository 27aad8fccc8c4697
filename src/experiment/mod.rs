//! Experiments: study definitions read from `experiments/*.toml` and the code that
//! runs each kind of study on the physics core.
//!
//! A study returns a [`StudyOutput`] — figures (as pure data), headline quantities
//! and a Markdown section for the report — and never touches files: the `reproduce`
//! binary, the viewer and the snapshot tests decide where results go.

pub mod check;
pub mod device_file;
pub mod diagnostics;
pub mod estimate;
pub mod load;
pub mod problem;
pub mod schema;
pub mod spec;
pub mod spelling;
pub mod studies;

use crate::error::ModelError;
use crate::figure::Figure;
use crate::model::regime::{Conditions, regime_warnings};
use crate::output::results::Quantity;
pub use load::{Experiment, ExperimentError, LoadOptions, load, load_with, parse, parse_with};
use spec::StudyKind;
use std::sync::atomic::{AtomicBool, Ordering};
use thiserror::Error;

/// Everything a study produces.
#[derive(Debug, Clone, Default)]
pub struct StudyOutput {
    /// Figures, first one is the study's main figure (`figures/<id>.png`).
    pub figures: Vec<Figure>,
    /// Headline numbers (compared with the file's references by [`run`]).
    pub quantities: Vec<Quantity>,
    /// Markdown for REPORT.md: choices made, sensitivities, misses.
    pub report: String,
    /// Physical-regime and numerical warnings.
    pub warnings: Vec<String>,
    /// Data files beyond the figures (time series, CFD boundary conditions).
    pub exports: Vec<Export>,
}

/// A directory of data files a study writes beside its figures, replaced as a whole.
#[derive(Debug, Clone, Default)]
pub struct Export {
    /// The directory, relative to the output directory (`simulate_crook`).
    pub dir: String,
    /// Its files: path relative to `dir`, contents.
    pub files: Vec<(std::path::PathBuf, Vec<u8>)>,
}

/// A study that could not finish.
#[derive(Debug, Error)]
pub enum StudyError {
    /// The model failed (bad parameters or a diverging simulation).
    #[error("study `{study}`: {source}")]
    Model {
        /// Study id.
        study: String,
        /// The model's error.
        source: ModelError,
    },
    /// The study's own analysis failed (e.g. no crossing in the swept range).
    #[error("study `{study}`: {message}")]
    Analysis {
        /// Study id.
        study: String,
        /// What went wrong.
        message: String,
    },
    /// Cancelled by the caller.
    #[error("study `{0}` was cancelled")]
    Cancelled(String),
    /// Refused before it ran: its estimated work is over the limits
    /// ([`estimate::Limits`]) and nothing accepted the cost.
    #[error("study `{study}`: {message}")]
    Refused {
        /// Study id.
        study: String,
        /// The estimate, what drives it and how to proceed.
        message: String,
    },
}

/// Progress reporting and cancellation, implemented by the caller (a terminal
/// progress bar, the viewer). Must be shareable across the sweep's threads.
pub trait Progress: Sync {
    /// Announces the total amount of work units.
    fn set_total(&self, total: u64);
    /// Reports `n` more units done.
    fn advance(&self, n: u64);
    /// True when the caller wants the study stopped.
    fn cancelled(&self) -> bool {
        false
    }
}

/// A [`Progress`] that ignores everything (tests, library use).
pub struct NoProgress;

impl Progress for NoProgress {
    fn set_total(&self, _: u64) {}
    fn advance(&self, _: u64) {}
}

/// A [`Progress`] with a cancel flag only.
#[derive(Default)]
pub struct CancelFlag(pub AtomicBool);

impl Progress for CancelFlag {
    fn set_total(&self, _: u64) {}
    fn advance(&self, _: u64) {}
    fn cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

/// What a study function gets.
pub struct Context<'a> {
    /// The experiment.
    pub experiment: &'a Experiment,
    /// Progress and cancellation.
    pub progress: &'a dyn Progress,
}

impl Context<'_> {
    /// The study id.
    pub fn id(&self) -> &str {
        &self.experiment.file.id
    }

    /// Wraps a model error with the study id (a cancelled run is `Cancelled`).
    pub fn model_error(&self, source: ModelError) -> StudyError {
        match source {
            ModelError::Cancelled { .. } => StudyError::Cancelled(self.id().to_string()),
            source => StudyError::Model {
                study: self.id().to_string(),
                source,
            },
        }
    }

    /// True when the caller wants the study stopped: what the studies hand the core's
    /// runs as their stop request (`&|| ctx.cancelled()`).
    pub fn cancelled(&self) -> bool {
        self.progress.cancelled()
    }

    /// An analysis error of this study.
    pub fn analysis_error(&self, message: impl Into<String>) -> StudyError {
        StudyError::Analysis {
            study: self.id().to_string(),
            message: message.into(),
        }
    }

    /// Fails with `Cancelled` if the caller asked to stop.
    pub fn check_cancelled(&self) -> Result<(), StudyError> {
        if self.progress.cancelled() {
            Err(StudyError::Cancelled(self.id().to_string()))
        } else {
            Ok(())
        }
    }

    /// Regime warnings ([`regime_warnings`]) for `device` under this file's drive
    /// and grid with time step `dt` (s; `None` when not yet chosen), as report lines.
    /// Studies that sweep the device call it per swept device; [`run`] adds those of
    /// the file's own device.
    pub fn regime_warnings(
        &self,
        device: &crate::model::device::Device,
        dt: Option<f64>,
    ) -> Vec<String> {
        let f = &self.experiment.file;
        let Some(gas) = simulates_gas(f) else {
            return vec![];
        };
        let conditions = Conditions {
            voltage: load::drive_amplitude(&f.drive, device),
            drive_frequency_hz: match (f.drive.waveform, f.drive.frequency) {
                (spec::WaveformKind::Sine, Some(spec::FrequencySpec::Hz(hz))) => Some(hz),
                _ => None,
            },
            sine: f.drive.waveform == spec::WaveformKind::Sine,
            dt,
            diaphragm_nodes: f.grid.diaphragm_nodes,
            gas,
            // The loader has checked the process; its default is the paper's.
            cavity_process: self.cavity_process().unwrap_or_default(),
        };
        regime_warnings(device, &conditions)
            .into_iter()
            .map(|mut w| {
                if w.code == "cavity_not_isothermal" {
                    w.message.push_str(ISOTHERMAL_HINT);
                }
                format!("{} [{}]", w.message, w.code)
            })
            .collect()
    }

    /// The cavity gas's process of the file's `[device]`.
    pub fn cavity_process(&self) -> Result<crate::model::cavity::CavityProcess, StudyError> {
        spec::device::cavity_process(&self.experiment.file.device).map_err(|e| self.model_error(e))
    }

    /// The study's device (built from the checked `[device]` table).
    pub fn device(&self) -> Result<crate::model::device::Device, StudyError> {
        let f = &self.experiment.file;
        load::build_device(&f.device, f.grid.diaphragm_nodes).map_err(|e| self.model_error(e))
    }
}

/// What a file can do about an isothermal cavity the regime check doubts
/// ([`regime_warnings`] says the paper assumes it).
const ISOTHERMAL_HINT: &str = "; `cavity_process = \"adiabatic\"` in [device] runs the other limit (fig3_adiabatic does for Fig. 3)";

/// Whether a kind simulates the cavity gas and orifice (`Some(true)`), the plate
/// alone (`Some(false)`), or no device at all (`None`): which regime checks apply.
fn simulates_gas(f: &spec::ExperimentFile) -> Option<bool> {
    match f.kind {
        StudyKind::Resonance | StudyKind::PztSizing => Some(false),
        // A design study chooses the sizes: its file's device is only a starting point.
        StudyKind::Demands | StudyKind::Design => None,
        StudyKind::Crossing
        | StudyKind::StepResponse
        | StudyKind::HelmholtzThreshold
        | StudyKind::OptimumScaling
        | StudyKind::FrequencyResponse
        | StudyKind::Simulate => Some(true),
        // A tolerance study of a design's optimum does not run the file's device.
        StudyKind::Tolerance => match &f.tolerance {
            Some(t) if t.design_file.is_some() => None,
            _ => Some(true),
        },
    }
}

/// Regime warnings of the file's own device, drive and time step (`grid.dt_us`):
/// what [`run`] puts first in a study's warnings, and what a caller can still show
/// when the study fails (they often explain why).
pub fn file_regime_warnings(experiment: &Experiment) -> Vec<String> {
    let ctx = Context {
        experiment,
        progress: &NoProgress,
    };
    let file_dt = experiment.file.grid.dt_us.map(|us| us * 1e-6);
    ctx.device()
        .map(|d| ctx.regime_warnings(&d, file_dt))
        .unwrap_or_default()
}

/// The estimate of a study's work ([`studies::estimate_kind`]) and, when its time step
/// or durations are wrong for the device or it is over the limits the experiment runs
/// under ([`estimate::Limits::for_file`]), why it is refused (what the loader reports
/// of the same file, field by field).
pub fn estimate_work(
    experiment: &Experiment,
) -> Result<(estimate::Estimate, Option<String>), StudyError> {
    let ctx = Context {
        experiment,
        progress: &NoProgress,
    };
    let device = ctx.device()?;
    let file = &experiment.file;
    let estimate = studies::estimate_kind(file, &device)
        .ok_or_else(|| ctx.analysis_error(format!("missing [{}] table", file.kind.name())))?;
    let mut reasons: Vec<String> = estimate
        .problems
        .iter()
        .map(|(field, message)| format!("`{field}` {message}"))
        .collect();
    if let Some(why) = estimate.refusal(&estimate::Limits::for_file(file, experiment.allow_long)) {
        reasons.push(format!("`{}`: {why}", estimate.refusal_field()));
    }
    let refusal = (!reasons.is_empty()).then(|| reasons.join("; "));
    Ok((estimate, refusal))
}

/// Runs a study and compares its quantities with the file's references. The regime
/// warnings of the file's device come first in the output's warnings, then the
/// study's own (duplicates removed).
///
/// Before anything runs, the study's work is estimated: over the limits (and not
/// accepted by the file or the loader's options) it is [`StudyError::Refused`], else
/// the estimate's progress total goes to [`Progress::set_total`].
pub fn run(experiment: &Experiment, progress: &dyn Progress) -> Result<StudyOutput, StudyError> {
    let ctx = Context {
        experiment,
        progress,
    };
    let (estimate, refusal) = estimate_work(experiment)?;
    if let Some(message) = refusal {
        return Err(StudyError::Refused {
            study: ctx.id().to_string(),
            message,
        });
    }
    progress.set_total(estimate.progress_total);
    let regime = file_regime_warnings(experiment);
    let mut out = studies::run_kind(&ctx)?;
    let own = std::mem::take(&mut out.warnings);
    for w in regime.into_iter().chain(own) {
        if !out.warnings.contains(&w) {
            out.warnings.push(w);
        }
    }
    let f = &experiment.file;
    for q in &mut out.quantities {
        if let Some(r) = f.references.iter().find(|r| r.id == q.id) {
            *q = q
                .clone()
                .compared_with(r.paper, r.tolerance, r.note.clone());
        }
    }
    for r in &f.references {
        if !out.quantities.iter().any(|q| q.id == r.id) {
            out.warnings.push(format!(
                "reference `{}` names no quantity this study computes",
                r.id
            ));
        }
    }
    Ok(out)
}
