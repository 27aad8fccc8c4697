//! Fuzz target: arbitrary bytes through the experiment loader and, for the inputs
//! it accepts, the device builder, the regime checks and the work estimate — nothing
//! may panic, and no accepted file (without `allow_long_run` or `max_steps`) is over
//! the limits of `experiment::estimate` (the property of `tests/suite/bounded.rs`).
//! Run it with `-timeout=2 -rss_limit_mb=2048`: a slow or memory-hungry input (the
//! loader never simulates) is then a crash too. A first
//! byte of 0 switches to raw device parameters (eight f64 from the remaining bytes)
//! handed to the builder directly, past the loader's checks, so the builder's own
//! validation is exercised on values no checked file can hold.

#![no_main]

use libfuzzer_sys::fuzz_target;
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

fuzz_target!(|data: &[u8]| {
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
});
