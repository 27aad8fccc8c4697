//! Periodic steady state of a sinusoidally driven actuator.
//!
//! Runs the coupled model one drive period at a time and stops when the per-period
//! peak of the jet velocity changes by less than a relative tolerance between
//! consecutive periods (three in a row): the settling time then adapts to the slowest
//! transient actually present (a lightly damped Helmholtz mode at a large orifice, the
//! heavily damped plate at a small one) instead of a fixed worst-case guess.
//! [`PeakSettling`] is that criterion on its own, for any sequence of per-period peaks
//! (the cycle metrics of a recorded series use it too).

use crate::error::Result;
use crate::model::actuator::{Actuator, Sample, SimulationConfig};
use crate::model::device::Device;
use crate::model::drive::Waveform;

/// Peaks over the last simulated period.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PeriodicPeaks {
    /// Largest jet velocity Ū, m/s.
    pub jet_max: f64,
    /// Smallest jet velocity Ū, m/s (negative: inflow).
    pub jet_min: f64,
    /// Largest rate of swept volume, m³/s.
    pub volume_rate_max: f64,
    /// Largest centre deflection, m.
    pub centre_deflection_max: f64,
    /// Periods simulated.
    pub periods: usize,
    /// True if the tolerance was met before `max_periods`.
    pub converged: bool,
}

/// The periodic-steady-state criterion: the per-period peak changes by less than a
/// relative tolerance for [`PeakSettling::CALM_PERIODS`] consecutive periods.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakSettling {
    tolerance: f64,
    last: f64,
    calm: usize,
}

impl PeakSettling {
    /// Consecutive calm periods that make a steady state.
    pub const CALM_PERIODS: usize = 3;

    /// A criterion with relative tolerance `tolerance` and no period seen yet.
    pub fn new(tolerance: f64) -> Self {
        PeakSettling {
            tolerance,
            last: f64::NAN,
            calm: 0,
        }
    }

    /// Feeds the peak of the period just completed; true once settled.
    pub fn push(&mut self, peak: f64) -> bool {
        let change = (peak - self.last).abs() / peak.abs().max(f64::MIN_POSITIVE);
        self.calm = if change < self.tolerance {
            self.calm + 1
        } else {
            0
        };
        self.last = peak;
        self.calm >= Self::CALM_PERIODS
    }
}

/// Drives `device` with a sine of `amplitude` V at `frequency` Hz until periodic.
/// `stop` is polled during the run ([`Actuator::run_cancellable`]).
pub fn periodic_peaks(
    device: &Device,
    config: SimulationConfig,
    amplitude: f64,
    frequency: f64,
    tolerance: f64,
    max_periods: usize,
    stop: &dyn Fn() -> bool,
) -> Result<PeriodicPeaks> {
    let mut actuator = Actuator::new(device.clone(), config)?;
    let drive = Waveform::Sine {
        amplitude,
        frequency,
    };
    let period = 1.0 / frequency;
    let mut settling = PeakSettling::new(tolerance);
    let mut peaks = PeriodicPeaks {
        jet_max: f64::NEG_INFINITY,
        jet_min: f64::INFINITY,
        volume_rate_max: f64::NEG_INFINITY,
        centre_deflection_max: f64::NEG_INFINITY,
        periods: 0,
        converged: false,
    };
    for k in 1..=max_periods {
        let mut p = PeriodicPeaks {
            periods: k,
            ..peaks
        };
        p.jet_max = f64::NEG_INFINITY;
        p.jet_min = f64::INFINITY;
        p.volume_rate_max = f64::NEG_INFINITY;
        p.centre_deflection_max = f64::NEG_INFINITY;
        actuator.run_cancellable(
            &drive,
            k as f64 * period,
            &mut |s: &Sample, _: &Actuator| {
                p.jet_max = p.jet_max.max(s.jet_velocity);
                p.jet_min = p.jet_min.min(s.jet_velocity);
                p.volume_rate_max = p.volume_rate_max.max(s.swept_volume_rate);
                p.centre_deflection_max = p.centre_deflection_max.max(s.centre_deflection);
            },
            stop,
        )?;
        let settled = settling.push(p.jet_max);
        peaks = p;
        if settled {
            peaks.converged = true;
            break;
        }
    }
    Ok(peaks)
}
