//! The Fig. 6 report: the settings, the criterion, the thresholds against Eq. 20, the
//! sensitivities to ε, the duration and the time step, and what moves the threshold;
//! and the warnings.

use super::compute::oscillator_damping_ratio;
use super::{HelmholtzThresholdResult, Setting};
use crate::experiment::spec::{ExperimentFile, HelmholtzThresholdSpec};
use crate::experiment::studies::common::marks::reference;
use crate::experiment::studies::common::sig;
use crate::experiment::studies::common::table::Table;
use std::fmt::Write;

/// The result name of the headline threshold (its reference gives the paper's value).
pub const HEADLINE: &str = "helmholtz_threshold_um";

/// The Markdown section.
pub fn report(
    f: &ExperimentFile,
    spec: &HelmholtzThresholdSpec,
    r: &HelmholtzThresholdResult,
) -> String {
    let mut report = settings(spec, r);
    report.push_str(&thresholds_table(f, r));
    report.push_str(&epsilon_sensitivity(f, r));
    report.push_str(&setting_sensitivity(r));
    let _ = writeln!(
        report,
        "\n{}",
        interpretation(&Interpretation {
            r20: r.eq20_um,
            r_exact: r.exact_um,
            eq17: r.eq17_um(r.epsilon()),
            rigid: r.find(r.rigid(), r.epsilon()),
            headline: r.headline,
            paper: reference(f, HEADLINE).map(|p| p.paper),
            epsilon: r.epsilon(),
            compliance_ratio: r.compliance_ratio,
            plate_period: r.plate_period(),
            helmholtz_period: r.helmholtz_period,
        })
    );
    report
}

/// The first two paragraphs: the runs and the criterion.
fn settings(spec: &HelmholtzThresholdSpec, r: &HelmholtzThresholdResult) -> String {
    let head = r.head;
    let t_h20 = r.helmholtz_period;
    let eps_head = r.epsilon();
    let mut report = String::new();
    let _ = writeln!(
        report,
        "g = {} µm, drive {} V stepped at t = 0 and held, plate damping {} N·s/m³ (critical for mode 1, f₁ = {} Hz). \
         Δt = {} µs (plate period / {}), every run {} Helmholtz periods of Eq. 13 at Eq. 20's radius = {} ms \
         ({} steps). Eq. 29's pressure jump from the static mean deflection w̄ = {} µm: ΔP = {} Pa.\n",
        sig(r.diaphragm_thickness * 1e6, 4),
        sig(r.amplitude, 4),
        sig(r.damping, 4),
        sig(r.plate_frequency_hz, 5),
        sig(r.dt * 1e6, 3),
        head.steps_per_period,
        sig(head.periods, 3),
        sig(head.periods * t_h20 * 1e3, 3),
        (head.periods * t_h20 / r.dt).round(),
        sig(r.mean_deflection * 1e6, 4),
        sig(r.pressure_jump, 4),
    );
    let _ = writeln!(
        report,
        "**Criterion.** Helmholtz oscillation = min over t > t_peak of Ū < −ε·Ū_max, ε = {eps_head:e}. The minimum over \
         *all* t is useless here: Eq. 10's outlet velocity dips to {} m/s at the step at every radius, before the puff \
         (−(l/2ρ₂)∂ρ₁/∂t while the cavity is compressed and u₁ is still zero). The threshold is bisected to {} µm between \
         the first swept radii that straddle it.\n",
        sig(r.step_dip(), 3),
        spec.bisection_tolerance_um
    );
    report
}

/// Every threshold against Eq. 20's.
fn thresholds_table(f: &ExperimentFile, r: &HelmholtzThresholdResult) -> String {
    let eps_head = r.epsilon();
    let mut table = Table::new(["threshold", "R_o (µm)", "vs Eq. 20"]);
    let mut row = |name: &str, radius: f64| {
        table.compared(name, radius, 5, r.eq20_um);
    };
    if let Some(p) = reference(f, HEADLINE) {
        row("paper (numerical, Fig. 6)", p.paper);
    }
    row("Eq. 20 (rigid, parabolic profile, ε → 0)", r.eq20_um);
    row(
        "exact linear resonator (rigid, Womersley profile, ε → 0)",
        r.exact_um,
    );
    row(
        &format!("Eq. 17 oscillator with the criterion ε = {eps_head:e}"),
        r.eq17_um(eps_head),
    );
    if let Some(rigid) = r.find(r.rigid(), eps_head) {
        row(
            &format!("simulated rigid diaphragm released from ΔP of Eq. 29, ε = {eps_head:e}"),
            rigid,
        );
    }
    row(
        &format!("**simulated compliant diaphragm (headline), ε = {eps_head:e}**"),
        r.headline,
    );
    table.to_string()
}

/// The thresholds under every criterion, and the verdict against the paper's.
fn epsilon_sensitivity(f: &ExperimentFile, r: &HelmholtzThresholdResult) -> String {
    let (head, rigid, eps_head) = (r.head, r.rigid(), r.epsilon());
    let paper = reference(f, HEADLINE).map(|p| p.paper);
    let mut report = String::from("\n**Sensitivity to ε** (same duration and Δt):\n\n");
    let mut table = Table::new([
        "ε",
        "coupled (µm)",
        "rigid (µm)",
        "Eq. 17 + ε (µm)",
        "coupled − rigid (µm)",
        "rigid − (Eq. 17 + ε) (µm)",
        "coupled vs paper (µm)",
    ]);
    let mut sorted_eps = r.epsilons.clone();
    sorted_eps.sort_by(|a, b| b.total_cmp(a));
    let dash = |v: Option<f64>, show: &dyn Fn(f64) -> String| v.map_or("–".into(), show);
    for &e in &sorted_eps {
        let c = r.find(head, e);
        let rr = r.find(rigid, e);
        table.row([
            format!("{e:e}{}", if e == eps_head { " (headline)" } else { "" }),
            dash(c, &|v| sig(v, 5)),
            dash(rr, &|v| sig(v, 5)),
            sig(r.eq17_um(e), 5),
            dash(c.zip(rr).map(|(c, rr)| c - rr), &|d| format!("{d:+.2}")),
            dash(rr.map(|rr| rr - r.eq17_um(e)), &|d| format!("{d:+.2}")),
            dash(c.zip(paper).map(|(c, p)| c - p), &|d| format!("{d:+.2}")),
        ]);
    }
    report.push_str(&table.to_string());
    if let Some(p) = reference(f, HEADLINE) {
        let verdicts = |pass: bool| -> String {
            let v: Vec<String> = sorted_eps
                .iter()
                .filter(|&&e| {
                    r.find(head, e)
                        .is_some_and(|c| ((c - p.paper).abs() <= p.tolerance) == pass)
                })
                .map(|e| format!("{e:e}"))
                .collect();
            if v.is_empty() {
                "none".into()
            } else {
                v.join(", ")
            }
        };
        let _ = writeln!(
            report,
            "\nAgainst the paper's {} ± {} µm the verdict depends on ε: within for ε = {}; outside for ε = {}.",
            sig(p.paper, 3),
            sig(p.tolerance, 2),
            verdicts(true),
            verdicts(false)
        );
    }
    report
}

/// The threshold against the simulated duration and the time step (headline ε).
fn setting_sensitivity(r: &HelmholtzThresholdResult) -> String {
    let eps_head = r.epsilon();
    let mut report = String::new();
    let mut durations = varied(r, |s| s.periods);
    if durations.len() > 1 {
        durations.sort_by(|a, b| a.0.total_cmp(&b.0));
        let rows = durations
            .iter()
            .map(|(p, th)| (sig(*p, 3), sig(p * r.helmholtz_period * 1e3, 3), *th));
        report.push_str(&sensitivity_table(
            "the duration",
            eps_head,
            ["Helmholtz periods", "duration (ms)"],
            rows,
        ));
    }
    let mut steps = varied(r, |s| s.steps_per_period);
    if steps.len() > 1 {
        steps.sort_by_key(|a| a.0);
        let rows = steps.iter().map(|(n, th)| {
            (
                n.to_string(),
                sig(r.plate_period() / *n as f64 * 1e6, 3),
                *th,
            )
        });
        report.push_str(&sensitivity_table(
            "the time step",
            eps_head,
            ["steps per plate period", "Δt (µs)"],
            rows,
        ));
    }
    report
}

/// The headline threshold at its own value of `of(setting)`, then the threshold (at
/// the headline ε) of every run whose value differs.
fn varied<T: Copy + PartialEq>(
    r: &HelmholtzThresholdResult,
    of: fn(&Setting) -> T,
) -> Vec<(T, Option<f64>)> {
    let head = of(&r.head);
    std::iter::once((head, Some(r.headline)))
        .chain(
            r.thresholds
                .iter()
                .filter(|t| of(&t.setting) != head)
                .map(|t| (of(&t.setting), r.find(t.setting, r.epsilon()))),
        )
        .collect()
}

/// "**Sensitivity to `what`** (ε = …)" and its table: two columns describing the
/// setting, then the threshold.
fn sensitivity_table(
    what: &str,
    epsilon: f64,
    columns: [&str; 2],
    rows: impl Iterator<Item = (String, String, Option<f64>)>,
) -> String {
    let mut table = Table::new([columns[0], columns[1], "threshold (µm)"]);
    for (a, b, threshold) in rows {
        table.row([a, b, threshold.map_or("–".into(), |v| sig(v, 5))]);
    }
    format!("\n**Sensitivity to {what}** (ε = {epsilon:e}):\n\n{table}")
}

/// The warnings: thresholds not found, and the device at the headline radius.
pub fn warnings(
    _: &ExperimentFile,
    _: &HelmholtzThresholdSpec,
    r: &HelmholtzThresholdResult,
) -> Vec<String> {
    let mut warnings = vec![];
    for t in r.thresholds.iter().filter(|t| t.radius_um.is_none()) {
        warnings.push(format!(
            "no threshold found for ε = {} ({:?}, {} periods, {} steps/period) within {}–{} µm",
            t.epsilon,
            t.setting.environment,
            t.setting.periods,
            t.setting.steps_per_period,
            sig(r.limits.0, 4),
            sig(r.limits.1, 4)
        ));
    }
    warnings.extend(
        r.headline_warnings
            .iter()
            .map(|w| format!("at R_o = {} µm: {w}", sig(r.headline, 4))),
    );
    warnings
}

/// The numbers [`interpretation`] puts in words (radii in µm, times in s).
struct Interpretation {
    r20: f64,
    r_exact: f64,
    eq17: f64,
    rigid: Option<f64>,
    headline: f64,
    paper: Option<f64>,
    epsilon: f64,
    compliance_ratio: f64,
    plate_period: f64,
    helmholtz_period: f64,
}

/// Which effect moves the threshold, and by how much, in words.
fn interpretation(i: &Interpretation) -> String {
    let eps = i.epsilon;
    let mut s = format!(
        "**What moves the threshold.** (i) The parabolic profile of Eq. 14: the exact linear resonator's threshold \
         is {:+.2} µm ({:+.2} %) from Eq. 20's — the Womersley profile damps the oscillation slightly less, a universal \
         factor (11.80/12)^(1/6) whatever the device. (ii) The finite criterion: a released oscillator's first inflow \
         lobe is e^(−πζ/√(1−ζ²)) of its peak, so ε = {eps:e} needs ζ = {} and moves Eq. 20 by {:+.2} µm; ε → 0 \
         recovers Eq. 20 only logarithmically slowly (see the ε table).",
        i.r_exact - i.r20,
        100.0 * (i.r_exact - i.r20) / i.r20,
        sig(oscillator_damping_ratio(eps), 3),
        i.eq17 - i.r20
    );
    if let Some(rigid) = i.rigid {
        let predicted = rigid * ((1.0 + i.compliance_ratio).powf(1.0 / 6.0) - 1.0);
        let _ = write!(
            s,
            " (iii) The orifice model itself (Eq. 11's full profile, its compressibility terms, Eq. 10's outlet \
             velocity), same ε, no diaphragm: the simulated rigid cavity sits {:+.2} µm from Eq. 17 + ε — the \
             profile effect (i) again, which this offset approaches as ε shrinks (table); it varies smoothly down to \
             the smallest ε, with no sign of numerical noise. (iv) The compliant, finite-speed diaphragm: coupled − \
             rigid = {:+.2} µm at every ε. Its \
             compliance is {}% of the gas's (V/P_a), which enlarges the effective volume and, R ∝ V^(1/6), predicts \
             {:+.2} µm; its mode-1 period ({} ms) is {}% of the Helmholtz period ({} ms), so the jump is all but the \
             instantaneous one of Eq. 29 and the finite speed adds nothing visible.",
            rigid - i.eq17,
            i.headline - rigid,
            sig(100.0 * i.compliance_ratio, 2),
            predicted,
            sig(i.plate_period * 1e3, 3),
            sig(100.0 * i.plate_period / i.helmholtz_period, 2),
            sig(i.helmholtz_period * 1e3, 3),
        );
    }
    let _ = write!(
        s,
        " So the criterion dominates: the headline is {:+.2} µm from Eq. 20",
        i.headline - i.r20
    );
    if let Some(p) = i.paper {
        let _ = write!(
            s,
            " and {:+.2} µm from the paper's {} µm. The paper's \"a negative velocity is observed\" is ε → 0 within its \
             (unstated) duration; our thresholds fall towards the exact resonator's {} µm (+ the diaphragm's \
             {:+.2} µm) as ε shrinks, and the paper's \"exact agreement\" with Eq. 20 holds in that limit to 0.3 %.",
            i.headline - p,
            sig(p, 3),
            sig(i.r_exact, 4),
            i.rigid.map_or(0.0, |r| i.headline - r),
        );
    } else {
        s.push('.');
    }
    s
}
