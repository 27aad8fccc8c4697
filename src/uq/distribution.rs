//! The distribution of one toleranced parameter.
//!
//! A tolerance is a shape (normal or uniform), a spread (absolute, in the parameter's SI
//! unit, or relative to the nominal) and an optional truncation; the distribution is centred
//! on the nominal and always truncated to the parameter's physical range (a thickness
//! stays positive, ν in (0, 0.5)), intersected with the truncation the tolerance gives
//! (e.g. parts screened at ±3σ).
//!
//! Values are drawn by the inverse CDF of a uniform variate u ∈ (0, 1):
//! x = F⁻¹(F(a) + u·(F(b) − F(a))) for the truncation [a, b], so one path serves plain
//! Monte Carlo and low-discrepancy designs (a Sobol point keeps its stratification through a
//! monotone map). For the normal, F is Φ of the standardised variable; an interval entirely
//! above the mean is mapped through the upper tail Q = 1 − Φ instead, so that a truncation far
//! out in a tail loses no precision to 1 − Φ rounding to 0.
//!
//! A truncation that leaves less than [`MIN_RETAINED_MASS`] of the probability is refused:
//! beyond a 3.1σ cut (mass 10⁻³) the truncated normal's samples lie within ≈ σ/3 of the bound
//! (the mean excess of a normal tail beyond z is ≈ σ/z), so they describe the bound, not the
//! fabrication process, and the tolerance as written is almost certainly a mistake.

use super::{Result, UqError, require_finite};
use statrs::distribution::{ContinuousCDF, Normal};
use std::f64::consts::FRAC_1_SQRT_2;
use std::fmt;

/// Smallest probability a truncation may leave (see the module docs).
pub const MIN_RETAINED_MASS: f64 = 1e-3;

/// An interval of allowed values, each end open or closed (±∞ for no bound).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PhysicalRange {
    /// Lower end.
    pub lower: f64,
    /// Upper end.
    pub upper: f64,
    /// Whether the lower end itself is excluded.
    pub lower_open: bool,
    /// Whether the upper end itself is excluded.
    pub upper_open: bool,
}

impl PhysicalRange {
    /// (0, ∞): sizes, moduli, densities.
    pub const POSITIVE: PhysicalRange = PhysicalRange {
        lower: 0.0,
        upper: f64::INFINITY,
        lower_open: true,
        upper_open: true,
    };
    /// [0, ∞): damping, |d31|, a PZT radius of 0 (bare plate).
    pub const NON_NEGATIVE: PhysicalRange = PhysicalRange {
        lower: 0.0,
        upper: f64::INFINITY,
        lower_open: false,
        upper_open: true,
    };
    /// (−∞, ∞).
    pub const ANY: PhysicalRange = PhysicalRange {
        lower: f64::NEG_INFINITY,
        upper: f64::INFINITY,
        lower_open: true,
        upper_open: true,
    };

    /// The open interval (lower, upper).
    pub const fn open(lower: f64, upper: f64) -> PhysicalRange {
        PhysicalRange {
            lower,
            upper,
            lower_open: true,
            upper_open: true,
        }
    }

    /// Whether `x` lies in the range.
    pub fn contains(&self, x: f64) -> bool {
        let above = if self.lower_open {
            x > self.lower
        } else {
            x >= self.lower
        };
        let below = if self.upper_open {
            x < self.upper
        } else {
            x <= self.upper
        };
        above && below
    }
}

impl fmt::Display for PhysicalRange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let open = if self.lower_open { '(' } else { '[' };
        let close = if self.upper_open { ')' } else { ']' };
        write!(f, "{open}{}, {}{close}", self.lower, self.upper)
    }
}

/// The shape of a tolerance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Shape {
    /// Normal with standard deviation σ = the spread.
    Normal,
    /// Uniform on nominal ± the spread (half-width).
    Uniform,
}

/// How large a tolerance is.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Spread {
    /// In the parameter's SI unit.
    Absolute(f64),
    /// As a fraction of |nominal| (0.05 = 5 %).
    Relative(f64),
}

/// A tolerance as a study states it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Tolerance {
    /// Normal or uniform.
    pub shape: Shape,
    /// σ (normal) or half-width (uniform).
    pub spread: Spread,
    /// Extra truncation [lower, upper] in SI units (intersected with the physical range).
    pub truncation: Option<[f64; 2]>,
}

/// A truncated distribution, ready to map uniform variates to values.
#[derive(Debug, Clone, PartialEq)]
pub struct Distribution {
    parameter: String,
    shape: Shape,
    centre: f64,
    scale: f64,
    range: PhysicalRange,
    lower: f64,
    upper: f64,
    /// Standardised-CDF values at the bounds: Φ(a), Φ(b) (or Q(a), Q(b) in the upper tail;
    /// the fractions of the uniform's support below each bound).
    cdf_lower: f64,
    cdf_upper: f64,
    upper_tail: bool,
}

/// Φ(z), by libm's erfc (accurate to ~1 ulp, unlike statrs 0.19.1's: see Cargo.toml).
fn phi(z: f64) -> f64 {
    0.5 * libm::erfc(-z * FRAC_1_SQRT_2)
}

/// Q(z) = 1 − Φ(z) without cancellation.
fn upper_tail(z: f64) -> f64 {
    0.5 * libm::erfc(z * FRAC_1_SQRT_2)
}

/// Φ⁻¹(p) = −√2·erfc⁻¹(2p) (statrs' erfc⁻¹ is good to < 2 ulp).
fn phi_inverse(p: f64) -> f64 {
    Normal::standard().inverse_cdf(p)
}

impl Distribution {
    /// The distribution of `parameter` (its name, for errors) about `nominal` under
    /// `tolerance`, truncated to `range`.
    pub fn new(
        parameter: &str,
        nominal: f64,
        tolerance: &Tolerance,
        range: PhysicalRange,
    ) -> Result<Distribution> {
        require_finite(parameter, "nominal", nominal)?;
        if !range.contains(nominal) {
            return Err(UqError::NominalOutOfRange {
                parameter: parameter.into(),
                value: nominal,
                range: range.to_string(),
            });
        }
        let scale = match tolerance.spread {
            Spread::Absolute(s) => require_finite(parameter, "spread", s)?,
            Spread::Relative(r) => require_finite(parameter, "relative spread", r)? * nominal.abs(),
        };
        if scale.is_nan() || scale <= 0.0 {
            return Err(UqError::NonPositiveSpread {
                parameter: parameter.into(),
                what: match tolerance.shape {
                    Shape::Normal => "standard deviation",
                    Shape::Uniform => "half-width",
                },
                value: scale,
            });
        }
        let (mut lower, mut upper) = (range.lower, range.upper);
        if let Some([lo, hi]) = tolerance.truncation {
            require_finite(parameter, "truncation lower bound", lo)?;
            require_finite(parameter, "truncation upper bound", hi)?;
            if lo >= hi {
                return Err(UqError::ReversedBounds {
                    parameter: parameter.into(),
                    lower: lo,
                    upper: hi,
                });
            }
            lower = lower.max(lo);
            upper = upper.min(hi);
        }
        if tolerance.shape == Shape::Uniform {
            lower = lower.max(nominal - scale);
            upper = upper.min(nominal + scale);
        }
        let mut d = Distribution {
            parameter: parameter.into(),
            shape: tolerance.shape,
            centre: nominal,
            scale,
            range,
            lower,
            upper,
            cdf_lower: 0.0,
            cdf_upper: 0.0,
            upper_tail: false,
        };
        d.set_cdf_bounds();
        let retained = d.retained_mass();
        if retained.is_nan() || retained < MIN_RETAINED_MASS {
            return Err(UqError::NoProbabilityMass {
                parameter: parameter.into(),
                lower,
                upper,
                retained: retained.max(0.0),
                minimum: MIN_RETAINED_MASS,
            });
        }
        Ok(d)
    }

    fn set_cdf_bounds(&mut self) {
        let (c, s) = (self.centre, self.scale);
        match self.shape {
            Shape::Normal => {
                let (a, b) = ((self.lower - c) / s, (self.upper - c) / s);
                self.upper_tail = a > 0.0;
                (self.cdf_lower, self.cdf_upper) = if self.upper_tail {
                    (upper_tail(a), upper_tail(b))
                } else {
                    (phi(a), phi(b))
                };
            }
            Shape::Uniform => {
                let frac = |x: f64| ((x - (c - s)) / (2.0 * s)).clamp(0.0, 1.0);
                (self.cdf_lower, self.cdf_upper) = (frac(self.lower), frac(self.upper));
            }
        }
    }

    /// The parameter's name.
    pub fn parameter(&self) -> &str {
        &self.parameter
    }

    /// Normal or uniform.
    pub fn shape(&self) -> Shape {
        self.shape
    }

    /// The nominal (the untruncated distribution's centre).
    pub fn centre(&self) -> f64 {
        self.centre
    }

    /// σ or half-width, SI.
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// The effective truncation [lower, upper].
    pub fn bounds(&self) -> (f64, f64) {
        (self.lower, self.upper)
    }

    /// Probability of the untruncated distribution inside the bounds.
    pub fn retained_mass(&self) -> f64 {
        if self.upper_tail {
            self.cdf_lower - self.cdf_upper
        } else {
            self.cdf_upper - self.cdf_lower
        }
    }

    /// The value at probability level `u` ∈ (0, 1) of the truncated distribution.
    pub fn quantile(&self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        let p = self.cdf_lower + u * (self.cdf_upper - self.cdf_lower);
        let x = match self.shape {
            Shape::Normal => {
                let z = phi_inverse(p);
                self.centre + self.scale * if self.upper_tail { -z } else { z }
            }
            Shape::Uniform => self.centre - self.scale + 2.0 * self.scale * p,
        };
        self.inside(x)
    }

    /// Clamps round-off back into the bounds and off an open end of the physical range.
    fn inside(&self, x: f64) -> f64 {
        let mut x = x.clamp(self.lower, self.upper);
        if self.range.lower_open && x <= self.range.lower {
            x = self.range.lower.next_up();
        }
        if self.range.upper_open && x >= self.range.upper {
            x = self.range.upper.next_down();
        }
        x
    }

    /// The truncated distribution's CDF at `x`.
    pub fn cdf(&self, x: f64) -> f64 {
        if x <= self.lower {
            return 0.0;
        }
        if x >= self.upper {
            return 1.0;
        }
        let level = match self.shape {
            Shape::Normal => {
                let z = (x - self.centre) / self.scale;
                if self.upper_tail {
                    upper_tail(z)
                } else {
                    phi(z)
                }
            }
            Shape::Uniform => (x - (self.centre - self.scale)) / (2.0 * self.scale),
        };
        ((level - self.cdf_lower) / (self.cdf_upper - self.cdf_lower)).clamp(0.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn normal(sigma: Spread, truncation: Option<[f64; 2]>) -> Tolerance {
        Tolerance {
            shape: Shape::Normal,
            spread: sigma,
            truncation,
        }
    }

    #[test]
    fn the_quantile_inverts_the_cdf_inside_and_far_out_in_a_tail() {
        // Untruncated, a ±3σ screen, and a cut 2σ above the mean (upper-tail path).
        let cases = [
            (None, PhysicalRange::ANY),
            (Some([-3.0, 3.0]), PhysicalRange::ANY),
            (Some([2.0, 9.0]), PhysicalRange::ANY),
        ];
        for (truncation, range) in cases {
            let d = Distribution::new("x", 0.0, &normal(Spread::Absolute(1.0), truncation), range)
                .expect("valid");
            for u in [1e-9, 0.01, 0.3, 0.5, 0.77, 0.999_999] {
                let x = d.quantile(u);
                assert!(
                    (d.cdf(x) - u).abs() < 1e-12 * u.max(1e-3),
                    "u {u}: x {x} cdf {}",
                    d.cdf(x)
                );
            }
        }
        // The known normal quantile: Φ⁻¹(0.975) = 1.959963984540054.
        let d = Distribution::new(
            "x",
            10.0,
            &normal(Spread::Absolute(2.0), None),
            PhysicalRange::ANY,
        )
        .expect("valid");
        assert!((d.quantile(0.975) - (10.0 + 2.0 * 1.959_963_984_540_054)).abs() < 1e-12);
    }

    #[test]
    fn a_relative_spread_scales_with_the_nominal_and_positive_values_stay_positive() {
        let tol = normal(Spread::Relative(0.5), None);
        let d = Distribution::new("diaphragm_thickness", 2e-6, &tol, PhysicalRange::POSITIVE)
            .expect("valid");
        assert_eq!(d.scale(), 1e-6);
        // 2σ below the mean is cut at 0: Φ(−2) = 0.02275 of the mass is gone.
        assert!((d.retained_mass() - (1.0 - 0.022_750_131_948_179_2)).abs() < 1e-12);
        for u in [0.0, 1e-300, 1e-12, 0.5] {
            assert!(d.quantile(u) > 0.0);
        }
    }

    #[test]
    fn uniform_tolerances_cover_nominal_plus_minus_the_half_width() {
        let tol = Tolerance {
            shape: Shape::Uniform,
            spread: Spread::Absolute(0.2),
            truncation: Some([0.9, 5.0]),
        };
        let d = Distribution::new("x", 1.0, &tol, PhysicalRange::POSITIVE).expect("valid");
        assert_eq!(d.bounds(), (0.9, 1.2));
        assert!((d.retained_mass() - 0.75).abs() < 1e-15);
        assert!((d.quantile(0.5) - 1.05).abs() < 1e-15);
        assert!((d.cdf(1.0) - 1.0 / 3.0).abs() < 1e-15);
    }

    #[test]
    fn bad_tolerances_are_refused_with_the_parameter_and_the_range() {
        let range = PhysicalRange::POSITIVE;
        let err = |nominal, tol: Tolerance| {
            Distribution::new("cavity_height", nominal, &tol, range)
                .expect_err("must be refused")
                .to_string()
        };
        let e = err(2e-6, normal(Spread::Absolute(0.0), None));
        assert!(
            e.contains("cavity_height") && e.contains("standard deviation") && e.contains("> 0"),
            "{e}"
        );
        let e = err(2e-6, normal(Spread::Relative(-0.1), None));
        assert!(e.contains("must be > 0"), "{e}");
        let e = err(2e-6, normal(Spread::Absolute(1e-7), Some([3e-6, 1e-6])));
        assert!(e.contains("reversed"), "{e}");
        let e = err(2e-6, normal(Spread::Absolute(1e-7), Some([3e-6, 4e-6])));
        assert!(
            e.contains("keeps only") && e.contains("at least 1e-3"),
            "{e}"
        );
        let e = err(f64::NAN, normal(Spread::Absolute(1e-7), None));
        assert!(e.contains("not a finite number"), "{e}");
        let e = err(2e-6, normal(Spread::Absolute(f64::INFINITY), None));
        assert!(e.contains("spread") && e.contains("finite"), "{e}");
        let e = err(-1e-6, normal(Spread::Absolute(1e-7), None));
        assert!(e.contains("outside its physical range (0, inf)"), "{e}");
        // A uniform tolerance that lies entirely outside a truncation.
        let e = err(
            2e-6,
            Tolerance {
                shape: Shape::Uniform,
                spread: Spread::Absolute(1e-7),
                truncation: Some([3e-6, 4e-6]),
            },
        );
        assert!(e.contains("keeps only 0.000e0"), "{e}");
    }
}
