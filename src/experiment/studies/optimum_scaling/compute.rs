//! The Figs. 7–8 computation: at every scale g and for every diaphragm variant, the
//! orifice radius of the largest puff (coarse sweep of R_o/R_opt(Eq. 27), then golden
//! section in log R_o), the scaling of the optimal velocity, and the time scales that
//! explain how the correction factor moves with g.

use super::label;
use crate::analysis::puff::puff_peak;
use crate::analysis::search::{bracket_max, golden_max};
use crate::experiment::load::{build_device, drive_amplitude};
use crate::experiment::spec::OptimumScalingSpec;
use crate::experiment::studies::common::par_map;
use crate::experiment::{Context, StudyError};
use crate::model::actuator::{Environment, SimulationConfig};
use crate::model::air::Air;
use crate::model::device::Device;
use crate::model::modal::modal_analysis;
use crate::model::plate::Plate;
use crate::theory;
use serde::Serialize;
use std::f64::consts::PI;

/// Every number the Figs. 7–8 study found (SI units unless named).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OptimumScalingResult {
    /// The diaphragm variants: critical damping first, then the sensitivities.
    pub variants: Vec<Variant>,
    /// The optimum at every g (ascending) for each variant.
    pub optima: Vec<Vec<Optimum>>,
    /// Eqs. 27 and 20 on 41 log-spaced scales across the range, with the preset's
    /// proportions at every g.
    pub analytic: Vec<AnalyticRadii>,
    /// Least-squares ln Ū_opt = intercept + slope·ln g of each variant (g in µm).
    pub fits: Vec<LogFit>,
    /// The intercept of the 1/3-slope line through the critical-damping optima.
    pub third_intercept: f64,
    /// The time scales at each optimum of the critical-damping variant.
    pub time_scales: Vec<TimeScales>,
}

/// How the diaphragm is represented.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Variant {
    /// The coupled model with damping = factor × critical (mode 1).
    Dynamic(f64),
    /// Eq. 29's instantaneous deflection: rigid diaphragm, cavity pre-compressed.
    Instantaneous,
}

/// The optimum at one scale for one variant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Optimum {
    /// Scale g, m.
    pub g: f64,
    /// Velocity-optimal orifice radius, m.
    pub radius: f64,
    /// Its peak jet velocity, m/s.
    pub velocity: f64,
    /// Eq. 27's optimal radius, m.
    pub eq27: f64,
}

impl Optimum {
    /// The correction factor c = R_o,opt / Eq. 27.
    pub fn correction_factor(&self) -> f64 {
        self.radius / self.eq27
    }
}

/// Analytic radii at one scale, µm.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AnalyticRadii {
    /// Scale g, µm.
    pub g_um: f64,
    /// Eq. 27.
    pub eq27_um: f64,
    /// Eq. 20.
    pub eq20_um: f64,
}

/// A straight line in log-log coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LogFit {
    /// d ln y / d ln x.
    pub slope: f64,
    /// ln y at x = 1.
    pub intercept: f64,
}

/// The plate's and the orifice's time scales at an optimum, s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TimeScales {
    /// Scale g, m.
    pub g: f64,
    /// Plate mode-1 period.
    pub plate_period: f64,
    /// Helmholtz period (Eq. 13) at the optimal radius.
    pub helmholtz_period: f64,
    /// Eq. 20's threshold radius, m.
    pub eq20: f64,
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

/// Runs the Figs. 7–8 study.
pub fn compute(
    ctx: &Context<'_>,
    spec: &OptimumScalingSpec,
) -> Result<OptimumScalingResult, StudyError> {
    if spec.g_um.is_empty() {
        return Err(ctx.analysis_error("no scale g given"));
    }
    let mut gs = spec.g_um.clone();
    gs.sort_by(f64::total_cmp);
    let variants = variants(spec);
    let jobs: Vec<(usize, f64)> = (0..variants.len())
        .flat_map(|v| gs.iter().map(move |g| (v, *g)))
        .collect();
    let found = par_map(ctx, &jobs, |&(v, g)| optimise(ctx, spec, g, variants[v]))?;
    let optima: Vec<Vec<Optimum>> = (0..variants.len())
        .map(|v| {
            jobs.iter()
                .zip(&found)
                .filter(|((jv, _), _)| *jv == v)
                .map(|(_, o)| *o)
                .collect()
        })
        .collect();
    let air = ctx.device()?.air;
    let main = &optima[0];
    let g_um: Vec<f64> = main.iter().map(|o| o.g * 1e6).collect();
    let velocities: Vec<f64> = main.iter().map(|o| o.velocity).collect();
    let third_intercept = {
        let n = g_um.len() as f64;
        (velocities.iter().map(|v| v.ln()).sum::<f64>()
            - g_um.iter().map(|g| g.ln()).sum::<f64>() / 3.0)
            / n
    };
    let mut time_scales = vec![];
    for o in main {
        time_scales.push(time_scales_at(ctx, &air, o)?);
    }
    Ok(OptimumScalingResult {
        analytic: analytic_radii(&air, &g_um),
        fits: optima.iter().map(|pv| fit(pv.as_slice())).collect(),
        third_intercept,
        time_scales,
        variants,
        optima,
    })
}

/// The least-squares line through ln Ū_opt against ln g (µm).
fn fit(optima: &[Optimum]) -> LogFit {
    let g_um: Vec<f64> = optima.iter().map(|o| o.g * 1e6).collect();
    let velocities: Vec<f64> = optima.iter().map(|o| o.velocity).collect();
    let slope = log_slope(&g_um, &velocities);
    let n = g_um.len() as f64;
    let intercept = (velocities.iter().map(|v| v.ln()).sum::<f64>()
        - slope * g_um.iter().map(|g| g.ln()).sum::<f64>())
        / n;
    LogFit { slope, intercept }
}

/// Eqs. 27 and 20 on 41 log-spaced scales from the first to the last of `g_um`.
fn analytic_radii(air: &Air, g_um: &[f64]) -> Vec<AnalyticRadii> {
    let (a, b) = (g_um[0].ln(), g_um[g_um.len() - 1].ln());
    // The analytic lines use the preset's proportions at every g.
    let eq = |g: f64, which: u8| -> f64 {
        let Ok(d) = Device::pressure_jump_undamped(g * 1e-6, 1e-6) else {
            return f64::NAN;
        };
        let (l, v) = (d.orifice.length, d.cavity_volume());
        let r = match which {
            27 => theory::optimal_orifice_radius(air, l, v),
            _ => theory::helmholtz_threshold_radius(air, l, v),
        };
        r.map_or(f64::NAN, |r| r * 1e6)
    };
    (0..=40)
        .map(|i| (a + (b - a) * i as f64 / 40.0).exp())
        .map(|g| AnalyticRadii {
            g_um: g,
            eq27_um: eq(g, 27),
            eq20_um: eq(g, 20),
        })
        .collect()
}

/// The plate period and the Helmholtz period at the optimum `o` of critical damping.
fn time_scales_at(ctx: &Context<'_>, air: &Air, o: &Optimum) -> Result<TimeScales, StudyError> {
    let s = scale(ctx, o.g * 1e6, Variant::Dynamic(1.0))?;
    let omega = theory::helmholtz_angular_frequency(
        air,
        o.radius,
        s.device.orifice.length,
        s.device.cavity_volume(),
    )
    .map_err(|e| ctx.model_error(e))?;
    Ok(TimeScales {
        g: o.g,
        plate_period: s.plate_period,
        helmholtz_period: 2.0 * PI / omega,
        eq20: s.eq20,
    })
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

/// The damping variants of the study: the file's damping first, then the other
/// sensitivity factors, then the instantaneous limit when asked for.
pub(super) fn variants(spec: &OptimumScalingSpec) -> Vec<Variant> {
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
    variants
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
    config.cavity_process = crate::experiment::spec::device::cavity_process(&f.device)?;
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
    let stop = || ctx.cancelled();
    Ok(puff_peak(&device, config, s.amplitude, settle, max_time, &stop)?.jet_max)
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
            label(variant)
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
