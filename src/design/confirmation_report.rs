//! Tables and sentences of a confirmed design (the sequential GP of
//! [`crate::design::sequential`]), its local search and the array's power budget, as
//! Markdown: the `design` binary prints them and the actuator study's REPORT.md section
//! is built from them, so both show the same numbers.

use crate::design::power::PowerBudget;
use crate::design::problem::{DESIGN_VARIABLES, Requirements, VARIABLE_NAMES};
use crate::design::sequential::local::LocalSearch;
use crate::design::sequential::{Confirmation, Iteration};
use crate::format::sig;
use std::fmt::Write;

/// One row per iterate: the sizes (µm), Ū_GP, the prediction that chose it, Ū_sim, the
/// puff duration, the inflow ratio and the simulated requirement ratios.
pub fn iterations_markdown(c: &Confirmation) -> String {
    let mut s = String::from(
        "| k | R_o | l | H | R_d | t_d (µm) | U_GP (m/s) | predicted U | simulated U | puff (µs) | min U / peak | zeta_sim | worst simulated ratio |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for it in &c.iterations {
        let d = it.design;
        let um = |x: f64| sig(x * 1e6, 5);
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            it.index,
            um(d.orifice_radius),
            um(d.orifice_length),
            um(d.cavity_height),
            um(d.diaphragm_radius),
            um(d.diaphragm_thickness),
            sig(it.gp_velocity, 4),
            sig(it.predicted_velocity, 4),
            sig(it.simulated_velocity, 4),
            sig(it.puff_duration * 1e6, 4),
            sig(it.inflow_ratio, 3),
            it.simulated_damping_ratio.map_or("—".into(), |z| sig(z, 4)),
            sig(it.ratios.worst(), 4),
        );
    }
    s
}

/// The correction monomials fitted at every iterate: Ū_sim/Ū_26 = ratio·Π(x/x_k)^a.
pub fn corrections_markdown(c: &Confirmation) -> String {
    let mut s = String::from("| k | correction | ratio at x_k |");
    for name in VARIABLE_NAMES {
        let _ = write!(s, " a({name}) |");
    }
    s.push_str("\n|---|---|---|");
    s.push_str(&"---|".repeat(DESIGN_VARIABLES));
    s.push('\n');
    for it in &c.iterations {
        correction_rows(&mut s, it);
    }
    s
}

fn correction_rows(s: &mut String, it: &Iteration) {
    let Some(f) = &it.corrections else {
        return;
    };
    let named = [
        ("U_sim/U_26", Some(&f.viscous)),
        ("U_sim/U_24", f.inviscid.as_ref()),
        ("t_puff/(tau + tau_d)", f.puff.as_ref()),
        ("zeta_sim/zeta", f.inflow.as_ref()),
    ];
    for (name, m) in named {
        let Some(m) = m else { continue };
        let _ = write!(s, "| {} | {} | {} |", it.index, name, sig(m.ratio, 4));
        for a in m.exponents {
            let _ = write!(s, " {} |", sig(a, 3));
        }
        s.push('\n');
    }
}

/// The confirmed design in a paragraph: the sizes, Ū_GP against Ū_sim, the margins of
/// the simulated requirements and the convergence.
pub fn confirmation_summary(r: &Requirements, c: &Confirmation) -> String {
    let d = &c.design;
    let x = d.design;
    let gp0 = &c.iterations[0];
    let run = &d.run;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Confirmed design (sequential GP, {} iterations, {} coupled simulations): R_o = {} µm, l = {} µm, H = {} µm, \
         R_d = {} µm, t_d = {} µm, t_p = {} µm. Simulated peak U = {} m/s ({} % against the GP optimum's simulated {} m/s); \
         the corrected model predicts {} m/s there ({} % off) and the uncorrected GP {} m/s.",
        c.iterations.len() - 1,
        c.simulations,
        sig(x.orifice_radius * 1e6, 4),
        sig(x.orifice_length * 1e6, 4),
        sig(x.cavity_height * 1e6, 4),
        sig(x.diaphragm_radius * 1e6, 4),
        sig(x.diaphragm_thickness * 1e6, 4),
        sig(d.performance.piezo_thickness * 1e6, 4),
        sig(run.peak_velocity, 4),
        sig(
            100.0 * (run.peak_velocity / gp0.simulated_velocity - 1.0),
            3
        ),
        sig(gp0.simulated_velocity, 4),
        sig(c.predicted_velocity, 4),
        sig(
            100.0 * (c.predicted_velocity / run.peak_velocity - 1.0).abs(),
            2
        ),
        sig(d.performance.velocity, 4),
    );
    let _ = writeln!(
        s,
        "\nOn the simulated curve: smallest U after the peak {} m/s = {} x the peak (no inflow: >= {}); puff duration \
         (step to U = peak/e) {} µs{}.{} Last step: design {} %, simulated velocity {} %; KKT check: largest \
         trust-region dual {} (< {}: {}).",
        sig(run.min_velocity_after_peak, 3),
        sig(run.inflow_ratio(), 3),
        sig(-c.inflow_criterion, 2),
        sig(d.puff_duration() * 1e6, 4),
        r.max_response_time.map_or(String::new(), |t| format!(
            " against the bound {} µs ({} % margin)",
            sig(t * 1e6, 4),
            sig(100.0 * (1.0 - d.puff_duration() / t), 3)
        )),
        d.threshold.map_or(String::new(), |t| format!(
            " The simulated Helmholtz threshold for these sizes is R_th = {} µm ({} x R_o), zeta_sim = {}.",
            sig(t.radius * 1e6, 4),
            sig(t.radius / x.orifice_radius, 4),
            sig(d.simulated_damping_ratio().unwrap_or(f64::NAN), 4)
        )),
        sig(100.0 * c.last_change.0, 2),
        sig(100.0 * c.last_change.1, 2),
        sig(c.kkt.trust_region_dual, 3),
        sig(c.kkt.tolerance, 3),
        if c.kkt.passed { "passed" } else { "FAILED" },
    );
    s
}

/// The local search in a sentence.
pub fn local_search_sentence(l: &LocalSearch, tolerance: f64) -> String {
    let best = l.best.map_or("none".to_string(), |x| {
        format!(
            "R_o = {} µm, l = {} µm, H = {} µm, R_d = {} µm, t_d = {} µm",
            sig(x.orifice_radius * 1e6, 4),
            sig(x.orifice_length * 1e6, 4),
            sig(x.cavity_height * 1e6, 4),
            sig(x.diaphragm_radius * 1e6, 4),
            sig(x.diaphragm_thickness * 1e6, 4)
        )
    });
    format!(
        "Local search: {} neighbours x·e^(±{}) in every combination of the free sizes, {} feasible (every requirement \
         exact or simulated), {} simulated; the best feasible one ({best}) changes U by {} % — {} (no feasible \
         neighbour better by more than {} %).",
        l.neighbours,
        sig(l.step, 3),
        l.feasible,
        l.simulations,
        sig(100.0 * l.best_gain.exp_m1(), 3),
        if l.confirms(tolerance) {
            "optimal"
        } else {
            "NOT optimal"
        },
        sig(100.0 * tolerance, 2),
    )
}

/// The power budget as a table and a paragraph.
pub fn power_markdown(p: &PowerBudget) -> String {
    let c = &p.capacitances;
    let e = &p.energy;
    let pj = |x: f64| sig(x * 1e12, 4);
    let rows = [
        (
            "PZT capacitance, free ε33T (parallel plate)",
            sig(c.free * 1e12, 4),
            "pF",
        ),
        (
            "PZT capacitance, laterally clamped C_p",
            sig(c.laterally_clamped * 1e12, 4),
            "pF",
        ),
        ("bending's share Θᵀ K⁻¹ Θ", sig(c.coupling * 1e12, 4), "pF"),
        (
            "effective C_eff = C_p + Θᵀ K⁻¹ Θ",
            sig(c.effective * 1e12, 4),
            "pF",
        ),
        ("step amplitude V", sig(p.voltage, 4), "V"),
        (
            "supply energy per puff ∫V dQ (simulated)",
            pj(e.supply),
            "pJ",
        ),
        ("closed form C_eff V² (settled)", pj(p.step_energy), "pJ"),
        (
            "stored at the end of the charge ½C_eff V²",
            pj(p.stored_energy),
            "pJ",
        ),
        (
            "per cycle with ideal charge recovery",
            pj(p.recovered_cycle_energy),
            "pJ",
        ),
        ("PZT work on the plate", pj(e.piezo_work), "pJ"),
        ("plate work on the cavity gas", pj(e.gas_work), "pJ"),
        (
            "jet kinetic energy (outlet profile)",
            pj(e.jet_kinetic),
            "pJ",
        ),
        (
            "actuations per second per m²",
            sig(p.actuation_rate, 4),
            "1/(s m²)",
        ),
        ("array power, hard-switched", sig(p.array_power, 4), "W/m²"),
        (
            "array power, ideal charge recovery",
            sig(p.array_power_recovered, 4),
            "W/m²",
        ),
        ("jet kinetic power", sig(p.jet_power, 4), "W/m²"),
        ("wall shear stress ρv*²", sig(p.wall_shear_stress, 4), "Pa"),
        ("drag power τ_w U∞", sig(p.drag_power, 4), "W/m²"),
    ];
    let mut s = String::from("| quantity | value | unit |\n|---|---|---|\n");
    for (q, v, u) in rows {
        let _ = writeln!(s, "| {q} | {v} | {u} |");
    }
    let _ = writeln!(
        s,
        "\nThe array costs {} of the drag power at stake hard-switched ({} with ideal charge recovery): a control \
         that removes more than {} % of the skin-friction drag pays for its actuation ({} % with recovery), before \
         the losses of generating the electrical power. The jets carry {} of the supply's energy out as kinetic energy.",
        sig(p.fraction, 3),
        sig(p.fraction_recovered, 3),
        sig(100.0 * p.fraction, 3),
        sig(100.0 * p.fraction_recovered, 3),
        sig(e.jet_kinetic / e.supply, 3),
    );
    s
}
