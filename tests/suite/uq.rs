//! The tolerance engine (`microjet::uq`) against exact answers: Sobol indices of the
//! Ishigami function and of a linear model, their N^(−1/2) convergence, seeded
//! reproducibility, the yield of a requirement of known probability on a real plate, and
//! the per-sample metrics of the flight-scale design against the design study's check.

use crate::flight_device::flight_device;
use microjet::analysis::device_metrics::{Metric, device_metrics};
use microjet::closed_form::plate::uniform_fundamental_hz;
use microjet::experiment::NoProgress;
use microjet::model::device::Device;
use microjet::uq::distribution::{Distribution, PhysicalRange, Shape, Spread, Tolerance};
use microjet::uq::parameters::DeviceParameter;
use microjet::uq::requirement::{Bound, Requirement, yield_report};
use microjet::uq::runner::{evaluate, evaluate_devices, metric_column};
use microjet::uq::sampling::{SaltelliDesign, SampleMatrix, SamplingMethod, unit_samples};
use microjet::uq::sobol::{Bootstrap, SobolIndices, point_estimates, sobol_indices};
use microjet::uq::test_functions::{ishigami, ishigami_indices, linear_indices};
use std::f64::consts::PI;

fn uniform(half_width: f64) -> Tolerance {
    Tolerance {
        shape: Shape::Uniform,
        spread: Spread::Absolute(half_width),
        truncation: None,
    }
}

/// Outputs of `model` on the design's runs mapped through `distributions`.
fn outputs(
    design: &SaltelliDesign,
    distributions: &[Distribution],
    model: impl Fn(&[f64]) -> f64,
) -> Vec<Option<f64>> {
    let runs = design
        .runs()
        .to_parameters(distributions)
        .expect("one per column");
    runs.iter_rows().map(|x| Some(model(x))).collect()
}

fn ishigami_inputs() -> Vec<Distribution> {
    (0..3)
        .map(|i| {
            Distribution::new(
                &format!("x{}", i + 1),
                0.0,
                &uniform(PI),
                PhysicalRange::ANY,
            )
        })
        .collect::<Result<_, _>>()
        .expect("valid")
}

fn ishigami_run(method: SamplingMethod, n: usize, seed: u64) -> (SaltelliDesign, Vec<Option<f64>>) {
    let design = SaltelliDesign::new(method, n, 3, seed).expect("design");
    let y = outputs(&design, &ishigami_inputs(), |x| ishigami(x, 7.0, 0.1));
    (design, y)
}

fn print_indices(what: &str, idx: &SobolIndices, exact_s: &[f64], exact_st: &[f64]) {
    for i in 0..exact_s.len() {
        let (s, t) = (idx.first_order[i], idx.total[i]);
        println!(
            "{what}: S{} = {:.4} [{:.4}, {:.4}] (exact {:.4}); ST{} = {:.4} [{:.4}, {:.4}] (exact {:.4})",
            i + 1,
            s.value,
            s.lower,
            s.upper,
            exact_s[i],
            i + 1,
            t.value,
            t.lower,
            t.upper,
            exact_st[i]
        );
    }
}

/// The Ishigami outputs with the roles of A and B swapped: a deliberately wrong estimator
/// (S_i then estimates 1 − S_Ti, and S_Ti estimates 1 − S_i).
fn swap_a_and_b(y: &[Option<f64>], n: usize) -> Vec<Option<f64>> {
    let mut swapped = y.to_vec();
    swapped[..n].copy_from_slice(&y[n..2 * n]);
    swapped[n..2 * n].copy_from_slice(&y[..n]);
    swapped
}

fn all_estimates(idx: &SobolIndices) -> Vec<microjet::uq::sobol::IndexEstimate> {
    idx.first_order.iter().chain(&idx.total).copied().collect()
}

#[test]
fn ishigami_indices_lie_in_narrow_intervals_on_a_sobol_design() {
    let (exact_s, exact_st) = ishigami_indices(7.0, 0.1);
    let exact: Vec<f64> = exact_s.iter().chain(&exact_st).copied().collect();
    let n = 4096;
    let (design, y) = ishigami_run(SamplingMethod::Sobol, n, 1);
    let idx = sobol_indices(&design, &y, &Bootstrap::default()).expect("indices");
    print_indices("Ishigami Sobol N = 4096", &idx, &exact_s, &exact_st);
    assert_eq!(
        (idx.rows_used, idx.rows_dropped.len(), idx.level),
        (n, 0, 0.95)
    );
    for (e, x) in all_estimates(&idx).iter().zip(&exact) {
        assert!(e.covers(*x), "exact {x} outside {e:?}");
        assert!(e.width() < 0.1, "interval {e:?} wider than 0.1");
    }
    // The same test on the swapped estimator fails for every index.
    let wrong =
        sobol_indices(&design, &swap_a_and_b(&y, n), &Bootstrap::default()).expect("indices");
    for (e, x) in all_estimates(&wrong).iter().zip(&exact) {
        assert!(!e.covers(*x), "the wrong estimator's {e:?} covers {x}");
    }
}

#[test]
fn ishigami_intervals_cover_the_exact_indices_at_their_level_on_monte_carlo_designs() {
    // 100 independent Monte Carlo designs of N = 1024: a 95 % interval must cover the exact
    // index in about 95 of them (binomial sd 2.2); fewer than 88 would be a 3.2-sd shortfall.
    // With A and B swapped the same check fails for every index: they estimate 1 − S_Ti and
    // 1 − S_i, 0.13 or more away, and cover in well under half of the designs.
    let (exact_s, exact_st) = ishigami_indices(7.0, 0.1);
    let exact: Vec<f64> = exact_s.iter().chain(&exact_st).copied().collect();
    let (n, designs) = (1024, 100u64);
    let bootstrap = |seed| Bootstrap {
        resamples: 500,
        level: 0.95,
        seed,
    };
    let (mut covered, mut wrong_covered, mut width) = ([0u32; 6], [0u32; 6], [0.0; 6]);
    for r in 0..designs {
        let (design, y) = ishigami_run(SamplingMethod::MonteCarlo, n, 1000 + r);
        let idx = sobol_indices(&design, &y, &bootstrap(r)).expect("indices");
        let wrong = sobol_indices(&design, &swap_a_and_b(&y, n), &bootstrap(r)).expect("indices");
        for k in 0..6 {
            let (e, w) = (all_estimates(&idx)[k], all_estimates(&wrong)[k]);
            covered[k] += u32::from(e.covers(exact[k]));
            wrong_covered[k] += u32::from(w.covers(exact[k]));
            width[k] += e.width() / designs as f64;
        }
    }
    println!(
        "coverage of {designs} (S1..S3, ST1..ST3): {covered:?}, swapped estimator {wrong_covered:?}, mean widths {width:.3?}"
    );
    for k in 0..6 {
        assert!(
            covered[k] >= 88,
            "index {k}: covered in {} of {designs}",
            covered[k]
        );
        assert!(
            wrong_covered[k] < 50,
            "index {k}: the wrong estimator covered {} times",
            wrong_covered[k]
        );
        assert!(width[k] < 0.2, "index {k}: mean width {}", width[k]);
    }
}

#[test]
fn linear_model_indices_are_recovered_within_their_intervals() {
    // Y = Σ cᵢXᵢ with normal and uniform inputs: Sᵢ = S_Ti = cᵢ²σᵢ²/Σ.
    let c = [1.0, -2.0, 0.5, 3.0];
    let normal = |sigma| Tolerance {
        shape: Shape::Normal,
        spread: Spread::Absolute(sigma),
        truncation: None,
    };
    let tolerances = [normal(1.0), uniform(1.5), normal(2.0), uniform(0.2)];
    let variances = [1.0, 1.5 * 1.5 / 3.0, 4.0, 0.2 * 0.2 / 3.0];
    let inputs: Vec<Distribution> = tolerances
        .iter()
        .enumerate()
        .map(|(i, t)| Distribution::new(&format!("x{i}"), 10.0 * i as f64, t, PhysicalRange::ANY))
        .collect::<Result<_, _>>()
        .expect("valid");
    let exact = linear_indices(&c, &variances);
    let design = SaltelliDesign::new(SamplingMethod::MonteCarlo, 4096, 4, 2).expect("design");
    let y = outputs(&design, &inputs, |x| {
        x.iter().zip(&c).map(|(x, c)| c * x).sum()
    });
    let idx = sobol_indices(&design, &y, &Bootstrap::default()).expect("indices");
    print_indices("linear MC N = 4096", &idx, &exact, &exact);
    for (i, x) in exact.iter().enumerate() {
        for e in [idx.first_order[i], idx.total[i]] {
            assert!(e.covers(*x), "x{i}: exact {x} outside {e:?}");
            assert!(e.width() < 0.08, "x{i}: interval {e:?} wider than 0.08");
        }
    }
}

#[test]
fn sobol_index_errors_fall_like_n_to_the_minus_half() {
    let (exact_s, exact_st) = ishigami_indices(7.0, 0.1);
    let ns = [256usize, 1024, 4096, 16384];
    let replicates = 16;
    for method in [SamplingMethod::MonteCarlo, SamplingMethod::Sobol] {
        let mut rms = vec![];
        for &n in &ns {
            let mut ss = 0.0;
            for r in 0..replicates {
                let (design, y) = ishigami_run(method, n, 100 + r);
                let (s, st) = point_estimates(&design, &y).expect("estimates");
                for i in 0..3 {
                    ss += (s[i] - exact_s[i]).powi(2) + (st[i] - exact_st[i]).powi(2);
                }
            }
            rms.push((ss / (6 * replicates) as f64).sqrt());
        }
        let slope =
            (rms[ns.len() - 1] / rms[0]).ln() / (ns[ns.len() - 1] as f64 / ns[0] as f64).ln();
        let shown: Vec<String> = rms.iter().map(|e| format!("{e:.2e}")).collect();
        println!("{method:?}: N {ns:?}, RMS error {shown:?}, slope {slope:.3}");
        match method {
            // Monte Carlo: the central-limit rate.
            SamplingMethod::MonteCarlo => assert!((-0.65..=-0.4).contains(&slope), "slope {slope}"),
            // Scrambled Sobol: faster than N^(-1/2) on this smooth model.
            SamplingMethod::Sobol => assert!(slope < -0.7, "slope {slope}"),
        }
    }
}

#[test]
fn the_same_seed_gives_the_same_numbers_bit_for_bit() {
    let bits =
        |m: &SampleMatrix| -> Vec<u64> { m.iter_rows().flatten().map(|x| x.to_bits()).collect() };
    let mut shown = String::new();
    for method in [SamplingMethod::MonteCarlo, SamplingMethod::Sobol] {
        let a = unit_samples(method, 300, 5, 42).expect("design");
        let b = unit_samples(method, 300, 5, 42).expect("design");
        let c = unit_samples(method, 300, 5, 43).expect("design");
        assert_eq!(
            bits(&a),
            bits(&b),
            "{method:?}: same seed, different numbers"
        );
        assert!(
            bits(&a).iter().zip(bits(&c)).all(|(x, y)| *x != y),
            "{method:?}: seeds 42 and 43 share values"
        );
        shown += &format!("{method:?}, seed 42, rows 0..3:\n");
        for r in 0..3 {
            shown += &format!("{:?}\n", a.row(r));
        }
    }
    // Bootstrap intervals are seeded too.
    let (design, y) = ishigami_run(SamplingMethod::MonteCarlo, 256, 5);
    let once = sobol_indices(&design, &y, &Bootstrap::default()).expect("indices");
    let again = sobol_indices(&design, &y, &Bootstrap::default()).expect("indices");
    assert_eq!(once, again);
    let s1 = once.first_order[0];
    shown += &format!(
        "Ishigami MC N = 256 seed 5, S1 = {:?} [{:?}, {:?}]\n",
        s1.value, s1.lower, s1.upper
    );
    // The exact values pinned: a change of generator, conversion or crate version shows here.
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/snapshots"));
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| insta::assert_snapshot!("uq_seeded_samples", shown));
}

/// A uniform brass plate (the Crook diaphragm without its PZT).
fn bare_plate() -> Device {
    let mut d = Device::crook();
    d.piezo.radius = 0.0;
    d
}

#[test]
fn the_yield_of_a_frequency_requirement_on_a_uniform_plate_matches_its_exact_probability() {
    // f₁ ∝ t exactly for a uniform plate (D ∝ t³, mass ∝ t), on the discretised plate as in
    // the closed form, so f₁ >= f_min ⇔ t >= t_min = t₀ f_min/f₁(t₀) and the yield is
    // P(t >= t_min) of the (truncated) normal thickness.
    let nominal = bare_plate();
    let t0 = nominal.diaphragm.thickness;
    let p = DeviceParameter::DiaphragmThickness;
    let tolerance = Tolerance {
        shape: Shape::Normal,
        spread: Spread::Relative(0.05),
        truncation: None,
    };
    let thickness = p.distribution(&nominal, &tolerance).expect("valid");
    let t_min = thickness.quantile(0.2);
    let exact = 1.0 - thickness.cdf(t_min);
    assert!((exact - 0.8).abs() < 1e-12);

    let nodes = 20;
    let unit = unit_samples(SamplingMethod::MonteCarlo, 2000, 1, 11).expect("design");
    let samples = unit
        .to_parameters(std::slice::from_ref(&thickness))
        .expect("mapped");
    // The discretised plate, by modal analysis.
    let modal = evaluate_devices(&nominal, &[p], &samples, None, nodes, &NoProgress).expect("run");
    let f1 = |o: &Result<_, _>| -> f64 {
        o.as_ref()
            .map(|m: &microjet::analysis::device_metrics::DeviceMetrics| m.f1_hz)
            .expect("valid plate")
    };
    let f1_nominal = microjet::analysis::device_metrics::modal_metrics(&nominal, nodes)
        .expect("modal")
        .f1_hz;
    for (o, row) in modal.iter().zip(samples.iter_rows()).take(5) {
        let ratio = f1(o) / f1_nominal / (row[0] / t0);
        assert!((ratio - 1.0).abs() < 1e-9, "f1/t not constant: {ratio}");
    }
    let requirement =
        Requirement::new(Metric::F1, Bound::AtLeast(f1_nominal * t_min / t0)).unwrap();
    let modal_yield = yield_report(&[requirement], &modal).expect("yield");
    // The closed form of the same plate.
    let m = nominal.diaphragm.material;
    let closed = |t: f64| {
        uniform_fundamental_hz(
            nominal.diaphragm.radius,
            m.flexural_rigidity(t),
            m.density * t,
        )
    };
    let f1_closed_nominal = closed(t0);
    let closed_outcomes = evaluate(&samples, &NoProgress, |x| {
        let mut metrics = microjet::analysis::device_metrics::modal_metrics(&nominal, nodes)?;
        metrics.f1_hz = closed(x[0]);
        Ok::<_, microjet::error::ModelError>(metrics)
    })
    .expect("run");
    let closed_requirement =
        Requirement::new(Metric::F1, Bound::AtLeast(f1_closed_nominal * t_min / t0)).unwrap();
    let closed_yield = yield_report(&[closed_requirement], &closed_outcomes).expect("yield");
    for (what, y) in [("modal", &modal_yield), ("closed form", &closed_yield)] {
        let w = y.all.wilson(0.95).unwrap();
        let cp = y.all.clopper_pearson(0.95).unwrap();
        println!(
            "{what}: yield {}/{} = {:.4}, Wilson 95 % [{:.4}, {:.4}], Clopper-Pearson [{:.4}, {:.4}], exact {exact:.4}; f1(t0) = {:.1} Hz",
            y.all.successes,
            y.all.trials,
            y.all.fraction(),
            w.lower,
            w.upper,
            cp.lower,
            cp.upper,
            if what == "modal" {
                f1_nominal
            } else {
                f1_closed_nominal
            }
        );
        assert!(
            w.covers(exact) && cp.covers(exact),
            "{what}: exact {exact} outside {w:?} / {cp:?}"
        );
        assert!(w.upper - w.lower < 0.04, "{what}: interval too wide {w:?}");
        assert_eq!(y.failed_samples, 0);
    }
    // Both count the same samples: each passes exactly when t >= t_min.
    assert_eq!(modal_yield.all.successes, closed_yield.all.successes);
    let by_thickness = samples.iter_rows().filter(|r| r[0] >= t_min).count() as u64;
    assert_eq!(modal_yield.all.successes, by_thickness);
}

#[test]
fn per_sample_metrics_of_the_flight_design_are_the_design_studys_numbers() {
    // figures/results.json: design.flight.simulated_peak_m_s, …_min_after_peak_ratio,
    // …_puff_duration_us, mode1_frequency_khz, damping_ratio.
    let (device, run) = flight_device();
    let m = device_metrics(&device, &run).expect("stable");
    let puff = m.puff.expect("simulated");
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    println!("{m:?}");
    assert!(rel(puff.peak_jet_velocity, 3.4075792826775406) < 1e-6);
    assert!(
        rel(
            puff.min_jet_velocity_after_peak / puff.peak_jet_velocity,
            0.0025686540000110967
        ) < 1e-4
    );
    assert!(rel(puff.puff_duration.expect("crossed"), 2.135240866411626e-6) < 1e-6);
    assert!(rel(m.f1_hz, 424.4131814682482e3) < 1e-9);
    assert!(rel(m.damping_ratio, 0.9999999985292172) < 1e-9);
    // R_o is Eq. 20's radius (critically damped): the margin is ζ^(1/3).
    let margin = Metric::HelmholtzMargin.value(&m).expect("cheap metric");
    assert!(rel(margin, m.damping_ratio.cbrt()) < 1e-12);
}

#[test]
fn a_diverging_sample_is_kept_as_a_failure_with_its_parameters() {
    // A 1 nm cavity: the diaphragm's 14 nm deflection closes it and the run stops with a
    // non-physical cavity; a cavity height of 0 is not a device. Both come back in place,
    // with their inputs, between good samples.
    let (device, run) = flight_device();
    let heights = vec![2e-6, 1e-9, 0.0, 2.1e-6];
    let samples = SampleMatrix::from_rows(1, heights.clone()).unwrap();
    let p = [DeviceParameter::CavityHeight];
    let out = evaluate_devices(&device, &p, &samples, Some(&run), 20, &NoProgress)
        .expect("not cancelled");
    for o in &out {
        println!(
            "{}",
            o.as_ref()
                .map(|_| "ok".to_string())
                .unwrap_or_else(|f| f.to_string())
        );
    }
    assert!(out[0].is_ok() && out[3].is_ok());
    let diverged = out[1].as_ref().expect_err("diverges");
    assert_eq!(
        (diverged.index, diverged.inputs.as_slice()),
        (1, &heights[1..2])
    );
    assert!(
        matches!(diverged.error, microjet::error::ModelError::Diverged { .. }),
        "{diverged}"
    );
    let invalid = out[2].as_ref().expect_err("invalid");
    assert!(invalid.to_string().contains("cavity_height"), "{invalid}");
    let requirement = Requirement::new(Metric::PeakJetVelocity, Bound::AtLeast(1.0)).unwrap();
    let y = yield_report(&[requirement], &out).expect("yield");
    assert_eq!((y.all.successes, y.all.trials, y.failed_samples), (2, 4, 2));
    let peaks = metric_column(&out, Metric::PeakJetVelocity);
    assert!(peaks[0].is_some() && peaks[1].is_none() && peaks[2].is_none() && peaks[3].is_some());
}
