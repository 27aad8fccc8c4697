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
//! | `<study>/<panel>/<series>` of bars | a histogram or a set of indices as a bar chart over x | static |
//! | `<study>/simulation/<signal>` | Ū, P_c − P_a, w(0), w̄, V of the representative run | `time` (s) |
//! | `<study>/simulation/diaphragm_profile`, `.../orifice_profile` | w(r) and u₁(r) as bar charts over r | `time` (s) |
//!
//! A multi-figure study puts the figure id between study and panel. A sweep timeline
//! holds integers, so its values are written in a unit that makes them whole
//! ("orifice radius R_o (µm)"), see [`SweepTimeline`](crate::record::names::SweepTimeline). A blueprint with one tab per
//! study is sent when the recording is finished, so the viewer opens laid out.

mod blueprint;
mod panels;
mod run;

use super::names::slug;
use super::trace::Trace;
use crate::experiment::{Experiment, StudyOutput};
use crate::output::results::{Quantity, ResultsFile};
use rerun::blueprint::BlueprintActivation;
use rerun::{Color, RecordingStream, RecordingStreamBuilder, TextDocument};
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
    /// Bar series of the figures: (view title, entity path).
    bar_charts: Vec<(String, String)>,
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
        let (paper, tol, verdict) = q.paper_cells();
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
