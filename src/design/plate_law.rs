//! The diaphragm's monomial laws: mean deflection, pressure compliance and mode-1
//! frequency of a plate of fixed proportions, as exact power laws in R_d and t_d with
//! coefficients taken from the plate solver at one reference size.
//!
//! # Why they are monomials (derivation)
//! Fix the proportions — R_p = ρ_r·R_d, t_p = ρ_t·t_d — and the materials. Then:
//! * the neutral surface (Eq. 5) z_n ∝ t_d and the rigidities (Eqs. 2, 4) B ∝ t_d³ in
//!   both regions, the mass per area ∝ t_d;
//! * the piezo moment M_p = E_p/(1−ν_p)·Λ·t_p(t_p/2 + z_n) with Λ = d31·V/t_p: at a fixed
//!   field E = V/t_p, M_p ∝ E·t_d²;
//! * the plate equation B∇⁴w = (moment and pressure loads) with every length scaled by
//!   R_d gives w ∝ M_p R_d²/B under the moment and w ∝ p R_d⁴/B under a pressure.
//!
//! Hence, with constants that depend only on the proportions, the materials and the grid:
//! * mean deflection under the drive: w̄ = C_w·E·R_d²/t_d (also the centre deflection);
//! * mean deflection per unit pressure: w̄/p = C_p·R_d⁴/t_d³;
//! * mode-1 frequency: f₁ ∝ √(B/(ρt))/R_d² ⇒ f₁ = C_f·t_d/R_d²;
//! * critical damping of mode 1 (2ω₁·modal mass/modal area): d_c = C_d·t_d²/R_d².
//!
//! The laws hold exactly for the *discrete* plate too: the radial grid is built from
//! R_p/R_d and the node count only, so every stiffness entry scales as B/R_d², every
//! nodal area as R_d², and the piezo load as M_p. The coefficients are therefore taken
//! from the solver ([`Plate::static_deflection`], [`Plate::mean_deflection`],
//! [`modal_analysis`]) at one size and are exact at every other size on the same number
//! of nodes; the tests check that against the solver.

use crate::error::Result;
use crate::model::device::Device;
use crate::model::modal::modal_analysis;
use crate::model::plate::Plate;

/// What the plate solver gives at one size.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PlateResponse {
    /// Mean deflection per unit drive field, m per (V/m).
    pub mean_deflection_per_field: f64,
    /// Centre deflection per unit drive field, m per (V/m).
    pub centre_deflection_per_field: f64,
    /// Mean deflection per unit uniform pressure, m/Pa.
    pub mean_deflection_per_pressure: f64,
    /// Undamped mode-1 frequency, Hz.
    pub mode1_frequency_hz: f64,
    /// Structural damping that critically damps mode 1, N·s/m³.
    pub critical_damping: f64,
}

/// The monomial coefficients for one set of proportions, materials and node count.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PlateLaws {
    /// R_p/R_d.
    pub piezo_radius_ratio: f64,
    /// t_p/t_d.
    pub piezo_thickness_ratio: f64,
    /// Radial nodes of the plate solver.
    pub nodes: usize,
    /// C_w of w̄ = C_w·E·R_d²/t_d (E the drive field, V/m), m/V.
    pub mean_deflection: f64,
    /// Same for the centre deflection, m/V.
    pub centre_deflection: f64,
    /// C_p of w̄/p = C_p·R_d⁴/t_d³, 1/Pa.
    pub pressure_compliance: f64,
    /// C_f of f₁ = C_f·t_d/R_d², m/s.
    pub frequency: f64,
    /// C_d of d_c = C_d·t_d²/R_d², N·s/m³.
    pub critical_damping: f64,
}

/// The template device resized to diaphragm radius `radius` and thickness
/// `thickness` (m), the PZT keeping the template's proportions.
pub fn resized(template: &Device, radius: f64, thickness: f64) -> Device {
    let mut d = template.clone();
    let rr = template.piezo.radius / template.diaphragm.radius;
    let tr = template.piezo.thickness / template.diaphragm.thickness;
    d.diaphragm.radius = radius;
    d.diaphragm.thickness = thickness;
    d.piezo.radius = rr * radius;
    d.piezo.thickness = tr * thickness;
    d
}

/// Solves the plate of `template` resized to (`radius`, `thickness`) on `nodes` nodes.
pub fn plate_response(
    template: &Device,
    radius: f64,
    thickness: f64,
    nodes: usize,
) -> Result<PlateResponse> {
    let device = resized(template, radius, thickness);
    let plate = Plate::new(device.plate_spec(nodes))?;
    // A unit field: the voltage across the PZT is t_p × 1 V/m.
    let w = plate.static_deflection(0.0, device.piezo.thickness)?;
    let wp = plate.static_deflection(1.0, 0.0)?;
    let modal = modal_analysis(&plate, 1)?;
    let mode = modal.fundamental();
    Ok(PlateResponse {
        mean_deflection_per_field: plate.mean_deflection(&w),
        centre_deflection_per_field: w[0],
        mean_deflection_per_pressure: plate.mean_deflection(&wp),
        mode1_frequency_hz: mode.frequency_hz,
        critical_damping: mode.critical_damping,
    })
}

impl PlateLaws {
    /// Coefficients from the solver at the template's own diaphragm size.
    pub fn from_solver(template: &Device, nodes: usize) -> Result<PlateLaws> {
        let r = template.diaphragm.radius;
        let t = template.diaphragm.thickness;
        let s = plate_response(template, r, t, nodes)?;
        Ok(PlateLaws {
            piezo_radius_ratio: template.piezo.radius / r,
            piezo_thickness_ratio: template.piezo.thickness / t,
            nodes,
            // The sign of the deflection only says which way the PZT bends the plate;
            // the design drives it into the cavity, so magnitudes are used.
            mean_deflection: s.mean_deflection_per_field.abs() * t / (r * r),
            centre_deflection: s.centre_deflection_per_field.abs() * t / (r * r),
            pressure_compliance: s.mean_deflection_per_pressure.abs() * t.powi(3) / r.powi(4),
            frequency: s.mode1_frequency_hz * r * r / t,
            critical_damping: s.critical_damping * r * r / (t * t),
        })
    }

    /// The laws evaluated at (R_d, t_d): what the solver would give there.
    pub fn predict(&self, radius: f64, thickness: f64) -> PlateResponse {
        let (r, t) = (radius, thickness);
        PlateResponse {
            mean_deflection_per_field: self.mean_deflection * r * r / t,
            centre_deflection_per_field: self.centre_deflection * r * r / t,
            mean_deflection_per_pressure: self.pressure_compliance * r.powi(4) / t.powi(3),
            mode1_frequency_hz: self.frequency * t / (r * r),
            critical_damping: self.critical_damping * t * t / (r * r),
        }
    }
}
