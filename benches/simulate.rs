//! Cost of a `simulate` run (issue target: 100 drive cycles at N_d = N_o = 20 under
//! 0.1 s): the Crook device at its plate eigenfrequency, 200 steps per period, 100
//! periods (20 000 coupled steps) through the study's own time loop (decimated series,
//! last period and 101 export profiles kept, and the energy budget metered at every
//! step as the study does). Run with `cargo bench --bench simulate`.

use criterion::{Criterion, criterion_group, criterion_main};
use microjet::analysis::energy::dielectric_capacitance;
use microjet::analysis::energy_budget::BudgetMeter;
use microjet::experiment::studies::simulate::run::{Duration, run};
use microjet::library::materials::piezoceramic;
use microjet::model::actuator::{Actuator, SimulationConfig};
use microjet::model::device::Device;
use microjet::model::drive::Waveform;
use std::hint::black_box;

fn simulate(c: &mut Criterion) {
    let device = Device::crook();
    let f = 1356.1; // plate mode 1 of the Crook device at N_d = 20, Hz
    let config = SimulationConfig::new(1.0 / (200.0 * f));
    let drive = Waveform::Sine {
        amplitude: 20.0,
        frequency: f,
    };
    let mut group = c.benchmark_group("simulate");
    group.sample_size(10);
    group.bench_function("crook_100_cycles_20x20", |b| {
        b.iter(|| {
            let mut actuator = Actuator::new(device.clone(), config).expect("valid");
            let (_, pzt) = piezoceramic("pzt_5a").expect("library");
            let c_p = dielectric_capacitance(&device, pzt.relative_permittivity_free);
            let mut meter = BudgetMeter::new(&actuator, c_p, pzt.loss_tangent, 0.0);
            let duration = Duration::Cycles {
                count: 100,
                steps: 200,
            };
            let sizes = (4000, 101);
            let out = run(
                &mut actuator,
                &drive,
                duration,
                sizes,
                Some(&mut meter),
                &|| false,
            )
            .expect("runs");
            black_box(out.steps)
        })
    });
    group.finish();
}

criterion_group!(benches, simulate);
criterion_main!(benches);
