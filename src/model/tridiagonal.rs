//! Tridiagonal systems solved from both ends towards a middle row (a "twisted"
//! factorisation), with the two halves in the lanes of [`Lanes`] and the factors kept for
//! further right-hand sides.
//!
//! Gaussian elimination runs downwards over the rows above the middle row k and upwards
//! over the rows below it; row k then takes both neighbours' elimination relations, and
//! back substitution runs outwards. The arithmetic is that of the Thomas algorithm, but
//! the two halves are independent dependency chains, so a solve's latency is that of m/2
//! rows, not m; and the rows are stored in pairs (row j of the top half with row m−1−j of
//! the bottom half, see [`PairLayout`]) so that one two-wide instruction advances both.
//!
//! A step of the orifice solves one system for two right-hand sides, the second of which
//! depends on the first solution ([`crate::model::orifice`]). So the three phases are
//! separate calls that take the rows and visit the solution through closures, which the
//! compiler inlines into one loop each: [`Twisted::factor_eliminate`] builds each pair of
//! rows as it eliminates it (the matrix is never stored), [`Twisted::eliminate`] reuses the
//! factors for another right-hand side (no division), and [`Twisted::substitute`]
//! back-substitutes and hands every pair of unknowns to the caller as it is found, so
//! that whatever the caller computes from the solution happens in the same pass. The
//! orifice needs one functional wᵀA⁻¹g of its second right-hand side g before anything
//! else: [`Twisted::factor_eliminate_adjoint`] and [`Twisted::substitute_adjoint`] carry
//! the transposed solve z = A⁻ᵀw as a second, independent chain beside the first two
//! phases, so that wᵀA⁻¹g = zᵀg is summed while g is formed.
//!
//! Like the Thomas algorithm this does not pivot; it is stable for the diagonally dominant
//! matrices of implicit diffusion. A zero pivot gives non-finite values, never a panic.

use crate::model::lanes::Lanes;

/// Where the rows of an m-row system live: the middle row k = ⌊(m−1)/2⌋ alone, and
/// P = m−1−k pairs, pair p holding top row p − t and bottom row m−1−p (t = P − k is 1 when
/// m is even: the top lane of pair 0 is then a padding row that couples to nothing).
/// Pair 0 is at the ends of the matrix, pair P−1 next to the middle row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PairLayout {
    /// Rows m.
    pub rows: usize,
    /// Middle row k.
    pub middle: usize,
    /// Pairs P.
    pub pairs: usize,
    /// Padding rows at the start of the top lane (0 or 1).
    top_offset: usize,
}

impl PairLayout {
    /// The layout of an m-row system (m ≥ 1).
    pub fn new(m: usize) -> PairLayout {
        assert!(m >= 1, "a tridiagonal system needs at least one row");
        let middle = (m - 1) / 2;
        let pairs = m - 1 - middle;
        PairLayout {
            rows: m,
            middle,
            pairs,
            top_offset: pairs - middle,
        }
    }

    /// The rows of pair `p`: the top one (None for the padding row) and the bottom one.
    pub fn rows_of(&self, p: usize) -> (Option<usize>, usize) {
        (p.checked_sub(self.top_offset), self.rows - 1 - p)
    }
}

/// Two rows of a system, one per lane: the entries towards the previous pair (nearer the
/// ends of the matrix) and towards the next pair (nearer the middle; for the last pair,
/// the middle row), the diagonal, the right-hand side, and `coupling`, the product of
/// this pair's entry towards the previous pair with the previous pair's entry towards
/// this one (zero for pair 0), which callers with constant off-diagonals precompute.
/// A padding row is (0, 1, 0, 0, coupling 0).
#[derive(Debug, Clone, Copy, Default)]
pub struct PairRows {
    /// Entries towards the previous pair.
    pub toward_end: Lanes,
    /// Diagonal entries.
    pub diag: Lanes,
    /// Entries towards the next pair.
    pub toward_middle: Lanes,
    /// `toward_end` times the previous pair's `toward_middle`.
    pub coupling: Lanes,
    /// Right-hand sides.
    pub rhs: Lanes,
    /// Weights of a functional wᵀx of the solution (used only by
    /// [`Twisted::factor_eliminate_adjoint`]; zero for a padding row).
    pub weight: Lanes,
}

/// The middle row: entries towards the row above (top lane of the last pair) and below
/// (its bottom lane), the diagonal and the right-hand side.
#[derive(Debug, Clone, Copy, Default)]
pub struct MiddleRow {
    /// Entry towards the row above (zero for m = 1 or 2).
    pub above: f64,
    /// Diagonal entry.
    pub diag: f64,
    /// Entry towards the row below (zero for m = 1).
    pub below: f64,
    /// Right-hand side.
    pub rhs: f64,
    /// Weight of a functional of the solution (see [`PairRows::weight`]).
    pub weight: f64,
}

/// Pairs between two restarts of the continuant in [`Twisted::factor_eliminate`]: θ grows
/// by about a pivot per pair, and eight pairs of pivots up to 10³⁸ stay inside f64's range.
/// A ν-scaled orifice row's pivot is about its diagonal, 1/ν + Δt/Δr² (≈ 10⁵ for the
/// shipped devices); 10³⁸ would take a grid spacing ~10¹⁶ times below √(νΔt). Eight
/// pairs measured faster than four (one restart in the chain at N = 20 instead of two).
const CONTINUANT_RUN: usize = 8;

/// The factors of a twisted factorisation.
#[derive(Debug, Clone)]
pub struct Twisted {
    layout: PairLayout,
    /// Per pair: reciprocal pivots, entries towards the previous pair over the pivots,
    /// entries towards the next pair over the pivots, and the adjoint's y (see
    /// [`Twisted::factor_eliminate_adjoint`]; zero after [`Twisted::factor_eliminate`]).
    factors: Vec<[Lanes; 4]>,
    /// The middle row's reciprocal pivot and its entries above and below over it.
    middle: [f64; 3],
    /// The middle row's adjoint y_k.
    middle_adjoint: f64,
}

/// Pairs' factors with their values (see [`Twisted::in_twos`]).
type FactorsAndValues<'a> = (&'a [[Lanes; 4]], &'a mut [Lanes]);

/// The running values of [`Twisted::factor`]'s sweep: the continuant θ_p and θ_{p−1}, the
/// last pair's entries towards the middle over its pivots, its eliminated right-hand side,
/// the adjoint's y and the last reciprocal pivots.
#[derive(Clone, Copy)]
struct Sweep {
    theta: Lanes,
    theta_prev: Lanes,
    ahead: Lanes,
    x_prev: Lanes,
    y: Lanes,
    q: Lanes,
}

impl Default for Sweep {
    fn default() -> Sweep {
        Sweep {
            theta: Lanes::splat(1.0),
            theta_prev: Lanes::default(),
            ahead: Lanes::default(),
            x_prev: Lanes::default(),
            y: Lanes::default(),
            q: Lanes::default(),
        }
    }
}

impl Sweep {
    /// Factors and eliminates the pair of rows `r`, writing its factors to `f` and its
    /// eliminated right-hand side to `x`.
    #[inline(always)]
    fn pair<const ADJOINT: bool>(&mut self, f: &mut [Lanes; 4], x: &mut Lanes, r: PairRows) {
        if ADJOINT {
            self.y = r.weight - self.ahead * self.y;
        }
        (self.theta, self.theta_prev) = (
            r.diag * self.theta - r.coupling * self.theta_prev,
            self.theta,
        );
        let q = self.theta_prev / self.theta;
        let behind = r.toward_end * q;
        self.ahead = r.toward_middle * q;
        self.x_prev = r.rhs * q - behind * self.x_prev;
        self.q = q;
        *f = [q, behind, self.ahead, self.y];
        *x = self.x_prev;
    }

    /// Restarts the continuant from (1, 1/d_p) (see [`Twisted::factor`]).
    #[inline(always)]
    fn restart(&mut self) {
        (self.theta, self.theta_prev) = (Lanes::splat(1.0), self.q);
    }
}

impl Twisted {
    /// Room for an m-row system (m ≥ 1).
    pub fn new(m: usize) -> Twisted {
        let layout = PairLayout::new(m);
        Twisted {
            layout,
            factors: vec![[Lanes::default(); 4]; layout.pairs],
            middle: [0.0; 3],
            middle_adjoint: 0.0,
        }
    }

    /// The row layout.
    pub fn layout(&self) -> PairLayout {
        self.layout
    }

    /// Factors the matrix whose pairs of rows are `rows` (pair 0 first; an iterator, so
    /// that the caller's row builder is inlined into the elimination loop and reads its
    /// data without index checks) and whose middle row is `middle`, and eliminates the
    /// right-hand side into `x` (length P); returns the middle row's solution. Finish with
    /// [`Twisted::substitute`]. The rows' and the middle row's `weight` are not used.
    #[inline(always)]
    pub fn factor_eliminate(
        &mut self,
        x: &mut [Lanes],
        rows: impl Iterator<Item = PairRows>,
        middle: MiddleRow,
    ) -> f64 {
        self.factor::<false, CONTINUANT_RUN>(x, rows, middle).0
    }

    /// [`Twisted::factor_eliminate`] with the pivots as the continued fraction
    /// q_p = 1/(d̃_p − c_p·q_{p−1}) (the continuant restarted at every pair is exactly
    /// that), the algorithm before the continuant: the orifice's test oracle uses it.
    #[cfg(test)]
    pub(crate) fn factor_eliminate_continued_fraction(
        &mut self,
        x: &mut [Lanes],
        rows: impl Iterator<Item = PairRows>,
        middle: MiddleRow,
    ) -> f64 {
        self.factor::<false, 1>(x, rows, middle).0
    }

    /// [`Twisted::factor_eliminate`], and in the same pass the first half of the
    /// transposed solve Aᵀz = w for the rows' `weight`s w, so that a later functional
    /// wᵀA⁻¹g of a right-hand side g known only during the back substitution is zᵀg, summed
    /// as g is formed ([`Twisted::substitute_adjoint`]) instead of a second solve after it.
    /// Returns the middle row's solution and its z.
    ///
    /// The solve is x = U⁻¹E r, E the elimination (ends to middle, x̃ = E r) and U unit
    /// upper bidiagonal in pair order (x̃_p = x_p + ahead_p·x_{p+1}), so
    /// wᵀA⁻¹ = (U⁻ᵀw)ᵀE and y = U⁻ᵀw is a sweep from the ends,
    /// y_p = w_p − ahead_{p−1}·y_{p−1} and y_k = w_k − Σ ahead_{P−1}·y_{P−1}, which
    /// runs here beside the division chain, and z = Eᵀy is the elimination run backwards
    /// (the substitution's direction): λ_k = y_k, λ_p = y_p − behind_{p+1}·λ_{p+1} (the
    /// middle row's entries over its pivot for p = P−1), z = q∘λ.
    #[inline(always)]
    pub fn factor_eliminate_adjoint(
        &mut self,
        x: &mut [Lanes],
        rows: impl Iterator<Item = PairRows>,
        middle: MiddleRow,
    ) -> (f64, f64) {
        self.factor::<true, CONTINUANT_RUN>(x, rows, middle)
    }

    /// The factorisation and elimination, with the adjoint's first sweep when `ADJOINT`, the
    /// continuant restarted every `RUN` pairs.
    #[inline(always)]
    fn factor<const ADJOINT: bool, const RUN: usize>(
        &mut self,
        x: &mut [Lanes],
        mut rows: impl Iterator<Item = PairRows>,
        middle: MiddleRow,
    ) -> (f64, f64) {
        let factors = &mut self.factors[..self.layout.pairs];
        let x = &mut x[..factors.len()];
        // The pivots d_p = d̃_p − c_p/d_{p−1} (d̃ the diagonal, c the coupling) are ratios
        // θ_p/θ_{p−1} of the continuant θ_p = d̃_p·θ_{p−1} − c_p·θ_{p−2}, whose serial
        // chain is a multiply and a subtract; the division that gives 1/d_p hangs off it
        // instead of sitting in it, as in the continued fraction d_p = d̃_p − c_p/d_{p−1}.
        // Every `RUN` pairs ([`CONTINUANT_RUN`]; 1 gives the continued fraction itself) θ
        // restarts from (1, 1/d_p), so that it cannot overflow, at the price of one
        // division in the chain per run. The elimination's
        // chain (one multiply-subtract) and the adjoint's (the same, a pair behind) run
        // beside it.
        let mut sweep = Sweep::default();
        // Whole runs as chunks of exactly `RUN` pairs, whose length the compiler knows, then
        // the pairs left over: fewer instructions than `chunks_mut`'s chunks of any length
        // (2 556 → 2 490 a coupled step at N = 20, with the rows read as one zip in
        // `orifice::step`), the same arithmetic. The inner loop stays a loop; it is not
        // unrolled.
        let (mut factor_runs, mut x_runs) =
            (factors.chunks_exact_mut(RUN), x.chunks_exact_mut(RUN));
        for (factors, x) in (&mut factor_runs).zip(&mut x_runs) {
            for ((f, x), r) in factors.iter_mut().zip(x.iter_mut()).zip(&mut rows) {
                sweep.pair::<ADJOINT>(f, x, r);
            }
            sweep.restart();
        }
        let (factors, x) = (factor_runs.into_remainder(), x_runs.into_remainder());
        for ((f, x), r) in factors.iter_mut().zip(x.iter_mut()).zip(&mut rows) {
            sweep.pair::<ADJOINT>(f, x, r);
        }
        let Sweep {
            ahead, x_prev, y, ..
        } = sweep;
        let [above_ahead, below_ahead] = ahead.to_array();
        let [x_above, x_below] = x_prev.to_array();
        let q = 1.0 / (middle.diag - middle.above * above_ahead - middle.below * below_ahead);
        let (above, below) = (middle.above * q, middle.below * q);
        self.middle = [q, above, below];
        self.middle_adjoint = if ADJOINT {
            middle.weight - (ahead * y).sum()
        } else {
            0.0
        };
        (
            middle.rhs * q - above * x_above - below * x_below,
            q * self.middle_adjoint,
        )
    }

    /// Eliminates another right-hand side, held in `x` and `middle_rhs`, with the factors
    /// of the last [`Twisted::factor_eliminate`]; returns the middle row's solution.
    /// Finish with [`Twisted::substitute`].
    #[inline(always)]
    pub fn eliminate(&self, x: &mut [Lanes], middle_rhs: f64) -> f64 {
        let factors = &self.factors[..self.layout.pairs];
        let x = &mut x[..factors.len()];
        self.eliminate_rest(factors, x, Lanes::default(), middle_rhs)
    }

    /// The elimination pair by pair over `factors` and `x`, from the previous pair's
    /// eliminated value `x_prev`, then the middle row; returns the middle row's solution.
    #[inline(always)]
    fn eliminate_rest(
        &self,
        factors: &[[Lanes; 4]],
        x: &mut [Lanes],
        mut x_prev: Lanes,
        middle_rhs: f64,
    ) -> f64 {
        for (&[q, behind, _, _], x) in factors.iter().zip(x.iter_mut()) {
            x_prev = *x * q - behind * x_prev;
            *x = x_prev;
        }
        let [q, above, below] = self.middle;
        let [x_above, x_below] = x_prev.to_array();
        middle_rhs * q - above * x_above - below * x_below
    }

    /// The factors and `x` cut to the pairs and split for the look-ahead sweeps: an even
    /// number of pairs from the ends, and the pair next to the middle that an odd count
    /// leaves over (none for an even one).
    #[inline(always)]
    fn in_twos<'a>(&'a self, x: &'a mut [Lanes]) -> (FactorsAndValues<'a>, FactorsAndValues<'a>) {
        let factors = &self.factors[..self.layout.pairs];
        let x = &mut x[..factors.len()];
        let even = factors.len() - factors.len() % 2;
        let (factors, factor_rest) = factors.split_at(even);
        let (x, x_rest) = x.split_at_mut(even);
        ((factors, x), (factor_rest, x_rest))
    }

    /// [`Twisted::eliminate`] with a two-pair look-ahead: x̂_{p+1} comes from x̂_{p−1}
    /// through the product of two pairs' ratios, so that the sweep's serial chain is a
    /// multiply and an add every two pairs instead of every pair (the products hang off
    /// it). It rounds the second pair of every two differently from [`Twisted::eliminate`],
    /// at the ulp level; it is for the orifice's slope, whose elimination waits for the
    /// whole back substitution and is waited for by the commit, so that on long grids its
    /// chain lies on the step's critical path (from 24 pairs: `orifice::step`'s
    /// `LOOKAHEAD_PAIRS`).
    #[inline(always)]
    pub fn eliminate_lookahead(&self, x: &mut [Lanes], middle_rhs: f64) -> f64 {
        let ((factors, x), (factor_rest, x_rest)) = self.in_twos(x);
        let mut x_prev = Lanes::default();
        for (f, x) in factors.chunks_exact(2).zip(x.chunks_exact_mut(2)) {
            let ([q0, behind0, _, _], [q1, behind1, _, _]) = (f[0], f[1]);
            let (t0, t1) = (x[0] * q0, x[1] * q1);
            let x0 = t0 - behind0 * x_prev;
            x_prev = (t1 - behind1 * t0) + (behind1 * behind0) * x_prev;
            x[0] = x0;
            x[1] = x_prev;
        }
        self.eliminate_rest(factor_rest, x_rest, x_prev, middle_rhs)
    }

    /// Back substitution from the middle row outwards, both halves together: turns the
    /// eliminated right-hand side in `x` into the solution, given the middle row's
    /// `x_middle`, and calls `visit(p, x_p)` for each pair as it is found (the pair next
    /// to the middle first).
    #[inline(always)]
    pub fn substitute(&self, x: &mut [Lanes], x_middle: f64, mut visit: impl FnMut(usize, Lanes)) {
        let factors = &self.factors[..self.layout.pairs];
        let x = &mut x[..factors.len()];
        let mut x_next = Lanes::splat(x_middle);
        for (p, (&[_, _, ahead, _], x)) in factors.iter().zip(x.iter_mut()).enumerate().rev() {
            x_next = *x - ahead * x_next;
            *x = x_next;
            visit(p, x_next);
        }
    }

    /// [`Twisted::substitute`] with a two-pair look-ahead: outwards from the middle, pair p's
    /// value comes from pair p+2's as x_p = (x̂_p − a_p x̂_{p+1}) + (a_p a_{p+1})·x_{p+2}, one
    /// multiply and one add in the chain every two pairs instead of two of each, x_{p+1} from
    /// x_{p+2} beside it (a pair next to the middle left over by an odd count goes first, on
    /// its own). The same solution to rounding; `visit` sees each pair once, of each two the
    /// inner one first.
    #[inline(always)]
    pub fn substitute_lookahead(
        &self,
        x: &mut [Lanes],
        x_middle: f64,
        mut visit: impl FnMut(usize, Lanes),
    ) {
        let ((factors, x), (factor_rest, x_rest)) = self.in_twos(x);
        let mut x_next = Lanes::splat(x_middle);
        if let ([[_, _, ahead, _]], [x]) = (factor_rest, x_rest) {
            x_next = *x - *ahead * x_next;
            *x = x_next;
            visit(factors.len(), x_next);
        }
        let pairs = factors.chunks_exact(2).zip(x.chunks_exact_mut(2));
        for (k, (f, x)) in pairs.enumerate().rev() {
            let (a_lo, a_hi) = (f[0][2], f[1][2]);
            let x_hi = x[1] - a_hi * x_next;
            x_next = (x[0] - a_lo * x[1]) + (a_lo * a_hi) * x_next;
            (x[0], x[1]) = (x_next, x_hi);
            visit(2 * k + 1, x_hi);
            visit(2 * k, x_next);
        }
    }

    /// [`Twisted::substitute`] after [`Twisted::factor_eliminate_adjoint`], with the
    /// adjoint's second sweep beside it (an independent chain): calls `visit(p, x_p, z_p)`,
    /// z = A⁻ᵀw for the factorisation's weights w.
    #[inline(always)]
    pub fn substitute_adjoint(
        &self,
        x: &mut [Lanes],
        x_middle: f64,
        mut visit: impl FnMut(usize, Lanes, Lanes),
    ) {
        let factors = &self.factors[..self.layout.pairs];
        let x = &mut x[..factors.len()];
        let [_, above, below] = self.middle;
        let mut x_next = Lanes::splat(x_middle);
        let (mut lambda, mut behind_next) =
            (Lanes::splat(self.middle_adjoint), Lanes::new(above, below));
        for (p, (&[q, behind, ahead, y], x)) in factors.iter().zip(x.iter_mut()).enumerate().rev() {
            x_next = *x - ahead * x_next;
            *x = x_next;
            lambda = y - behind_next * lambda;
            behind_next = behind;
            visit(p, x_next, q * lambda);
        }
    }
}

#[cfg(test)]
mod tests;
