//! The device parameters a tolerance study can scatter, by name.
//!
//! Each has a canonical key — the stem of the experiment file's override key without its
//! unit (`orifice_radius` for `orifice_radius_mm`, `d31` for `d31_pm_per_v`) — its SI unit,
//! its physical range (what the truncation of its distribution keeps), and get/set on a
//! [`Device`]. Values are SI throughout.
//!
//! Ranges: sizes, moduli and densities > 0; damping, |d31| and the PZT radius ≥ 0 (a PZT of
//! radius 0 is a bare plate); Poisson's ratio in (0, 0.5) — narrower than the model's
//! (−1, 0.5) because no diaphragm or piezoceramic film of a MEMS actuator is auxetic. Ranges
//! that couple two parameters (R_p ≤ R_d, R_o < R_d) are not truncations: a sample that
//! breaks one fails [`Device::validate`] and is counted as a failed sample.
//!
//! The structural damping d is a material-and-mounting property: scattering the thickness
//! leaves d at its value (so a device designed critically damped may come out under- or
//! over-damped), unless `structural_damping` itself is toleranced.

use super::distribution::{Distribution, PhysicalRange, Tolerance};
use super::{Result, find_by_key};
use crate::model::device::Device;

/// A toleranceable parameter of a [`Device`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DeviceParameter {
    /// Orifice radius R_o, m.
    OrificeRadius,
    /// Orifice length l, m.
    OrificeLength,
    /// Cavity height H, m.
    CavityHeight,
    /// Diaphragm (clamped) radius R_d, m.
    DiaphragmRadius,
    /// Diaphragm thickness t_d, m.
    DiaphragmThickness,
    /// PZT radius R_p, m.
    PiezoRadius,
    /// PZT thickness t_p, m.
    PiezoThickness,
    /// |d31| of the PZT, m/V.
    D31,
    /// Structural damping d of Eq. 1, N·s/m³.
    StructuralDamping,
    /// Young's modulus of the diaphragm, Pa.
    DiaphragmYoungsModulus,
    /// Poisson's ratio of the diaphragm.
    DiaphragmPoissonRatio,
    /// Density of the diaphragm, kg/m³.
    DiaphragmDensity,
    /// Young's modulus of the PZT, Pa.
    PiezoYoungsModulus,
    /// Poisson's ratio of the PZT.
    PiezoPoissonRatio,
    /// Density of the PZT, kg/m³.
    PiezoDensity,
}

use DeviceParameter as P;

const POISSON: PhysicalRange = PhysicalRange::open(0.0, 0.5);

impl DeviceParameter {
    /// Every parameter, in the order of the table.
    pub const ALL: [DeviceParameter; 15] = [
        P::OrificeRadius,
        P::OrificeLength,
        P::CavityHeight,
        P::DiaphragmRadius,
        P::DiaphragmThickness,
        P::PiezoRadius,
        P::PiezoThickness,
        P::D31,
        P::StructuralDamping,
        P::DiaphragmYoungsModulus,
        P::DiaphragmPoissonRatio,
        P::DiaphragmDensity,
        P::PiezoYoungsModulus,
        P::PiezoPoissonRatio,
        P::PiezoDensity,
    ];

    /// The canonical key.
    pub fn key(self) -> &'static str {
        match self {
            P::OrificeRadius => "orifice_radius",
            P::OrificeLength => "orifice_length",
            P::CavityHeight => "cavity_height",
            P::DiaphragmRadius => "diaphragm_radius",
            P::DiaphragmThickness => "diaphragm_thickness",
            P::PiezoRadius => "piezo_radius",
            P::PiezoThickness => "piezo_thickness",
            P::D31 => "d31",
            P::StructuralDamping => "structural_damping",
            P::DiaphragmYoungsModulus => "diaphragm_youngs_modulus",
            P::DiaphragmPoissonRatio => "diaphragm_poisson_ratio",
            P::DiaphragmDensity => "diaphragm_density",
            P::PiezoYoungsModulus => "piezo_youngs_modulus",
            P::PiezoPoissonRatio => "piezo_poisson_ratio",
            P::PiezoDensity => "piezo_density",
        }
    }

    /// The SI unit of its values.
    pub fn unit(self) -> &'static str {
        match self {
            P::OrificeRadius
            | P::OrificeLength
            | P::CavityHeight
            | P::DiaphragmRadius
            | P::DiaphragmThickness
            | P::PiezoRadius
            | P::PiezoThickness => "m",
            P::D31 => "m/V",
            P::StructuralDamping => "N·s/m³",
            P::DiaphragmYoungsModulus | P::PiezoYoungsModulus => "Pa",
            P::DiaphragmPoissonRatio | P::PiezoPoissonRatio => "-",
            P::DiaphragmDensity | P::PiezoDensity => "kg/m³",
        }
    }

    /// The values it can physically take (module docs).
    pub fn range(self) -> PhysicalRange {
        match self {
            P::PiezoRadius | P::D31 | P::StructuralDamping => PhysicalRange::NON_NEGATIVE,
            P::DiaphragmPoissonRatio | P::PiezoPoissonRatio => POISSON,
            _ => PhysicalRange::POSITIVE,
        }
    }

    /// The parameter of key `name`; an unknown name gets the nearest key.
    pub fn from_key(name: &str) -> Result<DeviceParameter> {
        find_by_key(
            "toleranced parameter",
            name,
            &DeviceParameter::ALL,
            Self::key,
        )
    }

    /// Its distribution about its value in `nominal` under `tolerance`, truncated to its
    /// physical range.
    pub fn distribution(self, nominal: &Device, tolerance: &Tolerance) -> Result<Distribution> {
        Distribution::new(self.key(), self.get(nominal), tolerance, self.range())
    }

    /// Its value in `device`.
    pub fn get(self, device: &Device) -> f64 {
        let (d, p) = (&device.diaphragm, &device.piezo);
        match self {
            P::OrificeRadius => device.orifice.radius,
            P::OrificeLength => device.orifice.length,
            P::CavityHeight => device.cavity_height,
            P::DiaphragmRadius => d.radius,
            P::DiaphragmThickness => d.thickness,
            P::PiezoRadius => p.radius,
            P::PiezoThickness => p.thickness,
            P::D31 => p.d31,
            P::StructuralDamping => d.damping,
            P::DiaphragmYoungsModulus => d.material.youngs_modulus,
            P::DiaphragmPoissonRatio => d.material.poisson_ratio,
            P::DiaphragmDensity => d.material.density,
            P::PiezoYoungsModulus => p.material.youngs_modulus,
            P::PiezoPoissonRatio => p.material.poisson_ratio,
            P::PiezoDensity => p.material.density,
        }
    }

    /// Sets its value in `device` (no check: see [`apply`]).
    pub fn set(self, device: &mut Device, value: f64) {
        let slot = match self {
            P::OrificeRadius => &mut device.orifice.radius,
            P::OrificeLength => &mut device.orifice.length,
            P::CavityHeight => &mut device.cavity_height,
            P::DiaphragmRadius => &mut device.diaphragm.radius,
            P::DiaphragmThickness => &mut device.diaphragm.thickness,
            P::PiezoRadius => &mut device.piezo.radius,
            P::PiezoThickness => &mut device.piezo.thickness,
            P::D31 => &mut device.piezo.d31,
            P::StructuralDamping => &mut device.diaphragm.damping,
            P::DiaphragmYoungsModulus => &mut device.diaphragm.material.youngs_modulus,
            P::DiaphragmPoissonRatio => &mut device.diaphragm.material.poisson_ratio,
            P::DiaphragmDensity => &mut device.diaphragm.material.density,
            P::PiezoYoungsModulus => &mut device.piezo.material.youngs_modulus,
            P::PiezoPoissonRatio => &mut device.piezo.material.poisson_ratio,
            P::PiezoDensity => &mut device.piezo.material.density,
        };
        *slot = value;
    }
}

/// `nominal` with `parameters[k]` set to `values[k]`, checked by [`Device::validate`].
pub fn apply(
    nominal: &Device,
    parameters: &[DeviceParameter],
    values: &[f64],
) -> crate::error::Result<Device> {
    let mut device = nominal.clone();
    for (p, &v) in parameters.iter().zip(values) {
        p.set(&mut device, v);
    }
    device.validate()?;
    Ok(device)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_parameter_round_trips_through_get_and_set_and_its_key() {
        let nominal = Device::crook();
        for (k, p) in DeviceParameter::ALL.into_iter().enumerate() {
            assert_eq!(DeviceParameter::from_key(p.key()), Ok(p));
            let mut d = nominal.clone();
            let v = 0.25 + 0.01 * k as f64;
            p.set(&mut d, v);
            assert_eq!(p.get(&d), v);
            // Only that field changed.
            p.set(&mut d, p.get(&nominal));
            assert_eq!(d, nominal, "{}", p.key());
            assert!(p.range().contains(p.get(&nominal)), "{}", p.key());
        }
    }

    #[test]
    fn an_unknown_name_suggests_the_nearest_key() {
        let e = DeviceParameter::from_key("diaphragm_thickness_um").expect_err("unknown");
        let msg = e.to_string();
        assert!(msg.contains("did you mean `diaphragm_thickness`?"), "{msg}");
        assert!(msg.contains("piezo_density"), "{msg}");
        let e = DeviceParameter::from_key("colour").expect_err("unknown");
        assert!(!e.to_string().contains("did you mean"), "{e}");
    }

    #[test]
    fn a_sample_breaking_a_coupled_range_fails_validation() {
        let nominal = Device::crook();
        let too_wide = 2.0 * nominal.diaphragm.radius;
        let e = apply(&nominal, &[P::PiezoRadius], &[too_wide]).expect_err("R_p > R_d");
        assert!(e.to_string().contains("piezo_radius"), "{e}");
    }
}
