//! The cavity process (isothermal, adiabatic, polytropic) against the exact linear
//! resonator: the free Helmholtz oscillation of a rigid-diaphragm device follows the
//! characteristic equation with c² = n·P_a/ρ_a, and helium against air scales as it says.

use crate::coupled::{free_response_of, oscillation_of, record};
use microjet::closed_form::helmholtz::{oscillating_root, oscillating_root_polytropic};
use microjet::complex::Complex;
use microjet::experiment::studies::common::config;
use microjet::experiment::{Context, NoProgress};
use microjet::library::gases::gas_entry;
use microjet::model::actuator::{Actuator, Environment, SimulationConfig};
use microjet::model::air::Air;
use microjet::model::cavity::{CavityProcess, GasLaw, thermal_regime};
use microjet::model::device::Device;
use microjet::model::drive::Waveform;
use microjet::theory;

/// The device's orifice length and cavity volume.
fn geometry() -> (f64, f64) {
    let device = Device::pressure_jump(625e-6, 500e-6, 1.0, 20).unwrap();
    (device.orifice.length, device.cavity_volume())
}

/// The simulated (α, λ) at radius `r` and the exact linear resonator's, for `gas` under
/// `process`.
fn simulated_and_exact(r: f64, gas: Air, process: CavityProcess) -> ((f64, f64), Complex) {
    let (l, v) = geometry();
    let mut stiff = gas;
    stiff.ambient_pressure *= process.index();
    let eq21 = theory::damped_helmholtz_oscillation(&stiff, r, l, v)
        .unwrap()
        .expect("oscillating");
    let guess = Complex::new(-eq21.decay_rate, eq21.angular_frequency);
    let exact = oscillating_root_polytropic(&gas, process.index(), (r, l, v), guess).unwrap();
    let (samples, pa) = free_response_of(r, Some(gas), process);
    (oscillation_of(&samples, pa), exact)
}

/// Relative errors of (α, λ) against the exact root.
fn errors((alpha, lambda): (f64, f64), exact: Complex) -> (f64, f64) {
    (
        (alpha - exact.im) / exact.im,
        (lambda + exact.re) / -exact.re,
    )
}

#[test]
fn adiabatic_and_polytropic_free_oscillation_match_the_exact_resonator_with_c2_n_p_over_rho() {
    let air = Air::PAPER;
    let gamma = gas_entry("air").unwrap().gas().thermo.gamma;
    let (l, v) = geometry();
    for process in [
        CavityProcess::Adiabatic { gamma },
        CavityProcess::Polytropic { index: 1.2, gamma },
    ] {
        let mut stiff = air;
        stiff.ambient_pressure *= process.index();
        // ζ = 0.4 of Eq. 19 at this process's c².
        let r = theory::helmholtz_threshold_radius(&stiff, l, v).unwrap() * 0.4f64.powf(-1.0 / 3.0);
        let (simulated, exact) = simulated_and_exact(r, air, process);
        let (ea, el) = errors(simulated, exact);
        println!(
            "{process:?}: R = {:.1} µm, α {ea:+.2e}, λ {el:+.2e} from the exact resonator",
            r * 1e6
        );
        // The same bounds as the isothermal test (coupled::free_helmholtz_oscillation_…).
        assert!(
            ea.abs() < 2e-3 && el.abs() < 5e-3,
            "{process:?} vs exact: {ea} {el}"
        );
        // And not the isothermal resonator: its frequency is √n lower.
        let isothermal = oscillating_root(&air, r, l, v, exact).unwrap();
        assert!(
            ((isothermal.im - simulated.0) / simulated.0).abs() > 0.05,
            "{process:?}: indistinguishable from the isothermal resonator"
        );
    }
}

#[test]
fn helium_against_air_scales_as_the_exact_resonator_says() {
    let air = gas_entry("air").unwrap().gas();
    let helium = gas_entry("helium").unwrap().gas();
    let (l, v) = geometry();
    let adiabatic = |g: f64| CavityProcess::Adiabatic { gamma: g };
    let mut stiff = helium.air;
    stiff.ambient_pressure *= helium.thermo.gamma;
    // One radius for both gases: ζ = 0.5 in helium (viscous, ν 8× air's), ζ ≈ 0.2 in air.
    let r = theory::helmholtz_threshold_radius(&stiff, l, v).unwrap() * 0.5f64.powf(-1.0 / 3.0);
    let (sim_he, exact_he) = simulated_and_exact(r, helium.air, adiabatic(helium.thermo.gamma));
    let (sim_air, exact_air) = simulated_and_exact(r, air.air, adiabatic(air.thermo.gamma));
    for (what, sim, exact) in [("helium", sim_he, exact_he), ("air", sim_air, exact_air)] {
        let (ea, el) = errors(sim, exact);
        println!(
            "{what}: R = {:.1} µm, α = {:.1} rad/s ({ea:+.2e}), λ = {:.1} 1/s ({el:+.2e})",
            r * 1e6,
            sim.0,
            sim.1
        );
        assert!(
            ea.abs() < 2e-3 && el.abs() < 5e-3,
            "{what} vs exact: {ea} {el}"
        );
    }
    let simulated_ratio = sim_he.0 / sim_air.0;
    let exact_ratio = exact_he.im / exact_air.im;
    // The inviscid limit would be the ratio of sound speeds, √(γkT) (2.99); viscosity
    // lowers helium's more.
    let sound_ratio = (GasLaw::new(&helium.air, adiabatic(helium.thermo.gamma)).sound_speed())
        / GasLaw::new(&air.air, adiabatic(air.thermo.gamma)).sound_speed();
    println!(
        "α_He/α_air = {simulated_ratio:.4} (exact resonator {exact_ratio:.4}, sound speeds {sound_ratio:.4})"
    );
    assert!(((simulated_ratio - exact_ratio) / exact_ratio).abs() < 3e-3);
    assert!(simulated_ratio < sound_ratio);
}

#[test]
fn isothermal_process_is_the_default_and_bad_indices_are_rejected() {
    let config = SimulationConfig::new(1e-6);
    assert_eq!(config.cavity_process, CavityProcess::Isothermal);
    let bad = [
        CavityProcess::Adiabatic { gamma: 0.9 },
        CavityProcess::Polytropic {
            index: 0.99,
            gamma: 1.4,
        },
        CavityProcess::Polytropic {
            index: 1.5,
            gamma: 1.4,
        },
        CavityProcess::Polytropic {
            index: f64::NAN,
            gamma: 1.4,
        },
    ];
    for process in bad {
        let mut config = SimulationConfig::new(1e-6);
        config.cavity_process = process;
        let e = Actuator::new(Device::crook(), config)
            .unwrap_err()
            .to_string();
        assert!(e.contains("cavity_process"), "{process:?}: {e}");
    }
}

#[test]
fn thermal_regime_flags_the_isothermal_crook_cavity_at_khz_and_a_slow_adiabatic_one() {
    let crook = Device::crook();
    let air = crook.air;
    let gamma = 1.4;
    // H = 2 mm: (H/2)²/α ≈ 0.047 s, far above a 1366 Hz period.
    let w = thermal_regime(
        crook.cavity_height,
        &air,
        CavityProcess::Isothermal,
        1.0 / 1366.0,
    );
    assert_eq!(w.map(|w| w.code).as_deref(), Some("cavity_not_isothermal"));
    assert!(
        thermal_regime(
            crook.cavity_height,
            &air,
            CavityProcess::Adiabatic { gamma },
            1.0 / 1366.0
        )
        .is_none()
    );
    // A 10 µm gap at 1 Hz: heat reaches the walls ~10⁵ times per cycle.
    let w = thermal_regime(10e-6, &air, CavityProcess::Adiabatic { gamma }, 1.0);
    assert_eq!(w.map(|w| w.code).as_deref(), Some("cavity_not_adiabatic"));
    assert!(thermal_regime(10e-6, &air, CavityProcess::Isothermal, 1.0).is_none());
}

/// The free Helmholtz oscillation (α, λ) of an experiment file's device (rigid diaphragm,
/// 1 Pa initial overpressure) under the simulation settings a study builds from the file,
/// and the file's cavity process.
fn file_oscillation(device_keys: &str) -> ((f64, f64), CavityProcess) {
    let text = format!(
        "id = \"t\"\ntitle = \"t\"\nkind = \"resonance\"\n[device]\npreset = \"crook\"\n{device_keys}\n\
         [drive]\nwaveform = \"sine\"\nfield_v_per_um = 0.2\n[grid]\ndiaphragm_nodes = 20\norifice_nodes = 60\n\
         [resonance]\nsweep_hz = {{ from = 600.0, to = 2400.0, points = 5 }}\nmeasured_hz = 1366.0\n"
    );
    let experiment = microjet::experiment::parse(&text, std::path::Path::new("t.toml"))
        .unwrap_or_else(|e| panic!("{e}"));
    let ctx = Context {
        experiment: &experiment,
        progress: &NoProgress,
    };
    let device = ctx.device().unwrap();
    let process = ctx.cavity_process().unwrap();
    let (r, l, v) = (
        device.orifice.radius,
        device.orifice.length,
        device.cavity_volume(),
    );
    let mut stiff = device.air;
    stiff.ambient_pressure *= process.index();
    let period =
        2.0 * std::f64::consts::PI / theory::helmholtz_angular_frequency(&stiff, r, l, v).unwrap();
    let grid = &experiment.file.grid;
    let mut cfg = config(grid, period / 2000.0, Environment::RigidDiaphragm, process);
    let pa = device.air.ambient_pressure;
    cfg.initial_cavity_pressure = Some(pa + 1.0);
    let (_, samples) = record(device, cfg, &Waveform::Off, 4.0 * period);
    (oscillation_of(&samples, pa), process)
}

#[test]
fn a_device_files_adiabatic_cavity_raises_the_helmholtz_frequency_as_the_exact_resonator_says() {
    let ((iso, _), isothermal) = file_oscillation("");
    let ((adi, _), adiabatic) = file_oscillation("cavity_process = \"adiabatic\"");
    assert_eq!(isothermal, CavityProcess::Isothermal, "the default");
    let gamma = gas_entry("air").unwrap().gas().thermo.gamma;
    assert_eq!(adiabatic, CavityProcess::Adiabatic { gamma });
    let d = Device::crook();
    let geometry = (d.orifice.radius, d.orifice.length, d.cavity_volume());
    let guess = Complex::new(0.0, 2.0 * std::f64::consts::PI * 3000.0);
    let exact = |n: f64| {
        oscillating_root_polytropic(&d.air, n, geometry, guess)
            .unwrap()
            .im
    };
    let (simulated, expected) = (adi / iso, exact(gamma) / exact(1.0));
    println!(
        "Crook device, rigid diaphragm: ω_adiabatic/ω_isothermal = {simulated:.5} simulated, \
         {expected:.5} exact resonator, √γ = {:.5}",
        gamma.sqrt()
    );
    // Each frequency is within 2e-3 of the exact root (the test above), so their ratio
    // within 4e-3; √γ - 1 = 0.18 is far outside it.
    assert!(
        ((simulated - expected) / expected).abs() < 4e-3,
        "{simulated} vs {expected}"
    );
    assert!(simulated > 1.1, "{simulated}");
}

#[test]
fn studies_warn_when_their_cavity_process_does_not_fit_its_thermal_diffusion_time() {
    use microjet::experiment::file_regime_warnings;
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments");
    let thermal = |file: &str, edit: &dyn Fn(String) -> String| {
        let path = root.join(file);
        let text = edit(std::fs::read_to_string(&path).expect("shipped file"));
        let exp = microjet::experiment::parse(&text, &path).expect("valid");
        file_regime_warnings(&exp)
            .into_iter()
            .filter(|w| w.contains("thermal diffusion time"))
            .collect::<Vec<_>>()
    };
    let same = |s: String| s;
    // The paper's isothermal Crook cavity at 1356 Hz: flagged, with the way to the
    // other limit; the adiabatic variant is not.
    let fig3 = thermal("fig3_orifice_radius.toml", &same);
    assert_eq!(fig3.len(), 1, "{fig3:?}");
    assert!(
        fig3[0].contains("[cavity_not_isothermal]")
            && fig3[0].contains("cavity_process = \"adiabatic\"")
    );
    assert!(thermal("fig3_adiabatic.toml", &same).is_empty());
    // A 10 µm cavity of the same device (its Helmholtz period ~20× shorter, so a finer
    // Δt): (H/2)²/α ≈ 1.2 µs, below a tenth of every period.
    let shallow = thermal("fig3_orifice_radius.toml", &|s| {
        s.replace("[device]\n", "[device]\ncavity_height_mm = 0.01\n")
            .replace("steps_per_period = 200 ", "steps_per_period = 2000 ")
    });
    assert!(shallow.is_empty(), "{shallow:?}");
}
