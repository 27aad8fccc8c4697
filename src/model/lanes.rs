//! Two `f64` lanes operated on together: the top and bottom halves of a twisted
//! (both-ends-to-the-middle) solve ([`crate::model::tridiagonal`],
//! [`crate::model::twisted_penta`]).
//!
//! The two halves of such a solve run the same arithmetic on different rows, so with the
//! rows stored in pairs every operation acts on both halves at once: half the instructions
//! of two scalar chains, with the same results bit for bit (each lane is ordinary IEEE
//! arithmetic). On x86-64 a `Lanes` is an SSE2 register (SSE2 is part of every x86-64 CPU;
//! its intrinsics are the crate's only `unsafe`): left to itself, the compiler's
//! vectoriser packed the lanes in reversed order and spent a shuffle on every load and
//! store. Elsewhere it is a `[f64; 2]`.

use std::ops::{Add, Div, Mul, Neg, Sub};

#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
mod imp {
    use std::arch::x86_64::{
        __m128d, _mm_add_pd, _mm_cvtsd_f64, _mm_div_pd, _mm_mul_pd, _mm_set_pd, _mm_set1_pd,
        _mm_sub_pd, _mm_unpackhi_pd, _mm_xor_pd,
    };

    // SAFETY (every `unsafe` below): these intrinsics only need SSE2, which this module is
    // compiled for (the `cfg` above; SSE2 is part of the x86-64 baseline), and they touch
    // no memory.

    /// Two lanes in one SSE2 register.
    #[derive(Clone, Copy)]
    #[repr(transparent)]
    pub struct Raw(__m128d);

    impl Raw {
        #[inline(always)]
        pub fn new(top: f64, bottom: f64) -> Raw {
            unsafe { Raw(_mm_set_pd(bottom, top)) }
        }
        #[inline(always)]
        pub fn splat(x: f64) -> Raw {
            unsafe { Raw(_mm_set1_pd(x)) }
        }
        #[inline(always)]
        pub fn top(self) -> f64 {
            unsafe { _mm_cvtsd_f64(self.0) }
        }
        #[inline(always)]
        pub fn bottom(self) -> f64 {
            unsafe { _mm_cvtsd_f64(_mm_unpackhi_pd(self.0, self.0)) }
        }
        #[inline(always)]
        pub fn add(self, b: Raw) -> Raw {
            unsafe { Raw(_mm_add_pd(self.0, b.0)) }
        }
        #[inline(always)]
        pub fn sub(self, b: Raw) -> Raw {
            unsafe { Raw(_mm_sub_pd(self.0, b.0)) }
        }
        #[inline(always)]
        pub fn mul(self, b: Raw) -> Raw {
            unsafe { Raw(_mm_mul_pd(self.0, b.0)) }
        }
        #[inline(always)]
        pub fn div(self, b: Raw) -> Raw {
            unsafe { Raw(_mm_div_pd(self.0, b.0)) }
        }
        #[inline(always)]
        pub fn neg(self) -> Raw {
            // Flips the sign bits, like scalar negation (−0 for 0).
            unsafe { Raw(_mm_xor_pd(self.0, _mm_set1_pd(-0.0))) }
        }
    }
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
mod imp {
    /// Two lanes as an array.
    #[derive(Clone, Copy)]
    pub struct Raw([f64; 2]);

    impl Raw {
        #[inline(always)]
        pub fn new(top: f64, bottom: f64) -> Raw {
            Raw([top, bottom])
        }
        #[inline(always)]
        pub fn splat(x: f64) -> Raw {
            Raw([x, x])
        }
        #[inline(always)]
        pub fn top(self) -> f64 {
            self.0[0]
        }
        #[inline(always)]
        pub fn bottom(self) -> f64 {
            self.0[1]
        }
        #[inline(always)]
        pub fn add(self, b: Raw) -> Raw {
            Raw([self.0[0] + b.0[0], self.0[1] + b.0[1]])
        }
        #[inline(always)]
        pub fn sub(self, b: Raw) -> Raw {
            Raw([self.0[0] - b.0[0], self.0[1] - b.0[1]])
        }
        #[inline(always)]
        pub fn mul(self, b: Raw) -> Raw {
            Raw([self.0[0] * b.0[0], self.0[1] * b.0[1]])
        }
        #[inline(always)]
        pub fn div(self, b: Raw) -> Raw {
            Raw([self.0[0] / b.0[0], self.0[1] / b.0[1]])
        }
        #[inline(always)]
        pub fn neg(self) -> Raw {
            Raw([-self.0[0], -self.0[1]])
        }
    }
}

/// Two lanes: the top half's row and the bottom half's.
#[derive(Clone, Copy)]
pub struct Lanes(imp::Raw);

impl Lanes {
    /// The lanes `top` and `bottom`.
    #[inline(always)]
    pub fn new(top: f64, bottom: f64) -> Lanes {
        Lanes(imp::Raw::new(top, bottom))
    }

    /// Both lanes equal to `x`.
    #[inline(always)]
    pub fn splat(x: f64) -> Lanes {
        Lanes(imp::Raw::splat(x))
    }

    /// The top lane.
    #[inline(always)]
    pub fn top(self) -> f64 {
        self.0.top()
    }

    /// The bottom lane.
    #[inline(always)]
    pub fn bottom(self) -> f64 {
        self.0.bottom()
    }

    /// `[top, bottom]`.
    #[inline(always)]
    pub fn to_array(self) -> [f64; 2] {
        [self.top(), self.bottom()]
    }

    /// The sum of the two lanes.
    #[inline(always)]
    pub fn sum(self) -> f64 {
        self.top() + self.bottom()
    }
}

impl From<[f64; 2]> for Lanes {
    #[inline(always)]
    fn from([top, bottom]: [f64; 2]) -> Lanes {
        Lanes::new(top, bottom)
    }
}

impl Default for Lanes {
    #[inline(always)]
    fn default() -> Lanes {
        Lanes::splat(0.0)
    }
}

impl PartialEq for Lanes {
    fn eq(&self, other: &Lanes) -> bool {
        self.to_array() == other.to_array()
    }
}

impl std::fmt::Debug for Lanes {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Lanes{:?}", self.to_array())
    }
}

macro_rules! lane_op {
    ($trait:ident, $method:ident) => {
        impl $trait for Lanes {
            type Output = Lanes;
            #[inline(always)]
            fn $method(self, rhs: Lanes) -> Lanes {
                Lanes(self.0.$method(rhs.0))
            }
        }
    };
}

lane_op!(Add, add);
lane_op!(Sub, sub);
lane_op!(Mul, mul);
lane_op!(Div, div);

impl Mul<Lanes> for f64 {
    type Output = Lanes;
    #[inline(always)]
    fn mul(self, rhs: Lanes) -> Lanes {
        Lanes::splat(self) * rhs
    }
}

impl Neg for Lanes {
    type Output = Lanes;
    #[inline(always)]
    fn neg(self) -> Lanes {
        Lanes(self.0.neg())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_are_lane_wise_ieee_arithmetic() {
        let (a, b) = (Lanes::new(1.5, -2.0), Lanes::new(0.25, 3.0));
        assert_eq!((a + b).to_array(), [1.75, 1.0]);
        assert_eq!((a - b).to_array(), [1.25, -5.0]);
        assert_eq!((a * b).to_array(), [0.375, -6.0]);
        assert_eq!((a / b).to_array(), [6.0, -2.0 / 3.0]);
        assert_eq!((-a).to_array(), [-1.5, 2.0]);
        assert_eq!((2.0 * a).to_array(), [3.0, -4.0]);
        assert_eq!(a.sum(), -0.5);
        assert!((-Lanes::splat(0.0)).top().is_sign_negative());
    }
}
