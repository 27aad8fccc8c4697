//! A small geometric-programming layer: monomials, posynomials, and their conversion to
//! Clarabel's conic form.
//!
//! A geometric program (GP) minimises a posynomial subject to posynomial constraints
//! p(x) ≤ 1 and monomial equalities m(x) = 1 over positive x. In log variables y = ln x a
//! monomial c·Πx^a becomes the affine function a·y + ln c and a posynomial the
//! log-sum-exp of such functions, so the problem is convex. The conversion used here:
//!
//! * a one-term constraint (a monomial) is the linear inequality a·y ≤ −ln c: a row of
//!   the nonnegative cone;
//! * a K-term constraint Σ_k exp(a_k·y + ln c_k) ≤ 1 gets K auxiliary variables u_k with
//!   exp(a_k·y + ln c_k) ≤ u_k — the exponential cone (x, 1, u) with 1·e^{x/1} ≤ u — and
//!   the linear inequality Σ u_k ≤ 1 (the standard per-term epigraph of log-sum-exp);
//! * a multi-term objective gets an epigraph variable t: minimise t subject to
//!   Σ exp(a_k·y + ln c_k − t) ≤ 1; a monomial objective is linear in y;
//! * a monomial equality is a row of the zero cone.
//!
//! **Duals as sensitivities.** Every constraint owns exactly one linear row (its monomial
//! row, or its Σu ≤ 1 row), whose right-hand side is the log of the constraint's bound:
//! relaxing p ≤ 1 to p ≤ e^δ moves that right-hand side by δ. The optimal value is
//! ln(objective), so the row's dual z is −∂ ln(objective)/∂ ln(bound): relaxing the
//! constraint by 1 % lowers the objective by z %. A posynomial constraint's dual is the
//! same number, because Σu ≤ 1 + δ is p ≤ 1 + δ.
//!
//! **Infeasibility.** When Clarabel reports primal infeasibility its dual vector is a
//! Farkas certificate: a nonnegative combination of constraints that cannot hold
//! together. An interior-point certificate spreads weight over every constraint that
//! can take part in some certificate (a feasible pair of bounds can ride along), so its
//! support is narrowed by a deletion filter to an irreducible conflicting set, which
//! [`GpError::Infeasible`] names with the certificate's weights.

mod conic;

use conic::Raw;
use thiserror::Error;

/// c·Π x_i^{a_i} over a fixed list of variables.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Monomial {
    /// Coefficient c > 0.
    pub coefficient: f64,
    /// Exponents a_i, one per variable of the program.
    pub exponents: Vec<f64>,
}

impl Monomial {
    /// c·Π x_i^{a_i}.
    pub fn new(coefficient: f64, exponents: Vec<f64>) -> Monomial {
        Monomial {
            coefficient,
            exponents,
        }
    }

    /// The constant c over `n` variables.
    pub fn constant(n: usize, c: f64) -> Monomial {
        Monomial::new(c, vec![0.0; n])
    }

    /// The variable x_i over `n` variables.
    pub fn variable(n: usize, i: usize) -> Monomial {
        let mut m = Monomial::constant(n, 1.0);
        m.exponents[i] = 1.0;
        m
    }

    /// c·Π x^a from (index, exponent) pairs.
    pub fn with_powers(n: usize, c: f64, powers: &[(usize, f64)]) -> Monomial {
        let mut m = Monomial::constant(n, c);
        for &(i, a) in powers {
            m.exponents[i] += a;
        }
        m
    }

    /// Number of variables.
    pub fn len(&self) -> usize {
        self.exponents.len()
    }

    /// True for a monomial over no variables.
    pub fn is_empty(&self) -> bool {
        self.exponents.is_empty()
    }

    /// The product of two monomials.
    pub fn times(&self, other: &Monomial) -> Monomial {
        Monomial::new(
            self.coefficient * other.coefficient,
            self.exponents
                .iter()
                .zip(&other.exponents)
                .map(|(a, b)| a + b)
                .collect(),
        )
    }

    /// self / other.
    pub fn over(&self, other: &Monomial) -> Monomial {
        self.times(&other.power(-1.0))
    }

    /// self^p.
    pub fn power(&self, p: f64) -> Monomial {
        Monomial::new(
            self.coefficient.powf(p),
            self.exponents.iter().map(|a| a * p).collect(),
        )
    }

    /// k·self.
    pub fn scaled(&self, k: f64) -> Monomial {
        Monomial::new(self.coefficient * k, self.exponents.clone())
    }

    /// Value at positive x.
    pub fn eval(&self, x: &[f64]) -> f64 {
        self.log_eval_x(x).exp()
    }

    /// ln(value) at positive x: ln c + Σ a_i ln x_i.
    fn log_eval_x(&self, x: &[f64]) -> f64 {
        self.coefficient.ln()
            + self
                .exponents
                .iter()
                .zip(x)
                .map(|(a, xi)| if *a == 0.0 { 0.0 } else { a * xi.ln() })
                .sum::<f64>()
    }
}

/// A sum of monomials.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Posynomial {
    /// The terms.
    pub terms: Vec<Monomial>,
}

impl From<Monomial> for Posynomial {
    fn from(m: Monomial) -> Posynomial {
        Posynomial { terms: vec![m] }
    }
}

impl Posynomial {
    /// Σ of the given terms.
    pub fn sum(terms: Vec<Monomial>) -> Posynomial {
        Posynomial { terms }
    }

    /// Value at positive x.
    pub fn eval(&self, x: &[f64]) -> f64 {
        self.terms.iter().map(|m| m.eval(x)).sum()
    }

    /// Each term divided by `m`.
    pub fn over(&self, m: &Monomial) -> Posynomial {
        Posynomial::sum(self.terms.iter().map(|t| t.over(m)).collect())
    }

    /// Each term multiplied by `m`.
    pub fn times(&self, m: &Monomial) -> Posynomial {
        Posynomial::sum(self.terms.iter().map(|t| t.times(m)).collect())
    }

    /// ∂ ln p / ∂ ln x_i at x: the term-weighted mean of the exponents (for a monomial,
    /// its exponents).
    pub fn log_gradient(&self, x: &[f64]) -> Vec<f64> {
        let values: Vec<f64> = self.terms.iter().map(|m| m.eval(x)).collect();
        let total: f64 = values.iter().sum();
        let n = self.terms.first().map_or(0, Monomial::len);
        (0..n)
            .map(|i| {
                self.terms
                    .iter()
                    .zip(&values)
                    .map(|(m, v)| m.exponents[i] * v / total)
                    .sum()
            })
            .collect()
    }

    /// The best monomial under-estimate of p at x ("condensation"): by the weighted
    /// AM–GM inequality Σ u_k ≥ Π (u_k/θ_k)^{θ_k} with θ_k = u_k(x)/p(x), equal to p at x
    /// with the same log-gradient. Replacing a posynomial in a denominator by it gives a
    /// conservative GP step of a signomial program.
    pub fn condense(&self, x: &[f64]) -> Monomial {
        let values: Vec<f64> = self.terms.iter().map(|m| m.eval(x)).collect();
        let total: f64 = values.iter().sum();
        let n = self.terms.first().map_or(0, Monomial::len);
        let mut out = Monomial::constant(n, 1.0);
        for (m, v) in self.terms.iter().zip(&values) {
            let theta = v / total;
            if theta > 0.0 {
                out = out.times(&m.scaled(1.0 / theta).power(theta));
            }
        }
        out
    }
}

/// One constraint p(x) ≤ 1 (or m(x) = 1) of a program.
#[derive(Debug, Clone, PartialEq)]
pub struct GpConstraint {
    /// Stable identifier.
    pub name: String,
    /// Human description, e.g. "orifice diameter <= 60 um".
    pub label: String,
    /// Left-hand side.
    pub lhs: Posynomial,
    /// A monomial equality m(x) = 1 instead of an inequality.
    pub equality: bool,
}

/// A geometric program in standard form.
#[derive(Debug, Clone, PartialEq)]
pub struct GeometricProgram {
    /// Variable names.
    pub variables: Vec<String>,
    /// Posynomial to minimise.
    pub objective: Posynomial,
    /// Constraints.
    pub constraints: Vec<GpConstraint>,
}

/// A constraint named in an infeasibility certificate.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Conflict {
    /// Constraint name.
    pub name: String,
    /// Its description.
    pub label: String,
    /// Its weight in the solver's Farkas certificate, relative to the largest (0–1].
    pub weight: f64,
}

/// Why a program has no optimum.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GpError {
    /// No x satisfies the constraints; the named ones conflict.
    #[error("the requirements cannot all be met; these constraints conflict: {}", conflict_list(.conflicts))]
    Infeasible {
        /// Constraints with weight in the certificate, heaviest first.
        conflicts: Vec<Conflict>,
    },
    /// The objective can be improved without limit along a direction.
    #[error("the design is unbounded: {} can move without limit (add bounds)", .variables.join(", "))]
    Unbounded {
        /// Variables that move along the certificate's direction.
        variables: Vec<String>,
    },
    /// The program is malformed (wrong sizes, non-positive or non-finite coefficients).
    #[error("malformed geometric program: {0}")]
    Malformed(String),
    /// The solver stopped without an answer.
    #[error("Clarabel stopped with status {status} after {iterations} iterations")]
    Solver {
        /// Clarabel's status.
        status: String,
        /// Interior-point iterations.
        iterations: u32,
    },
}

fn conflict_list(conflicts: &[Conflict]) -> String {
    conflicts
        .iter()
        .map(|c| format!("`{}` ({}, weight {:.2})", c.name, c.label, c.weight))
        .collect::<Vec<_>>()
        .join("; ")
}

/// Relative weight below which a constraint is left out of an infeasibility report:
/// interior-point certificates carry round-off on every row.
const CERTIFICATE_THRESHOLD: f64 = 1e-4;

/// The optimum of a program.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct GpSolution {
    /// Optimal x (positive), in variable order.
    pub x: Vec<f64>,
    /// Optimal objective value.
    pub objective: f64,
    /// Dual of each constraint, in constraint order: −∂ ln(objective)/∂ ln(bound)
    /// (≥ 0 for inequalities; any sign for equalities).
    pub duals: Vec<f64>,
    /// Clarabel's status (`Solved` or `AlmostSolved`).
    pub status: String,
    /// Interior-point iterations.
    pub iterations: u32,
}

impl GeometricProgram {
    /// A program over named variables with objective 1 (feasibility).
    pub fn new(variables: Vec<String>) -> GeometricProgram {
        let n = variables.len();
        GeometricProgram {
            variables,
            objective: Monomial::constant(n, 1.0).into(),
            constraints: vec![],
        }
    }

    /// Number of variables.
    pub fn n(&self) -> usize {
        self.variables.len()
    }

    /// Sets the objective to minimise.
    pub fn minimise(&mut self, objective: Posynomial) {
        self.objective = objective;
    }

    /// Adds lhs ≤ 1.
    pub fn at_most_one(&mut self, name: &str, label: &str, lhs: Posynomial) {
        self.constraints.push(GpConstraint {
            name: name.into(),
            label: label.into(),
            lhs,
            equality: false,
        });
    }

    /// Adds lhs ≤ rhs (rhs a monomial).
    pub fn at_most(&mut self, name: &str, label: &str, lhs: Posynomial, rhs: &Monomial) {
        self.at_most_one(name, label, lhs.over(rhs));
    }

    /// Adds m(x) = 1.
    pub fn equal_one(&mut self, name: &str, label: &str, m: Monomial) {
        self.constraints.push(GpConstraint {
            name: name.into(),
            label: label.into(),
            lhs: m.into(),
            equality: true,
        });
    }

    fn validate(&self) -> Result<(), GpError> {
        let n = self.n();
        let check = |what: &str, p: &Posynomial| -> Result<(), GpError> {
            if p.terms.is_empty() {
                return Err(GpError::Malformed(format!("{what} has no terms")));
            }
            for m in &p.terms {
                if m.len() != n {
                    return Err(GpError::Malformed(format!(
                        "{what}: a term has {} exponents for {n} variables",
                        m.len()
                    )));
                }
                if !(m.coefficient.is_finite() && m.coefficient > 0.0) {
                    return Err(GpError::Malformed(format!(
                        "{what}: coefficient {} is not a finite positive number",
                        m.coefficient
                    )));
                }
                if m.exponents.iter().any(|a| !a.is_finite()) {
                    return Err(GpError::Malformed(format!("{what}: a non-finite exponent")));
                }
            }
            Ok(())
        };
        check("objective", &self.objective)?;
        for c in &self.constraints {
            check(&format!("constraint `{}`", c.name), &c.lhs)?;
            if c.equality && c.lhs.terms.len() != 1 {
                return Err(GpError::Malformed(format!(
                    "equality `{}` must be a monomial",
                    c.name
                )));
            }
        }
        Ok(())
    }

    /// Solves the program with Clarabel.
    ///
    /// Infeasible programs are reported with an irreducible set of conflicting
    /// constraints: the certificate's support (every constraint that takes part in some
    /// Farkas certificate, as an interior-point certificate is) narrowed by a deletion
    /// filter — a constraint is dropped when the others are still infeasible without it,
    /// weakest first — so that each constraint named is needed for the conflict.
    pub fn solve(&self) -> Result<GpSolution, GpError> {
        match self.solve_raw()? {
            Raw::Solved(s) => Ok(s),
            Raw::Infeasible(weights) => Err(GpError::Infeasible {
                conflicts: self.irreducible_conflict(&weights)?,
            }),
        }
    }

    /// The same program with only the constraints `keep` (indices) and no objective.
    fn feasibility_subset(&self, keep: &[usize]) -> GeometricProgram {
        let mut gp = GeometricProgram::new(self.variables.clone());
        gp.constraints = keep.iter().map(|&i| self.constraints[i].clone()).collect();
        gp
    }

    fn irreducible_conflict(&self, weights: &[f64]) -> Result<Vec<Conflict>, GpError> {
        let max = weights.iter().copied().fold(0.0_f64, f64::max);
        let mut keep: Vec<usize> = (0..self.constraints.len())
            .filter(|&i| max > 0.0 && weights[i] > CERTIFICATE_THRESHOLD * max)
            .collect();
        keep.sort_by(|&a, &b| weights[a].total_cmp(&weights[b]));
        let mut i = 0;
        while i < keep.len() && keep.len() > 1 {
            let mut trial = keep.clone();
            trial.remove(i);
            match self.feasibility_subset(&trial).solve_raw() {
                Ok(Raw::Infeasible(_)) => keep = trial,
                _ => i += 1,
            }
        }
        let mut conflicts: Vec<Conflict> = keep
            .iter()
            .map(|&i| Conflict {
                name: self.constraints[i].name.clone(),
                label: self.constraints[i].label.clone(),
                weight: if max > 0.0 { weights[i] / max } else { 0.0 },
            })
            .collect();
        conflicts.sort_by(|a, b| b.weight.total_cmp(&a.weight));
        Ok(conflicts)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vars(names: &[&str]) -> Vec<String> {
        names.iter().map(|s| s.to_string()).collect()
    }

    /// The textbook box: maximise hwd subject to 2(hw + hd) ≤ A_wall, wd ≤ A_floor and
    /// h/w ≤ 2. The duals must be the finite-difference sensitivities of ln V.
    #[test]
    fn box_design_is_solved_and_duals_are_sensitivities() {
        let n = 3; // h, w, d
        let mut gp = GeometricProgram::new(vars(&["h", "w", "d"]));
        gp.minimise(Monomial::with_powers(n, 1.0, &[(0, -1.0), (1, -1.0), (2, -1.0)]).into());
        let wall = |a: f64| {
            Posynomial::sum(vec![
                Monomial::with_powers(n, 2.0 / a, &[(0, 1.0), (1, 1.0)]),
                Monomial::with_powers(n, 2.0 / a, &[(0, 1.0), (2, 1.0)]),
            ])
        };
        let solve = |a_wall: f64, a_floor: f64| {
            let mut g = gp.clone();
            g.at_most_one("wall", "wall area", wall(a_wall));
            g.at_most_one(
                "floor",
                "floor area",
                Monomial::with_powers(n, 1.0 / a_floor, &[(1, 1.0), (2, 1.0)]).into(),
            );
            g.at_most_one(
                "ratio",
                "h/w <= 2",
                Monomial::with_powers(n, 0.5, &[(0, 1.0), (1, -1.0)]).into(),
            );
            g.solve().expect("solvable")
        };
        let s = solve(200.0, 50.0);
        let v = s.x[0] * s.x[1] * s.x[2];
        assert!((1.0 / s.objective - v).abs() < 1e-6 * v);
        // Finite-difference check of the wall dual: d ln V / d ln A_wall.
        let d: f64 = 1e-4;
        let s2 = solve(200.0 * d.exp(), 50.0);
        let fd = (s.objective.ln() - s2.objective.ln()) / d;
        assert!(
            (fd - s.duals[0]).abs() < 1e-3,
            "fd {fd} vs dual {}",
            s.duals[0]
        );
        let s3 = solve(200.0, 50.0 * d.exp());
        let fd = (s.objective.ln() - s3.objective.ln()) / d;
        assert!(
            (fd - s.duals[1]).abs() < 1e-3,
            "fd {fd} vs dual {}",
            s.duals[1]
        );
    }

    #[test]
    fn conflicting_bounds_are_named() {
        let mut gp = GeometricProgram::new(vars(&["x", "y"]));
        gp.minimise(Monomial::with_powers(2, 1.0, &[(0, -1.0)]).into());
        gp.at_most_one("x_max", "x <= 1", Monomial::variable(2, 0).into());
        // x ≥ 2 written as 2/x ≤ 1.
        gp.at_most_one(
            "x_min",
            "x >= 2",
            Monomial::with_powers(2, 2.0, &[(0, -1.0)]).into(),
        );
        gp.at_most_one(
            "y_max",
            "y <= 3",
            Monomial::variable(2, 1).scaled(1.0 / 3.0).into(),
        );
        gp.at_most_one(
            "y_min",
            "y >= 1",
            Monomial::with_powers(2, 1.0, &[(1, -1.0)]).into(),
        );
        match gp.solve() {
            Err(GpError::Infeasible { conflicts }) => {
                let names: Vec<&str> = conflicts.iter().map(|c| c.name.as_str()).collect();
                assert!(
                    names.contains(&"x_max") && names.contains(&"x_min"),
                    "{names:?}"
                );
                assert!(
                    !names.contains(&"y_max") && !names.contains(&"y_min"),
                    "{conflicts:?}"
                );
            }
            other => panic!("expected infeasible, got {other:?}"),
        }
    }

    #[test]
    fn condensation_touches_and_underestimates() {
        let p = Posynomial::sum(vec![
            Monomial::constant(2, 1.0),
            Monomial::with_powers(2, 3.0, &[(0, 2.0), (1, -1.0)]),
        ]);
        let x0 = [0.7, 1.3];
        let m = p.condense(&x0);
        assert!((m.eval(&x0) - p.eval(&x0)).abs() < 1e-12);
        for x in [[0.1, 1.0], [2.0, 0.5], [1.0, 7.0]] {
            assert!(m.eval(&x) <= p.eval(&x) * (1.0 + 1e-12));
        }
        let g = p.log_gradient(&x0);
        assert!((g[0] - m.exponents[0]).abs() < 1e-12 && (g[1] - m.exponents[1]).abs() < 1e-12);
    }
}
