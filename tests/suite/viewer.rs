//! The viewer, driven headless with egui_kittest (no window, no GPU): every study's
//! figure and table appear with their labels, an edited parameter re-runs the study in
//! the background and changes the result, a run can be cancelled, and missing, stale or
//! corrupt results give a message instead of a panic.
#![cfg(feature = "viewer")]

use crate::support;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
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
        .with_size(egui::vec2(1700.0, 1300.0))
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
