//! Materials and the diaphragm + PZT laminate (paper Eqs. 2, 4 and 5).
//!
//! Over r < R_p the diaphragm and the bonded PZT disk bend as one section. This file
//! turns the two layers into the section properties the plate solver needs: the
//! effective flexural rigidity `B_e` (Eq. 4) about the neutral surface `z_n` (Eq. 5),
//! the effective Poisson ratio, the summed mass per area, and the bending moment that
//! the PZT's free strain induces.
//!
//! Coordinates: z is measured from the bonded interface, the diaphragm occupies
//! 0 ≤ z ≤ t_d and the PZT −t_p ≤ z ≤ 0, which is the convention that makes Eqs. 4
//! and 5 come out exactly as printed.
//!
//! **Effective Poisson ratio.** The paper only says it is chosen so the composite
//! section stores the same bending energy as the two materials would. We use the
//! laminate's own ratio ν_e = D₁₂/D₁₁, where D₁₁ = Σ E_j/(1−ν_j²)·I_j and
//! D₁₂ = Σ E_j ν_j/(1−ν_j²)·I_j are the classical-lamination bending stiffnesses about
//! z_n (I_j = ∫(z − z_n)² dz over layer j): with it the plate's energy density
//! B(κ_r² + 2ν κ_r κ_θ + κ_θ²)/2 has the laminate's ratio of coupling to direct
//! stiffness. `B_e` itself is then Eq. 4 with this ν_e, as the paper prints it.
//!
//! **Piezo moment.** The free in-plane strain of the PZT, Λ = d31·V/t_p (isotropic),
//! is resisted by the section; with the neutral surface of Eq. 5 the net in-plane force
//! vanishes and what remains is a moment per unit length, uniform over r < R_p:
//! M_p = E_p/(1−ν_p)·Λ·t_p·(t_p/2 + z_n) (the biaxial modulus, because the strain is
//! equi-biaxial). Being uniform, its divergence only acts at r = R_p, as a line moment:
//! the paper's "fictitious vertical forcing".

use crate::error::{ModelError, Result, require_positive};

/// An isotropic elastic solid.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Material {
    /// Young's modulus E, Pa.
    pub youngs_modulus: f64,
    /// Poisson's ratio ν, dimensionless.
    pub poisson_ratio: f64,
    /// Density ρ, kg/m³.
    pub density: f64,
}

impl Material {
    /// Checks E > 0, ρ > 0 and −1 < ν < 0.5.
    pub fn validate(&self, prefix: &'static str) -> Result<()> {
        require_positive(prefix_name(prefix, "youngs_modulus"), self.youngs_modulus)?;
        require_positive(prefix_name(prefix, "density"), self.density)?;
        if !(self.poisson_ratio.is_finite()
            && self.poisson_ratio > -1.0
            && self.poisson_ratio < 0.5)
        {
            return Err(ModelError::InvalidParameter {
                name: prefix_name(prefix, "poisson_ratio"),
                value: self.poisson_ratio,
                allowed: "in (-1, 0.5)".into(),
            });
        }
        Ok(())
    }

    /// Flexural rigidity of a homogeneous plate of thickness `t` (Eq. 2), N·m.
    pub fn flexural_rigidity(&self, thickness: f64) -> f64 {
        self.youngs_modulus * thickness.powi(3) / (12.0 * (1.0 - self.poisson_ratio.powi(2)))
    }
}

/// Parameter names are `&'static str`; the two layers get distinct names so that an
/// error says which layer is wrong.
fn prefix_name(prefix: &'static str, field: &'static str) -> &'static str {
    match (prefix, field) {
        ("diaphragm", "youngs_modulus") => "diaphragm.youngs_modulus",
        ("diaphragm", "density") => "diaphragm.density",
        ("diaphragm", "poisson_ratio") => "diaphragm.poisson_ratio",
        ("piezo", "youngs_modulus") => "piezo.youngs_modulus",
        ("piezo", "density") => "piezo.density",
        ("piezo", "poisson_ratio") => "piezo.poisson_ratio",
        _ => field,
    }
}

/// Bending properties of one radial section of the plate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionProperties {
    /// Flexural rigidity B (Eq. 2) or B_e (Eq. 4), N·m.
    pub rigidity: f64,
    /// (Effective) Poisson ratio.
    pub poisson_ratio: f64,
    /// Mass per unit area ρ_d t_d (+ ρ_p t_p), kg/m².
    pub mass_per_area: f64,
}

impl SectionProperties {
    /// A homogeneous plate section.
    pub fn homogeneous(material: &Material, thickness: f64) -> Self {
        SectionProperties {
            rigidity: material.flexural_rigidity(thickness),
            poisson_ratio: material.poisson_ratio,
            mass_per_area: material.density * thickness,
        }
    }
}

/// The diaphragm + PZT laminate of r < R_p.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Laminate {
    /// Diaphragm material and thickness t_d (m).
    pub diaphragm: Material,
    /// Diaphragm thickness t_d, m.
    pub diaphragm_thickness: f64,
    /// PZT material.
    pub piezo: Material,
    /// PZT thickness t_p, m.
    pub piezo_thickness: f64,
}

impl Laminate {
    /// Neutral-surface position z_n from the interface (Eq. 5), m.
    pub fn neutral_surface(&self) -> f64 {
        let (ed, td, ep, tp) = self.layers();
        0.5 * (ed * td * td - ep * tp * tp) / (ed * td + ep * tp)
    }

    /// Second moments of area about z_n of the diaphragm and PZT layers, m³ (per width).
    fn second_moments(&self) -> (f64, f64) {
        let zn = self.neutral_surface();
        let (_, td, _, tp) = self.layers();
        let diaphragm = ((td - zn).powi(3) + zn.powi(3)) / 3.0;
        let piezo = ((tp + zn).powi(3) - zn.powi(3)) / 3.0;
        (diaphragm, piezo)
    }

    fn layers(&self) -> (f64, f64, f64, f64) {
        (
            self.diaphragm.youngs_modulus,
            self.diaphragm_thickness,
            self.piezo.youngs_modulus,
            self.piezo_thickness,
        )
    }

    /// Effective Poisson ratio ν_e = D₁₂/D₁₁ of the laminate (see the module docs).
    pub fn effective_poisson_ratio(&self) -> f64 {
        let (id, ip) = self.second_moments();
        let (d, p) = (&self.diaphragm, &self.piezo);
        let plane = |m: &Material| m.youngs_modulus / (1.0 - m.poisson_ratio.powi(2));
        let d11 = plane(d) * id + plane(p) * ip;
        let d12 = plane(d) * d.poisson_ratio * id + plane(p) * p.poisson_ratio * ip;
        d12 / d11
    }

    /// Effective flexural rigidity B_e (Eq. 4), N·m.
    pub fn effective_rigidity(&self) -> f64 {
        let zn = self.neutral_surface();
        let (ed, td, ep, tp) = self.layers();
        let nu = self.effective_poisson_ratio();
        (ed * (td - zn).powi(3) + ep * (tp + zn).powi(3) + zn.powi(3) * (ed - ep))
            / (3.0 * (1.0 - nu * nu))
    }

    /// Mass per unit area ρ_d t_d + ρ_p t_p, kg/m².
    pub fn mass_per_area(&self) -> f64 {
        self.diaphragm.density * self.diaphragm_thickness
            + self.piezo.density * self.piezo_thickness
    }

    /// Section properties of the laminate region.
    pub fn section(&self) -> SectionProperties {
        SectionProperties {
            rigidity: self.effective_rigidity(),
            poisson_ratio: self.effective_poisson_ratio(),
            mass_per_area: self.mass_per_area(),
        }
    }

    /// Piezo-induced bending moment per unit length per unit free strain, N·m/m:
    /// M_p / Λ = E_p/(1−ν_p)·t_p·(t_p/2 + z_n) (module docs).
    pub fn moment_per_strain(&self) -> f64 {
        let p = &self.piezo;
        let tp = self.piezo_thickness;
        p.youngs_modulus / (1.0 - p.poisson_ratio) * tp * (0.5 * tp + self.neutral_surface())
    }

    /// Piezo-induced moment for a drive voltage, N·m/m: M_p = (M_p/Λ)·d31·V/t_p.
    /// `d31` is the magnitude of the transverse piezoelectric coefficient, m/V.
    pub fn moment_per_volt(&self, d31: f64) -> f64 {
        self.moment_per_strain() * d31 / self.piezo_thickness
    }
}
