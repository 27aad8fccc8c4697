//! The confirmed fronts in words and numbers: how many front points the coupled model
//! confirms, what their simulated curves show (no inflow, the puff against its bound),
//! how far the simulated optimum lies from the GP's, and why the others stay unconfirmed.

use super::compute::ConfirmedPoint;
use super::{FrontPoint, ParetoResult};
use crate::experiment::studies::common::sig;
use crate::output::results::Quantity;
use std::fmt::Write;

/// What the confirmed points of both fronts add up to.
struct Summary {
    confirmed: usize,
    /// Of them, started from the previous point's confirmed design.
    warm_started: usize,
    unconfirmed: usize,
    /// Of them, inferred from a looser bound the coupled model cannot meet.
    not_attempted: usize,
    simulations: usize,
    /// Coupled runs spent on the unconfirmed points (and on confirmed points' failed
    /// warm starts and the bisection's discarded cold confirmations).
    other_runs: usize,
    most_iterations: usize,
    /// Smallest min Ū after the peak / peak over the confirmed points.
    min_inflow_ratio: f64,
    /// Largest puff / bound.
    max_puff_ratio: f64,
    /// Largest ζ_min/ζ_sim.
    max_damping_ratio: f64,
    /// Smallest and largest simulated Ū (confirmed) / GP estimate (optimum).
    velocity_ratio: (f64, f64),
}

fn summary(r: &ParetoResult) -> Option<Summary> {
    let unconfirmed = r.points().filter(|p| p.unconfirmed.is_some()).count();
    let not_attempted = r
        .points()
        .filter(|p| p.unconfirmed.is_some() && p.runs == Some(0))
        .count();
    let confirmed: Vec<_> = r.confirmed().collect();
    let simulations = confirmed.iter().map(|(_, c)| c.simulations).sum();
    let all_runs: usize = r.points().filter_map(|p| p.runs).sum();
    if confirmed.is_empty() && unconfirmed == 0 {
        return None;
    }
    let fold = |f: &dyn Fn(&ConfirmedPoint) -> f64, max: bool| {
        let it = confirmed.iter().map(|(_, c)| f(c));
        if max {
            it.fold(f64::NEG_INFINITY, f64::max)
        } else {
            it.fold(f64::INFINITY, f64::min)
        }
    };
    let ratios = confirmed.iter().map(|(s, c)| c.velocity / s.gp_velocity);
    Some(Summary {
        confirmed: confirmed.len(),
        warm_started: confirmed.iter().filter(|(_, c)| c.warm_started).count(),
        unconfirmed,
        not_attempted,
        simulations,
        other_runs: all_runs - simulations,
        most_iterations: confirmed
            .iter()
            .map(|(_, c)| c.iterations)
            .max()
            .unwrap_or(0),
        min_inflow_ratio: fold(&|c| c.inflow_ratio, false),
        max_puff_ratio: fold(&|c| c.puff_ratio.unwrap_or(f64::NAN), true),
        max_damping_ratio: fold(&|c| c.damping_ratio.unwrap_or(f64::NAN), true),
        velocity_ratio: (
            ratios.clone().fold(f64::INFINITY, f64::min),
            ratios.fold(f64::NEG_INFINITY, f64::max),
        ),
    })
}

/// The quantities of the confirmation, ids under `prefix` (none without it).
pub(super) fn quantities(prefix: &str, r: &ParetoResult) -> Vec<Quantity> {
    let Some(s) = summary(r) else {
        return vec![];
    };
    let q = |name: &str, v: f64, unit: &str| Quantity::new(format!("{prefix}.{name}"), v, unit);
    vec![
        q("confirmed_points", s.confirmed as f64, "-"),
        q("unconfirmed_points", s.unconfirmed as f64, "-"),
        q("not_attempted_points", s.not_attempted as f64, "-"),
        q("other_coupled_runs", s.other_runs as f64, "-"),
        q("confirmed_min_inflow_ratio", s.min_inflow_ratio, "-"),
        q("confirmed_max_puff_to_bound", s.max_puff_ratio, "-"),
        q(
            "confirmed_max_zeta_min_to_zeta_sim",
            s.max_damping_ratio,
            "-",
        ),
        q("confirmed_to_gp_velocity_min", s.velocity_ratio.0, "-"),
        q("confirmed_to_gp_velocity_max", s.velocity_ratio.1, "-"),
    ]
}

/// The Markdown of the confirmation (empty without it).
pub(super) fn report(r: &ParetoResult) -> String {
    let Some(s) = summary(r) else {
        return String::new();
    };
    let mut md = format!(
        "\n**Confirmed by the coupled model.** The sequential GP of `design_flight` along each front, every \
         feasible point started from the last design it confirmed on that front (continuation; from the point's \
         own GP optimum when there is none yet or that start fails): {} points confirmed ({} of them from the \
         previous point's design; {} coupled runs, at most {} iterations), {} unconfirmed (reasons in the \
         tables; {} of them not attempted, inferred from a looser bound the coupled model cannot meet: a \
         tighter bound admits a subset of the designs, so the same method would not meet it either; the \
         response-time front's first confirmed point is found by bisection from cold starts). {} more coupled \
         runs went into the points not confirmed, failed warm starts and the bisection's cold starts where \
         the walk then starts warm (every point's runs in the tables). On every confirmed point's simulated curve the smallest Ū after the peak is at least {} × the \
         peak (no inflow: ≥ 0), the puff lasts at most {} × its bound, and zeta_min/zeta_sim is at most {} \
         (both ≤ 1 to the sequential GP's constraint_tolerance: the simulated puff bound and Helmholtz margin \
         hold). The confirmed design's simulated Ū is {} to {} × the GP's estimate at the point's optimum: \
         below it where the GP's instantaneous deflection (Eq. 29) is optimistic, above it where the GP's \
         Eq. 20 damping bound is stricter than the simulated onset of inflow.\n",
        s.confirmed,
        s.warm_started,
        s.simulations,
        s.most_iterations,
        s.unconfirmed,
        s.not_attempted,
        s.other_runs,
        sig(s.min_inflow_ratio, 3),
        sig(s.max_puff_ratio, 4),
        sig(s.max_damping_ratio, 4),
        sig(s.velocity_ratio.0, 3),
        sig(s.velocity_ratio.1, 3),
    );
    let to_us = r.burst_period * 1e6;
    for (what, xs, front, k) in [
        ("response-time bound (µs)", &r.times, &r.time_front, to_us),
        ("zeta_min", &r.zetas, &r.zeta_front, 1.0),
    ] {
        md.push_str(&table(what, xs, front, k));
    }
    md
}

/// One front's table: the GP optimum against the confirmed design, or why none.
fn table(what: &str, xs: &[f64], front: &[FrontPoint], k: f64) -> String {
    let mut md = format!(
        "\n| {what} | U GP (m/s) | U confirmed, simulated (m/s) | ratio | R_o confirmed (µm) | \
         min U after peak / peak | puff / bound | zeta_min/zeta_sim | iterations | runs |\n\
         |---|---|---|---|---|---|---|---|---|---|\n"
    );
    for (x, p) in xs.iter().zip(front) {
        let Some(gp) = &p.solution else { continue };
        let x = sig(x * k, 3);
        let u = sig(gp.gp_velocity, 4);
        let opt = |v: Option<f64>| v.map_or("—".to_string(), |v| sig(v, 4));
        let _ = match (&p.confirmed, &p.unconfirmed) {
            (Some(c), _) => writeln!(
                md,
                "| {x} | {u} | {} | {} | {} | {} | {} | {} | {} | {} |",
                sig(c.velocity, 4),
                sig(c.velocity / gp.gp_velocity, 3),
                sig(c.design.orifice_radius * 1e6, 4),
                sig(c.inflow_ratio, 3),
                opt(c.puff_ratio),
                opt(c.damping_ratio),
                c.iterations,
                runs(c.simulations, p.runs)
            ),
            (None, Some(why)) => writeln!(
                md,
                "| {x} | {u} | unconfirmed: {why} | | | | | | | {} |",
                p.runs.unwrap_or(0)
            ),
            (None, None) => Ok(()),
        };
    }
    md
}

/// A confirmed point's runs: the sequential GP's that confirmed it, and the others spent
/// on the point (a failed warm start, a discarded cold start of the bisection) after a +.
fn runs(confirming: usize, all: Option<usize>) -> String {
    match all.map(|a| a.saturating_sub(confirming)) {
        Some(other) if other > 0 => format!("{confirming} + {other}"),
        _ => confirming.to_string(),
    }
}
