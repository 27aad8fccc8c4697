//! The device panel: what the table starts from (preset, device file or inline), then
//! every parameter as the model sees it ([`super::device_rows`]) with its unit and
//! where it came from. Materials, the gas and the process are chosen from the
//! libraries' names; any number can be overridden. Every edit only writes keys of the
//! experiment's `[device]` table: the loader then checks and builds it exactly as it
//! would a file, so the panel has no rules of its own.

use super::ParamEditor;
use super::device_rows::{DeviceRow, RowValue, Source};
use super::fields::as_f64;
use crate::library::gases::GASES;
use crate::library::materials::MATERIALS;
use egui::{DragValue, RichText, Ui};
use toml::{Table, Value};

/// The keys an explicit value of a layer is given by; choosing a library entry for
/// the layer drops them (they belonged to the old material or gas).
fn layer_keys(name_key: &str) -> &'static [&'static str] {
    match name_key {
        "diaphragm_material" => &[
            "diaphragm_youngs_modulus_gpa",
            "diaphragm_poisson_ratio",
            "diaphragm_density_kg_per_m3",
        ],
        "piezo_material" => &[
            "piezo_youngs_modulus_gpa",
            "piezo_poisson_ratio",
            "piezo_density_kg_per_m3",
            "d31_pm_per_v",
            "piezo_relative_permittivity",
            "piezo_loss_tangent",
        ],
        "gas" => &[
            "gas_pressure_pa",
            "gas_density_kg_per_m3",
            "gas_kinematic_viscosity_mm2_per_s",
            "gas_mean_free_path_um",
            "gas_temperature_k",
            "gas_gamma",
        ],
        _ => &[],
    }
}

/// The names a name row can take.
fn choices(key: &str) -> Vec<&'static str> {
    match key {
        "diaphragm_material" => MATERIALS.iter().map(|m| m.name).collect(),
        "piezo_material" => MATERIALS
            .iter()
            .filter(|m| m.piezo.is_some())
            .map(|m| m.name)
            .collect(),
        "gas" => GASES.iter().map(|g| g.name).collect(),
        "cavity_process" => vec!["isothermal", "adiabatic", "polytropic"],
        _ => vec![],
    }
}

impl ParamEditor {
    /// The device section; true when the table changed.
    pub(super) fn device_ui(&mut self, ui: &mut Ui) -> bool {
        let mut changed = self.base_ui(ui);
        let rows = self.device_rows();
        let mut group = None;
        let dev = self.section("device");
        for row in &rows {
            if group != Some(row.group) {
                group = Some(row.group);
                ui.label(RichText::new(row.group.title()).strong());
                ui.end_row();
            }
            changed |= match &row.value {
                RowValue::Number(v) => number_row(ui, dev, row, *v),
                RowValue::Name(name) => name_row(ui, dev, row, name),
            };
        }
        changed
    }

    /// The device rows as shown now: the last valid device's, with the table's own
    /// values (and their source) where an edit has not been checked valid yet.
    pub fn device_rows(&self) -> Vec<DeviceRow> {
        let empty = Table::new();
        let dev = table_of(&self.table, "device").unwrap_or(&empty);
        let original = table_of(&self.original, "device").unwrap_or(&empty);
        let mut rows = self.rows.clone();
        for row in &mut rows {
            let Some(v) = row.key.and_then(|k| dev.get(k)) else {
                continue;
            };
            row.source = if row.key.and_then(|k| original.get(k)) == Some(v) {
                Source::Experiment
            } else {
                Source::Edited
            };
            row.value = match (v, &row.value) {
                (Value::String(s), _) => RowValue::Name(s.clone()),
                (v, RowValue::Number(old)) => RowValue::Number(as_f64(v).unwrap_or(*old)),
                (_, old) => old.clone(),
            };
        }
        rows
    }

    /// The preset combo (a preset or an inline device), or the device file named.
    fn base_ui(&mut self, ui: &mut Ui) -> bool {
        let dev = self.section("device");
        let l = ui.label("starts from");
        if let Some(file) = dev.get("file").and_then(Value::as_str) {
            ui.label(format!("device file {file}")).labelled_by(l.id);
            ui.end_row();
            return false;
        }
        let Some(mut preset) = dev.get("preset").and_then(Value::as_str).map(String::from) else {
            ui.label("nothing: every key inline").labelled_by(l.id);
            ui.end_row();
            return false;
        };
        let before = preset.clone();
        egui::ComboBox::from_id_salt("preset")
            .selected_text(&preset)
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut preset, "crook".to_string(), "crook (Crook et al.)");
                ui.selectable_value(
                    &mut preset,
                    "pressure_jump".to_string(),
                    "pressure_jump (scaled by g)",
                );
            })
            .response
            .labelled_by(l.id);
        ui.end_row();
        if preset == before {
            return false;
        }
        dev.insert("preset".into(), Value::String(preset.clone()));
        if preset == "pressure_jump" {
            dev.entry("g_um").or_insert(Value::Float(1.0));
        } else {
            dev.remove("g_um");
            dev.remove("damping_factor");
        }
        true
    }
}

pub(super) fn table_of<'a>(t: &'a Table, key: &str) -> Option<&'a Table> {
    t.get(key).and_then(Value::as_table)
}

/// The source column: short text, the library's citation on hover.
fn source_ui(ui: &mut Ui, source: &Source) {
    let text = RichText::new(source.text());
    let text = match source {
        Source::Edited => text.color(egui::Color32::from_rgb(190, 120, 0)),
        _ => text.weak(),
    };
    let r = ui.label(text);
    if let Source::Library { citation, .. } = source {
        r.on_hover_text(*citation);
    }
    ui.end_row();
}

/// A number: editable when a key sets it (the polytropic index only for a polytropic
/// process), else shown.
fn number_row(ui: &mut Ui, dev: &mut Table, row: &DeviceRow, value: f64) -> bool {
    let l = ui.label(row.label);
    let suffix = if row.unit.is_empty() {
        String::new()
    } else {
        format!(" {}", row.unit)
    };
    let fixed = matches!(row.source, Source::Derived(_)) && row.key == Some("polytropic_index");
    let mut changed = false;
    match row.key {
        Some(key) if !fixed => {
            let mut v = value;
            let speed = if v == 0.0 { 0.01 } else { v.abs() * 0.005 };
            let drag = DragValue::new(&mut v)
                .speed(speed)
                .max_decimals(6)
                .suffix(suffix);
            if ui.add(drag).labelled_by(l.id).changed() {
                dev.insert(key.into(), Value::Float(v));
                // Either damping key replaces the other (the loader takes one).
                match key {
                    "structural_damping" => dev.remove("damping_factor"),
                    "damping_factor" => dev.remove("structural_damping"),
                    _ => None,
                };
                changed = true;
            }
        }
        _ => {
            ui.label(format!(
                "{}{suffix}",
                crate::viewer::plot::format_value(value)
            ))
            .labelled_by(l.id);
        }
    }
    source_ui(ui, &row.source);
    changed
}

/// A library name or the process, chosen from a combo box.
fn name_row(ui: &mut Ui, dev: &mut Table, row: &DeviceRow, name: &str) -> bool {
    let Some(key) = row.key else { return false };
    let l = ui.label(row.label);
    let mut pick = name.to_string();
    egui::ComboBox::from_id_salt(key)
        .selected_text(name)
        .show_ui(ui, |ui| {
            for choice in choices(key) {
                ui.selectable_value(&mut pick, choice.to_string(), choice);
            }
        })
        .response
        .labelled_by(l.id);
    source_ui(ui, &row.source);
    if pick == name {
        return false;
    }
    for k in layer_keys(key) {
        dev.remove(*k);
    }
    if key == "cavity_process" {
        if pick == "polytropic" {
            // A valid start for any gas: n = 1 (the isothermal end of [1, γ]).
            dev.insert("polytropic_index".into(), Value::Float(1.0));
        } else {
            dev.remove("polytropic_index");
        }
    }
    dev.insert(key.into(), Value::String(pick));
    true
}
