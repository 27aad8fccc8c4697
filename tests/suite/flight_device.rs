//! The flight-scale design of `experiments/design_flight.toml` as a device and a step run,
//! shared by the tolerance tests (`uq.rs`) and the per-sample benchmark
//! (`benches/tolerance_sample.rs` includes this file).

use microjet::analysis::device_metrics::StepRun;
use microjet::model::device::Device;

/// The flight-scale optimum of `experiments/design_flight.toml` (figures/
/// design_flight.design.json), critically damped on 20 nodes, and the design study's
/// simulated check of it: its step, time step (shortest time scale / 200) and duration.
pub fn flight_device() -> (Device, StepRun) {
    let mut d = Device::pressure_jump_undamped(1e-6, 3.7427701078538707e-06).expect("device");
    d.orifice.length = 7.4855402157977225e-06;
    d.cavity_height = 2.000000003274946e-06;
    d.diaphragm.radius = 7.500000006736973e-05;
    d.diaphragm.thickness = 1.0369754609308544e-06;
    d.piezo.radius = 6.450000005793797e-05;
    d.piezo.thickness = 1.2651100623356424e-06;
    d.diaphragm.damping = d.critical_damping(20).expect("damping");
    let run = StepRun {
        amplitude: 0.2e6 * d.piezo.thickness,
        dt: 3.1129617956098833e-07 / 200.0,
        duration: 1.1 * 5.8904862254808615e-06,
        diaphragm_nodes: 20,
        orifice_nodes: 20,
    };
    (d, run)
}
