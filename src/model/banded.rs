//! Symmetric pentadiagonal matrices and their LDLᵀ factorisation.
//!
//! The discretised plate couples each node to two neighbours on either side, so its
//! stiffness and the Crank–Nicolson matrix are symmetric with half-bandwidth 2. The
//! CN matrix is constant for a fixed Δt: it is factored once and every time step costs
//! one O(N) forward/backward substitution. Hand-written because a dense or general
//! sparse solver would cost more than the whole rest of a coupled step.

use crate::error::{ModelError, Result};

/// A symmetric matrix with half-bandwidth 2, stored by diagonals.
#[derive(Debug, Clone, PartialEq)]
pub struct SymPenta {
    /// Main diagonal, length n.
    pub diag: Vec<f64>,
    /// First super-diagonal: `upper1[i]` = A\[i\]\[i+1\], length n (last entry unused).
    pub upper1: Vec<f64>,
    /// Second super-diagonal: `upper2[i]` = A\[i\]\[i+2\], length n (last two unused).
    pub upper2: Vec<f64>,
}

impl SymPenta {
    /// The n×n zero matrix.
    pub fn zeros(n: usize) -> Self {
        SymPenta {
            diag: vec![0.0; n],
            upper1: vec![0.0; n],
            upper2: vec![0.0; n],
        }
    }

    /// Dimension n.
    pub fn len(&self) -> usize {
        self.diag.len()
    }

    /// True for the 0×0 matrix.
    pub fn is_empty(&self) -> bool {
        self.diag.is_empty()
    }

    /// Adds `value` to A\[i\]\[j\] (and, by symmetry, A\[j\]\[i\]); |i − j| must be ≤ 2.
    /// Off-diagonal entries are stored once, so a symmetric assembly adds each
    /// off-diagonal pair exactly once with i < j.
    pub fn add(&mut self, i: usize, j: usize, value: f64) {
        let (lo, hi) = if i <= j { (i, j) } else { (j, i) };
        match hi - lo {
            0 => self.diag[lo] += value,
            1 => self.upper1[lo] += value,
            2 => self.upper2[lo] += value,
            _ => unreachable!("SymPenta::add outside the band: ({i}, {j})"),
        }
    }

    /// Entry A\[i\]\[j\] (zero outside the band).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let (lo, hi) = if i <= j { (i, j) } else { (j, i) };
        match hi - lo {
            0 => self.diag[lo],
            1 => self.upper1[lo],
            2 => self.upper2[lo],
            _ => 0.0,
        }
    }

    /// y = A·x.
    pub fn mul_into(&self, x: &[f64], y: &mut [f64]) {
        let n = self.len();
        for i in 0..n {
            let mut s = self.diag[i] * x[i];
            if i + 1 < n {
                s += self.upper1[i] * x[i + 1];
            }
            if i + 2 < n {
                s += self.upper2[i] * x[i + 2];
            }
            if i >= 1 {
                s += self.upper1[i - 1] * x[i - 1];
            }
            if i >= 2 {
                s += self.upper2[i - 2] * x[i - 2];
            }
            y[i] = s;
        }
    }

    /// Returns `a·self + b·diag(d)` (used to form the Crank–Nicolson matrices).
    pub fn scaled_plus_diag(&self, a: f64, b: f64, d: &[f64]) -> SymPenta {
        let mut out = self.clone();
        for i in 0..self.len() {
            out.diag[i] = a * self.diag[i] + b * d[i];
            out.upper1[i] *= a;
            out.upper2[i] *= a;
        }
        out
    }

    /// LDLᵀ factorisation; fails if a pivot is not positive (matrix not SPD).
    pub fn factor(&self) -> Result<LdlPenta> {
        let n = self.len();
        let mut d = vec![0.0; n];
        let mut l1 = vec![0.0; n]; // L[i][i-1]
        let mut l2 = vec![0.0; n]; // L[i][i-2]
        for j in 0..n {
            let mut dj = self.diag[j];
            if j >= 1 {
                dj -= l1[j] * l1[j] * d[j - 1];
            }
            if j >= 2 {
                dj -= l2[j] * l2[j] * d[j - 2];
            }
            if !(dj.is_finite() && dj > 0.0) {
                return Err(ModelError::Singular(format!(
                    "pivot {j} of the plate matrix is {dj:e}: not positive definite"
                )));
            }
            d[j] = dj;
            if j + 1 < n {
                // L[j+1][j] D_j = A[j+1][j] − L[j+1][j−1] L[j][j−1] D_{j−1}
                let mut a = self.upper1[j];
                if j >= 1 {
                    a -= l2[j + 1] * l1[j] * d[j - 1];
                }
                l1[j + 1] = a / dj;
            }
            if j + 2 < n {
                l2[j + 2] = self.upper2[j] / dj;
            }
        }
        let inv_d = d.iter().map(|x| 1.0 / x).collect();
        Ok(LdlPenta { d, inv_d, l1, l2 })
    }
}

/// LDLᵀ factors of a [`SymPenta`].
#[derive(Debug, Clone, PartialEq)]
pub struct LdlPenta {
    d: Vec<f64>,
    inv_d: Vec<f64>,
    l1: Vec<f64>,
    l2: Vec<f64>,
}

impl LdlPenta {
    /// L\[i\]\[i−1\] of each row (zero for row 0).
    pub fn l1(&self) -> &[f64] {
        &self.l1
    }

    /// L\[i\]\[i−2\] of each row (zero for rows 0 and 1).
    pub fn l2(&self) -> &[f64] {
        &self.l2
    }

    /// The pivots D_i.
    pub fn pivots(&self) -> &[f64] {
        &self.d
    }

    /// Solves A·x = b in place (`x` holds b on entry).
    ///
    /// The substitutions are serial recurrences: the two latest unknowns are carried in
    /// registers (a reload through memory would add the store-forwarding latency to
    /// every element), and the term in the newest one is subtracted last so the other
    /// term does not wait for it.
    pub fn solve_in_place(&self, x: &mut [f64]) {
        let n = self.inv_d.len();
        if n == 0 {
            return;
        }
        let (l1, l2, inv_d) = (&self.l1[..n], &self.l2[..n], &self.inv_d[..n]);
        let x = &mut x[..n];
        let mut older = x[0];
        let mut newer = if n > 1 { x[1] - l1[1] * older } else { older };
        if n > 1 {
            x[1] = newer;
        }
        for i in 2..n {
            let xi = (x[i] - l2[i] * older) - l1[i] * newer;
            x[i] = xi;
            older = newer;
            newer = xi;
        }
        for i in 0..n {
            x[i] *= inv_d[i];
        }
        if n == 1 {
            return;
        }
        let mut older = x[n - 1];
        let mut newer = x[n - 2] - l1[n - 1] * older;
        x[n - 2] = newer;
        for i in (0..n - 2).rev() {
            let xi = (x[i] - l2[i + 2] * older) - l1[i + 1] * newer;
            x[i] = xi;
            older = newer;
            newer = xi;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_random_spd_system_against_dense_elimination() {
        let n = 9;
        let mut a = SymPenta::zeros(n);
        for i in 0..n {
            a.add(i, i, 6.0 + i as f64 * 0.1);
            if i + 1 < n {
                a.add(i, i + 1, -1.5 + 0.05 * i as f64);
            }
            if i + 2 < n {
                a.add(i, i + 2, 0.4);
            }
        }
        let x_true: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin() + 0.2).collect();
        let mut b = vec![0.0; n];
        a.mul_into(&x_true, &mut b);
        let f = a.factor().unwrap();
        f.solve_in_place(&mut b);
        for (x, t) in b.iter().zip(&x_true) {
            assert!((x - t).abs() < 1e-13, "{x} vs {t}");
        }
    }

    #[test]
    fn rejects_an_indefinite_matrix() {
        let mut a = SymPenta::zeros(3);
        a.add(0, 0, 1.0);
        a.add(1, 1, -1.0);
        a.add(2, 2, 1.0);
        assert!(matches!(a.factor(), Err(ModelError::Singular(_))));
    }
}
