//! Closed-form solutions of the axisymmetric clamped plate.
//!
//! * Uniform plate: fundamental frequency f₁ = 10.2158/(2πR²)·√(D/ρt) and static
//!   deflection under uniform pressure w = q(R² − r²)²/(64D) (Timoshenko & Woinowsky-
//!   Krieger, §15 and §62).
//! * Composite plate (laminate for r < R_p, diaphragm outside) under uniform pressure q
//!   and the piezo moment M_p. In each region of constant rigidity D the static
//!   equation D∇⁴w = q has the general solution
//!   w = A + B r² + C ln r + E r² ln r + q r⁴/(64D).
//!   Regularity at r = 0 removes C and E inside. The six remaining constants follow from
//!   w = 0 and w′ = 0 at R_d and, at R_p, continuity of w, of w′, of the radial moment
//!   and of the shear force, where
//!   M_r = D(w″ + ν w′/r) (+ M_p inside: the PZT's induced moment, whose sign is the one
//!   for which positive M_p deflects the centre positively, as in the solver), and
//!   Q = D (∇²w)′ (M_p is uniform and does not enter the shear).
//!   Shear continuity with the same q on both sides forces E = 0 outside (E would be a
//!   point load at the centre). The system is solved in the scaled radius s = r/R_d,
//!   with ln s in place of ln r, so that every unknown is a deflection.

use crate::model::laminate::SectionProperties;
use nalgebra::{Matrix6, Vector6};
use std::f64::consts::PI;

/// λ² of the fundamental clamped-plate mode (first root of J₀I₁ + I₀J₁ = 0, squared).
pub const CLAMPED_FUNDAMENTAL_LAMBDA_SQ: f64 = 10.215_8;

/// Fundamental frequency of a uniform clamped circular plate, Hz.
pub fn uniform_fundamental_hz(radius: f64, rigidity: f64, mass_per_area: f64) -> f64 {
    CLAMPED_FUNDAMENTAL_LAMBDA_SQ / (2.0 * PI * radius * radius) * (rigidity / mass_per_area).sqrt()
}

/// Static deflection of a uniform clamped plate under uniform pressure q, m.
pub fn uniform_static_deflection(radius: f64, rigidity: f64, pressure: f64, r: f64) -> f64 {
    pressure * (radius * radius - r * r).powi(2) / (64.0 * rigidity)
}

/// The exact static solution of the composite plate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompositeStatic {
    radius: f64,
    piezo_radius: f64,
    /// Scaled constants [a1, b1, a2, b2, c2, e2] (module docs).
    coef: [f64; 6],
    q1: f64,
    q2: f64,
}

impl CompositeStatic {
    /// Solves for the constants. `0 < piezo_radius < radius` is required; `moment` is
    /// M_p in N·m/m, `pressure` the uniform net pressure into the cavity in Pa.
    pub fn new(
        radius: f64,
        piezo_radius: f64,
        inner: SectionProperties,
        outer: SectionProperties,
        pressure: f64,
        moment: f64,
    ) -> CompositeStatic {
        let l = radius;
        let sp = piezo_radius / radius;
        let (d1, n1, d2, n2) = (
            inner.rigidity,
            inner.poisson_ratio,
            outer.rigidity,
            outer.poisson_ratio,
        );
        let q1 = pressure * l.powi(4) / (64.0 * d1);
        let q2 = pressure * l.powi(4) / (64.0 * d2);
        let ln = sp.ln();
        // Unknowns x = [a1, b1, a2, b2, c2, e2].
        #[rustfmt::skip]
        let a = Matrix6::from_row_slice(&[
            // w(R_d) = 0
            0.0, 0.0, 1.0, 1.0, 0.0, 0.0,
            // w'(R_d) = 0
            0.0, 0.0, 0.0, 2.0, 1.0, 1.0,
            // w continuous at R_p
            1.0, sp * sp, -1.0, -sp * sp, -ln, -sp * sp * ln,
            // w' continuous at R_p
            0.0, 2.0 * sp, 0.0, -2.0 * sp, -1.0 / sp, -(2.0 * sp * ln + sp),
            // radial moment continuous at R_p (times L²)
            0.0, d1 * 2.0 * (1.0 + n1), 0.0, -d2 * 2.0 * (1.0 + n2),
            d2 * (1.0 - n2) / (sp * sp), -d2 * ((2.0 + 2.0 * n2) * ln + 3.0 + n2),
            // shear continuous at R_p (the q terms cancel: D1 Q1 = D2 Q2)
            0.0, 0.0, 0.0, 0.0, 0.0, 4.0 * d2 / sp,
        ]);
        let b = Vector6::new(
            -q2,
            -4.0 * q2,
            (q2 - q1) * sp.powi(4),
            4.0 * (q2 - q1) * sp.powi(3),
            -moment * l * l + sp * sp * (d2 * q2 * (12.0 + 4.0 * n2) - d1 * q1 * (12.0 + 4.0 * n1)),
            0.0,
        );
        let x = a.lu().solve(&b).unwrap_or_else(Vector6::zeros);
        CompositeStatic {
            radius,
            piezo_radius,
            coef: [x[0], x[1], x[2], x[3], x[4], x[5]],
            q1,
            q2,
        }
    }

    /// Deflection at radius r (0 ≤ r ≤ R_d), m.
    pub fn deflection(&self, r: f64) -> f64 {
        let s = r / self.radius;
        let [a1, b1, a2, b2, c2, e2] = self.coef;
        if r <= self.piezo_radius {
            a1 + b1 * s * s + self.q1 * s.powi(4)
        } else {
            let ln = s.ln();
            a2 + b2 * s * s + c2 * ln + e2 * s * s * ln + self.q2 * s.powi(4)
        }
    }

    /// Swept volume ∫w dA, m³.
    pub fn swept_volume(&self) -> f64 {
        let [a1, b1, a2, b2, c2, e2] = self.coef;
        let sp = self.piezo_radius / self.radius;
        let inner = a1 * sp.powi(2) / 2.0 + b1 * sp.powi(4) / 4.0 + self.q1 * sp.powi(6) / 6.0;
        let anti = |s: f64| {
            let ln = if s > 0.0 { s.ln() } else { 0.0 };
            a2 * s * s / 2.0
                + b2 * s.powi(4) / 4.0
                + c2 * (s * s / 2.0 * ln - s * s / 4.0)
                + e2 * (s.powi(4) / 4.0 * ln - s.powi(4) / 16.0)
                + self.q2 * s.powi(6) / 6.0
        };
        2.0 * PI * self.radius.powi(2) * (inner + anti(1.0) - anti(sp))
    }
}
