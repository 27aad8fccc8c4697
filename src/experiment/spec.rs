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
    /// Parameters of a `design` study (the GP design optimiser).
    pub design: Option<DesignSpec>,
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
    /// Design optimisation by geometric programming (Clarabel).
    Design,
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
            StudyKind::Design => "design",
        }
    }

    /// Every kind.
    pub const ALL: [StudyKind; 9] = [
        StudyKind::Resonance,
        StudyKind::Crossing,
        StudyKind::StepResponse,
        StudyKind::HelmholtzThreshold,
        StudyKind::OptimumScaling,
        StudyKind::PztSizing,
        StudyKind::FrequencyResponse,
        StudyKind::Demands,
        StudyKind::Design,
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
///
/// The time step, when the grid leaves it to the study, is the shortest of the plate's
/// mode-1 period and the Helmholtz periods (Eq. 13) of the radii, divided by
/// `grid.steps_per_period`. The duration, unless given, is the longest over the radii of
/// `puff_time_constants` slow roots of Eq. 17 and `helmholtz_periods` periods of Eq. 13.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepResponseSpec {
    /// Orifice radii, µm (one panel each).
    pub orifice_radii_um: Vec<f64>,
    /// Simulated duration, µs (None: from the time scales, see above).
    #[serde(default)]
    pub duration_us: Option<f64>,
    /// Duration in puff time constants (slow root of Eq. 17), at the radius where it is
    /// longest (the smallest).
    #[serde(default = "default_step_puff_time_constants")]
    pub puff_time_constants: f64,
    /// Duration in Helmholtz periods (Eq. 13), at the radius where it is longest.
    #[serde(default = "default_step_helmholtz_periods")]
    pub helmholtz_periods: f64,
    /// A radius oscillates when, after the velocity peak, Ū < −criterion·Ū_max (the
    /// Fig. 6 criterion; the dip of Eq. 10 at the step itself does not count).
    pub criterion: f64,
    /// The puff lasts while Ū ≥ `puff_level`·Ū_max (0.5: full width at half maximum).
    #[serde(default = "default_puff_level")]
    pub puff_level: f64,
    /// Most points kept per plotted series (evenly in time, every k-th step); the CSV is
    /// also a u(t) boundary condition, so it stays uniformly sampled.
    #[serde(default = "default_max_points")]
    pub max_points: usize,
}

fn default_step_puff_time_constants() -> f64 {
    5.0
}

fn default_step_helmholtz_periods() -> f64 {
    4.0
}

fn default_puff_level() -> f64 {
    0.5
}

fn default_max_points() -> usize {
    2000
}

/// `[helmholtz_threshold]`: Fig. 6.
///
/// Every run lasts `helmholtz_periods` periods of Eq. 13 at Eq. 20's threshold radius,
/// the slowest oscillation that matters for the onset; the time step is the plate's
/// mode-1 period over `grid.steps_per_period` unless the grid gives one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HelmholtzThresholdSpec {
    /// Orifice radii plotted, µm.
    pub orifice_radius_um: RangeSpec,
    /// Finer radii near the onset, µm: the inflow-ratio panel and the brackets of the
    /// bisections (None: the bisections are bracketed by `orifice_radius_um`).
    #[serde(default)]
    pub zoom_radius_um: Option<RangeSpec>,
    /// Inflow counts as Helmholtz oscillation when, after the velocity peak,
    /// Ū < −criterion·Ū_max.
    pub criterion: f64,
    /// Other criteria reported for sensitivity.
    #[serde(default)]
    pub sensitivity_criteria: Vec<f64>,
    /// Simulated duration in Helmholtz periods (Eq. 13) at Eq. 20's threshold radius.
    #[serde(default = "default_helmholtz_periods")]
    pub helmholtz_periods: f64,
    /// Other durations (same unit) reported for sensitivity.
    #[serde(default)]
    pub sensitivity_helmholtz_periods: Vec<f64>,
    /// Other `grid.steps_per_period` reported for sensitivity.
    #[serde(default)]
    pub sensitivity_steps_per_period: Vec<usize>,
    /// Bisection tolerance (final bracket width), µm.
    #[serde(default = "default_bisection_um")]
    pub bisection_tolerance_um: f64,
    /// Also simulate the rigid-diaphragm cavity released from Eq. 29's pressure jump.
    #[serde(default = "default_rigid_diaphragm")]
    pub rigid_diaphragm: bool,
}

fn default_rigid_diaphragm() -> bool {
    true
}

fn default_helmholtz_periods() -> f64 {
    4.0
}

fn default_bisection_um() -> f64 {
    0.05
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

/// What "overall deflection" a `pzt_sizing` study maximises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DeflectionMetric {
    /// Centre deflection w(0).
    Centre,
    /// Swept volume ∫w dA (what pushes gas through the orifice).
    SweptVolume,
}

/// What a `pzt_sizing` study holds fixed while the PZT thickness changes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DriveConstraint {
    /// The field V/t_p (a PZT is limited by the field it sustains before depoling).
    FixedField,
    /// The voltage V (a thinner PZT then sees a larger field).
    FixedVoltage,
}

/// How a `pzt_sizing` study searches the two PZT dimensions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SizingSearch {
    /// t_p at the device's own R_p, and R_p at the device's own t_p.
    OneAtATime,
    /// t_p and R_p together (nested golden-section searches).
    Joint,
}

/// `[pzt_sizing]`: the PZT thickness and radius of largest static deflection
/// (paper, "Model Validation"). Every combination of metric × constraint × search is
/// computed; the `headline_*` fields pick the one compared with the paper.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PztSizingSpec {
    /// PZT thicknesses of the plotted sweeps and of the coarse search, µm.
    pub thickness_um: RangeSpec,
    /// PZT radii of the plotted sweeps and of the coarse search, mm (< R_d).
    pub radius_mm: RangeSpec,
    /// The field of the fixed-field variants, V/µm (scales the deflection only).
    pub field_v_per_um: f64,
    /// The voltage of the fixed-voltage variants, V (scales the deflection only).
    pub voltage_v: f64,
    /// Headline: which deflection is maximised.
    pub headline_metric: DeflectionMetric,
    /// Headline: what is held fixed.
    pub headline_constraint: DriveConstraint,
    /// Headline: one dimension at a time or both together.
    pub headline_search: SizingSearch,
    /// Points of the coarse scan over each range that brackets every inner search
    /// (best R_p at given t_p, best t_p at given R_p) before its golden-section refinement.
    #[serde(default = "default_scan_points")]
    pub scan_points: usize,
    /// Golden-section tolerance on t_p, µm.
    #[serde(default = "default_thickness_tolerance")]
    pub thickness_tolerance_um: f64,
    /// Golden-section tolerance on R_p, mm.
    #[serde(default = "default_radius_tolerance_mm")]
    pub radius_tolerance_mm: f64,
    /// Sensitivity: the headline recomputed on these plate grids (N_d).
    #[serde(default)]
    pub sensitivity_nodes: Vec<usize>,
    /// Sensitivity: the headline recomputed with these effective Poisson ratios of the
    /// laminate in place of the model's D₁₂/D₁₁ (B_e of Eq. 4 rescaled by (1 − ν_e²)).
    #[serde(default)]
    pub sensitivity_poisson_ratios: Vec<f64>,
}

fn default_scan_points() -> usize {
    9
}

fn default_thickness_tolerance() -> f64 {
    0.01
}

fn default_radius_tolerance_mm() -> f64 {
    1e-3
}

/// `[frequency_response]`: steady-state jet velocity of the coupled actuator under a
/// sine drive, over a range of drive frequencies.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrequencyResponseSpec {
    /// Drive frequencies, Hz.
    pub frequency_hz: RangeSpec,
    /// Drive periods measured after settling.
    #[serde(default = "default_periods")]
    pub periods: usize,
    /// Settling time in e-folding times of the slowest free decay (plate mode 1 or
    /// the Helmholtz mode): the start-up transient falls by e^-settle_e_folds.
    #[serde(default = "default_settle_e_folds")]
    pub settle_e_folds: f64,
    /// Golden-section tolerance of the refined peak frequencies, Hz.
    #[serde(default = "default_response_peak_tolerance")]
    pub peak_tolerance_hz: f64,
    /// Convergence check: the peaks are re-run with the settling time multiplied by
    /// this factor (≤ 1: no check).
    #[serde(default = "default_settle_check_factor")]
    pub settle_check_factor: f64,
}

fn default_settle_e_folds() -> f64 {
    12.0
}

fn default_response_peak_tolerance() -> f64 {
    0.5
}

fn default_settle_check_factor() -> f64 {
    2.0
}

/// An orifice marked on the Knudsen-number figure of a `demands` study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MarkedOrifice {
    /// Legend text.
    pub label: String,
    /// Orifice diameter, µm.
    pub diameter_um: f64,
}

/// `[demands]`: flight conditions and the wall-unit rules of targeted control
/// (paper, "Demands of Targeted Control"), evaluated by `crate::demands`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DemandsSpec {
    /// Freestream velocity, m/s.
    pub freestream_velocity: f64,
    /// Friction velocity v*, m/s.
    pub friction_velocity: f64,
    /// Kinematic viscosity, mm²/s.
    pub kinematic_viscosity_mm2_per_s: f64,
    /// Mean spanwise streak spacing, wall units ν/v*.
    pub streak_spacing_wall_units: f64,
    /// Streak length as a multiple of the spacing.
    pub streak_length_per_spacing: f64,
    /// Largest orifice diameter that targets single streaks, wall units.
    pub max_orifice_diameter_wall_units: f64,
    /// Burst angular frequency in wall units ω⁺ = ων/v*² (the paper's "f⁺"; see
    /// `crate::demands` for why it is read as angular).
    pub burst_angular_frequency_wall_units: f64,
    /// Burst periods between two firings of one device.
    pub burst_periods_per_actuation: f64,
    /// Mean free path of air λ, µm (Eq. 6).
    pub mean_free_path_um: f64,
    /// Orifice diameters of the Knudsen-number figure, µm.
    pub orifice_diameter_um: RangeSpec,
    /// Orifices marked on the Knudsen-number figure.
    #[serde(default)]
    pub marked_orifices: Vec<MarkedOrifice>,
    /// Friction velocities of the scaling figure, m/s (None: no scaling figure).
    pub friction_velocity_sweep: Option<RangeSpec>,
}

/// Which design study a `[design]` table runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DesignStudy {
    /// The Helmholtz-limited orifice of fixed geometries vs Eqs. 20, 27 and 33.
    HelmholtzOrifice,
    /// The full actuator problem, its simulated check and brute-force check.
    Actuator,
    /// Pareto fronts: optimal velocity vs the response-time bound and vs ζ_min.
    Pareto,
}

/// `[design]`: a design optimisation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignSpec {
    /// Which study.
    pub study: DesignStudy,
    /// Puff time in the response-time requirement: `quasi_steady` (the monomial
    /// 8νlV/(πR_o⁴kT), one GP) or `slow_root` (exact slow root of Eq. 17, sequential GP).
    #[serde(default = "default_puff_time")]
    pub puff_time: crate::design::PuffTimeModel,
    /// Let the cavity pressure push back on the diaphragm in the pressure jump.
    #[serde(default = "default_true")]
    pub back_pressure: bool,
    /// Cap the velocity estimate by the inviscid Eq. 24 (the paper's heuristic min).
    #[serde(default = "default_true")]
    pub inviscid_cap: bool,
    /// Flight conditions the wall-unit requirements refer to.
    pub flight: Option<DesignFlightSpec>,
    /// The requirements.
    #[serde(default)]
    pub requirements: DesignRequirementsSpec,
    /// Fabrication bounds.
    #[serde(default)]
    pub bounds: DesignBoundsSpec,
    /// `helmholtz_orifice` study: the geometries.
    pub helmholtz: Option<DesignHelmholtzSpec>,
    /// `pareto` study: the sweeps.
    pub pareto: Option<DesignParetoSpec>,
    /// `actuator` study: simulate the optimum with the coupled model.
    pub verification: Option<DesignVerificationSpec>,
    /// `actuator` study: brute-force check on a zooming log-grid.
    pub brute_force: Option<DesignBruteForceSpec>,
    /// Most GPs of the slow-root refinement.
    #[serde(default = "default_refinements")]
    pub max_refinements: usize,
    /// Change of ln(velocity) between two refinements that ends it.
    #[serde(default = "default_refinement_tolerance")]
    pub refinement_tolerance: f64,
}

fn default_puff_time() -> crate::design::PuffTimeModel {
    crate::design::PuffTimeModel::QuasiSteady
}

fn default_true() -> bool {
    true
}

fn default_refinements() -> usize {
    50
}

fn default_refinement_tolerance() -> f64 {
    1e-9
}

/// `[design.flight]`: flight conditions (the paper's: 300 m/s, 10 m/s, 15 mm²/s).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignFlightSpec {
    /// Freestream velocity U∞, m/s.
    pub freestream_velocity: f64,
    /// Friction velocity v*, m/s.
    pub friction_velocity: f64,
    /// Kinematic viscosity ν, mm²/s (also used for the gas in the actuator).
    pub kinematic_viscosity_mm2_per_s: f64,
}

/// `[design.requirements]`: every requirement is optional; a missing one is not imposed.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignRequirementsSpec {
    /// ζ ≥ this (1: the Helmholtz condition, Eq. 20).
    pub min_damping_ratio: Option<f64>,
    /// Orifice diameter ≤ this many wall units ν/v* (paper: 40).
    pub max_orifice_diameter_wall_units: Option<f64>,
    /// Diaphragm diameter ≤ this many wall units (the array pitch; streak spacing 100).
    pub max_diaphragm_diameter_wall_units: Option<f64>,
    /// Kn = λ/(2R_o) ≤ this (continuum: 0.01).
    pub max_knudsen: Option<f64>,
    /// Orifice-to-cap area ratio (R_o/R_d)² ≤ this.
    pub max_area_ratio: Option<f64>,
    /// l ≥ this × R_o (fully developed flow).
    pub min_length_to_radius: Option<f64>,
    /// Puff time + diaphragm response time ≤ this many burst periods.
    pub max_response_time_burst_periods: Option<f64>,
    /// k_d of the diaphragm response time τ_d = k_d/ω₁ (radians of mode 1).
    pub diaphragm_response_radians: Option<f64>,
    /// Mode-1 frequency ≥ this many burst frequencies.
    pub min_mode1_frequency_burst_multiples: Option<f64>,
    /// Free centre deflection ≤ this × t_d (small-deflection plate theory).
    pub max_deflection_to_thickness: Option<f64>,
    /// Free mean deflection ≤ this × H (Eq. 29 is first order in w̄/H).
    pub max_compression: Option<f64>,
    /// Drive step E·t_p ≤ this, V.
    pub max_drive_voltage_v: Option<f64>,
}

/// `[design.bounds]`: fabrication bounds `[min, max]`, µm.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignBoundsSpec {
    /// Orifice radius R_o, µm.
    pub orifice_radius_um: Option<[f64; 2]>,
    /// Orifice length l, µm.
    pub orifice_length_um: Option<[f64; 2]>,
    /// Cavity height H, µm.
    pub cavity_height_um: Option<[f64; 2]>,
    /// Diaphragm radius R_d, µm.
    pub diaphragm_radius_um: Option<[f64; 2]>,
    /// Diaphragm thickness t_d, µm.
    pub diaphragm_thickness_um: Option<[f64; 2]>,
}

/// `[design.helmholtz]`: fixed geometries whose orifice is chosen.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignHelmholtzSpec {
    /// Scales g of the pressure-jump device, µm (Fig. 7's list).
    pub g_um: Vec<f64>,
    /// Also the Crook et al. device.
    #[serde(default)]
    pub crook: bool,
    /// The numerical correction factor c of the velocity-optimal radius (Eq. 33).
    pub correction_factor: f64,
    /// Other values of c for which the Eq. 33 ratio is also reported (sensitivity).
    #[serde(default)]
    pub sensitivity_correction_factors: Vec<f64>,
}

/// `[design.pareto]`: the two sweeps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignParetoSpec {
    /// Response-time bounds, burst periods.
    pub response_time_burst_periods: RangeSpec,
    /// Minimum damping ratios ζ_min.
    pub min_damping_ratio: RangeSpec,
}

/// `[design.verification]`: the coupled simulation of the optimum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignVerificationSpec {
    /// Simulated time, multiples of the model's response time.
    pub duration_response_times: f64,
    /// Time steps per shortest time scale (default: grid.steps_per_period).
    pub steps_per_time_scale: Option<usize>,
    /// Inflow after the peak tolerated, as a fraction of the peak (numerical noise).
    #[serde(default)]
    pub inflow_tolerance: f64,
}

/// `[design.brute_force]`: the grid search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignBruteForceSpec {
    /// Log-spaced points per free variable and level.
    pub points_per_axis: usize,
    /// Zoom levels.
    pub levels: usize,
    /// Box width ratio between two levels.
    pub shrink: f64,
}
