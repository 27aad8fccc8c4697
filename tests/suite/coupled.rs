//! Verification of the coupled actuator: mass conservation, the free Helmholtz
//! oscillation of cavity + orifice against the exact linear resonator and Eq. 21, the
//! overdamped/oscillating switch of Eq. 20, the Fig. 2 resonance, divergence detection
//! and bad input.

use microjet::analysis::frequency_response::{
    ResponseSettings, ring_down_frequency, steady_response,
};
use microjet::analysis::search::golden_max;
use microjet::closed_form::helmholtz::oscillating_root;
use microjet::complex::Complex;
use microjet::model::actuator::{Actuator, Environment, Sample, SimulationConfig};
use microjet::model::air::Air;
use microjet::model::cavity::CavityProcess;
use microjet::model::device::Device;
use microjet::model::drive::Waveform;
use microjet::model::modal::modal_analysis;
use microjet::model::plate::Plate;
use microjet::theory;

/// Runs and returns every sample.
pub(crate) fn record(
    device: Device,
    config: SimulationConfig,
    drive: &Waveform,
    t_end: f64,
) -> (Actuator, Vec<Sample>) {
    let mut a = Actuator::new(device, config).unwrap();
    let mut samples = vec![*a.sample()];
    a.run(drive, t_end, &mut |s: &Sample, _: &Actuator| {
        samples.push(*s)
    })
    .unwrap();
    (a, samples)
}

fn assert_mass_conserved(samples: &[Sample], dt: f64, what: &str) {
    let m0 = samples[0].cavity_mass;
    let mut outflow = 0.0;
    let mut max_change: f64 = 0.0;
    let mut max_err: f64 = 0.0;
    for w in samples.windows(2) {
        outflow += 0.5 * dt * (w[0].mass_flow + w[1].mass_flow);
        let change = m0 - w[1].cavity_mass;
        max_change = max_change.max(change.abs());
        max_err = max_err.max((change - outflow).abs());
    }
    assert!(max_change > 0.0, "{what}: nothing flowed");
    let rel = max_err / max_change;
    println!("{what}: mass-balance error {rel:e} of the largest mass change {max_change:e} kg");
    assert!(rel <= 1e-9, "{what}: relative mass error {rel:e}");
}

#[test]
fn coupled_synthetic_jet_conserves_mass() {
    let device = Device::crook();
    let v = device.reference_voltage();
    let config = SimulationConfig::new(2.5e-6);
    let (a, samples) = record(
        device,
        config,
        &Waveform::Sine {
            amplitude: v,
            frequency: 1364.0,
        },
        4e-3,
    );
    assert_mass_conserved(&samples, config.dt, "synthetic jet");
    // The state equation holds exactly: P_c (V₀ − ΔV) = M kT.
    let s = a.sample();
    let air = a.device().air;
    let volume = a.device().cavity_volume() - s.swept_volume;
    assert!((s.cavity_pressure * volume / air.kt() - s.cavity_mass).abs() <= 1e-12 * s.cavity_mass);
}

#[test]
fn pressure_jump_puff_conserves_mass() {
    let device = Device::pressure_jump(1e-6, 5.8e-6, 1.0, 20).unwrap();
    let v = device.reference_voltage();
    let config = SimulationConfig::new(2e-9);
    let (_, samples) = record(
        device,
        config,
        &Waveform::Step {
            amplitude: v,
            start: 0.0,
        },
        2e-6,
    );
    assert_mass_conserved(&samples, config.dt, "pressure jump");
}

/// Free oscillation of the g = 625 µm cavity with a rigid diaphragm after a small
/// pressure jump: (damped frequency, decay rate) from zero crossings and extrema.
fn free_response(orifice_radius: f64) -> (Vec<Sample>, f64) {
    free_response_of(orifice_radius, None, CavityProcess::Isothermal)
}

/// The free oscillation of the g = 625 µm rigid-diaphragm device after a 1 Pa jump,
/// filled with `gas` (None: the paper's air) under `process`, over four periods of
/// Eq. 13 at c² = n·kT.
pub(crate) fn free_response_of(
    orifice_radius: f64,
    gas: Option<Air>,
    process: CavityProcess,
) -> (Vec<Sample>, f64) {
    let mut device = Device::pressure_jump(625e-6, orifice_radius, 1.0, 20).unwrap();
    device.orifice.radius = orifice_radius;
    if let Some(gas) = gas {
        device.air = gas;
    }
    let air = device.air;
    let mut stiff_air = air;
    stiff_air.ambient_pressure *= process.index();
    let omega0 = theory::helmholtz_angular_frequency(
        &stiff_air,
        orifice_radius,
        device.orifice.length,
        device.cavity_volume(),
    )
    .unwrap();
    let period = 2.0 * std::f64::consts::PI / omega0;
    let mut config = SimulationConfig::new(period / 2000.0);
    config.environment = Environment::RigidDiaphragm;
    config.orifice_nodes = 60;
    // 1 Pa: linear regime (the compressibility terms scale with ΔP/P_a ≈ 1e-5).
    config.initial_cavity_pressure = Some(air.ambient_pressure + 1.0);
    config.cavity_process = process;
    let (_, samples) = record(device, config, &Waveform::Off, 4.0 * period);
    (samples, air.ambient_pressure)
}

fn free_oscillation(orifice_radius: f64) -> (f64, f64) {
    let (samples, pa) = free_response(orifice_radius);
    oscillation_of(&samples, pa)
}

/// (α, λ) of a free oscillation: the mean half-period between zero crossings of the
/// gauge pressure and the decay of its (parabolically refined) extrema.
pub(crate) fn oscillation_of(samples: &[Sample], pa: f64) -> (f64, f64) {
    let x: Vec<(f64, f64)> = samples
        .iter()
        .map(|s| (s.time, s.cavity_pressure - pa))
        .collect();
    let mut crossings = vec![];
    let mut extrema = vec![];
    for i in 1..x.len() - 1 {
        let (t0, a) = x[i - 1];
        let (t1, b) = x[i];
        if a.signum() != b.signum() && a != 0.0 {
            crossings.push(t0 + (t1 - t0) * a / (a - b));
        }
        let c = x[i + 1].1;
        if (b.abs() > a.abs()) && (b.abs() >= c.abs()) && i > 1 {
            // Parabolic refinement of |x| through three samples.
            let (ya, yb, yc) = (a.abs(), b.abs(), c.abs());
            let denom = ya - 2.0 * yb + yc;
            let shift = if denom != 0.0 {
                0.5 * (ya - yc) / denom
            } else {
                0.0
            };
            extrema.push((t1 + shift * (t1 - t0), yb - 0.25 * (ya - yc) * shift));
        }
    }
    // Skip the first half-period, where the pipe's faster viscous modes still act.
    let half_periods: Vec<f64> = crossings.windows(2).skip(1).map(|w| w[1] - w[0]).collect();
    let alpha =
        std::f64::consts::PI / (half_periods.iter().sum::<f64>() / half_periods.len() as f64);
    let (e0, e1) = (extrema[1], extrema[extrema.len() - 1]);
    let lambda = (e0.1 / e1.1).ln() / (e1.0 - e0.0);
    (alpha, lambda)
}

#[test]
fn free_helmholtz_oscillation_matches_exact_linear_theory_and_eq21() {
    let device = Device::pressure_jump(625e-6, 500e-6, 1.0, 20).unwrap();
    let (air, l, v) = (device.air, device.orifice.length, device.cavity_volume());
    let threshold = theory::helmholtz_threshold_radius(&air, l, v).unwrap();
    // ζ = 0.5 and 0.3 of Eq. 19 (ζ ∝ R^-3): Womersley numbers √(3/ζ) ≈ 2.4 and 3.2.
    for zeta in [0.5f64, 0.3] {
        let r = threshold * zeta.powf(-1.0 / 3.0);
        let eq21 = theory::damped_helmholtz_oscillation(&air, r, l, v)
            .unwrap()
            .unwrap();
        let exact = oscillating_root(
            &air,
            r,
            l,
            v,
            Complex::new(-eq21.decay_rate, eq21.angular_frequency),
        )
        .unwrap();
        let (alpha, lambda) = free_oscillation(r);
        let (ea, el) = (
            (alpha - exact.im) / exact.im,
            (lambda + exact.re) / -exact.re,
        );
        let (pa, pl) = (
            (alpha - eq21.angular_frequency) / eq21.angular_frequency,
            (lambda - eq21.decay_rate) / eq21.decay_rate,
        );
        println!(
            "ζ = {zeta}: R = {:.1} µm, α = {alpha:.4} rad/s (exact {:.4}, Eq. 21 {:.4}), λ = {lambda:.4} 1/s (exact {:.4}, Eq. 21 {:.4}); vs exact {ea:+.2e}/{el:+.2e}, vs Eq. 21 {pa:+.3}/{pl:+.3}",
            r * 1e6,
            exact.im,
            eq21.angular_frequency,
            -exact.re,
            eq21.decay_rate
        );
        // The solver reproduces the exact linear resonator closely ...
        assert!(ea.abs() < 2e-3 && el.abs() < 5e-3, "vs exact: {ea} {el}");
        // ... and Eq. 21's quasi-parabolic profile within its accuracy at these
        // Womersley numbers (it overestimates the damping as Wo grows).
        assert!(pa.abs() < 0.12 && pl.abs() < 0.25, "vs Eq. 21: {pa} {pl}");
    }
}

#[test]
fn helmholtz_oscillation_switches_on_across_the_eq20_threshold() {
    let device = Device::pressure_jump(625e-6, 500e-6, 1.0, 20).unwrap();
    let threshold = theory::helmholtz_threshold_radius(
        &device.air,
        device.orifice.length,
        device.cavity_volume(),
    )
    .unwrap();
    let sign_changes = |r: f64| {
        let (s, pa) = free_response(r);
        s.windows(2)
            .filter(|w| {
                (w[0].cavity_pressure - pa).signum() != (w[1].cavity_pressure - pa).signum()
            })
            .count()
    };
    assert_eq!(sign_changes(0.8 * threshold), 0, "overdamped below Eq. 20");
    assert!(
        sign_changes(1.25 * threshold) >= 2,
        "oscillating above Eq. 20"
    );
}

#[test]
fn crook_fundamental_frequency_matches_the_measured_1366_hz() {
    let device = Device::crook();
    let plate = Plate::new(device.plate_spec(80)).unwrap();
    let modal = modal_analysis(&plate, 2).unwrap();
    let f_n = modal.fundamental().frequency_hz;
    assert!((f_n - 1366.0).abs() / 1366.0 < 0.01, "eigenfrequency {f_n}");
    let mut config = SimulationConfig::new(2.5e-6);
    config.diaphragm_nodes = 80;
    config.environment = Environment::Vacuum;
    let zeta = modal.fundamental().damping_ratio;
    let settings = ResponseSettings::for_decay_rate(zeta * 2.0 * std::f64::consts::PI * f_n, 6);
    let v = device.reference_voltage();
    let (f_velocity, _) = golden_max(
        |f| steady_response(&device, config, v, f, settings, &|| false).map(|p| p.volume_rate),
        0.9 * f_n,
        1.1 * f_n,
        0.05,
    )
    .unwrap();
    let (f_deflection, _) = golden_max(
        |f| {
            steady_response(&device, config, v, f, settings, &|| false).map(|p| p.centre_deflection)
        },
        0.8 * f_n,
        1.1 * f_n,
        0.05,
    )
    .unwrap();
    let f_ring = ring_down_frequency(&device, config, 4, &|| false).unwrap();
    println!(
        "f_n {f_n:.2} Hz, ζ {zeta:.4}; velocity peak {f_velocity:.2}, deflection peak {f_deflection:.2}, ring-down {f_ring:.2}"
    );
    assert!(
        (f_velocity - f_n).abs() / f_n < 0.01,
        "velocity peak {f_velocity}"
    );
    // Damping lowers the ring-down to f_n√(1−ζ²) (mode 1 alone: exact up to the slight
    // non-proportionality of d to the mass of the two regions) and the deflection peak
    // further, towards the single-mode f_n√(1−2ζ²) (the other modes' static compliance
    // pulls it back up a little).
    let expect_ring = f_n * (1.0 - zeta * zeta).sqrt();
    assert!(
        (f_ring - expect_ring).abs() / f_n < 2e-3,
        "ring-down {f_ring} vs {expect_ring}"
    );
    let single_mode = f_n * (1.0 - 2.0 * zeta * zeta).sqrt();
    assert!(
        single_mode < f_deflection && f_deflection < f_ring,
        "deflection peak {f_deflection} not in ({single_mode}, {f_ring})"
    );
}

#[test]
fn runaway_deflection_stops_with_an_error_naming_the_time() {
    let device = Device::crook();
    let mut a = Actuator::new(device, SimulationConfig::new(2.5e-6)).unwrap();
    // 10⁶ V would sweep more than the whole cavity: the state must be reported, not returned.
    let err = a
        .run(
            &Waveform::Step {
                amplitude: 1e6,
                start: 0.0,
            },
            1e-3,
            &mut |_: &Sample, _: &Actuator| {},
        )
        .unwrap_err();
    let text = err.to_string();
    assert!(text.contains("diverged at t ="), "{text}");
}

#[test]
fn invalid_devices_and_settings_name_the_parameter() {
    let check = |mutate: &dyn Fn(&mut Device, &mut SimulationConfig), name: &str| {
        let mut d = Device::crook();
        let mut c = SimulationConfig::new(2.5e-6);
        mutate(&mut d, &mut c);
        let e = Actuator::new(d, c).unwrap_err().to_string();
        assert!(e.contains(name), "expected `{name}` in: {e}");
    };
    check(&|d, _| d.orifice.radius = -1.0, "orifice_radius");
    check(&|d, _| d.orifice.radius = 20e-3, "orifice_radius");
    check(&|d, _| d.piezo.radius = 13e-3, "piezo_radius");
    check(&|d, _| d.piezo.thickness = 0.0, "piezo_thickness");
    check(
        &|d, _| d.diaphragm.thickness = f64::NAN,
        "diaphragm_thickness",
    );
    check(&|d, _| d.cavity_height = 0.0, "cavity_height");
    check(
        &|d, _| d.diaphragm.material.poisson_ratio = 0.7,
        "diaphragm.poisson_ratio",
    );
    check(&|_, c| c.dt = 0.0, "time_step");
    check(&|_, c| c.dt = f64::INFINITY, "time_step");
    check(&|_, c| c.diaphragm_nodes = 3, "diaphragm_nodes");
    check(&|_, c| c.orifice_nodes = 1, "orifice_nodes");
}

#[test]
fn regime_warnings_are_visible_to_the_caller() {
    let mut d = Device::crook();
    d.orifice.radius = 1e-6; // Kn = 0.0325
    assert!(d.warnings().iter().any(|w| w.code == "knudsen_slip"));
    d.orifice.radius = 0.2e-6;
    assert!(d.warnings().iter().any(|w| w.code == "knudsen_transition"));
    d.orifice.radius = 6e-3; // (6/12.7)² = 0.22 of the cap
    assert!(d.warnings().iter().any(|w| w.code == "orifice_area"));
    assert!(Device::crook().warnings().is_empty());
}

#[test]
fn coupled_time_stepping_is_second_order() {
    // Synthetic-jet drive from rest under a smooth (1 − cos) envelope, so that only
    // resolved plate modes are excited (an abrupt onset rings modes with ωΔt ≫ 1, for
    // which no step is in the asymptotic regime). Compare at a fixed time with a 16×
    // finer step.
    let device = Device::crook();
    let v = device.reference_voltage();
    let drive = Waveform::Custom(std::sync::Arc::new(move |t: f64| {
        let ramp = 0.3e-3;
        let envelope = if t < ramp {
            0.5 * (1.0 - (std::f64::consts::PI * t / ramp).cos())
        } else {
            1.0
        };
        v * envelope * (2.0 * std::f64::consts::PI * 1364.0 * t).sin()
    }));
    let t_end = 0.6e-3;
    let run = |dt: f64| {
        let (_, s) = record(device.clone(), SimulationConfig::new(dt), &drive, t_end);
        let last = s.last().unwrap();
        (
            last.jet_velocity,
            last.cavity_pressure,
            last.centre_deflection,
        )
    };
    let reference = run(0.5e-6 / 16.0);
    let mut errors = [vec![], vec![], vec![]];
    for dt in [2e-6, 1e-6, 0.5e-6] {
        let x = run(dt);
        errors[0].push((x.0 - reference.0).abs() / reference.0.abs());
        errors[1].push((x.1 - reference.1).abs() / (reference.1 - 101_325.0).abs());
        errors[2].push((x.2 - reference.2).abs() / reference.2.abs());
    }
    for (name, e) in ["jet velocity", "cavity pressure", "centre deflection"]
        .iter()
        .zip(&errors)
    {
        let orders: Vec<f64> = e.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
        println!("{name}: errors {e:?}, orders {orders:?}");
        for o in orders {
            assert!((1.8..=2.3).contains(&o), "{name}: order {o} ({e:?})");
        }
    }
}
