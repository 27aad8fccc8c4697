//! The effective device of a `[device]` table: its base (a preset's device file, a
//! device file, or nothing for an inline device) with the table's keys laid over it,
//! and the checks that only the complete device can answer (every parameter given,
//! sizes that fit together, names the libraries know).
//!
//! Overlay rules: a key of the table replaces the base's; a new material or gas name
//! drops the base's explicit constants of that layer (they belonged to the old
//! material); either damping key replaces both of the base's; a `[per_g]` table
//! replaces the base's whole. The overlay is idempotent, so a table that is already
//! effective builds the same device again.

use super::units::si;
use super::{DeviceSpec, PerG, Preset};
use crate::experiment::check::Checker;
use crate::library::gases::gas_entry;
use crate::library::materials::{material, piezoceramic};
use std::sync::OnceLock;

/// The text of a preset's device file (compiled in, so a preset needs no file on disk).
pub fn preset_text(preset: Preset) -> &'static str {
    match preset {
        Preset::Crook => include_str!("../../../../experiments/devices/crook.toml"),
        Preset::PressureJump => include_str!("../../../../experiments/devices/pressure_jump.toml"),
    }
}

/// The path a preset's device file has in the repository (for messages and docs).
pub fn preset_path(preset: Preset) -> &'static str {
    match preset {
        Preset::Crook => "experiments/devices/crook.toml",
        Preset::PressureJump => "experiments/devices/pressure_jump.toml",
    }
}

/// A preset's device, parsed once. The files are part of the source and a test loads
/// them through the full device-file checks, so a parse failure is a build defect.
pub fn preset_base(preset: Preset) -> &'static DeviceSpec {
    static CROOK: OnceLock<DeviceSpec> = OnceLock::new();
    static PRESSURE_JUMP: OnceLock<DeviceSpec> = OnceLock::new();
    let cell = match preset {
        Preset::Crook => &CROOK,
        Preset::PressureJump => &PRESSURE_JUMP,
    };
    cell.get_or_init(|| {
        toml::from_str(preset_text(preset))
            .unwrap_or_else(|e| panic!("{} is not a device file: {e}", preset_path(preset)))
    })
}

fn pick<T: Clone>(top: &Option<T>, base: &Option<T>) -> Option<T> {
    top.clone().or_else(|| base.clone())
}

impl DeviceSpec {
    /// The base the table starts from, itself effective (a device file may start
    /// from a preset); an empty table for an inline device.
    fn effective_base(&self) -> DeviceSpec {
        match (&self.base, self.preset) {
            (Some(file), _) => file.effective(),
            (None, Some(p)) => preset_base(p).effective(),
            (None, None) => DeviceSpec::default(),
        }
    }

    /// The complete device: the base with this table's keys laid over it.
    pub fn effective(&self) -> DeviceSpec {
        let (t, b) = (self, &self.effective_base());
        let damping = if t.structural_damping.is_some() || t.damping_factor.is_some() {
            t
        } else {
            b
        };
        // A new material (gas, process) name drops the base's constants of that layer.
        let dia = if t.diaphragm_material.is_some() { t } else { b };
        let pzt = if t.piezo_material.is_some() { t } else { b };
        let gas = if t.gas.is_some() { t } else { b };
        let process = if t.cavity_process.is_some() { t } else { b };
        DeviceSpec {
            preset: None,
            file: t.file.clone().or_else(|| b.file.clone()),
            base: None,
            name: pick(&t.name, &b.name),
            g_um: pick(&t.g_um, &b.g_um),
            per_g: pick(&t.per_g, &b.per_g),
            damping_factor: damping.damping_factor,
            structural_damping: damping.structural_damping,
            orifice_radius_mm: pick(&t.orifice_radius_mm, &b.orifice_radius_mm),
            orifice_length_mm: pick(&t.orifice_length_mm, &b.orifice_length_mm),
            cavity_height_mm: pick(&t.cavity_height_mm, &b.cavity_height_mm),
            diaphragm_radius_mm: pick(&t.diaphragm_radius_mm, &b.diaphragm_radius_mm),
            diaphragm_thickness_um: pick(&t.diaphragm_thickness_um, &b.diaphragm_thickness_um),
            diaphragm_material: pick(&t.diaphragm_material, &b.diaphragm_material),
            diaphragm_youngs_modulus_gpa: pick(
                &t.diaphragm_youngs_modulus_gpa,
                &dia.diaphragm_youngs_modulus_gpa,
            ),
            diaphragm_poisson_ratio: pick(&t.diaphragm_poisson_ratio, &dia.diaphragm_poisson_ratio),
            diaphragm_density_kg_per_m3: pick(
                &t.diaphragm_density_kg_per_m3,
                &dia.diaphragm_density_kg_per_m3,
            ),
            piezo_radius_mm: pick(&t.piezo_radius_mm, &b.piezo_radius_mm),
            piezo_thickness_um: pick(&t.piezo_thickness_um, &b.piezo_thickness_um),
            piezo_material: pick(&t.piezo_material, &b.piezo_material),
            piezo_youngs_modulus_gpa: pick(
                &t.piezo_youngs_modulus_gpa,
                &pzt.piezo_youngs_modulus_gpa,
            ),
            piezo_poisson_ratio: pick(&t.piezo_poisson_ratio, &pzt.piezo_poisson_ratio),
            piezo_density_kg_per_m3: pick(&t.piezo_density_kg_per_m3, &pzt.piezo_density_kg_per_m3),
            d31_pm_per_v: pick(&t.d31_pm_per_v, &pzt.d31_pm_per_v),
            piezo_relative_permittivity: pick(
                &t.piezo_relative_permittivity,
                &pzt.piezo_relative_permittivity,
            ),
            piezo_loss_tangent: pick(&t.piezo_loss_tangent, &pzt.piezo_loss_tangent),
            gas: pick(&t.gas, &b.gas),
            gas_pressure_pa: pick(&t.gas_pressure_pa, &gas.gas_pressure_pa),
            gas_density_kg_per_m3: pick(&t.gas_density_kg_per_m3, &gas.gas_density_kg_per_m3),
            gas_kinematic_viscosity_mm2_per_s: pick(
                &t.gas_kinematic_viscosity_mm2_per_s,
                &gas.gas_kinematic_viscosity_mm2_per_s,
            ),
            gas_mean_free_path_um: pick(&t.gas_mean_free_path_um, &gas.gas_mean_free_path_um),
            gas_temperature_k: pick(&t.gas_temperature_k, &gas.gas_temperature_k),
            gas_gamma: pick(&t.gas_gamma, &gas.gas_gamma),
            cavity_process: pick(&t.cavity_process, &b.cavity_process),
            polytropic_index: pick(&t.polytropic_index, &process.polytropic_index),
            orifice_slip: pick(&t.orifice_slip, &b.orifice_slip),
        }
    }

    /// Whether the effective device's sizes are multiples of g.
    pub fn is_g_scaled(&self) -> bool {
        self.effective().per_g.is_some()
    }

    /// The diaphragm radius the table gives or its base implies, mm, when it is known
    /// without building the device.
    pub fn diaphragm_radius_mm(&self) -> Option<f64> {
        let e = self.effective();
        e.diaphragm_radius_mm.or_else(|| {
            let per_g = e.per_g.as_ref()?.diaphragm_radius?;
            Some(per_g * e.g_um? * 1e-3)
        })
    }
}

/// The size `key` of the effective device, SI: the absolute value or the multiple of g.
pub fn size(e: &DeviceSpec, key: &str, absolute: Option<f64>, exp10: i32) -> Option<f64> {
    if let Some(v) = absolute {
        return Some(si(v, exp10));
    }
    let per_g = e.per_g.as_ref().unwrap_or(&PerG::default()).entries();
    let multiple = per_g.iter().find(|(k, _)| *k == key)?.1?;
    // g first, then the multiple: the order the preset's code always used.
    Some(multiple * (e.g_um? * 1e-6))
}

/// Every library name the table gives is known (the error lists the library and the
/// nearest name).
pub fn check_names(d: &DeviceSpec, c: &mut Checker<'_>, prefix: &str) {
    if let Some(name) = &d.diaphragm_material
        && let Err(e) = material(name)
    {
        c.push(format!("{prefix}diaphragm_material"), format!("{e}"));
    }
    if let Some(name) = &d.piezo_material
        && let Err(e) = piezoceramic(name)
    {
        c.push(format!("{prefix}piezo_material"), format!("{e}"));
    }
    if let Some(name) = &d.gas
        && let Err(e) = gas_entry(name)
    {
        c.push(format!("{prefix}gas"), format!("{e}"));
    }
}

/// What only the effective device can say: every parameter given (from the base or
/// the table), g given exactly when sizes are multiples of it. Problems are located
/// at the table's key (or the table itself when the key comes from the base).
pub fn check_complete(d: &DeviceSpec, c: &mut Checker<'_>) {
    let e = d.effective();
    let scaled = e.per_g.is_some();
    if scaled && e.g_um.is_none() {
        c.push(
            "device.g_um",
            "is missing; this device's sizes are multiples of g ([per_g], as in the pressure_jump preset): give its scale g_um (µm, finite and > 0)",
        );
    }
    if !scaled && d.g_um.is_some() {
        c.push(
            "device.g_um",
            "only a g-scaled device (the pressure_jump preset, or a device file with a [per_g] table) has a scale g",
        );
    }
    let mut missing = vec![];
    for (key, abs, g_key) in [
        (
            "diaphragm_radius_mm",
            e.diaphragm_radius_mm,
            "diaphragm_radius",
        ),
        (
            "diaphragm_thickness_um",
            e.diaphragm_thickness_um,
            "diaphragm_thickness",
        ),
        ("piezo_radius_mm", e.piezo_radius_mm, "piezo_radius"),
        (
            "piezo_thickness_um",
            e.piezo_thickness_um,
            "piezo_thickness",
        ),
        ("cavity_height_mm", e.cavity_height_mm, "cavity_height"),
        ("orifice_radius_mm", e.orifice_radius_mm, "orifice_radius"),
        ("orifice_length_mm", e.orifice_length_mm, "orifice_length"),
    ] {
        let multiple = e.per_g.as_ref().and_then(|p| {
            p.entries()
                .iter()
                .find(|(k, _)| *k == g_key)
                .and_then(|(_, v)| *v)
        });
        if abs.is_none() && multiple.is_none() {
            missing.push(key);
        }
    }
    let layers = [
        (
            "diaphragm_material",
            e.diaphragm_material.is_some()
                || (e.diaphragm_youngs_modulus_gpa.is_some()
                    && e.diaphragm_poisson_ratio.is_some()
                    && e.diaphragm_density_kg_per_m3.is_some()),
        ),
        (
            "piezo_material",
            e.piezo_material.is_some()
                || (e.piezo_youngs_modulus_gpa.is_some()
                    && e.piezo_poisson_ratio.is_some()
                    && e.piezo_density_kg_per_m3.is_some()
                    && e.d31_pm_per_v.is_some()),
        ),
        (
            "structural_damping",
            e.structural_damping.is_some() || e.damping_factor.is_some(),
        ),
    ];
    missing.extend(layers.iter().filter(|(_, ok)| !ok).map(|(k, _)| *k));
    for key in missing {
        c.push(format!("device.{key}"), missing_message(key));
    }
}

fn missing_message(key: &str) -> String {
    match key {
        "diaphragm_material" => "is missing: name a material of the library (e.g. \"brass\", \"stainless_steel_304\") or give diaphragm_youngs_modulus_gpa, diaphragm_poisson_ratio and diaphragm_density_kg_per_m3".into(),
        "piezo_material" => "is missing: name a piezoceramic of the library (e.g. \"pzt_5a\", \"pzt_5h\") or give piezo_youngs_modulus_gpa, piezo_poisson_ratio, piezo_density_kg_per_m3 and d31_pm_per_v".into(),
        "structural_damping" => "is missing: give structural_damping (d of Eq. 1, N·s/m³) or damping_factor (× plate mode 1's critical damping)".into(),
        k => format!("is missing: the device has no {k} (from its preset, its file or this table); give it (finite and > 0), or a multiple of g in [per_g]"),
    }
}
