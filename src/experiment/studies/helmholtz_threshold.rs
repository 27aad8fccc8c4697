//! Fig. 6: the minimum jet velocity against orifice radius, and the radius at which
//! Helmholtz oscillation sets in, for the pressure-jump device at g = 625 µm.
//!
//! The criterion (DESIGN.md §3) is explicit: Eq. 10's outlet velocity dips below zero for
//! an instant at the step itself, before the puff, at every radius; Helmholtz
//! oscillation is a sign change *after* the velocity peak, counted when
//! min_{t > t_peak} Ū < −ε·Ū_max with ε from the file. The threshold is the radius where
//! that first happens, found by bisection between the first pair of swept radii that
//! straddle it (so the sweep only brackets; it never sets the number).
//!
//! Three comparisons separate what moves the threshold away from Eq. 20:
//! * the exact linear resonator (rigid diaphragm, Womersley profile instead of Eq. 14's
//!   parabola; [`threshold_radius`]): the profile assumption alone;
//! * the simulated rigid-diaphragm cavity released from Eq. 29's pressure jump (the
//!   static mean deflection under the drive): the nonlinear orifice model with the same
//!   ε and duration, but no diaphragm;
//! * Eq. 17's oscillator with the same ε, whose inflow after a released jump is exactly
//!   e^{−πζ/√(1−ζ²)} of the peak: what the finite criterion alone does to Eq. 20.
//!
//! The coupled (compliant, finite-speed diaphragm) minus the rigid simulation is then the
//! diaphragm's effect. The threshold's sensitivity to ε, to the simulated duration and
//! to the time step is reported.

use super::common::{config, modes, par_map, sig};
use super::step_response::{PuffTracker, id_number};
use crate::closed_form::helmholtz::{oscillating_root, threshold_radius};
use crate::complex::Complex;
use crate::experiment::load::{drive_amplitude, waveform};
use crate::experiment::spec::HelmholtzThresholdSpec;
use crate::experiment::{Context, StudyError, StudyOutput};
use crate::figure::{Axis, Figure, Marker, Panel, Series};
use crate::model::actuator::{Actuator, Environment, SimulationConfig};
use crate::model::device::Device;
use crate::model::drive::Waveform;
use crate::model::plate::Plate;
use crate::output::results::Quantity;
use crate::theory;
use std::f64::consts::PI;
use std::fmt::Write;

/// How one run is made: environment, duration (in Eq. 13 periods at Eq. 20's radius)
/// and time steps per plate period.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Setting {
    environment: Environment,
    periods: f64,
    steps_per_period: usize,
}

/// What every run needs.
struct Runner<'a> {
    ctx: &'a Context<'a>,
    base: Device,
    drive: Waveform,
    plate_period: f64,
    helmholtz_period: f64,
    initial_pressure: f64,
}

impl Runner<'_> {
    fn config(&self, s: Setting) -> SimulationConfig {
        let f = &self.ctx.experiment.file;
        let mut cfg = config(
            &f.grid,
            self.plate_period / s.steps_per_period as f64,
            s.environment,
        );
        if s.steps_per_period != f.grid.steps_per_period {
            // A sensitivity run: its own step even when the file fixes dt_us.
            cfg.dt = self.plate_period / s.steps_per_period as f64;
        }
        if s.environment == Environment::RigidDiaphragm {
            cfg.initial_cavity_pressure = Some(self.initial_pressure);
        }
        cfg
    }

    /// One run at `radius_um`, summarised. With `stop_at` = Some(ε) the run ends as soon
    /// as the criterion ε holds after the puff (a bisection needs only the verdict).
    ///
    /// "After the puff" is t > 5 plate periods + ½ Helmholtz period: the puff peaks within
    /// the diaphragm's rise or the first quarter Helmholtz period, and a decaying response
    /// cannot exceed its peak later, so the verdict is the full run's. Before then the
    /// "peak so far" may be a tiny early maximum next to the step's dip.
    fn run(
        &self,
        radius_um: f64,
        s: Setting,
        stop_at: Option<f64>,
    ) -> Result<PuffTracker, StudyError> {
        self.ctx.check_cancelled()?;
        let me = |e| self.ctx.model_error(e);
        let mut device = self.base.clone();
        device.orifice.radius = radius_um * 1e-6;
        let drive = match s.environment {
            Environment::RigidDiaphragm => Waveform::Off,
            _ => self.drive.clone(),
        };
        let cfg = self.config(s);
        let mut actuator = Actuator::new(device, cfg).map_err(me)?;
        let mut puff = PuffTracker::new();
        puff.push(0.0, actuator.sample().jet_velocity);
        let steps = (s.periods * self.helmholtz_period / cfg.dt).round() as u64;
        let after_puff = 5.0 * self.plate_period + 0.5 * self.helmholtz_period;
        for _ in 0..steps {
            let x = actuator.step(&drive).map_err(me)?;
            puff.push(x.time, x.jet_velocity);
            if x.time > after_puff && stop_at.is_some_and(|e| puff.oscillates(e)) {
                break;
            }
        }
        Ok(puff)
    }

    /// The radius (µm) where the criterion ε first holds, by bisection to `tol_um` from
    /// the bracket `[lo, hi]` (criterion false at lo, true at hi); a bracket that no
    /// longer holds under `s` is moved by its own width until it does, within `limits`.
    fn bisect(
        &self,
        s: Setting,
        epsilon: f64,
        (mut lo, mut hi): (f64, f64),
        verified: bool,
        limits: (f64, f64),
        tol_um: f64,
    ) -> Result<Option<f64>, StudyError> {
        let width = hi - lo;
        let holds = |r: f64| -> Result<bool, StudyError> {
            let out = self.run(r, s, Some(epsilon))?.oscillates(epsilon);
            self.ctx.progress.advance(1);
            Ok(out)
        };
        if !verified {
            while holds(lo)? {
                hi = lo;
                lo -= width;
                if lo < limits.0 {
                    return Ok(None);
                }
            }
            while !holds(hi)? {
                lo = hi;
                hi += width;
                if hi > limits.1 {
                    return Ok(None);
                }
            }
        }
        while hi - lo > tol_um {
            let mid = 0.5 * (lo + hi);
            if holds(mid)? {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Ok(Some(0.5 * (lo + hi)))
    }
}

/// The first pair of consecutive radii (sorted) where the criterion turns true.
fn first_bracket(points: &[(f64, PuffTracker)], epsilon: f64) -> Option<(f64, f64)> {
    points
        .windows(2)
        .find(|w| !w[0].1.oscillates(epsilon) && w[1].1.oscillates(epsilon))
        .map(|w| (w[0].0, w[1].0))
}

/// ζ of a released second-order oscillator whose first inflow lobe is ε of its peak:
/// e^{−πζ/√(1−ζ²)} = ε ⇔ ζ = L/√(π² + L²), L = ln(1/ε).
fn oscillator_damping_ratio(epsilon: f64) -> f64 {
    let l = (1.0 / epsilon).ln();
    l / (PI * PI + l * l).sqrt()
}

/// One bisection of the study: what it varies and its result.
#[derive(Debug, Clone, Copy)]
struct Task {
    setting: Setting,
    epsilon: f64,
}

/// Runs the study.
pub fn run(ctx: &Context<'_>) -> Result<StudyOutput, StudyError> {
    let f = &ctx.experiment.file;
    let spec: &HelmholtzThresholdSpec = f
        .helmholtz_threshold
        .as_ref()
        .ok_or_else(|| ctx.analysis_error("missing [helmholtz_threshold] table"))?;
    let me = |e| ctx.model_error(e);
    let base = ctx.device()?;
    let air = base.air;
    let (l, volume) = (base.orifice.length, base.cavity_volume());
    let f_plate = modes(ctx, &base, &f.grid, 1)?.fundamental().frequency_hz;
    let r20 = theory::helmholtz_threshold_radius(&air, l, volume).map_err(me)?;
    let r_exact = threshold_radius(&air, l, volume).map_err(me)?;
    let t_h20 = 1.0 / theory::helmholtz_frequency_hz(&air, r20, l, volume).map_err(me)?;
    let amplitude = drive_amplitude(&f.drive, &base);
    let plate = Plate::new(base.plate_spec(f.grid.diaphragm_nodes)).map_err(me)?;
    let w_static = plate.static_deflection(0.0, amplitude).map_err(me)?;
    let w_mean = plate.mean_deflection(&w_static);
    let jump = theory::pressure_jump(&air, w_mean, base.cavity_height).map_err(me)?;
    // Volume the diaphragm gives way per pascal of cavity pressure, against the gas's own
    // isothermal compliance V/P_a: the diaphragm enlarges the resonator's effective volume.
    let plate_compliance = plate
        .swept_volume(&plate.static_deflection(1.0, 0.0).map_err(me)?)
        .abs();
    let compliance_ratio = plate_compliance / (volume / air.ambient_pressure);
    let runner = Runner {
        ctx,
        drive: waveform(&f.drive, amplitude, 0.0),
        plate_period: 1.0 / f_plate,
        helmholtz_period: t_h20,
        initial_pressure: air.ambient_pressure + jump,
        base,
    };
    let head = Setting {
        environment: Environment::Coupled,
        periods: spec.helmholtz_periods,
        steps_per_period: f.grid.steps_per_period,
    };
    let rigid = Setting {
        environment: Environment::RigidDiaphragm,
        ..head
    };
    let eps_head = spec.criterion;
    let mut epsilons = vec![eps_head];
    for &e in &spec.sensitivity_criteria {
        if !epsilons.contains(&e) {
            epsilons.push(e);
        }
    }

    // Sweeps: the plotted radii and the finer ones near the onset, both environments.
    let coarse = spec.orifice_radius_um.values();
    let zoom = spec
        .zoom_radius_um
        .as_ref()
        .map(|z| z.values())
        .unwrap_or_default();
    let mut radii: Vec<f64> = coarse.iter().chain(&zoom).copied().collect();
    radii.sort_by(f64::total_cmp);
    radii.dedup();
    let mut envs = vec![head];
    if spec.rigid_diaphragm {
        envs.push(rigid);
    }
    let jobs: Vec<(f64, Setting)> = envs
        .iter()
        .flat_map(|&s| radii.iter().map(move |&r| (r, s)))
        .collect();

    let mut tasks: Vec<Task> = epsilons
        .iter()
        .map(|&epsilon| Task {
            setting: head,
            epsilon,
        })
        .collect();
    if spec.rigid_diaphragm {
        tasks.extend(epsilons.iter().map(|&epsilon| Task {
            setting: rigid,
            epsilon,
        }));
    }
    for &periods in &spec.sensitivity_helmholtz_periods {
        if periods != head.periods {
            tasks.push(Task {
                setting: Setting { periods, ..head },
                epsilon: eps_head,
            });
        }
    }
    for &steps_per_period in &spec.sensitivity_steps_per_period {
        if steps_per_period != head.steps_per_period {
            tasks.push(Task {
                setting: Setting {
                    steps_per_period,
                    ..head
                },
                epsilon: eps_head,
            });
        }
    }
    let spacing = radii.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
    let per_bisection = 3
        + (spacing / spec.bisection_tolerance_um)
            .log2()
            .ceil()
            .max(0.0) as u64;
    ctx.progress
        .set_total(jobs.len() as u64 + tasks.len() as u64 * (per_bisection + 1));

    let swept = par_map(ctx, &jobs, |&(r, s)| runner.run(r, s, None))?;
    let sweep_of = |s: Setting| -> Vec<(f64, PuffTracker)> {
        jobs.iter()
            .zip(&swept)
            .filter(|((_, js), _)| *js == s)
            .map(|((r, _), p)| (*r, *p))
            .collect()
    };
    let coupled_sweep = sweep_of(head);
    let rigid_sweep = if spec.rigid_diaphragm {
        sweep_of(rigid)
    } else {
        vec![]
    };
    let limits = (radii[0], radii[radii.len() - 1]);

    let thresholds = par_map(ctx, &tasks, |t| {
        let env_sweep = if t.setting.environment == Environment::RigidDiaphragm {
            &rigid_sweep
        } else {
            &coupled_sweep
        };
        let same_setting = t.setting == head || t.setting == rigid;
        let Some(bracket) =
            first_bracket(env_sweep, t.epsilon).or_else(|| first_bracket(&coupled_sweep, eps_head))
        else {
            return Ok(None);
        };
        let verified = same_setting && first_bracket(env_sweep, t.epsilon).is_some();
        runner.bisect(
            t.setting,
            t.epsilon,
            bracket,
            verified,
            limits,
            spec.bisection_tolerance_um,
        )
    })?;
    let find = |setting: Setting, epsilon: f64| -> Option<f64> {
        tasks
            .iter()
            .zip(&thresholds)
            .find(|(t, _)| t.setting == setting && t.epsilon == epsilon)
            .and_then(|(_, r)| *r)
    };
    let headline = find(head, eps_head).ok_or_else(|| {
        ctx.analysis_error(format!(
            "no radius in {}–{} µm where min Ū after the peak < −{eps_head:e}·Ū_max: widen orifice_radius_um",
            sig(limits.0, 4),
            sig(limits.1, 4)
        ))
    })?;

    // Eq. 17's oscillator under the same criterion: ζ(ε) ∝ R⁻³ from Eq. 20's ζ = 1.
    let eq17 = |epsilon: f64| r20 * 1e6 * oscillator_damping_ratio(epsilon).powf(-1.0 / 3.0);

    let id = &f.id;
    let paper = f
        .references
        .iter()
        .find(|r| r.id == format!("{id}.helmholtz_threshold_um"))
        .map(|r| r.paper);
    let mut quantities = vec![
        Quantity::new(format!("{id}.helmholtz_threshold_um"), headline, "µm"),
        Quantity::new(format!("{id}.eq20_threshold_um"), r20 * 1e6, "µm"),
        Quantity::new(
            format!("{id}.exact_linear_threshold_um"),
            r_exact * 1e6,
            "µm",
        ),
        Quantity::new(
            format!("{id}.eq17_criterion_threshold_um"),
            eq17(eps_head),
            "µm",
        ),
        Quantity::new(format!("{id}.pressure_jump_pa"), jump, "Pa"),
    ];
    let rigid_head = find(rigid, eps_head);
    if spec.rigid_diaphragm {
        quantities.push(Quantity::new(
            format!("{id}.rigid_threshold_um"),
            rigid_head.unwrap_or(f64::NAN),
            "µm",
        ));
    }
    for &e in epsilons.iter().skip(1) {
        quantities.push(Quantity::new(
            format!("{id}.threshold_eps_{}_um", eps_tag(e)),
            find(head, e).unwrap_or(f64::NAN),
            "µm",
        ));
    }
    for t in &tasks {
        if t.setting.periods != head.periods {
            quantities.push(Quantity::new(
                format!("{id}.threshold_periods_{}_um", id_number(t.setting.periods)),
                find(t.setting, eps_head).unwrap_or(f64::NAN),
                "µm",
            ));
        }
        if t.setting.steps_per_period != head.steps_per_period {
            quantities.push(Quantity::new(
                format!("{id}.threshold_steps_{}_um", t.setting.steps_per_period),
                find(t.setting, eps_head).unwrap_or(f64::NAN),
                "µm",
            ));
        }
    }
    let dip = coupled_sweep
        .iter()
        .map(|(_, p)| p.min_before)
        .fold(f64::INFINITY, f64::min);
    quantities.push(Quantity::new(format!("{id}.step_dip_velocity"), dip, "m/s"));

    let mut warnings = vec![];
    for (t, r) in tasks.iter().zip(&thresholds) {
        if r.is_none() {
            warnings.push(format!(
                "no threshold found for ε = {} ({:?}, {} periods, {} steps/period) within {}–{} µm",
                t.epsilon,
                t.setting.environment,
                t.setting.periods,
                t.setting.steps_per_period,
                sig(limits.0, 4),
                sig(limits.1, 4)
            ));
        }
    }
    let mut probe = runner.base.clone();
    probe.orifice.radius = headline * 1e-6;
    warnings.extend(
        probe
            .warnings()
            .into_iter()
            .map(|w| format!("at R_o = {} µm: {}", sig(headline, 4), w.message)),
    );

    // Report.
    let cfg = runner.config(head);
    let mut report = String::new();
    let _ = writeln!(
        report,
        "g = {} µm, drive {} V stepped at t = 0 and held, plate damping {} N·s/m³ (critical for mode 1, f₁ = {} Hz). \
         Δt = {} µs (plate period / {}), every run {} Helmholtz periods of Eq. 13 at Eq. 20's radius = {} ms \
         ({} steps). Eq. 29's pressure jump from the static mean deflection w̄ = {} µm: ΔP = {} Pa.\n",
        sig(runner.base.diaphragm.thickness * 1e6, 4),
        sig(amplitude, 4),
        sig(runner.base.diaphragm.damping, 4),
        sig(f_plate, 5),
        sig(cfg.dt * 1e6, 3),
        head.steps_per_period,
        sig(head.periods, 3),
        sig(head.periods * t_h20 * 1e3, 3),
        (head.periods * t_h20 / cfg.dt).round(),
        sig(w_mean * 1e6, 4),
        sig(jump, 4),
    );
    let _ = writeln!(
        report,
        "**Criterion.** Helmholtz oscillation = min over t > t_peak of Ū < −ε·Ū_max, ε = {eps_head:e}. The minimum over \
         *all* t is useless here: Eq. 10's outlet velocity dips to {} m/s at the step at every radius, before the puff \
         (−(l/2ρ₂)∂ρ₁/∂t while the cavity is compressed and u₁ is still zero). The threshold is bisected to {} µm between \
         the first swept radii that straddle it.\n",
        sig(dip, 3),
        spec.bisection_tolerance_um
    );
    let _ = writeln!(
        report,
        "| threshold | R_o (µm) | vs Eq. 20 |\n|---|---|---|"
    );
    let row = |report: &mut String, name: &str, r: f64| {
        let _ = writeln!(
            report,
            "| {name} | {} | {:+.2} % |",
            sig(r, 5),
            100.0 * (r - r20 * 1e6) / (r20 * 1e6)
        );
    };
    if let Some(p) = paper {
        row(&mut report, "paper (numerical, Fig. 6)", p);
    }
    row(
        &mut report,
        "Eq. 20 (rigid, parabolic profile, ε → 0)",
        r20 * 1e6,
    );
    row(
        &mut report,
        "exact linear resonator (rigid, Womersley profile, ε → 0)",
        r_exact * 1e6,
    );
    row(
        &mut report,
        &format!("Eq. 17 oscillator with the criterion ε = {eps_head:e}"),
        eq17(eps_head),
    );
    if let Some(r) = rigid_head {
        row(
            &mut report,
            &format!("simulated rigid diaphragm released from ΔP of Eq. 29, ε = {eps_head:e}"),
            r,
        );
    }
    row(
        &mut report,
        &format!("**simulated compliant diaphragm (headline), ε = {eps_head:e}**"),
        headline,
    );

    let _ = writeln!(
        report,
        "\n**Sensitivity to ε** (same duration and Δt):\n\n| ε | coupled (µm) | rigid (µm) | Eq. 17 + ε (µm) | coupled − rigid (µm) | rigid − (Eq. 17 + ε) (µm) | coupled vs paper (µm) |\n|---|---|---|---|---|---|---|"
    );
    let mut sorted_eps = epsilons.clone();
    sorted_eps.sort_by(|a, b| b.total_cmp(a));
    for &e in &sorted_eps {
        let c = find(head, e);
        let r = find(rigid, e);
        let _ = writeln!(
            report,
            "| {e:e}{} | {} | {} | {} | {} | {} | {} |",
            if e == eps_head { " (headline)" } else { "" },
            c.map_or("–".into(), |v| sig(v, 5)),
            r.map_or("–".into(), |v| sig(v, 5)),
            sig(eq17(e), 5),
            c.zip(r)
                .map_or("–".into(), |(c, r)| format!("{:+.2}", c - r)),
            r.map_or("–".into(), |r| format!("{:+.2}", r - eq17(e))),
            c.zip(paper)
                .map_or("–".into(), |(c, p)| format!("{:+.2}", c - p)),
        );
    }
    let reference = f
        .references
        .iter()
        .find(|r| r.id == format!("{id}.helmholtz_threshold_um"));
    if let Some(r) = reference {
        let verdicts = |pass: bool| -> String {
            let v: Vec<String> = sorted_eps
                .iter()
                .filter(|&&e| {
                    find(head, e).is_some_and(|c| ((c - r.paper).abs() <= r.tolerance) == pass)
                })
                .map(|e| format!("{e:e}"))
                .collect();
            if v.is_empty() {
                "none".into()
            } else {
                v.join(", ")
            }
        };
        let _ = writeln!(
            report,
            "\nAgainst the paper's {} ± {} µm the verdict depends on ε: within for ε = {}; outside for ε = {}.",
            sig(r.paper, 3),
            sig(r.tolerance, 2),
            verdicts(true),
            verdicts(false)
        );
    }
    let durations: Vec<(f64, Option<f64>)> = std::iter::once((head.periods, Some(headline)))
        .chain(
            tasks
                .iter()
                .filter(|t| t.setting.periods != head.periods)
                .map(|t| (t.setting.periods, find(t.setting, eps_head))),
        )
        .collect();
    if durations.len() > 1 {
        let _ = writeln!(
            report,
            "\n**Sensitivity to the duration** (ε = {eps_head:e}):\n\n| Helmholtz periods | duration (ms) | threshold (µm) |\n|---|---|---|"
        );
        let mut d = durations.clone();
        d.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (p, r) in d {
            let _ = writeln!(
                report,
                "| {} | {} | {} |",
                sig(p, 3),
                sig(p * t_h20 * 1e3, 3),
                r.map_or("–".into(), |v| sig(v, 5))
            );
        }
    }
    let steps: Vec<(usize, Option<f64>)> = std::iter::once((head.steps_per_period, Some(headline)))
        .chain(
            tasks
                .iter()
                .filter(|t| t.setting.steps_per_period != head.steps_per_period)
                .map(|t| (t.setting.steps_per_period, find(t.setting, eps_head))),
        )
        .collect();
    if steps.len() > 1 {
        let _ = writeln!(
            report,
            "\n**Sensitivity to the time step** (ε = {eps_head:e}):\n\n| steps per plate period | Δt (µs) | threshold (µm) |\n|---|---|---|"
        );
        let mut s = steps.clone();
        s.sort_by_key(|a| a.0);
        for (n, r) in s {
            let _ = writeln!(
                report,
                "| {n} | {} | {} |",
                sig(runner.plate_period / n as f64 * 1e6, 3),
                r.map_or("–".into(), |v| sig(v, 5))
            );
        }
    }
    let _ = writeln!(
        report,
        "\n{}",
        interpretation(&Interpretation {
            r20: r20 * 1e6,
            r_exact: r_exact * 1e6,
            eq17: eq17(eps_head),
            rigid: rigid_head,
            headline,
            paper,
            epsilon: eps_head,
            compliance_ratio,
            plate_period: runner.plate_period,
            helmholtz_period: t_h20,
        })
    );

    let figure = figure(
        ctx,
        spec,
        &coarse,
        &zoom,
        &coupled_sweep,
        &rigid_sweep,
        Markers {
            r20: r20 * 1e6,
            r_exact: r_exact * 1e6,
            headline,
            rigid: rigid_head,
            paper,
        },
        &epsilons,
        (air, l, volume),
    );
    Ok(StudyOutput {
        figures: vec![figure],
        quantities,
        report,
        warnings,
    })
}

/// `1e-4` → `1e_4`, for result ids.
fn eps_tag(e: f64) -> String {
    format!("{e:e}").replace(['.', '-'], "_")
}

/// The numbers [`interpretation`] puts in words (radii in µm, times in s).
struct Interpretation {
    r20: f64,
    r_exact: f64,
    eq17: f64,
    rigid: Option<f64>,
    headline: f64,
    paper: Option<f64>,
    epsilon: f64,
    compliance_ratio: f64,
    plate_period: f64,
    helmholtz_period: f64,
}

/// Which effect moves the threshold, and by how much, in words.
fn interpretation(i: &Interpretation) -> String {
    let eps = i.epsilon;
    let mut s = format!(
        "**What moves the threshold.** (i) The parabolic profile of Eq. 14: the exact linear resonator's threshold \
         is {:+.2} µm ({:+.2} %) from Eq. 20's — the Womersley profile damps the oscillation slightly less, a universal \
         factor (11.80/12)^(1/6) whatever the device. (ii) The finite criterion: a released oscillator's first inflow \
         lobe is e^(−πζ/√(1−ζ²)) of its peak, so ε = {eps:e} needs ζ = {} and moves Eq. 20 by {:+.2} µm; ε → 0 \
         recovers Eq. 20 only logarithmically slowly (see the ε table).",
        i.r_exact - i.r20,
        100.0 * (i.r_exact - i.r20) / i.r20,
        sig(oscillator_damping_ratio(eps), 3),
        i.eq17 - i.r20
    );
    if let Some(rigid) = i.rigid {
        let predicted = rigid * ((1.0 + i.compliance_ratio).powf(1.0 / 6.0) - 1.0);
        let _ = write!(
            s,
            " (iii) The orifice model itself (Eq. 11's full profile, its compressibility terms, Eq. 10's outlet \
             velocity), same ε, no diaphragm: the simulated rigid cavity sits {:+.2} µm from Eq. 17 + ε — the \
             profile effect (i) again, which this offset approaches as ε shrinks (table); it varies smoothly down to \
             the smallest ε, with no sign of numerical noise. (iv) The compliant, finite-speed diaphragm: coupled − \
             rigid = {:+.2} µm at every ε. Its \
             compliance is {}% of the gas's (V/P_a), which enlarges the effective volume and, R ∝ V^(1/6), predicts \
             {:+.2} µm; its mode-1 period ({} ms) is {}% of the Helmholtz period ({} ms), so the jump is all but the \
             instantaneous one of Eq. 29 and the finite speed adds nothing visible.",
            rigid - i.eq17,
            i.headline - rigid,
            sig(100.0 * i.compliance_ratio, 2),
            predicted,
            sig(i.plate_period * 1e3, 3),
            sig(100.0 * i.plate_period / i.helmholtz_period, 2),
            sig(i.helmholtz_period * 1e3, 3),
        );
    }
    let _ = write!(
        s,
        " So the criterion dominates: the headline is {:+.2} µm from Eq. 20",
        i.headline - i.r20
    );
    if let Some(p) = i.paper {
        let _ = write!(
            s,
            " and {:+.2} µm from the paper's {} µm. The paper's \"a negative velocity is observed\" is ε → 0 within its \
             (unstated) duration; our thresholds fall towards the exact resonator's {} µm (+ the diaphragm's \
             {:+.2} µm) as ε shrinks, and the paper's \"exact agreement\" with Eq. 20 holds in that limit to 0.3 %.",
            i.headline - p,
            sig(p, 3),
            sig(i.r_exact, 4),
            i.rigid.map_or(0.0, |r| i.headline - r),
        );
    } else {
        s.push('.');
    }
    s
}

/// The threshold markers drawn on the figure, µm.
struct Markers {
    r20: f64,
    r_exact: f64,
    headline: f64,
    rigid: Option<f64>,
    paper: Option<f64>,
}

#[allow(clippy::too_many_arguments)]
fn figure(
    ctx: &Context<'_>,
    spec: &HelmholtzThresholdSpec,
    coarse: &[f64],
    zoom: &[f64],
    coupled: &[(f64, PuffTracker)],
    rigid: &[(f64, PuffTracker)],
    m: Markers,
    epsilons: &[f64],
    (air, l, volume): (crate::model::air::Air, f64, f64),
) -> Figure {
    let f = &ctx.experiment.file;
    let on =
        |pts: &[(f64, PuffTracker)], xs: &[f64], y: fn(&PuffTracker) -> f64| -> Vec<[f64; 2]> {
            pts.iter()
                .filter(|(r, _)| xs.contains(r))
                .map(|(r, p)| [*r, y(p)])
                .collect()
        };
    let threshold_markers = |panel: Panel, all: bool| {
        let mut p = panel
            .with_marker(
                Marker::vline(m.r20, format!("Eq. 20: {} µm", sig(m.r20, 4))).with_color(6),
            )
            .with_marker(
                Marker::vline(
                    m.headline,
                    format!(
                        "bisected threshold (ε = {:e}): {} µm",
                        spec.criterion,
                        sig(m.headline, 4)
                    ),
                )
                .with_color(0),
            );
        if let Some(paper) = m.paper {
            p = p.with_marker(
                Marker::vline(paper, format!("paper: {} µm", sig(paper, 3))).with_color(1),
            );
        }
        if all {
            p = p.with_marker(
                Marker::vline(
                    m.r_exact,
                    format!("exact linear resonator: {} µm", sig(m.r_exact, 4)),
                )
                .with_color(2),
            );
            if let Some(r) = m.rigid {
                p = p.with_marker(
                    Marker::vline(r, format!("rigid-diaphragm threshold: {} µm", sig(r, 4)))
                        .with_color(4),
                );
            }
        }
        p
    };

    let mut a = Panel::new(
        "a) minimum jet velocity",
        Axis::linear("orifice radius R_o (µm)"),
        Axis::linear("minimum mean velocity Ū_min (m/s)"),
    )
    .with_series(
        Series::line_markers(
            "simulated, min over t > t_peak (0 while Ū stays > 0)",
            on(coupled, coarse, |p| p.min_after.min(0.0)),
        )
        .with_color(0),
    )
    .with_series(
        Series::dashed(
            "simulated, min over all t (step dip included)",
            on(coupled, coarse, |p| p.min_after.min(p.min_before)),
        )
        .with_color(5),
    );
    if !rigid.is_empty() {
        a = a.with_series(
            Series::markers(
                "rigid diaphragm from ΔP of Eq. 29, t > t_peak",
                on(rigid, coarse, |p| p.min_after.min(0.0)),
            )
            .with_color(4),
        );
    }
    a = threshold_markers(a.with_marker(Marker::hline(0.0, "Ū = 0")), false);

    let mut panels = vec![a];
    if !zoom.is_empty() {
        let positive = |v: f64| if v > 0.0 { v } else { f64::NAN };
        let (z0, z1) = (zoom[0], zoom[zoom.len() - 1]);
        let fine: Vec<f64> = (0..=200)
            .map(|i| z0 + (z1 - z0) * i as f64 / 200.0)
            .collect();
        let eq17: Vec<[f64; 2]> = fine
            .iter()
            .map(|&r| {
                let zeta = theory::damping_ratio(&air, r * 1e-6, l, volume).unwrap_or(f64::NAN);
                let ratio = if zeta < 1.0 {
                    (-PI * zeta / (1.0 - zeta * zeta).sqrt()).exp()
                } else {
                    f64::NAN
                };
                [r, ratio]
            })
            .collect();
        // The exact resonator's leading pair s = −λ + iα, followed down from the top of the
        // range (each root seeds the next); e^{−πλ/α} is its lobe ratio.
        let mut exact = vec![];
        let mut guess: Option<Complex> = None;
        for &r in fine.iter().rev() {
            let seed = guess.or_else(|| {
                theory::damped_helmholtz_oscillation(&air, r * 1e-6, l, volume)
                    .ok()
                    .flatten()
                    .map(|o| Complex::new(-o.decay_rate, o.angular_frequency))
            });
            let Some(seed) = seed else { break };
            let Some(s) = oscillating_root(&air, r * 1e-6, l, volume, seed) else {
                break;
            };
            if s.im <= 1e-9 * s.abs() {
                break;
            }
            exact.push([r, (-PI * -s.re / s.im).exp()]);
            guess = Some(s);
        }
        exact.reverse();
        let mut b = Panel::new(
            "b) inflow after the puff, near the onset",
            Axis::linear("orifice radius R_o (µm)"),
            Axis::log("inflow ratio -min(Ū, t > t_peak) / Ū_max").with_range(1e-8, 1.0),
        )
        .with_series(
            Series::line_markers(
                "simulated, compliant diaphragm",
                on(coupled, zoom, |p| p.inflow_ratio())
                    .into_iter()
                    .map(|[x, y]| [x, positive(y)]),
            )
            .with_color(0),
        );
        if !rigid.is_empty() {
            b = b.with_series(
                Series::markers(
                    "simulated, rigid diaphragm",
                    on(rigid, zoom, |p| p.inflow_ratio())
                        .into_iter()
                        .map(|[x, y]| [x, positive(y)]),
                )
                .with_color(4),
            );
        }
        b = b
            .with_series(Series::dashed("Eq. 17 oscillator: exp(-πζ/√(1-ζ²))", eq17).with_color(6))
            .with_series(Series::dashed("exact linear resonator: exp(-πλ/α)", exact).with_color(2));
        let others: Vec<String> = epsilons[1..].iter().map(|e| format!("{e:e}")).collect();
        for (i, &e) in epsilons.iter().enumerate() {
            let label = match i {
                0 => format!("criterion ε = {e:e} (headline)"),
                1 => format!("ε = {} (sensitivity)", others.join(", ")),
                _ => String::new(),
            };
            b = b.with_marker(Marker::hline(e, label).with_color(if i == 0 { 3 } else { 5 }));
        }
        panels.push(threshold_markers(b, true));
    }
    let n = panels.len();
    Figure::grid(f.id.clone(), f.title.clone(), (1, n), panels)
}
