//! Verification of the plate solver against closed forms (DESIGN.md §5):
//! uniform clamped plate (frequency, static pressure), the composite plate under
//! pressure and under the piezo moment (piecewise exact solution in
//! `microjet::closed_form::plate`, derivation in its module docs), full-coverage PZT,
//! and second-order convergence in Δr and Δt.

use microjet::closed_form::plate::{
    CompositeStatic, uniform_fundamental_hz, uniform_static_deflection,
};
use microjet::library::materials;
use microjet::model::laminate::{Laminate, Material, SectionProperties};
use microjet::model::modal::modal_analysis;
use microjet::model::plate::{Plate, PlateSpec, PlateStepper};

use crate::support::assert_second_order;

const BRASS: Material = Material {
    youngs_modulus: 110e9,
    poisson_ratio: 0.35,
    density: 8520.0,
};
const PZT: Material = Material {
    youngs_modulus: 63e9,
    poisson_ratio: 0.3,
    density: 7600.0,
};
const RD: f64 = 12.7e-3;
const RP: f64 = 11e-3;

/// A composite plate: materials, thicknesses, radii and |d31|.
struct Layers {
    diaphragm: Material,
    diaphragm_thickness: f64,
    piezo: Material,
    piezo_thickness: f64,
    radius: f64,
    piezo_radius: f64,
    d31: f64,
}

/// The Crook device's plate (the paper's numbers).
const CROOK: Layers = Layers {
    diaphragm: BRASS,
    diaphragm_thickness: 0.1e-3,
    piezo: PZT,
    piezo_thickness: 0.1e-3,
    radius: RD,
    piezo_radius: RP,
    d31: 171e-12,
};

impl Layers {
    fn laminate(&self) -> Laminate {
        Laminate {
            diaphragm: self.diaphragm,
            diaphragm_thickness: self.diaphragm_thickness,
            piezo: self.piezo,
            piezo_thickness: self.piezo_thickness,
        }
    }

    fn spec(&self, n: usize, piezo_radius: f64) -> PlateSpec {
        PlateSpec {
            radius: self.radius,
            piezo_radius,
            inner: self.laminate().section(),
            outer: SectionProperties::homogeneous(&self.diaphragm, self.diaphragm_thickness),
            damping: 0.0,
            moment_per_volt: self.laminate().moment_per_volt(self.d31),
            n_nodes: n,
        }
    }
}

fn laminate() -> Laminate {
    CROOK.laminate()
}

fn spec(n: usize, piezo_radius: f64) -> PlateSpec {
    CROOK.spec(n, piezo_radius)
}

/// Relative errors of mode 1 of the bare diaphragm against 10.2158/(2πR²)·√(D/ρt).
fn uniform_frequency_errors(layers: &Layers) -> Vec<f64> {
    let (m, t) = (layers.diaphragm, layers.diaphragm_thickness);
    let exact = uniform_fundamental_hz(layers.radius, m.flexural_rigidity(t), m.density * t);
    let mut errors = vec![];
    for n in [21, 41, 81, 161] {
        let plate = Plate::new(layers.spec(n, 0.0)).unwrap();
        let f = modal_analysis(&plate, 1)
            .unwrap()
            .fundamental()
            .frequency_hz;
        errors.push((f - exact).abs() / exact);
    }
    errors
}

#[test]
fn uniform_plate_fundamental_frequency_converges_at_second_order() {
    let errors = uniform_frequency_errors(&CROOK);
    // 10.2158 carries six significant digits: the comparison is meaningful to ~1e-6.
    assert!(errors[2] < 1e-3, "N=81 error {}", errors[2]);
    assert_second_order("uniform f1", &errors[..3]);
}

#[test]
fn uniform_plate_static_pressure_matches_closed_form() {
    let d = BRASS.flexural_rigidity(0.1e-3);
    let q = 100.0;
    let mut errors = vec![];
    for n in [21, 41, 81, 161] {
        let plate = Plate::new(spec(n, 0.0)).unwrap();
        let w = plate.static_deflection(q, 0.0).unwrap();
        let r = &plate.grid().nodes;
        let max_err = w
            .iter()
            .zip(r)
            .map(|(w, r)| (w - uniform_static_deflection(RD, d, q, *r)).abs())
            .fold(0.0, f64::max);
        errors.push(max_err / uniform_static_deflection(RD, d, q, 0.0));
    }
    assert!(errors[2] < 1e-3, "N=81 error {}", errors[2]);
    assert_second_order("uniform static", &errors);
}

fn composite_errors(pressure: f64, voltage: f64) -> (Vec<f64>, Vec<f64>) {
    composite_errors_of(&CROOK, pressure, voltage)
}

fn composite_errors_of(layers: &Layers, pressure: f64, voltage: f64) -> (Vec<f64>, Vec<f64>) {
    let (rd, rp) = (layers.radius, layers.piezo_radius);
    let s = layers.spec(81, rp);
    let moment = s.moment_per_volt * voltage;
    let exact = CompositeStatic::new(rd, rp, s.inner, s.outer, pressure, moment);
    let w0 = exact.deflection(0.0);
    let mut centre = vec![];
    let mut profile = vec![];
    for n in [21, 41, 81, 161, 321] {
        let plate = Plate::new(layers.spec(n, rp)).unwrap();
        let w = plate.static_deflection(pressure, voltage).unwrap();
        let r = &plate.grid().nodes;
        centre.push((w[0] - w0).abs() / w0.abs());
        let max_err = w
            .iter()
            .zip(r)
            .map(|(w, r)| (w - exact.deflection(*r)).abs())
            .fold(0.0, f64::max);
        profile.push(max_err / w0.abs());
        let vol_err =
            (plate.swept_volume(&w) - exact.swept_volume()).abs() / exact.swept_volume().abs();
        println!(
            "N={n}: swept-volume error {vol_err:e}, centre {:e}, max {:e}",
            centre.last().unwrap(),
            profile.last().unwrap()
        );
        // The swept volume converges at second order too, with a larger constant from
        // the interface cell: 0.10 % at N = 81, 0.03 % at N = 161 under pressure.
        let vol_tol = if n >= 161 { 1e-3 } else { 1.5e-3 };
        assert!(
            n < 81 || vol_err < vol_tol,
            "swept volume error {vol_err} at N={n}"
        );
    }
    (centre, profile)
}

#[test]
fn composite_plate_under_pressure_matches_piecewise_closed_form() {
    let (centre, profile) = composite_errors(100.0, 0.0);
    assert!(profile[2] < 1e-3, "N=81 error {}", profile[2]);
    assert_second_order("composite pressure, centre", &centre[1..]);
    assert_second_order("composite pressure, max", &profile[1..]);
}

#[test]
fn composite_plate_under_piezo_moment_matches_piecewise_closed_form() {
    let (centre, profile) = composite_errors(0.0, 10.0);
    assert!(profile[2] < 1e-3, "N=81 error {}", profile[2]);
    assert_second_order("composite piezo, centre", &centre[1..]);
    assert_second_order("composite piezo, max", &profile[1..]);
}

/// A non-paper plate from the material library: a 25 mm stainless-steel 304 diaphragm
/// with a thicker PZT-5H disk over 72 % of its radius (a test geometry, not a device
/// claim); the stiffness ratio E_p/E_d = 0.31 and t_p/t_d = 2 differ from the
/// paper's 0.57 and 1, so the neutral surface sits on the PZT side.
fn stainless_pzt5h() -> Layers {
    let diaphragm = materials::material("stainless_steel_304").unwrap().material;
    let (piezo, properties) = materials::piezoceramic("pzt_5h").unwrap();
    Layers {
        diaphragm,
        diaphragm_thickness: 0.1e-3,
        piezo,
        piezo_thickness: 0.2e-3,
        radius: 12.5e-3,
        piezo_radius: 9e-3,
        d31: properties.d31,
    }
}

#[test]
fn stainless_pzt5h_plate_matches_uniform_frequency_constant() {
    let errors = uniform_frequency_errors(&stainless_pzt5h());
    assert!(errors[2] < 1e-3, "N=81 error {}", errors[2]);
    assert_second_order("stainless uniform f1", &errors[..3]);
}

#[test]
fn stainless_pzt5h_plate_under_pressure_matches_piecewise_closed_form() {
    let (centre, profile) = composite_errors_of(&stainless_pzt5h(), 100.0, 0.0);
    assert!(profile[2] < 1e-3, "N=81 error {}", profile[2]);
    assert_second_order("stainless/PZT-5H pressure, centre", &centre[1..]);
    assert_second_order("stainless/PZT-5H pressure, max", &profile[1..]);
}

#[test]
fn stainless_pzt5h_plate_under_piezo_moment_matches_piecewise_closed_form() {
    let layers = stainless_pzt5h();
    assert!(
        layers.laminate().neutral_surface() < 0.0,
        "neutral surface in the PZT"
    );
    let (centre, profile) = composite_errors_of(&layers, 0.0, 10.0);
    assert!(profile[2] < 1e-3, "N=81 error {}", profile[2]);
    assert_second_order("stainless/PZT-5H piezo, centre", &centre[1..]);
    assert_second_order("stainless/PZT-5H piezo, max", &profile[1..]);
}

#[test]
fn positive_voltage_and_pressure_deflect_into_the_cavity() {
    let plate = Plate::new(spec(41, RP)).unwrap();
    let w = plate.static_deflection(0.0, 1.0).unwrap();
    assert!(w[0] > 0.0 && plate.swept_volume(&w) > 0.0);
    let w = plate.static_deflection(1.0, 0.0).unwrap();
    assert!(w[0] > 0.0);
}

#[test]
fn full_coverage_pzt_under_pure_moment_does_not_deflect() {
    let plate = Plate::new(spec(41, RD)).unwrap();
    let w = plate.static_deflection(0.0, 50.0).unwrap();
    assert!(w.iter().all(|w| *w == 0.0), "{w:?}");
    // ...while the same plate does carry pressure with the laminate's rigidity.
    let q = 10.0;
    let w = plate.static_deflection(q, 0.0).unwrap();
    let d = laminate().effective_rigidity();
    let exact = uniform_static_deflection(RD, d, q, 0.0);
    assert!((w[0] - exact).abs() / exact < 2e-3);
}

#[test]
fn crank_nicolson_is_second_order_in_time() {
    // Step pressure on the undamped and damped plate; reference: the same
    // semi-discrete system at a 16× smaller step.
    // The load rises smoothly over 0.3 ms so that only resolved modes are excited
    // (an abrupt step rings every mode of the grid, and CN's error for modes with
    // ωΔt ≫ 1 is not in its asymptotic regime).
    let ramp = 0.3e-3;
    let load = |t: f64| {
        100.0
            * if t < ramp {
                0.5 * (1.0 - (std::f64::consts::PI * t / ramp).cos())
            } else {
                1.0
            }
    };
    for damping in [0.0, 7000.0] {
        let mut s = spec(21, RP);
        s.damping = damping;
        let t_end = 0.8e-3;
        let run = |dt: f64| {
            let mut st = PlateStepper::new(Plate::new(s).unwrap(), dt).unwrap();
            let steps = (t_end / dt).round() as usize;
            for n in 0..steps {
                let t = n as f64 * dt;
                st.begin_step();
                st.commit(0.5 * (load(t) + load(t + dt)), 0.0);
            }
            st.deflection()[0]
        };
        let reference = run(1e-6 / 16.0);
        let errors: Vec<f64> = [4e-6, 2e-6, 1e-6]
            .iter()
            .map(|dt| (run(*dt) - reference).abs() / reference.abs())
            .collect();
        assert_second_order(&format!("CN step response, d = {damping}"), &errors);
    }
}

#[test]
fn invalid_plate_specs_name_the_parameter() {
    let mut s = spec(21, RP);
    s.piezo_radius = 2.0 * RD;
    let e = Plate::new(s).unwrap_err().to_string();
    assert!(
        e.contains("piezo_radius") && e.contains("diaphragm_radius"),
        "{e}"
    );
    let mut s = spec(21, RP);
    s.radius = f64::NAN;
    assert!(
        Plate::new(s)
            .unwrap_err()
            .to_string()
            .contains("diaphragm_radius")
    );
    let s = spec(2, RP);
    assert!(
        Plate::new(s)
            .unwrap_err()
            .to_string()
            .contains("diaphragm_nodes")
    );
    let mut s = spec(21, RP);
    s.damping = -1.0;
    assert!(
        Plate::new(s)
            .unwrap_err()
            .to_string()
            .contains("structural_damping")
    );
    let s = spec(21, RP);
    assert!(
        PlateStepper::new(Plate::new(s).unwrap(), 0.0)
            .unwrap_err()
            .to_string()
            .contains("time_step")
    );
}
