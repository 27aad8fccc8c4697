//! One module per study kind. Each exposes `run(&Context) -> Result<StudyOutput, _>`.

pub mod common;
pub mod crossing;
pub mod demands;
pub mod frequency_response;
pub mod helmholtz_threshold;
pub mod optimum_scaling;
pub mod pzt_sizing;
pub mod resonance;
pub mod step_response;
