//! Reading and checking device files (`experiments/devices/*.toml`): the keys of a
//! `[device]` table at the top level, with the same three passes as experiment files
//! (syntax, structure against the [`DeviceSpec`] schema with nearest-key
//! suggestions, the table's range checks), every problem with the device file's line
//! and column. The experiment that names the file gets its contents as the base of
//! its `[device]` (see [`crate::experiment::spec::device::overlay`]).

use super::check::Checker;
use super::diagnostics::parse_device_structure;
use super::load::ExperimentError;
use super::spec::DeviceSpec;
use std::path::{Path, PathBuf};

/// Where the `file = "…"` of an experiment at `experiment` points: relative to the
/// experiment file's folder (absolute paths as given).
pub fn resolve(experiment: &Path, file: &str) -> PathBuf {
    experiment.parent().unwrap_or(Path::new("")).join(file)
}

/// Reads and checks the device file at `path`.
pub fn load_device_file(path: &Path) -> Result<DeviceSpec, ExperimentError> {
    let text = std::fs::read_to_string(path).map_err(|source| ExperimentError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse_device_file(&text, path)
}

/// Parses and checks device-file text (`path` names it in errors).
pub fn parse_device_file(text: &str, path: &Path) -> Result<DeviceSpec, ExperimentError> {
    let structure = parse_device_structure(text);
    let mut problems = structure.problems;
    if let Some(spec) = &structure.file {
        let mut c = Checker {
            text,
            doc: structure.doc.get_ref(),
            problems: vec![],
        };
        spec.check(&mut c, "");
        if spec.file.is_some() {
            c.push(
                "file",
                "a device file cannot name another device file; start it from a preset (`preset = \"crook\"`) or give every key",
            );
        }
        if problems.is_empty() {
            problems = c.problems;
        }
    }
    match structure.file {
        Some(spec) if problems.is_empty() => Ok(spec),
        _ => {
            problems.sort_by_key(|p| p.location.unwrap_or((usize::MAX, 0)));
            Err(ExperimentError::Invalid {
                path: path.to_path_buf(),
                problems,
            })
        }
    }
}
