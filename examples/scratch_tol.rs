use microjet::analysis::device_metrics::{device_metrics, StepRun};
use microjet::experiment::{load, studies};
use microjet::design::verify::{simulate, SimulationSettings};
use microjet::model::plate::Plate;
use microjet::model::modal::fundamental_mode;
fn main() {
    let exp = load(std::path::Path::new("experiments/design_flight.toml")).unwrap();
    let p = studies::design::problem(&exp).unwrap();
    let sol = p.solve().unwrap();
    let dev = p.device(&sol.design).unwrap();
    let settings = SimulationSettings { duration_response_times: 3.0, steps_per_time_scale: 200, orifice_nodes: 20, trace_points: 10 };
    let chk = simulate(&p, &sol, &settings).unwrap();
    let run = StepRun { amplitude: chk.voltage, dt: chk.dt, duration: chk.steps as f64 * chk.dt, diaphragm_nodes: 20, orifice_nodes: 20 };
    println!("perf resp {:e} puff {:e} taud {:e}", sol.performance.response_time, sol.performance.puff_time, sol.performance.diaphragm_response_time);
    for k in [0.9, 0.95, 0.98, 1.0, 1.02, 1.05, 1.1] {
        let mut d = dev.clone(); d.orifice.radius *= k;
        let m = device_metrics(&d, &run).unwrap();
        let pf = m.puff.unwrap();
        println!("Ro x{k}: zeta {:.4} peak {:.4} minafter {:.5} dur {:?}", m.damping_ratio, pf.peak_jet_velocity, pf.min_jet_velocity_after_peak, pf.puff_duration);
    }
    for k in [0.9, 0.95, 1.0, 1.05, 1.1] {
        let mut d = dev.clone(); d.diaphragm.thickness *= k;
        let m = device_metrics(&d, &run).unwrap();
        let pf = m.puff.unwrap();
        println!("td x{k}: f1 {:.0} peak {:.4} minafter {:.5} dur {:?}", m.f1_hz, pf.peak_jet_velocity, pf.min_jet_velocity_after_peak, pf.puff_duration);
    }
    for k in [0.9, 1.0, 1.1] {
        let mut d = dev.clone(); d.cavity_height *= k;
        let m = device_metrics(&d, &run).unwrap();
        let pf = m.puff.unwrap();
        println!("H x{k}: zeta {:.4} peak {:.4} minafter {:.5} dur {:?}", m.damping_ratio, pf.peak_jet_velocity, pf.min_jet_velocity_after_peak, pf.puff_duration);
    }
    let crook = microjet::model::device::Device::crook();
    let plate = Plate::new(crook.plate_spec(20)).unwrap();
    let mode = fundamental_mode(&plate).unwrap();
    println!("crook mode {:?}", mode);
}
