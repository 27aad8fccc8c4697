//! The cavity (paper Eq. 12): an isothermal perfect gas with no fluid dynamics inside.
//!
//! The state is the gas mass M and the volume V = V₀ − ΔV, ΔV the volume swept by the
//! diaphragm (w > 0 into the cavity). Density and pressure follow: ρ_c = M/V,
//! P_c = ρ_c kT. Differentiating ρ_c = M/V gives
//! dρ_c/dt = (1/V) dM/dt − (ρ_c/V) dV/dt, which is Eq. 12 with the paper's dV/dt read as
//! the rate of *swept* volume, −dV/dt here; the printed "+" is that sign convention.
//! Integrating M (conservative form) rather than ρ_c makes the discrete model conserve
//! mass to round-off: the cavity loses exactly what the orifice carries out.
//!
//! The equation of state is written once, in [`GasLaw`]; the end-of-step mass balance of a
//! coupled step, [`PressureBalance`], solves it together with the orifice's and the
//! diaphragm's dependence on the end-of-step pressure.

use crate::model::air::Air;

/// Instantaneous cavity state.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CavityState {
    /// Gas mass M, kg.
    pub mass: f64,
    /// Volume V, m³.
    pub volume: f64,
    /// Density ρ_c = M/V, kg/m³.
    pub density: f64,
    /// Pressure P_c = ρ_c kT, Pa.
    pub pressure: f64,
}

/// The cavity gas's equation of state, P = ρ kT (isothermal perfect gas), with its
/// constants precomputed (a step evaluates it several times, and divisions are the
/// slowest operations of a step).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GasLaw {
    /// kT, J/kg.
    kt: f64,
    /// 1/kT, kg/J.
    inv_kt: f64,
}

impl GasLaw {
    /// The isothermal law of `air`: kT = P_a/ρ_a.
    pub fn isothermal(air: &Air) -> GasLaw {
        let kt = air.kt();
        GasLaw {
            kt,
            inv_kt: 1.0 / kt,
        }
    }

    /// Pressure at density `density`, Pa.
    #[inline(always)]
    pub fn pressure(&self, density: f64) -> f64 {
        density * self.kt
    }

    /// Density at pressure `pressure`, kg/m³.
    #[inline(always)]
    pub fn density(&self, pressure: f64) -> f64 {
        pressure * self.inv_kt
    }

    /// dρ/dP at pressure `pressure`, kg/m³/Pa.
    #[inline(always)]
    pub fn density_slope(&self, _pressure: f64) -> f64 {
        self.inv_kt
    }

    /// Speed of sound √(dP/dρ), m/s (the isothermal one, √kT).
    pub fn sound_speed(&self) -> f64 {
        self.kt.sqrt()
    }
}

impl CavityState {
    /// The state of mass `mass` in volume `volume`.
    #[inline(always)]
    pub fn new(mass: f64, volume: f64, law: &GasLaw) -> CavityState {
        let density = mass / volume;
        CavityState {
            mass,
            volume,
            density,
            pressure: law.pressure(density),
        }
    }

    /// A cavity of volume `volume` at pressure `pressure`.
    pub fn at_pressure(pressure: f64, volume: f64, law: &GasLaw) -> CavityState {
        CavityState::new(law.density(pressure) * volume, volume, law)
    }

    /// True while the state is physical (finite, positive volume and mass).
    pub fn is_physical(&self) -> bool {
        self.mass.is_finite() && self.volume.is_finite() && self.mass > 0.0 && self.volume > 0.0
    }
}

/// The end-of-step balance of a coupled step as a function of the end-of-step cavity
/// pressure x, about a trial pressure x₀: the cavity volume and the orifice's mean inlet
/// velocity are affine in x (exactly for the volume, to second order for the velocity),
///
/// ```text
/// V(x) = V₀ + V′·(x − x₀),   Ū(x) = Ū₀ + Ū′·(x − x₀),   ṁ(x) = ρ(x)·A_o·Ū(x),
/// M(x) = Mⁿ − Δt/2·(ṁⁿ + ṁ(x)),
/// ```
///
/// and the end-of-step state is the x with P(M(x)/V(x)) = x.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PressureBalance {
    /// Trial pressure x₀, Pa.
    pub trial_pressure: f64,
    /// V₀: cavity volume at the trial pressure, m³.
    pub volume: f64,
    /// V′ = dV/dx, m³/Pa.
    pub volume_slope: f64,
    /// Ū₀: mean inlet velocity at the trial pressure, m/s.
    pub mean_velocity: f64,
    /// Ū′ = dŪ/dx, m/s/Pa.
    pub mean_velocity_slope: f64,
    /// Mⁿ, kg.
    pub mass: f64,
    /// ṁⁿ, kg/s.
    pub mass_flow: f64,
    /// Δt/2, s.
    pub half_dt: f64,
    /// Orifice cross-section A_o, m².
    pub orifice_area: f64,
}

/// The solution of a [`PressureBalance`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BalancedStep {
    /// The end-of-step state (its pressure is x up to round-off).
    pub state: CavityState,
    /// x − x₀, Pa.
    pub pressure_change: f64,
    /// Ū(x), m/s.
    pub mean_velocity: f64,
    /// ṁ(x), kg/s.
    pub mass_flow: f64,
    /// Estimated error of x from the linearisation of Ū, Pa (see [`PressureBalance::solve`]).
    pub linearisation_error: f64,
}

impl PressureBalance {
    /// Solves the balance. With the isothermal equation of state, kT·ρ(x) = x and
    /// kT·M(x) = x·V(x) is a quadratic q(y) = c₀ + c₁y + c₂y² in y = x − x₀ whose quadratic
    /// term is tiny (a product of two small changes): a Newton step from y = 0 and one
    /// correction by q(y₁) = c₂y₁² give its root to round-off with a single division.
    /// (Another equation of state makes this a scalar Newton iteration on the same
    /// residual.)
    ///
    /// The orifice step depends on x through the inlet density and pressure, on the scale
    /// of the absolute pressure, so the remainder of the linear Ū(x) is about
    /// |Ū′·y|·|y|/x; mapped through dx/dŪ = h·x/|c₁| it gives the error estimate
    /// h·|Ū′|·y²/|c₁| (h = Δt/2·A_o). Forcing wrong trial pressures 3–3000 Pa off on the
    /// Crook and g = 1 µm devices, the true error (the next linearisation's change) was
    /// 0.2–0.3 of this estimate, and quadratic in y as it should be.
    #[inline(always)]
    pub fn solve(&self, law: &GasLaw) -> BalancedStep {
        let x0 = self.trial_pressure;
        let h = self.half_dt * self.orifice_area;
        // kT·M(x) = kT·(Mⁿ − Δt/2·ṁⁿ) − h·x·Ū(x) and x·V(x): with A = h·Ū₀ + V₀ and
        // B = h·Ū′ + V′, q(y) = kT·(Mⁿ − Δt/2·ṁⁿ) − (x₀ + y)(A + B·y).
        let kt_mass = law.pressure(self.mass - self.half_dt * self.mass_flow);
        let a = h * self.mean_velocity + self.volume;
        let b = h * self.mean_velocity_slope + self.volume_slope;
        let (c0, c1, c2) = (kt_mass - x0 * a, -(a + x0 * b), -b);
        let inv_c1 = 1.0 / c1;
        let y1 = -c0 * inv_c1;
        let y = y1 - c2 * y1 * y1 * inv_c1;
        let x = x0 + y;
        let mean_velocity = self.mean_velocity + self.mean_velocity_slope * y;
        let mass_flow = law.density(x) * self.orifice_area * mean_velocity;
        let mass = self.mass - self.half_dt * (self.mass_flow + mass_flow);
        let volume = self.volume + self.volume_slope * y;
        BalancedStep {
            state: CavityState::new(mass, volume, law),
            pressure_change: y,
            mean_velocity,
            mass_flow,
            linearisation_error: h * self.mean_velocity_slope.abs() * y * y * inv_c1.abs(),
        }
    }
}
