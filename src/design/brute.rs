//! Brute force over a dense log-grid: the independent check of the GP.
//!
//! The same analytic model, but evaluated with the physical formulas of `theory.rs`
//! ([`DesignProblem::evaluate`]) and the physical form of every requirement, never with
//! the GP's exponents. A grid of `points_per_axis` log-spaced values per free variable
//! covers the fabrication box; the best feasible point becomes the centre of a box
//! `shrink` times narrower, clipped to the original one, and the search repeats for
//! `levels` levels. The grid is dense (points_per_axis⁵ points per level), so it does
//! not rely on convexity to find the neighbourhood of the optimum; the zoom only buys
//! the last digits.

use crate::design::DesignError;
use crate::design::problem::{DESIGN_VARIABLES, DesignProblem, DesignVector, VARIABLE_NAMES};
use rayon::prelude::*;

/// Grid and zoom settings.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BruteForceSettings {
    /// Log-spaced points per free variable and level.
    pub points_per_axis: usize,
    /// Zoom levels.
    pub levels: usize,
    /// Box width ratio between two levels.
    pub shrink: f64,
}

/// The best grid point.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct BruteForceResult {
    /// The sizes.
    pub design: DesignVector,
    /// Its velocity estimate, m/s.
    pub velocity: f64,
    /// Designs evaluated.
    pub evaluations: u64,
    /// Grid spacing of the last level, relative (Δ ln x of the widest free axis).
    pub final_spacing: f64,
}

/// Relative slack on the requirements when checking a grid point (round-off only).
const FEASIBILITY_SLACK: f64 = 1e-12;

/// Searches the fabrication box of `problem` on a zooming log-grid.
pub fn brute_force(
    problem: &DesignProblem,
    settings: &BruteForceSettings,
) -> Result<BruteForceResult, DesignError> {
    let r = &problem.requirements;
    let n = settings.points_per_axis;
    if n < 2 || settings.levels == 0 || !(settings.shrink > 0.0 && settings.shrink < 1.0) {
        return Err(DesignError::BruteForce(format!(
            "need points_per_axis >= 2, levels >= 1 and 0 < shrink < 1 (got {n}, {}, {})",
            settings.levels, settings.shrink
        )));
    }
    // The original box in ln x.
    let mut outer = [(0.0, 0.0); DESIGN_VARIABLES];
    for i in 0..DESIGN_VARIABLES {
        outer[i] = match (r.fixed[i], r.bounds.lower[i], r.bounds.upper[i]) {
            (Some(v), _, _) => (v.ln(), v.ln()),
            (None, Some(lo), Some(hi)) => (lo.ln(), hi.ln()),
            _ => {
                return Err(DesignError::BruteForce(format!(
                    "{} needs both fabrication bounds (or a fixed value) for a grid search",
                    VARIABLE_NAMES[i]
                )));
            }
        };
    }
    let mut current = outer;
    let mut best: Option<(f64, [f64; DESIGN_VARIABLES])> = None;
    let mut evaluations = 0u64;
    let mut spacing = 0.0;
    for _ in 0..settings.levels {
        let axes: Vec<Vec<f64>> = current
            .iter()
            .map(|&(lo, hi)| {
                if hi - lo <= 0.0 {
                    vec![lo]
                } else {
                    (0..n)
                        .map(|k| lo + (hi - lo) * k as f64 / (n - 1) as f64)
                        .collect()
                }
            })
            .collect();
        spacing = current
            .iter()
            .map(|(lo, hi)| (hi - lo) / (n - 1) as f64)
            .fold(0.0, f64::max);
        let total: usize = axes.iter().map(Vec::len).product();
        evaluations += total as u64;
        let level_best = (0..total)
            .into_par_iter()
            .filter_map(|mut k| {
                let mut y = [0.0; DESIGN_VARIABLES];
                for (i, axis) in axes.iter().enumerate() {
                    y[i] = axis[k % axis.len()];
                    k /= axis.len();
                }
                let x = y.map(f64::exp);
                let perf = problem.evaluate(&DesignVector::from_slice(&x)).ok()?;
                (perf.velocity.is_finite() && problem.is_feasible(&perf, FEASIBILITY_SLACK))
                    .then_some((perf.velocity, y))
            })
            .reduce_with(|a, b| if b.0 > a.0 { b } else { a });
        if let Some(candidate) = level_best
            && best.is_none_or(|b| candidate.0 > b.0)
        {
            best = Some(candidate);
        }
        let Some((_, centre)) = best else {
            return Err(DesignError::BruteForce(
                "no grid point meets every requirement".into(),
            ));
        };
        for i in 0..DESIGN_VARIABLES {
            let (olo, ohi) = outer[i];
            let half = 0.5 * settings.shrink * (current[i].1 - current[i].0);
            let lo = (centre[i] - half).max(olo);
            let hi = (centre[i] + half).min(ohi);
            current[i] = (lo, hi);
        }
    }
    let (velocity, y) = best.ok_or_else(|| DesignError::BruteForce("no feasible point".into()))?;
    Ok(BruteForceResult {
        design: DesignVector::from_slice(&y.map(f64::exp)),
        velocity,
        evaluations,
        final_spacing: spacing,
    })
}
