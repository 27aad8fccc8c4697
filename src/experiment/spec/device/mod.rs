//! The `[device]` table and device files: every parameter of the model, a base to start
//! from (a preset or a device file) and overrides, their checks, and the model device
//! they build.
//!
//! A device file (`experiments/devices/*.toml`) holds the keys of a `[device]` table at
//! its top level; the two presets *are* device files (`crook.toml`, `pressure_jump.toml`,
//! compiled in). An experiment's `[device]` names a base — `preset = "crook"` or
//! `file = "devices/mine.toml"` (relative to the experiment file) — and overrides any of
//! its keys, or gives every key inline with neither. What the effective device is:
//! [`overlay`]; the model device built from it: [`build`]; the unit conversions:
//! [`units`].
//!
//! * Sizes are absolute (`orifice_radius_mm`) or, for a g-scaled family such as the
//!   pressure-jump device, multiples of the scale `g_um` (`[per_g]`); an absolute size
//!   overrides the multiple.
//! * Materials and the gas by library name ([`crate::library`]) with any property
//!   overridden by an explicit key, or every property explicit.
//! * Damping: `structural_damping` (d of Eq. 1, N·s/m³) or `damping_factor` (a multiple
//!   of plate mode 1's critical damping, computed after the overrides).

pub mod build;
pub mod overlay;
pub mod units;

pub use build::{DeviceExtras, build_device, cavity_process, device_extras, push_model_error};

use crate::experiment::check::Checker;
use serde::{Deserialize, Serialize};

/// Largest |d31| accepted, pm/V: above every known piezoelectric (PMN-PT single
/// crystals reach ~2000 pm/V), so a larger value is a unit mistake.
pub const MAX_D31_PM_PER_V: f64 = 5000.0;

/// Device presets: the paper's two devices, each a device file compiled in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Preset {
    /// Crook et al.'s synthetic jet (`experiments/devices/crook.toml`).
    Crook,
    /// The g-scaled pressure-jump device (`experiments/devices/pressure_jump.toml`).
    PressureJump,
}

/// The cavity gas's process (`cavity_process`): how its pressure follows its density.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CavityProcessName {
    /// P = ρ kT, the paper's assumption (the default).
    Isothermal,
    /// P = P_a (ρ/ρ_a)^γ with the gas's γ.
    Adiabatic,
    /// P = P_a (ρ/ρ_a)ⁿ with `polytropic_index` n in [1, γ].
    Polytropic,
}

/// Maxwell slip at the orifice wall (`orifice_slip = { accommodation = 0.9 }`): the
/// wall condition u_w = −ℓ_s ∂u/∂r with ℓ_s = ((2 − σ)/σ)λ
/// ([`crate::model::orifice::slip`]). Absent: no slip, the paper's wall.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OrificeSlipSpec {
    /// Tangential-momentum accommodation coefficient σ, in (0, 1] (1: diffuse walls).
    pub accommodation: f64,
}

/// Sizes as multiples of the scale g (a g-scaled family of devices).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PerG {
    /// R_d / g.
    pub diaphragm_radius: Option<f64>,
    /// t_d / g.
    pub diaphragm_thickness: Option<f64>,
    /// R_p / g.
    pub piezo_radius: Option<f64>,
    /// t_p / g.
    pub piezo_thickness: Option<f64>,
    /// H / g.
    pub cavity_height: Option<f64>,
    /// R_o / g.
    pub orifice_radius: Option<f64>,
    /// l / g.
    pub orifice_length: Option<f64>,
}

impl PerG {
    /// Every multiple with its key.
    pub fn entries(&self) -> [(&'static str, Option<f64>); 7] {
        [
            ("diaphragm_radius", self.diaphragm_radius),
            ("diaphragm_thickness", self.diaphragm_thickness),
            ("piezo_radius", self.piezo_radius),
            ("piezo_thickness", self.piezo_thickness),
            ("cavity_height", self.cavity_height),
            ("orifice_radius", self.orifice_radius),
            ("orifice_length", self.orifice_length),
        ]
    }
}

/// The device: a base (preset or file) plus overrides, or every key inline. In a
/// device file, the same keys at the top level (without `file`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DeviceSpec {
    /// Which preset to start from.
    pub preset: Option<Preset>,
    /// A device file to start from, relative to the experiment file.
    pub file: Option<String>,
    /// The device file's contents, read by the loader (not a key of the file).
    #[serde(skip)]
    pub base: Option<Box<DeviceSpec>>,
    /// Display name.
    pub name: Option<String>,
    /// Scale g, µm, of a device whose sizes are given `[per_g]`.
    pub g_um: Option<f64>,
    /// Sizes as multiples of g.
    pub per_g: Option<PerG>,
    /// Damping as a multiple of plate mode 1's critical damping.
    pub damping_factor: Option<f64>,
    /// Structural damping d of Eq. 1, N·s/m³.
    pub structural_damping: Option<f64>,
    /// Orifice radius, mm.
    pub orifice_radius_mm: Option<f64>,
    /// Orifice length, mm.
    pub orifice_length_mm: Option<f64>,
    /// Cavity height, mm.
    pub cavity_height_mm: Option<f64>,
    /// Diaphragm radius, mm.
    pub diaphragm_radius_mm: Option<f64>,
    /// Diaphragm thickness, µm.
    pub diaphragm_thickness_um: Option<f64>,
    /// Diaphragm material: a name of the material library.
    pub diaphragm_material: Option<String>,
    /// Diaphragm Young's modulus E, GPa (overrides the material's).
    pub diaphragm_youngs_modulus_gpa: Option<f64>,
    /// Diaphragm Poisson ratio ν (overrides the material's).
    pub diaphragm_poisson_ratio: Option<f64>,
    /// Diaphragm density ρ, kg/m³ (overrides the material's).
    pub diaphragm_density_kg_per_m3: Option<f64>,
    /// PZT radius, mm.
    pub piezo_radius_mm: Option<f64>,
    /// PZT thickness, µm.
    pub piezo_thickness_um: Option<f64>,
    /// PZT material: a piezoceramic of the material library.
    pub piezo_material: Option<String>,
    /// PZT Young's modulus E, GPa (overrides the material's).
    pub piezo_youngs_modulus_gpa: Option<f64>,
    /// PZT Poisson ratio ν (overrides the material's).
    pub piezo_poisson_ratio: Option<f64>,
    /// PZT density ρ, kg/m³ (overrides the material's).
    pub piezo_density_kg_per_m3: Option<f64>,
    /// |d31| of the PZT, pm/V (overrides the material's).
    pub d31_pm_per_v: Option<f64>,
    /// Free relative permittivity ε₃₃ᵀ/ε₀ of the PZT (overrides the material's).
    pub piezo_relative_permittivity: Option<f64>,
    /// Dielectric loss tangent tan δ of the PZT (overrides the material's).
    pub piezo_loss_tangent: Option<f64>,
    /// The gas: a name of the gas library (default `air`, the paper's).
    pub gas: Option<String>,
    /// Ambient pressure P_a, Pa (overrides the gas's).
    pub gas_pressure_pa: Option<f64>,
    /// Ambient density ρ_a, kg/m³ (overrides the gas's).
    pub gas_density_kg_per_m3: Option<f64>,
    /// Kinematic viscosity ν, mm²/s (overrides the gas's).
    pub gas_kinematic_viscosity_mm2_per_s: Option<f64>,
    /// Mean free path λ, µm (overrides the gas's).
    pub gas_mean_free_path_um: Option<f64>,
    /// Temperature T, K (overrides the gas's).
    pub gas_temperature_k: Option<f64>,
    /// Ratio of specific heats γ (overrides the gas's).
    pub gas_gamma: Option<f64>,
    /// The cavity gas's process (default isothermal, the paper's).
    pub cavity_process: Option<CavityProcessName>,
    /// Polytropic index n of `cavity_process = "polytropic"`, in [1, γ].
    pub polytropic_index: Option<f64>,
    /// Maxwell slip at the orifice wall (default: none, no slip).
    pub orifice_slip: Option<OrificeSlipSpec>,
}

impl DeviceSpec {
    /// Ranges of the table's own values; `prefix` is `"device."` in an experiment and
    /// `""` in a device file.
    pub fn check(&self, c: &mut Checker<'_>, prefix: &str) {
        let d = self;
        let f = |name: &str| format!("{prefix}{name}");
        if d.preset.is_some() && d.file.is_some() {
            c.push(f("file"), "give either preset or file, not both");
        }
        for (name, v) in [
            ("g_um", d.g_um),
            ("orifice_radius_mm", d.orifice_radius_mm),
            ("orifice_length_mm", d.orifice_length_mm),
            ("cavity_height_mm", d.cavity_height_mm),
            ("diaphragm_radius_mm", d.diaphragm_radius_mm),
            ("diaphragm_thickness_um", d.diaphragm_thickness_um),
            ("piezo_thickness_um", d.piezo_thickness_um),
            (
                "diaphragm_youngs_modulus_gpa",
                d.diaphragm_youngs_modulus_gpa,
            ),
            ("diaphragm_density_kg_per_m3", d.diaphragm_density_kg_per_m3),
            ("piezo_youngs_modulus_gpa", d.piezo_youngs_modulus_gpa),
            ("piezo_density_kg_per_m3", d.piezo_density_kg_per_m3),
            ("gas_pressure_pa", d.gas_pressure_pa),
            ("gas_density_kg_per_m3", d.gas_density_kg_per_m3),
            (
                "gas_kinematic_viscosity_mm2_per_s",
                d.gas_kinematic_viscosity_mm2_per_s,
            ),
            ("gas_mean_free_path_um", d.gas_mean_free_path_um),
            ("gas_temperature_k", d.gas_temperature_k),
        ] {
            c.positive(&f(name), v);
        }
        if let Some(per_g) = &d.per_g {
            for (name, v) in per_g.entries() {
                c.positive(&f(&format!("per_g.{name}")), v);
            }
        }
        if let Some(v) = d.orifice_slip.map(|s| s.accommodation)
            && !(v.is_finite() && v > 0.0 && v <= 1.0)
        {
            c.push(
                f("orifice_slip.accommodation"),
                format!(
                    "is {v}; must be in (0, 1] (tangential-momentum accommodation σ: 1 = diffuse walls, ~0.8-1 on engineering surfaces)"
                ),
            );
        }
        c.non_negative(&f("piezo_radius_mm"), d.piezo_radius_mm);
        c.non_negative(&f("structural_damping"), d.structural_damping);
        c.non_negative(&f("damping_factor"), d.damping_factor);
        if d.structural_damping.is_some() && d.damping_factor.is_some() {
            c.push(
                f("damping_factor"),
                "give either structural_damping (N·s/m³) or damping_factor (× mode 1's critical damping), not both",
            );
        }
        self.check_constants(c, prefix);
    }

    /// Ranges of the material and gas constants.
    fn check_constants(&self, c: &mut Checker<'_>, prefix: &str) {
        let d = self;
        let f = |name: &str| format!("{prefix}{name}");
        for (name, v) in [
            ("diaphragm_poisson_ratio", d.diaphragm_poisson_ratio),
            ("piezo_poisson_ratio", d.piezo_poisson_ratio),
        ] {
            if let Some(v) = v
                && !(v.is_finite() && v > -1.0 && v < 0.5)
            {
                c.push(
                    f(name),
                    format!("is {v}; must be in (-1, 0.5) (an isotropic solid)"),
                );
            }
        }
        c.within(
            &f("d31_pm_per_v"),
            d.d31_pm_per_v,
            0.0,
            MAX_D31_PM_PER_V,
            " pm/V (|d31| of PZT ceramics is ~100-300, of relaxor single crystals up to ~2000)",
        );
        c.within(
            &f("piezo_relative_permittivity"),
            d.piezo_relative_permittivity,
            1.0,
            1e6,
            " (ε₃₃ᵀ/ε₀ of PZT ceramics is ~1000-4000)",
        );
        if let Some(v) = d.piezo_loss_tangent
            && !(v.is_finite() && (0.0..1.0).contains(&v))
        {
            c.push(
                f("piezo_loss_tangent"),
                format!("is {v}; must be in [0, 1)"),
            );
        }
        if let Some(v) = d.gas_gamma
            && !(v.is_finite() && v >= 1.0)
        {
            c.push(
                f("gas_gamma"),
                format!("is {v}; must be a finite number >= 1 (c_p >= c_v)"),
            );
        }
        overlay::check_names(self, c, prefix);
    }
}
