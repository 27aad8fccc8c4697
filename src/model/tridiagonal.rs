//! Tridiagonal systems solved from both ends towards a middle row (a "twisted"
//! factorisation), keeping the factors for further right-hand sides.
//!
//! Gaussian elimination runs downwards over the rows above the middle row k and upwards
//! over the rows below it; row k then takes both neighbours' elimination relations, and
//! back substitution runs outwards. The arithmetic is that of the Thomas algorithm, but
//! the two halves are independent dependency chains that the CPU overlaps, so a solve's
//! latency is that of m/2 rows, not m. A step of the orifice solves one system for two
//! right-hand sides, the second of which depends on the first solution
//! ([`crate::model::orifice`]): [`Twisted::factor_solve`] factors and solves the first,
//! [`Twisted::solve`] reuses the factors (no division) for the second.
//!
//! Like the Thomas algorithm this does not pivot; it is stable for the diagonally dominant
//! matrices of implicit diffusion. A zero pivot gives non-finite values, never a panic.

/// A tridiagonal matrix of m rows and the factors of its twisted factorisation.
#[derive(Debug, Clone)]
pub struct Twisted {
    /// Sub-diagonal: `lower[j]` = A[j][j−1] (`lower[0]` is ignored).
    pub lower: Vec<f64>,
    /// Diagonal.
    pub diag: Vec<f64>,
    /// Super-diagonal: `upper[j]` = A[j][j+1] (`upper[m−1]` is ignored).
    pub upper: Vec<f64>,
    /// Reciprocal pivot of each row.
    inv_pivot: Vec<f64>,
    /// Coefficient of the already eliminated neighbour (the one nearer the ends) over the
    /// pivot; at the middle row, that of the row above.
    behind: Vec<f64>,
    /// Coefficient of the neighbour nearer the middle over the pivot; at the middle row,
    /// that of the row below.
    ahead: Vec<f64>,
}

impl Twisted {
    /// An m×m system (m ≥ 1), all zero.
    pub fn new(m: usize) -> Twisted {
        assert!(m >= 1, "a tridiagonal system needs at least one row");
        Twisted {
            lower: vec![0.0; m],
            diag: vec![0.0; m],
            upper: vec![0.0; m],
            inv_pivot: vec![0.0; m],
            behind: vec![0.0; m],
            ahead: vec![0.0; m],
        }
    }

    /// Number of rows m.
    pub fn len(&self) -> usize {
        self.diag.len()
    }

    /// Never true: a system has at least one row.
    pub fn is_empty(&self) -> bool {
        self.diag.is_empty()
    }

    /// The middle row k; rows 0..k are eliminated downwards, rows k+1..m upwards (one
    /// more of those when m is even).
    fn middle(m: usize) -> usize {
        (m - 1) / 2
    }

    /// Factors the matrix held in `lower`, `diag`, `upper` (with `lower[0]` and
    /// `upper[m−1]` zero) and solves A·x = b in place (`x` holds b on entry, length m).
    pub fn factor_solve(&mut self, x: &mut [f64]) {
        let m = self.diag.len();
        let k = Twisted::middle(m);
        let (lo, di, up) = (&self.lower[..m], &self.diag[..m], &self.upper[..m]);
        let (q, behind, ahead) = (
            &mut self.inv_pivot[..m],
            &mut self.behind[..m],
            &mut self.ahead[..m],
        );
        let x = &mut x[..m];
        debug_assert!(lo[0] == 0.0 && up[m - 1] == 0.0);
        // Each half carries its last row in registers. The pivot d_j − (l_j u_{j−1})/p_{j−1}
        // has its product formed off the serial chain, which is then one
        // multiply-subtract and a division per row.
        let mut top = Eliminated::default();
        let mut bottom = Eliminated::default();
        for j in 0..k {
            top = top.next(lo[j], di[j], up[j], x[j]);
            (q[j], behind[j], ahead[j], x[j]) = (top.q, top.behind, top.ahead, top.x);
            let i = m - 1 - j;
            bottom = bottom.next(up[i], di[i], lo[i], x[i]);
            (q[i], behind[i], ahead[i], x[i]) = (bottom.q, bottom.behind, bottom.ahead, bottom.x);
        }
        if m - 1 - k > k {
            // The bottom half's extra row (m even), next to the middle.
            let i = k + 1;
            bottom = bottom.next(up[i], di[i], lo[i], x[i]);
            (q[i], behind[i], ahead[i], x[i]) = (bottom.q, bottom.behind, bottom.ahead, bottom.x);
        }
        // Middle row k: both neighbours substituted by their elimination relations
        // (lower[0] = 0 and upper[m−1] = 0 make the missing ones vanish).
        let p = 1.0 / (di[k] - lo[k] * top.ahead - up[k] * bottom.ahead);
        q[k] = p;
        behind[k] = lo[k] * p;
        ahead[k] = up[k] * p;
        x[k] = x[k] * p - behind[k] * top.x - ahead[k] * bottom.x;
        Twisted::substitute_outwards(ahead, x, k);
    }

    /// Solves A·x = b in place with the factors of the last [`Twisted::factor_solve`].
    pub fn solve(&self, x: &mut [f64]) {
        let m = self.diag.len();
        let k = Twisted::middle(m);
        let (q, behind, ahead) = (&self.inv_pivot[..m], &self.behind[..m], &self.ahead[..m]);
        let x = &mut x[..m];
        let (mut x_top, mut x_bot) = (0.0, 0.0);
        for j in 0..k {
            x_top = x[j] * q[j] - behind[j] * x_top;
            x[j] = x_top;
            let i = m - 1 - j;
            x_bot = x[i] * q[i] - behind[i] * x_bot;
            x[i] = x_bot;
        }
        if m - 1 - k > k {
            let i = k + 1;
            x_bot = x[i] * q[i] - behind[i] * x_bot;
            x[i] = x_bot;
        }
        x[k] = x[k] * q[k] - behind[k] * x_top - ahead[k] * x_bot;
        Twisted::substitute_outwards(ahead, x, k);
    }

    /// Back substitution from the middle row outwards: x_j −= ahead_j · x_(neighbour
    /// nearer the middle), both halves together.
    fn substitute_outwards(ahead: &[f64], x: &mut [f64], k: usize) {
        let m = x.len();
        let ahead = &ahead[..m];
        let (mut x_top, mut x_bot) = (x[k], x[k]);
        for i in 1..=k {
            let j = k - i;
            x_top = x[j] - ahead[j] * x_top;
            x[j] = x_top;
            let j = k + i;
            x_bot = x[j] - ahead[j] * x_bot;
            x[j] = x_bot;
        }
        for j in 2 * k + 1..m {
            x_bot = x[j] - ahead[j] * x_bot;
            x[j] = x_bot;
        }
    }
}

/// The last eliminated row of one half: what the next row of that half needs.
#[derive(Debug, Clone, Copy, Default)]
struct Eliminated {
    /// Reciprocal pivot.
    q: f64,
    /// Coefficient of the row behind (already eliminated) over the pivot.
    behind: f64,
    /// Coefficient of the row ahead (towards the middle) over the pivot.
    ahead: f64,
    /// The matrix entry towards the row ahead, for the next row's pivot.
    entry_ahead: f64,
    /// Eliminated right-hand side.
    x: f64,
}

impl Eliminated {
    /// Eliminates the next row, given its entry towards this (previous) row, its
    /// diagonal, its entry towards the middle and its right-hand side. Zero state
    /// before a half's first row makes that row's pivot its diagonal.
    #[inline(always)]
    fn next(self, toward_previous: f64, diag: f64, toward_middle: f64, rhs: f64) -> Eliminated {
        let product = toward_previous * self.entry_ahead;
        let q = 1.0 / (diag - product * self.q);
        let behind = toward_previous * q;
        Eliminated {
            q,
            behind,
            ahead: toward_middle * q,
            entry_ahead: toward_middle,
            x: rhs * q - behind * self.x,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Dense Gaussian elimination with partial pivoting, the reference.
    fn dense_solve(t: &Twisted, b: &[f64]) -> Vec<f64> {
        let m = t.len();
        let mut a = vec![vec![0.0; m + 1]; m];
        for j in 0..m {
            a[j][j] = t.diag[j];
            if j > 0 {
                a[j][j - 1] = t.lower[j];
            }
            if j + 1 < m {
                a[j][j + 1] = t.upper[j];
            }
            a[j][m] = b[j];
        }
        for c in 0..m {
            let p = (c..m)
                .max_by(|&x, &y| a[x][c].abs().total_cmp(&a[y][c].abs()))
                .unwrap();
            a.swap(c, p);
            for r in c + 1..m {
                let f = a[r][c] / a[c][c];
                for cc in c..=m {
                    a[r][cc] -= f * a[c][cc];
                }
            }
        }
        let mut x = vec![0.0; m];
        for r in (0..m).rev() {
            let s: f64 = (r + 1..m).map(|c| a[r][c] * x[c]).sum();
            x[r] = (a[r][m] - s) / a[r][r];
        }
        x
    }

    fn system(m: usize) -> Twisted {
        let mut t = Twisted::new(m);
        for j in 0..m {
            let f = j as f64;
            t.lower[j] = -0.7 - 0.1 * (0.3 * f).sin();
            t.upper[j] = -0.9 + 0.05 * (0.7 * f).cos();
            t.diag[j] = 2.5 + 0.2 * (1.1 * f).sin();
        }
        t.lower[0] = 0.0;
        t.upper[m - 1] = 0.0;
        t
    }

    #[test]
    fn factor_solve_and_solve_match_dense_elimination_for_every_size() {
        for m in 1..=12 {
            let mut t = system(m);
            let b: Vec<f64> = (0..m).map(|j| (j as f64 * 0.9).cos() + 0.3).collect();
            let reference = dense_solve(&t, &b);
            let mut x = b.clone();
            t.factor_solve(&mut x);
            let b2: Vec<f64> = b.iter().map(|v| v * v - 0.5).collect();
            let reference2 = dense_solve(&t, &b2);
            let mut x2 = b2.clone();
            t.solve(&mut x2);
            for j in 0..m {
                assert!((x[j] - reference[j]).abs() < 1e-14, "m = {m}, row {j}");
                assert!((x2[j] - reference2[j]).abs() < 1e-14, "m = {m}, row {j}");
            }
        }
    }

    #[test]
    fn a_zero_pivot_gives_non_finite_values_not_a_panic() {
        let mut t = Twisted::new(3);
        let mut x = vec![1.0; 3];
        t.factor_solve(&mut x);
        assert!(x.iter().any(|v| !v.is_finite()));
    }
}
