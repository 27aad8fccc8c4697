//! Study kind `frequency_response` ("beyond the paper"): the steady-state jet velocity of
//! the coupled actuator (plate + cavity + orifice) under a sine drive, over a range of
//! drive frequencies, and how its peaks relate to the two oscillators it is made of —
//! the diaphragm (plate mode 1) and the cavity–orifice Helmholtz resonator.
//!
//! Each frequency is a time-domain run of the full model from rest
//! ([`steady_response`]): the start-up transient must die out before the response is
//! measured, so the settling time is a number of e-folding times of the *slowest* free
//! decay of the two oscillators — plate mode 1 decays at ζω_n, the Helmholtz mode at the
//! decay rate of the exact linear resonator (Womersley profile; Eq. 21's λ = 3ν/R_o² when
//! that root does not exist). Both are computed and reported, and the settling is
//! checked by re-running the peaks with a longer settling time.
//!
//! To explain the peaks, the same discretised plate is also solved in the frequency
//! domain, linearised, with the cavity and an exact (Womersley) orifice, in three ways:
//! coupled (the small-amplitude limit the time-domain runs must approach), one-way (the
//! plate in vacuum driving the resonator, no back-reaction of the cavity pressure on the
//! plate), and the two oscillators alone. A lumped two-oscillator estimate (plate mode 1
//! as a piston on the cavity's air spring, the orifice slug on the same spring) gives the
//! coupled frequencies in closed form.

use super::common::{config, modes, par_map, sig};
use crate::analysis::frequency_response::{ResponsePoint, ResponseSettings, steady_response};
use crate::analysis::linear_response::{Coupling, LinearResponse, linear_response, resonator_gain};
use crate::analysis::search::golden_max;
use crate::closed_form::helmholtz::oscillating_root;
use crate::complex::Complex as C;
use crate::error::ModelError;
use crate::experiment::load::drive_amplitude;
use crate::experiment::spec::FrequencyResponseSpec;
use crate::experiment::{Context, StudyError, StudyOutput};
use crate::figure::{Axis, Figure, Marker, Panel, Series};
use crate::model::actuator::Environment;
use crate::model::device::Device;
use crate::model::plate::Plate;
use crate::output::results::Quantity;
use crate::theory;
use std::f64::consts::PI;
use std::fmt::Write;

/// The Helmholtz resonator's own numbers at the device's orifice.
#[derive(Debug, Clone, Copy)]
struct Resonator {
    /// Eq. 13 (plug flow, inviscid), Hz.
    eq13_hz: f64,
    /// Eq. 21 damped frequency and decay rate (parabolic profile), if oscillating.
    eq21: Option<(f64, f64)>,
    /// Exact linear resonator (Womersley) damped frequency and decay rate, if found.
    exact: Option<(f64, f64)>,
    /// Womersley number R_o√(ω/ν) at Eq. 13.
    womersley: f64,
    /// Decay rate used for settling, 1/s.
    decay: f64,
}

fn resonator(device: &Device) -> Result<Resonator, ModelError> {
    let (air, r, l, v) = (
        &device.air,
        device.orifice.radius,
        device.orifice.length,
        device.cavity_volume(),
    );
    let eq13_hz = theory::helmholtz_frequency_hz(air, r, l, v)?;
    let eq21 = theory::damped_helmholtz_oscillation(air, r, l, v)?
        .map(|o| (o.angular_frequency / (2.0 * PI), o.decay_rate));
    let omega13 = 2.0 * PI * eq13_hz;
    // Newton from Eq. 21's root, or from the inviscid one when Eq. 21 has none.
    let guess = match eq21 {
        Some((f, lambda)) => C::new(-lambda, 2.0 * PI * f),
        None => C::new(-theory::viscous_decay_rate(air, r)?, omega13),
    };
    let exact = oscillating_root(air, r, l, v, guess).map(|s| (s.im / (2.0 * PI), -s.re));
    let decay = match (exact, eq21) {
        (Some((_, lambda)), _) | (None, Some((_, lambda))) => lambda,
        // Overdamped: the slow root of Eq. 19 sets how long the cavity takes to settle.
        (None, None) => theory::puff_time_constant(air, r, l, v)?
            .map_or(theory::viscous_decay_rate(air, r)?, |tau| 1.0 / tau),
    };
    Ok(Resonator {
        eq13_hz,
        eq21,
        exact,
        womersley: r * (omega13 / air.kinematic_viscosity).sqrt(),
        decay,
    })
}

/// Local maxima of a sampled curve (interior points only), as bracket index triples.
fn local_maxima(ys: &[f64]) -> Vec<usize> {
    (1..ys.len().saturating_sub(1))
        .filter(|&i| ys[i] > ys[i - 1] && ys[i] >= ys[i + 1])
        .collect()
}

/// A refined peak.
#[derive(Debug, Clone, Copy)]
struct Peak {
    frequency: f64,
    value: f64,
}

/// Runs the study.
pub fn run(ctx: &Context<'_>) -> Result<StudyOutput, StudyError> {
    let f = &ctx.experiment.file;
    let spec = f
        .frequency_response
        .as_ref()
        .ok_or_else(|| ctx.analysis_error("missing [frequency_response] table"))?;
    let device = ctx.device()?;
    let grid = f.grid;
    let amplitude = drive_amplitude(&f.drive, &device);
    let modal = modes(ctx, &device, &grid, 2.min(grid.diaphragm_nodes - 1))?;
    let mode1 = modal.fundamental().clone();
    let f_n = mode1.frequency_hz;
    let plate_decay = mode1.damping_ratio * 2.0 * PI * f_n;
    let mode2_hz = modal.modes.get(1).map(|m| m.frequency_hz);
    let res = resonator(&device).map_err(|e| ctx.model_error(e))?;
    let slowest = plate_decay.min(res.decay);
    if !(slowest.is_finite() && slowest > 0.0) {
        return Err(ctx.analysis_error(format!(
            "no positive decay rate to settle on (plate {plate_decay:e} 1/s, Helmholtz {:e} 1/s)",
            res.decay
        )));
    }
    let settle = spec.settle_e_folds / slowest;
    let settings = ResponseSettings {
        settle_time: settle,
        periods: spec.periods,
    };
    // Time step: the drive period and both oscillators' periods resolved.
    let f_fast = f_n.max(res.eq13_hz);
    let cfg_at = |hz: f64| {
        config(
            &grid,
            1.0 / (grid.steps_per_period as f64 * hz.max(f_fast)),
            Environment::Coupled,
        )
    };
    let run_at = |hz: f64, s: ResponseSettings| -> Result<ResponsePoint, StudyError> {
        steady_response(&device, cfg_at(hz), amplitude, hz, s).map_err(|e| ctx.model_error(e))
    };
    let freqs = spec.frequency_hz.values();
    let (f_lo, f_hi) = (spec.frequency_hz.from, spec.frequency_hz.to);
    let golden_evals =
        |width: f64| ((width / spec.peak_tolerance_hz).ln() / 0.48).ceil() as u64 + 2;
    ctx.progress
        .set_total(9 * freqs.len() as u64 + 2 * golden_evals(0.3 * f_n) + 6);

    // Lumped two-oscillator estimate: plate mode 1 as a piston of volume compliance
    // C_p = (aᵀφ)²/(m₁ω₁²) on the cavity's isothermal air spring C_c = V₀/P_a, the
    // orifice slug (inviscid, Eq. 13) on the same spring.
    let plate =
        Plate::new(device.plate_spec(grid.diaphragm_nodes)).map_err(|e| ctx.model_error(e))?;
    let a_phi: f64 = plate
        .area()
        .iter()
        .zip(&mode1.shape)
        .map(|(a, p)| a * p)
        .sum();
    let w_p = 2.0 * PI * f_n;
    let c_plate = a_phi * a_phi / (mode1.modal_mass * w_p * w_p);
    let c_cavity = device.cavity_volume() / device.air.ambient_pressure;
    let gamma = c_plate / c_cavity;
    let w_h = 2.0 * PI * res.eq13_hz;
    let sum = w_p * w_p * (1.0 + gamma) + w_h * w_h;
    let disc = (sum * sum - 4.0 * w_p * w_p * w_h * w_h).max(0.0).sqrt();
    let lumped_lower = ((sum - disc) / 2.0).sqrt() / (2.0 * PI);
    let lumped_upper = ((sum + disc) / 2.0).sqrt() / (2.0 * PI);
    let closed_cavity_hz = f_n * (1.0 + gamma).sqrt();
    // The orifice radius at which Eq. 13 equals the plate's eigenfrequency (the paper's
    // "diaphragm frequency equal to the Helmholtz frequency").
    let matching_radius = device.orifice.radius * f_n / res.eq13_hz;

    // Time-domain sweep.
    let sweep = par_map(ctx, &freqs, |&hz| run_at(hz, settings))?;
    let jet: Vec<f64> = sweep.iter().map(|p| p.jet_velocity).collect();
    let area_o = PI * device.orifice.radius.powi(2);
    let diaphragm: Vec<f64> = sweep.iter().map(|p| p.volume_rate / area_o).collect();

    // Refined peaks: every interior local maximum of the jet, and the diaphragm's.
    let refine = |i: usize, pick: fn(&ResponsePoint) -> f64| -> Result<Peak, StudyError> {
        let (frequency, value) = golden_max(
            |hz| {
                ctx.check_cancelled()?;
                ctx.progress.advance(1);
                run_at(hz, settings).map(|p| pick(&p))
            },
            freqs[i - 1],
            freqs[i + 1],
            spec.peak_tolerance_hz,
        )?;
        Ok(Peak { frequency, value })
    };
    ctx.check_cancelled()?;
    let jet_maxima = local_maxima(&jet);
    // The plate-like coupled mode: the diaphragm's local maximum nearest (in log f) to
    // the lumped estimate of the upper mode (plate mode 2 can be taller but is another mode).
    let nearest_plate_like = |xs: &[f64], ys: &[f64]| {
        local_maxima(ys).into_iter().min_by(|&a, &b| {
            let da = (xs[a] / lumped_upper).ln().abs();
            let db = (xs[b] / lumped_upper).ln().abs();
            da.total_cmp(&db)
        })
    };
    let diaphragm_max = nearest_plate_like(&freqs, &diaphragm);
    // The two coupled modes' peaks are refined; further jet maxima (higher plate modes)
    // are reported at their sweep point.
    let main_index = jet_maxima
        .iter()
        .copied()
        .max_by(|&a, &b| jet[a].total_cmp(&jet[b]))
        .ok_or_else(|| {
            ctx.analysis_error("the jet velocity has no interior peak in the swept range")
        })?;
    let mut jobs: Vec<(usize, bool)> = vec![(main_index, true)];
    if let Some(i) = diaphragm_max {
        jobs.push((i, false));
    }
    let refined = par_map(ctx, &jobs, |&(i, is_jet)| {
        if is_jet {
            refine(i, |p| p.jet_velocity)
        } else {
            refine(i, |p| p.volume_rate)
        }
    })?;
    let main_peak = refined[0];
    let mut further_jet_peaks: Vec<Peak> = jet_maxima
        .iter()
        .filter(|&&i| i != main_index)
        .map(|&i| Peak {
            frequency: freqs[i],
            value: jet[i],
        })
        .collect();
    further_jet_peaks.sort_by(|a, b| b.value.total_cmp(&a.value));
    let diaphragm_peak = refined.get(1).map(|p| Peak {
        frequency: p.frequency,
        value: p.value / area_o,
    });

    // Linearity at the jet peak: time domain over the linearised model at the file's
    // drive and at a tenth of it (what is left at small amplitude is discretisation).
    let linearity = par_map(ctx, &[1.0, 0.1], |&scale| {
        let hz = main_peak.frequency;
        let td = steady_response(&device, cfg_at(hz), scale * amplitude, hz, settings)
            .map_err(|e| ctx.model_error(e))?;
        let fd = linear_response(
            &device,
            grid.diaphragm_nodes,
            scale * amplitude,
            hz,
            Coupling::Coupled,
        )
        .map_err(|e| ctx.model_error(e))?;
        Ok(td.jet_velocity / fd.jet_velocity)
    })?;

    // Settling check at the peaks.
    let mut settle_changes = vec![];
    if spec.settle_check_factor > 1.0 {
        let longer = ResponseSettings {
            settle_time: settle * spec.settle_check_factor,
            periods: spec.periods,
        };
        let mut checks = vec![(main_peak.frequency, true)];
        if let Some(p) = diaphragm_peak {
            checks.push((p.frequency, false));
        }
        let results = par_map(ctx, &checks, |&(hz, is_jet)| {
            let (a, b) = (run_at(hz, settings)?, run_at(hz, longer)?);
            let pick = |p: &ResponsePoint| {
                if is_jet {
                    p.jet_velocity
                } else {
                    p.volume_rate
                }
            };
            Ok((hz, is_jet, (pick(&b) - pick(&a)).abs() / pick(&b)))
        })?;
        settle_changes = results;
    }

    // Frequency-domain models on a fine grid, and their peaks.
    let nodes = grid.diaphragm_nodes;
    let fine: Vec<f64> = crate::experiment::spec::RangeSpec {
        from: f_lo,
        to: f_hi,
        // Eight times the sweep's density (the progress total counts on it).
        points: 8 * freqs.len(),
        log: spec.frequency_hz.log,
    }
    .values();
    let lin = |hz: f64, c: Coupling| linear_response(&device, nodes, amplitude, hz, c);
    let at = |hz: f64| -> Result<(LinearResponse, LinearResponse, f64), ModelError> {
        Ok((
            lin(hz, Coupling::Coupled)?,
            lin(hz, Coupling::OneWay)?,
            resonator_gain(&device, hz)?,
        ))
    };
    let linear = par_map(ctx, &fine, |&hz| at(hz).map_err(|e| ctx.model_error(e)))?;
    // Largest local maximum, or with `near_plate_like` the one nearest the plate-like mode.
    let fine_peak = |ys: &[f64],
                     near_plate_like: bool,
                     g: &dyn Fn(f64) -> Result<f64, ModelError>|
     -> Result<Option<Peak>, StudyError> {
        let pick = if near_plate_like {
            nearest_plate_like(&fine, ys)
        } else {
            local_maxima(ys)
                .into_iter()
                .max_by(|&a, &b| ys[a].total_cmp(&ys[b]))
        };
        let Some(i) = pick else {
            return Ok(None);
        };
        let (frequency, value) =
            golden_max(g, fine[i - 1], fine[i + 1], 1e-3 * spec.peak_tolerance_hz)
                .map_err(|e| ctx.model_error(e))?;
        Ok(Some(Peak { frequency, value }))
    };
    let col = |k: usize| -> Vec<f64> {
        linear
            .iter()
            .map(|(c, o, g)| match k {
                0 => c.jet_velocity,
                1 => c.diaphragm_velocity,
                2 => o.jet_velocity,
                3 => o.diaphragm_velocity,
                _ => *g,
            })
            .collect()
    };
    let lin_jet = fine_peak(&col(0), false, &|hz| {
        Ok(lin(hz, Coupling::Coupled)?.jet_velocity)
    })?;
    let lin_dia = fine_peak(&col(1), true, &|hz| {
        Ok(lin(hz, Coupling::Coupled)?.diaphragm_velocity)
    })?;
    let oneway_jet = fine_peak(&col(2), false, &|hz| {
        Ok(lin(hz, Coupling::OneWay)?.jet_velocity)
    })?;
    let vacuum_dia = fine_peak(&col(3), true, &|hz| {
        Ok(lin(hz, Coupling::OneWay)?.diaphragm_velocity)
    })?;
    let gain_peak = fine_peak(&col(4), false, &|hz| resonator_gain(&device, hz))?;

    let id = &f.id;
    let q = |name: &str, v: f64, unit: &str| Quantity::new(format!("{id}.{name}"), v, unit);
    let mut quantities = vec![
        q("jet_peak_hz", main_peak.frequency, "Hz"),
        q("jet_peak_velocity_m_per_s", main_peak.value, "m/s"),
        q(
            "jet_peak_max_velocity_m_per_s",
            sweep
                .iter()
                .map(|p| p.jet_velocity_max)
                .fold(f64::MIN, f64::max),
            "m/s",
        ),
    ];
    if let Some(p) = diaphragm_peak {
        quantities.push(q("diaphragm_peak_hz", p.frequency, "Hz"));
    }
    quantities.extend([
        q("plate_eigenfrequency_hz", f_n, "Hz"),
        q("plate_decay_rate_per_s", plate_decay, "1/s"),
        q("helmholtz_eq13_hz", res.eq13_hz, "Hz"),
    ]);
    if let Some((hz, lambda)) = res.eq21 {
        quantities.push(q("helmholtz_eq21_hz", hz, "Hz"));
        quantities.push(q("helmholtz_eq21_decay_rate_per_s", lambda, "1/s"));
    }
    if let Some((hz, lambda)) = res.exact {
        quantities.push(q("helmholtz_exact_hz", hz, "Hz"));
        quantities.push(q("helmholtz_exact_decay_rate_per_s", lambda, "1/s"));
    }
    quantities.extend([
        q("settle_time_ms", settle * 1e3, "ms"),
        q("coupling_ratio", gamma, "-"),
        q("lumped_lower_hz", lumped_lower, "Hz"),
        q("lumped_upper_hz", lumped_upper, "Hz"),
        q("matching_orifice_radius_mm", matching_radius * 1e3, "mm"),
        q("linearity_ratio", linearity[0], "-"),
        q("linearity_ratio_tenth_drive", linearity[1], "-"),
    ]);
    if let Some(p) = lin_jet {
        quantities.push(q("linear_jet_peak_hz", p.frequency, "Hz"));
    }
    if let Some(p) = lin_dia {
        quantities.push(q("linear_diaphragm_peak_hz", p.frequency, "Hz"));
    }

    let mut warnings: Vec<String> = device.warnings().into_iter().map(|w| w.message).collect();
    for (hz, is_jet, change) in &settle_changes {
        if *change > 1e-3 {
            warnings.push(format!(
                "the {} amplitude at {} Hz changed by {:.2e} when the settling time was multiplied by {}: raise settle_e_folds",
                if *is_jet { "jet" } else { "diaphragm" },
                sig(*hz, 5),
                change,
                spec.settle_check_factor
            ));
        }
    }

    // Figures.
    let pts = |xs: &[f64], ys: &[f64]| -> Vec<[f64; 2]> {
        xs.iter().zip(ys).map(|(x, y)| [*x, *y]).collect()
    };
    let max_y = jet
        .iter()
        .chain(&diaphragm)
        .chain(sweep.iter().map(|p| &p.jet_velocity_max))
        .cloned()
        .fold(0.0, f64::max);
    let mut top = Panel::new(
        format!(
            "a) coupled actuator, time-domain runs ({} frequencies, each settled {} ms)",
            freqs.len(),
            sig(settle * 1e3, 3)
        ),
        Axis::log("drive frequency f (Hz)"),
        // Headroom above the curves keeps the legend off the data.
        Axis::linear("velocity amplitude (m/s)").with_range(0.0, 2.1 * max_y),
    )
    .with_series(
        Series::line_markers(
            "peak jet velocity max_t U (time domain)",
            pts(
                &freqs,
                &sweep.iter().map(|p| p.jet_velocity_max).collect::<Vec<_>>(),
            ),
        )
        .with_color(0),
    )
    .with_series(
        Series::line("jet fundamental |U_1| (time domain)", pts(&freqs, &jet)).with_color(1),
    )
    .with_series(
        Series::dashed(
            "jet fundamental, linearised coupled model",
            pts(&fine, &col(0)),
        )
        .with_color(6),
    )
    .with_series(
        Series::line(
            "diaphragm volume velocity / orifice area (time domain)",
            pts(&freqs, &diaphragm),
        )
        .with_color(2),
    )
    .with_marker(
        Marker::vline(f_n, format!("plate mode 1: f_n = {} Hz", sig(f_n, 4))).with_color(2),
    )
    .with_marker(
        Marker::vline(
            res.eq13_hz,
            format!("Helmholtz, Eq. 13: {} Hz", sig(res.eq13_hz, 4)),
        )
        .with_color(4),
    )
    .with_marker(
        Marker::point(
            main_peak.frequency,
            main_peak.value,
            format!("jet peak {} Hz", sig(main_peak.frequency, 4)),
        )
        .with_color(1),
    );
    if let Some(p) = diaphragm_peak {
        top = top.with_marker(
            Marker::point(
                p.frequency,
                p.value,
                format!("diaphragm peak {} Hz", sig(p.frequency, 4)),
            )
            .with_color(2),
        );
    }
    let positive = |ys: Vec<f64>| -> Vec<[f64; 2]> {
        fine.iter()
            .zip(ys)
            .filter(|(_, y)| *y > 0.0)
            .map(|(x, y)| [*x, y])
            .collect()
    };
    let min_y = col(0)
        .into_iter()
        .chain(col(2))
        .filter(|y| *y > 0.0)
        .fold(f64::MAX, f64::min);
    let max_lin = col(2).into_iter().chain(col(1)).fold(0.0, f64::max);
    let mut bottom = Panel::new(
        "b) linearised models: what the coupling does",
        Axis::log("drive frequency f (Hz)"),
        // Two decades below the data hold the legend.
        Axis::log("velocity amplitude (m/s)").with_range(min_y * 1e-3, 2.0 * max_lin),
    )
    .with_series(Series::line("jet, coupled", positive(col(0))).with_color(6))
    .with_series(
        Series::dashed(
            "jet, one-way: vacuum plate drives the resonator (no back-reaction)",
            positive(col(2)),
        )
        .with_color(1),
    )
    .with_series(
        Series::line(
            "diaphragm volume velocity / orifice area, coupled",
            positive(col(1)),
        )
        .with_color(2),
    )
    .with_series(
        Series::dashed(
            "diaphragm volume velocity / orifice area, plate in vacuum",
            positive(col(3)),
        )
        .with_color(0),
    );
    if let Some((hz, _)) = res.eq21 {
        bottom = bottom.with_marker(
            Marker::vline(hz, format!("Helmholtz, Eq. 21 (damped): {} Hz", sig(hz, 4)))
                .with_color(4),
        );
    }
    if let Some((hz, _)) = res.exact {
        bottom = bottom.with_marker(
            Marker::vline(hz, format!("exact linear resonator: {} Hz", sig(hz, 4))).with_color(5),
        );
    }
    bottom = bottom
        .with_marker(
            Marker::vline(
                lumped_lower,
                format!("lumped 2-oscillator modes: {} Hz", sig(lumped_lower, 4)),
            )
            .with_color(3),
        )
        .with_marker(
            Marker::vline(
                lumped_upper,
                format!("lumped 2-oscillator modes: {} Hz", sig(lumped_upper, 4)),
            )
            .with_color(3),
        );
    if let Some(hz) = mode2_hz.filter(|hz| *hz >= f_lo && *hz <= f_hi) {
        bottom = bottom.with_marker(Marker::vline(
            hz,
            format!("plate mode 2: {} Hz", sig(hz, 4)),
        ));
    }
    let figure = Figure::grid(
        f.id.clone(),
        format!(
            "{}: R_o = {} mm, {} V",
            f.title,
            sig(device.orifice.radius * 1e3, 3),
            sig(amplitude, 3)
        ),
        (2, 1),
        vec![top, bottom],
    );

    let report = report(
        ctx,
        spec,
        &device,
        amplitude,
        &ReportData {
            f_n,
            zeta: mode1.damping_ratio,
            plate_decay,
            mode2_hz,
            res,
            settle,
            dt_slow: cfg_at(f_lo).dt,
            dt_fast: cfg_at(f_hi).dt,
            main_peak,
            further_jet_peaks: &further_jet_peaks,
            linearity: [linearity[0], linearity[1]],
            diaphragm_peak,
            settle_changes: &settle_changes,
            lin_jet,
            lin_dia,
            oneway_jet,
            vacuum_dia,
            gain_peak,
            gamma,
            lumped_lower,
            lumped_upper,
            closed_cavity_hz,
            matching_radius,
        },
    );
    Ok(StudyOutput {
        figures: vec![figure],
        quantities,
        report,
        warnings,
    })
}

struct ReportData<'a> {
    f_n: f64,
    zeta: f64,
    plate_decay: f64,
    mode2_hz: Option<f64>,
    res: Resonator,
    settle: f64,
    dt_slow: f64,
    dt_fast: f64,
    main_peak: Peak,
    further_jet_peaks: &'a [Peak],
    /// Time-domain / linearised jet amplitude at the jet peak, full and 1/10 drive.
    linearity: [f64; 2],
    diaphragm_peak: Option<Peak>,
    settle_changes: &'a [(f64, bool, f64)],
    lin_jet: Option<Peak>,
    lin_dia: Option<Peak>,
    oneway_jet: Option<Peak>,
    vacuum_dia: Option<Peak>,
    gain_peak: Option<Peak>,
    gamma: f64,
    lumped_lower: f64,
    lumped_upper: f64,
    closed_cavity_hz: f64,
    matching_radius: f64,
}

fn pct(x: f64, reference: f64) -> String {
    let v = 100.0 * (x - reference) / reference;
    format!("{}{:.1} %", if v < 0.0 { "−" } else { "+" }, v.abs())
}

fn report(
    ctx: &Context<'_>,
    spec: &FrequencyResponseSpec,
    device: &Device,
    amplitude: f64,
    d: &ReportData<'_>,
) -> String {
    let f = &ctx.experiment.file;
    let res = &d.res;
    let mut r = String::new();
    let _ = writeln!(
        r,
        "The coupled {} (R_o = {} mm, l = {} mm, H = {} mm) driven by a {} V sine, N_d = {}, N_o = {}; each \
         frequency is a time-domain run from rest with Δt = 1/({}·max(f, {} Hz)) ({}–{} µs), measured over {} \
         drive periods by a least-squares fit of the fundamental.\n",
        device.name,
        sig(device.orifice.radius * 1e3, 3),
        sig(device.orifice.length * 1e3, 3),
        sig(device.cavity_height * 1e3, 3),
        sig(amplitude, 3),
        f.grid.diaphragm_nodes,
        f.grid.orifice_nodes,
        f.grid.steps_per_period,
        sig(d.f_n.max(res.eq13_hz), 4),
        sig(d.dt_fast * 1e6, 3),
        sig(d.dt_slow * 1e6, 3),
        spec.periods
    );
    let _ = write!(
        r,
        "**Settling time.** Plate mode 1 ({} Hz, ζ = {}) decays at ζω_n = {} 1/s. The Helmholtz mode: Eq. 21's \
         λ = 3ν/R_o² = {} 1/s assumes a parabolic orifice profile, valid at small Womersley number; here \
         Wo = R_o√(ω/ν) = {} at Eq. 13's frequency, the profile is plug-like with thin Stokes layers, and the \
         exact linear resonator (Womersley profile, which the orifice solver reproduces) decays at ",
        sig(d.f_n, 4),
        sig(d.zeta, 3),
        sig(d.plate_decay, 4),
        res.eq21
            .map_or("— (no oscillating root)".to_string(), |(_, l)| sig(l, 4)),
        sig(res.womersley, 3),
    );
    let _ = writeln!(
        r,
        "{} 1/s. The slowest of the two, {} 1/s, sets the settling: {} e-folds = {} ms (the transient falls by \
         e^-{}). Hybridised modes of coupled oscillators decay at rates between the uncoupled ones, so the slower \
         uncoupled rate should bound the settling from above.{}\n",
        res.exact.map_or(
            "— (root not found; Eq. 21's rate is used)".to_string(),
            |(_, l)| sig(l, 4)
        ),
        sig(d.plate_decay.min(res.decay), 4),
        sig(spec.settle_e_folds, 3),
        sig(d.settle * 1e3, 3),
        sig(spec.settle_e_folds, 3),
        if d.settle_changes.is_empty() {
            String::new()
        } else {
            format!(
                " Check: re-running the peaks with {}× the settling changes the amplitudes by {}.",
                sig(spec.settle_check_factor, 2),
                d.settle_changes
                    .iter()
                    .map(|(hz, jet, c)| format!(
                        "{:.1e} ({} at {} Hz)",
                        c,
                        if *jet { "jet" } else { "diaphragm" },
                        sig(*hz, 5)
                    ))
                    .collect::<Vec<_>>()
                    .join(" and ")
            )
        }
    );
    let _ = writeln!(r, "| frequency | Hz |\n|---|---|");
    let mut row = |name: &str, hz: Option<f64>| {
        if let Some(hz) = hz {
            let _ = writeln!(r, "| {name} | {} |", sig(hz, 5));
        }
    };
    row(
        "plate mode 1, undamped eigenfrequency (uncoupled)",
        Some(d.f_n),
    );
    row(
        "plate in vacuum: volume-velocity peak (uncoupled)",
        d.vacuum_dia.map(|p| p.frequency),
    );
    row(
        "plate with the orifice closed (cavity as a spring), f_n√(1+γ)",
        Some(d.closed_cavity_hz),
    );
    row("plate mode 2 (uncoupled)", d.mode2_hz);
    row("Helmholtz, Eq. 13 (inviscid plug flow)", Some(res.eq13_hz));
    row(
        "Helmholtz, Eq. 21 (parabolic profile, damped)",
        res.eq21.map(|(hz, _)| hz),
    );
    row(
        "exact linear resonator, damped frequency (uncoupled)",
        res.exact.map(|(hz, _)| hz),
    );
    row(
        "resonator alone: jet/volume-velocity gain peak (uncoupled)",
        d.gain_peak.map(|p| p.frequency),
    );
    row(
        "lumped two-oscillator estimate, lower mode",
        Some(d.lumped_lower),
    );
    row(
        "lumped two-oscillator estimate, upper mode",
        Some(d.lumped_upper),
    );
    row(
        "one-way (no back-reaction): jet peak",
        d.oneway_jet.map(|p| p.frequency),
    );
    row(
        "linearised coupled model: jet peak",
        d.lin_jet.map(|p| p.frequency),
    );
    row(
        "linearised coupled model: diaphragm volume-velocity peak",
        d.lin_dia.map(|p| p.frequency),
    );
    row(
        "**time domain: jet peak** (largest)",
        Some(d.main_peak.frequency),
    );
    for p in d.further_jet_peaks {
        let name = format!(
            "time domain: further jet maximum, sweep point ({} m/s)",
            sig(p.value, 3)
        );
        row(&name, Some(p.frequency));
    }
    row(
        "**time domain: diaphragm volume-velocity peak**",
        d.diaphragm_peak.map(|p| p.frequency),
    );

    let main = d.main_peak;
    // Which coupled mode the jet peak is, and which oscillator lies lower uncoupled.
    let log_distance = |a: f64, b: f64| (a / b).ln().abs();
    let jet_is_lower =
        log_distance(main.frequency, d.lumped_lower) < log_distance(main.frequency, d.lumped_upper);
    let resonator_below = res.eq13_hz < d.f_n;
    let lower_upper = |lower: bool| if lower { "lower" } else { "upper" };
    let res_hz = res.exact.map_or(res.eq13_hz, |(hz, _)| hz);
    let _ = writeln!(
        r,
        "\n**How the peaks relate to the two oscillators.** The diaphragm and the resonator share the cavity's \
         air spring. The plate's mode-1 volume compliance is γ = {} of the cavity's isothermal compliance V₀/P_a, \
         so the coupling is strong: two oscillators on a common spring repel, the lower coupled mode falling \
         below both uncoupled frequencies and the upper one rising above both (lumped estimate: {} and {} Hz \
         from {} and {} Hz). The jet peak at {} Hz is the {} mode: {} ({} Hz) from the exact \
         resonator, {} from Eq. 13 and {} from Eq. 21.",
        sig(d.gamma, 3),
        sig(d.lumped_lower, 4),
        sig(d.lumped_upper, 4),
        sig(res.eq13_hz.min(d.f_n), 4),
        sig(res.eq13_hz.max(d.f_n), 4),
        sig(main.frequency, 4),
        match (jet_is_lower, resonator_below) {
            (true, true) | (false, false) =>
                format!("{}, Helmholtz-like", lower_upper(jet_is_lower)),
            _ => format!("{}, plate-like", lower_upper(jet_is_lower)),
        },
        pct(main.frequency, res_hz),
        format_signed(main.frequency - res_hz),
        pct(main.frequency, res.eq13_hz),
        res.eq21
            .map_or("—".into(), |(hz, _)| pct(main.frequency, hz)),
    );
    if let Some(p) = d.diaphragm_peak {
        let _ = write!(
            r,
            " The {} mode shows as the peak of the diaphragm's volume velocity at {} Hz, {} ({} Hz) \
             from the plate's eigenfrequency",
            if resonator_below {
                "upper, plate-like"
            } else {
                "lower, plate-like"
            },
            sig(p.frequency, 4),
            pct(p.frequency, d.f_n),
            format_signed(p.frequency - d.f_n),
        );
        let upper_in_jet = d
            .further_jet_peaks
            .iter()
            .chain([&d.main_peak])
            .any(|j| (j.frequency - p.frequency).abs() < 0.1 * p.frequency);
        if upper_in_jet {
            let _ = write!(r, "; the jet has a peak there too.");
        } else if !resonator_below {
            let _ = write!(r, "; in the jet it is only a shoulder.");
        } else {
            let _ = write!(
                r,
                "; in the jet it is only a shoulder, because above the resonator's frequency the orifice slug can no \
                 longer follow (the resonator's gain falls roughly as (f_H/f)²) and the plate's damping (ζ = {}) \
                 broadens it.",
                sig(d.zeta, 3)
            );
        }
    }
    if let (Some(ow), Some(lj)) = (d.oneway_jet, d.lin_jet) {
        let _ = write!(
            r,
            " Without the back-reaction (the vacuum plate driving the resonator) the jet would peak at {} Hz with {} \
             m/s instead of {} Hz with {} m/s: the cavity pressure pushes the diaphragm back near the Helmholtz \
             frequency and is what shifts and flattens the peak.",
            sig(ow.frequency, 4),
            sig(ow.value, 3),
            sig(lj.frequency, 4),
            sig(lj.value, 3),
        );
    }
    if let Some(lj) = d.lin_jet {
        let _ = write!(
            r,
            " The time-domain jet peak sits {} in frequency from the linearised model's ({} vs {} m/s). At the \
             peak frequency the time-domain amplitude is {} of the linearised one at the file's drive and {} at a \
             tenth of it: the difference is mostly the orifice's nonlinear (compressibility) terms, and what \
             remains at small amplitude is the N_o = {} radial grid and the time step.",
            pct(main.frequency, lj.frequency),
            sig(main.value, 3),
            sig(lj.value, 3),
            sig(d.linearity[0], 4),
            sig(d.linearity[1], 4),
            f.grid.orifice_nodes,
        );
    }
    let further: Vec<String> = d
        .further_jet_peaks
        .iter()
        .map(|p| format!("{} Hz ({} m/s)", sig(p.frequency, 4), sig(p.value, 2)))
        .collect();
    if !further.is_empty() {
        let _ = write!(
            r,
            " Further jet maxima (at sweep points, not refined): {}{}.",
            further.join(", "),
            d.mode2_hz
                .map(|m| format!(" (plate mode 2 is at {} Hz)", sig(m, 4)))
                .unwrap_or_default()
        );
    }
    let _ = writeln!(
        r,
        "\n\n**Design remark.** The paper's precept — make the diaphragm's frequency equal to the Helmholtz \
         frequency — would, by Eq. 13, need R_o = {} mm for this cavity (Crook et al. measured the best orifice at \
         0.5 ± 0.05 mm). At this device's R_o = {} mm Eq. 13 puts the resonator {} % {} the plate, and the \
         coupling moves the jet peak to {} Hz.",
        sig(d.matching_radius * 1e3, 3),
        sig(device.orifice.radius * 1e3, 3),
        sig(100.0 * (d.f_n - res.eq13_hz).abs() / d.f_n, 3),
        if resonator_below { "below" } else { "above" },
        sig(main.frequency, 4),
    );
    r
}

fn format_signed(x: f64) -> String {
    let s = sig(x.abs(), 3);
    if x < 0.0 {
        format!("−{s}")
    } else {
        format!("+{s}")
    }
}
