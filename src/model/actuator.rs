//! The coupled actuator: diaphragm + PZT, cavity and orifice advanced together.
//!
//! One step n → n+1 (Δt fixed):
//! 1. the plate's unloaded response is formed once ([`PlateStepper::begin_step`]), between
//!    the factorisation and the back substitution of the orifice's first linearisation of
//!    step 2, which does not depend on it ([`Orifice::linearise_with`]): its dependency
//!    chains then overlap the end of the one and the start of the other (each part is
//!    ~10³ instructions, more than the processor looks ahead, so independent parts
//!    overlap only where they meet in the instruction stream: measured 7 % faster at
//!    N = 20 than after the linearisation);
//! 2. the end-of-step cavity pressure P solves P = P_eos(M(P)/V(P)) with
//!    M(P) = M^n − Δt(ṁ^n + ṁ(P))/2: the plate's swept volume is affine in P (O(1) per
//!    evaluation), and the orifice step is linearised in P about a predicted pressure
//!    (quadratic extrapolation), with one factorisation and one back substitution, which
//!    give the step and dŪ/dP (the latter from an adjoint carried along; the profile's
//!    derivative is finished in the commit, off the balance's path:
//!    [`Orifice::linearise`]). The scalar balance is then solved in closed form
//!    ([`PressureBalance`]); only when its estimated linearisation error exceeds 1e-15 P_a
//!    does the step relinearise about the new pressure (the corrector: a voltage step, the
//!    first steps from rest). One orifice solve per step in steady operation, where the
//!    secant iteration this replaced needed two;
//! 3. the orifice and plate commit, M^{n+1} = M^n − Δt(ṁ^n + ṁ^{n+1})/2 and
//!    P^{n+1} = P_eos(M^{n+1}/V^{n+1}).
//!
//! All three parts are second order in time, and mass is conserved to round-off.
//!
//! The jet velocity Ū reported is the cross-section mean of the *outlet* velocity u₂
//! (Eq. 10), the velocity the jet leaves with; the inlet mean Ū₁ is reported too.
//!
//! Environments: `Coupled` (the actuator), `Vacuum` (P_c held at P_a, no orifice: the
//! bare plate of Fig. 2) and `RigidDiaphragm` (cavity + orifice only: the Helmholtz
//! resonator of Eqs. 13–21).

use crate::error::{ModelError, Result, require_grid, require_positive};
use crate::model::cavity::{CavityProcess, CavityState, GasLaw, PressureBalance};
use crate::model::device::{Device, Warning};
use crate::model::drive::Waveform;
use crate::model::orifice::{Orifice, OrificeStepInput, outlet_velocity};
use crate::model::plate::{Plate, PlateStepper};

/// Which subsystems take part.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Environment {
    /// Plate, cavity and orifice coupled.
    Coupled,
    /// The plate alone, with the cavity pressure held at ambient.
    Vacuum,
    /// Cavity and orifice with a motionless diaphragm.
    RigidDiaphragm,
}

/// Numerical settings of a simulation.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SimulationConfig {
    /// Time step Δt, s.
    pub dt: f64,
    /// Radial nodes of the plate, N_d.
    pub diaphragm_nodes: usize,
    /// Radial nodes of the orifice, N_o.
    pub orifice_nodes: usize,
    /// Which subsystems take part.
    pub environment: Environment,
    /// Keep the two compressibility terms of Eq. 11.
    pub compressible_terms: bool,
    /// Initial cavity pressure, Pa (None: ambient). A free Helmholtz oscillation
    /// starts from a pressure jump.
    pub initial_cavity_pressure: Option<f64>,
    /// The cavity gas's process (default isothermal, the paper's); an adiabatic or
    /// polytropic one takes γ from the gas ([`crate::library::gases::GasThermo::gamma`]).
    #[serde(default)]
    pub cavity_process: CavityProcess,
}

impl SimulationConfig {
    /// The paper's resolution: ~20 points in the plate and the orifice.
    pub fn new(dt: f64) -> SimulationConfig {
        SimulationConfig {
            dt,
            diaphragm_nodes: 20,
            orifice_nodes: 20,
            environment: Environment::Coupled,
            compressible_terms: true,
            initial_cavity_pressure: None,
            cavity_process: CavityProcess::Isothermal,
        }
    }
}

/// Everything observable after a step.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Sample {
    /// Time, s.
    pub time: f64,
    /// Drive voltage, V.
    pub voltage: f64,
    /// Jet velocity Ū: cross-section mean of the outlet velocity u₂ (Eq. 10), m/s.
    pub jet_velocity: f64,
    /// Cross-section mean of the inlet velocity u₁, m/s.
    pub inlet_velocity: f64,
    /// Centre deflection w(0), m.
    pub centre_deflection: f64,
    /// Mean deflection w̄ = ΔV/(πR_d²), m.
    pub mean_deflection: f64,
    /// Swept volume ΔV, m³.
    pub swept_volume: f64,
    /// Rate of swept volume dΔV/dt, m³/s.
    pub swept_volume_rate: f64,
    /// Cavity pressure P_c, Pa.
    pub cavity_pressure: f64,
    /// Cavity density ρ_c, kg/m³.
    pub cavity_density: f64,
    /// Gas mass in the cavity M, kg.
    pub cavity_mass: f64,
    /// Mass flow out of the cavity ṁ (inlet), kg/s.
    pub mass_flow: f64,
}

/// Receives every sample of a run (and the actuator, for profiles).
pub trait Observer {
    /// Called after each step.
    fn observe(&mut self, sample: &Sample, actuator: &Actuator);
}

impl<F: FnMut(&Sample, &Actuator)> Observer for F {
    fn observe(&mut self, sample: &Sample, actuator: &Actuator) {
        self(sample, actuator)
    }
}

/// Estimated linearisation error of the end-of-step pressure, relative to ambient
/// pressure, above which a step relinearises the orifice about the new pressure: 1e-10 Pa
/// at sea level, 1e5 times below the 1e-10 residual tolerance of the secant iteration this
/// replaced, and about 7 ulps of the pressure itself.
const LINEARISATION_TOLERANCE: f64 = 1e-15;
/// Linearisations allowed per step before the step is declared diverged.
const MAX_CORRECTIONS: usize = 30;

/// Jet Mach number (on the cavity gas's sound speed at ambient) taken as runaway growth. The orifice
/// model is a low-Mach one; a jet beyond Mach 10 is a diverging solution, not a flow.
pub const RUNAWAY_MACH: f64 = 10.0;

/// The end of a step, as its checks see it.
struct StepEnds {
    cavity: CavityState,
    swept: f64,
    centre: f64,
    outlet: f64,
}

impl StepEnds {
    /// True when the step may be accepted: a physical cavity state (finite, positive mass
    /// and volume, finite pressure), finite plate and jet values, and no runaway growth
    /// (see [`StepEnds::diagnose`]). The comparisons are false for a NaN, and combined
    /// without short circuits, so that the test compiles to a few compares and one branch.
    #[inline(always)]
    fn within(&self, diaphragm_radius: f64, runaway_speed: f64) -> bool {
        let c = &self.cavity;
        let finite = |x: f64| x.abs() < f64::INFINITY;
        (c.mass > 0.0)
            & (c.mass < f64::INFINITY)
            & (c.volume > 0.0)
            & (c.volume < f64::INFINITY)
            & finite(c.pressure)
            & finite(self.swept)
            & (self.centre.abs() <= diaphragm_radius)
            & (self.outlet.abs() <= runaway_speed)
    }

    /// The error of a step [`StepEnds::within`] refused, in the order of the checks: a
    /// non-physical cavity, non-finite values, then runaway growth (states no plate or
    /// low-Mach orifice model can describe, caught while the numbers are still finite so
    /// the error says when).
    #[cold]
    #[inline(never)]
    fn diagnose(&self, time: f64, diaphragm_radius: f64) -> ModelError {
        let c = &self.cavity;
        let what = if !c.is_physical() || !c.pressure.is_finite() {
            format!(
                "non-physical cavity state (mass {:e} kg, volume {:e} m³)",
                c.mass, c.volume
            )
        } else if !(self.swept.is_finite() && self.centre.is_finite() && self.outlet.is_finite()) {
            "non-finite diaphragm deflection or jet velocity".into()
        } else if self.centre.abs() > diaphragm_radius {
            format!(
                "runaway growth: centre deflection {:.3e} m exceeds the diaphragm radius {:.3e} m",
                self.centre, diaphragm_radius
            )
        } else {
            format!(
                "runaway growth: jet velocity {:.3e} m/s exceeds {RUNAWAY_MACH} × the cavity gas's sound speed",
                self.outlet
            )
        };
        ModelError::Diverged { time, what }
    }
}

/// The coupled actuator simulation.
#[derive(Debug, Clone)]
pub struct Actuator {
    device: Device,
    config: SimulationConfig,
    plate: PlateStepper,
    orifice: Option<Orifice>,
    rest_volume: f64,
    cavity: CavityState,
    /// P_c at the two previous steps (n−1, n−2), for the predictor.
    previous_pressure: (f64, f64),
    mass_flow: f64,
    sample: Sample,
    steps: u64,
    /// The step count at which [`Actuator::poll_due`] is next true: the first multiple of
    /// `poll_interval` not below `steps`, kept by each step so that a loop's poll test is a
    /// comparison (it was two integer divisions a step, ≈ 5 % of a design run's loop).
    next_poll: u64,
    /// [`Actuator::poll_interval`].
    poll_interval: u64,
    evaluations: u64,
    warnings: Vec<Warning>,
    /// The cavity's equation of state.
    gas: GasLaw,
    /// π R_o², m².
    orifice_area: f64,
    /// 1/(π R_d²), 1/m².
    inv_diaphragm_area: f64,
    /// [`RUNAWAY_MACH`] × the speed of sound, m/s.
    runaway_speed: f64,
}

impl Actuator {
    /// Builds the simulation at rest (cavity at `initial_cavity_pressure` or ambient).
    pub fn new(device: Device, config: SimulationConfig) -> Result<Actuator> {
        device.validate()?;
        require_positive("time_step", config.dt)?;
        config.cavity_process.validate()?;
        require_grid("orifice_nodes", config.orifice_nodes, 3, 100_000)?;
        let plate = PlateStepper::new(
            Plate::new(device.plate_spec(config.diaphragm_nodes))?,
            config.dt,
        )?;
        let orifice = match config.environment {
            Environment::Vacuum => None,
            _ => {
                let mut o = Orifice::with_slip(
                    device.orifice,
                    device.air,
                    config.orifice_nodes,
                    config.dt,
                    device.orifice_slip,
                )?;
                o.set_compressible_terms(config.compressible_terms);
                Some(o)
            }
        };
        let rest_volume = device.cavity_volume();
        let p0 = match config.initial_cavity_pressure {
            Some(p) => require_positive("initial_cavity_pressure", p)?,
            None => device.air.ambient_pressure,
        };
        let gas = GasLaw::new(&device.air, config.cavity_process);
        let cavity = CavityState::at_pressure(p0, rest_volume, &gas);
        let warnings = device.warnings();
        let sample = Sample {
            cavity_pressure: cavity.pressure,
            cavity_density: cavity.density,
            cavity_mass: cavity.mass,
            ..Sample::default()
        };
        Ok(Actuator {
            config,
            plate,
            orifice,
            rest_volume,
            cavity,
            previous_pressure: (p0, p0),
            mass_flow: 0.0,
            sample,
            steps: 0,
            next_poll: 0,
            poll_interval: poll_interval(&config),
            evaluations: 0,
            warnings,
            gas,
            orifice_area: std::f64::consts::PI * device.orifice.radius.powi(2),
            inv_diaphragm_area: 1.0 / (std::f64::consts::PI * device.diaphragm.radius.powi(2)),
            runaway_speed: RUNAWAY_MACH * gas.sound_speed(),
            device,
        })
    }

    /// The device simulated.
    pub fn device(&self) -> &Device {
        &self.device
    }

    /// The numerical settings.
    pub fn config(&self) -> &SimulationConfig {
        &self.config
    }

    /// Physical-regime warnings of the device.
    pub fn warnings(&self) -> &[Warning] {
        &self.warnings
    }

    /// The latest sample.
    pub fn sample(&self) -> &Sample {
        &self.sample
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.sample.time
    }

    /// Mean number of corrector evaluations (orifice trial steps) per step so far.
    pub fn evaluations_per_step(&self) -> f64 {
        self.evaluations as f64 / self.steps.max(1) as f64
    }

    /// The plate stepper (deflection profile, grid).
    pub fn plate(&self) -> &PlateStepper {
        &self.plate
    }

    /// The orifice solver, if the environment has one.
    pub fn orifice(&self) -> Option<&Orifice> {
        self.orifice.as_ref()
    }

    /// The orifice solver, for tests that switch its algorithm.
    #[cfg(test)]
    pub(crate) fn orifice_mut(&mut self) -> Option<&mut Orifice> {
        self.orifice.as_mut()
    }

    /// Deflection profile: (node radii, w) including the clamped edge, m.
    pub fn deflection_profile(&self) -> (Vec<f64>, Vec<f64>) {
        let r = self.plate.plate().grid().nodes.clone();
        let mut w = self.plate.deflection();
        w.push(0.0);
        (r, w)
    }

    /// Replaces the diaphragm state (deflection and velocity at the free nodes, e.g. a
    /// mode shape for a ring-down). Only meaningful before the first step.
    pub fn set_diaphragm_state(&mut self, deflection: &[f64], velocity: &[f64]) -> Result<()> {
        let n = self.plate.deflection().len();
        if deflection.len() != n || velocity.len() != n {
            return Err(ModelError::InvalidParameter {
                name: "diaphragm_state",
                value: deflection.len() as f64,
                allowed: format!("{n} values (the free plate nodes)"),
            });
        }
        self.plate.set_state(deflection, velocity);
        let swept = self.plate.plate().swept_volume(deflection);
        self.sample.swept_volume = swept;
        self.sample.centre_deflection = deflection[0];
        self.sample.mean_deflection = self.plate.plate().mean_deflection(deflection);
        Ok(())
    }

    /// Advances one step under `drive`.
    // Long (≈90 lines) on purpose: the coupled step of the module docs, read top to
    // bottom in one place (plate predictor, orifice linearisation, cavity balance,
    // commit); split, its hot state would pass through many small calls.
    pub fn step(&mut self, drive: &Waveform) -> Result<&Sample> {
        let dt = self.config.dt;
        let t0 = self.sample.time;
        let t1 = t0 + dt;
        // V(t0) is the voltage the previous step ended with (one waveform evaluation
        // per step); a drive changed between steps takes effect from the next one.
        let v_start = if self.steps == 0 {
            drive.voltage(t0)
        } else {
            self.sample.voltage
        };
        let v_end = drive.voltage(t1);
        let v_mean = 0.5 * (v_start + v_end);
        let air = self.device.air;
        let old = self.cavity;
        let rigid = self.config.environment == Environment::RigidDiaphragm;
        let (new_cavity, pressure_mean, mass_flow, inlet) = if self.orifice.is_some() {
            self.balance_pressure(v_mean, t1)?
        } else {
            // Vacuum: both faces of the plate at ambient.
            self.plate.begin_step();
            (old, 0.0, 0.0, 0.0)
        };
        if !rigid {
            self.plate.commit(pressure_mean, v_mean);
        }
        // ∫w dA is kept in O(1) per step by the plate (the same trapezoidal identity as the
        // state), and equals the cavity's own ΔV to round-off.
        let swept = if rigid {
            0.0
        } else {
            self.plate.swept_volume()
        };
        let centre = if rigid {
            0.0
        } else {
            self.plate.centre_deflection()
        };
        let swept_rate = if rigid {
            0.0
        } else {
            self.plate.swept_volume_rate()
        };
        // Eq. 10 at the new time level: ∂ρ₁/∂t from the cavity's own balance
        // (V dρ/dt = dM/dt + ρ dΔV/dt), not the step difference, which belongs to the
        // mid-step and would make the reported jet velocity first order in Δt.
        let outlet = if self.orifice.is_some() {
            let density_rate = (-mass_flow + new_cavity.density * swept_rate) / new_cavity.volume;
            outlet_velocity(
                inlet,
                new_cavity.density,
                air.ambient_density,
                density_rate,
                self.device.orifice.length,
            )
        } else {
            0.0
        };
        // Every check of the step in one branch-free test: the common case pays a few
        // comparisons, and only a failed step works out which check failed.
        let ends = StepEnds {
            cavity: new_cavity,
            swept,
            centre,
            outlet,
        };
        if !ends.within(self.device.diaphragm.radius, self.runaway_speed) {
            return Err(ends.diagnose(t1, self.device.diaphragm.radius));
        }
        self.previous_pressure = (old.pressure, self.previous_pressure.0);
        self.cavity = new_cavity;
        self.mass_flow = mass_flow;
        self.count_step();
        self.sample = Sample {
            time: self.steps as f64 * dt,
            voltage: v_end,
            jet_velocity: outlet,
            inlet_velocity: inlet,
            centre_deflection: centre,
            mean_deflection: swept * self.inv_diaphragm_area,
            swept_volume: swept,
            swept_volume_rate: swept_rate,
            cavity_pressure: new_cavity.pressure,
            cavity_density: new_cavity.density,
            cavity_mass: new_cavity.mass,
            mass_flow,
        };
        Ok(&self.sample)
    }

    /// The end-of-step cavity state of a coupled step: the orifice step linearised about
    /// a predicted pressure (one factorisation and back substitution), the scalar balance of
    /// [`PressureBalance`] solved in closed form, and a relinearisation about the new
    /// pressure only while the estimated linearisation error is above tolerance. Returns
    /// the state, the step-mean net pressure on the plate, the mass flow and the mean inlet
    /// velocity; commits the orifice.
    fn balance_pressure(&mut self, v_mean: f64, t1: f64) -> Result<(CavityState, f64, f64, f64)> {
        let air = self.device.air;
        let pa = air.ambient_pressure;
        let old = self.cavity;
        let rigid = self.config.environment == Environment::RigidDiaphragm;
        let (plate, orifice) = (&mut self.plate, self.orifice.as_mut().expect("an orifice"));
        // V = V₀ − ΔV with ΔV affine in the step-mean net pressure P_a − (Pⁿ + x)/2.
        let volume_slope = if rigid {
            0.0
        } else {
            0.5 * plate.swept_volume_per_pressure()
        };
        // Predictor: quadratic extrapolation of P.
        let (p_1, p_2) = self.previous_pressure;
        let mut trial = 3.0 * old.pressure - 3.0 * p_1 + p_2;
        // The plate's unloaded response inside the first linearisation (module docs, 1).
        let mut plate_pending = !rigid;
        for evaluation in 1..=MAX_CORRECTIONS {
            let linear = orifice.linearise_with(
                &OrificeStepInput {
                    inlet_pressure_old: old.pressure,
                    inlet_pressure_new: trial,
                    inlet_density_old: old.density,
                    inlet_density_new: self.gas.density(trial),
                },
                self.gas.density_slope(trial),
                || {
                    if plate_pending {
                        plate.begin_step();
                        plate_pending = false;
                    }
                },
            );
            let swept = if rigid {
                0.0
            } else {
                plate.trial_swept_volume(pa - 0.5 * (old.pressure + trial), v_mean)
            };
            let balance = PressureBalance {
                trial_pressure: trial,
                volume: self.rest_volume - swept,
                volume_slope,
                mean_velocity: linear.step.mean_inlet_velocity,
                mean_velocity_slope: linear.mean_inlet_velocity_slope,
                mass: old.mass,
                mass_flow: self.mass_flow,
                half_dt: 0.5 * self.config.dt,
                orifice_area: self.orifice_area,
            }
            .solve(&self.gas);
            let change = balance.pressure_change;
            if !(change.is_finite() && balance.state.pressure.is_finite()) {
                break;
            }
            if balance.linearisation_error <= LINEARISATION_TOLERANCE * pa {
                orifice.commit_linearised(change);
                self.evaluations += evaluation as u64;
                let x = trial + change;
                return Ok((
                    balance.state,
                    pa - 0.5 * (old.pressure + x),
                    balance.mass_flow,
                    balance.mean_velocity,
                ));
            }
            trial += change;
        }
        Err(ModelError::Diverged {
            time: t1,
            what: format!(
                "cavity pressure iteration did not converge (predicted pressure {trial:e} Pa after {MAX_CORRECTIONS} evaluations)"
            ),
        })
    }

    /// Runs until `t_end` (s), calling `observer` after every step.
    pub fn run(
        &mut self,
        drive: &Waveform,
        t_end: f64,
        observer: &mut impl Observer,
    ) -> Result<()> {
        self.run_cancellable(drive, t_end, observer, &|| false)
    }

    /// [`run`](Self::run), asking `stop` every [`poll_interval`](Self::poll_interval)
    /// steps whether to go on: when it says true the run ends with
    /// [`ModelError::Cancelled`] (the state is that of a finished step, so the run may
    /// be resumed). A poll is one indirect call per few thousand steps: nothing
    /// measurable (`benches/coupled_step.rs`, group `cancellable_run`).
    pub fn run_cancellable(
        &mut self,
        drive: &Waveform,
        t_end: f64,
        observer: &mut impl Observer,
        stop: &dyn Fn() -> bool,
    ) -> Result<()> {
        drive.validate()?;
        let steps = ((t_end - self.sample.time) / self.config.dt)
            .round()
            .max(0.0) as u64;
        // Batches of `poll` steps: the stop request is read once per batch, and the
        // inner loop is the bare loop of `step` calls.
        let poll = self.poll_interval();
        let mut done = 0;
        while done < steps {
            if stop() {
                return Err(ModelError::Cancelled {
                    time: self.sample.time,
                });
            }
            let batch = poll.min(steps - done);
            for _ in 0..batch {
                self.step(drive)?;
                observer.observe(&self.sample, self);
            }
            done += batch;
        }
        Ok(())
    }

    /// Steps between two polls of a cancellable run: about 2²⁰ node-steps (N_d + N_o per
    /// step), at most 4096, so that a poll comes every ~1-10 ms of computing on any grid
    /// (a coupled step costs ≈ 0.1 µs + 0.015 µs per node, README "Speed") and a
    /// cancelled run stops well within 100 ms. A loop that calls [`step`](Self::step)
    /// itself polls with [`poll_due`](Self::poll_due).
    pub fn poll_interval(&self) -> u64 {
        self.poll_interval
    }

    /// True on the steps where a loop of [`step`](Self::step) calls should poll its
    /// stop request (every [`poll_interval`](Self::poll_interval) steps, the first
    /// included).
    pub fn poll_due(&self) -> bool {
        self.steps == self.next_poll
    }

    /// One more step taken: the count, and the next poll once this one is passed.
    #[inline(always)]
    fn count_step(&mut self) {
        self.steps += 1;
        if self.steps > self.next_poll {
            self.next_poll += self.poll_interval;
        }
    }
}

/// [`Actuator::poll_interval`] of a configuration.
fn poll_interval(config: &SimulationConfig) -> u64 {
    let nodes = (config.diaphragm_nodes + config.orifice_nodes).max(1) as u64;
    ((1u64 << 20) / nodes).clamp(1, 4096)
}

#[cfg(test)]
mod tests {
    use super::*;

    const RADIUS: f64 = 1e-3;
    const RUNAWAY: f64 = 3000.0;

    fn ends(mass: f64, pressure: f64, swept: f64, centre: f64, outlet: f64) -> StepEnds {
        StepEnds {
            cavity: CavityState {
                mass,
                volume: 1e-9,
                density: mass / 1e-9,
                pressure,
            },
            swept,
            centre,
            outlet,
        }
    }

    fn message(e: &StepEnds) -> String {
        match e.diagnose(1.0, RADIUS) {
            ModelError::Diverged { what, .. } => what,
            other => panic!("not a divergence: {other}"),
        }
    }

    #[test]
    fn polls_fall_due_every_poll_interval_steps_from_the_first() {
        // N_d = 4, N_o = 3: the interval is its 4096 cap, so three intervals are quick.
        let mut config = SimulationConfig::new(1e-6);
        config.diaphragm_nodes = 4;
        config.orifice_nodes = 3;
        let mut actuator = Actuator::new(Device::crook(), config).expect("valid device");
        let interval = actuator.poll_interval();
        assert_eq!(interval, 4096);
        let drive = Waveform::Sine {
            amplitude: 1.0,
            frequency: 1000.0,
        };
        let mut due = vec![];
        for step in 0..=3 * interval + 1 {
            if actuator.poll_due() {
                due.push(step);
            }
            actuator.step(&drive).expect("step");
        }
        assert_eq!(due, [0, interval, 2 * interval, 3 * interval]);
    }

    /// The branch-free test accepts exactly the steps the separate checks accepted, and a
    /// refused step's error names the first failed check in their order.
    #[test]
    fn the_step_checks_accept_and_refuse_as_the_separate_checks_did() {
        let good = ends(1e-9, 1e5, 1e-12, 1e-6, 10.0);
        assert!(good.within(RADIUS, RUNAWAY));
        // At the limits themselves the step is still accepted (the checks were strict).
        assert!(ends(1e-9, 1e5, 0.0, RADIUS, -RUNAWAY).within(RADIUS, RUNAWAY));
        let cases = [
            (
                ends(f64::NAN, 1e5, 1e-12, 1e-6, 10.0),
                "non-physical cavity",
            ),
            (ends(-1e-9, 1e5, 1e-12, 1e-6, 10.0), "non-physical cavity"),
            (
                ends(f64::INFINITY, 1e5, 1e-12, 1e-6, 10.0),
                "non-physical cavity",
            ),
            (
                ends(1e-9, f64::NAN, 1e-12, 1e-6, 10.0),
                "non-physical cavity",
            ),
            // A bad cavity is named before a runaway plate.
            (
                ends(f64::NAN, 1e5, 1e-12, 2.0 * RADIUS, 10.0),
                "non-physical cavity",
            ),
            (ends(1e-9, 1e5, f64::NAN, 1e-6, 10.0), "non-finite"),
            (ends(1e-9, 1e5, 1e-12, f64::INFINITY, 10.0), "non-finite"),
            (ends(1e-9, 1e5, 1e-12, 1e-6, f64::NAN), "non-finite"),
            (
                ends(1e-9, 1e5, 1e-12, -2.0 * RADIUS, 10.0),
                "runaway growth: centre",
            ),
            // A runaway plate is named before a runaway jet.
            (
                ends(1e-9, 1e5, 1e-12, 2.0 * RADIUS, 2.0 * RUNAWAY),
                "runaway growth: centre",
            ),
            (
                ends(1e-9, 1e5, 1e-12, 1e-6, -2.0 * RUNAWAY),
                "runaway growth: jet",
            ),
        ];
        for (e, expected) in cases {
            assert!(!e.within(RADIUS, RUNAWAY), "refused: {expected}");
            let what = message(&e);
            assert!(
                what.starts_with(expected),
                "{what:?} should start with {expected:?}"
            );
        }
    }
}
