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
//!
//! A polytropic cavity (P ∝ ρⁿ, [`crate::model::cavity::CavityProcess`]) has
//! (V/(n kT)) dP/dt in the mass balance: kT becomes c² = nP_a/ρ_a everywhere above
//! ([`oscillating_root_polytropic`]). In the inviscid limit the frequency scales as
//! √n·√(kT), so helium against air goes as √(γ_He kT_He/(γ_air kT_air)).

use crate::closed_form::womersley::{j0, j1};
use crate::complex::Complex;
use crate::model::air::Air;

fn sqrt(z: Complex) -> Complex {
    Complex::from_polar(z.abs().sqrt(), 0.5 * z.arg())
}

/// F(s) of the module docs, scaled by c²/V (c² = kT isothermal, nkT polytropic).
fn characteristic(
    s: Complex,
    air: &Air,
    sound_speed_squared: f64,
    (radius, length, volume): (f64, f64, f64),
) -> Complex {
    let nu = air.kinematic_viscosity;
    let z = Complex::I * sqrt(s.scale(1.0 / nu)).scale(radius);
    let g = if z.abs() < 1e-6 {
        // Small-z limit of 1 − 2J₁/(zJ₀) = −z²/8 + …: the viscous (Poiseuille) limit.
        (z * z).scale(-1.0 / 8.0)
    } else {
        Complex::ONE - (j1(z) / (z * j0(z))).scale(2.0)
    };
    s * s
        + g.scale(std::f64::consts::PI * radius * radius * sound_speed_squared / (length * volume))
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
    newton_root(
        |s| characteristic(s, air, air.kt(), (radius, length, volume)),
        guess,
    )
}

/// [`oscillating_root`] of a polytropic cavity of index `index` (1 isothermal, γ
/// adiabatic): the exact linear resonator with c² = n·P_a/ρ_a.
pub fn oscillating_root_polytropic(
    air: &Air,
    index: f64,
    (radius, length, volume): (f64, f64, f64),
    guess: Complex,
) -> Option<Complex> {
    newton_root(
        |s| characteristic(s, air, index * air.kt(), (radius, length, volume)),
        guess,
    )
}

/// Newton's method on `f` from `guess` (finite-difference derivative), to an oscillating root.
fn newton_root(f: impl Fn(Complex) -> Complex, guess: Complex) -> Option<Complex> {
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

/// The radius above which the exact linear resonator oscillates (its analogue of Eq. 20), m.
///
/// For real s = −νx²/R² (0 < x < j₀,₁, the first zero of J₀) the argument z of G is real
/// and G(x) = 1 − 2J₁(x)/(xJ₀(x)) < 0, so F(s) = 0 reads φ(x) = κ with
/// φ(x) = −G(x)/x⁴ and κ = ν²lV/(πR⁶kT). φ → ∞ at both ends of the interval: two real
/// (overdamped) roots exist while κ ≥ min φ, and they merge into the oscillating pair
/// when κ falls below it. The threshold is therefore R = (ν²lV/(πkT·min φ))^(1/6).
/// The parabolic profile of Eq. 14 has φ = (3/4)/(x²(6 − x²)), whose minimum 1/12 at
/// x² = 3 gives Eq. 20; the Womersley φ has its minimum ≈ 1/11.80 at x ≈ 1.710, so the
/// exact threshold is (11.80/12)^(1/6) ≈ 0.9972 of Eq. 20 whatever the device.
pub fn threshold_radius(air: &Air, length: f64, volume: f64) -> crate::error::Result<f64> {
    air.validate()?;
    crate::error::require_positive("orifice_length", length)?;
    crate::error::require_positive("cavity_volume", volume)?;
    let phi = |x: f64| -> Result<f64, std::convert::Infallible> {
        let z = Complex::new(x, 0.0);
        let g = Complex::ONE - (j1(z) / (z * j0(z))).scale(2.0);
        // Maximise −φ.
        Ok(g.re / x.powi(4))
    };
    // The minimum lies well inside (0, j₀,₁ ≈ 2.405): φ is convex there.
    let Ok((_, neg_min)) = crate::analysis::search::golden_max(phi, 1.0, 2.3, 1e-9);
    let nu = air.kinematic_viscosity;
    Ok((nu * nu * length * volume / (std::f64::consts::PI * air.kt() * -neg_min)).powf(1.0 / 6.0))
}
