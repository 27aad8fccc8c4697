//! The work a study will do, estimated from its spec and device before anything runs,
//! and the limits above which a run is refused unless the file (or the command line)
//! accepts the cost.
//!
//! Every kind's `estimate.rs` fills an [`Estimate`]: how many simulations of how many
//! time steps on which grid ([`Estimate::runs`]), what else it computes and what that
//! costs ([`Estimate::work`]: static plate solves, modal analyses, conic solves,
//! design evaluations), what it holds in memory ([`Estimate::record`]), the fields that
//! drive the cost ([`Estimate::driver`]) and the progress total its `compute` counts up
//! to. Where a study adapts (a periodic state reached early, a bisection's bracket
//! found at once) the estimate takes the most the spec allows, or, for bracket counts
//! that depend on the result, one crossing per model (the usual case), and says so.
//!
//! Its time step and durations are judged against the device's own time scales
//! ([`TimeScales`], from `theory.rs` and the plate's mode 1 by subspace iteration):
//!
//! * Δt must resolve the shortest period the study resolves (plate mode 1, the Helmholtz
//!   period of Eq. 13 where the gas is simulated, the drive period of a sine) with at
//!   least [`MIN_STEPS_PER_PERIOD`] steps: Crank–Nicolson is stable at any Δt but its
//!   phase error (ωΔt)²/12 is 3.3 % of the frequency at 10 steps, four times the error at
//!   20 steps per period, the coarsest step at which the suite verifies second order
//!   (Womersley Δt refinement at 20, 40, 80 steps, `tests/suite/orifice.rs`; the regime
//!   checks already warn below 20);
//! * and take at most [`MAX_STEPS_PER_PERIOD`] steps per shortest time scale (those
//!   periods and, with the gas, the orifice's viscous time R_o²/ν): at 10⁶ steps the
//!   phase error is 3·10⁻¹² — below the round-off the steps accumulate;
//! * a duration is at most [`MAX_DURATION_IN_TIME_SCALES`] of the study's longest time
//!   scale (the slow puff root of Eq. 17, the Helmholtz period, the plate's decay time):
//!   after 10⁴ of them nothing but the settled state is left to see.
//!
//! The limits ([`Limits::DEFAULT`]): 10⁹ time steps, 1 GiB of recordings, and 10
//! minutes of projected computing, from the cost constants below. A file lifts the
//! step and time limits with `allow_long_run = true`, or sets its own step limit with
//! `max_steps` (which also lifts the time limit: the steps named are the run accepted);
//! `reproduce --allow-long` lifts them for every file. No override lifts the memory
//! limit: past it the process could only abort.
//!
//! Cost constants. A time step: the release criterion medians of `benches/coupled_step.rs`
//! quoted in the README ("Speed": 0.40 µs per coupled step at N_d = N_o = 20, 1.22 µs at
//! 80, 0.46 µs per vacuum plate step at N_d = 80), times [`DEV_MARGIN`]. The other work
//! (static solves, modal analyses, linearised responses, conic solves, design
//! evaluations): one call timed with `Instant` in the dev profile (which builds microjet
//! and nalgebra at opt-level 3, clarabel at 2) on this 2-core machine while other builds
//! ran, 2026-12-16; the largest per-node value over N_d = 80, 200, 400. Every shipped
//! study's projection is above its measured run time (`reproduce --list` against the
//! run-time table of `figures/REPORT.md`): the studies that stop early (periodic runs,
//! bisections) are counted at the most their spec allows.

use crate::experiment::spec::ExperimentFile;
use crate::model::actuator::Environment;
use crate::model::air::Air;
use crate::model::device::Device;
use crate::model::modal::{Mode, fundamental_mode};
use crate::model::plate::Plate;
use crate::theory;

mod refusal;
pub use refusal::{Limits, number};

/// Most time steps a run may take unless the file or the command line accepts more.
pub const MAX_STEPS: f64 = 1e9;
/// Most memory a run's recordings may take, bytes (1 GiB).
pub const MAX_RECORDING_BYTES: f64 = 1_073_741_824.0;
/// Longest projected computing time of a run, s (one core, dev profile).
pub const MAX_SECONDS: f64 = 600.0;

/// Fewest time steps per shortest resolved period (module doc: why 10).
pub const MIN_STEPS_PER_PERIOD: f64 = 10.0;
/// Most time steps per shortest time scale (module doc: why 10⁶).
pub const MAX_STEPS_PER_PERIOD: f64 = 1e6;
/// Longest duration, in units of the study's longest time scale.
pub const MAX_DURATION_IN_TIME_SCALES: f64 = 1e4;

/// A coupled step's fixed cost, s (plate + cavity + orifice at N_d = N_o = 20 is
/// 0.40 µs, of which the per-node parts below are 0.31 µs: `work_costs/coupled_step`).
pub const STEP_OVERHEAD_S: f64 = 0.09e-6;
/// A step's cost per plate node, s (`work_costs/vacuum_step`: 0.46 µs at N_d = 80).
pub const STEP_PLATE_NODE_S: f64 = 0.0058e-6;
/// A step's cost per orifice node, s (two orifice solves per step on average:
/// `work_costs/coupled_step` 1.22 µs at N = 80 less the plate's 0.46 µs).
pub const STEP_ORIFICE_NODE_S: f64 = 0.0095e-6;
/// A static plate solve per node (assembly, banded factorisation, one solve), s
/// (measured 0.12, 0.32, 0.26 µs per node at N_d = 80, 200, 400: module doc).
pub const STATIC_SOLVE_NODE_S: f64 = 0.35e-6;
/// A modal analysis (three modes by subspace iteration, `model::modal`) per plate node,
/// s (measured 0.62, 1.8, 2.2, 6.2 ms at N_d = 80, 200, 400, 1000, i.e. 7.7, 9.1, 5.4,
/// 6.2 µs per node, under a load of 17 on the 2 cores; mode 1 alone is 2–5 µs per node).
pub const MODAL_NODE_S: f64 = 10e-6;
/// A linearised frequency response per plate node³ (its dense complex solve), s
/// (measured 3.2 ms, 40 ms, 0.28 s at N_d = 80, 200, 400, i.e. 6.2, 5.0, 4.4 ns per
/// node³: module doc).
pub const LINEAR_RESPONSE_NODE3_S: f64 = 6.5e-9;
/// One conic solve of the design problem (Clarabel), s (measured 1.5 ms for
/// `design_flight.toml`'s problem: module doc).
pub const DESIGN_SOLVE_S: f64 = 2e-3;
/// One design evaluated by the brute-force grid, s of one core (measured: 9⁵ × 30
/// designs of `design_flight.toml` in 3.0 s on both cores, 3.3 µs each per core).
pub const DESIGN_EVALUATION_S: f64 = 3.5e-6;
/// The dev profile and a busy machine on top of the release timings: measured 1.3× for
/// the dev profile (callgrind instruction counts of 10⁵ coupled steps, dev vs release)
/// and up to 3× for a machine shared with builds (COMMON.md); 4 covers both.
pub const DEV_MARGIN: f64 = 4.0;

/// Bytes of one recorded (time, value) sample.
pub const SAMPLE_BYTES: f64 = 16.0;

/// Projected cost of one time step in `environment` on N_d plate and N_o orifice nodes
/// (s, dev profile, one core).
pub fn step_seconds(environment: Environment, diaphragm_nodes: usize, orifice_nodes: usize) -> f64 {
    let plate = diaphragm_nodes as f64 * STEP_PLATE_NODE_S;
    let orifice = orifice_nodes as f64 * STEP_ORIFICE_NODE_S;
    let per_step = STEP_OVERHEAD_S
        + match environment {
            Environment::Coupled => plate + orifice,
            Environment::Vacuum => plate,
            Environment::RigidDiaphragm => orifice,
        };
    DEV_MARGIN * per_step
}

/// What the limits are checked against, and what a refusal says. Values are `f64` so
/// that no product of user values can overflow; a non-finite one counts as over every
/// limit.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Estimate {
    /// Time steps of every simulation together.
    pub steps: f64,
    /// Simulations (time-stepping runs).
    pub simulations: f64,
    /// Samples held in memory at the largest (stored series, working buffers).
    pub samples: f64,
    /// The memory of those samples, bytes.
    pub bytes: f64,
    /// Projected computing time, s (one core, dev profile).
    pub seconds: f64,
    /// The total the study's progress counts up to (`Progress::set_total`).
    pub progress_total: u64,
    /// The fields that drive the cost, the first where a refusal is reported.
    pub drivers: Vec<String>,
    /// What the steps are made of ("61 sweep points × 2.2e5 steps"), for messages.
    pub parts: Vec<String>,
    /// What the recordings are ("4 series × 2000 samples").
    pub records: Vec<String>,
    /// Problems of the time step and durations: (field, message).
    pub problems: Vec<(String, String)>,
    /// Why the counts are upper bounds, where the study stops early ("periodic runs
    /// counted at `crossing.max_cycles`; most settle sooner"): refusals then say
    /// "at most".
    pub upper_bound: Option<String>,
}

impl Estimate {
    /// Marks the counts as upper bounds, for `why` (see [`Estimate::upper_bound`]).
    pub fn bounded_above(&mut self, why: &str) {
        self.upper_bound = Some(why.to_string());
    }

    /// `count` simulations of `steps_each` time steps, each step costing `step_s` (s,
    /// [`step_seconds`]).
    pub fn runs(&mut self, what: &str, count: f64, steps_each: f64, step_s: f64) {
        let count = count.max(0.0);
        let steps = count * steps_each.max(0.0);
        self.simulations += count;
        self.steps += steps;
        self.seconds += steps * step_s;
        if count > 0.0 {
            self.parts.push(format!(
                "{} {what} × {} steps",
                number(count),
                number(steps_each)
            ));
        }
    }

    /// Other work: `count` items of `seconds_each` (s).
    pub fn work(&mut self, what: &str, count: f64, seconds_each: f64) {
        self.seconds += count.max(0.0) * seconds_each.max(0.0);
        if count > 0.0 && count * seconds_each > 1.0 {
            self.parts.push(format!(
                "{} {what} of {} s each",
                number(count),
                number(seconds_each)
            ));
        }
    }

    /// `samples` held in memory at once, of `bytes_each`.
    pub fn record(&mut self, what: &str, samples: f64, bytes_each: f64) {
        self.samples += samples.max(0.0);
        self.bytes += samples.max(0.0) * bytes_each;
        if samples > 0.0 {
            self.records.push(format!("{} {what}", number(samples)));
        }
    }

    /// A field that drives the cost (kept once, in order).
    pub fn driver(&mut self, field: &str) {
        if !self.drivers.iter().any(|d| d == field) {
            self.drivers.push(field.to_string());
        }
    }

    /// Fields that drive the cost, in order ([`driver`](Self::driver) each).
    pub fn drivers_are(&mut self, fields: &[&str]) {
        for field in fields {
            self.driver(field);
        }
    }

    /// A problem of the time step or a duration at `field`.
    pub fn problem(&mut self, field: &str, message: String) {
        self.problems.push((field.to_string(), message));
    }

    /// The progress total, from a count that may be huge or not finite.
    pub fn set_progress(&mut self, total: f64) {
        // `as` saturates (and takes NaN to 0).
        self.progress_total = total as u64;
    }

    /// Judges `dt` (s, set by `field`: `grid.dt_us` or `grid.steps_per_period`)
    /// against `scales`: at least [`MIN_STEPS_PER_PERIOD`] steps per shortest resolved
    /// period, at most [`MAX_STEPS_PER_PERIOD`] per shortest time scale.
    pub fn check_dt(&mut self, field: &str, dt: f64, scales: &TimeScales) {
        if !(dt.is_finite() && dt > 0.0) {
            self.problem(field, format!("gives Δt = {dt} s; must be finite and > 0"));
            return;
        }
        if let Some(p) = scales.shortest_resolved() {
            let steps = p.seconds / dt;
            if steps < MIN_STEPS_PER_PERIOD {
                self.problem(
                    field,
                    format!(
                        "gives Δt = {} µs, {} steps per {} ({} µs); must be at least \
                         {MIN_STEPS_PER_PERIOD} (Δt ≤ {} µs): Crank-Nicolson's phase error \
                         (ωΔt)²/12 is {:.1} % of that frequency here",
                        number(dt * 1e6),
                        number(steps),
                        p.name,
                        number(p.seconds * 1e6),
                        number(p.seconds / MIN_STEPS_PER_PERIOD * 1e6),
                        100.0 * (2.0 * std::f64::consts::PI / steps).powi(2) / 12.0
                    ),
                );
            }
        }
        if let Some(p) = scales.shortest() {
            let steps = p.seconds / dt;
            if steps > MAX_STEPS_PER_PERIOD {
                self.problem(
                    field,
                    format!(
                        "gives Δt = {} µs, {} steps per {} ({} µs), the shortest time scale \
                         here; more than {} steps resolve nothing more (Δt ≥ {} µs)",
                        number(dt * 1e6),
                        number(steps),
                        p.name,
                        number(p.seconds * 1e6),
                        number(MAX_STEPS_PER_PERIOD),
                        number(p.seconds / MAX_STEPS_PER_PERIOD * 1e6)
                    ),
                );
            }
        }
    }

    /// Judges a `duration` (s, set by `field`) against `scales`: at least the shortest
    /// resolved period, at most [`MAX_DURATION_IN_TIME_SCALES`] × the longest time scale.
    pub fn check_duration(&mut self, field: &str, duration: f64, scales: &TimeScales) {
        if let Some(p) = scales.longest()
            && duration > MAX_DURATION_IN_TIME_SCALES * p.seconds
        {
            self.problem(
                field,
                format!(
                    "gives a duration of {} µs, {} × the {} ({} µs), the longest time scale \
                     here; at most {} of them (≤ {} µs): the rest is the settled state",
                    number(duration * 1e6),
                    number(duration / p.seconds),
                    p.name,
                    number(p.seconds * 1e6),
                    number(MAX_DURATION_IN_TIME_SCALES),
                    number(MAX_DURATION_IN_TIME_SCALES * p.seconds * 1e6)
                ),
            );
        }
        if let Some(p) = scales.shortest_resolved()
            && duration < p.seconds
        {
            self.problem(
                field,
                format!(
                    "gives a duration of {} µs, shorter than one {} ({} µs): nothing to see",
                    number(duration * 1e6),
                    p.name,
                    number(p.seconds * 1e6)
                ),
            );
        }
    }

    /// The field a refusal is reported at.
    pub fn refusal_field(&self) -> String {
        self.drivers
            .first()
            .cloned()
            .unwrap_or_else(|| "kind".to_string())
    }
}

/// One time scale of a study.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeScale {
    /// What it is ("plate mode-1 period").
    pub name: String,
    /// Its length, s.
    pub seconds: f64,
    /// A period the time step must resolve (not a decay or diffusion time).
    pub resolved: bool,
}

/// The time scales a study's time step and durations are judged against.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TimeScales {
    /// Every scale that could be computed (non-finite ones are left out).
    pub scales: Vec<TimeScale>,
}

impl TimeScales {
    /// Adds a scale when it is finite and positive.
    pub fn add(&mut self, name: impl Into<String>, seconds: f64, resolved: bool) {
        if seconds.is_finite() && seconds > 0.0 {
            self.scales.push(TimeScale {
                name: name.into(),
                seconds,
                resolved,
            });
        }
    }

    /// The scales of plate mode 1 alone ([`add_plate`](Self::add_plate)).
    pub fn of_plate(mode: &Mode) -> TimeScales {
        let mut scales = TimeScales::default();
        scales.add_plate(mode);
        scales
    }

    /// Plate mode 1 (`plate_mode`): its period (resolved) and, when damped, its decay
    /// time 1/(ζω₁).
    pub fn add_plate(&mut self, mode: &Mode) {
        self.add("plate mode-1 period", 1.0 / mode.frequency_hz, true);
        let decay = mode.damping_ratio * 2.0 * std::f64::consts::PI * mode.frequency_hz;
        self.add("plate decay time 1/(ζω₁)", 1.0 / decay, false);
    }

    /// The gas at orifice radius `radius` (m) on a cavity of `volume` (m³) and orifice
    /// length `length`: the Helmholtz period of Eq. 13 (resolved), the orifice's viscous
    /// time R_o²/ν and the slow puff root of Eq. 17 when overdamped. Returns the
    /// Helmholtz period (NaN when it cannot be computed).
    pub fn add_gas(&mut self, air: &Air, radius: f64, length: f64, volume: f64, at: &str) -> f64 {
        let period = theory::helmholtz_frequency_hz(air, radius, length, volume)
            .map_or(f64::NAN, |f| 1.0 / f);
        self.add(format!("Helmholtz period (Eq. 13){at}"), period, true);
        self.add(
            format!("orifice viscous time R_o²/ν{at}"),
            radius * radius / air.kinematic_viscosity,
            false,
        );
        if let Ok(Some(tau)) = theory::puff_time_constant(air, radius, length, volume) {
            self.add(format!("puff time constant (Eq. 17){at}"), tau, false);
        }
        period
    }

    /// The period of a sine drive at `hz` (resolved).
    pub fn add_drive(&mut self, hz: f64, at: &str) {
        self.add(format!("drive period{at}"), 1.0 / hz, true);
    }

    /// The shortest period the time step must resolve.
    pub fn shortest_resolved(&self) -> Option<&TimeScale> {
        self.scales
            .iter()
            .filter(|s| s.resolved)
            .min_by(|a, b| a.seconds.total_cmp(&b.seconds))
    }

    /// The shortest time scale of all.
    pub fn shortest(&self) -> Option<&TimeScale> {
        self.scales
            .iter()
            .min_by(|a, b| a.seconds.total_cmp(&b.seconds))
    }

    /// The longest time scale of all.
    pub fn longest(&self) -> Option<&TimeScale> {
        self.scales
            .iter()
            .max_by(|a, b| a.seconds.total_cmp(&b.seconds))
    }
}

/// What the gas studies' time scales start from (plate mode 1 on the study grid, the
/// gas, the orifice length and the cavity volume of the device).
pub struct GasStudy {
    /// Plate mode 1 ([`plate_mode`]).
    pub mode: Mode,
    /// The device's gas.
    pub air: Air,
    /// Orifice length, m.
    pub length: f64,
    /// Cavity volume, m³.
    pub volume: f64,
}

impl GasStudy {
    /// The prelude of `device` on `file`'s plate grid, None when mode 1 cannot be computed.
    pub fn of(file: &ExperimentFile, device: &Device) -> Option<GasStudy> {
        Some(GasStudy {
            mode: plate_mode(device, file.grid.diaphragm_nodes)?,
            air: device.air,
            length: device.orifice.length,
            volume: device.cavity_volume(),
        })
    }
}

/// Plate mode 1 of `device` on `nodes` by subspace iteration (`model::modal`: O(N),
/// the mode every study uses), None when it cannot be computed.
pub fn plate_mode(device: &Device, nodes: usize) -> Option<Mode> {
    Plate::new(device.plate_spec(nodes))
        .ok()
        .and_then(|p| fundamental_mode(&p).ok())
        .filter(|m| m.frequency_hz.is_finite() && m.frequency_hz > 0.0)
}

/// The time step a study runs with and the field that sets it: the grid's `dt_us`, or
/// `default_dt` (s, from `grid.steps_per_period`).
pub fn time_step(file: &ExperimentFile, default_dt: f64) -> (f64, &'static str) {
    match file.grid.dt_us {
        Some(us) => (us * 1e-6, "grid.dt_us"),
        None => (default_dt, "grid.steps_per_period"),
    }
}

/// Golden-section evaluations to shrink a bracket of `width` to `tol` (the search's
/// 1/φ per evaluation, and the two points it starts from); 0 when there is nothing to
/// refine.
pub fn golden_evaluations(width: f64, tol: f64) -> f64 {
    let n = (width / tol).ln() / (1.0 / 0.618_034_f64).ln();
    if n.is_finite() {
        n.ceil().max(0.0) + 2.0
    } else {
        0.0
    }
}
