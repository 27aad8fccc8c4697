//! Maxwell's first-order velocity-slip wall condition for the orifice (an option; the
//! paper's orifice has no-slip walls).
//!
//! In the slip regime (0.01 ≲ Kn ≲ 0.1) the gas next to a wall slides along it with
//! `u_w = −ℓ_s ∂u/∂r` at `r = R_o` (the wall-normal derivative taken into the gas), with
//! the slip length
//!
//! ```text
//! ℓ_s = ((2 − σ)/σ)·λ
//! ```
//!
//! λ the gas mean free path and σ the tangential-momentum accommodation coefficient
//! (σ = 1: diffuse reflection; Maxwell 1879; Karniadakis, Beskok & Aluru, *Microflows
//! and Nanoflows*, 2005, ch. 2; the Knudsen layer is not resolved). The project's
//! Knudsen number is defined on the orifice diameter, `Kn = λ/(2R_o)` (paper Eq. 6,
//! [`crate::model::orifice::Orifice::knudsen_number`], [`crate::model::regime`]), so
//! `ℓ_s/R_o = 2Kn(2 − σ)/σ` and the steady flow rate grows by `1 + 4ℓ_s/R_o =
//! 1 + 8Kn(2 − σ)/σ` ([`crate::closed_form::slip`]).
//!
//! The first-order condition is the leading term of an expansion in Kn; beyond
//! [`MAX_SLIP_KNUDSEN`] (the transition regime) its error is no longer small and a
//! run there is warned about ([`crate::model::device::Device::warnings`]).
//!
//! **Discretisation** (in [`crate::model::orifice::Orifice::new`]): the wall value is
//! eliminated with the second-order one-sided derivative
//! `∂u/∂r(R) ≈ (3u_w − 4u_{N−2} + u_{N−3})/(2Δr)`, so
//! `u_w = ℓ_s(4u_{N−2} − u_{N−3})/(2Δr + 3ℓ_s)` ([`wall_coefficients`]). The relation
//! is linear and holds at every time level, so it folds into the constant stencil of the
//! last unknown row (and into the quadrature weights of the mean) and the Δ-form system
//! stays tridiagonal, with the same unknowns, factors and SIMD layout as without slip.
//! Its truncation error is `(Δr²/3)·u'''`, an O(Δr²) error in the wall value, so the
//! scheme stays second order (measured in `tests/suite/orifice_slip.rs`). With ℓ_s = 0
//! both coefficients are zero, the no-slip rows; with slip off (the default) nothing of
//! this runs, so every no-slip number is bit for bit the same.

use crate::error::{ModelError, Result};

/// Largest Knudsen number λ/(2R_o) for which first-order slip is taken as valid: the
/// customary upper edge of the slip regime (Karniadakis, Beskok & Aluru 2005, ch. 1:
/// slip flow 0.01 < Kn < 0.1, transition beyond).
pub const MAX_SLIP_KNUDSEN: f64 = 0.1;

/// Maxwell's first-order slip condition with tangential-momentum accommodation σ.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MaxwellSlip {
    /// Tangential-momentum accommodation coefficient σ, in (0, 1] (1: diffuse walls).
    pub accommodation: f64,
}

impl MaxwellSlip {
    /// Fully diffuse walls (σ = 1), the usual choice for engineering surfaces.
    pub const DIFFUSE: MaxwellSlip = MaxwellSlip { accommodation: 1.0 };

    /// Checked slip condition: σ must be in (0, 1].
    pub fn new(accommodation: f64) -> Result<MaxwellSlip> {
        let slip = MaxwellSlip { accommodation };
        slip.validate()?;
        Ok(slip)
    }

    /// σ in (0, 1]; reported as `orifice_slip.accommodation`.
    pub fn validate(&self) -> Result<()> {
        let s = self.accommodation;
        if s.is_finite() && s > 0.0 && s <= 1.0 {
            Ok(())
        } else {
            Err(ModelError::InvalidParameter {
                name: "orifice_slip.accommodation",
                value: s,
                allowed: "in (0, 1] (tangential-momentum accommodation; 1 = diffuse walls)".into(),
            })
        }
    }

    /// Slip length ℓ_s = ((2 − σ)/σ)·λ, m, for a mean free path λ, m.
    pub fn slip_length(&self, mean_free_path: f64) -> f64 {
        (2.0 - self.accommodation) / self.accommodation * mean_free_path
    }

    /// The steady flow-rate factor `1 + 4ℓ_s/R` of slip Poiseuille flow in a pipe of
    /// radius `radius`, m (see [`crate::closed_form::slip`]).
    pub fn poiseuille_factor(&self, mean_free_path: f64, radius: f64) -> f64 {
        1.0 + 4.0 * self.slip_length(mean_free_path) / radius
    }
}

/// Coefficients `(c_near, c_far)` of the discrete wall value
/// `u_w = c_near·u_{N−2} + c_far·u_{N−3}` for slip length `slip_length` on a grid of
/// spacing `dr` (one-sided second-order Robin condition, see the module doc).
pub fn wall_coefficients(slip_length: f64, dr: f64) -> (f64, f64) {
    let d = 2.0 * dr + 3.0 * slip_length;
    (4.0 * slip_length / d, -slip_length / d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accommodation_range_is_checked() {
        for bad in [0.0, -0.5, 1.0 + 1e-12, f64::NAN, f64::INFINITY] {
            let e = MaxwellSlip::new(bad).unwrap_err();
            assert!(e.to_string().contains("orifice_slip.accommodation"), "{e}");
        }
        assert!(MaxwellSlip::new(1.0).is_ok() && MaxwellSlip::new(1e-3).is_ok());
    }

    #[test]
    fn slip_length_and_factor() {
        // σ = 1: ℓ_s = λ; σ = 0.5: ℓ_s = 3λ.
        assert_eq!(MaxwellSlip::DIFFUSE.slip_length(0.065e-6), 0.065e-6);
        assert!((MaxwellSlip::new(0.5).unwrap().slip_length(1.0) - 3.0).abs() < 1e-15);
        // 1 + 4ℓ/R = 1 + 8 Kn (2 − σ)/σ with Kn = λ/(2R).
        let (lambda, r, s) = (0.065e-6, 3.25e-6, 0.9);
        let kn = lambda / (2.0 * r);
        let f = MaxwellSlip::new(s).unwrap().poiseuille_factor(lambda, r);
        assert!((f - (1.0 + 8.0 * kn * (2.0 - s) / s)).abs() < 1e-14);
    }

    #[test]
    fn wall_coefficients_satisfy_the_one_sided_robin_condition() {
        let (l, dr) = (0.3, 0.1);
        let (c1, c2) = wall_coefficients(l, dr);
        let (u2, u3) = (1.7, 2.1);
        let uw = c1 * u2 + c2 * u3;
        let dudr = (3.0 * uw - 4.0 * u2 + u3) / (2.0 * dr);
        assert!((uw + l * dudr).abs() < 1e-14);
        assert_eq!(wall_coefficients(0.0, dr), (0.0, 0.0));
    }
}
