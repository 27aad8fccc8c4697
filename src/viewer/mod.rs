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
mod controls;
mod legend;
pub mod params;
pub mod plot;
pub mod runner;
mod study;

use crate::experiment::{Experiment, StudyOutput};

use crate::output::results::Quantity;
use catalog::{Catalog, Freshness, ResultsState, StudyEntry};
use egui::{Color32, RichText, Ui};
use params::ParamEditor;
use runner::{RunEnd, RunHandle};
use std::path::PathBuf;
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

    /// The device panel's rows of the selected study, as shown (empty without a
    /// usable file).
    pub fn device_rows(&self) -> Vec<params::device_rows::DeviceRow> {
        let Some(i) = self.selected else {
            return vec![];
        };
        match &self.states[i].editor {
            Ok(editor) => editor.device_rows(),
            Err(_) => vec![],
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
                .default_size(470.0)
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
}
