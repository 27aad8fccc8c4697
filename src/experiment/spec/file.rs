//! The experiment file as a whole: its id and title, which kind of study it is, the
//! tables it holds and the paper's numbers its results are compared with; and the
//! checks of the top level, which hand every table to its own module's `check`.

use super::{
    CrossingSpec, DemandsSpec, DesignSpec, DeviceSpec, DriveSpec, FrequencyResponseSpec, GridSpec,
    HelmholtzThresholdSpec, OptimumScalingSpec, PztSizingSpec, ResonanceSpec, SimulateSpec,
    StepResponseSpec, ToleranceSpec,
};
use crate::experiment::check::Checker;
use serde::{Deserialize, Serialize};

/// One experiment file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentFile {
    /// Study id, used for output names (`figures/<id>.png`) and result ids.
    pub id: String,
    /// Human title, used on the figure.
    pub title: String,
    /// What the study computes.
    pub kind: StudyKind,
    /// Longer description for the report (Markdown).
    #[serde(default)]
    pub description: String,
    /// Order in the report and the viewer (lower first).
    #[serde(default)]
    pub order: i32,
    /// Run even when the study's estimated steps or computing time are over the limits
    /// (`experiment::estimate::Limits`): the user has seen the estimate and accepts it.
    /// The memory limit stays.
    #[serde(default)]
    pub allow_long_run: bool,
    /// The most time steps this study may take, in place of the default limit of 10⁹
    /// (the projected-time limit is then lifted too; the memory limit stays).
    #[serde(default)]
    pub max_steps: Option<u64>,
    /// Another study's id: the report follows this study's section with a table of the
    /// results the two share (same name after the id), each with its relative change, so
    /// a variant (e.g. an adiabatic cavity) states how far it moves the original's numbers.
    #[serde(default)]
    pub compare_with: Option<String>,
    /// The device simulated.
    pub device: DeviceSpec,
    /// Drive waveform.
    #[serde(default)]
    pub drive: DriveSpec,
    /// Numerical grid and time step.
    #[serde(default)]
    pub grid: GridSpec,
    /// Paper values the results are compared with.
    #[serde(default, rename = "reference")]
    pub references: Vec<ReferenceSpec>,
    /// Parameters of a `resonance` study.
    pub resonance: Option<ResonanceSpec>,
    /// Parameters of a `crossing` study.
    pub crossing: Option<CrossingSpec>,
    /// Parameters of a `step_response` study.
    pub step_response: Option<StepResponseSpec>,
    /// Parameters of a `helmholtz_threshold` study.
    pub helmholtz_threshold: Option<HelmholtzThresholdSpec>,
    /// Parameters of an `optimum_scaling` study.
    pub optimum_scaling: Option<OptimumScalingSpec>,
    /// Parameters of a `pzt_sizing` study.
    pub pzt_sizing: Option<PztSizingSpec>,
    /// Parameters of a `frequency_response` study.
    pub frequency_response: Option<FrequencyResponseSpec>,
    /// Parameters of a `demands` study.
    pub demands: Option<DemandsSpec>,
    /// Parameters of a `design` study (the GP design optimiser).
    pub design: Option<DesignSpec>,
    /// Parameters of a `tolerance` study (fabrication tolerances and yield).
    pub tolerance: Option<ToleranceSpec>,
    /// Parameters of a `simulate` study.
    pub simulate: Option<SimulateSpec>,
}

/// The kinds of study.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StudyKind {
    /// Fundamental resonance of the diaphragm + PZT in vacuum (Fig. 2).
    Resonance,
    /// Compressible vs incompressible peak jet velocity over a swept size, and their
    /// crossing (Figs. 3, 4).
    Crossing,
    /// Jet velocity of pressure-jump devices after a voltage step (Fig. 5).
    StepResponse,
    /// Minimum jet velocity vs orifice radius and the onset of Helmholtz oscillation
    /// (Fig. 6).
    HelmholtzThreshold,
    /// Velocity-optimal orifice radius and velocity over the scale g (Figs. 7, 8).
    OptimumScaling,
    /// PZT thickness and radius of largest deflection.
    PztSizing,
    /// Jet-velocity frequency response of a synthetic jet.
    FrequencyResponse,
    /// Flight-scale demands of targeted turbulence control.
    Demands,
    /// Design optimisation by geometric programming (Clarabel).
    Design,
    /// Fabrication tolerances: yield with its confidence interval, Sobol indices.
    Tolerance,
    /// One device, one drive: time series, cycle metrics, CFD export.
    Simulate,
}

impl StudyKind {
    /// The name used in files.
    pub fn name(self) -> &'static str {
        match self {
            StudyKind::Resonance => "resonance",
            StudyKind::Crossing => "crossing",
            StudyKind::StepResponse => "step_response",
            StudyKind::HelmholtzThreshold => "helmholtz_threshold",
            StudyKind::OptimumScaling => "optimum_scaling",
            StudyKind::PztSizing => "pzt_sizing",
            StudyKind::FrequencyResponse => "frequency_response",
            StudyKind::Demands => "demands",
            StudyKind::Design => "design",
            StudyKind::Tolerance => "tolerance",
            StudyKind::Simulate => "simulate",
        }
    }

    /// Every kind.
    pub const ALL: [StudyKind; 11] = [
        StudyKind::Resonance,
        StudyKind::Crossing,
        StudyKind::StepResponse,
        StudyKind::HelmholtzThreshold,
        StudyKind::OptimumScaling,
        StudyKind::PztSizing,
        StudyKind::FrequencyResponse,
        StudyKind::Demands,
        StudyKind::Design,
        StudyKind::Tolerance,
        StudyKind::Simulate,
    ];
}

/// A number from the paper to compare a result with.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSpec {
    /// Result id, e.g. `fig2.resonance_hz`.
    pub id: String,
    /// The paper's value, in the result's unit.
    pub paper: f64,
    /// Allowed |reproduced − paper|, same unit.
    pub tolerance: f64,
    /// Where the number comes from and what it means.
    #[serde(default)]
    pub note: String,
}

/// A study id: non-empty, lowercase ASCII letters, digits and `_`.
fn is_study_id(id: &str) -> bool {
    !id.is_empty()
        && id
            .chars()
            .all(|ch| ch.is_ascii_lowercase() || ch.is_ascii_digit() || ch == '_')
}

/// A study kind's table: it checks its own values and what it requires of the rest of
/// the file (the drive it needs, the device sizes it sweeps within).
pub trait KindTable {
    /// Pushes every problem of the table (and of the file as the kind sees it).
    fn check(&self, file: &ExperimentFile, c: &mut Checker<'_>);
}

impl ExperimentFile {
    /// The semantic checks of the whole file, table by table.
    pub fn check(&self, c: &mut Checker<'_>) {
        let f = self;
        if !is_study_id(&f.id) {
            c.push(
                "id",
                format!(
                    "is {:?}; must be non-empty lowercase letters, digits and `_`",
                    f.id
                ),
            );
        }
        if let Some(n) = f.max_steps
            && n == 0
        {
            c.push("max_steps", "is 0; must be an integer >= 1");
        }
        if let Some(other) = &f.compare_with
            && (other == &f.id || !is_study_id(other))
        {
            c.push(
                "compare_with",
                format!(
                    "is {other:?}; must be the id of another study (lowercase letters, digits and `_`, not {:?})",
                    f.id
                ),
            );
        }
        self.device.check(c, "device.");
        self.drive.check(c);
        self.grid.check(c);
        for (i, r) in f.references.iter().enumerate() {
            if !r.paper.is_finite() {
                c.push(
                    format!("reference[{i}].paper"),
                    format!("is {}; must be finite", r.paper),
                );
            }
            if !(r.tolerance.is_finite() && r.tolerance >= 0.0) {
                c.push(
                    format!("reference[{i}].tolerance"),
                    format!("is {}; must be a finite number >= 0", r.tolerance),
                );
            }
            if r.id.split('.').count() < 2 || r.id.split('.').any(str::is_empty) {
                c.push(
                    format!("reference[{i}].id"),
                    format!(
                        "is {:?}; must be a result id such as \"{}.name\"",
                        r.id, f.id
                    ),
                );
            }
        }
        self.check_kind_tables(c);
    }

    /// Each `[kind]` table the file has checks itself (the structure pass has made
    /// sure it is the one of `kind`).
    fn check_kind_tables(&self, c: &mut Checker<'_>) {
        let tables: [Option<&dyn KindTable>; 11] = [
            self.resonance.as_ref().map(|s| s as _),
            self.crossing.as_ref().map(|s| s as _),
            self.step_response.as_ref().map(|s| s as _),
            self.helmholtz_threshold.as_ref().map(|s| s as _),
            self.optimum_scaling.as_ref().map(|s| s as _),
            self.pzt_sizing.as_ref().map(|s| s as _),
            self.frequency_response.as_ref().map(|s| s as _),
            self.design.as_ref().map(|s| s as _),
            self.demands.as_ref().map(|s| s as _),
            self.tolerance.as_ref().map(|s| s as _),
            self.simulate.as_ref().map(|s| s as _),
        ];
        for table in tables.into_iter().flatten() {
            table.check(self, c);
        }
    }
}
