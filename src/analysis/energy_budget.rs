//! The energy budget of a coupled run, term by term, with the discrete identities that
//! make each link of the chain close: source → PZT → plate → cavity gas → orifice.
//!
//! # The plate: the energy Crank–Nicolson conserves
//! The plate is the semi-discrete system M ẅ + C ẇ + K w = F (M, C diagonal, K
//! symmetric; F = a·p + Θ·V, [`crate::model::plate`]). Crank–Nicolson
//! ([`crate::model::plate::PlateStepper`]) applies the trapezoidal rule to ẇ = v and to
//! M v̇ = F − Cv − Kw:
//!
//! ```text
//! wⁿ⁺¹ − wⁿ = Δt·v̄,        M(vⁿ⁺¹ − vⁿ) = Δt·(F̄ − C v̄ − K w̄),
//! ```
//!
//! with v̄, w̄ the averages of the two time levels and F̄ the step-mean load. Take the
//! second equation's inner product with v̄ = Δw/Δt: v̄ᵀM(vⁿ⁺¹ − vⁿ) = Δ(½vᵀMv) because M
//! is symmetric, and Δt·v̄ᵀK w̄ = Δwᵀ K (wⁿ + wⁿ⁺¹)/2 = Δ(½wᵀKw) because K is symmetric.
//! So with E = ½vᵀMv + ½wᵀKw, exactly (no truncation error, round-off only):
//!
//! ```text
//! Eⁿ⁺¹ − Eⁿ = ΔwᵀF̄ − Δt·v̄ᵀC v̄ = V̄·ΘᵀΔw − (P̄_c − P_a)·ΔΔV − Δt·v̄ᵀC v̄,
//! ```
//!
//! the piezo moment's work, minus the work on the gas (aᵀΔw = ΔΔV, the swept volume
//! of the plate's own quadrature), minus the structural damping loss.
//!
//! # The orifice: the same identity for Eq. 11
//! The orifice steps ∂u/∂t = s + ν∇²u + b u − a u² (s = (p₁ − P_a)/(lρ₁); a, b the
//! compressibility terms) in Δ-form, linearised about uⁿ: Δu = Δt[s + νLū + bū −
//! a uⁿuⁿ⁺¹] (uⁿuⁿ⁺¹ = (uⁿ)² + uⁿΔu is the linearised square). Its stencil L is the
//! finite-volume (1/r)(r u′)′ with faces at (j ± ½)Δr, so with the dual-cell areas
//! A_j = 2πr_jΔr (A₀ = πΔr²/4 at the axis) the matrix diag(A)L is symmetric and
//! −ūᵀdiag(A)Lū = 2π Σ_faces (j + ½)(ū_{j+1} − ū_j)² ≥ 0 (the wall value is zero).
//! The inner product of the step with ρ̄₁ l A ū gives, exactly,
//!
//! ```text
//! ΔK = Δt(p̄₁ − P_a)·Σ A_j ū_j − D + W_c,   ΔK = ρ̄₁ l Σ A_j ½((uⁿ⁺¹_j)² − (uⁿ_j)²),
//! D = Δt μ l 2π Σ (j + ½)(ū_{j+1} − ū_j)²,   W_c = Δt ρ̄₁ l Σ A_j ū_j (bū_j − a uⁿ_j uⁿ⁺¹_j):
//! ```
//!
//! pressure work in = kinetic energy change + viscous dissipation − the compressibility
//! terms' work W_c. ΔK uses the step's mean density, so Σ ΔK is the kinetic energy
//! ½ρ₁ l Σ A u² to O(δρ/ρ) only. The committed profile is the linearisation about a
//! trial pressure, exact to the corrector's tolerance (1e-15 P_a), so the identity holds
//! to round-off and that tolerance.
//!
//! # The cavity: an exergy and its flux
//! For P = P(ρ) (isothermal or polytropic, [`crate::model::cavity`]) the available
//! energy of the cavity gas relative to ambient is Φ(M, V) = M h(ρ) − (P − P_a)V with
//! h(ρ) = ∫_{ρ_a}^{ρ} dP/ρ: ∂Φ/∂V = −(P − P_a) and ∂Φ/∂M = h, so the plate's work on
//! the gas ∫(P − P_a) dΔV = ΔΦ + ∫h ṁ dt. With x = ρ/ρ_a: Φ = P_aV(x ln x − x + 1),
//! h = (P_a/ρ_a) ln x (isothermal); Φ = P_aV(xⁿ − nx + n − 1)/(n − 1),
//! h = (P_a/ρ_a)·n(xⁿ⁻¹ − 1)/(n − 1) (polytropic). The step updates M by the trapezoidal
//! rule, and ∫h ṁ dt is taken by it too, so this link closes to O(Δt²), not round-off.
//!
//! # The link cavity → orifice, and the jet
//! The cavity loses hρ₁·A_oŪ₁ (Ū₁ Simpson's mean, the mass flow's), the orifice
//! receives (p₁ − P_a)·Σ A_j u_j: hρ₁ = (p₁ − P_a)(1 + O(δP/P_a)), and the two means
//! differ by the dual-cell quadrature's O(Δr²). This link is where the reduced model
//! (fully developed, linear variations along l) stops being a closed energy system, and
//! its mismatch is reported, not hidden. The kinetic-energy flux ½ρ_a⟨u₂³⟩A_o of the jet
//! (its outflow part ⟨max(u₂, 0)³⟩ for the efficiency: the suction stroke draws a sink
//! flow, not a jet) is the budget's *output*, not one of its terms: Eq. 11 has no convective term, so the
//! model's mechanical energy equation contains no exit loss (the jet's energy is
//! dissipated downstream, outside the model). Nothing bounds it by the work on the gas:
//! at the Crook device's plate resonance (20 V) the jet carries 3.6 × that work per
//! period, its dynamic pressure ½ρŪ² (≈ 400 Pa) exceeding the cavity's pressure
//! amplitude — the slug model's missing exit loss (lumped models add a nonlinear
//! orifice resistance ∝ ½ρŪ|Ū| for it), so the overall efficiency jet / electrical is
//! the model's, not a closed-budget bound.
//!
//! # The source
//! The charge is Q = C_pV + Θᵀw ([`crate::analysis::energy`], C_p the laterally
//! clamped capacitance — the dielectric part of a bonded disc's charge). The source
//! delivers ∫V dQ = Δ(½C_pV²) + ∫V Θᵀdw, exactly with V̄ΔQ per step, plus a hard
//! switch's loss ½C_pV₀² when it jumps to V₀ at t = 0 (a step). Dielectric loss:
//! tan δ of a piezoceramic is nearly independent of frequency over the drive's band
//! (Jaffe, Cook & Jaffe 1971, ch. 10), a rate-independent hysteresis; the loss is taken
//! as (π/2)·tan δ·∫|d(½C_pV²)|, which for a sine V₀ sin ωt is πC_pV₀² tan δ per cycle —
//! the textbook loss of a capacitor with loss tangent tan δ — and which extends to any
//! waveform by charging the same fraction of every change of the stored field energy.

use crate::analysis::energy::{dot, jet_kinetic_fluxes};
use crate::model::actuator::{Actuator, Sample};
use crate::model::orifice::cross_section_mean;
use std::f64::consts::PI;

/// The energies of a run, J: flows integrated from t = 0 and stored energies at the
/// current instant. [`EnergyBudget::since`] turns two of them into the budget of the
/// interval between (flows over it, changes of the stored energies).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct EnergyBudget {
    /// ∫V dQ from the source (the dielectric loss's current not included).
    pub supply: f64,
    /// (π/2)·tan δ·∫|d(½C_pV²)| (module docs).
    pub dielectric_loss: f64,
    /// ½C_pV₀² lost in the switch when the source jumps to V₀ at t = 0.
    pub switching_loss: f64,
    /// ½C_pV²: the field energy stored (state).
    pub dielectric_energy: f64,
    /// ∫V Θᵀdw: the piezo moment's work on the plate.
    pub piezo_work: f64,
    /// ½vᵀMv + ½wᵀKw (state).
    pub plate_energy: f64,
    /// ∫ẇᵀCẇ dt: structural damping.
    pub plate_damping: f64,
    /// ∫(P_c − P_a) dΔV: the plate's work on the cavity gas.
    pub gas_work: f64,
    /// Φ = M h − (P_c − P_a)V: the cavity gas's available energy (state).
    pub cavity_energy: f64,
    /// ∫h ṁ dt: the available energy the mass flow carries out of the cavity.
    pub cavity_outflow: f64,
    /// ∫(p₁ − P_a)·Σ A_j u_j dt: the pressure work on the orifice's gas.
    pub orifice_inflow: f64,
    /// Σ ρ̄₁ l Σ A_j ½Δ(u_j²): the orifice gas's kinetic energy (to O(δρ/ρ)).
    pub orifice_kinetic_energy: f64,
    /// Viscous dissipation in the orifice.
    pub orifice_dissipation: f64,
    /// The work of Eq. 11's two compressibility terms.
    pub orifice_compressibility_work: f64,
    /// ∫½ρ_a⟨u₂³⟩πR_o² dt: the net kinetic-energy flux through the outlet (outlet
    /// profile; the suction stroke counts negative).
    pub jet_kinetic: f64,
    /// ∫½ρ_a⟨max(u₂, 0)³⟩πR_o² dt: the kinetic energy the jet carries out (outflow
    /// only), the output the overall efficiency counts.
    pub jet_kinetic_out: f64,
    /// The same with Ū only (⟨u₂³⟩ → Ū³).
    pub jet_kinetic_mean: f64,
}

/// The residual of each link of the chain (module docs), J.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Closures {
    /// supply − switching − Δ(½C_pV²) − piezo work (exact).
    pub electrical: f64,
    /// piezo work − ΔE_plate − damping − gas work (exact).
    pub plate: f64,
    /// gas work − ΔΦ − outflow (O(Δt²)).
    pub cavity: f64,
    /// cavity outflow − orifice inflow (the model's and the quadrature's).
    pub interface: f64,
    /// orifice inflow − ΔK − dissipation + compressibility work (exact).
    pub orifice: f64,
    /// The whole chain: the sum of the above.
    pub total: f64,
}

impl EnergyBudget {
    /// The budget of the interval from `start` to `self`.
    pub fn since(&self, start: &EnergyBudget) -> EnergyBudget {
        let d = |a: f64, b: f64| a - b;
        EnergyBudget {
            supply: d(self.supply, start.supply),
            dielectric_loss: d(self.dielectric_loss, start.dielectric_loss),
            switching_loss: d(self.switching_loss, start.switching_loss),
            dielectric_energy: d(self.dielectric_energy, start.dielectric_energy),
            piezo_work: d(self.piezo_work, start.piezo_work),
            plate_energy: d(self.plate_energy, start.plate_energy),
            plate_damping: d(self.plate_damping, start.plate_damping),
            gas_work: d(self.gas_work, start.gas_work),
            cavity_energy: d(self.cavity_energy, start.cavity_energy),
            cavity_outflow: d(self.cavity_outflow, start.cavity_outflow),
            orifice_inflow: d(self.orifice_inflow, start.orifice_inflow),
            orifice_kinetic_energy: d(self.orifice_kinetic_energy, start.orifice_kinetic_energy),
            orifice_dissipation: d(self.orifice_dissipation, start.orifice_dissipation),
            orifice_compressibility_work: d(
                self.orifice_compressibility_work,
                start.orifice_compressibility_work,
            ),
            jet_kinetic: d(self.jet_kinetic, start.jet_kinetic),
            jet_kinetic_out: d(self.jet_kinetic_out, start.jet_kinetic_out),
            jet_kinetic_mean: d(self.jet_kinetic_mean, start.jet_kinetic_mean),
        }
    }

    /// What the source delivers: ∫V dQ plus the dielectric loss, J.
    pub fn electrical_input(&self) -> f64 {
        self.supply + self.dielectric_loss
    }

    /// Piezo work / electrical input: the share of the source's energy that becomes
    /// mechanical work on the plate.
    pub fn electromechanical_efficiency(&self) -> f64 {
        self.piezo_work / self.electrical_input()
    }

    /// Jet kinetic energy carried out / electrical input.
    pub fn overall_efficiency(&self) -> f64 {
        self.jet_kinetic_out / self.electrical_input()
    }

    /// The residual of each link (module docs).
    pub fn closures(&self) -> Closures {
        let electrical =
            self.supply - self.switching_loss - self.dielectric_energy - self.piezo_work;
        let plate = self.piezo_work - self.plate_energy - self.plate_damping - self.gas_work;
        let cavity = self.gas_work - self.cavity_energy - self.cavity_outflow;
        let interface = self.cavity_outflow - self.orifice_inflow;
        let orifice = self.orifice_inflow - self.orifice_kinetic_energy - self.orifice_dissipation
            + self.orifice_compressibility_work;
        Closures {
            electrical,
            plate,
            cavity,
            interface,
            orifice,
            total: electrical + plate + cavity + interface + orifice,
        }
    }
}

/// The state of the previous sample the meter integrates from.
#[derive(Debug, Clone, Default)]
struct Previous {
    voltage: f64,
    charge: f64,
    /// Θᵀw, C.
    bending: f64,
    pressure: f64,
    density: f64,
    swept: f64,
    /// h·ṁ, W.
    exergy_flux: f64,
    /// Net, mean-velocity and outflow kinetic-energy fluxes, W.
    jet: [f64; 3],
    w: Vec<f64>,
    v: Vec<f64>,
    /// The orifice's inlet profile at the unknowns (wall excluded).
    u: Vec<f64>,
    /// Scratch for the new profile (every node), so that a step allocates nothing.
    u_new: Vec<f64>,
}

/// Integrates an [`EnergyBudget`] sample by sample; call [`BudgetMeter::observe`]
/// after every step of the actuator it was built for.
#[derive(Debug, Clone)]
pub struct BudgetMeter {
    dielectric_capacitance: f64,
    loss_tangent: f64,
    process_index: f64,
    rest_volume: f64,
    /// Dual-cell areas A_j of the orifice's unknowns, m².
    orifice_areas: Vec<f64>,
    previous: Previous,
    /// Scratch: the new state and K·w.
    w: Vec<f64>,
    v: Vec<f64>,
    kw: Vec<f64>,
    cubes: Vec<f64>,
    current: f64,
    budget: EnergyBudget,
}

impl BudgetMeter {
    /// A meter for `actuator` at rest (zero deflection, flow and charge), its PZT of
    /// dielectric capacitance C_p (F, [`crate::analysis::energy::dielectric_capacitance`])
    /// and loss tangent tan δ, the source jumping to `initial_voltage` at t = 0⁺.
    pub fn new(
        actuator: &Actuator,
        dielectric_capacitance: f64,
        loss_tangent: f64,
        initial_voltage: f64,
    ) -> BudgetMeter {
        let n = actuator.plate().plate().n_free();
        let orifice_areas = actuator
            .orifice()
            .map_or(vec![], |o| dual_cell_areas(o.radii()));
        let s = actuator.sample();
        let stored = 0.5 * dielectric_capacitance * initial_voltage * initial_voltage;
        let previous = Previous {
            voltage: initial_voltage,
            charge: dielectric_capacitance * initial_voltage,
            pressure: s.cavity_pressure,
            density: s.cavity_density,
            w: vec![0.0; n],
            v: vec![0.0; n],
            u: vec![0.0; orifice_areas.len()],
            u_new: vec![0.0; orifice_areas.len() + 1],
            ..Previous::default()
        };
        let rest_volume = actuator.device().cavity_volume();
        let index = actuator.config().cavity_process.index();
        let budget = EnergyBudget {
            supply: 2.0 * stored,
            switching_loss: stored,
            dielectric_energy: stored,
            cavity_energy: cavity_exergy(actuator, index, rest_volume - s.swept_volume, s),
            ..EnergyBudget::default()
        };
        BudgetMeter {
            dielectric_capacitance,
            loss_tangent,
            process_index: index,
            rest_volume,
            orifice_areas,
            previous,
            w: vec![0.0; n],
            v: vec![0.0; n],
            kw: vec![0.0; n],
            cubes: vec![],
            current: 0.0,
            budget,
        }
    }

    /// The budget so far.
    pub fn budget(&self) -> EnergyBudget {
        self.budget
    }

    /// The PZT's charge Q = C_pV + Θᵀw at the last sample, C.
    pub fn charge(&self) -> f64 {
        self.previous.charge
    }

    /// The current ΔQ/Δt over the last step (its mid-step value), A.
    pub fn current(&self) -> f64 {
        self.current
    }

    /// Takes the sample `s` after a step of `actuator`.
    pub fn observe(&mut self, s: &Sample, actuator: &Actuator) {
        let dt = actuator.config().dt;
        let pa = actuator.device().air.ambient_pressure;
        self.electrical_and_plate(s, actuator, dt);
        let p = &self.previous;
        let b = &mut self.budget;
        b.gas_work +=
            0.5 * (p.pressure + s.cavity_pressure - 2.0 * pa) * (s.swept_volume - p.swept);
        let volume = self.rest_volume - s.swept_volume;
        b.cavity_energy = cavity_exergy(actuator, self.process_index, volume, s);
        let exergy_flux = enthalpy(actuator, self.process_index, s.cavity_density) * s.mass_flow;
        b.cavity_outflow += 0.5 * dt * (p.exergy_flux + exergy_flux);
        self.orifice(s, actuator, dt);
        let jet = self.jet_fluxes(s, actuator);
        let p = &mut self.previous;
        let b = &mut self.budget;
        b.jet_kinetic += 0.5 * dt * (p.jet[0] + jet[0]);
        b.jet_kinetic_mean += 0.5 * dt * (p.jet[1] + jet[1]);
        b.jet_kinetic_out += 0.5 * dt * (p.jet[2] + jet[2]);
        p.jet = jet;
        p.exergy_flux = exergy_flux;
        p.pressure = s.cavity_pressure;
        p.density = s.cavity_density;
        p.swept = s.swept_volume;
        p.voltage = s.voltage;
    }

    /// The jet's net, mean-velocity and outflow kinetic-energy fluxes at `s`, W.
    fn jet_fluxes(&mut self, s: &Sample, actuator: &Actuator) -> [f64; 3] {
        let (mean, net) = jet_kinetic_fluxes(s, actuator, &mut self.cubes);
        let Some(orifice) = actuator.orifice() else {
            return [0.0; 3];
        };
        // The cubes of u₂ are left in `cubes`: their positive part is the outflow's.
        for c in &mut self.cubes {
            *c = c.max(0.0);
        }
        let d = actuator.device();
        let k = 0.5 * d.air.ambient_density * (PI * d.orifice.radius.powi(2));
        let out = k * cross_section_mean(orifice.radii(), &self.cubes);
        [net, mean, out]
    }

    /// The source, the PZT and the plate's energy and damping of the last step.
    fn electrical_and_plate(&mut self, s: &Sample, actuator: &Actuator, dt: f64) {
        let stepper = actuator.plate();
        let plate = stepper.plate();
        stepper.deflection_into(&mut self.w);
        stepper.velocity_into(&mut self.v);
        let bending = dot(plate.piezo_load(), &self.w);
        let c_p = self.dielectric_capacitance;
        let charge = c_p * s.voltage + bending;
        let p = &mut self.previous;
        let b = &mut self.budget;
        let v_mean = 0.5 * (p.voltage + s.voltage);
        b.supply += v_mean * (charge - p.charge);
        b.piezo_work += v_mean * (bending - p.bending);
        let stored = 0.5 * c_p * s.voltage * s.voltage;
        b.dielectric_loss += 0.5 * PI * self.loss_tangent * (stored - b.dielectric_energy).abs();
        b.dielectric_energy = stored;
        self.current = (charge - p.charge) / dt;
        p.charge = charge;
        p.bending = bending;
        plate.stiffness().mul_into(&self.w, &mut self.kw);
        let mut energy = 0.0;
        let mut damping = 0.0;
        for i in 0..self.w.len() {
            let v_bar = 0.5 * (p.v[i] + self.v[i]);
            damping += plate.damping()[i] * v_bar * v_bar;
            energy += plate.mass()[i] * self.v[i] * self.v[i] + self.w[i] * self.kw[i];
        }
        b.plate_energy = 0.5 * energy;
        b.plate_damping += dt * damping;
        std::mem::swap(&mut p.w, &mut self.w);
        std::mem::swap(&mut p.v, &mut self.v);
    }

    /// The orifice's terms of the last step (module docs).
    fn orifice(&mut self, s: &Sample, actuator: &Actuator, dt: f64) {
        let Some(orifice) = actuator.orifice() else {
            return;
        };
        let air = actuator.device().air;
        let length = actuator.device().orifice.length;
        let p = &mut self.previous;
        let rho = 0.5 * (p.density + s.cavity_density);
        let over = 0.5 * (p.pressure + s.cavity_pressure) - air.ambient_pressure;
        let (a, b) = if orifice.compressible_terms() {
            (
                (rho - air.ambient_density) / (air.ambient_density * length),
                0.5 * (s.cavity_density - p.density) / (dt * air.ambient_density),
            )
        } else {
            (0.0, 0.0)
        };
        orifice.profile_into(&mut p.u_new);
        let u_new = &p.u_new;
        let (mut flow, mut kinetic, mut compressibility, mut shear) = (0.0, 0.0, 0.0, 0.0);
        let last = self.orifice_areas.len();
        for j in 0..last {
            let area = self.orifice_areas[j];
            let (u0, u1) = (p.u[j], u_new[j]);
            let u_bar = 0.5 * (u0 + u1);
            flow += area * u_bar;
            kinetic += area * 0.5 * (u1 * u1 - u0 * u0);
            compressibility += area * u_bar * (b * u_bar - a * u0 * u1);
            // The face j + ½ (the wall's value is zero beyond the last unknown).
            let next = if j + 1 < last {
                0.5 * (p.u[j + 1] + u_new[j + 1])
            } else {
                0.0
            };
            shear += (j as f64 + 0.5) * (next - u_bar).powi(2);
        }
        let bud = &mut self.budget;
        bud.orifice_inflow += dt * over * flow;
        bud.orifice_kinetic_energy += rho * length * kinetic;
        bud.orifice_compressibility_work += dt * rho * length * compressibility;
        bud.orifice_dissipation += dt * air.dynamic_viscosity() * length * 2.0 * PI * shear;
        p.u.copy_from_slice(&p.u_new[..last]);
    }
}

/// Dual-cell areas of an orifice grid's unknowns (axis to the node before the wall):
/// πΔr²/4 at the axis, 2πr_jΔr elsewhere (module docs), m².
pub fn dual_cell_areas(radii: &[f64]) -> Vec<f64> {
    let n = radii.len();
    let dr = radii[n - 1] / (n - 1) as f64;
    (0..n - 1)
        .map(|j| {
            if j == 0 {
                0.25 * PI * dr * dr
            } else {
                2.0 * PI * radii[j] * dr
            }
        })
        .collect()
}

/// h(ρ) = ∫_{ρ_a}^{ρ} dP/ρ of the cavity's process of index n, J/kg (module docs).
fn enthalpy(actuator: &Actuator, index: f64, density: f64) -> f64 {
    let air = actuator.device().air;
    let x = density / air.ambient_density;
    let kt = air.kt();
    if index == 1.0 {
        kt * (x - 1.0).ln_1p()
    } else {
        kt * index * (x.powf(index - 1.0) - 1.0) / (index - 1.0)
    }
}

/// Φ = M h − (P − P_a)V of the cavity gas at sample `s` in volume `volume`, J.
fn cavity_exergy(actuator: &Actuator, index: f64, volume: f64, s: &Sample) -> f64 {
    let air = actuator.device().air;
    let x = s.cavity_density / air.ambient_density;
    let shape = if index == 1.0 {
        x * (x - 1.0).ln_1p() - (x - 1.0)
    } else {
        (x.powf(index) - index * x + index - 1.0) / (index - 1.0)
    };
    air.ambient_pressure * volume * shape
}
