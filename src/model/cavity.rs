//! The cavity (paper Eq. 12): an isothermal perfect gas with no fluid dynamics inside.
//!
//! The state is the gas mass M and the volume V = V₀ − ΔV, ΔV the volume swept by the
//! diaphragm (w > 0 into the cavity). Density and pressure follow: ρ_c = M/V,
//! P_c = ρ_c kT. Differentiating ρ_c = M/V gives
//! dρ_c/dt = (1/V) dM/dt − (ρ_c/V) dV/dt, which is Eq. 12 with the paper's dV/dt read as
//! the rate of *swept* volume, −dV/dt here; the printed "+" is that sign convention.
//! Integrating M (conservative form) rather than ρ_c makes the discrete model conserve
//! mass to round-off: the cavity loses exactly what the orifice carries out.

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

impl CavityState {
    /// The state of mass `mass` in volume `volume` (isothermal perfect gas).
    pub fn new(mass: f64, volume: f64, air: &Air) -> CavityState {
        let density = mass / volume;
        CavityState {
            mass,
            volume,
            density,
            pressure: density * air.kt(),
        }
    }

    /// A cavity of volume `volume` at pressure `pressure`.
    pub fn at_pressure(pressure: f64, volume: f64, air: &Air) -> CavityState {
        CavityState::new(pressure / air.kt() * volume, volume, air)
    }

    /// True while the state is physical (finite, positive volume and mass).
    pub fn is_physical(&self) -> bool {
        self.mass.is_finite() && self.volume.is_finite() && self.mass > 0.0 && self.volume > 0.0
    }
}
