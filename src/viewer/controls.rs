//! The right of the window: the study's parameters with Run, Reset and Cancel, the
//! progress of a run, export of the figure shown, and "open in rerun".

use super::runner::RunHandle;
use super::{GREEN, Notice, RED, StudyState, Viewer};
#[cfg(feature = "rerun")]
use crate::experiment::{Experiment, StudyOutput};
use crate::figure::Figure;
#[cfg(feature = "rerun")]
use egui::RichText;
use egui::Ui;
use std::path::{Path, PathBuf};

impl Viewer {
    pub(super) fn controls_ui(&mut self, ui: &mut Ui, i: usize) {
        ui.heading("Parameters");
        let state = &mut self.states[i];
        editor_ui(ui, state);
        self.export_ui(ui, i);
        #[cfg(feature = "rerun")]
        self.rerun_ui(ui, i);
    }

    /// The export folder and the PNG, SVG and CSV buttons.
    fn export_ui(&mut self, ui: &mut Ui, i: usize) {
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
                        exports: vec![],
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

/// Run and Reset, whether the parameters run (and why not), then the parameters
/// (locked while a run goes on). The buttons come first so that they stay in view
/// above a long device table.
fn editor_ui(ui: &mut Ui, state: &mut StudyState) {
    let running = state.run.is_some();
    match &mut state.editor {
        Ok(editor) => {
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
            if let Some(run) = &state.run {
                progress_ui(ui, run);
            }
            notice_ui(ui, &state.notice);
            editor.status_ui(ui);
            ui.add_enabled_ui(!running, |ui| {
                editor.ui(ui);
            });
        }
        Err(e) => {
            notice_ui(ui, &state.notice);
            ui.colored_label(RED, format!("No parameters: {e}"));
        }
    }
}

/// The progress bar of a run and its Cancel button.
fn progress_ui(ui: &mut Ui, run: &RunHandle) {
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

/// The last message: a file written, an export or a run that failed.
fn notice_ui(ui: &mut Ui, notice: &Option<Notice>) {
    match notice {
        Some(Notice::Info(m)) => {
            ui.colored_label(GREEN, m);
        }
        Some(Notice::Error(m)) => {
            ui.colored_label(RED, m);
        }
        None => {}
    }
}
