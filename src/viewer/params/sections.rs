//! The purpose-made rows of the drive and grid tables (the device's: [`super::device`]).

use super::ParamEditor;
use super::fields::{as_f64, integer_row, number_row};
use crate::model::device::DRIVE_FIELD;
use egui::Ui;
use toml::{Table, Value};

impl ParamEditor {
    pub(super) fn drive_ui(&mut self, ui: &mut Ui) -> bool {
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
            changed |= frequency_ui(ui, dr);
        }
        changed
    }

    pub(super) fn grid_ui(&mut self, ui: &mut Ui) -> bool {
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

/// The frequency of a sine drive: chosen by the study, fixed in Hz, or a named
/// resonance of the plate.
fn frequency_ui(ui: &mut Ui, dr: &mut Table) -> bool {
    let mut changed = false;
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
    changed
}
