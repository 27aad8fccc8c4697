//! Figs. 3 and 4: where the compressible model's peak jet velocity meets the
//! incompressible solution Ū = (dV/dt)/(πR_o²), swept over orifice radius or cavity
//! height, for the Crook et al. synthetic jet.
//!
//! The paper's combined model switches from the compressible to the incompressible
//! solution where the two predict the same velocity; that crossing is its optimum.
//! It does not say whose dV/dt the incompressible solution uses, so three are
//! computed (DESIGN.md §3):
//! * `vacuum` — the free diaphragm's, driven with no cavity behind it;
//! * `coupled` — the diaphragm's own in the same compressible run;
//! * `stiff_cavity` — the same actuator with the cavity gas made (nearly)
//!   incompressible: kT multiplied by `stiff_cavity_factor`, so the cavity's Helmholtz
//!   frequency rises by √factor far above the drive and the orifice carries exactly the
//!   swept volume flux, while the diaphragm still feels the orifice's inertia and
//!   viscosity. This is the literal "incompressible treatment of the cavity" of the
//!   same model, and the experiment files make it the headline.
//!
//! Every velocity is the peak over one period of the periodic state (see
//! `analysis::periodic`); crossings are refined by bisection on the swept parameter
//! (in log space), not read off the grid.

use super::common::{config, par_map, resolve_frequency, sig};
use crate::analysis::periodic::{PeriodicPeaks, periodic_peaks};
use crate::experiment::load::drive_amplitude;
use crate::experiment::spec::{
    CrossingParameter, CrossingSpec, FrequencySpec, GridSpec, IncompressibleModel,
};
use crate::experiment::{Context, StudyError, StudyOutput};
use crate::figure::{Axis, Figure, Marker, Panel, Series, SeriesStyle};
use crate::model::actuator::Environment;
use crate::model::device::Device;
use crate::output::results::Quantity;
use std::f64::consts::PI;
use std::fmt::Write;

/// Drive and numerics shared by every evaluation of one crossing.
#[derive(Clone, Copy)]
struct Setup<'a> {
    spec: &'a CrossingSpec,
    grid: &'a GridSpec,
    amplitude: f64,
    frequency: f64,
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
        );
        periodic_peaks(
            device,
            cfg,
            self.amplitude,
            self.frequency,
            self.spec.cycle_tolerance,
            self.spec.max_cycles,
        )
    }
}

/// Peak velocities at one value of the swept parameter.
#[derive(Debug, Clone, Copy)]
struct Point {
    x_mm: f64,
    numerical: f64,
    vacuum: f64,
    coupled: f64,
    stiff: f64,
    converged: bool,
}

impl Point {
    fn incompressible(&self, model: IncompressibleModel) -> f64 {
        match model {
            IncompressibleModel::Vacuum => self.vacuum,
            IncompressibleModel::Coupled => self.coupled,
            IncompressibleModel::StiffCavity => self.stiff,
        }
    }
}

fn model_name(m: IncompressibleModel) -> &'static str {
    match m {
        IncompressibleModel::Vacuum => "incompressible, free (vacuum) diaphragm dV/dt",
        IncompressibleModel::Coupled => "incompressible, coupled run's own dV/dt",
        IncompressibleModel::StiffCavity => "incompressible cavity (stiff-gas limit)",
    }
}

/// Evaluates every velocity at `x_mm`. `vacuum_rate` is the free diaphragm's peak
/// volume velocity (independent of the orifice and cavity).
fn evaluate(
    setup: &Setup<'_>,
    base: &Device,
    x_mm: f64,
    vacuum_rate: f64,
    needs_stiff: bool,
) -> crate::error::Result<Point> {
    let device = setup.device_at(base, x_mm);
    let area = PI * device.orifice.radius.powi(2);
    let p = setup.peaks(&device, Environment::Coupled)?;
    let stiff = if needs_stiff {
        let mut stiff_device = device.clone();
        stiff_device.air.ambient_pressure *= setup.spec.stiff_cavity_factor;
        setup
            .peaks(&stiff_device, Environment::Coupled)?
            .volume_rate_max
            / area
    } else {
        f64::NAN
    };
    Ok(Point {
        x_mm,
        numerical: p.jet_max,
        vacuum: vacuum_rate / area,
        coupled: p.volume_rate_max / area,
        stiff,
        converged: p.converged,
    })
}

/// Bisects numerical − incompressible(model) = 0 in log x between `lo` and `hi`
/// (which must bracket a sign change), to a relative width `rel_tol`.
fn bisect(
    setup: &Setup<'_>,
    base: &Device,
    vacuum_rate: f64,
    model: IncompressibleModel,
    (mut lo, mut hi): (f64, f64),
    rel_tol: f64,
) -> crate::error::Result<f64> {
    let needs_stiff = model == IncompressibleModel::StiffCavity;
    let g = |x: f64| {
        evaluate(setup, base, x, vacuum_rate, needs_stiff)
            .map(|p| p.numerical - p.incompressible(model))
    };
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

/// Every sign change of numerical − incompressible on the grid, in order.
fn brackets(points: &[Point], model: IncompressibleModel) -> Vec<(f64, f64)> {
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

const CROSSING_REL_TOL: f64 = 1e-3;

/// Runs the study.
pub fn run(ctx: &Context<'_>) -> Result<StudyOutput, StudyError> {
    let f = &ctx.experiment.file;
    let spec = f
        .crossing
        .as_ref()
        .ok_or_else(|| ctx.analysis_error("missing [crossing] table"))?;
    let base = ctx.device()?;
    let amplitude = drive_amplitude(&f.drive, &base);
    let freq_spec = f.drive.frequency.unwrap_or(FrequencySpec::Named(
        crate::experiment::spec::NamedFrequency::Eigenfrequency,
    ));
    let frequency = resolve_frequency(ctx, &base, &f.grid, freq_spec, amplitude)?;
    let setup = Setup {
        spec,
        grid: &f.grid,
        amplitude,
        frequency,
    };
    let xs = spec.range_mm.values();
    let n_sens = spec.sensitivity_frequencies.len() + spec.sensitivity_fields_v_per_um.len();
    ctx.progress
        .set_total(xs.len() as u64 + 1 + n_sens as u64 + spec.incompressible.len() as u64);

    let vacuum_rate = setup
        .peaks(&base, Environment::Vacuum)
        .map_err(|e| ctx.model_error(e))?
        .volume_rate_max;
    let needs_stiff = spec
        .incompressible
        .contains(&IncompressibleModel::StiffCavity);
    let points = par_map(ctx, &xs, |&x| {
        evaluate(&setup, &base, x, vacuum_rate, needs_stiff).map_err(|e| ctx.model_error(e))
    })?;

    // Every crossing of every listed model, refined by bisection.
    let jobs: Vec<(IncompressibleModel, (f64, f64))> = spec
        .incompressible
        .iter()
        .flat_map(|&m| brackets(&points, m).into_iter().map(move |b| (m, b)))
        .collect();
    let refined = par_map(ctx, &jobs, |&(m, b)| {
        bisect(&setup, &base, vacuum_rate, m, b, CROSSING_REL_TOL).map_err(|e| ctx.model_error(e))
    })?;
    let crossings: Vec<(IncompressibleModel, Vec<f64>)> = spec
        .incompressible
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
        .collect();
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

    // Sensitivity of the headline crossing to the drive frequency and amplitude: re-sweep
    // a bracket around the headline crossing under each alternative drive.
    enum Alt {
        Freq(FrequencySpec),
        Field(f64),
    }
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
    let sensitivity = par_map(
        ctx,
        &alts,
        |alt| -> Result<(String, Option<f64>), StudyError> {
            let (label, s) = match alt {
                Alt::Freq(fs) => {
                    let hz = resolve_frequency(ctx, &base, &f.grid, *fs, amplitude)?;
                    (
                        format!(
                            "f = {} Hz ({}), {} V",
                            sig(hz, 5),
                            freq_label(*fs),
                            sig(amplitude, 3)
                        ),
                        Setup {
                            frequency: hz,
                            ..setup
                        },
                    )
                }
                Alt::Field(field) => {
                    let a = field * 1e6 * base.piezo.thickness;
                    (
                        format!(
                            "f = {} Hz, field {} V/µm ({} V)",
                            sig(frequency, 5),
                            sig(*field, 3),
                            sig(a, 3)
                        ),
                        Setup {
                            amplitude: a,
                            ..setup
                        },
                    )
                }
            };
            let vac = s
                .peaks(&base, Environment::Vacuum)
                .map_err(|e| ctx.model_error(e))?
                .volume_rate_max;
            let mut lo = headline;
            let mut hi = headline;
            let g = |x: f64| {
                evaluate(
                    &s,
                    &base,
                    x,
                    vac,
                    spec.headline == IncompressibleModel::StiffCavity,
                )
                .map(|p| p.numerical - p.incompressible(spec.headline))
                .map_err(|e| ctx.model_error(e))
            };
            let g0 = g(headline)?;
            // Walk outwards by factors of 1.25 until the sign changes (at most ×4 each way).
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
            let x = match found {
                Some(b) => Some(
                    bisect(&s, &base, vac, spec.headline, b, CROSSING_REL_TOL)
                        .map_err(|e| ctx.model_error(e))?,
                ),
                None => None,
            };
            Ok((label, x))
        },
    )?;

    let (param_label, param_id, sym) = match spec.parameter {
        CrossingParameter::OrificeRadius => (
            "orifice radius R_o (mm)",
            "optimal_orifice_radius_mm",
            "R_o",
        ),
        CrossingParameter::CavityHeight => {
            ("cavity height H (mm)", "optimal_cavity_height_mm", "H")
        }
    };
    let mut panel = Panel::new(
        "",
        Axis::log(param_label),
        Axis::log("peak jet velocity Ū_max (m/s)"),
    )
    .with_series(Series::from_xy(
        "numerical (compressible model)",
        &xs,
        &points.iter().map(|p| p.numerical).collect::<Vec<_>>(),
        SeriesStyle::LineMarkers,
    ));
    for m in &spec.incompressible {
        let ys: Vec<f64> = points.iter().map(|p| p.incompressible(*m)).collect();
        let style = if *m == spec.headline {
            SeriesStyle::Dashed
        } else {
            SeriesStyle::Line
        };
        let name = if *m == spec.headline {
            format!("{} — headline", model_name(*m))
        } else {
            model_name(*m).to_string()
        };
        panel = panel.with_series(Series::from_xy(name, &xs, &ys, style));
    }
    if let Some([centre, half]) = spec.experiment_mm {
        panel = panel.with_marker(Marker::vband_around(
            centre,
            half,
            format!("experiment (Crook et al.): {centre} ± {half} mm"),
        ));
    }
    if let Some(r) = f.references.iter().find(|r| r.id.ends_with(param_id)) {
        panel = panel.with_marker(Marker::vline(
            r.paper,
            format!("paper's crossing: {} mm", r.paper),
        ));
    }
    let headline_y = points
        .iter()
        .min_by(|a, b| {
            (a.x_mm - headline)
                .abs()
                .total_cmp(&(b.x_mm - headline).abs())
        })
        .map_or(f64::NAN, |p| p.incompressible(spec.headline));
    panel = panel.with_marker(
        Marker::point(
            headline,
            interpolate(&points, headline, spec.headline).unwrap_or(headline_y),
            format!("reproduced crossing: {} mm", sig(headline, 3)),
        )
        .with_color(4),
    );
    let figure = Figure::single(
        f.id.clone(),
        format!(
            "{} (f = {} Hz, {} V)",
            f.title,
            sig(frequency, 5),
            sig(amplitude, 3)
        ),
        panel,
    );

    let id = &f.id;
    let mut quantities = vec![Quantity::new(format!("{id}.{param_id}"), headline, "mm")];
    for (m, cs) in &crossings {
        let tag = match m {
            IncompressibleModel::Vacuum => "vacuum",
            IncompressibleModel::Coupled => "coupled",
            IncompressibleModel::StiffCavity => "stiff_cavity",
        };
        for (k, c) in cs.iter().enumerate() {
            let suffix = if k == 0 {
                String::new()
            } else {
                format!("_{}", k + 1)
            };
            quantities.push(Quantity::new(
                format!("{id}.crossing_{tag}{suffix}_mm"),
                *c,
                "mm",
            ));
        }
    }
    quantities.push(Quantity::new(
        format!("{id}.drive_frequency_hz"),
        frequency,
        "Hz",
    ));

    let mut report = String::new();
    let _ = writeln!(
        report,
        "Drive: sine at {} Hz ({}), {} V. Each velocity is the peak over one period of the periodic state \
         (per-period peak steady to {} relative over three periods, at most {} periods); {} steps per period; \
         crossings by bisection in log {sym} to {} relative.\n",
        sig(frequency, 5),
        freq_label(freq_spec),
        sig(amplitude, 3),
        spec.cycle_tolerance,
        spec.max_cycles,
        f.grid.steps_per_period,
        CROSSING_REL_TOL
    );
    let _ = writeln!(
        report,
        "| incompressible solution | crossing(s) {sym} (mm) |\n|---|---|"
    );
    for (m, cs) in &crossings {
        let mark = if *m == spec.headline {
            " (headline: the first)"
        } else {
            ""
        };
        let list = if cs.is_empty() {
            "no crossing in range".to_string()
        } else {
            cs.iter().map(|c| sig(*c, 3)).collect::<Vec<_>>().join(", ")
        };
        let _ = writeln!(report, "| {}{mark} | {list} |", model_name(*m));
    }
    let _ = writeln!(
        report,
        "\nThe headline uses the incompressible-cavity limit of the same actuator, chosen before the numbers were \
         seen as the literal reading of the paper's \"simple incompressible treatment of the cavity\": the diaphragm \
         pushes the cavity's contents through the orifice and feels its inertia and viscosity, and the orifice \
         carries exactly the swept volume flux, so Ū = (dV/dt)/(πR_o²) holds with the loaded diaphragm's dV/dt.\n"
    );
    if !sensitivity.is_empty() {
        let _ = writeln!(
            report,
            "Sensitivity of the headline crossing to the drive (choices the paper does not state):\n\n| drive | crossing {sym} (mm) |\n|---|---|"
        );
        for (label, c) in &sensitivity {
            let _ = writeln!(
                report,
                "| {label} | {} |",
                c.map_or("no crossing within ×4".to_string(), |c| sig(c, 3))
            );
        }
    }
    let mut warnings = vec![];
    if headline_all.len() > 1 {
        warnings.push(format!(
            "the headline solution crosses the numerical one {} times; the first is reported",
            headline_all.len()
        ));
    }
    let unconverged: Vec<String> = points
        .iter()
        .filter(|p| !p.converged)
        .map(|p| sig(p.x_mm, 3))
        .collect();
    if !unconverged.is_empty() {
        warnings.push(format!(
            "periodic state not reached within {} periods at {sym} = {} mm",
            spec.max_cycles,
            unconverged.join(", ")
        ));
    }
    let mut seen = std::collections::BTreeMap::<String, (f64, f64, String)>::new();
    for x in &xs {
        for w in setup.device_at(&base, *x).warnings() {
            let e = seen
                .entry(w.code.clone())
                .or_insert((*x, *x, w.message.clone()));
            e.0 = e.0.min(*x);
            e.1 = e.1.max(*x);
        }
    }
    for (_, (lo, hi, msg)) in seen {
        warnings.push(format!(
            "for {sym} in [{}, {}] mm: {msg}",
            sig(lo, 3),
            sig(hi, 3)
        ));
    }
    Ok(StudyOutput {
        figures: vec![figure],
        quantities,
        report,
        warnings,
    })
}

/// Linear interpolation (in log x) of an incompressible curve at x.
fn interpolate(points: &[Point], x: f64, model: IncompressibleModel) -> Option<f64> {
    points.windows(2).find_map(|w| {
        (w[0].x_mm <= x && x <= w[1].x_mm).then(|| {
            let s = (x / w[0].x_mm).ln() / (w[1].x_mm / w[0].x_mm).ln();
            let (a, b) = (w[0].incompressible(model), w[1].incompressible(model));
            (a.ln() + s * (b.ln() - a.ln())).exp()
        })
    })
}

fn freq_label(f: FrequencySpec) -> String {
    match f {
        FrequencySpec::Hz(hz) => format!("{hz} Hz given"),
        FrequencySpec::Named(n) => match n {
            crate::experiment::spec::NamedFrequency::Eigenfrequency => {
                "plate eigenfrequency".into()
            }
            crate::experiment::spec::NamedFrequency::DeflectionPeak => {
                "plate deflection-response peak".into()
            }
        },
    }
}
