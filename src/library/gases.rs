//! Working gases by name, every number with its source.
//!
//! Each entry yields the model's [`Air`] (P_a, ρ_a, ν, λ) and a [`GasThermo`]
//! (T, γ, specific gas constant R) for the cavity process, which needs γ.
//!
//! | name | T (K) | P_a (Pa) | μ (µPa·s) | ρ_a (kg/m³) | ν (mm²/s) | γ | λ (µm) | c (m/s) |
//! |---|---|---|---|---|---|---|---|---|
//! | `air` | 288.153 | 101 325 | 18.375 | 1.225 | 15.0 | 1.400 | 0.065 | 340.29 |
//! | `nitrogen` | 300 | 101 325 | 17.9 | 1.138 | 15.73 | 1.400 | 0.0661 | 353.1 |
//! | `helium` | 300 | 101 325 | 19.9 | 0.1626 | 122.4 | 5/3 | 0.1943 | 1019.1 |
//! | `carbon_dioxide` | 300 | 101 325 | 15.0 | 1.788 | 8.39 | 1.288 | 0.0442 | 270.2 |
//!
//! **Air is the paper's**: ν = 15 mm²/s, ρ_a = 1.225 kg/m³, P_a = 101 325 Pa and
//! λ = 0.065 µm, i.e. [`Air::PAPER`] bit for bit. The paper gives no temperature; the
//! perfect gas the model is (P = ρkT) fixes it once R is chosen: with the air constant
//! R = 287.05 J/(kg·K) (U.S. Standard Atmosphere 1976: R*/M₀ = 8314.32/28.9644),
//! T = P_a/(ρ_a R) = 288.153 K, the standard sea-level 288.15 K to 0.001 %; the sound speed
//! √(γP_a/ρ_a) = 340.294 m/s does not depend on that choice.
//!
//! **The other gases** are at 300 K and 1 atm, the temperature of the viscosity table
//! used (CRC Handbook of Chemistry and Physics, "Viscosity of Gases", Huber & Harvey,
//! 300 K column). Their density is the perfect gas's, ρ = P/(RT) with R = R_u/M
//! (R_u = 8.314462618 J/(mol·K), CODATA 2018, exact; M from the IUPAC standard atomic
//! weights), consistent with the model's P = ρkT (real CO₂ at 1 atm is about 0.5 %
//! denser; N₂ and He by about 0.05 % or less). Their mean free path is the kinetic
//! theory's λ = (μ/P)·√(πRT/2) (see [`kinetic_mean_free_path`]); for air the paper's
//! 0.065 µm is kept, which that formula reproduces to 0.6 %.

use super::{LibraryError, lookup};
use crate::error::{ModelError, Result, require_positive};
use crate::model::air::Air;
use std::f64::consts::PI;

/// Molar gas constant R_u, J/(mol·K) (CODATA 2018, exact in the 2019 SI).
pub const MOLAR_GAS_CONSTANT: f64 = 8.314_462_618;

/// Specific gas constant of dry air, J/(kg·K) (U.S. Standard Atmosphere 1976).
pub const AIR_GAS_CONSTANT: f64 = 287.05;

/// Thermodynamic state and constants of the gas that the cavity process needs.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GasThermo {
    /// Ambient temperature T, K.
    pub temperature: f64,
    /// Ratio of specific heats γ = c_p/c_v.
    pub gamma: f64,
    /// Specific gas constant R = R_u/M, J/(kg·K).
    pub specific_gas_constant: f64,
}

impl GasThermo {
    /// Speed of sound of the perfect gas √(γRT), m/s.
    pub fn sound_speed(&self) -> f64 {
        (self.gamma * self.specific_gas_constant * self.temperature).sqrt()
    }

    /// Checks T > 0, R > 0 and γ ≥ 1 (finite).
    pub fn validate(&self) -> Result<()> {
        require_positive("gas.temperature", self.temperature)?;
        require_positive("gas.specific_gas_constant", self.specific_gas_constant)?;
        if !(self.gamma.is_finite() && self.gamma >= 1.0) {
            return Err(ModelError::InvalidParameter {
                name: "gas.gamma",
                value: self.gamma,
                allowed: "finite and >= 1".into(),
            });
        }
        Ok(())
    }
}

/// Mean free path from the viscosity, λ = (μ/P)·√(πRT/2), m: the kinetic-theory
/// relation of a gas of hard spheres with Maxwell's mean free path, the form used to
/// define the Knudsen number in rarefied microflows (e.g. Karniadakis, Beskok & Aluru,
/// *Microflows and Nanoflows*, Springer 2005, ch. 1). The Chapman–Enskog hard-sphere
/// viscosity gives (16/5)(μ/P)√(RT/(2π)) instead, 1.9 % larger.
pub fn kinetic_mean_free_path(dynamic_viscosity: f64, pressure: f64, thermo: &GasThermo) -> f64 {
    dynamic_viscosity / pressure
        * (PI * thermo.specific_gas_constant * thermo.temperature / 2.0).sqrt()
}

/// A resolved gas: the model's properties and the thermodynamic constants.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Gas {
    /// P_a, ρ_a, ν, λ as the model uses them.
    pub air: Air,
    /// T, γ, R.
    pub thermo: GasThermo,
}

/// Relative tolerance on P_a = ρ_a R T for explicit values: a hand-rounded triple
/// (ρ = 1.2, T = 293, R = 287) is 0.4 % off, a wrong unit is orders of magnitude off.
pub const STATE_TOLERANCE: f64 = 0.01;

impl Gas {
    /// Checks every property and that the perfect-gas state P_a = ρ_a R T holds to
    /// [`STATE_TOLERANCE`].
    pub fn validate(&self) -> Result<()> {
        self.air.validate()?;
        self.thermo.validate()?;
        let implied = self.air.ambient_pressure
            / (self.air.ambient_density * self.thermo.specific_gas_constant);
        let t = self.thermo.temperature;
        if ((implied - t) / t).abs() > STATE_TOLERANCE {
            return Err(ModelError::InvalidParameter {
                name: "gas.temperature",
                value: t,
                allowed: format!(
                    "within {} % of P_a/(ρ_a R) = {} K (perfect gas)",
                    STATE_TOLERANCE * 100.0,
                    crate::format::sig(implied, 6)
                ),
            });
        }
        Ok(())
    }
}

/// How an entry's numbers are given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GasDefinition {
    /// Every property given (the paper's air).
    Given(Gas),
    /// A perfect gas from its tabulated viscosity, molar mass and γ at (T, P).
    Tabulated {
        /// Dynamic viscosity μ, Pa·s.
        dynamic_viscosity: f64,
        /// Temperature T, K.
        temperature: f64,
        /// Pressure P_a, Pa.
        pressure: f64,
        /// Molar mass M, kg/mol.
        molar_mass: f64,
        /// Ratio of specific heats γ.
        gamma: f64,
    },
}

/// One named gas of the library.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GasEntry {
    /// Canonical name (snake case), as a device file writes it.
    pub name: &'static str,
    /// Chemical formula.
    pub formula: &'static str,
    /// The numbers.
    pub definition: GasDefinition,
    /// Where every number comes from.
    pub source: &'static str,
}

impl GasEntry {
    /// The model's gas properties and thermodynamic constants.
    pub fn gas(&self) -> Gas {
        match self.definition {
            GasDefinition::Given(gas) => gas,
            GasDefinition::Tabulated {
                dynamic_viscosity,
                temperature,
                pressure,
                molar_mass,
                gamma,
            } => {
                let thermo = GasThermo {
                    temperature,
                    gamma,
                    specific_gas_constant: MOLAR_GAS_CONSTANT / molar_mass,
                };
                let density = pressure / (thermo.specific_gas_constant * temperature);
                Gas {
                    air: Air {
                        ambient_pressure: pressure,
                        ambient_density: density,
                        kinematic_viscosity: dynamic_viscosity / density,
                        mean_free_path: kinetic_mean_free_path(
                            dynamic_viscosity,
                            pressure,
                            &thermo,
                        ),
                    },
                    thermo,
                }
            }
        }
    }
}

/// Standard atmosphere, Pa.
const ATMOSPHERE: f64 = 101_325.0;

/// The library, in the order messages list it.
pub const GASES: &[GasEntry] = &[
    GasEntry {
        name: "air",
        formula: "air",
        definition: GasDefinition::Given(Gas {
            air: Air::PAPER,
            thermo: GasThermo {
                temperature: Air::PAPER.ambient_pressure
                    / (Air::PAPER.ambient_density * AIR_GAS_CONSTANT),
                gamma: 1.4,
                specific_gas_constant: AIR_GAS_CONSTANT,
            },
        }),
        source: "ν = 15 mm²/s, ρ_a = 1.225 kg/m³, P_a = 101 325 Pa, λ = 0.065 µm: the \
                 paper's (= model::air::Air::PAPER); R = 287.05 J/(kg K) (U.S. Standard \
                 Atmosphere 1976), so T = P_a/(ρ_a R) = 288.153 K; γ = 1.40 (U.S. Standard \
                 Atmosphere 1976; ideal-gas air at 300 K: 1.400, Çengel & Boles Table A-2b)",
    },
    GasEntry {
        name: "nitrogen",
        formula: "N2",
        definition: GasDefinition::Tabulated {
            dynamic_viscosity: 17.9e-6,
            temperature: 300.0,
            pressure: ATMOSPHERE,
            molar_mass: 28.0134e-3,
            gamma: 1.400,
        },
        source: "μ(300 K) = 17.9 µPa s (CRC Handbook, 'Viscosity of Gases', Huber & \
                 Harvey); M = 28.0134 g/mol (IUPAC atomic weight of N, 14.0067); \
                 γ = 1.400 (ideal gas at 300 K, Çengel & Boles, Thermodynamics, Table \
                 A-2b); ρ = P/(RT); λ from the kinetic-theory formula",
    },
    GasEntry {
        name: "helium",
        formula: "He",
        definition: GasDefinition::Tabulated {
            dynamic_viscosity: 19.9e-6,
            temperature: 300.0,
            pressure: ATMOSPHERE,
            molar_mass: 4.002602e-3,
            gamma: 5.0 / 3.0,
        },
        source: "μ(300 K) = 19.9 µPa s (CRC Handbook, 'Viscosity of Gases', Huber & \
                 Harvey; low-pressure limit, within 2 % of 1 atm); M = 4.002602 g/mol \
                 (IUPAC); γ = 5/3, the monatomic perfect gas (Çengel & Boles Table A-2: \
                 1.667); ρ = P/(RT); λ from the kinetic-theory formula",
    },
    GasEntry {
        name: "carbon_dioxide",
        formula: "CO2",
        definition: GasDefinition::Tabulated {
            dynamic_viscosity: 15.0e-6,
            temperature: 300.0,
            pressure: ATMOSPHERE,
            molar_mass: 44.0095e-3,
            gamma: 1.288,
        },
        source: "μ(300 K) = 15.0 µPa s (CRC Handbook, 'Viscosity of Gases', Huber & \
                 Harvey); M = 44.0095 g/mol (IUPAC atomic weights C 12.0107, O 15.9994); \
                 γ = 1.288 (ideal gas at 300 K, Çengel & Boles Table A-2b; real gas at \
                 1 atm ≈ 1.29); ρ = P/(RT), the perfect gas the model is (real CO2 at \
                 1 atm, 300 K is ≈ 0.5 % denser); λ from the kinetic-theory formula",
    },
];

/// Alternative spellings accepted for the canonical names.
const ALIASES: &[(&str, &str)] = &[
    ("n2", "nitrogen"),
    ("he", "helium"),
    ("co2", "carbon_dioxide"),
];

/// The entry called `name` (canonical or alias; case and `-`/`_` ignored).
pub fn gas_entry(name: &str) -> std::result::Result<&'static GasEntry, LibraryError> {
    lookup("gas", name, GASES, |e: &GasEntry| e.name, ALIASES)
}

/// A gas as a device gives it: a library name or explicit values.
#[derive(Debug, Clone, PartialEq)]
pub enum GasSpec {
    /// A name of [`GASES`].
    Named(String),
    /// Explicit properties.
    Explicit(Gas),
}

impl GasSpec {
    /// The gas, validated.
    pub fn resolve(&self) -> std::result::Result<Gas, LibraryError> {
        let gas = match self {
            GasSpec::Named(name) => gas_entry(name)?.gas(),
            GasSpec::Explicit(gas) => *gas,
        };
        gas.validate()?;
        Ok(gas)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn air_is_the_papers_bit_for_bit() {
        let air = GasSpec::Named("Air".into()).resolve().unwrap();
        assert_eq!(air.air, Air::PAPER);
        for (a, b) in [
            (air.air.ambient_pressure, Air::PAPER.ambient_pressure),
            (air.air.ambient_density, Air::PAPER.ambient_density),
            (air.air.kinematic_viscosity, Air::PAPER.kinematic_viscosity),
            (air.air.mean_free_path, Air::PAPER.mean_free_path),
        ] {
            assert_eq!(a.to_bits(), b.to_bits());
        }
        assert!(
            (air.thermo.temperature - 288.15).abs() < 0.01,
            "{}",
            air.thermo.temperature
        );
    }

    #[test]
    fn every_entry_is_a_consistent_perfect_gas() {
        for e in GASES {
            let g = e.gas();
            g.validate()
                .unwrap_or_else(|err| panic!("{}: {err}", e.name));
            let state =
                g.air.ambient_density * g.thermo.specific_gas_constant * g.thermo.temperature;
            assert!(
                (state / g.air.ambient_pressure - 1.0).abs() < 1e-12,
                "{}",
                e.name
            );
        }
    }

    #[test]
    fn unknown_gas_lists_the_library() {
        let e = gas_entry("hellium").unwrap_err().to_string();
        assert!(
            e.contains("\"carbon_dioxide\"") && e.contains("did you mean \"helium\""),
            "{e}"
        );
        assert_eq!(gas_entry("CO2").unwrap().name, "carbon_dioxide");
    }

    #[test]
    fn explicit_gas_must_be_a_consistent_state() {
        let mut gas = gas_entry("nitrogen").unwrap().gas();
        gas.thermo.temperature = 350.0;
        let e = GasSpec::Explicit(gas).resolve().unwrap_err().to_string();
        assert!(e.contains("gas.temperature") && e.contains("300"), "{e}");
        gas.thermo.temperature = 300.0;
        gas.thermo.gamma = 0.9;
        let e = GasSpec::Explicit(gas).resolve().unwrap_err().to_string();
        assert!(e.contains("gas.gamma") && e.contains(">= 1"), "{e}");
    }
}
