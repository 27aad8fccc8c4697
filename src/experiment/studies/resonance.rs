//! Fig. 2: the fundamental resonance of the diaphragm + PZT in vacuum.
//!
//! The plate alone (cavity pressure held at ambient) is driven by a sine at each
//! frequency of the sweep; the steady-state amplitudes of the centre deflection and of
//! the volume velocity give the frequency response. Four "resonances" are reported
//! (DESIGN.md §3): the undamped eigenfrequency, the velocity-response peak (the headline,
//! `fig2.resonance_hz`: for viscous damping it sits at the natural frequency, which is
//! what a resonance measurement seeks), the deflection-response peak and the ring-down
//! frequency, the last two lowered by the heavy damping (ζ ≈ 0.25).

use super::common::{config, modes, par_map, refine_max, sig};
use crate::analysis::frequency_response::{ResponseSettings, ring_down_frequency, steady_response};
use crate::experiment::load::drive_amplitude;
use crate::experiment::{Context, StudyError, StudyOutput};
use crate::figure::{Axis, Figure, Marker, Panel, Series, SeriesStyle};
use crate::model::actuator::Environment;
use crate::output::results::Quantity;
use std::f64::consts::PI;
use std::fmt::Write;

/// Runs the study.
pub fn run(ctx: &Context<'_>) -> Result<StudyOutput, StudyError> {
    let f = &ctx.experiment.file;
    let spec = f
        .resonance
        .as_ref()
        .ok_or_else(|| ctx.analysis_error("missing [resonance] table"))?;
    let device = ctx.device()?;
    let modal = modes(
        ctx,
        &device,
        &f.grid,
        spec.modes.min(f.grid.diaphragm_nodes - 1),
    )?;
    let mode = modal.fundamental();
    let f_n = mode.frequency_hz;
    let zeta = mode.damping_ratio;
    let amplitude = drive_amplitude(&f.drive, &device);
    let cfg = config(
        &f.grid,
        1.0 / (f_n * f.grid.steps_per_period as f64),
        Environment::Vacuum,
    );
    let settings =
        ResponseSettings::for_decay_rate((zeta * 2.0 * PI * f_n).max(1e-3 * f_n), spec.periods);
    let freqs = spec.sweep_hz.values();
    // Sweep points + two golden-section refinements (~2·log_φ(range/tol)) + ring-down.
    let refine_evals = 2
        * ((spec.sweep_hz.to - spec.sweep_hz.from) / spec.peak_tolerance_hz)
            .log(1.618)
            .ceil() as u64;
    ctx.progress
        .set_total(freqs.len() as u64 + refine_evals + 1);
    let response = par_map(ctx, &freqs, |&hz| {
        steady_response(&device, cfg, amplitude, hz, settings).map_err(|e| ctx.model_error(e))
    })?;
    let rates: Vec<f64> = response.iter().map(|p| p.volume_rate).collect();
    let deflections: Vec<f64> = response.iter().map(|p| p.centre_deflection).collect();
    let eval = |hz: f64, pick: fn(&crate::analysis::frequency_response::ResponsePoint) -> f64| {
        ctx.progress.advance(1);
        steady_response(&device, cfg, amplitude, hz, settings).map(|p| pick(&p))
    };
    let (f_velocity, rate_peak) = refine_max(ctx, &freqs, &rates, spec.peak_tolerance_hz, |hz| {
        eval(hz, |p| p.volume_rate)
    })?;
    let (f_deflection, deflection_peak) =
        refine_max(ctx, &freqs, &deflections, spec.peak_tolerance_hz, |hz| {
            eval(hz, |p| p.centre_deflection)
        })?;
    let f_ring = ring_down_frequency(&device, cfg, 4).map_err(|e| ctx.model_error(e))?;
    ctx.progress.advance(1);

    let normalised = |ys: &[f64], peak: f64| -> Vec<[f64; 2]> {
        freqs.iter().zip(ys).map(|(x, y)| [*x, y / peak]).collect()
    };
    let panel = Panel::new(
        "",
        Axis::linear("drive frequency f (Hz)"),
        Axis::linear("response amplitude / its peak (–)"),
    )
    .with_series(Series::new(
        "volume velocity |dV/dt| (time-domain sweep)",
        normalised(&rates, rate_peak),
        SeriesStyle::LineMarkers,
    ))
    .with_series(Series::new(
        "centre deflection |w(0)| (time-domain sweep)",
        normalised(&deflections, deflection_peak),
        SeriesStyle::Dashed,
    ))
    .with_marker(
        Marker::vline(
            spec.measured_hz,
            format!("experiment (Crook et al.): {} Hz", sig(spec.measured_hz, 4)),
        )
        .with_color(2),
    )
    .with_marker(
        Marker::vline(f_n, format!("eigen-analysis f_n = {} Hz", sig(f_n, 5))).with_color(4),
    )
    .with_marker(
        Marker::point(
            f_velocity,
            1.0,
            format!("velocity peak {} Hz", sig(f_velocity, 5)),
        )
        .with_color(0),
    )
    .with_marker(
        Marker::point(
            f_deflection,
            1.0,
            format!("deflection peak {} Hz", sig(f_deflection, 5)),
        )
        .with_color(1),
    );
    let figure = Figure::single(
        f.id.clone(),
        format!(
            "{} (N_d = {}, Δt = {} µs)",
            f.title,
            f.grid.diaphragm_nodes,
            sig(cfg.dt * 1e6, 3)
        ),
        panel,
    );

    let id = &f.id;
    let mut quantities = vec![
        Quantity::new(format!("{id}.resonance_hz"), f_velocity, "Hz"),
        Quantity::new(format!("{id}.eigenfrequency_hz"), f_n, "Hz"),
        Quantity::new(format!("{id}.deflection_peak_hz"), f_deflection, "Hz"),
        Quantity::new(format!("{id}.ringdown_hz"), f_ring, "Hz"),
        Quantity::new(format!("{id}.mode1_damping_ratio"), zeta, "-"),
        Quantity::new(
            format!("{id}.mode1_critical_damping"),
            mode.critical_damping,
            "N s/m^3",
        ),
    ];
    for (k, m) in modal.modes.iter().enumerate().skip(1) {
        quantities.push(Quantity::new(
            format!("{id}.mode{}_hz", k + 1),
            m.frequency_hz,
            "Hz",
        ));
    }

    let mut report = String::new();
    let _ = writeln!(
        report,
        "The plate alone (cavity held at ambient pressure) on {} nodes with Δt = {} µs, driven at {} V. \
         With d = {} N·s/m³ the fundamental mode has ζ = {}, so the \"resonance\" depends on what is measured:\n",
        f.grid.diaphragm_nodes,
        sig(cfg.dt * 1e6, 3),
        sig(amplitude, 3),
        sig(device.diaphragm.damping, 3),
        sig(zeta, 3)
    );
    let _ = writeln!(
        report,
        "| measure | frequency (Hz) | vs measured {} Hz |\n|---|---|---|",
        sig(spec.measured_hz, 4)
    );
    for (name, hz) in [
        ("undamped eigenfrequency (modal analysis)", f_n),
        (
            "velocity-response peak (time-domain sweep) — headline",
            f_velocity,
        ),
        ("deflection-response peak (time-domain sweep)", f_deflection),
        ("free ring-down of mode 1", f_ring),
    ] {
        let _ = writeln!(
            report,
            "| {name} | {} | {:+.2} % |",
            sig(hz, 5),
            100.0 * (hz - spec.measured_hz) / spec.measured_hz
        );
    }
    let _ = writeln!(
        report,
        "\nThe headline is the velocity peak: under viscous damping the velocity response peaks at the natural \
         frequency, which is what a resonance measurement seeks. It sits {}% from the eigenfrequency (the damping is \
         not exactly proportional to the mass of the two regions, and higher modes add a little). The deflection \
         peak and the ring-down are lower by ≈ √(1−2ζ²) and √(1−ζ²): physics of a heavily damped plate, not error.",
        sig(100.0 * (f_velocity - f_n).abs() / f_n, 2)
    );
    Ok(StudyOutput {
        figures: vec![figure],
        quantities,
        report,
        warnings: vec![],
    })
}
