//! Reading and checking experiment files, and turning their device and drive
//! sections into model values.
//!
//! Every problem in a file is collected and reported together, each with the file,
//! the line and column, the field, the value and what it must be, so a user editing a
//! copy of a study can fix it in one pass. Syntax and structure (unknown keys, types,
//! enum values, missing keys) are [`diagnostics`](super::diagnostics)' passes; the
//! semantic checks — ranges, relations between fields — live here, one block per
//! study kind in [`check_kind`].

use crate::error::ModelError;
pub use crate::experiment::diagnostics::{Excerpt, Problem};
use crate::experiment::diagnostics::{Report, locate, parse_structure};
use crate::experiment::spec::*;
use crate::model::device::{DRIVE_FIELD, Device};
use crate::model::drive::Waveform;
use std::path::{Path, PathBuf};
use thiserror::Error;
use toml::de::DeTable;

/// Errors of loading an experiment.
#[derive(Debug, Error)]
pub enum ExperimentError {
    /// The file could not be read.
    #[error("cannot read experiment file {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file has problems.
    #[error("{}", Report { path, problems })]
    Invalid {
        /// The file.
        path: PathBuf,
        /// Everything wrong with it.
        problems: Vec<Problem>,
    },
}

/// A loaded, checked experiment.
#[derive(Debug, Clone, PartialEq)]
pub struct Experiment {
    /// Where it came from.
    pub path: PathBuf,
    /// Its contents.
    pub file: ExperimentFile,
}

/// Largest plate grid a file may ask for: the studies' modal analysis is a dense
/// symmetric eigen-solve, O(N³): 1.7 s at 1000 nodes, 50 s at 2000 (release, one
/// core), and the paper uses 20-80 nodes.
pub const MAX_DIAPHRAGM_NODES: usize = 1000;

/// Largest orifice grid: every coupled step solves it a few times in O(N); 10 000
/// nodes is 500 times the paper's ~20 and keeps a study within minutes.
pub const MAX_ORIFICE_NODES: usize = 10_000;

/// Largest |d31| accepted, pm/V: above every known piezoelectric (PMN-PT single
/// crystals reach ~2000 pm/V), so a larger value is a unit mistake.
pub const MAX_D31_PM_PER_V: f64 = 5000.0;

/// Collects problems while checking; each is located by its dotted field path in the
/// parsed document, so the line and column are the key's own.
struct Checker<'a> {
    text: &'a str,
    doc: &'a DeTable<'a>,
    problems: Vec<Problem>,
}

impl Checker<'_> {
    fn push(&mut self, field: impl Into<String>, message: impl Into<String>) {
        let field = field.into();
        let span = locate(self.doc, &field);
        self.problems
            .push(Problem::at(self.text, span, field, message));
    }

    fn positive(&mut self, field: &str, v: Option<f64>) {
        if let Some(v) = v
            && !(v.is_finite() && v > 0.0)
        {
            self.push(field, format!("is {v}; must be a finite number > 0"));
        }
    }

    fn non_negative(&mut self, field: &str, v: Option<f64>) {
        if let Some(v) = v
            && !(v.is_finite() && v >= 0.0)
        {
            self.push(field, format!("is {v}; must be a finite number >= 0"));
        }
    }

    /// An optional number in `[min, max]` (finite).
    fn within(&mut self, field: &str, v: Option<f64>, min: f64, max: f64, why: &str) {
        if let Some(v) = v
            && !(v.is_finite() && v >= min && v <= max)
        {
            self.push(field, format!("is {v}; must be in [{min}, {max}]{why}"));
        }
    }

    fn range(&mut self, field: &str, r: &RangeSpec, min: f64, max: f64) {
        for (name, v) in [("from", r.from), ("to", r.to)] {
            // A log range from 0 gets the log message below, not this one too.
            let log_start = r.log && name == "from" && v <= 0.0;
            let in_range = v.is_finite() && v >= min && v <= max;
            if !(log_start || in_range) {
                self.push(
                    format!("{field}.{name}"),
                    format!("is {v}; must be in [{min}, {max}]"),
                );
            }
        }
        if r.from >= r.to {
            self.push(
                format!("{field}.to"),
                format!("is {}; must be greater than `from` ({})", r.to, r.from),
            );
        }
        if !(2..=10_000).contains(&r.points) {
            self.push(
                format!("{field}.points"),
                format!("is {}; must be an integer in [2, 10000]", r.points),
            );
        }
        if r.log && r.from <= 0.0 {
            self.push(
                format!("{field}.from"),
                format!(
                    "is {}; must be > 0 on a logarithmic range (and in [{min}, {max}])",
                    r.from
                ),
            );
        }
    }
}

/// Reads and checks an experiment file.
pub fn load(path: &Path) -> Result<Experiment, ExperimentError> {
    let text = std::fs::read_to_string(path).map_err(|source| ExperimentError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse(&text, path)
}

/// Parses and checks experiment text (`path` names it in errors).
pub fn parse(text: &str, path: &Path) -> Result<Experiment, ExperimentError> {
    let invalid = |problems| ExperimentError::Invalid {
        path: path.to_path_buf(),
        problems,
    };
    let structure = parse_structure(text);
    let Some(file) = structure.file else {
        return Err(invalid(structure.problems));
    };
    let structural = structure.problems;
    let mut c = Checker {
        text,
        doc: structure.doc.get_ref(),
        problems: vec![],
    };
    check(&file, &mut c);
    check_geometry(&file, &mut c);
    if structural.is_empty() && c.problems.is_empty() {
        // Building the device catches what only the model knows.
        if let Err(e) = build_device(&file.device, file.grid.diaphragm_nodes) {
            push_model_error(&mut c, &e);
        }
    }
    if structural.is_empty() && c.problems.is_empty() {
        return Ok(Experiment {
            path: path.to_path_buf(),
            file,
        });
    }
    // With structural problems the checks ran on a stand-in; only what they say about
    // tables the structure pass found nothing wrong with is real.
    let top = |field: &str| field.split(['.', '[']).next().unwrap_or("").to_string();
    let mut blocked: Vec<String> = structural.iter().map(|p| top(&p.field)).collect();
    if blocked.iter().any(|t| t == "id") {
        blocked.push("reference".into()); // reference ids are checked against the id
    }
    if blocked.iter().any(|t| t == "kind") {
        blocked.push("drive".into()); // some kinds constrain the drive
    }
    let mut problems = structural;
    problems.extend(
        c.problems
            .into_iter()
            .filter(|p| !blocked.contains(&top(&p.field))),
    );
    problems.sort_by_key(|p| p.location.unwrap_or((usize::MAX, 0)));
    Err(invalid(problems))
}

/// Maps a model parameter name to the experiment-file field it comes from, and the
/// factor from SI to that field's unit.
fn field_of(name: &str) -> (String, f64) {
    let (f, scale) = match name {
        "orifice_radius" => ("device.orifice_radius_mm", 1e3),
        "orifice_length" => ("device.orifice_length_mm", 1e3),
        "cavity_height" => ("device.cavity_height_mm", 1e3),
        "diaphragm_radius" => ("device.diaphragm_radius_mm", 1e3),
        "diaphragm_thickness" => ("device.diaphragm_thickness_um", 1e6),
        "piezo_radius" => ("device.piezo_radius_mm", 1e3),
        "piezo_thickness" => ("device.piezo_thickness_um", 1e6),
        "structural_damping" => ("device.structural_damping", 1.0),
        "d31" => ("device.d31_pm_per_v", 1e12),
        "g" => ("device.g_um", 1e6),
        "damping_factor" => ("device.damping_factor", 1.0),
        "diaphragm_nodes" => ("grid.diaphragm_nodes", 1.0),
        "orifice_nodes" | "n_points" => ("grid.orifice_nodes", 1.0),
        "time_step" | "dt" => ("grid.dt_us", 1e6),
        other => return (format!("device.{other}"), 1.0),
    };
    (f.to_string(), scale)
}

fn push_model_error(c: &mut Checker<'_>, e: &ModelError) {
    match e {
        ModelError::InvalidParameter {
            name,
            value,
            allowed,
        } => {
            let (field, scale) = field_of(name);
            c.push(
                field,
                format!(
                    "gives {name} = {} in the file's unit; must be {allowed} (SI)",
                    value * scale
                ),
            )
        }
        other => c.push("device", other.to_string()),
    }
}

/// Relations between sizes that only the complete device (preset + overrides) has:
/// R_p ≤ R_d, R_o < R_d. Messages name the overridden field and use the file's units.
fn check_geometry(f: &ExperimentFile, c: &mut Checker<'_>) {
    let d = &f.device;
    let Ok(dev) = preset_with_overrides(d) else {
        return;
    };
    // Millimetres, rounded to 7 significant digits so 13 mm does not print as
    // 13.000000000000002.
    let mm = |x: f64| format!("{:.6e}", x * 1e3).parse::<f64>().unwrap_or(x * 1e3);
    let r_d = mm(dev.diaphragm.radius);
    // A relation is only worth stating between sizes that are themselves valid.
    let valid = |c: &Checker<'_>, fields: &[&str]| {
        !c.problems
            .iter()
            .any(|p| fields.iter().any(|f| p.field == format!("device.{f}")))
    };
    let scale = if d.preset == Preset::PressureJump {
        "g_um"
    } else {
        "diaphragm_radius_mm"
    };
    let sizes_ok = |c: &Checker<'_>, f: &str| valid(c, &[f, "diaphragm_radius_mm", scale]);
    if sizes_ok(c, "piezo_radius_mm") && dev.piezo.radius > dev.diaphragm.radius {
        let field = if d.piezo_radius_mm.is_some() {
            "device.piezo_radius_mm"
        } else {
            "device.diaphragm_radius_mm"
        };
        c.push(
            field,
            format!(
                "gives R_p = {} mm > R_d = {r_d} mm; the PZT disk must fit on the diaphragm (R_p <= R_d)",
                mm(dev.piezo.radius)
            ),
        );
    }
    if sizes_ok(c, "orifice_radius_mm") && dev.orifice.radius >= dev.diaphragm.radius {
        let field = if d.orifice_radius_mm.is_some() {
            "device.orifice_radius_mm"
        } else {
            "device.diaphragm_radius_mm"
        };
        c.push(
            field,
            format!(
                "gives R_o = {} mm >= R_d = {r_d} mm; the orifice must fit in the cavity cap (R_o < R_d)",
                mm(dev.orifice.radius)
            ),
        );
    }
}

fn check(f: &ExperimentFile, c: &mut Checker<'_>) {
    if f.id.is_empty()
        || !f
            .id
            .chars()
            .all(|ch| ch.is_ascii_lowercase() || ch.is_ascii_digit() || ch == '_')
    {
        c.push(
            "id",
            format!(
                "is {:?}; must be non-empty lowercase letters, digits and `_`",
                f.id
            ),
        );
    }
    let d = &f.device;
    match d.preset {
        Preset::PressureJump if d.g_um.is_none() => c.push(
            "device.g_um",
            "is missing; the pressure_jump preset needs its scale g_um (µm, finite and > 0)",
        ),
        Preset::Crook => {
            if d.g_um.is_some() {
                c.push("device.g_um", "only the pressure_jump preset has a scale g");
            }
            if d.damping_factor.is_some() {
                c.push(
                    "device.damping_factor",
                    "only the pressure_jump preset sets its damping from mode 1; use structural_damping",
                );
            }
        }
        _ => {}
    }
    for (name, v) in [
        ("device.g_um", d.g_um),
        ("device.orifice_radius_mm", d.orifice_radius_mm),
        ("device.orifice_length_mm", d.orifice_length_mm),
        ("device.cavity_height_mm", d.cavity_height_mm),
        ("device.diaphragm_radius_mm", d.diaphragm_radius_mm),
        ("device.diaphragm_thickness_um", d.diaphragm_thickness_um),
        ("device.piezo_thickness_um", d.piezo_thickness_um),
    ] {
        c.positive(name, v);
    }
    c.non_negative("device.piezo_radius_mm", d.piezo_radius_mm);
    c.non_negative("device.structural_damping", d.structural_damping);
    c.non_negative("device.damping_factor", d.damping_factor);
    c.within(
        "device.d31_pm_per_v",
        d.d31_pm_per_v,
        0.0,
        MAX_D31_PM_PER_V,
        " pm/V (|d31| of PZT ceramics is ~100-300, of relaxor single crystals up to ~2000)",
    );
    let dr = &f.drive;
    if dr.field_v_per_um.is_some() && dr.amplitude_v.is_some() {
        c.push(
            "drive.amplitude_v",
            "give either field_v_per_um or amplitude_v, not both",
        );
    }
    for (name, v) in [
        ("drive.field_v_per_um", dr.field_v_per_um),
        ("drive.amplitude_v", dr.amplitude_v),
    ] {
        if let Some(v) = v
            && !(v.is_finite() && v.abs() <= 1e4)
        {
            c.push(
                name,
                format!("is {v}; must be finite with magnitude <= 1e4"),
            );
        }
    }
    if let Some(FrequencySpec::Hz(hz)) = dr.frequency {
        c.positive("drive.frequency", Some(hz));
    }
    let g = &f.grid;
    for (name, n, max) in [
        (
            "grid.diaphragm_nodes",
            g.diaphragm_nodes,
            MAX_DIAPHRAGM_NODES,
        ),
        ("grid.orifice_nodes", g.orifice_nodes, MAX_ORIFICE_NODES),
    ] {
        if !(4..=max).contains(&n) {
            c.push(name, format!("is {n}; must be an integer in [4, {max}]"));
        }
    }
    c.positive("grid.dt_us", g.dt_us);
    if !(10..=1_000_000).contains(&g.steps_per_period) {
        c.push(
            "grid.steps_per_period",
            format!(
                "is {}; must be an integer in [10, 1000000]",
                g.steps_per_period
            ),
        );
    }
    for (i, r) in f.references.iter().enumerate() {
        if !r.paper.is_finite() {
            c.push(
                format!("reference[{i}].paper"),
                format!("is {}; must be finite", r.paper),
            );
        }
        if !(r.tolerance.is_finite() && r.tolerance >= 0.0) {
            c.push(
                format!("reference[{i}].tolerance"),
                format!("is {}; must be a finite number >= 0", r.tolerance),
            );
        }
        if !r.id.starts_with(&format!("{}.", f.id)) {
            c.push(
                format!("reference[{i}].id"),
                format!("is {:?}; must start with the study id \"{}.\"", r.id, f.id),
            );
        }
    }
    check_kind(f, c);
}

fn check_kind(f: &ExperimentFile, c: &mut Checker<'_>) {
    const BIG: f64 = 1e12;
    if let Some(s) = &f.resonance {
        c.range("resonance.sweep_hz", &s.sweep_hz, 1e-3, BIG);
        c.positive("resonance.measured_hz", Some(s.measured_hz));
        c.positive("resonance.peak_tolerance_hz", Some(s.peak_tolerance_hz));
        if !(1..=1000).contains(&s.periods) {
            c.push(
                "resonance.periods",
                format!("is {}; must be an integer in [1, 1000]", s.periods),
            );
        }
        if !(1..=20).contains(&s.modes) {
            c.push(
                "resonance.modes",
                format!("is {}; must be an integer in [1, 20]", s.modes),
            );
        }
    }
    if let Some(s) = &f.crossing {
        c.range("crossing.range_mm", &s.range_mm, 1e-6, 1e6);
        if s.incompressible.is_empty() {
            c.push(
                "crossing.incompressible",
                "must list at least one model: vacuum, coupled, stiff_cavity",
            );
        }
        if !s.incompressible.contains(&s.headline) {
            c.push(
                "crossing.headline",
                format!(
                    "{:?} must be one of the listed `incompressible` models",
                    s.headline
                ),
            );
        }
        c.positive("crossing.stiff_cavity_factor", Some(s.stiff_cavity_factor));
        if let Some([centre, half]) = s.experiment_mm {
            c.positive("crossing.experiment_mm", Some(centre));
            c.non_negative("crossing.experiment_mm", Some(half));
        }
        for v in &s.sensitivity_fields_v_per_um {
            c.positive("crossing.sensitivity_fields_v_per_um", Some(*v));
        }
        for v in &s.sensitivity_frequencies {
            if let FrequencySpec::Hz(hz) = v {
                c.positive("crossing.sensitivity_frequencies", Some(*hz));
            }
        }
        c.positive("crossing.cycle_tolerance", Some(s.cycle_tolerance));
        if !(3..=100_000).contains(&s.max_cycles) {
            c.push(
                "crossing.max_cycles",
                format!("is {}; must be an integer in [3, 100000]", s.max_cycles),
            );
        }
        if f.drive.waveform != WaveformKind::Sine {
            c.push(
                "drive.waveform",
                "a crossing study drives a synthetic jet: waveform must be \"sine\"",
            );
        }
    }
    if let Some(s) = &f.step_response {
        if s.orifice_radii_um.is_empty() {
            c.push(
                "step_response.orifice_radii_um",
                "must list at least one radius",
            );
        }
        for r in &s.orifice_radii_um {
            c.positive("step_response.orifice_radii_um", Some(*r));
        }
        c.positive("step_response.duration_us", Some(s.duration_us));
    }
    if let Some(s) = &f.helmholtz_threshold {
        c.range(
            "helmholtz_threshold.orifice_radius_um",
            &s.orifice_radius_um,
            1e-3,
            1e9,
        );
        c.positive("helmholtz_threshold.criterion", Some(s.criterion));
        for v in &s.sensitivity_criteria {
            c.positive("helmholtz_threshold.sensitivity_criteria", Some(*v));
        }
        c.positive(
            "helmholtz_threshold.helmholtz_periods",
            Some(s.helmholtz_periods),
        );
        c.positive(
            "helmholtz_threshold.bisection_tolerance_um",
            Some(s.bisection_tolerance_um),
        );
    }
    if let Some(s) = &f.optimum_scaling {
        if s.g_um.is_empty() {
            c.push("optimum_scaling.g_um", "must list at least one scale");
        }
        for g in &s.g_um {
            c.positive("optimum_scaling.g_um", Some(*g));
        }
        c.range("optimum_scaling.radius_ratio", &s.radius_ratio, 1e-3, 1e3);
        c.positive("optimum_scaling.radius_tolerance", Some(s.radius_tolerance));
        for v in &s.sensitivity_damping_factors {
            c.positive("optimum_scaling.sensitivity_damping_factors", Some(*v));
        }
        c.positive(
            "optimum_scaling.puff_time_constants",
            Some(s.puff_time_constants),
        );
    }
    if let Some(s) = &f.pzt_sizing {
        c.range("pzt_sizing.thickness_um", &s.thickness_um, 1e-3, 1e6);
        c.range("pzt_sizing.radius_mm", &s.radius_mm, 1e-6, 1e6);
    }
    if let Some(s) = &f.frequency_response {
        c.range(
            "frequency_response.frequency_hz",
            &s.frequency_hz,
            1e-3,
            BIG,
        );
        if !(1..=1000).contains(&s.periods) {
            c.push(
                "frequency_response.periods",
                format!("is {}; must be an integer in [1, 1000]", s.periods),
            );
        }
    }
    if let Some(s) = &f.demands {
        c.positive("demands.freestream_velocity", Some(s.freestream_velocity));
        c.positive("demands.friction_velocity", Some(s.friction_velocity));
        c.positive(
            "demands.kinematic_viscosity_mm2_per_s",
            Some(s.kinematic_viscosity_mm2_per_s),
        );
    }
}

/// Builds the device of a `[device]` table. The pressure-jump preset's damping is
/// `damping_factor` (default 1) × the critical damping of plate mode 1 on a grid of
/// `diaphragm_nodes`, computed after the overrides.
pub fn build_device(d: &DeviceSpec, diaphragm_nodes: usize) -> Result<Device, ModelError> {
    let mut device = preset_with_overrides(d)?;
    device.validate()?;
    match (d.preset, d.structural_damping) {
        (_, Some(v)) => device.diaphragm.damping = v,
        (Preset::PressureJump, None) => {
            let factor = d.damping_factor.unwrap_or(1.0);
            device.diaphragm.damping = factor * device.critical_damping(diaphragm_nodes)?;
        }
        (Preset::Crook, None) => {}
    }
    device.validate()?;
    Ok(device)
}

/// The preset with the table's size overrides applied, not yet validated and with the
/// preset's damping (the semantic checks compare its sizes before any model runs).
fn preset_with_overrides(d: &DeviceSpec) -> Result<Device, ModelError> {
    let mut device = match d.preset {
        Preset::Crook => Device::crook(),
        Preset::PressureJump => {
            let g = d.g_um.unwrap_or(f64::NAN) * 1e-6;
            // The orifice radius is usually swept; 0.4·(lV)^(1/6)-ish defaults are not
            // the paper's, so the preset starts from Eq. 20's order of magnitude: 10 g.
            Device::pressure_jump_undamped(g, 10.0 * g)?
        }
    };
    let mm = 1e-3;
    let um = 1e-6;
    if let Some(v) = d.orifice_radius_mm {
        device.orifice.radius = v * mm;
    }
    if let Some(v) = d.orifice_length_mm {
        device.orifice.length = v * mm;
    }
    if let Some(v) = d.cavity_height_mm {
        device.cavity_height = v * mm;
    }
    if let Some(v) = d.diaphragm_radius_mm {
        device.diaphragm.radius = v * mm;
    }
    if let Some(v) = d.diaphragm_thickness_um {
        device.diaphragm.thickness = v * um;
    }
    if let Some(v) = d.piezo_radius_mm {
        device.piezo.radius = v * mm;
    }
    if let Some(v) = d.piezo_thickness_um {
        device.piezo.thickness = v * um;
    }
    if let Some(v) = d.d31_pm_per_v {
        device.piezo.d31 = v * 1e-12;
    }
    Ok(device)
}

/// Drive amplitude in volts for `device`: the file's amplitude, or its field × t_p,
/// or the default field [`DRIVE_FIELD`] × t_p.
pub fn drive_amplitude(drive: &DriveSpec, device: &Device) -> f64 {
    match (drive.amplitude_v, drive.field_v_per_um) {
        (Some(v), _) => v,
        (None, Some(field)) => field * 1e6 * device.piezo.thickness,
        (None, None) => DRIVE_FIELD * device.piezo.thickness,
    }
}

/// The waveform of a drive at a resolved frequency (Hz; ignored for a step).
pub fn waveform(drive: &DriveSpec, amplitude: f64, frequency: f64) -> Waveform {
    match drive.waveform {
        WaveformKind::Sine => Waveform::Sine {
            amplitude,
            frequency,
        },
        WaveformKind::Step => Waveform::Step {
            amplitude,
            start: 0.0,
        },
    }
}
