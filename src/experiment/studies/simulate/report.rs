//! The `simulate` report: the device as built (materials, gas, PZT constants), the
//! run (Δt, length, periodic state), the cycle metrics with Holman et al.'s verdict,
//! the PZT's capacitances and the energy budget, and where the data files are.

use super::SimulateResult;
use super::exports::SERIES_HEADER;
use crate::analysis::cycle::AXISYMMETRIC_FORMATION_CONSTANT;
use crate::experiment::spec::{ExperimentFile, SimulateSpec};
use crate::experiment::studies::common::sig;
use std::fmt::Write;

/// The study's warnings: a jet whose kinetic energy exceeds the work done on the gas
/// (Eq. 11 has no exit loss, so the model does not charge the jet for it: the overall
/// efficiency is then no bound on a real device's, and above 1 it is plainly unphysical).
pub fn warnings(r: &SimulateResult) -> Vec<String> {
    let Some(b) = r
        .run
        .period_energy
        .last()
        .map(|p| p.budget)
        .or(r.run.energy)
    else {
        return vec![];
    };
    if !(b.jet_kinetic_out > b.gas_work && b.gas_work > 0.0) {
        return vec![];
    }
    vec![format!(
        "the jet carries {:.3} × the work done on the gas out as kinetic energy (overall efficiency {}): \
         the model's orifice (Eq. 11, fully developed flow) has no entry or exit loss, so its jet kinetic \
         energy is not drawn from the energy budget — read the overall efficiency as the model's, not a \
         device's [jet_energy_unpaid]",
        b.jet_kinetic_out / b.gas_work,
        sig(b.overall_efficiency(), 3)
    )]
}

/// The Markdown section.
pub fn report(f: &ExperimentFile, spec: &SimulateSpec, r: &SimulateResult) -> String {
    let mut md = String::new();
    device_paragraph(&mut md, r);
    run_paragraph(&mut md, spec, r);
    metrics_paragraph(&mut md, r);
    energy_paragraph(&mut md, r);
    data_paragraph(&mut md, f, spec);
    md
}

/// The device as built.
fn device_paragraph(md: &mut String, r: &SimulateResult) {
    let d = &r.device;
    let x = &r.extras;
    let _ = writeln!(
        md,
        "**Device** {}: R_d = {} mm, t_d = {} µm (E = {} GPa, ν = {}, ρ = {} kg/m³); PZT R_p = {} mm, \
         t_p = {} µm (E = {} GPa, ν = {}, |d31| = {} pm/V, ε₃₃ᵀ/ε₀ = {}, tan δ = {}); H = {} mm; \
         orifice R_o = {} mm, l = {} mm; d = {} N·s/m³. Gas: P_a = {} Pa, ρ_a = {} kg/m³, ν = {} mm²/s, \
         T = {} K, γ = {} (isothermal cavity, the paper's). Plate mode 1 {} Hz; Helmholtz {} Hz.\n",
        d.name,
        sig(d.diaphragm.radius * 1e3, 4),
        sig(d.diaphragm.thickness * 1e6, 4),
        sig(d.diaphragm.material.youngs_modulus * 1e-9, 4),
        sig(d.diaphragm.material.poisson_ratio, 3),
        sig(d.diaphragm.material.density, 4),
        sig(d.piezo.radius * 1e3, 4),
        sig(d.piezo.thickness * 1e6, 4),
        sig(d.piezo.material.youngs_modulus * 1e-9, 4),
        sig(d.piezo.material.poisson_ratio, 3),
        sig(d.piezo.d31 * 1e12, 4),
        sig(x.piezo.relative_permittivity_free, 4),
        sig(x.piezo.loss_tangent, 3),
        sig(d.cavity_height * 1e3, 4),
        sig(d.orifice.radius * 1e3, 4),
        sig(d.orifice.length * 1e3, 4),
        sig(d.diaphragm.damping, 4),
        sig(d.air.ambient_pressure, 6),
        sig(d.air.ambient_density, 4),
        sig(d.air.kinematic_viscosity * 1e6, 4),
        sig(x.gas.thermo.temperature, 5),
        sig(x.gas.thermo.gamma, 4),
        sig(r.plate_hz, 4),
        r.helmholtz_hz.map_or("—".into(), |h| sig(h, 4)),
    );
}

/// Δt, length and periodic state.
fn run_paragraph(md: &mut String, spec: &SimulateSpec, r: &SimulateResult) {
    let _ = writeln!(
        md,
        "**Run** {} V{}, Δt = {} µs, {} steps{}{}.\n",
        sig(r.amplitude_v, 4),
        r.frequency_hz
            .map_or(String::new(), |hz| format!(" at {} Hz", sig(hz, 5))),
        sig(r.dt_s * 1e6, 4),
        r.run.steps,
        if r.run.cycles > 0 {
            format!(" ({} periods)", r.run.cycles)
        } else {
            String::new()
        },
        match (r.run.converged, r.last_change) {
            (Some(true), Some(c)) => format!(
                "; periodic: peak Ū changed by {} over the last period (tolerance {})",
                sig(c, 2),
                sig(spec.periodic_tolerance, 2)
            ),
            (Some(false), _) => format!(
                "; **not periodic** within {} periods (tolerance {})",
                spec.max_cycles,
                sig(spec.periodic_tolerance, 2)
            ),
            (None, Some(c)) => format!("; the last period's peak Ū changed by {}", sig(c, 2)),
            _ => String::new(),
        }
    );
}

/// The last period's metrics and Holman et al.'s verdict.
fn metrics_paragraph(md: &mut String, r: &SimulateResult) {
    if let Some(m) = &r.metrics {
        let _ = writeln!(
            md,
            "**Last period** peak Ū = {} m/s, min {} m/s, RMS {} m/s; momentum flux ρ⟨Ū²⟩ = {} Pa{}; \
             stroke length L₀ = {} mm, L₀/D = {}; Re = U₀D/ν = {}, S = √(ωD²/ν) = {}; \
             1/Sr = Re/S² = {} {} K = {} (Holman et al. 2005, round orifice): **{}**.\n",
            sig(m.peak_velocity, 4),
            sig(m.min_velocity, 4),
            sig(m.rms_velocity, 4),
            sig(m.momentum_flux_per_area, 4),
            r.momentum_flux_per_area_profile
                .map_or(String::new(), |p| format!(
                    " (ρ⟨u²⟩ from the outlet profile: {} Pa)",
                    sig(p, 4)
                )),
            sig(m.stroke_length * 1e3, 4),
            sig(m.stroke_ratio, 4),
            sig(m.reynolds, 4),
            sig(m.stokes, 4),
            sig(m.inverse_strouhal, 4),
            if m.jet_forms { ">" } else { "≤" },
            AXISYMMETRIC_FORMATION_CONSTANT,
            if m.jet_forms {
                "a jet forms"
            } else {
                "no jet forms (the vortex ring is re-ingested)"
            },
        );
    }
}

/// The PZT's capacitances and the energy budget of the last period (or the run).
fn energy_paragraph(md: &mut String, r: &SimulateResult) {
    let c = &r.capacitances;
    let (b, what) = match (r.run.period_energy.last(), r.run.energy) {
        (Some(p), _) => (p.budget, "per period (the last)"),
        (None, Some(b)) => (b, "over the whole run"),
        _ => return,
    };
    let uj = |x: f64| sig(x * 1e6, 4);
    let k = b.closures();
    let rel = |x: f64| sig(x / b.electrical_input(), 2);
    let _ = writeln!(
        md,
        "**Energy** {what}: PZT capacitance free {} nF (ε₃₃ᵀ), laterally clamped C_p = {} nF (the \
         dielectric part of the charge Q = C_pV + Θᵀw: a bonded layer is free in thickness, held in \
         plane), effective at rest {} nF. Electrical input {} µJ (dielectric loss {} µJ at tan δ = {}); \
         piezo work on the plate {} µJ, of which structural damping {} µJ and work on the gas ∮(P_c − P_a)dΔV \
         {} µJ; viscous dissipation in the orifice {} µJ, work of Eq. 11's compressibility terms {} µJ; \
         jet kinetic energy carried out {} µJ (½ρ⟨max(u₂, 0)³⟩A over the outflow; net through the \
         outlet {} µJ). The model has no exit loss (Eq. 11 has no convective term), so the jet's \
         kinetic energy is not drawn from the budget: it is {} × the work on the gas, and where that \
         exceeds 1 the overall efficiency overstates what a device paying the exit's dynamic \
         pressure would deliver. Efficiency electromechanical {} (piezo work / electrical), \
         overall {} (jet / electrical). Closure, relative to the input: source {}, plate {}, cavity {}, \
         cavity → orifice {}, orifice {}, whole chain {} (module docs of `analysis::energy_budget`).\n",
        sig(c.free * 1e9, 4),
        sig(c.laterally_clamped * 1e9, 4),
        sig(c.effective * 1e9, 4),
        uj(b.electrical_input()),
        uj(b.dielectric_loss),
        sig(r.extras.piezo.loss_tangent, 3),
        uj(b.piezo_work),
        uj(b.plate_damping),
        uj(b.gas_work),
        uj(b.orifice_dissipation),
        uj(b.orifice_compressibility_work),
        uj(b.jet_kinetic_out),
        uj(b.jet_kinetic),
        sig(b.jet_kinetic_out / b.gas_work, 3),
        sig(b.electromechanical_efficiency(), 4),
        sig(b.overall_efficiency(), 3),
        rel(k.electrical),
        rel(k.plate),
        rel(k.cavity),
        rel(k.interface),
        rel(k.orifice),
        rel(k.total),
    );
}

/// Where the data files are.
fn data_paragraph(md: &mut String, f: &ExperimentFile, spec: &SimulateSpec) {
    let _ = writeln!(
        md,
        "**Data** `{id}/time_series.csv` (columns `{SERIES_HEADER}`), `{id}/energy_budget.csv` (per period){}.",
        if spec.cfd_export {
            format!(
                "; `{id}/cfd/`: the last period at {} samples as OpenFOAM `uniformFixedValue` (Ū(t)) and \
                 `timeVaryingMappedFixedValue` boundaryData (u(r, t)) for patch `{}`, and as CSV (README, \"CFD boundary conditions\")",
                spec.cfd_samples,
                spec.cfd_patch,
                id = f.id
            )
        } else {
            String::new()
        },
        id = f.id
    );
}
