//! The slip option of a continuum design, as the `design` binary prints it: the file's
//! problem confirmed again with a Maxwell-slip orifice wall (σ = 1, diffuse reflection,
//! the usual value for engineering surfaces) under the slip model's own Knudsen bound
//! ([`MAX_SLIP_KNUDSEN`]) and, through `compare_max_knudsen`, under the file's bound —
//! what `design_flight_slip.toml` does as a file, so that a designer of any no-slip
//! design sees what the slip model would buy without writing a second file.

use super::{ActuatorResult, KnudsenComparison, compute_result};
use crate::experiment::spec::device::OrificeSlipSpec;
use crate::experiment::{Experiment, StudyError};
use crate::model::orifice::slip::MAX_SLIP_KNUDSEN;

/// Accommodation coefficient of the slip option: diffuse walls.
pub const SLIP_OPTION_ACCOMMODATION: f64 = 1.0;

/// The slip option's two confirmed designs.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SlipOption {
    /// The wall's accommodation coefficient σ.
    pub accommodation: f64,
    /// Confirmed with slip under the slip model's bound.
    pub relaxed: KnudsenComparison,
    /// Confirmed with slip under the file's own bound (None when the file has none).
    pub at_file_bound: Option<KnudsenComparison>,
}

/// The slip option of `experiment`'s actuator design with confirmation; None when its
/// orifice already slips or it has no confirmation. The variant skips the brute-force
/// cross-check, the local search and the power budget, which do not change the confirmed
/// design.
pub fn slip_option(experiment: &Experiment) -> Result<Option<SlipOption>, StudyError> {
    let f = &experiment.file;
    let Some(design) = f.design.as_ref().filter(|d| d.confirmation.is_some()) else {
        return Ok(None);
    };
    if f.device.orifice_slip.is_some() {
        return Ok(None);
    }
    let mut variant = experiment.clone();
    variant.file.device.orifice_slip = Some(OrificeSlipSpec {
        accommodation: SLIP_OPTION_ACCOMMODATION,
    });
    let file_bound = design.requirements.max_knudsen;
    if let Some(d) = variant.file.design.as_mut() {
        d.requirements.max_knudsen = Some(MAX_SLIP_KNUDSEN);
        d.power = None;
        d.brute_force = None;
        if let Some(c) = d.confirmation.as_mut() {
            c.local_search_step = None;
            c.compare_max_knudsen = file_bound.filter(|&kn| kn < MAX_SLIP_KNUDSEN);
        }
    }
    let r: ActuatorResult = compute_result(&variant)?;
    let Some(c) = r.confirmation else {
        return Ok(None);
    };
    Ok(Some(SlipOption {
        accommodation: SLIP_OPTION_ACCOMMODATION,
        relaxed: KnudsenComparison::of(MAX_SLIP_KNUDSEN, &c),
        at_file_bound: r.knudsen_comparison,
    }))
}
