//! The linearised coupled step against the algorithm it replaced, kept here as the oracle:
//! a predictor (quadratic extrapolation of the cavity pressure), one fixed-point and then
//! secant corrections on r(P) = kT·M(P)/V(P) − P, each correction a full orifice trial
//! step, until |r| ≤ 1e-10 P_a. Built from the public parts (plate stepper, orifice,
//! cavity state) exactly as `Actuator::step` did before the change.
//!
//! Both run 10⁴ steps of the Crook device (sine at resonance) and of the g = 1 µm
//! pressure-jump device (voltage step), and every sampled quantity is compared relative
//! to its largest magnitude over the run. The oracle's own tolerance limits what the
//! comparison can show, so it also runs with the residual tolerance at 1e-15 P_a (a few
//! ulps of the pressure); against that, the two agree to 1e-12 of each quantity's scale,
//! or to the round-off of the absolute pressure where the gauge pressure is small.

use microjet::model::actuator::{Actuator, Sample, SimulationConfig};
use microjet::model::cavity::{CavityState, GasLaw};
use microjet::model::device::Device;
use microjet::model::drive::Waveform;
use microjet::model::orifice::{Orifice, OrificeStepInput, outlet_velocity};
use microjet::model::plate::{Plate, PlateStepper};

/// The secant-coupled step of microjet before the linearised one.
struct SecantActuator {
    device: Device,
    dt: f64,
    tolerance: f64,
    plate: PlateStepper,
    orifice: Orifice,
    cavity: CavityState,
    previous_pressure: (f64, f64),
    mass_flow: f64,
    voltage: f64,
    steps: u64,
    evaluations: u64,
}

impl SecantActuator {
    fn new(device: Device, config: SimulationConfig, tolerance: f64) -> SecantActuator {
        let plate = PlateStepper::new(
            Plate::new(device.plate_spec(config.diaphragm_nodes)).unwrap(),
            config.dt,
        )
        .unwrap();
        let orifice =
            Orifice::new(device.orifice, device.air, config.orifice_nodes, config.dt).unwrap();
        let pa = device.air.ambient_pressure;
        let cavity =
            CavityState::at_pressure(pa, device.cavity_volume(), &GasLaw::isothermal(&device.air));
        SecantActuator {
            dt: config.dt,
            tolerance,
            plate,
            orifice,
            cavity,
            previous_pressure: (pa, pa),
            mass_flow: 0.0,
            voltage: 0.0,
            steps: 0,
            evaluations: 0,
            device,
        }
    }

    /// One step: (jet velocity, cavity pressure, centre deflection, mass flow).
    fn step(&mut self, drive: &Waveform) -> [f64; 4] {
        let dt = self.dt;
        let t1 = (self.steps + 1) as f64 * dt;
        let v_start = if self.steps == 0 {
            drive.voltage(0.0)
        } else {
            self.voltage
        };
        let v_end = drive.voltage(t1);
        let v_mean = 0.5 * (v_start + v_end);
        let air = self.device.air;
        let pa = air.ambient_pressure;
        let old = self.cavity;
        let rest_volume = self.device.cavity_volume();
        self.plate.begin_step();
        let (plate, orifice, m_flow0) = (&self.plate, &mut self.orifice, self.mass_flow);
        let mut evaluate = |p_new: f64| {
            let pressure_mean = pa - 0.5 * (old.pressure + p_new);
            let volume = rest_volume - plate.trial_swept_volume(pressure_mean, v_mean);
            let out = orifice.trial_step(&OrificeStepInput {
                inlet_pressure_old: old.pressure,
                inlet_pressure_new: p_new,
                inlet_density_old: old.density,
                inlet_density_new: p_new / air.kt(),
            });
            let mass = old.mass - 0.5 * dt * (m_flow0 + out.inlet_mass_flow);
            let state = CavityState::new(mass, volume, &GasLaw::isothermal(&air));
            (state.pressure - p_new, state, pressure_mean, out)
        };
        let (p_1, p_2) = self.previous_pressure;
        let mut p0 = 3.0 * old.pressure - 3.0 * p_1 + p_2;
        let mut eval0 = evaluate(p0);
        let mut evaluations = 1;
        let (mut p1, mut eval1) = (p0, eval0);
        while eval1.0.abs() > self.tolerance * pa {
            assert!(
                evaluations < 60,
                "secant iteration stalled at {:e} Pa",
                eval1.0
            );
            let slope = (eval1.0 - eval0.0) / (p1 - p0);
            let p2 = if evaluations > 1 && slope.is_finite() && slope != 0.0 {
                p1 - eval1.0 / slope
            } else {
                p1 + eval1.0
            };
            p0 = p1;
            eval0 = eval1;
            p1 = p2;
            eval1 = evaluate(p1);
            evaluations += 1;
        }
        self.evaluations += evaluations;
        let (_, state, pressure_mean, out) = eval1;
        self.orifice.commit();
        self.plate.commit(pressure_mean, v_mean);
        let swept_rate = self.plate.swept_volume_rate();
        let density_rate = (-out.inlet_mass_flow + state.density * swept_rate) / state.volume;
        let jet = outlet_velocity(
            out.mean_inlet_velocity,
            state.density,
            air.ambient_density,
            density_rate,
            self.device.orifice.length,
        );
        self.previous_pressure = (old.pressure, self.previous_pressure.0);
        self.cavity = state;
        self.mass_flow = out.inlet_mass_flow;
        self.voltage = v_end;
        self.steps += 1;
        [
            jet,
            state.pressure,
            self.plate.deflection()[0],
            out.inlet_mass_flow,
        ]
    }
}

fn observed(s: &Sample) -> [f64; 4] {
    [
        s.jet_velocity,
        s.cavity_pressure,
        s.centre_deflection,
        s.mass_flow,
    ]
}

const NAMES: [&str; 4] = [
    "jet velocity",
    "cavity gauge pressure",
    "centre deflection",
    "mass flow",
];

/// Largest difference of each quantity over `steps` steps, relative to the quantity's
/// largest magnitude (the pressure as gauge pressure), and both runs' evaluations/step.
fn compare(device: &Device, dt: f64, drive: &Waveform, steps: usize, tolerance: f64) -> Comparison {
    let config = SimulationConfig::new(dt);
    let pa = device.air.ambient_pressure;
    let mut fast = Actuator::new(device.clone(), config).unwrap();
    let mut oracle = SecantActuator::new(device.clone(), config, tolerance);
    let (mut scale, mut diff) = ([0.0f64; 4], [0.0f64; 4]);
    for _ in 0..steps {
        let mut a = observed(fast.step(drive).unwrap());
        let mut b = oracle.step(drive);
        a[1] -= pa;
        b[1] -= pa;
        for i in 0..4 {
            scale[i] = scale[i].max(b[i].abs());
            diff[i] = diff[i].max((a[i] - b[i]).abs());
        }
    }
    let relative = std::array::from_fn(|i| diff[i] / scale[i]);
    let oracle_evaluations = oracle.evaluations as f64 / oracle.steps as f64;
    Comparison {
        relative,
        gauge_scale: scale[1],
        evaluations: fast.evaluations_per_step(),
        oracle_evaluations,
    }
}

struct Comparison {
    /// Largest difference of each quantity relative to its largest magnitude.
    relative: [f64; 4],
    /// Largest gauge pressure of the run, Pa.
    gauge_scale: f64,
    /// Orifice solves per step of the linearised step and of the oracle.
    evaluations: f64,
    oracle_evaluations: f64,
}

/// Every quantity within 1e-12 of its scale of the tight oracle — or, where the gauge
/// pressure is so small that the round-off of the absolute pressure (a few ulps of P_a)
/// exceeds that, within 8 ulps of P_a carried over by the quantity's ratio to the gauge
/// pressure; and within today's residual tolerance, 1e-10 P_a, carried over the same way,
/// of the oracle at that tolerance.
fn check(what: &str, device: Device, dt: f64, drive: Waveform) {
    let steps = 10_000;
    let pa = device.air.ambient_pressure;
    let tight = compare(&device, dt, &drive, steps, 1e-15);
    let today = compare(&device, dt, &drive, steps, 1e-10);
    let round_off = 8.0 * f64::EPSILON * pa / tight.gauge_scale;
    let tight_bound = round_off.max(1e-12);
    let today_bound = 1e-10 * pa / today.gauge_scale;
    for (i, name) in NAMES.iter().enumerate() {
        println!(
            "{what}: {name}: max relative difference {:.1e} from the oracle at 1e-15 P_a (bound {:.1e}), {:.1e} at today's 1e-10 P_a (bound {:.1e})",
            tight.relative[i], tight_bound, today.relative[i], today_bound
        );
    }
    println!(
        "{what}: orifice solves per step {:.3} (linearised), {:.3} (secant at 1e-10), {:.3} (secant at 1e-15)",
        tight.evaluations, today.oracle_evaluations, tight.oracle_evaluations
    );
    for (i, name) in NAMES.iter().enumerate() {
        assert!(
            tight.relative[i] <= tight_bound,
            "{what}: {name} differs by {:e} of its scale",
            tight.relative[i]
        );
        assert!(
            today.relative[i] <= today_bound,
            "{what}: {name} differs by {:e} of its scale from the 1e-10 oracle",
            today.relative[i]
        );
    }
    assert!(
        tight.evaluations < 1.01,
        "{what}: {} orifice solves per step",
        tight.evaluations
    );
}

#[test]
fn linearised_step_matches_the_secant_oracle_on_the_crook_device() {
    let device = Device::crook();
    let drive = Waveform::Sine {
        amplitude: device.reference_voltage(),
        frequency: 1364.0,
    };
    check("Crook", device, 2.5e-6, drive);
}

#[test]
fn linearised_step_matches_the_secant_oracle_on_a_pressure_jump_device() {
    let device = Device::pressure_jump(1e-6, 5.8e-6, 1.0, 20).unwrap();
    let drive = Waveform::Step {
        amplitude: device.reference_voltage(),
        start: 0.0,
    };
    check("pressure jump g = 1 µm", device, 2e-9, drive);
}

/// The stiff-gas cavity of Figs. 3–4 (kT × 1000 through P_a × 1000): the gauge pressure is
/// ~5e-6 of the absolute one, so the secant's 1e-10 P_a tolerance let its jet velocity (the
/// "incompressible cavity" series of Figs. 3–4) drift by ~1e-6 of its scale, where the
/// linearised step agrees with the tight oracle to ~1e-11 (the round-off of P_a = 1e8 Pa
/// over the run). The figures' change in that series is the old iteration's error.
#[test]
fn linearised_step_matches_the_secant_oracle_on_the_stiff_gas_cavity() {
    let mut device = Device::crook();
    device.air.ambient_pressure *= 1000.0;
    let drive = Waveform::Sine {
        amplitude: device.reference_voltage(),
        frequency: 1364.0,
    };
    let tight = compare(&device, 2.5e-6, &drive, 10_000, 1e-15);
    let today = compare(&device, 2.5e-6, &drive, 10_000, 1e-10);
    let (fast_vs_tight, fast_vs_today) = (tight.relative[0], today.relative[0]);
    println!(
        "stiff-gas Crook: jet velocity {fast_vs_tight:.1e} from the oracle at 1e-15 P_a, {fast_vs_today:.1e} from the one at 1e-10 P_a"
    );
    assert!(fast_vs_tight < 2e-10, "{fast_vs_tight:e}");
    assert!(fast_vs_today > 100.0 * fast_vs_tight, "{fast_vs_today:e}");
    assert!(tight.evaluations < 1.01, "{}", tight.evaluations);
}
