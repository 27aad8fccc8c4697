//! Pipe flow with Maxwell's first-order slip wall, `u(R) = −ℓ_s ∂u/∂r(R)`
//! ([`crate::model::orifice::slip`]): the closed forms the slip orifice is verified against.
//!
//! **Steady (slip Poiseuille).** With `−∂p/∂x = G` the momentum balance
//! `μ(u'' + u'/r) = −G` gives `u = G(R² − r²)/(4μ) + c`; the wall condition with
//! `u'(R) = −GR/(2μ)` sets `c = ℓ_s G R/(2μ)`, so
//!
//! ```text
//! u(r) = G/(4μ)·(R² − r² + 2ℓ_s R),   Ū = (2/R²)∫₀ᴿ u r dr = G R²/(8μ)·(1 + 4ℓ_s/R)
//! ```
//!
//! With the project's Knudsen number on the diameter, `Kn = λ/(2R)`, and
//! `ℓ_s = ((2 − σ)/σ)λ`, the factor is `1 + 8Kn(2 − σ)/σ` — issue 9's form, which therefore
//! takes Kn on D (on R it would read `1 + 4Kn(2 − σ)/σ`). Karniadakis, Beskok & Aluru,
//! *Microflows and Nanoflows* (2005), ch. 4 (first-order slip pipe flow,
//! `Q ∝ 1 + 8Kn(2 − σ)/σ` with Kn on the diameter).
//!
//! **Oscillating (Womersley with a Robin wall).** With `−∂p/∂x = G cos ωt` the phasor
//! `û` of `u = Re{û e^{iωt}}` solves `iωû − ν(û'' + û'/r) = G/ρ`; the regular solution is
//! `û = P[1 + A J0(kr)]`, `P = G/(iωρ)`, `k = i^{3/2}√(ω/ν)` (`k² = −iω/ν`). With
//! `J0' = −J1` the wall condition `û(R) = −ℓ_s û'(R)` gives `A = −1/(J0(kR) − ℓ_s k J1(kR))`:
//!
//! ```text
//! û(r) = G/(iωρ)·[1 − J0(kr)/(J0(Λ) − (ℓ_s/R)·Λ J1(Λ))],     Λ = kR = i^{3/2} Wo
//! Ū̂   = G/(iωρ)·[1 − 2J1(Λ)/(Λ·(J0(Λ) − (ℓ_s/R)·Λ J1(Λ)))]
//! ```
//!
//! (`G/(iωρ) = ΠR²/(iμWo²)`); ℓ_s = 0 is Womersley's solution
//! ([`crate::closed_form::womersley`]) and Wo → 0 the slip Poiseuille flow above.
//!
//! Like [`crate::closed_form::womersley::Womersley`], the ratios are summed as single
//! power series so that no digits are lost at small Wo: with `t_k = w^k/(k!)²`,
//! `w = −Λ²/4`, one has `J0(Λ) = Σ t_k`, `ΛJ1(Λ) = −2Σ k t_k` and `2J1(Λ)/Λ = Σ t_k/(k+1)`,
//! so with `ℓ̃ = ℓ_s/R` the denominator is `Σ_{k≥0} t_k(1 + 2ℓ̃k)`, the profile's numerator
//! `Σ_{k≥1} t_k(1 − s^{2k} + 2ℓ̃k)` (`s = r/R`) and the mean's `Σ_{k≥1} t_k(k/(k+1) + 2ℓ̃k)`.

use crate::closed_form::womersley::{Complex, Womersley, rotate, series};
use crate::error::{ModelError, Result, require_non_negative, require_positive};

/// Steady slip Poiseuille flow driven by `−∂p/∂x = G`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SlipPoiseuille {
    /// Pipe radius R, m.
    pub radius: f64,
    /// Dynamic viscosity μ, Pa·s.
    pub dynamic_viscosity: f64,
    /// Pressure gradient G = −∂p/∂x, Pa/m.
    pub gradient: f64,
    /// Slip length ℓ_s, m (0: no slip).
    pub slip_length: f64,
}

impl SlipPoiseuille {
    /// Checks R and μ positive, ℓ_s non-negative and G finite.
    pub fn new(
        radius: f64,
        dynamic_viscosity: f64,
        gradient: f64,
        slip_length: f64,
    ) -> Result<SlipPoiseuille> {
        require_positive("radius", radius)?;
        require_positive("dynamic_viscosity", dynamic_viscosity)?;
        require_non_negative("slip_length", slip_length)?;
        require_finite("gradient", gradient)?;
        Ok(SlipPoiseuille {
            radius,
            dynamic_viscosity,
            gradient,
            slip_length,
        })
    }

    /// `u(r) = G/(4μ)·(R² − r² + 2ℓ_s R)`, m/s.
    pub fn velocity(&self, r: f64) -> f64 {
        let big_r = self.radius;
        self.gradient / (4.0 * self.dynamic_viscosity)
            * (big_r * big_r - r * r + 2.0 * self.slip_length * big_r)
    }

    /// `Ū = G R²/(8μ)·(1 + 4ℓ_s/R)`, m/s.
    pub fn mean_velocity(&self) -> f64 {
        self.gradient * self.radius.powi(2) / (8.0 * self.dynamic_viscosity)
            * (1.0 + 4.0 * self.slip_length / self.radius)
    }
}

/// Oscillating pipe flow (Womersley) with a Maxwell slip wall of slip length ℓ_s.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SlipWomersley {
    /// The pipe, fluid and forcing.
    pub flow: Womersley,
    /// Slip length ℓ_s, m (0: Womersley's no-slip flow).
    pub slip_length: f64,
}

impl SlipWomersley {
    /// Checks ℓ_s non-negative and finite (the flow is checked by [`Womersley::new`]).
    pub fn new(flow: Womersley, slip_length: f64) -> Result<SlipWomersley> {
        require_non_negative("slip_length", slip_length)?;
        require_finite("slip_length", slip_length)?;
        Ok(SlipWomersley { flow, slip_length })
    }

    /// `w = −Λ²/4` and `G/(iωρ)`.
    fn parts(&self) -> (Complex, Complex) {
        let f = &self.flow;
        let lambda = Complex::I_POW_3_2.scale(f.womersley_number());
        let plug = Complex::new(
            0.0,
            -f.gradient_amplitude / (f.angular_frequency * f.density),
        );
        (-(lambda * lambda).scale(0.25), plug)
    }

    /// `J0(Λ) − (ℓ_s/R)ΛJ1(Λ) = Σ_{k≥0} t_k(1 + 2ℓ̃k)`.
    fn denominator(&self, w: Complex) -> Complex {
        let l = self.slip_length / self.flow.radius;
        series(w, 0.0, 0, |k| 1.0 + 2.0 * l * k as f64)
    }

    /// Complex velocity amplitude at radius `r`, m/s: `u(r, t) = Re{phasor·e^{iωt}}`.
    pub fn velocity_phasor(&self, r: f64) -> Complex {
        let (w, plug) = self.parts();
        let (l, s2) = (
            self.slip_length / self.flow.radius,
            (r / self.flow.radius).powi(2),
        );
        let numerator = series(w, 0.0, 1, |k| 1.0 - s2.powi(k as i32) + 2.0 * l * k as f64);
        plug * numerator / self.denominator(w)
    }

    /// Complex amplitude of the cross-section mean velocity, m/s.
    pub fn mean_velocity_phasor(&self) -> Complex {
        let (w, plug) = self.parts();
        let l = self.slip_length / self.flow.radius;
        let numerator = series(w, 0.0, 1, |k| {
            let k = k as f64;
            k / (k + 1.0) + 2.0 * l * k
        });
        plug * numerator / self.denominator(w)
    }

    /// Velocity at radius `r`, m, and time `t`, s, in m/s.
    pub fn velocity(&self, r: f64, t: f64) -> f64 {
        rotate(self.velocity_phasor(r), self.flow.angular_frequency * t)
    }

    /// Cross-section mean velocity at time `t`, s, in m/s.
    pub fn mean_velocity(&self, t: f64) -> f64 {
        rotate(self.mean_velocity_phasor(), self.flow.angular_frequency * t)
    }
}

fn require_finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ModelError::InvalidParameter {
            name,
            value,
            allowed: "finite".into(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closed_form::womersley::{j0, j1};

    fn flow(wo: f64) -> Womersley {
        let (radius, nu) = (3.25e-6, 15e-6);
        Womersley::new(radius, 1.225, nu, wo * wo * nu / (radius * radius), 1.0e9).unwrap()
    }

    #[test]
    fn series_forms_match_the_bessel_formula() {
        for wo in [0.5, 2.0, 5.0, 12.0] {
            for l_over_r in [0.0, 0.04, 0.2, 1.0] {
                let f = flow(wo);
                let s = SlipWomersley::new(f, l_over_r * f.radius).unwrap();
                let lambda = Complex::I_POW_3_2.scale(wo);
                let d = j0(lambda) - lambda.scale(l_over_r) * j1(lambda);
                let plug = Complex::new(
                    0.0,
                    -f.gradient_amplitude / (f.angular_frequency * f.density),
                );
                for x in [0.0, 0.5, 1.0] {
                    let naive = plug * (Complex::ONE - j0(lambda.scale(x)) / d);
                    let got = s.velocity_phasor(x * f.radius);
                    assert!(
                        (got - naive).abs() < 1e-11 * plug.abs(),
                        "Wo {wo} ℓ/R {l_over_r} s {x}"
                    );
                }
                let naive = plug * (Complex::ONE - j1(lambda).scale(2.0) / (lambda * d));
                let got = s.mean_velocity_phasor();
                assert!(
                    (got - naive).abs() < 1e-11 * naive.abs(),
                    "mean Wo {wo} ℓ/R {l_over_r}"
                );
            }
        }
    }

    #[test]
    fn satisfies_the_robin_wall_condition_and_the_momentum_equation() {
        let f = flow(4.0);
        let s = SlipWomersley::new(f, 0.15 * f.radius).unwrap();
        let h = 1e-4 * f.radius;
        let r = f.radius;
        // One-sided derivative at the wall from the (analytic, smooth) profile extended past R.
        let du = (s.velocity_phasor(r + h) - s.velocity_phasor(r - h)).scale(0.5 / h);
        let residual = s.velocity_phasor(r) + du.scale(s.slip_length);
        assert!(
            residual.abs() < 1e-7 * s.velocity_phasor(0.0).abs(),
            "{residual:?}"
        );
        // iωû − ν(û'' + û'/r) = G/ρ at an interior radius.
        let x = 0.43 * r;
        let u = |x: f64| s.velocity_phasor(x);
        let d2 = (u(x + h) - u(x).scale(2.0) + u(x - h)).scale(1.0 / (h * h));
        let d1 = (u(x + h) - u(x - h)).scale(0.5 / h);
        let lhs = Complex::new(0.0, f.angular_frequency) * u(x)
            - (d2 + d1.scale(1.0 / x)).scale(f.kinematic_viscosity);
        let g = f.gradient_amplitude / f.density;
        assert!((lhs - Complex::new(g, 0.0)).abs() < 1e-5 * g, "{lhs:?}");
    }

    #[test]
    fn limits_no_slip_and_low_frequency() {
        let f = flow(3.0);
        let s = SlipWomersley::new(f, 0.0).unwrap();
        assert_eq!(s.mean_velocity_phasor(), f.mean_velocity_phasor());
        assert_eq!(
            s.velocity_phasor(0.3 * f.radius),
            f.velocity_phasor(0.3 * f.radius)
        );
        // Wo → 0: slip Poiseuille with G and μ = ρν.
        let f = flow(1e-3);
        let ell = 0.12 * f.radius;
        let s = SlipWomersley::new(f, ell).unwrap();
        let mu = f.density * f.kinematic_viscosity;
        let p = SlipPoiseuille::new(f.radius, mu, f.gradient_amplitude, ell).unwrap();
        let m = s.mean_velocity_phasor();
        assert!(
            (m.re - p.mean_velocity()).abs() < 1e-6 * p.mean_velocity()
                && m.im.abs() < 1e-6 * p.mean_velocity()
        );
        for x in [0.0, 0.6, 1.0] {
            let v = s.velocity_phasor(x * f.radius);
            assert!((v.re - p.velocity(x * f.radius)).abs() < 1e-6 * p.velocity(0.0));
        }
    }

    #[test]
    fn slip_poiseuille_profile_and_factor() {
        let p = SlipPoiseuille::new(2.0, 0.5, 3.0, 0.1).unwrap();
        // Robin wall: u(R) = −ℓ u'(R) = ℓ G R/(2μ).
        assert!((p.velocity(2.0) - 0.1 * 3.0 * 2.0 / (2.0 * 0.5)).abs() < 1e-14);
        // Mean = (2/R²)∫u r dr by Simpson on the (quadratic) profile's u·r (cubic, exact).
        let n = 200;
        let h = 2.0 / n as f64;
        let integral: f64 = (0..=n)
            .map(|j| {
                let r = j as f64 * h;
                let w = if j == 0 || j == n {
                    1.0
                } else if j % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                w * p.velocity(r) * r
            })
            .sum::<f64>()
            * h
            / 3.0;
        assert!((2.0 * integral / 4.0 - p.mean_velocity()).abs() < 1e-13);
        assert!(SlipPoiseuille::new(1.0, 1.0, 1.0, -1e-9).is_err());
        assert!(SlipWomersley::new(flow(1.0), f64::INFINITY).is_err());
    }
}
