//! Reading and checking experiment files.
//!
//! Every problem in a file is collected and reported together, each with the file,
//! the line and column, the field, the value and what it must be, so a user editing a
//! copy of a study can fix it in one pass. Syntax and structure (unknown keys, types,
//! enum values, missing keys) are [`diagnostics`](super::diagnostics)' passes; the
//! semantic checks — ranges, relations between fields — are the `check` of each
//! table's module in [`spec`](super::spec); building the device last catches what
//! only the model knows.
//!
//! The device and drive conversions (`build_device`, `drive_amplitude`, `waveform`)
//! live with their tables in `spec::device` and `spec::drive`; they are re-exported
//! here, where callers have always found them.

use super::check::Checker;
use super::device_file::{load_device_file, resolve};
use super::diagnostics::parse_structure;
use super::estimate::Limits;
use super::problem::Report;
pub use super::problem::{Excerpt, Problem};
use super::spec::device::overlay::check_complete;
use super::spec::device::push_model_error;
pub use super::spec::device::{MAX_D31_PM_PER_V, build_device};
pub use super::spec::drive::{drive_amplitude, waveform};
pub use super::spec::grid::{MAX_DIAPHRAGM_NODES, MAX_ORIFICE_NODES};
use super::spec::{ExperimentFile, WaveformKind};
use super::studies::estimate_kind;
use crate::input::waveform_csv::read_waveform_csv;
use crate::model::device::Device;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Errors of loading an experiment.
#[derive(Debug, Error)]
pub enum ExperimentError {
    /// The file could not be read.
    #[error("cannot read experiment file {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file has problems.
    #[error("{}", Report { path, problems })]
    Invalid {
        /// The file.
        path: PathBuf,
        /// Everything wrong with it.
        problems: Vec<Problem>,
    },
}

/// A loaded, checked experiment.
#[derive(Debug, Clone, PartialEq)]
pub struct Experiment {
    /// Where it came from.
    pub path: PathBuf,
    /// Its contents.
    pub file: ExperimentFile,
    /// The loader was told to accept any estimated cost ([`LoadOptions::allow_long`]);
    /// [`run`](super::run) honours it too.
    pub allow_long: bool,
}

/// How the loader judges a file beyond its own contents.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LoadOptions {
    /// Accept a study whose estimated work is over the limits, as if the file said
    /// `allow_long_run = true` (`reproduce --allow-long`).
    pub allow_long: bool,
}

/// Reads and checks an experiment file.
pub fn load(path: &Path) -> Result<Experiment, ExperimentError> {
    load_with(path, LoadOptions::default())
}

/// Reads and checks an experiment file under `options`.
pub fn load_with(path: &Path, options: LoadOptions) -> Result<Experiment, ExperimentError> {
    let text = std::fs::read_to_string(path).map_err(|source| ExperimentError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse_with(&text, path, options)
}

/// Parses and checks experiment text (`path` names it in errors).
pub fn parse(text: &str, path: &Path) -> Result<Experiment, ExperimentError> {
    parse_with(text, path, LoadOptions::default())
}

/// Parses and checks experiment text under `options`. The last pass estimates the
/// study's work ([`studies::estimate_kind`](super::studies::estimate_kind)): its time
/// step and durations against the device's time scales, and its cost against the
/// limits ([`Limits`]).
pub fn parse_with(
    text: &str,
    path: &Path,
    options: LoadOptions,
) -> Result<Experiment, ExperimentError> {
    let invalid = |problems| ExperimentError::Invalid {
        path: path.to_path_buf(),
        problems,
    };
    let structure = parse_structure(text);
    let Some(mut file) = structure.file else {
        return Err(invalid(structure.problems));
    };
    let structural = structure.problems;
    let mut c = Checker {
        text,
        doc: structure.doc.get_ref(),
        problems: vec![],
    };
    if let Some(name) = file.device.file.clone() {
        let device_path = resolve(path, &name);
        match load_device_file(&device_path) {
            Ok(base) => file.device.base = Some(Box::new(base)),
            Err(ExperimentError::Read {
                path: tried,
                source,
            }) => c.push(
                "device.file",
                format!(
                    "cannot read device file \"{name}\" (tried {}): {source}",
                    tried.display()
                ),
            ),
            // The device file's own problems, with its lines.
            Err(e) => return Err(e),
        }
    }
    file.check(&mut c);
    if let (WaveformKind::Tabulated, Some(csv)) = (file.drive.waveform, &file.drive.csv) {
        // The table is read again by the study; reading it here reports its problems
        // (with the CSV's line) before anything runs.
        if let Err(e) = read_waveform_csv(&resolve(path, csv)) {
            c.push("drive.csv", e.to_string());
        }
    }
    if c.problems.is_empty() {
        check_complete(&file.device, &mut c);
    }
    file.device.check_geometry(&mut c);
    if c.problems.is_empty() {
        file.device.check_process(&mut c);
    }
    if structural.is_empty() && c.problems.is_empty() {
        // Building the device catches what only the model knows.
        match build_device(&file.device, file.grid.diaphragm_nodes) {
            Ok(device) => check_work(&file, &device, options, &mut c),
            Err(e) => push_model_error(&mut c, &e),
        }
    }
    if structural.is_empty() && c.problems.is_empty() {
        return Ok(Experiment {
            path: path.to_path_buf(),
            file,
            allow_long: options.allow_long,
        });
    }
    Err(invalid(merge(structural, c.problems)))
}

/// The estimate's problems (time step, durations) and, over the limits, the refusal.
fn check_work(file: &ExperimentFile, device: &Device, options: LoadOptions, c: &mut Checker<'_>) {
    let Some(estimate) = estimate_kind(file, device) else {
        return;
    };
    for (field, message) in &estimate.problems {
        c.push(field.as_str(), message.as_str());
    }
    if let Some(why) = estimate.refusal(&Limits::for_file(file, options.allow_long)) {
        c.push(estimate.refusal_field(), why);
    }
}

/// With structural problems the checks ran on a stand-in; only what they say about
/// tables the structure pass found nothing wrong with is real.
fn merge(structural: Vec<Problem>, semantic: Vec<Problem>) -> Vec<Problem> {
    let top = |field: &str| field.split(['.', '[']).next().unwrap_or("").to_string();
    let mut blocked: Vec<String> = structural.iter().map(|p| top(&p.field)).collect();
    if blocked.iter().any(|t| t == "id") {
        blocked.push("reference".into()); // reference ids are checked against the id
    }
    if blocked.iter().any(|t| t == "kind") {
        blocked.push("drive".into()); // some kinds constrain the drive
    }
    let mut problems = structural;
    problems.extend(
        semantic
            .into_iter()
            .filter(|p| !blocked.contains(&top(&p.field))),
    );
    problems.sort_by_key(|p| p.location.unwrap_or((usize::MAX, 0)));
    problems
}
