//! Symmetric pentadiagonal systems solved from both ends towards a middle pair of rows
//! (a twisted LDLᵀ factorisation), with the two halves in the lanes of [`Lanes`].
//!
//! The plate's Crank–Nicolson matrix is constant for a fixed Δt, so it is factored once
//! and every step is one forward and one backward substitution. As plain LDLᵀ those are
//! two serial chains of n rows. Here the rows above the middle pair (k, k+1) are
//! eliminated downwards with the LDLᵀ factors of A, the rows below upwards with those of
//! the row-reversed matrix JAJ; the middle pair is a 2×2 system whose Schur complement is
//! formed once; back substitution then runs outwards. Two chains of n/2 rows, stored in
//! pairs (row j of the top half with row n−1−j of the bottom half, see [`PentaLayout`]) so
//! that one two-wide instruction advances both.
//!
//! Block elimination shows why the pieces are those of the two plain factorisations: with
//! T the rows above the middle pair M and A = LDLᵀ, A_MT T⁻¹ b_T = L_MT y_T and
//! T⁻¹(b_T − A_TM x_M) = L_Tᵀ⁻¹(D_T⁻¹ y_T − L_MTᵀ x_M), y_T = L_T⁻¹ b_T: the top half's
//! forward and backward substitutions are those of plain LDLᵀ, stopped at the middle pair;
//! the bottom half is the mirror image.

use crate::error::Result;
use crate::model::banded::SymPenta;
use crate::model::lanes::Lanes;

/// Where the rows of an n-row system live: the middle pair of rows k = ⌊(n−2)/2⌋ and
/// k+1, and P = n−2−k pairs, pair p holding top row p − t and bottom row n−1−p (t = P − k
/// is 1 when n is odd: the top lane of pair 0 is then a padding row). Pair 0 is at the
/// ends of the matrix, pair P−1 next to the middle rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PentaLayout {
    /// Rows n (at least 2).
    pub rows: usize,
    /// The first middle row k.
    pub middle: usize,
    /// Pairs P.
    pub pairs: usize,
    /// Padding rows at the start of the top lane (0 or 1).
    pub top_offset: usize,
}

impl PentaLayout {
    /// The layout of an n-row system (n ≥ 2).
    pub fn new(n: usize) -> PentaLayout {
        assert!(
            n >= 2,
            "a twisted pentadiagonal system needs at least two rows"
        );
        let middle = (n - 2) / 2;
        let pairs = n - 2 - middle;
        PentaLayout {
            rows: n,
            middle,
            pairs,
            top_offset: pairs - middle,
        }
    }

    /// The rows of pair `p`: the top one (None for the padding row) and the bottom one.
    pub fn rows_of(&self, p: usize) -> (Option<usize>, usize) {
        (p.checked_sub(self.top_offset), self.rows - 1 - p)
    }

    /// The middle rows' values of a natural-order vector, as lanes.
    pub fn middle_of(&self, natural: &[f64]) -> Lanes {
        Lanes::new(natural[self.middle], natural[self.middle + 1])
    }

    /// The natural-order vector of values in pair layout (pair 0 first) and middle rows.
    pub fn natural(&self, pairs: impl IntoIterator<Item = Lanes>, middle: Lanes) -> Vec<f64> {
        let mut x = vec![0.0; self.rows];
        self.natural_into(pairs, middle, &mut x);
        x
    }

    /// [`Self::natural`] into `x` (length `rows`), without allocating.
    pub fn natural_into(
        &self,
        pairs: impl IntoIterator<Item = Lanes>,
        middle: Lanes,
        x: &mut [f64],
    ) {
        for (p, v) in pairs.into_iter().enumerate() {
            let (top, bottom) = self.rows_of(p);
            if let Some(j) = top {
                x[j] = v.top();
            }
            x[bottom] = v.bottom();
        }
        [x[self.middle], x[self.middle + 1]] = middle.to_array();
    }

    /// The values of a natural-order vector in pair layout (zero for a padding row).
    pub fn pairs_of(&self, natural: &[f64]) -> Vec<Lanes> {
        (0..self.pairs)
            .map(|p| {
                let (top, bottom) = self.rows_of(p);
                Lanes::new(top.map_or(0.0, |j| natural[j]), natural[bottom])
            })
            .collect()
    }
}

/// Per pair: the forward-substitution coefficients on the previous pair and the one
/// before (L entries towards the ends), the reciprocal pivots, and the back-substitution
/// coefficients on the next pair and the one after (L entries of the rows nearer the
/// middle). All zero for a padding row but `inv_pivot`, which is 1.
#[derive(Debug, Clone, Copy, Default)]
struct PairFactors {
    forward1: Lanes,
    forward2: Lanes,
    inv_pivot: Lanes,
    back1: Lanes,
    back2: Lanes,
}

/// A twisted LDLᵀ factorisation of a symmetric positive definite pentadiagonal matrix.
#[derive(Debug, Clone)]
pub struct TwistedPenta {
    layout: PentaLayout,
    factors: Vec<PairFactors>,
    /// The middle rows' forward coefficients on the last two pairs' lanes:
    /// b'_k = b_k − (c[0]·y_{P−1}).sum() − (c[1]·y_{P−2}).sum(), b'_{k+1} likewise with
    /// c[2], c[3].
    middle_forward: [Lanes; 4],
    /// The inverse of the middle pair's Schur complement, row-major 2×2.
    middle_inverse: [f64; 4],
}

impl TwistedPenta {
    /// Factors `a` (n ≥ 2 rows); fails like [`SymPenta::factor`] if it is not positive
    /// definite.
    pub fn new(a: &SymPenta) -> Result<TwistedPenta> {
        let n = a.len();
        let layout = PentaLayout::new(n);
        let top = a.factor()?;
        let bottom = reversed(a).factor()?;
        let (l1, l2, d) = (top.l1(), top.l2(), top.pivots());
        let (m1, m2, e) = (bottom.l1(), bottom.l2(), bottom.pivots());
        let k = layout.middle;
        // Row r of the bottom half is row n−1−r of the reversed factorisation.
        let rev = |r: usize| n - 1 - r;
        let factors = (0..layout.pairs)
            .map(|p| {
                let (top_row, i) = layout.rows_of(p);
                let r = rev(i);
                let (f1, f2, q, b1, b2) = match top_row {
                    None => (0.0, 0.0, 1.0, 0.0, 0.0),
                    Some(j) => (l1[j], l2[j], 1.0 / d[j], l1[j + 1], l2[j + 2]),
                };
                PairFactors {
                    forward1: Lanes::new(f1, m1[r]),
                    forward2: Lanes::new(f2, m2[r]),
                    inv_pivot: Lanes::new(q, 1.0 / e[r]),
                    back1: Lanes::new(b1, m1[r + 1]),
                    back2: Lanes::new(b2, m2[r + 2]),
                }
            })
            .collect();
        // The middle rows' L entries on the halves: rows k, k+1 of the plain factors (on
        // rows k−1, k−2) and of the reversed ones (on rows k+2, k+3).
        let (rk, rk1) = (rev(k), rev(k + 1));
        let middle_forward = [
            Lanes::new(l1[k], m2[rk]),
            Lanes::new(l2[k], 0.0),
            Lanes::new(l2[k + 1], m1[rk1]),
            Lanes::new(0.0, m2[rk1]),
        ];
        // Schur complement of the middle pair: A_MM minus what each half's elimination
        // subtracted from it (the pivots beyond the ends count as zero).
        let piv = |p: &[f64], r: Option<usize>| r.map_or(0.0, |r| p[r]);
        // Pivots of the rows next to the middle pair: k−1, k−2 above, k+2, k+3 below.
        let (d1, d2) = (piv(d, k.checked_sub(1)), piv(d, k.checked_sub(2)));
        let (e1, e2) = (piv(e, rk1.checked_sub(1)), piv(e, rk1.checked_sub(2)));
        let s00 = a.get(k, k) - l1[k] * l1[k] * d1 - l2[k] * l2[k] * d2 - m2[rk] * m2[rk] * e1;
        let s01 = a.get(k, k + 1) - l2[k + 1] * l1[k] * d1 - m2[rk] * m1[rk1] * e1;
        let s11 = a.get(k + 1, k + 1)
            - l2[k + 1] * l2[k + 1] * d1
            - m1[rk1] * m1[rk1] * e1
            - m2[rk1] * m2[rk1] * e2;
        let det = s00 * s11 - s01 * s01;
        Ok(TwistedPenta {
            layout,
            factors,
            middle_forward,
            middle_inverse: [s11 / det, -s01 / det, -s01 / det, s00 / det],
        })
    }

    /// The row layout.
    pub fn layout(&self) -> PentaLayout {
        self.layout
    }

    /// Solves A·x = b in place: `x` (length P) holds the pairs' right-hand sides on entry
    /// and their solution on exit; `middle` holds the middle rows' right-hand sides and
    /// gets their solution [x_k, x_{k+1}].
    pub fn solve_in_place(&self, x: &mut [Lanes], middle: &mut [f64; 2]) {
        fn itself(x: &mut Lanes) -> &mut Lanes {
            x
        }
        self.solve_with(x, middle, |b| *b, itself, |x, value| *x = value);
    }

    /// A solve over per-pair states (at least P of them), the same arithmetic as
    /// [`Self::solve_in_place`] bit for bit: `rhs` forms a pair's right-hand side as the
    /// forward substitution reaches it (and may update the state), so that a caller's
    /// right-hand side costs no pass of its own; `slot` is the state's place for the
    /// eliminated value between the passes; `store` gets the state and the pair's solution,
    /// which itself stays in the recurrence. `middle` holds the middle rows' right-hand sides
    /// and gets their solution [x_k, x_{k+1}].
    ///
    /// The values live in the states rather than in a slice of their own so that each loop
    /// walks two arrays (factors and states), one pointer fewer to advance; both passes share
    /// one split of the arrays into triples of pairs (below).
    #[inline(always)]
    pub fn solve_with<S>(
        &self,
        states: &mut [S],
        middle: &mut [f64; 2],
        rhs: impl FnMut(&mut S) -> Lanes,
        slot: impl Fn(&mut S) -> &mut Lanes,
        store: impl FnMut(&mut S, Lanes),
    ) {
        let factors = &self.factors[..];
        let states = &mut states[..factors.len()];
        let (f3, f_rest) = factors.as_chunks::<3>();
        let (s3, s_rest) = states.as_chunks_mut::<3>();
        let ends = forward((f3, f_rest), (s3, s_rest), rhs, &slot);
        let start = self.solve_middle(middle, ends);
        backward((f3, f_rest), (s3, s_rest), start, &slot, store);
    }

    /// The middle pair after the forward substitution: `middle` holds the middle rows'
    /// right-hand sides and gets their solution; returns the values the backward
    /// substitution starts from (the next row and the one after, per lane).
    #[inline(always)]
    fn solve_middle(&self, middle: &mut [f64; 2], ends: ForwardEnds) -> (Lanes, Lanes) {
        let [c0, c1, c2, c3] = self.middle_forward;
        let ForwardEnds { older, newer } = ends;
        let b_k = middle[0] - (c0 * newer).sum() - (c1 * older).sum();
        let b_k1 = middle[1] - (c2 * newer).sum() - (c3 * older).sum();
        let [i00, i01, i10, i11] = self.middle_inverse;
        let (x_k, x_k1) = (i00 * b_k + i01 * b_k1, i10 * b_k + i11 * b_k1);
        *middle = [x_k, x_k1];
        // Outwards: the top lane's next rows are k, k+1, the bottom lane's k+1, k.
        (Lanes::new(x_k, x_k1), Lanes::new(x_k1, x_k))
    }

    /// [`Self::solve_in_place`] as plain (not unrolled) loops: the algorithm the unrolled
    /// passes replaced, kept as the tests' oracle.
    #[cfg(test)]
    pub(crate) fn solve_in_place_plain(&self, x: &mut [Lanes], middle: &mut [f64; 2]) {
        let factors = &self.factors[..];
        let x = &mut x[..factors.len()];
        let (mut older, mut newer) = (Lanes::default(), Lanes::default());
        for (f, x) in factors.iter().zip(x.iter_mut()) {
            let value = (*x - f.forward2 * older) - f.forward1 * newer;
            *x = value;
            (older, newer) = (newer, value);
        }
        let (mut next, mut after) = self.solve_middle(middle, ForwardEnds { older, newer });
        for (f, x) in factors.iter().zip(x.iter_mut()).rev() {
            let value = (*x * f.inv_pivot - f.back2 * after) - f.back1 * next;
            *x = value;
            (after, next) = (next, value);
        }
    }
}

/// The forward substitution of [`TwistedPenta::solve_with`] over the pairs split into
/// triples and the rest (the pairs next to the middle); returns the last two eliminated
/// values, on which the middle rows depend.
///
/// Unrolled by three pairs: each pair's value accumulates in a register of its own (SSE2
/// has no three-operand subtraction), so the recurrence's registers rotate through a cycle
/// of three, and with three pairs an iteration they come back to their places without
/// copies (by two, two copies an iteration remained).
#[inline(always)]
fn forward<S>(
    (f3, f_rest): (&[[PairFactors; 3]], &[PairFactors]),
    (s3, s_rest): (&mut [[S; 3]], &mut [S]),
    mut rhs: impl FnMut(&mut S) -> Lanes,
    slot: &impl Fn(&mut S) -> &mut Lanes,
) -> ForwardEnds {
    // y_p = b_p − F2_p y_{p−2} − F1_p y_{p−1}, the newer term subtracted last so that the
    // older one does not wait for it.
    let mut pair = |f: &PairFactors, s: &mut S, older: Lanes, newer: Lanes| {
        let value = (rhs(s) - f.forward2 * older) - f.forward1 * newer;
        *slot(s) = value;
        value
    };
    let (mut older, mut newer) = (Lanes::default(), Lanes::default());
    for ([f0, f1, f2], [s0, s1, s2]) in f3.iter().zip(s3.iter_mut()) {
        let first = pair(f0, s0, older, newer);
        let second = pair(f1, s1, newer, first);
        let third = pair(f2, s2, first, second);
        (older, newer) = (second, third);
    }
    for (f, s) in f_rest.iter().zip(s_rest.iter_mut()) {
        (older, newer) = (newer, pair(f, s, older, newer));
    }
    ForwardEnds { older, newer }
}

/// The backward substitution of [`TwistedPenta::solve_with`] from the middle rows'
/// solution outwards (`start`: the next row and the one after, per lane), over the split of
/// [`forward`]: the rest first, then the triples, each in reverse.
#[inline(always)]
fn backward<S>(
    (f3, f_rest): (&[[PairFactors; 3]], &[PairFactors]),
    (s3, s_rest): (&mut [[S; 3]], &mut [S]),
    (mut next, mut after): (Lanes, Lanes),
    slot: &impl Fn(&mut S) -> &mut Lanes,
    mut store: impl FnMut(&mut S, Lanes),
) {
    let mut pair = |f: &PairFactors, s: &mut S, after: Lanes, next: Lanes| {
        let value = (*slot(s) * f.inv_pivot - f.back2 * after) - f.back1 * next;
        store(s, value);
        value
    };
    for (f, s) in f_rest.iter().zip(s_rest.iter_mut()).rev() {
        (after, next) = (next, pair(f, s, after, next));
    }
    for ([f0, f1, f2], [s0, s1, s2]) in f3.iter().zip(s3.iter_mut()).rev() {
        let third = pair(f2, s2, after, next);
        let second = pair(f1, s1, next, third);
        let first = pair(f0, s0, third, second);
        (after, next) = (second, first);
    }
}

/// The last two eliminated pairs of a forward substitution ([`forward`]), on which the
/// middle rows depend.
#[derive(Debug, Clone, Copy)]
struct ForwardEnds {
    older: Lanes,
    newer: Lanes,
}

/// The matrix with rows and columns in reverse order, JAJ.
fn reversed(a: &SymPenta) -> SymPenta {
    let n = a.len();
    let mut r = SymPenta::zeros(n);
    for i in 0..n {
        for j in i..(i + 3).min(n) {
            r.add(n - 1 - j, n - 1 - i, a.get(i, j));
        }
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    fn matrix(n: usize) -> SymPenta {
        let mut a = SymPenta::zeros(n);
        for i in 0..n {
            a.add(i, i, 6.0 + 0.3 * (i as f64).sin());
            if i + 1 < n {
                a.add(i, i + 1, -1.5 + 0.05 * i as f64);
            }
            if i + 2 < n {
                a.add(i, i + 2, 0.4 - 0.02 * i as f64);
            }
        }
        a
    }

    #[test]
    fn matches_plain_ldlt_for_every_size() {
        for n in 2..=13 {
            let a = matrix(n);
            let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).cos() + 0.2).collect();
            let mut reference = b.clone();
            a.factor().unwrap().solve_in_place(&mut reference);
            let t = TwistedPenta::new(&a).unwrap();
            let layout = t.layout();
            let mut pairs = layout.pairs_of(&b);
            let mut middle = layout.middle_of(&b).to_array();
            // The right-hand side formed from a state as the forward pass reaches it, the
            // stored values offset by the state: the same solve bit for bit. Each state is
            // (value, offset).
            let mut states: Vec<(Lanes, Lanes)> =
                pairs.iter().map(|&b| (Lanes::default(), b)).collect();
            let mut middle_from = middle;
            t.solve_with(
                &mut states,
                &mut middle_from,
                |(_, b)| {
                    let rhs = *b;
                    *b = rhs + Lanes::splat(1.0);
                    rhs
                },
                |(x, _): &mut (Lanes, Lanes)| -> &mut Lanes { x },
                |(x, s), value| *x = value - *s,
            );
            let (mut plain, mut middle_plain) = (pairs.clone(), middle);
            t.solve_in_place_plain(&mut plain, &mut middle_plain);
            t.solve_in_place(&mut pairs, &mut middle);
            assert_eq!(plain, pairs, "n = {n}: the unrolled solve is the plain one");
            assert_eq!(middle_plain, middle, "n = {n}");
            for (p, (f, s)) in pairs.iter().zip(&states) {
                assert_eq!(*f, *p - *s, "n = {n}: solve_with");
            }
            assert_eq!(middle_from, middle, "n = {n}");
            for (p, v) in pairs.iter().enumerate() {
                if layout.rows_of(p).0.is_none() {
                    assert_eq!(v.top(), 0.0, "padding stays zero");
                }
            }
            let x = layout.natural(pairs.iter().copied(), Lanes::from(middle));
            for i in 0..n {
                assert!(
                    (x[i] - reference[i]).abs() < 1e-14,
                    "n = {n}, row {i}: {} vs {}",
                    x[i],
                    reference[i]
                );
            }
        }
    }

    #[test]
    fn rejects_an_indefinite_matrix() {
        let mut a = matrix(5);
        a.add(2, 2, -20.0);
        assert!(TwistedPenta::new(&a).is_err());
    }
}
