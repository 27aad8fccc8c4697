//! The desktop viewer: every study of `experiments/`, its figure, its headline numbers
//! against the paper, and its parameters, with re-runs in the background.
//!
//! [`Viewer`] is a plain egui type with `fn ui(&mut self, ui: &mut egui::Ui)`; the
//! `viewer` binary is a thin eframe shell around it, and the UI tests drive the same
//! type headless with egui_kittest. It opens on what `reproduce` already wrote (no
//! computation at start-up) and says when those results are missing or stale.
//!
//! Layout: the study list on the left, the figure and the table in the middle, the
//! parameters, Run/Cancel, export and "open in rerun" on the right.

pub mod catalog;
pub mod params;
pub mod plot;
pub mod runner;

use crate::experiment::{Experiment, StudyOutput};
use crate::figure::Figure;
use crate::output::results::Quantity;
use catalog::{Catalog, Freshness, ResultsState, StudyEntry};
use egui::{Color32, RichText, Ui};
use params::ParamEditor;
use runner::{RunEnd, RunHandle};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const GREEN: Color32 = Color32::from_rgb(0, 140, 70);
const RED: Color32 = Color32::from_rgb(200, 40, 40);
const AMBER: Color32 = Color32::from_rgb(190, 120, 0);

/// Where the viewer reads and writes.
#[derive(Debug, Clone)]
pub struct ViewerConfig {
    /// The experiment files (`experiments/`).
    pub experiments_dir: PathBuf,
    /// What `reproduce` wrote (`figures/`).
    pub results_dir: PathBuf,
    /// Where exports go.
    pub export_dir: PathBuf,
}

impl Default for ViewerConfig {
    fn default() -> Self {
        ViewerConfig {
            experiments_dir: PathBuf::from("experiments"),
            results_dir: PathBuf::from("figures"),
            export_dir: PathBuf::from("exports"),
        }
    }
}

/// A run made in this window.
struct LocalRun {
    output: StudyOutput,
    compute_s: f64,
    finished: Instant,
    edited: bool,
    experiment: Experiment,
}

/// A message under the controls.
#[derive(Debug, Clone)]
enum Notice {
    Info(String),
    Error(String),
}

/// Per-study state of the window.
struct StudyState {
    editor: Result<ParamEditor, String>,
    run: Option<RunHandle>,
    local: Option<LocalRun>,
    figure: usize,
    notice: Option<Notice>,
}

impl StudyState {
    fn new(entry: &StudyEntry) -> StudyState {
        let editor = match &entry.experiment {
            Ok(_) => ParamEditor::new(&entry.path, &entry.text),
            Err(e) => Err(e.clone()),
        };
        StudyState {
            editor,
            run: None,
            local: None,
            figure: 0,
            notice: None,
        }
    }
}

/// The viewer.
pub struct Viewer {
    config: ViewerConfig,
    catalog: Catalog,
    states: Vec<StudyState>,
    selected: Option<usize>,
    export_dir_text: String,
    #[cfg(feature = "rerun")]
    rerun: Option<std::sync::mpsc::Receiver<Result<String, String>>>,
    /// A rerun viewer can be reached (checked at start and on Reload).
    #[cfg(feature = "rerun")]
    rerun_available: bool,
}

#[cfg(feature = "rerun")]
fn rerun_reachable() -> bool {
    crate::record::stream::viewer_on_path().is_some() || crate::record::stream::viewer_listening()
}

impl Viewer {
    /// Opens on the studies of `config.experiments_dir` and the results in
    /// `config.results_dir`; reads files only, computes nothing.
    pub fn new(config: ViewerConfig) -> Viewer {
        let catalog = Catalog::load(&config.experiments_dir, &config.results_dir);
        let states = catalog.entries.iter().map(StudyState::new).collect();
        let selected = (!catalog.entries.is_empty()).then_some(0);
        Viewer {
            export_dir_text: config.export_dir.display().to_string(),
            config,
            catalog,
            states,
            selected,
            #[cfg(feature = "rerun")]
            rerun: None,
            #[cfg(feature = "rerun")]
            rerun_available: rerun_reachable(),
        }
    }

    /// Re-reads the experiment files and the results, keeping runs in progress and
    /// the selection (by id).
    pub fn reload(&mut self) {
        let selected_id = self.selected.map(|i| self.catalog.entries[i].id.clone());
        let catalog = Catalog::load(&self.config.experiments_dir, &self.config.results_dir);
        let mut old: Vec<(String, StudyState)> = self
            .catalog
            .entries
            .iter()
            .map(|e| e.id.clone())
            .zip(std::mem::take(&mut self.states))
            .collect();
        self.states = catalog
            .entries
            .iter()
            .map(|e| {
                let fresh = StudyState::new(e);
                match old.iter().position(|(id, _)| *id == e.id) {
                    // A definition changed on disk: new parameters, but keep a running job.
                    Some(k) => {
                        let (_, mut s) = old.swap_remove(k);
                        s.editor = fresh.editor;
                        s
                    }
                    None => fresh,
                }
            })
            .collect();
        self.selected = selected_id
            .and_then(|id| catalog.entries.iter().position(|e| e.id == id))
            .or((!catalog.entries.is_empty()).then_some(0));
        self.catalog = catalog;
        #[cfg(feature = "rerun")]
        {
            self.rerun_available = rerun_reachable();
        }
    }

    /// The studies listed.
    pub fn catalog(&self) -> &Catalog {
        &self.catalog
    }

    /// Selects study `id`; false if there is none.
    pub fn select(&mut self, id: &str) -> bool {
        match self.catalog.entries.iter().position(|e| e.id == id) {
            Some(i) => {
                self.selected = Some(i);
                true
            }
            None => false,
        }
    }

    /// True while any study runs.
    pub fn running(&self) -> bool {
        self.states.iter().any(|s| s.run.is_some())
    }

    /// The headline numbers shown for the selected study: this window's last run,
    /// else what `reproduce` wrote.
    pub fn shown_quantities(&self) -> &[Quantity] {
        let Some(i) = self.selected else { return &[] };
        match &self.states[i].local {
            Some(run) => &run.output.quantities,
            None => &self.catalog.entries[i].stored.quantities,
        }
    }

    /// The text of a study in the list.
    pub fn list_label(entry: &StudyEntry) -> String {
        format!("{}: {}", entry.id, entry.title)
    }

    fn poll(&mut self) {
        for s in &mut self.states {
            let Some(end) = s.run.as_ref().and_then(RunHandle::poll) else {
                continue;
            };
            let Some(handle) = s.run.take() else { continue };
            let edited = s.editor.as_ref().is_ok_and(|e| e.edited());
            match end {
                RunEnd::Done(output, compute_s) => {
                    s.notice = Some(Notice::Info(format!(
                        "Run finished in {compute_s:.2} s; the figure and the table show its results."
                    )));
                    s.local = Some(LocalRun {
                        output: *output,
                        compute_s,
                        finished: Instant::now(),
                        edited,
                        experiment: handle.experiment,
                    });
                    s.figure = 0;
                }
                RunEnd::Cancelled => {
                    s.notice = Some(Notice::Info(
                        "Run cancelled; the results shown are unchanged.".into(),
                    ));
                }
                RunEnd::Failed(message) => {
                    s.notice = Some(Notice::Error(format!("Run failed: {message}")));
                }
            }
        }
        #[cfg(feature = "rerun")]
        if let Some(rx) = &self.rerun
            && let Ok(result) = rx.try_recv()
        {
            self.rerun = None;
            if let Some(i) = self.selected {
                self.states[i].notice = Some(match result {
                    Ok(m) => Notice::Info(m),
                    Err(m) => Notice::Error(m),
                });
            }
        }
    }

    /// Draws the whole window into `ui`.
    pub fn ui(&mut self, ui: &mut Ui) {
        self.poll();
        egui::Panel::top("viewer_top").show(ui, |ui| self.top_ui(ui));
        egui::Panel::left("viewer_studies")
            .resizable(true)
            .default_size(270.0)
            .show(ui, |ui| self.list_ui(ui));
        if let Some(i) = self.selected {
            egui::Panel::right("viewer_controls")
                .resizable(true)
                .default_size(360.0)
                .show(ui, |ui| {
                    egui::ScrollArea::vertical().show(ui, |ui| self.controls_ui(ui, i));
                });
        }
        egui::CentralPanel::default().show(ui, |ui| match self.selected {
            Some(i) => self.study_ui(ui, i),
            None => {
                ui.heading("No studies");
                ui.label(format!(
                    "There is no experiment file in {}.",
                    self.config.experiments_dir.display()
                ));
            }
        });
        let waiting = self.running();
        #[cfg(feature = "rerun")]
        let waiting = waiting || self.rerun.is_some();
        if waiting {
            // Poll the background work; the window stays responsive in between.
            ui.ctx().request_repaint_after(Duration::from_millis(100));
        }
    }

    fn top_ui(&mut self, ui: &mut Ui) {
        ui.horizontal(|ui| {
            ui.heading("microjet viewer");
            ui.label("Lockerby & Carpenter, \"Modeling and Design of Microjet Actuators\"");
            if ui
                .button("Reload")
                .on_hover_text("Re-read the experiment files and the results on disk")
                .clicked()
            {
                self.reload();
            }
        });
        ui.label(format!(
            "Studies from {} · results from {}",
            self.config.experiments_dir.display(),
            self.config.results_dir.display()
        ));
        if let Some(e) = &self.catalog.listing_error {
            ui.colored_label(RED, e);
        }
        match &self.catalog.results {
            ResultsState::Loaded => {}
            ResultsState::Missing(m) => {
                ui.colored_label(AMBER, m);
            }
            ResultsState::Unreadable(m) => {
                ui.colored_label(RED, m);
            }
        }
    }

    fn list_ui(&mut self, ui: &mut Ui) {
        ui.heading("Studies");
        egui::ScrollArea::vertical().show(ui, |ui| {
            for (i, entry) in self.catalog.entries.iter().enumerate() {
                let selected = self.selected == Some(i);
                if ui
                    .selectable_label(selected, Self::list_label(entry))
                    .clicked()
                {
                    self.selected = Some(i);
                }
                let state = &self.states[i];
                let (word, colour) = if entry.experiment.is_err() {
                    ("invalid file".to_string(), RED)
                } else if state.run.is_some() {
                    ("running…".to_string(), AMBER)
                } else if state.local.is_some() {
                    ("run in this window".to_string(), GREEN)
                } else {
                    let f = &entry.stored.freshness;
                    let c = match f {
                        Freshness::Fresh => GREEN,
                        Freshness::Stale(_) => AMBER,
                        Freshness::Missing(_) => RED,
                    };
                    (format!("results {}", f.word()), c)
                };
                ui.label(RichText::new(format!("    {word}")).small().color(colour));
            }
        });
    }

    fn study_ui(&mut self, ui: &mut Ui, i: usize) {
        let entry = &self.catalog.entries[i];
        let state = &mut self.states[i];
        ui.heading(&entry.title);
        ui.label(
            RichText::new(format!(
                "{} · {}",
                entry.path.display(),
                match &entry.experiment {
                    Ok(e) => format!("kind {}", e.file.kind.name()),
                    Err(_) => "invalid file".into(),
                }
            ))
            .small(),
        );
        if let Err(e) = &entry.experiment {
            ui.colored_label(RED, format!("This experiment file cannot be used:\n{e}"));
        }
        if let Ok(e) = &entry.experiment
            && !e.file.description.trim().is_empty()
        {
            egui::CollapsingHeader::new("Description")
                .default_open(false)
                .show(ui, |ui| ui.label(e.file.description.trim()));
        }
        // What is shown: this window's last run, else what reproduce wrote.
        let (figures, quantities, report, warnings): (&[Figure], &[Quantity], &str, &[String]) =
            match &state.local {
                Some(run) => {
                    ui.colored_label(
                        GREEN,
                        format!(
                            "Showing this window's run ({} s of compute, {} s ago{}); not written to {}.",
                            plot::format_value(run.compute_s),
                            run.finished.elapsed().as_secs(),
                            if run.edited {
                                ", with edited parameters"
                            } else {
                                ""
                            },
                            self.config.results_dir.display()
                        ),
                    );
                    (
                        run.output.figures.as_slice(),
                        run.output.quantities.as_slice(),
                        run.output.report.as_str(),
                        run.output.warnings.as_slice(),
                    )
                }
                None => {
                    let stored = &entry.stored;
                    match &stored.freshness {
                        Freshness::Fresh => {
                            ui.colored_label(
                                GREEN,
                                format!(
                                    "Showing the results reproduce wrote to {}.",
                                    self.config.results_dir.display()
                                ),
                            );
                        }
                        Freshness::Stale(why) => {
                            ui.colored_label(AMBER, format!("Stale results: {why}"));
                        }
                        Freshness::Missing(why) => {
                            ui.colored_label(RED, format!("Missing results: {why}"));
                        }
                    }
                    for p in &stored.problems {
                        ui.colored_label(RED, p);
                    }
                    (
                        stored.figures.as_slice(),
                        stored.quantities.as_slice(),
                        stored.report.as_str(),
                        &[],
                    )
                }
            };
        if figures.len() > 1 {
            ui.horizontal(|ui| {
                for (k, f) in figures.iter().enumerate() {
                    if ui.selectable_label(state.figure == k, &f.id).clicked() {
                        state.figure = k;
                    }
                }
            });
        }
        let figure = figures.get(state.figure.min(figures.len().saturating_sub(1)));
        let table_height = (quantities.len() as f32 * 22.0 + 60.0).min(260.0);
        if let Some(fig) = figure {
            ui.label(RichText::new(&fig.title).strong());
            let plot_height = (ui.available_height() - table_height - 40.0).max(260.0);
            ui.allocate_ui(egui::vec2(ui.available_width(), plot_height), |ui| {
                plot::figure_ui(ui, fig, &format!("study{i}"));
            });
        } else {
            ui.label("No figure to show.");
        }
        egui::ScrollArea::vertical()
            .id_salt("below_plot")
            .show(ui, |ui| {
                ui.label(RichText::new("Headline numbers").strong());
                quantities_ui(ui, quantities);
                if !warnings.is_empty() {
                    ui.label(RichText::new("Warnings").strong());
                    for w in warnings {
                        ui.colored_label(AMBER, w);
                    }
                }
                if !report.trim().is_empty() {
                    egui::CollapsingHeader::new("Report")
                        .default_open(false)
                        .show(ui, |ui| ui.label(report.trim()));
                }
            });
    }

    fn controls_ui(&mut self, ui: &mut Ui, i: usize) {
        ui.heading("Parameters");
        let state = &mut self.states[i];
        let running = state.run.is_some();
        match &mut state.editor {
            Ok(editor) => {
                ui.add_enabled_ui(!running, |ui| {
                    editor.ui(ui);
                });
                ui.horizontal(|ui| {
                    let runnable = editor.experiment().is_ok() && !running;
                    if ui
                        .add_enabled(runnable, egui::Button::new("Run"))
                        .on_hover_text("Re-simulate with these parameters in the background")
                        .clicked()
                        && let Ok(exp) = editor.experiment()
                    {
                        state.run = Some(RunHandle::start(exp.clone()));
                        state.notice = None;
                    }
                    if ui
                        .add_enabled(!running && editor.edited(), egui::Button::new("Reset"))
                        .on_hover_text("Back to the experiment file's values")
                        .clicked()
                    {
                        editor.reset();
                    }
                });
            }
            Err(e) => {
                ui.colored_label(RED, format!("No parameters: {e}"));
            }
        }
        if let Some(run) = &state.run {
            let frac = run.fraction();
            ui.add(
                egui::ProgressBar::new(frac)
                    .text(format!(
                        "{} {:.0} % · {:.1} s",
                        if run.cancelling() {
                            "cancelling…"
                        } else {
                            "running…"
                        },
                        100.0 * frac,
                        run.elapsed().as_secs_f64()
                    ))
                    .show_percentage(),
            );
            if ui
                .add_enabled(!run.cancelling(), egui::Button::new("Cancel"))
                .clicked()
            {
                run.cancel();
            }
        }
        match &state.notice {
            Some(Notice::Info(m)) => {
                ui.colored_label(GREEN, m);
            }
            Some(Notice::Error(m)) => {
                ui.colored_label(RED, m);
            }
            None => {}
        }
        ui.separator();
        ui.heading("Export");
        let l = ui.label("export folder");
        ui.text_edit_singleline(&mut self.export_dir_text)
            .labelled_by(l.id);
        let figure = self.current_figure(i).cloned();
        ui.horizontal(|ui| {
            for (label, ext) in [
                ("Export PNG", "png"),
                ("Export SVG", "svg"),
                ("Export CSV", "csv"),
            ] {
                if ui
                    .add_enabled(figure.is_some(), egui::Button::new(label))
                    .on_hover_text("The figure shown, drawn by the same code as reproduce")
                    .clicked()
                    && let Some(fig) = &figure
                {
                    let dir = PathBuf::from(self.export_dir_text.trim());
                    self.states[i].notice = Some(match export(fig, &dir, ext) {
                        Ok(p) => Notice::Info(format!("Wrote {}", p.display())),
                        Err(e) => Notice::Error(format!("Export failed: {e}")),
                    });
                }
            }
        });
        #[cfg(feature = "rerun")]
        self.rerun_ui(ui, i);
    }

    fn current_figure(&self, i: usize) -> Option<&Figure> {
        let s = &self.states[i];
        let figures = match &s.local {
            Some(run) => &run.output.figures,
            None => &self.catalog.entries[i].stored.figures,
        };
        figures.get(s.figure.min(figures.len().saturating_sub(1)))
    }

    #[cfg(feature = "rerun")]
    fn rerun_ui(&mut self, ui: &mut Ui, i: usize) {
        use crate::record::stream::install_hint;
        ui.separator();
        ui.heading("rerun");
        let available = self.rerun_available;
        let valid = self.states[i].local.is_some() || self.catalog.entries[i].experiment.is_ok();
        let enabled = available && self.rerun.is_none() && valid;
        let button = ui.add_enabled(enabled, egui::Button::new("Open in rerun"));
        let button = if available {
            button.on_hover_text(
                "Stream this study (figure, numbers, and a representative run with the \
                 evolving profiles w(r), u(r)) to the rerun viewer",
            )
        } else {
            button.on_disabled_hover_text(format!("No rerun viewer found.\n{}", install_hint()))
        };
        if !available {
            ui.label(
                RichText::new("No rerun viewer on PATH (hover the button for how to install).")
                    .small(),
            );
        }
        if button.clicked() {
            let entry = &self.catalog.entries[i];
            let (experiment, output) = match &self.states[i].local {
                Some(run) => (Ok(run.experiment.clone()), run.output.clone()),
                None => (
                    entry.experiment.clone(),
                    StudyOutput {
                        figures: entry.stored.figures.clone(),
                        quantities: entry.stored.quantities.clone(),
                        report: entry.stored.report.clone(),
                        warnings: vec![],
                    },
                ),
            };
            if let Ok(exp) = experiment {
                let (tx, rx) = std::sync::mpsc::channel();
                self.rerun = Some(rx);
                std::thread::spawn(move || {
                    let _ = tx.send(open_in_rerun(&exp, &output));
                });
            }
        }
        if self.rerun.is_some() {
            ui.label("Streaming to rerun…");
        }
    }
}

#[cfg(feature = "rerun")]
fn open_in_rerun(exp: &Experiment, output: &StudyOutput) -> Result<String, String> {
    use crate::record::{Recorder, TraceSettings, trace};
    let mut rec = Recorder::spawn().map_err(|e| e.to_string())?;
    let t = trace::record(exp, &TraceSettings::default()).ok();
    rec.record_study(exp, output, t.as_ref())
        .map_err(|e| e.to_string())?;
    rec.finish().map_err(|e| e.to_string())?;
    Ok(format!("Sent `{}` to the rerun viewer.", exp.file.id))
}

/// Writes `fig` as `<dir>/<id>.<ext>` through the same code as `reproduce`.
fn export(fig: &Figure, dir: &Path, ext: &str) -> Result<PathBuf, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let path = dir.join(format!("{}.{ext}", fig.id));
    let r = match ext {
        "png" => crate::plot::render_png(fig, &path),
        "svg" => crate::plot::render_svg(fig, &path),
        _ => crate::output::write_figure_csv(fig, &path),
    };
    r.map(|_| path).map_err(|e| e.to_string())
}

/// The headline numbers: paper, reproduced, tolerance, verdict (coloured).
fn quantities_ui(ui: &mut Ui, quantities: &[Quantity]) {
    if quantities.is_empty() {
        ui.label("No numbers.");
        return;
    }
    egui::Grid::new("quantities")
        .striped(true)
        .num_columns(6)
        .show(ui, |ui| {
            for h in [
                "result",
                "reproduced",
                "paper",
                "tolerance",
                "verdict",
                "unit",
            ] {
                ui.label(RichText::new(h).strong());
            }
            ui.end_row();
            for q in quantities {
                let id = ui.label(&q.id);
                if !q.paper_note.is_empty() {
                    id.on_hover_text(&q.paper_note);
                }
                ui.label(plot::format_value(q.value));
                ui.label(q.paper.map_or("—".into(), plot::format_value));
                ui.label(
                    q.tolerance
                        .map_or("—".into(), |t| format!("± {}", plot::format_value(t))),
                );
                let (text, colour) = match q.pass {
                    Some(true) => ("pass", GREEN),
                    Some(false) => ("MISS", RED),
                    None => ("—", Color32::GRAY),
                };
                let text = if q.stale {
                    format!("{text} (stale)")
                } else {
                    text.to_string()
                };
                ui.label(RichText::new(text).color(colour).strong());
                ui.label(&q.unit);
                ui.end_row();
            }
        });
}
