//! Corrections of the GP by simulation, for the sequential GP of
//! [`crate::design::sequential`]: local monomial factors on named constraints, and a
//! trust region around the point they were fitted at.
//!
//! A factor m multiplies a constraint's GP form, g ≤ 1 becoming m·g ≤ 1, and its
//! physical ratio alike, so the solution's reported ratios, activity and duals are
//! those of the corrected constraint. A monomial times a posynomial is a posynomial:
//! the corrected problem is still a geometric program. The trust region is a pair of
//! monomial bounds e^{−ρ} ≤ x_i/x_i⁰ ≤ e^{ρ} on every free size.

use super::{
    ConstraintKind, DESIGN_VARIABLES, DesignConstraint, DesignProblem, DesignVector, PhysicalRatio,
    VARIABLE_NAMES,
};
use crate::design::gp::Monomial;

/// m(x) = ratio · Π (x_i/x⁰_i)^{a_i}: a monomial of the five sizes written about the
/// point x⁰ it was fitted at, so that `ratio` is its value there.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LocalMonomial {
    /// Value at the centre.
    pub ratio: f64,
    /// The centre x⁰ (m).
    pub centre: DesignVector,
    /// Exponents a_i, in variable order.
    pub exponents: [f64; DESIGN_VARIABLES],
}

impl LocalMonomial {
    /// The constant `ratio` (no exponents) about `centre`.
    pub fn constant(ratio: f64, centre: DesignVector) -> LocalMonomial {
        LocalMonomial {
            ratio,
            centre,
            exponents: [0.0; DESIGN_VARIABLES],
        }
    }

    /// The value at `x`.
    pub fn eval(&self, x: &DesignVector) -> f64 {
        let (x, c) = (x.to_array(), self.centre.to_array());
        let log: f64 = (0..DESIGN_VARIABLES)
            .filter(|&i| self.exponents[i] != 0.0)
            .map(|i| self.exponents[i] * (x[i] / c[i]).ln())
            .sum();
        self.ratio * log.exp()
    }

    /// The coefficient c of c·Π x_i^{a_i} (SI units).
    pub fn coefficient(&self) -> f64 {
        self.gp(DESIGN_VARIABLES).coefficient
    }

    /// 1/m.
    pub fn inverse(&self) -> LocalMonomial {
        LocalMonomial {
            ratio: 1.0 / self.ratio,
            centre: self.centre,
            exponents: self.exponents.map(|a| -a),
        }
    }

    /// As a [`Monomial`] over a GP vector of `n` variables (the five sizes first).
    pub fn gp(&self, n: usize) -> Monomial {
        let c = self.centre.to_array();
        let log_coefficient: f64 = self.ratio.ln()
            - (0..DESIGN_VARIABLES)
                .map(|i| self.exponents[i] * c[i].ln())
                .sum::<f64>();
        let powers: Vec<(usize, f64)> = self.exponents.iter().copied().enumerate().collect();
        Monomial::with_powers(n, log_coefficient.exp(), &powers)
    }
}

/// A box e^{−radius} ≤ x_i/centre_i ≤ e^{radius} on every free size.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TrustRegion {
    /// The centre (m).
    pub centre: DesignVector,
    /// Half-width in ln x.
    pub radius: f64,
}

/// What the simulation corrects in the GP.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Corrections {
    /// (constraint name, factor m): the corrected constraint is m·g ≤ 1.
    pub factors: Vec<(String, LocalMonomial)>,
    /// The trust region, if any.
    pub trust_region: Option<TrustRegion>,
}

impl Corrections {
    /// The factor on constraint `name`, if any.
    pub fn factor(&self, name: &str) -> Option<&LocalMonomial> {
        self.factors.iter().find(|(n, _)| n == name).map(|(_, m)| m)
    }
}

impl DesignProblem {
    /// The same problem with the simulation's corrections (replacing any before).
    pub fn with_corrections(mut self, corrections: Corrections) -> DesignProblem {
        self.corrections = Some(corrections);
        self.constraints = self.build_constraints();
        self
    }

    /// The corrections in force.
    pub fn corrections(&self) -> Option<&Corrections> {
        self.corrections.as_ref()
    }

    /// Multiplies the corrected constraints by their factors and appends the trust
    /// region (the last step of [`DesignProblem::build_constraints`]).
    pub(super) fn apply_corrections(&self, constraints: &mut Vec<DesignConstraint>) {
        let Some(corr) = &self.corrections else {
            return;
        };
        let n = self.n();
        for c in constraints.iter_mut() {
            let Some(m) = corr.factor(&c.name) else {
                continue;
            };
            let factor = m.gp(n);
            c.gp = c.gp.times(&factor);
            let physical = std::mem::replace(&mut c.physical, Box::new(|_, _| 0.0));
            let m = *m;
            c.physical =
                Box::new(move |p, x| physical(p, x) * m.eval(&DesignVector::from_slice(x)));
            c.gp_exact = false;
            c.label = format!("{} (simulation-corrected)", c.label);
        }
        if let Some(tr) = corr.trust_region {
            self.trust_region(tr, constraints);
        }
    }

    /// e^{−ρ} ≤ x_i/x⁰_i ≤ e^{ρ} for every size that is not fixed.
    fn trust_region(&self, tr: TrustRegion, constraints: &mut Vec<DesignConstraint>) {
        let centre = tr.centre.to_array();
        let span = tr.radius.exp();
        for (i, name) in VARIABLE_NAMES.iter().enumerate() {
            if self.requirements.fixed[i].is_some() {
                continue;
            }
            let (hi, lo) = (centre[i] * span, centre[i] / span);
            let bound = |upper: bool| -> (Monomial, PhysicalRatio) {
                if upper {
                    (
                        self.mono(1.0 / hi, &[(i, 1.0)]),
                        Box::new(move |p, _| p.design.to_array()[i] / hi),
                    )
                } else {
                    (
                        self.mono(lo, &[(i, -1.0)]),
                        Box::new(move |p, _| lo / p.design.to_array()[i]),
                    )
                }
            };
            for (upper, suffix) in [(true, "max"), (false, "min")] {
                let (gp, physical) = bound(upper);
                constraints.push(DesignConstraint {
                    name: format!("trust_region.{name}_{suffix}"),
                    label: format!(
                        "trust region: {name} within e^(±{:.3}) of the iterate",
                        tr.radius
                    ),
                    kind: ConstraintKind::TrustRegion,
                    gp: gp.into(),
                    equality: false,
                    gp_exact: true,
                    physical,
                });
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_local_monomial_is_its_ratio_at_the_centre_and_a_power_law_around_it() {
        let centre = DesignVector::from_slice(&[2e-6, 4e-6, 2e-6, 75e-6, 1e-6]);
        let m = LocalMonomial {
            ratio: 0.5,
            centre,
            exponents: [0.25, -0.5, 0.0, 1.5, -0.3],
        };
        assert!((m.eval(&centre) - 0.5).abs() < 1e-15);
        let mut x = centre.to_array();
        x[3] *= 2.0;
        let xv = DesignVector::from_slice(&x);
        assert!((m.eval(&xv) / (0.5 * 2f64.powf(1.5)) - 1.0).abs() < 1e-14);
        let gp = m.gp(7);
        let mut full = x.to_vec();
        full.extend([3.0, 5.0]);
        assert!((gp.eval(&full) / m.eval(&xv) - 1.0).abs() < 1e-12);
        assert!((m.inverse().eval(&xv) * m.eval(&xv) - 1.0).abs() < 1e-14);
    }
}
