//! Womersley's solution for oscillating pipe flow, the closed form the orifice solver is
//! verified against, with the complex Bessel functions it needs.
//!
//! A pressure gradient `−∂p/∂x = G cos(ωt)` in a pipe of radius `R` drives
//!
//! ```text
//! u(r, t) = Re{ G/(iωρ) · [1 − J0(i^{3/2} Wo r/R) / J0(i^{3/2} Wo)] · e^{iωt} },   Wo = R √(ω/ν)
//! ```
//!
//! with cross-section mean `Re{ G/(iωρ) · [1 − 2 J1(Λ)/(Λ J0(Λ))] e^{iωt} }`, `Λ = i^{3/2} Wo`.
//! This is Eq. (11) of the paper with the compressibility terms off and `ρ1 = ρ2`; its
//! low-frequency limit is the quasi-steady Poiseuille flow of Eq. (25).
//!
//! The Bessel functions are summed from their power series, which is enough here: for
//! `|z| ≤ 20` the rounding error is bounded by about `ε·I0(|z|)` absolute (`ε` = machine
//! epsilon, `I0(|z|)` = the sum of the term magnitudes). On the Womersley ray
//! `arg z = 3π/4`, where `|J0|` grows nearly as fast as `I0`, the measured error is below
//! 1e-15 relative up to `|z| = 20`; on the real axis, where `J0` oscillates and the terms
//! cancel, it degrades to ~3e-10 absolute at `|z| = 20`. A small self-contained [`Complex`]
//! type keeps the crate free of a numerics dependency.

pub use crate::complex::Complex;

use crate::error::{ModelError, Result, require_positive};

/// Hard cap on series terms: far more than `|z| ≤ 20` needs (~45), and it bounds the loop
/// for non-finite input, which then returns NaN instead of spinning.
const MAX_TERMS: usize = 300;

/// Sums `Σ_{k≥k0} t_k·f(k)` for the series `t_0 = 1`, `t_k = t_{k−1}·w/(k(k+shift))`,
/// stopping once the terms are past their peak (`k > |w|^{1/2}`) and negligible.
pub(crate) fn series(w: Complex, shift: f64, k0: usize, f: impl Fn(usize) -> f64) -> Complex {
    let w_abs = w.abs();
    let mut term = Complex::ONE;
    let mut sum = if k0 == 0 {
        term.scale(f(0))
    } else {
        Complex::ZERO
    };
    // Σ|t_k| sets the rounding floor of the sum, so terms below ε of it change nothing.
    let mut magnitude = 1.0;
    for k in 1..MAX_TERMS {
        let kf = k as f64;
        term = (term * w).scale(1.0 / (kf * (kf + shift)));
        if k >= k0 {
            sum = sum + term.scale(f(k));
        }
        let term_abs = term.abs();
        magnitude += term_abs;
        let past_peak = kf * kf > w_abs;
        if past_peak && term_abs <= 1e-17 * magnitude {
            break;
        }
    }
    sum
}

/// Bessel function of the first kind of order zero, `J0(z) = Σ (−z²/4)^k/(k!)²`.
pub fn j0(z: Complex) -> Complex {
    series(-(z * z).scale(0.25), 0.0, 0, |_| 1.0)
}

/// Bessel function of the first kind of order one,
/// `J1(z) = (z/2)·Σ (−z²/4)^k/(k!(k+1)!)`.
pub fn j1(z: Complex) -> Complex {
    z.scale(0.5) * series(-(z * z).scale(0.25), 1.0, 0, |_| 1.0)
}

/// Oscillating pipe flow driven by `−∂p/∂x = G cos(ωt)` (Womersley).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Womersley {
    /// Pipe radius R, m.
    pub radius: f64,
    /// Fluid density ρ, kg/m³.
    pub density: f64,
    /// Kinematic viscosity ν, m²/s.
    pub kinematic_viscosity: f64,
    /// Angular frequency ω, rad/s.
    pub angular_frequency: f64,
    /// Pressure-gradient amplitude G, Pa/m (for the orifice, `(p1 − p2)/l`).
    pub gradient_amplitude: f64,
}

impl Womersley {
    /// Checks that radius, density, viscosity and frequency are positive and finite and that
    /// the gradient amplitude is finite (it may be zero or negative).
    pub fn new(
        radius: f64,
        density: f64,
        kinematic_viscosity: f64,
        angular_frequency: f64,
        gradient_amplitude: f64,
    ) -> Result<Womersley> {
        require_positive("radius", radius)?;
        require_positive("density", density)?;
        require_positive("kinematic_viscosity", kinematic_viscosity)?;
        require_positive("angular_frequency", angular_frequency)?;
        if !gradient_amplitude.is_finite() {
            return Err(ModelError::InvalidParameter {
                name: "gradient_amplitude",
                value: gradient_amplitude,
                allowed: "finite".into(),
            });
        }
        Ok(Womersley {
            radius,
            density,
            kinematic_viscosity,
            angular_frequency,
            gradient_amplitude,
        })
    }

    /// Womersley number `Wo = R √(ω/ν)`.
    pub fn womersley_number(&self) -> f64 {
        self.radius * (self.angular_frequency / self.kinematic_viscosity).sqrt()
    }

    /// `Λ = i^{3/2} Wo`.
    fn lambda(&self) -> Complex {
        Complex::I_POW_3_2.scale(self.womersley_number())
    }

    /// `G/(iωρ)`, the inviscid (plug-flow) velocity phasor, m/s.
    fn plug_phasor(&self) -> Complex {
        Complex::new(
            0.0,
            -self.gradient_amplitude / (self.angular_frequency * self.density),
        )
    }

    /// Complex velocity amplitude at radius `r`, m/s: `u(r, t) = Re{phasor · e^{iωt}}`.
    ///
    /// `1 − J0(Λs)/J0(Λ)` is summed as `Σ_{k≥1} t_k (1 − s^{2k}) / J0(Λ)`, with `t_k` the J0
    /// series terms, because the two ratios are nearly equal at small Wo and subtracting them
    /// would throw away digits; this also gives the Poiseuille limit without cancellation.
    pub fn velocity_phasor(&self, r: f64) -> Complex {
        let lambda = self.lambda();
        let s2 = (r / self.radius).powi(2);
        let w = -(lambda * lambda).scale(0.25);
        let numerator = series(w, 0.0, 1, |k| 1.0 - s2.powi(k as i32));
        self.plug_phasor() * numerator / j0(lambda)
    }

    /// Velocity at radius `r`, m, and time `t`, s, in m/s.
    pub fn velocity(&self, r: f64, t: f64) -> f64 {
        rotate(self.velocity_phasor(r), self.angular_frequency * t)
    }

    /// Complex amplitude of the cross-section mean velocity, m/s.
    ///
    /// `1 − 2J1(Λ)/(Λ J0(Λ)) = Σ_{k≥1} t_k·k/(k+1) / J0(Λ)`, summed directly for the same
    /// reason as in [`Womersley::velocity_phasor`].
    pub fn mean_velocity_phasor(&self) -> Complex {
        let lambda = self.lambda();
        let w = -(lambda * lambda).scale(0.25);
        let numerator = series(w, 0.0, 1, |k| k as f64 / (k as f64 + 1.0));
        self.plug_phasor() * numerator / j0(lambda)
    }

    /// Cross-section mean velocity at time `t`, s, in m/s.
    pub fn mean_velocity(&self, t: f64) -> f64 {
        rotate(self.mean_velocity_phasor(), self.angular_frequency * t)
    }
}

/// `Re{phasor · e^{iθ}}`.
pub(crate) fn rotate(phasor: Complex, theta: f64) -> f64 {
    phasor.re * theta.cos() - phasor.im * theta.sin()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: Complex, b: Complex) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn real_argument_values() {
        // Reference values from a 30-digit evaluation (mpmath).
        let cases = [
            (1.0, 0.765_197_686_557_966_6, 0.440_050_585_744_933_5),
            (5.0, -0.177_596_771_314_338_3, -0.327_579_137_591_465_2),
            (10.0, -0.245_935_764_451_348_3, 0.043_472_746_168_861_44),
        ];
        for (x, j0_ref, j1_ref) in cases {
            let z = Complex::new(x, 0.0);
            assert!((j0(z).re - j0_ref).abs() < 1e-15 * x.exp(), "J0({x})");
            assert!((j1(z).re - j1_ref).abs() < 1e-15 * x.exp(), "J1({x})");
            assert_eq!(j0(z).im, 0.0);
        }
        let z1 = Complex::new(1.0, 0.0);
        assert!((j0(z1).re - 0.765_197_686_557_966_6).abs() < 2e-16);
        assert!((j1(z1).re - 0.440_050_585_744_933_5).abs() < 2e-16);
        // Documented real-axis limit at |z| = 20.
        let z20 = Complex::new(20.0, 0.0);
        assert!((j0(z20).re - 0.167_024_664_340_583_15).abs() < 1e-9);
    }

    #[test]
    fn kelvin_functions_on_the_womersley_ray() {
        // ber(x) + i bei(x) = J0(x e^{3πi/4}); mpmath reference values.
        let cases = [
            (1.0, 0.984_381_781_213_087, 0.249_566_040_036_659_7),
            (2.0, 0.751_734_182_713_808_2, 0.972_291_627_306_661_2),
            (5.0, -6.230_082_478_666_358, 0.116_034_381_550_200_38),
            (10.0, 138.840_465_941_632_65, 56.370_458_553_906_64),
            (20.0, 47_489.370_265_061_76, 114_775.197_360_066_22),
        ];
        for (x, ber, bei) in cases {
            let got = j0(Complex::I_POW_3_2.scale(x));
            let want = Complex::new(ber, bei);
            assert!(rel(got, want) < 1e-14, "x = {x}: {got:?} vs {want:?}");
        }
        let cases_j1 = [
            (1.0, -0.395_868_261_019_711_4, 0.307_556_631_375_536_55),
            (10.0, -59.477_610_426_263_33, 131.878_639_175_686_93),
            (20.0, -113_602.518_986_650_45, 44_584.374_704_003_82),
        ];
        for (x, re, im) in cases_j1 {
            let got = j1(Complex::I_POW_3_2.scale(x));
            assert!(rel(got, Complex::new(re, im)) < 1e-14, "J1 x = {x}");
        }
    }

    #[test]
    fn general_complex_arguments() {
        let cases = [
            (
                Complex::new(3.0, 4.0),
                Complex::new(-8.812_143_793_697_906, -4.598_437_899_743_035),
                Complex::new(3.654_110_281_414_264_4, -8.403_104_256_583_087),
            ),
            (
                Complex::new(-7.0, 12.0),
                Complex::new(15_826.628_269_972_136, 7_604.867_112_503_836),
                Complex::new(-7_662.802_213_893_198, 15_187.038_731_924_915),
            ),
        ];
        for (z, j0_ref, j1_ref) in cases {
            assert!(rel(j0(z), j0_ref) < 1e-14, "J0({z:?})");
            assert!(rel(j1(z), j1_ref) < 1e-14, "J1({z:?})");
        }
    }

    #[test]
    fn symmetries_and_derivative_identities() {
        let z = Complex::new(2.3, -1.7);
        // J0 even, J1 odd, both real on the real axis so conjugation commutes.
        assert!(rel(j0(-z), j0(z)) < 1e-15);
        assert!(rel(j1(-z), -j1(z)) < 1e-15);
        assert!(rel(j0(z.conj()), j0(z).conj()) < 1e-15);
        // J0' = −J1 and (z J1)' = z J0, by central differences (h⁴-accurate five-point rule).
        let h = Complex::new(1e-3, 0.0);
        let d = |f: &dyn Fn(Complex) -> Complex| {
            let two = Complex::new(2.0, 0.0);
            (f(z - two * h) - f(z - h).scale(8.0) + f(z + h).scale(8.0) - f(z + two * h))
                / h.scale(12.0)
        };
        assert!(rel(d(&j0), -j1(z)) < 1e-11);
        assert!(rel(d(&|x| x * j1(x)), z * j0(z)) < 1e-11);
    }

    #[test]
    fn non_finite_input_returns_nan_without_hanging() {
        assert!(j0(Complex::new(f64::NAN, 0.0)).re.is_nan());
        assert!(j1(Complex::new(f64::INFINITY, 0.0)).re.is_nan());
    }

    fn flow(wo: f64) -> Womersley {
        let radius = 0.5e-3;
        let nu = 15e-6;
        Womersley::new(radius, 1.225, nu, wo * wo * nu / (radius * radius), 1.0e4).unwrap()
    }

    #[test]
    fn stable_forms_match_the_textbook_formula() {
        for wo in [1.0, 3.0, 5.0, 10.0, 20.0] {
            let f = flow(wo);
            let lambda = Complex::I_POW_3_2.scale(wo);
            for s in [0.0, 0.3, 0.7, 1.0] {
                let naive = f.plug_phasor() * (Complex::ONE - j0(lambda.scale(s)) / j0(lambda));
                let got = f.velocity_phasor(s * f.radius);
                assert!(
                    (got - naive).abs() <= 1e-12 * f.plug_phasor().abs(),
                    "Wo {wo} s {s}"
                );
            }
            let naive_mean =
                f.plug_phasor() * (Complex::ONE - j1(lambda).scale(2.0) / (lambda * j0(lambda)));
            assert!(rel(f.mean_velocity_phasor(), naive_mean) < 1e-12, "Wo {wo}");
        }
    }

    #[test]
    fn satisfies_the_momentum_equation_and_no_slip() {
        // ∂u/∂t − ν(u'' + u'/r) = G cos(ωt), checked by finite differences at Wo = 4.
        let f = flow(4.0);
        let (r, t) = (0.37 * f.radius, 0.21 / f.angular_frequency);
        let hr = 1e-3 * f.radius;
        let ht = 1e-3 / f.angular_frequency;
        let u = |r: f64, t: f64| f.velocity(r, t);
        let dudt = (u(r, t + ht) - u(r, t - ht)) / (2.0 * ht);
        let d2 = (u(r + hr, t) - 2.0 * u(r, t) + u(r - hr, t)) / (hr * hr);
        let d1 = (u(r + hr, t) - u(r - hr, t)) / (2.0 * hr);
        let residual = dudt - f.kinematic_viscosity * (d2 + d1 / r);
        let forcing = f.gradient_amplitude / f.density * (f.angular_frequency * t).cos();
        assert!(
            (residual - forcing).abs() < 1e-5 * forcing.abs(),
            "{residual} vs {forcing}"
        );
        assert!(f.velocity_phasor(f.radius).abs() < 1e-14 * f.plug_phasor().abs());
    }

    #[test]
    fn low_frequency_limit_is_poiseuille() {
        // Wo → 0: u → G R²/(4ρν)(1 − s²) in phase with the gradient, mean = half the centre.
        let f = flow(1e-3);
        let centre =
            f.gradient_amplitude * f.radius.powi(2) / (4.0 * f.density * f.kinematic_viscosity);
        let p = f.velocity_phasor(0.0);
        assert!((p.re - centre).abs() < 1e-6 * centre && p.im.abs() < 1e-6 * centre);
        let m = f.mean_velocity_phasor();
        assert!((m.re - 0.5 * centre).abs() < 1e-6 * centre);
    }

    #[test]
    fn womersley_rejects_bad_parameters() {
        assert!(Womersley::new(0.0, 1.0, 1.0, 1.0, 1.0).is_err());
        assert!(Womersley::new(1.0, 1.0, 1.0, 1.0, f64::NAN).is_err());
    }
}
