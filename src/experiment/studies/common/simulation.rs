//! Helpers of the studies' computations: simulation settings from the grid table,
//! parallel maps with progress, resolved drive frequencies, modal analysis and refined
//! maxima.

use crate::analysis::frequency_response::{ResponseSettings, steady_response};
use crate::analysis::search::{bracket_max, golden_max};
use crate::experiment::spec::{FrequencySpec, GridSpec, NamedFrequency};
use crate::experiment::{Context, StudyError};
use crate::model::actuator::{Environment, SimulationConfig};
use crate::model::cavity::CavityProcess;
use crate::model::device::Device;
use crate::model::modal::{ModalAnalysis, modal_analysis};
use crate::model::plate::Plate;
use rayon::prelude::*;

/// Simulation settings from the grid table; `dt` is the file's `dt_us` or
/// `default_dt` (s) when the file leaves it to the study; `process` is the device's
/// cavity process ([`Context::cavity_process`]).
pub fn config(
    grid: &GridSpec,
    default_dt: f64,
    environment: Environment,
    process: CavityProcess,
) -> SimulationConfig {
    let mut c = SimulationConfig::new(grid.dt_us.map_or(default_dt, |us| us * 1e-6));
    c.diaphragm_nodes = grid.diaphragm_nodes;
    c.orifice_nodes = grid.orifice_nodes;
    c.environment = environment;
    c.cavity_process = process;
    c
}

/// Maps `f` over `items` on all cores, advancing the progress by one per item and
/// stopping early (with `Cancelled`) when the caller cancels.
pub fn par_map<T: Sync, R: Send>(
    ctx: &Context<'_>,
    items: &[T],
    f: impl Fn(&T) -> Result<R, StudyError> + Sync,
) -> Result<Vec<R>, StudyError> {
    items
        .par_iter()
        .map(|item| {
            ctx.check_cancelled()?;
            let r = f(item);
            ctx.progress.advance(1);
            r
        })
        .collect()
}

/// Modal analysis of the device's plate on the study grid.
pub fn modes(
    ctx: &Context<'_>,
    device: &Device,
    grid: &GridSpec,
    count: usize,
) -> Result<ModalAnalysis, StudyError> {
    let plate =
        Plate::new(device.plate_spec(grid.diaphragm_nodes)).map_err(|e| ctx.model_error(e))?;
    modal_analysis(&plate, count).map_err(|e| ctx.model_error(e))
}

/// Resolves a drive frequency, Hz: a number, the plate's undamped eigenfrequency, or
/// the deflection-response peak of the plate in vacuum (by golden-section search).
pub fn resolve_frequency(
    ctx: &Context<'_>,
    device: &Device,
    grid: &GridSpec,
    spec: FrequencySpec,
    amplitude: f64,
) -> Result<f64, StudyError> {
    let modal = modes(ctx, device, grid, 1)?;
    let mode = modal.fundamental();
    match spec {
        FrequencySpec::Hz(hz) => Ok(hz),
        FrequencySpec::Named(NamedFrequency::Eigenfrequency) => Ok(mode.frequency_hz),
        FrequencySpec::Named(NamedFrequency::DeflectionPeak) => {
            let f_n = mode.frequency_hz;
            let cfg = config(
                grid,
                1.0 / (f_n * grid.steps_per_period as f64),
                Environment::Vacuum,
                ctx.cavity_process()?,
            );
            let decay = mode.damping_ratio * 2.0 * std::f64::consts::PI * f_n;
            let settings = ResponseSettings::for_decay_rate(decay.max(1e-3 * f_n), 4);
            let (f, _) = golden_max(
                |f| {
                    steady_response(device, cfg, amplitude, f, settings, &|| ctx.cancelled())
                        .map(|p| p.centre_deflection)
                },
                0.5 * f_n,
                1.05 * f_n,
                1e-4 * f_n,
            )
            .map_err(|e| ctx.model_error(e))?;
            Ok(f)
        }
    }
}

/// Refines the maximum of `f` around the largest of the sampled `ys` by golden
/// section to `tol`.
pub fn refine_max(
    ctx: &Context<'_>,
    xs: &[f64],
    ys: &[f64],
    tol: f64,
    f: impl FnMut(f64) -> Result<f64, crate::error::ModelError>,
) -> Result<(f64, f64), StudyError> {
    let (_, lo, hi) =
        bracket_max(xs, ys).ok_or_else(|| ctx.analysis_error("no finite value to maximise"))?;
    golden_max(f, lo, hi, tol).map_err(|e| ctx.model_error(e))
}
