//! The pressure-jump actuator design problem as a geometric program.
//!
//! # Variables
//! Orifice radius R_o, orifice length l, cavity height H, diaphragm radius R_d and
//! diaphragm thickness t_d are free (positive). The PZT is tied to the diaphragm by the
//! template device's proportions (R_p/R_d and t_p/t_d: the paper's 43/50 and 1.22 for the
//! pressure-jump device), and is driven by a voltage step at a fixed field E = V/t_p, so
//! the drive voltage scales with t_p. The cavity is the cylinder V = πR_d²H of the
//! paper's devices. Two auxiliary variables: U, the velocity being maximised (U is held
//! below both estimates, so the GP maximises min(Eq. 26, Eq. 24)), and, with the exact
//! slow-root puff time, s, an upper bound on that time.
//!
//! # Model (every piece a monomial or posynomial)
//! * Diaphragm: w̄ = C_w·E·R_d²/t_d under the drive, w̄/p = C_p·R_d⁴/t_d³ under a
//!   pressure, f₁ = C_f·t_d/R_d² ([`PlateLaws`]).
//! * Pressure jump: Eq. 29, ΔP = P_a·w̄/H. With `back_pressure` the cavity's own
//!   pressure pushes back on the plate: w̄ = w̄_free − (w̄/p)·ΔP, so
//!   ΔP = P_a·w̄_free/(H + P_a·C_p·R_d⁴/t_d³) — still a monomial over a posynomial.
//!   It is the quasi-static compression before any outflow: an upper bound on ΔP.
//! * Velocity: Eq. 26 (viscous), Ū = R_o²ΔP/(8ρ_aνl), capped (with `inviscid_cap`) by
//!   Eq. 24, Ū = ΔP/(ρ_aωl) with ω of Eq. 13.
//! * Damping ratio of Eq. 17/19: ζ = (3ν/R_o²)/ω_n = 2√3·ν/√(kT)·R_o⁻³·l^½·R_d·H^½
//!   (ζ = 1 is Eq. 20, the Helmholtz condition).
//! * Puff time constant: the slow root of Eq. 17, τ = 1/(λ − √(λ² − ω_n²)), is not a
//!   posynomial. Two ways to use it (`PuffTimeModel`):
//!   - `QuasiSteady`: its ζ ≫ 1 limit τ_qs = 2λ/ω_n² = 8νlV/(πR_o⁴kT), the Poiseuille
//!     emptying time, a monomial. τ/τ_qs = 1/(2ζ²(1 − √(1 − 1/ζ²))) lies in [½, 1], so
//!     τ_qs is a conservative bound, exact as ζ → ∞ and twice the true value at ζ = 1.
//!     Below ζ = 1/√2 it would undercut the oscillation's envelope 1/λ, so the
//!     constraint is imposed on both τ_qs and 1/λ.
//!   - `SlowRoot`: exact. τ ≤ s ⇔ s·ω_n² ≥ λ and 2sλ ≤ 1 + s²ω_n² (square the
//!     definition); the second is a signomial and is solved by a sequence of GPs that
//!     replace 1 + s²ω_n² by its monomial under-estimate at the last point
//!     (condensation, [`Posynomial::condense`](crate::design::gp::Posynomial::condense)). Each step is conservative, so every
//!     iterate is feasible and the velocity rises monotonically to a KKT point. With
//!     1/λ ≤ s it also covers ζ < 1 (oscillating: the envelope decays as e^{−λt}).
//! * Diaphragm response time: τ_d = k_d/ω₁ with ω₁ = 2πf₁ of the critically damped
//!   mode 1 (the device's damping is `damping_factor` × critical), k_d from the file.
//!
//! # Requirements (each optional)
//! ζ ≥ ζ_min; orifice diameter ≤ d_max; diaphragm diameter ≤ the array pitch;
//! Kn = λ_mfp/(2R_o) ≤ Kn_max; (R_o/R_d)² ≤ ε; l ≥ k·R_o; τ + τ_d ≤ T_max;
//! f₁ ≥ f_min; centre deflection (free) ≤ α·t_d; w̄ (free) ≤ β·H (Eq. 29 is first
//! order in w̄/H); drive voltage ≤ V_max; lower/upper bounds on every size; fixed sizes.
//! The two deflection limits use the unloaded (free) deflection, which is larger than
//! the loaded one: conservative, and monomial.
//!
//! Every constraint also has its physical form ([`DesignConstraint::physical`]),
//! evaluated from `theory.rs` and `demands.rs` on a [`Performance`]: the brute force
//! and the tests use it to check the GP's exponents and coefficients.

mod constraints;
mod corrections;
mod evaluate;
mod grid;
mod plate_cache;
mod types;

pub use corrections::{Corrections, LocalMonomial, TrustRegion};
pub(crate) use grid::{FeasibilityChecks, GridRadii, GridStem};
pub use types::*;

use crate::design::DesignError;
use crate::design::gp::{GeometricProgram, GpError, GpSolution, Monomial};
use crate::design::plate_law::{PlateLaws, resized};
use crate::error::{ModelError, Result as ModelResult};
use crate::model::device::Device;

/// The design problem: requirements, plate laws and the constraint list.
#[derive(Debug)]
pub struct DesignProblem {
    /// The requirements.
    pub requirements: Requirements,
    /// The diaphragm's monomial laws.
    pub laws: PlateLaws,
    pub(super) constraints: Vec<DesignConstraint>,
    /// A constraint relaxed to g ≤ e^δ (name, δ): finite-difference checks of duals.
    pub(super) relaxation: Option<(String, f64)>,
    /// The simulation's corrections (the sequential GP), if any.
    pub(super) corrections: Option<Corrections>,
    /// Mode-1 critical damping of the plates [`device`](Self::device) met.
    pub(crate) plates: plate_cache::CriticalDampingCache,
}

impl DesignProblem {
    /// Builds the problem: plate laws from the solver and the constraint list.
    pub fn new(requirements: Requirements) -> Result<DesignProblem, DesignError> {
        requirements.template.validate()?;
        check_slip_knudsen(&requirements)?;
        let laws = PlateLaws::from_solver(&requirements.template, requirements.diaphragm_nodes)?;
        Ok(DesignProblem::with_laws(requirements, laws))
    }

    /// The problem with plate laws already computed (for sweeps over requirements that
    /// keep the template and the node count).
    pub fn with_laws(requirements: Requirements, laws: PlateLaws) -> DesignProblem {
        let mut p = DesignProblem {
            requirements,
            laws,
            constraints: vec![],
            relaxation: None,
            corrections: None,
            plates: Default::default(),
        };
        p.constraints = p.build_constraints();
        p
    }

    /// The same problem with constraint `name` relaxed from g ≤ 1 to g ≤ e^δ; the change
    /// of ln(velocity) over δ is what the constraint's dual predicts.
    pub fn with_relaxation(mut self, name: &str, delta: f64) -> DesignProblem {
        self.relaxation = Some((name.to_string(), delta));
        self
    }

    /// The constraints (the slow-root model's condensed one at its initial point).
    pub fn constraints(&self) -> &[DesignConstraint] {
        &self.constraints
    }

    /// Number of GP variables.
    pub fn n(&self) -> usize {
        match self.requirements.puff_time {
            PuffTimeModel::QuasiSteady => U + 1,
            PuffTimeModel::SlowRoot => S + 1,
        }
    }

    pub(super) fn mono(&self, c: f64, powers: &[(usize, f64)]) -> Monomial {
        Monomial::with_powers(self.n(), c, powers)
    }

    /// The full GP variable vector of a design at its own performance (U = the
    /// estimate, s = the puff time): the point where every model constraint holds.
    pub fn consistent_point(&self, perf: &Performance) -> Vec<f64> {
        let mut x = perf.design.to_array().to_vec();
        x.push(perf.velocity);
        if self.requirements.puff_time == PuffTimeModel::SlowRoot {
            x.push(perf.puff_time);
        }
        x
    }

    /// Whether a design meets every requirement and bound (physical forms), with a
    /// relative slack `tolerance`.
    pub fn is_feasible(&self, perf: &Performance, tolerance: f64) -> bool {
        let checked = self
            .constraints
            .iter()
            .filter(|c| c.kind != ConstraintKind::Model);
        self.meets(checked, perf, tolerance)
    }

    /// Whether `perf` meets each of `constraints` (physical forms) with slack `tolerance`.
    pub(super) fn meets<'a>(
        &self,
        mut constraints: impl Iterator<Item = &'a DesignConstraint>,
        perf: &Performance,
        tolerance: f64,
    ) -> bool {
        // The consistent point on the stack: this runs millions of times in the grid.
        let mut x = [0.0; S + 1];
        x[..DESIGN_VARIABLES].copy_from_slice(&perf.design.to_array());
        x[U] = perf.velocity;
        x[S] = perf.puff_time;
        let x = &x[..self.n()];
        constraints.all(|c| {
            let v = (c.physical)(perf, x);
            if c.equality {
                (v - 1.0).abs() <= tolerance
            } else {
                v <= 1.0 + tolerance
            }
        })
    }

    fn program(&self, condense_at: Option<&[f64]>, skip: &[&str]) -> GeometricProgram {
        let mut names: Vec<String> = VARIABLE_NAMES.iter().map(|s| s.to_string()).collect();
        names.push("velocity".into());
        if self.requirements.puff_time == PuffTimeModel::SlowRoot {
            names.push("puff_time_bound".into());
        }
        let mut gp = GeometricProgram::new(names);
        gp.minimise(self.mono(1.0, &[(U, -1.0)]).into());
        for c in &self.constraints {
            if skip.contains(&c.name.as_str()) {
                continue;
            }
            let mut lhs = match (c.name.as_str(), condense_at) {
                ("puff_time_slow_root", Some(x)) => self.condensed_slow_root(x),
                _ => c.gp.clone(),
            };
            if let Some((name, delta)) = &self.relaxation
                && *name == c.name
            {
                lhs = lhs.times(&self.mono((-delta).exp(), &[]));
            }
            if c.equality {
                gp.equal_one(&c.name, &c.label, lhs.terms[0].clone());
            } else {
                gp.at_most_one(&c.name, &c.label, lhs);
            }
        }
        gp
    }

    /// Solves the design problem.
    pub fn solve(&self) -> Result<DesignSolution, DesignError> {
        match self.requirements.puff_time {
            PuffTimeModel::QuasiSteady => {
                let sol = self.program(None, &[]).solve()?;
                self.report(sol, 1)
            }
            PuffTimeModel::SlowRoot => self.solve_slow_root(),
        }
    }

    /// Sequential condensation for the exact slow root (module docs).
    fn solve_slow_root(&self) -> Result<DesignSolution, DesignError> {
        // Start from the quasi-steady design (feasible for the exact problem, since
        // τ_qs ≥ τ); if that is infeasible, from the design without the time limit.
        let mut start = self.requirements.clone();
        start.puff_time = PuffTimeModel::QuasiSteady;
        let mut qs = DesignProblem::with_laws(start, self.laws);
        if let Some(c) = &self.corrections {
            qs = qs.with_corrections(c.clone());
        }
        let initial = match qs.program(None, &[]).solve() {
            Ok(s) => s,
            Err(GpError::Infeasible { .. }) => qs
                .program(None, &["response_time", "response_time_envelope"])
                .solve()?,
            Err(e) => return Err(e.into()),
        };
        let perf = self.evaluate(&DesignVector::from_slice(&initial.x))?;
        let mut point = self.consistent_point(&perf);
        let mut last: Option<GpSolution> = None;
        let mut solves = 1;
        for _ in 0..self.requirements.max_refinements.max(1) {
            let sol = self.program(Some(&point), &[]).solve()?;
            solves += 1;
            let done = last.as_ref().is_some_and(|prev| {
                ((sol.x[U] / prev.x[U]).ln()).abs() < self.requirements.refinement_tolerance
            });
            point = sol.x.clone();
            last = Some(sol);
            if done {
                break;
            }
        }
        let sol = last.ok_or_else(|| DesignError::Refinement("no GP was solved".into()))?;
        self.report(sol, solves)
    }

    fn report(&self, sol: GpSolution, solves: usize) -> Result<DesignSolution, DesignError> {
        let design = DesignVector::from_slice(&sol.x);
        let performance = self.evaluate(&design)?;
        let constraints = self
            .constraints
            .iter()
            .zip(&sol.duals)
            .map(|(c, z)| {
                let ratio = (c.physical)(&performance, &sol.x);
                let active = ratio >= 1.0 - ACTIVE_TOLERANCE;
                ConstraintReport {
                    name: c.name.clone(),
                    label: c.label.clone(),
                    kind: c.kind,
                    ratio,
                    // An inactive constraint's dual is zero up to the solver's gap.
                    sensitivity: if active { *z } else { 0.0 },
                    active,
                }
            })
            .collect::<Vec<ConstraintReport>>();
        let active_gradients: Vec<Vec<f64>> = self
            .constraints
            .iter()
            .zip(&constraints)
            .filter(|(_, r)| r.active)
            .map(|(c, _)| c.gp.log_gradient(&sol.x))
            .collect();
        let dual_rank = DualRank {
            active: active_gradients.len(),
            independent: rank(&active_gradients, sol.x.len()),
            unknowns: sol.x.len(),
        };
        Ok(DesignSolution {
            design,
            performance,
            gp_velocity: sol.x[U],
            constraints,
            gp_solves: solves,
            solver_iterations: sol.iterations,
            puff_time_model: self.requirements.puff_time,
            dual_rank,
        })
    }

    /// The device of a design: the template resized, with the cavity, the orifice and
    /// damping = `damping_factor` × the critical damping of its mode 1.
    pub fn device(&self, x: &DesignVector) -> ModelResult<Device> {
        let r = &self.requirements;
        let mut d = resized(&r.template, x.diaphragm_radius, x.diaphragm_thickness);
        d.name = "optimal design".into();
        d.cavity_height = x.cavity_height;
        d.orifice.radius = x.orifice_radius;
        d.orifice.length = x.orifice_length;
        d.diaphragm.damping = 0.0;
        d.validate()?;
        let critical = self.plates.critical_damping(&d, r.diaphragm_nodes)?;
        d.diaphragm.damping = r.damping_factor * critical;
        Ok(d)
    }
}

/// The rank of `rows` (each of length `n`): singular values above
/// [`DUAL_RANK_TOLERANCE`] × the largest.
fn rank(rows: &[Vec<f64>], n: usize) -> usize {
    if rows.is_empty() || n == 0 {
        return 0;
    }
    let m = nalgebra::DMatrix::from_fn(rows.len(), n, |i, j| rows[i][j]);
    let singular = m.singular_values();
    let largest = singular.iter().copied().fold(0.0, f64::max);
    singular
        .iter()
        .filter(|&&v| v > DUAL_RANK_TOLERANCE * largest)
        .count()
}

/// The problem of `experiments/design_flight.toml`, for the unit tests.
#[cfg(test)]
pub(crate) fn flight_problem() -> DesignProblem {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("experiments")
        .join("design_flight.toml");
    let exp = crate::experiment::load(&path).expect("design_flight.toml");
    let requirements =
        crate::experiment::studies::design::requirements(&exp).expect("requirements");
    DesignProblem::new(requirements).expect("problem")
}

/// A Maxwell-slip template may relax the Knudsen bound to first-order slip's validity,
/// no further (beyond, the orifice model the design optimises does not hold).
fn check_slip_knudsen(r: &Requirements) -> Result<(), DesignError> {
    use crate::model::orifice::slip::MAX_SLIP_KNUDSEN;
    match r.max_knudsen {
        Some(k) if r.template.orifice_slip.is_some() && (k.is_nan() || k > MAX_SLIP_KNUDSEN) => {
            Err(DesignError::Model(ModelError::InvalidParameter {
                name: "max_knudsen",
                value: k,
                allowed: format!(
                    "<= {MAX_SLIP_KNUDSEN} with a Maxwell-slip orifice (first-order slip's validity)"
                ),
            }))
        }
        _ => Ok(()),
    }
}

impl From<ModelError> for DesignError {
    fn from(e: ModelError) -> Self {
        DesignError::Model(e)
    }
}

#[cfg(test)]
mod tests {
    use super::rank;

    #[test]
    fn the_rank_of_active_gradients_counts_independent_directions() {
        let e = |v: [f64; 3]| v.to_vec();
        // Three directions in three unknowns; a fourth row, their sum, adds none.
        let rows = vec![e([1.0, 0.0, 0.0]), e([0.0, 2.0, 0.0]), e([0.5, 0.0, 3.0])];
        assert_eq!(rank(&rows, 3), 3);
        let mut four = rows.clone();
        four.push(e([1.5, 2.0, 3.0]));
        assert_eq!(rank(&four, 3), 3);
        // Two parallel rows (a monomial and its square) are one direction.
        assert_eq!(rank(&[e([1.0, -2.0, 0.5]), e([2.0, -4.0, 1.0])], 3), 1);
        assert_eq!(rank(&[], 3), 0);
    }
}
