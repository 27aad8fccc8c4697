//! The `[step_response]` table (Fig. 5): the orifice radii and how long they run.

use super::{ExperimentFile, KindTable, WaveformKind};
use crate::experiment::check::Checker;
use serde::{Deserialize, Serialize};

/// `[step_response]`: Fig. 5.
///
/// The time step, when the grid leaves it to the study, is the shortest of the plate's
/// mode-1 period and the Helmholtz periods (Eq. 13) of the radii, divided by
/// `grid.steps_per_period`. The duration, unless given, is the longest over the radii of
/// `puff_time_constants` slow roots of Eq. 17 and `helmholtz_periods` periods of Eq. 13.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepResponseSpec {
    /// Orifice radii, µm (one panel each).
    pub orifice_radii_um: Vec<f64>,
    /// Simulated duration, µs (None: from the time scales, see above).
    #[serde(default)]
    pub duration_us: Option<f64>,
    /// Duration in puff time constants (slow root of Eq. 17), at the radius where it is
    /// longest (the smallest).
    #[serde(default = "default_step_puff_time_constants")]
    pub puff_time_constants: f64,
    /// Duration in Helmholtz periods (Eq. 13), at the radius where it is longest.
    #[serde(default = "default_step_helmholtz_periods")]
    pub helmholtz_periods: f64,
    /// A radius oscillates when, after the velocity peak, Ū < −criterion·Ū_max (the
    /// Fig. 6 criterion; the dip of Eq. 10 at the step itself does not count).
    pub criterion: f64,
    /// The puff lasts while Ū ≥ `puff_level`·Ū_max (0.5: full width at half maximum).
    #[serde(default = "default_puff_level")]
    pub puff_level: f64,
    /// Most points kept per plotted series (evenly in time, every k-th step); the CSV is
    /// also a u(t) boundary condition, so it stays uniformly sampled.
    #[serde(default = "default_max_points")]
    pub max_points: usize,
}

fn default_step_puff_time_constants() -> f64 {
    5.0
}

fn default_step_helmholtz_periods() -> f64 {
    4.0
}

fn default_puff_level() -> f64 {
    0.5
}

fn default_max_points() -> usize {
    2000
}

impl KindTable for StepResponseSpec {
    fn check(&self, f: &ExperimentFile, c: &mut Checker<'_>) {
        let s = self;
        c.listed(
            "step_response.orifice_radii_um",
            &s.orifice_radii_um,
            "radius",
        );
        c.all_positive("step_response.orifice_radii_um", &s.orifice_radii_um);
        c.positive("step_response.duration_us", s.duration_us);
        c.positive(
            "step_response.puff_time_constants",
            Some(s.puff_time_constants),
        );
        c.positive("step_response.helmholtz_periods", Some(s.helmholtz_periods));
        c.fraction_of_peak("step_response.criterion", s.criterion);
        c.fraction_of_peak("step_response.puff_level", s.puff_level);
        c.count("step_response.max_points", s.max_points, 10, 1_000_000);
        f.drive.require_waveform(
            c,
            WaveformKind::Step,
            "a step_response study drives a pressure jump",
        );
    }
}
