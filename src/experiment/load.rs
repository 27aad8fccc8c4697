//! Reading and checking experiment files, and turning their device and drive
//! sections into model values.
//!
//! Every problem in a file is collected and reported together, each with the file,
//! the line and column, the field, the value and what it must be, so a user editing a
//! copy of a study can fix it in one pass.

use crate::error::ModelError;
use crate::experiment::spec::*;
use crate::model::device::{DRIVE_FIELD, Device};
use crate::model::drive::Waveform;
use std::fmt;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// One thing wrong with an experiment file.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Dotted field path, e.g. `crossing.range_mm.points`.
    pub field: String,
    /// What is wrong and what is allowed.
    pub message: String,
    /// 1-based line and column, when known.
    pub location: Option<(usize, usize)>,
}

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
    #[error("{}", Problems { path, problems })]
    Invalid {
        /// The file.
        path: PathBuf,
        /// Everything wrong with it.
        problems: Vec<Problem>,
    },
}

struct Problems<'a> {
    path: &'a Path,
    problems: &'a [Problem],
}

impl fmt::Display for Problems<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = self.problems.len();
        write!(
            f,
            "{} has {n} problem{}:",
            self.path.display(),
            if n == 1 { "" } else { "s" }
        )?;
        for p in self.problems {
            match p.location {
                Some((line, col)) => write!(
                    f,
                    "\n  {}:{line}:{col}: `{}`: {}",
                    self.path.display(),
                    p.field,
                    p.message
                )?,
                None => write!(
                    f,
                    "\n  {}: `{}`: {}",
                    self.path.display(),
                    p.field,
                    p.message
                )?,
            }
        }
        Ok(())
    }
}

/// A loaded, checked experiment.
#[derive(Debug, Clone, PartialEq)]
pub struct Experiment {
    /// Where it came from.
    pub path: PathBuf,
    /// Its contents.
    pub file: ExperimentFile,
}

/// Line and column (1-based) of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before
        .rfind('\n')
        .map_or(before.len(), |i| before.len() - i - 1)
        + 1;
    (line, col)
}

/// Best-effort location of a dotted field in the source: the line of `key =` inside
/// its table (or the table header).
fn locate(text: &str, field: &str) -> Option<(usize, usize)> {
    let mut parts: Vec<&str> = field.split('.').collect();
    let key = parts.pop()?;
    // Array-of-table entries ("reference[2]") and nested tables map onto headers.
    let table = parts.join(".");
    let table = table.split('[').next().unwrap_or("");
    let mut in_table = table.is_empty();
    let mut offset = 0;
    let mut header_hit = None;
    for line in text.split_inclusive('\n') {
        let trimmed = line.trim_start();
        if trimmed.starts_with('[') {
            let name = trimmed
                .trim_start_matches('[')
                .split(']')
                .next()
                .unwrap_or("")
                .trim();
            in_table =
                !table.is_empty() && (name == table || name.starts_with(&format!("{table}.")));
            if table.is_empty() {
                in_table = false;
            }
            if in_table && header_hit.is_none() {
                header_hit = Some(offset);
            }
            if name == field {
                return Some(line_col(text, offset));
            }
        } else if in_table || (table.is_empty() && header_hit.is_none()) {
            let k = trimmed.split('=').next().unwrap_or("").trim();
            if k == key && trimmed.contains('=') {
                return Some(line_col(text, offset + (line.len() - trimmed.len())));
            }
        }
        offset += line.len();
    }
    header_hit.map(|o| line_col(text, o))
}

/// Collects problems while checking.
struct Checker<'a> {
    text: &'a str,
    problems: Vec<Problem>,
}

impl Checker<'_> {
    fn push(&mut self, field: impl Into<String>, message: impl Into<String>) {
        let field = field.into();
        let location = locate(self.text, &field);
        self.problems.push(Problem {
            field,
            message: message.into(),
            location,
        });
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

    fn range(&mut self, field: &str, r: &RangeSpec, min: f64, max: f64) {
        for (name, v) in [("from", r.from), ("to", r.to)] {
            if !(v.is_finite() && v >= min && v <= max) {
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
                "must be > 0 on a logarithmic range",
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
    let file: ExperimentFile = toml::from_str(text).map_err(|e| ExperimentError::Invalid {
        path: path.to_path_buf(),
        problems: vec![Problem {
            field: "(syntax)".into(),
            message: e.message().trim().to_string(),
            location: e.span().map(|s| line_col(text, s.start)),
        }],
    })?;
    let mut c = Checker {
        text,
        problems: vec![],
    };
    check(&file, &mut c);
    if c.problems.is_empty() {
        // Building the device catches what needs the model (e.g. R_p > R_d).
        if let Err(e) = build_device(&file.device, file.grid.diaphragm_nodes) {
            push_model_error(&mut c, &e);
        }
    }
    if c.problems.is_empty() {
        Ok(Experiment {
            path: path.to_path_buf(),
            file,
        })
    } else {
        Err(ExperimentError::Invalid {
            path: path.to_path_buf(),
            problems: c.problems,
        })
    }
}

/// Maps a model parameter name to the experiment-file field it comes from.
fn field_of(name: &str) -> String {
    let f = match name {
        "orifice_radius" => "device.orifice_radius_mm",
        "orifice_length" => "device.orifice_length_mm",
        "cavity_height" => "device.cavity_height_mm",
        "diaphragm_radius" => "device.diaphragm_radius_mm",
        "diaphragm_thickness" => "device.diaphragm_thickness_um",
        "piezo_radius" => "device.piezo_radius_mm",
        "piezo_thickness" => "device.piezo_thickness_um",
        "structural_damping" => "device.structural_damping",
        "d31" => "device.d31_pm_per_v",
        "g" => "device.g_um",
        "damping_factor" => "device.damping_factor",
        "diaphragm_nodes" => "grid.diaphragm_nodes",
        "orifice_nodes" | "n_points" => "grid.orifice_nodes",
        "time_step" | "dt" => "grid.dt_us",
        other => return format!("device.{other}"),
    };
    f.to_string()
}

fn push_model_error(c: &mut Checker<'_>, e: &ModelError) {
    match e {
        ModelError::InvalidParameter {
            name,
            value,
            allowed,
        } => c.push(
            field_of(name),
            format!("gives {name} = {value:e} (SI); must be {allowed}"),
        ),
        other => c.push("device", other.to_string()),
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
    let present = [
        (StudyKind::Resonance, f.resonance.is_some()),
        (StudyKind::Crossing, f.crossing.is_some()),
        (StudyKind::StepResponse, f.step_response.is_some()),
        (
            StudyKind::HelmholtzThreshold,
            f.helmholtz_threshold.is_some(),
        ),
        (StudyKind::OptimumScaling, f.optimum_scaling.is_some()),
        (StudyKind::PztSizing, f.pzt_sizing.is_some()),
        (StudyKind::FrequencyResponse, f.frequency_response.is_some()),
        (StudyKind::Demands, f.demands.is_some()),
        (StudyKind::Design, f.design.is_some()),
    ];
    for (kind, has) in present {
        if kind == f.kind && !has {
            c.push(
                kind.name(),
                format!("kind = \"{}\" needs a [{}] table", kind.name(), kind.name()),
            );
        }
        if kind != f.kind && has {
            c.push(
                kind.name(),
                format!(
                    "a [{}] table does not belong to kind = \"{}\"",
                    kind.name(),
                    f.kind.name()
                ),
            );
        }
    }
    let d = &f.device;
    match d.preset {
        Preset::PressureJump if d.g_um.is_none() => c.push(
            "device.g_um",
            "the pressure_jump preset needs its scale g_um",
        ),
        Preset::Crook if d.g_um.is_some() => {
            c.push("device.g_um", "only the pressure_jump preset has a scale g")
        }
        Preset::Crook if d.damping_factor.is_some() => c.push(
            "device.damping_factor",
            "only the pressure_jump preset sets its damping from mode 1; use structural_damping",
        ),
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
    c.non_negative("device.d31_pm_per_v", d.d31_pm_per_v);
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
    for (name, n) in [
        ("grid.diaphragm_nodes", g.diaphragm_nodes),
        ("grid.orifice_nodes", g.orifice_nodes),
    ] {
        if !(4..=100_000).contains(&n) {
            c.push(name, format!("is {n}; must be an integer in [4, 100000]"));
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
