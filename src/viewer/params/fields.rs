//! The rows of the parameter panel: units and names read off the field names, number
//! and list rows, and the generic row of any value of a study's own table.

use egui::{DragValue, Ui};
use std::collections::HashMap;
use toml::Value;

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

/// Speed of a drag for a value of this size.
fn speed(v: f64) -> f64 {
    if v == 0.0 { 0.01 } else { v.abs() * 0.005 }
}

pub(super) fn as_f64(v: &Value) -> Option<f64> {
    match v {
        Value::Float(f) => Some(*f),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// A label, then a widget labelled by it (so that screen readers and UI tests find
/// the widget by the label's text), on one grid row.
pub(super) fn row(
    ui: &mut Ui,
    label: &str,
    add: impl FnOnce(&mut Ui) -> egui::Response,
) -> egui::Response {
    let l = ui.label(label);
    let r = add(ui).labelled_by(l.id);
    ui.end_row();
    r
}

pub(super) fn number_row(ui: &mut Ui, label: &str, unit: Option<&str>, value: &mut f64) -> bool {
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

pub(super) fn integer_row(ui: &mut Ui, label: &str, value: &mut i64) -> bool {
    row(ui, label, |ui| ui.add(DragValue::new(value).speed(0.2))).changed()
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
pub(super) fn value_ui(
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
