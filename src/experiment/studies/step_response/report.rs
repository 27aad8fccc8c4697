//! The Fig. 5 report: the runs' settings, the per-radius table, the oscillation
//! against the exact resonator and Eq. 21, and the paper's two claims checked; and the
//! warnings.

use super::{RadiusRun, StepResponseResult};
use crate::experiment::spec::{ExperimentFile, StepResponseSpec};
use crate::experiment::studies::common::sig;
use crate::experiment::studies::common::table::Table;
use crate::experiment::studies::common::text::list_or_none;
use std::f64::consts::PI;
use std::fmt::Write;

/// A number for a report table: 3 significant digits, exponent form when tiny.
fn num(x: f64) -> String {
    if x != 0.0 && x.abs() < 1e-3 {
        format!("{x:.2e}")
    } else {
        sig(x, 3)
    }
}

/// The Markdown section.
pub fn report(f: &ExperimentFile, spec: &StepResponseSpec, r: &StepResponseResult) -> String {
    let mut report = settings(f, spec, r);
    let mut table = Table::new([
        "R_o (µm)".to_string(),
        "ζ (Eq. 17)".to_string(),
        "Eq. 20".to_string(),
        "Ū_max (m/s)".to_string(),
        "t_peak (µs)".to_string(),
        format!("puff ≥ {}·Ū_max (µs)", spec.puff_level),
        "step dip (m/s)".to_string(),
        "min Ū after peak (m/s)".to_string(),
        "inflow / outflow volume".to_string(),
        "oscillates".to_string(),
    ]);
    let mut osc_rows = String::new();
    let mut osc_notes = String::new();
    let mut oscillating = vec![];
    for run in &r.radii {
        let r_um = run.radius * 1e6;
        let regime = if run.damping_ratio < 1.0 {
            "oscillating"
        } else {
            "overdamped"
        };
        if run.oscillates {
            oscillating.push(r_um);
        }
        table.row([
            sig(r_um, 3),
            sig(run.damping_ratio, 3),
            regime.to_string(),
            sig(run.puff.peak, 4),
            sig(run.puff.peak_time * 1e6, 3),
            sig(run.puff_duration.map_or(f64::NAN, |d| d * 1e6), 3),
            num(run.puff.min_before),
            num(run.puff.min_after),
            sig(run.inflow_volume / run.outflow_volume, 3),
            if run.oscillates { "yes" } else { "no" }.to_string(),
        ]);
        oscillation_row(run, &mut osc_rows, &mut osc_notes);
    }
    report.push_str(&table.to_string());
    if !osc_rows.is_empty() {
        let _ = writeln!(
            report,
            "\nThe oscillation after the puff (frequency α/2π and decay rate λ of Ū, from the zero crossings and \
             a log-linear fit of the lobe extremes after the peak) against the exact linear resonator (rigid \
             diaphragm, Womersley profile) and Eq. 21 (rigid, parabolic profile):\n\n\
             | R_o (µm) | simulated | exact linear resonator | Eq. 21 |\n|---|---|---|---|\n{osc_rows}\n\
             The free oscillation is a property of the cavity and orifice, not of the (long settled) diaphragm, \
             so the simulation should match the exact resonator.{osc_notes}"
        );
    }
    report.push_str(&claims(r, &oscillating, spec.criterion));
    report
}

/// The first two paragraphs: drive, time step, duration, sampling, Eq. 20.
fn settings(f: &ExperimentFile, spec: &StepResponseSpec, r: &StepResponseResult) -> String {
    let mut report = String::new();
    let f_plate = r.plate_frequency_hz;
    let _ = writeln!(
        report,
        "Coupled runs from rest, drive {} V ({} V/µm across t_p = {} µm) stepped at t = 0 and held; \
         plate damping {} N·s/m³ ({}× the critical damping of mode 1, f₁ = {} kHz). \
         Δt = {} ns = min(plate period {} µs, Helmholtz period of Eq. 13 at R_o = {} µm: {} µs) / {}; \
         duration {} µs ({} steps), the longest of {} puff time constants (slow root of Eq. 17) and {} Helmholtz periods over the radii. \
         Each series keeps every {}-th step ({} points), evenly spaced, so the CSV is a usable u(t) boundary condition.\n",
        sig(r.amplitude, 3),
        sig(r.amplitude / (r.piezo_thickness * 1e6), 3),
        sig(r.piezo_thickness * 1e6, 3),
        sig(r.damping, 4),
        sig(f.device.damping_factor.unwrap_or(1.0), 3),
        sig(f_plate * 1e-3, 4),
        sig(r.dt * 1e9, 3),
        sig(1e6 / f_plate, 3),
        sig(r.largest_radius.0 * 1e6, 3),
        sig(r.largest_radius.1 * 1e6, 3),
        f.grid.steps_per_period,
        sig(r.duration * 1e6, 3),
        r.steps,
        sig(spec.puff_time_constants, 3),
        sig(spec.helmholtz_periods, 3),
        r.stride,
        r.radii.first().map_or(0, |r| r.points.len()),
    );
    let _ = writeln!(
        report,
        "Eq. 20 puts the Helmholtz threshold at R_o = {} µm for g = {} µm (the exact linear resonator, with the \
         Womersley profile instead of Eq. 14's parabola: {} µm). \"Oscillates\" means min Ū after the peak < −{:e}·Ū_max.\n",
        sig(r.eq20_threshold_radius * 1e6, 4),
        sig(r.diaphragm_thickness * 1e6, 3),
        sig(r.exact_threshold_radius * 1e6, 4),
        spec.criterion
    );
    report
}

/// A radius's row of the oscillation table and its note on the Womersley number.
fn oscillation_row(run: &RadiusRun, rows: &mut String, notes: &mut String) {
    let Some(o) = &run.oscillation else {
        return;
    };
    let r_um = run.radius * 1e6;
    let (alpha, lambda, lobes) = (o.angular_frequency, o.decay_rate, o.lobes);
    let khz = |w: f64| w / (2.0 * PI) * 1e-3;
    let fmt_pair = |a: Option<(f64, f64)>| {
        a.map_or("–".to_string(), |(w, d)| {
            format!("{} kHz, {} /ms", sig(khz(w), 4), sig(d * 1e-3, 4))
        })
    };
    if let (Some(e), Some(eq21), Some(womersley)) = (o.exact, o.eq21, o.womersley) {
        let _ = write!(
            notes,
            " At R_o = {} µm (Womersley number R_o√(α/ν) = {}) the simulation is {:+.2} % / {:+.2} % \
             (frequency / decay) from the exact resonator and Eq. 21 is {:+.1} % / {:+.1} % from it: Eq. 14's \
             parabolic profile holds only at small Womersley numbers.",
            sig(r_um, 3),
            sig(womersley, 2),
            100.0 * (alpha - e.im) / e.im,
            100.0 * (lambda + e.re) / -e.re,
            100.0 * (eq21.angular_frequency - e.im) / e.im,
            100.0 * (eq21.decay_rate + e.re) / -e.re,
        );
    }
    let _ = writeln!(
        rows,
        "| {} | {} kHz, {} /ms ({lobes} lobes) | {} | {} |",
        sig(r_um, 3),
        sig(khz(alpha), 4),
        sig(lambda * 1e-3, 4),
        fmt_pair(o.exact.map(|s| (s.im, -s.re))),
        fmt_pair(o.eq21.map(|o| (o.angular_frequency, o.decay_rate))),
    );
}

/// The warnings: unmeasured puffs, device warnings, slow couplings.
pub fn warnings(
    _: &ExperimentFile,
    spec: &StepResponseSpec,
    r: &StepResponseResult,
) -> Vec<String> {
    let mut warnings = vec![];
    for run in &r.radii {
        let r_um = run.radius * 1e6;
        if run.puff_duration.is_none() {
            warnings.push(format!(
                "R_o = {} µm: the puff does not fall below {}·Ū_max within {} µs; its duration is not measured",
                sig(r_um, 3),
                spec.puff_level,
                sig(r.duration * 1e6, 3)
            ));
        }
        for w in &run.device_warnings {
            warnings.push(format!("R_o = {} µm: {}", sig(r_um, 3), w));
        }
        if run.evaluations_per_step > 10.0 {
            warnings.push(format!(
                "R_o = {} µm: {} pressure evaluations per step (the coupling converges slowly)",
                sig(r_um, 3),
                sig(run.evaluations_per_step, 3)
            ));
        }
    }
    warnings
}

/// The paper's two claims about Fig. 5, checked against the runs.
fn claims(result: &StepResponseResult, oscillating: &[f64], criterion: f64) -> String {
    let results = &result.radii;
    let r_opt = result.velocity_optimal_radius;
    let mut s = String::new();
    let (Some(small), Some(large)) = (
        results.iter().min_by(|a, b| a.radius.total_cmp(&b.radius)),
        results.iter().max_by(|a, b| a.radius.total_cmp(&b.radius)),
    ) else {
        return s;
    };
    let best = results
        .iter()
        .max_by(|a, b| a.puff.peak.total_cmp(&b.puff.peak))
        .unwrap_or(large);
    let longest = results
        .iter()
        .filter_map(|r| r.puff_duration.map(|d| (r.radius, d)))
        .max_by(|a, b| a.1.total_cmp(&b.1));
    let smallest_peak = results.iter().all(|r| r.puff.peak >= small.puff.peak);
    let longest_is_small = longest.is_some_and(|(r, _)| r == small.radius);
    let _ = writeln!(
        s,
        "\n**Paper's claims.** (1) \"The strong viscous forces developed in a small orifice (R_o = {} µm) reduce the \
         maximum velocity and lengthen the period of actuation\": its Ū_max = {} m/s is {} ({} of the largest, {} m/s \
         at R_o = {} µm) and its puff {}{}. (2) \"A larger orifice (R_o = {} µm) produces a greater velocity, but \
         also exhibits an oscillation\": its Ū_max = {} m/s is {}× the smallest orifice's{}, and after the puff Ū \
         falls to {} m/s ({}% of Ū_max) — inflow, the Helmholtz oscillation.",
        sig(small.radius * 1e6, 3),
        sig(small.puff.peak, 3),
        if smallest_peak {
            "the smallest"
        } else {
            "not the smallest"
        },
        sig(small.puff.peak / best.puff.peak, 2),
        sig(best.puff.peak, 3),
        sig(best.radius * 1e6, 3),
        if longest_is_small {
            "is the longest"
        } else {
            "is not the longest"
        },
        longest.map_or(String::new(), |(r, d)| format!(
            " (longest: {} µs at R_o = {} µm)",
            sig(d * 1e6, 3),
            sig(r * 1e6, 3)
        )),
        sig(large.radius * 1e6, 3),
        sig(large.puff.peak, 3),
        sig(large.puff.peak / small.puff.peak, 2),
        if best.radius == large.radius {
            String::new()
        } else {
            format!(
                " (though below R_o = {} µm's {} m/s: the velocity optimum, Eq. 27 × 1.14 = {} µm, lies between)",
                sig(best.radius * 1e6, 3),
                sig(best.puff.peak, 3),
                sig(r_opt * 1e6, 3)
            )
        },
        sig(large.puff.min_after, 3),
        sig(100.0 * large.puff.inflow_ratio(), 2),
    );
    s.push_str(&oscillating_radii(result, oscillating, criterion));
    s.push_str(&step_dip(results, small));
    s
}

/// Which radii oscillate, against Eq. 20.
fn oscillating_radii(result: &StepResponseResult, oscillating: &[f64], criterion: f64) -> String {
    let r20 = result.eq20_threshold_radius;
    let mut s = String::new();
    let predicted: Vec<f64> = result
        .radii
        .iter()
        .filter(|r| r.radius > r20)
        .map(|r| r.radius * 1e6)
        .collect();
    let agreement = if predicted == oscillating {
        "the same radii as Eq. 20 predicts"
    } else {
        "not the radii Eq. 20 predicts"
    };
    let _ = writeln!(
        s,
        "\nOscillating radii (criterion ε = {criterion:e}): {} µm; Eq. 20 predicts oscillation above {} µm at this scale, \
         i.e. for {} µm: {agreement}. The paper's text singles out Fig. 5d (the largest radius), but by its own Eq. 20 \
         every radius above the threshold rings, less strongly the closer it is (ζ of Eq. 17 ∝ R_o⁻³).",
        list_or_none(oscillating),
        sig(r20 * 1e6, 3),
        list_or_none(&predicted),
    );
    s
}

/// The dip of Eq. 10's outlet velocity at the step itself, which is no oscillation.
fn step_dip(results: &[RadiusRun], small: &RadiusRun) -> String {
    let mut s = String::new();
    let (dip_lo, dip_hi) = results
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| {
            (a.min(r.puff.min_before), b.max(r.puff.min_before))
        });
    let dips = if sig(dip_lo, 3) == sig(dip_hi, 3) {
        sig(dip_lo, 3)
    } else {
        format!("{}…{}", sig(dip_lo, 3), sig(dip_hi, 3))
    };
    let _ = writeln!(
        s,
        "\nEvery run also dips to {dips} m/s at the step itself, before the puff: Eq. 10's outlet velocity \
         −(l/2ρ₂)∂ρ₁/∂t while the diaphragm compresses the cavity and u₁ is still zero. It is no Helmholtz \
         oscillation (it comes before the peak and is nearly the same at every radius) and is not counted; for the \
         smallest orifice it is {}% of Ū_max, so a criterion on the minimum over all time would call it inflow.",
        sig(-100.0 * small.puff.min_before / small.puff.peak, 2),
    );
    s
}
