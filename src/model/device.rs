//! Actuator devices as values: geometry, materials and the gas, with the paper's two
//! devices as presets.
//!
//! * [`Device::crook`] — the synthetic-jet actuator of Crook et al. used for validation
//!   (paper, "Model Validation"): every number is the paper's.
//! * [`Device::pressure_jump`] — the g-scaled pressure-jump device of Figs. 5–8:
//!   H = 50g, R_d = 50g, t_d = g, R_p = 43g, t_p = 1.22g, l = 10g, same materials.
//!
//! Two numbers the paper does not give are named constants with their source:
//! [`PZT5A_D31`] and the drive field [`DRIVE_FIELD`].

use crate::error::{ModelError, Result, require_non_negative, require_positive};
use crate::model::air::Air;
use crate::model::laminate::{Laminate, Material, SectionProperties};
use crate::model::modal::fundamental_mode;
use crate::model::orifice::slip::MAX_SLIP_KNUDSEN;
use crate::model::orifice::{MaxwellSlip, OrificeGeometry};
use crate::model::plate::{Plate, PlateSpec};
use std::f64::consts::PI;

/// |d31| of PZT-5A, m/V: −171 pC/N (Jaffe, Cook & Jaffe, *Piezoelectric Ceramics*, 1971;
/// the same value appears on PZT-5A/Navy type II datasheets). The paper's E_p = 63 GPa is
/// PZT-5A's short-circuit modulus (1/s₁₁ᴱ ≈ 61 GPa), so it is the natural match.
pub const PZT5A_D31: f64 = 171e-12;

/// Drive field amplitude V/t_p, V/m: 0.2 V/µm, i.e. 20 V across the Crook device's
/// 0.1 mm PZT. A field well below the ≈ 0.5–1 V/µm at which soft PZT starts to depole
/// under a reversing field, and a typical amplitude for buzzer-type elements. The paper
/// gives no voltage; its results on optimal *dimensions* are linear-regime results that
/// barely depend on it (REPORT.md shows the sensitivity).
pub const DRIVE_FIELD: f64 = 0.2e6;

/// Crook device's brass diaphragm (E, ν, ρ from the paper).
pub const CROOK_DIAPHRAGM: Material = Material {
    youngs_modulus: 110e9,
    poisson_ratio: 0.35,
    density: 8520.0,
};

/// Crook device's PZT (E, ν, ρ from the paper).
pub const CROOK_PZT: Material = Material {
    youngs_modulus: 63e9,
    poisson_ratio: 0.3,
    density: 7600.0,
};

/// The clamped diaphragm.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Diaphragm {
    /// Clamped radius R_d, m.
    pub radius: f64,
    /// Thickness t_d, m.
    pub thickness: f64,
    /// Material.
    pub material: Material,
    /// Structural damping d of Eq. 1, N·s/m³.
    pub damping: f64,
}

/// The PZT disk bonded to the diaphragm.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Piezo {
    /// Radius R_p, m (0 for a bare plate).
    pub radius: f64,
    /// Thickness t_p, m.
    pub thickness: f64,
    /// Material.
    pub material: Material,
    /// Magnitude of the transverse piezoelectric coefficient d31, m/V.
    pub d31: f64,
}

/// A complete diaphragm–cavity–orifice actuator.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Device {
    /// Display name.
    pub name: String,
    /// The diaphragm.
    pub diaphragm: Diaphragm,
    /// The PZT disk.
    pub piezo: Piezo,
    /// Cavity height H (diaphragm to lid), m; the cavity is a cylinder of radius R_d.
    pub cavity_height: f64,
    /// The orifice in the lid.
    pub orifice: OrificeGeometry,
    /// The gas.
    pub air: Air,
    /// The orifice's wall condition: `None` no slip (the paper's, the default), or
    /// Maxwell's first-order slip ([`crate::model::orifice::slip`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub orifice_slip: Option<MaxwellSlip>,
}

/// A condition under which the model's assumptions weaken; the run goes on.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Warning {
    /// Stable identifier, e.g. `knudsen_slip`.
    pub code: String,
    /// Explanation with the numbers.
    pub message: String,
}

/// Orifice-to-cap area ratio above which the cavity model's "orifice area ≪ cap area"
/// is considered violated (paper, "Cavity").
pub const MAX_AREA_RATIO: f64 = 0.1;

impl Device {
    /// The Crook et al. synthetic-jet device (paper, "Model Validation"). The orifice
    /// radius is the swept variable of Fig. 3; the preset uses Crook et al.'s measured
    /// optimum, 0.5 mm.
    pub fn crook() -> Device {
        Device {
            name: "Crook et al. synthetic jet".into(),
            diaphragm: Diaphragm {
                radius: 12.7e-3,
                thickness: 0.1e-3,
                material: CROOK_DIAPHRAGM,
                damping: 7e3,
            },
            piezo: Piezo {
                radius: 11e-3,
                thickness: 0.1e-3,
                material: CROOK_PZT,
                d31: PZT5A_D31,
            },
            cavity_height: 2e-3,
            orifice: OrificeGeometry {
                radius: 0.5e-3,
                length: 1.6e-3,
            },
            air: Air::PAPER,
            orifice_slip: None,
        }
    }

    /// The pressure-jump device of scale `g` (m) with orifice radius `orifice_radius`
    /// (m). Its damping is the critical damping of the plate's fundamental mode on a
    /// grid of `diaphragm_nodes` nodes (the paper's "critical level of diaphragm
    /// damping"), scaled by `damping_factor` (1 = critical).
    pub fn pressure_jump(
        g: f64,
        orifice_radius: f64,
        damping_factor: f64,
        diaphragm_nodes: usize,
    ) -> Result<Device> {
        require_non_negative("damping_factor", damping_factor)?;
        let mut device = Device::pressure_jump_undamped(g, orifice_radius)?;
        device.diaphragm.damping = damping_factor * device.critical_damping(diaphragm_nodes)?;
        Ok(device)
    }

    /// The pressure-jump geometry of scale `g` with no structural damping (to be set,
    /// e.g. from [`Device::critical_damping`] once any overrides are applied).
    pub fn pressure_jump_undamped(g: f64, orifice_radius: f64) -> Result<Device> {
        require_positive("g", g)?;
        let device = Device {
            name: format!("pressure-jump device, g = {:.4} µm", g * 1e6),
            diaphragm: Diaphragm {
                radius: 50.0 * g,
                thickness: g,
                material: CROOK_DIAPHRAGM,
                damping: 0.0,
            },
            piezo: Piezo {
                radius: 43.0 * g,
                thickness: 1.22 * g,
                material: CROOK_PZT,
                d31: PZT5A_D31,
            },
            cavity_height: 50.0 * g,
            orifice: OrificeGeometry {
                radius: orifice_radius,
                length: 10.0 * g,
            },
            air: Air::PAPER,
            orifice_slip: None,
        };
        device.validate()?;
        Ok(device)
    }

    /// Structural damping d that critically damps the plate's fundamental mode on a
    /// grid of `diaphragm_nodes` nodes, N·s/m³.
    pub fn critical_damping(&self, diaphragm_nodes: usize) -> Result<f64> {
        let plate = Plate::new(self.plate_spec(diaphragm_nodes))?;
        Ok(fundamental_mode(&plate)?.critical_damping)
    }

    /// Drive voltage giving the field [`DRIVE_FIELD`] across this device's PZT, V.
    pub fn reference_voltage(&self) -> f64 {
        DRIVE_FIELD * self.piezo.thickness
    }

    /// The laminate of r < R_p.
    pub fn laminate(&self) -> Laminate {
        Laminate {
            diaphragm: self.diaphragm.material,
            diaphragm_thickness: self.diaphragm.thickness,
            piezo: self.piezo.material,
            piezo_thickness: self.piezo.thickness,
        }
    }

    /// Plate specification on `n_nodes` radial nodes.
    pub fn plate_spec(&self, n_nodes: usize) -> PlateSpec {
        let lam = self.laminate();
        PlateSpec {
            radius: self.diaphragm.radius,
            piezo_radius: self.piezo.radius,
            inner: lam.section(),
            outer: SectionProperties::homogeneous(
                &self.diaphragm.material,
                self.diaphragm.thickness,
            ),
            damping: self.diaphragm.damping,
            moment_per_volt: lam.moment_per_volt(self.piezo.d31),
            n_nodes,
        }
    }

    /// Cavity volume at rest V₀ = πR_d²H, m³.
    pub fn cavity_volume(&self) -> f64 {
        PI * self.diaphragm.radius.powi(2) * self.cavity_height
    }

    /// Checks every number; errors name the field and the allowed range.
    pub fn validate(&self) -> Result<()> {
        let d = &self.diaphragm;
        let p = &self.piezo;
        require_positive("diaphragm_radius", d.radius)?;
        require_positive("diaphragm_thickness", d.thickness)?;
        d.material.validate("diaphragm")?;
        require_non_negative("structural_damping", d.damping)?;
        require_non_negative("piezo_radius", p.radius)?;
        if p.radius > d.radius {
            return Err(ModelError::InvalidParameter {
                name: "piezo_radius",
                value: p.radius,
                allowed: format!("<= diaphragm_radius ({:e} m)", d.radius),
            });
        }
        require_positive("piezo_thickness", p.thickness)?;
        p.material.validate("piezo")?;
        require_non_negative("d31", p.d31)?;
        require_positive("cavity_height", self.cavity_height)?;
        require_positive("orifice_radius", self.orifice.radius)?;
        require_positive("orifice_length", self.orifice.length)?;
        if self.orifice.radius >= d.radius {
            return Err(ModelError::InvalidParameter {
                name: "orifice_radius",
                value: self.orifice.radius,
                allowed: format!(
                    "< diaphragm_radius ({:e} m): the orifice must fit in the cavity cap",
                    d.radius
                ),
            });
        }
        if let Some(s) = &self.orifice_slip {
            s.validate()?;
        }
        self.air.validate()
    }

    /// Knudsen number λ/(2R_o) of the orifice (Eq. 6, on the diameter as in the paper).
    pub fn knudsen_number(&self) -> f64 {
        self.air.mean_free_path / (2.0 * self.orifice.radius)
    }

    /// Wall slip length ℓ_s of the orifice, m (0 without slip).
    pub fn slip_length(&self) -> f64 {
        self.orifice_slip
            .map_or(0.0, |s| s.slip_length(self.air.mean_free_path))
    }

    /// Physical-regime warnings (Kn, orifice-to-cap area, fully developed flow).
    pub fn warnings(&self) -> Vec<Warning> {
        let mut out = vec![];
        let kn = self.knudsen_number();
        if kn > MAX_SLIP_KNUDSEN {
            out.push(Warning {
                code: "knudsen_transition".into(),
                message: match self.orifice_slip {
                    None => format!(
                        "Kn = {kn:.3} > 0.1 (transition regime): the continuum orifice model is invalid"
                    ),
                    Some(_) => format!(
                        "Kn = {kn:.3} > {MAX_SLIP_KNUDSEN} (transition regime): beyond first-order Maxwell slip's validity, the orifice flow is uncertain by O(Kn²)"
                    ),
                },
            });
        } else if kn > 0.01 && self.orifice_slip.is_none() {
            out.push(Warning {
                code: "knudsen_slip".into(),
                message: format!("Kn = {kn:.4} > 0.01 (slip regime, Eq. 6): no-slip walls overestimate the orifice's resistance"),
            });
        }
        let ratio = (self.orifice.radius / self.diaphragm.radius).powi(2);
        if ratio > MAX_AREA_RATIO {
            out.push(Warning {
                code: "orifice_area".into(),
                message: format!(
                    "orifice/cap area ratio {ratio:.3} > {MAX_AREA_RATIO}: the cavity model assumes the orifice area is much smaller than the cap's"
                ),
            });
        }
        let slender = self.orifice.length / self.orifice.radius;
        if slender < 2.0 {
            out.push(Warning {
                code: "orifice_short".into(),
                message: format!("l/R_o = {slender:.2} < 2: fully developed pipe flow is a poor assumption for so short an orifice"),
            });
        }
        out
    }
}
