//! `[tolerance.parameters]`: which device parameters scatter and how. Each key is an
//! engine parameter ([`DeviceParameter`]) with the unit of its absolute numbers; each
//! tolerance a shape, one spread (absolute or relative) and at most one truncation,
//! checked here before the engine builds its distribution about the nominal.

use crate::experiment::check::Checker;
use crate::model::device::Device;
use crate::uq::UqError;
use crate::uq::distribution::{Shape, Spread, Tolerance};
use crate::uq::parameters::DeviceParameter;
use serde::{Deserialize, Serialize};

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
    key(
        "orifice_radius_um",
        DeviceParameter::OrificeRadius,
        1e-6,
        "µm",
    ),
    key(
        "orifice_length_um",
        DeviceParameter::OrificeLength,
        1e-6,
        "µm",
    ),
    key(
        "cavity_height_um",
        DeviceParameter::CavityHeight,
        1e-6,
        "µm",
    ),
    key(
        "diaphragm_radius_um",
        DeviceParameter::DiaphragmRadius,
        1e-6,
        "µm",
    ),
    key(
        "diaphragm_thickness_um",
        DeviceParameter::DiaphragmThickness,
        1e-6,
        "µm",
    ),
    key("piezo_radius_um", DeviceParameter::PiezoRadius, 1e-6, "µm"),
    key(
        "piezo_thickness_um",
        DeviceParameter::PiezoThickness,
        1e-6,
        "µm",
    ),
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
    key(
        "piezo_poisson_ratio",
        DeviceParameter::PiezoPoissonRatio,
        1.0,
        "",
    ),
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

    pub(super) fn check(&self, field: &str, unit: &str, c: &mut Checker<'_>) {
        let (allowed, other): ([&str; 2], [&str; 2]) = match self.distribution {
            Shape::Normal => (
                ["sigma", "relative_sigma"],
                ["half_width", "relative_half_width"],
            ),
            Shape::Uniform => (
                ["half_width", "relative_half_width"],
                ["sigma", "relative_sigma"],
            ),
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
        let own: Vec<_> = spreads
            .iter()
            .filter(|(k, _)| allowed.contains(k))
            .collect();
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
                    format!(
                        "is [{a}, {b}]; must be [lower, upper] {what}, finite, with lower < upper"
                    ),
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
        c.push(
            field,
            format!("is {v}; must be a finite number > 0 ({unit})"),
        );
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
            "truncated to [{}, {}] {} about the nominal {} {}, it keeps {:.2e} of the distribution's probability; at least {minimum:e} must remain (samples piled at a bound describe the bound, not the process)",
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
