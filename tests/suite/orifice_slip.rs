//! Verification of the orifice's Maxwell slip wall ([`microjet::model::orifice::slip`])
//! against the closed forms of [`microjet::closed_form::slip`]:
//!
//! * steady slip Poiseuille flow: exact to round-off (centred differences and the
//!   one-sided Robin derivative are exact for the parabola, Simpson for its u·r);
//! * oscillating slip flow (Womersley with a Robin wall) at the production grid and under
//!   refinement of Δr and Δt (observed order ≈ 2);
//! * σ = 1 and Kn → 0 give the no-slip solver's numbers exactly;
//! * the linearised step (the coupled solver's path) differentiates the slip step;
//! * the committed mean is the cross-section mean of the profile with its slip wall value,
//!   and the committed profile is in natural order with its wall value, for every grid
//!   size (both layouts of the solver's pairs of rows, with and without slip).
//!
//! Geometry: the Crook orifice of `orifice.rs` with a mean free path giving Kn = 0.05
//! (λ/(2R_o)), the middle of the slip regime, so that slip changes the flow by ~50 %.

use crate::orifice::{
    AIR, GEOMETRY, WomersleyRun, ambient_density_input, compare, run_to_steady_state,
    settling_periods, viscous_time, womersley_run_with,
};
use crate::support::assert_second_order;
use microjet::closed_form::slip::SlipPoiseuille;
use microjet::model::air::Air;
use microjet::model::orifice::*;

const KNUDSEN: f64 = 0.05;
const SIGMA: f64 = 0.9;

/// The test gas: the paper's air with λ = 2 Kn R_o.
fn rarefied(knudsen: f64) -> Air {
    Air {
        mean_free_path: 2.0 * knudsen * GEOMETRY.radius,
        ..AIR
    }
}

fn slip(sigma: f64) -> Option<MaxwellSlip> {
    Some(MaxwellSlip::new(sigma).unwrap())
}

#[test]
fn steady_slip_poiseuille_is_exact() {
    let gauge = 2.0; // Pa
    let air = rarefied(KNUDSEN);
    let ell = MaxwellSlip::new(SIGMA)
        .unwrap()
        .slip_length(air.mean_free_path);
    let exact = SlipPoiseuille::new(
        GEOMETRY.radius,
        air.dynamic_viscosity(),
        gauge / GEOMETRY.length,
        ell,
    )
    .unwrap();
    let factor = 1.0 + 8.0 * KNUDSEN * (2.0 - SIGMA) / SIGMA;
    let no_slip =
        gauge / GEOMETRY.length * GEOMETRY.radius.powi(2) / (8.0 * air.dynamic_viscosity());
    assert!((exact.mean_velocity() / no_slip - factor).abs() < 1e-14);
    for n in [3, 4, 5, 20, 21] {
        let mut o =
            Orifice::with_slip(GEOMETRY, air, n, 0.05 * viscous_time(), slip(SIGMA)).unwrap();
        let steps = run_to_steady_state(&mut o, &ambient_density_input(gauge, gauge), 20_000);
        assert!(steps < 20_000, "N = {n}: no steady state");
        let centre = exact.velocity(0.0);
        let worst = o
            .radii()
            .iter()
            .zip(o.profile())
            .map(|(&r, u)| (u - exact.velocity(r)).abs() / centre)
            .fold(0.0, f64::max);
        let mean_error = (o.mean_velocity() / exact.mean_velocity() - 1.0).abs();
        println!(
            "slip Poiseuille N = {n}: profile {worst:.2e}, mean {mean_error:.2e}, wall u/u_c = {:.4}",
            o.profile()[n - 1] / centre
        );
        assert!(
            worst < 1e-10 && mean_error < 1e-10,
            "N = {n}: {worst:e} {mean_error:e}"
        );
        let wall = exact.velocity(GEOMETRY.radius);
        assert!(wall > 0.1 * centre, "the wall slides");
    }
}

fn slip_run(knudsen: f64, sigma: f64, wo: f64, n: usize, steps: usize) -> WomersleyRun {
    womersley_run_with(
        rarefied(knudsen),
        slip(sigma),
        wo,
        n,
        steps,
        settling_periods(wo),
    )
}

#[test]
fn slip_womersley_production_grid() {
    // At Wo = 10 the Stokes layer is 0.14 R thick and a sliding wall carries much of the
    // mean: the one-sided wall derivative needs N = 80 for 0.1 % (N = 40: 0.13 %).
    for (kn, sigma, wo, n) in [
        (KNUDSEN, SIGMA, 3.0, 40),
        (0.1, 0.5, 3.0, 40),
        (KNUDSEN, SIGMA, 10.0, 80),
    ] {
        let run = slip_run(kn, sigma, wo, n, 200);
        for (what, got, want) in [
            ("centre", run.centre, run.centre_exact),
            ("mean", run.mean, run.mean_exact),
        ] {
            let (amp, phase, _) = compare(got, want);
            println!(
                "slip Womersley Kn {kn} σ {sigma} Wo {wo} N {n} {what}: amplitude {amp:+.2e}, phase {phase:+.4}°"
            );
            assert!(
                amp.abs() < 1e-3 && phase.abs() < 0.1,
                "{what}: {amp:e}, {phase}°"
            );
        }
    }
}

#[test]
fn slip_womersley_second_order_in_radius() {
    // As the no-slip test: 4000 steps per period keep the time error far below the space
    // error; the largest slip the model allows (Kn 0.1, σ 0.5: ℓ_s/R = 0.6) and a middling one.
    for (kn, sigma) in [(KNUDSEN, SIGMA), (0.1, 0.5)] {
        let runs = [11, 21, 41].map(|n| slip_run(kn, sigma, 3.0, n, 4000));
        let centre = [0, 1, 2].map(|i| compare(runs[i].centre, runs[i].centre_exact).2);
        let mean = [0, 1, 2].map(|i| compare(runs[i].mean, runs[i].mean_exact).2);
        assert_second_order(
            &format!("slip Kn {kn} σ {sigma}, Δr refinement, centre"),
            &centre,
        );
        assert_second_order(
            &format!("slip Kn {kn} σ {sigma}, Δr refinement, mean"),
            &mean,
        );
    }
}

#[test]
fn slip_womersley_second_order_in_time() {
    let runs = [20, 40, 80].map(|steps| slip_run(KNUDSEN, SIGMA, 3.0, 401, steps));
    let centre = [0, 1, 2].map(|i| compare(runs[i].centre, runs[i].centre_exact).2);
    let mean = [0, 1, 2].map(|i| compare(runs[i].mean, runs[i].mean_exact).2);
    assert_second_order("slip, Δt refinement, centre", &centre);
    assert_second_order("slip, Δt refinement, mean", &mean);
}

/// Runs a compressible, sinusoidally driven transient on `o` and returns its profiles.
fn transient(mut o: Orifice) -> (Vec<f64>, Vec<f64>) {
    let mut means = vec![];
    for step in 0..300 {
        let g = |k: usize| 30.0 * (k as f64 * 0.05).sin();
        let rho = |k: usize| AIR.ambient_density * (1.0 + 1e-3 * (k as f64 * 0.05).sin());
        let input = OrificeStepInput {
            inlet_density_old: rho(step),
            inlet_density_new: rho(step + 1),
            ..ambient_density_input(g(step), g(step + 1))
        };
        means.push(o.trial_step(&input).mean_inlet_velocity);
        o.commit();
    }
    (means, o.profile())
}

#[test]
fn vanishing_slip_recovers_no_slip_exactly() {
    let dt = 1e-5;
    let reference = transient(Orifice::new(GEOMETRY, AIR, 20, dt).unwrap());
    // Slip off through the slip constructor: the same solver.
    assert_eq!(
        transient(Orifice::with_slip(GEOMETRY, AIR, 20, dt, None).unwrap()),
        reference
    );
    // σ = 1 with Kn → 0: the slip length is below an ulp of the stencil, so every
    // number but the wall value (ℓ_s·∂u/∂r, ~1e-290 m/s) is the no-slip one.
    let tiny = Air {
        mean_free_path: 1e-300,
        ..AIR
    };
    let (means, profile) =
        transient(Orifice::with_slip(GEOMETRY, tiny, 20, dt, slip(1.0)).unwrap());
    assert_eq!(means, reference.0);
    assert_eq!(profile[..19], reference.1[..19]);
    assert!(profile[19].abs() < 1e-280);
    // And the difference from no slip vanishes linearly in Kn.
    let gap = |kn: f64| {
        let (m, _) =
            transient(Orifice::with_slip(GEOMETRY, rarefied(kn), 20, dt, slip(1.0)).unwrap());
        let i = m.len() - 1;
        (m[i] - reference.0[i]).abs() / reference.0[i].abs()
    };
    let (g1, g2) = (gap(1e-4), gap(1e-5));
    println!("Kn 1e-4: relative change {g1:.3e}; Kn 1e-5: {g2:.3e}");
    assert!((g1 / g2 - 10.0).abs() < 0.1, "{g1:e} {g2:e}");
}

#[test]
fn linearised_slip_step_differentiates_the_trial_step() {
    let air = rarefied(KNUDSEN);
    let mut o = Orifice::with_slip(GEOMETRY, air, 20, 2e-5, slip(SIGMA)).unwrap();
    for step in 0..50 {
        o.trial_step(&ambient_density_input(
            10.0 + step as f64,
            11.0 + step as f64,
        ));
        o.commit();
    }
    let kt = air.kt();
    let at = |dp: f64| OrificeStepInput {
        inlet_pressure_old: air.ambient_pressure + 60.0,
        inlet_pressure_new: air.ambient_pressure + 62.0 + dp,
        inlet_density_old: (air.ambient_pressure + 60.0) / kt,
        inlet_density_new: (air.ambient_pressure + 62.0 + dp) / kt,
    };
    let lin = o.clone().linearise(&at(0.0), 1.0 / kt);
    let h = 1e-2;
    let fd = (o.clone().trial_step(&at(h)).mean_inlet_velocity
        - o.clone().trial_step(&at(-h)).mean_inlet_velocity)
        / (2.0 * h);
    let slope = lin.mean_inlet_velocity_slope;
    println!("slip dŪ/dp: linearised {slope:.6e}, central difference {fd:.6e}");
    assert!((slope / fd - 1.0).abs() < 1e-6);
    // Committing the linearised step at a pressure change is the trial step there, to
    // second order in the change.
    let mut a = o.clone();
    a.linearise(&at(0.0), 1.0 / kt);
    a.commit_linearised(h);
    let mut b = o.clone();
    b.trial_step(&at(h));
    b.commit();
    let scale = b.profile()[0].abs();
    for (x, y) in a.profile().iter().zip(b.profile()) {
        assert!((x - y).abs() < 1e-9 * scale);
    }
}

#[test]
fn committed_mean_includes_the_slip_wall() {
    let mut o = Orifice::with_slip(GEOMETRY, rarefied(KNUDSEN), 21, 1e-5, slip(SIGMA)).unwrap();
    for step in 0..100 {
        o.trial_step(&ambient_density_input(step as f64, step as f64 + 1.0));
        o.commit();
        let mean = cross_section_mean(o.radii(), &o.profile());
        assert!(
            (mean - o.mean_velocity()).abs() < 1e-13 * mean.abs().max(1e-30),
            "step {step}"
        );
    }
    assert!(o.profile()[20] > 0.0, "the wall slides");
    assert!(
        o.slip_length() > 0.0
            && Orifice::new(GEOMETRY, AIR, 20, 1e-5).unwrap().slip_length() == 0.0
    );
    let e = Orifice::with_slip(
        GEOMETRY,
        AIR,
        20,
        1e-5,
        Some(MaxwellSlip { accommodation: 1.5 }),
    )
    .unwrap_err();
    assert!(e.to_string().contains("orifice_slip.accommodation"), "{e}");
}

/// The slip branch of the frequency-domain model (Robin-wall Womersley admittance)
/// against the time-domain actuator with the slip orifice: on a g = 1 µm pressure-jump
/// device at a small drive, slip raises the jet by the same factor in both.
#[test]
fn the_linear_response_with_slip_matches_the_time_domain() {
    use microjet::analysis::frequency_response::{ResponseSettings, steady_response};
    use microjet::analysis::linear_response::{Coupling, linear_response};
    use microjet::model::actuator::SimulationConfig;
    use microjet::model::device::Device;
    let nodes = 20;
    let plain = Device::pressure_jump(1e-6, 5.8e-6, 1.0, nodes).unwrap();
    let mut slip = plain.clone();
    slip.orifice_slip = Some(MaxwellSlip { accommodation: 0.5 });
    let v = 0.01 * plain.reference_voltage();
    let f_hz = 300e3;
    let mut cfg = SimulationConfig::new(1.0 / (400.0 * f_hz));
    cfg.diaphragm_nodes = nodes;
    let settle = ResponseSettings {
        settle_time: 40.0 / f_hz,
        periods: 4,
    };
    let jet = |d: &Device| {
        let td = steady_response(d, cfg, v, f_hz, settle, &|| false).unwrap();
        let fd = linear_response(d, nodes, v, f_hz, Coupling::Coupled).unwrap();
        (td.jet_velocity, fd.jet_velocity)
    };
    let ((td0, fd0), (td1, fd1)) = (jet(&plain), jet(&slip));
    let (gain_td, gain_fd) = (td1 / td0, fd1 / fd0);
    println!("slip gain: time domain {gain_td:.5}, linear {gain_fd:.5} (jets {td0:e}, {fd0:e})");
    assert!(gain_fd > 1.02, "slip must matter here: {gain_fd}");
    assert!(
        (gain_td / gain_fd - 1.0).abs() < 0.01 * (gain_fd - 1.0),
        "{gain_td} vs {gain_fd}"
    );
}

/// The linearised commit (the coupled step's path) writes the profile from the solver's
/// pairs of rows in one pass; on every grid from the smallest up (both pair layouts: with
/// and without a padding row), with and without slip, the profile it leaves is the one
/// whose cross-section mean is the committed mean, and its wall value is zero without
/// slip and Maxwell's u_w = c_near·u_{N−2} + c_far·u_{N−3} with it.
#[test]
fn linearised_commit_leaves_the_natural_profile_on_every_grid() {
    let air = rarefied(KNUDSEN);
    let kt = air.kt();
    let pressure = |step: usize| air.ambient_pressure + 200.0 * (0.3 * step as f64).sin();
    for n in MIN_POINTS..=12 {
        for wall in [None, slip(SIGMA)] {
            let mut o = Orifice::with_slip(GEOMETRY, air, n, 2e-5, wall).unwrap();
            let dr = GEOMETRY.radius / (n - 1) as f64;
            let (near, far) = slip::wall_coefficients(o.slip_length(), dr);
            for step in 0..40 {
                let (p_old, p_new) = (pressure(step), pressure(step + 1));
                o.linearise(
                    &OrificeStepInput {
                        inlet_pressure_old: p_old,
                        inlet_pressure_new: p_new,
                        inlet_density_old: p_old / kt,
                        inlet_density_new: p_new / kt,
                    },
                    1.0 / kt,
                );
                // A pressure change from the trial one, as a corrected step commits.
                o.commit_linearised(0.5);
                let u = o.profile();
                assert_eq!(u.len(), n);
                let scale = u.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                assert!(scale > 0.0, "N = {n}: the flow moves");
                let mean = cross_section_mean(o.radii(), &u);
                assert!(
                    (mean - o.mean_velocity()).abs() <= 1e-13 * scale,
                    "N = {n}, slip {}: mean {mean:e} vs committed {:e}",
                    wall.is_some(),
                    o.mean_velocity()
                );
                let wall_value = near * u[n - 2] + far * u[n - 3];
                assert!(
                    (u[n - 1] - wall_value).abs() <= 1e-15 * scale,
                    "N = {n}, slip {}: wall {:e} vs {wall_value:e}",
                    wall.is_some(),
                    u[n - 1]
                );
                if wall.is_none() {
                    assert_eq!(u[n - 1], 0.0, "N = {n}: no-slip wall");
                }
            }
        }
    }
}
