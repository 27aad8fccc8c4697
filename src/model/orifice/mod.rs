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
//! pointwise expression in Δu). The mean's derivative comes first, from the adjoint
//! z = A⁻ᵀw of the quadrature weights, whose sweeps ride along with the factorisation and
//! the back substitution; the derivative of the profile is finished in the commit. The
//! caller then solves the scalar pressure equation and commits the profile at the
//! pressure it found ([`Orifice::commit_linearised`]), exact to second order in the
//! distance from the trial pressure. [`Orifice::trial_step`] and
//! [`Orifice::commit`] are the plain step at a given inlet state.
//!
//! The rows of the system (stencil, wall condition, compressibility terms) are written in
//! one place, `Orifice::factor_eliminate`; the wall node is not an unknown: with no slip
//! (the paper's wall, the default) it is zero, with Maxwell slip ([`slip`],
//! [`Orifice::with_slip`]) a fixed linear combination of the two nodes next to it, folded
//! into the last row's stencil.

use crate::error::{Result, require_grid, require_positive};
use crate::model::air::Air;
use crate::model::lanes::Lanes;
use crate::model::tridiagonal::Twisted;

#[cfg(test)]
mod reference;
pub mod slip;
mod step;

pub use slip::MaxwellSlip;
use step::PairStencil;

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
    /// The wall condition: `None` no slip, else Maxwell slip.
    slip: Option<MaxwellSlip>,
    /// `(c_near, c_far)` of the wall value `u_w = c_near·u_{N−2} + c_far·u_{N−3}` (zero
    /// without slip).
    wall: (f64, f64),
    /// Node radii, m (length N; the last node is the wall).
    radii: Vec<f64>,
    /// The constant part of each pair of rows of the step's system (see [`step`]).
    stencil: Vec<PairStencil>,
    /// The middle row's: Laplacian stencil times Δt/2 (lower, diagonal, upper) and
    /// quadrature weight.
    middle_stencil: [f64; 4],
    /// Committed profile u1^n at the unknowns, m/s, by pairs of rows, followed by the
    /// middle row's value in both lanes (the last pair's middle-side neighbour).
    u: Vec<Lanes>,
    /// The Δ-form system's factors.
    system: Twisted,
    /// Increment Δu of the last (trial or linearised) step by pairs of rows, m/s, and its
    /// middle row.
    delta: Vec<Lanes>,
    delta_middle: f64,
    /// Derivative of Δu with respect to the end-of-step inlet pressure, m/s/Pa, after
    /// [`Orifice::linearise`] eliminated but not yet back-substituted (the commit does
    /// that), and its middle row's value (final).
    slope: Vec<Lanes>,
    slope_middle: f64,
    mean_committed: f64,
    pending: Pending,
    /// Linearise with the oracle's algorithm (`reference`), for the tests.
    #[cfg(test)]
    reference: bool,
}

/// The step waiting for a commit.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Pending {
    None,
    /// A trial step: `delta` holds its increment.
    Trial {
        mean: f64,
    },
    /// A linearised step: `delta` holds its increment and `slope` its derivative
    /// (eliminated).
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

impl Orifice {
    /// Builds a solver at rest.
    ///
    /// `n_points` is the number of radial nodes N (axis to wall inclusive, in
    /// [[`MIN_POINTS`], [`MAX_POINTS`]]); `dt` is the time step, s. Every parameter is checked
    /// and a bad one is reported as
    /// [`ModelError::InvalidParameter`](crate::error::ModelError::InvalidParameter) named
    /// `orifice_radius`, `orifice_length`, `n_points`, `dt`, or the offending [`Air`] field.
    pub fn new(geometry: OrificeGeometry, air: Air, n_points: usize, dt: f64) -> Result<Orifice> {
        Orifice::with_slip(geometry, air, n_points, dt, None)
    }

    /// [`Orifice::new`] with a wall condition: `None` is the paper's no-slip wall (the
    /// same solver, bit for bit), `Some` Maxwell's first-order slip with the slip length
    /// ((2 − σ)/σ)·λ of `air`'s mean free path ([`slip`]); a σ outside (0, 1] is
    /// reported as `orifice_slip.accommodation`.
    pub fn with_slip(
        geometry: OrificeGeometry,
        air: Air,
        n_points: usize,
        dt: f64,
        slip: Option<MaxwellSlip>,
    ) -> Result<Orifice> {
        require_positive("orifice_radius", geometry.radius)?;
        require_positive("orifice_length", geometry.length)?;
        let n = require_grid("n_points", n_points, MIN_POINTS, MAX_POINTS)?;
        require_positive("dt", dt)?;
        air.validate()?;
        if let Some(s) = &slip {
            s.validate()?;
        }

        let (radii, rows, wall) = grid_rows(geometry, air, n, dt, slip);
        let m = rows.len();
        let system = Twisted::new(m);
        let layout = system.layout();
        let stencil = PairStencil::build(&layout, &rows);

        Ok(Orifice {
            geometry,
            air,
            dt,
            inv_dt: 1.0 / dt,
            inv_length: 1.0 / geometry.length,
            inv_ambient_density: 1.0 / air.ambient_density,
            viscosity: air.dynamic_viscosity(),
            compressible: true,
            slip,
            wall,
            radii,
            stencil,
            middle_stencil: rows[layout.middle],
            u: vec![Lanes::default(); layout.pairs + 1],
            delta: vec![Lanes::default(); layout.pairs],
            delta_middle: 0.0,
            slope: vec![Lanes::default(); layout.pairs],
            slope_middle: 0.0,
            system,
            mean_committed: 0.0,
            pending: Pending::None,
            #[cfg(test)]
            reference: false,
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

    /// Committed inlet velocity u1 at the nodes, m/s (axis first, wall last).
    pub fn profile(&self) -> Vec<f64> {
        let mut profile = vec![0.0; self.radii.len()];
        self.profile_into(&mut profile);
        profile
    }

    /// [`Orifice::profile`] written into `out` (length [`Orifice::n_points`]), without
    /// allocating: for observers that read it every step. The step keeps the profile in
    /// its solver's pair order only; gathering it here, when asked, keeps a natural-order
    /// copy out of every step (≈ 50 of its ≈ 2 600 instructions at N = 20).
    pub fn profile_into(&self, out: &mut [f64]) {
        let layout = self.system.layout();
        let m = layout.rows;
        let out = &mut out[..=m];
        for (p, u) in self.u[..layout.pairs].iter().enumerate() {
            let (top, bottom) = layout.rows_of(p);
            if let Some(j) = top {
                out[j] = u.top();
            }
            out[bottom] = u.bottom();
        }
        out[layout.middle] = self.u[layout.pairs].top();
        let (near, far) = self.wall;
        out[m] = if self.slip.is_some() {
            near * out[m - 1] + far * out[m - 2]
        } else {
            0.0
        };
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
        self.u.fill(Lanes::default());
        self.delta.fill(Lanes::default());
        self.slope.fill(Lanes::default());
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

    /// The wall condition: `None` for no slip (the default), else Maxwell slip.
    pub fn slip(&self) -> Option<MaxwellSlip> {
        self.slip
    }

    /// Wall slip length ℓ_s, m (0 without slip).
    pub fn slip_length(&self) -> f64 {
        self.slip
            .map_or(0.0, |s| s.slip_length(self.air.mean_free_path))
    }

    /// Knudsen number Kn = λ/L of Eq. (6), with L the orifice diameter as in the paper;
    /// the continuum model (no slip) holds for Kn < 0.01.
    pub fn knudsen_number(&self) -> f64 {
        self.air.mean_free_path / (2.0 * self.geometry.radius)
    }
}

/// Node radii, the constant rows (Laplacian stencil times Δt/2 with the axis and wall
/// conditions, and quadrature weight) of the N − 1 unknowns, and the slip wall's
/// coefficients (zero without slip).
fn grid_rows(
    geometry: OrificeGeometry,
    air: Air,
    n: usize,
    dt: f64,
    slip: Option<MaxwellSlip>,
) -> (Vec<f64>, Vec<[f64; 4]>, (f64, f64)) {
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

    // Laplacian stencil times Δt/2 and quadrature weight of each unknown: the wall node
    // is not one (no slip), so the last row has no upper neighbour.
    let half_dt_over_dr2 = 0.5 * dt / (dr * dr);
    let m = intervals;
    let mut rows: Vec<[f64; 4]> = (0..m)
        .map(|j| {
            let weight =
                2.0 * dr * composite_weight(j, intervals) * radii[j] / geometry.radius.powi(2);
            let (lower, diag, upper) = if j == 0 {
                // Axis: symmetric limit ∇²u = 2u''(0), with the ghost node u_{−1} = u_1.
                (0.0, -4.0, 4.0)
            } else {
                // u'' + u'/r with r_j = jΔr: the 1/r term becomes ±1/(2j) on the neighbours.
                let k = 0.5 / j as f64;
                (1.0 - k, -2.0, 1.0 + k)
            };
            let upper = if j + 1 == m { 0.0 } else { upper };
            [
                lower * half_dt_over_dr2,
                diag * half_dt_over_dr2,
                upper * half_dt_over_dr2,
                weight,
            ]
        })
        .collect();
    let wall = match slip {
        Some(s) => {
            let wall = slip::wall_coefficients(s.slip_length(air.mean_free_path), dr);
            let wall_weight = 2.0 * dr * composite_weight(intervals, intervals) / geometry.radius;
            fold_slip_wall(&mut rows, wall, wall_weight, half_dt_over_dr2);
            wall
        }
        None => (0.0, 0.0),
    };
    (radii, rows, wall)
}

/// Folds the slip wall value `u_w = c_near·u_{N−2} + c_far·u_{N−3}` into the rows: the
/// last row's upper neighbour (the wall, (1 + 1/(2j))·Δt/(2Δr²) in the no-slip stencil,
/// where it is dropped) moves onto its diagonal and lower entries, and the wall's
/// quadrature weight (`wall_weight`, 2Δr·w_{N−1}/R) onto the weights of those two nodes,
/// so the mean includes u_w.
fn fold_slip_wall(
    rows: &mut [[f64; 4]],
    (c_near, c_far): (f64, f64),
    wall_weight: f64,
    half_dt_over_dr2: f64,
) {
    let last = rows.len() - 1;
    let upper = (1.0 + 0.5 / last as f64) * half_dt_over_dr2;
    rows[last][1] += upper * c_near;
    rows[last][0] += upper * c_far;
    rows[last][3] += wall_weight * c_near;
    rows[last - 1][3] += wall_weight * c_far;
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
