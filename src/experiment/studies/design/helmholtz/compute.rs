//! The `helmholtz_orifice` computation: for every fixed geometry, the orifice radius
//! Clarabel picks with and without the Helmholtz limit, and Eqs. 20/32 and 27; with
//! `[design.confirmation]`, the velocity-optimal orifice the coupled model confirms (the
//! sequential GP), which is Fig. 7's numerical optimum found by another route.

use crate::design::problem::{Bounds, DesignProblem};
use crate::experiment::load::build_device;
use crate::experiment::spec::{DesignSpec, DeviceSpec, Preset};
use crate::experiment::studies::common::par_map;
use crate::experiment::studies::design::{confirm, design_error, requirements_for, solve};
use crate::experiment::{Context, StudyError};
use crate::model::device::Device;
use crate::theory;
use serde::Serialize;

/// Every number the Helmholtz-orifice design study found (radii in m).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HelmholtzOrificeResult {
    /// The minimum damping ratio imposed.
    pub zeta: f64,
    /// One row per geometry: the Crook device first (if asked), then every g.
    pub rows: Vec<HelmholtzRow>,
    /// The model's velocity-optimal / Helmholtz-limited ratio, (64/12)^(1/6).
    pub model_ratio: f64,
    /// The paper's Eq. 33 ratio with the file's correction factor.
    pub paper_ratio: f64,
    /// The file's correction factor c of the velocity-optimal radius (Eq. 33).
    pub correction_factor: f64,
    /// Other values of c the ratio is reported for.
    pub sensitivity_correction_factors: Vec<f64>,
}

/// The radii of one fixed geometry.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HelmholtzRow {
    /// The scale g of a pressure-jump geometry, µm (None: the Crook device).
    pub g_um: Option<f64>,
    /// Clarabel's orifice under ζ ≥ ζ_min.
    pub helmholtz: f64,
    /// Clarabel's orifice without the Helmholtz limit.
    pub optimal: f64,
    /// Eq. 20/32 at ζ_min.
    pub eq20: f64,
    /// Eq. 27.
    pub eq27: f64,
    /// The velocity-optimal orifice the coupled model confirms (the sequential GP from
    /// `optimal`, with `[design.confirmation]`): the counterpart of Fig. 7's numerical
    /// optimum.
    pub confirmed: Option<ConfirmedOrifice>,
}

/// The sequential GP's velocity-optimal orifice of one geometry.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ConfirmedOrifice {
    /// Orifice radius, m.
    pub radius: f64,
    /// Its simulated peak velocity, m/s.
    pub velocity: f64,
    /// Iterations of the sequential GP.
    pub iterations: usize,
    /// Coupled simulations run.
    pub simulations: usize,
}

impl HelmholtzOrificeResult {
    /// The mean velocity-optimal / Helmholtz-limited ratio over the geometries.
    pub fn mean_ratio(&self) -> f64 {
        self.rows
            .iter()
            .map(|r| r.optimal / r.helmholtz)
            .sum::<f64>()
            / self.rows.len().max(1) as f64
    }

    /// The worst relative differences from Eq. 20/32 and from Eq. 27.
    pub fn worst_differences(&self) -> (f64, f64) {
        let mut worst_eq20: f64 = 0.0;
        let mut worst_eq27: f64 = 0.0;
        for r in &self.rows {
            worst_eq20 = worst_eq20.max((r.helmholtz / r.eq20 - 1.0).abs());
            worst_eq27 = worst_eq27.max((r.optimal / r.eq27 - 1.0).abs());
        }
        (worst_eq20, worst_eq27)
    }
}

struct Geometry {
    g_um: Option<f64>,
    device: Device,
}

/// Runs the Helmholtz-orifice design study.
pub fn compute(ctx: &Context<'_>, spec: &DesignSpec) -> Result<HelmholtzOrificeResult, StudyError> {
    let exp = ctx.experiment;
    let f = &exp.file;
    let h = spec
        .helmholtz
        .as_ref()
        .ok_or_else(|| ctx.analysis_error("missing [design.helmholtz] table"))?;
    let nodes = f.grid.diaphragm_nodes;
    let mut geometries = vec![];
    if h.crook {
        let spec = DeviceSpec {
            preset: Some(Preset::Crook),
            file: None,
            base: None,
            ..f.device.clone()
        };
        let spec = DeviceSpec {
            g_um: None,
            damping_factor: None,
            ..spec
        };
        geometries.push(Geometry {
            g_um: None,
            device: build_device(&spec, nodes).map_err(|e| ctx.model_error(e))?,
        });
    }
    for &g in &h.g_um {
        let spec = DeviceSpec {
            preset: Some(Preset::PressureJump),
            file: None,
            base: None,
            g_um: Some(g),
            ..f.device.clone()
        };
        geometries.push(Geometry {
            g_um: Some(g),
            device: build_device(&spec, nodes).map_err(|e| ctx.model_error(e))?,
        });
    }
    let zeta = spec
        .requirements
        .min_damping_ratio
        .ok_or_else(|| ctx.analysis_error("min_damping_ratio is required"))?;
    ctx.progress.set_total(geometries.len() as u64);
    let rows = par_map(ctx, &geometries, |geo| row(ctx, spec, geo, zeta))?;
    Ok(HelmholtzOrificeResult {
        zeta,
        rows,
        model_ratio: theory::optimum_to_threshold_radius_ratio(),
        paper_ratio: theory::velocity_optimum_to_threshold_ratio(h.correction_factor)
            .map_err(|e| ctx.model_error(e))?,
        correction_factor: h.correction_factor,
        sensitivity_correction_factors: h.sensitivity_correction_factors.clone(),
    })
}

/// The radii of one geometry: only the orifice radius is free; the Helmholtz study
/// asks nothing else.
fn row(
    ctx: &Context<'_>,
    spec: &DesignSpec,
    geo: &Geometry,
    zeta: f64,
) -> Result<HelmholtzRow, StudyError> {
    let exp = ctx.experiment;
    let d = &geo.device;
    let mut req = requirements_for(exp, spec, d.clone())?;
    // Only the orifice radius is free; the Helmholtz study asks nothing else.
    req.fixed = [
        None,
        Some(d.orifice.length),
        Some(d.cavity_height),
        Some(d.diaphragm.radius),
        Some(d.diaphragm.thickness),
    ];
    req.bounds = Bounds::default();
    req.max_orifice_diameter = None;
    req.max_diaphragm_diameter = None;
    req.max_knudsen = None;
    req.max_area_ratio = None;
    req.min_length_to_radius = None;
    req.max_response_time = None;
    req.min_mode1_frequency = None;
    req.max_deflection_to_thickness = None;
    req.max_compression = None;
    req.max_drive_voltage = None;
    req.inviscid_cap = true;
    req.min_damping_ratio = Some(zeta);
    let limited = DesignProblem::new(req.clone()).map_err(|e| design_error(exp, e))?;
    let limited = solve(exp, &limited)?;
    req.min_damping_ratio = None;
    let problem = DesignProblem::new(req).map_err(|e| design_error(exp, e))?;
    let free = solve(exp, &problem)?;
    let confirmed = confirm(exp, spec, &problem, &free, None)?.map(|c| ConfirmedOrifice {
        radius: c.design.design.orifice_radius,
        velocity: c.design.run.peak_velocity,
        iterations: c.iterations.len() - 1,
        simulations: c.simulations,
    });
    let v = d.cavity_volume();
    let air = d.air;
    let l = d.orifice.length;
    Ok(HelmholtzRow {
        g_um: geo.g_um,
        helmholtz: limited.design.orifice_radius,
        optimal: free.design.orifice_radius,
        eq20: theory::helmholtz_threshold_radius(&air, l, v).map_err(|e| ctx.model_error(e))?
            * zeta.powf(-1.0 / 3.0),
        eq27: theory::optimal_orifice_radius(&air, l, v).map_err(|e| ctx.model_error(e))?,
        confirmed,
    })
}
