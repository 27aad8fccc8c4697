//! The `tolerance` study kind end to end, on files written here: the yield of a
//! requirement whose probability is known exactly (f₁ ∝ t of a uniform plate) within its
//! Wilson interval on Monte Carlo and Sobol designs; Sobol indices of outputs that depend
//! on one parameter only (exactly 0 for the other, ≈ 1 for it); the same seed giving the
//! same numbers; devices the model refuses counted as failures with their parameters;
//! the target search; cancellation. The engine's own checks (Ishigami, linear model,
//! coverage) are in `uq.rs`; the repository's two tolerance studies are snapshotted by
//! `snapshots.rs`.

use microjet::analysis::device_metrics::modal_metrics;
use microjet::experiment::spec::tolerance::MetricKey;
use microjet::experiment::studies::Study;
use microjet::experiment::studies::tolerance::{TargetOutcome, Tolerance, ToleranceResult};
use microjet::experiment::{self, CancelFlag, Context, Experiment, NoProgress, StudyError};
use microjet::model::device::Device;
use std::sync::atomic::AtomicBool;

/// Φ⁻¹(0.2): the thickness t₀(1 + 0.05 Φ⁻¹(0.2)) leaves 80 % of a 5 % normal above it.
const Z_20: f64 = -0.841_621_233_572_914_3;

/// The Crook diaphragm without its PZT: a uniform brass plate, f₁ ∝ t exactly.
pub fn plate_file(method: &str, samples: usize, seed: u64, extra: &str) -> String {
    let mut bare = Device::crook();
    bare.piezo.radius = 0.0;
    let f1 = modal_metrics(&bare, 20).expect("plate").f1_hz;
    let f_min = f1 * (1.0 + 0.05 * Z_20);
    format!(
        r#"id = "plate_yield"
title = "yield of a uniform plate"
kind = "tolerance"

[device]
preset = "crook"
piezo_radius_mm = 0.0

[drive]
waveform = "step"
field_v_per_um = 0.2

[grid]
diaphragm_nodes = 20

[tolerance]
samples = {samples}
method = "{method}"
seed = {seed}
metrics = ["f1_hz", "helmholtz_margin"]
{extra}
[tolerance.parameters]
diaphragm_thickness_um = {{ distribution = "normal", relative_sigma = 0.05 }}
orifice_radius_um = {{ distribution = "uniform", half_width = 20.0 }}

[tolerance.requirements]
f1_hz = {{ at_least = {f_min:?} }}
"#
    )
}

/// Loads `text` as a file of a fresh folder (kept alive by the returned guard).
fn load_text(text: &str) -> (tempfile::TempDir, Experiment) {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("study.toml");
    std::fs::write(&path, text).expect("written");
    let exp = experiment::load(&path).unwrap_or_else(|e| panic!("{e}"));
    (dir, exp)
}

fn compute(exp: &Experiment) -> ToleranceResult {
    let ctx = Context {
        experiment: exp,
        progress: &NoProgress,
    };
    let spec = exp.file.tolerance.as_ref().expect("a tolerance table");
    Tolerance::compute(&ctx, spec).unwrap_or_else(|e| panic!("{e}"))
}

/// The sample column of the parameter of file key `key`.
fn column(r: &ToleranceResult, key: &str) -> usize {
    (r.parameters.iter().position(|p| p.key == key)).unwrap_or_else(|| panic!("no {key}"))
}

#[test]
fn the_yield_of_a_uniform_plate_is_its_exact_probability_within_the_interval() {
    for (method, n) in [("monte_carlo", 2000), ("sobol", 2048)] {
        let (_dir, exp) = load_text(&plate_file(method, n, 7, ""));
        let r = compute(&exp);
        let y = &r.yields.all;
        println!(
            "{method}: yield {} of {} = {:.4}, Wilson 95 % [{:.4}, {:.4}], exact 0.8",
            y.proportion.successes,
            y.proportion.trials,
            y.value(),
            y.wilson.lower,
            y.wilson.upper
        );
        assert!(
            y.wilson.lower <= 0.8 && 0.8 <= y.wilson.upper,
            "{method}: {y:?}"
        );
        assert!(
            y.wilson.upper - y.wilson.lower < 0.04,
            "{method}: too wide {y:?}"
        );
        // Each device passes exactly when its thickness is above t_min.
        let t_min = 100e-6 * (1.0 + 0.05 * Z_20);
        let j = column(&r, "diaphragm_thickness_um");
        let thick = r.samples.iter().filter(|s| s.inputs[j] >= t_min).count() as u64;
        assert!(
            y.proportion.successes.abs_diff(thick) <= 1,
            "{method}: {thick}"
        );
        assert_eq!(r.yields.failed_samples, 0);
    }
    // A stratified Sobol design is closer than Monte Carlo's ±1/√n: within 1 %.
    let (_dir, exp) = load_text(&plate_file("sobol", 2048, 7, ""));
    assert!((compute(&exp).yields.all.value() - 0.8).abs() < 0.01);
}

#[test]
fn indices_of_outputs_of_one_parameter_are_one_and_zero() {
    let indices = "[tolerance.indices]\nbase_samples = 256\n";
    let (_dir, exp) = load_text(&plate_file("sobol", 64, 3, indices));
    let r = compute(&exp);
    let (t_d, r_o) = (
        column(&r, "diaphragm_thickness_um"),
        column(&r, "orifice_radius_um"),
    );
    let ix = r.indices.as_ref().expect("indices");
    assert_eq!(ix.runs, 256 * 4);
    // f₁ depends on t_d alone, the Helmholtz margin (Eq. 20) on R_o alone (the cavity and
    // orifice length are not toleranced): the other parameter's estimators are sums of
    // exact zeros, f(A_B) − f(A) = 0 row by row.
    for (metric, own, other) in [
        (MetricKey::F1Hz, t_d, r_o),
        (MetricKey::HelmholtzMargin, r_o, t_d),
    ] {
        let s = ix.of(metric).expect("estimated");
        println!("{metric:?}: S = {:?}, S_T = {:?}", s.first_order, s.total);
        assert_eq!(s.total[other].value, 0.0, "{metric:?}");
        assert_eq!(s.first_order[other].value, 0.0, "{metric:?}");
        for e in [s.first_order[own], s.total[own]] {
            assert!((e.value - 1.0).abs() < 0.05, "{metric:?}: {e:?}");
            assert!(
                e.lower <= 1.0 + 1e-9 && 1.0 <= e.upper + 0.02,
                "{metric:?}: {e:?}"
            );
        }
    }
    // The yield depends on f₁ alone, so on t_d alone: it ranks first.
    assert_eq!(r.ranking.order[0], t_d);
}

#[test]
fn the_same_seed_gives_the_same_study_and_another_seed_another() {
    let run = |seed| {
        let (_dir, exp) = load_text(&plate_file("monte_carlo", 200, seed, ""));
        experiment::run(&exp, &NoProgress).expect("runs").quantities
    };
    let bits = |q: &[microjet::output::Quantity]| -> Vec<(String, u64)> {
        q.iter()
            .map(|q| (q.id.clone(), q.value.to_bits()))
            .collect()
    };
    let (a, b, c) = (run(11), run(11), run(12));
    assert_eq!(bits(&a), bits(&b));
    assert_ne!(bits(&a), bits(&c));
}

#[test]
fn devices_the_model_refuses_are_failures_listed_with_their_parameters() {
    // R_p uniform on [9, 13] mm of a 12.7 mm diaphragm: 7.5 % of the devices have a PZT
    // wider than the diaphragm, which the model refuses.
    let text = plate_file("monte_carlo", 400, 5, "").replace(
        "orifice_radius_um = { distribution = \"uniform\", half_width = 20.0 }",
        "piezo_radius_um = { distribution = \"uniform\", half_width = 2000.0 }",
    );
    let text = text.replace("piezo_radius_mm = 0.0", "piezo_radius_mm = 11.0");
    let (_dir, exp) = load_text(&text);
    let r = compute(&exp);
    let j = column(&r, "piezo_radius_um");
    let wide: Vec<usize> = (r.samples.iter())
        .filter(|s| s.inputs[j] > 12.7e-3)
        .map(|s| s.index)
        .collect();
    let failed: Vec<usize> = r.failures().map(|s| s.index).collect();
    assert_eq!(failed, wide);
    assert!((10..=50).contains(&failed.len()), "{}", failed.len());
    assert_eq!(r.yields.failed_samples as usize, failed.len());
    let out = experiment::run(&exp, &NoProgress).expect("runs");
    assert!(out.report.contains(&format!(
        "Failed devices of the yield sample: {}",
        failed.len()
    )));
    assert!(out.report.contains("piezo_radius"), "{}", out.report);
    assert!(
        out.warnings
            .iter()
            .any(|w| w.contains("could not be run by the model"))
    );
}

#[test]
fn the_target_search_finds_the_spread_that_reaches_the_yield() {
    // Yield 0.8 at σ = 5 %; with σ scaled by s the yield is Φ(0.8416/s) ≥ 0.9 for
    // s ≤ 0.8416/1.2816 = 0.657.
    let target = "[tolerance.target]\nyield = 0.9\nbisection_steps = 8\n";
    let (_dir, exp) = load_text(&plate_file("sobol", 1024, 2, target));
    let r = compute(&exp);
    let t = r.target.as_ref().expect("searched");
    assert_eq!(
        t.parameter,
        column(&r, "diaphragm_thickness_um"),
        "t_d dominates"
    );
    let TargetOutcome::Reached { scale, missed_at } = t.outcome else {
        panic!("{:?}", t.outcome)
    };
    println!("reached at s = {scale}, missed at {missed_at}; exact 0.657");
    assert!(
        scale <= 0.657 + 0.02 && missed_at >= 0.657 - 0.02,
        "{scale} {missed_at}"
    );
    assert!(missed_at - scale <= 1.0 / 256.0 + 1e-12);
}

#[test]
fn a_cancelled_study_stops_with_a_cancellation() {
    let (_dir, exp) = load_text(&plate_file("monte_carlo", 500, 1, ""));
    let flag = CancelFlag(AtomicBool::new(true));
    let e = experiment::run(&exp, &flag).expect_err("cancelled");
    assert!(matches!(e, StudyError::Cancelled(_)), "{e}");
}

/// A design nominal's steps are known only once the design is solved (the loader counts
/// none): a study of it over the limits is refused then, before any sample runs.
#[test]
fn a_design_nominal_over_the_limits_is_refused_before_its_samples_run() {
    let root = env!("CARGO_MANIFEST_DIR");
    let text = std::fs::read_to_string(format!("{root}/experiments/tolerance_flight.toml"))
        .expect("tolerance_flight.toml");
    let heavy = text.replace("steps_per_period = 100", "steps_per_period = 100000");
    assert_ne!(heavy, text, "the grid line moved: update the test");
    let (dir, _) = load_text(&text);
    std::fs::copy(
        format!("{root}/experiments/design_flight.toml"),
        dir.path().join("design_flight.toml"),
    )
    .expect("design file copied");
    let path = dir.path().join("heavy.toml");
    std::fs::write(&path, heavy).expect("written");
    let exp = experiment::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let e = experiment::run(&exp, &NoProgress).expect_err("refused");
    match &e {
        StudyError::Refused { message, .. } => {
            assert!(message.contains("steps"), "{message}")
        }
        other => panic!("not refused: {other}"),
    }
}
