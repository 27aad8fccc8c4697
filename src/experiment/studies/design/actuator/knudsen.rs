//! The Knudsen-bound comparison (`compare_max_knudsen`): the design confirmed again under
//! another Knudsen bound with the same orifice model, so that a slip design's gain over
//! the continuum design splits into what the relaxed bound buys and what the slip
//! physics buys at the continuum bound.

use super::ActuatorResult;
use crate::experiment::studies::common::quantity::Named;
use crate::experiment::studies::common::sig;
use crate::output::results::Quantity;
use std::fmt::Write;

/// Confirmed Ū (file's bound) / confirmed Ū (compared bound) − 1.
fn gain(r: &ActuatorResult) -> Option<f64> {
    let (c, k) = (r.confirmation.as_ref()?, r.knudsen_comparison.as_ref()?);
    Some(c.design.run.peak_velocity / k.velocity - 1.0)
}

/// The comparison's quantities (none without it).
pub fn quantities(n: &Named<'_>, r: &ActuatorResult) -> Vec<Quantity> {
    let (Some(k), Some(g)) = (&r.knudsen_comparison, gain(r)) else {
        return vec![];
    };
    vec![
        n.q("knudsen_comparison.max_knudsen", k.max_knudsen, "-"),
        n.q("knudsen_comparison.simulated_peak_m_s", k.velocity, "m/s"),
        n.q(
            "knudsen_comparison.orifice_radius_um",
            k.design.orifice_radius * 1e6,
            "µm",
        ),
        n.q("knudsen_comparison.bound_gain", g, "-"),
    ]
}

/// The comparison's paragraph (nothing without it).
pub fn report(md: &mut String, r: &ActuatorResult) {
    let (Some(k), Some(c), Some(g)) = (&r.knudsen_comparison, &r.confirmation, gain(r)) else {
        return;
    };
    let _ = writeln!(
        md,
        "\n**What the Knudsen bound buys.** The same problem and orifice model confirmed with the Knudsen \
         bound at {} instead of {}: R_o = {} µm, l = {} µm, simulated Ū = {} m/s ({} iterations). The \
         confirmed design here ({} m/s, R_o = {} µm) is {} % faster: that is what relaxing the bound buys. \
         What the orifice model itself buys is this comparison's Ū against the design confirmed with the \
         other orifice model at the same bound of {}.",
        sig(k.max_knudsen, 3),
        sig(r.requirements.max_knudsen.unwrap_or(f64::NAN), 3),
        sig(k.design.orifice_radius * 1e6, 4),
        sig(k.design.orifice_length * 1e6, 4),
        sig(k.velocity, 4),
        k.iterations,
        sig(c.design.run.peak_velocity, 4),
        sig(c.design.design.orifice_radius * 1e6, 4),
        sig(100.0 * g, 3),
        sig(k.max_knudsen, 3),
    );
}
