//! The `[crossing]` table (Figs. 3, 4): the swept size, the incompressible models
//! and the drive sensitivities.

use super::{ExperimentFile, FrequencySpec, KindTable, RangeSpec, WaveformKind};
use crate::experiment::check::Checker;
use serde::{Deserialize, Serialize};

/// What a `crossing` study sweeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CrossingParameter {
    /// Orifice radius R_o (mm).
    OrificeRadius,
    /// Cavity height H (mm).
    CavityHeight,
}

/// Whose volume velocity the incompressible solution Ū = (dV/dt)/(πR_o²) uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IncompressibleModel {
    /// The free diaphragm's, driven in vacuum (no cavity loading).
    Vacuum,
    /// The diaphragm's own, in the same coupled run.
    Coupled,
    /// A diaphragm pushing a (nearly) incompressible cavity through the orifice:
    /// the coupled model with the gas's kT multiplied by `stiff_cavity_factor`.
    StiffCavity,
}

/// `[crossing]`: Figs. 3 and 4.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CrossingSpec {
    /// The swept parameter.
    pub parameter: CrossingParameter,
    /// Its range, mm.
    pub range_mm: RangeSpec,
    /// Incompressible models computed and plotted.
    pub incompressible: Vec<IncompressibleModel>,
    /// The one whose crossing is the headline number.
    pub headline: IncompressibleModel,
    /// kT multiplier of the stiff-cavity model.
    #[serde(default = "default_stiff")]
    pub stiff_cavity_factor: f64,
    /// Experimental optimum drawn as a band: centre and half-width, mm.
    pub experiment_mm: Option<[f64; 2]>,
    /// Sensitivity: other drive frequencies for the headline crossing.
    #[serde(default)]
    pub sensitivity_frequencies: Vec<FrequencySpec>,
    /// Sensitivity: other field amplitudes, V/µm.
    #[serde(default)]
    pub sensitivity_fields_v_per_um: Vec<f64>,
    /// Periodic-state convergence: relative change of the per-cycle peak.
    #[serde(default = "default_cycle_tolerance")]
    pub cycle_tolerance: f64,
    /// Periodic-state convergence: most drive cycles simulated.
    #[serde(default = "default_max_cycles")]
    pub max_cycles: usize,
}

fn default_stiff() -> f64 {
    1000.0
}

fn default_cycle_tolerance() -> f64 {
    1e-4
}

fn default_max_cycles() -> usize {
    400
}

impl KindTable for CrossingSpec {
    fn check(&self, f: &ExperimentFile, c: &mut Checker<'_>) {
        let s = self;
        s.range_mm.check(c, "crossing.range_mm", 1e-6, 1e6);
        if s.incompressible.is_empty() {
            c.push(
                "crossing.incompressible",
                "must list at least one model: vacuum, coupled, stiff_cavity",
            );
        }
        if !s.incompressible.contains(&s.headline) {
            c.push(
                "crossing.headline",
                format!(
                    "{:?} must be one of the listed `incompressible` models",
                    s.headline
                ),
            );
        }
        c.positive("crossing.stiff_cavity_factor", Some(s.stiff_cavity_factor));
        if let Some([centre, half]) = s.experiment_mm {
            c.positive("crossing.experiment_mm", Some(centre));
            c.non_negative("crossing.experiment_mm", Some(half));
        }
        c.all_positive(
            "crossing.sensitivity_fields_v_per_um",
            &s.sensitivity_fields_v_per_um,
        );
        for v in &s.sensitivity_frequencies {
            if let FrequencySpec::Hz(hz) = v {
                c.positive("crossing.sensitivity_frequencies", Some(*hz));
            }
        }
        c.positive("crossing.cycle_tolerance", Some(s.cycle_tolerance));
        c.count("crossing.max_cycles", s.max_cycles, 3, 100_000);
        f.drive.require_waveform(
            c,
            WaveformKind::Sine,
            "a crossing study drives a synthetic jet",
        );
    }
}
