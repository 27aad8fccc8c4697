//! The array's power budget at flight scale: what the confirmed design's puffs cost per
//! m² of wall against the drag power at stake.
//!
//! * Per puff (one voltage step held until the next firing, then discharged slowly —
//!   236 µs later at the paper's rate, 100× the puff, so the refill draws no jet): the
//!   energies of the simulated run ([`EnergyTally`]) and the capacitances of the PZT
//!   ([`Capacitances`]; module docs of [`crate::analysis::energy`] for which permittivity
//!   applies and why). A hard-switched step draws V·Q = C_eff·V² from the supply per
//!   charge; the discharge to ground draws nothing, so one cycle costs C_eff·V².
//! * Charge recovery: at the end of the charge the PZT holds ½C_eff·V² (electrical and
//!   plate strain energy). The recovery model is an ideal energy-recovery drive (an
//!   inductive discharge into the supply, lossless): it returns that stored half, so a
//!   cycle costs ½C_eff·V² net. The charge's own half is lost whatever the drive
//!   resistance (a step), so the recovered figure is a lower bound of the cost.
//! * The array: the demands' actuations per second per m² (`demands.rs`) times the
//!   energy per cycle.
//! * The drag power at stake: the wall shear stress τ_w = ρv*² times the flight speed,
//!   τ_w·U∞ per m². The break-even drag reduction is the array's power over it: a
//!   control that removes a larger fraction of the drag than that pays for its
//!   actuation (before the conversion losses of generating electrical power).

use crate::analysis::energy::{Capacitances, EnergyTally, capacitances};
use crate::demands::{Demands, FlightConditions};
use crate::design::verify::PuffRun;
use crate::error::{ModelError, Result};
use crate::library::materials::PiezoProperties;
use crate::model::device::Device;

/// The power budget of a design's array.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PowerBudget {
    /// The piezoceramic whose permittivities are used.
    pub piezoceramic: String,
    /// The PZT's capacitances, F.
    pub capacitances: Capacitances,
    /// Step amplitude, V.
    pub voltage: f64,
    /// The energies of one simulated puff, J.
    pub energy: EnergyTally,
    /// C_eff·V², J: the closed form of the supply's energy for a step.
    pub step_energy: f64,
    /// ½C_eff·V², J: stored at the end of the charge, what ideal recovery returns.
    pub stored_energy: f64,
    /// Supply energy per cycle with ideal recovery, J.
    pub recovered_cycle_energy: f64,
    /// Actuations per second per m² of wall.
    pub actuation_rate: f64,
    /// The array's electrical power without recovery, W/m².
    pub array_power: f64,
    /// With ideal recovery, W/m².
    pub array_power_recovered: f64,
    /// Kinetic power of the jets, W/m².
    pub jet_power: f64,
    /// Wall shear stress ρv*², Pa.
    pub wall_shear_stress: f64,
    /// τ_w·U∞, W/m².
    pub drag_power: f64,
    /// array_power / drag_power: the break-even drag reduction without recovery.
    pub fraction: f64,
    /// The same with ideal recovery.
    pub fraction_recovered: f64,
}

/// The budget of `device` (its confirmed simulation `run`, with energies) for the
/// piezoceramic `name` with properties `piezo`, at the flight conditions and demands.
pub fn power_budget(
    device: &Device,
    (name, piezo): (&str, &PiezoProperties),
    nodes: usize,
    run: &PuffRun,
    demands: &Demands,
    flight: &FlightConditions,
) -> Result<PowerBudget> {
    let caps = capacitances(
        device,
        piezo.relative_permittivity_free,
        piezo.relative_permittivity_clamped,
        nodes,
    )?;
    let energy = run.energy.ok_or_else(|| ModelError::InvalidParameter {
        name: "energy",
        value: f64::NAN,
        allowed: "a full run with the PZT's capacitance".into(),
    })?;
    let v = run.voltage;
    let step_energy = caps.effective * v * v;
    let stored_energy = 0.5 * step_energy;
    let recovered = energy.supply - stored_energy;
    let rate = demands.actuations_per_second_per_square_metre;
    let tau_w = device.air.ambient_density * flight.friction_velocity.powi(2);
    let drag_power = tau_w * flight.freestream_velocity;
    Ok(PowerBudget {
        piezoceramic: name.to_string(),
        capacitances: caps,
        voltage: v,
        energy,
        step_energy,
        stored_energy,
        recovered_cycle_energy: recovered,
        actuation_rate: rate,
        array_power: energy.supply * rate,
        array_power_recovered: recovered * rate,
        jet_power: energy.jet_kinetic * rate,
        wall_shear_stress: tau_w,
        drag_power,
        fraction: energy.supply * rate / drag_power,
        fraction_recovered: recovered * rate / drag_power,
    })
}
