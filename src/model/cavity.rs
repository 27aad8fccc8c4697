//! The cavity (paper Eq. 12): a perfect gas with no fluid dynamics inside, isothermal as
//! in the paper or, by choice ([`CavityProcess`]), adiabatic or polytropic.
//!
//! The state is the gas mass M and the volume V = V₀ − ΔV, ΔV the volume swept by the
//! diaphragm (w > 0 into the cavity). Density and pressure follow: ρ_c = M/V,
//! P_c = ρ_c kT. Differentiating ρ_c = M/V gives
//! dρ_c/dt = (1/V) dM/dt − (ρ_c/V) dV/dt, which is Eq. 12 with the paper's dV/dt read as
//! the rate of *swept* volume, −dV/dt here; the printed "+" is that sign convention.
//! Integrating M (conservative form) rather than ρ_c makes the discrete model conserve
//! mass to round-off: the cavity loses exactly what the orifice carries out.
//!
//! The process: isothermal P = ρ kT (the paper, the default), or polytropic
//! P = P_a (ρ/ρ_a)ⁿ with 1 ≤ n ≤ γ (n = γ adiabatic), about the ambient state, so the
//! linear sound speed is c² = nP/ρ. Which one holds depends on the cavity's thermal
//! diffusion time against the periods of the motion ([`thermal_regime`]).
//!
//! The equation of state is written once, in [`GasLaw`]; the end-of-step mass balance of a
//! coupled step, [`PressureBalance`], solves it together with the orifice's and the
//! diaphragm's dependence on the end-of-step pressure.

use crate::error::{ModelError, Result};
use crate::model::air::Air;
use crate::model::device::Warning;

/// How the cavity gas's pressure follows its density as the diaphragm and the orifice
/// change its mass and volume.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CavityProcess {
    /// P = ρ kT: heat exchange with the walls keeps the gas at ambient temperature (the
    /// paper's assumption, and the default).
    #[default]
    Isothermal,
    /// P = P_a (ρ/ρ_a)^γ: no heat exchange; `gamma` is the gas's c_p/c_v
    /// ([`crate::library::gases::GasThermo::gamma`]).
    Adiabatic {
        /// Ratio of specific heats γ ≥ 1.
        gamma: f64,
    },
    /// P = P_a (ρ/ρ_a)ⁿ with 1 ≤ n ≤ γ: partial heat exchange.
    Polytropic {
        /// Polytropic index n.
        index: f64,
        /// The gas's γ, the largest index a perfect gas can follow.
        gamma: f64,
    },
}

impl CavityProcess {
    /// The polytropic index n (1 isothermal, γ adiabatic).
    pub fn index(&self) -> f64 {
        match *self {
            CavityProcess::Isothermal => 1.0,
            CavityProcess::Adiabatic { gamma } => gamma,
            CavityProcess::Polytropic { index, .. } => index,
        }
    }

    /// Checks γ ≥ 1 (finite) and 1 ≤ n ≤ γ.
    pub fn validate(&self) -> Result<()> {
        let (index, gamma) = match *self {
            CavityProcess::Isothermal => return Ok(()),
            CavityProcess::Adiabatic { gamma } => (gamma, gamma),
            CavityProcess::Polytropic { index, gamma } => (index, gamma),
        };
        if !(gamma.is_finite() && gamma >= 1.0) {
            return Err(ModelError::InvalidParameter {
                name: "cavity_process.gamma",
                value: gamma,
                allowed: "finite and >= 1".into(),
            });
        }
        if !(index.is_finite() && (1.0..=gamma).contains(&index)) {
            return Err(ModelError::InvalidParameter {
                name: "cavity_process.index",
                value: index,
                allowed: format!("within [1, γ] = [1, {gamma}]"),
            });
        }
        Ok(())
    }
}

/// Prandtl number ν/α used for the gas's thermal diffusivity α = ν/Pr: 0.71, dry air at
/// 300 K (Incropera & DeWitt, *Fundamentals of Heat and Mass Transfer*, Table A.4); N₂ 0.72,
/// CO₂ 0.77, He 0.68 in the same tables, close enough for a regime check.
pub const PRANDTL_NUMBER: f64 = 0.71;

/// Ratio of the cavity's thermal diffusion time to a period of the motion beyond which a
/// process is taken as doubtful: the isothermal one when τ_th > this × the period (the gas
/// cannot exchange heat with the walls within a cycle), the adiabatic one when
/// τ_th < the period / this.
pub const THERMAL_REGIME_RATIO: f64 = 0.1;

/// The thermal regime check of a cavity of height `cavity_height` (m, the distance heat
/// diffuses to the nearer wall is half of it) filled with `air`, under `process`, for the
/// shortest period of the motion `period` (s; the drive's or the Helmholtz period). The
/// thermal diffusion time is τ_th = (H/2)²/α with α = ν/Pr ([`PRANDTL_NUMBER`]).
/// None when the process fits; a warning with both times otherwise.
pub fn thermal_regime(
    cavity_height: f64,
    air: &Air,
    process: CavityProcess,
    period: f64,
) -> Option<Warning> {
    let diffusivity = air.kinematic_viscosity / PRANDTL_NUMBER;
    let tau = 0.25 * cavity_height * cavity_height / diffusivity;
    let message = |what: &str| {
        format!(
            "thermal diffusion time of the cavity (H/2)²/α = {tau:.3e} s against the period {period:.3e} s: {what}"
        )
    };
    match process {
        CavityProcess::Isothermal if tau > THERMAL_REGIME_RATIO * period => Some(Warning {
            code: "cavity_not_isothermal".into(),
            message: message(
                "the gas cannot stay at wall temperature within a cycle; the isothermal cavity is doubtful (adiabatic or polytropic)",
            ),
        }),
        CavityProcess::Adiabatic { .. } if tau * THERMAL_REGIME_RATIO < period => Some(Warning {
            code: "cavity_not_adiabatic".into(),
            message: message(
                "heat reaches the walls within a cycle; the adiabatic cavity is doubtful (isothermal or polytropic)",
            ),
        }),
        _ => None,
    }
}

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

/// The cavity gas's equation of state: P = ρ kT (isothermal perfect gas) or
/// P = P_a (ρ/ρ_a)ⁿ (polytropic), with its constants precomputed (a step evaluates it
/// several times, and divisions are the slowest operations of a step). The isothermal law
/// is evaluated exactly as it always was, so isothermal results do not move by a bit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GasLaw {
    /// kT, J/kg.
    kt: f64,
    /// 1/kT, kg/J.
    inv_kt: f64,
    /// Polytropic index n (1: the isothermal branch).
    index: f64,
    /// 1/n.
    inv_index: f64,
    /// P_a, Pa.
    ambient_pressure: f64,
    /// ρ_a, kg/m³.
    ambient_density: f64,
}

impl GasLaw {
    /// The isothermal law of `air`: kT = P_a/ρ_a.
    pub fn isothermal(air: &Air) -> GasLaw {
        GasLaw::new(air, CavityProcess::Isothermal)
    }

    /// The law of `process` about the ambient state of `air`.
    pub fn new(air: &Air, process: CavityProcess) -> GasLaw {
        let kt = air.kt();
        let index = process.index();
        GasLaw {
            kt,
            inv_kt: 1.0 / kt,
            index,
            inv_index: 1.0 / index,
            ambient_pressure: air.ambient_pressure,
            ambient_density: air.ambient_density,
        }
    }

    /// True for P = ρ kT.
    #[inline(always)]
    pub fn is_isothermal(&self) -> bool {
        self.index == 1.0
    }

    /// Pressure at density `density`, Pa.
    #[inline(always)]
    pub fn pressure(&self, density: f64) -> f64 {
        if self.is_isothermal() {
            density * self.kt
        } else {
            self.ambient_pressure * (density / self.ambient_density).powf(self.index)
        }
    }

    /// Density at pressure `pressure`, kg/m³.
    #[inline(always)]
    pub fn density(&self, pressure: f64) -> f64 {
        if self.is_isothermal() {
            pressure * self.inv_kt
        } else {
            self.ambient_density * (pressure / self.ambient_pressure).powf(self.inv_index)
        }
    }

    /// dρ/dP at pressure `pressure`, kg/m³/Pa: 1/kT, or ρ/(nP).
    #[inline(always)]
    pub fn density_slope(&self, pressure: f64) -> f64 {
        if self.is_isothermal() {
            self.inv_kt
        } else {
            self.density(pressure) * self.inv_index / pressure
        }
    }

    /// Speed of sound √(dP/dρ) at the ambient state, √(n P_a/ρ_a), m/s (the isothermal
    /// one, √kT, for n = 1).
    pub fn sound_speed(&self) -> f64 {
        (self.index * self.kt).sqrt()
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
    ///
    /// A polytropic law is linearised too, ρ(x) ≈ ρ₀ + ρ₀′y (`PressureBalance::solve_polytropic`).
    #[inline(always)]
    pub fn solve(&self, law: &GasLaw) -> BalancedStep {
        if !law.is_isothermal() {
            return self.solve_polytropic(law);
        }
        let x0 = self.trial_pressure;
        let h = self.half_dt * self.orifice_area;
        // kT·M(x) = kT·(Mⁿ − Δt/2·ṁⁿ) − h·x·Ū(x) and x·V(x): with A = h·Ū₀ + V₀ and
        // B = h·Ū′ + V′, q(y) = kT·(Mⁿ − Δt/2·ṁⁿ) − (x₀ + y)(A + B·y).
        let kt_mass = law.pressure(self.mass - self.half_dt * self.mass_flow);
        let a = h * self.mean_velocity + self.volume;
        let b = h * self.mean_velocity_slope + self.volume_slope;
        let quadratic = (kt_mass - x0 * a, -(a + x0 * b), -b);
        self.root(law, quadratic, h * self.mean_velocity_slope.abs())
    }

    /// The root y of q(y) = c₀ + c₁y + c₂y² (a Newton step from 0 and one correction) and
    /// the end-of-step state at x₀ + y; the linearisation error is estimated as
    /// `error_coefficient`·y²/|c₁|.
    #[inline(always)]
    fn root(
        &self,
        law: &GasLaw,
        (c0, c1, c2): (f64, f64, f64),
        error_coefficient: f64,
    ) -> BalancedStep {
        let inv_c1 = 1.0 / c1;
        let y1 = -c0 * inv_c1;
        let y = y1 - c2 * y1 * y1 * inv_c1;
        let x = self.trial_pressure + y;
        let mean_velocity = self.mean_velocity + self.mean_velocity_slope * y;
        let mass_flow = law.density(x) * self.orifice_area * mean_velocity;
        let mass = self.mass - self.half_dt * (self.mass_flow + mass_flow);
        let volume = self.volume + self.volume_slope * y;
        BalancedStep {
            state: CavityState::new(mass, volume, law),
            pressure_change: y,
            mean_velocity,
            mass_flow,
            linearisation_error: error_coefficient * y * y * inv_c1.abs(),
        }
    }

    /// The balance under a polytropic law. The mass balance reads ρ(x)·(V(x) + h·Ū(x)) =
    /// Mⁿ − Δt/2·ṁⁿ; with ρ(x) linearised about x₀ as ρ₀ + ρ₀′y it is the quadratic
    /// q(y) = (Mⁿ − Δt/2·ṁⁿ) − (ρ₀ + ρ₀′y)(A + B·y), solved as in [`PressureBalance::solve`].
    /// Its error estimate adds to the velocity's (h·ρ₀·|Ū′|·y²/x₀, as there, now in mass)
    /// the remainder of the linear ρ(x), |ρ₀″|·y²·A/2 with ρ₀″ = ρ₀′(1/n − 1)/x₀, both mapped
    /// through 1/|c₁|; the corrector relinearises until it is below tolerance, and the end
    /// state takes its pressure from the exact law.
    fn solve_polytropic(&self, law: &GasLaw) -> BalancedStep {
        let x0 = self.trial_pressure;
        let h = self.half_dt * self.orifice_area;
        let (rho0, slope0) = (law.density(x0), law.density_slope(x0));
        let curvature = slope0 * (law.inv_index - 1.0) / x0;
        let mass_star = self.mass - self.half_dt * self.mass_flow;
        let a = h * self.mean_velocity + self.volume;
        let b = h * self.mean_velocity_slope + self.volume_slope;
        let quadratic = (mass_star - rho0 * a, -(rho0 * b + slope0 * a), -slope0 * b);
        let error_coefficient =
            h * rho0 * self.mean_velocity_slope.abs() / x0 + 0.5 * curvature.abs() * a;
        self.root(law, quadratic, error_coefficient)
    }
}
