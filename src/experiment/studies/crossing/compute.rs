//! The Figs. 3–4 computation: the periodic peak velocities over the swept size, every
//! crossing of the numerical and incompressible solutions refined by bisection, and the
//! headline crossing again under the alternative drives.

use crate::analysis::periodic::{PeriodicPeaks, periodic_peaks};
use crate::experiment::load::drive_amplitude;
use crate::experiment::spec::{
    CrossingParameter, CrossingSpec, FrequencySpec, GridSpec, IncompressibleModel, NamedFrequency,
};
use crate::experiment::studies::common::{config, par_map, resolve_frequency};
use crate::experiment::{Context, StudyError};
use crate::model::actuator::Environment;
use crate::model::cavity::CavityProcess;
use crate::model::device::Device;
use serde::Serialize;
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// Relative width to which crossings are bisected (in log x).
pub const CROSSING_REL_TOL: f64 = 1e-3;

/// Every number the Figs. 3–4 study found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CrossingResult {
    /// Drive amplitude, V.
    pub amplitude: f64,
    /// Drive frequency, Hz, and how the file chose it.
    pub frequency: f64,
    /// The file's frequency (a number or a named resonance).
    pub frequency_spec: FrequencySpec,
    /// Peak velocities at every swept value.
    pub points: Vec<CrossingPoint>,
    /// Every crossing of each listed incompressible model (mm), in order.
    pub crossings: Vec<(IncompressibleModel, Vec<f64>)>,
    /// The first crossing of the headline model, mm.
    pub headline: f64,
    /// How many times the headline model crosses.
    pub headline_crossings: usize,
    /// The headline crossing under each alternative drive of the file (None: no
    /// crossing within ×4 of the headline).
    pub sensitivity: Vec<(DriveChange, Option<f64>)>,
    /// Device warnings, each over the range of swept values that raise it.
    pub device_warnings: Vec<SizeRangeWarning>,
}

/// Peak velocities at one value of the swept parameter, m/s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CrossingPoint {
    /// The swept value, mm.
    pub x_mm: f64,
    /// The compressible model's peak jet velocity.
    pub numerical: f64,
    /// Incompressible, with the free (vacuum) diaphragm's dV/dt.
    pub vacuum: f64,
    /// Incompressible, with the coupled run's own dV/dt.
    pub coupled: f64,
    /// Incompressible cavity (stiff-gas limit); NaN when not computed.
    pub stiff: f64,
    /// The periodic state was reached.
    pub converged: bool,
}

impl CrossingPoint {
    /// The velocity of an incompressible model.
    pub fn incompressible(&self, model: IncompressibleModel) -> f64 {
        match model {
            IncompressibleModel::Vacuum => self.vacuum,
            IncompressibleModel::Coupled => self.coupled,
            IncompressibleModel::StiffCavity => self.stiff,
        }
    }
}

/// An alternative drive of the sensitivity study.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum DriveChange {
    /// Another frequency (resolved to `hz`), same amplitude.
    Frequency {
        /// As the file gives it.
        spec: FrequencySpec,
        /// Resolved, Hz.
        hz: f64,
    },
    /// Another field amplitude, same frequency.
    Field {
        /// V/µm.
        field_v_per_um: f64,
        /// The voltage it gives, V.
        amplitude: f64,
    },
}

/// A device warning raised over a range of the swept parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SizeRangeWarning {
    /// The warning's code.
    pub code: String,
    /// Its message (at the first value that raised it).
    pub message: String,
    /// Smallest and largest swept values that raise it, mm.
    pub from_mm: f64,
    /// See `from_mm`.
    pub to_mm: f64,
}

/// Drive and numerics shared by every evaluation of one crossing.
#[derive(Clone, Copy)]
struct Setup<'a> {
    spec: &'a CrossingSpec,
    grid: &'a GridSpec,
    amplitude: f64,
    frequency: f64,
    /// The device's cavity process.
    process: CavityProcess,
    /// The caller's stop request, polled inside every run.
    stop: &'a (dyn Fn() -> bool + Sync),
}

impl Setup<'_> {
    fn device_at(&self, base: &Device, x_mm: f64) -> Device {
        let mut d = base.clone();
        match self.spec.parameter {
            CrossingParameter::OrificeRadius => d.orifice.radius = x_mm * 1e-3,
            CrossingParameter::CavityHeight => d.cavity_height = x_mm * 1e-3,
        }
        d
    }

    fn peaks(
        &self,
        device: &Device,
        environment: Environment,
    ) -> crate::error::Result<PeriodicPeaks> {
        let cfg = config(
            self.grid,
            1.0 / (self.frequency * self.grid.steps_per_period as f64),
            environment,
            self.process,
        );
        periodic_peaks(
            device,
            cfg,
            self.amplitude,
            self.frequency,
            self.spec.cycle_tolerance,
            self.spec.max_cycles,
            self.stop,
        )
    }

    /// Evaluates every velocity at `x_mm`. `vacuum_rate` is the free diaphragm's peak
    /// volume velocity (independent of the orifice and cavity).
    fn evaluate(
        &self,
        base: &Device,
        x_mm: f64,
        vacuum_rate: f64,
        needs_stiff: bool,
    ) -> crate::error::Result<CrossingPoint> {
        let device = self.device_at(base, x_mm);
        let area = PI * device.orifice.radius.powi(2);
        let p = self.peaks(&device, Environment::Coupled)?;
        let stiff = if needs_stiff {
            let mut stiff_device = device.clone();
            stiff_device.air.ambient_pressure *= self.spec.stiff_cavity_factor;
            self.peaks(&stiff_device, Environment::Coupled)?
                .volume_rate_max
                / area
        } else {
            f64::NAN
        };
        Ok(CrossingPoint {
            x_mm,
            numerical: p.jet_max,
            vacuum: vacuum_rate / area,
            coupled: p.volume_rate_max / area,
            stiff,
            converged: p.converged,
        })
    }

    /// numerical − incompressible(model) at `x`.
    fn gap(
        &self,
        base: &Device,
        x: f64,
        vacuum_rate: f64,
        model: IncompressibleModel,
    ) -> crate::error::Result<f64> {
        let needs_stiff = model == IncompressibleModel::StiffCavity;
        self.evaluate(base, x, vacuum_rate, needs_stiff)
            .map(|p| p.numerical - p.incompressible(model))
    }

    /// Bisects numerical − incompressible(model) = 0 in log x between `lo` and `hi`
    /// (which must bracket a sign change), to a relative width `rel_tol`.
    fn bisect(
        &self,
        base: &Device,
        vacuum_rate: f64,
        model: IncompressibleModel,
        (mut lo, mut hi): (f64, f64),
        rel_tol: f64,
    ) -> crate::error::Result<f64> {
        let g = |x: f64| self.gap(base, x, vacuum_rate, model);
        let mut g_lo = g(lo)?;
        while hi / lo > 1.0 + rel_tol {
            let mid = (lo * hi).sqrt();
            let g_mid = g(mid)?;
            if g_mid.signum() == g_lo.signum() {
                lo = mid;
                g_lo = g_mid;
            } else {
                hi = mid;
            }
        }
        Ok((lo * hi).sqrt())
    }

    /// The free diaphragm's peak volume velocity.
    fn vacuum_rate(&self, ctx: &Context<'_>, base: &Device) -> Result<f64, StudyError> {
        Ok(self
            .peaks(base, Environment::Vacuum)
            .map_err(|e| ctx.model_error(e))?
            .volume_rate_max)
    }
}

/// Every sign change of numerical − incompressible on the grid, in order.
fn brackets(points: &[CrossingPoint], model: IncompressibleModel) -> Vec<(f64, f64)> {
    points
        .windows(2)
        .filter_map(|w| {
            let a = w[0].numerical - w[0].incompressible(model);
            let b = w[1].numerical - w[1].incompressible(model);
            (a.is_finite() && b.is_finite() && a.signum() != b.signum())
                .then_some((w[0].x_mm, w[1].x_mm))
        })
        .collect()
}

/// Runs the Figs. 3–4 study.
pub fn compute(ctx: &Context<'_>, spec: &CrossingSpec) -> Result<CrossingResult, StudyError> {
    let f = &ctx.experiment.file;
    let base = ctx.device()?;
    let amplitude = drive_amplitude(&f.drive, &base);
    let frequency_spec = f
        .drive
        .frequency
        .unwrap_or(FrequencySpec::Named(NamedFrequency::Eigenfrequency));
    let frequency = resolve_frequency(ctx, &base, &f.grid, frequency_spec, amplitude)?;
    let stop = || ctx.cancelled();
    let setup = Setup {
        spec,
        grid: &f.grid,
        amplitude,
        frequency,
        process: ctx.cavity_process()?,
        stop: &stop,
    };
    let xs = spec.range_mm.values();

    let vacuum_rate = setup.vacuum_rate(ctx, &base)?;
    let needs_stiff = spec
        .incompressible
        .contains(&IncompressibleModel::StiffCavity);
    let points = par_map(ctx, &xs, |&x| {
        setup
            .evaluate(&base, x, vacuum_rate, needs_stiff)
            .map_err(|e| ctx.model_error(e))
    })?;
    let crossings = refined_crossings(ctx, &setup, &base, vacuum_rate, &points)?;
    let headline_all = crossings
        .iter()
        .find(|(m, _)| *m == spec.headline)
        .map(|(_, c)| c.clone())
        .unwrap_or_default();
    let headline = *headline_all.first().ok_or_else(|| {
        ctx.analysis_error(format!(
            "the {:?} solution does not cross the numerical one in the swept range",
            spec.headline
        ))
    })?;
    let sensitivity = drive_sensitivity(ctx, &setup, &base, headline)?;
    let device_warnings = size_range_warnings(&setup, &base, &xs);
    Ok(CrossingResult {
        amplitude,
        frequency,
        frequency_spec,
        points,
        crossings,
        headline,
        headline_crossings: headline_all.len(),
        sensitivity,
        device_warnings,
    })
}

/// Every crossing of every listed model, refined by bisection.
fn refined_crossings(
    ctx: &Context<'_>,
    setup: &Setup<'_>,
    base: &Device,
    vacuum_rate: f64,
    points: &[CrossingPoint],
) -> Result<Vec<(IncompressibleModel, Vec<f64>)>, StudyError> {
    let models = &setup.spec.incompressible;
    let jobs: Vec<(IncompressibleModel, (f64, f64))> = models
        .iter()
        .flat_map(|&m| brackets(points, m).into_iter().map(move |b| (m, b)))
        .collect();
    let refined = par_map(ctx, &jobs, |&(m, b)| {
        setup
            .bisect(base, vacuum_rate, m, b, CROSSING_REL_TOL)
            .map_err(|e| ctx.model_error(e))
    })?;
    Ok(models
        .iter()
        .map(|&m| {
            (
                m,
                jobs.iter()
                    .zip(&refined)
                    .filter(|((jm, _), _)| *jm == m)
                    .map(|(_, x)| *x)
                    .collect(),
            )
        })
        .collect())
}

/// Sensitivity of the headline crossing to the drive frequency and amplitude: re-sweep
/// a bracket around the headline crossing under each alternative drive.
fn drive_sensitivity(
    ctx: &Context<'_>,
    setup: &Setup<'_>,
    base: &Device,
    headline: f64,
) -> Result<Vec<(DriveChange, Option<f64>)>, StudyError> {
    let f = &ctx.experiment.file;
    let spec = setup.spec;
    let alts: Vec<Alt> = spec
        .sensitivity_frequencies
        .iter()
        .map(|s| Alt::Freq(*s))
        .chain(
            spec.sensitivity_fields_v_per_um
                .iter()
                .map(|v| Alt::Field(*v)),
        )
        .collect();
    par_map(ctx, &alts, |alt| {
        let (change, s) = match alt {
            Alt::Freq(fs) => {
                let hz = resolve_frequency(ctx, base, &f.grid, *fs, setup.amplitude)?;
                (
                    DriveChange::Frequency { spec: *fs, hz },
                    Setup {
                        frequency: hz,
                        ..*setup
                    },
                )
            }
            Alt::Field(field) => {
                let a = field * 1e6 * base.piezo.thickness;
                (
                    DriveChange::Field {
                        field_v_per_um: *field,
                        amplitude: a,
                    },
                    Setup {
                        amplitude: a,
                        ..*setup
                    },
                )
            }
        };
        Ok((change, crossing_near(ctx, &s, base, headline)?))
    })
}

/// What the sensitivity study varies.
enum Alt {
    Freq(FrequencySpec),
    Field(f64),
}

/// The headline model's crossing near `headline` under `s`: a bracket found by walking
/// outwards by factors of 1.25 (at most ×4 each way), then bisected.
fn crossing_near(
    ctx: &Context<'_>,
    s: &Setup<'_>,
    base: &Device,
    headline: f64,
) -> Result<Option<f64>, StudyError> {
    let model = s.spec.headline;
    let vac = s.vacuum_rate(ctx, base)?;
    let g = |x: f64| s.gap(base, x, vac, model).map_err(|e| ctx.model_error(e));
    let mut lo = headline;
    let mut hi = headline;
    let g0 = g(headline)?;
    let mut found = None;
    for _ in 0..6 {
        lo /= 1.25;
        hi *= 1.25;
        let (glo, ghi) = (g(lo)?, g(hi)?);
        if glo.signum() != g0.signum() {
            found = Some((lo, lo * 1.25));
            break;
        }
        if ghi.signum() != g0.signum() {
            found = Some((hi / 1.25, hi));
            break;
        }
    }
    match found {
        Some(b) => Ok(Some(
            s.bisect(base, vac, model, b, CROSSING_REL_TOL)
                .map_err(|e| ctx.model_error(e))?,
        )),
        None => Ok(None),
    }
}

/// The device's own warnings over the sweep, each with the range that raises it
/// (ordered by code).
fn size_range_warnings(setup: &Setup<'_>, base: &Device, xs: &[f64]) -> Vec<SizeRangeWarning> {
    let mut seen = BTreeMap::<String, (f64, f64, String)>::new();
    for x in xs {
        for w in setup.device_at(base, *x).warnings() {
            let e = seen
                .entry(w.code.clone())
                .or_insert((*x, *x, w.message.clone()));
            e.0 = e.0.min(*x);
            e.1 = e.1.max(*x);
        }
    }
    seen.into_iter()
        .map(|(code, (from_mm, to_mm, message))| SizeRangeWarning {
            code,
            message,
            from_mm,
            to_mm,
        })
        .collect()
}
