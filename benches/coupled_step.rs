//! Cost of one coupled time step (plate + cavity + orifice, predictor–corrector) at
//! several grid sizes; the per-step cost should be linear in N. And the cost of the
//! cancellation poll: 10⁴ steps by `Actuator::run_cancellable` (a stop request read
//! every `poll_interval` steps) against the same steps in a bare `step` loop.
//! Run with `cargo bench`; results are quoted in the README.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use microjet::model::actuator::{Actuator, SimulationConfig};
use microjet::model::device::Device;
use microjet::model::drive::Waveform;
use std::hint::black_box;

fn coupled_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("coupled_step");
    let device = Device::crook();
    let drive = Waveform::Sine {
        amplitude: device.reference_voltage(),
        frequency: 1364.0,
    };
    for n in [20usize, 80, 320, 2000] {
        let mut config = SimulationConfig::new(2.5e-6);
        config.diaphragm_nodes = n;
        config.orifice_nodes = n;
        let mut actuator = Actuator::new(device.clone(), config).expect("valid device");
        // Start from a developed oscillation, not from rest.
        for _ in 0..2000 {
            actuator.step(&drive).expect("stable");
        }
        group.throughput(Throughput::Elements(1));
        group.bench_with_input(BenchmarkId::new("N_d=N_o", n), &n, |b, _| {
            b.iter(|| {
                let s = actuator.step(black_box(&drive)).expect("stable");
                black_box(s.jet_velocity)
            })
        });
    }
    group.finish();
}

fn plate_only_step(c: &mut Criterion) {
    let device = Device::crook();
    let drive = Waveform::Sine {
        amplitude: device.reference_voltage(),
        frequency: 1364.0,
    };
    let mut config = SimulationConfig::new(2.5e-6);
    config.diaphragm_nodes = 80;
    config.environment = microjet::model::actuator::Environment::Vacuum;
    let mut actuator = Actuator::new(device, config).expect("valid device");
    c.bench_function("vacuum_plate_step/N_d=80", |b| {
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

criterion_group!(benches, coupled_step, plate_only_step, cancellable_run);
criterion_main!(benches);
