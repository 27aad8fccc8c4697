//! Brute force over a dense log-grid: the independent check of the GP.
//!
//! The same analytic model, but evaluated with the physical formulas of `theory.rs`
//! ([`DesignProblem::evaluate`]) and the physical form of every requirement, never with
//! the GP's exponents. A grid of `points_per_axis` log-spaced values per free variable
//! covers the fabrication box (points_per_axis⁵ designs). The next level's box is the
//! bounding box of every feasible grid point whose velocity is within a margin τ of the
//! best one, U ≥ U_best·e^{−τ}, padded by two grid spacings and clipped to the original
//! box; τ starts at 1 (a factor e) and is multiplied by `shrink` at every level.
//!
//! Why not simply zoom around the best point: near the optimum the feasible set is a
//! thin wedge between several active constraints, and a coarse grid's best point can sit
//! far from it along a ridge where the velocity barely changes (the diaphragm radius,
//! whose sensitivity is small, is the usual one). A box that shrinks around that point
//! loses the optimum. The near-optimal set is elongated along such ridges, so its
//! bounding box keeps them; it shrinks only as fast as the margin τ.

use crate::design::DesignError;
use crate::design::problem::{
    DESIGN_VARIABLES, DesignProblem, DesignVector, FeasibilityChecks, GridRadii, GridStem, RO,
    VARIABLE_NAMES,
};
use rayon::prelude::*;

/// Grid and zoom settings.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BruteForceSettings {
    /// Log-spaced points per free variable and level.
    pub points_per_axis: usize,
    /// Zoom levels.
    pub levels: usize,
    /// Ratio of the near-optimal margin τ between two levels (τ₀ = 1).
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

/// Fraction of the box width added on each side of the near-optimal set (at least two
/// grid spacings): room for the thin wedge at the optimum that the grid may not sample.
const PAD_FRACTION: f64 = 0.2;

/// Relative slack on the requirements when checking a grid point (round-off only).
const FEASIBILITY_SLACK: f64 = 1e-12;

/// A box in ln x: (low, high) per design variable.
type LogBox = [(f64, f64); DESIGN_VARIABLES];

/// A feasible grid point: its velocity and ln x.
type Point = (f64, [f64; DESIGN_VARIABLES]);

/// Grid points between two reads of a cancellable search's stop request (a few ms).
const POLL_POINTS: usize = 4096;

/// Searches the fabrication box of `problem` on a zooming log-grid.
pub fn brute_force(
    problem: &DesignProblem,
    settings: &BruteForceSettings,
) -> Result<BruteForceResult, DesignError> {
    brute_force_cancellable(problem, settings, &|| false)
}

/// [`brute_force`], reading `stop` every `POLL_POINTS` grid points: when it says
/// true the search ends with [`DesignError::Cancelled`].
pub fn brute_force_cancellable(
    problem: &DesignProblem,
    settings: &BruteForceSettings,
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<BruteForceResult, DesignError> {
    let n = settings.points_per_axis;
    if n < 2 || settings.levels == 0 || !(settings.shrink > 0.0 && settings.shrink < 1.0) {
        return Err(DesignError::BruteForce(format!(
            "need points_per_axis >= 2, levels >= 1 and 0 < shrink < 1 (got {n}, {}, {})",
            settings.levels, settings.shrink
        )));
    }
    let outer = outer_box(problem)?;
    let mut current = outer;
    let mut best: Option<Point> = None;
    let mut evaluations = 0u64;
    let mut spacing = 0.0;
    let mut margin: f64 = 1.0;
    for _ in 0..settings.levels {
        let axes = grid_axes(&current, n);
        spacing = current
            .iter()
            .map(|(lo, hi)| (hi - lo) / (n - 1) as f64)
            .fold(0.0, f64::max);
        let total: usize = axes.iter().map(Vec::len).product();
        evaluations += total as u64;
        let feasible = feasible_points(problem, &axes, total, stop)?;
        if let Some(candidate) = feasible
            .iter()
            .copied()
            .reduce(|a, b| if b.0 > a.0 { b } else { a })
            && best.is_none_or(|b| candidate.0 > b.0)
        {
            best = Some(candidate);
        }
        let Some(best) = best else {
            return Err(DesignError::BruteForce(
                "no grid point meets every requirement".into(),
            ));
        };
        current = zoomed(&current, &outer, &feasible, best, margin, n);
        margin *= settings.shrink;
    }
    let (velocity, y) = best.ok_or_else(|| DesignError::BruteForce("no feasible point".into()))?;
    Ok(BruteForceResult {
        design: DesignVector::from_slice(&y.map(f64::exp)),
        velocity,
        evaluations,
        final_spacing: spacing,
    })
}

/// The original box in ln x: the fabrication bounds, or a fixed value's point.
fn outer_box(problem: &DesignProblem) -> Result<LogBox, DesignError> {
    let r = &problem.requirements;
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
    Ok(outer)
}

/// `n` evenly spaced values of ln x per axis of the box (one on a degenerate axis).
fn grid_axes(current: &LogBox, n: usize) -> Vec<Vec<f64>> {
    current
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
        .collect()
}

/// Every grid point that meets the requirements, on all cores, in grid order.
///
/// The orifice radius is the grid's fastest axis: the points are walked as one stem per
/// combination of the other four sizes ([`DesignProblem::stem`]: the plate laws, the
/// pressure jump, Eqs. 20 and 27) completed at every radius of the axis, with the
/// radius-only factors of the formulas taken once per axis ([`GridRadii`]): the same
/// numbers as a full evaluation of each point. The requirements that only the radius
/// decides are checked once per radius, at the first stem; a radius that fails one is
/// not evaluated in any stem. Those that only the stem decides are checked at its first
/// point that evaluates ([`FeasibilityChecks`]); if one fails, no radius of the stem is
/// feasible and the rest are skipped.
fn feasible_points(
    problem: &DesignProblem,
    axes: &[Vec<f64>],
    total: usize,
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<Vec<Point>, DesignError> {
    let stopped = std::sync::atomic::AtomicBool::new(false);
    let relaxed = std::sync::atomic::Ordering::Relaxed;
    let sizes: Vec<Vec<f64>> = axes
        .iter()
        .map(|axis| axis.iter().map(|y| y.exp()).collect())
        .collect();
    let radius_logs = &axes[RO];
    let radii = GridRadii::new(problem, &sizes[RO]);
    let checks = FeasibilityChecks::new(problem, FEASIBILITY_SLACK);
    let radii_met = checks.radii_met(&first_stem(problem, &sizes, &radii));
    let per_stem = radii.len();
    // Stems between two reads of the stop request: about POLL_POINTS grid points.
    let poll_stems = (POLL_POINTS / per_stem).max(1);
    let points = (0..total / per_stem)
        .into_par_iter()
        .flat_map_iter(|stem_index| {
            let mut points = Vec::new();
            if stopped.load(relaxed) || (stem_index.is_multiple_of(poll_stems) && stop()) {
                stopped.store(true, relaxed);
                return points;
            }
            let (mut y, mut x) = ([0.0; DESIGN_VARIABLES], [0.0; DESIGN_VARIABLES]);
            let mut k = stem_index;
            for i in (0..DESIGN_VARIABLES).filter(|&i| i != RO) {
                let n = axes[i].len();
                (y[i], x[i]) = (axes[i][k % n], sizes[i][k % n]);
                k /= n;
            }
            let stem = problem.grid_stem(&DesignVector::from_slice(&x), &radii);
            let mut stem_met = None;
            for (k, &y_ro) in radius_logs.iter().enumerate() {
                if radii_met[k] == Some(false) {
                    continue;
                }
                let Ok(perf) = stem.evaluate(k) else {
                    continue;
                };
                if !*stem_met.get_or_insert_with(|| checks.stem_met(problem, &perf)) {
                    break;
                }
                if perf.velocity.is_finite()
                    && radii_met[k].unwrap_or_else(|| checks.radius_met(problem, &perf))
                    && checks.point_met(problem, &perf)
                {
                    y[RO] = y_ro;
                    points.push((perf.velocity, y));
                }
            }
            points
        })
        .collect();
    if stopped.load(relaxed) {
        return Err(DesignError::Cancelled);
    }
    Ok(points)
}

/// The grid's first stem (every other size at its axis's first value), where the
/// radius constraints are decided for every stem.
fn first_stem<'a>(
    problem: &'a DesignProblem,
    sizes: &[Vec<f64>],
    radii: &'a GridRadii,
) -> GridStem<'a> {
    let x: Vec<f64> = sizes.iter().map(|axis| axis[0]).collect();
    problem.grid_stem(&DesignVector::from_slice(&x), radii)
}

/// The next level's box: around the points within e^−margin of the best, padded,
/// inside the original box.
fn zoomed(
    current: &LogBox,
    outer: &LogBox,
    feasible: &[Point],
    (u_best, centre): Point,
    margin: f64,
    n: usize,
) -> LogBox {
    let threshold = u_best * (-margin).exp();
    let mut lo = centre;
    let mut hi = centre;
    for (u, y) in feasible {
        if *u >= threshold {
            for i in 0..DESIGN_VARIABLES {
                lo[i] = lo[i].min(y[i]);
                hi[i] = hi[i].max(y[i]);
            }
        }
    }
    let mut next = *current;
    for i in 0..DESIGN_VARIABLES {
        let (olo, ohi) = outer[i];
        let width = current[i].1 - current[i].0;
        let pad = (2.0 * width / (n - 1) as f64).max(PAD_FRACTION * width);
        next[i] = ((lo[i] - pad).max(olo), (hi[i] + pad).min(ohi));
    }
    next
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::problem::flight_problem;

    /// The grid walked point by point with a full evaluation each, as it was written first.
    fn feasible_points_one_by_one(
        problem: &DesignProblem,
        axes: &[Vec<f64>],
        total: usize,
    ) -> Vec<Point> {
        (0..total)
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
            .collect()
    }

    #[test]
    fn stems_find_the_points_a_full_evaluation_of_each_finds() {
        let problem = flight_problem();
        let outer = outer_box(&problem).expect("box");
        // The whole fabrication box, most of its points infeasible, then the boxes the
        // search zooms to, where the requirements that decide are the active ones.
        for n in [5, 7] {
            let (mut current, mut margin) = (outer, 1.0);
            for level in 0..4 {
                let axes = grid_axes(&current, n);
                let total = axes.iter().map(Vec::len).product();
                let by_stems = feasible_points(&problem, &axes, total, &|| false).expect("grid");
                let one_by_one = feasible_points_one_by_one(&problem, &axes, total);
                let at = format!("n = {n}, level {level}");
                assert!(!one_by_one.is_empty(), "{at}: no feasible point to compare");
                // Debug prints each f64's shortest round-trip form: equal strings, equal bits.
                assert_eq!(format!("{by_stems:?}"), format!("{one_by_one:?}"), "{at}");
                let best = one_by_one
                    .iter()
                    .copied()
                    .reduce(|a, b| if b.0 > a.0 { b } else { a })
                    .expect("best");
                current = zoomed(&current, &outer, &one_by_one, best, margin, n);
                margin *= 0.5;
            }
        }
    }

    #[test]
    fn a_grid_stem_is_the_full_evaluation_bit_for_bit_and_error_for_error() {
        let problem = flight_problem();
        let outer = outer_box(&problem).expect("box");
        // Beyond the box on every side, and radii no formula accepts: the full path.
        let wide = outer.map(|(lo, hi)| (lo - 3.0, hi + 3.0));
        let axes = grid_axes(&wide, 6);
        let mut radii: Vec<f64> = axes[RO].iter().map(|y| y.exp()).collect();
        radii.extend([0.0, -1.0, f64::NAN, f64::INFINITY, f64::MAX]);
        let grid = GridRadii::new(&problem, &radii);
        let (mut ok, mut failed) = (0, 0);
        for stem_index in 0..axes.iter().skip(1).map(Vec::len).product() {
            let mut x = [0.0; DESIGN_VARIABLES];
            let mut k = stem_index;
            for i in 1..DESIGN_VARIABLES {
                x[i] = axes[i][k % axes[i].len()].exp();
                k /= axes[i].len();
            }
            let design = DesignVector::from_slice(&x);
            let plate = problem
                .laws
                .predict(design.diaphragm_radius, design.diaphragm_thickness);
            let stem = problem.grid_stem(&design, &grid);
            for (k, &ro) in radii.iter().enumerate() {
                let full = DesignVector {
                    orifice_radius: ro,
                    ..design
                };
                let expected = problem.evaluate_with_plate(&full, &plate);
                let got = stem.evaluate(k);
                assert_eq!(format!("{got:?}"), format!("{expected:?}"), "{full:?}");
                if got.is_ok() { ok += 1 } else { failed += 1 }
            }
        }
        assert!(
            ok > 1000 && failed > 1000,
            "{ok} evaluated, {failed} failed"
        );
    }

    #[test]
    fn a_stem_raises_the_error_the_full_evaluation_meets_first() {
        use crate::design::plate_law::PlateResponse;
        use crate::error::ModelError;
        let problem = flight_problem();
        let centre = outer_box(&problem)
            .expect("box")
            .map(|(lo, hi)| (0.5 * (lo + hi)).exp());
        let x = DesignVector::from_slice(&centre);
        let plate = problem
            .laws
            .predict(x.diaphragm_radius, x.diaphragm_thickness);
        let failing =
            |x: &DesignVector, plate: &PlateResponse| match problem.evaluate_with_plate(x, plate) {
                Err(ModelError::InvalidParameter { name, .. }) => name,
                other => panic!("{other:?}"),
            };
        // A plate that deflects beyond the cavity height: Eq. 29 fails in the stem …
        let soft = PlateResponse {
            mean_deflection_per_field: 1e3,
            mean_deflection_per_pressure: 0.0,
            ..plate
        };
        assert_eq!(failing(&x, &soft), "mean_deflection");
        // … and is raised after the orifice's formulas, which the radius fails first;
        let bad_radius = DesignVector {
            orifice_radius: -1.0,
            ..x
        };
        assert_eq!(failing(&bad_radius, &soft), "orifice_radius");
        // the cavity volume, before either.
        let bad_height = DesignVector {
            cavity_height: -1.0,
            ..bad_radius
        };
        assert_eq!(failing(&bad_height, &soft), "cavity_height");
        // A stem completed at another radius is that design's full evaluation.
        let stem = problem.stem(&bad_radius, &plate);
        assert_eq!(
            problem.evaluate_stem(&stem, x.orifice_radius),
            problem.evaluate_with_plate(&x, &plate)
        );
        assert!(problem.evaluate_stem(&stem, x.orifice_radius).is_ok());
    }
}
