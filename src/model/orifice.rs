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
//! * the tridiagonal system is solved by the Thomas algorithm run from both ends towards
//!   the middle, which halves its serial dependency chain (≈ 0.1 µs per step at N = 20).
//!   The constant part of the matrix (the Laplacian stencil) is built once in
//!   [`Orifice::new`] and all buffers are preallocated, so a step never allocates.
//!
//! The cavity model couples to this one by a predictor–corrector, so a step is split into
//! [`Orifice::trial_step`] (repeatable, from the committed state) and [`Orifice::commit`].

use std::f64::consts::PI;

use crate::error::{Result, require_grid, require_positive};
use crate::model::air::Air;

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
    /// last row's upper entry is zero because the wall value is fixed.
    lap_lower: Vec<f64>,
    lap_diag: Vec<f64>,
    lap_upper: Vec<f64>,
    /// `lap_lower[j]·lap_upper[j−1]` (length N, zero at both ends): the off-diagonal product
    /// the elimination needs, so a row's pivot costs one multiply-subtract and a division.
    lap_product: Vec<f64>,
    /// Committed profile u1^n, m/s (length N, wall entry always 0).
    u: Vec<f64>,
    /// Profile of the last trial step, m/s (length N).
    u_trial: Vec<f64>,
    /// Thomas-algorithm scratch: modified upper diagonal and right-hand side.
    c_prime: Vec<f64>,
    d_prime: Vec<f64>,
    mean_committed: f64,
    mean_trial: f64,
    trial_pending: bool,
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
        let mut lap_product = vec![0.0; m + 1];
        for j in 1..m {
            lap_product[j] = lap_lower[j] * lap_upper[j - 1];
        }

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
            lap_product,
            u: vec![0.0; n],
            u_trial: vec![0.0; n],
            c_prime: vec![0.0; m],
            d_prime: vec![0.0; m],
            mean_committed: 0.0,
            mean_trial: 0.0,
            trial_pending: false,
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
        let dt = self.dt;
        let half_dt = 0.5 * dt;
        let p2 = self.air.ambient_pressure;
        let inv_length = self.inv_length;
        let inv_rho2 = self.inv_ambient_density;

        let rho1 = 0.5 * (input.inlet_density_old + input.inlet_density_new);
        let inv_rho1 = 1.0 / rho1;
        let p1 = 0.5 * (input.inlet_pressure_old + input.inlet_pressure_new);
        let drho1_dt = (input.inlet_density_new - input.inlet_density_old) * self.inv_dt;

        // F(u) = −a u² + b u + s + ν ∇²u, Eq. (11) solved for ∂u1/∂t. Reciprocals are
        // precomputed: divisions are the slowest operations in a step.
        let nu = self.viscosity * inv_rho1;
        let s = (p1 - p2) * inv_length * inv_rho1;
        let (a, b) = if self.compressible {
            (
                // (ρ1 − ρ2)/ρ2 rather than ρ1/ρ2 − 1: exactly zero when the densities agree.
                (rho1 - self.air.ambient_density) * inv_rho2 * inv_length,
                0.5 * drho1_dt * inv_rho2,
            )
        } else {
            (0.0, 0.0)
        };

        let m = self.lap_diag.len();
        let ll = &self.lap_lower[..m];
        let ld = &self.lap_diag[..m];
        let lu = &self.lap_upper[..m];
        let lp = &self.lap_product[..=m];
        let u = &self.u[..=m];
        let cp = &mut self.c_prime[..m];
        let dp = &mut self.d_prime[..m];
        let nu2 = nu * nu;

        let coeffs = RowCoefficients {
            neg_nu: -nu,
            two_nu: 2.0 * nu,
            source_dt: s * dt,
            b_dt: b * dt,
            a_dt: a * dt,
            diag0: 1.0 - half_dt * b,
        };
        let row = |j: usize| coeffs.row(ll, ld, lu, u, j);

        // Thomas algorithm run from both ends towards the middle row k (a "twisted"
        // factorisation): the same arithmetic as the one-way sweep, but the two halves form
        // independent dependency chains that the CPU overlaps, and each row's serial chain
        // is one multiply-subtract plus one division. Rows above k are eliminated downwards
        // (x_j = d'_j − c'_j x_{j+1}), rows below k upwards (x_j = e'_j − a'_j x_{j−1});
        // both store into c_prime/d_prime at their own indices.
        let k = (m - 1) / 2;
        let (mut q_top, mut d_top) = (0.0, 0.0); // 1/pivot and d' of the last top row
        let (mut q_bot, mut e_bot) = (0.0, 0.0); // 1/pivot and e' of the last bottom row
        for i in 0..k {
            let j = i;
            let (lower, diag, upper, rhs) = row(j);
            let q = 1.0 / (diag - nu2 * lp[j] * q_top);
            cp[j] = upper * q;
            d_top = (rhs - lower * d_top) * q;
            dp[j] = d_top;
            q_top = q;

            let j = m - 1 - i;
            let (lower, diag, upper, rhs) = row(j);
            let q = 1.0 / (diag - nu2 * lp[j + 1] * q_bot);
            cp[j] = lower * q;
            e_bot = (rhs - upper * e_bot) * q;
            dp[j] = e_bot;
            q_bot = q;
        }
        // With an even row count the bottom half has one row more.
        for j in (k + 1..m - k).rev() {
            let (lower, diag, upper, rhs) = row(j);
            let q = 1.0 / (diag - nu2 * lp[j + 1] * q_bot);
            cp[j] = lower * q;
            e_bot = (rhs - upper * e_bot) * q;
            dp[j] = e_bot;
            q_bot = q;
        }

        // Middle row: substitute both neighbours' elimination relations. k + 1 < m always
        // holds; with m = 2 there is no row above (k = 0), whose zeroed state then
        // contributes nothing (and lap_lower[0] = 0 anyway).
        let (lower, diag, upper, rhs) = row(k);
        let c_above = if k > 0 { cp[k - 1] } else { 0.0 };
        let a_below = cp[k + 1];
        let x_mid =
            (rhs - lower * d_top - upper * e_bot) / (diag - lower * c_above - upper * a_below);

        // Back substitution outwards from the middle, accumulating the cross-section mean.
        let ut = &mut self.u_trial[..=m];
        let w = &self.mean_weights[..=m];
        ut[m] = 0.0;
        let v = u[k] + x_mid;
        ut[k] = v;
        let mut mean_top = w[k] * v;
        let mut mean_bot = 0.0;
        let (mut x_top, mut x_bot) = (x_mid, x_mid);
        for i in 1..=k {
            let j = k - i;
            x_top = dp[j] - cp[j] * x_top;
            let v = u[j] + x_top;
            ut[j] = v;
            mean_top += w[j] * v;

            let j = k + i;
            x_bot = dp[j] - cp[j] * x_bot;
            let v = u[j] + x_bot;
            ut[j] = v;
            mean_bot += w[j] * v;
        }
        for j in 2 * k + 1..m {
            x_bot = dp[j] - cp[j] * x_bot;
            let v = u[j] + x_bot;
            ut[j] = v;
            mean_bot += w[j] * v;
        }
        let mean = mean_top + mean_bot;
        self.mean_trial = mean;
        self.trial_pending = true;

        let rho1_new = input.inlet_density_new;
        let area = PI * self.geometry.radius * self.geometry.radius;
        OrificeStepOutput {
            mean_inlet_velocity: mean,
            // Eq. (10) with the precomputed 1/ρ2 (same expression as `outlet_velocity`).
            mean_outlet_velocity: (rho1_new * mean - 0.5 * self.geometry.length * drho1_dt)
                * inv_rho2,
            inlet_mass_flow: rho1_new * area * mean,
        }
    }

    /// Accepts the last trial step as the new committed state. Without a trial step since the
    /// last commit (or reset) it does nothing, so a doubled call cannot advance twice.
    pub fn commit(&mut self) {
        if self.trial_pending {
            std::mem::swap(&mut self.u, &mut self.u_trial);
            self.mean_committed = self.mean_trial;
            self.trial_pending = false;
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
        self.u_trial.fill(0.0);
        self.mean_committed = 0.0;
        self.mean_trial = 0.0;
        self.trial_pending = false;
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

/// Per-step scalars of the Δ-form system `[I − (Δt/2) J] Δu = Δt F(u^n)`, where
/// `F(u) = −a u² + b u + s + ν∇²u` is Eq. (11) solved for `∂u1/∂t` and
/// `J = ν∇² + diag(b − 2a u^n)` its Jacobian; folded so each row needs few operations.
struct RowCoefficients {
    /// −ν.
    neg_nu: f64,
    /// 2ν (the stencil already carries Δt/2).
    two_nu: f64,
    /// s·Δt.
    source_dt: f64,
    /// b·Δt.
    b_dt: f64,
    /// a·Δt.
    a_dt: f64,
    /// 1 − b·Δt/2, the part of the diagonal shared by all rows.
    diag0: f64,
}

impl RowCoefficients {
    /// Row `j`: (lower, diagonal, upper, right-hand side). The wall value `u_m` is zero at
    /// both levels, so its column drops out; `lap_lower[0] = 0`, so the clamped `u[j − 1]`
    /// at `j = 0` is never used. Forced inline: as a call it spills the solver state.
    #[inline(always)]
    fn row(&self, ll: &[f64], ld: &[f64], lu: &[f64], u: &[f64], j: usize) -> (f64, f64, f64, f64) {
        let uj = u[j];
        let lap = ll[j] * u[j.saturating_sub(1)] + ld[j] * uj + lu[j] * u[j + 1];
        // Δt·F(u^n) = 2ν·(Δt/2)∇²u + Δt·(s + b u − a u²).
        let rhs = self.two_nu * lap + (self.source_dt + uj * (self.b_dt - self.a_dt * uj));
        // 1 − (Δt/2)(ν∇²|_jj + b − 2a u_j).
        let diag = self.diag0 + self.neg_nu * ld[j] + self.a_dt * uj;
        (self.neg_nu * ll[j], diag, self.neg_nu * lu[j], rhs)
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
