//! The conversion of a geometric program to Clarabel's conic form and one solve
//! (module docs of [`super`]): rows of the zero, nonnegative and exponential cones in
//! log variables, assembled in cone order, and the solver's answer read back as an
//! optimum with duals, an infeasibility certificate, or an unbounded direction.

use super::{CERTIFICATE_THRESHOLD, GeometricProgram, GpError, GpSolution, Posynomial};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// Outcome of one conic solve.
pub(super) enum Raw {
    Solved(GpSolution),
    Infeasible(Vec<f64>),
}

/// One linear row of A x + s = b: sparse entries and the right-hand side.
#[derive(Debug, Clone)]
struct Row {
    entries: Vec<(usize, f64)>,
    rhs: f64,
}

impl Row {
    fn new(rhs: f64) -> Row {
        Row {
            entries: vec![],
            rhs,
        }
    }

    fn push(&mut self, col: usize, v: f64) {
        self.entries.push((col, v));
    }
}

/// The conic form of a program. Column layout: y (n), then t if the objective is a
/// posynomial, then one u per term of every multi-term posynomial (objective first,
/// then constraints).
struct Conic {
    n: usize,
    cols: usize,
    t_col: usize,
    rows_zero: Vec<Row>,
    rows_nonneg: Vec<Row>,
    exp_triples: Vec<[Row; 3]>,
    /// Index into rows_zero / rows_nonneg of each constraint's own row.
    own_row: Vec<(bool, usize)>,
    /// The linear objective over the columns.
    q: Vec<f64>,
}

impl Conic {
    fn new(gp: &GeometricProgram) -> Conic {
        let n = gp.n();
        let multi_objective = gp.objective.terms.len() > 1;
        let mut c = Conic {
            n,
            cols: n + usize::from(multi_objective),
            t_col: n,
            rows_zero: vec![],
            rows_nonneg: vec![],
            exp_triples: vec![],
            own_row: Vec::with_capacity(gp.constraints.len()),
            q: vec![],
        };
        if multi_objective {
            c.add_posynomial(&gp.objective, true);
        }
        for constraint in &gp.constraints {
            if constraint.lhs.terms.len() == 1 {
                let m = &constraint.lhs.terms[0];
                // a·y + ln c ≤ 0  ⇒  s = −ln c − a·y ≥ 0: A = a, b = −ln c.
                let mut r = Row::new(-m.coefficient.ln());
                for (i, a) in m.exponents.iter().enumerate() {
                    if *a != 0.0 {
                        r.push(i, *a);
                    }
                }
                if constraint.equality {
                    c.rows_zero.push(r);
                    c.own_row.push((true, c.rows_zero.len() - 1));
                } else {
                    c.rows_nonneg.push(r);
                    c.own_row.push((false, c.rows_nonneg.len() - 1));
                }
            } else {
                let k = c.add_posynomial(&constraint.lhs, false);
                c.own_row.push((false, k));
            }
        }
        c.q.resize(c.cols, 0.0);
        if multi_objective {
            c.q[c.t_col] = 1.0;
        } else {
            c.q[..n].copy_from_slice(&gp.objective.terms[0].exponents);
        }
        c
    }

    /// Σ u_k ≤ 1 with exp(a_k·y + ln c_k (− t)) ≤ u_k; returns the Σu row's index.
    fn add_posynomial(&mut self, p: &Posynomial, shift_t: bool) -> usize {
        let mut sum = Row::new(1.0);
        for m in &p.terms {
            let u = self.cols;
            self.cols += 1;
            // s1 = a·y + ln c − t  ⇒  A = −a, +1 on t; b = ln c.
            let mut r1 = Row::new(m.coefficient.ln());
            for (i, a) in m.exponents.iter().enumerate() {
                if *a != 0.0 {
                    r1.push(i, -a);
                }
            }
            if shift_t {
                r1.push(self.t_col, 1.0);
            }
            let r2 = Row::new(1.0);
            let mut r3 = Row::new(0.0);
            r3.push(u, -1.0);
            self.exp_triples.push([r1, r2, r3]);
            sum.push(u, 1.0);
        }
        self.rows_nonneg.push(sum);
        self.rows_nonneg.len() - 1
    }

    /// Assembles A, b in cone order (zero, nonnegative, exponential triples) and solves.
    fn solve(&self) -> Result<DefaultSolver<f64>, GpError> {
        let m_zero = self.rows_zero.len();
        let m_nonneg = self.rows_nonneg.len();
        let mut ii = vec![];
        let mut jj = vec![];
        let mut vv = vec![];
        let mut b = vec![];
        let all_rows = self
            .rows_zero
            .iter()
            .chain(&self.rows_nonneg)
            .chain(self.exp_triples.iter().flatten());
        for (r, row) in all_rows.enumerate() {
            for &(j, v) in &row.entries {
                ii.push(r);
                jj.push(j);
                vv.push(v);
            }
            b.push(row.rhs);
        }
        let m_total = b.len();
        let a = CscMatrix::new_from_triplets(m_total, self.cols, ii, jj, vv);
        let p = CscMatrix::zeros((self.cols, self.cols));
        let mut cones: Vec<SupportedConeT<f64>> = vec![];
        if m_zero > 0 {
            cones.push(SupportedConeT::ZeroConeT(m_zero));
        }
        if m_nonneg > 0 {
            cones.push(SupportedConeT::NonnegativeConeT(m_nonneg));
        }
        for _ in &self.exp_triples {
            cones.push(SupportedConeT::ExponentialConeT());
        }
        let settings = DefaultSettings {
            verbose: false,
            ..DefaultSettings::default()
        };
        let mut solver = DefaultSolver::new(&p, &self.q, &a, &b, &cones, settings)
            .map_err(|e| GpError::Malformed(format!("Clarabel setup: {e}")))?;
        solver.solve();
        Ok(solver)
    }
}

impl GeometricProgram {
    /// One Clarabel solve: the optimum, or the certificate weights of an infeasible
    /// program (one per constraint, on its own row).
    pub(super) fn solve_raw(&self) -> Result<Raw, GpError> {
        self.validate()?;
        let conic = Conic::new(self);
        let solver = conic.solve()?;
        let sol = &solver.solution;
        let status = sol.status;
        let iterations = sol.iterations;
        let n = conic.n;
        let m_zero = conic.rows_zero.len();
        let row_index = |(zero, k): (bool, usize)| if zero { k } else { m_zero + k };
        match status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {
                let x: Vec<f64> = sol.x[..n].iter().map(|y| y.exp()).collect();
                let objective = self.objective.eval(&x);
                let duals = conic.own_row.iter().map(|&r| sol.z[row_index(r)]).collect();
                Ok(Raw::Solved(GpSolution {
                    x,
                    objective,
                    duals,
                    status: format!("{status:?}"),
                    iterations,
                }))
            }
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                // A constraint's weight is the certificate on its own row: a posynomial's
                // exponential rows only pass the weight of its Σu row on through the u
                // columns.
                Ok(Raw::Infeasible(
                    conic
                        .own_row
                        .iter()
                        .map(|&r| sol.z[row_index(r)].abs())
                        .collect(),
                ))
            }
            SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
                Err(self.unbounded(&sol.x[..n]))
            }
            other => Err(GpError::Solver {
                status: format!("{other:?}"),
                iterations,
            }),
        }
    }

    /// The variables that move along an unbounded direction `dir` (in log variables).
    fn unbounded(&self, dir: &[f64]) -> GpError {
        let max = dir.iter().map(|v| v.abs()).fold(0.0_f64, f64::max);
        let variables = self
            .variables
            .iter()
            .zip(dir)
            .filter(|(_, d)| max > 0.0 && d.abs() > CERTIFICATE_THRESHOLD * max)
            .map(|(v, d)| format!("{v} ({})", if *d > 0.0 { "growing" } else { "shrinking" }))
            .collect();
        GpError::Unbounded { variables }
    }
}
