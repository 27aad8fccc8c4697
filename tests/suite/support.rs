//! What the test modules share: the repository's experiment files (path, load, run,
//! read a quantity), the observed order of convergence, and, for the viewer and
//! recording tests, Fig. 2 on a reduced grid (a real run) and a hand-made study of
//! another kind whose results are written by hand, so that the sinks are tested on
//! shapes (time axes, log axes, several panels, bands) the Fig. 2 study does not have.
#![allow(dead_code)]

use microjet::experiment::{self, Experiment, NoProgress, StudyOutput};
use microjet::figure::{Axis, Figure, Marker, Panel, Series, SeriesStyle};
use microjet::output::{Quantity, ResultsFile, StudyRecord};
use microjet::pipeline;
use std::path::{Path, PathBuf};

/// A file of the repository's `experiments/`.
pub fn experiment_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("experiments")
        .join(name)
}

/// A repository experiment, loaded; a load error fails the test with its message.
pub fn load_experiment(name: &str) -> Experiment {
    experiment::load(&experiment_path(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// `design_pareto.toml` with its two sweeps cut to `(from, to, points)`: the response time
/// in burst periods (log-spaced) and ζ_min (linear), for tests that run a short front.
pub fn short_pareto(
    response_time: (f64, f64, usize),
    min_damping_ratio: (f64, f64, usize),
) -> Experiment {
    use microjet::experiment::spec::RangeSpec;
    let mut exp = load_experiment("design_pareto.toml");
    let p = exp
        .file
        .design
        .as_mut()
        .and_then(|d| d.pareto.as_mut())
        .expect("design_pareto.toml has a [design.pareto] table");
    let range = |(from, to, points): (f64, f64, usize), log| RangeSpec {
        from,
        to,
        points,
        log,
    };
    p.response_time_burst_periods = range(response_time, true);
    p.min_damping_ratio = range(min_damping_ratio, false);
    exp
}

/// A study run without progress reporting; an error fails the test, naming the study.
pub fn run_study(exp: &Experiment) -> StudyOutput {
    experiment::run(exp, &NoProgress).unwrap_or_else(|e| panic!("{}: {e}", exp.file.id))
}

/// The value of the quantity `id` in a study's output.
pub fn quantity_value(out: &StudyOutput, id: &str) -> f64 {
    out.quantities
        .iter()
        .find(|q| q.id == id)
        .unwrap_or_else(|| panic!("no quantity {id}"))
        .value
}

/// The files with extension `ext` in the repository folder `folder` (a corpus of bad
/// inputs), sorted by name.
pub fn corpus_files(folder: &str, ext: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(folder);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{folder}: {e}"))
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == ext))
        .collect();
    files.sort();
    files
}

/// Observed orders of convergence from errors at successive halvings of the step.
pub fn observed_orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect()
}

/// Prints the errors and their observed orders, and asserts each order is ≈ 2.
pub fn assert_second_order(what: &str, errors: &[f64]) {
    let p = observed_orders(errors);
    println!("{what}: errors {errors:?}, observed orders {p:.3?}");
    for o in &p {
        assert!(
            (1.8..=2.3).contains(o),
            "{what}: observed order {o} not ≈ 2 ({errors:?})"
        );
    }
}

/// Fig. 2's experiment file with a grid small enough for a test in the dev profile.
pub fn fig2_text(diaphragm_nodes: usize, points: usize) -> String {
    let mut exp = load_experiment("fig2_resonance.toml");
    exp.file.grid.diaphragm_nodes = diaphragm_nodes;
    let spec = exp.file.resonance.as_mut().expect("resonance table");
    spec.sweep_hz.points = points;
    toml::to_string(&exp.file).expect("serialise")
}

/// A hand-made study of kind `step_response` (its results are made by hand, not by running it).
pub const HAND_TOML: &str = r#"
id = "hand"
title = "Hand-made step study"
kind = "step_response"
order = 50
description = "A study whose results are written by the test, to exercise time axes, log axes and bands."

[device]
preset = "pressure_jump"
g_um = 1.0

[drive]
waveform = "step"
field_v_per_um = 0.2

[step_response]
orifice_radii_um = [3.8, 9.8]
duration_us = 40.0
puff_time_constants = 5.0
helmholtz_periods = 4.0
criterion = 1e-5
puff_level = 0.5
max_points = 2000

[[reference]]
id = "hand.peak_velocity_m_per_s"
paper = 10.0
tolerance = 1.0
note = "made up"

[[reference]]
id = "hand.threshold_um"
paper = 430.0
tolerance = 5.0
"#;

/// The hand-made study's output: a time panel, a log-log sweep panel with a band.
pub fn hand_output() -> StudyOutput {
    let time: Vec<[f64; 2]> = (0..=40)
        .map(|i| {
            let t = i as f64;
            [t, 10.0 * (1.0 - (-t / 5.0).exp()) * (-t / 20.0).exp()]
        })
        .collect();
    let sweep: Vec<[f64; 2]> = [0.1, 0.2, 0.5, 1.0, 2.0]
        .iter()
        .map(|&r| [r, 3.0 * r / (1.0 + r * r)])
        .collect();
    let figure = Figure::grid(
        "hand",
        "Hand-made step study",
        (1, 2),
        vec![
            Panel::new(
                "a) R_o = 3.8 µm",
                Axis::linear("time t (µs)"),
                Axis::linear("mean jet velocity Ū (m/s)"),
            )
            .with_series(Series::line("Ū (numerical)", time))
            .with_marker(Marker::hline(0.0, "zero velocity")),
            Panel::new(
                "b) peak vs radius",
                Axis::log("orifice radius R_o (mm)"),
                Axis::log("peak velocity Ū_max (m/s)"),
            )
            .with_series(Series::new(
                "peak (numerical)",
                sweep,
                SeriesStyle::LineMarkers,
            ))
            .with_marker(Marker::vband_around(0.5, 0.05, "experiment 0.5 ± 0.05 mm"))
            .with_marker(Marker::vline(0.51, "paper 0.51 mm")),
        ],
    );
    StudyOutput {
        figures: vec![figure],
        quantities: vec![
            Quantity::new("hand.peak_velocity_m_per_s", 10.4, "m/s")
                .compared_with(10.0, 1.0, "made up"),
            Quantity::new("hand.threshold_um", 400.0, "µm").compared_with(430.0, 5.0, ""),
            Quantity::new("hand.rise_time_us", 5.0, "µs"),
        ],
        report: "Hand-made report.".into(),
        warnings: vec!["a hand-made warning".into()],
        exports: vec![],
    }
}

/// A project folder: `experiments/` with the given files, and (when `results`)
/// `figures/` with what reproduce would have written for each.
pub struct Project {
    pub dir: tempfile::TempDir,
}

impl Project {
    pub fn experiments(&self) -> PathBuf {
        self.dir.path().join("experiments")
    }
    pub fn figures(&self) -> PathBuf {
        self.dir.path().join("figures")
    }
    pub fn exports(&self) -> PathBuf {
        self.dir.path().join("exports")
    }
}

/// Fig. 2 (reduced) and the hand-made study; results written when `results`.
pub fn project(results: bool) -> (Project, Vec<(Experiment, StudyOutput)>) {
    let dir = tempfile::tempdir().expect("temp dir");
    let p = Project { dir };
    std::fs::create_dir_all(p.experiments()).expect("mkdir");
    let fig2_path = p.experiments().join("fig2_resonance.toml");
    std::fs::write(&fig2_path, fig2_text(20, 7)).expect("write fig2");
    let hand_path = p.experiments().join("hand.toml");
    std::fs::write(&hand_path, HAND_TOML).expect("write hand");
    let fig2 = experiment::load(&fig2_path).expect("fig2 parses");
    let hand = experiment::load(&hand_path).expect("hand parses");
    let fig2_out = experiment::run(&fig2, &NoProgress).expect("fig2 runs");
    let hand_out = hand_output();
    if results {
        let mut file = ResultsFile::new("test");
        for (exp, out) in [(&fig2, &fig2_out), (&hand, &hand_out)] {
            pipeline::write_study(&p.figures(), exp, out, 0.1).expect("write study");
            file.quantities.extend(out.quantities.clone());
            file.studies
                .push(StudyRecord::ok(&exp.file.id, &exp.file.title, 0.1));
        }
        pipeline::merge_results(&p.figures(), file).expect("results.json");
    }
    (p, vec![(fig2, fig2_out), (hand, hand_out)])
}
