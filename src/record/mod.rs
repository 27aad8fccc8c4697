//! Sinks that watch studies: the rerun recording ([`stream`], feature `rerun`) and what
//! it needs from the core without depending on rerun — reading units and time axes out
//! of figure labels ([`names`]) and a representative simulation observed step by step
//! ([`trace`]).
//!
//! The physics core and the studies know nothing of this module: a recording is
//! derived from a study's [`StudyOutput`](crate::experiment::StudyOutput) and its
//! experiment file alone.

pub mod names;
#[cfg(feature = "rerun")]
pub mod stream;
pub mod trace;

#[cfg(feature = "rerun")]
pub use stream::{RecordCounts, RecordError, Recorder};
pub use trace::{Trace, TraceSettings};
