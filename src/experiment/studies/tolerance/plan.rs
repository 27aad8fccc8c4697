//! The `[tolerance]` table turned into the engine's terms about the nominal device: the
//! toleranced parameters and their distributions, the requirements, the metrics; and
//! one evaluation of a sample matrix on every core.

use super::nominal::Nominal;
use crate::analysis::device_metrics::DeviceMetrics;
use crate::error::ModelError;
use crate::experiment::problem::{line_col, locate};
use crate::experiment::spec::ToleranceSpec;
use crate::experiment::spec::tolerance::{
    MetricKey, ParameterKey, ParameterToleranceSpec, RequirementEntry, distribution_problem,
};
use crate::experiment::{Context, StudyError};
use crate::uq::UqError;
use crate::uq::distribution::Distribution;
use crate::uq::parameters::DeviceParameter;
use crate::uq::requirement::Requirement;
use crate::uq::runner::{Outcomes, evaluate_devices};
use crate::uq::sampling::SampleMatrix;

/// The study in the engine's terms.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The toleranced parameters as the file names them.
    pub keys: Vec<ParameterKey>,
    /// Their tolerances as the file gives them.
    pub tolerances: Vec<ParameterToleranceSpec>,
    /// Their distributions about the nominal.
    pub distributions: Vec<Distribution>,
    /// The requirements as the file writes them.
    pub requirements: Vec<RequirementEntry>,
    /// The same, for the engine.
    pub engine: Vec<Requirement>,
    /// Metrics measured on every device.
    pub metrics: Vec<MetricKey>,
    /// Whether the coupled step run is needed.
    pub simulates: bool,
}

impl Plan {
    /// The plan of `spec` about `nominal`; a tolerance the engine refuses is an error at
    /// its key in the file (with its line, for a nominal known only now).
    pub fn new(
        ctx: &Context<'_>,
        spec: &ToleranceSpec,
        nominal: &Nominal,
    ) -> Result<Plan, StudyError> {
        let entries = spec.parameters.entries();
        let mut distributions = vec![];
        for (k, t) in &entries {
            let tolerance = t.tolerance(k.parameter.get(&nominal.device), k.to_si);
            match k.parameter.distribution(&nominal.device, &tolerance) {
                Ok(d) => distributions.push(d),
                Err(_) => {
                    let message = distribution_problem(&nominal.device, k, t)
                        .err()
                        .unwrap_or_default();
                    return Err(located(
                        ctx,
                        &format!("tolerance.parameters.{}", k.key),
                        &message,
                    ));
                }
            }
        }
        let requirements = spec.requirements.entries();
        let engine = requirements
            .iter()
            .map(|r| Requirement::new(r.metric.metric(), r.bound))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| ctx.analysis_error(e.to_string()))?;
        Ok(Plan {
            keys: entries.iter().map(|(k, _)| *k).collect(),
            tolerances: entries.iter().map(|(_, t)| *t).collect(),
            distributions,
            requirements,
            engine,
            metrics: spec.metric_keys(),
            simulates: spec.simulates(),
        })
    }

    /// The engine's parameters, one per sample column.
    pub fn parameters(&self) -> Vec<DeviceParameter> {
        self.keys.iter().map(|k| k.parameter).collect()
    }

    /// Whether `m` meets every requirement.
    pub fn passes(&self, m: &DeviceMetrics) -> bool {
        self.engine.iter().all(|r| r.passes(m))
    }

    /// The distribution of parameter `j` with its spread scaled by `scale` > 0 (a
    /// truncation in σ scales with it; one in units or fractions of the nominal stays).
    pub fn scaled(&self, j: usize, nominal: &Nominal, scale: f64) -> Result<Distribution, UqError> {
        let (k, t) = (&self.keys[j], &self.tolerances[j]);
        let x = k.parameter.get(&nominal.device);
        let mut spec = *t;
        for v in [
            &mut spec.sigma,
            &mut spec.relative_sigma,
            &mut spec.half_width,
            &mut spec.relative_half_width,
        ] {
            *v = v.map(|v| v * scale);
        }
        k.parameter
            .distribution(&nominal.device, &spec.tolerance(x, k.to_si))
    }

    /// Evaluates every row of `values` (SI parameter values) on every core, advancing the
    /// progress by one per row.
    pub fn evaluate(
        &self,
        ctx: &Context<'_>,
        nominal: &Nominal,
        values: &SampleMatrix,
    ) -> Result<Outcomes<DeviceMetrics, ModelError>, StudyError> {
        let run = self.simulates.then_some(&nominal.run);
        evaluate_devices(
            &nominal.device,
            &self.parameters(),
            values,
            run,
            nominal.run.diaphragm_nodes,
            ctx.progress,
        )
        .map_err(|e| match e {
            UqError::Cancelled { .. } => StudyError::Cancelled(ctx.id().to_string()),
            other => ctx.analysis_error(other.to_string()),
        })
    }
}

/// An error at `field` of the study's file, with its line and column when the file can
/// be read again (as the loader reports its problems).
fn located(ctx: &Context<'_>, field: &str, message: &str) -> StudyError {
    let path = &ctx.experiment.path;
    let place = std::fs::read_to_string(path).ok().and_then(|text| {
        let doc = toml::de::DeTable::parse(&text).ok()?;
        let span = locate(doc.get_ref(), field)?;
        Some(line_col(&text, span.start))
    });
    let at = match place {
        Some((line, col)) => format!("{}:{line}:{col}", path.display()),
        None => path.display().to_string(),
    };
    ctx.analysis_error(format!("{at}: `{field}`: {message}"))
}
