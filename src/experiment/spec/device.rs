//! The `[device]` table: a preset plus overrides, its checks, and the model device it
//! builds. Everything the loader knows about devices lives here, so this is the module
//! that grows when devices gain files, materials and gases by name.

use crate::error::ModelError;
use crate::experiment::check::Checker;
use crate::model::device::Device;
use serde::{Deserialize, Serialize};

/// Largest |d31| accepted, pm/V: above every known piezoelectric (PMN-PT single
/// crystals reach ~2000 pm/V), so a larger value is a unit mistake.
pub const MAX_D31_PM_PER_V: f64 = 5000.0;

/// Device presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Preset {
    /// Crook et al.'s synthetic jet.
    Crook,
    /// The g-scaled pressure-jump device.
    PressureJump,
}

/// The device: a preset plus overrides.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DeviceSpec {
    /// Which preset to start from.
    pub preset: Preset,
    /// Scale g of the pressure-jump preset, µm.
    pub g_um: Option<f64>,
    /// Pressure-jump preset: damping as a multiple of mode 1's critical damping.
    pub damping_factor: Option<f64>,
    /// Override: orifice radius, mm.
    pub orifice_radius_mm: Option<f64>,
    /// Override: orifice length, mm.
    pub orifice_length_mm: Option<f64>,
    /// Override: cavity height, mm.
    pub cavity_height_mm: Option<f64>,
    /// Override: diaphragm radius, mm.
    pub diaphragm_radius_mm: Option<f64>,
    /// Override: diaphragm thickness, µm.
    pub diaphragm_thickness_um: Option<f64>,
    /// Override: PZT radius, mm.
    pub piezo_radius_mm: Option<f64>,
    /// Override: PZT thickness, µm.
    pub piezo_thickness_um: Option<f64>,
    /// Override: structural damping d, N·s/m³.
    pub structural_damping: Option<f64>,
    /// Override: |d31| of the PZT, pm/V.
    pub d31_pm_per_v: Option<f64>,
}

impl DeviceSpec {
    /// Ranges of the table's own values, and which preset takes which key.
    pub fn check(&self, c: &mut Checker<'_>) {
        let d = self;
        match d.preset {
            Preset::PressureJump if d.g_um.is_none() => c.push(
                "device.g_um",
                "is missing; the pressure_jump preset needs its scale g_um (µm, finite and > 0)",
            ),
            Preset::Crook => {
                if d.g_um.is_some() {
                    c.push("device.g_um", "only the pressure_jump preset has a scale g");
                }
                if d.damping_factor.is_some() {
                    c.push(
                        "device.damping_factor",
                        "only the pressure_jump preset sets its damping from mode 1; use structural_damping",
                    );
                }
            }
            _ => {}
        }
        for (name, v) in [
            ("device.g_um", d.g_um),
            ("device.orifice_radius_mm", d.orifice_radius_mm),
            ("device.orifice_length_mm", d.orifice_length_mm),
            ("device.cavity_height_mm", d.cavity_height_mm),
            ("device.diaphragm_radius_mm", d.diaphragm_radius_mm),
            ("device.diaphragm_thickness_um", d.diaphragm_thickness_um),
            ("device.piezo_thickness_um", d.piezo_thickness_um),
        ] {
            c.positive(name, v);
        }
        c.non_negative("device.piezo_radius_mm", d.piezo_radius_mm);
        c.non_negative("device.structural_damping", d.structural_damping);
        c.non_negative("device.damping_factor", d.damping_factor);
        c.within(
            "device.d31_pm_per_v",
            d.d31_pm_per_v,
            0.0,
            MAX_D31_PM_PER_V,
            " pm/V (|d31| of PZT ceramics is ~100-300, of relaxor single crystals up to ~2000)",
        );
    }

    /// Relations between sizes that only the complete device (preset + overrides) has:
    /// R_p ≤ R_d, R_o < R_d. Messages name the overridden field and use the file's units.
    pub fn check_geometry(&self, c: &mut Checker<'_>) {
        let d = self;
        let Ok(dev) = preset_with_overrides(d) else {
            return;
        };
        // Millimetres, rounded to 7 significant digits so 13 mm does not print as
        // 13.000000000000002.
        let mm = |x: f64| format!("{:.6e}", x * 1e3).parse::<f64>().unwrap_or(x * 1e3);
        let r_d = mm(dev.diaphragm.radius);
        // A relation is only worth stating between sizes that are themselves valid.
        let valid = |c: &Checker<'_>, fields: &[&str]| {
            !c.problems
                .iter()
                .any(|p| fields.iter().any(|f| p.field == format!("device.{f}")))
        };
        let scale = if d.preset == Preset::PressureJump {
            "g_um"
        } else {
            "diaphragm_radius_mm"
        };
        let sizes_ok = |c: &Checker<'_>, f: &str| valid(c, &[f, "diaphragm_radius_mm", scale]);
        if sizes_ok(c, "piezo_radius_mm") && dev.piezo.radius > dev.diaphragm.radius {
            let field = if d.piezo_radius_mm.is_some() {
                "device.piezo_radius_mm"
            } else {
                "device.diaphragm_radius_mm"
            };
            c.push(
                field,
                format!(
                    "gives R_p = {} mm > R_d = {r_d} mm; the PZT disk must fit on the diaphragm (R_p <= R_d)",
                    mm(dev.piezo.radius)
                ),
            );
        }
        if sizes_ok(c, "orifice_radius_mm") && dev.orifice.radius >= dev.diaphragm.radius {
            let field = if d.orifice_radius_mm.is_some() {
                "device.orifice_radius_mm"
            } else {
                "device.diaphragm_radius_mm"
            };
            c.push(
                field,
                format!(
                    "gives R_o = {} mm >= R_d = {r_d} mm; the orifice must fit in the cavity cap (R_o < R_d)",
                    mm(dev.orifice.radius)
                ),
            );
        }
    }

    /// The diaphragm radius the table gives or its preset implies, mm, when it is known
    /// without building the device (the pressure-jump preset's is 50 g).
    pub fn diaphragm_radius_mm(&self) -> Option<f64> {
        self.diaphragm_radius_mm.or(match self.preset {
            Preset::Crook => Some(Device::crook().diaphragm.radius * 1e3),
            Preset::PressureJump => self.g_um.map(|g| 50.0 * g * 1e-3),
        })
    }
}

/// Builds the device of a `[device]` table. The pressure-jump preset's damping is
/// `damping_factor` (default 1) × the critical damping of plate mode 1 on a grid of
/// `diaphragm_nodes`, computed after the overrides.
pub fn build_device(d: &DeviceSpec, diaphragm_nodes: usize) -> Result<Device, ModelError> {
    let mut device = preset_with_overrides(d)?;
    device.validate()?;
    match (d.preset, d.structural_damping) {
        (_, Some(v)) => device.diaphragm.damping = v,
        (Preset::PressureJump, None) => {
            let factor = d.damping_factor.unwrap_or(1.0);
            device.diaphragm.damping = factor * device.critical_damping(diaphragm_nodes)?;
        }
        (Preset::Crook, None) => {}
    }
    device.validate()?;
    Ok(device)
}

/// The preset with the table's size overrides applied, not yet validated and with the
/// preset's damping (the semantic checks compare its sizes before any model runs).
fn preset_with_overrides(d: &DeviceSpec) -> Result<Device, ModelError> {
    let mut device = match d.preset {
        Preset::Crook => Device::crook(),
        Preset::PressureJump => {
            let g = d.g_um.unwrap_or(f64::NAN) * 1e-6;
            // The orifice radius is usually swept; 0.4·(lV)^(1/6)-ish defaults are not
            // the paper's, so the preset starts from Eq. 20's order of magnitude: 10 g.
            Device::pressure_jump_undamped(g, 10.0 * g)?
        }
    };
    let mm = 1e-3;
    let um = 1e-6;
    if let Some(v) = d.orifice_radius_mm {
        device.orifice.radius = v * mm;
    }
    if let Some(v) = d.orifice_length_mm {
        device.orifice.length = v * mm;
    }
    if let Some(v) = d.cavity_height_mm {
        device.cavity_height = v * mm;
    }
    if let Some(v) = d.diaphragm_radius_mm {
        device.diaphragm.radius = v * mm;
    }
    if let Some(v) = d.diaphragm_thickness_um {
        device.diaphragm.thickness = v * um;
    }
    if let Some(v) = d.piezo_radius_mm {
        device.piezo.radius = v * mm;
    }
    if let Some(v) = d.piezo_thickness_um {
        device.piezo.thickness = v * um;
    }
    if let Some(v) = d.d31_pm_per_v {
        device.piezo.d31 = v * 1e-12;
    }
    Ok(device)
}

/// The problem a model error of the built device is: the file's field it comes from
/// and the value in the file's unit.
pub fn push_model_error(c: &mut Checker<'_>, e: &ModelError) {
    match e {
        ModelError::InvalidParameter {
            name,
            value,
            allowed,
        } => {
            let (field, scale) = field_of(name);
            c.push(
                field,
                format!(
                    "gives {name} = {} in the file's unit; must be {allowed} (SI)",
                    value * scale
                ),
            )
        }
        other => c.push("device", other.to_string()),
    }
}

/// Maps a model parameter name to the experiment-file field it comes from, and the
/// factor from SI to that field's unit.
fn field_of(name: &str) -> (String, f64) {
    let (f, scale) = match name {
        "orifice_radius" => ("device.orifice_radius_mm", 1e3),
        "orifice_length" => ("device.orifice_length_mm", 1e3),
        "cavity_height" => ("device.cavity_height_mm", 1e3),
        "diaphragm_radius" => ("device.diaphragm_radius_mm", 1e3),
        "diaphragm_thickness" => ("device.diaphragm_thickness_um", 1e6),
        "piezo_radius" => ("device.piezo_radius_mm", 1e3),
        "piezo_thickness" => ("device.piezo_thickness_um", 1e6),
        "structural_damping" => ("device.structural_damping", 1.0),
        "d31" => ("device.d31_pm_per_v", 1e12),
        "g" => ("device.g_um", 1e6),
        "damping_factor" => ("device.damping_factor", 1.0),
        "diaphragm_nodes" => ("grid.diaphragm_nodes", 1.0),
        "orifice_nodes" | "n_points" => ("grid.orifice_nodes", 1.0),
        "time_step" | "dt" => ("grid.dt_us", 1e6),
        other => return (format!("device.{other}"), 1.0),
    };
    (f.to_string(), scale)
}
