//! Modal analysis of the discretised plate: natural frequencies, mode shapes and the
//! critical damping of the fundamental mode.
//!
//! The lumped mass matrix is diagonal, so K φ = ω² M φ is turned into the symmetric
//! standard problem (M^{-½} K M^{-½}) ψ = ω² ψ and solved with nalgebra's symmetric
//! eigen-decomposition. The model is tens to hundreds of nodes: dense is fine here and
//! it runs once per device, never inside a time loop.
//!
//! The structural damping of Eq. 1 is d·ẇ per unit area, so the modal damping of mode j
//! is c_j = d·φ_jᵀ A φ_j (A the nodal areas); the mode is critically damped when
//! c_j = 2 ω_j m_j, i.e. at d_crit = 2 ω_j m_j / (φ_jᵀ A φ_j). This is the "critical
//! level of diaphragm damping" the paper asks of a pressure-jump actuator.

use crate::error::{ModelError, Result};
use crate::model::plate::Plate;
use nalgebra::{DMatrix, SymmetricEigen};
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

/// The fundamental mode alone, by inverse iteration on K φ = ω² M φ with the plate's
/// banded factorisation: O(N) per iteration, so it serves any grid (the dense
/// [`modal_analysis`] is O(N³)). Mode 1 is positive everywhere, so a uniform start
/// is never orthogonal to it, and the iteration contracts by (ω₁/ω₂)² ≈ 1/15 per step.
pub fn fundamental_mode(plate: &Plate) -> Result<Mode> {
    let n = plate.n_free();
    let k = plate.stiffness();
    let ldl = k.factor()?;
    let m = plate.mass();
    let mut x = vec![1.0; n];
    let mut kx = vec![0.0; n];
    let mut lambda = f64::NAN;
    for _ in 0..500 {
        let mut y: Vec<f64> = x.iter().zip(m).map(|(x, m)| x * m).collect();
        ldl.solve_in_place(&mut y);
        let norm = y.iter().map(|v| v * v).sum::<f64>().sqrt();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(ModelError::Singular(
                "inverse iteration for plate mode 1 broke down".into(),
            ));
        }
        x = y.into_iter().map(|v| v / norm).collect();
        k.mul_into(&x, &mut kx);
        let xkx: f64 = x.iter().zip(&kx).map(|(a, b)| a * b).sum();
        let xmx: f64 = x.iter().zip(m).map(|(a, m)| a * a * m).sum();
        let next = xkx / xmx;
        let converged = (next - lambda).abs() <= 1e-14 * next.abs();
        lambda = next;
        if converged {
            break;
        }
    }
    if !(lambda.is_finite() && lambda > 0.0) {
        return Err(ModelError::Singular(format!(
            "plate eigenvalue {lambda:e} is not positive"
        )));
    }
    let omega = lambda.sqrt();
    let peak = x
        .iter()
        .copied()
        .max_by(|a, b| a.abs().total_cmp(&b.abs()))
        .unwrap_or(1.0);
    let mut shape: Vec<f64> = x.iter().map(|v| v / peak).collect();
    let modal_mass: f64 = shape.iter().zip(m).map(|(p, m)| p * p * m).sum();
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

/// Computes the `count` lowest modes of `plate` (at least 1, at most the unknowns).
pub fn modal_analysis(plate: &Plate, count: usize) -> Result<ModalAnalysis> {
    let n = plate.n_free();
    if count == 0 || count > n {
        return Err(ModelError::InvalidParameter {
            name: "mode_count",
            value: count as f64,
            allowed: format!("an integer in [1, {n}]"),
        });
    }
    let k = plate.stiffness();
    let m = plate.mass();
    let inv_sqrt_m: Vec<f64> = m.iter().map(|x| 1.0 / x.sqrt()).collect();
    let s = DMatrix::from_fn(n, n, |i, j| k.get(i, j) * inv_sqrt_m[i] * inv_sqrt_m[j]);
    let eig = SymmetricEigen::new(s);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let area = plate.area();
    let d = plate.spec().damping;
    let mut modes = Vec::with_capacity(count);
    for &j in order.iter().take(count) {
        let lambda = eig.eigenvalues[j];
        if !(lambda.is_finite() && lambda > 0.0) {
            return Err(ModelError::Singular(format!(
                "plate eigenvalue {lambda:e} is not positive"
            )));
        }
        let omega = lambda.sqrt();
        let mut shape: Vec<f64> = (0..n)
            .map(|i| eig.eigenvectors[(i, j)] * inv_sqrt_m[i])
            .collect();
        let peak = shape
            .iter()
            .copied()
            .max_by(|a, b| a.abs().total_cmp(&b.abs()))
            .unwrap_or(1.0);
        for x in &mut shape {
            *x /= peak;
        }
        let modal_mass: f64 = shape.iter().zip(m).map(|(p, m)| p * p * m).sum();
        let area_norm: f64 = shape.iter().zip(area).map(|(p, a)| p * p * a).sum();
        let critical_damping = 2.0 * omega * modal_mass / area_norm;
        shape.push(0.0);
        modes.push(Mode {
            frequency_hz: omega / (2.0 * PI),
            shape,
            modal_mass,
            critical_damping,
            damping_ratio: d / critical_damping,
        });
    }
    Ok(ModalAnalysis {
        radii: plate.grid().nodes.clone(),
        modes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::device::Device;

    #[test]
    fn inverse_iteration_matches_the_dense_fundamental() {
        for nodes in [8, 40, 120] {
            let plate = Plate::new(Device::crook().plate_spec(nodes)).expect("plate");
            let dense = modal_analysis(&plate, 1).expect("dense");
            let dense = dense.fundamental();
            let fast = fundamental_mode(&plate).expect("inverse iteration");
            // The dense solver resolves the smallest eigenvalue only to ~ε·λ_max/λ_min
            // (λ_max/λ_min ~ N⁴: 2e8 at 120 nodes), so agreement is tested to 1e-7.
            let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
            assert!(rel(fast.frequency_hz, dense.frequency_hz) < 1e-7);
            assert!(rel(fast.critical_damping, dense.critical_damping) < 1e-6);
            let shape_err = fast
                .shape
                .iter()
                .zip(&dense.shape)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(shape_err < 1e-5, "shape differs by {shape_err}");
        }
    }
}
