//! Figs. 7 and 8: the velocity-optimal orifice radius of the g-scaled pressure-jump
//! device against Eq. 27 (their ratio is the paper's correction factor c = 1.14), and
//! the optimal velocity against g (the paper's Ū_opt ∝ g^(1/3), Eq. 31).
//!
//! At each g the objective is the peak over time of the jet velocity after a voltage
//! step (field fixed, so the deflection scales with g). Its maximum over R_o is
//! bracketed by a coarse sweep of R_o/R_opt(Eq. 27) and refined by golden-section
//! search in log R_o. The same is repeated for other diaphragm damping levels and for
//! the instantaneous-deflection limit that Eq. 29 assumes (rigid diaphragm, cavity
//! started at the pressure of the deflected diaphragm's static equilibrium), because
//! how fast the diaphragm deflects relative to the orifice's time scales changes with g.

use super::common::{par_map, sig};
use crate::analysis::puff::puff_peak;
use crate::analysis::search::{bracket_max, golden_max};
use crate::experiment::load::{build_device, drive_amplitude};
use crate::experiment::spec::OptimumScalingSpec;
use crate::experiment::{Context, StudyError, StudyOutput};
use crate::figure::{Axis, Figure, Marker, Panel, Series, SeriesStyle};
use crate::model::actuator::{Environment, SimulationConfig};
use crate::model::device::Device;
use crate::model::modal::modal_analysis;
use crate::model::plate::Plate;
use crate::output::results::Quantity;
use crate::theory;
use std::f64::consts::PI;
use std::fmt::Write;

/// How the diaphragm is represented.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Variant {
    /// The coupled model with damping = factor × critical (mode 1).
    Dynamic(f64),
    /// Eq. 29's instantaneous deflection: rigid diaphragm, cavity pre-compressed.
    Instantaneous,
}

impl Variant {
    fn label(self) -> String {
        match self {
            Variant::Dynamic(1.0) => "coupled model, critical damping".into(),
            Variant::Dynamic(f) => format!("coupled model, {} × critical damping", sig(f, 2)),
            Variant::Instantaneous => "instantaneous deflection (Eq. 29 limit)".into(),
        }
    }
}

/// Everything needed to evaluate the objective at one scale.
struct Scale {
    g: f64,
    device: Device,
    amplitude: f64,
    eq27: f64,
    eq20: f64,
    plate_period: f64,
    initial_pressure: f64,
}

/// The optimum at one scale for one variant.
#[derive(Debug, Clone, Copy)]
struct Optimum {
    g: f64,
    radius: f64,
    velocity: f64,
    eq27: f64,
}

fn scale(ctx: &Context<'_>, spec_g_um: f64, variant: Variant) -> Result<Scale, StudyError> {
    let f = &ctx.experiment.file;
    let mut dspec = f.device.clone();
    dspec.g_um = Some(spec_g_um);
    if let Variant::Dynamic(factor) = variant {
        dspec.damping_factor = Some(factor * dspec.damping_factor.unwrap_or(1.0));
    }
    let device = build_device(&dspec, f.grid.diaphragm_nodes).map_err(|e| ctx.model_error(e))?;
    let amplitude = drive_amplitude(&f.drive, &device);
    let air = device.air;
    let (l, v0) = (device.orifice.length, device.cavity_volume());
    let eq27 = theory::optimal_orifice_radius(&air, l, v0).map_err(|e| ctx.model_error(e))?;
    let eq20 = theory::helmholtz_threshold_radius(&air, l, v0).map_err(|e| ctx.model_error(e))?;
    let plate =
        Plate::new(device.plate_spec(f.grid.diaphragm_nodes)).map_err(|e| ctx.model_error(e))?;
    let plate_period = 1.0
        / modal_analysis(&plate, 1)
            .map_err(|e| ctx.model_error(e))?
            .fundamental()
            .frequency_hz;
    // Static equilibrium of the deflected diaphragm against the trapped gas (isothermal):
    // ΔV = ΔV_V + (P_a − P)·ΔV_p and P = P_a V₀/(V₀ − ΔV), by fixed-point iteration
    // (a contraction: the gas is stiffer than the plate).
    let vol_v = plate.swept_volume(
        &plate
            .static_deflection(0.0, amplitude)
            .map_err(|e| ctx.model_error(e))?,
    );
    let vol_p = plate.swept_volume(
        &plate
            .static_deflection(1.0, 0.0)
            .map_err(|e| ctx.model_error(e))?,
    );
    let pa = air.ambient_pressure;
    let mut p = pa;
    for _ in 0..200 {
        let dv = vol_v + (pa - p) * vol_p;
        let next = pa * v0 / (v0 - dv);
        if (next - p).abs() < 1e-12 * pa {
            p = next;
            break;
        }
        p = next;
    }
    Ok(Scale {
        g: spec_g_um * 1e-6,
        device,
        amplitude,
        eq27,
        eq20,
        plate_period,
        initial_pressure: p,
    })
}

/// Peak jet velocity at orifice radius `r` (m).
fn objective(
    ctx: &Context<'_>,
    s: &Scale,
    variant: Variant,
    spec: &OptimumScalingSpec,
    r: f64,
) -> crate::error::Result<f64> {
    let f = &ctx.experiment.file;
    let mut device = s.device.clone();
    device.orifice.radius = r;
    let air = device.air;
    let omega_h = theory::helmholtz_angular_frequency(
        &air,
        r,
        device.orifice.length,
        device.cavity_volume(),
    )?;
    let helmholtz_period = 2.0 * PI / omega_h;
    // Δt resolves the faster of the plate's fundamental and the Helmholtz oscillation.
    let dt = f.grid.dt_us.map_or(
        s.plate_period.min(helmholtz_period) / f.grid.steps_per_period as f64,
        |us| us * 1e-6,
    );
    let mut config = SimulationConfig::new(dt);
    config.diaphragm_nodes = f.grid.diaphragm_nodes;
    config.orifice_nodes = f.grid.orifice_nodes;
    let damping = match variant {
        Variant::Dynamic(k) => k.min(1.0),
        Variant::Instantaneous => 1.0,
    };
    if variant == Variant::Instantaneous {
        config.environment = Environment::RigidDiaphragm;
        config.initial_cavity_pressure = Some(s.initial_pressure);
    }
    // The diaphragm settles within a few periods (longer when under-damped); the puff
    // itself lasts of order its time constant or a Helmholtz period.
    let settle = 5.0 * s.plate_period / damping;
    let tau = theory::puff_time_constant(&air, r, device.orifice.length, device.cavity_volume())?
        .unwrap_or(helmholtz_period);
    let max_time = settle + spec.puff_time_constants * tau.max(helmholtz_period);
    Ok(puff_peak(&device, config, s.amplitude, settle, max_time)?.jet_max)
}

fn optimise(
    ctx: &Context<'_>,
    spec: &OptimumScalingSpec,
    g_um: f64,
    variant: Variant,
) -> Result<Optimum, StudyError> {
    let s = scale(ctx, g_um, variant)?;
    let ratios = spec.radius_ratio.values();
    let values: Vec<f64> = ratios
        .iter()
        .map(|k| objective(ctx, &s, variant, spec, k * s.eq27))
        .collect::<Result<_, _>>()
        .map_err(|e| ctx.model_error(e))?;
    let log_ratios: Vec<f64> = ratios.iter().map(|k| k.ln()).collect();
    let (i, lo, hi) = bracket_max(&log_ratios, &values)
        .ok_or_else(|| ctx.analysis_error("no finite peak velocity"))?;
    if i == 0 || i == ratios.len() - 1 {
        return Err(ctx.analysis_error(format!(
            "at g = {g_um} µm ({}) the best radius is at the edge of radius_ratio: widen the range",
            variant.label()
        )));
    }
    let (log_k, velocity) = golden_max(
        |lk| objective(ctx, &s, variant, spec, lk.exp() * s.eq27),
        lo,
        hi,
        spec.radius_tolerance,
    )
    .map_err(|e| ctx.model_error(e))?;
    Ok(Optimum {
        g: s.g,
        radius: log_k.exp() * s.eq27,
        velocity,
        eq27: s.eq27,
    })
}

/// Least-squares slope of ln y against ln x.
fn log_slope(xs: &[f64], ys: &[f64]) -> f64 {
    let n = xs.len() as f64;
    let lx: Vec<f64> = xs.iter().map(|x| x.ln()).collect();
    let ly: Vec<f64> = ys.iter().map(|y| y.ln()).collect();
    let mx = lx.iter().sum::<f64>() / n;
    let my = ly.iter().sum::<f64>() / n;
    let sxy: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = lx.iter().map(|x| (x - mx).powi(2)).sum();
    sxy / sxx
}

fn g_tag(g_um: f64) -> String {
    // Shortest decimal form ("2.5", "625"), with the point spelled "p" so that result
    // ids keep a single "." between study and name.
    let mut s = sig(g_um, 4);
    if s.contains('.') {
        s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    s.replace('.', "p")
}

/// Runs the study.
pub fn run(ctx: &Context<'_>) -> Result<StudyOutput, StudyError> {
    let f = &ctx.experiment.file;
    let spec = f
        .optimum_scaling
        .as_ref()
        .ok_or_else(|| ctx.analysis_error("missing [optimum_scaling] table"))?;
    let mut gs = spec.g_um.clone();
    gs.sort_by(f64::total_cmp);
    let mut variants = vec![Variant::Dynamic(1.0)];
    variants.extend(
        spec.sensitivity_damping_factors
            .iter()
            .filter(|k| **k != 1.0)
            .map(|k| Variant::Dynamic(*k)),
    );
    if spec.instantaneous_limit {
        variants.push(Variant::Instantaneous);
    }
    let jobs: Vec<(usize, f64)> = (0..variants.len())
        .flat_map(|v| gs.iter().map(move |g| (v, *g)))
        .collect();
    ctx.progress.set_total(jobs.len() as u64);
    let optima = par_map(ctx, &jobs, |&(v, g)| optimise(ctx, spec, g, variants[v]))?;
    let of = |v: usize| -> Vec<Optimum> {
        jobs.iter()
            .zip(&optima)
            .filter(|((jv, _), _)| *jv == v)
            .map(|(_, o)| *o)
            .collect()
    };
    let main = of(0);
    let g_um: Vec<f64> = main.iter().map(|o| o.g * 1e6).collect();
    let air = ctx.device()?.air;

    // Fig. 7: optimal radius vs g, and the correction factor.
    let mut radius_panel = Panel::new(
        "a) optimal orifice radius",
        Axis::log("scale g (µm)"),
        Axis::log("orifice radius R_o (µm)"),
    );
    let mut ratio_panel = Panel::new(
        "b) correction factor c = R_o,opt / Eq. 27",
        Axis::log("scale g (µm)"),
        Axis::linear("c (–)"),
    );
    let g_line: Vec<f64> = {
        let (a, b) = (g_um[0].ln(), g_um[g_um.len() - 1].ln());
        (0..=40)
            .map(|i| (a + (b - a) * i as f64 / 40.0).exp())
            .collect()
    };
    // The analytic lines use the preset's proportions at every g.
    let eq = |g: f64, which: u8| -> f64 {
        let Ok(d) = Device::pressure_jump_undamped(g * 1e-6, 1e-6) else {
            return f64::NAN;
        };
        let (l, v) = (d.orifice.length, d.cavity_volume());
        let r = match which {
            27 => theory::optimal_orifice_radius(&air, l, v),
            _ => theory::helmholtz_threshold_radius(&air, l, v),
        };
        r.map_or(f64::NAN, |r| r * 1e6)
    };
    radius_panel = radius_panel
        .with_series(
            Series::line(
                "Eq. 27 (analytic optimum)",
                g_line.iter().map(|g| [*g, eq(*g, 27)]),
            )
            .with_color(6),
        )
        .with_series(
            Series::dashed(
                format!("Eq. 27 × {} (paper's c)", theory::PAPER_CORRECTION_FACTOR),
                g_line
                    .iter()
                    .map(|g| [*g, theory::PAPER_CORRECTION_FACTOR * eq(*g, 27)]),
            )
            .with_color(5),
        )
        .with_series(
            Series::dashed(
                "Eq. 20 (Helmholtz threshold)",
                g_line.iter().map(|g| [*g, eq(*g, 20)]),
            )
            // Not 3: the numerical variants below take colours 0–3.
            .with_color(4),
        );
    ratio_panel = ratio_panel.with_marker(Marker::hline(
        theory::PAPER_CORRECTION_FACTOR,
        "paper: c = 1.14",
    ));
    let mut report = String::new();
    let _ = writeln!(
        report,
        "Step drive at a fixed field (amplitude ∝ t_p ∝ g, so the deflection ∝ g); optimum by a {}-point sweep of \
         R_o/R_opt(Eq. 27) over [{}, {}] and golden-section refinement to {} relative. Δt = min(plate period, \
         Helmholtz period)/{}.\n",
        spec.radius_ratio.points,
        spec.radius_ratio.from,
        spec.radius_ratio.to,
        spec.radius_tolerance,
        f.grid.steps_per_period
    );
    let _ = write!(report, "| g (µm) | Eq. 27 R_opt (µm) |");
    for v in &variants {
        let _ = write!(report, " c: {} |", v.label());
    }
    let _ = writeln!(report, " Ū_opt (m/s), critical damping |");
    let _ = writeln!(report, "|---|---|{}---|", "---|".repeat(variants.len()));
    let per_variant: Vec<Vec<Optimum>> = (0..variants.len()).map(of).collect();
    for (k, o) in main.iter().enumerate() {
        let _ = write!(
            report,
            "| {} | {} |",
            sig(o.g * 1e6, 4),
            sig(o.eq27 * 1e6, 4)
        );
        for pv in &per_variant {
            let _ = write!(report, " {} |", sig(pv[k].radius / pv[k].eq27, 4));
        }
        let _ = writeln!(report, " {} |", sig(o.velocity, 4));
    }
    let styles = [
        SeriesStyle::LineMarkers,
        SeriesStyle::Markers,
        SeriesStyle::Markers,
        SeriesStyle::Markers,
    ];
    for (vi, (v, pv)) in variants.iter().zip(&per_variant).enumerate() {
        let style = styles[vi.min(styles.len() - 1)];
        radius_panel = radius_panel.with_series(
            Series::new(
                format!("numerical: {}", v.label()),
                pv.iter().map(|o| [o.g * 1e6, o.radius * 1e6]),
                style,
            )
            .with_color(vi),
        );
        ratio_panel = ratio_panel.with_series(
            Series::new(
                v.label(),
                pv.iter().map(|o| [o.g * 1e6, o.radius / o.eq27]),
                SeriesStyle::LineMarkers,
            )
            .with_color(vi),
        );
    }
    let fig7 = Figure::grid(
        f.id.clone(),
        f.title.clone(),
        (1, 2),
        vec![radius_panel, ratio_panel],
    );

    // Fig. 8: optimal velocity vs g.
    let velocities: Vec<f64> = main.iter().map(|o| o.velocity).collect();
    let slope = log_slope(&g_um, &velocities);
    let intercept = {
        let n = g_um.len() as f64;
        (velocities.iter().map(|v| v.ln()).sum::<f64>()
            - slope * g_um.iter().map(|g| g.ln()).sum::<f64>())
            / n
    };
    let third = {
        let n = g_um.len() as f64;
        (velocities.iter().map(|v| v.ln()).sum::<f64>()
            - g_um.iter().map(|g| g.ln()).sum::<f64>() / 3.0)
            / n
    };
    let mut vel_panel = Panel::new(
        "a) optimal jet velocity",
        Axis::log("scale g (µm)"),
        Axis::log("optimal peak jet velocity Ū_opt (m/s)"),
    )
    .with_series(
        Series::line(
            "Ū_opt ~ g^(1/3) (Eq. 31)",
            g_line.iter().map(|g| [*g, (third + g.ln() / 3.0).exp()]),
        )
        .with_color(6),
    )
    .with_series(
        Series::dashed(
            format!("least-squares fit: slope {}", sig(slope, 3)),
            g_line
                .iter()
                .map(|g| [*g, (intercept + slope * g.ln()).exp()]),
        )
        .with_color(1),
    );
    let mut slope_panel = Panel::new(
        "b) local slope d ln Ū_opt / d ln g",
        Axis::log("scale g (µm)"),
        Axis::linear("local slope (–)"),
    )
    .with_marker(Marker::hline(1.0 / 3.0, "paper: 1/3"));
    let mut slopes_report = vec![];
    for (vi, (v, pv)) in variants.iter().zip(&per_variant).enumerate() {
        let gv: Vec<f64> = pv.iter().map(|o| o.g * 1e6).collect();
        let uv: Vec<f64> = pv.iter().map(|o| o.velocity).collect();
        vel_panel = vel_panel.with_series(
            Series::new(
                format!("numerical: {}", v.label()),
                gv.iter().zip(&uv).map(|(g, u)| [*g, *u]),
                styles[vi.min(3)],
            )
            .with_color(vi),
        );
        let local: Vec<[f64; 2]> = gv
            .windows(2)
            .zip(uv.windows(2))
            .map(|(g, u)| {
                [
                    (g[0] * g[1]).sqrt(),
                    (u[1] / u[0]).ln() / (g[1] / g[0]).ln(),
                ]
            })
            .collect();
        slope_panel = slope_panel
            .with_series(Series::new(v.label(), local, SeriesStyle::LineMarkers).with_color(vi));
        slopes_report.push((v.label(), log_slope(&gv, &uv)));
    }
    let fig8 = Figure::grid(
        "fig8",
        "Fig. 8: optimal jet velocity vs scale g (pressure-jump device)",
        (1, 2),
        vec![vel_panel, slope_panel],
    );

    let id = &f.id;
    let mut quantities = vec![];
    for o in &main {
        let tag = g_tag(o.g * 1e6);
        quantities.push(Quantity::new(
            format!("{id}.correction_factor_g{tag}um"),
            o.radius / o.eq27,
            "-",
        ));
    }
    let last = main
        .last()
        .ok_or_else(|| ctx.analysis_error("no scale g given"))?;
    quantities.push(Quantity::new(
        format!("{id}.correction_factor"),
        last.radius / last.eq27,
        "-",
    ));
    let cs: Vec<f64> = main.iter().map(|o| o.radius / o.eq27).collect();
    let mean = cs.iter().sum::<f64>() / cs.len() as f64;
    let spread = cs.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - cs.iter().copied().fold(f64::INFINITY, f64::min);
    quantities.push(Quantity::new(
        format!("{id}.correction_factor_mean"),
        mean,
        "-",
    ));
    quantities.push(Quantity::new(
        format!("{id}.correction_factor_spread"),
        spread,
        "-",
    ));
    for (v, pv) in variants.iter().zip(&per_variant).skip(1) {
        let tag = match v {
            Variant::Dynamic(k) => format!("damping_{}", g_tag(*k)),
            Variant::Instantaneous => "instantaneous".into(),
        };
        let o = pv.last().unwrap_or(last);
        quantities.push(Quantity::new(
            format!("{id}.correction_factor_{tag}"),
            o.radius / o.eq27,
            "-",
        ));
    }
    for o in &main {
        quantities.push(Quantity::new(
            format!("{id}.optimal_radius_um_g{}um", g_tag(o.g * 1e6)),
            o.radius * 1e6,
            "µm",
        ));
    }
    quantities
        .push(Quantity::new("fig8.velocity_scaling_exponent", slope, "-").in_study(id.clone()));
    for ((v, _), (_, s)) in variants
        .iter()
        .zip(&per_variant)
        .zip(&slopes_report)
        .skip(1)
    {
        let tag = match v {
            Variant::Dynamic(k) => format!("damping_{}", g_tag(*k)),
            Variant::Instantaneous => "instantaneous".into(),
        };
        quantities.push(
            Quantity::new(format!("fig8.velocity_scaling_exponent_{tag}"), *s, "-")
                .in_study(id.clone()),
        );
    }
    let _ = writeln!(
        report,
        "\nCorrection factor over g: mean {}, spread {} (max − min). Eq. 20/Eq. 27 threshold ratio at c = 1: \
         the Helmholtz-limited orifice is (64/12)^(1/6) = {} times smaller than Eq. 27's.\n",
        sig(mean, 4),
        sig(spread, 3),
        sig(theory::optimum_to_threshold_radius_ratio(), 4)
    );
    let _ = writeln!(
        report,
        "Scaling exponent of Ū_opt (least squares over g):\n\n| diaphragm | exponent |\n|---|---|"
    );
    for (label, s) in &slopes_report {
        let _ = writeln!(report, "| {label} | {} |", sig(*s, 4));
    }
    // Why c depends on g: the diaphragm's response time against the orifice's.
    let _ = writeln!(
        report,
        "\n| g (µm) | plate period T_p (µs) | Helmholtz period at the optimum, Eq. 13 (µs) | T_p / T_H | Eq. 20 threshold (µm) |\n|---|---|---|---|---|"
    );
    for o in &main {
        let s = scale(ctx, o.g * 1e6, Variant::Dynamic(1.0))?;
        let omega = theory::helmholtz_angular_frequency(
            &air,
            o.radius,
            s.device.orifice.length,
            s.device.cavity_volume(),
        )
        .map_err(|e| ctx.model_error(e))?;
        let th = 2.0 * PI / omega;
        let _ = writeln!(
            report,
            "| {} | {} | {} | {} | {} |",
            sig(o.g * 1e6, 4),
            sig(s.plate_period * 1e6, 4),
            sig(th * 1e6, 4),
            sig(s.plate_period / th, 3),
            sig(s.eq20 * 1e6, 4)
        );
    }
    let inst = per_variant.last().filter(|_| spec.instantaneous_limit);
    if let Some(inst) = inst {
        let ci: Vec<f64> = inst.iter().map(|o| o.radius / o.eq27).collect();
        let (lo, hi) = ci
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), c| {
                (a.min(*c), b.max(*c))
            });
        let _ = writeln!(
            report,
            "\nWith an instantaneous deflection (the assumption of Eq. 29) the correction factor is {}–{} at every g:              design independent, as the paper says, and equal to its 1.14. With the real diaphragm it falls at small g:              the plate's period scales as g while the Helmholtz period scales as g^(4/3), so at small scales the              diaphragm is no longer fast against the orifice flow, the pressure jump is spread over the puff, and the              optimum moves to a smaller orifice. The paper's 1.14 is recovered where T_p/T_H is small (large g);              more damping (a slower diaphragm) lowers c further, less damping raises it. The same mechanism bends              the scaling exponent above 1/3 at small g (Fig. 8).",
            sig(lo, 4),
            sig(hi, 4)
        );
    }
    Ok(StudyOutput {
        figures: vec![fig7, fig8],
        quantities,
        report,
        warnings: vec![],
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn g_tags_are_short_and_dot_free() {
        assert_eq!(super::g_tag(1.0), "1");
        assert_eq!(super::g_tag(2.5), "2p5");
        assert_eq!(super::g_tag(625.0), "625");
        assert_eq!(super::g_tag(1000.0), "1000");
        assert_eq!(super::g_tag(0.25), "0p25");
    }
}
