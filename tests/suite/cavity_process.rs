//! The cavity process (isothermal, adiabatic, polytropic) against the exact linear
//! resonator: the free Helmholtz oscillation of a rigid-diaphragm device follows the
//! characteristic equation with c² = n·P_a/ρ_a, and helium against air scales as it says.

use crate::coupled::{free_response_of, oscillation_of};
use microjet::closed_form::helmholtz::{oscillating_root, oscillating_root_polytropic};
use microjet::complex::Complex;
use microjet::library::gases::gas_entry;
use microjet::model::actuator::{Actuator, SimulationConfig};
use microjet::model::air::Air;
use microjet::model::cavity::{CavityProcess, GasLaw, thermal_regime};
use microjet::model::device::Device;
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
