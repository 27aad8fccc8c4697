//! The parameter panel: a study's experiment file as editable fields with units.
//!
//! The editor works on the file's TOML table, not on the Rust structs, so it serves
//! every study kind, including kinds added after it was written: the device, drive and
//! grid tables get purpose-made rows, and the kind's own table (`[resonance]`, `[crossing]`, …)
//! is shown field by field with the unit read from the field name (`duration_us` → µs).
//! The device table is shown whole, as the model sees it — materials, gas, process
//! and sizes, each with its unit and where it came from (`device_rows`) — and is
//! edited by choosing library names and overriding numbers (`device`).
//! Every edit re-checks the whole file with the same loader `reproduce` uses, so the
//! viewer can only run what `reproduce` would accept, and says what is wrong otherwise.

mod device;
pub mod device_rows;
mod fields;
mod sections;

pub use fields::{humanize, unit_of};

use crate::experiment::{self, Experiment};
use device_rows::{DeviceRow, device_rows};
use egui::Ui;
use fields::value_ui;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use toml::{Table, Value};

/// Editable copy of one experiment file.
pub struct ParamEditor {
    path: PathBuf,
    original: Table,
    table: Table,
    checked: Result<Experiment, String>,
    /// The device panel's rows of the last valid parameters (what absent fields are).
    rows: Vec<DeviceRow>,
    /// Text being typed into list fields, by field path.
    buffers: HashMap<String, String>,
}

impl ParamEditor {
    /// An editor of the file at `path` with contents `text`.
    pub fn new(path: &Path, text: &str) -> Result<ParamEditor, String> {
        let table: Table = toml::from_str(text).map_err(|e| e.to_string())?;
        let mut editor = ParamEditor {
            path: path.to_path_buf(),
            original: table.clone(),
            table,
            checked: Err(String::new()),
            rows: Vec::new(),
            buffers: HashMap::new(),
        };
        editor.revalidate();
        Ok(editor)
    }

    /// The experiment as edited, if it passes the loader's checks.
    pub fn experiment(&self) -> Result<&Experiment, &str> {
        self.checked.as_ref().map_err(|e| e.as_str())
    }

    /// True when a value differs from the file.
    pub fn edited(&self) -> bool {
        self.table != self.original
    }

    /// Back to the file's values.
    pub fn reset(&mut self) {
        self.table = self.original.clone();
        self.buffers.clear();
        self.revalidate();
    }

    /// The edited file as TOML text (comments are not kept).
    pub fn text(&self) -> String {
        toml::to_string(&self.table).unwrap_or_default()
    }

    fn revalidate(&mut self) {
        let text = self.text();
        self.checked = experiment::parse(&text, &self.path).map_err(|e| e.to_string());
        if let Ok(e) = &self.checked {
            let empty = Table::new();
            let table = device::table_of(&self.table, "device").unwrap_or(&empty);
            let original = device::table_of(&self.original, "device").unwrap_or(&empty);
            // The loader built this device already, so the rows build too.
            self.rows = device_rows(e, table, original).unwrap_or_default();
        }
    }

    fn section(&mut self, name: &str) -> &mut Table {
        let entry = self
            .table
            .entry(name.to_string())
            .or_insert_with(|| Value::Table(Table::new()));
        if !entry.is_table() {
            *entry = Value::Table(Table::new());
        }
        match entry {
            Value::Table(t) => t,
            _ => unreachable!("replaced by a table above"),
        }
    }

    /// Draws the panel; returns true when a value changed.
    pub fn ui(&mut self, ui: &mut Ui) -> bool {
        let mut changed = false;
        let designs_sizes = self.table.get("kind").and_then(Value::as_str) == Some("design");
        egui::CollapsingHeader::new("Device")
            .default_open(true)
            .show(ui, |ui| {
                if designs_sizes {
                    // The optimiser picks R_o, l, H, R_d and t_d: what this device still
                    // sets is its materials, the PZT proportions and the drive.
                    ui.label(
                        egui::RichText::new(
                            "The design chooses the sizes; this device gives the materials, the \
                             PZT proportions R_p/R_d and t_p/t_d, and the reference size of the \
                             plate laws.",
                        )
                        .small()
                        .weak(),
                    );
                }
                egui::Grid::new("device_params")
                    .num_columns(3)
                    .striped(true)
                    .show(ui, |ui| changed |= self.device_ui(ui));
            });
        section(ui, "Drive", "drive_params", |ui| {
            changed |= self.drive_ui(ui)
        });
        section(ui, "Grid", "grid_params", |ui| changed |= self.grid_ui(ui));
        changed |= self.kind_ui(ui);
        if changed {
            self.revalidate();
        }
        changed
    }

    /// The kind's own table (`[resonance]`, `[crossing]`, …), field by field.
    fn kind_ui(&mut self, ui: &mut Ui) -> bool {
        let mut changed = false;
        let kind = self
            .table
            .get("kind")
            .and_then(Value::as_str)
            .unwrap_or("")
            .to_string();
        if let Some(Value::Table(_)) = self.table.get(&kind) {
            let title = format!("Sweep and study settings [{kind}]");
            section(ui, &title, "kind_params", |ui| {
                let mut buffers = std::mem::take(&mut self.buffers);
                if let Some(Value::Table(t)) = self.table.get_mut(&kind) {
                    for (k, v) in t.iter_mut() {
                        changed |= value_ui(ui, &format!("{kind}.{k}"), k, None, v, &mut buffers);
                    }
                }
                self.buffers = buffers;
            });
        }
        changed
    }

    /// Whether the edited parameters run, and why not (shown beside Run).
    pub fn status_ui(&self, ui: &mut Ui) {
        match &self.checked {
            Ok(_) if self.edited() => {
                ui.label("Edited: Run uses these values (the file is unchanged).");
            }
            Ok(_) => {}
            Err(e) => {
                ui.colored_label(
                    egui::Color32::from_rgb(200, 40, 40),
                    format!("These parameters cannot run:\n{e}"),
                );
            }
        }
    }
}

/// A collapsible section, open, holding a grid of parameter rows.
fn section(ui: &mut Ui, title: &str, grid_id: &str, rows: impl FnOnce(&mut Ui)) {
    egui::CollapsingHeader::new(title)
        .default_open(true)
        .show(ui, |ui| params_grid(ui, grid_id, rows));
}

/// Two striped columns of parameter rows.
fn params_grid(ui: &mut Ui, id: &str, rows: impl FnOnce(&mut Ui)) {
    egui::Grid::new(id)
        .num_columns(2)
        .striped(true)
        .show(ui, rows);
}
