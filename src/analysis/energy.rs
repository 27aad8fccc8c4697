//! The energy of an actuation: the PZT's capacitance, the charge and energy the supply
//! delivers, the work the PZT does on the plate, the work the plate does on the gas and
//! the kinetic energy the jet carries out. One small module, so that a per-cycle energy
//! budget of any run can reuse it.
//!
//! # The capacitance of a bonded PZT disc
//! A poled disc of radius R_p and thickness t_p between full electrodes is a
//! parallel-plate capacitor, C = ε·πR_p²/t_p (fringing is negligible: outside the
//! ceramic the permittivity is ε₀, 10⁻³ of the ceramic's). Which ε depends on what
//! holds the ceramic mechanically (IEEE Std 176-1987, §§ 4–5; Ikeda, *Fundamentals of
//! Piezoelectricity*, 1990, ch. 3):
//! * ε₃₃ᵀ (free, constant stress) when nothing constrains it;
//! * ε₃₃ˢ (clamped, constant strain in every direction), which applies only above the
//!   ceramic's own resonances — for a 1 µm film the thickness mode is near 2 GHz and
//!   the radial mode of a 65 µm disc near 10 MHz, far above a µs puff;
//! * for a thin layer bonded to a plate the thickness is free (σ₃ = 0) and the in-plane
//!   strain is what the plate allows. With D₃ = ε₃₃ᵀE₃ + d₃₁(σ₁ + σ₂) and equibiaxial
//!   σ = (S − d₃₁E₃)/(s₁₁ᴱ + s₁₂ᴱ):
//!   D₃ = [ε₃₃ᵀ − 2d₃₁²/(s₁₁ᴱ + s₁₂ᴱ)]E₃ + 2d₃₁S/(s₁₁ᴱ + s₁₂ᴱ).
//!   The bracket is the laterally clamped permittivity ε_p = ε₃₃ᵀ(1 − k_p²),
//!   k_p² = 2d₃₁²/((s₁₁ᴱ + s₁₂ᴱ)ε₃₃ᵀ) the planar coupling, with 1/(s₁₁ᴱ + s₁₂ᴱ) =
//!   E_p/(1 − ν_p) in the plate model's isotropic constants. The second term is the
//!   charge the plate's bending adds: the plate model's piezo load per volt Θ (the
//!   nodal force of 1 V) is, by reciprocity of the linear piezoelectric equations, the
//!   charge per unit nodal deflection. So the charge at voltage V and deflection w is
//!   Q = C_p·V + Θᵀw with C_p = ε_p·πR_p²/t_p, and at static equilibrium with the gas
//!   vented (w = K⁻¹ΘV) the effective capacitance is C_eff = C_p + ΘᵀK⁻¹Θ, between
//!   C_p and the free C_T = ε₃₃ᵀπR_p²/t_p.
//!
//! # The energy of a step
//! A source stepping to V and holding it delivers ∫V dQ = V·Q(t). Once the plate has
//! settled and the cavity vented that is C_eff·V², twice the ½C_eff·V² stored
//! (electrical field and plate strain), whatever resistance the charge flows through:
//! the other half is lost in the switch and the drive's resistance, in the plate's
//! damping and in the gas (the jet). Of the supply's energy, V·ΘᵀΔw is the work the PZT
//! does on the plate, ∫(P_c − P_a) dΔV the work the plate does on the cavity gas, and
//! ∫ ½ρ_a ⟨u₂³⟩ πR_o² dt the kinetic energy the jet carries out (⟨·⟩ the cross-section
//! mean of the outlet profile: with ⟨u₂³⟩ = α Ū³, α = 2 for a parabola, 1 for a plug).

use crate::error::Result;
use crate::model::actuator::{Actuator, Sample};
use crate::model::device::Device;
use crate::model::orifice::cross_section_mean;
use crate::model::plate::Plate;
use std::f64::consts::PI;

/// ε₀, F/m (CODATA 2018).
pub const VACUUM_PERMITTIVITY: f64 = 8.854_187_812_8e-12;

/// Parallel-plate capacitance ε·πR²/t of a disc, F.
pub fn disc_capacitance(permittivity: f64, radius: f64, thickness: f64) -> f64 {
    permittivity * PI * radius * radius / thickness
}

/// The laterally clamped permittivity ε₃₃ᵀ − 2d₃₁²E_p/(1 − ν_p) of a thin layer whose
/// thickness is free (module docs), F/m, from the free relative permittivity, |d31|
/// (m/V), Young's modulus (Pa) and Poisson's ratio of the ceramic.
pub fn laterally_clamped_permittivity(
    free_relative_permittivity: f64,
    d31: f64,
    youngs_modulus: f64,
    poisson_ratio: f64,
) -> f64 {
    free_relative_permittivity * VACUUM_PERMITTIVITY
        - 2.0 * d31 * d31 * youngs_modulus / (1.0 - poisson_ratio)
}

/// The PZT's capacitances, F.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Capacitances {
    /// Free ceramic, ε₃₃ᵀ: the upper bound.
    pub free: f64,
    /// Fully clamped ceramic, ε₃₃ˢ (above its resonances; None when not known).
    pub clamped: Option<f64>,
    /// Laterally clamped layer, ε₃₃ᵀ(1 − k_p²): the dielectric part C_p of the charge.
    pub laterally_clamped: f64,
    /// What the plate's bending adds at static equilibrium, ΘᵀK⁻¹Θ.
    pub coupling: f64,
    /// C_p + ΘᵀK⁻¹Θ: the bonded disc's low-frequency capacitance.
    pub effective: f64,
}

/// The capacitances of `device`'s PZT (relative permittivities ε₃₃ᵀ/ε₀ and, if known,
/// ε₃₃ˢ/ε₀), with the coupling from its plate on `nodes` nodes.
pub fn capacitances(
    device: &Device,
    free_relative_permittivity: f64,
    clamped_relative_permittivity: Option<f64>,
    nodes: usize,
) -> Result<Capacitances> {
    let p = &device.piezo;
    let disc = |eps: f64| disc_capacitance(eps, p.radius, p.thickness);
    let plate = Plate::new(device.plate_spec(nodes))?;
    let laterally_clamped = dielectric_capacitance(device, free_relative_permittivity);
    let coupling = coupling_capacitance(&plate)?;
    Ok(Capacitances {
        free: disc(free_relative_permittivity * VACUUM_PERMITTIVITY),
        clamped: clamped_relative_permittivity.map(|e| disc(e * VACUUM_PERMITTIVITY)),
        laterally_clamped,
        coupling,
        effective: laterally_clamped + coupling,
    })
}

/// C_p = ε_p·πR_p²/t_p of `device`'s PZT, ε_p the laterally clamped permittivity for
/// the free relative permittivity ε₃₃ᵀ/ε₀ (module docs), F: the dielectric part of the
/// charge.
pub fn dielectric_capacitance(device: &Device, free_relative_permittivity: f64) -> f64 {
    let p = &device.piezo;
    let eps = laterally_clamped_permittivity(
        free_relative_permittivity,
        p.d31,
        p.material.youngs_modulus,
        p.material.poisson_ratio,
    );
    disc_capacitance(eps, p.radius, p.thickness)
}

/// ΘᵀK⁻¹Θ: the charge per volt the plate's static bending adds (module docs), F.
pub fn coupling_capacitance(plate: &Plate) -> Result<f64> {
    let w = plate.static_deflection(0.0, 1.0)?;
    Ok(dot(plate.piezo_load(), &w))
}

/// ½ρ_aŪ³A and ½ρ_a⟨u₂³⟩A of `actuator`'s jet at sample `s`, W (zero without an
/// orifice): the outlet profile is ρ₁u₁/ρ₂ plus Eq. 10's uniform density-rate term,
/// which the two means give. `cubes` is scratch space (reused, so no allocation).
pub fn jet_kinetic_fluxes(s: &Sample, actuator: &Actuator, cubes: &mut Vec<f64>) -> (f64, f64) {
    let d = actuator.device();
    let ambient_density = d.air.ambient_density;
    // The grouping of the design's power budget (its numbers are unchanged to the bit).
    let k = 0.5 * ambient_density * (PI * d.orifice.radius.powi(2));
    let mean = k * s.jet_velocity.powi(3);
    let Some(orifice) = actuator.orifice() else {
        return (0.0, 0.0);
    };
    let a = s.cavity_density / ambient_density;
    let b = s.jet_velocity - a * s.inlet_velocity;
    cubes.resize(orifice.n_points(), 0.0);
    orifice.profile_into(cubes);
    for u in cubes.iter_mut() {
        *u = (a * *u + b).powi(3);
    }
    (mean, k * cross_section_mean(orifice.radii(), cubes))
}

pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(a, b)| a * b).sum()
}

/// The energies of a run so far, J.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct EnergyTally {
    /// ∫V dQ: what the source delivered.
    pub supply: f64,
    /// ∫V Θᵀẇ dt: the PZT's work on the plate.
    pub piezo_work: f64,
    /// ∫(P_c − P_a) dΔV: the plate's work on the cavity gas.
    pub gas_work: f64,
    /// ∫½ρ_a⟨u₂³⟩πR_o² dt with the outlet profile.
    pub jet_kinetic: f64,
    /// ∫½ρ_aŪ³πR_o² dt with the mean velocity only (α = 1).
    pub jet_kinetic_mean: f64,
    /// ⟨u₂³⟩/Ū³ at the largest Ū.
    pub kinetic_energy_factor_at_peak: f64,
}

/// Integrates the energies of a run sample by sample (trapezoidal rule on the
/// simulation's own steps); feed it every sample through an observer.
#[derive(Debug, Clone)]
pub struct EnergyMeter {
    /// C_p (F) and Θ (N/V) of the plate's free nodes.
    dielectric: f64,
    coupling: Vec<f64>,
    /// The previous sample's V, Q, Θᵀw, P_c − P_a, ΔV and kinetic-energy fluxes.
    previous: [f64; 7],
    /// The plate's deflection, read into this buffer every step (no allocation).
    deflection: Vec<f64>,
    cubes: Vec<f64>,
    peak: f64,
    tally: EnergyTally,
}

impl EnergyMeter {
    /// A meter for `device` on `nodes` plate nodes with dielectric capacitance
    /// `dielectric` (C_p, F); `initial_voltage` is the source's voltage from t = 0⁺ on
    /// (a step's amplitude), the run starting from rest and no charge.
    pub fn new(
        device: &Device,
        nodes: usize,
        dielectric: f64,
        initial_voltage: f64,
    ) -> Result<EnergyMeter> {
        let plate = Plate::new(device.plate_spec(nodes))?;
        Ok(EnergyMeter {
            dielectric,
            coupling: plate.piezo_load().to_vec(),
            // At rest: no charge, no deflection, no flow; the source already at V.
            previous: [initial_voltage, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            deflection: vec![0.0; plate.n_free()],
            cubes: vec![],
            peak: f64::NEG_INFINITY,
            tally: EnergyTally::default(),
        })
    }

    /// Takes the sample after a step.
    pub fn observe(&mut self, s: &Sample, actuator: &Actuator) {
        actuator.plate().deflection_into(&mut self.deflection);
        let bending = dot(&self.coupling, &self.deflection);
        let charge = self.dielectric * s.voltage + bending;
        let over = s.cavity_pressure - actuator.device().air.ambient_pressure;
        let (mean_flux, profile_flux) = self.kinetic_fluxes(s, actuator);
        let now = [
            s.voltage,
            charge,
            bending,
            over,
            s.swept_volume,
            mean_flux,
            profile_flux,
        ];
        let p = self.previous;
        let v = 0.5 * (p[0] + now[0]);
        self.tally.supply += v * (now[1] - p[1]);
        self.tally.piezo_work += v * (now[2] - p[2]);
        self.tally.gas_work += 0.5 * (p[3] + now[3]) * (now[4] - p[4]);
        let dt = actuator.config().dt;
        self.tally.jet_kinetic_mean += 0.5 * dt * (p[5] + now[5]);
        self.tally.jet_kinetic += 0.5 * dt * (p[6] + now[6]);
        if s.jet_velocity > self.peak && s.jet_velocity != 0.0 {
            self.peak = s.jet_velocity;
            self.tally.kinetic_energy_factor_at_peak = profile_flux / mean_flux;
        }
        self.previous = now;
    }

    /// ½ρ_aŪ³A and ½ρ_a⟨u₂³⟩A: the outlet profile is ρ₁u₁/ρ₂ plus Eq. 10's uniform
    /// density-rate term, which the two means give.
    fn kinetic_fluxes(&mut self, s: &Sample, actuator: &Actuator) -> (f64, f64) {
        jet_kinetic_fluxes(s, actuator, &mut self.cubes)
    }

    /// The energies so far.
    pub fn tally(&self) -> EnergyTally {
        self.tally
    }
}
