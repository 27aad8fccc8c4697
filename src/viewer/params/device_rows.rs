//! What the device panel lists: every parameter of the model device *as the model sees
//! it* (the device the loader builds from the effective `[device]` table), in the
//! file's unit, with where it came from — the experiment file or an edit, the preset
//! or device file the table starts from, or a library entry.
//!
//! Data only, no egui: the rows are computed from a checked experiment with the
//! loader's own conversions ([`build_device`], [`device_extras`], [`cavity_process`]),
//! so the panel cannot show a value the run would not use.

use crate::experiment::Experiment;
use crate::experiment::spec::DeviceSpec;
use crate::experiment::spec::device::overlay::preset_path;
use crate::experiment::spec::device::units::si;
use crate::experiment::spec::device::{DeviceExtras, build_device, cavity_process, device_extras};
use crate::library::gases::gas_entry;
use crate::library::materials::material;
use crate::model::cavity::CavityProcess;
use crate::model::device::Device;
use toml::{Table, Value};

/// The part of the device a row belongs to (a heading of the panel).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// Sizes and damping.
    Sizes,
    /// The diaphragm's material.
    Diaphragm,
    /// The PZT disk's material.
    Piezo,
    /// The gas.
    Gas,
    /// The cavity gas's process.
    Process,
}

impl Group {
    /// The heading shown above the group.
    pub fn title(self) -> &'static str {
        match self {
            Group::Sizes => "Sizes and damping",
            Group::Diaphragm => "Diaphragm",
            Group::Piezo => "PZT disk",
            Group::Gas => "Gas",
            Group::Process => "Cavity process",
        }
    }
}

/// Where a shown value comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// The experiment file's `[device]` table, as on disk.
    Experiment,
    /// Edited in this window.
    Edited,
    /// The preset or device file the table starts from (its description).
    Base(String),
    /// A library entry (its name), with the entry's source.
    Library {
        /// The entry's name.
        name: String,
        /// The handbook or datasheet the entry cites.
        citation: &'static str,
    },
    /// Computed from other rows, or the default (how).
    Derived(String),
}

impl Source {
    /// The short text of the panel's source column.
    pub fn text(&self) -> String {
        match self {
            Source::Experiment => "experiment file".into(),
            Source::Edited => "edited".into(),
            Source::Base(what) => what.clone(),
            Source::Library { name, .. } => format!("library: {name}"),
            Source::Derived(how) => how.clone(),
        }
    }
}

/// A row's value: a number in the row's unit, or a name (material, gas, process).
#[derive(Debug, Clone, PartialEq)]
pub enum RowValue {
    /// A number in the unit of the row.
    Number(f64),
    /// A library name or a process.
    Name(String),
}

/// One parameter of the device panel.
#[derive(Debug, Clone, PartialEq)]
pub struct DeviceRow {
    /// The heading it is listed under.
    pub group: Group,
    /// The `[device]` key that sets it; `None` for a value derived from others (μ).
    pub key: Option<&'static str>,
    /// What it is, with its symbol.
    pub label: &'static str,
    /// The unit of the value ("" for a pure number).
    pub unit: &'static str,
    /// The value the model uses.
    pub value: RowValue,
    /// Where it comes from.
    pub source: Source,
}

/// The built device and what the loader knows beside it.
struct Model {
    device: Device,
    extras: DeviceExtras,
    process: CavityProcess,
}

/// How a numeric row reads the model, and the library layer it falls back to.
struct NumberDef {
    group: Group,
    key: &'static str,
    label: &'static str,
    unit: &'static str,
    value: fn(&Model) -> f64,
}

const fn def(
    group: Group,
    key: &'static str,
    label: &'static str,
    unit: &'static str,
    value: fn(&Model) -> f64,
) -> NumberDef {
    NumberDef {
        group,
        key,
        label,
        unit,
        value,
    }
}

use Group::{Diaphragm, Gas, Piezo, Sizes};

/// The numeric rows, in the panel's order; values in the keys' units (decimal shifts,
/// so 110e9 Pa shows as exactly 110 GPa).
const NUMBERS: [NumberDef; 21] = [
    def(
        Sizes,
        "diaphragm_radius_mm",
        "diaphragm radius R_d",
        "mm",
        |m| si(m.device.diaphragm.radius, 3),
    ),
    def(
        Sizes,
        "diaphragm_thickness_um",
        "diaphragm thickness t_d",
        "µm",
        |m| si(m.device.diaphragm.thickness, 6),
    ),
    def(Sizes, "piezo_radius_mm", "PZT radius R_p", "mm", |m| {
        si(m.device.piezo.radius, 3)
    }),
    def(
        Sizes,
        "piezo_thickness_um",
        "PZT thickness t_p",
        "µm",
        |m| si(m.device.piezo.thickness, 6),
    ),
    def(Sizes, "cavity_height_mm", "cavity height H", "mm", |m| {
        si(m.device.cavity_height, 3)
    }),
    def(
        Sizes,
        "orifice_radius_mm",
        "orifice radius R_o",
        "mm",
        |m| si(m.device.orifice.radius, 3),
    ),
    def(Sizes, "orifice_length_mm", "orifice length l", "mm", |m| {
        si(m.device.orifice.length, 3)
    }),
    def(
        Sizes,
        "structural_damping",
        "structural damping d",
        "N·s/m³",
        |m| m.device.diaphragm.damping,
    ),
    def(
        Diaphragm,
        "diaphragm_youngs_modulus_gpa",
        "Young's modulus E_d",
        "GPa",
        |m| si(m.device.diaphragm.material.youngs_modulus, -9),
    ),
    def(
        Diaphragm,
        "diaphragm_poisson_ratio",
        "Poisson ratio ν_d",
        "",
        |m| m.device.diaphragm.material.poisson_ratio,
    ),
    def(
        Diaphragm,
        "diaphragm_density_kg_per_m3",
        "density ρ_d",
        "kg/m³",
        |m| m.device.diaphragm.material.density,
    ),
    def(
        Piezo,
        "piezo_youngs_modulus_gpa",
        "Young's modulus E_p",
        "GPa",
        |m| si(m.device.piezo.material.youngs_modulus, -9),
    ),
    def(
        Piezo,
        "piezo_poisson_ratio",
        "Poisson ratio ν_p",
        "",
        |m| m.device.piezo.material.poisson_ratio,
    ),
    def(
        Piezo,
        "piezo_density_kg_per_m3",
        "density ρ_p",
        "kg/m³",
        |m| m.device.piezo.material.density,
    ),
    def(Piezo, "d31_pm_per_v", "|d31|", "pm/V", |m| {
        si(m.device.piezo.d31, 12)
    }),
    def(
        Piezo,
        "piezo_relative_permittivity",
        "free permittivity ε₃₃^T/ε₀",
        "",
        |m| m.extras.piezo.relative_permittivity_free,
    ),
    def(
        Piezo,
        "piezo_loss_tangent",
        "loss tangent tan δ",
        "",
        |m| m.extras.piezo.loss_tangent,
    ),
    def(
        Gas,
        "gas_kinematic_viscosity_mm2_per_s",
        "kinematic viscosity ν",
        "mm²/s",
        |m| si(m.device.air.kinematic_viscosity, 6),
    ),
    def(
        Gas,
        "gas_density_kg_per_m3",
        "density ρ_a",
        "kg/m³",
        |m| m.device.air.ambient_density,
    ),
    def(Gas, "gas_pressure_pa", "pressure P_a", "Pa", |m| {
        m.device.air.ambient_pressure
    }),
    def(Gas, "gas_temperature_k", "temperature T", "K", |m| {
        m.extras.gas.thermo.temperature
    }),
];

/// The gas rows after the table's keys: γ and λ (μ is derived between them).
const GAS_TAIL: [NumberDef; 2] = [
    def(Gas, "gas_gamma", "ratio of specific heats γ", "", |m| {
        m.extras.gas.thermo.gamma
    }),
    def(
        Gas,
        "gas_mean_free_path_um",
        "mean free path λ",
        "µm",
        |m| si(m.device.air.mean_free_path, 6),
    ),
];

/// Every row of the device panel of `experiment`, whose `[device]` table is `table`
/// as edited and `original` as in the file. Fails only if the device does not build
/// (the loader accepted it, so that is a defect worth showing).
pub fn device_rows(
    experiment: &Experiment,
    table: &Table,
    original: &Table,
) -> Result<Vec<DeviceRow>, String> {
    let spec = &experiment.file.device;
    let nodes = experiment.file.grid.diaphragm_nodes;
    let e = |x: crate::error::ModelError| x.to_string();
    let model = Model {
        device: build_device(spec, nodes).map_err(e)?,
        extras: device_extras(spec).map_err(e)?,
        process: cavity_process(spec).map_err(e)?,
    };
    let origin = Origin::new(spec, table, original);
    let number = |d: &NumberDef| DeviceRow {
        group: d.group,
        key: Some(d.key),
        label: d.label,
        unit: d.unit,
        value: RowValue::Number((d.value)(&model)),
        source: origin.of(d.key, d.group),
    };
    let name = |group, key, label, value: String| DeviceRow {
        group,
        key: Some(key),
        label,
        unit: "",
        value: RowValue::Name(value),
        source: origin.of(key, group),
    };
    let effective = spec.effective();
    let named = |v: &Option<String>| v.clone().unwrap_or_else(|| "(explicit values)".into());
    let mut rows: Vec<DeviceRow> = NUMBERS[..8].iter().map(number).collect();
    rows.extend(scale_and_damping_factor(&effective, &origin));
    rows.push(name(
        Diaphragm,
        "diaphragm_material",
        "diaphragm material",
        named(&effective.diaphragm_material),
    ));
    rows.extend(NUMBERS[8..11].iter().map(number));
    rows.push(name(
        Piezo,
        "piezo_material",
        "PZT material",
        named(&effective.piezo_material),
    ));
    rows.extend(NUMBERS[11..17].iter().map(number));
    rows.push(name(
        Gas,
        "gas",
        "gas",
        effective.gas.clone().unwrap_or_else(|| "air".into()),
    ));
    rows.extend(NUMBERS[17..].iter().map(number));
    rows.push(DeviceRow {
        group: Gas,
        key: None,
        label: "dynamic viscosity μ",
        unit: "µPa·s",
        value: RowValue::Number(
            model.device.air.kinematic_viscosity * model.device.air.ambient_density * 1e6,
        ),
        source: Source::Derived("μ = ν ρ_a".into()),
    });
    rows.extend(GAS_TAIL.iter().map(number));
    rows.extend(process_rows(&model.process, &origin));
    Ok(rows)
}

/// The scale g of a g-scaled device, and the damping factor when the damping is a
/// multiple of mode 1's critical damping.
fn scale_and_damping_factor(effective: &DeviceSpec, origin: &Origin<'_>) -> Vec<DeviceRow> {
    let optional = [
        (
            effective.per_g.is_some(),
            "g_um",
            "scale g",
            "µm",
            effective.g_um,
        ),
        (
            true,
            "damping_factor",
            "damping / mode-1 critical",
            "",
            effective.damping_factor,
        ),
    ];
    optional
        .into_iter()
        .filter_map(|(shown, key, label, unit, value)| {
            Some(DeviceRow {
                group: Sizes,
                key: Some(key),
                label,
                unit,
                value: RowValue::Number(value.filter(|_| shown)?),
                source: origin.of(key, Sizes),
            })
        })
        .collect()
}

/// The process and its index n (the key only for a polytropic process).
fn process_rows(process: &CavityProcess, origin: &Origin<'_>) -> [DeviceRow; 2] {
    let (word, index_source) = match process {
        CavityProcess::Isothermal => ("isothermal", Some("isothermal: n = 1")),
        CavityProcess::Adiabatic { .. } => ("adiabatic", Some("adiabatic: n = γ")),
        CavityProcess::Polytropic { .. } => ("polytropic", None),
    };
    [
        DeviceRow {
            group: Group::Process,
            key: Some("cavity_process"),
            label: "cavity process",
            unit: "",
            value: RowValue::Name(word.into()),
            source: origin.of("cavity_process", Group::Process),
        },
        DeviceRow {
            group: Group::Process,
            key: Some("polytropic_index"),
            label: "polytropic index n",
            unit: "",
            value: RowValue::Number(process.index()),
            source: match index_source {
                Some(how) => Source::Derived(how.into()),
                None => origin.of("polytropic_index", Group::Process),
            },
        },
    ]
}

/// The keys of the name rows (a library name, or the process).
const NAME_KEYS: [&str; 4] = [
    "diaphragm_material",
    "piezo_material",
    "gas",
    "cavity_process",
];

/// Answers "where does key k come from" for one experiment's device.
struct Origin<'a> {
    table: &'a Table,
    original: &'a Table,
    /// The effective device, as keys (absent keys are not given anywhere).
    effective: Table,
    effective_spec: DeviceSpec,
    /// What the table starts from, for people.
    base: String,
}

impl<'a> Origin<'a> {
    fn new(spec: &DeviceSpec, table: &'a Table, original: &'a Table) -> Origin<'a> {
        let effective_spec = spec.effective();
        let base = match (spec.preset, &spec.file) {
            (Some(p), _) => {
                let file = preset_path(p).rsplit('/').next().unwrap_or_default();
                format!("preset {file}")
            }
            (None, Some(f)) => format!("device file {f}"),
            (None, None) => "experiment file".into(),
        };
        Origin {
            table,
            original,
            effective: Table::try_from(&effective_spec).unwrap_or_default(),
            effective_spec,
            base,
        }
    }

    fn of(&self, key: &str, group: Group) -> Source {
        if let Some(v) = self.table.get(key) {
            return if self.original.get(key) == Some(v) {
                Source::Experiment
            } else {
                Source::Edited
            };
        }
        if self.effective.contains_key(key) {
            return Source::Base(self.base.clone());
        }
        if let Some(source) = self.scaled_or_damped(key) {
            return source;
        }
        if NAME_KEYS.contains(&key) {
            return Source::Derived("default (the paper's)".into());
        }
        self.library(group)
            .unwrap_or_else(|| Source::Derived("default".into()))
    }

    /// A size given as a multiple of g, or a damping given as a multiple of mode 1's
    /// critical damping.
    fn scaled_or_damped(&self, key: &str) -> Option<Source> {
        let e = &self.effective;
        if key == "structural_damping" {
            // The damping_factor row beside it says where the factor comes from.
            let factor = e.get("damping_factor").and_then(Value::as_float)?;
            return Some(Source::Derived(format!("{factor} × mode-1 critical")));
        }
        let stem = key.trim_end_matches("_mm").trim_end_matches("_um");
        let multiple = e.get("per_g")?.get(stem)?.as_float()?;
        Some(Source::Derived(format!("{multiple} g ({})", self.base)))
    }

    /// The library entry a layer's constant falls back to.
    fn library(&self, group: Group) -> Option<Source> {
        let e = &self.effective_spec;
        let (name, citation) = match group {
            Group::Diaphragm => {
                let name = e.diaphragm_material.clone()?;
                let citation = material(&name).ok()?.source;
                (name, citation)
            }
            Group::Piezo => {
                let name = e.piezo_material.clone()?;
                let citation = material(&name).ok()?.source;
                (name, citation)
            }
            Group::Gas => {
                let name = e.gas.clone().unwrap_or_else(|| "air".into());
                let citation = gas_entry(&name).ok()?.source;
                (name, citation)
            }
            Group::Sizes | Group::Process => return None,
        };
        Some(Source::Library { name, citation })
    }
}
