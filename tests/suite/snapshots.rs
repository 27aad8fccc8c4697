//! Snapshot regression of every study in `experiments/`, and plain assertions that the
//! paper's headline numbers are reproduced within their tolerances.
//!
//! Each study runs with its production settings (the whole suite takes a few seconds
//! with the optimised dev profile). The snapshot holds every quantity and a
//! down-sampled copy of every plotted curve, rounded to significant digits that are
//! stable across platforms: it is the regression net. The proof is elsewhere — the
//! verification tests against closed forms — and in the tolerance assertions below.

use microjet::experiment::{self, NoProgress, StudyOutput};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// Significant digits kept in snapshots: enough to catch a real change, few enough
/// that last-bit differences between platforms or compilers never show.
const DIGITS: usize = 4;
/// Points kept per curve.
const CURVE_POINTS: usize = 12;

/// The headline numbers of DESIGN.md §3 that must lie within their tolerance of the paper.
const HEADLINES: &[&str] = &[
    "fig2.resonance_hz",
    "fig3.optimal_orifice_radius_mm",
    "fig4.optimal_cavity_height_mm",
    "fig6.helmholtz_threshold_um",
    "fig7.correction_factor",
    "fig8.velocity_scaling_exponent",
];

fn round(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".into();
    }
    let s = format!("{:.*e}", DIGITS - 1, x);
    // Normalise "-0.000e0" and keep a compact exponent form.
    s.replace("e0", "")
}

fn summary(out: &StudyOutput) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "quantities:");
    for q in &out.quantities {
        let verdict = match q.pass {
            Some(true) => " pass",
            Some(false) => " MISS",
            None => "",
        };
        let _ = writeln!(s, "  {} = {} {}{verdict}", q.id, round(q.value), q.unit);
    }
    for fig in &out.figures {
        let _ = writeln!(s, "figure {}:", fig.id);
        for (p, panel) in fig.panels.iter().enumerate() {
            for series in &panel.series {
                let n = series.points.len();
                let step = n.div_ceil(CURVE_POINTS).max(1);
                let pts: Vec<String> = series
                    .points
                    .iter()
                    .step_by(step)
                    .map(|[x, y]| format!("({}, {})", round(*x), round(*y)))
                    .collect();
                let _ = writeln!(s, "  [{p}] {} ({n} points): {}", series.name, pts.join(" "));
            }
        }
    }
    s
}

fn experiment_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("experiments/ exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().and_then(|x| x.to_str()) == Some("toml"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_study_matches_its_snapshot_and_headlines_are_within_tolerance() {
    let files = experiment_files();
    assert!(
        files.len() >= 4,
        "expected the paper's studies in experiments/"
    );
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/snapshots"));
    settings.set_prepend_module_to_snapshot(false);
    let mut headline_seen = vec![];
    let mut failures = vec![];
    for path in files {
        let exp = experiment::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let out = experiment::run(&exp, &NoProgress)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        for q in &out.quantities {
            if HEADLINES.contains(&q.id.as_str()) {
                headline_seen.push(q.id.clone());
                if q.pass != Some(true) {
                    failures.push(format!(
                        "{} = {} (paper {:?} ± {:?})",
                        q.id, q.value, q.paper, q.tolerance
                    ));
                }
            }
        }
        let text = summary(&out);
        settings.bind(|| insta::assert_snapshot!(exp.file.id.clone(), text));
    }
    assert!(
        failures.is_empty(),
        "headline numbers outside tolerance: {failures:#?}"
    );
    for h in HEADLINES {
        assert!(
            headline_seen.iter().any(|s| s == h),
            "headline {h} was not computed by any study"
        );
    }
}
