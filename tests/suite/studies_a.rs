//! The `pzt_sizing`, `demands` and `frequency_response` studies, run from their
//! experiment files on reduced grids: the physics each report claims (where the optima
//! lie and why, the paper's flight-scale numbers, how the coupled peaks sit relative to
//! the uncoupled oscillators) and the checks of bad input.

use microjet::analysis::frequency_response::{ResponseSettings, steady_response};
use microjet::analysis::linear_response::{Coupling, linear_response, resonator_gain};
use microjet::experiment::spec::{DeflectionMetric, DriveConstraint, RangeSpec};
use microjet::experiment::studies::pzt_sizing::{SizingModel, voltage};
use microjet::experiment::{self, Experiment};
use microjet::model::actuator::{Environment, SimulationConfig};
use microjet::model::device::Device;
use std::f64::consts::PI;
use std::path::Path;

use crate::support::{experiment_path, load_experiment, quantity_value, run_study};

fn reduced_pzt() -> Experiment {
    let mut exp = load_experiment("pzt_sizing.toml");
    exp.file.grid.diaphragm_nodes = 40;
    let s = exp.file.pzt_sizing.as_mut().expect("[pzt_sizing]");
    s.thickness_um.points = 15;
    s.radius_mm.points = 15;
    s.scan_points = 9;
    s.sensitivity_nodes.clear();
    s.sensitivity_poisson_ratios.clear();
    exp
}

#[test]
fn pzt_optima_are_interior_at_fixed_field_and_consistent() {
    let exp = reduced_pzt();
    let out = run_study(&exp);
    let t = quantity_value(&out, "pzt.optimal_thickness_um");
    let r = quantity_value(&out, "pzt.optimal_radius_mm");
    println!("headline t_p = {t} µm, R_p = {r} mm");
    // Swept volume at fixed field, jointly: an interior optimum near the paper's.
    assert!((120.0..140.0).contains(&t), "t_p = {t}");
    assert!((10.3..11.0).contains(&r), "R_p = {r}");
    assert!(out.warnings.is_empty(), "{:?}", out.warnings);
    // At fixed R_p, centre deflection and swept volume are proportional.
    assert!(quantity_value(&out, "pzt.centre_volume_curve_mismatch") < 1e-8);
    // Volume favours a larger PZT than the centre deflection, at given t_p and jointly.
    assert!(
        quantity_value(&out, "pzt.radius_at_actual_thickness_volume_mm")
            > quantity_value(&out, "pzt.radius_at_actual_thickness_centre_mm")
    );
    assert!(
        quantity_value(&out, "pzt.joint_volume_radius_mm")
            > quantity_value(&out, "pzt.joint_centre_radius_mm")
    );

    // The joint optimum is no worse than either one-dimensional optimum of the same
    // metric and constraint, and better than the actual PZT.
    let spec = exp.file.pzt_sizing.as_ref().expect("spec");
    let model = SizingModel {
        device: Device::crook(),
        nodes: exp.file.grid.diaphragm_nodes,
        poisson_ratio: None,
    };
    let vol = |t_um: f64, r_mm: f64| {
        let t = t_um * 1e-6;
        voltage(spec, DriveConstraint::FixedField, t)
            * model
                .per_volt(t, r_mm * 1e-3)
                .unwrap()
                .metric(DeflectionMetric::SweptVolume)
    };
    let joint = vol(t, r);
    let t_only = vol(
        quantity_value(&out, "pzt.thickness_at_actual_radius_um"),
        11.0,
    );
    let r_only = vol(
        100.0,
        quantity_value(&out, "pzt.radius_at_actual_thickness_volume_mm"),
    );
    let actual = vol(100.0, 11.0);
    assert!(joint >= t_only * (1.0 - 1e-9) && joint >= r_only * (1.0 - 1e-9));
    assert!(t_only > actual && r_only > actual);
    assert!((quantity_value(&out, "pzt.optimum_gain") - joint / actual).abs() < 1e-6);
    // A local check of the optimum: moving either dimension loses volume.
    for (dt, dr) in [(2.0, 0.0), (-2.0, 0.0), (0.0, 0.05), (0.0, -0.05)] {
        assert!(
            vol(t + dt, r + dr) < joint,
            "({dt}, {dr}) beats the optimum"
        );
    }
}

#[test]
fn pzt_fixed_voltage_favours_the_thinnest_and_the_drive_level_moves_nothing() {
    let model = SizingModel {
        device: Device::crook(),
        nodes: 40,
        poisson_ratio: None,
    };
    // At a fixed voltage the deflection falls monotonically with t_p (thin wins).
    let per_volt: Vec<f64> = [10.0, 20.0, 50.0, 100.0, 200.0]
        .iter()
        .map(|t| model.per_volt(t * 1e-6, 11e-3).unwrap().swept_volume)
        .collect();
    assert!(per_volt.windows(2).all(|w| w[0] > w[1]), "{per_volt:?}");

    // The deflection is linear in the drive: doubling the field leaves the optimum.
    let base = run_study(&reduced_pzt());
    let mut doubled = reduced_pzt();
    let s = doubled.file.pzt_sizing.as_mut().expect("spec");
    s.field_v_per_um *= 2.0;
    s.voltage_v *= 2.0;
    let doubled = run_study(&doubled);
    for id in ["pzt.optimal_thickness_um", "pzt.optimal_radius_mm"] {
        let (a, b) = (quantity_value(&base, id), quantity_value(&doubled, id));
        assert!((a - b).abs() <= 1e-6 * a, "{id}: {a} vs {b}");
    }
}

#[test]
fn pzt_rejects_a_radius_range_reaching_the_clamp() {
    let text = std::fs::read_to_string(experiment_path("pzt_sizing.toml")).expect("read");
    let bad = text.replace(
        "radius_mm = { from = 1.0, to = 12.6, points = 59 }",
        "radius_mm = { from = 1.0, to = 12.7, points = 59 }",
    );
    assert_ne!(bad, text, "the test must edit the radius range");
    let err = experiment::parse(&bad, Path::new("bad.toml")).expect_err("must be rejected");
    let msg = err.to_string();
    assert!(msg.contains("pzt_sizing.radius_mm.to"), "{msg}");
}

#[test]
fn demands_reproduce_the_paper_and_scale_with_wall_units() {
    let exp = load_experiment("demands.toml");
    let out = run_study(&exp);
    for q in &out.quantities {
        if let Some(pass) = q.pass {
            assert!(
                pass,
                "{} = {} misses the paper's {:?}",
                q.id, q.value, q.paper
            );
        }
    }
    let s = exp.file.demands.as_ref().expect("[demands]");
    let nu = s.kinematic_viscosity_mm2_per_s * 1e-6;
    let v = s.friction_velocity;
    let wall = nu / v;
    let close = |id: &str, expected: f64| {
        let got = quantity_value(&out, id);
        assert!(
            (got - expected).abs() <= 1e-12 * expected.abs(),
            "{id}: {got} vs {expected}"
        );
    };
    close("demands.wall_unit_um", wall * 1e6);
    close("demands.streak_spacing_um", 100.0 * wall * 1e6);
    close("demands.max_orifice_diameter_um", 40.0 * wall * 1e6);
    let period = 2.0 * PI * nu / (0.04 * v * v);
    close("demands.burst_period_us", period * 1e6);
    close("demands.burst_period_cyclic_us", nu / (0.04 * v * v) * 1e6);
    let devices = 1.0 / (100.0 * wall * 1000.0 * wall);
    close("demands.devices_per_m2", devices);
    close("demands.actuations_per_s_per_m2", devices / (10.0 * period));
    close("demands.knudsen_at_10um", 0.065 / 10.0);
    // The cyclic reading misses the paper's "approximately 25 µs" and "almost 20 billion".
    assert!(quantity_value(&out, "demands.burst_period_cyclic_us") < 5.0);
    assert!(quantity_value(&out, "demands.actuations_cyclic_per_s_per_m2") > 1e11);

    // Kn = λ/D on the figure: slope −1 on log-log.
    let kn = &out.figures[0].panels[0].series[0].points;
    for p in kn {
        assert!((p[1] - 0.065 / p[0]).abs() <= 1e-12 * p[1]);
    }
    // Halving v* doubles every length and quadruples every time.
    let mut slow = exp.clone();
    slow.file.demands.as_mut().expect("spec").friction_velocity = v / 2.0;
    let slow = run_study(&slow);
    for (id, factor) in [
        ("demands.max_orifice_diameter_um", 2.0),
        ("demands.streak_spacing_um", 2.0),
        ("demands.burst_period_us", 4.0),
        ("demands.devices_per_m2", 0.25),
    ] {
        let ratio = quantity_value(&slow, id) / quantity_value(&out, id);
        assert!((ratio - factor).abs() < 1e-12, "{id}: ratio {ratio}");
    }
}

#[test]
fn demands_reject_a_non_physical_flight() {
    let text = std::fs::read_to_string(experiment_path("demands.toml")).expect("read");
    let bad = text.replace("friction_velocity = 10.0", "friction_velocity = -10.0");
    assert_ne!(bad, text);
    let err = experiment::parse(&bad, Path::new("bad.toml")).expect_err("must be rejected");
    assert!(
        err.to_string().contains("demands.friction_velocity"),
        "{err}"
    );
}

#[test]
fn jet_response_peaks_sit_where_the_coupled_oscillators_put_them() {
    let mut exp = load_experiment("frequency_response.toml");
    let s = exp
        .file
        .frequency_response
        .as_mut()
        .expect("[frequency_response]");
    s.frequency_hz = RangeSpec {
        from: 400.0,
        to: 3000.0,
        points: 17,
        log: true,
    };
    s.periods = 4;
    s.peak_tolerance_hz = 2.0;
    let out = run_study(&exp);
    // The Crook cavity's thermal regime is the only warning (the paper's isothermal
    // assumption, flagged for every study of this device).
    assert!(
        out.warnings
            .iter()
            .all(|w| w.ends_with("[cavity_not_isothermal]")),
        "{:?}",
        out.warnings
    );
    let jet = quantity_value(&out, "jet_response.jet_peak_hz");
    let dia = quantity_value(&out, "jet_response.diaphragm_peak_hz");
    let f_n = quantity_value(&out, "jet_response.plate_eigenfrequency_hz");
    let f_h = quantity_value(&out, "jet_response.helmholtz_exact_hz");
    let f13 = quantity_value(&out, "jet_response.helmholtz_eq13_hz");
    let (lo, hi) = (
        quantity_value(&out, "jet_response.lumped_lower_hz"),
        quantity_value(&out, "jet_response.lumped_upper_hz"),
    );
    println!(
        "jet {jet} Hz, diaphragm {dia} Hz; f_n {f_n}, resonator {f_h} (Eq. 13 {f13}); lumped {lo}, {hi}"
    );
    // Level repulsion: the coupled modes lie outside both uncoupled frequencies.
    assert!(lo < f13.min(f_n) && hi > f13.max(f_n));
    assert!(jet < f_h && jet < f_n, "the jet peak is the lower mode");
    assert!(dia > f_n, "the diaphragm peak is the upper mode");
    // The lumped estimate places the two peaks to within 10 %.
    assert!((jet / lo - 1.0).abs() < 0.1 && (dia / hi - 1.0).abs() < 0.1);
    // The time-domain model approaches its linearisation.
    let lin = quantity_value(&out, "jet_response.linear_jet_peak_hz");
    assert!((jet / lin - 1.0).abs() < 0.02, "{jet} vs linear {lin}");
    // ... and its remaining difference is nonlinear: it shrinks with the drive.
    let full = quantity_value(&out, "jet_response.linearity_ratio");
    let tenth = quantity_value(&out, "jet_response.linearity_ratio_tenth_drive");
    assert!((tenth - 1.0).abs() < 0.01, "small-drive ratio {tenth}");
    assert!(
        (tenth - 1.0).abs() < (full - 1.0).abs(),
        "{tenth} vs {full}"
    );
}

#[test]
fn linearised_models_agree_with_the_time_domain_and_their_limits() {
    let device = Device::crook();
    let v = device.reference_voltage();
    let nodes = 20;
    // Low frequency: the cavity passes the diaphragm's volume on to the jet.
    let low = linear_response(&device, nodes, v, 30.0, Coupling::Coupled).unwrap();
    assert!((low.jet_velocity / low.diaphragm_velocity - 1.0).abs() < 0.01);
    assert!((resonator_gain(&device, 30.0).unwrap() - 1.0).abs() < 0.01);

    let f_hz = 1000.0;
    let settle = ResponseSettings {
        settle_time: 0.03,
        periods: 4,
    };
    let mut cfg = SimulationConfig::new(1.0 / (200.0 * 1400.0));
    cfg.diaphragm_nodes = nodes;
    // The plate in vacuum: Crank-Nicolson vs the frequency-domain solve.
    cfg.environment = Environment::Vacuum;
    let td = steady_response(&device, cfg, v, f_hz, settle, &|| false).unwrap();
    let fd = linear_response(&device, nodes, v, f_hz, Coupling::OneWay).unwrap();
    let area = PI * device.orifice.radius.powi(2);
    let rel = (td.volume_rate / area / fd.diaphragm_velocity - 1.0).abs();
    assert!(rel < 1e-3, "vacuum plate: {rel:e}");
    // Coupled: the full nonlinear model vs its linearisation, within a few percent.
    cfg.environment = Environment::Coupled;
    let td = steady_response(&device, cfg, v, f_hz, settle, &|| false).unwrap();
    let fd = linear_response(&device, nodes, v, f_hz, Coupling::Coupled).unwrap();
    let rel = (td.jet_velocity / fd.jet_velocity - 1.0).abs();
    println!(
        "coupled jet at {f_hz} Hz: time domain {} m/s, linear {} m/s",
        td.jet_velocity, fd.jet_velocity
    );
    assert!(rel < 0.03, "coupled jet: {rel:e}");
}
