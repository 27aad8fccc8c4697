//! File sinks of the suite: atomic writes, figure CSVs and the results file.
//!
//! These sit on the outside of the library: they read [`crate::figure::Figure`] and
//! result records and write files, and the physics core never depends on them. Every
//! file is written through [`write_atomic`] so an interrupted run cannot leave a
//! truncated output behind.

pub mod atomic;
pub mod cfd;
pub mod csv;
mod error;
pub mod results;

pub use atomic::{remove_stale_temporaries, write_atomic, write_tree_atomic};
pub use csv::{figure_to_csv, parse_figure_csv, read_figure_csv, write_figure_csv};
pub use error::OutputError;
pub use results::{Quantity, ResultsFile, StudyRecord, StudyStatus};
