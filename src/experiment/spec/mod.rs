//! The experiment file: what a study computes, on which device, with which drive and
//! grid, and the paper's numbers it is compared with.
//!
//! Files are TOML, one study per file, in `experiments/`. Every field is named with its
//! unit where it is not SI (`orifice_radius_mm`, `dt_us`); unknown fields are errors,
//! so a misspelt parameter is never silently ignored. A study's own parameters live in
//! a table named after its kind (`[resonance]`, `[crossing]`, …). The files are the
//! single source of study parameters: nothing below picks a number on its own except
//! documented defaults of numerical settings.
//!
//! One module per table, each holding the table's serde types, their defaults and its
//! semantic `check` (ranges, relations to the rest of the file): [`file`](mod@file) (the top
//! level and `[[reference]]`), [`device`], [`drive`], [`grid`], [`range`] (the shape
//! of every sweep) and one module per study kind. The kinds' tables live here rather
//! than in their study folders because this folder *is* the file format: the schema
//! probe, the loader, the viewer's parameter panel and (soon) device files read it
//! without pulling in any computation, and it depends on nothing above the model, so
//! the studies depend on the spec and never the other way round.

pub mod crossing;
pub mod demands;
pub mod design;
pub mod design_confirmation;
pub mod device;
pub mod drive;
pub mod file;
pub mod frequency_response;
pub mod grid;
pub mod helmholtz_threshold;
pub mod optimum_scaling;
pub mod pzt_sizing;
pub mod range;
pub mod resonance;
pub mod simulate;
pub mod step_response;
pub mod tolerance;

pub use crossing::{CrossingParameter, CrossingSpec, IncompressibleModel};
pub use demands::{DemandsSpec, MarkedOrifice};
pub use design::{
    DesignBoundsSpec, DesignBruteForceSpec, DesignFlightSpec, DesignHelmholtzSpec,
    DesignParetoSpec, DesignRequirementsSpec, DesignSpec, DesignStudy, DesignVerificationSpec,
};
pub use design_confirmation::{DesignConfirmationSpec, DesignPowerSpec};
pub use device::{DeviceSpec, Preset};
pub use drive::{DriveSpec, FrequencySpec, NamedFrequency, WaveformKind};
pub use file::{ExperimentFile, KindTable, ReferenceSpec, StudyKind};
pub use frequency_response::FrequencyResponseSpec;
pub use grid::GridSpec;
pub use helmholtz_threshold::HelmholtzThresholdSpec;
pub use optimum_scaling::OptimumScalingSpec;
pub use pzt_sizing::{DeflectionMetric, DriveConstraint, PztSizingSpec, SizingSearch};
pub use range::RangeSpec;
pub use resonance::ResonanceSpec;
pub use simulate::SimulateSpec;
pub use step_response::StepResponseSpec;
pub use tolerance::ToleranceSpec;
