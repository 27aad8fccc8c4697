//! The viewer, driven headless with egui_kittest (no window, no GPU): every study's
//! figure and table appear with their labels, an edited parameter re-runs the study in
//! the background and changes the result, a run can be cancelled, and missing, stale or
//! corrupt results give a message instead of a panic.
#![cfg(feature = "viewer")]

use crate::support;

use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use microjet::viewer::plot::format_value;
use microjet::viewer::{Viewer, ViewerConfig};
use std::time::Duration;
use support::Project;

fn viewer(p: &Project) -> Viewer {
    Viewer::new(ViewerConfig {
        experiments_dir: p.experiments(),
        results_dir: p.figures(),
        export_dir: p.exports(),
    })
}

fn harness(v: Viewer) -> Harness<'static, Viewer> {
    Harness::builder()
        // Tall enough that the whole right panel (the device table, then export) is in view:
        // a widget scrolled out of view cannot be clicked.
        .with_size(egui::vec2(1700.0, 2200.0))
        .build_ui_state(|ui, v: &mut Viewer| v.ui(ui), v)
}

/// The viewer on `p` with its first study (Fig. 2) selected.
fn first_study_open(p: &Project) -> Harness<'static, Viewer> {
    let mut h = harness(viewer(p));
    h.run();
    let entry = h.state().catalog().entries[0].clone();
    h.get_by_label(&Viewer::list_label(&entry)).click();
    h.run();
    h
}

/// Steps the UI until `done` holds, sleeping between frames like a window would.
fn wait_until(
    h: &mut Harness<'_, Viewer>,
    what: &str,
    done: impl Fn(&Harness<'_, Viewer>) -> bool,
) {
    for _ in 0..6000 {
        h.step();
        if done(h) {
            h.run_ok();
            return;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    panic!("gave up waiting for {what}");
}

fn has_label(h: &Harness<'_, Viewer>, label: &str) -> bool {
    h.query_all_by_label(label).next().is_some()
}

fn has_label_containing(h: &Harness<'_, Viewer>, text: &str) -> bool {
    h.query_all_by_label_contains(text).next().is_some()
}

#[test]
fn every_study_shows_its_figure_and_numbers() {
    let (p, studies) = support::project(true);
    let mut h = harness(viewer(&p));
    h.run();
    assert_eq!(h.state().catalog().entries.len(), 2);
    for (exp, out) in &studies {
        let entry = h
            .state()
            .catalog()
            .entries
            .iter()
            .find(|e| e.id == exp.file.id)
            .expect("study listed")
            .clone();
        h.get_by_label(&Viewer::list_label(&entry)).click();
        h.run();
        assert!(
            has_label_containing(&h, "Showing the results reproduce wrote"),
            "{}: stored results are announced as current",
            exp.file.id
        );
        let fig = &out.figures[0];
        assert!(has_label(&h, &fig.title), "{}: figure title", fig.id);
        for panel in &fig.panels {
            let plot = format!("plot of {} against {}", panel.y.label, panel.x.label);
            assert!(has_label(&h, &plot), "{}: {plot}", fig.id);
            for s in &panel.series {
                assert!(
                    has_label(&h, &s.name),
                    "{}: legend entry {:?}",
                    fig.id,
                    s.name
                );
            }
            for m in &panel.markers {
                assert!(
                    has_label(&h, m.label()),
                    "{}: legend entry {:?}",
                    fig.id,
                    m.label()
                );
            }
        }
        for q in &out.quantities {
            assert!(has_label(&h, &q.id), "table row {}", q.id);
            assert!(has_label(&h, &format_value(q.value)), "value of {}", q.id);
        }
        for h_label in ["result", "reproduced", "paper", "tolerance", "verdict"] {
            assert!(has_label(&h, h_label), "table header {h_label}");
        }
        let verdicts: Vec<&str> = out
            .quantities
            .iter()
            .filter_map(|q| q.pass.map(|p| if p { "pass" } else { "MISS" }))
            .collect();
        for v in verdicts {
            assert!(has_label(&h, v), "{}: verdict {v}", exp.file.id);
        }
        // The parameter panel shows the device with units and the kind's own table.
        assert!(has_label(&h, "Device"));
        assert!(has_label_containing(&h, "Sweep and study settings"));
        assert!(has_label(&h, "diaphragm nodes N_d"));
    }
    // The hand-made study's band and its paper-vs-reproduced miss.
    assert!(has_label(&h, "MISS"));
}

#[test]
fn edited_parameters_rerun_in_the_background() {
    let (p, studies) = support::project(true);
    let stored = studies[0].1.quantities[0].clone();
    assert_eq!(stored.id, "fig2.resonance_hz");
    let mut h = first_study_open(&p);
    // Fewer plate nodes move the resonance (the paper's 80 vs a coarse 12).
    h.get_by_label("diaphragm nodes N_d")
        .set_value_accesskit(12.0);
    h.run();
    assert!(has_label_containing(&h, "Edited: Run uses these values"));
    h.get_by_label("Run").click();
    h.step();
    assert!(h.state().running(), "the run is in the background");
    wait_until(&mut h, "the run to finish", |h| !h.state().running());
    assert!(
        has_label_containing(&h, "Run finished"),
        "the window says the run finished"
    );
    assert!(has_label_containing(&h, "Showing this window's run"));
    let now = h
        .state()
        .shown_quantities()
        .iter()
        .find(|q| q.id == stored.id)
        .expect("resonance recomputed")
        .clone();
    assert!(
        (now.value - stored.value).abs() > 1e-3 * stored.value,
        "N_d = 12 gives another resonance: {} vs {}",
        now.value,
        stored.value
    );
    assert!(
        has_label(&h, &format_value(now.value)),
        "the table shows it"
    );
    // Export the figure now shown, through the reproduce renderer.
    h.get_by_label("Export PNG").click();
    h.run();
    let png = p.exports().join("fig2.png");
    let bytes = std::fs::read(&png).expect("exported PNG");
    assert_eq!(&bytes[..8], microjet::plot::PNG_SIGNATURE);
    h.get_by_label("Export CSV").click();
    h.run();
    let fig = microjet::output::read_figure_csv(&p.exports().join("fig2.csv")).expect("CSV");
    assert_eq!(fig.panels.len(), 1);
}

#[test]
fn a_run_can_be_cancelled() {
    let (p, _) = support::project(true);
    let mut h = first_study_open(&p);
    // A long sweep, so that the cancel lands while it runs.
    h.get_by_label("sweep: points").set_value_accesskit(400.0);
    h.get_by_label("diaphragm nodes N_d")
        .set_value_accesskit(60.0);
    h.run();
    h.get_by_label("Run").click();
    h.step();
    h.step();
    h.get_by_label("Cancel").click();
    wait_until(&mut h, "the cancelled run to stop", |h| {
        !h.state().running()
    });
    assert!(has_label_containing(&h, "Run cancelled"));
    assert!(has_label_containing(
        &h,
        "Showing the results reproduce wrote"
    ));
}

#[test]
fn invalid_parameters_say_why_and_cannot_run() {
    let (p, _) = support::project(true);
    let mut h = first_study_open(&p);
    h.get_by_label("diaphragm nodes N_d")
        .set_value_accesskit(2.0);
    h.run();
    assert!(has_label_containing(&h, "These parameters cannot run"));
    assert!(has_label_containing(&h, "grid.diaphragm_nodes"));
    h.get_by_label("Run").click();
    h.run();
    assert!(!h.state().running(), "an invalid file is not run");
}

#[test]
fn missing_results_give_a_message() {
    let (p, _) = support::project(false);
    let mut h = harness(viewer(&p));
    h.run();
    assert!(has_label_containing(&h, "No results yet"));
    assert!(has_label_containing(&h, "Missing results"));
    assert!(has_label_containing(&h, "No figure to show"));
    assert!(!has_label_containing(
        &h,
        "Showing the results reproduce wrote"
    ));
    // Every study can still be selected.
    for entry in h.state().catalog().entries.clone() {
        h.get_by_label(&Viewer::list_label(&entry)).click();
        h.run();
        assert!(has_label_containing(&h, "Missing results"));
    }
}

#[test]
fn corrupt_results_give_a_message() {
    let (p, _) = support::project(true);
    std::fs::write(p.figures().join("results.json"), "{ not json").expect("write");
    std::fs::write(
        p.figures().join("fig2.csv"),
        "panel,series,x,y\n0,a,1,oops\n",
    )
    .expect("write");
    let mut h = harness(viewer(&p));
    h.run();
    assert!(has_label_containing(&h, "cannot be read"));
    assert!(
        has_label_containing(&h, "fig2.csv"),
        "the unreadable CSV is named"
    );
}

#[test]
fn results_older_than_their_definition_are_stale() {
    let (p, _) = support::project(true);
    let later = std::time::SystemTime::now() + Duration::from_secs(120);
    let file = std::fs::File::options()
        .write(true)
        .open(p.experiments().join("fig2_resonance.toml"))
        .expect("open");
    file.set_modified(later).expect("set mtime");
    let mut h = harness(viewer(&p));
    h.run();
    assert!(has_label_containing(&h, "Stale results"));
    assert!(has_label_containing(
        &h,
        "was changed after these results were written"
    ));
}

#[test]
fn an_invalid_experiment_file_is_listed_with_its_problems() {
    let (p, _) = support::project(true);
    std::fs::write(
        p.experiments().join("broken.toml"),
        "id = \"broken\"\nkind = 3\n",
    )
    .expect("write");
    let mut h = harness(viewer(&p));
    h.run();
    let entry = h
        .state()
        .catalog()
        .entries
        .iter()
        .find(|e| e.id == "broken")
        .expect("listed")
        .clone();
    h.get_by_label(&Viewer::list_label(&entry)).click();
    h.run();
    assert!(has_label_containing(
        &h,
        "This experiment file cannot be used"
    ));
}

#[test]
fn every_repository_study_opens_on_the_committed_results() {
    // The real experiments/ and the figures/ that `reproduce` wrote and the repository
    // keeps: every study is listed, has stored results, and shows its first figure's
    // panels and every headline number of results.json.
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let exports = tempfile::tempdir().expect("tmp");
    let files = std::fs::read_dir(root.join("experiments"))
        .expect("experiments/")
        .filter(|e| {
            e.as_ref()
                .is_ok_and(|e| e.path().extension().is_some_and(|x| x == "toml"))
        })
        .count();
    let mut h = harness(Viewer::new(ViewerConfig {
        experiments_dir: root.join("experiments"),
        results_dir: root.join("figures"),
        export_dir: exports.path().to_path_buf(),
    }));
    h.run();
    let entries = h.state().catalog().entries.clone();
    assert_eq!(entries.len(), files, "one entry per experiment file");
    for entry in &entries {
        assert!(
            !matches!(
                entry.stored.freshness,
                microjet::viewer::catalog::Freshness::Missing(_)
            ),
            "{}: results missing from figures/",
            entry.id
        );
        assert!(
            entry.stored.problems.is_empty(),
            "{}: {:?}",
            entry.id,
            entry.stored.problems
        );
        h.get_by_label(&Viewer::list_label(entry)).click();
        h.run();
        let fig = entry.stored.figures.first().expect("a stored figure");
        assert!(has_label(&h, &fig.title), "{}: figure title", entry.id);
        for panel in &fig.panels {
            let plot = format!("plot of {} against {}", panel.y.label, panel.x.label);
            assert!(has_label(&h, &plot), "{}: {plot}", entry.id);
        }
        assert!(!entry.stored.quantities.is_empty(), "{}: numbers", entry.id);
        for q in &entry.stored.quantities {
            assert!(has_label(&h, &q.id), "{}: table row {}", entry.id, q.id);
        }
    }
}

#[test]
fn a_tolerance_study_runs_with_progress_and_cancels() {
    // The kind's progress total is every device it will evaluate; the window shows the
    // run's result when it finishes and keeps the old one when cancelled.
    let p = Project {
        dir: tempfile::tempdir().expect("tmp"),
    };
    std::fs::create_dir_all(p.experiments()).expect("mkdir");
    let short = crate::tolerance::plate_file("sobol", 256, 1, "");
    std::fs::write(p.experiments().join("a_plate.toml"), &short).expect("write");
    let long = crate::tolerance::plate_file("monte_carlo", 1_000_000, 1, "")
        .replace("id = \"plate_yield\"", "id = \"plate_long\"");
    std::fs::write(p.experiments().join("b_plate_long.toml"), long).expect("write");
    let mut h = harness(viewer(&p));
    h.run();
    let entries = h.state().catalog().entries.clone();
    let entry = |id: &str| entries.iter().find(|e| e.id == id).expect("listed").clone();
    h.get_by_label(&Viewer::list_label(&entry("plate_yield")))
        .click();
    h.run();
    h.get_by_label("Run").click();
    h.step();
    wait_until(&mut h, "the tolerance run to finish", |h| {
        !h.state().running()
    });
    assert!(has_label_containing(&h, "Run finished"));
    let y = (h.state().shown_quantities().iter())
        .find(|q| q.id == "plate_yield.yield")
        .expect("the yield is shown")
        .value;
    assert!((y - 0.8).abs() < 0.06, "yield {y}, exact 0.8");
    h.get_by_label(&Viewer::list_label(&entry("plate_long")))
        .click();
    h.run();
    h.get_by_label("Run").click();
    h.step();
    h.step();
    assert!(h.state().running());
    h.get_by_label("Cancel").click();
    wait_until(&mut h, "the cancelled run to stop", |h| {
        !h.state().running()
    });
    assert!(has_label_containing(&h, "Run cancelled"));
}

use microjet::viewer::params::device_rows::{RowValue, Source};

/// The device panel's row `label`: its value and the text of its source.
fn device_row(h: &Harness<'_, Viewer>, label: &str) -> (RowValue, String) {
    let rows = h.state().device_rows();
    let row = rows
        .iter()
        .find(|r| r.label == label)
        .unwrap_or_else(|| panic!("no device row {label:?}"));
    (row.value.clone(), row.source.text())
}

/// Picks `choice` in the combo box labelled `label`.
fn choose(h: &mut Harness<'_, Viewer>, label: &str, choice: &str) {
    h.get_by_label(label).click();
    h.run();
    h.get_by_label(choice).click();
    h.run();
}

/// Runs the selected study from the window and returns the numbers it shows.
fn run_in_window(h: &mut Harness<'_, Viewer>) -> Vec<microjet::output::Quantity> {
    h.get_by_label("Run").click();
    h.step();
    assert!(h.state().running(), "the run is in the background");
    wait_until(h, "the run to finish", |h| !h.state().running());
    assert!(has_label_containing(h, "Run finished"));
    h.state().shown_quantities().to_vec()
}

/// The quantities of `text` loaded and run as an experiment file at `path`.
fn run_file(text: &str, path: &std::path::Path) -> Vec<microjet::output::Quantity> {
    let exp = microjet::experiment::parse(text, path).unwrap_or_else(|e| panic!("{e}"));
    support::run_study(&exp).quantities
}

fn assert_same_numbers(a: &[microjet::output::Quantity], b: &[microjet::output::Quantity]) {
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(b) {
        assert_eq!(x.id, y.id);
        assert_eq!(x.value.to_bits(), y.value.to_bits(), "{}", x.id);
    }
}

#[test]
fn the_device_panel_lists_the_crook_preset_exactly() {
    let (p, _) = support::project(true);
    let h = first_study_open(&p);
    let preset = "preset crook.toml";
    let (brass, pzt, air) = ("library: brass", "library: pzt_5a", "library: air");
    let air_model = microjet::model::air::Air::PAPER;
    let temperature = air_model.ambient_pressure
        / (air_model.ambient_density * microjet::library::gases::AIR_GAS_CONSTANT);
    assert!((temperature - 288.153).abs() < 1e-3);
    let mu = 15e-6 * 1.225 * 1e6;
    let n = |v: f64| RowValue::Number(v);
    let name = |s: &str| RowValue::Name(s.into());
    let expected = [
        ("diaphragm radius R_d", n(12.7), "mm", preset),
        ("diaphragm thickness t_d", n(100.0), "µm", preset),
        ("PZT radius R_p", n(11.0), "mm", preset),
        ("PZT thickness t_p", n(100.0), "µm", preset),
        ("cavity height H", n(2.0), "mm", preset),
        ("orifice radius R_o", n(0.5), "mm", preset),
        ("orifice length l", n(1.6), "mm", preset),
        ("structural damping d", n(7000.0), "N·s/m³", preset),
        ("diaphragm material", name("brass"), "", preset),
        ("Young's modulus E_d", n(110.0), "GPa", brass),
        ("Poisson ratio ν_d", n(0.35), "", brass),
        ("density ρ_d", n(8520.0), "kg/m³", brass),
        ("PZT material", name("pzt_5a"), "", preset),
        ("Young's modulus E_p", n(63.0), "GPa", pzt),
        ("Poisson ratio ν_p", n(0.3), "", pzt),
        ("density ρ_p", n(7600.0), "kg/m³", pzt),
        ("|d31|", n(171.0), "pm/V", pzt),
        ("free permittivity ε₃₃^T/ε₀", n(1700.0), "", pzt),
        ("loss tangent tan δ", n(0.02), "", pzt),
        ("gas", name("air"), "", preset),
        ("kinematic viscosity ν", n(15.0), "mm²/s", air),
        ("density ρ_a", n(1.225), "kg/m³", air),
        ("pressure P_a", n(101_325.0), "Pa", air),
        ("temperature T", n(temperature), "K", air),
        ("dynamic viscosity μ", n(mu), "µPa·s", "μ = ν ρ_a"),
        ("ratio of specific heats γ", n(1.4), "", air),
        ("mean free path λ", n(0.065), "µm", air),
        (
            "cavity process",
            name("isothermal"),
            "",
            "default (the paper's)",
        ),
        ("polytropic index n", n(1.0), "", "isothermal: n = 1"),
    ];
    let rows = h.state().device_rows();
    let listed: Vec<_> = rows
        .iter()
        .map(|r| (r.label, r.value.clone(), r.unit, r.source.text()))
        .collect();
    let expected: Vec<_> = expected
        .iter()
        .map(|(l, v, u, s)| (*l, v.clone(), *u, s.to_string()))
        .collect();
    assert_eq!(listed, expected);
    // The window shows them: each number in the widget labelled by its row, each
    // source beside it, the library's citation behind a library source.
    for (label, value, _, _) in &expected {
        if let (RowValue::Number(v), true) = (value, label.contains("polytropic")) {
            assert!(has_label(&h, &format_value(*v)), "{label}");
        } else if let RowValue::Number(v) = value
            && !label.starts_with("dynamic")
        {
            let shown = h.get_by_label(label).accesskit_node().numeric_value();
            assert_eq!(shown, Some(*v), "{label}");
        }
    }
    for source in [preset, brass, pzt, air, "default (the paper's)"] {
        assert!(has_label(&h, source), "source {source}");
    }
    let cited = rows.iter().any(|r| {
        matches!(&r.source, Source::Library { name, citation } if name == "brass" && citation.contains("Lockerby"))
    });
    assert!(cited, "brass cites the paper");
}

#[test]
fn a_stainless_diaphragm_runs_like_a_file_that_sets_it() {
    let (p, studies) = support::project(true);
    let mut h = first_study_open(&p);
    choose(&mut h, "diaphragm material", "stainless_steel_304");
    assert_eq!(
        device_row(&h, "diaphragm material"),
        (
            RowValue::Name("stainless_steel_304".into()),
            "edited".into()
        )
    );
    assert_eq!(
        device_row(&h, "Young's modulus E_d"),
        (
            RowValue::Number(193.0),
            "library: stainless_steel_304".into()
        )
    );
    let shown = run_in_window(&mut h);
    let path = p.experiments().join("fig2_resonance.toml");
    let text = support::fig2_text(20, 7);
    let steel = text.replace(
        "preset = \"crook\"",
        "preset = \"crook\"\ndiaphragm_material = \"stainless_steel_304\"",
    );
    assert_ne!(steel, text);
    assert_same_numbers(&shown, &run_file(&steel, &path));
    let brass = &studies[0].1.quantities[0];
    assert!(
        (shown[0].value - brass.value).abs() > 0.05 * brass.value,
        "steel moves the resonance: {} vs {}",
        shown[0].value,
        brass.value
    );
}

/// A short `simulate` study of the Crook device (a coarse grid, three periods).
const SHORT_SIMULATE: &str = r#"
id = "short_simulate"
title = "Short simulate"
kind = "simulate"

[device]
preset = "crook"

[drive]
waveform = "sine"
field_v_per_um = 0.2
frequency = "eigenfrequency"

[grid]
diaphragm_nodes = 10
orifice_nodes = 10
steps_per_period = 100

[simulate]
cycles = 3
"#;

#[test]
fn helium_runs_like_a_file_that_sets_it() {
    let p = Project {
        dir: tempfile::tempdir().expect("tmp"),
    };
    std::fs::create_dir_all(p.experiments()).expect("mkdir");
    let path = p.experiments().join("short_simulate.toml");
    std::fs::write(&path, SHORT_SIMULATE).expect("write");
    let mut h = harness(viewer(&p));
    h.run();
    choose(&mut h, "gas", "helium");
    let (rho, source) = device_row(&h, "density ρ_a");
    assert_eq!(source, "library: helium");
    assert!(matches!(rho, RowValue::Number(v) if (v - 0.1625).abs() < 1e-3));
    let shown = run_in_window(&mut h);
    let helium =
        SHORT_SIMULATE.replace("preset = \"crook\"", "preset = \"crook\"\ngas = \"helium\"");
    assert_same_numbers(&shown, &run_file(&helium, &path));
    let air = run_file(SHORT_SIMULATE, &path);
    assert!(
        shown.iter().zip(&air).any(|(a, b)| a.value != b.value),
        "helium changes the jet"
    );
}

#[test]
fn invalid_device_values_give_the_loaders_message_and_cannot_run() {
    let (p, _) = support::project(true);
    let mut h = first_study_open(&p);
    h.get_by_label("Poisson ratio ν_d").set_value_accesskit(0.6);
    h.run();
    assert!(has_label_containing(&h, "These parameters cannot run"));
    assert!(has_label_containing(
        &h,
        "`device.diaphragm_poisson_ratio`: is 0.6; must be in (-1, 0.5)"
    ));
    assert_eq!(device_row(&h, "Poisson ratio ν_d").1, "edited");
    h.get_by_label("Run").click();
    h.run();
    assert!(!h.state().running(), "an invalid device is not run");
    h.get_by_label("Reset").click();
    h.run();
    assert!(!has_label_containing(&h, "These parameters cannot run"));
    choose(&mut h, "cavity process", "polytropic");
    assert!(!has_label_containing(&h, "These parameters cannot run"));
    h.get_by_label("polytropic index n")
        .set_value_accesskit(1.5);
    h.run();
    assert!(has_label_containing(
        &h,
        "`device.polytropic_index`: is 1.5; must be n in [1, γ] = [1, 1.4]"
    ));
    h.get_by_label("Run").click();
    h.run();
    assert!(!h.state().running(), "n above γ is not run");
}
