//! The simulated Helmholtz threshold of a design: the orifice radius R_th above which
//! the coupled model draws air in after the puff, for the design's other sizes.
//!
//! The inflow margin m(R) = min Ū after the peak / Ū_peak + ε (ε the no-inflow
//! criterion) of a full run at orifice radius R is positive below the threshold and
//! negative above it (the Fig. 6 criterion). The threshold is bracketed from a guess
//! by steps in ln R that double, then found by false position with the Illinois
//! modification, to `RADIUS_TOLERANCE` in ln R. The radius reported is the bracket's
//! no-inflow end, so a design at or below it has no inflow.
//!
//! The GP's estimate of the threshold is Eq. 20/32, where ζ = 1; the simulated damping
//! ratio ζ_sim = ζ·(R_th/R_o)³ is the linear ζ rescaled so that the coupled model's
//! onset is ζ_sim = 1, and the requirement ζ ≥ ζ_min becomes ζ_sim ≥ ζ_min: no inflow in
//! simulation for ζ_min = 1, the same margin against the simulated onset as the GP
//! keeps against Eq. 20 otherwise.

use super::Counter;
use crate::design::problem::{DesignProblem, DesignVector, RO};
use crate::design::verify::{Extent, RunOptions, SimulationSettings, run_design};
use crate::error::Result;

/// Relative precision (in ln R) of the threshold.
pub const RADIUS_TOLERANCE: f64 = 1e-4;

/// First bracketing step in ln R from the guess; it doubles until the margin changes
/// sign.
const FIRST_STEP: f64 = 0.02;

/// Largest excursion of the bracket from the guess in ln R (a factor e^1.5 = 4.5).
const MAX_EXCURSION: f64 = 1.5;

/// Most runs of the false-position stage.
const MAX_REFINEMENTS: usize = 40;

/// Most runs of the bracketing stage: one per step FIRST_STEP·2^k, the last one clipped
/// to MAX_EXCURSION (8 with the constants above).
const MAX_BRACKETING_RUNS: usize = {
    let mut runs = 1;
    let mut step = FIRST_STEP;
    while step < MAX_EXCURSION {
        step = (2.0 * step).min(MAX_EXCURSION);
        runs += 1;
    }
    runs
};

/// Most coupled runs of one [`threshold`] search: the guess, the bracketing and the
/// false-position stage (49 with the constants above).
pub const MAX_RUNS: usize = 1 + MAX_BRACKETING_RUNS + MAX_REFINEMENTS;

/// A simulated Helmholtz threshold.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Threshold {
    /// The largest radius known to draw no air in, m (the bracket's no-inflow end).
    pub radius: f64,
    /// The smallest radius known to draw air in, m (None: none found within the
    /// bracket's reach, and `radius` is only a lower bound of the threshold).
    pub inflow_radius: Option<f64>,
    /// Runs it took.
    pub runs: usize,
}

impl Threshold {
    /// Whether the onset was bracketed.
    pub fn found(&self) -> bool {
        self.inflow_radius.is_some()
    }
}

/// m(R) = min Ū after the peak / Ū_peak + ε at orifice radius e^y.
fn margin(
    problem: &DesignProblem,
    design: &DesignVector,
    settings: &SimulationSettings,
    criterion: f64,
    y: f64,
    counter: &Counter,
) -> Result<f64> {
    let mut x = design.to_array();
    x[RO] = y.exp();
    let x = DesignVector::from_slice(&x);
    let grid = settings.grid(problem, &x)?;
    let options = RunOptions {
        extent: Extent::Full,
        trace_points: 2,
        permittivity: None,
    };
    counter.add(1);
    let run = run_design(problem, &x, &grid, settings, &options)?;
    Ok(run.inflow_ratio() + criterion)
}

/// The threshold radius for `design`'s other sizes (its own R_o is ignored), from the
/// guess `guess` (m).
// A little over 80 lines: bracket and bisection of the simulated threshold together.
pub fn threshold(
    problem: &DesignProblem,
    design: &DesignVector,
    settings: &SimulationSettings,
    criterion: f64,
    guess: f64,
    counter: &Counter,
) -> Result<Threshold> {
    let runs0 = counter.get();
    let m = |y: f64| margin(problem, design, settings, criterion, y, counter);
    let y0 = guess.ln();
    let m0 = m(y0)?;
    // Walk away from the guess towards the sign change: up when the guess has no inflow.
    let direction = if m0 >= 0.0 { 1.0 } else { -1.0 };
    let (mut ya, mut ma) = (y0, m0);
    let mut step = FIRST_STEP;
    let bracket = loop {
        let yb = y0 + direction * step;
        let mb = m(yb)?;
        if (mb >= 0.0) != (ma >= 0.0) {
            break Some((ya, ma, yb, mb));
        }
        (ya, ma) = (yb, mb);
        if step >= MAX_EXCURSION {
            break None;
        }
        step = (2.0 * step).min(MAX_EXCURSION);
    };
    let Some((ya, ma, yb, mb)) = bracket else {
        let runs = counter.get() - runs0;
        return Ok(if m0 >= 0.0 {
            Threshold {
                radius: ya.exp(),
                inflow_radius: None,
                runs,
            }
        } else {
            // Inflow down to the smallest radius tried: the threshold is below it.
            Threshold {
                radius: ya.exp(),
                inflow_radius: Some(ya.exp()),
                runs,
            }
        });
    };
    // (lo: no inflow, m ≥ 0; hi: inflow, m < 0)
    let ((mut lo, mut m_lo), (mut hi, mut m_hi)) = if ma >= 0.0 {
        ((ya, ma), (yb, mb))
    } else {
        ((yb, mb), (ya, ma))
    };
    let mut side = 0i8;
    for _ in 0..MAX_REFINEMENTS {
        if (hi - lo).abs() < RADIUS_TOLERANCE {
            break;
        }
        let y = (lo * m_hi - hi * m_lo) / (m_hi - m_lo);
        let y = if y.is_finite() && (y - lo) * (y - hi) < 0.0 {
            y
        } else {
            0.5 * (lo + hi)
        };
        let my = m(y)?;
        if my >= 0.0 {
            (lo, m_lo) = (y, my);
            if side == 1 {
                m_hi *= 0.5;
            }
            side = 1;
        } else {
            (hi, m_hi) = (y, my);
            if side == -1 {
                m_lo *= 0.5;
            }
            side = -1;
        }
    }
    Ok(Threshold {
        radius: lo.exp(),
        inflow_radius: Some(hi.exp()),
        runs: counter.get() - runs0,
    })
}
