//! Models whose Sobol indices are known exactly, to verify the estimators of
//! [`sobol`](super::sobol) (in the tests, and by a study that reports its own check).
//!
//! # Ishigami
//! Y = sin X₁ + a sin² X₂ + b X₃⁴ sin X₁ with X₁, X₂, X₃ independent and uniform on (−π, π)
//! (Ishigami & Homma 1990, "An importance quantification technique in uncertainty analysis
//! for computer models", ISUMA '90; analytic variances in Homma & Saltelli 1996, Reliab. Eng.
//! Syst. Saf. 52, 1–17, and Saltelli et al., *Global Sensitivity Analysis: The Primer*, Wiley
//! 2008). Derived here from the ANOVA decomposition: with E[sin X] = 0, E[sin² X] = 1/2, E[sin⁴ X] = 3/8,
//! E\[X⁴\] = π⁴/5 and E\[X⁸\] = π⁸/9 for X ~ U(−π, π), the ANOVA terms are
//!
//! * f₁ = E\[Y | X₁\] − E\[Y\] = (1 + bπ⁴/5) sin X₁, so V₁ = (1 + bπ⁴/5)²/2;
//! * f₂ = a (sin² X₂ − 1/2), so V₂ = a²(3/8 − 1/4) = a²/8;
//! * f₃ = b X₃⁴ E[sin X₁] = 0, so V₃ = 0;
//! * f₁₃ = b sin X₁ (X₃⁴ − π⁴/5), so V₁₃ = (b²/2)(π⁸/9 − π⁸/25) = 8b²π⁸/225;
//!
//! and V = V₁ + V₂ + V₁₃ = a²/8 + bπ⁴/5 + b²π⁸/18 + 1/2. Hence S₁ = V₁/V, S₂ = V₂/V,
//! S₃ = 0, S_T1 = (V₁ + V₁₃)/V, S_T2 = S₂, S_T3 = V₁₃/V. At a = 7, b = 0.1:
//! S = (0.3139, 0.4424, 0), S_T = (0.5576, 0.4424, 0.2437).
//!
//! # Linear
//! Y = Σ cᵢXᵢ with independent Xᵢ of variances σᵢ²: V = Σ cᵢ²σᵢ², no interactions, so
//! Sᵢ = S_Ti = cᵢ²σᵢ²/V.

use std::f64::consts::PI;

/// The Ishigami function at `x` (three values in (−π, π)).
pub fn ishigami(x: &[f64], a: f64, b: f64) -> f64 {
    x[0].sin() + a * x[1].sin().powi(2) + b * x[2].powi(4) * x[0].sin()
}

/// Exact (first-order, total) indices of the Ishigami function (module docs).
pub fn ishigami_indices(a: f64, b: f64) -> ([f64; 3], [f64; 3]) {
    let pi4 = PI.powi(4);
    let pi8 = PI.powi(8);
    let v1 = 0.5 * (1.0 + b * pi4 / 5.0).powi(2);
    let v2 = a * a / 8.0;
    let v13 = 8.0 * b * b * pi8 / 225.0;
    let v = a * a / 8.0 + b * pi4 / 5.0 + b * b * pi8 / 18.0 + 0.5;
    ([v1 / v, v2 / v, 0.0], [(v1 + v13) / v, v2 / v, v13 / v])
}

/// Exact indices Sᵢ = S_Ti of Y = Σ cᵢXᵢ for inputs of the given variances.
pub fn linear_indices(coefficients: &[f64], variances: &[f64]) -> Vec<f64> {
    let parts: Vec<f64> = coefficients
        .iter()
        .zip(variances)
        .map(|(c, v)| c * c * v)
        .collect();
    let total: f64 = parts.iter().sum();
    parts.into_iter().map(|p| p / total).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ishigami_indices_match_the_published_values() {
        // The values tabulated in the literature (e.g. the Primer, 2008): S = (0.3139, 0.4424, 0), S_T = (0.5576, 0.4424, 0.2437).
        let (s, st) = ishigami_indices(7.0, 0.1);
        let published_s = [0.3139, 0.4424, 0.0];
        let published_st = [0.5576, 0.4424, 0.2437];
        for i in 0..3 {
            assert!(
                (s[i] - published_s[i]).abs() < 5e-5,
                "S{} = {}",
                i + 1,
                s[i]
            );
            assert!(
                (st[i] - published_st[i]).abs() < 5e-5,
                "ST{} = {}",
                i + 1,
                st[i]
            );
        }
    }
}
