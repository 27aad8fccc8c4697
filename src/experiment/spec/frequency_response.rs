//! The `[frequency_response]` table: the drive frequencies and the settling.

use super::{ExperimentFile, KindTable, RangeSpec, WaveformKind};
use crate::experiment::check::{BIG, Checker};
use serde::{Deserialize, Serialize};

/// `[frequency_response]`: steady-state jet velocity of the coupled actuator under a
/// sine drive, over a range of drive frequencies.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrequencyResponseSpec {
    /// Drive frequencies, Hz.
    pub frequency_hz: RangeSpec,
    /// Drive periods measured after settling.
    #[serde(default = "super::resonance::default_periods")]
    pub periods: usize,
    /// Settling time in e-folding times of the slowest free decay (plate mode 1 or
    /// the Helmholtz mode): the start-up transient falls by e^-settle_e_folds.
    #[serde(default = "default_settle_e_folds")]
    pub settle_e_folds: f64,
    /// Golden-section tolerance of the refined peak frequencies, Hz.
    #[serde(default = "default_response_peak_tolerance")]
    pub peak_tolerance_hz: f64,
    /// Convergence check: the peaks are re-run with the settling time multiplied by
    /// this factor (≤ 1: no check).
    #[serde(default = "default_settle_check_factor")]
    pub settle_check_factor: f64,
}

fn default_settle_e_folds() -> f64 {
    12.0
}

fn default_response_peak_tolerance() -> f64 {
    0.5
}

fn default_settle_check_factor() -> f64 {
    2.0
}

impl KindTable for FrequencyResponseSpec {
    fn check(&self, f: &ExperimentFile, c: &mut Checker<'_>) {
        let s = self;
        s.frequency_hz
            .check(c, "frequency_response.frequency_hz", 1e-3, BIG);
        c.count("frequency_response.periods", s.periods, 1, 1000);
        if !(s.settle_e_folds.is_finite() && (1.0..=100.0).contains(&s.settle_e_folds)) {
            c.push(
                "frequency_response.settle_e_folds",
                format!("is {}; must be in [1, 100]", s.settle_e_folds),
            );
        }
        c.positive(
            "frequency_response.peak_tolerance_hz",
            Some(s.peak_tolerance_hz),
        );
        if !(s.settle_check_factor.is_finite() && s.settle_check_factor <= 100.0) {
            c.push(
                "frequency_response.settle_check_factor",
                format!(
                    "is {}; must be finite and <= 100 (<= 1 disables the check)",
                    s.settle_check_factor
                ),
            );
        }
        f.drive.require_waveform(
            c,
            WaveformKind::Sine,
            "a frequency_response study drives a sine",
        );
        if f.drive.frequency.is_some() {
            c.push(
                "drive.frequency",
                "a frequency_response study sweeps the frequency: leave drive.frequency out",
            );
        }
    }
}
