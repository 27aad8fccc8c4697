//! One time step of the orifice: the Δ-form Crank–Nicolson system of Eq. (11), its
//! solution, and its derivative with respect to the end-of-step inlet pressure.
//!
//! The system `[I − (Δt/2) J] Δu = Δt F(u^n)`, where `F(u) = −a u² + b u + s + ν∇²u` is
//! Eq. (11) solved for `∂u1/∂t` and `J = ν∇² + diag(b − 2a u^n)` its Jacobian, is solved
//! divided by ν: its off-diagonal entries are then the constant stencil (precomputed with
//! their products, see [`PairStencil`]), and only the diagonal and the right-hand side are
//! formed in a step. The rows (stencil, axis and wall conditions, compressibility terms)
//! are written in one place, [`Orifice::factor_eliminate`]; the wall node is not an
//! unknown: zero with no slip, and with Maxwell slip a fixed combination of its two
//! neighbours already folded into the stencil ([`super::slip`]).

use std::f64::consts::PI;

use super::{Orifice, OrificeLinearisation, OrificeStepInput, OrificeStepOutput, Pending};
use crate::model::lanes::Lanes;
use crate::model::tridiagonal::{MiddleRow, PairLayout, PairRows};

/// Pairs of rows from which the slope's elimination runs with a two-pair look-ahead
/// ([`Twisted::eliminate_lookahead`](crate::model::tridiagonal::Twisted::eliminate_lookahead)).
/// That sweep waits for the whole back substitution and the commit waits for it; on short
/// grids it finishes under the pressure balance that runs beside it, and the look-ahead's
/// extra products only cost. The threshold is where llvm-mca's Zen 3 model
/// (`tools/step_cycles.py`) has the two cross: +6 % at N_o = 20, even at 40, −3 % at 50,
/// −5 % at 80, −8 % at 320. Timed (best blocks in quiet spells, 2026-12-25): 0.2234 against
/// 0.2222 µs at N = 20 (so not used there), −4.7 % at 80 (0.6650 → 0.6342 µs), −5.8 % at
/// 320 (2.581 → 2.431 µs).
/// From here on the slope rounds differently at the ulp level; its effect on the committed
/// profile is (P − P_pred)·∂Δu/∂p, ~10⁻⁷ of u, so the final states of 2·10⁴ Crook steps
/// at N = 80 are the same to the bit and at 320 move by 2e-12 relative.
///
/// From the same size the commit's slope back substitution runs with the look-ahead too
/// ([`Twisted::substitute_lookahead`](crate::model::tridiagonal::Twisted::substitute_lookahead)):
/// the next step's factorisation starts at the ends, which that sweep reaches last. The model
/// put it slower (1 932 against 1 912 cycles at N = 80); timed (best blocks and medians of the
/// probe's quiet runs, 2026-12-25) it was 1.6–2.2 % faster at 80 (0.6136 → 0.6035 µs,
/// 0.6302 → 0.6162 µs) and 3.7 % at 320 (2.3212 → 2.2359 µs, medians 2.411 → 2.329 µs), for
/// 162 more instructions at 80. The final state of 2·10⁴ Crook steps at N = 80 is again the
/// same to the bit; at 320 Ū moves by 1.1e-12 relative.
const LOOKAHEAD_PAIRS: usize = 24;

/// The constant part of a pair of rows (one per lane, see [`PairLayout`]): the Laplacian
/// stencil times Δt/2 towards the end of the matrix (negated: the matrix's entry), on the
/// diagonal, and towards the middle (negated), s·m⁻²; the product of this pair's end
/// entry with the previous pair's middle entry (the elimination's off-diagonal product,
/// constant for the ν-scaled system); the quadrature weights of the cross-section mean;
/// 1 for a row, 0 for the padding row, whose stencil and weight are zero and whose
/// right-hand sides are multiplied by this, so that it stays the decoupled zero row it is.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct PairStencil {
    neg_toward_end: Lanes,
    diag: Lanes,
    neg_toward_middle: Lanes,
    coupling: Lanes,
    pub(super) weight: Lanes,
    pub(super) active: Lanes,
}

impl PairStencil {
    /// The pairs of `rows` ((lower, diagonal, upper, weight) of each unknown, natural
    /// order): the top lane's end neighbour is the row below it, the bottom lane's the row
    /// above.
    pub(super) fn build(layout: &PairLayout, rows: &[[f64; 4]]) -> Vec<PairStencil> {
        let mut pairs: Vec<PairStencil> = (0..layout.pairs)
            .map(|p| {
                let (top, bottom) = layout.rows_of(p);
                let [tl, td, tu, tw] = top.map_or([0.0; 4], |j| rows[j]);
                let [bl, bd, bu, bw] = rows[bottom];
                PairStencil {
                    neg_toward_end: Lanes::new(-tl, -bu),
                    diag: Lanes::new(td, bd),
                    neg_toward_middle: Lanes::new(-tu, -bl),
                    coupling: Lanes::default(),
                    weight: Lanes::new(tw, bw),
                    active: Lanes::new(if top.is_some() { 1.0 } else { 0.0 }, 1.0),
                }
            })
            .collect();
        for p in 1..pairs.len() {
            pairs[p].coupling = pairs[p].neg_toward_end * pairs[p - 1].neg_toward_middle;
        }
        pairs
    }
}

/// The rows of a step's system, pair by pair (see [`Orifice::factor_eliminate`]).
struct StepRows<'a> {
    /// Each pair's stencil with the profile from the second pair on (ending with the
    /// middle row's value): each pair's middle-side neighbours. One zip of two slices, so
    /// that a pair costs one end-of-rows test.
    stencil_next_u: std::iter::Zip<std::slice::Iter<'a, PairStencil>, std::slice::Iter<'a, Lanes>>,
    /// Δt·s/ν, Δt·b/ν, Δt·a/ν and (1 − bΔt/2)/ν.
    source_dt: Lanes,
    b_dt: Lanes,
    a_dt: Lanes,
    diag0: Lanes,
    /// The last pair's end-side neighbours and own values: both lanes slide along their
    /// rows, a pair's own values being the previous pair's middle-side neighbours. Beyond
    /// the ends are the axis ghost and the wall, both zero.
    u_end: Lanes,
    u_self: Lanes,
}

impl StepRows<'_> {
    /// Diagonal and right-hand side of rows with stencil `[−end, diag, −middle]` and
    /// values `[u_end, u, u_middle]`. The off-diagonal entries come negated, as the matrix
    /// has them (no negation per step), and the Laplacian subtracts their products: the
    /// same sum as end·u_end + diag·u + middle·u_middle bit for bit, since x − (−y)·z is
    /// x + y·z exactly.
    #[inline(always)]
    fn row(
        &self,
        [neg_end, diag, neg_middle]: [Lanes; 3],
        [u_end, u, u_mid]: [Lanes; 3],
    ) -> (Lanes, Lanes) {
        let lap = diag * u - neg_end * u_end - neg_middle * u_mid;
        let a_u = self.a_dt * u;
        (
            self.diag0 + a_u - diag,
            (lap + lap) + (self.source_dt + u * (self.b_dt - a_u)),
        )
    }
}

impl Iterator for StepRows<'_> {
    type Item = PairRows;

    /// The top lane's padding row, if any, has a zero stencil and its right-hand side is
    /// zeroed, so its Δu is zero.
    #[inline(always)]
    fn next(&mut self) -> Option<PairRows> {
        let (s, &u_mid) = self.stencil_next_u.next()?;
        let (diag, rhs) = self.row(
            [s.neg_toward_end, s.diag, s.neg_toward_middle],
            [self.u_end, self.u_self, u_mid],
        );
        (self.u_end, self.u_self) = (self.u_self, u_mid);
        Some(PairRows {
            toward_end: s.neg_toward_end,
            diag,
            toward_middle: s.neg_toward_middle,
            coupling: s.coupling,
            rhs: s.active * rhs,
            weight: s.weight,
        })
    }
}

/// Scalars of one step's Δ-form system, from the step's inlet state.
#[derive(Debug, Clone, Copy)]
pub(super) struct StepCoefficients {
    /// 1/ρ̄1, m³/kg (ρ̄1 the step mean of the inlet density).
    inv_rho1: f64,
    /// 1/ν = ρ̄1/μ, s/m², the scale of the rows.
    inv_nu: f64,
    /// ∂ρ1/∂t over the step, kg/m³/s.
    drho1_dt: f64,
    /// Pressure-gradient source s = (p̄1 − p2)/(l ρ̄1), m/s².
    source: f64,
    /// Coefficient a of −a u² (Eq. 11's (ρ1/ρ2 − 1)/l), 1/m.
    a: f64,
    /// Coefficient b of +b u (Eq. 11's ∂ρ1/∂t/(2ρ2)), 1/s.
    b: f64,
}

/// Scalars of the derivative's right-hand side, divided by ν like the rows:
/// `Δt(s′ − κs) + u·Δt(b′ − κb) − Δt(a′ − κa)·u(u + Δu) − (α′ − κα)Δu`.
#[derive(Debug, Clone, Copy)]
pub(super) struct SlopeTerms {
    source_dt: f64,
    b_dt: f64,
    a_dt: f64,
    alpha: f64,
}

impl SlopeTerms {
    /// The derivative's right-hand side at rows with values `u` and increments `delta`.
    #[inline(always)]
    pub(super) fn rhs(&self, u: Lanes, delta: Lanes) -> Lanes {
        Lanes::splat(self.source_dt) + u * (Lanes::splat(self.b_dt) - self.a_dt * (u + delta))
            - self.alpha * delta
    }
}

impl Orifice {
    /// Advances Eq. (11) by one time step from the committed state into an internal buffer,
    /// without committing, and returns the new mean inlet and outlet (Eq. 10) velocities and
    /// the mass flow. Calling it again replaces the previous trial; it does not allocate.
    pub fn trial_step(&mut self, input: &OrificeStepInput) -> OrificeStepOutput {
        let c = self.coefficients(input);
        let (x_mid, _) = self.factor_eliminate::<false>(&c);
        // Cut to the factors' length, so that the visits' indices need no checks.
        let pairs = self.system.layout().pairs;
        let (stencil, u) = (&self.stencil[..pairs], &self.u[..=pairs]);
        let mut mean = Lanes::default();
        self.system.substitute(&mut self.delta, x_mid, |p, delta| {
            mean = mean + stencil[p].weight * (u[p] + delta);
        });
        self.delta_middle = x_mid;
        let mean = mean.sum() + self.middle_mean(x_mid);
        self.pending = Pending::Trial { mean };
        self.output(input, &c, mean)
    }

    /// The step at the trial inlet state `input`, and the derivative of its mean inlet
    /// velocity with respect to the end-of-step inlet pressure when the end-of-step inlet
    /// density moves with it as dρ1/dp1 = `density_slope` (1/kT for an isothermal cavity).
    /// One factorisation and one back substitution give both; the derivative of the
    /// profile, which only the commit needs, is eliminated here and back-substituted by
    /// [`Orifice::commit_linearised`].
    ///
    /// The derivative of the solution is A⁻¹(f′ − A′Δu). The matrix is
    /// A = αI + νL + aΔt·diag(u^n) (α = 1 − bΔt/2, L the stencil), so with κ = ν′/ν,
    /// A′ = κA + (α′ − κα)I + (a′ − κa)Δt·diag(u^n), and since AΔu = f,
    /// f′ − A′Δu = (f′ − κf) − (α′ − κα)Δu − (a′ − κa)Δt·u∘Δu, where the stencil terms of
    /// f′ − κf cancel: it is Δt[(s′ − κs) + (b′ − κb)u − (a′ − κa)u²], pointwise. It is
    /// formed during the back substitution, as each Δu_j is found. The mean's derivative
    /// wᵀA⁻¹(f′ − A′Δu) (w the quadrature weights) is zᵀ(f′ − A′Δu) with z = A⁻ᵀw, which
    /// does not depend on Δu: its two sweeps run beside the factorisation and the back
    /// substitution ([`Twisted::factor_eliminate_adjoint`]), so the pressure balance waits
    /// for no second solve. (It differs from wᵀ of the solved derivative at round-off;
    /// `reference::linearise` keeps that algorithm as the tests' oracle.)
    ///
    /// [`Twisted::factor_eliminate_adjoint`]: crate::model::tridiagonal::Twisted::factor_eliminate_adjoint
    pub fn linearise(
        &mut self,
        input: &OrificeStepInput,
        density_slope: f64,
    ) -> OrificeLinearisation {
        self.linearise_with(input, density_slope, || {})
    }

    /// [`Orifice::linearise`], calling `between` after the factorisation and before the
    /// back substitution: independent work placed there overlaps both.
    #[inline(always)]
    pub fn linearise_with(
        &mut self,
        input: &OrificeStepInput,
        density_slope: f64,
        between: impl FnOnce(),
    ) -> OrificeLinearisation {
        #[cfg(test)]
        if self.reference {
            between();
            return self.linearise_reference(input, density_slope);
        }
        let c = self.coefficients(input);
        let (x_mid, z_mid) = self.factor_eliminate::<true>(&c);
        between();
        let d = self.slope_terms(&c, density_slope);
        // All cut to the factors' length, so that the visits' indices need no checks.
        let pairs = self.system.layout().pairs;
        let (stencil, u) = (&self.stencil[..pairs], &self.u[..=pairs]);
        let slope = &mut self.slope[..pairs];
        let mut mean = Lanes::default();
        let mut mean_slope = Lanes::default();
        self.system
            .substitute_adjoint(&mut self.delta, x_mid, |p, delta, z| {
                let (s, u) = (&stencil[p], u[p]);
                mean = mean + s.weight * (u + delta);
                let g = s.active * d.rhs(u, delta);
                slope[p] = g;
                mean_slope = mean_slope + z * g;
            });
        self.delta_middle = x_mid;
        let slope_mid_rhs = d.rhs(u[pairs], Lanes::splat(x_mid)).top();
        // Independent of the balance that waits for `mean_slope`, so the two overlap; on
        // long grids its chain outlasts the balance, and the look-ahead halves it.
        self.slope_middle = if pairs >= LOOKAHEAD_PAIRS {
            self.system.eliminate_lookahead(slope, slope_mid_rhs)
        } else {
            self.system.eliminate(slope, slope_mid_rhs)
        };
        let mean = mean.sum() + self.middle_mean(x_mid);
        let mean_slope = mean_slope.sum() + z_mid * slope_mid_rhs;
        self.pending = Pending::Linearised { mean, mean_slope };
        OrificeLinearisation {
            step: self.output(input, &c, mean),
            mean_inlet_velocity_slope: mean_slope,
        }
    }

    /// Accepts the last linearised step at an end-of-step inlet pressure `pressure_change`
    /// (Pa) from the trial one: u ← u + Δu + `pressure_change`·∂Δu/∂p1. The committed mean
    /// is the linearised one, Ū1 + `pressure_change`·dŪ1/dp1, the value the caller's mass
    /// balance used. After a plain [`Orifice::trial_step`] only a zero change is meaningful
    /// (any other is ignored); without a pending step it does nothing.
    pub fn commit_linearised(&mut self, pressure_change: f64) {
        let (change, mean) = match self.pending {
            Pending::None => return,
            Pending::Trial { mean } => {
                debug_assert!(pressure_change == 0.0, "a trial step has no slope");
                (0.0, mean)
            }
            Pending::Linearised { mean, mean_slope } => {
                (pressure_change, mean + pressure_change * mean_slope)
            }
        };
        let pairs = self.system.layout().pairs;
        let (u, u_middle) = self.u.split_at_mut(pairs);
        // Both cut to `pairs`, so that the indices below need no checks.
        let (u, delta) = (&mut u[..pairs], &self.delta[..pairs]);
        // A padding row's Δu and slope are zero, so its value stays zero.
        let mut write = |p: usize, slope: Lanes| {
            let u = &mut u[p];
            *u = *u + (delta[p] + change * slope);
        };
        if matches!(self.pending, Pending::Linearised { .. }) {
            // The slope's back substitution, fused with the update.
            if pairs >= LOOKAHEAD_PAIRS {
                self.system
                    .substitute_lookahead(&mut self.slope, self.slope_middle, write);
            } else {
                self.system
                    .substitute(&mut self.slope, self.slope_middle, write);
            }
        } else {
            (0..pairs).for_each(|p| write(p, Lanes::default()));
        }
        let u_middle = &mut u_middle[0];
        *u_middle = *u_middle + Lanes::splat(self.delta_middle + change * self.slope_middle);
        self.mean_committed = mean;
        self.pending = Pending::None;
    }

    /// Accepts the last trial step as the new committed state. Without a trial step since the
    /// last commit (or reset) it does nothing, so a doubled call cannot advance twice.
    pub fn commit(&mut self) {
        self.commit_linearised(0.0);
    }

    /// The middle row's share of the mean of u^n + Δu.
    pub(super) fn middle_mean(&self, delta: f64) -> f64 {
        self.middle_stencil[3] * (self.u[self.stencil.len()].top() + delta)
    }

    /// The step's scalars from its inlet state.
    #[inline(always)]
    pub(super) fn coefficients(&self, input: &OrificeStepInput) -> StepCoefficients {
        let rho1 = 0.5 * (input.inlet_density_old + input.inlet_density_new);
        let inv_rho1 = 1.0 / rho1;
        let p1 = 0.5 * (input.inlet_pressure_old + input.inlet_pressure_new);
        let drho1_dt = (input.inlet_density_new - input.inlet_density_old) * self.inv_dt;
        let (a, b) = if self.compressible {
            (
                // (ρ1 − ρ2)/ρ2 rather than ρ1/ρ2 − 1: exactly zero when the densities agree.
                (rho1 - self.air.ambient_density) * self.inv_ambient_density * self.inv_length,
                0.5 * drho1_dt * self.inv_ambient_density,
            )
        } else {
            (0.0, 0.0)
        };
        StepCoefficients {
            inv_rho1,
            inv_nu: rho1 / self.viscosity,
            drho1_dt,
            source: (p1 - self.air.ambient_pressure) * self.inv_length * inv_rho1,
            a,
            b,
        }
    }

    /// Factors the step's system divided by ν and eliminates its right-hand side into
    /// `delta`, building each pair of rows as it goes; returns the middle row's Δu.
    ///
    /// Row j, with L the stencil times Δt/2: lower −L_j,j−1, upper −L_j,j+1, diagonal
    /// (1 − bΔt/2 + aΔt u_j)/ν − L_jj (that is (1 − (Δt/2)(ν∇²|_jj + b − 2a u_j))/ν), and
    /// right-hand side Δt·F(u^n)/ν = 2(Lu)_j + Δt(s + b u_j − a u_j²)/ν. The axis row's
    /// lower entry and the last row's upper entry are zero: the axis ghost and the fixed
    /// wall value drop out (a slip wall is already in the last row's stencil).
    /// With `ADJOINT` also the first sweep of z = A⁻ᵀw (w the quadrature weights), and the
    /// second value returned is the middle row's z; else it is zero.
    #[inline(always)]
    pub(super) fn factor_eliminate<const ADJOINT: bool>(
        &mut self,
        c: &StepCoefficients,
    ) -> (f64, f64) {
        let dt = self.dt;
        let (stencil, u) = (&self.stencil[..], &self.u[..]);
        let scaled = |x: f64| Lanes::splat(x * c.inv_nu);
        let rows = StepRows {
            stencil_next_u: stencil.iter().zip(&u[1..]),
            source_dt: scaled(c.source * dt),
            b_dt: scaled(c.b * dt),
            a_dt: scaled(c.a * dt),
            diag0: scaled(1.0 - 0.5 * dt * c.b),
            u_end: Lanes::default(),
            u_self: u[0],
        };
        // The middle row k: its neighbours k−1 and k+1 are the last pair's lanes.
        let [ll, ld, lu, _] = self.middle_stencil;
        let (around, uk) = (u[stencil.len() - 1], u[stencil.len()].top());
        let (diag, rhs) = rows.row(
            [Lanes::splat(-ll), Lanes::splat(ld), Lanes::splat(-lu)],
            [
                Lanes::splat(around.top()),
                Lanes::splat(uk),
                Lanes::splat(around.bottom()),
            ],
        );
        let middle = MiddleRow {
            above: -ll,
            diag: diag.top(),
            below: -lu,
            rhs: rhs.top(),
            weight: self.middle_stencil[3],
        };
        if ADJOINT {
            self.system
                .factor_eliminate_adjoint(&mut self.delta, rows, middle)
        } else {
            #[cfg(test)]
            if self.reference {
                let system = &mut self.system;
                return (
                    system.factor_eliminate_continued_fraction(&mut self.delta, rows, middle),
                    0.0,
                );
            }
            (
                self.system.factor_eliminate(&mut self.delta, rows, middle),
                0.0,
            )
        }
    }

    /// The scalars of the right-hand side f′ − A′Δu (see [`Orifice::linearise`]) along
    /// dp1_new = 1, dρ1_new = `density_slope`: ρ̄1′ = density_slope/2 and p̄1′ = 1/2, so
    /// κ = −ρ̄1′/ρ̄1 and s′ − κs = p̄1′/(l ρ̄1); all divided by ν like the rows.
    #[inline(always)]
    pub(super) fn slope_terms(&self, c: &StepCoefficients, density_slope: f64) -> SlopeTerms {
        let dt = self.dt;
        let kappa = -0.5 * density_slope * c.inv_rho1;
        let source = 0.5 * self.inv_length * c.inv_rho1;
        let (beta_b, beta_a, alpha) = if self.compressible {
            let b_slope = 0.5 * density_slope * self.inv_dt * self.inv_ambient_density;
            let a_slope = 0.5 * density_slope * self.inv_ambient_density * self.inv_length;
            let alpha = 1.0 - 0.5 * dt * c.b;
            (
                b_slope - kappa * c.b,
                a_slope - kappa * c.a,
                -0.5 * dt * b_slope - kappa * alpha,
            )
        } else {
            (0.0, 0.0, -kappa)
        };
        SlopeTerms {
            source_dt: source * dt * c.inv_nu,
            b_dt: beta_b * dt * c.inv_nu,
            a_dt: beta_a * dt * c.inv_nu,
            alpha: alpha * c.inv_nu,
        }
    }

    /// Mean velocities and mass flow of a step with new mean inlet velocity `mean`.
    #[inline(always)]
    pub(super) fn output(
        &self,
        input: &OrificeStepInput,
        c: &StepCoefficients,
        mean: f64,
    ) -> OrificeStepOutput {
        let rho1_new = input.inlet_density_new;
        let area = PI * self.geometry.radius * self.geometry.radius;
        OrificeStepOutput {
            mean_inlet_velocity: mean,
            // Eq. (10) with the precomputed 1/ρ2 (same expression as `outlet_velocity`).
            mean_outlet_velocity: (rho1_new * mean - 0.5 * self.geometry.length * c.drho1_dt)
                * self.inv_ambient_density,
            inlet_mass_flow: rho1_new * area * mean,
        }
    }
}
