//! Streaming studies to rerun: a live viewer (spawned, or one already running), a
//! `.rrd` file, or memory (tests).
//!
//! Everything is derived from what a study already returns ([`StudyOutput`]) plus one
//! [`Trace`] of its device, so a new study kind is recorded without a line of code
//! here. Entity paths are named after the study (`fig2/...`):
//!
//! | entity | what | timeline |
//! |---|---|---|
//! | `<study>/about`, `<study>/report` | title, description, report (Markdown) | static |
//! | `<study>/headline_numbers` | paper vs reproduced, tolerance, verdict (Markdown table) | static |
//! | `<study>/<panel>/<series>` | each series of each figure panel | `time` (s) for a time axis, else a sequence timeline named after the swept parameter |
//! | `<study>/<panel>/ref_<label>` | the panel's reference marks (paper value, experiment band, zero line) | as the panel |
//! | `<study>/simulation/<signal>` | Ū, P_c − P_a, w(0), w̄, V of the representative run | `time` (s) |
//! | `<study>/simulation/diaphragm_profile`, `.../orifice_profile` | w(r) and u₁(r) as bar charts over r | `time` (s) |
//!
//! A multi-figure study puts the figure id between study and panel. A sweep timeline
//! holds integers, so its values are written in a unit that makes them whole
//! ("orifice radius R_o (µm)"), see [`SweepTimeline`]. A blueprint with one tab per
//! study is sent when the recording is finished, so the viewer opens laid out.

use super::names::{SweepTimeline, slug, split_unit, time_axis_scale};
use super::trace::Trace;
use crate::experiment::{Experiment, StudyOutput};
use crate::figure::{Figure, MARKER_COLOR, Marker, Panel, SeriesStyle, palette_color};
use crate::output::results::{Quantity, ResultsFile};
use rerun::blueprint::{
    BarChartView, Blueprint, BlueprintActivation, ContainerLike, Grid, Horizontal, Tabs,
    TextDocumentView, TimePanel, TimeSeriesView, Vertical,
};
use rerun::components::MarkerShape;
use rerun::{
    BarChart, Color, RecordingStream, RecordingStreamBuilder, Scalars, SeriesLines, SeriesPoints,
    TextDocument, TimeColumn,
};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Application id of every recording (groups them in the viewer).
pub const APPLICATION_ID: &str = "microjet";
/// Name of the timeline of time histories, in seconds.
pub const TIME_TIMELINE: &str = "time";
/// Points drawn to show a vertical reference line on a time-series view, which has
/// no vertical lines of its own.
const VLINE_DOTS: usize = 15;

/// Errors of recording.
#[derive(Debug, Error)]
pub enum RecordError {
    /// `--rerun` without a viewer to stream to.
    #[error("{0}")]
    ViewerNotFound(String),
    /// The rerun SDK failed (file, connection, encoding).
    #[error("rerun: {0}")]
    Stream(#[from] rerun::RecordingStreamError),
    /// A flush did not complete.
    #[error("rerun: flushing the recording failed: {0}")]
    Flush(String),
}

/// Version of the rerun SDK this program was built with; the viewer must match it.
pub fn sdk_version() -> String {
    rerun::build_info().version.to_string()
}

/// How to get a viewer of the matching version, for messages.
pub fn install_hint() -> String {
    let v = sdk_version();
    format!(
        "Install the rerun viewer matching this program's rerun SDK ({v}), e.g. in a Python venv:\n\
         \x20   python3 -m venv .venv-rerun && .venv-rerun/bin/pip install rerun-sdk=={v}\n\
         \x20   export PATH=\"$PWD/.venv-rerun/bin:$PATH\"\n\
         (it renders with wgpu: a GPU driver or Vulkan; Mesa's software OpenGL is not enough), or write a file with `--save-rrd FILE` \
         and open it later with `rerun FILE`."
    )
}

/// The `rerun` executable on `PATH`, if any.
pub fn viewer_on_path() -> Option<PathBuf> {
    find_viewer(std::env::var_os("PATH").as_deref())
}

/// The `rerun` executable in a `PATH`-style list of folders, if any.
pub fn find_viewer(path_list: Option<&std::ffi::OsStr>) -> Option<PathBuf> {
    std::env::split_paths(path_list?)
        .map(|dir| dir.join("rerun"))
        .find(|p| is_executable(p))
}

/// The error of `--rerun` with no viewer to stream to, saying how to get one.
pub fn viewer_not_found() -> RecordError {
    RecordError::ViewerNotFound(format!(
        "no rerun viewer: nothing listens on 127.0.0.1:{} and there is no `rerun` on PATH.\n{}",
        rerun::DEFAULT_SERVER_PORT,
        install_hint()
    ))
}

fn is_executable(path: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt as _;
        std::fs::metadata(path).is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
    }
    #[cfg(not(unix))]
    {
        path.is_file()
    }
}

/// True when something listens on the default viewer port (a running viewer).
pub fn viewer_listening() -> bool {
    let addr = std::net::SocketAddr::from(([127, 0, 0, 1], rerun::DEFAULT_SERVER_PORT));
    std::net::TcpStream::connect_timeout(&addr, std::time::Duration::from_millis(300)).is_ok()
}

/// What a study's recording contains, for the blueprint.
#[derive(Debug, Clone, Default)]
struct StudyLayout {
    id: String,
    title: String,
    /// (view title, origin entity path, timeline).
    panels: Vec<(String, String, String)>,
    simulation: bool,
    orifice: bool,
}

/// Counts of what one call logged (for messages and tests).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RecordCounts {
    /// Series entities (figure series, reference marks, simulation signals).
    pub series: usize,
    /// Scalar values logged over all series.
    pub scalars: usize,
    /// Profile frames (bar charts) logged.
    pub profiles: usize,
}

/// A rerun recording of studies.
pub struct Recorder {
    rec: RecordingStream,
    layouts: Vec<StudyLayout>,
}

impl Recorder {
    fn builder() -> RecordingStreamBuilder {
        RecordingStreamBuilder::new(APPLICATION_ID).recording_name("microjet studies")
    }

    /// Writes the recording to an `.rrd` file.
    pub fn save(path: &Path) -> Result<Recorder, RecordError> {
        Ok(Self::with(Self::builder().save(path)?))
    }

    /// Streams to the viewer listening on the default port, or spawns one from the
    /// `rerun` executable on `PATH`; without either, a clear [`RecordError::ViewerNotFound`].
    pub fn spawn() -> Result<Recorder, RecordError> {
        if !viewer_listening() && viewer_on_path().is_none() {
            return Err(viewer_not_found());
        }
        Ok(Self::with(Self::builder().spawn()?))
    }

    /// Streams to a viewer at `url` (e.g. `rerun+http://127.0.0.1:9876/proxy`).
    pub fn connect(url: &str) -> Result<Recorder, RecordError> {
        Ok(Self::with(Self::builder().connect_grpc_opts(url)?))
    }

    /// Records into memory; the storage yields the messages (tests).
    pub fn memory() -> Result<(Recorder, rerun::sink::MemorySinkStorage), RecordError> {
        let (rec, storage) = Self::builder().memory()?;
        Ok((Self::with(rec), storage))
    }

    fn with(rec: RecordingStream) -> Recorder {
        Recorder {
            rec,
            layouts: vec![],
        }
    }

    /// The underlying stream.
    pub fn stream(&self) -> &RecordingStream {
        &self.rec
    }

    /// Logs a study's figures, numbers and report, and the representative run if given.
    pub fn record_study(
        &mut self,
        experiment: &Experiment,
        output: &StudyOutput,
        trace: Option<&Trace>,
    ) -> Result<RecordCounts, RecordError> {
        let f = &experiment.file;
        let study = slug(&f.id);
        let mut layout = StudyLayout {
            id: study.clone(),
            title: f.title.clone(),
            ..StudyLayout::default()
        };
        let mut counts = RecordCounts::default();
        let mut about = format!(
            "# {}\n\n{}\n\nKind `{}`, defined in `{}`.\n\n",
            f.title,
            f.description.trim(),
            f.kind.name(),
            experiment.path.display()
        );
        about.push_str(
            "Time histories are on the `time` timeline (seconds). A sweep is on a timeline named \
             after its swept parameter: pick that timeline in the time panel to see it.\n",
        );
        self.rec.log_static(
            format!("{study}/about"),
            &TextDocument::from_markdown(about),
        )?;
        self.rec.log_static(
            format!("{study}/headline_numbers"),
            &TextDocument::from_markdown(headline_table(&output.quantities)),
        )?;
        let mut report = output.report.trim().to_string();
        if !output.warnings.is_empty() {
            report.push_str("\n\n**Warnings**\n\n");
            for w in &output.warnings {
                let _ = writeln!(report, "- {w}");
            }
        }
        self.rec.log_static(
            format!("{study}/report"),
            &TextDocument::from_markdown(report),
        )?;
        let single = output.figures.len() == 1;
        for fig in &output.figures {
            let base = if single && fig.id == f.id {
                study.clone()
            } else {
                format!("{study}/{}", slug(&fig.id))
            };
            self.record_figure(&base, fig, &mut layout, &mut counts)?;
        }
        if let Some(trace) = trace {
            self.record_trace(&study, trace, &mut counts)?;
            layout.simulation = true;
            layout.orifice = !trace.orifice_radii.is_empty();
        }
        self.layouts.push(layout);
        Ok(counts)
    }

    /// Logs that a study failed, so the recording says why it has no data.
    pub fn record_failure(
        &mut self,
        experiment: &Experiment,
        message: &str,
    ) -> Result<(), RecordError> {
        let f = &experiment.file;
        let study = slug(&f.id);
        self.rec.log_static(
            format!("{study}/about"),
            &TextDocument::from_markdown(format!(
                "# {}\n\n**This study failed:** {message}\n",
                f.title
            )),
        )?;
        self.layouts.push(StudyLayout {
            id: study,
            title: f.title.clone(),
            ..StudyLayout::default()
        });
        Ok(())
    }

    /// Logs the merged paper-vs-reproduced table of every study as `summary`.
    pub fn record_summary(&mut self, results: &ResultsFile) -> Result<(), RecordError> {
        let (pass, miss, info) = results.tally();
        let text = format!(
            "# Paper vs reproduced\n\n{pass} within tolerance, {miss} outside it, {info} without a paper value.\n\n{}",
            results.table_markdown()
        );
        self.rec
            .log_static("summary", &TextDocument::from_markdown(text))?;
        Ok(())
    }

    fn record_figure(
        &mut self,
        base: &str,
        fig: &Figure,
        layout: &mut StudyLayout,
        counts: &mut RecordCounts,
    ) -> Result<(), RecordError> {
        let mut used = std::collections::HashSet::new();
        for (pi, panel) in fig.panels.iter().enumerate() {
            let mut name = if panel.title.trim().is_empty() {
                slug(split_unit(&panel.y.label).0)
            } else {
                slug(&panel.title)
            };
            if !used.insert(name.clone()) {
                name = format!("{name}_{pi}");
                used.insert(name.clone());
            }
            let origin = format!("{base}/{name}");
            let axis = PanelAxis::of(panel);
            let what = if panel.title.trim().is_empty() {
                format!("{} vs {}", panel.y.label, panel.x.label)
            } else {
                format!("{}: {} vs {}", panel.title, panel.y.label, panel.x.label)
            };
            // Titles are cut to the view's width: the timeline to pick goes first.
            let (title, timeline) = match &axis {
                PanelAxis::Sweep(t) => (format!("[timeline: {}] {what}", t.name), t.name.clone()),
                PanelAxis::Time(_) => (what, TIME_TIMELINE.to_string()),
            };
            layout
                .panels
                .push((format!("{}: {title}", layout.id), origin.clone(), timeline));
            self.record_panel(&origin, panel, &axis, counts)?;
        }
        Ok(())
    }

    fn record_panel(
        &self,
        origin: &str,
        panel: &Panel,
        axis: &PanelAxis,
        counts: &mut RecordCounts,
    ) -> Result<(), RecordError> {
        let mut used = std::collections::HashSet::new();
        let mut unique = |s: String| {
            let mut name = s.clone();
            let mut k = 2;
            while !used.insert(name.clone()) {
                name = format!("{s}_{k}");
                k += 1;
            }
            name
        };
        let (y_name, y_unit) = split_unit(&panel.y.label);
        for (si, series) in panel.series.iter().enumerate() {
            let label = if series.name.trim().is_empty() {
                panel.y.label.clone()
            } else {
                series.name.clone()
            };
            let path = format!("{origin}/{}", unique(slug(&label)));
            let color = rgb(palette_color(panel.series_color_index(si)));
            let display = match y_unit {
                Some(u) if !label.contains(u) => format!("{label} [{y_name}, {u}]"),
                _ => label,
            };
            match series.style {
                SeriesStyle::Markers => self.rec.log_static(
                    path.as_str(),
                    &SeriesPoints::new()
                        .with_names([display])
                        .with_colors([color])
                        .with_markers([MarkerShape::Circle])
                        .with_marker_sizes([3.0f32]),
                )?,
                style => self.rec.log_static(
                    path.as_str(),
                    &SeriesLines::new()
                        .with_names([display])
                        .with_colors([color])
                        .with_widths([if style == SeriesStyle::Dashed {
                            1.0f32
                        } else {
                            2.0
                        }]),
                )?,
            }
            let points: Vec<[f64; 2]> = series
                .points
                .iter()
                .copied()
                .filter(|[x, y]| x.is_finite() && y.is_finite())
                .collect();
            counts.scalars += self.send_points(&path, axis, &points)?;
            counts.series += 1;
        }
        // The x extent of the data, to draw horizontal reference lines across it.
        let xs = panel
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p[0]))
            .filter(|x| x.is_finite());
        let (x_min, x_max) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
        let ys = panel
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p[1]))
            .filter(|y| y.is_finite());
        let (y_min, y_max) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
            (a.min(y), b.max(y))
        });
        let have_extent = x_min <= x_max && y_min <= y_max;
        for marker in &panel.markers {
            let color = rgb(marker.color().map_or(MARKER_COLOR, palette_color));
            let path = format!(
                "{origin}/{}",
                unique(format!("ref_{}", slug(marker.label())))
            );
            let vertical = |x: f64| -> Vec<[f64; 2]> {
                (0..VLINE_DOTS)
                    .map(|i| {
                        let s = i as f64 / (VLINE_DOTS - 1) as f64;
                        [x, y_min + s * (y_max - y_min)]
                    })
                    .collect()
            };
            let (points, line) = match *marker {
                Marker::HLine { y, .. } if have_extent => (vec![[x_min, y], [x_max, y]], true),
                Marker::VLine { x, .. } if have_extent => (vertical(x), false),
                Marker::VBand { x0, x1, .. } if have_extent => {
                    let mut p = vertical(x0);
                    p.extend(vertical(x1));
                    (p, false)
                }
                Marker::Point { x, y, .. } => (vec![[x, y]], false),
                _ => continue,
            };
            let name = format!("reference: {}", marker.label());
            if line {
                self.rec.log_static(
                    path.as_str(),
                    &SeriesLines::new()
                        .with_names([name])
                        .with_colors([color])
                        .with_widths([1.0f32]),
                )?;
            } else {
                self.rec.log_static(
                    path.as_str(),
                    &SeriesPoints::new()
                        .with_names([name])
                        .with_colors([color])
                        .with_markers([if matches!(marker, Marker::Point { .. }) {
                            MarkerShape::Diamond
                        } else {
                            MarkerShape::Circle
                        }])
                        .with_marker_sizes([if matches!(marker, Marker::Point { .. }) {
                            5.0f32
                        } else {
                            1.5
                        }]),
                )?;
            }
            let points: Vec<[f64; 2]> = points
                .into_iter()
                .filter(|[x, y]| x.is_finite() && y.is_finite())
                .collect();
            counts.scalars += self.send_points(&path, axis, &points)?;
            counts.series += 1;
        }
        Ok(())
    }

    /// Sends `[x, y]` points of one series on the panel's timeline; returns how many.
    fn send_points(
        &self,
        path: &str,
        axis: &PanelAxis,
        points: &[[f64; 2]],
    ) -> Result<usize, RecordError> {
        if points.is_empty() {
            return Ok(0);
        }
        let index = match axis {
            PanelAxis::Time(seconds_per_unit) => TimeColumn::new_duration_secs(
                TIME_TIMELINE,
                points.iter().map(|p| p[0] * seconds_per_unit),
            ),
            PanelAxis::Sweep(t) => {
                let ticks: Vec<i64> = points.iter().map(|p| t.tick(p[0])).collect();
                // A sweep timeline is named after its axis label, never empty.
                let name = rerun::TimelineName::try_new(&t.name)
                    .unwrap_or_else(|_| rerun::TimelineName::from("swept parameter"));
                TimeColumn::new_sequence(name, ticks)
            }
        };
        let values = Scalars::new(points.iter().map(|p| p[1]));
        self.rec.send_columns(
            path,
            [index],
            values.columns_of_unit_batches().map_err(serialization)?,
        )?;
        Ok(points.len())
    }

    fn record_trace(
        &self,
        study: &str,
        trace: &Trace,
        counts: &mut RecordCounts,
    ) -> Result<(), RecordError> {
        let base = format!("{study}/simulation");
        let mut notes = trace.plan.description.clone();
        notes.push_str(
            "\n\nThe profiles are bar charts over the radius r: scrub the `time` timeline to watch \
             them evolve. w(r) is the diaphragm deflection (positive into the cavity); u₁(r) is \
             the orifice inlet velocity profile (positive out of the cavity).",
        );
        self.rec
            .log_static(format!("{base}/notes"), &TextDocument::from_markdown(notes))?;
        let coupled = !trace.orifice_radii.is_empty();
        type Pick = fn(&crate::model::actuator::Sample, f64) -> f64;
        let mut signals: Vec<(&str, &str, Pick, usize)> = vec![
            (
                "centre_deflection",
                "w(0) centre deflection (µm)",
                |s, _| s.centre_deflection * 1e6,
                2,
            ),
            (
                "mean_deflection",
                "w̄ mean deflection = ΔV/(πR_d²) (µm)",
                |s, _| s.mean_deflection * 1e6,
                4,
            ),
            ("drive_voltage", "V drive voltage (V)", |s, _| s.voltage, 5),
        ];
        if coupled {
            signals.insert(
                0,
                (
                    "jet_velocity",
                    "Ū jet velocity, outlet cross-section mean (m/s)",
                    |s, _| s.jet_velocity,
                    0,
                ),
            );
            signals.insert(
                1,
                (
                    "cavity_pressure",
                    "P_c − P_a cavity gauge pressure (Pa)",
                    |s, pa| s.cavity_pressure - pa,
                    1,
                ),
            );
        }
        let times: Vec<f64> = trace.samples.iter().map(|s| s.time).collect();
        for (name, label, pick, color) in signals {
            let path = format!("{base}/{name}");
            self.rec.log_static(
                path.as_str(),
                &SeriesLines::new()
                    .with_names([label])
                    .with_colors([rgb(palette_color(color))])
                    .with_widths([2.0f32]),
            )?;
            let values = Scalars::new(
                trace
                    .samples
                    .iter()
                    .map(|s| pick(s, trace.ambient_pressure)),
            );
            self.rec.send_columns(
                path.as_str(),
                [TimeColumn::new_duration_secs(
                    TIME_TIMELINE,
                    times.iter().copied(),
                )],
                values.columns_of_unit_batches().map_err(serialization)?,
            )?;
            counts.series += 1;
            counts.scalars += times.len();
        }
        let r_mm: Vec<f64> = trace.diaphragm_radii.iter().map(|r| r * 1e3).collect();
        let r_um: Vec<f64> = trace.orifice_radii.iter().map(|r| r * 1e6).collect();
        let width = |r: &[f64]| -> Vec<f32> {
            let dr = if r.len() > 1 {
                (r[r.len() - 1] - r[0]) / (r.len() - 1) as f64
            } else {
                1.0
            };
            vec![(0.9 * dr) as f32; r.len()]
        };
        let (w_widths, u_widths) = (width(&r_mm), width(&r_um));
        for frame in &trace.frames {
            self.rec.set_duration_secs(TIME_TIMELINE, frame.time);
            let w_um: Vec<f64> = frame.deflection.iter().map(|w| w * 1e6).collect();
            self.rec.log(
                format!("{base}/diaphragm_profile"),
                &BarChart::new(w_um)
                    .with_abscissa(r_mm.clone())
                    .with_widths(w_widths.clone())
                    .with_color(rgb(palette_color(2))),
            )?;
            if coupled {
                self.rec.log(
                    format!("{base}/orifice_profile"),
                    &BarChart::new(frame.orifice_velocity.clone())
                        .with_abscissa(r_um.clone())
                        .with_widths(u_widths.clone())
                        .with_color(rgb(palette_color(0))),
                )?;
            }
            counts.profiles += 1;
        }
        self.rec.reset_time();
        Ok(())
    }

    /// Sends the blueprint (one tab per study) and flushes; call once at the end.
    pub fn finish(self) -> Result<(), RecordError> {
        if !self.layouts.is_empty() {
            self.blueprint()
                .send(&self.rec, BlueprintActivation::default())?;
        }
        self.rec
            .flush_blocking()
            .map_err(|e| RecordError::Flush(e.to_string()))
    }

    /// The timeline the viewer opens on: the first figure panel's, since the study's
    /// own figure matters more than the representative run (which is on `time`).
    fn first_timeline(&self) -> String {
        self.layouts
            .iter()
            .flat_map(|l| l.panels.iter())
            .map(|(_, _, t)| t.clone())
            .next()
            .unwrap_or_else(|| TIME_TIMELINE.to_string())
    }

    fn blueprint(&self) -> Blueprint {
        let mut tabs: Vec<ContainerLike> = vec![];
        for l in &self.layouts {
            let figure: Vec<ContainerLike> = l
                .panels
                .iter()
                .map(|(title, origin, _)| {
                    TimeSeriesView::new(title.clone())
                        .with_origin(origin.as_str())
                        .into()
                })
                .collect();
            let mut plots: Vec<ContainerLike> = vec![];
            if l.simulation {
                let base = format!("{}/simulation", l.id);
                // One view per unit, so that no axis mixes µm with volts or pascals.
                let mut signals = vec![
                    (
                        "deflection w(0), w̄ (µm)",
                        vec!["centre_deflection", "mean_deflection"],
                    ),
                    ("drive voltage V (V)", vec!["drive_voltage"]),
                ];
                if l.orifice {
                    signals.insert(0, ("jet velocity Ū (m/s)", vec!["jet_velocity"]));
                    signals.insert(
                        1,
                        (
                            "cavity gauge pressure P_c − P_a (Pa)",
                            vec!["cavity_pressure"],
                        ),
                    );
                }
                for (what, leaves) in signals {
                    let contents: Vec<String> = leaves
                        .iter()
                        .map(|leaf| format!("+ /{base}/{leaf}"))
                        .collect();
                    plots.push(
                        TimeSeriesView::new(format!(
                            "{}: representative run, {what} vs time",
                            l.id
                        ))
                        .with_origin(base.as_str())
                        .with_contents(contents)
                        .into(),
                    );
                }
                plots.push(
                    BarChartView::new(format!("{}: diaphragm deflection w (µm) vs r (mm)", l.id))
                        .with_origin(format!("{base}/diaphragm_profile").as_str())
                        .into(),
                );
                if l.orifice {
                    plots.push(
                        BarChartView::new(format!(
                            "{}: orifice inlet velocity u₁ (m/s) vs r (µm)",
                            l.id
                        ))
                        .with_origin(format!("{base}/orifice_profile").as_str())
                        .into(),
                    );
                }
            }
            let mut texts: Vec<ContainerLike> = vec![
                TextDocumentView::new(format!("{}: headline numbers", l.id))
                    .with_origin(format!("{}/headline_numbers", l.id).as_str())
                    .into(),
                TextDocumentView::new(format!("{}: about", l.id))
                    .with_origin(format!("{}/about", l.id).as_str())
                    .into(),
            ];
            if l.simulation {
                texts.push(
                    TextDocumentView::new(format!("{}: representative run", l.id))
                        .with_origin(format!("{}/simulation/notes", l.id).as_str())
                        .into(),
                );
            }
            // The figure on top and largest, the representative run below, text last.
            let mut column: Vec<ContainerLike> = vec![];
            let mut shares = vec![];
            if !figure.is_empty() {
                column.push(Grid::new(figure).into());
                shares.push(3.0);
            }
            if !plots.is_empty() {
                column.push(Horizontal::new(plots).into());
                shares.push(2.0);
            }
            column.push(Horizontal::new(texts).into());
            shares.push(2.0);
            tabs.push(
                Vertical::new(column)
                    .with_row_shares(shares)
                    .with_name(format!("{}: {}", l.id, l.title))
                    .into(),
            );
        }
        tabs.push(
            TextDocumentView::new("all studies: paper vs reproduced")
                .with_origin("summary")
                .into(),
        );
        Blueprint::new(Tabs::new(tabs))
            .with_time_panel(TimePanel::new().with_timeline(self.first_timeline()))
    }
}

/// How a panel's x axis maps onto rerun's timelines.
#[derive(Debug, Clone)]
enum PanelAxis {
    /// A time axis: x × this factor is seconds on [`TIME_TIMELINE`].
    Time(f64),
    /// A swept parameter: its own sequence timeline.
    Sweep(SweepTimeline),
}

impl PanelAxis {
    fn of(panel: &Panel) -> PanelAxis {
        match time_axis_scale(&panel.x.label) {
            Some(scale) => PanelAxis::Time(scale),
            None => {
                let xs: Vec<f64> = panel
                    .series
                    .iter()
                    .flat_map(|s| s.points.iter().map(|p| p[0]))
                    .collect();
                PanelAxis::Sweep(SweepTimeline::for_axis(&panel.x.label, &xs))
            }
        }
    }
}

fn serialization(e: rerun::SerializationError) -> RecordError {
    RecordError::Stream(e.into())
}

/// A figure colour for rerun's dark background: near-black (the reference grey, the
/// palette's black) becomes light grey, everything else is kept.
fn rgb([r, g, b]: [u8; 3]) -> Color {
    let luma = 0.299 * r as f64 + 0.587 * g as f64 + 0.114 * b as f64;
    if luma < 80.0 {
        Color::from_rgb(200, 200, 200)
    } else {
        Color::from_rgb(r, g, b)
    }
}

/// The study's numbers as a Markdown table.
fn headline_table(quantities: &[Quantity]) -> String {
    if quantities.is_empty() {
        return "This study reports no headline numbers.".into();
    }
    let mut md = String::from(
        "| result | reproduced | unit | paper | tolerance | verdict | paper's source |\n|---|---|---|---|---|---|---|\n",
    );
    for q in quantities {
        let paper = q.paper.map_or("—".into(), |p| format!("{p}"));
        let tol = q.tolerance.map_or("—".into(), |t| format!("± {t}"));
        let verdict = match q.pass {
            Some(true) => "pass",
            Some(false) => "**MISS**",
            None => "—",
        };
        let _ = writeln!(
            md,
            "| `{}` | {} | {} | {paper} | {tol} | {verdict} | {} |",
            q.id,
            crate::format::sig(q.value, 6),
            q.unit,
            q.paper_note.replace('|', "\\|")
        );
    }
    md
}
