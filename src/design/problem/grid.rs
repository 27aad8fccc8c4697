//! The brute force's shortcut through [`DesignProblem::evaluate_stem`]: a grid varies
//! the orifice radius fastest, so the factors of the theory formulas that depend only on
//! the radius are computed once per radius axis ([`GridRadii`]), those that depend only
//! on the other four sizes once per stem ([`GridStem`]), and the gas and the sizes are
//! checked once, not in every formula of every point (`check_cavity` alone, with
//! `Air::validate`, was 6 % of a design study's time).
//!
//! # Why the numbers are bit-identical
//! Rust evaluates `a * b * c / (d * e)` as `((a·b)·c)/(d·e)`, each step rounded, and
//! neither reassociates nor fuses floating-point operations. Every formula is split here
//! at one of its own rounding steps: a left-to-right product prefix that holds only the
//! radius and constants, or a parenthesised denominator that holds only the stem's
//! sizes, is computed once and the rest of the expression is evaluated on it in the
//! theory function's order. The intermediate values are the theory function's, so the
//! result is too. Each helper names the function and equation it splits.
//!
//! # Feasibility by stem and by radius
//! [`FeasibilityChecks`] splits [`DesignProblem::is_feasible`]'s constraints into those
//! that cannot depend on the radius, those that depend on nothing else, and the rest: a
//! stem that fails one of the first has no feasible point, and the grid skips its
//! remaining radii (about half the stems of design_flight's search); a radius that fails
//! one of the second has none either, and the grid does not evaluate it at all.
//!
//! # Why the same points fail
//! The shortcut is taken only when every check the theory functions make, other than
//! the one on the damping ratio ([`theory::auxiliary_roots`], evaluated at every point
//! as before), holds for the gas, the radius and the stem: then the full evaluation
//! cannot fail elsewhere. Any other point goes through [`DesignProblem::evaluate_stem`]
//! itself, which raises its error.

use super::evaluate::{Orifice, Resolved, Stem};
use super::{ConstraintKind, DesignProblem, DesignVector, Performance, RO, S, U};
use crate::error::{Result as ModelResult, require_non_negative, require_positive};
use crate::model::air::Air;
use crate::theory;
use std::f64::consts::PI;

/// The radius-only factors of one radius of the grid's fastest axis.
#[derive(Debug, Clone, Copy)]
struct RadiusTerms {
    ro: f64,
    /// Eq. 17, `theory::orifice_oscillator_natural_frequency`: the numerator prefix
    /// 3π·R_o·R_o·kT of 3π·R_o·R_o·kT/(4·l·V).
    natural_numerator: f64,
    /// Eq. 13, `theory::helmholtz_angular_frequency` (in Eq. 24): π·R_o·R_o·kT of
    /// π·R_o·R_o·kT/(l·V).
    helmholtz_numerator: f64,
    /// Eqs. 17/21, `theory::viscous_decay_rate`: λ = 3ν/(R_o·R_o), whole.
    decay: f64,
    /// Eq. 6, `demands::knudsen_number` at the diameter 2R_o: λ_mfp/(2R_o), whole.
    knudsen: f64,
}

/// The radius axis of one grid level, its factors computed once.
#[derive(Debug, Clone)]
pub(crate) struct GridRadii {
    /// `None` where the gas or the radius fails a check: that point takes the full path.
    terms: Vec<Option<RadiusTerms>>,
    radii: Vec<f64>,
}

/// The stem-only factors of a stem's formulas.
#[derive(Debug, Clone, Copy)]
struct StemTerms {
    resolved: Resolved,
    /// Eq. 17's denominator 4·l·V.
    natural_denominator: f64,
    /// Eq. 13's denominator l·V.
    helmholtz_denominator: f64,
    /// Eq. 26, `theory::viscous_peak_velocity`: the pressure gradient ΔP/l it passes
    /// to Eq. 25.
    gradient: f64,
}

/// A stem prepared for the radius axis of a level.
#[derive(Debug, Clone)]
pub(crate) struct GridStem<'a> {
    problem: &'a DesignProblem,
    stem: Stem,
    /// `None` where a stem-only check fails: its points take the full path.
    terms: Option<StemTerms>,
    radii: &'a GridRadii,
}

impl GridRadii {
    /// The factors of every radius of `radii` (m) for the gas of `problem`.
    pub(crate) fn new(problem: &DesignProblem, radii: &[f64]) -> GridRadii {
        let air = problem.requirements.template.air;
        let valid_air = air.validate().is_ok();
        let terms = radii
            .iter()
            .map(|&ro| valid_air.then(|| radius_terms(&air, ro)).flatten())
            .collect();
        GridRadii {
            terms,
            radii: radii.to_vec(),
        }
    }

    /// The number of radii.
    pub(crate) fn len(&self) -> usize {
        self.radii.len()
    }
}

/// One radius's factors, or `None` if a formula would reject it (`require_positive` on
/// R_o, and on 2R_o in Eq. 6).
fn radius_terms(air: &Air, ro: f64) -> Option<RadiusTerms> {
    require_positive("orifice_radius", ro).ok()?;
    require_positive("orifice_diameter", 2.0 * ro).ok()?;
    let kt = air.kt();
    Some(RadiusTerms {
        ro,
        natural_numerator: 3.0 * PI * ro * ro * kt,
        helmholtz_numerator: PI * ro * ro * kt,
        decay: 3.0 * air.kinematic_viscosity / (ro * ro),
        knudsen: air.mean_free_path / (2.0 * ro),
    })
}

impl DesignProblem {
    /// The stem of `design` (its orifice radius ignored; the plate from the plate laws),
    /// ready to be completed at every radius of `radii`.
    pub(crate) fn grid_stem<'a>(
        &'a self,
        design: &DesignVector,
        radii: &'a GridRadii,
    ) -> GridStem<'a> {
        let plate = self
            .laws
            .predict(design.diaphragm_radius, design.diaphragm_thickness);
        let stem = self.stem(design, &plate);
        let terms = stem_terms(&stem);
        GridStem {
            problem: self,
            stem,
            terms,
            radii,
        }
    }
}

/// A stem's factors, or `None` if a stem-only value is an error or fails a check of the
/// formulas (`check_cavity`'s l and V, the ΔP of Eqs. 24 and 26, Eq. 25's gradient).
fn stem_terms(stem: &Stem) -> Option<StemTerms> {
    let l = stem.design.orifice_length;
    let volume = *stem.volume.as_ref().ok()?;
    let pressure_jump = *stem.pressure_jump.as_ref().ok()?;
    let radii = *stem.radii.as_ref().ok()?;
    require_positive("orifice_length", l).ok()?;
    require_positive("cavity_volume", volume).ok()?;
    require_non_negative("pressure_jump", pressure_jump).ok()?;
    let gradient = require_non_negative("pressure_gradient", pressure_jump / l).ok()?;
    Some(StemTerms {
        resolved: Resolved {
            volume,
            pressure_jump,
            radii,
        },
        natural_denominator: 4.0 * l * volume,
        helmholtz_denominator: l * volume,
        gradient,
    })
}

impl GridStem<'_> {
    /// The stem's design at the `k`-th radius: exactly
    /// [`DesignProblem::evaluate_stem`] at that radius.
    pub(crate) fn evaluate(&self, k: usize) -> ModelResult<Performance> {
        let (Some(s), Some(r)) = (&self.terms, &self.radii.terms[k]) else {
            return self.problem.evaluate_stem(&self.stem, self.radii.radii[k]);
        };
        let air = &self.problem.requirements.template.air;
        // `orifice_oscillator_natural_frequency`: (3π·R_o·R_o·kT)/(4·l·V), then √.
        let natural = (r.natural_numerator / s.natural_denominator).sqrt();
        let roots = theory::auxiliary_roots(natural, r.decay)?;
        let dp = s.resolved.pressure_jump;
        // `quasi_steady_poiseuille_velocity`: ((Π·R_o)·R_o)/((8·ρ_a)·ν).
        let viscous =
            s.gradient * r.ro * r.ro / (8.0 * air.ambient_density * air.kinematic_viscosity);
        // `inviscid_peak_velocity`: ΔP/((ρ_a·ω)·l), ω = √((π·R_o·R_o·kT)/(l·V)).
        let omega = (r.helmholtz_numerator / s.helmholtz_denominator).sqrt();
        let inviscid = dp / (air.ambient_density * omega * self.stem.design.orifice_length);
        let orifice = Orifice {
            natural,
            decay: r.decay,
            roots,
            viscous,
            inviscid,
            knudsen: r.knudsen,
        };
        Ok(self
            .problem
            .complete(&self.stem, r.ro, &s.resolved, &orifice))
    }
}

/// [`DesignProblem::is_feasible`]'s constraints split for a grid walked by stems.
///
/// A constraint whose GP form is exact (the physical ratio is that monomial or
/// posynomial identically, not a corrected or condensed one) reads only the values of
/// the variables its terms have exponents on. With none on R_o, U or s it is a stem's:
/// it reads only what a stem fixes (the four other sizes, the plate, ΔP, the radii of
/// Eqs. 20 and 27), the same bits at every radius of the stem. With none but on R_o it
/// is a radius's: the same bits in every stem. Every other one is checked per point.
/// The `all` of pure predicates does not depend on their order, so the split decides
/// every point as `is_feasible` does.
#[derive(Debug, Clone)]
pub(crate) struct FeasibilityChecks {
    stem: Vec<usize>,
    radius: Vec<usize>,
    point: Vec<usize>,
    tolerance: f64,
}

impl FeasibilityChecks {
    /// The split of `problem`'s requirements and bounds, with slack `tolerance`.
    pub(crate) fn new(problem: &DesignProblem, tolerance: f64) -> FeasibilityChecks {
        // Whether every term of an exact constraint has no exponent on the variables
        // `on` selects (the GP vector's index).
        let free_of = |i: usize, on: &dyn Fn(usize) -> bool| {
            let c = &problem.constraints[i];
            c.gp_exact
                && c.gp
                    .terms
                    .iter()
                    .all(|t| (t.exponents.iter().enumerate()).all(|(j, &a)| !on(j) || a == 0.0))
        };
        let mut checks = FeasibilityChecks {
            stem: vec![],
            radius: vec![],
            point: vec![],
            tolerance,
        };
        for (i, c) in problem.constraints.iter().enumerate() {
            if c.kind == ConstraintKind::Model {
                continue;
            }
            let list = if free_of(i, &|j| [RO, U, S].contains(&j)) {
                &mut checks.stem
            } else if free_of(i, &|j| j != RO) {
                &mut checks.radius
            } else {
                &mut checks.point
            };
            list.push(i);
        }
        checks
    }

    /// Whether `perf` meets the constraints of its stem.
    pub(crate) fn stem_met(&self, problem: &DesignProblem, perf: &Performance) -> bool {
        self.met(&self.stem, problem, perf)
    }

    /// Whether `perf` meets the constraints of its radius.
    pub(crate) fn radius_met(&self, problem: &DesignProblem, perf: &Performance) -> bool {
        self.met(&self.radius, problem, perf)
    }

    /// Whether `perf` meets the constraints that depend on its radius and its stem.
    pub(crate) fn point_met(&self, problem: &DesignProblem, perf: &Performance) -> bool {
        self.met(&self.point, problem, perf)
    }

    fn met(&self, list: &[usize], problem: &DesignProblem, perf: &Performance) -> bool {
        let constraints = list.iter().map(|&i| &problem.constraints[i]);
        problem.meets(constraints, perf, self.tolerance)
    }

    /// Per radius of `stem`'s axis, whether it meets the radius constraints, as decided
    /// at that stem (for every stem); `None` where the stem does not evaluate there.
    pub(crate) fn radii_met(&self, stem: &GridStem) -> Vec<Option<bool>> {
        (0..stem.radii.len())
            .map(|k| Some(self.radius_met(stem.problem, &stem.evaluate(k).ok()?)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::problem::{DESIGN_VARIABLES, flight_problem};

    #[test]
    fn stem_and_radius_constraints_have_the_same_ratio_across_radii_and_stems() {
        let problem = flight_problem();
        let checks = FeasibilityChecks::new(&problem, 0.0);
        let lists = [&checks.stem, &checks.radius, &checks.point];
        assert!(lists.iter().all(|l| !l.is_empty()), "{checks:?}");
        let b = &problem.requirements.bounds;
        let axis = |i: usize, n: usize| -> Vec<f64> {
            let (lo, hi) = (b.lower[i].expect("lower"), b.upper[i].expect("upper"));
            let (lo, hi) = (lo.ln() - 1.0, hi.ln() + 1.0);
            (0..n)
                .map(|k| (lo + (hi - lo) * k as f64 / (n - 1) as f64).exp())
                .collect()
        };
        let radii = GridRadii::new(&problem, &axis(RO, 9));
        let others: Vec<Vec<f64>> = (1..DESIGN_VARIABLES).map(|i| axis(i, 4)).collect();
        // The radius constraints' ratios (bits) at each radius, from the first stem there.
        let mut at_radius: Vec<Option<Vec<u64>>> = vec![None; radii.len()];
        let mut compared = 0;
        for stem_index in 0..4usize.pow(4) {
            let mut x = [0.0; DESIGN_VARIABLES];
            for (i, values) in others.iter().enumerate() {
                x[i + 1] = values[stem_index / 4usize.pow(i as u32) % 4];
            }
            let stem = problem.grid_stem(&DesignVector::from_slice(&x), &radii);
            let mut at_stem = None;
            for k in 0..radii.len() {
                let Ok(perf) = stem.evaluate(k) else {
                    continue;
                };
                let x = problem.consistent_point(&perf);
                let bits = |list: &[usize]| -> Vec<u64> {
                    let ratio = |i: usize| (problem.constraints[i].physical)(&perf, &x);
                    list.iter().map(|&i| ratio(i).to_bits()).collect()
                };
                let stem_bits = bits(&checks.stem);
                assert_eq!(at_stem.get_or_insert_with(|| stem_bits.clone()), &stem_bits);
                let radius_bits = bits(&checks.radius);
                assert_eq!(
                    at_radius[k].get_or_insert_with(|| radius_bits.clone()),
                    &radius_bits
                );
                compared += 1;
            }
        }
        assert!(compared > 500, "{compared}");
    }
}
