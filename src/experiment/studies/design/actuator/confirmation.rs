//! The `actuator` study's confirmed design: its quantities, its REPORT.md section and
//! its two figures — the sequential GP's convergence with the confirmed puff (no inflow
//! and the burst-time bound on the simulated curve), and the array's power against the
//! drag power at stake.

use super::ActuatorResult;
use crate::design::confirmation_report as confirmed;
use crate::design::power::PowerBudget;
use crate::design::sequential::Confirmation;
use crate::experiment::spec::DesignSpec;
use crate::experiment::studies::common::marks::{value_line, value_point};
use crate::experiment::studies::common::quantity::Named;
use crate::experiment::studies::common::sig;
use crate::figure::{Axis, Figure, Marker, Panel, Series};
use crate::output::results::Quantity;
use std::fmt::Write;

/// The confirmed design's, the local search's and the power budget's quantities.
pub fn quantities(n: &Named<'_>, r: &ActuatorResult) -> Vec<Quantity> {
    let mut q = vec![];
    if let Some(c) = &r.confirmation {
        let d = &c.design;
        let x = d.design;
        q.extend([
            n.q("confirmed.iterations", (c.iterations.len() - 1) as f64, "-"),
            n.q("confirmed.simulations", c.simulations as f64, "-"),
            n.q("confirmed.orifice_radius_um", x.orifice_radius * 1e6, "µm"),
            n.q("confirmed.orifice_length_um", x.orifice_length * 1e6, "µm"),
            n.q("confirmed.cavity_height_um", x.cavity_height * 1e6, "µm"),
            n.q(
                "confirmed.diaphragm_radius_um",
                x.diaphragm_radius * 1e6,
                "µm",
            ),
            n.q(
                "confirmed.diaphragm_thickness_um",
                x.diaphragm_thickness * 1e6,
                "µm",
            ),
            n.q("confirmed.simulated_peak_m_s", d.run.peak_velocity, "m/s"),
            n.q("confirmed.predicted_peak_m_s", c.predicted_velocity, "m/s"),
            n.q("confirmed.gp_estimate_m_s", d.performance.velocity, "m/s"),
            n.q("confirmed.min_after_peak_ratio", d.run.inflow_ratio(), "-"),
            n.q("confirmed.puff_duration_us", d.puff_duration() * 1e6, "µs"),
        ]);
        if let Some(z) = d.simulated_damping_ratio() {
            q.push(n.q("confirmed.simulated_damping_ratio", z, "-"));
        }
    }
    if let Some(l) = &r.local_search {
        q.push(n.q("local_search.best_gain", l.best_gain.exp_m1(), "-"));
        q.push(n.q("local_search.feasible_neighbours", l.feasible as f64, "-"));
    }
    if let Some(p) = &r.power {
        q.extend([
            n.q(
                "power.effective_capacitance_pf",
                p.capacitances.effective * 1e12,
                "pF",
            ),
            n.q(
                "power.supply_energy_per_puff_pj",
                p.energy.supply * 1e12,
                "pJ",
            ),
            n.q("power.array_w_per_m2", p.array_power, "W/m²"),
            n.q(
                "power.array_recovered_w_per_m2",
                p.array_power_recovered,
                "W/m²",
            ),
            n.q("power.drag_w_per_m2", p.drag_power, "W/m²"),
            n.q("power.fraction_of_drag", p.fraction, "-"),
            n.q(
                "power.fraction_of_drag_recovered",
                p.fraction_recovered,
                "-",
            ),
        ]);
    }
    q
}

/// The REPORT.md section of the confirmed design, the local search and the power.
pub fn report(md: &mut String, spec: &DesignSpec, r: &ActuatorResult) {
    let Some(c) = &r.confirmation else {
        return;
    };
    md.push_str(
        "\n**The design the coupled model confirms** (sequential GP: simulate the iterate, fit every ratio \
         simulated / GP estimate as a local monomial from a stencil of coupled runs, fold the monomials into the \
         GP and re-solve within a trust region, until the design and the simulated velocity change by less than \
         the tolerance). Iterations (sizes in µm):\n\n",
    );
    md.push_str(&confirmed::iterations_markdown(c));
    md.push_str("\nCorrection monomials fitted at each iterate (ratio there and exponents):\n\n");
    md.push_str(&confirmed::corrections_markdown(c));
    md.push('\n');
    md.push_str(&confirmed::confirmation_summary(&r.requirements, c));
    let active: Vec<String> = c
        .solution
        .active()
        .map(|a| format!("`{}`", a.name))
        .collect();
    let slope = c.iterations[0].corrections.as_ref().map_or(f64::NAN, |f| {
        f.velocity_gradient[crate::design::problem::RO]
    });
    let _ = writeln!(
        md,
        "\nActive at the confirmed design: {}. Where the GP's velocity peaks at the crossing of Eq. 26 and Eq. 24, \
         the simulated peak still rises as the orifice shrinks (d ln U_sim / d ln R_o = {} at the GP optimum): \
         the sequential GP moves R_o down to the requirement that stops it.",
        if active.is_empty() {
            "none".to_string()
        } else {
            active.join(", ")
        },
        sig(slope, 3)
    );
    if let Some(l) = &r.local_search {
        let tolerance = spec.confirmation.as_ref().map_or(0.0, |c| c.tolerance);
        let _ = writeln!(md, "\n{}", confirmed::local_search_sentence(l, tolerance));
    }
    if let Some(p) = &r.power {
        md.push_str(
            "\n**The array's power budget at flight scale** (the confirmed design's simulated puff, one \
             hard-switched voltage step per actuation; the PZT's capacitance from its permittivity; the \
             actuation rate of the demands study; the drag power tau_w U_inf = rho v*^2 U_inf of the paper's flight \
             conditions):\n\n",
        );
        md.push_str(&confirmed::power_markdown(p));
    }
}

/// The convergence and the confirmed puff.
pub fn convergence_figure(id: &str, title: &str, r: &ActuatorResult, c: &Confirmation) -> Figure {
    let k = |f: &dyn Fn(&crate::design::sequential::Iteration) -> f64| -> Vec<[f64; 2]> {
        c.iterations
            .iter()
            .map(|it| [it.index as f64, f(it)])
            .collect()
    };
    let iterations = Panel::new(
        "a) sequential GP: velocity at each iterate",
        Axis::linear("iteration k"),
        Axis::linear("jet velocity U (m/s)"),
    )
    .with_series(Series::line_markers(
        "simulated (coupled model)",
        k(&|it| it.simulated_velocity),
    ))
    .with_series(Series::line_markers(
        "predicted by the GP that chose it",
        k(&|it| it.predicted_velocity),
    ))
    .with_series(Series::line_markers(
        "uncorrected GP estimate",
        k(&|it| it.gp_velocity),
    ));
    let d = &c.design;
    let trace: Vec<[f64; 2]> = d.run.trace.iter().map(|[t, u]| [t * 1e6, *u]).collect();
    let mut puff = Panel::new(
        "b) the confirmed design's puff",
        Axis::linear("time after the step t (µs)"),
        Axis::linear("jet velocity U (m/s)"),
    )
    .with_series(Series::line("coupled simulation", trace))
    .with_marker(Marker::hline(0.0, "U = 0: no inflow above").with_color(4))
    .with_marker(
        Marker::hline(
            d.run.min_velocity_after_peak,
            format!(
                "min U after the peak {} m/s",
                sig(d.run.min_velocity_after_peak, 3)
            ),
        )
        .with_color(1),
    );
    if let Some(b) = r.requirements.max_response_time {
        puff = puff.with_marker(value_line(b * 1e6, "burst-time bound", 3, "µs").with_color(3));
    }
    if let Some(t) = d.run.puff_duration {
        puff = puff.with_marker(
            value_point(
                t * 1e6,
                d.run.peak_velocity / std::f64::consts::E,
                "U = peak/e at",
                3,
                "µs",
            )
            .with_color(2),
        );
    }
    Figure::grid(
        format!("{id}.confirmation"),
        format!("{title}: the design the coupled model confirms"),
        (1, 2),
        vec![iterations, puff],
    )
}

/// The array's power against the drag power a given drag reduction saves.
pub fn power_figure(id: &str, title: &str, p: &PowerBudget) -> Figure {
    let lo = (0.1 * p.fraction_recovered).min(1e-7);
    let fractions: Vec<f64> = (0..=60)
        .map(|i| lo * (1.0 / lo).powf(i as f64 / 60.0))
        .collect();
    let saved: Vec<[f64; 2]> = fractions.iter().map(|f| [*f, f * p.drag_power]).collect();
    let panel = Panel::new(
        "",
        Axis::log("drag reduction (fraction of the skin-friction drag)"),
        Axis::log("power per m² of wall (W/m²)"),
    )
    .with_series(Series::line(
        "drag power saved, reduction × tau_w U_inf",
        saved,
    ))
    .with_marker(
        Marker::hline(
            p.array_power,
            format!("array, hard-switched {} W/m²", sig(p.array_power, 3)),
        )
        .with_color(1),
    )
    .with_marker(
        Marker::hline(
            p.array_power_recovered,
            format!(
                "array, ideal charge recovery {} W/m²",
                sig(p.array_power_recovered, 3)
            ),
        )
        .with_color(2),
    )
    .with_marker(
        Marker::hline(
            p.jet_power,
            format!("jets' kinetic power {} W/m²", sig(p.jet_power, 3)),
        )
        .with_color(3),
    )
    .with_marker(value_line(p.fraction, "break-even reduction", 3, "").with_color(1));
    Figure::single(
        format!("{id}.power"),
        format!("{title}: array power vs drag power"),
        panel,
    )
}
