//! The Fig. 6 computation: sweeps of the coupled (and rigid-diaphragm) pressure-jump
//! device over orifice radius, the threshold bisected for every criterion, duration
//! and time step of the file, and the linear theories it is separated against.

use crate::closed_form::helmholtz::{oscillating_root, threshold_radius};
use crate::complex::Complex;
use crate::experiment::load::{drive_amplitude, waveform};
use crate::experiment::spec::HelmholtzThresholdSpec;
use crate::experiment::studies::common::puff::PuffTracker;
use crate::experiment::studies::common::{config, modes, par_map, sig};
use crate::experiment::{Context, StudyError};
use crate::model::actuator::{Actuator, Environment, SimulationConfig};
use crate::model::air::Air;
use crate::model::cavity::CavityProcess;
use crate::model::device::Device;
use crate::model::drive::Waveform;
use crate::model::plate::Plate;
use crate::theory;
use serde::Serialize;
use std::f64::consts::PI;

/// Every number the Fig. 6 study found (radii in µm, times in s).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HelmholtzThresholdResult {
    /// Drive step, V.
    pub amplitude: f64,
    /// Diaphragm thickness (the scale g), m.
    pub diaphragm_thickness: f64,
    /// Plate damping d, N·s/m³.
    pub damping: f64,
    /// Mode-1 eigenfrequency of the plate, Hz.
    pub plate_frequency_hz: f64,
    /// Time step of the headline runs, s.
    pub dt: f64,
    /// Eq. 13's period at Eq. 20's radius, s: the unit of the run durations.
    pub helmholtz_period: f64,
    /// Eq. 20's threshold radius.
    pub eq20_um: f64,
    /// The exact linear resonator's threshold radius.
    pub exact_um: f64,
    /// Static mean deflection under the drive, m, and Eq. 29's pressure jump, Pa.
    pub mean_deflection: f64,
    /// Eq. 29's pressure jump, Pa.
    pub pressure_jump: f64,
    /// The diaphragm's volume compliance over the gas's isothermal V/P_a.
    pub compliance_ratio: f64,
    /// The headline criterion first, then the file's other criteria.
    pub epsilons: Vec<f64>,
    /// The headline setting (coupled, the file's duration and time step).
    pub head: Setting,
    /// The plotted radii and the finer ones near the onset.
    pub coarse: Vec<f64>,
    /// See `coarse`.
    pub zoom: Vec<f64>,
    /// The puff at every radius (both lists, sorted), compliant diaphragm.
    pub coupled_sweep: Vec<(f64, PuffTracker)>,
    /// The same, rigid diaphragm released from Eq. 29's jump (empty when not run).
    pub rigid_sweep: Vec<(f64, PuffTracker)>,
    /// Every bisected threshold.
    pub thresholds: Vec<Threshold>,
    /// Smallest and largest radius swept.
    pub limits: (f64, f64),
    /// The headline threshold.
    pub headline: f64,
    /// The device's own warnings at the headline radius.
    pub headline_warnings: Vec<String>,
    /// Eq. 17's and the exact resonator's inflow ratio across the zoomed radii.
    pub inflow_theory: Option<InflowTheory>,
}

/// How one run is made: environment, duration (in Eq. 13 periods at Eq. 20's radius)
/// and time steps per plate period.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Setting {
    /// Compliant or rigid diaphragm.
    pub environment: Environment,
    /// Duration, Helmholtz periods.
    pub periods: f64,
    /// Time steps per plate period.
    pub steps_per_period: usize,
}

/// One bisected threshold.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Threshold {
    /// How the runs were made.
    pub setting: Setting,
    /// The criterion ε.
    pub epsilon: f64,
    /// The radius, µm (None: not found within the swept radii).
    pub radius_um: Option<f64>,
}

/// The linear theories' inflow ratio after a released jump, near the onset.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InflowTheory {
    /// (R_o µm, e^{−πζ/√(1−ζ²)}) of Eq. 17's oscillator.
    pub eq17: Vec<[f64; 2]>,
    /// (R_o µm, e^{−πλ/α}) of the exact resonator's leading pair.
    pub exact: Vec<[f64; 2]>,
}

impl HelmholtzThresholdResult {
    /// The threshold of a setting and criterion, if one was bisected and found.
    pub fn find(&self, setting: Setting, epsilon: f64) -> Option<f64> {
        self.thresholds
            .iter()
            .find(|t| t.setting == setting && t.epsilon == epsilon)
            .and_then(|t| t.radius_um)
    }

    /// The rigid-diaphragm version of the headline setting.
    pub fn rigid(&self) -> Setting {
        Setting {
            environment: Environment::RigidDiaphragm,
            ..self.head
        }
    }

    /// The headline criterion.
    pub fn epsilon(&self) -> f64 {
        self.epsilons[0]
    }

    /// The plate's mode-1 period, s.
    pub fn plate_period(&self) -> f64 {
        1.0 / self.plate_frequency_hz
    }

    /// The step's dip: the smallest Ū before the peak over the compliant sweep, m/s.
    pub fn step_dip(&self) -> f64 {
        self.coupled_sweep
            .iter()
            .map(|(_, p)| p.min_before)
            .fold(f64::INFINITY, f64::min)
    }

    /// Eq. 17's oscillator under criterion ε: ζ(ε) ∝ R⁻³ from Eq. 20's ζ = 1, µm.
    pub fn eq17_um(&self, epsilon: f64) -> f64 {
        self.eq20_um * oscillator_damping_ratio(epsilon).powf(-1.0 / 3.0)
    }
}

/// Runs the Fig. 6 study.
pub fn compute(
    ctx: &Context<'_>,
    spec: &HelmholtzThresholdSpec,
) -> Result<HelmholtzThresholdResult, StudyError> {
    let f = &ctx.experiment.file;
    let me = |e| ctx.model_error(e);
    let base = ctx.device()?;
    let air = base.air;
    let (l, volume) = (base.orifice.length, base.cavity_volume());
    let f_plate = modes(ctx, &base, &f.grid, 1)?.fundamental().frequency_hz;
    let r20 = theory::helmholtz_threshold_radius(&air, l, volume).map_err(me)?;
    let r_exact = threshold_radius(&air, l, volume).map_err(me)?;
    let t_h20 = 1.0 / theory::helmholtz_frequency_hz(&air, r20, l, volume).map_err(me)?;
    let amplitude = drive_amplitude(&f.drive, &base);
    let (w_mean, jump, compliance_ratio) =
        released_jump(&base, f.grid.diaphragm_nodes, amplitude).map_err(me)?;
    let runner = Runner {
        ctx,
        drive: waveform(&f.drive, amplitude, 0.0),
        plate_period: 1.0 / f_plate,
        helmholtz_period: t_h20,
        initial_pressure: air.ambient_pressure + jump,
        process: ctx.cavity_process()?,
        base,
    };
    let head = Setting {
        environment: Environment::Coupled,
        periods: spec.helmholtz_periods,
        steps_per_period: f.grid.steps_per_period,
    };
    let epsilons = criteria(spec);
    let plan = Plan::new(spec, head, &epsilons);
    let (coupled_sweep, rigid_sweep, thresholds) = plan.run(ctx, &runner, spec)?;
    let limits = plan.limits();
    let eps_head = spec.criterion;
    let headline = thresholds
        .iter()
        .find(|t| t.setting == head && t.epsilon == eps_head)
        .and_then(|t| t.radius_um)
        .ok_or_else(|| {
            ctx.analysis_error(format!(
                "no radius in {}–{} µm where min Ū after the peak < −{eps_head:e}·Ū_max: widen orifice_radius_um",
                sig(limits.0, 4),
                sig(limits.1, 4)
            ))
        })?;
    let mut probe = runner.base.clone();
    probe.orifice.radius = headline * 1e-6;
    let zoom = plan.zoom.clone();
    Ok(HelmholtzThresholdResult {
        amplitude,
        diaphragm_thickness: runner.base.diaphragm.thickness,
        damping: runner.base.diaphragm.damping,
        plate_frequency_hz: f_plate,
        dt: runner.config(head).dt,
        helmholtz_period: t_h20,
        eq20_um: r20 * 1e6,
        exact_um: r_exact * 1e6,
        mean_deflection: w_mean,
        pressure_jump: jump,
        compliance_ratio,
        epsilons,
        head,
        coarse: plan.coarse,
        inflow_theory: (!zoom.is_empty()).then(|| inflow_theory(&zoom, (air, l, volume))),
        zoom,
        coupled_sweep,
        rigid_sweep,
        thresholds,
        limits,
        headline,
        headline_warnings: probe.warnings().into_iter().map(|w| w.message).collect(),
    })
}

/// The headline criterion first, then the file's other criteria (without repeats).
pub(super) fn criteria(spec: &HelmholtzThresholdSpec) -> Vec<f64> {
    let mut epsilons = vec![spec.criterion];
    for &e in &spec.sensitivity_criteria {
        if !epsilons.contains(&e) {
            epsilons.push(e);
        }
    }
    epsilons
}

/// The static mean deflection under the drive (m), Eq. 29's pressure jump from it (Pa),
/// and the diaphragm's volume compliance against the gas's isothermal V/P_a: the
/// diaphragm enlarges the resonator's effective volume.
fn released_jump(
    base: &Device,
    nodes: usize,
    amplitude: f64,
) -> crate::error::Result<(f64, f64, f64)> {
    let air = base.air;
    let plate = Plate::new(base.plate_spec(nodes))?;
    let w_static = plate.static_deflection(0.0, amplitude)?;
    let w_mean = plate.mean_deflection(&w_static);
    let jump = theory::pressure_jump(&air, w_mean, base.cavity_height)?;
    // Volume the diaphragm gives way per pascal of cavity pressure.
    let plate_compliance = plate
        .swept_volume(&plate.static_deflection(1.0, 0.0)?)
        .abs();
    let compliance_ratio = plate_compliance / (base.cavity_volume() / air.ambient_pressure);
    Ok((w_mean, jump, compliance_ratio))
}

/// The runs of the study: the sweeps (both environments) and the bisections.
pub(super) struct Plan {
    head: Setting,
    rigid: Option<Setting>,
    coarse: Vec<f64>,
    zoom: Vec<f64>,
    /// Both lists, sorted, without repeats.
    pub(super) radii: Vec<f64>,
    /// The sweep's runs: (radius µm, setting).
    pub(super) jobs: Vec<(f64, Setting)>,
    /// The bisections: (setting, criterion).
    pub(super) tasks: Vec<(Setting, f64)>,
}

/// The sweeps of the compliant and the rigid diaphragm, and every threshold.
type Swept = (
    Vec<(f64, PuffTracker)>,
    Vec<(f64, PuffTracker)>,
    Vec<Threshold>,
);

impl Plan {
    pub(super) fn new(spec: &HelmholtzThresholdSpec, head: Setting, epsilons: &[f64]) -> Plan {
        let rigid = Setting {
            environment: Environment::RigidDiaphragm,
            ..head
        };
        let eps_head = epsilons[0];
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
        let mut tasks: Vec<(Setting, f64)> = epsilons.iter().map(|&e| (head, e)).collect();
        if spec.rigid_diaphragm {
            tasks.extend(epsilons.iter().map(|&e| (rigid, e)));
        }
        for &periods in &spec.sensitivity_helmholtz_periods {
            if periods != head.periods {
                tasks.push((Setting { periods, ..head }, eps_head));
            }
        }
        for &steps_per_period in &spec.sensitivity_steps_per_period {
            if steps_per_period != head.steps_per_period {
                let setting = Setting {
                    steps_per_period,
                    ..head
                };
                tasks.push((setting, eps_head));
            }
        }
        Plan {
            head,
            rigid: spec.rigid_diaphragm.then_some(rigid),
            coarse,
            zoom,
            radii,
            jobs,
            tasks,
        }
    }

    fn limits(&self) -> (f64, f64) {
        (self.radii[0], self.radii[self.radii.len() - 1])
    }

    /// Runs of one bisection from a sweep bracket (the widest spacing of the swept
    /// radii) down to the tolerance, and the bracket's check: what the progress counts.
    pub(super) fn per_bisection(&self, spec: &HelmholtzThresholdSpec) -> f64 {
        let spacing = self
            .radii
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(0.0, f64::max);
        let halvings = (spacing / spec.bisection_tolerance_um).log2().ceil();
        3.0 + if halvings.is_finite() {
            halvings.max(0.0)
        } else {
            0.0
        }
    }

    /// Sweeps, then bisects every task from the first bracket of its environment's
    /// sweep (or the headline's).
    fn run(
        &self,
        ctx: &Context<'_>,
        runner: &Runner<'_>,
        spec: &HelmholtzThresholdSpec,
    ) -> Result<Swept, StudyError> {
        let (head, eps_head) = (self.head, spec.criterion);
        let swept = par_map(ctx, &self.jobs, |&(r, s)| runner.run(r, s, None))?;
        let sweep_of = |s: Setting| -> Vec<(f64, PuffTracker)> {
            self.jobs
                .iter()
                .zip(&swept)
                .filter(|((_, js), _)| *js == s)
                .map(|((r, _), p)| (*r, *p))
                .collect()
        };
        let coupled_sweep = sweep_of(head);
        let rigid_sweep = self.rigid.map(sweep_of).unwrap_or_default();
        let limits = self.limits();
        let found = par_map(ctx, &self.tasks, |&(setting, epsilon)| {
            let env_sweep = if setting.environment == Environment::RigidDiaphragm {
                &rigid_sweep
            } else {
                &coupled_sweep
            };
            let same_setting = setting == head || Some(setting) == self.rigid;
            let Some(bracket) = first_bracket(env_sweep, epsilon)
                .or_else(|| first_bracket(&coupled_sweep, eps_head))
            else {
                return Ok(None);
            };
            let verified = same_setting && first_bracket(env_sweep, epsilon).is_some();
            runner.bisect(
                setting,
                epsilon,
                bracket,
                verified,
                limits,
                spec.bisection_tolerance_um,
            )
        })?;
        let thresholds = self
            .tasks
            .iter()
            .zip(found)
            .map(|(&(setting, epsilon), radius_um)| Threshold {
                setting,
                epsilon,
                radius_um,
            })
            .collect();
        Ok((coupled_sweep, rigid_sweep, thresholds))
    }
}

/// Eq. 17's and the exact resonator's first-lobe inflow ratio on 201 radii across the
/// zoomed range.
fn inflow_theory(zoom: &[f64], (air, l, volume): (Air, f64, f64)) -> InflowTheory {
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
    InflowTheory { eq17, exact }
}

/// What every run needs.
struct Runner<'a> {
    ctx: &'a Context<'a>,
    base: Device,
    drive: Waveform,
    plate_period: f64,
    helmholtz_period: f64,
    initial_pressure: f64,
    process: CavityProcess,
}

impl Runner<'_> {
    fn config(&self, s: Setting) -> SimulationConfig {
        let f = &self.ctx.experiment.file;
        let mut cfg = config(
            &f.grid,
            self.plate_period / s.steps_per_period as f64,
            s.environment,
            self.process,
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
            if actuator.poll_due() {
                self.ctx.check_cancelled()?;
            }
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
pub(super) fn oscillator_damping_ratio(epsilon: f64) -> f64 {
    let l = (1.0 / epsilon).ln();
    l / (PI * PI + l * l).sqrt()
}
