//! The `[simulate]` table: one device, one drive (any waveform of `[drive]`), run for a
//! duration or until the periodic steady state; what is written (the time series,
//! the CFD export of the last cycle).

use super::{ExperimentFile, KindTable, WaveformKind};
use crate::experiment::check::Checker;
use serde::{Deserialize, Serialize};

/// `[simulate]`: how long to run and what to export.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulateSpec {
    /// Run this many drive periods (periodic waveforms).
    pub cycles: Option<u32>,
    /// Run this long, ms (any waveform; required for a step, a table).
    pub duration_ms: Option<f64>,
    /// Run until the cycle-to-cycle change of the peak Ū stays below
    /// `periodic_tolerance` for 3 cycles running (at most `max_cycles`).
    #[serde(default)]
    pub until_periodic: bool,
    /// Relative cycle-to-cycle change of the peak Ū taken as periodic.
    #[serde(default = "default_tolerance")]
    pub periodic_tolerance: f64,
    /// Most periods run until periodic.
    #[serde(default = "default_max_cycles")]
    pub max_cycles: u32,
    /// Most rows of the time-series CSV and points per figure series (evenly
    /// decimated; the metrics use every step).
    #[serde(default = "default_max_points")]
    pub max_points: usize,
    /// Write the CFD boundary-condition export of the last period.
    #[serde(default)]
    pub cfd_export: bool,
    /// Samples of the exported period (evenly spaced steps, both ends included).
    #[serde(default = "default_cfd_samples")]
    pub cfd_samples: usize,
    /// OpenFOAM patch name of the outlet.
    #[serde(default = "default_patch")]
    pub cfd_patch: String,
}

fn default_tolerance() -> f64 {
    1e-3
}
fn default_max_cycles() -> u32 {
    500
}
fn default_max_points() -> usize {
    4000
}
fn default_cfd_samples() -> usize {
    101
}
fn default_patch() -> String {
    "orifice".into()
}

/// Most steps a run may take: 100 cycles at 2000 steps each ×10; a larger count is a
/// unit slip (µs for ms).
pub const MAX_STEPS: f64 = 2e6;

impl SimulateSpec {
    /// Whether the drive repeats with a period (and so has cycles).
    pub fn periodic(waveform: WaveformKind) -> bool {
        !matches!(waveform, WaveformKind::Step | WaveformKind::Tabulated)
    }
}

impl KindTable for SimulateSpec {
    fn check(&self, file: &ExperimentFile, c: &mut Checker<'_>) {
        let s = self;
        let periodic = SimulateSpec::periodic(file.drive.waveform);
        let given = [
            s.cycles.is_some(),
            s.duration_ms.is_some(),
            s.until_periodic,
        ];
        if given.iter().filter(|g| **g).count() != 1 {
            c.push(
                "simulate",
                "give exactly one of cycles, duration_ms, until_periodic = true",
            );
        }
        if !periodic && (s.cycles.is_some() || s.until_periodic) {
            c.push(
                "simulate.duration_ms",
                format!(
                    "waveform = \"{}\" has no period: give duration_ms",
                    file.drive.waveform.name()
                ),
            );
        }
        if s.cfd_export && !periodic {
            c.push(
                "simulate.cfd_export",
                "the CFD export is one period of a periodic drive (sine, square, burst, pulse_train)",
            );
        }
        c.positive("simulate.duration_ms", s.duration_ms);
        if s.cycles == Some(0) {
            c.push("simulate.cycles", "is 0; must be >= 1");
        }
        if !(s.periodic_tolerance.is_finite()
            && s.periodic_tolerance > 0.0
            && s.periodic_tolerance < 1.0)
        {
            c.push(
                "simulate.periodic_tolerance",
                format!("is {}; must be in (0, 1)", s.periodic_tolerance),
            );
        }
        c.count("simulate.max_cycles", s.max_cycles as usize, 4, 100_000);
        c.count("simulate.max_points", s.max_points, 10, 1_000_000);
        c.count("simulate.cfd_samples", s.cfd_samples, 3, 100_000);
        let word_ok = !s.cfd_patch.is_empty()
            && s.cfd_patch
                .chars()
                .all(|ch| ch.is_ascii_alphanumeric() || ch == '_' || ch == '-');
        if !word_ok {
            c.push(
                "simulate.cfd_patch",
                format!(
                    "is {:?}; must be letters, digits, `_` or `-` (an OpenFOAM word)",
                    s.cfd_patch
                ),
            );
        }
    }
}
