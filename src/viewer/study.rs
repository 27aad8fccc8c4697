//! The middle of the window: the selected study's title and file, what is shown (this
//! window's run or what `reproduce` wrote, and how fresh it is), its figure, its
//! headline numbers against the paper, its warnings and its report.

use super::catalog::{Freshness, StudyEntry};
use super::{AMBER, GREEN, LocalRun, RED, Viewer, plot};
use crate::figure::Figure;
use crate::output::results::Quantity;
use egui::{Color32, RichText, Ui};
use std::path::Path;

/// What the middle of the window shows of a study.
struct Shown<'a> {
    figures: &'a [Figure],
    quantities: &'a [Quantity],
    report: &'a str,
    warnings: &'a [String],
}

impl Viewer {
    pub(super) fn study_ui(&mut self, ui: &mut Ui, i: usize) {
        let entry = &self.catalog.entries[i];
        let state = &mut self.states[i];
        study_header(ui, entry);
        let results_dir = self.config.results_dir.as_path();
        let shown = match &state.local {
            Some(run) => local_run(ui, run, results_dir),
            None => stored_results(ui, entry, results_dir),
        };
        let Shown {
            figures,
            quantities,
            report,
            warnings,
        } = shown;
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
}

/// The title, the file and its kind, why it cannot be used, its description.
fn study_header(ui: &mut Ui, entry: &StudyEntry) {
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
}

/// This window's last run, said to be one.
fn local_run<'a>(ui: &mut Ui, run: &'a LocalRun, results_dir: &Path) -> Shown<'a> {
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
            results_dir.display()
        ),
    );
    Shown {
        figures: run.output.figures.as_slice(),
        quantities: run.output.quantities.as_slice(),
        report: run.output.report.as_str(),
        warnings: run.output.warnings.as_slice(),
    }
}

/// What reproduce wrote, with how fresh it is and what could not be read.
fn stored_results<'a>(ui: &mut Ui, entry: &'a StudyEntry, results_dir: &Path) -> Shown<'a> {
    let stored = &entry.stored;
    match &stored.freshness {
        Freshness::Fresh => {
            ui.colored_label(
                GREEN,
                format!(
                    "Showing the results reproduce wrote to {}.",
                    results_dir.display()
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
    Shown {
        figures: stored.figures.as_slice(),
        quantities: stored.quantities.as_slice(),
        report: stored.report.as_str(),
        warnings: &[],
    }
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
