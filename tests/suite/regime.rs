//! Regime warnings reach the study's output, the terminal and REPORT.md; a study
//! whose simulation diverges stops with an error naming the study and the time.

use microjet::error::ModelError;
use microjet::experiment::{NoProgress, StudyError, parse, run};
use microjet::pipeline::{SECTIONS_DIR, write_study};
use std::path::Path;

const FIG2: &str = include_str!("../../experiments/fig2_resonance.toml");

fn fig2_with(edit: impl Fn(String) -> String) -> microjet::experiment::Experiment {
    let text = edit(FIG2.replace("points = 61", "points = 5"));
    parse(&text, Path::new("fig2_variant.toml")).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_coarse_step_is_warned_about_in_the_output_and_the_report() {
    // Mode 1 is ≈ 1.36 kHz (period ≈ 733 µs): 40 µs is ≈ 18 steps per period.
    let exp = fig2_with(|t| t.replace("dt_us = 2.5", "dt_us = 40.0"));
    let out = run(&exp, &NoProgress).expect("the study runs, warned");
    let warning = out
        .warnings
        .iter()
        .find(|w| w.contains("[dt_structural]"))
        .unwrap_or_else(|| panic!("no time-step warning in {:?}", out.warnings));
    assert!(warning.contains("plate mode-1 period"), "{warning}");
    assert!(warning.contains("Δt = 40 µs"), "{warning}");

    let dir = tempfile::tempdir().expect("tempdir");
    write_study(dir.path(), &exp, &out, 0.0).expect("written");
    let section =
        std::fs::read_to_string(dir.path().join(SECTIONS_DIR).join("fig2.md")).expect("section");
    assert!(section.contains("**Warnings**") && section.contains("[dt_structural]"));
}

#[test]
fn the_papers_settings_give_no_warning() {
    let out = run(&fig2_with(|t| t), &NoProgress).expect("runs");
    assert!(out.warnings.is_empty(), "{:?}", out.warnings);
}

#[test]
fn a_diverging_study_names_itself_and_the_time() {
    // Each value is allowed; together they deflect the plate past its own radius.
    let exp = fig2_with(|t| {
        t.replace(
            "preset = \"crook\"",
            "preset = \"crook\"\nd31_pm_per_v = 5000.0",
        )
        .replace("field_v_per_um = 0.2", "amplitude_v = 10000.0")
    });
    let err = run(&exp, &NoProgress).expect_err("diverges");
    let StudyError::Model {
        study,
        source: ModelError::Diverged { time, what },
    } = &err
    else {
        panic!("not a divergence: {err}");
    };
    assert_eq!(study, "fig2");
    assert!(*time > 0.0 && *time < 1e-2, "t = {time}");
    assert!(what.contains("runaway growth"), "{what}");
    let shown = err.to_string();
    assert!(
        shown.starts_with("study `fig2`: simulation diverged at t = "),
        "{shown}"
    );
}
