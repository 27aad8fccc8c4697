//! A minimal complex number type: the Bessel series of the Womersley solution and the
//! roots of the paper's auxiliary equation (Eq. 19) need only a handful of operations,
//! which keeps the crate free of a complex-numbers dependency.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// A complex number with `f64` parts; just the operations the Bessel series needs.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Complex {
    /// Zero.
    pub const ZERO: Complex = Complex { re: 0.0, im: 0.0 };
    /// One.
    pub const ONE: Complex = Complex { re: 1.0, im: 0.0 };
    /// The imaginary unit.
    pub const I: Complex = Complex { re: 0.0, im: 1.0 };
    /// `i^{3/2} = e^{3πi/4}`, the principal value used by Womersley's argument.
    pub const I_POW_3_2: Complex = Complex {
        re: -std::f64::consts::FRAC_1_SQRT_2,
        im: std::f64::consts::FRAC_1_SQRT_2,
    };

    /// `re + i·im`.
    pub const fn new(re: f64, im: f64) -> Complex {
        Complex { re, im }
    }

    /// `modulus · e^{i·phase}`.
    pub fn from_polar(modulus: f64, phase: f64) -> Complex {
        Complex::new(modulus * phase.cos(), modulus * phase.sin())
    }

    /// Modulus `|z|`, overflow-safe.
    pub fn abs(self) -> f64 {
        self.re.hypot(self.im)
    }

    /// Argument in (−π, π].
    pub fn arg(self) -> f64 {
        self.im.atan2(self.re)
    }

    /// Complex conjugate.
    pub fn conj(self) -> Complex {
        Complex::new(self.re, -self.im)
    }

    /// `self · k` for real `k`.
    pub fn scale(self, k: f64) -> Complex {
        Complex::new(self.re * k, self.im * k)
    }
}

impl Add for Complex {
    type Output = Complex;
    fn add(self, o: Complex) -> Complex {
        Complex::new(self.re + o.re, self.im + o.im)
    }
}

impl Sub for Complex {
    type Output = Complex;
    fn sub(self, o: Complex) -> Complex {
        Complex::new(self.re - o.re, self.im - o.im)
    }
}

impl Mul for Complex {
    type Output = Complex;
    fn mul(self, o: Complex) -> Complex {
        Complex::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
}

impl Div for Complex {
    type Output = Complex;
    /// Smith's algorithm: scales by the larger part of the divisor so the intermediate
    /// products neither overflow nor lose precision needlessly.
    fn div(self, o: Complex) -> Complex {
        if o.re.abs() >= o.im.abs() {
            let ratio = o.im / o.re;
            let denom = o.re + o.im * ratio;
            Complex::new(
                (self.re + self.im * ratio) / denom,
                (self.im - self.re * ratio) / denom,
            )
        } else {
            let ratio = o.re / o.im;
            let denom = o.re * ratio + o.im;
            Complex::new(
                (self.re * ratio + self.im) / denom,
                (self.im * ratio - self.re) / denom,
            )
        }
    }
}

impl Neg for Complex {
    type Output = Complex;
    fn neg(self) -> Complex {
        Complex::new(-self.re, -self.im)
    }
}
