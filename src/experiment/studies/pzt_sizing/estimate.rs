//! The work of the PZT-sizing study: no time stepping, only static plate solves (one
//! banded factorisation and solve each, linear in N_d), counted search by search as
//! `compute.rs` and `search.rs` make them: the sweeps, the ridges (a bracketed golden
//! section per sweep point), the twelve variants and the sensitivity rows (on their own
//! grids).

use super::{MM, UM};
use crate::experiment::estimate::{Estimate, STATIC_SOLVE_NODE_S, golden_evaluations};
use crate::experiment::spec::{ExperimentFile, PztSizingSpec, RangeSpec, SizingSearch};
use crate::model::device::Device;

/// Solves of one bracketed 1-D search over `range` (scaled by `unit`) to `tol`: the
/// coarse scan, then the golden section over two of its spacings.
fn search(range: &RangeSpec, points: usize, tol: f64, unit: f64) -> f64 {
    let spacing = (range.to - range.from) * unit / (points.max(2) - 1) as f64;
    points as f64 + golden_evaluations(2.0 * spacing, tol)
}

/// The PZT-sizing estimate.
pub fn estimate(file: &ExperimentFile, _device: &Device, spec: &PztSizingSpec) -> Estimate {
    let mut e = Estimate::default();
    e.drivers_are(&[
        "pzt_sizing.scan_points",
        "pzt_sizing.thickness_um.points",
        "pzt_sizing.radius_mm.points",
        "pzt_sizing.sensitivity_nodes",
        "grid.diaphragm_nodes",
    ]);
    let (t_tol, r_tol) = (
        spec.thickness_tolerance_um * UM,
        spec.radius_tolerance_mm * MM,
    );
    let scan = spec.scan_points;
    let best_r = search(&spec.radius_mm, scan, r_tol, MM);
    let best_t = search(&spec.thickness_um, scan, t_tol, UM);
    let (nt, nr) = (
        spec.thickness_um.points as f64,
        spec.radius_mm.points as f64,
    );
    // Joint: a golden section over t_p (bracketed by the sweep) of the best R_p.
    let joint = golden_evaluations(
        2.0 * (spec.thickness_um.to - spec.thickness_um.from) * UM / (nt - 1.0).max(1.0),
        t_tol,
    ) * best_r
        + best_r;
    let study = nt + nr + 1.0           // the sweeps at the device's own dimensions
        + 2.0 * nt * best_r             // the ridges of both metrics
        + 2.0 * nr * best_t             // the thickness ridge, both metrics
        + 4.0 * (best_t + best_r + joint) // the variants
        + 16.0; // their values and the pairs
    let per_solve = |nodes: usize| STATIC_SOLVE_NODE_S * nodes as f64;
    e.work(
        "static plate solves",
        study,
        per_solve(file.grid.diaphragm_nodes),
    );
    let headline = match spec.headline_search {
        SizingSearch::OneAtATime => best_t + best_r,
        SizingSearch::Joint => {
            scan as f64 * best_r
                + golden_evaluations(
                    2.0 * (spec.thickness_um.to - spec.thickness_um.from) * UM
                        / (scan.max(2) - 1) as f64,
                    t_tol,
                ) * best_r
                + best_r
        }
    };
    for &nodes in &spec.sensitivity_nodes {
        e.work(
            "static plate solves (grid sensitivity)",
            headline,
            per_solve(nodes),
        );
    }
    e.work(
        "static plate solves (Poisson-ratio sensitivity)",
        headline * spec.sensitivity_poisson_ratios.len() as f64,
        per_solve(file.grid.diaphragm_nodes),
    );
    let sensitivities =
        (spec.sensitivity_nodes.len() + spec.sensitivity_poisson_ratios.len()) as f64;
    e.set_progress(3.0 * nt + 2.0 * nr + 12.0 + sensitivities);
    e
}
