//! The Fig. 5 (step response) and Fig. 6 (Helmholtz threshold) studies, run from their
//! experiment files (Fig. 6 on a reduced grid), and the exact linear resonator's
//! threshold they are compared with.

use microjet::closed_form::helmholtz::{oscillating_root, threshold_radius};
use microjet::complex::Complex;
use microjet::experiment::spec::RangeSpec;
use microjet::experiment::{self, NoProgress, StudyOutput};
use microjet::model::device::Device;
use microjet::theory;
use std::path::Path;

use crate::support::{experiment_path, load_experiment, quantity_value};

#[test]
fn exact_resonator_threshold_is_a_fixed_fraction_of_eq20_and_bounds_the_oscillating_root() {
    for g in [1e-6, 625e-6] {
        let d = Device::pressure_jump_undamped(g, 10.0 * g).unwrap();
        let (air, l, v) = (d.air, d.orifice.length, d.cavity_volume());
        let eq20 = theory::helmholtz_threshold_radius(&air, l, v).unwrap();
        let exact = threshold_radius(&air, l, v).unwrap();
        let ratio = exact / eq20;
        println!("g = {g:e}: exact {exact:e} m, Eq. 20 {eq20:e} m, ratio {ratio:.6}");
        // min over x of −G(x)/x⁴ for the Womersley G is 1/11.7997 (x ≈ 1.7097) against
        // the parabola's 1/12: (11.7997/12)^(1/6) = 0.997199.
        assert!((ratio - 0.997199).abs() < 2e-6, "ratio {ratio}");

        // The oscillating root, followed from well above the threshold downwards, loses
        // its frequency at the threshold: α → 0 just above it, gone just below.
        let eq21 = theory::damped_helmholtz_oscillation(&air, 1.1 * exact, l, v)
            .unwrap()
            .unwrap();
        let mut guess = Complex::new(-eq21.decay_rate, eq21.angular_frequency);
        let mut last_oscillating = f64::NAN;
        let mut alphas = vec![];
        for k in 0..=300 {
            let r = exact * (1.1 - 0.2 * k as f64 / 300.0);
            match oscillating_root(&air, r, l, v, guess) {
                Some(s) if s.im > 1e-6 * s.abs() => {
                    alphas.push(s.im);
                    last_oscillating = r;
                    guess = s;
                }
                _ => break,
            }
        }
        assert!(
            alphas.windows(2).all(|w| w[1] < w[0]),
            "α decreases towards the threshold"
        );
        let gap = last_oscillating / exact - 1.0;
        println!("  last oscillating root at {:.5} × threshold", 1.0 + gap);
        assert!(
            (-1e-9..2e-3).contains(&gap),
            "oscillating root ends at {gap:+e} from the threshold"
        );
    }
}

#[test]
fn fig5_step_response_reproduces_the_papers_observations() {
    let exp = load_experiment("fig5_step_response.toml");
    let out = experiment::run(&exp, &NoProgress).unwrap();
    let q = |name: &str| quantity_value(&out, &format!("fig5.{name}"));
    let tags = ["3_8", "5_8", "7_8", "9_8"];
    let peak: Vec<f64> = tags
        .iter()
        .map(|t| q(&format!("peak_velocity_ro_{t}um")))
        .collect();
    let width: Vec<f64> = tags
        .iter()
        .map(|t| q(&format!("puff_duration_us_ro_{t}um")))
        .collect();
    let min: Vec<f64> = tags
        .iter()
        .map(|t| q(&format!("min_velocity_ro_{t}um")))
        .collect();
    let osc: Vec<f64> = tags
        .iter()
        .map(|t| q(&format!("oscillates_ro_{t}um")))
        .collect();
    println!("peaks {peak:?}\nwidths {width:?} µs\nminima {min:?}\noscillates {osc:?}");

    // A small orifice: the smallest peak and the longest puff (paper, Fig. 5a).
    assert!(peak[1..].iter().all(|&p| p > 1.5 * peak[0]));
    assert!(width[1..].iter().all(|&w| w < 0.5 * width[0]));
    // The puff of a viscous orifice lasts about its time constant (slow root of Eq. 17):
    // FWHM of a fast rise and an e^{−t/τ} decay is τ ln 2 plus the rise.
    let d = Device::pressure_jump_undamped(1e-6, 3.8e-6).unwrap();
    let tau = theory::puff_time_constant(&d.air, 3.8e-6, d.orifice.length, d.cavity_volume())
        .unwrap()
        .unwrap();
    let fwhm = width[0] * 1e-6;
    assert!(
        fwhm > tau * 2f64.ln() && fwhm < tau,
        "FWHM {fwhm:e} vs τ {tau:e}"
    );

    // Oscillation exactly above Eq. 20's threshold (5.87 µm at g = 1 µm), stronger the
    // larger the orifice (paper, Fig. 5d).
    let r20 = q("eq20_threshold_radius_um");
    assert!((r20 - 5.867).abs() < 0.005, "Eq. 20 at g = 1 µm: {r20}");
    for (r, o) in [3.8, 5.8, 7.8, 9.8].iter().zip(&osc) {
        assert_eq!(*o == 1.0, *r > r20, "R_o = {r} µm");
    }
    assert!(min[0] >= 0.0 && min[1] >= 0.0);
    assert!(min[3] < min[2] && min[2] < 0.0);
    assert!(-min[3] / peak[3] > 0.3, "strong inflow at 9.8 µm");
    assert_eq!(q("smallest_oscillating_radius_um"), 7.8);

    // The free oscillation after the puff is the exact linear resonator's (the diaphragm
    // has settled and its compliance is 0.2 % of the gas's); Eq. 21 misses its decay.
    let air = d.air;
    let (l, v) = (d.orifice.length, d.cavity_volume());
    let eq21 = theory::damped_helmholtz_oscillation(&air, 9.8e-6, l, v)
        .unwrap()
        .unwrap();
    let exact = oscillating_root(
        &air,
        9.8e-6,
        l,
        v,
        Complex::new(-eq21.decay_rate, eq21.angular_frequency),
    )
    .unwrap();
    let f_sim = q("oscillation_frequency_khz_ro_9_8um") * 2e3 * std::f64::consts::PI;
    let l_sim = q("oscillation_decay_per_ms_ro_9_8um") * 1e3;
    assert!(
        (f_sim / exact.im - 1.0).abs() < 5e-3,
        "α {f_sim} vs {}",
        exact.im
    );
    assert!(
        (l_sim / -exact.re - 1.0).abs() < 1e-2,
        "λ {l_sim} vs {}",
        -exact.re
    );
    assert!((eq21.decay_rate / -exact.re - 1.0).abs() > 0.1);

    // The figure: four panels on a 2×2 grid, each an evenly sampled u(t) of at most
    // max_points points starting at rest.
    let fig = &out.figures[0];
    assert_eq!(fig.panels.len(), 4);
    assert_eq!(fig.effective_layout(), (2, 2));
    let max_points = exp.file.step_response.as_ref().unwrap().max_points;
    for p in &fig.panels {
        let pts = &p.series[0].points;
        assert!(pts.len() <= max_points && pts.len() > max_points / 2);
        assert_eq!(pts[0], [0.0, 0.0]);
        let dt = pts[1][0] - pts[0][0];
        assert!(
            pts.windows(2)
                .all(|w| ((w[1][0] - w[0][0]) / dt - 1.0).abs() < 1e-6)
        );
    }
}

/// Fig. 6 on a reduced grid: the coarse sweep brackets, bisection does the rest.
fn reduced_fig6() -> StudyOutput {
    let mut exp = load_experiment("fig6_helmholtz_threshold.toml");
    exp.file.grid.steps_per_period = 50;
    let s = exp.file.helmholtz_threshold.as_mut().unwrap();
    s.orifice_radius_um = RangeSpec {
        from: 400.0,
        to: 480.0,
        points: 5,
        log: false,
    };
    s.zoom_radius_um = None;
    s.sensitivity_criteria = vec![1e-3];
    s.sensitivity_helmholtz_periods = vec![];
    s.sensitivity_steps_per_period = vec![];
    s.bisection_tolerance_um = 0.1;
    assert_eq!(s.criterion, 1e-5, "the test's bounds assume the file's ε");
    experiment::run(&exp, &NoProgress).unwrap()
}

#[test]
fn fig6_threshold_is_bisected_and_separated_into_its_causes() {
    let out = reduced_fig6();
    let q = |name: &str| quantity_value(&out, &format!("fig6.{name}"));
    let (head, rigid, eq20, exact, eq17, coarse) = (
        q("helmholtz_threshold_um"),
        q("rigid_threshold_um"),
        q("eq20_threshold_um"),
        q("exact_linear_threshold_um"),
        q("eq17_criterion_threshold_um"),
        q("threshold_eps_1e_3_um"),
    );
    println!(
        "headline {head}, rigid {rigid}, Eq. 20 {eq20}, exact {exact}, Eq. 17 + ε {eq17}, ε = 1e-3: {coarse}"
    );
    assert!((eq20 - 428.91).abs() < 0.05);
    // Bisection, not the 20 µm grid: the thresholds are off the grid points.
    for r in [head, rigid, coarse] {
        assert!(
            ((r - 400.0) / 20.0 - ((r - 400.0) / 20.0).round()).abs() > 0.01,
            "{r} on the grid"
        );
    }
    // A finite ε needs a finite damping deficit: every threshold lies above the ε → 0
    // threshold of the same physics, and a larger ε lies further above.
    assert!(head > exact && rigid > exact);
    assert!(coarse > head + 5.0);
    // The rigid simulation is Eq. 17 + ε moved by the profile effect (exact − Eq. 20 =
    // −1.2 µm), within the model's other small differences.
    assert!(
        (rigid - eq17 - (exact - eq20)).abs() < 0.3,
        "rigid {rigid} vs Eq. 17 + ε {eq17}"
    );
    // The compliant diaphragm enlarges the effective volume by ≈ 0.2 %: R ∝ V^(1/6)
    // moves the threshold up by ≈ 0.15 µm (bisection tolerance 0.1 µm).
    assert!(
        (head - rigid - 0.15).abs() < 0.15,
        "coupled − rigid {}",
        head - rigid
    );
    // The paper's 430 µm, within its two significant figures.
    assert!((head - 430.0).abs() <= 5.0);
    // Eq. 10's dip at the step is an inflow far larger than ε·Ū_max (≈ 2e-5 m/s here,
    // Ū_max ≈ 1.9 m/s) at every radius: the criterion must look after the peak only.
    let dip = q("step_dip_velocity");
    assert!(dip < -1e-4, "dip {dip}");
    let fig = &out.figures[0];
    assert_eq!(fig.panels.len(), 1, "no zoom sweep, no zoom panel");
}

#[test]
fn invalid_criteria_and_drives_are_rejected_with_their_fields() {
    let text = std::fs::read_to_string(experiment_path("fig6_helmholtz_threshold.toml")).unwrap();
    let bad = text
        .replace("criterion = 1e-5", "criterion = 1.5")
        .replace("waveform = \"step\"", "waveform = \"sine\"");
    let err = experiment::parse(&bad, Path::new("bad.toml"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("helmholtz_threshold.criterion"), "{err}");
    assert!(err.contains("drive.waveform"), "{err}");

    let text = std::fs::read_to_string(experiment_path("fig5_step_response.toml")).unwrap();
    let bad = text
        .replace("puff_level = 0.5", "puff_level = 0.0")
        .replace("max_points = 2000", "max_points = 3");
    let err = experiment::parse(&bad, Path::new("bad.toml"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("step_response.puff_level"), "{err}");
    assert!(err.contains("step_response.max_points"), "{err}");
}
