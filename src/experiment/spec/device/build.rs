//! The model device of a `[device]` table: sizes, materials and gas of the effective
//! device (see [`super::overlay`]) in SI, its damping, the relations between its sizes
//! the loader states in the file's units, and the mapping from the model's parameter
//! names back to the file's keys for messages.

use super::overlay::size;
use super::units::si;
use super::{CavityProcessName, DeviceSpec};
use crate::error::{ModelError, require_positive};
use crate::experiment::check::Checker;
use crate::library::LibraryError;
use crate::library::gases::{Gas, gas_entry};
use crate::library::materials::{PiezoProperties, material, piezoceramic};
use crate::model::cavity::CavityProcess;
use crate::model::device::{Device, Diaphragm, Piezo};
use crate::model::laminate::Material;
use crate::model::orifice::{MaxwellSlip, OrificeGeometry};

/// What the device file says beyond the core's [`Device`]: the PZT's electrical
/// constants and the gas's thermodynamic state (reported by the studies, used by the
/// electrical and cavity-process models as they arrive).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DeviceExtras {
    /// d31, ε₃₃ᵀ/ε₀ (and ε₃₃ˢ/ε₀ when the library gives it), tan δ.
    pub piezo: PiezoProperties,
    /// The gas with its temperature, γ and gas constant.
    pub gas: Gas,
}

/// Builds the device of a `[device]` table. A `damping_factor` multiplies the critical
/// damping of plate mode 1 on a grid of `diaphragm_nodes`, computed after the overrides.
pub fn build_device(d: &DeviceSpec, diaphragm_nodes: usize) -> Result<Device, ModelError> {
    let e = d.effective();
    let mut device = undamped(&e)?;
    device.validate()?;
    device.diaphragm.damping = match (e.structural_damping, e.damping_factor) {
        (Some(v), _) => v,
        (None, Some(factor)) => factor * device.critical_damping(diaphragm_nodes)?,
        (None, None) => return Err(missing("structural_damping")),
    };
    device.validate()?;
    Ok(device)
}

/// The PZT's electrical constants and the gas's state of a `[device]` table.
pub fn device_extras(d: &DeviceSpec) -> Result<DeviceExtras, ModelError> {
    let e = d.effective();
    let (_, piezo) = piezo_layer(&e)?;
    Ok(DeviceExtras {
        piezo,
        gas: gas(&e)?,
    })
}

/// The cavity process of a `[device]` table (default isothermal, the paper's), with γ
/// from the device's gas (its `gas_gamma` when given). Every study that simulates the
/// cavity takes it from here.
pub fn cavity_process(d: &DeviceSpec) -> Result<CavityProcess, ModelError> {
    let e = d.effective();
    let process = match e.cavity_process.unwrap_or(CavityProcessName::Isothermal) {
        CavityProcessName::Isothermal => CavityProcess::Isothermal,
        CavityProcessName::Adiabatic => CavityProcess::Adiabatic {
            gamma: gas(&e)?.thermo.gamma,
        },
        CavityProcessName::Polytropic => CavityProcess::Polytropic {
            index: e
                .polytropic_index
                .ok_or_else(|| missing("polytropic_index"))?,
            gamma: gas(&e)?.thermo.gamma,
        },
    };
    process.validate()?;
    Ok(process)
}

fn missing(name: &'static str) -> ModelError {
    ModelError::InvalidParameter {
        name,
        value: f64::NAN,
        allowed: "given (by the preset, the device file or the [device] table)".into(),
    }
}

fn library(name: &'static str) -> impl Fn(LibraryError) -> ModelError {
    move |e| match e {
        LibraryError::Invalid(m) => m,
        other => ModelError::InvalidParameter {
            name,
            value: f64::NAN,
            allowed: other.to_string(),
        },
    }
}

/// The device before damping, with its sizes from the effective table.
fn undamped(e: &DeviceSpec) -> Result<Device, ModelError> {
    if e.per_g.is_some() {
        require_positive("g", e.g_um.unwrap_or(f64::NAN) * 1e-6)?;
    }
    let len = |key: &'static str, abs: Option<f64>, exp10: i32| {
        size(e, key, abs, exp10).ok_or_else(|| missing(key))
    };
    let (piezo_material, piezo) = piezo_layer(e)?;
    let name = e.name.clone().unwrap_or_else(|| "device".into());
    Ok(Device {
        name: match e.g_um.filter(|_| e.per_g.is_some()) {
            Some(g_um) => format!("{name}, g = {:.4} µm", g_um),
            None => name,
        },
        diaphragm: Diaphragm {
            radius: len("diaphragm_radius", e.diaphragm_radius_mm, -3)?,
            thickness: len("diaphragm_thickness", e.diaphragm_thickness_um, -6)?,
            material: diaphragm_material(e)?,
            damping: 0.0,
        },
        piezo: Piezo {
            radius: len("piezo_radius", e.piezo_radius_mm, -3)?,
            thickness: len("piezo_thickness", e.piezo_thickness_um, -6)?,
            material: piezo_material,
            d31: piezo.d31,
        },
        cavity_height: len("cavity_height", e.cavity_height_mm, -3)?,
        orifice: OrificeGeometry {
            radius: len("orifice_radius", e.orifice_radius_mm, -3)?,
            length: len("orifice_length", e.orifice_length_mm, -3)?,
        },
        air: gas(e)?.air,
        orifice_slip: e
            .orifice_slip
            .map(|s| MaxwellSlip::new(s.accommodation))
            .transpose()?,
    })
}

/// E, ν, ρ of a layer: the named material's, each replaced by an explicit key.
fn elastic(
    named: Option<Material>,
    youngs_modulus_gpa: Option<f64>,
    poisson_ratio: Option<f64>,
    density: Option<f64>,
) -> Material {
    let m = named.unwrap_or(Material {
        youngs_modulus: f64::NAN,
        poisson_ratio: f64::NAN,
        density: f64::NAN,
    });
    Material {
        youngs_modulus: youngs_modulus_gpa.map_or(m.youngs_modulus, |v| si(v, 9)),
        poisson_ratio: poisson_ratio.unwrap_or(m.poisson_ratio),
        density: density.unwrap_or(m.density),
    }
}

fn diaphragm_material(e: &DeviceSpec) -> Result<Material, ModelError> {
    let named = match &e.diaphragm_material {
        Some(name) => Some(
            material(name)
                .map_err(library("diaphragm_material"))?
                .material,
        ),
        None => None,
    };
    Ok(elastic(
        named,
        e.diaphragm_youngs_modulus_gpa,
        e.diaphragm_poisson_ratio,
        e.diaphragm_density_kg_per_m3,
    ))
}

/// The PZT's elastic and piezoelectric constants: the named piezoceramic's, each
/// replaced by an explicit key. Without a name, ε₃₃ᵀ/ε₀ and tan δ are unknown (NaN)
/// unless given: the mechanics do not need them.
fn piezo_layer(e: &DeviceSpec) -> Result<(Material, PiezoProperties), ModelError> {
    let (named_material, named_piezo) = match &e.piezo_material {
        Some(name) => {
            let (m, p) = piezoceramic(name).map_err(library("piezo_material"))?;
            (Some(m), Some(p))
        }
        None => (None, None),
    };
    let p = named_piezo.unwrap_or(PiezoProperties {
        d31: f64::NAN,
        relative_permittivity_free: f64::NAN,
        relative_permittivity_clamped: None,
        loss_tangent: f64::NAN,
    });
    let material = elastic(
        named_material,
        e.piezo_youngs_modulus_gpa,
        e.piezo_poisson_ratio,
        e.piezo_density_kg_per_m3,
    );
    let piezo = PiezoProperties {
        d31: e.d31_pm_per_v.map_or(p.d31, |v| si(v, -12)),
        relative_permittivity_free: e
            .piezo_relative_permittivity
            .unwrap_or(p.relative_permittivity_free),
        relative_permittivity_clamped: p
            .relative_permittivity_clamped
            .filter(|_| e.piezo_relative_permittivity.is_none()),
        loss_tangent: e.piezo_loss_tangent.unwrap_or(p.loss_tangent),
    };
    Ok((material, piezo))
}

/// The gas: the named one (default air, the paper's) with explicit keys replacing its
/// properties. P_a = ρ_a R T must still hold (checked by [`Gas::validate`]); when P_a,
/// ρ_a and T are all explicit and no name is given, R is the one they imply.
fn gas(e: &DeviceSpec) -> Result<Gas, ModelError> {
    let entry = gas_entry(e.gas.as_deref().unwrap_or("air")).map_err(library("gas"))?;
    let mut g = entry.gas();
    let a = &mut g.air;
    a.ambient_pressure = e.gas_pressure_pa.unwrap_or(a.ambient_pressure);
    a.ambient_density = e.gas_density_kg_per_m3.unwrap_or(a.ambient_density);
    if let Some(v) = e.gas_kinematic_viscosity_mm2_per_s {
        a.kinematic_viscosity = si(v, -6);
    }
    if let Some(v) = e.gas_mean_free_path_um {
        a.mean_free_path = si(v, -6);
    }
    let t = &mut g.thermo;
    t.temperature = e.gas_temperature_k.unwrap_or(t.temperature);
    t.gamma = e.gas_gamma.unwrap_or(t.gamma);
    if e.gas.is_none()
        && let (Some(p), Some(rho), Some(temp)) = (
            e.gas_pressure_pa,
            e.gas_density_kg_per_m3,
            e.gas_temperature_k,
        )
    {
        t.specific_gas_constant = p / (rho * temp);
    }
    g.validate()?;
    Ok(g)
}

impl DeviceSpec {
    /// The cavity process against the effective gas: `polytropic_index` given exactly
    /// for a polytropic process, and within [1, γ].
    pub fn check_process(&self, c: &mut Checker<'_>) {
        let e = self.effective();
        let field = "device.polytropic_index";
        let polytropic = e.cavity_process == Some(CavityProcessName::Polytropic);
        let Ok(g) = gas(&e) else {
            return;
        };
        let gamma = g.thermo.gamma;
        let range = format!(
            "n in [1, γ] = [1, {gamma}] (1 isothermal, γ adiabatic; γ of the device's gas)"
        );
        match (polytropic, e.polytropic_index) {
            (true, None) => c.push(
                field,
                format!("is missing; cavity_process = \"polytropic\" needs its index {range}"),
            ),
            (true, Some(n)) if !(n.is_finite() && (1.0..=gamma).contains(&n)) => {
                c.push(field, format!("is {n}; must be {range}"))
            }
            (false, Some(_)) => c.push(
                field,
                "is only used with cavity_process = \"polytropic\" (isothermal has n = 1, adiabatic n = γ)",
            ),
            _ => {}
        }
    }

    /// Relations between sizes that only the complete device has: R_p ≤ R_d,
    /// R_o < R_d. Messages name the overridden field and use the file's units.
    pub fn check_geometry(&self, c: &mut Checker<'_>) {
        let Ok(dev) = undamped(&self.effective()) else {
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
        let sizes_ok = |c: &Checker<'_>, f: &str| valid(c, &[f, "diaphragm_radius_mm", "g_um"]);
        let field = |given: Option<f64>, own: &str| {
            if given.is_some() {
                format!("device.{own}")
            } else {
                "device.diaphragm_radius_mm".to_string()
            }
        };
        if sizes_ok(c, "piezo_radius_mm") && dev.piezo.radius > dev.diaphragm.radius {
            c.push(
                field(self.piezo_radius_mm, "piezo_radius_mm"),
                format!(
                    "gives R_p = {} mm > R_d = {r_d} mm; the PZT disk must fit on the diaphragm (R_p <= R_d)",
                    mm(dev.piezo.radius)
                ),
            );
        }
        if sizes_ok(c, "orifice_radius_mm") && dev.orifice.radius >= dev.diaphragm.radius {
            c.push(
                field(self.orifice_radius_mm, "orifice_radius_mm"),
                format!(
                    "gives R_o = {} mm >= R_d = {r_d} mm; the orifice must fit in the cavity cap (R_o < R_d)",
                    mm(dev.orifice.radius)
                ),
            );
        }
    }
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
            if value.is_nan() {
                c.push(field, format!("is not usable: {allowed}"));
            } else {
                c.push(
                    field,
                    format!(
                        "gives {name} = {} in the file's unit; must be {allowed} (SI)",
                        value * scale
                    ),
                )
            }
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
        "d31" | "piezo.d31" => ("device.d31_pm_per_v", 1e12),
        "g" => ("device.g_um", 1e6),
        "polytropic_index" | "cavity_process.index" => ("device.polytropic_index", 1.0),
        "cavity_process.gamma" => ("device.gas_gamma", 1.0),
        "damping_factor" => ("device.damping_factor", 1.0),
        "diaphragm.youngs_modulus" => ("device.diaphragm_youngs_modulus_gpa", 1e-9),
        "diaphragm.density" => ("device.diaphragm_density_kg_per_m3", 1.0),
        "diaphragm.poisson_ratio" => ("device.diaphragm_poisson_ratio", 1.0),
        "piezo.youngs_modulus" => ("device.piezo_youngs_modulus_gpa", 1e-9),
        "piezo.density" => ("device.piezo_density_kg_per_m3", 1.0),
        "piezo.poisson_ratio" => ("device.piezo_poisson_ratio", 1.0),
        "ambient_pressure" => ("device.gas_pressure_pa", 1.0),
        "ambient_density" => ("device.gas_density_kg_per_m3", 1.0),
        "kinematic_viscosity" => ("device.gas_kinematic_viscosity_mm2_per_s", 1e6),
        "mean_free_path" => ("device.gas_mean_free_path_um", 1e6),
        "gas.temperature" => ("device.gas_temperature_k", 1.0),
        "gas.gamma" => ("device.gas_gamma", 1.0),
        "diaphragm_nodes" => ("grid.diaphragm_nodes", 1.0),
        "orifice_nodes" | "n_points" => ("grid.orifice_nodes", 1.0),
        "time_step" | "dt" => ("grid.dt_us", 1e6),
        other => return (format!("device.{other}"), 1.0),
    };
    (f.to_string(), scale)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::device_file::parse_device_file;
    use crate::experiment::spec::device::Preset;
    use crate::experiment::spec::device::overlay::{preset_path, preset_text};
    use std::path::Path;

    fn bits(d: &Device) -> Vec<u64> {
        let (m, p) = (&d.diaphragm, &d.piezo);
        [
            m.radius,
            m.thickness,
            m.damping,
            m.material.youngs_modulus,
            m.material.poisson_ratio,
            m.material.density,
            p.radius,
            p.thickness,
            p.d31,
            p.material.youngs_modulus,
            p.material.poisson_ratio,
            p.material.density,
            d.cavity_height,
            d.orifice.radius,
            d.orifice.length,
            d.air.ambient_pressure,
            d.air.ambient_density,
            d.air.kinematic_viscosity,
            d.air.mean_free_path,
        ]
        .iter()
        .map(|x| x.to_bits())
        .collect()
    }

    #[test]
    fn preset_files_pass_the_device_file_checks() {
        for p in [Preset::Crook, Preset::PressureJump] {
            parse_device_file(preset_text(p), Path::new(preset_path(p)))
                .unwrap_or_else(|e| panic!("{e}"));
        }
    }

    #[test]
    fn presets_as_device_files_are_the_model_presets_bit_for_bit() {
        let crook = DeviceSpec {
            preset: Some(Preset::Crook),
            ..DeviceSpec::default()
        };
        let built = build_device(&crook, 20).unwrap();
        assert_eq!(bits(&built), bits(&Device::crook()));
        assert_eq!(built.name, Device::crook().name);
        for (g_um, factor, nodes) in [(1.0, 1.0, 20), (625.0, 1.0, 20), (3.7, 0.5, 31)] {
            let spec = DeviceSpec {
                preset: Some(Preset::PressureJump),
                g_um: Some(g_um),
                damping_factor: Some(factor),
                ..DeviceSpec::default()
            };
            let built = build_device(&spec, nodes).unwrap();
            let g = g_um * 1e-6;
            let model = Device::pressure_jump(g, 10.0 * g, factor, nodes).unwrap();
            assert_eq!(bits(&built), bits(&model), "g = {g_um} µm");
            assert_eq!(built.name, model.name);
        }
    }

    #[test]
    fn overlay_is_idempotent_and_a_new_material_drops_the_old_constants() {
        let spec = DeviceSpec {
            preset: Some(Preset::Crook),
            diaphragm_youngs_modulus_gpa: Some(100.0),
            ..DeviceSpec::default()
        };
        let once = spec.effective();
        assert_eq!(once.effective(), once);
        let swapped = DeviceSpec {
            base: Some(Box::new(once)),
            diaphragm_material: Some("stainless_steel_304".into()),
            ..DeviceSpec::default()
        };
        let d = build_device(&swapped, 20).unwrap();
        assert_eq!(d.diaphragm.material, material("ss304").unwrap().material);
    }
}
