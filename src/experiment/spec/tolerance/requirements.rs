//! `[tolerance.requirements]`: the metrics a tolerance study measures, as the file names
//! them (unit in the key), and the bounds a device must meet on them.

use crate::analysis::device_metrics::Metric;
use crate::experiment::check::Checker;
use crate::uq::requirement::Bound;
use serde::{Deserialize, Serialize};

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

    /// The requirements' own checks (bounds given, in order, finite; one inflow bound).
    pub(super) fn check(&self, c: &mut Checker<'_>) {
        let r = self;
        if r.bounds().is_empty() && !r.no_inflow {
            c.push(
                "tolerance.requirements",
                "gives no requirement; a yield needs at least one, e.g. f1_hz = { at_least = 400e3, at_most = 450e3 } or no_inflow = true",
            );
        }
        for (k, b) in r.bounds() {
            let field = format!("tolerance.requirements.{}", k.name());
            let unit = if k.unit().is_empty() {
                String::new()
            } else {
                format!(" {}", k.unit())
            };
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
                    c.push(
                        format!("{field}.{end}"),
                        format!("is {v}; must be a finite number{unit}"),
                    );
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
}
