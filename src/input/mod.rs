//! File readers that feed the core: data files a device or a drive refers to.
//!
//! The physics core never opens a file; what it needs from one (a tabulated drive
//! waveform) is read here into a core value ([`crate::model::drive::WaveformTable`]),
//! with errors that name the file and the line.

pub mod waveform_csv;

use std::path::PathBuf;
use thiserror::Error;

/// Errors of the input readers: every one names the file.
#[derive(Debug, Error)]
pub enum InputError {
    /// The file could not be read.
    #[error("cannot read `{}`: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The content is malformed at a line.
    #[error("`{}`, line {line}: {message}", path.display())]
    Line {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// The content is malformed as a whole (no line to point at).
    #[error("`{}`: {message}", path.display())]
    File {
        /// The file.
        path: PathBuf,
        /// What is wrong and what is allowed.
        message: String,
    },
}
