//! Modal analysis of the discretised plate: natural frequencies, mode shapes and the
//! critical damping of the fundamental mode.
//!
//! The lumped mass matrix M is diagonal and the stiffness K pentadiagonal, and every
//! study wants only the lowest few modes. Mode 1 alone ([`fundamental_mode`]) is found
//! by inverse iteration on the banded LDLᵀ factor of K; several modes by the dense
//! symmetric eigen-decomposition of M^{-½} K M^{-½} up to [`DENSE_MAX_NODES`] (where it
//! is ≤ 65 ms and the shipped numbers were computed with it), and above that by
//! subspace iteration on the banded factor ([`lowest_modes`], Bathe's form: Y = K⁻¹ M X,
//! then Rayleigh–Ritz on span Y with K̃ = Yᵀ M X and M̃ = Yᵀ M Y): O(N) per vector and
//! iteration, ~6 ms at the 1000-node maximum where the dense solve took ~2 s and could
//! not be interrupted. It is also more accurate there: the dense solver resolves λ₁ only
//! to ~ε·λ_max (λ_max/λ₁ ~ N⁴), the Ritz values carry no product with K and so no such
//! cancellation. The tests check the iteration against the dense solver.
//!
//! The structural damping of Eq. 1 is d·ẇ per unit area, so the modal damping of mode j
//! is c_j = d·φ_jᵀ A φ_j (A the nodal areas); the mode is critically damped when
//! c_j = 2 ω_j m_j, i.e. at d_crit = 2 ω_j m_j / (φ_jᵀ A φ_j). This is the "critical
//! level of diaphragm damping" the paper asks of a pressure-jump actuator.

use crate::error::{ModelError, Result};
use crate::model::plate::Plate;
use nalgebra::{DMatrix, SymmetricEigen};
use std::collections::VecDeque;
use std::f64::consts::PI;

/// One natural mode of the undamped plate.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// Natural frequency, Hz.
    pub frequency_hz: f64,
    /// Mode shape at the grid nodes (edge included, = 0), scaled to unit centre or
    /// unit maximum deflection, with the largest value positive.
    pub shape: Vec<f64>,
    /// Modal mass m_j = φᵀMφ for this normalisation, kg.
    pub modal_mass: f64,
    /// Structural damping d that critically damps this mode, N·s/m³.
    pub critical_damping: f64,
    /// Damping ratio ζ_j = d / d_crit at the plate's own damping.
    pub damping_ratio: f64,
}

/// Natural modes of a plate, lowest first.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalAnalysis {
    /// Node radii of the mode shapes, m.
    pub radii: Vec<f64>,
    /// The modes, ascending frequency.
    pub modes: Vec<Mode>,
}

impl ModalAnalysis {
    /// The fundamental mode.
    pub fn fundamental(&self) -> &Mode {
        &self.modes[0]
    }
}

/// Wanted modes whose shapes have settled to this (largest nodal change between two
/// iterations of unit-peak shapes) end the iteration. The Ritz values come from
/// `Yᵀ M X` and `Yᵀ M Y` (no product with K, whose cancellation would cost ε·λ_max/λ_min),
/// so the shapes' round-off floor is the banded solve's: iterating on from convergence
/// moves them by ≤ 4e-13 at the 1000-node maximum, ~1e-15 at 20 nodes (test
/// `iteration_converges_well_above_its_round_off_floor`). 1e-11 is above that floor on
/// every grid, and since the shapes contract by ρ = λ_count/λ_(p+1) ≤ 0.05 per
/// iteration, the error left at the stop is ≈ ρ·1e-11 ≤ 1e-12 in the shape and its
/// square in λ. (The former single-vector test, 1e-14 on the Rayleigh quotient xᵀKx/xᵀMx,
/// sat below that quotient's ε·λ_max/λ₁ noise and never stopped before its 500-iteration cap.)
pub const SHAPE_TOLERANCE: f64 = 1e-11;
/// Iterations before the analysis gives up: the slowest wanted mode contracts by
/// λ_count/λ_(p+1) ≤ (1/1.5)⁴ ≈ 0.2 per iteration (axisymmetric clamped-plate spectrum,
/// λ_j ∝ β_j⁴ with β_j ≈ π(j + 0.02)), so ~20 iterations suffice; 200 is a wide margin.
const MAX_ITERATIONS: usize = 200;

/// Largest grid analysed densely. Up to here the dense symmetric eigen-decomposition
/// costs ≤ 65 ms (measured at 200 nodes, `experiment::estimate` docs) and every shipped
/// file (20–100 nodes) keeps its numbers bit for bit; a degenerate extreme of the Pareto
/// front (`design_pareto`) moves with the last bits of f₁. Above it, [`lowest_modes`]:
/// ~6 ms at 1000 nodes where the dense solve took ~2 s, un-interruptible.
pub const DENSE_MAX_NODES: usize = 200;
/// Cap of [`fundamental_mode`]'s iterations (it stops earlier at its fixed point).
const INVERSE_ITERATIONS: usize = 500;
/// Longest cycle of the last bits that [`fundamental_mode`] recognises (see there): the 14
/// cycling plates of its test (Crook grids of 8–200 nodes over the PZT study's radii and
/// thicknesses, pressure-jump devices) repeat with periods 2–13, from iteration 14–25.
const LONGEST_CYCLE: usize = 16;

/// The fundamental mode alone, by inverse iteration on K φ = ω² M φ with the plate's
/// banded factorisation: O(N) per iteration, so it serves any grid. Mode 1 is positive
/// everywhere, so a uniform start is never orthogonal to it, and the iteration contracts
/// by (ω₁/ω₂)² ≈ 1/15 per step. It stops when an iteration leaves the normalised vector
/// unchanged to the last bit — its floating-point fixed point, after which every further
/// iteration is the same, so the result is that of any longer run; where the last bits
/// cycle instead — on every grid tested, 8, 20 and 100 nodes — it ran to the cap as
/// before, and it now ends as soon as the vector repeats one of the last
/// 16 iterates (`LONGEST_CYCLE`), with the iterate the cap would have ended on (below). The
/// former test, 1e-14 on the Rayleigh quotient xᵀKx/xᵀMx, stays beside it: it sits below
/// that quotient's ε·λ_max/λ₁ cancellation noise, so on most grids it is never met, but
/// dropping it changes the last digits of studies where it is.
pub fn fundamental_mode(plate: &Plate) -> Result<Mode> {
    Ok(inverse_iteration(plate)?.0)
}

/// [`fundamental_mode`] and its iteration count (as if run to the cap when the last bits
/// cycle).
fn inverse_iteration(plate: &Plate) -> Result<(Mode, usize)> {
    inverse_iteration_ending_cycles(plate, true)
}

/// [`inverse_iteration`], with the end at a cycle of the last bits (`end_cycles`) or, as
/// before it, always running to the cap (the tests' oracle).
fn inverse_iteration_ending_cycles(plate: &Plate, end_cycles: bool) -> Result<(Mode, usize)> {
    let k = plate.stiffness();
    let ldl = k.factor()?;
    let m = plate.mass();
    let mut x = vec![1.0; plate.n_free()];
    let mut kx = vec![0.0; x.len()];
    let mut lambda = f64::NAN;
    // The last iterates and their quotients, the newest first.
    let mut recent: VecDeque<(Vec<f64>, f64)> = VecDeque::with_capacity(LONGEST_CYCLE + 1);
    let mut iterations = 0;
    while iterations < INVERSE_ITERATIONS {
        iterations += 1;
        let mut y: Vec<f64> = x.iter().zip(m).map(|(x, m)| x * m).collect();
        ldl.solve_in_place(&mut y);
        let norm = y.iter().map(|v| v * v).sum::<f64>().sqrt();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(ModelError::Singular(
                "inverse iteration for plate mode 1 broke down".into(),
            ));
        }
        let next: Vec<f64> = y.into_iter().map(|v| v / norm).collect();
        let fixed = next == x;
        x = next;
        k.mul_into(&x, &mut kx);
        let xkx: f64 = x.iter().zip(&kx).map(|(a, b)| a * b).sum();
        let xmx: f64 = x.iter().zip(m).map(|(a, m)| a * a * m).sum();
        let quotient = xkx / xmx;
        // The former stop, kept so every shipped number stays bit for bit: some devices
        // meet it (the 25 mm stainless plate, the flight designs), most never do.
        let settled = (quotient - lambda).abs() <= 1e-14 * quotient.abs();
        lambda = quotient;
        if fixed || settled {
            break;
        }
        // x_t = x_{t−p}: the iteration is a function of x alone, so from here it repeats
        // the last p iterates, whose stop tests (each on a quotient and the one before it)
        // all failed; it would run to the cap and end on the iterate at the cap's phase.
        if !end_cycles {
            continue;
        }
        if let Some(j) = recent.iter().position(|(seen, _)| *seen == x) {
            let p = j + 1;
            let phase = (INVERSE_ITERATIONS - iterations) % p;
            (x, lambda) = recent
                .swap_remove_back(p - 1 - phase)
                .expect("in the window");
            iterations = INVERSE_ITERATIONS;
            break;
        }
        if recent.len() == LONGEST_CYCLE {
            recent.pop_back();
        }
        recent.push_front((x.clone(), lambda));
    }
    Ok((mode_from(plate, lambda, unit_peak(&x))?, iterations))
}

/// Computes the `count` lowest modes of `plate` (at least 1, at most the unknowns):
/// densely up to [`DENSE_MAX_NODES`] free nodes, by [`lowest_modes`] above.
pub fn modal_analysis(plate: &Plate, count: usize) -> Result<ModalAnalysis> {
    let n = plate.n_free();
    let modes = if n <= DENSE_MAX_NODES && (1..=n).contains(&count) {
        dense_modes(plate, count)
            .into_iter()
            .map(|(lambda, shape)| mode_from(plate, lambda, shape))
            .collect::<Result<_>>()?
    } else {
        lowest_modes(plate, count)?
    };
    Ok(ModalAnalysis {
        radii: plate.grid().nodes.clone(),
        modes,
    })
}

/// The dense analysis: M^{-½} K M^{-½} ψ = ω² ψ by nalgebra's symmetric
/// eigen-decomposition, O(N³); the `count` lowest eigenvalues and unit-peak shapes.
fn dense_modes(plate: &Plate, count: usize) -> Vec<(f64, Vec<f64>)> {
    let n = plate.n_free();
    let k = plate.stiffness();
    let inv_sqrt_m: Vec<f64> = plate.mass().iter().map(|x| 1.0 / x.sqrt()).collect();
    let s = DMatrix::from_fn(n, n, |i, j| k.get(i, j) * inv_sqrt_m[i] * inv_sqrt_m[j]);
    let eig = SymmetricEigen::new(s);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    order
        .into_iter()
        .take(count)
        .map(|j| {
            let x: Vec<f64> = (0..n)
                .map(|i| eig.eigenvectors[(i, j)] * inv_sqrt_m[i])
                .collect();
            (eig.eigenvalues[j], unit_peak(&x))
        })
        .collect()
}

/// The `count` lowest modes of K φ = ω² M φ by subspace iteration with the plate's
/// banded LDLᵀ factor (module docs): p = count + max(3, count/2) vectors, each
/// iteration p banded solves and a p×p Rayleigh–Ritz problem, O(N·p²).
pub fn lowest_modes(plate: &Plate, count: usize) -> Result<Vec<Mode>> {
    Ok(iterate(plate, count)?.0)
}

/// [`lowest_modes`] and the number of iterations it took.
fn iterate(plate: &Plate, count: usize) -> Result<(Vec<Mode>, usize)> {
    let n = plate.n_free();
    if count == 0 || count > n {
        return Err(ModelError::InvalidParameter {
            name: "mode_count",
            value: count as f64,
            allowed: format!("an integer in [1, {n}]"),
        });
    }
    let p = (count + (count / 2).max(3)).min(n);
    let ldl = plate.stiffness().factor()?;
    let m = plate.mass();
    let mut block = start_block(plate, p);
    let mut previous: Vec<Vec<f64>> = Vec::new();
    for iteration in 1..=MAX_ITERATIONS {
        let (values, next) = ritz_step(&block, m, |x| ldl.solve_in_place(x))?;
        block = next;
        let shapes: Vec<Vec<f64>> = block.iter().take(count).map(|x| unit_peak(x)).collect();
        let change = previous
            .iter()
            .zip(&shapes)
            .flat_map(|(a, b)| a.iter().zip(b).map(|(a, b)| (a - b).abs()))
            .fold(
                if previous.is_empty() {
                    f64::INFINITY
                } else {
                    0.0
                },
                f64::max,
            );
        previous = shapes;
        if change <= SHAPE_TOLERANCE {
            return previous
                .into_iter()
                .zip(values)
                .map(|(shape, lambda)| mode_from(plate, lambda, shape))
                .collect::<Result<_>>()
                .map(|modes| (modes, iteration));
        }
    }
    Err(ModelError::Singular(format!(
        "plate modal analysis: {count} modes not converged to {SHAPE_TOLERANCE:e} in \
         {MAX_ITERATIONS} iterations"
    )))
}

/// Start vectors cos(jπ r/R), j < p: Chebyshev polynomials of cos(π r/R) at distinct
/// nodes, so independent for p ≤ N, and mode 1 (positive everywhere) is never missed.
fn start_block(plate: &Plate, p: usize) -> Vec<Vec<f64>> {
    let nodes = &plate.grid().nodes;
    let radius = nodes.last().copied().unwrap_or(1.0);
    (0..p)
        .map(|j| {
            nodes[..plate.n_free()]
                .iter()
                .map(|r| (j as f64 * PI * r / radius).cos())
                .collect()
        })
        .collect()
}

/// One subspace iteration: Y = K⁻¹ M X, then Rayleigh–Ritz on span Y with
/// K̃ = Yᵀ M X (= Yᵀ K Y) and M̃ = Yᵀ M Y. Returns the Ritz values (ascending) and
/// the M-orthonormal Ritz vectors.
fn ritz_step(
    block: &[Vec<f64>],
    m: &[f64],
    solve: impl Fn(&mut [f64]),
) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
    let p = block.len();
    let mx: Vec<Vec<f64>> = block
        .iter()
        .map(|x| x.iter().zip(m).map(|(x, m)| x * m).collect())
        .collect();
    let y: Vec<Vec<f64>> = mx
        .iter()
        .map(|b| {
            let mut y = b.clone();
            solve(&mut y);
            y
        })
        .collect();
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(a, b)| a * b).sum::<f64>();
    let k_r = DMatrix::from_fn(p, p, |a, b| 0.5 * (dot(&y[a], &mx[b]) + dot(&y[b], &mx[a])));
    let m_r = DMatrix::from_fn(p, p, |a, b| {
        y[a].iter()
            .zip(&y[b])
            .zip(m)
            .map(|((u, v), m)| u * v * m)
            .sum()
    });
    let singular = || ModelError::Singular("plate modal analysis: Ritz basis collapsed".into());
    let l = m_r.cholesky().ok_or_else(singular)?.l();
    let l_inv = l.clone().try_inverse().ok_or_else(singular)?;
    let standard: DMatrix<f64> = &l_inv * k_r * l_inv.transpose();
    let eig = SymmetricEigen::new(standard);
    let q = l_inv.transpose() * &eig.eigenvectors;
    let mut order: Vec<usize> = (0..p).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let values = order.iter().map(|&j| eig.eigenvalues[j]).collect();
    let vectors = order
        .iter()
        .map(|&j| {
            let mut x = vec![0.0; m.len()];
            for (a, ya) in y.iter().enumerate() {
                let c = q[(a, j)];
                x.iter_mut().zip(ya).for_each(|(x, y)| *x += c * y);
            }
            x
        })
        .collect();
    Ok((values, vectors))
}

/// `x` scaled to a largest value of +1.
fn unit_peak(x: &[f64]) -> Vec<f64> {
    let peak = x
        .iter()
        .copied()
        .max_by(|a, b| a.abs().total_cmp(&b.abs()))
        .unwrap_or(1.0);
    x.iter().map(|v| v / peak).collect()
}

/// The [`Mode`] of eigenvalue `lambda` = ω² and unit-peak free-node shape `shape`.
fn mode_from(plate: &Plate, lambda: f64, mut shape: Vec<f64>) -> Result<Mode> {
    if !(lambda.is_finite() && lambda > 0.0) {
        return Err(ModelError::Singular(format!(
            "plate eigenvalue {lambda:e} is not positive"
        )));
    }
    let omega = lambda.sqrt();
    let modal_mass: f64 = shape.iter().zip(plate.mass()).map(|(p, m)| p * p * m).sum();
    let area_norm: f64 = shape.iter().zip(plate.area()).map(|(p, a)| p * p * a).sum();
    let critical_damping = 2.0 * omega * modal_mass / area_norm;
    shape.push(0.0);
    Ok(Mode {
        frequency_hz: omega / (2.0 * PI),
        shape,
        modal_mass,
        critical_damping,
        damping_ratio: plate.spec().damping / critical_damping,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::device::Device;

    fn largest_difference(a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    }

    fn crook_plate(nodes: usize) -> Plate {
        Plate::new(Device::crook().plate_spec(nodes)).expect("plate")
    }

    /// Old (dense) against new (subspace iteration), three modes. The dense solver's
    /// own error bounds the agreement: ~ε·λ_max/λ_j in λ_j (λ_max/λ₁ ≈ 2e8 at 120
    /// nodes), and its shape error is that over the gap to the next mode. Measured
    /// (relative f differences, modes 1–3): 20 nodes 2e-12…3e-14, 100 nodes 3e-10…4e-12,
    /// shapes 1e-11 at 100 nodes — far below the six
    /// digits any snapshot or report prints.
    #[test]
    fn subspace_iteration_matches_the_dense_analysis() {
        for (nodes, f_tol, shape_tol) in [(8, 1e-12, 1e-10), (20, 1e-11, 1e-9), (100, 1e-8, 1e-6)] {
            let plate = crook_plate(nodes);
            let modes = lowest_modes(&plate, 3).expect("modes");
            assert_eq!(modal_analysis(&plate, 3).expect("dense").modes.len(), 3);
            for (mode, (lambda, shape)) in modes.iter().zip(dense_modes(&plate, 3)) {
                let f_dense = lambda.sqrt() / (2.0 * PI);
                let rel = (mode.frequency_hz - f_dense).abs() / f_dense;
                let shape_err = largest_difference(&mode.shape, &shape);
                assert!(rel < f_tol, "{nodes} nodes: f differs by {rel:e}");
                assert!(
                    shape_err < shape_tol,
                    "{nodes} nodes: shape differs by {shape_err:e}"
                );
            }
            let (alone, iterations) = inverse_iteration(&plate).expect("mode 1");
            let rel = (alone.frequency_hz - modes[0].frequency_hz).abs() / alone.frequency_hz;
            // The Rayleigh quotient's cancellation noise, ε·λ_max/λ₁ (module docs).
            assert!(
                rel < 1e-9,
                "{nodes} nodes: inverse iteration differs by {rel:e}"
            );
            assert!(largest_difference(&alone.shape, &modes[0].shape) < 1e-9);
            // At its fixed point or, where the last bits cycle, at the cap.
            assert!(
                iterations <= INVERSE_ITERATIONS,
                "{nodes} nodes: {iterations}"
            );
            eprintln!("{nodes} nodes: inverse iteration stops after {iterations}");
        }
    }

    /// Ending the inverse iteration at a cycle of its last bits gives the mode and the
    /// count of running it to the cap, bit for bit, on the shipped devices' grids and the
    /// PZT study's range of PZT radii and thicknesses.
    #[test]
    fn ending_at_a_cycle_is_running_to_the_cap() {
        let mut plates = Vec::new();
        for nodes in [8, 20, 21, 50, 100, 200] {
            for (rel, thickness) in [(0.3, 50e-6), (0.6, 126e-6), (0.8661, 100e-6), (1.0, 300e-6)] {
                let mut device = Device::crook();
                device.piezo.radius = rel * device.diaphragm.radius;
                device.piezo.thickness = thickness;
                plates.push(Plate::new(device.plate_spec(nodes)).expect("plate"));
            }
        }
        for g in [1e-6, 10e-6, 625e-6] {
            let device = Device::pressure_jump_undamped(g, 0.2 * g).expect("device");
            for nodes in [20, 40] {
                plates.push(Plate::new(device.plate_spec(nodes)).expect("plate"));
            }
        }
        let mut ended = 0;
        for plate in &plates {
            let (fast, n_fast) = inverse_iteration(plate).expect("mode 1");
            let (full, n_full) = inverse_iteration_ending_cycles(plate, false).expect("mode 1");
            assert_eq!(
                (fast, n_fast),
                (full, n_full),
                "{} nodes",
                plate.n_free() + 1
            );
            ended += usize::from(n_full == INVERSE_ITERATIONS);
        }
        // Many of them cycle (14 of the 30 when this was written), so the end at a cycle
        // is exercised.
        assert!(
            ended * 3 > plates.len(),
            "{ended} of {} cycle",
            plates.len()
        );
    }

    /// At the 1000-node maximum the iteration still converges (in a handful of
    /// iterations, not the cap) and its mode 1 agrees with the 500-node one to the
    /// grid's own O(h²) change, a check the dense solver (~2 s, ε·N⁴ ≈ 1e-4) cannot give.
    #[test]
    fn iteration_converges_at_the_largest_grid() {
        let fine = fundamental_mode(&crook_plate(1000)).expect("1000 nodes");
        let half = fundamental_mode(&crook_plate(500)).expect("500 nodes");
        let rel = (fine.frequency_hz - half.frequency_hz).abs() / fine.frequency_hz;
        assert!(rel < 1e-5, "1000 vs 500 nodes: {rel:e}");
        assert!(fine.shape.iter().all(|&w| (0.0..=1.0 + 1e-12).contains(&w)));
    }

    /// The stopping test is honest: it is met within a dozen iterations on every grid
    /// (mode 1 contracts by λ₁/λ₅ ≈ 2e-3 per iteration, mode 3 by λ₃/λ₇ ≈ 0.03), and
    /// iterating on from the result moves the shapes by less than SHAPE_TOLERANCE/2
    /// (the round-off floor plus the error left at the stop) and the frequencies by
    /// less than 1e-12.
    #[test]
    fn iteration_converges_well_above_its_round_off_floor() {
        for nodes in [20, 200, 1000] {
            let plate = crook_plate(nodes);
            for count in [1, 3] {
                let (_, iterations) = iterate(&plate, count).expect("modes");
                assert!(
                    iterations <= 12,
                    "{nodes} nodes, {count} modes: {iterations}"
                );
            }
            let ldl = plate.stiffness().factor().expect("factor");
            let modes = lowest_modes(&plate, 3).expect("modes");
            let mut block: Vec<Vec<f64>> = modes
                .iter()
                .map(|m| m.shape[..plate.n_free()].to_vec())
                .chain(start_block(&plate, 6).into_iter().skip(3))
                .collect();
            let (mut drift, mut f_drift) = (0.0_f64, 0.0_f64);
            for _ in 0..10 {
                let (values, next) =
                    ritz_step(&block, plate.mass(), |x| ldl.solve_in_place(x)).expect("step");
                for (j, mode) in modes.iter().enumerate() {
                    drift = drift.max(largest_difference(&unit_peak(&next[j]), &mode.shape));
                    let f = values[j].sqrt() / (2.0 * PI);
                    f_drift = f_drift.max((f - mode.frequency_hz).abs() / f);
                }
                block = next;
            }
            assert!(
                drift < SHAPE_TOLERANCE / 2.0,
                "{nodes} nodes: shapes drift {drift:e}"
            );
            assert!(f_drift < 1e-12, "{nodes} nodes: f drifts {f_drift:e}");
        }
    }
}
