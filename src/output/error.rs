//! The error type of every sink: files, JSON, CSV and plotting.
//!
//! Each variant names the file it concerns, because a message such as "permission
//! denied" is useless in a run that writes dozens of files. Renderers that work in
//! memory name the file they would have written (e.g. `fig3.png`).

use std::path::PathBuf;
use thiserror::Error;

/// Errors of the output sinks.
#[derive(Debug, Error)]
pub enum OutputError {
    /// A filesystem operation failed.
    #[error("{action} `{}`: {source}", path.display())]
    Io {
        /// What was being done, e.g. "cannot write".
        action: &'static str,
        /// The file (or directory) concerned.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A JSON file could not be encoded or decoded.
    #[error("invalid JSON in `{}`: {source}", path.display())]
    Json {
        /// The file concerned.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: serde_json::Error,
    },
    /// A file parsed but its content is not what this version understands.
    #[error("unsupported content in `{}`: {message}", path.display())]
    Format {
        /// The file concerned.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A CSV file is malformed.
    #[error("invalid CSV in `{}` at line {line}: {message}", path.display())]
    Csv {
        /// The file concerned.
        path: PathBuf,
        /// 1-based line number where the problem was found.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The plotting library failed to draw a figure.
    #[error("cannot render figure `{figure}` to `{}`: {message}", path.display())]
    Plot {
        /// The target file (or the file name an in-memory render stands for).
        path: PathBuf,
        /// Id of the figure being drawn.
        figure: String,
        /// The plotting library's message.
        message: String,
    },
}

impl OutputError {
    /// The file this error is about.
    pub fn path(&self) -> &std::path::Path {
        match self {
            Self::Io { path, .. }
            | Self::Json { path, .. }
            | Self::Format { path, .. }
            | Self::Csv { path, .. }
            | Self::Plot { path, .. } => path,
        }
    }

    pub(crate) fn io(
        action: &'static str,
        path: impl Into<PathBuf>,
        source: std::io::Error,
    ) -> Self {
        Self::Io {
            action,
            path: path.into(),
            source,
        }
    }
}
