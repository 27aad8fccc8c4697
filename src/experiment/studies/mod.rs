//! One module per study kind. Each exposes `run(&Context) -> Result<StudyOutput, _>`.

pub mod common;
pub mod resonance;
