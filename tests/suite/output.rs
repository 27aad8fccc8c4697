//! Output sinks: atomic writes, figure CSV round trip, results merging and tables,
//! PNG/SVG rendering of regular and degenerate figures.

use microjet::figure::{Axis, Figure, Marker, Panel, Series, SeriesStyle};
use microjet::output::{
    OutputError, Quantity, ResultsFile, StudyRecord, StudyStatus, figure_to_csv, parse_figure_csv,
    read_figure_csv, write_atomic, write_figure_csv,
};
use microjet::plot::{
    PNG_SIGNATURE, RenderOptions, render_png, render_png_bytes, render_png_bytes_with, render_svg,
    render_svg_string, render_svg_string_with,
};
use std::path::Path;

fn dir_entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("readable dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Small panels keep the render tests fast in debug builds.
fn small(fig: &Figure) -> RenderOptions {
    RenderOptions {
        panel_size: (240, 180),
        ..RenderOptions::for_figure(fig)
    }
}

/// A Fig. 5-like 2×2 figure with log axes and every marker kind.
fn four_panels() -> Figure {
    let decay = |a: f64| -> Vec<[f64; 2]> {
        (1..=60)
            .map(|i| {
                let t = f64::from(i);
                [t, a * (-t / 20.0).exp() + 0.01]
            })
            .collect()
    };
    let panels = vec![
        Panel::new(
            "a) linear",
            Axis::linear("time t (µs)"),
            Axis::linear("Ū (m/s)"),
        )
        .with_series(Series::line("R_o = 3.8 µm", decay(5.0)))
        .with_marker(Marker::hline(0.0, "zero")),
        Panel::new(
            "b) log y",
            Axis::linear("time t (µs)"),
            Axis::log("Ū (m/s)"),
        )
        .with_series(Series::dashed("R_o = 5.8 µm", decay(8.0)))
        .with_marker(Marker::vband_around(30.0, 5.0, "band 30 ± 5 µs")),
        Panel::new("c) log-log", Axis::log("g (µm)"), Axis::log("R_o (µm)"))
            .with_series(Series::markers(
                "numerical",
                [1.0, 5.0, 25.0, 125.0, 625.0].map(|g: f64| [g, 6.8 * g.powf(0.6)]),
            ))
            .with_series(Series::line_markers(
                "Eq. 27",
                [1.0, 625.0].map(|g: f64| [g, 6.0 * g.powf(0.6)]),
            ))
            .with_marker(Marker::point(625.0, 430.0, "threshold"))
            .with_marker(Marker::vline(100.0, "g = 100 µm").with_color(2)),
        Panel::new(
            "d) log x",
            Axis::log("R_o (µm)"),
            Axis::linear("Ū_min (m/s)"),
        )
        .with_series(Series::line_markers(
            "minimum",
            [[100.0, 2.0], [300.0, 0.5], [430.0, 0.0], [600.0, -1.5]],
        ))
        .with_marker(Marker::vline(430.0, "Eq. 20: 430 µm"))
        .with_marker(Marker::hline(0.0, "")),
    ];
    Figure::grid(
        "fig5like",
        "Four panels, log axes and markers",
        (2, 2),
        panels,
    )
}

/// Panels of inputs that must render without a panic.
fn degenerate() -> Figure {
    let lin = |t: &str| Panel::new(t, Axis::linear("x"), Axis::linear("y"));
    let log = |t: &str| Panel::new(t, Axis::log("x"), Axis::log("y"));
    let panels = vec![
        lin("no series"),
        lin("empty series").with_series(Series::line("nothing", Vec::new())),
        lin("all NaN").with_series(Series::line("nan", vec![[f64::NAN, f64::NAN]; 3])),
        lin("mixed NaN/inf").with_series(Series::line(
            "broken",
            vec![
                [0.0, 1.0],
                [f64::NAN, 2.0],
                [2.0, f64::INFINITY],
                [3.0, 3.0],
                [4.0, 1.0],
            ],
        )),
        lin("one point").with_series(Series::line("single", vec![[1.0, 2.0]])),
        lin("constant").with_series(Series::markers("flat", vec![[1.0, 3.0], [1.0, 3.0]])),
        log("log, all non-positive")
            .with_series(Series::line("neg", vec![[-1.0, 0.0], [0.0, -2.0]]))
            .with_marker(Marker::vline(-3.0, "invisible")),
        log("log, one decade").with_series(Series::line("tiny", vec![[2.0, 3.0], [2.5, 3.1]])),
        Panel::new(
            "fixed range, data far outside",
            Axis::linear("x").with_range(0.0, 1.0),
            Axis::linear("y").with_range(1.0, 1.0), // empty range: ignored
        )
        .with_series(Series::line(
            "wild",
            vec![[-1e300, 0.5], [0.5, 1e300], [1e308, -1e308]],
        ))
        .with_marker(Marker::vband(f64::NAN, 0.5, "half-NaN band"))
        .with_marker(Marker::point(f64::INFINITY, 0.0, "inf point")),
        lin("extreme magnitudes").with_series(Series::line(
            "huge",
            vec![[-f64::MAX, f64::MIN_POSITIVE], [f64::MAX, 5e-324]],
        )),
    ];
    Figure::grid("degenerate", "", (4, 3), panels)
}

#[test]
fn atomic_write_replaces_content_and_leaves_no_temp_file() {
    let dir = tempfile::tempdir().expect("temp dir");
    let target = dir.path().join("results.json");
    write_atomic(&target, b"first version, rather long").expect("first write");
    write_atomic(&target, b"second").expect("second write");
    assert_eq!(std::fs::read(&target).expect("readable"), b"second");
    assert_eq!(dir_entries(dir.path()), ["results.json"]);
}

#[test]
fn atomic_write_into_missing_directory_names_the_path() {
    let dir = tempfile::tempdir().expect("temp dir");
    let target = dir.path().join("no-such-dir").join("fig3.png");
    let err = write_atomic(&target, b"x").expect_err("directory is missing");
    assert!(matches!(err, OutputError::Io { .. }), "{err:?}");
    assert_eq!(err.path(), target);
    assert!(
        err.to_string().contains(&target.display().to_string()),
        "{err}"
    );
    assert!(dir_entries(dir.path()).is_empty());
}

#[test]
fn failed_atomic_replace_keeps_the_target_and_removes_the_temp_file() {
    let dir = tempfile::tempdir().expect("temp dir");
    // A directory cannot be replaced by a file: the rename fails after the temporary
    // has been written.
    let target = dir.path().join("occupied");
    std::fs::create_dir(&target).expect("mkdir");
    std::fs::write(target.join("inside"), b"keep").expect("write");
    let err = write_atomic(&target, b"new").expect_err("rename over a directory fails");
    assert_eq!(err.path(), target);
    assert_eq!(dir_entries(dir.path()), ["occupied"]);
    assert_eq!(std::fs::read(target.join("inside")).expect("kept"), b"keep");
}

#[test]
fn figure_csv_round_trip_is_lossless() {
    let mut fig = four_panels();
    fig.panels[0].x.range = Some((0.0, 70.0));
    fig.panels[0].series.push(
        Series::new(
            "awkward, \"quoted\" #name µ±",
            vec![
                [1.0 / 3.0, -0.0],
                [1e-300, 6.02214076e23],
                [f64::MAX, -2.5e-7],
            ],
            SeriesStyle::Dashed,
        )
        .with_color(5),
    );
    fig.panels[1]
        .series
        .push(Series::line("", vec![[1.0, 2.0]]));
    fig.panels[1].series.push(Series::line("empty", Vec::new()));
    // Two series of one panel with the same name must not be mixed up.
    fig.panels[3]
        .series
        .push(Series::line("minimum", vec![[1.0, 1.0]]));

    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("fig5like.csv");
    write_figure_csv(&fig, &path).expect("write csv");
    let back = read_figure_csv(&path).expect("read csv");
    assert_eq!(back, fig);

    let text = std::fs::read_to_string(&path).expect("text");
    let header = text.lines().find(|l| !l.starts_with('#')).expect("header");
    assert_eq!(header, "panel,series,x,y", "labels differ between panels");
}

#[test]
fn csv_header_names_shared_axis_labels_and_keeps_nan() {
    let fig = Figure::single(
        "fig3",
        "t",
        Panel::new(
            "",
            Axis::linear("orifice radius R_o (mm)"),
            Axis::linear("Ū (m/s)"),
        )
        .with_series(Series::line(
            "s",
            vec![[0.5, f64::NAN], [f64::INFINITY, 1.0]],
        )),
    );
    let text = figure_to_csv(&fig);
    assert!(
        text.contains("\npanel,series,orifice radius R_o (mm),Ū (m/s)\n"),
        "{text}"
    );
    assert!(text.contains("\n0,s,0.5,NaN\n0,s,inf,1\n"), "{text}");
    let back = parse_figure_csv(&text, Path::new("fig3.csv")).expect("parse");
    let p = &back.panels[0].series[0].points;
    assert!(p[0][1].is_nan() && p[1][0] == f64::INFINITY);
}

#[test]
fn csv_edited_out_of_order_is_rejected_with_its_line() {
    let fig = Figure::single(
        "f",
        "t",
        Panel::new("", Axis::linear("x"), Axis::linear("y"))
            .with_series(Series::line("a", vec![[0.0, 1.0]]))
            .with_series(Series::line("b", vec![[0.0, 2.0]])),
    );
    let text = figure_to_csv(&fig).replace("0,a,0,1\n0,b,0,2\n", "0,b,0,2\n0,a,0,1\n");
    let err = parse_figure_csv(&text, Path::new("edited.csv")).expect_err("rows swapped");
    let msg = err.to_string();
    assert!(
        msg.contains("edited.csv") && msg.contains("series `a`"),
        "{msg}"
    );
}

fn quantity(id: &str, value: f64) -> Quantity {
    Quantity::new(id, value, "mm").compared_with(1.0, 0.1, "paper")
}

fn run(studies: &[(&str, StudyStatus)], quantities: Vec<Quantity>) -> ResultsFile {
    let mut r = ResultsFile::new("test");
    r.quantities = quantities;
    r.studies = studies
        .iter()
        .map(|(id, status)| match status {
            StudyStatus::Failed => StudyRecord::failed(*id, *id, 1.0, "diverged"),
            StudyStatus::Skipped => StudyRecord::skipped(*id, *id),
            StudyStatus::Ok => StudyRecord::ok(*id, *id, 1.0),
        })
        .collect();
    r
}

#[test]
fn merge_replaces_rerun_studies_and_keeps_the_rest() {
    let mut results = run(
        &[("fig2", StudyStatus::Ok), ("fig3", StudyStatus::Ok)],
        vec![
            quantity("fig2.resonance_hz", 1.0),
            quantity("fig3.radius_mm", 1.05),
            quantity("fig3.old_only_mm", 1.0),
        ],
    );

    // Re-running fig3 replaces all of fig3's numbers (including dropped ones).
    results.merge(run(
        &[("fig3", StudyStatus::Ok)],
        vec![quantity("fig3.radius_mm", 2.0)],
    ));
    let ids: Vec<&str> = results.quantities.iter().map(|q| q.id.as_str()).collect();
    assert_eq!(ids, ["fig2.resonance_hz", "fig3.radius_mm"]);
    assert_eq!(
        results.quantity("fig3.radius_mm").and_then(|q| q.pass),
        Some(false)
    );

    // A failing fig2 keeps its previous numbers, flagged stale.
    results.merge(run(&[("fig2", StudyStatus::Failed)], Vec::new()));
    let q = results.quantity("fig2.resonance_hz").expect("kept");
    assert!(q.stale && q.value == 1.0);
    assert_eq!(results.studies[0].status, StudyStatus::Failed);
    assert_eq!(results.studies[0].message.as_deref(), Some("diverged"));
    assert!(!results.quantity("fig3.radius_mm").expect("fig3 kept").stale);

    // A new study is appended; a later good fig2 run clears the stale flag.
    results.merge(run(
        &[("fig2", StudyStatus::Ok), ("pzt", StudyStatus::Ok)],
        vec![
            quantity("pzt.thickness_um", 1.0),
            quantity("fig2.resonance_hz", 1.02),
        ],
    ));
    let ids: Vec<&str> = results.studies.iter().map(|s| s.id.as_str()).collect();
    assert_eq!(ids, ["fig2", "fig3", "pzt"]);
    let ids: Vec<&str> = results.quantities.iter().map(|q| q.id.as_str()).collect();
    assert_eq!(
        ids,
        ["fig2.resonance_hz", "fig3.radius_mm", "pzt.thickness_um"]
    );
    assert!(results.quantities.iter().all(|q| !q.stale));
}

#[test]
fn results_save_load_and_tables() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("results.json");
    assert_eq!(
        ResultsFile::load_or_default(&path)
            .expect("missing is empty")
            .quantities,
        Vec::new()
    );

    let mut results = run(
        &[("fig3", StudyStatus::Ok), ("fig7", StudyStatus::Failed)],
        vec![
            Quantity::new("fig3.optimal_orifice_radius_mm", 0.5234, "mm").compared_with(
                0.51,
                0.05,
                "experiment 0.5 ± 0.05",
            ),
            Quantity::new("fig7.correction_factor", 1.31, "").compared_with(1.14, 0.05, "Eq. 27"),
            Quantity::new("fig2.resonance_hz", 1370.2, "Hz").with_paper(1366.0, "experiment"),
        ],
    );
    results.quantities[1].stale = true;
    results.save(&path).expect("save");
    assert_eq!(dir_entries(dir.path()), ["results.json"]);
    let loaded = ResultsFile::load(&path).expect("load");
    assert_eq!(loaded, results);
    let json = std::fs::read_to_string(&path).expect("text");
    assert!(
        json.contains("\"schema\": 1") && json.contains("\"pass\": true"),
        "{json}"
    );

    let text = loaded.table_text();
    let lines: Vec<&str> = text.lines().collect();
    assert!(
        lines[0].starts_with("quantity") && lines[1].starts_with("---"),
        "{text}"
    );
    // Aligned: the verdict column starts at the same character in every row.
    let col = lines[0].find("verdict").expect("verdict column");
    for (line, verdict) in lines[2..5].iter().zip(["PASS", "MISS (stale)", "—"]) {
        assert_eq!(
            line.chars()
                .skip(col)
                .take(verdict.chars().count())
                .collect::<String>(),
            verdict
        );
    }
    assert!(
        text.contains("0.5234 mm") && text.contains("1370 Hz"),
        "{text}"
    );
    assert!(text.contains("FAILED: diverged"), "{text}");
    assert!(
        text.contains("1 within tolerance of the paper, 1 outside it, 1 without a paper value"),
        "{text}"
    );

    let md = loaded.table_markdown();
    assert!(md.starts_with("| quantity | reproduced | paper |"), "{md}");
    assert!(
        md.lines().nth(1).is_some_and(|l| l.starts_with("|---|")),
        "{md}"
    );
    assert!(
        md.contains("| fig3.optimal_orifice_radius_mm | 0.5234 mm | 0.51 mm | ± 0.05 | PASS |")
    );

    std::fs::write(&path, r#"{"schema": 99, "generated_by": "future"}"#).expect("write");
    let err = ResultsFile::load(&path).expect_err("future schema");
    assert!(
        matches!(err, OutputError::Format { .. }) && err.to_string().contains("99"),
        "{err}"
    );
    std::fs::write(&path, "{ not json").expect("write");
    assert!(matches!(
        ResultsFile::load(&path),
        Err(OutputError::Json { .. })
    ));
}

#[test]
fn four_panel_figure_renders_to_png_and_svg_files() {
    let fig = four_panels();
    let dir = tempfile::tempdir().expect("temp dir");
    let png = dir.path().join("fig5like.png");
    let svg = dir.path().join("fig5like.svg");
    render_png(&fig, &png).expect("png");
    render_svg(&fig, &svg).expect("svg");
    assert_eq!(dir_entries(dir.path()), ["fig5like.png", "fig5like.svg"]);

    let bytes = std::fs::read(&png).expect("png bytes");
    assert_eq!(bytes[..8], PNG_SIGNATURE);
    // IHDR holds the size the options promise.
    let (w, h) = RenderOptions::for_figure(&fig).figure_size(&fig);
    assert_eq!(bytes[16..20], w.to_be_bytes());
    assert_eq!(bytes[20..24], h.to_be_bytes());

    let text = std::fs::read_to_string(&svg).expect("svg text");
    assert!(text.starts_with("<svg"), "{}", &text[..40.min(text.len())]);
    assert!(text.contains("Four panels, log axes and markers"));
    for label in [
        "R_o = 5.8 µm",
        "band 30 ± 5 µs",
        "threshold",
        "Eq. 20: 430 µm",
        "d) log x",
    ] {
        assert!(text.contains(label), "missing {label}");
    }
}

#[test]
fn in_memory_renders_of_a_single_panel() {
    let fig = Figure::single(
        "fig3",
        "Maximum velocity & <orifice> radius",
        Panel::new("", Axis::linear("R_o (mm)"), Axis::linear("Ū_max (m/s)"))
            .with_series(Series::line(
                "numerical",
                vec![[0.3, 40.0], [0.5, 60.0], [0.7, 55.0]],
            ))
            .with_marker(Marker::vline(0.51, "paper 0.51 mm")),
    );
    let png = render_png_bytes(&fig).expect("png");
    assert_eq!(png[..8], PNG_SIGNATURE);
    assert_eq!(
        png[16..24],
        [0, 0, 4, 176, 0, 0, 3, 97],
        "1200 × (800 + title)"
    );
    let svg = render_svg_string(&fig).expect("svg");
    assert!(
        svg.contains("Maximum velocity &amp; &lt;orifice&gt; radius"),
        "escaped title"
    );
}

#[test]
fn degenerate_figures_render_without_panic() {
    for fig in [degenerate(), Figure::new("nothing", "no panels at all")] {
        let opts = small(&fig);
        let png = render_png_bytes_with(&fig, &opts).expect("png");
        assert_eq!(png[..8], PNG_SIGNATURE, "{}", fig.id);
        let svg = render_svg_string_with(&fig, &opts).expect("svg");
        assert!(svg.contains(&fig.title), "{}", fig.id);
    }
    let one = Figure::single("one", "single point", degenerate().panels.swap_remove(4));
    let opts = RenderOptions {
        panel_size: (1, 1), // grown to the minimum panel size
        font_scale: 100.0,  // clamped
    };
    assert!(render_png_bytes_with(&one, &opts).is_ok());
}

#[test]
fn rendering_into_a_missing_directory_names_the_path() {
    let dir = tempfile::tempdir().expect("temp dir");
    let target = dir.path().join("missing").join("fig.png");
    let err = render_png(&Figure::new("empty", ""), &target).expect_err("no directory");
    assert_eq!(err.path(), target);
}

#[test]
fn a_study_compared_with_another_gets_their_shared_results_side_by_side() {
    let dir = tempfile::tempdir().expect("temp dir");
    let sections = dir.path().join("sections");
    std::fs::create_dir_all(&sections).expect("sections");
    std::fs::write(
        sections.join("variant.md"),
        "<!-- order: 2 -->\n## variant — a variant\n\n<!-- compare: base -->\n\nprose\n\n",
    )
    .expect("section");
    std::fs::write(
        sections.join("lonely.md"),
        "<!-- order: 3 -->\n## lonely — no partner\n\n<!-- compare: absent -->\n\n",
    )
    .expect("section");
    let results = run(
        &[("base", StudyStatus::Ok), ("variant", StudyStatus::Ok)],
        vec![
            Quantity::new("base.radius_mm", 0.5, "mm"),
            Quantity::new("base.only_here_hz", 1.0, "Hz"),
            Quantity::new("variant.radius_mm", 0.4, "mm"),
            Quantity::new("variant.only_there_hz", 1.0, "Hz"),
        ],
    );
    let path = microjet::pipeline::write_report(dir.path(), &results, "").expect("report");
    let md = std::fs::read_to_string(path).expect("read");
    assert!(!md.contains("<!-- compare"), "marker left in:\n{md}");
    assert!(
        md.contains("*Compared with `base`:* `radius_mm` is 0.40000 mm here against 0.50000 mm there (-20.0 %)."),
        "{md}"
    );
    assert!(
        md.contains("| `radius_mm` | 0.40000 mm | 0.50000 mm | -20.0 % |"),
        "{md}"
    );
    assert!(
        !md.contains("| `only_here_hz` |") && !md.contains("| `only_there_hz` |"),
        "only shared results are compared:\n{md}"
    );
    assert!(
        md.contains("no result of `absent` with the same name"),
        "{md}"
    );
}
