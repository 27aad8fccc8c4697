//! The puff of a jet-velocity history after a step, summarised online: its peak, and
//! the extremes before and after it. Shared by the step-response (Fig. 5) and
//! Helmholtz-threshold (Fig. 6) studies, whose oscillation criterion it evaluates.

use serde::Serialize;

/// Online summary of a jet-velocity history: the peak, and the extremes before and
/// after it, without storing the history.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PuffTracker {
    /// Largest Ū so far, m/s.
    pub peak: f64,
    /// Its time, s.
    pub peak_time: f64,
    /// Smallest Ū before the peak (the step's dip), m/s.
    pub min_before: f64,
    /// Smallest Ū after the peak, m/s.
    pub min_after: f64,
    /// Its time, s.
    pub min_after_time: f64,
}

impl PuffTracker {
    /// At rest at t = 0.
    pub fn new() -> Self {
        PuffTracker {
            peak: 0.0,
            peak_time: 0.0,
            min_before: 0.0,
            min_after: f64::INFINITY,
            min_after_time: f64::NAN,
        }
    }

    /// Takes the next sample (times increasing).
    pub fn push(&mut self, time: f64, u: f64) {
        if u > self.peak {
            // A new peak: everything seen so far was before it.
            self.min_before = self.min_before.min(self.min_after);
            self.peak = u;
            self.peak_time = time;
            self.min_after = f64::INFINITY;
            self.min_after_time = f64::NAN;
        } else if u < self.min_after {
            self.min_after = u;
            self.min_after_time = time;
        }
    }

    /// Inflow after the peak as a fraction of the peak, −min_{t>t_peak} Ū / Ū_max
    /// (≤ 0 when Ū stays positive).
    pub fn inflow_ratio(&self) -> f64 {
        -self.min_after / self.peak
    }

    /// The Helmholtz-oscillation criterion: min_{t>t_peak} Ū < −ε·Ū_max.
    pub fn oscillates(&self, criterion: f64) -> bool {
        self.peak > 0.0 && self.inflow_ratio() > criterion
    }
}

impl Default for PuffTracker {
    fn default() -> Self {
        PuffTracker::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_dip_before_the_peak_is_not_an_oscillation() {
        let mut p = PuffTracker::new();
        // Step dip, a tiny early maximum, more dip, then the puff and its decay.
        for (i, u) in [0.0, -1e-3, 1e-4, -5e-4, 0.5, 1.0, 0.6, 0.1, 1e-6]
            .iter()
            .enumerate()
        {
            p.push(i as f64, *u);
        }
        assert_eq!((p.peak, p.peak_time), (1.0, 5.0));
        assert_eq!(p.min_before, -1e-3);
        assert_eq!(p.min_after, 1e-6);
        assert!(!p.oscillates(1e-9));
        p.push(9.0, -2e-3);
        assert!(p.oscillates(1e-3) && !p.oscillates(3e-3));
        assert_eq!(p.min_after_time, 9.0);
    }
}
