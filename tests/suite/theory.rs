//! Checks of the analytic theory (Eqs. 13–33) and of the flight-scale demands against
//! the paper's stated numbers and against the identities the equations imply.

use microjet::demands::*;
use microjet::error::ModelError;
use microjet::model::air::Air;
use microjet::theory::*;
use std::f64::consts::PI;

const AIR: Air = Air::PAPER;

/// The pressure-jump device of Figs. 5–8 at scale g: (orifice length l, cavity volume V,
/// cavity height H), with l = 10g, H = 50g, R_d = 50g, V = πR_d²H.
fn scaled_device(g: f64) -> (f64, f64, f64) {
    let orifice_length = 10.0 * g;
    let cavity_height = 50.0 * g;
    let diaphragm_radius = 50.0 * g;
    let volume = cylindrical_cavity_volume(diaphragm_radius, cavity_height).unwrap();
    (orifice_length, volume, cavity_height)
}

fn fig6_device() -> (f64, f64) {
    let (l, v, _) = scaled_device(625e-6);
    (l, v)
}

fn rel_diff(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn assert_invalid<T: std::fmt::Debug>(result: microjet::error::Result<T>, field: &str) {
    match result {
        Err(ModelError::InvalidParameter { name, .. }) => assert_eq!(name, field),
        other => panic!("expected InvalidParameter({field}), got {other:?}"),
    }
}

// ---------------------------------------------------------------- Helmholtz condition

#[test]
fn fig6_threshold_is_about_430_um() {
    let (l, v) = fig6_device();
    let threshold = helmholtz_threshold_radius(&AIR, l, v).unwrap();
    // Independent arithmetic: V = π(50g)²(50g), so lV/π = 10g·(50g)³.
    let g: f64 = 625e-6;
    let by_hand =
        (12.0 * 15e-6_f64.powi(2) * 10.0 * g * (50.0 * g).powi(3) / AIR.kt()).powf(1.0 / 6.0);
    assert!(rel_diff(threshold, by_hand) < 1e-12);
    assert!(
        (428e-6..430e-6).contains(&threshold),
        "threshold {threshold:e} m"
    );
    assert!(rel_diff(threshold, 430e-6) < 0.01, "paper: 430 µm");
}

#[test]
fn damping_ratio_is_one_at_the_eq20_threshold() {
    let (l, v) = fig6_device();
    let threshold = helmholtz_threshold_radius(&AIR, l, v).unwrap();
    let zeta = damping_ratio(&AIR, threshold, l, v).unwrap();
    assert!((zeta - 1.0).abs() < 1e-12, "ζ = {zeta}");
    assert_eq!(
        helmholtz_regime(&AIR, threshold, l, v).unwrap(),
        HelmholtzRegime::CriticallyDamped
    );
    assert_eq!(
        helmholtz_regime(&AIR, 1.01 * threshold, l, v).unwrap(),
        HelmholtzRegime::Oscillating
    );
    assert_eq!(
        helmholtz_regime(&AIR, 0.99 * threshold, l, v).unwrap(),
        HelmholtzRegime::Overdamped
    );
    // ζ ∝ R_o^-3 (λ ∝ R^-2, ω_n ∝ R).
    let zeta_double = damping_ratio(&AIR, 2.0 * threshold, l, v).unwrap();
    assert!((zeta_double - 0.125).abs() < 1e-12);
}

#[test]
fn damping_ratio_matches_its_definition() {
    let (l, v) = fig6_device();
    let r = 300e-6;
    let nu = AIR.kinematic_viscosity;
    let expected = (3.0 * nu / (r * r)) / (3.0 * PI * r * r * AIR.kt() / (4.0 * l * v)).sqrt();
    assert!(rel_diff(damping_ratio(&AIR, r, l, v).unwrap(), expected) < 1e-12);
}

#[test]
fn eq32_with_unit_factor_is_eq20() {
    let (l, v) = fig6_device();
    let eq20 = helmholtz_threshold_radius(&AIR, l, v).unwrap();
    assert_eq!(
        helmholtz_threshold_radius_with_factor(&AIR, l, v, 1.0).unwrap(),
        eq20
    );
    let eq32 = helmholtz_threshold_radius_with_factor(&AIR, l, v, PAPER_CORRECTION_FACTOR).unwrap();
    assert!(rel_diff(eq32, 1.14 * eq20) < 1e-14);
}

#[test]
fn auxiliary_roots_solve_eq19_in_every_regime() {
    let (l, v) = fig6_device();
    let threshold = helmholtz_threshold_radius(&AIR, l, v).unwrap();
    for factor in [0.3, 0.9, 1.0, 1.1, 3.0] {
        let r = factor * threshold;
        let b = 6.0 * AIR.kinematic_viscosity / (r * r);
        let k = 3.0 * PI * r * r * AIR.kt() / (4.0 * l * v);
        for w in auxiliary_equation_roots(&AIR, r, l, v).unwrap() {
            // ω² − b·iω − k, with ω = x + iy: re = x² − y² + b·y − k, im = 2xy − b·x.
            let re = w.re * w.re - w.im * w.im + b * w.im - k;
            let im = 2.0 * w.re * w.im - b * w.re;
            assert!(
                re.abs() < 1e-9 * k && im.abs() < 1e-9 * k,
                "R/Rth = {factor}: residual {re:e} {im:e}"
            );
            assert!(w.im > 0.0, "every root decays");
        }
    }
}

#[test]
fn eq21_is_none_unless_oscillating() {
    let (l, v) = fig6_device();
    let threshold = helmholtz_threshold_radius(&AIR, l, v).unwrap();
    assert!(
        damped_helmholtz_oscillation(&AIR, 0.9 * threshold, l, v)
            .unwrap()
            .is_none()
    );
    assert!(
        damped_helmholtz_oscillation(&AIR, threshold, l, v)
            .unwrap()
            .is_none()
    );
    let r = 2.0 * threshold;
    let osc = damped_helmholtz_oscillation(&AIR, r, l, v)
        .unwrap()
        .unwrap();
    let nu = AIR.kinematic_viscosity;
    let alpha = (3.0 * PI * r * r * AIR.kt() / (4.0 * l * v) - 9.0 * nu * nu / r.powi(4)).sqrt();
    assert!(rel_diff(osc.angular_frequency, alpha) < 1e-12);
    assert!(rel_diff(osc.decay_rate, 3.0 * nu / (r * r)) < 1e-14);
    assert_eq!(osc.decay_rate, viscous_decay_rate(&AIR, r).unwrap());
}

#[test]
fn eq21_tends_to_eq13_times_sqrt_three_quarters() {
    // Eq. 14's parabolic profile carries 4/3 of the plug-flow inertia of Eq. 13.
    let (l, v) = fig6_device();
    let threshold = helmholtz_threshold_radius(&AIR, l, v).unwrap();
    let mut previous_gap = f64::INFINITY;
    for factor in [2.0, 10.0, 100.0, 1000.0] {
        let r = factor * threshold;
        let alpha = damped_helmholtz_oscillation(&AIR, r, l, v)
            .unwrap()
            .unwrap()
            .angular_frequency;
        let ratio = alpha / helmholtz_angular_frequency(&AIR, r, l, v).unwrap();
        // α/ω = √(3/4)·√(1 − ζ²) exactly, so the gap shrinks as ζ² ∝ R_o⁻⁶.
        let zeta = damping_ratio(&AIR, r, l, v).unwrap();
        assert!(rel_diff(ratio, (0.75 * (1.0 - zeta * zeta)).sqrt()) < 1e-14);
        let gap = (ratio - 0.75_f64.sqrt()).abs();
        assert!(
            gap < previous_gap || gap < 1e-15,
            "factor {factor}: gap {gap:e}"
        );
        previous_gap = gap;
    }
    assert!(
        previous_gap < 1e-12,
        "gap at 1000 × threshold: {previous_gap:e}"
    );
    let r = 5e-4;
    let natural = orifice_oscillator_natural_frequency(&AIR, r, l, v).unwrap();
    let omega = helmholtz_angular_frequency(&AIR, r, l, v).unwrap();
    assert!(rel_diff(natural, 0.75_f64.sqrt() * omega) < 1e-14);
}

#[test]
fn helmholtz_frequency_hz_is_omega_over_two_pi() {
    let (l, v) = fig6_device();
    let omega = helmholtz_angular_frequency(&AIR, 4e-4, l, v).unwrap();
    let hz = helmholtz_frequency_hz(&AIR, 4e-4, l, v).unwrap();
    assert!(rel_diff(hz * 2.0 * PI, omega) < 1e-14);
    // ω² = πR²kT/(lV) by hand.
    assert!(rel_diff(omega * omega, PI * 16e-8 * AIR.kt() / (l * v)) < 1e-12);
}

#[test]
fn puff_time_constant_is_the_slow_root() {
    let (l, v) = fig6_device();
    let threshold = helmholtz_threshold_radius(&AIR, l, v).unwrap();
    assert!(
        puff_time_constant(&AIR, 1.5 * threshold, l, v)
            .unwrap()
            .is_none()
    );
    let at_threshold = puff_time_constant(&AIR, threshold, l, v).unwrap().unwrap();
    assert!(
        rel_diff(
            at_threshold,
            1.0 / viscous_decay_rate(&AIR, threshold).unwrap()
        ) < 1e-12
    );
    // Strongly overdamped: τ → 2λ/ω_n² = 8νlV/(πR⁴kT), the quasi-steady Poiseuille
    // emptying time: mass flow πR⁴ΔP/(8νl) (Eq. 26 times ρ_aπR²) into dP/dt = −QkT/V (Eq. 16).
    let r = 0.01 * threshold;
    let tau = puff_time_constant(&AIR, r, l, v).unwrap().unwrap();
    let poiseuille = 8.0 * AIR.kinematic_viscosity * l * v / (PI * r.powi(4) * AIR.kt());
    assert!(
        rel_diff(tau, poiseuille) < 1e-10,
        "τ = {tau:e}, Poiseuille {poiseuille:e}"
    );
    // In between, the slow root is slower than the critically damped one.
    let mid = puff_time_constant(&AIR, 0.8 * threshold, l, v)
        .unwrap()
        .unwrap();
    assert!(mid > 1.0 / viscous_decay_rate(&AIR, 0.8 * threshold).unwrap());
}

// ---------------------------------------------------------------- optimisation

#[test]
fn eq27_over_eq20_is_the_sixth_root_of_64_over_12() {
    for g in [1e-6, 40e-6, 625e-6] {
        let (l, v, _) = scaled_device(g);
        let ratio = optimal_orifice_radius(&AIR, l, v).unwrap()
            / helmholtz_threshold_radius(&AIR, l, v).unwrap();
        assert!(rel_diff(ratio, (64.0_f64 / 12.0).powf(1.0 / 6.0)) < 1e-14);
        assert!(rel_diff(ratio, optimum_to_threshold_radius_ratio()) < 1e-14);
    }
    assert!((optimum_to_threshold_radius_ratio() - 1.3218).abs() < 1e-4);
}

#[test]
fn eqs_24_and_26_cross_at_eq27() {
    for g in [1e-6, 625e-6] {
        let (l, v, h) = scaled_device(g);
        let dp = pressure_jump(&AIR, 0.01 * g, h).unwrap();
        let r_opt = optimal_orifice_radius(&AIR, l, v).unwrap();
        let inviscid = inviscid_peak_velocity(&AIR, r_opt, l, v, dp).unwrap();
        let viscous = viscous_peak_velocity(&AIR, r_opt, l, dp).unwrap();
        assert!(
            rel_diff(inviscid, viscous) < 1e-12,
            "{inviscid} vs {viscous}"
        );
        // Viscous is the smaller below R_opt, inviscid above.
        let small = 0.8 * r_opt;
        let large = 1.25 * r_opt;
        assert!(
            viscous_peak_velocity(&AIR, small, l, dp).unwrap()
                < inviscid_peak_velocity(&AIR, small, l, v, dp).unwrap()
        );
        assert!(
            viscous_peak_velocity(&AIR, large, l, dp).unwrap()
                > inviscid_peak_velocity(&AIR, large, l, v, dp).unwrap()
        );
        let corrected =
            optimal_orifice_radius_with_factor(&AIR, l, v, PAPER_CORRECTION_FACTOR).unwrap();
        assert!(rel_diff(corrected, 1.14 * r_opt) < 1e-14);
    }
}

#[test]
fn eq26_is_poiseuille_flow() {
    let (r, l, dp): (f64, f64, f64) = (5e-4, 1.6e-3, 120.0);
    let mu = AIR.dynamic_viscosity();
    // Hagen–Poiseuille volume flow πR⁴ΔP/(8μl) over the area πR².
    let mean = (PI * r.powi(4) * dp / (8.0 * mu * l)) / (PI * r * r);
    assert!(rel_diff(viscous_peak_velocity(&AIR, r, l, dp).unwrap(), mean) < 1e-12);
    assert!(
        rel_diff(
            quasi_steady_poiseuille_velocity(&AIR, r, dp / l).unwrap(),
            mean
        ) < 1e-12
    );
}

#[test]
fn eq29_pressure_jump() {
    let dp = pressure_jump(&AIR, 1e-6, 50e-6).unwrap();
    assert!(rel_diff(dp, 101_325.0 / 50.0) < 1e-14);
    assert_eq!(pressure_jump(&AIR, 0.0, 50e-6).unwrap(), 0.0);
    assert_invalid(pressure_jump(&AIR, 50e-6, 50e-6), "mean_deflection");
    assert_invalid(pressure_jump(&AIR, -1e-6, 50e-6), "mean_deflection");
}

#[test]
fn eq28_concrete_form() {
    let (l, v, h) = scaled_device(625e-6);
    let dp = pressure_jump(&AIR, 5e-6, h).unwrap();
    let u_opt = optimal_peak_velocity(&AIR, l, v, dp).unwrap();
    let closed = dp / (2.0 * AIR.ambient_density)
        * (v / (PI * AIR.kt() * AIR.kinematic_viscosity * l * l)).powf(1.0 / 3.0);
    assert!(rel_diff(u_opt, closed) < 1e-12, "{u_opt} vs {closed}");
    // Linear in ΔP (exponent of Eq. 28).
    let doubled = optimal_peak_velocity(&AIR, l, v, 2.0 * dp).unwrap();
    assert!(
        rel_diff(
            doubled,
            2.0_f64.powf(OPTIMAL_VELOCITY_PRESSURE_JUMP_EXPONENT) * u_opt
        ) < 1e-14
    );
    // V and l exponents of Eq. 28.
    let u_v = optimal_peak_velocity(&AIR, l, 8.0 * v, dp).unwrap();
    assert!(
        rel_diff(
            u_v,
            8.0_f64.powf(OPTIMAL_VELOCITY_CAVITY_VOLUME_EXPONENT) * u_opt
        ) < 1e-12
    );
    let u_l = optimal_peak_velocity(&AIR, 8.0 * l, v, dp).unwrap();
    assert!(
        rel_diff(
            u_l,
            8.0_f64.powf(OPTIMAL_VELOCITY_ORIFICE_LENGTH_EXPONENT) * u_opt
        ) < 1e-12
    );
}

#[test]
fn optimal_velocity_scales_as_cube_root_of_g() {
    // Every length ∝ g and w̄ ∝ g (Eq. 31); g from 1 µm to 625 µm.
    let scales: Vec<f64> = (0..=8)
        .map(|i| 1e-6 * 625.0_f64.powf(i as f64 / 8.0))
        .collect();
    let velocity = |g: f64| {
        let (l, v, h) = scaled_device(g);
        let dp = pressure_jump(&AIR, 0.02 * g, h).unwrap();
        optimal_peak_velocity(&AIR, l, v, dp).unwrap()
    };
    let reference = velocity(scales[0]) / scales[0].powf(1.0 / 3.0);
    for &g in &scales {
        let normalised = velocity(g) / g.powf(1.0 / 3.0);
        assert!(
            rel_diff(normalised, reference) < 1e-10,
            "g = {g:e}: {normalised} vs {reference}"
        );
    }
    let (first, last) = (scales[0], scales[8]);
    let slope = (velocity(last) / velocity(first)).ln() / (last / first).ln();
    assert!((slope - OPTIMAL_VELOCITY_SCALE_EXPONENT).abs() < 1e-10);
    assert!((optimal_velocity_scale_exponent(1.0).unwrap() - 1.0 / 3.0).abs() < 1e-15);
    // Radii grow as g^(2/3).
    let r = |g: f64| {
        let (l, v, _) = scaled_device(g);
        optimal_orifice_radius(&AIR, l, v).unwrap()
    };
    let radius_slope = (r(last) / r(first)).ln() / (last / first).ln();
    assert!((radius_slope - ORIFICE_RADIUS_SCALE_EXPONENT).abs() < 1e-10);
}

#[test]
fn eq33_ratio_is_one_and_a_half() {
    let ratio = velocity_optimum_to_threshold_ratio(PAPER_CORRECTION_FACTOR).unwrap();
    assert!(rel_diff(ratio, 1.14 * (64.0_f64 / 12.0).powf(1.0 / 6.0)) < 1e-14);
    assert!((ratio - 1.507).abs() < 1e-3, "ratio {ratio}");
    let (l, v) = fig6_device();
    let corrected =
        optimal_orifice_radius_with_factor(&AIR, l, v, PAPER_CORRECTION_FACTOR).unwrap();
    let threshold = helmholtz_threshold_radius(&AIR, l, v).unwrap();
    assert!(rel_diff(corrected / threshold, ratio) < 1e-14);
    // The velocity-optimised device oscillates (the paper's conclusion).
    assert_eq!(
        helmholtz_regime(&AIR, corrected, l, v).unwrap(),
        HelmholtzRegime::Oscillating
    );
}

// ---------------------------------------------------------------- demands

#[test]
fn flight_demands_match_the_paper() {
    let d = flight_demands(&FlightConditions::PAPER).unwrap();
    assert!(rel_diff(d.wall_unit, 1.5e-6) < 1e-12);
    assert!(rel_diff(d.streak_spacing, 150e-6) < 1e-12);
    assert!(rel_diff(d.streak_length, 1.5e-3) < 1e-12);
    assert!(rel_diff(d.max_orifice_diameter, 60e-6) < 1e-12);
    // 0.04·v*²/ν = 266 667 s⁻¹: the paper's "f = 260 kHz", as an angular frequency.
    assert!(rel_diff(d.burst_angular_frequency, 0.04 * 100.0 / 15e-6) < 1e-12);
    assert!(rel_diff(d.burst_angular_frequency, 260e3) < 0.03);
    // 2π/ω = 23.6 µs: the paper's "approximately 25 µs".
    assert!(rel_diff(d.burst_period, 2.0 * PI * 15e-6 / (0.04 * 100.0)) < 1e-12);
    assert!(
        rel_diff(d.burst_period, 25e-6) < 0.1,
        "period {:e}",
        d.burst_period
    );
    assert!(rel_diff(d.burst_period_wall_units, 2.0 * PI / 0.04) < 1e-12);
    // The cyclic reading 1/f = 3.75 µs is 25 wall time units, not 25 µs.
    assert!(rel_diff(d.burst_period_cyclic_reading, 3.75e-6) < 1e-12);
    assert!(rel_diff(d.burst_period_cyclic_reading / d.wall_time_unit, 25.0) < 1e-12);
    // "in excess of four million" devices per m².
    assert!(d.devices_per_square_metre > 4e6);
    assert!(rel_diff(d.devices_per_square_metre, 1.0 / (150e-6 * 1.5e-3)) < 1e-12);
    // "almost 20 billion" actuations per second.
    let rate = d.actuations_per_second_per_square_metre;
    assert!((1.7e10..2.0e10).contains(&rate), "rate {rate:e}");
    assert!(rel_diff(rate, d.devices_per_square_metre / (10.0 * d.burst_period)) < 1e-12);
    // The cyclic reading would give ~1.2e11, far from the paper's figure.
    let cyclic_rate = d.devices_per_square_metre / (10.0 * d.burst_period_cyclic_reading);
    assert!(cyclic_rate > 1e11);
}

#[test]
fn demands_follow_the_flight_conditions() {
    let slower = FlightConditions {
        friction_velocity: 5.0,
        ..FlightConditions::PAPER
    };
    let d = flight_demands(&slower).unwrap();
    assert!(rel_diff(d.streak_spacing, 300e-6) < 1e-12);
    assert!(
        rel_diff(
            d.burst_period,
            4.0 * flight_demands(&FlightConditions::PAPER)
                .unwrap()
                .burst_period
        ) < 1e-12
    );
}

#[test]
fn knudsen_regimes() {
    // The paper: a 10 µm orifice gives Kn = 0.0065, continuum.
    let kn = knudsen_number(&AIR, 10e-6).unwrap();
    assert!(rel_diff(kn, 0.0065) < 1e-12);
    assert_eq!(
        orifice_flow_regime(&AIR, 10e-6).unwrap(),
        FlowRegime::Continuum
    );
    let d = flight_demands(&FlightConditions::PAPER).unwrap();
    assert_eq!(
        orifice_flow_regime(&AIR, d.max_orifice_diameter).unwrap(),
        FlowRegime::Continuum
    );
    assert_eq!(orifice_flow_regime(&AIR, 1e-6).unwrap(), FlowRegime::Slip);
    assert_eq!(
        orifice_flow_regime(&AIR, 0.1e-6).unwrap(),
        FlowRegime::Transition
    );
    assert_eq!(
        orifice_flow_regime(&AIR, 10e-9).unwrap(),
        FlowRegime::FreeMolecular
    );
    assert_eq!(FlowRegime::from_knudsen(0.01).unwrap(), FlowRegime::Slip);
    assert_eq!(
        FlowRegime::from_knudsen(0.1).unwrap(),
        FlowRegime::Transition
    );
    assert_eq!(
        FlowRegime::from_knudsen(3.0).unwrap(),
        FlowRegime::FreeMolecular
    );
    assert_eq!(
        FlowRegime::from_knudsen(0.0099).unwrap(),
        FlowRegime::Continuum
    );
}

// ---------------------------------------------------------------- bad input

#[test]
fn bad_sizes_name_the_field() {
    let (l, v) = fig6_device();
    for bad in [0.0, -1e-6, f64::NAN, f64::INFINITY] {
        assert_invalid(
            helmholtz_angular_frequency(&AIR, bad, l, v),
            "orifice_radius",
        );
        assert_invalid(helmholtz_frequency_hz(&AIR, 4e-4, bad, v), "orifice_length");
        assert_invalid(damping_ratio(&AIR, 4e-4, l, bad), "cavity_volume");
        assert_invalid(auxiliary_equation_roots(&AIR, bad, l, v), "orifice_radius");
        assert_invalid(puff_time_constant(&AIR, 4e-4, bad, v), "orifice_length");
        assert_invalid(
            damped_helmholtz_oscillation(&AIR, 4e-4, l, bad),
            "cavity_volume",
        );
        assert_invalid(helmholtz_regime(&AIR, bad, l, v), "orifice_radius");
        assert_invalid(helmholtz_threshold_radius(&AIR, bad, v), "orifice_length");
        assert_invalid(
            helmholtz_threshold_radius_with_factor(&AIR, l, v, bad),
            "correction_factor",
        );
        assert_invalid(optimal_orifice_radius(&AIR, l, bad), "cavity_volume");
        assert_invalid(
            optimal_orifice_radius_with_factor(&AIR, l, v, bad),
            "correction_factor",
        );
        assert_invalid(viscous_peak_velocity(&AIR, bad, l, 10.0), "orifice_radius");
        assert_invalid(
            inviscid_peak_velocity(&AIR, 4e-4, bad, v, 10.0),
            "orifice_length",
        );
        assert_invalid(
            quasi_steady_poiseuille_velocity(&AIR, bad, 1.0),
            "orifice_radius",
        );
        assert_invalid(optimal_peak_velocity(&AIR, bad, v, 10.0), "orifice_length");
        assert_invalid(pressure_jump(&AIR, 1e-6, bad), "cavity_height");
        assert_invalid(cylindrical_cavity_volume(bad, 1e-3), "diaphragm_radius");
        assert_invalid(cylindrical_cavity_volume(1e-3, bad), "cavity_height");
        assert_invalid(
            velocity_optimum_to_threshold_ratio(bad),
            "correction_factor",
        );
        assert_invalid(knudsen_number(&AIR, bad), "orifice_diameter");
        assert_invalid(viscous_decay_rate(&AIR, bad), "orifice_radius");
    }
    for bad in [-1.0, f64::NAN] {
        assert_invalid(viscous_peak_velocity(&AIR, 4e-4, l, bad), "pressure_jump");
        assert_invalid(
            inviscid_peak_velocity(&AIR, 4e-4, l, v, bad),
            "pressure_jump",
        );
        assert_invalid(
            quasi_steady_poiseuille_velocity(&AIR, 4e-4, bad),
            "pressure_gradient",
        );
    }
    assert_invalid(
        optimal_velocity_scale_exponent(f64::NAN),
        "deflection_scale_exponent",
    );
    let bad_air = Air {
        kinematic_viscosity: 0.0,
        ..Air::PAPER
    };
    assert_invalid(
        helmholtz_threshold_radius(&bad_air, l, v),
        "kinematic_viscosity",
    );
    let bad_flight = FlightConditions {
        friction_velocity: -10.0,
        ..FlightConditions::PAPER
    };
    assert_invalid(flight_demands(&bad_flight), "friction_velocity");
    let bad_rules = TargetingAssumptions {
        burst_periods_per_actuation: 0.0,
        ..TargetingAssumptions::PAPER
    };
    assert_invalid(
        demands(&FlightConditions::PAPER, &bad_rules),
        "burst_periods_per_actuation",
    );
}
