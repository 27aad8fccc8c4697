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
//! The parameter keys are the engine's names
//! ([`DeviceParameter`](crate::uq::parameters::DeviceParameter)) with the unit of
//! their absolute numbers (`sigma`, `half_width`, `truncate`): lengths in µm at every
//! scale, |d31| in pm/V, moduli in GPa. Relative spreads and truncations are fractions of
//! the nominal. Checks that need the nominal (a truncation that leaves no probability, a
//! nominal outside a parameter's physical range) run here for the file's `[device]`; for
//! a nominal taken from `design_file` they run when the design is solved.

mod parameters;
mod requirements;

pub use parameters::{
    PARAMETER_KEYS, ParameterKey, ParameterToleranceSpec, ToleranceParametersSpec,
    distribution_problem,
};
pub use requirements::{BoundSpec, MetricKey, RequirementEntry, ToleranceRequirementsSpec};

use super::{ExperimentFile, KindTable, WaveformKind};
use crate::experiment::check::Checker;
use crate::experiment::load::build_device;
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
        let search = self
            .target
            .map_or(0, |t| (1 + t.bisection_steps) * self.samples);
        self.samples + indices + search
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
        self.requirements.check(c);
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
                SamplingMethod::Sobol => {
                    " (the Sobol sequence's tables end there; use monte_carlo beyond)"
                }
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
                    c.push("tolerance.metrics", format!("lists \"{}\" twice", k.name()));
                }
            }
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
