//! The parameter panel: a study's experiment file as editable fields with units.
//!
//! The editor works on the file's TOML table, not on the Rust structs, so it serves
//! every study kind, including kinds added after it was written: the device, drive and
//! grid tables get purpose-made rows (with the preset's effective values shown where
//! the file leaves them out), and the kind's own table (`[resonance]`, `[crossing]`, …)
//! is shown field by field with the unit read from the field name (`duration_us` → µs).
//! Every edit re-checks the whole file with the same loader `reproduce` uses, so the
//! viewer can only run what `reproduce` would accept, and says what is wrong otherwise.

use crate::experiment::load::build_device;
use crate::experiment::{self, Experiment};
use crate::model::device::{DRIVE_FIELD, Device};
use egui::{DragValue, Ui};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use toml::{Table, Value};

/// Unit of a field, from the suffix convention of the experiment files.
pub fn unit_of(key: &str) -> Option<&'static str> {
    const SUFFIXES: [(&str, &str); 11] = [
        ("_v_per_um", "V/µm"),
        ("_pm_per_v", "pm/V"),
        ("_mm2_per_s", "mm²/s"),
        ("_mm", "mm"),
        ("_um", "µm"),
        ("_us", "µs"),
        ("_ms", "ms"),
        ("_hz", "Hz"),
        ("_khz", "kHz"),
        ("_v", "V"),
        ("_pa", "Pa"),
    ];
    let k = key.to_ascii_lowercase();
    SUFFIXES
        .iter()
        .find(|(s, _)| k.ends_with(s))
        .map(|(_, u)| *u)
}

/// A field name for people: `orifice_radii_um` → `orifice radii`.
pub fn humanize(key: &str) -> String {
    let k = key.to_ascii_lowercase();
    let stem = [
        "_v_per_um",
        "_pm_per_v",
        "_mm2_per_s",
        "_mm",
        "_um",
        "_us",
        "_ms",
        "_khz",
        "_hz",
        "_v",
        "_pa",
    ]
    .iter()
    .find_map(|s| k.strip_suffix(s).map(|_| &key[..key.len() - s.len()]))
    .unwrap_or(key);
    stem.replace('_', " ")
}

/// A device field: key in `[device]`, label, unit, and its effective value.
struct DeviceField {
    key: &'static str,
    label: &'static str,
    unit: &'static str,
    value: fn(&Device) -> f64,
}

const DEVICE_FIELDS: [DeviceField; 9] = [
    DeviceField {
        key: "orifice_radius_mm",
        label: "orifice radius R_o",
        unit: "mm",
        value: |d| d.orifice.radius * 1e3,
    },
    DeviceField {
        key: "orifice_length_mm",
        label: "orifice length l",
        unit: "mm",
        value: |d| d.orifice.length * 1e3,
    },
    DeviceField {
        key: "cavity_height_mm",
        label: "cavity height H",
        unit: "mm",
        value: |d| d.cavity_height * 1e3,
    },
    DeviceField {
        key: "diaphragm_radius_mm",
        label: "diaphragm radius R_d",
        unit: "mm",
        value: |d| d.diaphragm.radius * 1e3,
    },
    DeviceField {
        key: "diaphragm_thickness_um",
        label: "diaphragm thickness t_d",
        unit: "µm",
        value: |d| d.diaphragm.thickness * 1e6,
    },
    DeviceField {
        key: "piezo_radius_mm",
        label: "PZT radius R_p",
        unit: "mm",
        value: |d| d.piezo.radius * 1e3,
    },
    DeviceField {
        key: "piezo_thickness_um",
        label: "PZT thickness t_p",
        unit: "µm",
        value: |d| d.piezo.thickness * 1e6,
    },
    DeviceField {
        key: "structural_damping",
        label: "structural damping d",
        unit: "N·s/m³",
        value: |d| d.diaphragm.damping,
    },
    DeviceField {
        key: "d31_pm_per_v",
        label: "PZT |d31|",
        unit: "pm/V",
        value: |d| d.piezo.d31 * 1e12,
    },
];

/// Editable copy of one experiment file.
pub struct ParamEditor {
    path: PathBuf,
    original: Table,
    table: Table,
    checked: Result<Experiment, String>,
    /// The device of the last valid parameters (effective values of absent fields).
    device: Option<Device>,
    /// Text being typed into list fields, by field path.
    buffers: HashMap<String, String>,
}

/// Speed of a drag for a value of this size.
fn speed(v: f64) -> f64 {
    if v == 0.0 { 0.01 } else { v.abs() * 0.005 }
}

fn as_f64(v: &Value) -> Option<f64> {
    match v {
        Value::Float(f) => Some(*f),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// A label, then a widget labelled by it (so that screen readers and UI tests find
/// the widget by the label's text), on one grid row.
fn row(ui: &mut Ui, label: &str, add: impl FnOnce(&mut Ui) -> egui::Response) -> egui::Response {
    let l = ui.label(label);
    let r = add(ui).labelled_by(l.id);
    ui.end_row();
    r
}

fn number_row(ui: &mut Ui, label: &str, unit: Option<&str>, value: &mut f64) -> bool {
    let s = speed(*value);
    let suffix = unit.map(|u| format!(" {u}")).unwrap_or_default();
    row(ui, label, |ui| {
        ui.add(
            DragValue::new(value)
                .speed(s)
                .max_decimals(6)
                .suffix(suffix),
        )
    })
    .changed()
}

fn integer_row(ui: &mut Ui, label: &str, value: &mut i64) -> bool {
    row(ui, label, |ui| ui.add(DragValue::new(value).speed(0.2))).changed()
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
            device: None,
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
        if let Ok(e) = &self.checked
            && let Ok(d) = build_device(&e.file.device, e.file.grid.diaphragm_nodes)
        {
            self.device = Some(d);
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
                    .num_columns(2)
                    .striped(true)
                    .show(ui, |ui| changed |= self.device_ui(ui));
            });
        egui::CollapsingHeader::new("Drive")
            .default_open(true)
            .show(ui, |ui| {
                egui::Grid::new("drive_params")
                    .num_columns(2)
                    .striped(true)
                    .show(ui, |ui| changed |= self.drive_ui(ui));
            });
        egui::CollapsingHeader::new("Grid")
            .default_open(true)
            .show(ui, |ui| {
                egui::Grid::new("grid_params")
                    .num_columns(2)
                    .striped(true)
                    .show(ui, |ui| changed |= self.grid_ui(ui));
            });
        let kind = self
            .table
            .get("kind")
            .and_then(Value::as_str)
            .unwrap_or("")
            .to_string();
        if let Some(Value::Table(_)) = self.table.get(&kind) {
            egui::CollapsingHeader::new(format!("Sweep and study settings [{kind}]"))
                .default_open(true)
                .show(ui, |ui| {
                    egui::Grid::new("kind_params")
                        .num_columns(2)
                        .striped(true)
                        .show(ui, |ui| {
                            let mut buffers = std::mem::take(&mut self.buffers);
                            if let Some(Value::Table(t)) = self.table.get_mut(&kind) {
                                for (k, v) in t.iter_mut() {
                                    changed |= value_ui(
                                        ui,
                                        &format!("{kind}.{k}"),
                                        k,
                                        None,
                                        v,
                                        &mut buffers,
                                    );
                                }
                            }
                            self.buffers = buffers;
                        });
                });
        }
        if changed {
            self.revalidate();
        }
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
        changed
    }

    fn device_ui(&mut self, ui: &mut Ui) -> bool {
        let mut changed = false;
        let effective = self.device.clone();
        let dev = self.section("device");
        let mut preset = dev
            .get("preset")
            .and_then(Value::as_str)
            .unwrap_or("crook")
            .to_string();
        let before = preset.clone();
        let l = ui.label("preset");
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
        if preset != before {
            dev.insert("preset".into(), Value::String(preset.clone()));
            if preset == "pressure_jump" {
                dev.entry("g_um").or_insert(Value::Float(1.0));
            } else {
                dev.remove("g_um");
                dev.remove("damping_factor");
            }
            changed = true;
        }
        if preset == "pressure_jump" {
            for (key, label, unit, default) in [
                ("g_um", "scale g", Some("µm"), 1.0),
                (
                    "damping_factor",
                    "damping / critical damping of mode 1",
                    None,
                    1.0,
                ),
            ] {
                let mut v = dev.get(key).and_then(as_f64).unwrap_or(default);
                if number_row(ui, label, unit, &mut v) {
                    dev.insert(key.into(), Value::Float(v));
                    changed = true;
                }
            }
        }
        for f in &DEVICE_FIELDS {
            let current = dev
                .get(f.key)
                .and_then(as_f64)
                .or_else(|| effective.as_ref().map(f.value));
            let Some(mut v) = current else { continue };
            let label = if dev.contains_key(f.key) {
                f.label.to_string()
            } else {
                format!("{} (preset)", f.label)
            };
            if number_row(ui, &label, Some(f.unit), &mut v) {
                dev.insert(f.key.into(), Value::Float(v));
                changed = true;
            }
        }
        changed
    }

    fn drive_ui(&mut self, ui: &mut Ui) -> bool {
        let mut changed = false;
        let dr = self.section("drive");
        let mut waveform = dr
            .get("waveform")
            .and_then(Value::as_str)
            .unwrap_or("sine")
            .to_string();
        let before = waveform.clone();
        let l = ui.label("waveform");
        egui::ComboBox::from_id_salt("waveform")
            .selected_text(&waveform)
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut waveform, "sine".to_string(), "sine (synthetic jet)");
                ui.selectable_value(&mut waveform, "step".to_string(), "step (pressure jump)");
            })
            .response
            .labelled_by(l.id);
        ui.end_row();
        if waveform != before {
            dr.insert("waveform".into(), Value::String(waveform.clone()));
            changed = true;
        }
        if let Some(mut v) = dr.get("amplitude_v").and_then(as_f64) {
            if number_row(ui, "amplitude", Some("V"), &mut v) {
                dr.insert("amplitude_v".into(), Value::Float(v));
                changed = true;
            }
        } else {
            let mut v = dr
                .get("field_v_per_um")
                .and_then(as_f64)
                .unwrap_or(DRIVE_FIELD * 1e-6);
            if number_row(ui, "field across the PZT, V/t_p", Some("V/µm"), &mut v) {
                dr.insert("field_v_per_um".into(), Value::Float(v));
                changed = true;
            }
        }
        if waveform == "sine" {
            #[derive(PartialEq, Clone, Copy)]
            enum Freq {
                Study,
                Hz,
                Eigen,
                Peak,
            }
            let current = match dr.get("frequency") {
                None => Freq::Study,
                Some(Value::String(s)) if s == "eigenfrequency" => Freq::Eigen,
                Some(Value::String(_)) => Freq::Peak,
                Some(_) => Freq::Hz,
            };
            let mut pick = current;
            let text = |f: Freq| match f {
                Freq::Study => "chosen by the study",
                Freq::Hz => "fixed (Hz)",
                Freq::Eigen => "plate eigenfrequency",
                Freq::Peak => "deflection-response peak",
            };
            let l = ui.label("drive frequency");
            egui::ComboBox::from_id_salt("frequency")
                .selected_text(text(pick))
                .show_ui(ui, |ui| {
                    for f in [Freq::Study, Freq::Hz, Freq::Eigen, Freq::Peak] {
                        ui.selectable_value(&mut pick, f, text(f));
                    }
                })
                .response
                .labelled_by(l.id);
            ui.end_row();
            if pick != current {
                match pick {
                    Freq::Study => {
                        dr.remove("frequency");
                    }
                    Freq::Hz => {
                        dr.insert("frequency".into(), Value::Float(1000.0));
                    }
                    Freq::Eigen => {
                        dr.insert("frequency".into(), Value::String("eigenfrequency".into()));
                    }
                    Freq::Peak => {
                        dr.insert("frequency".into(), Value::String("deflection_peak".into()));
                    }
                }
                changed = true;
            }
            if pick == Freq::Hz {
                let mut v = dr.get("frequency").and_then(as_f64).unwrap_or(1000.0);
                if number_row(ui, "frequency", Some("Hz"), &mut v) {
                    dr.insert("frequency".into(), Value::Float(v));
                    changed = true;
                }
            }
        }
        changed
    }

    fn grid_ui(&mut self, ui: &mut Ui) -> bool {
        let mut changed = false;
        let g = self.section("grid");
        for (key, label) in [
            ("diaphragm_nodes", "diaphragm nodes N_d"),
            ("orifice_nodes", "orifice nodes N_o"),
        ] {
            let mut v = g.get(key).and_then(Value::as_integer).unwrap_or(20);
            if integer_row(ui, label, &mut v) {
                g.insert(key.into(), Value::Integer(v));
                changed = true;
            }
        }
        let mut fixed = g.contains_key("dt_us");
        let l = ui.label("time step Δt");
        let r = ui
            .checkbox(&mut fixed, "fixed (else from the time scales)")
            .labelled_by(l.id);
        ui.end_row();
        if r.changed() {
            if fixed {
                g.insert("dt_us".into(), Value::Float(1.0));
            } else {
                g.remove("dt_us");
            }
            changed = true;
        }
        if fixed {
            let mut v = g.get("dt_us").and_then(as_f64).unwrap_or(1.0);
            if number_row(ui, "Δt", Some("µs"), &mut v) {
                g.insert("dt_us".into(), Value::Float(v));
                changed = true;
            }
        } else {
            let mut v = g
                .get("steps_per_period")
                .and_then(Value::as_integer)
                .unwrap_or(200);
            if integer_row(ui, "time steps per shortest period", &mut v) {
                g.insert("steps_per_period".into(), Value::Integer(v));
                changed = true;
            }
        }
        changed
    }
}

/// Parses a comma-separated list the way TOML would hold it: integers stay integers
/// when the list held integers, other numbers are floats, anything else a string.
fn parse_list(text: &str, integers: bool) -> Vec<Value> {
    text.split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| {
            if integers && let Ok(i) = s.parse::<i64>() {
                return Value::Integer(i);
            }
            match s.parse::<f64>() {
                Ok(f) => Value::Float(f),
                Err(_) => Value::String(s.trim_matches('"').to_string()),
            }
        })
        .collect()
}

fn list_text(items: &[Value]) -> String {
    items
        .iter()
        .map(|v| match v {
            Value::String(s) => s.clone(),
            Value::Float(f) => format!("{f}"),
            Value::Integer(i) => format!("{i}"),
            other => other.to_string(),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// One field of a study's own table, any type, recursively for sub-tables.
fn value_ui(
    ui: &mut Ui,
    path: &str,
    key: &str,
    inherited_unit: Option<&'static str>,
    value: &mut Value,
    buffers: &mut HashMap<String, String>,
) -> bool {
    let unit = unit_of(key).or(inherited_unit);
    let label = humanize(key);
    match value {
        Value::Float(f) => number_row(ui, &label, unit, f),
        Value::Integer(i) => integer_row(ui, &label, i),
        Value::Boolean(b) => {
            let l = ui.label(&label);
            let r = ui.checkbox(b, "").labelled_by(l.id);
            ui.end_row();
            r.changed()
        }
        Value::String(s) => row(ui, &label, |ui| ui.text_edit_singleline(s)).changed(),
        Value::Array(items) if items.iter().all(|v| !v.is_table() && !v.is_array()) => {
            let integers = !items.is_empty() && items.iter().all(Value::is_integer);
            let buffer = buffers
                .entry(path.to_string())
                .or_insert_with(|| list_text(items));
            let shown = match unit {
                Some(u) => format!("{label} ({u}, comma-separated)"),
                None => format!("{label} (comma-separated)"),
            };
            let changed = row(ui, &shown, |ui| ui.text_edit_singleline(buffer)).changed();
            if changed {
                *items = parse_list(buffer, integers);
            }
            changed
        }
        Value::Table(t) => {
            let mut changed = false;
            for (k, v) in t.iter_mut() {
                let child = format!("{label}: {}", humanize(k));
                let child_unit = if v.is_float() { unit } else { None };
                changed |= value_ui_labelled(
                    ui,
                    &format!("{path}.{k}"),
                    k,
                    &child,
                    child_unit,
                    v,
                    buffers,
                );
            }
            changed
        }
        other => {
            ui.label(&label);
            ui.label(other.to_string());
            ui.end_row();
            false
        }
    }
}

/// [`value_ui`] with an explicit label (sub-table fields carry their parent's name).
fn value_ui_labelled(
    ui: &mut Ui,
    path: &str,
    key: &str,
    label: &str,
    inherited_unit: Option<&'static str>,
    value: &mut Value,
    buffers: &mut HashMap<String, String>,
) -> bool {
    let unit = unit_of(key).or(inherited_unit);
    match value {
        Value::Float(f) => number_row(ui, label, unit, f),
        Value::Integer(i) => integer_row(ui, label, i),
        Value::Boolean(b) => {
            let l = ui.label(label);
            let r = ui.checkbox(b, "").labelled_by(l.id);
            ui.end_row();
            r.changed()
        }
        _ => value_ui(ui, path, key, inherited_unit, value, buffers),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_and_names_come_from_the_field_names() {
        assert_eq!(unit_of("duration_us"), Some("µs"));
        assert_eq!(unit_of("field_v_per_um"), Some("V/µm"));
        assert_eq!(unit_of("range_mm"), Some("mm"));
        assert_eq!(unit_of("points"), None);
        assert_eq!(humanize("orifice_radii_um"), "orifice radii");
        assert_eq!(humanize("sweep_hz"), "sweep");
        assert_eq!(humanize("criterion"), "criterion");
    }

    #[test]
    fn lists_keep_their_number_type() {
        assert_eq!(
            parse_list("1, 2.5, eigenfrequency", false),
            vec![
                Value::Float(1.0),
                Value::Float(2.5),
                Value::String("eigenfrequency".into())
            ]
        );
        assert_eq!(
            parse_list("3, 4", true),
            vec![Value::Integer(3), Value::Integer(4)]
        );
    }
}
