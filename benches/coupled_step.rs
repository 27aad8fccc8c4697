//! Cost of one coupled time step (plate + cavity + orifice) at several grid sizes, of the
//! plate alone and of the orifice alone; the per-step cost should be linear in N.
//! Run with `cargo bench --no-default-features`; results are quoted in the README.
//!
//! Criterion's timings move with the machine's load. For comparing variants on a busy
//! machine there is a second mode that runs a fixed number of steps and prints the
//! evaluations (orifice solves) per step, the best time per step over many short blocks and
//! the final state to all digits (two builds compared bit for bit):
//!
//! ```text
//! MICROJET_STEPS=coupled:20:10000 target/release/deps/coupled_step-…
//! valgrind --tool=callgrind target/release/deps/coupled_step-…   # with MICROJET_STEPS set
//! ```
//!
//! Two step counts under callgrind give the instructions per step as a difference (the
//! set-up cancels). Variants: `coupled:N`, `pressure_jump:N`, `plate:N`, `orifice:N`, and
//! `coupled_pair:N` (two Crook runs stepped alternately in one thread, time per actuator
//! step; measured no gain, though a step is about ten times longer than the core's reorder
//! window, so the two runs can only overlap at the seams: README "Speed").
//!
//! Around the fixed-step mode's timing the bench prints the core's state to stderr
//! ([`probe`]: its clock and how many independent instructions it issues a cycle), so that
//! a slow block can be told from a core shared with another tenant (`MICROJET_PROBE=off`
//! leaves it out).
//!
//! `cancellable_run` prices the cancellation poll: 10⁴ steps by
//! `Actuator::run_cancellable` (a stop request read every `poll_interval` steps) against
//! the same steps in a bare `step` loop.

mod probe;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group};
use microjet::model::actuator::{Actuator, Environment, SimulationConfig};
use microjet::model::device::Device;
use microjet::model::drive::Waveform;
use microjet::model::orifice::{Orifice, OrificeStepInput};
use std::hint::black_box;
use std::time::Instant;

/// Steps run before measuring, so that the oscillation is developed.
const WARM_UP_STEPS: usize = 2000;

/// The Crook device under its resonant sine at N_d = N_o = `n`, warmed up.
fn crook_actuator(n: usize, environment: Environment) -> (Actuator, Waveform) {
    let device = Device::crook();
    let drive = Waveform::Sine {
        amplitude: device.reference_voltage(),
        frequency: 1364.0,
    };
    let mut config = SimulationConfig::new(2.5e-6);
    config.diaphragm_nodes = n;
    config.orifice_nodes = n;
    config.environment = environment;
    let mut actuator = Actuator::new(device, config).expect("valid device");
    for _ in 0..WARM_UP_STEPS {
        actuator.step(&drive).expect("stable");
    }
    (actuator, drive)
}

/// The g = 1 µm pressure-jump device (R_o = 5.8 µm) after its voltage step, warmed up.
fn pressure_jump_actuator(n: usize) -> (Actuator, Waveform) {
    let device = Device::pressure_jump(1e-6, 5.8e-6, 1.0, n).expect("valid device");
    let drive = Waveform::Step {
        amplitude: device.reference_voltage(),
        start: 0.0,
    };
    let mut config = SimulationConfig::new(2e-9);
    config.diaphragm_nodes = n;
    config.orifice_nodes = n;
    let mut actuator = Actuator::new(device, config).expect("valid device");
    for _ in 0..WARM_UP_STEPS {
        actuator.step(&drive).expect("stable");
    }
    (actuator, drive)
}

/// The Crook orifice alone under a sinusoidal cavity pressure (amplitude 200 Pa).
struct OrificeAlone {
    orifice: Orifice,
    step: usize,
}

impl OrificeAlone {
    fn new(n: usize) -> OrificeAlone {
        let device = Device::crook();
        let orifice = Orifice::new(device.orifice, device.air, n, 2.5e-6).expect("valid");
        let mut alone = OrificeAlone { orifice, step: 0 };
        for _ in 0..WARM_UP_STEPS {
            alone.step();
        }
        alone
    }

    fn pressure(&self, step: usize) -> f64 {
        let air = self.orifice.air();
        let phase = 2.0 * std::f64::consts::PI * 1364.0 * 2.5e-6 * step as f64;
        air.ambient_pressure + 200.0 * phase.sin()
    }

    /// One orifice step (the solve of a coupled step, without the cavity coupling).
    fn step(&mut self) -> f64 {
        let kt = self.orifice.air().kt();
        let (p_old, p_new) = (self.pressure(self.step), self.pressure(self.step + 1));
        let out = self.orifice.trial_step(&OrificeStepInput {
            inlet_pressure_old: p_old,
            inlet_pressure_new: p_new,
            inlet_density_old: p_old / kt,
            inlet_density_new: p_new / kt,
        });
        self.orifice.commit();
        self.step += 1;
        out.mean_inlet_velocity
    }
}

fn coupled_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("coupled_step");
    for n in [20usize, 80, 320, 2000] {
        let (mut actuator, drive) = crook_actuator(n, Environment::Coupled);
        group.throughput(Throughput::Elements(1));
        group.bench_with_input(BenchmarkId::new("N_d=N_o", n), &n, |b, _| {
            b.iter(|| {
                let s = actuator.step(black_box(&drive)).expect("stable");
                black_box(s.jet_velocity)
            })
        });
        println!(
            "coupled_step/N_d=N_o/{n}: {:.3} orifice evaluations per step",
            actuator.evaluations_per_step()
        );
    }
    group.finish();
}

fn pressure_jump_step(c: &mut Criterion) {
    let (mut actuator, drive) = pressure_jump_actuator(20);
    c.bench_function("pressure_jump_step/N_d=N_o=20", |b| {
        b.iter(|| {
            black_box(
                actuator
                    .step(black_box(&drive))
                    .expect("stable")
                    .jet_velocity,
            )
        })
    });
    println!(
        "pressure_jump_step/N_d=N_o=20: {:.3} orifice evaluations per step",
        actuator.evaluations_per_step()
    );
}

fn plate_only_step(c: &mut Criterion) {
    for n in [20usize, 80] {
        let (mut actuator, drive) = crook_actuator(n, Environment::Vacuum);
        c.bench_function(&format!("vacuum_plate_step/N_d={n}"), |b| {
            b.iter(|| {
                black_box(
                    actuator
                        .step(black_box(&drive))
                        .expect("stable")
                        .centre_deflection,
                )
            })
        });
    }
}

fn orifice_only_step(c: &mut Criterion) {
    for n in [20usize, 80] {
        let mut alone = OrificeAlone::new(n);
        c.bench_function(&format!("orifice_step/N_o={n}"), |b| {
            b.iter(|| black_box(alone.step()))
        });
    }
}

fn cancellable_run(c: &mut Criterion) {
    use criterion::BatchSize;
    use microjet::model::actuator::Sample;
    use std::sync::atomic::{AtomicBool, Ordering};
    static STOP: AtomicBool = AtomicBool::new(false);
    const STEPS: u64 = 10_000;
    let mut group = c.benchmark_group("cancellable_run");
    let device = Device::crook();
    let drive = Waveform::Sine {
        amplitude: device.reference_voltage(),
        frequency: 1364.0,
    };
    let mut config = SimulationConfig::new(2.5e-6);
    config.diaphragm_nodes = 20;
    config.orifice_nodes = 20;
    let start = Actuator::new(device, config).expect("valid device");
    group.throughput(Throughput::Elements(STEPS));
    group.bench_function("bare_step_loop/N=20", |b| {
        b.iter_batched_ref(
            || start.clone(),
            |a| {
                let mut sum = 0.0;
                for _ in 0..STEPS {
                    sum += a.step(black_box(&drive)).expect("stable").jet_velocity;
                }
                black_box(sum)
            },
            BatchSize::LargeInput,
        )
    });
    group.bench_function("run_cancellable/N=20", |b| {
        b.iter_batched_ref(
            || start.clone(),
            |a| {
                let mut sum = 0.0;
                a.run_cancellable(
                    black_box(&drive),
                    STEPS as f64 * 2.5e-6,
                    &mut |s: &Sample, _: &Actuator| sum += s.jet_velocity,
                    &|| STOP.load(Ordering::Relaxed),
                )
                .expect("stable");
                black_box(sum)
            },
            BatchSize::LargeInput,
        )
    });
    group.finish();
}

criterion_group!(
    benches,
    coupled_step,
    pressure_jump_step,
    plate_only_step,
    orifice_only_step,
    cancellable_run
);

/// Best time per step over blocks of `MICROJET_BLOCK` steps (default 1000): the block least
/// disturbed by other processes.
fn best_time_per_step(steps: usize, mut step: impl FnMut() -> f64) -> f64 {
    let block = std::env::var("MICROJET_BLOCK")
        .ok()
        .and_then(|b| b.parse().ok())
        .unwrap_or(1000usize)
        .clamp(1, steps.max(1));
    let mut best = f64::INFINITY;
    let mut sink = 0.0;
    let mut done = 0;
    while done < steps {
        let start = Instant::now();
        for _ in 0..block {
            sink += step();
        }
        best = best.min(start.elapsed().as_secs_f64() / block as f64);
        done += block;
    }
    black_box(sink);
    best
}

/// The fixed-step mode: `variant:N:steps`.
fn count_steps(spec: &str) {
    let parts: Vec<&str> = spec.split(':').collect();
    let [variant, n, steps] = parts[..] else {
        panic!("MICROJET_STEPS is variant:N:steps, got {spec}");
    };
    let n: usize = n.parse().expect("N");
    let steps: usize = steps.parse().expect("steps");
    let (mut actuator, drive) = match variant {
        "coupled" => crook_actuator(n, Environment::Coupled),
        "plate" => crook_actuator(n, Environment::Vacuum),
        "pressure_jump" => pressure_jump_actuator(n),
        "orifice" => {
            let mut alone = OrificeAlone::new(n);
            let best = best_time_per_step(steps, || alone.step());
            println!("orifice N={n}: best {:.4} µs per step", best * 1e6);
            return;
        }
        "coupled_pair" => {
            // Two independent runs stepped alternately in one thread: one run's step
            // can overlap the other's (no dependence between them), where a run's
            // consecutive steps depend on each other. Time per actuator step.
            let (mut a, drive) = crook_actuator(n, Environment::Coupled);
            let (mut b, _) = crook_actuator(n, Environment::Coupled);
            let best = best_time_per_step(steps, || {
                a.step(&drive).expect("stable").jet_velocity
                    + b.step(&drive).expect("stable").jet_velocity
            });
            println!(
                "coupled_pair N={n}: best {:.4} µs per actuator step",
                best * 1e6 / 2.0
            );
            return;
        }
        _ => panic!("unknown variant {variant}"),
    };
    let before = actuator.evaluations_per_step();
    let best = best_time_per_step(steps, || {
        actuator.step(&drive).expect("stable").jet_velocity
    });
    println!(
        "{variant} N={n}: best {:.4} µs per step, {:.3} orifice evaluations per step ({before:.3} over the warm-up)",
        best * 1e6,
        actuator.evaluations_per_step()
    );
    // The final state to all digits, so that two variants can be compared bit for bit.
    let s = actuator.sample();
    println!(
        "{variant} N={n}: final state: Ū {:e} m/s, P_c {:e} Pa, w(0) {:e} m, ṁ {:e} kg/s, ΔV {:e} m³",
        s.jet_velocity, s.cavity_pressure, s.centre_deflection, s.mass_flow, s.swept_volume
    );
}

/// The core's state to stderr (stdout keeps the timing first and the final state last);
/// `MICROJET_PROBE=off` skips it (under callgrind, where it only costs time).
fn report_core(when: &str) {
    if std::env::var("MICROJET_PROBE").is_ok_and(|v| v == "off") {
        return;
    }
    if let Some(state) = probe::core_state() {
        eprintln!("{when}: {state}");
    }
}

fn main() {
    if let Ok(spec) = std::env::var("MICROJET_STEPS") {
        report_core("before");
        count_steps(&spec);
        report_core("after");
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
