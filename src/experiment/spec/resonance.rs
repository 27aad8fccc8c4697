//! The `[resonance]` table (Fig. 2): the frequency sweep of the plate in vacuum.

use super::{ExperimentFile, KindTable, RangeSpec};
use crate::experiment::check::{BIG, Checker};
use serde::{Deserialize, Serialize};

/// `[resonance]`: frequency sweep of the plate in vacuum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResonanceSpec {
    /// Drive frequencies of the plotted response, Hz.
    pub sweep_hz: RangeSpec,
    /// Measured resonance drawn on the figure, Hz.
    pub measured_hz: f64,
    /// Peak refinement tolerance, Hz.
    #[serde(default = "default_peak_tolerance")]
    pub peak_tolerance_hz: f64,
    /// Drive periods measured after settling.
    #[serde(default = "default_periods")]
    pub periods: usize,
    /// Number of plate modes reported.
    #[serde(default = "default_modes")]
    pub modes: usize,
}

fn default_peak_tolerance() -> f64 {
    0.05
}

/// Drive periods measured after settling, unless a table says otherwise (resonance and
/// frequency response alike).
pub(super) fn default_periods() -> usize {
    6
}

fn default_modes() -> usize {
    3
}

impl KindTable for ResonanceSpec {
    fn check(&self, _file: &ExperimentFile, c: &mut Checker<'_>) {
        let s = self;
        s.sweep_hz.check(c, "resonance.sweep_hz", 1e-3, BIG);
        c.positive("resonance.measured_hz", Some(s.measured_hz));
        c.positive("resonance.peak_tolerance_hz", Some(s.peak_tolerance_hz));
        c.count("resonance.periods", s.periods, 1, 1000);
        c.count("resonance.modes", s.modes, 1, 20);
    }
}
