//! Fig. 5: the jet velocity Ū(t) of pressure-jump devices after a voltage step, one
//! panel per orifice radius.
//!
//! Each radius is one coupled run (diaphragm + cavity + orifice) from rest under a
//! step held afterwards. The time step comes from the shortest time scale (plate mode 1
//! and the Helmholtz period of Eq. 13 at the largest radius), the duration from the
//! slowest (the puff time constant, the slow root of Eq. 17, at the smallest radius, or
//! a few Helmholtz periods), so every panel shows the whole puff and its aftermath.
//!
//! What is measured per radius: the peak Ū_max and its time, the puff duration (the
//! time Ū stays above a level of Ū_max), the minimum after the peak and the inflow it
//! implies, and, where the flow oscillates, the oscillation's frequency and decay rate
//! compared with Eq. 21 and with the exact linear resonator. "Oscillates" uses the
//! Fig. 6 criterion: Ū < −ε·Ū_max *after* the peak, because Eq. 10's outlet velocity
//! dips below zero for an instant at the step itself (∂ρ₁/∂t > 0 while u₁ is still 0),
//! which is no Helmholtz oscillation.
//!
//! The figure's series are the time histories sampled evenly (every k-th step, at most
//! `max_points` per series), so the CSV doubles as a u(t) boundary condition for a CFD
//! code.
//!
//! [`PuffTracker`] (the online peak / minimum-after-peak bookkeeping) is shared with the
//! Fig. 6 study.

use super::common::{config, modes, par_map, sig};
use crate::closed_form::helmholtz::{oscillating_root, threshold_radius};
use crate::complex::Complex;
use crate::experiment::load::{drive_amplitude, waveform};
use crate::experiment::{Context, StudyError, StudyOutput};
use crate::figure::{Axis, Figure, Marker, Panel, Series};
use crate::model::actuator::{Actuator, Environment, Sample};
use crate::output::results::Quantity;
use crate::theory;
use std::f64::consts::PI;
use std::fmt::Write;

/// Online summary of a jet-velocity history: the peak, and the extremes before and
/// after it, without storing the history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PuffTracker {
    /// Largest Ū so far, m/s, and its time, s.
    pub peak: f64,
    pub peak_time: f64,
    /// Smallest Ū before the peak (the step's dip), m/s.
    pub min_before: f64,
    /// Smallest Ū after the peak, m/s, and its time, s.
    pub min_after: f64,
    pub min_after_time: f64,
}

impl PuffTracker {
    /// At rest at t = 0.
    pub fn new() -> Self {
        PuffTracker {
            peak: 0.0,
            peak_time: 0.0,
            min_before: 0.0,
            min_after: f64::INFINITY,
            min_after_time: f64::NAN,
        }
    }

    /// Takes the next sample (times increasing).
    pub fn push(&mut self, time: f64, u: f64) {
        if u > self.peak {
            // A new peak: everything seen so far was before it.
            self.min_before = self.min_before.min(self.min_after);
            self.peak = u;
            self.peak_time = time;
            self.min_after = f64::INFINITY;
            self.min_after_time = f64::NAN;
        } else if u < self.min_after {
            self.min_after = u;
            self.min_after_time = time;
        }
    }

    /// Inflow after the peak as a fraction of the peak, −min_{t>t_peak} Ū / Ū_max
    /// (≤ 0 when Ū stays positive).
    pub fn inflow_ratio(&self) -> f64 {
        -self.min_after / self.peak
    }

    /// The Helmholtz-oscillation criterion: min_{t>t_peak} Ū < −ε·Ū_max.
    pub fn oscillates(&self, criterion: f64) -> bool {
        self.peak > 0.0 && self.inflow_ratio() > criterion
    }
}

/// Everything measured on one radius.
struct RadiusResult {
    radius: f64,
    /// Decimated (t µs, Ū m/s) for the figure.
    points: Vec<[f64; 2]>,
    puff: PuffTracker,
    puff_duration: Option<f64>,
    outflow_volume: f64,
    inflow_volume: f64,
    /// Measured (α rad/s, λ 1/s) from the lobes after the peak, and the lobes used.
    oscillation: Option<(f64, f64, usize)>,
    evaluations_per_step: f64,
}

/// Time where the segment (t0, u0)–(t1, u1) crosses `level`.
fn crossing(t0: f64, u0: f64, t1: f64, u1: f64, level: f64) -> f64 {
    t0 + (t1 - t0) * (level - u0) / (u1 - u0)
}

/// Frequency and decay rate of the oscillation after the peak: zero crossings give the
/// half periods, the extremes of the lobes between them the decay (log-linear fit).
/// Lobes below `floor`·Ū_max are left out (round-off). None with fewer than two lobes.
fn measure_oscillation(
    history: &[(f64, f64)],
    from: usize,
    peak: f64,
    floor: f64,
) -> Option<(f64, f64, usize)> {
    let mut crossings = vec![];
    let mut lobes: Vec<(f64, f64)> = vec![];
    let mut extreme = (f64::NAN, 0.0f64);
    for w in history[from..].windows(2) {
        let ((t0, u0), (t1, u1)) = (w[0], w[1]);
        if u1.abs() > extreme.1.abs() {
            extreme = (t1, u1);
        }
        if (u0 > 0.0) != (u1 > 0.0) {
            if !crossings.is_empty() {
                lobes.push(extreme);
            }
            crossings.push(crossing(t0, u0, t1, u1, 0.0));
            extreme = (f64::NAN, 0.0);
        }
    }
    let significant = lobes
        .iter()
        .take_while(|(_, u)| u.abs() > floor * peak)
        .count();
    if significant < 2 {
        return None;
    }
    let half_periods: Vec<f64> = crossings[..=significant]
        .windows(2)
        .map(|w| w[1] - w[0])
        .collect();
    let alpha = PI / (half_periods.iter().sum::<f64>() / half_periods.len() as f64);
    // Least-squares slope of ln|lobe| against its time.
    let pts: Vec<(f64, f64)> = lobes[..significant]
        .iter()
        .map(|(t, u)| (*t, u.abs().ln()))
        .collect();
    let n = pts.len() as f64;
    let (mt, my) = pts
        .iter()
        .fold((0.0, 0.0), |(a, b), (t, y)| (a + t / n, b + y / n));
    let (sty, stt) = pts.iter().fold((0.0, 0.0), |(a, b), (t, y)| {
        (a + (t - mt) * (y - my), b + (t - mt) * (t - mt))
    });
    Some((alpha, -sty / stt, significant))
}

/// Lobes smaller than this fraction of Ū_max are not used to measure the oscillation:
/// the history there is at the level of the pressure iteration's tolerance.
const LOBE_FLOOR: f64 = 1e-6;

/// A number for a report table: 3 significant digits, exponent form when tiny.
fn num(x: f64) -> String {
    if x != 0.0 && x.abs() < 1e-3 {
        format!("{x:.2e}")
    } else {
        sig(x, 3)
    }
}

/// `3.8` → `3_8`, for result ids.
pub(crate) fn id_number(x: f64) -> String {
    format!("{x}").replace(['.', '-'], "_")
}

/// Runs the study.
pub fn run(ctx: &Context<'_>) -> Result<StudyOutput, StudyError> {
    let f = &ctx.experiment.file;
    let spec = f
        .step_response
        .as_ref()
        .ok_or_else(|| ctx.analysis_error("missing [step_response] table"))?;
    let base = ctx.device()?;
    let f_plate = modes(ctx, &base, &f.grid, 1)?.fundamental().frequency_hz;
    let air = base.air;
    let (l, volume) = (base.orifice.length, base.cavity_volume());
    let amplitude = drive_amplitude(&f.drive, &base);
    let drive = waveform(&f.drive, amplitude, 0.0);
    let me = |e| ctx.model_error(e);

    let radii: Vec<f64> = spec.orifice_radii_um.iter().map(|r| r * 1e-6).collect();
    let helmholtz_period = |r: f64| -> Result<f64, StudyError> {
        Ok(1.0 / theory::helmholtz_frequency_hz(&air, r, l, volume).map_err(me)?)
    };
    let mut shortest = 1.0 / f_plate;
    let mut longest: f64 = 0.0;
    for &r in &radii {
        let t_h = helmholtz_period(r)?;
        shortest = shortest.min(t_h);
        longest = longest.max(spec.helmholtz_periods * t_h);
        if let Some(tau) = theory::puff_time_constant(&air, r, l, volume).map_err(me)? {
            longest = longest.max(spec.puff_time_constants * tau);
        }
    }
    let duration = spec.duration_us.map_or(longest, |us| us * 1e-6);
    let cfg = config(
        &f.grid,
        shortest / f.grid.steps_per_period as f64,
        Environment::Coupled,
    );
    let steps = (duration / cfg.dt).round().max(1.0) as usize;
    let stride = (steps + 1).div_ceil(spec.max_points).max(1);

    ctx.progress.set_total(radii.len() as u64);
    let results = par_map(ctx, &radii, |&radius| {
        let mut device = base.clone();
        device.orifice.radius = radius;
        let mut actuator = Actuator::new(device, cfg).map_err(me)?;
        let mut history = Vec::with_capacity(steps + 1);
        history.push((0.0, actuator.sample().jet_velocity));
        actuator
            .run(&drive, duration, &mut |s: &Sample, _: &Actuator| {
                history.push((s.time, s.jet_velocity))
            })
            .map_err(me)?;
        let mut puff = PuffTracker::new();
        for &(t, u) in &history {
            puff.push(t, u);
        }
        let i_peak = history
            .iter()
            .position(|&(t, _)| t == puff.peak_time)
            .unwrap_or(0);
        let level = spec.puff_level * puff.peak;
        let rise = history[..=i_peak]
            .windows(2)
            .rev()
            .find(|w| w[0].1 < level && w[1].1 >= level)
            .map(|w| crossing(w[0].0, w[0].1, w[1].0, w[1].1, level));
        let fall = history[i_peak..]
            .windows(2)
            .find(|w| w[0].1 >= level && w[1].1 < level)
            .map(|w| crossing(w[0].0, w[0].1, w[1].0, w[1].1, level));
        let area = PI * radius * radius;
        let (mut outflow, mut inflow) = (0.0, 0.0);
        for (i, w) in history.windows(2).enumerate() {
            let flux = 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0) * area;
            if flux >= 0.0 {
                outflow += flux;
            } else if i >= i_peak {
                inflow -= flux;
            }
        }
        let points = history
            .iter()
            .step_by(stride)
            .map(|&(t, u)| [t * 1e6, u])
            .collect();
        Ok(RadiusResult {
            radius,
            points,
            puff,
            puff_duration: rise.zip(fall).map(|(a, b)| b - a),
            outflow_volume: outflow,
            inflow_volume: inflow,
            oscillation: measure_oscillation(&history, i_peak, puff.peak, LOBE_FLOOR),
            evaluations_per_step: actuator.evaluations_per_step(),
        })
    })?;

    let r20 = theory::helmholtz_threshold_radius(&air, l, volume).map_err(me)?;
    let r_exact = threshold_radius(&air, l, volume).map_err(me)?;
    let id = &f.id;
    let mut quantities = vec![
        Quantity::new(format!("{id}.eq20_threshold_radius_um"), r20 * 1e6, "µm"),
        Quantity::new(
            format!("{id}.exact_linear_threshold_radius_um"),
            r_exact * 1e6,
            "µm",
        ),
    ];
    let mut warnings = vec![];
    let mut report = String::new();
    let _ = writeln!(
        report,
        "Coupled runs from rest, drive {} V ({} V/µm across t_p = {} µm) stepped at t = 0 and held; \
         plate damping {} N·s/m³ ({}× the critical damping of mode 1, f₁ = {} kHz). \
         Δt = {} ns = min(plate period {} µs, Helmholtz period of Eq. 13 at R_o = {} µm: {} µs) / {}; \
         duration {} µs ({} steps), the longest of {} puff time constants (slow root of Eq. 17) and {} Helmholtz periods over the radii. \
         Each series keeps every {}-th step ({} points), evenly spaced, so the CSV is a usable u(t) boundary condition.\n",
        sig(amplitude, 3),
        sig(amplitude / (base.piezo.thickness * 1e6), 3),
        sig(base.piezo.thickness * 1e6, 3),
        sig(base.diaphragm.damping, 4),
        sig(f.device.damping_factor.unwrap_or(1.0), 3),
        sig(f_plate * 1e-3, 4),
        sig(cfg.dt * 1e9, 3),
        sig(1e6 / f_plate, 3),
        sig(radii.iter().cloned().fold(0.0, f64::max) * 1e6, 3),
        sig(
            helmholtz_period(radii.iter().cloned().fold(0.0, f64::max))? * 1e6,
            3
        ),
        f.grid.steps_per_period,
        sig(duration * 1e6, 3),
        steps,
        sig(spec.puff_time_constants, 3),
        sig(spec.helmholtz_periods, 3),
        stride,
        results.first().map_or(0, |r| r.points.len()),
    );
    let _ = writeln!(
        report,
        "Eq. 20 puts the Helmholtz threshold at R_o = {} µm for g = {} µm (the exact linear resonator, with the \
         Womersley profile instead of Eq. 14's parabola: {} µm). \"Oscillates\" means min Ū after the peak < −{:e}·Ū_max.\n",
        sig(r20 * 1e6, 4),
        sig(base.diaphragm.thickness * 1e6, 3),
        sig(r_exact * 1e6, 4),
        spec.criterion
    );
    let _ = writeln!(
        report,
        "| R_o (µm) | ζ (Eq. 17) | Eq. 20 | Ū_max (m/s) | t_peak (µs) | puff ≥ {}·Ū_max (µs) | step dip (m/s) | min Ū after peak (m/s) | inflow / outflow volume | oscillates |\n|---|---|---|---|---|---|---|---|---|---|",
        spec.puff_level
    );
    let mut osc_rows = String::new();
    let mut osc_notes = String::new();
    let mut oscillating = vec![];
    for r in &results {
        let r_um = r.radius * 1e6;
        let tag = id_number(spec_radius(spec, r.radius));
        let zeta = theory::damping_ratio(&air, r.radius, l, volume).map_err(me)?;
        let regime = if zeta < 1.0 {
            "oscillating"
        } else {
            "overdamped"
        };
        let osc = r.puff.oscillates(spec.criterion);
        if osc {
            oscillating.push(r_um);
        }
        let inflow_fraction = r.inflow_volume / r.outflow_volume;
        let duration_us = r.puff_duration.map_or(f64::NAN, |d| d * 1e6);
        if r.puff_duration.is_none() {
            warnings.push(format!(
                "R_o = {} µm: the puff does not fall below {}·Ū_max within {} µs; its duration is not measured",
                sig(r_um, 3),
                spec.puff_level,
                sig(duration * 1e6, 3)
            ));
        }
        let _ = writeln!(
            report,
            "| {} | {} | {regime} | {} | {} | {} | {} | {} | {} | {} |",
            sig(r_um, 3),
            sig(zeta, 3),
            sig(r.puff.peak, 4),
            sig(r.puff.peak_time * 1e6, 3),
            sig(duration_us, 3),
            num(r.puff.min_before),
            num(r.puff.min_after),
            sig(inflow_fraction, 3),
            if osc { "yes" } else { "no" }
        );
        quantities.extend([
            Quantity::new(format!("{id}.peak_velocity_ro_{tag}um"), r.puff.peak, "m/s"),
            Quantity::new(
                format!("{id}.peak_time_us_ro_{tag}um"),
                r.puff.peak_time * 1e6,
                "µs",
            ),
            Quantity::new(
                format!("{id}.puff_duration_us_ro_{tag}um"),
                duration_us,
                "µs",
            ),
            Quantity::new(
                format!("{id}.min_velocity_ro_{tag}um"),
                r.puff.min_after,
                "m/s",
            ),
            Quantity::new(
                format!("{id}.inflow_fraction_ro_{tag}um"),
                inflow_fraction,
                "-",
            ),
            Quantity::new(
                format!("{id}.oscillates_ro_{tag}um"),
                if osc { 1.0 } else { 0.0 },
                "-",
            ),
        ]);
        if let Some((alpha, lambda, lobes)) = r.oscillation.filter(|_| osc) {
            let eq21 =
                theory::damped_helmholtz_oscillation(&air, r.radius, l, volume).map_err(me)?;
            let exact = eq21.and_then(|o| {
                oscillating_root(
                    &air,
                    r.radius,
                    l,
                    volume,
                    Complex::new(-o.decay_rate, o.angular_frequency),
                )
            });
            let khz = |w: f64| w / (2.0 * PI) * 1e-3;
            let fmt_pair = |a: Option<(f64, f64)>| {
                a.map_or("–".to_string(), |(w, d)| {
                    format!("{} kHz, {} /ms", sig(khz(w), 4), sig(d * 1e-3, 4))
                })
            };
            if let (Some(e), Some(o)) = (exact, eq21) {
                let womersley = r.radius * (e.im / air.kinematic_viscosity).sqrt();
                let _ = write!(
                    osc_notes,
                    " At R_o = {} µm (Womersley number R_o√(α/ν) = {}) the simulation is {:+.2} % / {:+.2} % \
                     (frequency / decay) from the exact resonator and Eq. 21 is {:+.1} % / {:+.1} % from it: Eq. 14's \
                     parabolic profile holds only at small Womersley numbers.",
                    sig(r_um, 3),
                    sig(womersley, 2),
                    100.0 * (alpha - e.im) / e.im,
                    100.0 * (lambda + e.re) / -e.re,
                    100.0 * (o.angular_frequency - e.im) / e.im,
                    100.0 * (o.decay_rate + e.re) / -e.re,
                );
            }
            let _ = writeln!(
                osc_rows,
                "| {} | {} kHz, {} /ms ({lobes} lobes) | {} | {} |",
                sig(r_um, 3),
                sig(khz(alpha), 4),
                sig(lambda * 1e-3, 4),
                fmt_pair(exact.map(|s| (s.im, -s.re))),
                fmt_pair(eq21.map(|o| (o.angular_frequency, o.decay_rate))),
            );
            quantities.extend([
                Quantity::new(
                    format!("{id}.oscillation_frequency_khz_ro_{tag}um"),
                    khz(alpha),
                    "kHz",
                ),
                Quantity::new(
                    format!("{id}.oscillation_decay_per_ms_ro_{tag}um"),
                    lambda * 1e-3,
                    "1/ms",
                ),
            ]);
        }
        let mut device = base.clone();
        device.orifice.radius = r.radius;
        for w in device.warnings() {
            warnings.push(format!("R_o = {} µm: {}", sig(r_um, 3), w.message));
        }
        if r.evaluations_per_step > 10.0 {
            warnings.push(format!(
                "R_o = {} µm: {} pressure evaluations per step (the coupling converges slowly)",
                sig(r_um, 3),
                sig(r.evaluations_per_step, 3)
            ));
        }
    }
    quantities.push(Quantity::new(
        format!("{id}.oscillating_radii_count"),
        oscillating.len() as f64,
        "-",
    ));
    quantities.push(Quantity::new(
        format!("{id}.smallest_oscillating_radius_um"),
        oscillating.first().copied().unwrap_or(f64::NAN),
        "µm",
    ));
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
    let r_opt = theory::optimal_orifice_radius_with_factor(
        &air,
        l,
        volume,
        theory::PAPER_CORRECTION_FACTOR,
    )
    .map_err(me)?;
    report.push_str(&claims(&results, &oscillating, r20, r_opt, spec.criterion));

    let figure = figure(ctx, &results, r20, duration, spec.criterion);
    Ok(StudyOutput {
        figures: vec![figure],
        quantities,
        report,
        warnings,
    })
}

/// The radius as the file wrote it (µm), for ids: avoids 3.8000000000000003.
fn spec_radius(spec: &crate::experiment::spec::StepResponseSpec, radius: f64) -> f64 {
    spec.orifice_radii_um
        .iter()
        .copied()
        .min_by(|a, b| {
            (a * 1e-6 - radius)
                .abs()
                .total_cmp(&(b * 1e-6 - radius).abs())
        })
        .unwrap_or(radius * 1e6)
}

/// The paper's two claims about Fig. 5, checked against the runs.
fn claims(
    results: &[RadiusResult],
    oscillating: &[f64],
    r20: f64,
    r_opt: f64,
    criterion: f64,
) -> String {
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
    let list = |rs: &[f64]| {
        if rs.is_empty() {
            "none".to_string()
        } else {
            rs.iter().map(|r| sig(*r, 3)).collect::<Vec<_>>().join(", ")
        }
    };
    let predicted: Vec<f64> = results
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
        list(oscillating),
        sig(r20 * 1e6, 3),
        list(&predicted),
    );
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

/// The 2×2 figure of Fig. 5 (a–d), one panel per radius on common axes.
fn figure(
    ctx: &Context<'_>,
    results: &[RadiusResult],
    r20: f64,
    duration: f64,
    criterion: f64,
) -> Figure {
    let f = &ctx.experiment.file;
    let (mut lo, mut hi) = (0.0f64, 0.0f64);
    for r in results {
        for p in &r.points {
            lo = lo.min(p[1]);
            hi = hi.max(p[1]);
        }
    }
    let pad = 0.05 * (hi - lo).max(f64::MIN_POSITIVE);
    let panels = results
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let letter = (b'a' + (i % 26) as u8) as char;
            let osc = r.puff.oscillates(criterion);
            let mut panel = Panel::new(
                format!(
                    "{letter}) R_o = {} µm ({} Eq. 20's {} µm)",
                    sig(r.radius * 1e6, 3),
                    if r.radius > r20 { "above" } else { "below" },
                    sig(r20 * 1e6, 3)
                ),
                Axis::linear("time t (µs)").with_range(0.0, duration * 1e6),
                Axis::linear("jet velocity Ū (m/s)").with_range(lo - pad, hi + pad),
            )
            .with_series(
                Series::line(
                    format!("R_o = {} µm", sig(r.radius * 1e6, 3)),
                    r.points.clone(),
                )
                .with_color(0),
            )
            .with_marker(Marker::hline(0.0, "Ū = 0"))
            .with_marker(
                Marker::point(
                    r.puff.peak_time * 1e6,
                    r.puff.peak,
                    format!(
                        "peak {} m/s at {} µs",
                        sig(r.puff.peak, 3),
                        sig(r.puff.peak_time * 1e6, 3)
                    ),
                )
                .with_color(1),
            );
            if osc {
                panel = panel.with_marker(
                    Marker::point(
                        r.puff.min_after_time * 1e6,
                        r.puff.min_after,
                        format!("inflow {} m/s (Helmholtz)", sig(r.puff.min_after, 3)),
                    )
                    .with_color(3),
                );
            }
            panel
        })
        .collect();
    let cols = if results.len() > 1 { 2 } else { 1 };
    Figure::grid(
        f.id.clone(),
        f.title.clone(),
        (results.len().div_ceil(cols), cols),
        panels,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_dip_before_the_peak_is_not_an_oscillation() {
        let mut p = PuffTracker::new();
        // Step dip, a tiny early maximum, more dip, then the puff and its decay.
        for (i, u) in [0.0, -1e-3, 1e-4, -5e-4, 0.5, 1.0, 0.6, 0.1, 1e-6]
            .iter()
            .enumerate()
        {
            p.push(i as f64, *u);
        }
        assert_eq!((p.peak, p.peak_time), (1.0, 5.0));
        assert_eq!(p.min_before, -1e-3);
        assert_eq!(p.min_after, 1e-6);
        assert!(!p.oscillates(1e-9));
        p.push(9.0, -2e-3);
        assert!(p.oscillates(1e-3) && !p.oscillates(3e-3));
        assert_eq!(p.min_after_time, 9.0);
    }

    #[test]
    fn oscillation_is_measured_from_the_lobes() {
        let (alpha, lambda) = (2.0, 0.3);
        let h: Vec<(f64, f64)> = (0..20_000)
            .map(|i| {
                let t = i as f64 * 1e-3;
                (t, (-lambda * t).exp() * (alpha * t).cos())
            })
            .collect();
        let (a, l, lobes) = measure_oscillation(&h, 0, 1.0, 1e-6).unwrap();
        assert!(lobes > 5);
        assert!((a / alpha - 1.0).abs() < 1e-3, "{a}");
        assert!((l / lambda - 1.0).abs() < 1e-2, "{l}");
        assert_eq!(id_number(3.8), "3_8");
    }
}
