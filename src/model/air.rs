//! The working gas: air as the paper models it.
//!
//! Isothermal perfect gas, `P = ρ kT` (kT is the specific gas constant times the
//! temperature, J/kg), with the paper's kinematic viscosity. The dynamic viscosity
//! `μ = ρ_a ν` is held constant: viscosity of a gas barely depends on density.

use crate::error::{Result, require_positive};

/// Properties of the gas in the cavity, the orifice and outside.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Air {
    /// Ambient pressure P_a, Pa.
    pub ambient_pressure: f64,
    /// Ambient density ρ_a, kg/m³.
    pub ambient_density: f64,
    /// Kinematic viscosity ν at ambient density, m²/s.
    pub kinematic_viscosity: f64,
    /// Mean free path λ, m (Knudsen-number check, Eq. 6).
    pub mean_free_path: f64,
}

impl Air {
    /// The paper's air: ν = 15 mm²/s, P_a = 101 325 Pa, ρ_a = 1.225 kg/m³, λ = 0.065 µm.
    pub const PAPER: Air = Air {
        ambient_pressure: 101_325.0,
        ambient_density: 1.225,
        kinematic_viscosity: 15e-6,
        mean_free_path: 0.065e-6,
    };

    /// kT = P_a/ρ_a, J/kg (isothermal gas constant times temperature).
    pub fn kt(&self) -> f64 {
        self.ambient_pressure / self.ambient_density
    }

    /// Dynamic viscosity μ = ρ_a ν, Pa·s.
    pub fn dynamic_viscosity(&self) -> f64 {
        self.ambient_density * self.kinematic_viscosity
    }

    /// Checks every property is finite and positive.
    ///
    /// Every closed form of [`crate::theory`] checks its gas, and the design studies'
    /// brute-force search calls them millions of times (this was 1.6 % of a `reproduce`
    /// run): the common case, all four valid, is an inlined test; only a bad value takes
    /// the path that names it.
    #[inline]
    pub fn validate(&self) -> Result<()> {
        let valid = |x: f64| x.is_finite() && x > 0.0;
        if valid(self.ambient_pressure)
            && valid(self.ambient_density)
            && valid(self.kinematic_viscosity)
            && valid(self.mean_free_path)
        {
            return Ok(());
        }
        self.name_the_invalid()
    }

    /// The error of [`Self::validate`], naming the first invalid property.
    #[cold]
    fn name_the_invalid(&self) -> Result<()> {
        require_positive("ambient_pressure", self.ambient_pressure)?;
        require_positive("ambient_density", self.ambient_density)?;
        require_positive("kinematic_viscosity", self.kinematic_viscosity)?;
        require_positive("mean_free_path", self.mean_free_path)?;
        Ok(())
    }
}

impl Default for Air {
    fn default() -> Self {
        Air::PAPER
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::ModelError;

    #[test]
    fn validation_names_the_first_invalid_property() {
        assert!(Air::PAPER.validate().is_ok());
        type Field = fn(&mut Air) -> &mut f64;
        let fields: [(&str, Field); 4] = [
            ("ambient_pressure", |a| &mut a.ambient_pressure),
            ("ambient_density", |a| &mut a.ambient_density),
            ("kinematic_viscosity", |a| &mut a.kinematic_viscosity),
            ("mean_free_path", |a| &mut a.mean_free_path),
        ];
        for (field, value_of) in fields {
            for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
                let mut air = Air::PAPER;
                *value_of(&mut air) = bad;
                match air.validate() {
                    Err(ModelError::InvalidParameter { name, .. }) => assert_eq!(name, field),
                    other => panic!("{field} = {bad}: {other:?}"),
                }
            }
        }
    }
}
