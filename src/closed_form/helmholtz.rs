//! The exact linear Helmholtz resonator: an isothermal cavity of volume V venting
//! through a pipe of radius R and length l with the full unsteady (Womersley) velocity
//! profile, not the parabolic one of the paper's Eq. 14.
//!
//! For P_c − P_a ∝ e^{st}, the pipe's mean velocity is
//! Ū = ΔP/(ρ_a l s)·G(s), G = 1 − 2J₁(z)/(z J₀(z)), z = iR√(s/ν)
//! (G → 1 for an inviscid plug flow), and the cavity's mass balance
//! (V/kT) dP/dt = −ρ_a πR² Ū closes the characteristic equation
//!   F(s) = s² V/(kT) + (πR²/l)·G(s) = 0.
//! Its oscillating root s = −λ + iα is what the linearised numerical model must
//! reproduce whatever the Womersley number; Eq. 21 approximates it with the
//! quasi-parabolic profile, which holds only for small Womersley numbers.

use crate::closed_form::womersley::{j0, j1};
use crate::complex::Complex;
use crate::model::air::Air;

fn sqrt(z: Complex) -> Complex {
    Complex::from_polar(z.abs().sqrt(), 0.5 * z.arg())
}

/// F(s) of the module docs, scaled by kT/V.
fn characteristic(s: Complex, air: &Air, radius: f64, length: f64, volume: f64) -> Complex {
    let nu = air.kinematic_viscosity;
    let z = Complex::I * sqrt(s.scale(1.0 / nu)).scale(radius);
    let g = if z.abs() < 1e-6 {
        // Small-z limit of 1 − 2J₁/(zJ₀) = −z²/8 + …: the viscous (Poiseuille) limit.
        (z * z).scale(-1.0 / 8.0)
    } else {
        Complex::ONE - (j1(z) / (z * j0(z))).scale(2.0)
    };
    s * s + g.scale(std::f64::consts::PI * radius * radius * air.kt() / (length * volume))
}

/// The oscillating root s = −λ + iα (1/s) of the exact linear resonator, found by
/// Newton's method from `guess` (e.g. Eq. 21's −λ + iα). None if Newton fails or the
/// root found is not oscillating.
pub fn oscillating_root(
    air: &Air,
    radius: f64,
    length: f64,
    volume: f64,
    guess: Complex,
) -> Option<Complex> {
    let f = |s: Complex| characteristic(s, air, radius, length, volume);
    let mut s = guess;
    for _ in 0..100 {
        let fs = f(s);
        let h = Complex::new(1e-7 * s.abs().max(1.0), 0.0);
        let df = (f(s + h) - fs) / h;
        let step = fs / df;
        s = s - step;
        if !(s.re.is_finite() && s.im.is_finite()) {
            return None;
        }
        if step.abs() < 1e-13 * s.abs() {
            return (s.im > 0.0).then_some(s);
        }
    }
    None
}
