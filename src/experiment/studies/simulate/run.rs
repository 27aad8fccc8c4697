//! The time loop of a `simulate` study: steps the coupled actuator for the requested
//! duration (or until periodic), keeps an evenly decimated time series of bounded
//! size, the last period at every step with the outlet profile at the export
//! samples, and (given a [`BudgetMeter`]) the energy budget of the run and of each
//! period with the PZT's peak charge and current.

use crate::analysis::energy_budget::{BudgetMeter, EnergyBudget};
use crate::analysis::periodic::PeakSettling;
use crate::error::ModelError;
use crate::model::actuator::{Actuator, Sample};
use crate::model::drive::Waveform;

/// How long to run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Duration {
    /// A fixed number of steps.
    Steps(u64),
    /// Whole periods of `steps` steps each.
    Cycles {
        /// Periods.
        count: u32,
        /// Steps per period.
        steps: u64,
    },
    /// Until the peak Ū settles (relative change < `tolerance` for
    /// [`PeakSettling::CALM_PERIODS`] periods), at most `max` periods.
    UntilPeriodic {
        /// Steps per period.
        steps: u64,
        /// Relative tolerance.
        tolerance: f64,
        /// Most periods.
        max: u32,
    },
}

/// The last period, at every step (both ends included).
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct LastCycle {
    /// Times, s.
    pub times: Vec<f64>,
    /// Ū, m/s.
    pub jet_velocity: Vec<f64>,
    /// Indices into `times` of the export samples.
    pub export_indices: Vec<usize>,
    /// Outlet profile u₂(r) at each export sample, m/s.
    pub profiles: Vec<Vec<f64>>,
}

/// What a run produced.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct Run {
    /// Evenly decimated samples from t = 0 (the initial state first).
    pub series: Vec<Sample>,
    /// Steps taken.
    pub steps: u64,
    /// Whole periods run (0 for a drive without a period).
    pub cycles: u32,
    /// Peak Ū of each period.
    pub cycle_peaks: Vec<f64>,
    /// Whether the periodic criterion was met (until-periodic runs).
    pub converged: Option<bool>,
    /// The last period (periodic drives).
    pub last_cycle: Option<LastCycle>,
    /// Orifice radii of the profiles, m.
    pub radii: Vec<f64>,
    /// The energy budget of the whole run from rest (with a meter).
    pub energy: Option<EnergyBudget>,
    /// The energy budget of each period (periodic drives, with a meter).
    pub period_energy: Vec<PeriodEnergy>,
}

/// One period's energies and the PZT's electrical extremes over it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PeriodEnergy {
    /// The budget of the period, J.
    pub budget: EnergyBudget,
    /// Largest |Q| over the period, C.
    pub peak_charge: f64,
    /// Largest |I| (step-mean current) over the period, A.
    pub peak_current: f64,
    /// RMS of the step-mean current over the period, A.
    pub rms_current: f64,
}

/// Where every sample goes: the decimated series and the energy meter.
struct Sinks<'m> {
    series: Decimated,
    meter: Option<&'m mut BudgetMeter>,
    /// Since the period began: largest |Q|, |I| and Σ I², and the budget at its start.
    peak_charge: f64,
    peak_current: f64,
    current_squares: f64,
    start: EnergyBudget,
}

impl Sinks<'_> {
    fn push(&mut self, index: u64, actuator: &Actuator) {
        let s = actuator.sample();
        self.series.push(index, s);
        if let Some(m) = self.meter.as_deref_mut() {
            m.observe(s, actuator);
            self.peak_charge = self.peak_charge.max(m.charge().abs());
            self.peak_current = self.peak_current.max(m.current().abs());
            self.current_squares += m.current() * m.current();
        }
    }

    /// Ends a period of `steps` steps: its energies, and the next one's start.
    fn period(&mut self, steps: u64) -> Option<PeriodEnergy> {
        let m = self.meter.as_deref()?;
        let now = m.budget();
        let out = PeriodEnergy {
            budget: now.since(&self.start),
            peak_charge: self.peak_charge,
            peak_current: self.peak_current,
            rms_current: (self.current_squares / steps.max(1) as f64).sqrt(),
        };
        self.start = now;
        (self.peak_charge, self.peak_current, self.current_squares) = (0.0, 0.0, 0.0);
        Some(out)
    }
}

/// A series that keeps at most `2·max` evenly spaced samples: when full, every
/// second sample is dropped and the stride doubles.
struct Decimated {
    max: usize,
    stride: u64,
    samples: Vec<Sample>,
}

impl Decimated {
    fn push(&mut self, index: u64, s: &Sample) {
        if !index.is_multiple_of(self.stride) {
            return;
        }
        self.samples.push(*s);
        if self.samples.len() >= 2 * self.max {
            let kept = self.samples.iter().step_by(2).copied().collect();
            self.samples = kept;
            self.stride *= 2;
        }
    }
}

/// Outlet profile of the orifice's inlet profile by Eq. 10 applied pointwise,
/// u₂(r) = (ρ_c/ρ_a)·u₁(r) + b: the density-rate term b is uniform over the section,
/// and recovered from the means as b = Ū − (ρ_c/ρ_a)·Ū₁, so the profile's mean is the
/// jet velocity the actuator reports.
fn outlet_profile(actuator: &Actuator, s: &Sample) -> Vec<f64> {
    let Some(orifice) = actuator.orifice() else {
        return vec![];
    };
    let a = s.cavity_density / actuator.device().air.ambient_density;
    let b = s.jet_velocity - a * s.inlet_velocity;
    let mut profile = orifice.profile();
    profile.iter_mut().for_each(|u| *u = a * *u + b);
    profile
}

/// Export sample k of `n` in a period of `steps` steps: step round(k·steps/(n−1)).
fn export_steps(steps: u64, n: usize) -> Vec<u64> {
    let last = (n - 1) as f64;
    let mut v: Vec<u64> = (0..n)
        .map(|k| (k as f64 * steps as f64 / last).round() as u64)
        .collect();
    v.dedup();
    v
}

/// Runs `actuator` under `drive`, feeding every sample to `meter` if given (built for
/// this actuator at rest); `cancelled` is polled once per period (or every 10 000
/// steps).
pub fn run(
    actuator: &mut Actuator,
    drive: &Waveform,
    duration: Duration,
    (max_points, cfd_samples): (usize, usize),
    meter: Option<&mut BudgetMeter>,
    cancelled: &dyn Fn() -> bool,
) -> Result<Run, ModelError> {
    drive.validate()?;
    let mut series = Decimated {
        max: max_points.max(2) / 2,
        stride: 1,
        samples: vec![],
    };
    let mut out = Run {
        radii: actuator.orifice().map_or(vec![], |o| o.radii().to_vec()),
        ..Run::default()
    };
    series.push(0, &actuator.sample().clone());
    let start = meter.as_deref().map(|m| m.budget()).unwrap_or_default();
    let mut sinks = Sinks {
        series,
        meter,
        peak_charge: 0.0,
        peak_current: 0.0,
        current_squares: 0.0,
        start,
    };
    let (period_steps, max_cycles, settling) = match duration {
        Duration::Steps(n) => {
            for i in 1..=n {
                actuator.step(drive)?;
                sinks.push(i, actuator);
                if i.is_multiple_of(10_000) && cancelled() {
                    break;
                }
            }
            out.steps = n;
            out.energy = sinks.meter.as_deref().map(|m| m.budget());
            out.series = sinks.series.samples;
            return Ok(out);
        }
        Duration::Cycles { count, steps } => (steps, count, None),
        Duration::UntilPeriodic {
            steps,
            tolerance,
            max,
        } => (steps, max, Some(PeakSettling::new(tolerance))),
    };
    let index = run_cycles(
        actuator,
        drive,
        (period_steps, max_cycles, settling),
        cfd_samples,
        cancelled,
        &mut sinks,
        &mut out,
    )?;
    out.steps = index;
    out.energy = sinks.meter.as_deref().map(|m| m.budget());
    out.series = sinks.series.samples;
    Ok(out)
}

/// Whole periods of `period_steps` steps, at most `max_cycles`, stopping early when
/// `settling` is met; returns the steps taken.
fn run_cycles(
    actuator: &mut Actuator,
    drive: &Waveform,
    (period_steps, max_cycles, settling): (u64, u32, Option<PeakSettling>),
    cfd_samples: usize,
    cancelled: &dyn Fn() -> bool,
    sinks: &mut Sinks<'_>,
    out: &mut Run,
) -> Result<u64, ModelError> {
    let mut settling = settling;
    let exports = export_steps(period_steps, cfd_samples);
    let mut index = 0u64;
    for _ in 0..max_cycles {
        let mut cycle = LastCycle::default();
        let mut next_export = 0;
        let mut peak = f64::NEG_INFINITY;
        for k in 0..=period_steps {
            if k > 0 {
                actuator.step(drive)?;
                index += 1;
                sinks.push(index, actuator);
            }
            let s = *actuator.sample();
            peak = peak.max(s.jet_velocity);
            cycle.times.push(s.time);
            cycle.jet_velocity.push(s.jet_velocity);
            if exports.get(next_export) == Some(&k) {
                cycle.export_indices.push(cycle.times.len() - 1);
                cycle.profiles.push(outlet_profile(actuator, &s));
                next_export += 1;
            }
        }
        out.cycles += 1;
        out.cycle_peaks.push(peak);
        out.period_energy.extend(sinks.period(period_steps));
        out.last_cycle = Some(cycle);
        if let Some(criterion) = settling.as_mut()
            && criterion.push(peak)
        {
            out.converged = Some(true);
            break;
        }
        if cancelled() {
            break;
        }
    }
    if settling.is_some() && out.converged.is_none() {
        out.converged = Some(false);
    }
    Ok(index)
}
