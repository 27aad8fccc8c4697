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
        if r.id.split('.').count() < 2 || r.id.split('.').any(str::is_empty) {
            c.push(
                format!("reference[{i}].id"),
                format!(
                    "is {:?}; must be a result id such as \"{}.name\"",
                    r.id, f.id
                ),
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
        c.positive("step_response.duration_us", s.duration_us);
        c.positive(
            "step_response.puff_time_constants",
            Some(s.puff_time_constants),
        );
        c.positive("step_response.helmholtz_periods", Some(s.helmholtz_periods));
        if !(s.criterion.is_finite() && s.criterion > 0.0 && s.criterion < 1.0) {
            c.push(
                "step_response.criterion",
                format!(
                    "is {}; must be in (0, 1) (a fraction of Ū_max)",
                    s.criterion
                ),
            );
        }
        if !(s.puff_level.is_finite() && s.puff_level > 0.0 && s.puff_level < 1.0) {
            c.push(
                "step_response.puff_level",
                format!(
                    "is {}; must be in (0, 1) (a fraction of Ū_max)",
                    s.puff_level
                ),
            );
        }
        if !(10..=1_000_000).contains(&s.max_points) {
            c.push(
                "step_response.max_points",
                format!("is {}; must be an integer in [10, 1000000]", s.max_points),
            );
        }
        if f.drive.waveform != WaveformKind::Step {
            c.push(
                "drive.waveform",
                "a step_response study drives a pressure jump: waveform must be \"step\"",
            );
        }
    }
    if let Some(s) = &f.helmholtz_threshold {
        c.range(
            "helmholtz_threshold.orifice_radius_um",
            &s.orifice_radius_um,
            1e-3,
            1e9,
        );
        if let Some(z) = &s.zoom_radius_um {
            c.range("helmholtz_threshold.zoom_radius_um", z, 1e-3, 1e9);
        }
        for (name, v) in std::iter::once(("criterion", &s.criterion)).chain(
            s.sensitivity_criteria
                .iter()
                .map(|v| ("sensitivity_criteria", v)),
        ) {
            if !(v.is_finite() && *v > 0.0 && *v < 1.0) {
                c.push(
                    format!("helmholtz_threshold.{name}"),
                    format!("is {v}; must be in (0, 1) (a fraction of Ū_max)"),
                );
            }
        }
        for v in std::iter::once(&s.helmholtz_periods).chain(&s.sensitivity_helmholtz_periods) {
            if !(v.is_finite() && *v > 0.0 && *v <= 1000.0) {
                c.push(
                    "helmholtz_threshold.helmholtz_periods",
                    format!("is {v}; must be in (0, 1000]"),
                );
            }
        }
        for n in &s.sensitivity_steps_per_period {
            if !(10..=1_000_000).contains(n) {
                c.push(
                    "helmholtz_threshold.sensitivity_steps_per_period",
                    format!("is {n}; must be an integer in [10, 1000000]"),
                );
            }
        }
        c.positive(
            "helmholtz_threshold.bisection_tolerance_um",
            Some(s.bisection_tolerance_um),
        );
        if f.drive.waveform != WaveformKind::Step {
            c.push(
                "drive.waveform",
                "a helmholtz_threshold study drives a pressure jump: waveform must be \"step\"",
            );
        }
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
        c.positive("pzt_sizing.field_v_per_um", Some(s.field_v_per_um));
        c.positive("pzt_sizing.voltage_v", Some(s.voltage_v));
        if !(3..=10_000).contains(&s.scan_points) {
            c.push(
                "pzt_sizing.scan_points",
                format!("is {}; must be an integer in [3, 10000]", s.scan_points),
            );
        }
        c.positive(
            "pzt_sizing.thickness_tolerance_um",
            Some(s.thickness_tolerance_um),
        );
        c.positive(
            "pzt_sizing.radius_tolerance_mm",
            Some(s.radius_tolerance_mm),
        );
        for n in &s.sensitivity_nodes {
            if !(4..=100_000).contains(n) {
                c.push(
                    "pzt_sizing.sensitivity_nodes",
                    format!("has {n}; each must be an integer in [4, 100000]"),
                );
            }
        }
        for nu in &s.sensitivity_poisson_ratios {
            if !(nu.is_finite() && *nu > -1.0 && *nu < 0.5) {
                c.push(
                    "pzt_sizing.sensitivity_poisson_ratios",
                    format!("has {nu}; each must be in (-1, 0.5)"),
                );
            }
        }
        let rd_mm = f.device.diaphragm_radius_mm.or(match f.device.preset {
            Preset::Crook => Some(Device::crook().diaphragm.radius * 1e3),
            Preset::PressureJump => f.device.g_um.map(|g| 50.0 * g * 1e-3),
        });
        if let Some(rd) = rd_mm
            && s.radius_mm.to >= rd
        {
            c.push(
                "pzt_sizing.radius_mm.to",
                format!(
                    "is {}; must be below the diaphragm radius ({rd} mm): a PZT edge on the clamp does no work",
                    s.radius_mm.to
                ),
            );
        }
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
        if !(s.settle_e_folds.is_finite() && (1.0..=100.0).contains(&s.settle_e_folds)) {
            c.push(
                "frequency_response.settle_e_folds",
                format!("is {}; must be in [1, 100]", s.settle_e_folds),
            );
        }
        c.positive(
            "frequency_response.peak_tolerance_hz",
            Some(s.peak_tolerance_hz),
        );
        if !(s.settle_check_factor.is_finite() && s.settle_check_factor <= 100.0) {
            c.push(
                "frequency_response.settle_check_factor",
                format!(
                    "is {}; must be finite and <= 100 (<= 1 disables the check)",
                    s.settle_check_factor
                ),
            );
        }
        if f.drive.waveform != WaveformKind::Sine {
            c.push(
                "drive.waveform",
                "a frequency_response study drives a sine: waveform must be \"sine\"",
            );
        }
        if f.drive.frequency.is_some() {
            c.push(
                "drive.frequency",
                "a frequency_response study sweeps the frequency: leave drive.frequency out",
            );
        }
    }
    if let Some(s) = &f.design {
        check_design(f, s, c);
    }
    if let Some(s) = &f.demands {
        for (name, v) in [
            ("demands.freestream_velocity", s.freestream_velocity),
            ("demands.friction_velocity", s.friction_velocity),
            (
                "demands.kinematic_viscosity_mm2_per_s",
                s.kinematic_viscosity_mm2_per_s,
            ),
            (
                "demands.streak_spacing_wall_units",
                s.streak_spacing_wall_units,
            ),
            (
                "demands.streak_length_per_spacing",
                s.streak_length_per_spacing,
            ),
            (
                "demands.max_orifice_diameter_wall_units",
                s.max_orifice_diameter_wall_units,
            ),
            (
                "demands.burst_angular_frequency_wall_units",
                s.burst_angular_frequency_wall_units,
            ),
            (
                "demands.burst_periods_per_actuation",
                s.burst_periods_per_actuation,
            ),
            ("demands.mean_free_path_um", s.mean_free_path_um),
        ] {
            c.positive(name, Some(v));
        }
        c.range(
            "demands.orifice_diameter_um",
            &s.orifice_diameter_um,
            1e-9,
            1e9,
        );
        if !s.orifice_diameter_um.log {
            c.push(
                "demands.orifice_diameter_um.log",
                "the Knudsen-number figure is log-log: set log = true",
            );
        }
        for (i, m) in s.marked_orifices.iter().enumerate() {
            c.positive(
                &format!("demands.marked_orifices[{i}].diameter_um"),
                Some(m.diameter_um),
            );
        }
        if let Some(r) = &s.friction_velocity_sweep {
            c.range("demands.friction_velocity_sweep", r, 1e-9, 1e6);
        }
    }
}

/// Checks of a `[design]` table.
fn check_design(f: &ExperimentFile, s: &DesignSpec, c: &mut Checker<'_>) {
    let r = &s.requirements;
    for (name, v) in [
        ("min_damping_ratio", r.min_damping_ratio),
        (
            "max_orifice_diameter_wall_units",
            r.max_orifice_diameter_wall_units,
        ),
        (
            "max_diaphragm_diameter_wall_units",
            r.max_diaphragm_diameter_wall_units,
        ),
        ("max_knudsen", r.max_knudsen),
        ("min_length_to_radius", r.min_length_to_radius),
        (
            "max_response_time_burst_periods",
            r.max_response_time_burst_periods,
        ),
        ("diaphragm_response_radians", r.diaphragm_response_radians),
        (
            "min_mode1_frequency_burst_multiples",
            r.min_mode1_frequency_burst_multiples,
        ),
        ("max_deflection_to_thickness", r.max_deflection_to_thickness),
        ("max_drive_voltage_v", r.max_drive_voltage_v),
    ] {
        c.positive(&format!("design.requirements.{name}"), v);
    }
    for (name, v) in [
        ("max_area_ratio", r.max_area_ratio),
        ("max_compression", r.max_compression),
    ] {
        if let Some(v) = v
            && !(v.is_finite() && v > 0.0 && v < 1.0)
        {
            c.push(
                format!("design.requirements.{name}"),
                format!("is {v}; must be in (0, 1)"),
            );
        }
    }
    let wall_units = r.max_orifice_diameter_wall_units.is_some()
        || r.max_diaphragm_diameter_wall_units.is_some()
        || r.max_response_time_burst_periods.is_some()
        || r.min_mode1_frequency_burst_multiples.is_some();
    match &s.flight {
        Some(fl) => {
            c.positive(
                "design.flight.freestream_velocity",
                Some(fl.freestream_velocity),
            );
            c.positive(
                "design.flight.friction_velocity",
                Some(fl.friction_velocity),
            );
            c.positive(
                "design.flight.kinematic_viscosity_mm2_per_s",
                Some(fl.kinematic_viscosity_mm2_per_s),
            );
        }
        None if wall_units => c.push(
            "design.flight",
            "requirements in wall units or burst periods need a [design.flight] table",
        ),
        None => {}
    }
    if r.max_response_time_burst_periods.is_some() && r.diaphragm_response_radians.is_none() {
        c.push(
            "design.requirements.diaphragm_response_radians",
            "the response-time requirement needs the diaphragm's k_d (tau_d = k_d/omega_1)",
        );
    }
    let b = &s.bounds;
    for (name, v) in [
        ("orifice_radius_um", b.orifice_radius_um),
        ("orifice_length_um", b.orifice_length_um),
        ("cavity_height_um", b.cavity_height_um),
        ("diaphragm_radius_um", b.diaphragm_radius_um),
        ("diaphragm_thickness_um", b.diaphragm_thickness_um),
    ] {
        if let Some([lo, hi]) = v
            && !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo < hi)
        {
            c.push(
                format!("design.bounds.{name}"),
                format!("is [{lo}, {hi}]; must be [min, max] with 0 < min < max"),
            );
        }
    }
    if !(1..=10_000).contains(&s.max_refinements) {
        c.push(
            "design.max_refinements",
            format!("is {}; must be an integer in [1, 10000]", s.max_refinements),
        );
    }
    c.positive("design.refinement_tolerance", Some(s.refinement_tolerance));
    if s.study != DesignStudy::HelmholtzOrifice {
        if f.drive.waveform != WaveformKind::Step || f.drive.field_v_per_um.is_none() {
            c.push(
                "drive",
                "a design study drives a pressure-jump actuator: waveform = \"step\" with field_v_per_um",
            );
        }
        if f.drive.amplitude_v.is_some() {
            c.push(
                "drive.amplitude_v",
                "the design scales the PZT, so the drive is a field (field_v_per_um), not a voltage",
            );
        }
    }
    match (s.study, &s.helmholtz) {
        (DesignStudy::HelmholtzOrifice, None) => c.push(
            "design.helmholtz",
            "study = \"helmholtz_orifice\" needs a [design.helmholtz] table",
        ),
        (DesignStudy::HelmholtzOrifice, Some(h)) => {
            if h.g_um.is_empty() && !h.crook {
                c.push(
                    "design.helmholtz.g_um",
                    "list at least one scale (or crook = true)",
                );
            }
            for g in &h.g_um {
                c.positive("design.helmholtz.g_um", Some(*g));
            }
            c.positive(
                "design.helmholtz.correction_factor",
                Some(h.correction_factor),
            );
            if r.min_damping_ratio.is_none() {
                c.push(
                    "design.requirements.min_damping_ratio",
                    "the Helmholtz-limited orifice needs min_damping_ratio (1 = Eq. 20)",
                );
            }
        }
        (_, Some(_)) => c.push(
            "design.helmholtz",
            "only study = \"helmholtz_orifice\" takes a [design.helmholtz] table",
        ),
        _ => {}
    }
    match (s.study, &s.pareto) {
        (DesignStudy::Pareto, None) => c.push(
            "design.pareto",
            "study = \"pareto\" needs a [design.pareto] table",
        ),
        (DesignStudy::Pareto, Some(p)) => {
            c.range(
                "design.pareto.response_time_burst_periods",
                &p.response_time_burst_periods,
                1e-6,
                1e6,
            );
            c.range(
                "design.pareto.min_damping_ratio",
                &p.min_damping_ratio,
                1e-6,
                1e6,
            );
        }
        (_, Some(_)) => c.push(
            "design.pareto",
            "only study = \"pareto\" takes a [design.pareto] table",
        ),
        _ => {}
    }
    if let Some(v) = &s.verification {
        c.positive(
            "design.verification.duration_response_times",
            Some(v.duration_response_times),
        );
        if let Some(n) = v.steps_per_time_scale
            && !(10..=1_000_000).contains(&n)
        {
            c.push(
                "design.verification.steps_per_time_scale",
                format!("is {n}; must be an integer in [10, 1000000]"),
            );
        }
        c.non_negative(
            "design.verification.inflow_tolerance",
            Some(v.inflow_tolerance),
        );
    }
    if let Some(bf) = &s.brute_force {
        if !(2..=200).contains(&bf.points_per_axis) {
            c.push(
                "design.brute_force.points_per_axis",
                format!("is {}; must be an integer in [2, 200]", bf.points_per_axis),
            );
        }
        if !(1..=1000).contains(&bf.levels) {
            c.push(
                "design.brute_force.levels",
                format!("is {}; must be an integer in [1, 1000]", bf.levels),
            );
        }
        if !(bf.shrink > 0.0 && bf.shrink < 1.0) {
            c.push(
                "design.brute_force.shrink",
                format!("is {}; must be in (0, 1)", bf.shrink),
            );
        }
        let missing: Vec<&str> = [
            ("orifice_radius_um", b.orifice_radius_um),
            ("orifice_length_um", b.orifice_length_um),
            ("cavity_height_um", b.cavity_height_um),
            ("diaphragm_radius_um", b.diaphragm_radius_um),
            ("diaphragm_thickness_um", b.diaphragm_thickness_um),
        ]
        .iter()
        .filter(|(_, v)| v.is_none())
        .map(|(n, _)| *n)
        .collect();
        if !missing.is_empty() {
            c.push(
                "design.bounds",
                format!(
                    "the brute-force grid needs bounds on every size; missing: {}",
                    missing.join(", ")
                ),
            );
        }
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
