//! Property tests: whatever a user (or a corrupted file) hands the loader and the
//! device builder, they return a value or an error — they never panic, and what they
//! accept is a valid device.
//!
//! * mutated experiment text: a valid file with random deletions, insertions of
//!   TOML fragments and schema words, number replacements (NaN, ±inf, 0, huge) and
//!   line shuffles;
//! * random documents assembled from the schema's own keys with values of random type;
//! * random device parameters (any f64, including NaN and infinities) given straight
//!   to the builder, past the file checks.

use microjet::experiment::load::{build_device, drive_amplitude};
use microjet::experiment::parse;
use microjet::experiment::schema::experiment_schema;
use microjet::experiment::spec::{DeviceSpec, Preset};
use microjet::model::regime::{Conditions, regime_warnings};
use proptest::prelude::*;
use std::path::Path;

const BASE: &str = include_str!("../../experiments/fig2_resonance.toml");

/// Fragments a mutation inserts: TOML syntax, values of every type, odd numbers.
const FRAGMENTS: &[&str] = &[
    "=",
    "[",
    "]",
    "[[",
    "]]",
    "{",
    "}",
    ",",
    "\"",
    "'",
    "\n",
    "#",
    ".",
    "\"\"\"",
    "nan",
    "inf",
    "-inf",
    "-1",
    "0",
    "1e308",
    "-1e308",
    "1e-320",
    "99999999999999999999",
    "true",
    "false",
    "\"crok\"",
    "\"pressure_jump\"",
    "\"step\"",
    "[device]",
    "[grid]",
    "[[reference]]",
    "[crossing]",
    "g_um = 1.0",
    "dt_us = 0",
    "points = 1",
    "diaphragm_nodes = 1000",
    "orifice_radius_mm = 12.7",
    "piezo_radius_mm = 20",
    "amplitude_v = 1e4",
    "µ",
    "\u{0}",
    "1979-05-27T07:32:00Z",
    "{ from = 1, to = 0, points = 2 }",
    "[1, \"a\", 2.5]",
];

/// Values a number is replaced with.
const NUMBERS: &[&str] = &[
    "nan",
    "+inf",
    "-inf",
    "0",
    "-0.0",
    "-1",
    "1e308",
    "1e-308",
    "4",
    "1000",
    "1001",
    "0.5",
    "18446744073709551616",
    "-9223372036854775809",
    "0x10",
    "1_000",
];

#[derive(Debug, Clone)]
enum Mutation {
    Delete { at: usize, len: usize },
    Insert { at: usize, fragment: usize },
    Number { nth: usize, value: usize },
    SwapLines { a: usize, b: usize },
    DuplicateLine { line: usize },
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 1usize..40).prop_map(|(at, len)| Mutation::Delete { at, len }),
        (any::<usize>(), 0..FRAGMENTS.len())
            .prop_map(|(at, fragment)| Mutation::Insert { at, fragment }),
        (any::<usize>(), 0..NUMBERS.len()).prop_map(|(nth, value)| Mutation::Number { nth, value }),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapLines { a, b }),
        any::<usize>().prop_map(|line| Mutation::DuplicateLine { line }),
    ]
}

/// Char-boundary offset of `at` in `text`.
fn boundary(text: &str, at: usize) -> usize {
    let mut i = at % (text.len() + 1);
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn apply(text: &mut String, m: &Mutation) {
    match *m {
        Mutation::Delete { at, len } => {
            let start = boundary(text, at);
            let end = boundary(text, start + len);
            text.replace_range(start..end.max(start), "");
        }
        Mutation::Insert { at, fragment } => {
            let at = boundary(text, at);
            text.insert_str(at, FRAGMENTS[fragment]);
        }
        Mutation::Number { nth, value } => {
            let spans: Vec<(usize, usize)> = number_spans(text);
            if !spans.is_empty() {
                let (s, e) = spans[nth % spans.len()];
                text.replace_range(s..e, NUMBERS[value]);
            }
        }
        Mutation::SwapLines { a, b } => {
            let mut lines: Vec<&str> = text.lines().collect();
            if !lines.is_empty() {
                let n = lines.len();
                lines.swap(a % n, b % n);
                *text = lines.join("\n");
            }
        }
        Mutation::DuplicateLine { line } => {
            let lines: Vec<&str> = text.lines().collect();
            if !lines.is_empty() {
                let l = lines[line % lines.len()].to_string();
                let mut out: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
                out.insert(line % lines.len(), l);
                *text = out.join("\n");
            }
        }
    }
}

/// Byte spans of the decimal numbers in `text`.
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut out = vec![];
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i].is_ascii_digit() {
            let s = i;
            while i < bytes.len() && (bytes[i].is_ascii_digit() || bytes[i] == b'.') {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

/// Loads `text`; for what is accepted, builds the device and its regime checks.
fn exercise(text: &str) {
    match parse(text, Path::new("prop.toml")) {
        Ok(e) => {
            let f = &e.file;
            let device = build_device(&f.device, f.grid.diaphragm_nodes)
                .expect("an accepted file builds its device");
            let voltage = drive_amplitude(&f.drive, &device);
            let _ = regime_warnings(
                &device,
                &Conditions {
                    voltage,
                    drive_frequency_hz: None,
                    sine: true,
                    dt: f.grid.dt_us.map(|us| us * 1e-6),
                    diaphragm_nodes: f.grid.diaphragm_nodes,
                    gas: true,
                    cavity_process: Default::default(),
                },
            );
        }
        Err(e) => {
            let shown = e.to_string();
            assert!(
                shown.contains("prop.toml"),
                "error does not name the file: {shown}"
            );
        }
    }
}

/// A TOML value of random type, as source text.
fn value_text() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<f64>().prop_map(|v| {
            if v.is_nan() {
                "nan".to_string()
            } else if v.is_infinite() {
                if v > 0.0 { "inf".into() } else { "-inf".into() }
            } else {
                format!("{v:?}")
            }
        }),
        any::<i64>().prop_map(|v| v.to_string()),
        (0usize..2000).prop_map(|v| v.to_string()),
        any::<bool>().prop_map(|v| v.to_string()),
        "[a-z_]{0,12}".prop_map(|s| format!("\"{s}\"")),
        Just("\"crook\"".to_string()),
        Just("\"pressure_jump\"".to_string()),
        Just("\"resonance\"".to_string()),
        Just("{ from = 1.0, to = 2.0, points = 3 }".to_string()),
        Just("[1.0, 2.0]".to_string()),
        Just("[]".to_string()),
    ]
}

/// A document assembled from random schema paths with random values.
fn schema_document() -> impl Strategy<Value = String> {
    let paths: Vec<String> = experiment_schema()
        .paths()
        .into_iter()
        .map(|(p, _)| p)
        .collect();
    prop::collection::vec((prop::sample::select(paths), value_text()), 0..24).prop_map(|entries| {
        // A valid core, each key of which a random entry may replace; dotted keys
        // put every value in its table without headers.
        let mut doc: std::collections::BTreeMap<String, String> = [
            ("id", "\"doc\""),
            ("title", "\"t\""),
            ("kind", "\"resonance\""),
            ("device.preset", "\"crook\""),
            (
                "resonance.sweep_hz",
                "{ from = 600.0, to = 2400.0, points = 3 }",
            ),
            ("resonance.measured_hz", "1366.0"),
        ]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
        for (path, value) in entries {
            doc.insert(path, value);
        }
        doc.into_iter()
            .map(|(k, v)| format!("{k} = {v}\n"))
            .collect()
    })
}

fn maybe_f64() -> impl Strategy<Value = Option<f64>> {
    prop_oneof![
        Just(None),
        any::<f64>().prop_map(Some),
        (1e-3f64..1e3).prop_map(Some),
        prop::sample::select(vec![
            0.0,
            -0.0,
            -1.0,
            f64::NAN,
            f64::INFINITY,
            1e300,
            1e-300
        ])
        .prop_map(Some),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn mutated_experiment_files_never_panic(mutations in prop::collection::vec(mutation(), 1..6)) {
        let mut text = BASE.to_string();
        for m in &mutations {
            apply(&mut text, m);
        }
        exercise(&text);
    }

    #[test]
    fn documents_of_schema_keys_never_panic(doc in schema_document()) {
        exercise(&doc);
    }

    #[test]
    fn device_builder_never_panics_and_accepts_only_valid_devices(
        pressure_jump in any::<bool>(),
        g in maybe_f64(), damping_factor in maybe_f64(), orifice_radius in maybe_f64(),
        orifice_length in maybe_f64(), cavity_height in maybe_f64(),
        diaphragm_radius in maybe_f64(), diaphragm_thickness in maybe_f64(),
        piezo_radius in maybe_f64(), piezo_thickness in maybe_f64(),
        damping in maybe_f64(), d31 in maybe_f64(), nodes in 0usize..200,
    ) {
        let spec = DeviceSpec {
            preset: Some(if pressure_jump { Preset::PressureJump } else { Preset::Crook }),
            g_um: g,
            damping_factor,
            orifice_radius_mm: orifice_radius,
            orifice_length_mm: orifice_length,
            cavity_height_mm: cavity_height,
            diaphragm_radius_mm: diaphragm_radius,
            diaphragm_thickness_um: diaphragm_thickness,
            piezo_radius_mm: piezo_radius,
            piezo_thickness_um: piezo_thickness,
            structural_damping: damping,
            d31_pm_per_v: d31,
            ..DeviceSpec::default()
        };
        if let Ok(device) = build_device(&spec, nodes) {
            prop_assert!(device.validate().is_ok());
            prop_assert!(device.diaphragm.damping.is_finite() && device.diaphragm.damping >= 0.0);
            let _ = regime_warnings(&device, &Conditions {
                voltage: 20.0,
                drive_frequency_hz: Some(1000.0),
                sine: true,
                dt: Some(1e-6),
                diaphragm_nodes: nodes,
                gas: true,
                cavity_process: Default::default(),
            });
        }
    }
}
