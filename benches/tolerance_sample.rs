//! Cost of one tolerance-study sample of the flight-scale design (`design_flight`'s
//! optimum: R_o 3.743 µm, l 7.486 µm, H 2 µm, R_d 75 µm, t_d 1.037 µm, R_p 64.5 µm,
//! t_p 1.265 µm, critically damped): the modal and theory metrics alone, one coupled step
//! run (4163 steps of 1.56 ns, the design study's check), and a batch of 64 samples with
//! six parameters scattered, evaluated on every core. Per-sample cost × 10⁴ and × 8192
//! (the Saltelli design of 6 parameters at N = 1024) gives the study's wall times.
//! Run with `cargo bench --bench tolerance_sample` (release), or add `--profile dev` for the
//! profile `cargo run --bin reproduce` uses.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use microjet::analysis::device_metrics::{device_metrics, modal_metrics};
use microjet::experiment::NoProgress;
use microjet::uq::distribution::{Distribution, Shape, Spread, Tolerance};
use microjet::uq::parameters::DeviceParameter;
use microjet::uq::runner::evaluate_devices;
use microjet::uq::sampling::{SamplingMethod, unit_samples};
use std::hint::black_box;

#[path = "../tests/suite/flight_device.rs"]
mod flight_device;
use flight_device::flight_device;

fn tolerance_sample(c: &mut Criterion) {
    let (device, run) = flight_device();
    let mut group = c.benchmark_group("tolerance_sample");
    group.sample_size(20);
    group.bench_function("modal_metrics", |b| {
        b.iter(|| black_box(modal_metrics(black_box(&device), 20).expect("valid").f1_hz))
    });
    group.bench_function("coupled_step_run", |b| {
        b.iter(|| black_box(device_metrics(black_box(&device), &run).expect("stable")))
    });
    // Six parameters at 2 % (relative, normal): a realistic spread of runs.
    let parameters = [
        DeviceParameter::OrificeRadius,
        DeviceParameter::OrificeLength,
        DeviceParameter::CavityHeight,
        DeviceParameter::DiaphragmRadius,
        DeviceParameter::DiaphragmThickness,
        DeviceParameter::PiezoThickness,
    ];
    let tolerance = Tolerance {
        shape: Shape::Normal,
        spread: Spread::Relative(0.02),
        truncation: None,
    };
    let distributions: Vec<Distribution> = parameters
        .iter()
        .map(|p| p.distribution(&device, &tolerance))
        .collect::<Result<_, _>>()
        .expect("valid");
    let batch = 64;
    let samples = unit_samples(SamplingMethod::Sobol, batch, parameters.len(), 1)
        .and_then(|u| u.to_parameters(&distributions))
        .expect("samples");
    group.throughput(Throughput::Elements(batch as u64));
    group.sample_size(10);
    group.bench_function("parallel_batch_of_64", |b| {
        b.iter(|| {
            let out = evaluate_devices(&device, &parameters, &samples, Some(&run), 20, &NoProgress)
                .expect("not cancelled");
            black_box(out.len())
        })
    });
    group.finish();
}

criterion_group!(benches, tolerance_sample);
criterion_main!(benches);
