//! The energy budget of a coupled run ([`microjet::analysis::energy_budget`]):
//! * the plate's discrete energy ½vᵀMv + ½wᵀKw balances the piezo work, the damping
//!   and the work on the gas to round-off (the Crank–Nicolson identity of the module
//!   docs), and the source's ∫V dQ the stored field energy and the piezo work;
//! * the orifice's kinetic energy balances the pressure work and the viscous
//!   dissipation to round-off without the compressibility terms, and with them once
//!   their work is counted (the test prints how large that work is);
//! * the whole chain closes per period of a periodic run to the cavity link's O(Δt²)
//!   (observed order ≈ 2) plus the cavity → orifice link's model mismatch;
//! * the capacitance against the parallel-plate closed form, a step's supply against
//!   C_eff·V² and its stored energy against ½C_eff·V², the sine's dielectric loss
//!   against πC_pV₀² tan δ per cycle.

use microjet::analysis::energy::{
    VACUUM_PERMITTIVITY, capacitances, dielectric_capacitance, laterally_clamped_permittivity,
};
use microjet::analysis::energy_budget::{BudgetMeter, EnergyBudget};
use microjet::library::materials::piezoceramic;
use microjet::model::actuator::{Actuator, Environment, SimulationConfig};
use microjet::model::device::Device;
use microjet::model::drive::Waveform;
use std::f64::consts::PI;

/// Plate mode 1 of the Crook device at N_d = 20, Hz (benches/simulate.rs).
const CROOK_HZ: f64 = 1356.1;
/// PZT-5A's free relative permittivity and loss tangent (library).
fn pzt5a() -> (f64, f64) {
    let (_, p) = piezoceramic("pzt_5a").expect("library");
    (p.relative_permittivity_free, p.loss_tangent)
}

/// Budgets at the end of each period of a sine run of `periods` periods at
/// `steps` steps per period (the first entry at rest).
fn sine_run(
    environment: Environment,
    compressible: bool,
    (steps, orifice_nodes): (u64, usize),
    periods: u64,
) -> Vec<EnergyBudget> {
    let device = Device::crook();
    let mut config = SimulationConfig::new(1.0 / (steps as f64 * CROOK_HZ));
    config.environment = environment;
    config.compressible_terms = compressible;
    config.orifice_nodes = orifice_nodes;
    let drive = Waveform::Sine {
        amplitude: 20.0,
        frequency: CROOK_HZ,
    };
    let (eps, tan_delta) = pzt5a();
    let c_p = dielectric_capacitance(&device, eps);
    let mut actuator = Actuator::new(device, config).expect("valid");
    let mut meter = BudgetMeter::new(&actuator, c_p, tan_delta, drive.voltage(0.0));
    let mut out = vec![meter.budget()];
    for _ in 0..periods {
        for _ in 0..steps {
            let s = *actuator.step(&drive).expect("step");
            meter.observe(&s, &actuator);
        }
        out.push(meter.budget());
    }
    out
}

/// The largest term of the plate's balance, J (the scale of its residual).
fn plate_scale(b: &EnergyBudget) -> f64 {
    [b.piezo_work, b.plate_energy, b.plate_damping, b.gas_work]
        .iter()
        .fold(0.0f64, |m, x| m.max(x.abs()))
}

#[test]
fn the_plate_and_source_balances_close_to_round_off() {
    for env in [Environment::Coupled, Environment::Vacuum] {
        let budgets = sine_run(env, true, (200, 20), 5);
        for b in &budgets[1..] {
            let c = b.closures();
            let plate = c.plate.abs() / plate_scale(b);
            let electrical = c.electrical.abs() / b.supply.abs().max(b.dielectric_energy);
            eprintln!("{env:?}: plate {plate:e}, electrical {electrical:e}");
            assert!(plate < 1e-12, "{env:?}: plate residual {plate:e}");
            assert!(
                electrical < 1e-12,
                "{env:?}: source residual {electrical:e}"
            );
        }
        let last = budgets.last().unwrap();
        assert!(last.plate_damping > 0.0 && last.piezo_work > 0.0);
        if env == Environment::Vacuum {
            assert_eq!(last.gas_work, 0.0);
        } else {
            assert!(last.gas_work > 0.0 && last.gas_work < last.piezo_work);
        }
    }
}

#[test]
fn the_orifice_balance_closes_to_round_off_and_its_compressibility_work_is_measured() {
    for compressible in [false, true] {
        let budgets = sine_run(Environment::Coupled, compressible, (200, 20), 5);
        let b = budgets.last().unwrap();
        let c = b.closures();
        let scale = b.orifice_inflow.abs().max(b.orifice_dissipation);
        let residual = c.orifice.abs() / scale;
        let compressibility = b.orifice_compressibility_work.abs() / scale;
        eprintln!(
            "compressible {compressible}: orifice residual {residual:e}, \
             compressibility work / inflow {compressibility:e}"
        );
        assert!(residual < 1e-10, "residual {residual:e}");
        assert!(b.orifice_dissipation > 0.0 && b.orifice_inflow > 0.0);
        if compressible {
            // The terms do work: without it the balance would miss by that much.
            assert!(
                compressibility > 1e-9 && compressibility < 0.1,
                "{compressibility}"
            );
        } else {
            assert_eq!(b.orifice_compressibility_work, 0.0);
        }
    }
}

#[test]
fn the_whole_budget_closes_per_period_and_the_cavity_link_is_second_order() {
    let mut cavity = vec![];
    for steps in [100, 200, 400] {
        let budgets = sine_run(Environment::Coupled, true, (steps, 20), 6);
        let n = budgets.len();
        let period = budgets[n - 1].since(&budgets[n - 2]);
        let c = period.closures();
        let input = period.electrical_input();
        eprintln!(
            "{steps} steps/period: input {input:e} J, gas work {:e} J, orifice inflow {:e} J, \
             closures {c:?}, η_em {}, η {}",
            period.gas_work,
            period.orifice_inflow,
            period.electromechanical_efficiency(),
            period.overall_efficiency()
        );
        // Over a whole run from rest, the cavity link's residual is the accumulated
        // O(Δt²) error (a period's is the difference of two, which cancels).
        cavity.push(budgets[n - 1].closures().cavity.abs() / budgets[n - 1].gas_work);
        assert!(c.electrical.abs() < 1e-12 * input && c.plate.abs() < 1e-12 * input);
        assert!(c.orifice.abs() < 1e-10 * input);
        // The whole chain: dominated by the interface (next test), 0.3 % of the input.
        assert!(c.total.abs() < 5e-3 * input, "{c:?}");
        assert!(
            (c.total - c.interface).abs() < 0.1 * c.interface.abs(),
            "{c:?}"
        );
        assert!(period.overall_efficiency() > 0.0 && period.overall_efficiency() < 1.0);
        // The outflow's share exceeds the net flux (the suction stroke counts negative).
        assert!(period.jet_kinetic_out > period.jet_kinetic.abs());
        assert!(period.electromechanical_efficiency() < 1.0);
    }
    eprintln!("cavity link residual / gas work: {cavity:?}");
    crate::support::assert_second_order("cavity link", &cavity);
}

#[test]
fn the_cavity_to_orifice_link_converges_with_the_orifice_grid() {
    // hρ₁ against p₁ − P_a is O(δP/P_a) ≈ 1e-3 here; the dual-cell mean of the orifice's
    // pressure work against the Simpson mean of the mass flow is O(Δr²): the mismatch
    // falls with N_o towards the O(δP/P_a) floor.
    let mut interface = vec![];
    for nodes in [11, 21, 41] {
        let budgets = sine_run(Environment::Coupled, true, (200, nodes), 6);
        let n = budgets.len();
        let period = budgets[n - 1].since(&budgets[n - 2]);
        interface.push(period.closures().interface.abs() / period.orifice_inflow);
    }
    eprintln!("interface residual / orifice inflow at N_o = 11, 21, 41: {interface:?}");
    assert!(interface[2] < 0.5 * interface[0], "{interface:?}");
    assert!(interface[2] < 2e-2, "{interface:?}");
}

#[test]
fn the_dielectric_loss_of_a_sine_is_pi_c_v_squared_tan_delta_per_cycle() {
    let budgets = sine_run(Environment::Coupled, true, (200, 20), 2);
    let (eps, tan_delta) = pzt5a();
    let c_p = dielectric_capacitance(&Device::crook(), eps);
    let period = budgets[2].since(&budgets[1]);
    let expected = PI * c_p * 20.0 * 20.0 * tan_delta;
    let error = (period.dielectric_loss / expected - 1.0).abs();
    assert!(
        error < 1e-12,
        "{} vs {expected}: {error:e}",
        period.dielectric_loss
    );
}

#[test]
fn capacitances_meet_the_parallel_plate_closed_form_and_a_step_stores_half_c_v_squared() {
    let device = Device::crook();
    let (eps, _) = pzt5a();
    let p = device.piezo;
    let area_over_t = PI * p.radius * p.radius / p.thickness;
    let caps = capacitances(&device, eps, None, 20).expect("capacitances");
    assert!((caps.free / (eps * VACUUM_PERMITTIVITY * area_over_t) - 1.0).abs() < 1e-14);
    let e_p = eps * VACUUM_PERMITTIVITY
        - 2.0 * p.d31 * p.d31 * p.material.youngs_modulus / (1.0 - p.material.poisson_ratio);
    let lateral = laterally_clamped_permittivity(
        eps,
        p.d31,
        p.material.youngs_modulus,
        p.material.poisson_ratio,
    );
    assert!((lateral / e_p - 1.0).abs() < 1e-14);
    assert!((caps.laterally_clamped / (e_p * area_over_t) - 1.0).abs() < 1e-14);
    // A held step in vacuum, run over many plate decay times: the source gave
    // C_eff·V², the PZT and plate hold ½C_eff·V², the switch and damping took the rest.
    let v = 20.0;
    let mut config = SimulationConfig::new(1.0 / (50.0 * CROOK_HZ));
    config.environment = Environment::Vacuum;
    let drive = Waveform::Step {
        amplitude: v,
        start: 0.0,
    };
    let mut actuator = Actuator::new(device, config).expect("valid");
    let mut meter = BudgetMeter::new(&actuator, caps.laterally_clamped, 0.0, drive.voltage(0.0));
    let mut b = meter.budget();
    let mut settled = f64::INFINITY;
    for _ in 0..400 {
        for _ in 0..500 {
            let s = *actuator.step(&drive).expect("step");
            meter.observe(&s, &actuator);
        }
        b = meter.budget();
        let stored = b.dielectric_energy + b.plate_energy;
        settled = (b.supply / (caps.effective * v * v) - 1.0)
            .abs()
            .max((stored / (0.5 * caps.effective * v * v) - 1.0).abs());
        if settled < 1e-6 {
            break;
        }
    }
    let stored = b.dielectric_energy + b.plate_energy;
    eprintln!(
        "step: supply / C_eff V² − 1 = {settled:e}, stored / ½C_eff V² − 1 = {:e}",
        stored / (0.5 * caps.effective * v * v) - 1.0
    );
    assert!(settled < 1e-6, "{settled:e}");
    assert!((stored / (0.5 * caps.effective * v * v) - 1.0).abs() < 1e-6);
    assert!((b.switching_loss / (0.5 * caps.laterally_clamped * v * v) - 1.0).abs() < 1e-14);
    assert!(b.closures().electrical.abs() < 1e-12 * b.supply);
    assert!(b.closures().plate.abs() < 1e-12 * b.supply);
    assert!(meter.charge() > caps.laterally_clamped * v);
}
