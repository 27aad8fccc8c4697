//! The Figs. 3–4 report: the drive and numerics, every model's crossings, why the
//! headline model, the drive sensitivity; and the warnings.

use super::compute::CROSSING_REL_TOL;
use super::figures::model_name;
use super::{CrossingResult, DriveChange, parameter_names};
use crate::experiment::spec::{CrossingSpec, ExperimentFile, FrequencySpec, NamedFrequency};
use crate::experiment::studies::common::sig;
use crate::experiment::studies::common::table::Table;
use std::fmt::Write;

/// The Markdown section.
pub fn report(f: &ExperimentFile, spec: &CrossingSpec, r: &CrossingResult) -> String {
    let (_, _, sym) = parameter_names(spec.parameter);
    let mut report = String::new();
    let _ = writeln!(
        report,
        "Drive: sine at {} Hz ({}), {} V. Each velocity is the peak over one period of the periodic state \
         (per-period peak steady to {} relative over three periods, at most {} periods); {} steps per period; \
         crossings by bisection in log {sym} to {} relative.\n",
        sig(r.frequency, 5),
        freq_label(r.frequency_spec),
        sig(r.amplitude, 3),
        spec.cycle_tolerance,
        spec.max_cycles,
        f.grid.steps_per_period,
        CROSSING_REL_TOL
    );
    let mut table = Table::new([
        "incompressible solution".to_string(),
        format!("crossing(s) {sym} (mm)"),
    ]);
    for (m, cs) in &r.crossings {
        let mark = if *m == spec.headline {
            " (headline: the first)"
        } else {
            ""
        };
        let list = if cs.is_empty() {
            "no crossing in range".to_string()
        } else {
            cs.iter().map(|c| sig(*c, 3)).collect::<Vec<_>>().join(", ")
        };
        table.row([format!("{}{mark}", model_name(*m)), list]);
    }
    report.push_str(&table.to_string());
    let _ = writeln!(
        report,
        "\nThe headline uses the incompressible-cavity limit of the same actuator, chosen before the numbers were \
         seen as the literal reading of the paper's \"simple incompressible treatment of the cavity\": the diaphragm \
         pushes the cavity's contents through the orifice and feels its inertia and viscosity, and the orifice \
         carries exactly the swept volume flux, so Ū = (dV/dt)/(πR_o²) holds with the loaded diaphragm's dV/dt.\n"
    );
    if !r.sensitivity.is_empty() {
        let _ = writeln!(
            report,
            "Sensitivity of the headline crossing to the drive (choices the paper does not state):\n"
        );
        let mut table = Table::new(["drive".to_string(), format!("crossing {sym} (mm)")]);
        for (change, c) in &r.sensitivity {
            table.row([
                drive_label(r, change),
                c.map_or("no crossing within ×4".to_string(), |c| sig(c, 3)),
            ]);
        }
        report.push_str(&table.to_string());
    }
    report
}

/// The warnings: several headline crossings, unconverged points, device warnings.
pub fn warnings(_: &ExperimentFile, spec: &CrossingSpec, r: &CrossingResult) -> Vec<String> {
    let (_, _, sym) = parameter_names(spec.parameter);
    let mut warnings = vec![];
    if r.headline_crossings > 1 {
        warnings.push(format!(
            "the headline solution crosses the numerical one {} times; the first is reported",
            r.headline_crossings
        ));
    }
    let unconverged: Vec<String> = r
        .points
        .iter()
        .filter(|p| !p.converged)
        .map(|p| sig(p.x_mm, 3))
        .collect();
    if !unconverged.is_empty() {
        warnings.push(format!(
            "periodic state not reached within {} periods at {sym} = {} mm",
            spec.max_cycles,
            unconverged.join(", ")
        ));
    }
    for w in &r.device_warnings {
        warnings.push(format!(
            "for {sym} in [{}, {}] mm: {}",
            sig(w.from_mm, 3),
            sig(w.to_mm, 3),
            w.message
        ));
    }
    warnings
}

/// How a sensitivity drive is described.
fn drive_label(r: &CrossingResult, change: &DriveChange) -> String {
    match *change {
        DriveChange::Frequency { spec, hz } => format!(
            "f = {} Hz ({}), {} V",
            sig(hz, 5),
            freq_label(spec),
            sig(r.amplitude, 3)
        ),
        DriveChange::Field {
            field_v_per_um,
            amplitude,
        } => format!(
            "f = {} Hz, field {} V/µm ({} V)",
            sig(r.frequency, 5),
            sig(field_v_per_um, 3),
            sig(amplitude, 3)
        ),
    }
}

fn freq_label(f: FrequencySpec) -> String {
    match f {
        FrequencySpec::Hz(hz) => format!("{hz} Hz given"),
        FrequencySpec::Named(NamedFrequency::Eigenfrequency) => "plate eigenfrequency".into(),
        FrequencySpec::Named(NamedFrequency::DeflectionPeak) => {
            "plate deflection-response peak".into()
        }
    }
}
