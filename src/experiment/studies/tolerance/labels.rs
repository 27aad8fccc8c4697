//! How the tolerance study's figures and report name metrics, parameters and
//! requirements: symbols with units, in the file's units.

use crate::experiment::spec::tolerance::{MetricKey, RequirementEntry};
use crate::uq::parameters::DeviceParameter;

/// A metric's symbol (no unit).
pub fn metric_symbol(k: MetricKey) -> &'static str {
    match k {
        MetricKey::F1Hz => "f₁",
        MetricKey::DampingRatio => "ζ",
        MetricKey::ThresholdRadiusRatio => "R_o/R_Eq.20",
        MetricKey::HelmholtzMargin => "R_Eq.20/R_o",
        MetricKey::PeakJetVelocityMPerS => "peak Ū",
        MetricKey::MinJetVelocityAfterPeakMPerS => "min Ū after peak",
        MetricKey::PuffDurationUs => "puff duration",
    }
}

/// A metric's axis label: symbol and the file's unit.
pub fn metric_label(k: MetricKey) -> String {
    match k.unit() {
        "" => metric_symbol(k).to_string(),
        unit => format!("{} ({unit})", metric_symbol(k)),
    }
}

/// A parameter's symbol.
pub fn parameter_symbol(p: DeviceParameter) -> &'static str {
    use DeviceParameter as P;
    match p {
        P::OrificeRadius => "R_o",
        P::OrificeLength => "l",
        P::CavityHeight => "H",
        P::DiaphragmRadius => "R_d",
        P::DiaphragmThickness => "t_d",
        P::PiezoRadius => "R_p",
        P::PiezoThickness => "t_p",
        P::D31 => "|d31|",
        P::StructuralDamping => "d",
        P::DiaphragmYoungsModulus => "E_d",
        P::DiaphragmPoissonRatio => "ν_d",
        P::DiaphragmDensity => "ρ_d",
        P::PiezoYoungsModulus => "E_p",
        P::PiezoPoissonRatio => "ν_p",
        P::PiezoDensity => "ρ_p",
    }
}

/// A parameter's axis label: symbol and the key's unit.
pub fn parameter_label(p: DeviceParameter, unit: &str) -> String {
    if unit.is_empty() {
        parameter_symbol(p).to_string()
    } else {
        format!("{} ({unit})", parameter_symbol(p))
    }
}

/// A requirement's short name on a bar chart: its metric's symbol, or "no inflow".
pub fn requirement_symbol(r: &RequirementEntry) -> &'static str {
    if r.label.starts_with("no_inflow") {
        "no inflow"
    } else {
        metric_symbol(r.metric)
    }
}
