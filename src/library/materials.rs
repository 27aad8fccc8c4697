//! Diaphragm and piezoceramic materials by name, every number with its source.
//!
//! Each entry gives the isotropic elastic constants the plate model uses (E, ν, ρ as a
//! [`Material`]) and, for a piezoceramic, [`PiezoProperties`]: |d31|, the free and
//! (where the source gives it) clamped relative permittivity ε₃₃ᵀ/ε₀ and ε₃₃ˢ/ε₀, and
//! the dielectric loss tangent tan δ (1 kHz, low field, as datasheets quote it).
//!
//! | name | E (GPa) | ν | ρ (kg/m³) | \|d31\| (pm/V) | ε₃₃ᵀ/ε₀ | ε₃₃ˢ/ε₀ | tan δ |
//! |---|---|---|---|---|---|---|---|
//! | `brass` | 110 | 0.35 | 8520 | | | | |
//! | `stainless_steel_304` | 193 | 0.29 | 8000 | | | | |
//! | `silicon` | 162.7 (VRH) | 0.223 (VRH) | 2329 | | | | |
//! | `aluminium` (6061-T6) | 68.9 | 0.33 | 2700 | | | | |
//! | `nickel` | 200 | 0.31 | 8908 | | | | |
//! | `polyimide` (Kapton HN) | 2.5 | 0.34 | 1420 | | | | |
//! | `pzt_5a` | 63 | 0.30 | 7600 | 171 | 1700 | 830 | 0.020 |
//! | `pzt_5h` | 60.6 | 0.290 | 7500 | 274 | 3400 | 1470 | 0.020 |
//! | `pzt_4` | 81.3 | 0.329 | 7500 | 123 | 1300 | 635 | 0.004 |
//!
//! Brass and PZT-5A are the paper's (Crook et al.'s device): their elastic constants
//! are [`CROOK_DIAPHRAGM`] and [`CROOK_PZT`] themselves and PZT-5A's d31 is
//! [`PZT5A_D31`], so a device built from the names reproduces the paper's numbers bit
//! for bit.
//!
//! **Piezoceramics' isotropic constants.** A poled ceramic is transversely isotropic;
//! the plate model needs the in-plane (1–2) behaviour at constant field, so
//! E = 1/s₁₁ᴱ and ν = −s₁₂ᴱ/s₁₁ᴱ where the source gives compliances.
//!
//! **Silicon** is cubic. The entry is the Voigt–Reuss–Hill average of the single-crystal
//! stiffnesses c₁₁ = 165.7, c₁₂ = 63.9, c₄₄ = 79.6 GPa that Hopcroft, Nix & Kenny
//! ("What is the Young's modulus of silicon?", J. Microelectromech. Syst. 19(2),
//! 229–238, 2010) recommend: the isotropic polycrystal (polysilicon) value, and an
//! orientation average for a single-crystal diaphragm, whose in-plane E runs from
//! 130 GPa along ⟨100⟩ to 169 GPa along ⟨110⟩ (the same c_ij give both; a test checks
//! it). For a (100) wafer diaphragm give explicit values if that spread matters.

use super::{LibraryError, lookup};
use crate::error::{ModelError, Result, require_non_negative};
use crate::model::device::{CROOK_DIAPHRAGM, CROOK_PZT, PZT5A_D31};
use crate::model::laminate::Material;

/// The electrical and electromechanical constants of a piezoceramic.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PiezoProperties {
    /// Magnitude of the transverse piezoelectric coefficient |d31|, m/V.
    pub d31: f64,
    /// Free (constant-stress) relative permittivity ε₃₃ᵀ/ε₀.
    pub relative_permittivity_free: f64,
    /// Clamped (constant-strain) relative permittivity ε₃₃ˢ/ε₀, where the source gives it.
    pub relative_permittivity_clamped: Option<f64>,
    /// Dielectric loss tangent tan δ.
    pub loss_tangent: f64,
}

impl PiezoProperties {
    /// Checks d31 ≥ 0, ε₃₃ᵀ/ε₀ ≥ 1, 1 ≤ ε₃₃ˢ/ε₀ ≤ ε₃₃ᵀ/ε₀ (clamping removes the
    /// piezoelectric contribution, so it can only lower the permittivity) and
    /// 0 ≤ tan δ < 1.
    pub fn validate(&self) -> Result<()> {
        require_non_negative("piezo.d31", self.d31)?;
        let free = self.relative_permittivity_free;
        if !(free.is_finite() && free >= 1.0) {
            return Err(invalid("piezo.relative_permittivity_free", free, ">= 1"));
        }
        if let Some(clamped) = self.relative_permittivity_clamped
            && !(clamped.is_finite() && (1.0..=free).contains(&clamped))
        {
            return Err(invalid(
                "piezo.relative_permittivity_clamped",
                clamped,
                &format!("in [1, relative_permittivity_free = {free}]"),
            ));
        }
        let tan = self.loss_tangent;
        if !(tan.is_finite() && (0.0..1.0).contains(&tan)) {
            return Err(invalid("piezo.loss_tangent", tan, "in [0, 1)"));
        }
        Ok(())
    }
}

fn invalid(name: &'static str, value: f64, allowed: &str) -> ModelError {
    ModelError::InvalidParameter {
        name,
        value,
        allowed: allowed.into(),
    }
}

/// One named material of the library.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaterialEntry {
    /// Canonical name (snake case), as a device file writes it.
    pub name: &'static str,
    /// What it is (grade, temper, state).
    pub description: &'static str,
    /// Isotropic elastic constants for the plate model.
    pub material: Material,
    /// Piezoelectric constants; `None` for a passive material.
    pub piezo: Option<PiezoProperties>,
    /// Where every number comes from, and where sources disagree, which was chosen.
    pub source: &'static str,
}

/// Isotropic E and ν of a cubic crystal's random polycrystal: Hill's mean of the
/// Voigt and Reuss bounds of the shear modulus, with the (bound-free) bulk modulus
/// K = (c₁₁ + 2c₁₂)/3 (Hill, Proc. Phys. Soc. A 65, 349, 1952).
pub const fn cubic_voigt_reuss_hill(c11: f64, c12: f64, c44: f64) -> (f64, f64) {
    let bulk = (c11 + 2.0 * c12) / 3.0;
    let shear_voigt = (c11 - c12 + 3.0 * c44) / 5.0;
    let shear_reuss = 5.0 * (c11 - c12) * c44 / (4.0 * c44 + 3.0 * (c11 - c12));
    let shear = 0.5 * (shear_voigt + shear_reuss);
    let youngs = 9.0 * bulk * shear / (3.0 * bulk + shear);
    let poisson = (3.0 * bulk - 2.0 * shear) / (2.0 * (3.0 * bulk + shear));
    (youngs, poisson)
}

/// Silicon's single-crystal stiffness c₁₁, Pa (Hopcroft, Nix & Kenny 2010, after Hall 1967).
pub const SILICON_C11: f64 = 165.7e9;
/// Silicon's single-crystal stiffness c₁₂, Pa (same source).
pub const SILICON_C12: f64 = 63.9e9;
/// Silicon's single-crystal stiffness c₄₄, Pa (same source).
pub const SILICON_C44: f64 = 79.6e9;
/// Silicon's density, kg/m³ (CRC Handbook of Chemistry and Physics, 2.329 g/cm³).
pub const SILICON_DENSITY: f64 = 2329.0;

const SILICON_VRH: (f64, f64) = cubic_voigt_reuss_hill(SILICON_C11, SILICON_C12, SILICON_C44);

/// E = 1/s₁₁ᴱ, ν = −s₁₂ᴱ/s₁₁ᴱ from short-circuit compliances (m²/N).
const fn from_compliances(s11: f64, s12: f64, density: f64) -> Material {
    Material {
        youngs_modulus: 1.0 / s11,
        poisson_ratio: -s12 / s11,
        density,
    }
}

/// The library, in the order messages list it.
pub const MATERIALS: &[MaterialEntry] = &[
    MaterialEntry {
        name: "brass",
        description: "brass diaphragm of Crook et al.'s actuator (the paper's)",
        material: CROOK_DIAPHRAGM,
        piezo: None,
        source: "Lockerby & Carpenter (the paper), Model Validation: E_d = 110 GPa, \
                 ν_d = 0.35, ρ_d = 8520 kg/m³ (= model::device::CROOK_DIAPHRAGM)",
    },
    MaterialEntry {
        name: "stainless_steel_304",
        description: "AISI 304 (UNS S30400) austenitic stainless steel, annealed",
        material: Material {
            youngs_modulus: 193e9,
            poisson_ratio: 0.29,
            density: 8000.0,
        },
        piezo: None,
        source: "MatWeb, 'AISI Type 304 Stainless Steel': density 8.00 g/cc, modulus of \
                 elasticity 193–200 GPa, Poisson's ratio 0.29. E is the lower end of the \
                 range, the single value most supplier sheets quote (193 GPa); \
                 makeitfrom.com gives 200 GPa and 7.9 g/cm³ (3.6 % and 1.3 % apart)",
    },
    MaterialEntry {
        name: "silicon",
        description: "silicon, isotropic Voigt–Reuss–Hill average of the cubic crystal",
        material: Material {
            youngs_modulus: SILICON_VRH.0,
            poisson_ratio: SILICON_VRH.1,
            density: SILICON_DENSITY,
        },
        piezo: None,
        source: "Voigt–Reuss–Hill average (Hill 1952) of c11 = 165.7, c12 = 63.9, \
                 c44 = 79.6 GPa from Hopcroft, Nix & Kenny, 'What is the Young's modulus \
                 of silicon?', J. MEMS 19(2):229–238, 2010 (E = 162.7 GPa, ν = 0.223); \
                 ρ = 2329 kg/m³ (CRC Handbook). Exact for untextured polysilicon; an \
                 orientation average for a single-crystal diaphragm (in-plane E from \
                 130 GPa along <100> to 169 GPa along <110>)",
    },
    MaterialEntry {
        name: "aluminium",
        description: "aluminium alloy 6061-T6",
        material: Material {
            youngs_modulus: 68.9e9,
            poisson_ratio: 0.33,
            density: 2700.0,
        },
        piezo: None,
        source: "MatWeb, 'Aluminum 6061-T6; 6061-T651' (Aluminum Association typical \
                 values): density 2.70 g/cc, modulus of elasticity 68.9 GPa (mean of \
                 tension and compression), Poisson's ratio 0.33 (MatWeb: 'estimated from \
                 trends in similar Al alloys')",
    },
    MaterialEntry {
        name: "nickel",
        description: "nickel, polycrystalline, room temperature",
        material: Material {
            youngs_modulus: 200e9,
            poisson_ratio: 0.31,
            density: 8908.0,
        },
        piezo: None,
        source: "CRC Handbook of Chemistry and Physics (elastic properties of the \
                 elements): E = 200 GPa, ν = 0.31; density 8.908 g/cm³ at 20 °C. \
                 Electroformed (MEMS) nickel depends on the bath and anneal: give \
                 explicit values for it",
    },
    MaterialEntry {
        name: "polyimide",
        description: "polyimide film, DuPont Kapton HN, 23 °C",
        material: Material {
            youngs_modulus: 2.5e9,
            poisson_ratio: 0.34,
            density: 1420.0,
        },
        piezo: None,
        source: "DuPont Kapton HN technical data sheet, Table 1 (23 °C): tensile modulus \
                 2.5 GPa (ASTM D-882-91, Method A), density 1.42 g/cc (ASTM D-1505-90); \
                 DuPont Kapton general properties: Poisson's ratio 0.34 (mean of three \
                 samples elongated 5, 7 and 10 %)",
    },
    MaterialEntry {
        name: "pzt_5a",
        description: "soft PZT, Navy Type II (the paper's PZT)",
        material: CROOK_PZT,
        piezo: Some(PiezoProperties {
            d31: PZT5A_D31,
            relative_permittivity_free: 1700.0,
            relative_permittivity_clamped: Some(830.0),
            loss_tangent: 0.02,
        }),
        source: "E_p = 63 GPa, ν_p = 0.3, ρ_p = 7600 kg/m³: the paper's (= \
                 model::device::CROOK_PZT), which are APC 850's (Navy II) datasheet \
                 values Y11E = 6.3e10 N/m², ρ = 7.6 g/cm³; |d31| = 171 pC/N \
                 (model::device::PZT5A_D31, Jaffe, Cook & Jaffe 1971); ε33T/ε0 = 1700 \
                 (Erturk & Inman, Piezoelectric Energy Harvesting, Wiley 2011, App. E, \
                 Table E.1); ε33S/ε0 = 830 (Berlincourt, Krueger & Near, Morgan Electro \
                 Ceramics TP-226); tan δ = 0.020 at 1 kHz, low field (Sensor Technology \
                 SP-5A; APC 850: ≤ 2.0 %). Sources disagree on E and ρ: Erturk & Inman \
                 give 1/s11E = 61.0 GPa and 7750 kg/m³; the paper's are kept",
    },
    MaterialEntry {
        name: "pzt_5h",
        description: "very soft PZT, Navy Type VI",
        material: from_compliances(16.5e-12, -4.78e-12, 7500.0),
        piezo: Some(PiezoProperties {
            d31: 274e-12,
            relative_permittivity_free: 3400.0,
            relative_permittivity_clamped: Some(1470.0),
            loss_tangent: 0.02,
        }),
        source: "Erturk & Inman, Piezoelectric Energy Harvesting, Wiley 2011, App. E, \
                 Table E.1 (after Berlincourt et al.): s11E = 16.5 and s12E = -4.78 pm²/N \
                 (E = 1/s11E = 60.6 GPa, ν = -s12E/s11E = 0.290), d31 = -274 pm/V, \
                 ε33T/ε0 = 3400, ρ = 7500 kg/m³; ε33S/ε0 = 1470 (Berlincourt, Krueger & \
                 Near, Morgan TP-226); tan δ = 0.020 at 1 kHz (Sensor Technology SP-5H; \
                 APC 855: ≤ 2.5 %). Datasheets of equivalent ceramics agree within 4 %: \
                 APC 855 K = 3300, -d31 = 276 pC/N, Y11E = 59 GPa, ρ = 7.6 g/cm³; CTS \
                 3203STD K = 3250, d31 = -275 pC/N",
    },
    MaterialEntry {
        name: "pzt_4",
        description: "hard PZT, Navy Type I",
        material: from_compliances(12.3e-12, -4.05e-12, 7500.0),
        piezo: Some(PiezoProperties {
            d31: 123e-12,
            relative_permittivity_free: 1300.0,
            relative_permittivity_clamped: Some(635.0),
            loss_tangent: 0.004,
        }),
        source: "Berlincourt, Krueger & Near, Morgan Electro Ceramics TP-226 (also Jaffe, \
                 Cook & Jaffe 1971): s11E = 12.3 and s12E = -4.05 pm²/N (E = 81.3 GPa, \
                 ν = 0.329), d31 = -123 pm/V, ε33T/ε0 = 1300, ε33S/ε0 = 635, \
                 tan δ = 0.004, ρ = 7500 kg/m³. Cross-check APC 840 (Navy I): K = 1275, \
                 -d31 = 125 pC/N, Y11E = 80 GPa, ρ = 7.6 g/cm³ (within 2 %), \
                 tan δ = 0.6 % (a guaranteed upper value; Sensor Technology SP-4: 0.004)",
    },
];

/// Alternative spellings accepted for the canonical names.
const ALIASES: &[(&str, &str)] = &[
    ("aluminum", "aluminium"),
    ("al6061", "aluminium"),
    ("ss304", "stainless_steel_304"),
    ("stainless_304", "stainless_steel_304"),
    ("kapton", "polyimide"),
    ("kapton_hn", "polyimide"),
    ("si", "silicon"),
    ("ni", "nickel"),
];

fn canonical(entry: &MaterialEntry) -> &'static str {
    entry.name
}

/// The entry called `name` (canonical or alias; case and `-`/`_` ignored).
pub fn material(name: &str) -> std::result::Result<&'static MaterialEntry, LibraryError> {
    lookup("material", name, MATERIALS, canonical, ALIASES)
}

/// The piezoceramic called `name`: its elastic constants and piezoelectric properties.
/// A passive material's name is an error listing the piezoceramics.
pub fn piezoceramic(name: &str) -> std::result::Result<(Material, PiezoProperties), LibraryError> {
    let ceramics: Vec<MaterialEntry> = MATERIALS
        .iter()
        .filter(|e| e.piezo.is_some())
        .copied()
        .collect();
    let entry = lookup("piezoceramic", name, &ceramics, canonical, &[])?;
    let piezo = entry.piezo.expect("filtered to piezoceramics");
    Ok((entry.material, piezo))
}

/// A material as a device gives it: a library name or explicit constants.
#[derive(Debug, Clone, PartialEq)]
pub enum MaterialSpec {
    /// A name of [`MATERIALS`].
    Named(String),
    /// Explicit E, ν, ρ.
    Explicit(Material),
}

impl MaterialSpec {
    /// The elastic constants, validated; `role` names the layer in errors
    /// (`"diaphragm"` or `"piezo"`).
    pub fn resolve(&self, role: &'static str) -> std::result::Result<Material, LibraryError> {
        let m = match self {
            MaterialSpec::Named(name) => material(name)?.material,
            MaterialSpec::Explicit(m) => *m,
        };
        m.validate(role)?;
        Ok(m)
    }
}

/// A piezoceramic as a device gives it: a library name or explicit constants.
#[derive(Debug, Clone, PartialEq)]
pub enum PiezoSpec {
    /// A piezoceramic name of [`MATERIALS`].
    Named(String),
    /// Explicit elastic and piezoelectric constants.
    Explicit {
        /// E, ν, ρ.
        material: Material,
        /// d31, permittivities, loss tangent.
        piezo: PiezoProperties,
    },
}

impl PiezoSpec {
    /// The elastic and piezoelectric constants, validated.
    pub fn resolve(&self) -> std::result::Result<(Material, PiezoProperties), LibraryError> {
        let (m, p) = match self {
            PiezoSpec::Named(name) => piezoceramic(name)?,
            PiezoSpec::Explicit { material, piezo } => (*material, *piezo),
        };
        m.validate("piezo")?;
        p.validate()?;
        Ok((m, p))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_entry_is_physical_and_sourced() {
        for e in MATERIALS {
            e.material
                .validate("diaphragm")
                .unwrap_or_else(|err| panic!("{}: {err}", e.name));
            if let Some(p) = e.piezo {
                p.validate()
                    .unwrap_or_else(|err| panic!("{}: {err}", e.name));
            }
            assert!(e.source.len() > 40, "{} has no real source", e.name);
        }
    }

    #[test]
    fn paper_materials_are_the_model_constants_bit_for_bit() {
        assert_eq!(material("brass").unwrap().material, CROOK_DIAPHRAGM);
        let (m, p) = piezoceramic("PZT-5A").unwrap();
        assert_eq!(m, CROOK_PZT);
        assert_eq!(p.d31.to_bits(), PZT5A_D31.to_bits());
    }

    #[test]
    fn unknown_names_list_the_library_and_the_nearest() {
        let e = material("stainles_steel").unwrap_err().to_string();
        assert!(
            e.contains("\"brass\"") && e.contains("did you mean \"stainless_steel_304\""),
            "{e}"
        );
        let e = piezoceramic("brass").unwrap_err().to_string();
        assert!(
            e.contains("unknown piezoceramic") && e.contains("\"pzt_5h\""),
            "{e}"
        );
        assert!(!e.contains("\"nickel\""), "{e}");
        assert_eq!(material("Aluminum").unwrap().name, "aluminium");
    }

    #[test]
    fn explicit_values_are_validated() {
        let bad = MaterialSpec::Explicit(Material {
            youngs_modulus: 1e9,
            poisson_ratio: 0.5,
            density: 1000.0,
        });
        let e = bad.resolve("diaphragm").unwrap_err().to_string();
        assert!(
            e.contains("diaphragm.poisson_ratio") && e.contains("(-1, 0.5)"),
            "{e}"
        );
        let (material, mut piezo) = piezoceramic("pzt_4").unwrap();
        piezo.relative_permittivity_clamped = Some(2000.0);
        let e = PiezoSpec::Explicit { material, piezo }
            .resolve()
            .unwrap_err()
            .to_string();
        assert!(e.contains("relative_permittivity_clamped"), "{e}");
        piezo.relative_permittivity_clamped = None;
        piezo.loss_tangent = 1.0;
        let e = PiezoSpec::Explicit { material, piezo }
            .resolve()
            .unwrap_err()
            .to_string();
        assert!(e.contains("loss_tangent") && e.contains("[0, 1)"), "{e}");
    }
}
