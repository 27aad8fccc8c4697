//! The experiment file: what a study computes, on which device, with which drive and
//! grid, and the paper's numbers it is compared with.
//!
//! Files are TOML, one study per file, in `experiments/`. Every field is named with its
//! unit where it is not SI (`orifice_radius_mm`, `dt_us`); unknown fields are errors,
//! so a misspelt parameter is never silently ignored. A study's own parameters live in
//! a table named after its kind (`[resonance]`, `[crossing]`, …). The files are the
//! single source of study parameters: nothing below picks a number on its own except
//! documented defaults of numerical settings.

use serde::{Deserialize, Serialize};

/// One experiment file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentFile {
    /// Study id, used for output names (`figures/<id>.png`) and result ids.
    pub id: String,
    /// Human title, used on the figure.
    pub title: String,
    /// What the study computes.
    pub kind: StudyKind,
    /// Longer description for the report (Markdown).
    #[serde(default)]
    pub description: String,
    /// Order in the report and the viewer (lower first).
    #[serde(default)]
    pub order: i32,
    /// The device simulated.
    pub device: DeviceSpec,
    /// Drive waveform.
    #[serde(default)]
    pub drive: DriveSpec,
    /// Numerical grid and time step.
    #[serde(default)]
    pub grid: GridSpec,
    /// Paper values the results are compared with.
    #[serde(default, rename = "reference")]
    pub references: Vec<ReferenceSpec>,
    /// Parameters of a `resonance` study.
    pub resonance: Option<ResonanceSpec>,
    /// Parameters of a `crossing` study.
    pub crossing: Option<CrossingSpec>,
    /// Parameters of a `step_response` study.
    pub step_response: Option<StepResponseSpec>,
    /// Parameters of a `helmholtz_threshold` study.
    pub helmholtz_threshold: Option<HelmholtzThresholdSpec>,
    /// Parameters of an `optimum_scaling` study.
    pub optimum_scaling: Option<OptimumScalingSpec>,
    /// Parameters of a `pzt_sizing` study.
    pub pzt_sizing: Option<PztSizingSpec>,
    /// Parameters of a `frequency_response` study.
    pub frequency_response: Option<FrequencyResponseSpec>,
    /// Parameters of a `demands` study.
    pub demands: Option<DemandsSpec>,
}

/// The kinds of study.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StudyKind {
    /// Fundamental resonance of the diaphragm + PZT in vacuum (Fig. 2).
    Resonance,
    /// Compressible vs incompressible peak jet velocity over a swept size, and their
    /// crossing (Figs. 3, 4).
    Crossing,
    /// Jet velocity of pressure-jump devices after a voltage step (Fig. 5).
    StepResponse,
    /// Minimum jet velocity vs orifice radius and the onset of Helmholtz oscillation
    /// (Fig. 6).
    HelmholtzThreshold,
    /// Velocity-optimal orifice radius and velocity over the scale g (Figs. 7, 8).
    OptimumScaling,
    /// PZT thickness and radius of largest deflection.
    PztSizing,
    /// Jet-velocity frequency response of a synthetic jet.
    FrequencyResponse,
    /// Flight-scale demands of targeted turbulence control.
    Demands,
}

impl StudyKind {
    /// The name used in files.
    pub fn name(self) -> &'static str {
        match self {
            StudyKind::Resonance => "resonance",
            StudyKind::Crossing => "crossing",
            StudyKind::StepResponse => "step_response",
            StudyKind::HelmholtzThreshold => "helmholtz_threshold",
            StudyKind::OptimumScaling => "optimum_scaling",
            StudyKind::PztSizing => "pzt_sizing",
            StudyKind::FrequencyResponse => "frequency_response",
            StudyKind::Demands => "demands",
        }
    }

    /// Every kind.
    pub const ALL: [StudyKind; 8] = [
        StudyKind::Resonance,
        StudyKind::Crossing,
        StudyKind::StepResponse,
        StudyKind::HelmholtzThreshold,
        StudyKind::OptimumScaling,
        StudyKind::PztSizing,
        StudyKind::FrequencyResponse,
        StudyKind::Demands,
    ];
}

/// Device presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Preset {
    /// Crook et al.'s synthetic jet.
    Crook,
    /// The g-scaled pressure-jump device.
    PressureJump,
}

/// The device: a preset plus overrides.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DeviceSpec {
    /// Which preset to start from.
    pub preset: Preset,
    /// Scale g of the pressure-jump preset, µm.
    pub g_um: Option<f64>,
    /// Pressure-jump preset: damping as a multiple of mode 1's critical damping.
    pub damping_factor: Option<f64>,
    /// Override: orifice radius, mm.
    pub orifice_radius_mm: Option<f64>,
    /// Override: orifice length, mm.
    pub orifice_length_mm: Option<f64>,
    /// Override: cavity height, mm.
    pub cavity_height_mm: Option<f64>,
    /// Override: diaphragm radius, mm.
    pub diaphragm_radius_mm: Option<f64>,
    /// Override: diaphragm thickness, µm.
    pub diaphragm_thickness_um: Option<f64>,
    /// Override: PZT radius, mm.
    pub piezo_radius_mm: Option<f64>,
    /// Override: PZT thickness, µm.
    pub piezo_thickness_um: Option<f64>,
    /// Override: structural damping d, N·s/m³.
    pub structural_damping: Option<f64>,
    /// Override: |d31| of the PZT, pm/V.
    pub d31_pm_per_v: Option<f64>,
}

/// Waveforms of the drive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WaveformKind {
    /// Sinusoid (synthetic jet).
    #[default]
    Sine,
    /// Voltage step at t = 0 (pressure jump).
    Step,
}

/// Which "resonance" a sine drive runs at, or a frequency in Hz. Written as a number
/// or a name; deserialized by hand so a misspelt name gets the list of names.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum FrequencySpec {
    /// A frequency, Hz.
    Hz(f64),
    /// A named resonance of the device's plate (computed).
    Named(NamedFrequency),
}

/// Resonances a drive can be tied to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NamedFrequency {
    /// The undamped eigenfrequency of plate mode 1.
    Eigenfrequency,
    /// The deflection-response peak of the damped plate in vacuum, ≈ f_n√(1−2ζ²).
    DeflectionPeak,
}

impl<'de> Deserialize<'de> for FrequencySpec {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct FrequencyVisitor;
        impl serde::de::Visitor<'_> for FrequencyVisitor {
            type Value = FrequencySpec;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a frequency in Hz or one of \"eigenfrequency\", \"deflection_peak\"")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<FrequencySpec, E> {
                Ok(FrequencySpec::Hz(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<FrequencySpec, E> {
                Ok(FrequencySpec::Hz(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<FrequencySpec, E> {
                Ok(FrequencySpec::Hz(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<FrequencySpec, E> {
                const NAMES: [(&str, NamedFrequency); 2] = [
                    ("eigenfrequency", NamedFrequency::Eigenfrequency),
                    ("deflection_peak", NamedFrequency::DeflectionPeak),
                ];
                if let Some((_, named)) = NAMES.iter().find(|(n, _)| *n == v) {
                    return Ok(FrequencySpec::Named(*named));
                }
                let hint = super::schema::nearest(v, NAMES.iter().map(|(n, _)| *n))
                    .map_or(String::new(), |n| format!("; did you mean \"{n}\"?"));
                Err(E::custom(format!(
                    "is \"{v}\"; must be a frequency in Hz or one of \"eigenfrequency\", \"deflection_peak\"{hint}"
                )))
            }
        }
        deserializer.deserialize_any(FrequencyVisitor)
    }
}

/// Drive settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveSpec {
    /// Waveform.
    #[serde(default)]
    pub waveform: WaveformKind,
    /// Amplitude as the electric field across the PZT, V/µm (preferred: it keeps the
    /// deflection ∝ g across scales).
    pub field_v_per_um: Option<f64>,
    /// Amplitude in volts (alternative to the field).
    pub amplitude_v: Option<f64>,
    /// Frequency of a sine drive.
    pub frequency: Option<FrequencySpec>,
}

impl Default for DriveSpec {
    fn default() -> Self {
        DriveSpec {
            waveform: WaveformKind::Sine,
            field_v_per_um: None,
            amplitude_v: None,
            frequency: None,
        }
    }
}

/// Grid and time step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSpec {
    /// Plate nodes N_d.
    #[serde(default = "default_nodes")]
    pub diaphragm_nodes: usize,
    /// Orifice nodes N_o.
    #[serde(default = "default_nodes")]
    pub orifice_nodes: usize,
    /// Time step in µs (None: the study's default, from its time scales).
    pub dt_us: Option<f64>,
    /// Time steps per shortest period of interest when `dt_us` is not given.
    #[serde(default = "default_steps_per_period")]
    pub steps_per_period: usize,
}

fn default_nodes() -> usize {
    20
}

fn default_steps_per_period() -> usize {
    200
}

impl Default for GridSpec {
    fn default() -> Self {
        GridSpec {
            diaphragm_nodes: default_nodes(),
            orifice_nodes: default_nodes(),
            dt_us: None,
            steps_per_period: default_steps_per_period(),
        }
    }
}

/// A number from the paper to compare a result with.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSpec {
    /// Result id, e.g. `fig2.resonance_hz`.
    pub id: String,
    /// The paper's value, in the result's unit.
    pub paper: f64,
    /// Allowed |reproduced − paper|, same unit.
    pub tolerance: f64,
    /// Where the number comes from and what it means.
    #[serde(default)]
    pub note: String,
}

/// A swept range.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RangeSpec {
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of points (≥ 2).
    pub points: usize,
    /// Logarithmic spacing.
    #[serde(default)]
    pub log: bool,
}

impl RangeSpec {
    /// The values of the range.
    pub fn values(&self) -> Vec<f64> {
        let n = self.points.max(2);
        (0..n)
            .map(|i| {
                let s = i as f64 / (n - 1) as f64;
                if self.log {
                    (self.from.ln() + s * (self.to.ln() - self.from.ln())).exp()
                } else {
                    self.from + s * (self.to - self.from)
                }
            })
            .collect()
    }
}

/// `[resonance]`: frequency sweep of the plate in vacuum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResonanceSpec {
    /// Drive frequencies of the plotted response, Hz.
    pub sweep_hz: RangeSpec,
    /// Measured resonance drawn on the figure, Hz.
    pub measured_hz: f64,
    /// Peak refinement tolerance, Hz.
    #[serde(default = "default_peak_tolerance")]
    pub peak_tolerance_hz: f64,
    /// Drive periods measured after settling.
    #[serde(default = "default_periods")]
    pub periods: usize,
    /// Number of plate modes reported.
    #[serde(default = "default_modes")]
    pub modes: usize,
}

fn default_peak_tolerance() -> f64 {
    0.05
}

fn default_periods() -> usize {
    6
}

fn default_modes() -> usize {
    3
}

/// What a `crossing` study sweeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CrossingParameter {
    /// Orifice radius R_o (mm).
    OrificeRadius,
    /// Cavity height H (mm).
    CavityHeight,
}

/// Whose volume velocity the incompressible solution Ū = (dV/dt)/(πR_o²) uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IncompressibleModel {
    /// The free diaphragm's, driven in vacuum (no cavity loading).
    Vacuum,
    /// The diaphragm's own, in the same coupled run.
    Coupled,
    /// A diaphragm pushing a (nearly) incompressible cavity through the orifice:
    /// the coupled model with the gas's kT multiplied by `stiff_cavity_factor`.
    StiffCavity,
}

/// `[crossing]`: Figs. 3 and 4.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CrossingSpec {
    /// The swept parameter.
    pub parameter: CrossingParameter,
    /// Its range, mm.
    pub range_mm: RangeSpec,
    /// Incompressible models computed and plotted.
    pub incompressible: Vec<IncompressibleModel>,
    /// The one whose crossing is the headline number.
    pub headline: IncompressibleModel,
    /// kT multiplier of the stiff-cavity model.
    #[serde(default = "default_stiff")]
    pub stiff_cavity_factor: f64,
    /// Experimental optimum drawn as a band: centre and half-width, mm.
    pub experiment_mm: Option<[f64; 2]>,
    /// Sensitivity: other drive frequencies for the headline crossing.
    #[serde(default)]
    pub sensitivity_frequencies: Vec<FrequencySpec>,
    /// Sensitivity: other field amplitudes, V/µm.
    #[serde(default)]
    pub sensitivity_fields_v_per_um: Vec<f64>,
    /// Periodic-state convergence: relative change of the per-cycle peak.
    #[serde(default = "default_cycle_tolerance")]
    pub cycle_tolerance: f64,
    /// Periodic-state convergence: most drive cycles simulated.
    #[serde(default = "default_max_cycles")]
    pub max_cycles: usize,
}

fn default_stiff() -> f64 {
    1000.0
}

fn default_cycle_tolerance() -> f64 {
    1e-4
}

fn default_max_cycles() -> usize {
    400
}

/// `[step_response]`: Fig. 5.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepResponseSpec {
    /// Orifice radii, µm (one panel each).
    pub orifice_radii_um: Vec<f64>,
    /// Simulated duration, µs.
    pub duration_us: f64,
}

/// `[helmholtz_threshold]`: Fig. 6.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HelmholtzThresholdSpec {
    /// Orifice radii plotted, µm.
    pub orifice_radius_um: RangeSpec,
    /// Inflow counts as Helmholtz oscillation when, after the velocity peak,
    /// Ū < −criterion·Ū_max.
    pub criterion: f64,
    /// Other criteria reported for sensitivity.
    #[serde(default)]
    pub sensitivity_criteria: Vec<f64>,
    /// Simulated duration in Helmholtz periods (Eq. 13) at the largest radius.
    #[serde(default = "default_helmholtz_periods")]
    pub helmholtz_periods: f64,
    /// Bisection tolerance, µm.
    #[serde(default = "default_bisection_um")]
    pub bisection_tolerance_um: f64,
}

fn default_helmholtz_periods() -> f64 {
    3.0
}

fn default_bisection_um() -> f64 {
    0.5
}

/// `[optimum_scaling]`: Figs. 7 and 8.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptimumScalingSpec {
    /// Scales g, µm.
    pub g_um: Vec<f64>,
    /// Coarse sweep of R_o / R_opt(Eq. 27) before the golden-section refinement.
    pub radius_ratio: RangeSpec,
    /// Relative tolerance of the refined optimum radius.
    #[serde(default = "default_radius_tolerance")]
    pub radius_tolerance: f64,
    /// Damping factors (× critical) of the sensitivity curves.
    #[serde(default)]
    pub sensitivity_damping_factors: Vec<f64>,
    /// Also compute the instantaneous-deflection limit of Eq. 29.
    #[serde(default)]
    pub instantaneous_limit: bool,
    /// Simulated duration in puff time constants (slow root of Eq. 17) at R_opt.
    #[serde(default = "default_puff_durations")]
    pub puff_time_constants: f64,
}

fn default_radius_tolerance() -> f64 {
    1e-3
}

fn default_puff_durations() -> f64 {
    4.0
}

/// `[pzt_sizing]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PztSizingSpec {
    /// PZT thicknesses, µm.
    pub thickness_um: RangeSpec,
    /// PZT radii, mm.
    pub radius_mm: RangeSpec,
}

/// `[frequency_response]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrequencyResponseSpec {
    /// Drive frequencies, Hz.
    pub frequency_hz: RangeSpec,
    /// Drive periods measured after settling.
    #[serde(default = "default_periods")]
    pub periods: usize,
}

/// `[demands]`: flight conditions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DemandsSpec {
    /// Freestream velocity, m/s.
    pub freestream_velocity: f64,
    /// Friction velocity v*, m/s.
    pub friction_velocity: f64,
    /// Kinematic viscosity, mm²/s.
    pub kinematic_viscosity_mm2_per_s: f64,
}
