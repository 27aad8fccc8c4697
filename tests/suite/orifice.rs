//! Verification of the orifice flow solver (paper Eqs. 10–11) against closed forms.
//!
//! * steady Poiseuille flow, Eq. (25): the discrete operator is exact for a parabola;
//! * oscillating (Womersley) flow at Wo = 1, 3, 5, 10, with the compressibility terms off,
//!   at the production grids and under refinement of Δr and Δt (observed order ≈ 2);
//! * the compressibility terms of Eq. (11) and the outlet velocity of Eq. (10);
//! * the trial/commit protocol used by the predictor–corrector cavity coupling;
//! * rejection of every invalid constructor parameter by name.
//!
//! Geometry: the Crook et al. device the paper validates against (l = 1.6 mm) with
//! R_o = 0.5 mm, near its optimum radius.

use std::f64::consts::PI;

use microjet::closed_form::slip::SlipWomersley;
use microjet::closed_form::womersley::*;
use microjet::error::ModelError;
use microjet::model::air::Air;
use microjet::model::orifice::*;

use crate::support::assert_second_order;

pub(crate) const AIR: Air = Air::PAPER;
pub(crate) const GEOMETRY: OrificeGeometry = OrificeGeometry {
    radius: 0.5e-3,
    length: 1.6e-3,
};

/// Viscous time R²/ν, s.
pub(crate) fn viscous_time() -> f64 {
    GEOMETRY.radius.powi(2) / AIR.kinematic_viscosity
}

/// Step input with ambient density at both levels and the given gauge pressures, Pa.
pub(crate) fn ambient_density_input(gauge_old: f64, gauge_new: f64) -> OrificeStepInput {
    OrificeStepInput {
        inlet_pressure_old: AIR.ambient_pressure + gauge_old,
        inlet_pressure_new: AIR.ambient_pressure + gauge_new,
        inlet_density_old: AIR.ambient_density,
        inlet_density_new: AIR.ambient_density,
    }
}

/// Steps with constant inputs until neither the mean nor the centre velocity changes by
/// more than round-off for a few steps in a row (stiff modes ring under Crank–Nicolson, so
/// one quiet step is not enough). Returns the number of steps taken.
pub(crate) fn run_to_steady_state(
    orifice: &mut Orifice,
    input: &OrificeStepInput,
    max_steps: usize,
) -> usize {
    let mut quiet = 0;
    for step in 1..=max_steps {
        let mean_before = orifice.mean_velocity();
        let centre_before = orifice.profile()[0];
        let out = orifice.trial_step(input);
        orifice.commit();
        let scale = out.mean_inlet_velocity.abs().max(f64::MIN_POSITIVE);
        let change = (out.mean_inlet_velocity - mean_before)
            .abs()
            .max((orifice.profile()[0] - centre_before).abs());
        quiet = if change <= 1e-14 * scale {
            quiet + 1
        } else {
            0
        };
        if quiet == 5 {
            return step;
        }
    }
    max_steps
}

#[test]
fn steady_poiseuille_matches_eq_25() {
    // ρ1 = ρ2 and ∂ρ1/∂t = 0, so the (default-on) compressibility terms vanish. The small
    // grids exercise both parities of the two-ended elimination and its m = 2 edge case.
    let gauge = 2.0; // Pa
    let mu = AIR.dynamic_viscosity();
    let (radius, length) = (GEOMETRY.radius, GEOMETRY.length);
    let centre = gauge / (4.0 * mu * length) * radius * radius;
    // Eq. (25): Ū = Π R²/(8 ρ ν), Π = ΔP/l.
    let pi_gradient = gauge / length;
    let mean_exact =
        pi_gradient * radius * radius / (8.0 * AIR.ambient_density * AIR.kinematic_viscosity);
    for n in [3, 4, 5, 20, 21] {
        let mut orifice = Orifice::new(GEOMETRY, AIR, n, 0.05 * viscous_time()).unwrap();
        let input = ambient_density_input(gauge, gauge);
        let steps = run_to_steady_state(&mut orifice, &input, 20_000);
        assert!(
            steps < 20_000,
            "N = {n}: no steady state after {steps} steps"
        );

        let mut worst = 0.0_f64;
        for (&r, u) in orifice.radii().iter().zip(orifice.profile()) {
            let exact = gauge / (4.0 * mu * length) * (radius * radius - r * r);
            worst = worst.max((u - exact).abs() / centre);
        }
        let mean_error = (orifice.mean_velocity() / mean_exact - 1.0).abs();
        println!("Poiseuille N = {n}: profile error {worst:.2e}, mean error {mean_error:.2e}");
        assert!(
            worst < 1e-3 && mean_error < 1e-3,
            "N = {n}: outside the 0.1 % requirement"
        );
        // Centred differences are exact for a parabola and Simpson (with a 3/8 panel for an
        // odd interval count) for the cubic u·r, so only round-off remains.
        assert!(
            worst < 1e-10 && mean_error < 1e-10,
            "N = {n}: not exact: {worst:e}, {mean_error:e}"
        );
        let recomputed = cross_section_mean(orifice.radii(), &orifice.profile());
        assert!((recomputed - orifice.mean_velocity()).abs() < 1e-14 * mean_exact);
    }
}

/// Complex amplitudes of the simulated centre and mean velocity and of Womersley's closed
/// form for the same forcing.
pub(crate) struct WomersleyRun {
    pub(crate) centre: Complex,
    pub(crate) centre_exact: Complex,
    pub(crate) mean: Complex,
    pub(crate) mean_exact: Complex,
}

/// Sinusoidal forcing at Womersley number `wo` with `n` nodes and `steps_per_period` steps,
/// run from rest for `periods` periods, of which the last is analysed.
fn womersley_run(wo: f64, n: usize, steps_per_period: usize, periods: usize) -> WomersleyRun {
    womersley_run_with(AIR, None, wo, n, steps_per_period, periods)
}

/// [`womersley_run`] in gas `air` with wall condition `slip`, against the Robin-wall closed
/// form when there is slip.
pub(crate) fn womersley_run_with(
    air: Air,
    slip: Option<MaxwellSlip>,
    wo: f64,
    n: usize,
    steps_per_period: usize,
    periods: usize,
) -> WomersleyRun {
    let nu = air.kinematic_viscosity;
    let rho = air.ambient_density;
    let omega = wo * wo * nu / GEOMETRY.radius.powi(2);
    let dt = 2.0 * PI / omega / steps_per_period as f64;
    let gauge_amplitude = 5.0; // Pa
    let mut orifice = Orifice::with_slip(GEOMETRY, air, n, dt, slip).unwrap();
    orifice.set_compressible_terms(false);

    // Forcing ΔP sin(ωt) starts from zero with the fluid at rest, so the stiff grid modes,
    // which Crank–Nicolson damps only slowly at large ν Δt/Δr², start nearly unexcited.
    let gauge = |step: usize| gauge_amplitude * (omega * step as f64 * dt).sin();
    let mut centre = Complex::ZERO;
    let mut mean = Complex::ZERO;
    let first_analysed = (periods - 1) * steps_per_period;
    for step in 0..periods * steps_per_period {
        let out = orifice.trial_step(&ambient_density_input(gauge(step), gauge(step + 1)));
        orifice.commit();
        // Discrete Fourier projection over one whole period: exact for a sinusoid sampled
        // at equal steps, and blind to the (−1)^n ringing of undamped stiff modes.
        if step + 1 > first_analysed {
            let t = (step + 1) as f64 * dt;
            let kernel = Complex::from_polar(2.0 / steps_per_period as f64, -omega * t);
            centre = centre + kernel.scale(orifice.profile()[0]);
            mean = mean + kernel.scale(out.mean_inlet_velocity);
        }
    }

    let exact = Womersley::new(
        GEOMETRY.radius,
        rho,
        nu,
        omega,
        gauge_amplitude / GEOMETRY.length,
    )
    .unwrap();
    let (centre_exact, mean_exact) = match slip {
        None => (exact.velocity_phasor(0.0), exact.mean_velocity_phasor()),
        Some(s) => {
            let robin = SlipWomersley::new(exact, s.slip_length(air.mean_free_path)).unwrap();
            (robin.velocity_phasor(0.0), robin.mean_velocity_phasor())
        }
    };
    // sin(ωt) = Re{−i e^{iωt}}: rotate the cosine-forced phasors by −90°.
    let minus_i = Complex::new(0.0, -1.0);
    WomersleyRun {
        centre,
        centre_exact: centre_exact * minus_i,
        mean,
        mean_exact: mean_exact * minus_i,
    }
}

/// (amplitude ratio − 1, phase error in degrees, complex relative error).
pub(crate) fn compare(got: Complex, want: Complex) -> (f64, f64, f64) {
    (
        got.abs() / want.abs() - 1.0,
        (got / want).arg().to_degrees(),
        (got - want).abs() / want.abs(),
    )
}

/// Periods from rest until the slowest mode, decaying as exp(−j₀₁² ν t/R²), is below 1e−8
/// of its start, plus the analysed period.
pub(crate) fn settling_periods(wo: f64) -> usize {
    let decay_per_period = 2.404_825_557_695_773_f64.powi(2) * 2.0 * PI / (wo * wo);
    (8.0 * 10.0_f64.ln() / decay_per_period).ceil() as usize + 1
}

#[test]
fn womersley_production_grids() {
    // (Wo, N, steps per period). N = 20 (the paper's grid) is ~0.15 % off for Wo ≥ 3, so
    // N = 40 is the production grid there; Wo = 1 is nearly Poiseuille and N = 20 suffices.
    let cases = [
        (1.0, 20, 100),
        (3.0, 40, 200),
        (5.0, 40, 200),
        (10.0, 40, 200),
    ];
    for (wo, n, steps) in cases {
        let run = womersley_run(wo, n, steps, settling_periods(wo));
        let (amp_c, phase_c, _) = compare(run.centre, run.centre_exact);
        let (amp_m, phase_m, _) = compare(run.mean, run.mean_exact);
        println!(
            "Wo = {wo:>4}, N = {n}, {steps} steps/period: centre amplitude {amp_c:+.2e}, \
             phase {phase_c:+.4}°; mean amplitude {amp_m:+.2e}, phase {phase_m:+.4}°"
        );
        for (what, amp, phase) in [("centre", amp_c, phase_c), ("mean", amp_m, phase_m)] {
            assert!(amp.abs() < 1e-3, "Wo {wo} {what}: amplitude error {amp:e}");
            assert!(phase.abs() < 0.1, "Wo {wo} {what}: phase error {phase}°");
        }
    }
}

#[test]
fn womersley_second_order_in_radius() {
    // Δr halves (10, 20, 40 intervals); 4000 steps per period keep the time error ~1e-6,
    // under 1 % of the finest spatial error.
    let wo = 3.0;
    let runs: Vec<WomersleyRun> = [11, 21, 41]
        .iter()
        .map(|&n| womersley_run(wo, n, 4000, settling_periods(wo)))
        .collect();
    let centre = [0, 1, 2].map(|i| compare(runs[i].centre, runs[i].centre_exact).2);
    let mean = [0, 1, 2].map(|i| compare(runs[i].mean, runs[i].mean_exact).2);
    assert_second_order("Δr refinement, centre", &centre);
    assert_second_order("Δr refinement, mean", &mean);
}

#[test]
fn womersley_second_order_in_time() {
    // Δt halves (20, 40, 80 steps per period); 400 intervals keep the space error ~3e-6,
    // under 1 % of the finest temporal error.
    let wo = 3.0;
    let runs: Vec<WomersleyRun> = [20, 40, 80]
        .iter()
        .map(|&steps| womersley_run(wo, 401, steps, settling_periods(wo)))
        .collect();
    let centre = [0, 1, 2].map(|i| compare(runs[i].centre, runs[i].centre_exact).2);
    let mean = [0, 1, 2].map(|i| compare(runs[i].mean, runs[i].mean_exact).2);
    assert_second_order("Δt refinement, centre", &centre);
    assert_second_order("Δt refinement, mean", &mean);
}

#[test]
fn compressibility_terms_vanish_at_constant_ambient_density() {
    let dt = 1e-5;
    let mut on = Orifice::new(GEOMETRY, AIR, 20, dt).unwrap();
    let mut off = on.clone();
    off.set_compressible_terms(false);
    for step in 0..200 {
        let g = |k: usize| 30.0 * (k as f64 * 0.05).sin();
        let input = ambient_density_input(g(step), g(step + 1));
        let a = on.trial_step(&input);
        let b = off.trial_step(&input);
        assert_eq!(a, b, "step {step}");
        on.commit();
        off.commit();
    }
    assert_eq!(on.profile(), off.profile());
    assert!(on.mean_velocity() != 0.0);
}

/// Steady state at inlet density `rho1` (held constant) and 20 Pa overpressure.
fn steady_outflow(rho1: f64, compressible: bool) -> Orifice {
    let gauge = 20.0;
    let input = OrificeStepInput {
        inlet_pressure_old: AIR.ambient_pressure + gauge,
        inlet_pressure_new: AIR.ambient_pressure + gauge,
        inlet_density_old: rho1,
        inlet_density_new: rho1,
    };
    let mut orifice = Orifice::new(GEOMETRY, AIR, 20, 0.02 * viscous_time()).unwrap();
    orifice.set_compressible_terms(compressible);
    let steps = run_to_steady_state(&mut orifice, &input, 20_000);
    assert!(steps < 20_000, "no steady state at ρ1 = {rho1}");
    orifice
}

#[test]
fn quadratic_compressibility_term_slows_outflow_from_denser_inlet() {
    // ρ1 > ρ2 held constant, outflow: (ρ1/ρ2 − 1)u²/l > 0 on the left of Eq. (11) acts as
    // extra drag, so the steady outflow is slower with the term on, the more so the larger
    // the density excess.
    let rho2 = AIR.ambient_density;
    let ratio = |excess: f64| {
        let on = steady_outflow(rho2 * (1.0 + excess), true).mean_velocity();
        let off = steady_outflow(rho2 * (1.0 + excess), false).mean_velocity();
        assert!(on > 0.0 && off > 0.0);
        on / off
    };
    let (r1, r2) = (ratio(0.05), ratio(0.1));
    println!("steady Ū with/without the u² term: {r1:.4} (ρ1 = 1.05 ρ2), {r2:.4} (1.1 ρ2)");
    assert!(r2 < r1 && r1 < 0.99, "{r1}, {r2}");

    // The steady state satisfies the discrete Eq. (11) node by node, with the term's
    // coefficient exactly (ρ1/ρ2 − 1)/l:  ν ∇²u + (p1 − p2)/(l ρ1) − (ρ1/ρ2 − 1) u²/l = 0.
    let rho1 = 1.1 * rho2;
    let orifice = steady_outflow(rho1, true);
    let (u, r) = (orifice.profile(), orifice.radii());
    let dr = r[1];
    let nu = AIR.dynamic_viscosity() / rho1;
    let source = 20.0 / (GEOMETRY.length * rho1);
    let a = (rho1 / rho2 - 1.0) / GEOMETRY.length;
    for j in 0..u.len() - 1 {
        let laplacian = if j == 0 {
            4.0 * (u[1] - u[0]) / (dr * dr)
        } else {
            (u[j + 1] - 2.0 * u[j] + u[j - 1]) / (dr * dr)
                + (u[j + 1] - u[j - 1]) / (2.0 * r[j] * dr)
        };
        let residual = nu * laplacian + source - a * u[j] * u[j];
        assert!(
            residual.abs() < 1e-9 * source,
            "node {j}: residual {residual:e}"
        );
    }
}

/// Mean and centre velocity after `steps` steps to 5 ms of a smooth, strongly compressible
/// transient at 200 Hz: overpressure 20(1 − cos ωt) Pa and inlet density
/// ρ_a(1 + 0.05(1 − cos ωt)). The two need not be thermodynamically consistent for a test of
/// the time integrator, but ρ1 ≥ ρ2 with outflow keeps the u² term damping: with ρ1 < ρ2 it
/// would feed outflow (u' ∝ +u²) and blow up in finite time.
fn compressible_transient(steps: usize) -> (f64, f64) {
    let final_time = 5e-3;
    let dt = final_time / steps as f64;
    let omega = 2.0 * PI * 200.0;
    let at = |k: usize| {
        let t = k as f64 * dt;
        (
            AIR.ambient_pressure + 20.0 * (1.0 - (omega * t).cos()),
            AIR.ambient_density * (1.0 + 0.05 * (1.0 - (omega * t).cos())),
        )
    };
    let mut orifice = Orifice::new(GEOMETRY, AIR, 20, dt).unwrap();
    for step in 0..steps {
        let ((p_old, rho_old), (p_new, rho_new)) = (at(step), at(step + 1));
        orifice.trial_step(&OrificeStepInput {
            inlet_pressure_old: p_old,
            inlet_pressure_new: p_new,
            inlet_density_old: rho_old,
            inlet_density_new: rho_new,
        });
        orifice.commit();
    }
    (orifice.mean_velocity(), orifice.profile()[0])
}

#[test]
fn nonlinear_terms_keep_second_order_in_time() {
    // The Δ-form linearisation of u² (and the step-averaged ρ1, p1) must keep Crank–Nicolson
    // second order with both compressibility terms active; treating u² explicitly would
    // drop it to first order. Same grid throughout, so errors are purely temporal, measured
    // against a run with 32× smaller steps.
    let (mean_ref, centre_ref) = compressible_transient(3200);
    let runs = [25, 50, 100].map(compressible_transient);
    let mean = runs.map(|(m, _)| (m - mean_ref).abs() / mean_ref.abs());
    let centre = runs.map(|(_, c)| (c - centre_ref).abs() / centre_ref.abs());
    assert_second_order("Δt refinement, compressible transient, mean", &mean);
    assert_second_order("Δt refinement, compressible transient, centre", &centre);
}

#[test]
fn density_rate_term_accelerates_outflow_while_inlet_density_rises() {
    // −u1 ∂ρ1/∂t/(2ρ2) on the left of Eq. (11): with u1 > 0 and ρ1 rising, it adds
    // Δt·u1·ρ̇1/(2ρ2) to the step. The step-average density equals ρ2 (to round-off), so the
    // u² term stays out of it.
    let dt = 1e-6;
    let mut base = Orifice::new(GEOMETRY, AIR, 20, dt).unwrap();
    base.set_compressible_terms(false);
    for _ in 0..2000 {
        base.trial_step(&ambient_density_input(20.0, 20.0));
        base.commit();
    }
    let u0 = base.mean_velocity();
    assert!(u0 > 0.0);

    let eps = 1e-4;
    let input = OrificeStepInput {
        inlet_pressure_old: AIR.ambient_pressure + 20.0,
        inlet_pressure_new: AIR.ambient_pressure + 20.0,
        inlet_density_old: AIR.ambient_density * (1.0 - eps),
        inlet_density_new: AIR.ambient_density * (1.0 + eps),
    };
    let mut on = base.clone();
    on.set_compressible_terms(true);
    let mut off = base.clone();
    let u_on = on.trial_step(&input).mean_inlet_velocity;
    let u_off = off.trial_step(&input).mean_inlet_velocity;
    let rho_rate = (input.inlet_density_new - input.inlet_density_old) / dt;
    let expected = dt * u0 * rho_rate / (2.0 * AIR.ambient_density);
    println!(
        "ρ̇ term over one step: {:.4e} m/s, estimate {expected:.4e} m/s",
        u_on - u_off
    );
    assert!(u_on > u_off);
    assert!(((u_on - u_off) / expected - 1.0).abs() < 0.01);
}

#[test]
fn outlet_velocity_and_mass_flow_follow_eq_10() {
    let dt = 2e-6;
    for compressible in [true, false] {
        let mut orifice = Orifice::new(GEOMETRY, AIR, 20, dt).unwrap();
        orifice.set_compressible_terms(compressible);
        let rho = |k: usize| AIR.ambient_density * (1.0 + 0.01 * (k as f64 * 0.01).sin());
        let p = |k: usize| AIR.ambient_pressure + 40.0 * (k as f64 * 0.01).sin();
        for step in 0..500 {
            let input = OrificeStepInput {
                inlet_pressure_old: p(step),
                inlet_pressure_new: p(step + 1),
                inlet_density_old: rho(step),
                inlet_density_new: rho(step + 1),
            };
            let out = orifice.trial_step(&input);
            let rho_rate = (rho(step + 1) - rho(step)) / dt;
            let u1 = out.mean_inlet_velocity;
            let u2 = rho(step + 1) * u1 / AIR.ambient_density
                - GEOMETRY.length * rho_rate / (2.0 * AIR.ambient_density);
            let scale = u2.abs().max(1e-3);
            assert!(
                (out.mean_outlet_velocity - u2).abs() < 1e-12 * scale,
                "step {step}"
            );
            let flow = rho(step + 1) * PI * GEOMETRY.radius.powi(2) * u1;
            assert!((out.inlet_mass_flow - flow).abs() <= 1e-14 * flow.abs().max(1e-12));
            let helper = outlet_velocity(
                u1,
                rho(step + 1),
                AIR.ambient_density,
                rho_rate,
                GEOMETRY.length,
            );
            assert!((helper - u2).abs() < 1e-12 * scale);
            orifice.commit();
            assert_eq!(orifice.mean_velocity(), u1);
        }
    }
}

#[test]
fn trial_step_does_not_commit() {
    let mut orifice = Orifice::new(GEOMETRY, AIR, 20, 1e-5).unwrap();
    let input = ambient_density_input(10.0, 12.0);
    let first = orifice.trial_step(&input);
    assert!(orifice.profile().iter().all(|&u| u == 0.0));
    assert_eq!(orifice.mean_velocity(), 0.0);
    // A different trial replaces the first; repeating the first reproduces it exactly.
    orifice.trial_step(&ambient_density_input(-5.0, -5.0));
    assert_eq!(orifice.trial_step(&input), first);
    orifice.commit();
    assert_eq!(orifice.mean_velocity(), first.mean_inlet_velocity);
    let committed = orifice.profile();
    assert_eq!(*committed.last().unwrap(), 0.0, "no slip");
    // A second commit without a trial must not advance again.
    orifice.commit();
    assert_eq!(orifice.profile(), committed.as_slice());
    orifice.reset();
    assert!(orifice.profile().iter().all(|&u| u == 0.0));
    assert_eq!(orifice.mean_velocity(), 0.0);
    orifice.commit();
    assert_eq!(
        orifice.mean_velocity(),
        0.0,
        "reset discards the pending trial"
    );
}

#[test]
fn accessors_and_knudsen_number() {
    let orifice = Orifice::new(GEOMETRY, AIR, 21, 1e-6).unwrap();
    assert_eq!(orifice.geometry(), GEOMETRY);
    assert_eq!(orifice.dt(), 1e-6);
    let r = orifice.radii();
    assert_eq!(r.len(), 21);
    assert_eq!((r[0], r[20]), (0.0, GEOMETRY.radius));
    assert!((r[10] - 0.5 * GEOMETRY.radius).abs() < 1e-18);
    // The paper's flight-scale example: 10 µm diameter gives Kn = 0.0065 (Eq. 6).
    let small = OrificeGeometry {
        radius: 5e-6,
        length: 10e-6,
    };
    let kn = Orifice::new(small, AIR, 20, 1e-8).unwrap().knudsen_number();
    assert!((kn - 0.0065).abs() < 1e-12);
}

fn invalid_name(result: microjet::error::Result<Orifice>) -> &'static str {
    match result {
        Err(ModelError::InvalidParameter { name, .. }) => name,
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

#[test]
fn invalid_parameters_are_rejected_by_name() {
    for bad in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let radius = OrificeGeometry {
            radius: bad,
            ..GEOMETRY
        };
        let length = OrificeGeometry {
            length: bad,
            ..GEOMETRY
        };
        assert_eq!(
            invalid_name(Orifice::new(radius, AIR, 20, 1e-6)),
            "orifice_radius"
        );
        assert_eq!(
            invalid_name(Orifice::new(length, AIR, 20, 1e-6)),
            "orifice_length"
        );
        assert_eq!(invalid_name(Orifice::new(GEOMETRY, AIR, 20, bad)), "dt");
    }
    for n in [0, 1, 2, 100_001, usize::MAX] {
        assert_eq!(
            invalid_name(Orifice::new(GEOMETRY, AIR, n, 1e-6)),
            "n_points"
        );
    }
    assert!(Orifice::new(GEOMETRY, AIR, 3, 1e-6).is_ok());
    assert!(Orifice::new(GEOMETRY, AIR, 100_000, 1e-6).is_ok());
    let thin_air = Air {
        ambient_density: 0.0,
        ..AIR
    };
    assert_eq!(
        invalid_name(Orifice::new(GEOMETRY, thin_air, 20, 1e-6)),
        "ambient_density"
    );
}
