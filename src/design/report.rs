//! Tables of an optimum: the design, its performance, and every constraint with its
//! ratio to the bound, whether it is active and its dual as a sensitivity.
//!
//! A dual z of constraint g ≤ bound means: relaxing the bound by 1 % raises the optimal
//! velocity by z % (to first order; see `gp`). Lower bounds relax downwards.

use crate::design::problem::{ConstraintKind, DesignSolution, Performance};
use std::fmt::Write;

use crate::format::sig;

/// A row of the design table: quantity, value, unit.
pub type DesignRow = (String, String, &'static str);

/// Rows (quantity, value, unit) describing the optimal design.
pub fn design_rows(sol: &DesignSolution) -> Vec<DesignRow> {
    let mut rows = size_and_estimate_rows(sol);
    rows.extend(regime_rows(&sol.performance));
    rows.push((
        "GP solves / interior-point iterations".into(),
        format!("{} / {}", sol.gp_solves, sol.solver_iterations),
        "",
    ));
    rows
}

/// The sizes, the drive and the velocity estimates.
fn size_and_estimate_rows(sol: &DesignSolution) -> Vec<DesignRow> {
    let d = &sol.design;
    let p = &sol.performance;
    let u = |x: f64| sig(x * 1e6, 4);
    vec![
        ("orifice radius R_o".to_string(), u(d.orifice_radius), "µm"),
        ("orifice length l".into(), u(d.orifice_length), "µm"),
        ("cavity height H".into(), u(d.cavity_height), "µm"),
        ("diaphragm radius R_d".into(), u(d.diaphragm_radius), "µm"),
        (
            "diaphragm thickness t_d".into(),
            u(d.diaphragm_thickness),
            "µm",
        ),
        ("PZT radius R_p".into(), u(p.piezo_radius), "µm"),
        ("PZT thickness t_p".into(), u(p.piezo_thickness), "µm"),
        ("drive step E t_p".into(), sig(p.drive_voltage, 4), "V"),
        (
            "velocity estimate U (GP)".into(),
            sig(sol.gp_velocity, 4),
            "m/s",
        ),
        (
            "viscous estimate (Eq. 26)".into(),
            sig(p.viscous_velocity, 4),
            "m/s",
        ),
        (
            "inviscid estimate (Eq. 24)".into(),
            sig(p.inviscid_velocity, 4),
            "m/s",
        ),
        (
            "pressure jump (Eq. 29)".into(),
            sig(p.pressure_jump, 4),
            "Pa",
        ),
        (
            "free mean deflection".into(),
            sig(p.free_mean_deflection * 1e9, 4),
            "nm",
        ),
        (
            "free centre deflection".into(),
            sig(p.free_centre_deflection * 1e9, 4),
            "nm",
        ),
        (
            "back-pressure ratio kappa".into(),
            sig(p.back_pressure_ratio, 4),
            "-",
        ),
    ]
}

/// The damping regime, the time scales and the dimensionless groups.
fn regime_rows(p: &Performance) -> Vec<DesignRow> {
    let u = |x: f64| sig(x * 1e6, 4);
    vec![
        (
            "damping ratio zeta (Eq. 19)".into(),
            sig(p.damping_ratio, 4),
            "-",
        ),
        (
            "Eq. 20 threshold radius".into(),
            u(p.helmholtz_radius),
            "µm",
        ),
        (
            "Eq. 27 velocity-optimal radius".into(),
            u(p.velocity_optimal_radius),
            "µm",
        ),
        (
            "puff time, quasi-steady 8 nu l V/(pi R_o^4 kT)".into(),
            sig(p.puff_time_quasi_steady * 1e6, 4),
            "µs",
        ),
        (
            if p.oscillating {
                "decay time 1/lambda (oscillating, zeta < 1)".into()
            } else {
                "puff time, slow root of Eq. 17".into()
            },
            sig(p.puff_time_slow_root * 1e6, 4),
            "µs",
        ),
        (
            "diaphragm response time k_d/omega_1".into(),
            sig(p.diaphragm_response_time * 1e6, 4),
            "µs",
        ),
        (
            "response time (model)".into(),
            sig(p.response_time * 1e6, 4),
            "µs",
        ),
        (
            "mode-1 frequency".into(),
            sig(p.mode1_frequency_hz * 1e-3, 4),
            "kHz",
        ),
        ("Knudsen number".into(), sig(p.knudsen, 3), "-"),
        ("orifice/cap area ratio".into(), sig(p.area_ratio, 3), "-"),
        ("l/R_o".into(), sig(p.length_to_radius, 3), "-"),
    ]
}

/// The design as a Markdown table.
pub fn design_markdown(sol: &DesignSolution) -> String {
    let mut s = String::from("| quantity | value | unit |\n|---|---|---|\n");
    for (q, v, u) in design_rows(sol) {
        let _ = writeln!(s, "| {q} | {v} | {u} |");
    }
    s
}

fn kind_name(k: ConstraintKind) -> &'static str {
    match k {
        ConstraintKind::Requirement => "requirement",
        ConstraintKind::Bound => "bound",
        ConstraintKind::Model => "model",
        ConstraintKind::TrustRegion => "trust region",
    }
}

/// Requirements and bounds with ratio, activity and sensitivity, as Markdown (model
/// constraints left out, they are equalities at the optimum by construction, and so is
/// a sequential GP's trust region).
pub fn constraints_markdown(sol: &DesignSolution) -> String {
    let mut s = String::from(
        "| constraint | kind | value / bound | active | sensitivity: % velocity per % relaxation |\n|---|---|---|---|---|\n",
    );
    for c in sol
        .constraints
        .iter()
        .filter(|c| c.kind.is_design_requirement())
    {
        let _ = writeln!(
            s,
            "| {} (`{}`) | {} | {} | {} | {} |",
            c.label,
            c.name,
            kind_name(c.kind),
            sig(c.ratio, 4),
            if c.active { "**active**" } else { "" },
            if c.active {
                sig(c.sensitivity, 3)
            } else {
                "0".into()
            }
        );
    }
    if let Some(note) = degenerate_note(sol) {
        let _ = writeln!(s, "\n{note}");
    }
    s
}

/// A sentence when the optimum's sensitivities are not unique
/// ([`DualRank`](crate::design::problem::DualRank)), else None.
pub fn degenerate_note(sol: &DesignSolution) -> Option<String> {
    let d = sol.dual_rank;
    (!d.unique()).then(|| {
        format!(
            "Degenerate vertex: {} constraints are active (model and trust-region ones \
             included) for {} unknowns, and only {} of their gradients are independent, so \
             the sensitivities are one member of a set of equally valid duals (the solver's \
             choice, which moves with round-off); only combinations of them are determined.",
            d.active, d.unknowns, d.independent
        )
    })
}

/// One sentence per active constraint: "relaxing X by 1 % buys y % velocity".
pub fn sensitivity_sentences(sol: &DesignSolution) -> Vec<String> {
    sol.active()
        .map(|c| {
            format!(
                "relaxing `{}` ({}) by 1 % buys {} % velocity",
                c.name,
                c.label,
                sig(c.sensitivity, 3)
            )
        })
        .collect()
}

/// Plain-text summary for a terminal.
pub fn summary_text(sol: &DesignSolution) -> String {
    let mut s = String::from("Optimal design\n");
    let rows = design_rows(sol);
    let w = rows.iter().map(|r| r.0.len()).max().unwrap_or(0);
    for (q, v, u) in &rows {
        let _ = writeln!(s, "  {q:<w$}  {v} {u}");
    }
    s.push_str("\nActive constraints and sensitivities (% velocity per % relaxation)\n");
    for c in sol.active() {
        let _ = writeln!(
            s,
            "  {:<26} {:>8}  {}",
            c.name,
            sig(c.sensitivity, 3),
            c.label
        );
    }
    if let Some(note) = degenerate_note(sol) {
        let _ = writeln!(s, "  {note}");
    }
    s.push_str("\nInactive constraints (value / bound)\n");
    for c in sol
        .constraints
        .iter()
        .filter(|c| !c.active && c.kind.is_design_requirement())
    {
        let _ = writeln!(s, "  {:<26} {:>8}  {}", c.name, sig(c.ratio, 3), c.label);
    }
    s
}

/// CSV of every constraint: name, kind, label, ratio, active, sensitivity.
pub fn constraints_csv(sol: &DesignSolution) -> String {
    let mut s = String::from("name,kind,label,ratio,active,sensitivity\n");
    for c in &sol.constraints {
        let _ = writeln!(
            s,
            "{},{},\"{}\",{:e},{},{:e}",
            c.name,
            kind_name(c.kind),
            c.label.replace('"', "'"),
            c.ratio,
            c.active,
            c.sensitivity
        );
    }
    s
}

/// CSV of the design rows: quantity, value, unit.
pub fn design_csv(sol: &DesignSolution) -> String {
    let mut s = String::from("quantity,value,unit\n");
    for (q, v, u) in design_rows(sol) {
        let _ = writeln!(s, "\"{q}\",{v},{u}");
    }
    s
}
