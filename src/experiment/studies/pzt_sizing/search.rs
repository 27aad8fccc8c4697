//! The plate under 1 V on a resized PZT and the searches over its two dimensions:
//! coarse scans that bracket each maximum, refined by golden section, one dimension at
//! a time or nested (the joint optimum).

use super::UM;
use crate::analysis::search::{bracket_max, golden_max};
use crate::error::ModelError;
use crate::experiment::spec::{
    DeflectionMetric, DriveConstraint, PztSizingSpec, RangeSpec, SizingSearch,
};
use crate::experiment::studies::common::par_map;
use crate::experiment::{Context, StudyError};
use crate::model::device::Device;
use crate::model::plate::Plate;
use serde::Serialize;

/// An optimal dimension (m) and whether it lies on an end of the searched range.
pub type Located = (f64, bool);

/// Static response of the plate to 1 V on the PZT.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Optimum {
    /// Where: a thickness or a radius, m.
    pub x: f64,
    /// The maximised metric there.
    pub value: f64,
    /// The maximum sits on an end of the searched range (no interior optimum).
    pub at_bound: bool,
}

/// Brackets the largest sampled value and refines it by golden section to `tol`.
pub(super) fn maximise(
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
pub(super) fn scan(range: &RangeSpec, points: usize, unit: f64) -> Vec<f64> {
    RangeSpec { points, ..*range }
        .values()
        .iter()
        .map(|x| x * unit)
        .collect()
}

/// Everything a search needs.
pub(super) struct Searcher<'a> {
    pub(super) model: SizingModel,
    pub(super) spec: &'a PztSizingSpec,
    /// The plotted sweeps, m.
    pub(super) thicknesses: Vec<f64>,
    pub(super) radii: Vec<f64>,
    /// The coarse scans that bracket each inner search, m.
    pub(super) scan_t: Vec<f64>,
    pub(super) scan_r: Vec<f64>,
    pub(super) t_tol: f64,
    pub(super) r_tol: f64,
}

impl Searcher<'_> {
    /// Best R_p at thickness `tp` for a metric, per volt (independent of the constraint).
    pub(super) fn best_radius(
        &self,
        tp: f64,
        metric: DeflectionMetric,
    ) -> Result<Optimum, ModelError> {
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
    pub(super) fn best_thickness(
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
    pub(super) fn joint(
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
    pub(super) fn radius_profile(
        &self,
        ctx: &Context<'_>,
        metric: DeflectionMetric,
    ) -> Result<Vec<Optimum>, StudyError> {
        par_map(ctx, &self.thicknesses, |&t| {
            self.best_radius(t, metric).map_err(|e| ctx.model_error(e))
        })
    }
}

/// The headline (t_p, R_p) for a model: recomputed for the sensitivity rows.
pub(super) fn headline_of(
    s: &Searcher<'_>,
    actual: (f64, f64),
) -> Result<(Located, Located), ModelError> {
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
