// The experiment_file fuzz target's body, included by fuzz/fuzz_targets/experiment_file.rs
// and by the test suite (tests/suite/fuzz_bodies.rs), which compiles it with the crate and
// runs it over the seed files, so that a change of the core API cannot break the fuzz
// target unseen (the fuzz crate is a workspace of its own that CI does not build).
// Plain comments: an included file cannot carry inner doc comments.

use microjet::experiment::estimate::Limits;
use microjet::experiment::load::{build_device, drive_amplitude};
use microjet::experiment::spec::device::cavity_process;
use microjet::experiment::spec::{DeviceSpec, Preset};
use microjet::model::cavity::CavityProcess;
use microjet::model::regime::{Conditions, regime_warnings};
use std::path::Path;

fn conditions(voltage: f64, nodes: usize, process: CavityProcess) -> Conditions {
    Conditions {
        voltage,
        drive_frequency_hz: Some(1000.0),
        sine: true,
        dt: Some(1e-6),
        diaphragm_nodes: nodes,
        gas: true,
        cavity_process: process,
    }
}

pub fn run(data: &[u8]) {
    if let [0, rest @ ..] = data {
        let mut x = rest
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])));
        let mut next = || x.next();
        let preset = if next().is_some_and(|v| v > 0.0) {
            Preset::PressureJump
        } else {
            Preset::Crook
        };
        let spec = DeviceSpec {
            preset: Some(preset),
            g_um: next(),
            damping_factor: next(),
            orifice_radius_mm: next(),
            orifice_length_mm: next(),
            cavity_height_mm: next(),
            diaphragm_radius_mm: next(),
            diaphragm_thickness_um: next(),
            piezo_radius_mm: next(),
            piezo_thickness_um: next(),
            structural_damping: next(),
            d31_pm_per_v: next(),
            diaphragm_youngs_modulus_gpa: next(),
            diaphragm_poisson_ratio: next(),
            piezo_relative_permittivity: next(),
            gas_density_kg_per_m3: next(),
            gas_gamma: next(),
            ..DeviceSpec::default()
        };
        if let Ok(device) = build_device(&spec, 12) {
            let _ = regime_warnings(&device, &conditions(20.0, 12, CavityProcess::Isothermal));
        }
        return;
    }
    let text = String::from_utf8_lossy(data);
    match microjet::experiment::parse(&text, Path::new("fuzz.toml")) {
        Ok(e) => {
            let f = &e.file;
            if !f.allow_long_run && f.max_steps.is_none() {
                let (estimate, refusal) = microjet::experiment::estimate_work(&e)
                    .expect("an accepted file is estimated");
                assert!(refusal.is_none(), "accepted, then refused: {refusal:?}");
                assert!(estimate.refusal(&Limits::DEFAULT).is_none(), "{estimate:?}");
            }
            if let Ok(device) = build_device(&f.device, f.grid.diaphragm_nodes) {
                let v = drive_amplitude(&f.drive, &device);
                let process = cavity_process(&f.device).unwrap_or_default();
                let c = conditions(v, f.grid.diaphragm_nodes, process);
                let _ = regime_warnings(&device, &c);
            }
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
}
