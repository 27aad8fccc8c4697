//! The PZT-sizing computation: the static plate under 1 V on a resized PZT, swept and
//! searched (one dimension at a time and jointly) for every metric and constraint, the
//! headline recomputed on other grids and Poisson ratios, and the centre/volume check.

use super::search::{
    Located, Optimum, Searcher, SizingModel, StaticResponse, headline_of, scan, voltage,
};
use super::{MM, UM};
use crate::error::ModelError;
use crate::experiment::spec::{DeflectionMetric, DriveConstraint, PztSizingSpec, SizingSearch};
use crate::experiment::studies::common::par_map;
use crate::experiment::{Context, StudyError};
use crate::model::device::Device;
use serde::Serialize;

/// Every number the PZT-sizing study found (SI units).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PztSizingResult {
    /// The device's name.
    pub device_name: String,
    /// Diaphragm radius and thickness, m.
    pub diaphragm: (f64, f64),
    /// The device's own PZT: thickness and radius, m.
    pub actual: (f64, f64),
    /// The static response of the device's own PZT, per volt.
    pub actual_response: StaticResponse,
    /// The plotted thicknesses and radii, m.
    pub thicknesses: Vec<f64>,
    /// See `thicknesses`.
    pub radii: Vec<f64>,
    /// Per volt at every thickness, at the device's own radius.
    pub at_actual_radius: Vec<StaticResponse>,
    /// Per volt at every radius, at the device's own thickness.
    pub at_actual_thickness: Vec<StaticResponse>,
    /// Best R_p at every thickness (per volt): centre deflection, swept volume.
    pub ridge_centre: Vec<Optimum>,
    /// See `ridge_centre`.
    pub ridge_volume: Vec<Optimum>,
    /// Best t_p at every radius under the headline constraint: [centre, volume].
    pub thickness_ridge: Vec<[Optimum; 2]>,
    /// Every variant, refined.
    pub variants: Vec<Variant>,
    /// The variant the file's `headline_*` fields pick.
    pub headline: Variant,
    /// The headline recomputed on other grids and Poisson ratios: (t_p, R_p).
    pub sensitivity: Vec<SensitivityRow>,
    /// Largest difference of the normalised centre and volume curves at fixed R_p.
    pub centre_volume_mismatch: f64,
}

/// A sensitivity row: what changed, and the headline (t_p, R_p) it gives.
pub type SensitivityRow = (SensitivityCase, (Located, Located));

/// What a sensitivity row changes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum SensitivityCase {
    /// The plate grid N_d (the study's own alongside).
    Grid {
        /// Nodes of this row.
        nodes: usize,
        /// The study's.
        study_nodes: usize,
    },
    /// The laminate's effective Poisson ratio (the model's alongside).
    PoissonRatio {
        /// ν_e of this row.
        poisson_ratio: f64,
        /// The model's D12/D11.
        model: f64,
    },
}

/// How a variant was searched.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Search {
    /// t_p at the device's own R_p.
    ThicknessOnly,
    /// R_p at the device's own t_p.
    RadiusOnly,
    /// The two 1-D optima evaluated together.
    Pair,
    /// Both together (nested golden-section searches).
    Joint,
}

/// One row of the variants table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Variant {
    /// What is held fixed.
    pub constraint: DriveConstraint,
    /// What is maximised.
    pub metric: DeflectionMetric,
    /// How.
    pub search: Search,
    /// Optimal PZT thickness, m.
    pub thickness: f64,
    /// Optimal PZT radius, m.
    pub radius: f64,
    /// The thickness is on an end of its range.
    pub thickness_at_bound: bool,
    /// The radius is on an end of its range.
    pub radius_at_bound: bool,
    /// Metric at the optimum / metric of the device's own PZT, same constraint.
    pub gain: f64,
    /// Metric at the optimum at the constraint's drive (m or m³).
    pub value: f64,
}

pub(super) const CONSTRAINTS: [DriveConstraint; 2] =
    [DriveConstraint::FixedField, DriveConstraint::FixedVoltage];
pub(super) const METRICS: [DeflectionMetric; 2] =
    [DeflectionMetric::Centre, DeflectionMetric::SweptVolume];

/// Runs the PZT-sizing study.
pub fn compute(ctx: &Context<'_>, spec: &PztSizingSpec) -> Result<PztSizingResult, StudyError> {
    let f = &ctx.experiment.file;
    let device = ctx.device()?;
    let rd = device.diaphragm.radius;
    if spec.radius_mm.to * MM >= rd {
        return Err(ctx.analysis_error(format!(
            "pzt_sizing.radius_mm.to = {} mm must be below the diaphragm radius {} mm",
            spec.radius_mm.to,
            rd / MM
        )));
    }
    let actual = (device.piezo.thickness, device.piezo.radius);
    let searcher = Searcher {
        model: SizingModel {
            device: device.clone(),
            nodes: f.grid.diaphragm_nodes,
            poisson_ratio: None,
        },
        spec,
        thicknesses: spec.thickness_um.values().iter().map(|t| t * UM).collect(),
        radii: spec.radius_mm.values().iter().map(|r| r * MM).collect(),
        scan_t: scan(&spec.thickness_um, spec.scan_points, UM),
        scan_r: scan(&spec.radius_mm, spec.scan_points, MM),
        t_tol: spec.thickness_tolerance_um * UM,
        r_tol: spec.radius_tolerance_mm * MM,
    };
    let s = &searcher;
    let sweeps = Sweeps::run(ctx, s, actual)?;
    let variants = sweeps.variants(ctx, s, actual)?;
    ctx.check_cancelled()?;
    let headline_search = match spec.headline_search {
        SizingSearch::OneAtATime => Search::Pair,
        SizingSearch::Joint => Search::Joint,
    };
    let headline = variants
        .iter()
        .find(|v| {
            v.constraint == spec.headline_constraint
                && v.metric == spec.headline_metric
                && v.search == headline_search
        })
        .copied()
        .ok_or_else(|| ctx.analysis_error("a PZT-sizing variant is missing"))?;
    let sensitivity = sensitivity(ctx, s, actual, &device)?;
    let centre_volume_mismatch = sweeps.centre_volume_mismatch(s);
    Ok(PztSizingResult {
        device_name: device.name.clone(),
        diaphragm: (device.diaphragm.radius, device.diaphragm.thickness),
        actual,
        actual_response: sweeps.actual_response,
        thicknesses: searcher.thicknesses.clone(),
        radii: searcher.radii.clone(),
        at_actual_radius: sweeps.at_actual_r,
        at_actual_thickness: sweeps.at_actual_t,
        ridge_centre: sweeps.ridge_centre,
        ridge_volume: sweeps.ridge_volume,
        thickness_ridge: sweeps.t_ridge,
        variants,
        headline,
        sensitivity,
        centre_volume_mismatch,
    })
}

/// The sweeps at the device's own dimensions and the ridges of the 2-D objective.
struct Sweeps {
    at_actual_r: Vec<StaticResponse>,
    at_actual_t: Vec<StaticResponse>,
    ridge_centre: Vec<Optimum>,
    ridge_volume: Vec<Optimum>,
    t_ridge: Vec<[Optimum; 2]>,
    actual_response: StaticResponse,
}

impl Sweeps {
    fn run(ctx: &Context<'_>, s: &Searcher<'_>, actual: (f64, f64)) -> Result<Sweeps, StudyError> {
        // Sweeps at the device's own dimensions (per volt).
        let at_actual_r = par_map(ctx, &s.thicknesses, |&t| {
            s.model
                .per_volt(t, actual.1)
                .map_err(|e| ctx.model_error(e))
        })?;
        let at_actual_t = par_map(ctx, &s.radii, |&r| {
            s.model
                .per_volt(actual.0, r)
                .map_err(|e| ctx.model_error(e))
        })?;
        // Profiles: best R_p at each t_p (per metric), best t_p at each R_p (fixed field).
        let ridge_centre = s.radius_profile(ctx, DeflectionMetric::Centre)?;
        let ridge_volume = s.radius_profile(ctx, DeflectionMetric::SweptVolume)?;
        let headline_c = s.spec.headline_constraint;
        let t_ridge = par_map(ctx, &s.radii, |&r| {
            let best = |m| {
                s.best_thickness(r, headline_c, m)
                    .map_err(|e| ctx.model_error(e))
            };
            Ok([best(METRICS[0])?, best(METRICS[1])?])
        })?;
        let actual_response = s
            .model
            .per_volt(actual.0, actual.1)
            .map_err(|e| ctx.model_error(e))?;
        Ok(Sweeps {
            at_actual_r,
            at_actual_t,
            ridge_centre,
            ridge_volume,
            t_ridge,
            actual_response,
        })
    }

    /// Every variant, refined, and the one-at-a-time pairs.
    fn variants(
        &self,
        ctx: &Context<'_>,
        s: &Searcher<'_>,
        actual: (f64, f64),
    ) -> Result<Vec<Variant>, StudyError> {
        let mut jobs = vec![];
        for c in CONSTRAINTS {
            for m in METRICS {
                for search in [Search::ThicknessOnly, Search::RadiusOnly, Search::Joint] {
                    jobs.push((c, m, search));
                }
            }
        }
        let refined = par_map(ctx, &jobs, |&(c, m, search)| {
            self.refine(s, actual, (c, m, search))
                .map_err(|e| ctx.model_error(e))
        })?;
        let mut variants = vec![];
        for (&job, (t, r)) in jobs.iter().zip(&refined) {
            let v = self.variant(s, actual, job, (t.x, t.at_bound), (r.x, r.at_bound));
            variants.push(v.map_err(|e| ctx.model_error(e))?);
        }
        let pairs = self.pairs(ctx, s, actual, &variants)?;
        variants.extend(pairs);
        Ok(variants)
    }

    /// The variant with PZT (t_p, R_p), each with whether it is on its range's end: its
    /// value at the constraint's drive and its gain over the device's own PZT.
    fn variant(
        &self,
        s: &Searcher<'_>,
        actual: (f64, f64),
        (c, m, search): (DriveConstraint, DeflectionMetric, Search),
        (thickness, thickness_at_bound): (f64, bool),
        (radius, radius_at_bound): (f64, bool),
    ) -> Result<Variant, ModelError> {
        let value = voltage(s.spec, c, thickness) * s.model.per_volt(thickness, radius)?.metric(m);
        let base = voltage(s.spec, c, actual.0) * self.actual_response.metric(m);
        Ok(Variant {
            constraint: c,
            metric: m,
            search,
            thickness,
            radius,
            thickness_at_bound,
            radius_at_bound,
            gain: value / base,
            value,
        })
    }

    /// One variant's optimum (t_p and R_p).
    fn refine(
        &self,
        s: &Searcher<'_>,
        actual: (f64, f64),
        (c, m, search): (DriveConstraint, DeflectionMetric, Search),
    ) -> Result<(Optimum, Optimum), ModelError> {
        match search {
            Search::ThicknessOnly => s.best_thickness(actual.1, c, m).map(|t| {
                let r = Optimum {
                    x: actual.1,
                    value: t.value,
                    at_bound: false,
                };
                (t, r)
            }),
            Search::RadiusOnly => s.best_radius(actual.0, m).map(|r| {
                let t = Optimum {
                    x: actual.0,
                    value: r.value,
                    at_bound: false,
                };
                (t, r)
            }),
            Search::Joint | Search::Pair => {
                let ridge = match m {
                    DeflectionMetric::Centre => &self.ridge_centre,
                    DeflectionMetric::SweptVolume => &self.ridge_volume,
                };
                let profile: Vec<f64> = s
                    .thicknesses
                    .iter()
                    .zip(ridge)
                    .map(|(&t, o)| voltage(s.spec, c, t) * o.value)
                    .collect();
                s.joint(&s.thicknesses, &profile, c, m)
            }
        }
    }

    /// The one-at-a-time pairs: each dimension's 1-D optimum, evaluated together.
    fn pairs(
        &self,
        ctx: &Context<'_>,
        s: &Searcher<'_>,
        actual: (f64, f64),
        variants: &[Variant],
    ) -> Result<Vec<Variant>, StudyError> {
        let mut pairs = vec![];
        for c in CONSTRAINTS {
            for m in METRICS {
                let find = |search| {
                    variants
                        .iter()
                        .find(|v| v.constraint == c && v.metric == m && v.search == search)
                        .copied()
                };
                let (Some(t1), Some(r1)) = (find(Search::ThicknessOnly), find(Search::RadiusOnly))
                else {
                    continue;
                };
                let v = self.variant(
                    s,
                    actual,
                    (c, m, Search::Pair),
                    (t1.thickness, t1.thickness_at_bound),
                    (r1.radius, r1.radius_at_bound),
                );
                pairs.push(v.map_err(|e| ctx.model_error(e))?);
            }
        }
        Ok(pairs)
    }

    /// Centre vs volume at fixed R_p: the normalised curves should coincide.
    fn centre_volume_mismatch(&self, s: &Searcher<'_>) -> f64 {
        let norm = |ys: Vec<f64>| -> Vec<f64> {
            let m = ys.iter().cloned().fold(f64::MIN, f64::max);
            ys.into_iter().map(|y| y / m).collect()
        };
        let field_v = |t: f64| voltage(s.spec, DriveConstraint::FixedField, t);
        let at_field = |metric: DeflectionMetric| -> Vec<f64> {
            s.thicknesses
                .iter()
                .zip(&self.at_actual_r)
                .map(|(&t, r)| field_v(t) * r.metric(metric))
                .collect()
        };
        let c_norm = norm(at_field(DeflectionMetric::Centre));
        let v_norm = norm(at_field(DeflectionMetric::SweptVolume));
        c_norm
            .iter()
            .zip(&v_norm)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    }
}

/// Sensitivity of the headline to the grid and to the effective Poisson ratio.
fn sensitivity(
    ctx: &Context<'_>,
    s: &Searcher<'_>,
    actual: (f64, f64),
    device: &Device,
) -> Result<Vec<SensitivityRow>, StudyError> {
    let spec = s.spec;
    let study_nodes = ctx.experiment.file.grid.diaphragm_nodes;
    let mut cases: Vec<(SensitivityCase, SizingModel)> = vec![];
    for &n in &spec.sensitivity_nodes {
        cases.push((
            SensitivityCase::Grid {
                nodes: n,
                study_nodes,
            },
            SizingModel {
                nodes: n,
                ..s.model.clone()
            },
        ));
    }
    let own_nu = device.laminate().effective_poisson_ratio();
    for &nu in &spec.sensitivity_poisson_ratios {
        cases.push((
            SensitivityCase::PoissonRatio {
                poisson_ratio: nu,
                model: own_nu,
            },
            SizingModel {
                poisson_ratio: Some(nu),
                ..s.model.clone()
            },
        ));
    }
    let found = par_map(ctx, &cases, |(_, model)| {
        let alt = Searcher {
            model: model.clone(),
            spec,
            thicknesses: s.thicknesses.clone(),
            radii: s.radii.clone(),
            scan_t: s.scan_t.clone(),
            scan_r: s.scan_r.clone(),
            t_tol: s.t_tol,
            r_tol: s.r_tol,
        };
        headline_of(&alt, actual).map_err(|e| ctx.model_error(e))
    })?;
    Ok(cases.into_iter().map(|(c, _)| c).zip(found).collect())
}
