//! The Fig. 2 headline numbers: the four resonances, mode 1's damping and the higher
//! modes.

use super::ResonanceResult;
use crate::experiment::spec::{ExperimentFile, ResonanceSpec};
use crate::output::results::Quantity;

/// The quantities.
pub fn quantities(file: &ExperimentFile, _: &ResonanceSpec, r: &ResonanceResult) -> Vec<Quantity> {
    let id = &file.id;
    let mut quantities = vec![
        Quantity::new(format!("{id}.resonance_hz"), r.velocity_peak.0, "Hz"),
        Quantity::new(
            format!("{id}.eigenfrequency_hz"),
            r.eigenfrequency_hz(),
            "Hz",
        ),
        Quantity::new(
            format!("{id}.deflection_peak_hz"),
            r.deflection_peak.0,
            "Hz",
        ),
        Quantity::new(format!("{id}.ringdown_hz"), r.ring_down_hz, "Hz"),
        Quantity::new(format!("{id}.mode1_damping_ratio"), r.damping_ratio, "-"),
        Quantity::new(
            format!("{id}.mode1_critical_damping"),
            r.critical_damping,
            "N s/m^3",
        ),
    ];
    for (k, hz) in r.mode_frequencies_hz.iter().enumerate().skip(1) {
        quantities.push(Quantity::new(format!("{id}.mode{}_hz", k + 1), *hz, "Hz"));
    }
    quantities
}
