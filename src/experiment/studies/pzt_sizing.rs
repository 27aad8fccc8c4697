//! Study kind `pzt_sizing`: the PZT thickness and radius that give the Crook et al.
//! diaphragm its greatest static deflection (paper, "Model Validation":
//! t_p = 126 ± 0.5 µm, R_p = 10.9 ± 0.5 mm).
//!
//! The deflection is the plate solver's static solution under the PZT voltage alone
//! ([`Plate::static_deflection`] with no pressure: DC, no cavity). The paper leaves two
//! things open, and both move the answer, so every combination is computed:
//!
//! * **what is held fixed.** At a fixed *voltage* a thinner PZT sees a larger field
//!   V/t_p; its force E_p·d31·V stays finite as t_p → 0 while the stiffening vanishes,
//!   so the thinnest PZT wins and there is no interior optimum. At a fixed *field* —
//!   what actually limits a PZT, which depoles above a coercive field — the moment
//!   grows with t_p until the added rigidity wins: an interior optimum.
//! * **which deflection counts**: the centre deflection w(0) or the swept volume ∫w dA
//!   (the volume displacement that the paper's "Actuator Design" section says sets the
//!   jet's net flux).
//!
//! Each is optimised one dimension at a time (t_p at the device's R_p, R_p at its t_p)
//! and jointly (nested golden-section searches), every optimum refined by
//! golden-section search from the bracket of a coarse sweep, not read off a grid.
//!
//! Two exact facts of the continuum plate halve the work and serve as checks:
//! * at a given t_p both constraints apply the same voltage up to a constant factor, so
//!   the best R_p at given t_p does not depend on the constraint;
//! * at a given R_p the unloaded inner disk bends into a paraboloid and the bare annulus's
//!   shape is fixed by the slope at R_p alone, so w(0) and ∫w dA are both proportional to
//!   that slope and their best t_p coincide (the report gives the discrete difference).

use super::common::{par_map, sig};
use crate::analysis::search::{bracket_max, golden_max};
use crate::error::ModelError;
use crate::experiment::spec::{DeflectionMetric, DriveConstraint, PztSizingSpec, SizingSearch};
use crate::experiment::{Context, StudyError, StudyOutput};
use crate::figure::{Axis, Figure, Marker, Panel, Series};
use crate::model::device::Device;
use crate::model::plate::Plate;
use crate::output::results::Quantity;
use std::fmt::Write;

const UM: f64 = 1e-6;
const MM: f64 = 1e-3;

/// Static response of the plate to 1 V on the PZT.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticResponse {
    /// Centre deflection w(0), m/V.
    pub centre: f64,
    /// Swept volume ∫w dA, m³/V.
    pub swept_volume: f64,
}

impl StaticResponse {
    /// The chosen metric.
    pub fn metric(&self, metric: DeflectionMetric) -> f64 {
        match metric {
            DeflectionMetric::Centre => self.centre,
            DeflectionMetric::SweptVolume => self.swept_volume,
        }
    }
}

/// The device whose PZT is resized, on a plate grid, with an optional effective
/// Poisson ratio replacing the laminate's own (sensitivity only).
#[derive(Debug, Clone)]
pub struct SizingModel {
    /// The device (its PZT thickness and radius are overridden per evaluation).
    pub device: Device,
    /// Plate nodes N_d.
    pub nodes: usize,
    /// Effective Poisson ratio of the laminate, replacing D₁₂/D₁₁ (None: the model's).
    pub poisson_ratio: Option<f64>,
}

impl SizingModel {
    /// Static response to 1 V of a PZT of `thickness` and `radius` (m).
    pub fn per_volt(&self, thickness: f64, radius: f64) -> Result<StaticResponse, ModelError> {
        let mut d = self.device.clone();
        d.piezo.thickness = thickness;
        d.piezo.radius = radius;
        d.validate()?;
        let mut spec = d.plate_spec(self.nodes);
        if let Some(nu) = self.poisson_ratio {
            // Eq. 4 holds ν_e only in its 1/(1 − ν_e²) factor.
            let own = spec.inner.poisson_ratio;
            spec.inner.rigidity *= (1.0 - own * own) / (1.0 - nu * nu);
            spec.inner.poisson_ratio = nu;
        }
        let plate = Plate::new(spec)?;
        let w = plate.static_deflection(0.0, 1.0)?;
        Ok(StaticResponse {
            centre: w[0],
            swept_volume: plate.swept_volume(&w),
        })
    }
}

/// The drive voltage of a constraint at PZT thickness `thickness` (m), V.
pub fn voltage(spec: &PztSizingSpec, constraint: DriveConstraint, thickness: f64) -> f64 {
    match constraint {
        DriveConstraint::FixedField => spec.field_v_per_um / UM * thickness,
        DriveConstraint::FixedVoltage => spec.voltage_v,
    }
}

/// A refined maximum of a one-dimensional search.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Optimum {
    x: f64,
    value: f64,
    /// The maximum sits on an end of the searched range (no interior optimum).
    at_bound: bool,
}

/// Brackets the largest sampled value and refines it by golden section to `tol`.
fn maximise(
    xs: &[f64],
    ys: &[f64],
    tol: f64,
    f: impl FnMut(f64) -> Result<f64, ModelError>,
) -> Result<Optimum, ModelError> {
    let (i, lo, hi) = bracket_max(xs, ys).ok_or_else(|| ModelError::InvalidParameter {
        name: "pzt_sizing_sweep",
        value: f64::NAN,
        allowed: "a sweep with at least one finite deflection".into(),
    })?;
    let (x, value) = golden_max(f, lo, hi, tol)?;
    let end = i == 0 || i == xs.len() - 1;
    Ok(if end && ys[i] >= value {
        Optimum {
            x: xs[i],
            value: ys[i],
            at_bound: true,
        }
    } else {
        Optimum {
            x,
            value,
            at_bound: end && (x - xs[i]).abs() <= 2.0 * tol,
        }
    })
}

/// `points` values over a range's span, scaled to SI.
fn scan(range: &crate::experiment::spec::RangeSpec, points: usize, unit: f64) -> Vec<f64> {
    crate::experiment::spec::RangeSpec { points, ..*range }
        .values()
        .iter()
        .map(|x| x * unit)
        .collect()
}

/// Everything a search needs.
struct Searcher<'a> {
    model: SizingModel,
    spec: &'a PztSizingSpec,
    /// The plotted sweeps, m.
    thicknesses: Vec<f64>,
    radii: Vec<f64>,
    /// The coarse scans that bracket each inner search, m.
    scan_t: Vec<f64>,
    scan_r: Vec<f64>,
    t_tol: f64,
    r_tol: f64,
}

impl Searcher<'_> {
    /// Best R_p at thickness `tp` for a metric, per volt (independent of the constraint).
    fn best_radius(&self, tp: f64, metric: DeflectionMetric) -> Result<Optimum, ModelError> {
        let ys = self
            .scan_r
            .iter()
            .map(|&r| Ok(self.model.per_volt(tp, r)?.metric(metric)))
            .collect::<Result<Vec<f64>, ModelError>>()?;
        maximise(&self.scan_r, &ys, self.r_tol, |r| {
            Ok(self.model.per_volt(tp, r)?.metric(metric))
        })
    }

    /// Best t_p at radius `rp` under a constraint (value in the metric's unit at the
    /// constraint's voltage).
    fn best_thickness(
        &self,
        rp: f64,
        constraint: DriveConstraint,
        metric: DeflectionMetric,
    ) -> Result<Optimum, ModelError> {
        let f = |t: f64| -> Result<f64, ModelError> {
            Ok(voltage(self.spec, constraint, t) * self.model.per_volt(t, rp)?.metric(metric))
        };
        let ys = self
            .scan_t
            .iter()
            .map(|&t| f(t))
            .collect::<Result<Vec<f64>, ModelError>>()?;
        maximise(&self.scan_t, &ys, self.t_tol, f)
    }

    /// Joint optimum: golden section over t_p of the best over R_p, from the bracket of
    /// `profile` (the best over R_p) sampled at thicknesses `ts`.
    fn joint(
        &self,
        ts: &[f64],
        profile: &[f64],
        constraint: DriveConstraint,
        metric: DeflectionMetric,
    ) -> Result<(Optimum, Optimum), ModelError> {
        let t = maximise(ts, profile, self.t_tol, |t| {
            Ok(voltage(self.spec, constraint, t) * self.best_radius(t, metric)?.value)
        })?;
        let r = self.best_radius(t.x, metric)?;
        Ok((t, r))
    }

    /// Max over R_p at every thickness of the sweep, per volt, for a metric.
    fn radius_profile(
        &self,
        ctx: &Context<'_>,
        metric: DeflectionMetric,
    ) -> Result<Vec<Optimum>, StudyError> {
        par_map(ctx, &self.thicknesses, |&t| {
            self.best_radius(t, metric).map_err(|e| ctx.model_error(e))
        })
    }
}

/// An optimal dimension (m) and whether it lies on an end of the searched range.
type Located = (f64, bool);

/// How a variant was searched.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Search {
    ThicknessOnly,
    RadiusOnly,
    Pair,
    Joint,
}

impl Search {
    fn label(self, actual_t_um: f64, actual_r_mm: f64) -> String {
        match self {
            Search::ThicknessOnly => format!("t_p only (R_p = {} mm)", sig(actual_r_mm, 3)),
            Search::RadiusOnly => format!("R_p only (t_p = {} µm)", sig(actual_t_um, 3)),
            Search::Pair => "one at a time (both 1-D optima)".into(),
            Search::Joint => "joint (2-D)".into(),
        }
    }
}

/// One row of the variants table.
#[derive(Debug, Clone, Copy)]
struct Variant {
    constraint: DriveConstraint,
    metric: DeflectionMetric,
    search: Search,
    thickness: f64,
    radius: f64,
    thickness_at_bound: bool,
    radius_at_bound: bool,
    /// Metric at the optimum / metric of the device's own PZT, same constraint.
    gain: f64,
    /// Metric at the optimum at the constraint's drive (m or m³).
    value: f64,
}

fn constraint_name(c: DriveConstraint) -> &'static str {
    match c {
        DriveConstraint::FixedField => "fixed field",
        DriveConstraint::FixedVoltage => "fixed voltage",
    }
}

fn metric_name(m: DeflectionMetric) -> &'static str {
    match m {
        DeflectionMetric::Centre => "centre deflection",
        DeflectionMetric::SweptVolume => "swept volume",
    }
}

const CONSTRAINTS: [DriveConstraint; 2] =
    [DriveConstraint::FixedField, DriveConstraint::FixedVoltage];
const METRICS: [DeflectionMetric; 2] = [DeflectionMetric::Centre, DeflectionMetric::SweptVolume];

/// The headline (t_p, R_p) for a model: recomputed for the sensitivity rows.
fn headline_of(s: &Searcher<'_>, actual: (f64, f64)) -> Result<(Located, Located), ModelError> {
    let spec = s.spec;
    let (c, m) = (spec.headline_constraint, spec.headline_metric);
    match spec.headline_search {
        SizingSearch::OneAtATime => {
            let t = s.best_thickness(actual.1, c, m)?;
            let r = s.best_radius(actual.0, m)?;
            Ok(((t.x, t.at_bound), (r.x, r.at_bound)))
        }
        SizingSearch::Joint => {
            let profile = s
                .scan_t
                .iter()
                .map(|&t| Ok(voltage(spec, c, t) * s.best_radius(t, m)?.value))
                .collect::<Result<Vec<f64>, ModelError>>()?;
            let (t, r) = s.joint(&s.scan_t, &profile, c, m)?;
            Ok(((t.x, t.at_bound), (r.x, r.at_bound)))
        }
    }
}

/// Runs the study.
pub fn run(ctx: &Context<'_>) -> Result<StudyOutput, StudyError> {
    let f = &ctx.experiment.file;
    let spec = f
        .pzt_sizing
        .as_ref()
        .ok_or_else(|| ctx.analysis_error("missing [pzt_sizing] table"))?;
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
    let nt = s.thicknesses.len() as u64;
    let nr = s.radii.len() as u64;
    let sensitivities =
        (spec.sensitivity_nodes.len() + spec.sensitivity_poisson_ratios.len()) as u64;
    ctx.progress.set_total(3 * nt + 2 * nr + 12 + sensitivities);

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
    let headline_c = spec.headline_constraint;
    let t_ridge = par_map(ctx, &s.radii, |&r| {
        METRICS
            .iter()
            .map(|&m| s.best_thickness(r, headline_c, m))
            .collect::<Result<Vec<Optimum>, ModelError>>()
            .map_err(|e| ctx.model_error(e))
    })?;
    let actual_response = s
        .model
        .per_volt(actual.0, actual.1)
        .map_err(|e| ctx.model_error(e))?;

    // Every variant, refined.
    let mut jobs = vec![];
    for c in CONSTRAINTS {
        for m in METRICS {
            for search in [Search::ThicknessOnly, Search::RadiusOnly, Search::Joint] {
                jobs.push((c, m, search));
            }
        }
    }
    let refined = par_map(ctx, &jobs, |&(c, m, search)| {
        let out = match search {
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
                    DeflectionMetric::Centre => &ridge_centre,
                    DeflectionMetric::SweptVolume => &ridge_volume,
                };
                let profile: Vec<f64> = s
                    .thicknesses
                    .iter()
                    .zip(ridge)
                    .map(|(&t, o)| voltage(spec, c, t) * o.value)
                    .collect();
                s.joint(&s.thicknesses, &profile, c, m)
            }
        };
        out.map_err(|e| ctx.model_error(e))
    })?;
    let mut variants = vec![];
    for (&(c, m, search), (t, r)) in jobs.iter().zip(&refined) {
        let value = voltage(spec, c, t.x)
            * s.model
                .per_volt(t.x, r.x)
                .map_err(|e| ctx.model_error(e))?
                .metric(m);
        let base = voltage(spec, c, actual.0) * actual_response.metric(m);
        variants.push(Variant {
            constraint: c,
            metric: m,
            search,
            thickness: t.x,
            radius: r.x,
            thickness_at_bound: t.at_bound,
            radius_at_bound: r.at_bound,
            gain: value / base,
            value,
        });
    }
    // The one-at-a-time pairs: each dimension's 1-D optimum, evaluated together.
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
            let value = voltage(spec, c, t1.thickness)
                * s.model
                    .per_volt(t1.thickness, r1.radius)
                    .map_err(|e| ctx.model_error(e))?
                    .metric(m);
            let base = voltage(spec, c, actual.0) * actual_response.metric(m);
            variants.push(Variant {
                constraint: c,
                metric: m,
                search: Search::Pair,
                thickness: t1.thickness,
                radius: r1.radius,
                thickness_at_bound: t1.thickness_at_bound,
                radius_at_bound: r1.radius_at_bound,
                gain: value / base,
                value,
            });
        }
    }
    ctx.check_cancelled()?;
    let find =
        |c: DriveConstraint, m: DeflectionMetric, search: Search| -> Result<Variant, StudyError> {
            variants
                .iter()
                .find(|v| v.constraint == c && v.metric == m && v.search == search)
                .copied()
                .ok_or_else(|| ctx.analysis_error("a PZT-sizing variant is missing"))
        };
    let headline_search = match spec.headline_search {
        SizingSearch::OneAtATime => Search::Pair,
        SizingSearch::Joint => Search::Joint,
    };
    let headline = find(
        spec.headline_constraint,
        spec.headline_metric,
        headline_search,
    )?;

    // Sensitivity of the headline to the grid and to the effective Poisson ratio.
    let mut sens_cases: Vec<(String, SizingModel)> = vec![];
    for &n in &spec.sensitivity_nodes {
        sens_cases.push((
            format!("plate grid N_d = {n} (study: {})", f.grid.diaphragm_nodes),
            SizingModel {
                nodes: n,
                ..s.model.clone()
            },
        ));
    }
    let own_nu = device.laminate().effective_poisson_ratio();
    for &nu in &spec.sensitivity_poisson_ratios {
        sens_cases.push((
            format!(
                "laminate ν_e = {} (model: D12/D11 = {})",
                sig(nu, 3),
                sig(own_nu, 4)
            ),
            SizingModel {
                poisson_ratio: Some(nu),
                ..s.model.clone()
            },
        ));
    }
    let sens = par_map(ctx, &sens_cases, |(_, model)| {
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

    // Centre vs volume at fixed R_p: the normalised curves should coincide.
    let norm = |ys: Vec<f64>| -> Vec<f64> {
        let m = ys.iter().cloned().fold(f64::MIN, f64::max);
        ys.into_iter().map(|y| y / m).collect()
    };
    let field_v = |t: f64| voltage(spec, DriveConstraint::FixedField, t);
    let c_norm = norm(
        s.thicknesses
            .iter()
            .zip(&at_actual_r)
            .map(|(&t, r)| field_v(t) * r.centre)
            .collect(),
    );
    let v_norm = norm(
        s.thicknesses
            .iter()
            .zip(&at_actual_r)
            .map(|(&t, r)| field_v(t) * r.swept_volume)
            .collect(),
    );
    let centre_volume_mismatch = c_norm
        .iter()
        .zip(&v_norm)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);

    let figures = figures(
        ctx,
        spec,
        s,
        actual,
        &at_actual_r,
        &at_actual_t,
        &ridge_centre,
        &ridge_volume,
        &t_ridge,
        &variants,
        &headline,
    );

    let id = &f.id;
    let get = |c, m, search| find(c, m, search);
    let ff = DriveConstraint::FixedField;
    let t1 = get(ff, DeflectionMetric::SweptVolume, Search::ThicknessOnly)?;
    let rc = get(ff, DeflectionMetric::Centre, Search::RadiusOnly)?;
    let rv = get(ff, DeflectionMetric::SweptVolume, Search::RadiusOnly)?;
    let jc = get(ff, DeflectionMetric::Centre, Search::Joint)?;
    let jv = get(ff, DeflectionMetric::SweptVolume, Search::Joint)?;
    let quantities = vec![
        Quantity::new(
            format!("{id}.optimal_thickness_um"),
            headline.thickness / UM,
            "µm",
        ),
        Quantity::new(
            format!("{id}.optimal_radius_mm"),
            headline.radius / MM,
            "mm",
        ),
        Quantity::new(format!("{id}.optimum_gain"), headline.gain, "-"),
        Quantity::new(
            format!("{id}.thickness_at_actual_radius_um"),
            t1.thickness / UM,
            "µm",
        ),
        Quantity::new(
            format!("{id}.radius_at_actual_thickness_centre_mm"),
            rc.radius / MM,
            "mm",
        ),
        Quantity::new(
            format!("{id}.radius_at_actual_thickness_volume_mm"),
            rv.radius / MM,
            "mm",
        ),
        Quantity::new(
            format!("{id}.joint_centre_thickness_um"),
            jc.thickness / UM,
            "µm",
        ),
        Quantity::new(format!("{id}.joint_centre_radius_mm"), jc.radius / MM, "mm"),
        Quantity::new(
            format!("{id}.joint_volume_thickness_um"),
            jv.thickness / UM,
            "µm",
        ),
        Quantity::new(format!("{id}.joint_volume_radius_mm"), jv.radius / MM, "mm"),
        Quantity::new(
            format!("{id}.centre_volume_curve_mismatch"),
            centre_volume_mismatch,
            "-",
        ),
    ];

    let mut warnings = vec![];
    if headline.thickness_at_bound || headline.radius_at_bound {
        warnings.push(format!(
            "the headline PZT optimum lies on the end of the searched range (t_p {} µm, R_p {} mm): widen pzt_sizing.thickness_um / radius_mm",
            sig(headline.thickness / UM, 4),
            sig(headline.radius / MM, 4)
        ));
    }
    let report = report(
        ctx,
        spec,
        &device,
        actual,
        actual_response,
        &variants,
        &headline,
        &sens_cases
            .iter()
            .map(|(n, _)| n.clone())
            .collect::<Vec<_>>(),
        &sens,
        centre_volume_mismatch,
    );
    Ok(StudyOutput {
        figures,
        quantities,
        report,
        warnings,
    })
}

#[allow(clippy::too_many_arguments)]
fn figures(
    ctx: &Context<'_>,
    spec: &PztSizingSpec,
    s: &Searcher<'_>,
    actual: (f64, f64),
    at_actual_r: &[StaticResponse],
    at_actual_t: &[StaticResponse],
    ridge_centre: &[Optimum],
    ridge_volume: &[Optimum],
    t_ridge: &[Vec<Optimum>],
    variants: &[Variant],
    headline: &Variant,
) -> Vec<Figure> {
    let f = &ctx.experiment.file;
    let normalised = |xs: &[f64], ys: Vec<f64>, scale: f64| -> Vec<[f64; 2]> {
        let m = ys.iter().cloned().fold(f64::MIN, f64::max);
        xs.iter().zip(ys).map(|(x, y)| [x * scale, y / m]).collect()
    };
    let ff = DriveConstraint::FixedField;
    let fv = DriveConstraint::FixedVoltage;
    let (t_um, r_mm) = (actual.0 / UM, actual.1 / MM);
    let ts = &s.thicknesses;
    let rs = &s.radii;
    let volt = |c, t: f64| voltage(spec, c, t);

    let paper_t = Marker::vband_around(126.0, 0.5, "paper optimum 126 ± 0.5 µm").with_color(4);
    let paper_r = Marker::vband_around(10.9, 0.5, "paper optimum 10.9 ± 0.5 mm").with_color(4);
    let point_label = format!(
        "headline: {}, {}, {}",
        constraint_name(headline.constraint),
        metric_name(headline.metric),
        match spec.headline_search {
            SizingSearch::Joint => "joint",
            SizingSearch::OneAtATime => "one at a time",
        }
    );
    let panel_t = Panel::new(
        format!(
            "a) vs PZT thickness (R_d = {} mm, t_d = {} µm)",
            sig(f_rd(s), 3),
            sig(s.model.device.diaphragm.thickness / UM, 3)
        ),
        Axis::linear("PZT thickness t_p (µm)"),
        // Headroom above the curves keeps the legend off the data.
        Axis::linear("deflection / its maximum (-)").with_range(0.0, 1.9),
    )
    .with_series(
        Series::line(
            format!(
                "fixed field, R_p = {} mm (centre = swept volume)",
                sig(r_mm, 3)
            ),
            normalised(
                ts,
                ts.iter()
                    .zip(at_actual_r)
                    .map(|(&t, r)| volt(ff, t) * r.swept_volume)
                    .collect(),
                1.0 / UM,
            ),
        )
        .with_color(0),
    )
    .with_series(
        Series::dashed(
            format!(
                "fixed voltage, R_p = {} mm (centre = swept volume)",
                sig(r_mm, 3)
            ),
            normalised(
                ts,
                ts.iter()
                    .zip(at_actual_r)
                    .map(|(&t, r)| volt(fv, t) * r.swept_volume)
                    .collect(),
                1.0 / UM,
            ),
        )
        .with_color(1),
    )
    .with_series(
        Series::line(
            "fixed field, best R_p at each t_p: swept volume",
            normalised(
                ts,
                ts.iter()
                    .zip(ridge_volume)
                    .map(|(&t, o)| volt(ff, t) * o.value)
                    .collect(),
                1.0 / UM,
            ),
        )
        .with_color(2),
    )
    .with_series(
        Series::dashed(
            "fixed field, best R_p at each t_p: centre deflection",
            normalised(
                ts,
                ts.iter()
                    .zip(ridge_centre)
                    .map(|(&t, o)| volt(ff, t) * o.value)
                    .collect(),
                1.0 / UM,
            ),
        )
        .with_color(3),
    )
    .with_marker(paper_t.clone())
    .with_marker(Marker::vline(
        t_um,
        format!("actual PZT {} µm", sig(t_um, 3)),
    ))
    .with_marker(
        Marker::point(
            headline.thickness / UM,
            1.0,
            format!("{point_label}: {} µm", sig(headline.thickness / UM, 4)),
        )
        .with_color(6),
    );

    let panel_r = Panel::new(
        "b) vs PZT radius",
        Axis::linear("PZT radius R_p (mm)"),
        Axis::linear("deflection / its maximum (-)").with_range(0.0, 1.9),
    )
    .with_series(
        Series::line(
            format!(
                "t_p = {} µm: swept volume (either constraint)",
                sig(t_um, 3)
            ),
            normalised(
                rs,
                at_actual_t.iter().map(|r| r.swept_volume).collect(),
                1.0 / MM,
            ),
        )
        .with_color(0),
    )
    .with_series(
        Series::dashed(
            format!(
                "t_p = {} µm: centre deflection (either constraint)",
                sig(t_um, 3)
            ),
            normalised(rs, at_actual_t.iter().map(|r| r.centre).collect(), 1.0 / MM),
        )
        .with_color(1),
    )
    .with_series(
        Series::line(
            format!(
                "{}, best t_p at each R_p: swept volume",
                constraint_name(spec.headline_constraint)
            ),
            normalised(rs, t_ridge.iter().map(|o| o[1].value).collect(), 1.0 / MM),
        )
        .with_color(2),
    )
    .with_series(
        Series::dashed(
            format!(
                "{}, best t_p at each R_p: centre deflection",
                constraint_name(spec.headline_constraint)
            ),
            normalised(rs, t_ridge.iter().map(|o| o[0].value).collect(), 1.0 / MM),
        )
        .with_color(3),
    )
    .with_marker(paper_r.clone())
    .with_marker(Marker::vline(
        r_mm,
        format!("actual PZT {} mm", sig(r_mm, 3)),
    ))
    .with_marker(
        Marker::point(
            headline.radius / MM,
            1.0,
            format!("{point_label}: {} mm", sig(headline.radius / MM, 4)),
        )
        .with_color(6),
    );
    let main = Figure::grid(
        f.id.clone(),
        format!("{} (static, N_d = {})", f.title, f.grid.diaphragm_nodes),
        (2, 1),
        vec![panel_t, panel_r],
    );

    // The two ridges of the 2-D objective meet at the joint optimum.
    let find = |c: DriveConstraint, m: DeflectionMetric| {
        variants
            .iter()
            .find(|v| v.constraint == c && v.metric == m && v.search == Search::Joint)
    };
    let mut ridge = Panel::new(
        "",
        Axis::linear("PZT thickness t_p (µm)"),
        Axis::linear("PZT radius R_p (mm)"),
    )
    .with_series(
        Series::line(
            "best R_p at each t_p: swept volume",
            ts.iter()
                .zip(ridge_volume)
                .map(|(&t, o)| [t / UM, o.x / MM]),
        )
        .with_color(0),
    )
    .with_series(
        Series::dashed(
            "best R_p at each t_p: centre deflection",
            ts.iter()
                .zip(ridge_centre)
                .map(|(&t, o)| [t / UM, o.x / MM]),
        )
        .with_color(1),
    )
    .with_series(
        Series::line(
            format!(
                "best t_p at each R_p ({}; centre and swept volume alike)",
                constraint_name(spec.headline_constraint)
            ),
            rs.iter()
                .zip(t_ridge)
                .filter(|(_, o)| !o[1].at_bound)
                .map(|(&r, o)| [o[1].x / UM, r / MM]),
        )
        .with_color(2),
    )
    .with_marker(Marker::point(126.0, 10.9, "paper optimum (126 µm, 10.9 mm)").with_color(4))
    .with_marker(
        Marker::point(
            t_um,
            r_mm,
            format!("actual PZT ({} µm, {} mm)", sig(t_um, 3), sig(r_mm, 3)),
        )
        .with_color(6),
    );
    for (m, color) in [
        (DeflectionMetric::SweptVolume, 0),
        (DeflectionMetric::Centre, 1),
    ] {
        if let Some(v) = find(spec.headline_constraint, m) {
            ridge = ridge.with_marker(
                Marker::point(
                    v.thickness / UM,
                    v.radius / MM,
                    format!(
                        "joint optimum, {}: ({} µm, {} mm)",
                        metric_name(m),
                        sig(v.thickness / UM, 4),
                        sig(v.radius / MM, 4)
                    ),
                )
                .with_color(color),
            );
        }
    }
    let ridge_fig = Figure::single(
        format!("{}_ridge", f.id),
        format!(
            "PZT sizing: the joint optimum is where the two ridges cross ({})",
            constraint_name(spec.headline_constraint)
        ),
        ridge,
    );
    vec![main, ridge_fig]
}

fn f_rd(s: &Searcher<'_>) -> f64 {
    s.model.device.diaphragm.radius / MM
}

#[allow(clippy::too_many_arguments)]
fn report(
    ctx: &Context<'_>,
    spec: &PztSizingSpec,
    device: &Device,
    actual: (f64, f64),
    actual_response: StaticResponse,
    variants: &[Variant],
    headline: &Variant,
    sens_names: &[String],
    sens: &[(Located, Located)],
    centre_volume_mismatch: f64,
) -> String {
    let f = &ctx.experiment.file;
    let (t_um, r_mm) = (actual.0 / UM, actual.1 / MM);
    let mut r = String::new();
    let v_field = voltage(spec, DriveConstraint::FixedField, actual.0);
    let _ = writeln!(
        r,
        "Static (DC) deflection of the {} diaphragm (R_d = {} mm, t_d = {} µm) under the PZT voltage alone, \
         on N_d = {} plate nodes. At {} V/µm ({} V across the actual {} µm PZT of radius {} mm) the actual PZT \
         deflects the centre by {} µm and sweeps {} mm³.\n",
        device.name,
        sig(device.diaphragm.radius / MM, 3),
        sig(device.diaphragm.thickness / UM, 3),
        f.grid.diaphragm_nodes,
        sig(spec.field_v_per_um, 3),
        sig(v_field, 3),
        sig(t_um, 3),
        sig(r_mm, 3),
        sig(v_field * actual_response.centre / UM, 3),
        sig(v_field * actual_response.swept_volume / (MM * MM * MM), 3),
    );
    let _ = writeln!(
        r,
        "Every variant, each optimum refined by golden-section search (tolerances {} µm, {} mm) from the bracket \
         of the coarse sweep; \"gain\" is the metric at the optimum over the metric of the actual PZT under the \
         same constraint; \"bound\" marks an optimum on the end of the searched range (no interior maximum).\n",
        sig(spec.thickness_tolerance_um, 2),
        sig(spec.radius_tolerance_mm, 2)
    );
    let _ = writeln!(
        r,
        "| constraint | maximised | search | t_p (µm) | R_p (mm) | gain | value at optimum |\n|---|---|---|---|---|---|---|"
    );
    let order = [
        Search::ThicknessOnly,
        Search::RadiusOnly,
        Search::Pair,
        Search::Joint,
    ];
    for c in CONSTRAINTS {
        for m in METRICS {
            for search in order {
                let Some(v) = variants
                    .iter()
                    .find(|v| v.constraint == c && v.metric == m && v.search == search)
                else {
                    continue;
                };
                let bound = |b: bool| if b { " (bound)" } else { "" };
                let value = match m {
                    DeflectionMetric::Centre => format!("w(0) = {} µm", sig(v.value / UM, 4)),
                    DeflectionMetric::SweptVolume => {
                        format!("ΔV = {} mm³", sig(v.value / (MM * MM * MM), 4))
                    }
                };
                let is_headline = v.constraint == headline.constraint
                    && v.metric == headline.metric
                    && v.search == headline.search;
                let _ = writeln!(
                    r,
                    "| {} | {} | {}{} | {}{} | {}{} | {} | {} |",
                    constraint_name(c),
                    metric_name(m),
                    search.label(t_um, r_mm),
                    if is_headline { " — **headline**" } else { "" },
                    sig(v.thickness / UM, 5),
                    bound(v.thickness_at_bound && search != Search::RadiusOnly),
                    sig(v.radius / MM, 5),
                    bound(v.radius_at_bound && search != Search::ThicknessOnly),
                    sig(v.gain, 4),
                    value
                );
            }
        }
    }
    let t_min = spec.thickness_um.from;
    let fixed_voltage_at_bound = variants
        .iter()
        .filter(|v| v.constraint == DriveConstraint::FixedVoltage && v.search != Search::RadiusOnly)
        .all(|v| v.thickness_at_bound);
    let _ = write!(r, "\n**What the variants show.** ");
    if fixed_voltage_at_bound {
        let _ = write!(
            r,
            "At a fixed voltage ({} V) every thickness search ends on the thinnest PZT of the range ({} µm): the \
             force E_p·d31·V of a thin layer stays finite while its stiffening vanishes. There the field is {} V/µm, \
             {}× the fixed-field value (soft PZT depoles under a reversing field of ≈ 0.5–1 V/µm), so this \
             \"optimum\" is set by the field the PZT survives: the fixed-field problem in disguise. ",
            sig(spec.voltage_v, 3),
            sig(t_min, 3),
            sig(spec.voltage_v / t_min, 3),
            sig(spec.voltage_v / t_min / spec.field_v_per_um, 3),
        );
    } else {
        let _ = write!(
            r,
            "At a fixed voltage ({} V) some thickness optima are interior to the range (see the table). ",
            sig(spec.voltage_v, 3)
        );
    }
    let _ = writeln!(
        r,
        "The fixed-field variants ({} V/µm) have interior optima and are the physically meaningful ones. At \
         fixed t_p the two constraints apply the same voltage up to a factor, so the radius-only optima do not \
         depend on the constraint. At fixed R_p the centre deflection and the swept volume are both proportional \
         to the slope at R_p (the unloaded inner disk bends into a paraboloid, the annulus's shape is set by that \
         slope), so their thickness-only optima coincide: the two normalised curves differ by at most {:.1e} on \
         this grid, and the best-t_p ridge of the second figure is one curve for both metrics. The joint optimum \
         of each metric is where that ridge crosses the metric's own best-R_p ridge.\n",
        sig(spec.field_v_per_um, 3),
        centre_volume_mismatch,
    );
    let _ = writeln!(
        r,
        "**Headline: {}, {}, {}** (the `headline_*` fields of the file). The paper's \"Actuator Design\" section \
         says the jet's most important characteristic is its net flux, maximised by making the diaphragm's volume \
         displacement as large as possible: the swept volume is the deflection that matters to the jet. A PZT is \
         limited by the field it sustains, not by a voltage, so the field is what a designer holds fixed. And the \
         paper asks for the PZT *size*, thickness and radius together, which is a joint optimum. Result: \
         t_p = {} µm, R_p = {} mm, giving {}× the metric of the actual PZT under the same constraint.\n",
        constraint_name(headline.constraint),
        metric_name(headline.metric),
        match spec.headline_search {
            SizingSearch::Joint => "optimised jointly",
            SizingSearch::OneAtATime => "optimised one dimension at a time",
        },
        sig(headline.thickness / UM, 4),
        sig(headline.radius / MM, 4),
        sig(headline.gain, 4)
    );
    let dt = headline.thickness / UM - 126.0;
    let dr = headline.radius / MM - 10.9;
    let verdict = |d: f64, tol: f64| if d.abs() <= tol { "within" } else { "outside" };
    let _ = write!(
        r,
        "**Against the paper** (126 ± 0.5 µm, 10.9 ± 0.5 mm): the radius is {} mm from 10.9 mm ({} the \
         paper's ± 0.5 mm); the thickness is {} µm ({:+.1} %) from 126 µm ({} the paper's ± 0.5 µm, which looks \
         like the resolution of the paper's search rather than a modelling uncertainty). ",
        format_signed(dr, 3),
        verdict(dr, 0.5),
        format_signed(dt, 3),
        100.0 * dt / 126.0,
        verdict(dt, 0.5),
    );
    let fixed_field: Vec<&Variant> = variants
        .iter()
        .filter(|v| v.constraint == DriveConstraint::FixedField)
        .collect();
    let describe =
        |v: &Variant| format!("{}, {}", metric_name(v.metric), v.search.label(t_um, r_mm));
    let closest_t = fixed_field
        .iter()
        .filter(|v| v.search != Search::RadiusOnly)
        .min_by(|a, b| {
            (a.thickness / UM - 126.0)
                .abs()
                .total_cmp(&(b.thickness / UM - 126.0).abs())
        });
    let closest_r = fixed_field
        .iter()
        .filter(|v| v.search != Search::ThicknessOnly)
        .min_by(|a, b| {
            (a.radius / MM - 10.9)
                .abs()
                .total_cmp(&(b.radius / MM - 10.9).abs())
        });
    if let (Some(ct), Some(cr)) = (closest_t, closest_r) {
        let _ = writeln!(
            r,
            "Of all fixed-field variants the thickness closest to 126 µm is {} µm ({}) and the radius closest to \
             10.9 mm is {} mm ({}). Nothing in the file was tuned towards the paper's numbers; the table below \
             shows how far the choices the paper leaves open move the headline.\n",
            sig(ct.thickness / UM, 4),
            describe(ct),
            sig(cr.radius / MM, 4),
            describe(cr),
        );
    }
    if !sens.is_empty() {
        let _ = writeln!(
            r,
            "| sensitivity of the headline | t_p (µm) | Δt_p (µm) | R_p (mm) | ΔR_p (mm) |\n|---|---|---|---|---|"
        );
        for (name, ((t, tb), (rr, rb))) in sens_names.iter().zip(sens) {
            let _ = writeln!(
                r,
                "| {name} | {}{} | {} | {}{} | {} |",
                sig(t / UM, 5),
                if *tb { " (bound)" } else { "" },
                format_signed((t - headline.thickness) / UM, 3),
                sig(rr / MM, 5),
                if *rb { " (bound)" } else { "" },
                format_signed((rr - headline.radius) / MM, 3),
            );
        }
        let n_grid = spec.sensitivity_nodes.len();
        let span = |rows: &[(Located, Located)]| {
            rows.iter().fold(
                (f64::MAX, f64::MIN, f64::MAX, f64::MIN),
                |a, ((t, _), (rr, _))| (a.0.min(*t), a.1.max(*t), a.2.min(*rr), a.3.max(*rr)),
            )
        };
        let _ = write!(
            r,
            "\nThe effective Poisson ratio of the laminate is a choice the paper describes only as \"energy \
             equality\"; the model uses D12/D11 of the two-layer section. "
        );
        if sens.len() > n_grid {
            let (t0, t1, r0, r1) = span(&sens[n_grid..]);
            let _ = write!(
                r,
                "Over the Poisson ratios tried the headline thickness spans {}–{} µm and the radius {}–{} mm. ",
                sig(t0.min(headline.thickness) / UM, 4),
                sig(t1.max(headline.thickness) / UM, 4),
                sig(r0.min(headline.radius) / MM, 4),
                sig(r1.max(headline.radius) / MM, 4),
            );
        }
        if n_grid > 0 {
            let worst = sens[..n_grid]
                .iter()
                .map(|((t, _), _)| (t - headline.thickness).abs())
                .fold(0.0, f64::max);
            let _ = write!(
                r,
                "Across the grids the thickness moves by at most {} µm. ",
                sig(worst / UM, 2)
            );
        }
        let _ = writeln!(
            r,
            "The drive level (field or voltage) and d31 only scale the deflection: the plate is linear, so they \
             cannot move any optimum."
        );
    }
    r
}

fn format_signed(x: f64, digits: usize) -> String {
    let s = sig(x.abs(), digits);
    if x < 0.0 {
        format!("−{s}")
    } else {
        format!("+{s}")
    }
}
