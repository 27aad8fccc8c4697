//! The `[tolerance]` table: a fabrication-tolerance (yield) study — which device
//! parameters scatter and how, what is measured of every sampled device, the requirements
//! a device must meet, the sample design, and the Sobol-index and target-yield settings.
//!
//! ```toml
//! [tolerance]
//! samples = 512                 # devices of the yield sample
//! method = "sobol"              # or "monte_carlo"
//! seed = 1
//!
//! [tolerance.parameters]        # unit in the key; absolute numbers in that unit
//! diaphragm_thickness_um = { distribution = "normal", relative_sigma = 0.025, truncate_sigmas = 3 }
//! orifice_radius_um = { distribution = "normal", sigma = 0.1 }
//! cavity_height_um = { distribution = "uniform", half_width = 0.1 }
//!
//! [tolerance.requirements]
//! f1_hz = { at_least = 400e3, at_most = 450e3 }
//! peak_jet_velocity_m_per_s = { at_least = 3.0 }
//! no_inflow = true
//!
//! [tolerance.indices]           # Sobol indices on a Saltelli design
//! base_samples = 128
//!
//! [tolerance.target]            # the spread of the dominant parameter that reaches it
//! yield = 0.9
//! ```
//!
//! The parameter keys are the engine's names ([`DeviceParameter`]) with the unit of
//! their absolute numbers (`sigma`, `half_width`, `truncate`): lengths in µm at every
//! scale, |d31| in pm/V, moduli in GPa. Relative spreads and truncations are fractions of
//! the nominal. Checks that need the nominal (a truncation that leaves no probability, a
//! nominal outside a parameter's physical range) run here for the file's `[device]`; for
//! a nominal taken from `design_file` they run when the design is solved.

use super::{ExperimentFile, KindTable, WaveformKind};
use crate::analysis::device_metrics::Metric;
use crate::experiment::check::Checker;
use crate::experiment::load::build_device;
use crate::model::device::Device;
use crate::uq::UqError;
use crate::uq::distribution::{Shape, Spread, Tolerance};
use crate::uq::parameters::DeviceParameter;
use crate::uq::requirement::Bound;
use crate::uq::sampling::{MAX_SOBOL_DIMENSIONS, MAX_SOBOL_POINTS, SamplingMethod};
use crate::uq::sobol::{MIN_BASE_SAMPLES, MIN_RESAMPLES};
use serde::{Deserialize, Serialize};

/// Fewest devices in the yield sample: at 10 the 95 % Wilson interval of a yield of ½
/// is already ±0.26 wide; fewer samples say nothing a designer can use.
pub const MIN_SAMPLES: usize = 10;
/// Most devices in the yield sample (10⁶ coupled runs of the flight-scale device are
/// about ten minutes on two cores).
pub const MAX_SAMPLES: usize = 1_000_000;
/// Most bootstrap resamples of the Sobol indices.
pub const MAX_RESAMPLES: usize = 100_000;
/// Most bisection steps of the target-yield search.
pub const MAX_BISECTION_STEPS: usize = 20;

/// `[tolerance]`: a yield study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToleranceSpec {
    /// Devices in the yield sample, N.
    pub samples: usize,
    /// How the sample is placed: `monte_carlo` (PCG64) or `sobol` (Owen-scrambled).
    #[serde(default = "default_method")]
    pub method: SamplingMethod,
    /// Seed of every random number of the study (sample, Saltelli design, bootstrap).
    #[serde(default)]
    pub seed: u64,
    /// Confidence level of every interval (yields and indices).
    #[serde(default = "default_level")]
    pub level: f64,
    /// Nominal device: the optimum of this design experiment (path relative to this
    /// file's folder) instead of `[device]`.
    pub design_file: Option<String>,
    /// Metrics measured on every device (default: f₁, ζ and the puff); the metrics of
    /// the requirements are always added.
    pub metrics: Option<Vec<MetricKey>>,
    /// The toleranced parameters.
    pub parameters: ToleranceParametersSpec,
    /// What a device must meet.
    #[serde(default)]
    pub requirements: ToleranceRequirementsSpec,
    /// Sobol indices (Saltelli design); none without this table.
    pub indices: Option<ToleranceIndicesSpec>,
    /// The yield to reach by tightening the dominant tolerance; no search without it.
    pub target: Option<ToleranceTargetSpec>,
    /// Step run of a `[device]` nominal: simulated time, µs (default: from the time
    /// scales, see `duration_time_constants`).
    pub duration_us: Option<f64>,
    /// Step run of a `[device]` nominal: simulated time in puff time constants (the slow
    /// root of Eq. 17, or the envelope 1/λ when it oscillates).
    #[serde(default = "default_duration_time_constants")]
    pub duration_time_constants: f64,
}

fn default_method() -> SamplingMethod {
    SamplingMethod::MonteCarlo
}

fn default_level() -> f64 {
    0.95
}

fn default_duration_time_constants() -> f64 {
    3.0
}

/// One parameter's tolerance: a shape, one spread, at most one truncation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParameterToleranceSpec {
    /// `normal` or `uniform`.
    pub distribution: Shape,
    /// Normal: σ in the key's unit.
    pub sigma: Option<f64>,
    /// Normal: σ as a fraction of the nominal (0.025 = 2.5 %).
    pub relative_sigma: Option<f64>,
    /// Uniform: half-width in the key's unit.
    pub half_width: Option<f64>,
    /// Uniform: half-width as a fraction of the nominal.
    pub relative_half_width: Option<f64>,
    /// Truncation [lower, upper] in the key's unit.
    pub truncate: Option<[f64; 2]>,
    /// Truncation [lower, upper] as fractions of the nominal ([-0.1, 0.1] = ±10 %).
    pub truncate_relative: Option<[f64; 2]>,
    /// Normal: truncation at nominal ± this many σ (parts screened).
    pub truncate_sigmas: Option<f64>,
}

/// A toleranceable parameter as the file names it: key, engine parameter, unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParameterKey {
    /// The file's key, unit included.
    pub key: &'static str,
    /// The engine's parameter.
    pub parameter: DeviceParameter,
    /// SI value of one unit of the key.
    pub to_si: f64,
    /// The key's unit, for messages and labels.
    pub unit: &'static str,
}

const fn key(
    key: &'static str,
    parameter: DeviceParameter,
    to_si: f64,
    unit: &'static str,
) -> ParameterKey {
    ParameterKey {
        key,
        parameter,
        to_si,
        unit,
    }
}

/// Every toleranceable parameter, in the order of [`ToleranceParametersSpec`]'s fields.
pub const PARAMETER_KEYS: [ParameterKey; 15] = [
    key("orifice_radius_um", DeviceParameter::OrificeRadius, 1e-6, "µm"),
    key("orifice_length_um", DeviceParameter::OrificeLength, 1e-6, "µm"),
    key("cavity_height_um", DeviceParameter::CavityHeight, 1e-6, "µm"),
    key("diaphragm_radius_um", DeviceParameter::DiaphragmRadius, 1e-6, "µm"),
    key(
        "diaphragm_thickness_um",
        DeviceParameter::DiaphragmThickness,
        1e-6,
        "µm",
    ),
    key("piezo_radius_um", DeviceParameter::PiezoRadius, 1e-6, "µm"),
    key("piezo_thickness_um", DeviceParameter::PiezoThickness, 1e-6, "µm"),
    key("d31_pm_per_v", DeviceParameter::D31, 1e-12, "pm/V"),
    key(
        "structural_damping",
        DeviceParameter::StructuralDamping,
        1.0,
        "N·s/m³",
    ),
    key(
        "diaphragm_youngs_modulus_gpa",
        DeviceParameter::DiaphragmYoungsModulus,
        1e9,
        "GPa",
    ),
    key(
        "diaphragm_poisson_ratio",
        DeviceParameter::DiaphragmPoissonRatio,
        1.0,
        "",
    ),
    key(
        "diaphragm_density_kg_per_m3",
        DeviceParameter::DiaphragmDensity,
        1.0,
        "kg/m³",
    ),
    key(
        "piezo_youngs_modulus_gpa",
        DeviceParameter::PiezoYoungsModulus,
        1e9,
        "GPa",
    ),
    key("piezo_poisson_ratio", DeviceParameter::PiezoPoissonRatio, 1.0, ""),
    key(
        "piezo_density_kg_per_m3",
        DeviceParameter::PiezoDensity,
        1.0,
        "kg/m³",
    ),
];

/// `[tolerance.parameters]`: one optional tolerance per parameter (keys as
/// [`PARAMETER_KEYS`]).
#[allow(missing_docs)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToleranceParametersSpec {
    pub orifice_radius_um: Option<ParameterToleranceSpec>,
    pub orifice_length_um: Option<ParameterToleranceSpec>,
    pub cavity_height_um: Option<ParameterToleranceSpec>,
    pub diaphragm_radius_um: Option<ParameterToleranceSpec>,
    pub diaphragm_thickness_um: Option<ParameterToleranceSpec>,
    pub piezo_radius_um: Option<ParameterToleranceSpec>,
    pub piezo_thickness_um: Option<ParameterToleranceSpec>,
    pub d31_pm_per_v: Option<ParameterToleranceSpec>,
    pub structural_damping: Option<ParameterToleranceSpec>,
    pub diaphragm_youngs_modulus_gpa: Option<ParameterToleranceSpec>,
    pub diaphragm_poisson_ratio: Option<ParameterToleranceSpec>,
    pub diaphragm_density_kg_per_m3: Option<ParameterToleranceSpec>,
    pub piezo_youngs_modulus_gpa: Option<ParameterToleranceSpec>,
    pub piezo_poisson_ratio: Option<ParameterToleranceSpec>,
    pub piezo_density_kg_per_m3: Option<ParameterToleranceSpec>,
}

impl ToleranceParametersSpec {
    /// The toleranced parameters, in the table's order.
    pub fn entries(&self) -> Vec<(ParameterKey, ParameterToleranceSpec)> {
        let p = self;
        let fields = [
            p.orifice_radius_um,
            p.orifice_length_um,
            p.cavity_height_um,
            p.diaphragm_radius_um,
            p.diaphragm_thickness_um,
            p.piezo_radius_um,
            p.piezo_thickness_um,
            p.d31_pm_per_v,
            p.structural_damping,
            p.diaphragm_youngs_modulus_gpa,
            p.diaphragm_poisson_ratio,
            p.diaphragm_density_kg_per_m3,
            p.piezo_youngs_modulus_gpa,
            p.piezo_poisson_ratio,
            p.piezo_density_kg_per_m3,
        ];
        PARAMETER_KEYS
            .into_iter()
            .zip(fields)
            .filter_map(|(k, t)| t.map(|t| (k, t)))
            .collect()
    }
}

/// A metric as the file names it, with its unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MetricKey {
    /// f₁, Hz.
    F1Hz,
    /// ζ of Eq. 19.
    DampingRatio,
    /// R_o / R_Eq.20.
    ThresholdRadiusRatio,
    /// R_Eq.20 / R_o (≥ 1: no Helmholtz oscillation).
    HelmholtzMargin,
    /// Peak Ū under the step, m/s.
    PeakJetVelocityMPerS,
    /// Smallest Ū after the peak, m/s (< 0: inflow).
    MinJetVelocityAfterPeakMPerS,
    /// Step to Ū = Ū_peak/e, µs.
    PuffDurationUs,
}

impl MetricKey {
    /// Every metric, in the order of [`ToleranceRequirementsSpec`]'s fields.
    pub const ALL: [MetricKey; 7] = [
        MetricKey::F1Hz,
        MetricKey::DampingRatio,
        MetricKey::ThresholdRadiusRatio,
        MetricKey::HelmholtzMargin,
        MetricKey::PeakJetVelocityMPerS,
        MetricKey::MinJetVelocityAfterPeakMPerS,
        MetricKey::PuffDurationUs,
    ];

    /// The file's name.
    pub fn name(self) -> &'static str {
        match self {
            MetricKey::F1Hz => "f1_hz",
            MetricKey::DampingRatio => "damping_ratio",
            MetricKey::ThresholdRadiusRatio => "threshold_radius_ratio",
            MetricKey::HelmholtzMargin => "helmholtz_margin",
            MetricKey::PeakJetVelocityMPerS => "peak_jet_velocity_m_per_s",
            MetricKey::MinJetVelocityAfterPeakMPerS => "min_jet_velocity_after_peak_m_per_s",
            MetricKey::PuffDurationUs => "puff_duration_us",
        }
    }

    /// The engine's metric.
    pub fn metric(self) -> Metric {
        match self {
            MetricKey::F1Hz => Metric::F1,
            MetricKey::DampingRatio => Metric::DampingRatio,
            MetricKey::ThresholdRadiusRatio => Metric::ThresholdRadiusRatio,
            MetricKey::HelmholtzMargin => Metric::HelmholtzMargin,
            MetricKey::PeakJetVelocityMPerS => Metric::PeakJetVelocity,
            MetricKey::MinJetVelocityAfterPeakMPerS => Metric::MinJetVelocityAfterPeak,
            MetricKey::PuffDurationUs => Metric::PuffDuration,
        }
    }

    /// SI value of one unit of the file's number.
    pub fn to_si(self) -> f64 {
        if self == MetricKey::PuffDurationUs {
            1e-6
        } else {
            1.0
        }
    }

    /// The file's unit ("" for a ratio).
    pub fn unit(self) -> &'static str {
        match self {
            MetricKey::F1Hz => "Hz",
            MetricKey::PeakJetVelocityMPerS | MetricKey::MinJetVelocityAfterPeakMPerS => "m/s",
            MetricKey::PuffDurationUs => "µs",
            _ => "",
        }
    }
}

/// `[tolerance.requirements]`: an optional bound per metric, and `no_inflow`.
#[allow(missing_docs)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToleranceRequirementsSpec {
    pub f1_hz: Option<BoundSpec>,
    pub damping_ratio: Option<BoundSpec>,
    pub threshold_radius_ratio: Option<BoundSpec>,
    pub helmholtz_margin: Option<BoundSpec>,
    pub peak_jet_velocity_m_per_s: Option<BoundSpec>,
    pub min_jet_velocity_after_peak_m_per_s: Option<BoundSpec>,
    pub puff_duration_us: Option<BoundSpec>,
    /// No inflow after the puff: min Ū after the peak ≥ 0 (dust is never drawn in).
    #[serde(default)]
    pub no_inflow: bool,
}

/// Allowed values of a metric in the file's unit: at least, at most, or both.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundSpec {
    /// value ≥ this.
    pub at_least: Option<f64>,
    /// value ≤ this.
    pub at_most: Option<f64>,
}

impl BoundSpec {
    /// The engine's bound in SI units (None when neither end is given).
    pub fn bound(&self, to_si: f64) -> Option<Bound> {
        match (self.at_least, self.at_most) {
            (Some(a), Some(b)) => Some(Bound::Within(a * to_si, b * to_si)),
            (Some(a), None) => Some(Bound::AtLeast(a * to_si)),
            (None, Some(b)) => Some(Bound::AtMost(b * to_si)),
            (None, None) => None,
        }
    }

    /// The bound as the file writes it: `f1_hz in [4e5, 4.5e5]`, `… >= 3`.
    pub fn label(&self, name: &str) -> String {
        let g = crate::format::sig;
        match (self.at_least, self.at_most) {
            (Some(a), Some(b)) => format!("{name} in [{}, {}]", g(a, 4), g(b, 4)),
            (Some(a), None) => format!("{name} >= {}", g(a, 4)),
            (None, Some(b)) => format!("{name} <= {}", g(b, 4)),
            (None, None) => format!("{name} (no bound)"),
        }
    }
}

/// A requirement of the file, ready for the engine.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RequirementEntry {
    /// As the file writes it.
    pub label: String,
    /// The metric it bounds.
    pub metric: MetricKey,
    /// The bound in SI units.
    pub bound: Bound,
}

impl ToleranceRequirementsSpec {
    /// The bounds given, in the table's order.
    pub fn bounds(&self) -> Vec<(MetricKey, BoundSpec)> {
        let r = self;
        let fields = [
            r.f1_hz,
            r.damping_ratio,
            r.threshold_radius_ratio,
            r.helmholtz_margin,
            r.peak_jet_velocity_m_per_s,
            r.min_jet_velocity_after_peak_m_per_s,
            r.puff_duration_us,
        ];
        MetricKey::ALL
            .into_iter()
            .zip(fields)
            .filter_map(|(k, b)| b.map(|b| (k, b)))
            .collect()
    }

    /// Every requirement (the bounds, then `no_inflow`), SI.
    pub fn entries(&self) -> Vec<RequirementEntry> {
        let mut out: Vec<RequirementEntry> = self
            .bounds()
            .into_iter()
            .filter_map(|(k, b)| {
                b.bound(k.to_si()).map(|bound| RequirementEntry {
                    label: b.label(k.name()),
                    metric: k,
                    bound,
                })
            })
            .collect();
        if self.no_inflow {
            out.push(RequirementEntry {
                label: "no_inflow (min_jet_velocity_after_peak_m_per_s >= 0)".into(),
                metric: MetricKey::MinJetVelocityAfterPeakMPerS,
                bound: Bound::AtLeast(0.0),
            });
        }
        out
    }
}

/// `[tolerance.indices]`: first-order and total Sobol indices.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToleranceIndicesSpec {
    /// Rows N of the Saltelli matrices A and B: N(d + 2) runs for d parameters.
    pub base_samples: usize,
    /// Percentile-bootstrap resamples of the intervals.
    #[serde(default = "default_resamples")]
    pub bootstrap_resamples: usize,
}

fn default_resamples() -> usize {
    1000
}

/// `[tolerance.target]`: the yield to reach by scaling the dominant parameter's spread.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToleranceTargetSpec {
    /// The yield of every requirement together to reach, in (0, 1).
    #[serde(rename = "yield")]
    pub target_yield: f64,
    /// Bisection steps on the spread's scale factor (resolution 2^-steps).
    #[serde(default = "default_bisection_steps")]
    pub bisection_steps: usize,
}

fn default_bisection_steps() -> usize {
    6
}

impl ToleranceSpec {
    /// The metrics measured: the file's list (or the default), then those the
    /// requirements bound that it lacks.
    pub fn metric_keys(&self) -> Vec<MetricKey> {
        let mut keys = self.metrics.clone().unwrap_or_else(|| {
            vec![
                MetricKey::F1Hz,
                MetricKey::DampingRatio,
                MetricKey::PeakJetVelocityMPerS,
                MetricKey::MinJetVelocityAfterPeakMPerS,
                MetricKey::PuffDurationUs,
            ]
        });
        for r in self.requirements.entries() {
            if !keys.contains(&r.metric) {
                keys.push(r.metric);
            }
        }
        keys
    }

    /// Whether any metric needs the coupled step run.
    pub fn simulates(&self) -> bool {
        self.metric_keys()
            .iter()
            .any(|k| k.metric().needs_simulation())
    }

    /// Devices the study evaluates at most, for `parameters` toleranced parameters: the
    /// yield sample, the Saltelli design, and every evaluation of the target search.
    pub fn sample_count(&self, parameters: usize) -> usize {
        let indices = self
            .indices
            .map_or(0, |i| i.base_samples * (parameters + 2));
        let search = self.target.map_or(0, |t| (1 + t.bisection_steps) * self.samples);
        self.samples + indices + search
    }
}

impl ParameterToleranceSpec {
    /// The engine's tolerance about `nominal` (SI), the key's numbers converted by `to_si`.
    pub fn tolerance(&self, nominal: f64, to_si: f64) -> Tolerance {
        let spread = match (self.sigma.or(self.half_width), self.relative_sigma) {
            (Some(v), _) => Spread::Absolute(v * to_si),
            (None, Some(r)) => Spread::Relative(r),
            (None, None) => Spread::Relative(self.relative_half_width.unwrap_or(f64::NAN)),
        };
        let scale = match spread {
            Spread::Absolute(s) => s,
            Spread::Relative(r) => r * nominal.abs(),
        };
        let truncation = match (self.truncate, self.truncate_relative, self.truncate_sigmas) {
            (Some([a, b]), _, _) => Some([a * to_si, b * to_si]),
            (None, Some([a, b]), _) => {
                Some([nominal + a * nominal.abs(), nominal + b * nominal.abs()])
            }
            (None, None, Some(k)) => Some([nominal - k * scale, nominal + k * scale]),
            (None, None, None) => None,
        };
        Tolerance {
            shape: self.distribution,
            spread,
            truncation,
        }
    }

    /// The spread's keys given, with their values.
    fn spreads(&self) -> Vec<(&'static str, f64)> {
        [
            ("sigma", self.sigma),
            ("relative_sigma", self.relative_sigma),
            ("half_width", self.half_width),
            ("relative_half_width", self.relative_half_width),
        ]
        .into_iter()
        .filter_map(|(k, v)| v.map(|v| (k, v)))
        .collect()
    }

    fn check(&self, field: &str, unit: &str, c: &mut Checker<'_>) {
        let (allowed, other): ([&str; 2], [&str; 2]) = match self.distribution {
            Shape::Normal => (["sigma", "relative_sigma"], ["half_width", "relative_half_width"]),
            Shape::Uniform => (["half_width", "relative_half_width"], ["sigma", "relative_sigma"]),
        };
        let spreads = self.spreads();
        let shape = match self.distribution {
            Shape::Normal => "normal",
            Shape::Uniform => "uniform",
        };
        for (k, _) in spreads.iter().filter(|(k, _)| other.contains(k)) {
            c.push(
                format!("{field}.{k}"),
                format!(
                    "does not apply to a {shape} tolerance; give `{}` ({unit}) or `{}` (a fraction of the nominal)",
                    allowed[0], allowed[1]
                ),
            );
        }
        let own: Vec<_> = spreads.iter().filter(|(k, _)| allowed.contains(k)).collect();
        match own.as_slice() {
            [] => c.push(
                field,
                format!(
                    "gives no spread; a {shape} tolerance needs `{}` ({unit}) or `{}` (a fraction of the nominal)",
                    allowed[0], allowed[1]
                ),
            ),
            [(k, v)] => check_spread(c, &format!("{field}.{k}"), *v, k.starts_with("relative"), unit),
            _ => c.push(
                format!("{field}.{}", allowed[1]),
                format!("give one of `{}` and `{}`, not both", allowed[0], allowed[1]),
            ),
        }
        self.check_truncation(field, unit, c);
    }

    fn check_truncation(&self, field: &str, unit: &str, c: &mut Checker<'_>) {
        let given: Vec<&str> = [
            ("truncate", self.truncate.is_some()),
            ("truncate_relative", self.truncate_relative.is_some()),
            ("truncate_sigmas", self.truncate_sigmas.is_some()),
        ]
        .into_iter()
        .filter_map(|(k, on)| on.then_some(k))
        .collect();
        if given.len() > 1 {
            c.push(
                format!("{field}.{}", given[1]),
                format!("give one truncation, not {}", given.join(" and ")),
            );
        }
        for (k, bounds, what) in [
            ("truncate", self.truncate, format!("in {unit}")),
            (
                "truncate_relative",
                self.truncate_relative,
                "as fractions of the nominal".to_string(),
            ),
        ] {
            if let Some([a, b]) = bounds
                && !(a.is_finite() && b.is_finite() && a < b)
            {
                c.push(
                    format!("{field}.{k}"),
                    format!("is [{a}, {b}]; must be [lower, upper] {what}, finite, with lower < upper"),
                );
            }
        }
        if let Some(k) = self.truncate_sigmas {
            if self.distribution == Shape::Uniform {
                c.push(
                    format!("{field}.truncate_sigmas"),
                    "a uniform tolerance has no σ; truncate it with `truncate` or `truncate_relative`",
                );
            } else if !(k.is_finite() && k > 0.0) {
                c.push(
                    format!("{field}.truncate_sigmas"),
                    format!("is {k}; must be a finite number of σ > 0 (3 = parts screened at ±3σ)"),
                );
            }
        }
    }
}

fn check_spread(c: &mut Checker<'_>, field: &str, v: f64, relative: bool, unit: &str) {
    if relative {
        if !(v.is_finite() && v > 0.0 && v < 1.0) {
            c.push(
                field,
                format!("is {v}; must be in (0, 1) (a fraction of the nominal: 0.05 = 5 %)"),
            );
        }
    } else if !(v.is_finite() && v > 0.0) {
        c.push(field, format!("is {v}; must be a finite number > 0 ({unit})"));
    }
}

impl KindTable for ToleranceSpec {
    fn check(&self, f: &ExperimentFile, c: &mut Checker<'_>) {
        let s = self;
        self.check_sampling(c);
        let entries = s.parameters.entries();
        if entries.is_empty() {
            c.push(
                "tolerance.parameters",
                "tolerances no parameter; give at least one, e.g. diaphragm_thickness_um = { distribution = \"normal\", relative_sigma = 0.025 }",
            );
        }
        for (k, t) in &entries {
            t.check(&format!("tolerance.parameters.{}", k.key), k.unit, c);
        }
        self.check_requirements(c);
        if let Some(i) = &s.indices {
            self.check_indices(i, entries.len(), c);
        }
        if let Some(t) = &s.target {
            if !(t.target_yield > 0.0 && t.target_yield < 1.0) {
                c.push(
                    "tolerance.target.yield",
                    format!("is {}; must be in (0, 1), e.g. 0.9", t.target_yield),
                );
            }
            c.count(
                "tolerance.target.bisection_steps",
                t.bisection_steps,
                1,
                MAX_BISECTION_STEPS,
            );
        }
        self.check_run(f, c);
        let blocked = c.problems.iter().any(|p| {
            ["tolerance.parameters", "device", "grid"]
                .iter()
                .any(|t| p.field.starts_with(t))
        });
        if !blocked && s.design_file.is_none() {
            check_against_nominal(f, &entries, c);
        }
    }
}

impl ToleranceSpec {
    fn check_sampling(&self, c: &mut Checker<'_>) {
        let max = match self.method {
            SamplingMethod::MonteCarlo => MAX_SAMPLES,
            SamplingMethod::Sobol => MAX_SOBOL_POINTS,
        };
        if !(MIN_SAMPLES..=max).contains(&self.samples) {
            let why = match self.method {
                SamplingMethod::MonteCarlo => "",
                SamplingMethod::Sobol => " (the Sobol sequence's tables end there; use monte_carlo beyond)",
            };
            c.push(
                "tolerance.samples",
                format!(
                    "is {}; must be an integer in [{MIN_SAMPLES}, {max}]{why}; below {MIN_SAMPLES} the 95 % interval of a yield of ½ is wider than ±0.26",
                    self.samples
                ),
            );
        }
        if !(self.level > 0.0 && self.level < 1.0) {
            c.push(
                "tolerance.level",
                format!("is {}; must be in (0, 1), e.g. 0.95", self.level),
            );
        }
        if let Some(m) = &self.metrics {
            c.listed("tolerance.metrics", m, "metric");
            for (i, k) in m.iter().enumerate() {
                if m[..i].contains(k) {
                    c.push(
                        "tolerance.metrics",
                        format!("lists \"{}\" twice", k.name()),
                    );
                }
            }
        }
    }

    fn check_requirements(&self, c: &mut Checker<'_>) {
        let r = &self.requirements;
        if r.bounds().is_empty() && !r.no_inflow {
            c.push(
                "tolerance.requirements",
                "gives no requirement; a yield needs at least one, e.g. f1_hz = { at_least = 400e3, at_most = 450e3 } or no_inflow = true",
            );
        }
        for (k, b) in r.bounds() {
            let field = format!("tolerance.requirements.{}", k.name());
            let unit = if k.unit().is_empty() { String::new() } else { format!(" {}", k.unit()) };
            match (b.at_least, b.at_most) {
                (None, None) => c.push(
                    &field,
                    format!("gives no bound; give at_least and/or at_most (in{unit})"),
                ),
                (Some(a), Some(b)) if a.is_finite() && b.is_finite() && a > b => c.push(
                    format!("{field}.at_most"),
                    format!("is {b}; bounds reversed: at_least = {a} must be <= at_most"),
                ),
                _ => {}
            }
            for (end, v) in [("at_least", b.at_least), ("at_most", b.at_most)] {
                if let Some(v) = v
                    && !v.is_finite()
                {
                    c.push(format!("{field}.{end}"), format!("is {v}; must be a finite number{unit}"));
                }
            }
        }
        if r.no_inflow && r.min_jet_velocity_after_peak_m_per_s.is_some() {
            c.push(
                "tolerance.requirements.no_inflow",
                "bounds min_jet_velocity_after_peak_m_per_s, which the table bounds too; give one",
            );
        }
    }

    fn check_indices(&self, i: &ToleranceIndicesSpec, parameters: usize, c: &mut Checker<'_>) {
        let max = match self.method {
            SamplingMethod::MonteCarlo => MAX_SAMPLES,
            SamplingMethod::Sobol => MAX_SOBOL_POINTS,
        };
        if !(MIN_BASE_SAMPLES..=max).contains(&i.base_samples) {
            c.push(
                "tolerance.indices.base_samples",
                format!(
                    "is {}; must be an integer in [{MIN_BASE_SAMPLES}, {max}]: below {MIN_BASE_SAMPLES} the Saltelli estimators' 95 % intervals span most of [0, 1] (see uq::sobol)",
                    i.base_samples
                ),
            );
        }
        if self.method == SamplingMethod::Sobol && 2 * parameters > MAX_SOBOL_DIMENSIONS {
            c.push(
                "tolerance.parameters",
                format!(
                    "tolerances {parameters} parameters; a Sobol Saltelli design takes at most {} (2d dimensions)",
                    MAX_SOBOL_DIMENSIONS / 2
                ),
            );
        }
        c.count(
            "tolerance.indices.bootstrap_resamples",
            i.bootstrap_resamples,
            MIN_RESAMPLES,
            MAX_RESAMPLES,
        );
    }

    fn check_run(&self, f: &ExperimentFile, c: &mut Checker<'_>) {
        c.positive("tolerance.duration_us", self.duration_us);
        c.positive(
            "tolerance.duration_time_constants",
            Some(self.duration_time_constants),
        );
        match &self.design_file {
            Some(path) => {
                if !path.ends_with(".toml") {
                    c.push(
                        "tolerance.design_file",
                        format!("is {path:?}; must name a design experiment file (.toml), relative to this file's folder"),
                    );
                }
                if self.duration_us.is_some() {
                    c.push(
                        "tolerance.duration_us",
                        "the step run of a design_file nominal is the design's own check; leave duration_us out",
                    );
                }
            }
            None => f.drive.require_waveform(
                c,
                WaveformKind::Step,
                "a tolerance study measures the puff under a voltage step",
            ),
        }
    }
}

/// The checks that need the nominal: each distribution built by the engine about the
/// `[device]`'s value (a nominal outside the physical range, a truncation that keeps
/// too little of the distribution).
fn check_against_nominal(
    f: &ExperimentFile,
    entries: &[(ParameterKey, ParameterToleranceSpec)],
    c: &mut Checker<'_>,
) {
    let Ok(device) = build_device(&f.device, f.grid.diaphragm_nodes) else {
        return; // the loader reports the device's own problem
    };
    for (k, t) in entries {
        if let Err(message) = distribution_problem(&device, k, t) {
            c.push(format!("tolerance.parameters.{}", k.key), message);
        }
    }
}

/// Why the engine refuses `t` about `nominal`'s value of `k`, in the key's unit.
pub fn distribution_problem(
    nominal: &Device,
    k: &ParameterKey,
    t: &ParameterToleranceSpec,
) -> Result<(), String> {
    let x = k.parameter.get(nominal);
    let tol = t.tolerance(x, k.to_si);
    let shown = |v: f64| crate::format::sig(v / k.to_si, 4);
    match k.parameter.distribution(nominal, &tol) {
        Ok(_) => Ok(()),
        Err(UqError::NoProbabilityMass {
            lower,
            upper,
            retained,
            minimum,
            ..
        }) => Err(format!(
            "truncated to [{}, {}] {} about the nominal {} {} it keeps {:.2e} of the distribution's probability; at least {minimum:e} must remain (samples piled at a bound describe the bound, not the process)",
            shown(lower),
            shown(upper),
            k.unit,
            shown(x),
            k.unit,
            retained
        )),
        Err(e) => Err(e.to_string()),
    }
}
