//! Fully developed, one-dimensional radial flow in the circular orifice (paper, "Orifice").
//!
//! The orifice is a short pipe of radius `R_o` and length `l` joining the cavity (inlet,
//! subscript 1) to the ambient air (outlet, subscript 2). With linear variations of pressure,
//! density and velocity along the pipe, the paper reduces the axisymmetric Navier–Stokes
//! equations (Eqs. 7–9) to an equation for the inlet velocity profile `u1(r, t)`, Eq. (11):
//!
//! ```text
//! ∂u1/∂t + (ρ1/ρ2 − 1)·u1²/l − u1/(2ρ2)·∂ρ1/∂t
//!     = (p1 − p2)/(l ρ1) + (μ/ρ1)·(∂²u1/∂r² + (1/r)·∂u1/∂r)
//! ```
//!
//! and gives the outlet velocity from continuity, Eq. (10):
//! `u2 = ρ1 u1/ρ2 − (l/(2ρ2))·∂ρ1/∂t`. The outlet gas is ambient (`ρ2 = ρ_a`, `p2 = P_a`).
//!
//! Discretisation (as in the paper: centred differences, Δ-form, Thomas algorithm):
//! * uniform node grid `r_j = j·R_o/(N−1)`, `j = 0..N−1`; the wall node `N−1` is held at
//!   zero (no slip) and the axis uses the symmetric limit `∇²u → 2u''(0) = 4(u_1 − u_0)/Δr²`,
//!   which builds `∂u/∂r(0) = 0` in;
//! * Crank–Nicolson in Δ-form: the right-hand side `F(u)` is linearised about `u^n`
//!   (`u² ≈ (u^n)² + 2u^n Δu`), so one tridiagonal solve per step is second-order in time;
//!   the time-dependent coefficients use the step averages of `ρ1` and `p1`, and
//!   `∂ρ1/∂t = (ρ1_new − ρ1_old)/Δt` over the step;
//! * the tridiagonal system is solved from both ends towards the middle
//!   ([`crate::model::tridiagonal`]), which halves its serial dependency chain. The
//!   constant part of the matrix (the Laplacian stencil) is built once in [`Orifice::new`]
//!   and all buffers are preallocated, so a step never allocates.
//!
//! **Coupling.** The end-of-step inlet state comes from the cavity, which needs this step's
//! mass flow: the coupled step ([`crate::model::actuator`]) solves for the end-of-step
//! cavity pressure. [`Orifice::linearise`] gives the step at a trial pressure *and* the
//! derivative of its mean velocity with respect to that pressure: the matrix is factored
//! once, and the derivative of the solution, A⁻¹(f′ − A′Δu), is one more solve with the
//! same factors (the matrix depends on the pressure only through ν, a and b, so A′Δu is a
//! pointwise expression in Δu). The caller then solves the scalar pressure equation and
//! commits the profile at the pressure it found ([`Orifice::commit_linearised`]), exact to
//! second order in the distance from the trial pressure. [`Orifice::trial_step`] and
//! [`Orifice::commit`] are the plain step at a given inlet state.
//!
//! The rows of the system (stencil, wall condition, compressibility terms) are written in
//! one place, [`Orifice::fill_system`]; the wall node is not an unknown (no slip).

use std::f64::consts::PI;

use crate::error::{Result, require_grid, require_positive};
use crate::model::air::Air;
use crate::model::tridiagonal::Twisted;

/// Smallest accepted grid: the axis node, one interior node and the wall node.
pub const MIN_POINTS: usize = 3;
/// Largest accepted grid; far beyond any useful resolution of a 1-D profile.
pub const MAX_POINTS: usize = 100_000;

/// Orifice dimensions (paper: `R_o` and `l`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OrificeGeometry {
    /// Orifice radius R_o, m.
    pub radius: f64,
    /// Orifice length l (lid thickness), m.
    pub length: f64,
}

/// Inlet (cavity-side) state at both ends of one time step; the outlet is ambient.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OrificeStepInput {
    /// Inlet pressure p1 at the start of the step, Pa.
    pub inlet_pressure_old: f64,
    /// Inlet pressure p1 at the end of the step, Pa.
    pub inlet_pressure_new: f64,
    /// Inlet density ρ1 at the start of the step, kg/m³.
    pub inlet_density_old: f64,
    /// Inlet density ρ1 at the end of the step, kg/m³.
    pub inlet_density_new: f64,
}

/// Result of one (trial) step, at the new time level.
///
/// Non-finite values mean the inputs were non-physical (e.g. a non-positive density) or the
/// step was far too large for the compressibility terms; the caller reports that as
/// [`ModelError::Diverged`](crate::error::ModelError::Diverged), since only it knows the
/// simulated time.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OrificeStepOutput {
    /// Cross-section mean of the inlet velocity, Ū1, m/s (positive out of the cavity).
    pub mean_inlet_velocity: f64,
    /// Cross-section mean of the outlet velocity from Eq. (10), Ū2, m/s.
    pub mean_outlet_velocity: f64,
    /// Mass flow leaving the cavity, ρ1_new·π R_o²·Ū1, kg/s.
    pub inlet_mass_flow: f64,
}

/// Solver for the orifice velocity profile, Eq. (11), with the outlet velocity of Eq. (10).
#[derive(Debug, Clone)]
pub struct Orifice {
    geometry: OrificeGeometry,
    air: Air,
    dt: f64,
    /// 1/Δt, 1/s.
    inv_dt: f64,
    /// 1/l, 1/m.
    inv_length: f64,
    /// 1/ρ2 = 1/ρ_a, m³/kg.
    inv_ambient_density: f64,
    /// μ, Pa·s.
    viscosity: f64,
    compressible: bool,
    /// Node radii, m (length N; the last node is the wall).
    radii: Vec<f64>,
    /// Quadrature weights giving the cross-section mean as `Σ w_j u_j` (length N).
    mean_weights: Vec<f64>,
    /// Laplacian stencil times Δt/2, per unknown (length N−1), s·m⁻²: the constant part of
    /// the Crank–Nicolson matrix; a step only rescales it by the current ν = μ/ρ̄1. The
    /// first row's lower and the last row's upper entries are zero: the axis row has no
    /// neighbour below and the wall value is fixed.
    lap_lower: Vec<f64>,
    lap_diag: Vec<f64>,
    lap_upper: Vec<f64>,
    /// Committed profile u1^n, m/s (length N, wall entry always 0).
    u: Vec<f64>,
    /// The Δ-form system of the last step and its factors.
    system: Twisted,
    /// Increment Δu of the last (trial or linearised) step, m/s (length N−1).
    delta: Vec<f64>,
    /// Derivative of Δu with respect to the end-of-step inlet pressure, m/s/Pa (length
    /// N−1); valid after [`Orifice::linearise`].
    slope: Vec<f64>,
    mean_committed: f64,
    pending: Pending,
}

/// The step waiting for a commit.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Pending {
    None,
    /// A trial step: `delta` holds its increment.
    Trial {
        mean: f64,
    },
    /// A linearised step: `delta` and `slope` hold its increment and derivative.
    Linearised {
        mean: f64,
        mean_slope: f64,
    },
}

/// A step linearised in the end-of-step inlet pressure (see [`Orifice::linearise`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OrificeLinearisation {
    /// The step at the trial inlet state.
    pub step: OrificeStepOutput,
    /// dŪ1/dp1 at the end of the step, along the given density–pressure relation, m/s/Pa.
    pub mean_inlet_velocity_slope: f64,
}

/// Scalars of one step's Δ-form system, from the step's inlet state.
#[derive(Debug, Clone, Copy)]
struct StepCoefficients {
    /// 1/ρ̄1, m³/kg (ρ̄1 the step mean of the inlet density).
    inv_rho1: f64,
    /// ∂ρ1/∂t over the step, kg/m³/s.
    drho1_dt: f64,
    /// ν = μ/ρ̄1, m²/s.
    nu: f64,
    /// Pressure-gradient source s = (p̄1 − p2)/(l ρ̄1), m/s².
    source: f64,
    /// Coefficient a of −a u² (Eq. 11's (ρ1/ρ2 − 1)/l), 1/m.
    a: f64,
    /// Coefficient b of +b u (Eq. 11's ∂ρ1/∂t/(2ρ2)), 1/s.
    b: f64,
}

impl Orifice {
    /// Builds a solver at rest.
    ///
    /// `n_points` is the number of radial nodes N (axis to wall inclusive, in
    /// [[`MIN_POINTS`], [`MAX_POINTS`]]); `dt` is the time step, s. Every parameter is checked
    /// and a bad one is reported as
    /// [`ModelError::InvalidParameter`](crate::error::ModelError::InvalidParameter) named
    /// `orifice_radius`, `orifice_length`, `n_points`, `dt`, or the offending [`Air`] field.
    pub fn new(geometry: OrificeGeometry, air: Air, n_points: usize, dt: f64) -> Result<Orifice> {
        require_positive("orifice_radius", geometry.radius)?;
        require_positive("orifice_length", geometry.length)?;
        let n = require_grid("n_points", n_points, MIN_POINTS, MAX_POINTS)?;
        require_positive("dt", dt)?;
        air.validate()?;

        let intervals = n - 1;
        let dr = geometry.radius / intervals as f64;
        let radii: Vec<f64> = (0..n)
            .map(|j| {
                if j == intervals {
                    // Exactly R, so the wall sits where the closed forms put it.
                    geometry.radius
                } else {
                    j as f64 * dr
                }
            })
            .collect();

        let mean_weights = (0..n)
            .map(|j| 2.0 * dr * composite_weight(j, intervals) * radii[j] / geometry.radius.powi(2))
            .collect();

        let half_dt_over_dr2 = 0.5 * dt / (dr * dr);
        let m = intervals;
        let mut lap_lower = vec![0.0; m];
        let mut lap_diag = vec![0.0; m];
        let mut lap_upper = vec![0.0; m];
        // Axis: symmetric limit ∇²u = 2u''(0), with the ghost node u_{−1} = u_1.
        lap_diag[0] = -4.0 * half_dt_over_dr2;
        lap_upper[0] = 4.0 * half_dt_over_dr2;
        for j in 1..m {
            // u'' + u'/r with r_j = jΔr: the 1/r term becomes ±1/(2j) on the neighbours.
            let k = 0.5 / j as f64;
            lap_lower[j] = (1.0 - k) * half_dt_over_dr2;
            lap_diag[j] = -2.0 * half_dt_over_dr2;
            lap_upper[j] = (1.0 + k) * half_dt_over_dr2;
        }
        lap_upper[m - 1] = 0.0;

        Ok(Orifice {
            geometry,
            air,
            dt,
            inv_dt: 1.0 / dt,
            inv_length: 1.0 / geometry.length,
            inv_ambient_density: 1.0 / air.ambient_density,
            viscosity: air.dynamic_viscosity(),
            compressible: true,
            radii,
            mean_weights,
            lap_lower,
            lap_diag,
            lap_upper,
            u: vec![0.0; n],
            system: Twisted::new(m),
            delta: vec![0.0; m],
            slope: vec![0.0; m],
            mean_committed: 0.0,
            pending: Pending::None,
        })
    }

    /// Switches the two compressibility terms of Eq. (11) — `(ρ1/ρ2 − 1)u1²/l` and
    /// `−u1 ∂ρ1/∂t/(2ρ2)` — on or off (default on). Off leaves the incompressible unsteady
    /// pipe flow (Womersley flow for sinusoidal forcing), for verification and sensitivity
    /// studies. Eq. (10) for the outlet velocity is continuity and always applies.
    pub fn set_compressible_terms(&mut self, on: bool) {
        self.compressible = on;
    }

    /// Whether the compressibility terms of Eq. (11) are active.
    pub fn compressible_terms(&self) -> bool {
        self.compressible
    }

    /// Advances Eq. (11) by one time step from the committed state into an internal buffer,
    /// without committing, and returns the new mean inlet and outlet (Eq. 10) velocities and
    /// the mass flow. Calling it again replaces the previous trial; it does not allocate.
    pub fn trial_step(&mut self, input: &OrificeStepInput) -> OrificeStepOutput {
        let c = self.coefficients(input);
        self.fill_system(&c);
        self.system.factor_solve(&mut self.delta);
        let mean = self.mean_after(&self.delta);
        self.pending = Pending::Trial { mean };
        self.output(input, &c, mean)
    }

    /// The step at the trial inlet state `input`, and the derivative of its mean inlet
    /// velocity with respect to the end-of-step inlet pressure when the end-of-step inlet
    /// density moves with it as dρ1/dp1 = `density_slope` (1/kT for an isothermal cavity).
    /// One factorisation, two solves. Commit with [`Orifice::commit_linearised`].
    pub fn linearise(
        &mut self,
        input: &OrificeStepInput,
        density_slope: f64,
    ) -> OrificeLinearisation {
        let c = self.coefficients(input);
        self.fill_system(&c);
        self.system.factor_solve(&mut self.delta);
        let mean = self.mean_after(&self.delta);
        self.fill_slope_rhs(&c, density_slope);
        self.system.solve(&mut self.slope);
        let mean_slope = self.weighted_sum(&self.slope);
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
        let m = self.delta.len();
        let (u, delta) = (&mut self.u[..m], &self.delta[..m]);
        match self.pending {
            Pending::None => return,
            Pending::Trial { mean } => {
                debug_assert!(pressure_change == 0.0, "a trial step has no slope");
                for (u, d) in u.iter_mut().zip(delta) {
                    *u += d;
                }
                self.mean_committed = mean;
            }
            Pending::Linearised { mean, mean_slope } => {
                let slope = &self.slope[..m];
                for ((u, d), s) in u.iter_mut().zip(delta).zip(slope) {
                    *u += d + pressure_change * s;
                }
                self.mean_committed = mean + pressure_change * mean_slope;
            }
        }
        self.pending = Pending::None;
    }

    /// Accepts the last trial step as the new committed state. Without a trial step since the
    /// last commit (or reset) it does nothing, so a doubled call cannot advance twice.
    pub fn commit(&mut self) {
        self.commit_linearised(0.0);
    }

    /// The step's scalars from its inlet state.
    #[inline(always)]
    fn coefficients(&self, input: &OrificeStepInput) -> StepCoefficients {
        let rho1 = 0.5 * (input.inlet_density_old + input.inlet_density_new);
        let inv_rho1 = 1.0 / rho1;
        let p1 = 0.5 * (input.inlet_pressure_old + input.inlet_pressure_new);
        let drho1_dt = (input.inlet_density_new - input.inlet_density_old) * self.inv_dt;
        // F(u) = −a u² + b u + s + ν ∇²u, Eq. (11) solved for ∂u1/∂t. Reciprocals are
        // precomputed: divisions are the slowest operations in a step.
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
            drho1_dt,
            nu: self.viscosity * inv_rho1,
            source: (p1 - self.air.ambient_pressure) * self.inv_length * inv_rho1,
            a,
            b,
        }
    }

    /// Writes the Δ-form system `[I − (Δt/2) J] Δu = Δt F(u^n)` of the step, where
    /// `F(u) = −a u² + b u + s + ν∇²u` is Eq. (11) solved for `∂u1/∂t` and
    /// `J = ν∇² + diag(b − 2a u^n)` its Jacobian: matrix rows into `system`, right-hand side
    /// into `delta`. The wall value `u_m` is zero at both levels, so its column drops out.
    #[inline(always)]
    fn fill_system(&mut self, c: &StepCoefficients) {
        let dt = self.dt;
        let m = self.delta.len();
        let (ll, ld, lu) = (
            &self.lap_lower[..m],
            &self.lap_diag[..m],
            &self.lap_upper[..m],
        );
        let u = &self.u[..=m];
        let (lower, diag, upper) = (
            &mut self.system.lower[..m],
            &mut self.system.diag[..m],
            &mut self.system.upper[..m],
        );
        let rhs = &mut self.delta[..m];
        let (neg_nu, two_nu) = (-c.nu, 2.0 * c.nu);
        let (source_dt, b_dt, a_dt) = (c.source * dt, c.b * dt, c.a * dt);
        // 1 − b·Δt/2, the part of the diagonal shared by all rows.
        let diag0 = 1.0 - 0.5 * dt * c.b;
        for j in 0..m {
            let uj = u[j];
            // lap_lower[0] = 0: the axis row's "lower" neighbour is never used.
            let below = if j > 0 { u[j - 1] } else { 0.0 };
            let lap = ll[j] * below + ld[j] * uj + lu[j] * u[j + 1];
            // Δt·F(u^n) = 2ν·(Δt/2)∇²u + Δt·(s + b u − a u²).
            rhs[j] = two_nu * lap + (source_dt + uj * (b_dt - a_dt * uj));
            // 1 − (Δt/2)(ν∇²|_jj + b − 2a u_j).
            diag[j] = diag0 + neg_nu * ld[j] + a_dt * uj;
            lower[j] = neg_nu * ll[j];
            upper[j] = neg_nu * lu[j];
        }
    }

    /// Writes into `slope` the right-hand side f′ − A′Δu whose solution is ∂Δu/∂p1.
    ///
    /// The matrix is A = αI + νL + aΔt·diag(u^n) (α = 1 − bΔt/2, L the stencil), so with
    /// κ = ν′/ν, A′ = κA + (α′ − κα)I + (a′ − κa)Δt·diag(u^n), and since AΔu = f,
    /// f′ − A′Δu = (f′ − κf) − (α′ − κα)Δu − (a′ − κa)Δt·u∘Δu, where the stencil terms of
    /// f′ − κf cancel: it is Δt[(s′ − κs) + (b′ − κb)u − (a′ − κa)u²], pointwise.
    #[inline(always)]
    fn fill_slope_rhs(&mut self, c: &StepCoefficients, density_slope: f64) {
        let dt = self.dt;
        // Derivatives along dp1_new = 1, dρ1_new = density_slope: ρ̄1′ = density_slope/2,
        // p̄1′ = 1/2, so κ = −ρ̄1′/ρ̄1 and s′ − κs = p̄1′/(l ρ̄1).
        let kappa = -0.5 * density_slope * c.inv_rho1;
        let source_term = 0.5 * self.inv_length * c.inv_rho1;
        let (beta_b, beta_a, alpha_term) = if self.compressible {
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
        let m = self.delta.len();
        let (u, delta, g) = (&self.u[..m], &self.delta[..m], &mut self.slope[..m]);
        let (source_dt, b_dt, a_dt) = (source_term * dt, beta_b * dt, beta_a * dt);
        for j in 0..m {
            let (uj, dj) = (u[j], delta[j]);
            g[j] = source_dt + uj * (b_dt - a_dt * (uj + dj)) - alpha_term * dj;
        }
    }

    /// Cross-section mean of the profile u^n + `increment` (the wall entry is zero).
    #[inline(always)]
    fn mean_after(&self, increment: &[f64]) -> f64 {
        let m = self.delta.len();
        let (u, w, d) = (&self.u[..m], &self.mean_weights[..m], &increment[..m]);
        // Four partial sums: one running sum would be a chain of m dependent additions.
        let mut acc = [0.0; 4];
        for ((w, u), d) in w.chunks(4).zip(u.chunks(4)).zip(d.chunks(4)) {
            for i in 0..w.len() {
                acc[i] += w[i] * (u[i] + d[i]);
            }
        }
        (acc[0] + acc[1]) + (acc[2] + acc[3])
    }

    /// Σ w_j v_j over the unknowns: the cross-section mean of an increment.
    #[inline(always)]
    fn weighted_sum(&self, v: &[f64]) -> f64 {
        let m = self.delta.len();
        let (w, v) = (&self.mean_weights[..m], &v[..m]);
        let mut acc = [0.0; 4];
        for (w, v) in w.chunks(4).zip(v.chunks(4)) {
            for i in 0..w.len() {
                acc[i] += w[i] * v[i];
            }
        }
        (acc[0] + acc[1]) + (acc[2] + acc[3])
    }

    /// Mean velocities and mass flow of a step with new mean inlet velocity `mean`.
    #[inline(always)]
    fn output(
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

    /// Committed inlet velocity u1 at the nodes, m/s (axis first, wall last).
    pub fn profile(&self) -> &[f64] {
        &self.u
    }

    /// Node radii, m (uniform, from 0 to R_o).
    pub fn radii(&self) -> &[f64] {
        &self.radii
    }

    /// Committed cross-section mean of u1, Ū1, m/s.
    pub fn mean_velocity(&self) -> f64 {
        self.mean_committed
    }

    /// Returns the flow to rest and discards any pending trial step.
    pub fn reset(&mut self) {
        self.u.fill(0.0);
        self.mean_committed = 0.0;
        self.pending = Pending::None;
    }

    /// Orifice dimensions.
    pub fn geometry(&self) -> OrificeGeometry {
        self.geometry
    }

    /// Gas properties in use.
    pub fn air(&self) -> Air {
        self.air
    }

    /// Time step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Number of radial nodes N.
    pub fn n_points(&self) -> usize {
        self.radii.len()
    }

    /// Knudsen number Kn = λ/L of Eq. (6), with L the orifice diameter as in the paper;
    /// the continuum model (no slip) holds for Kn < 0.01.
    pub fn knudsen_number(&self) -> f64 {
        self.air.mean_free_path / (2.0 * self.geometry.radius)
    }
}

/// Eq. (10): outlet velocity from the inlet velocity and the rate of change of inlet density
/// (linear in u, so it holds for cross-section means as well as pointwise).
pub fn outlet_velocity(
    inlet_velocity: f64,
    inlet_density: f64,
    outlet_density: f64,
    inlet_density_rate: f64,
    length: f64,
) -> f64 {
    inlet_density * inlet_velocity / outlet_density
        - length * inlet_density_rate / (2.0 * outlet_density)
}

/// Cross-section mean `(2/R²)∫₀ᴿ u r dr` of a profile sampled on a uniform grid from the
/// axis (`radii[0] = 0`) to the wall (`R = radii[last]`).
///
/// Composite Simpson on `u·r`, with one 3/8 panel when the interval count is odd, so a
/// parabolic (Poiseuille) profile — `u·r` cubic — is integrated exactly; the trapezoid rule
/// would be off by 0.25 % at N = 20. Returns NaN when the slices differ in length, hold fewer
/// than two points, or `R` is not positive; two points fall back to the trapezoid rule.
pub fn cross_section_mean(radii: &[f64], u: &[f64]) -> f64 {
    let n = radii.len();
    if n != u.len() || n < 2 {
        return f64::NAN;
    }
    let radius = radii[n - 1];
    if radius.is_nan() || radius <= 0.0 {
        return f64::NAN;
    }
    let intervals = n - 1;
    let dr = (radius - radii[0]) / intervals as f64;
    let integral: f64 = (0..n)
        .map(|j| composite_weight(j, intervals) * u[j] * radii[j])
        .sum();
    2.0 * dr * integral / (radius * radius)
}

/// Weight of node `j` (in units of the spacing) in the composite rule over `intervals`
/// equal intervals: Simpson 1/3 panels, with the last three intervals taken as one Simpson
/// 3/8 panel when the count is odd. Both are exact for cubics.
fn composite_weight(j: usize, intervals: usize) -> f64 {
    match intervals {
        0 => 0.0,
        1 => 0.5,
        _ => {
            let simpson_end = if intervals.is_multiple_of(2) {
                intervals
            } else {
                intervals - 3
            };
            let mut w = 0.0;
            if j <= simpson_end && simpson_end > 0 {
                w += if j == 0 || j == simpson_end {
                    1.0 / 3.0
                } else if j % 2 == 1 {
                    4.0 / 3.0
                } else {
                    2.0 / 3.0
                };
            }
            if simpson_end < intervals && j >= simpson_end {
                w += match j - simpson_end {
                    0 | 3 => 3.0 / 8.0,
                    _ => 9.0 / 8.0,
                };
            }
            w
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(n: usize, radius: f64) -> Vec<f64> {
        (0..n).map(|j| radius * j as f64 / (n - 1) as f64).collect()
    }

    #[test]
    fn weights_sum_to_the_interval_count() {
        for intervals in 1..12 {
            let total: f64 = (0..=intervals)
                .map(|j| composite_weight(j, intervals))
                .sum();
            assert!(
                (total - intervals as f64).abs() < 1e-14,
                "{intervals}: {total}"
            );
        }
    }

    #[test]
    fn mean_is_exact_for_cubic_integrands() {
        // u = 1 − r² (Poiseuille shape, mean 1/2) and u = r (mean 2/3), odd and even counts.
        for n in [3usize, 4, 5, 6, 20, 21] {
            let r = grid(n, 1.0);
            let parabola: Vec<f64> = r.iter().map(|x| 1.0 - x * x).collect();
            let linear: Vec<f64> = r.clone();
            assert!(
                (cross_section_mean(&r, &parabola) - 0.5).abs() < 1e-15,
                "n = {n}"
            );
            assert!(
                (cross_section_mean(&r, &linear) - 2.0 / 3.0).abs() < 1e-15,
                "n = {n}"
            );
        }
    }

    #[test]
    fn mean_rejects_malformed_input_without_panicking() {
        assert!(cross_section_mean(&[0.0], &[1.0]).is_nan());
        assert!(cross_section_mean(&[0.0, 1.0], &[1.0]).is_nan());
        assert!(cross_section_mean(&[0.0, 0.0], &[1.0, 1.0]).is_nan());
    }
}
