//! The frequency-response headline numbers: the peaks, the two oscillators' own
//! frequencies and decays, the settling, the lumped estimate and the linearity.

use super::FrequencyResponseResult;
use crate::experiment::spec::{ExperimentFile, FrequencyResponseSpec};
use crate::experiment::studies::common::quantity::Named;
use crate::output::results::Quantity;

/// The quantities.
pub fn quantities(
    file: &ExperimentFile,
    _: &FrequencyResponseSpec,
    r: &FrequencyResponseResult,
) -> Vec<Quantity> {
    let id = &file.id;
    let res = &r.resonator;
    let n = Named(id);
    let mut quantities = vec![
        n.q("jet_peak_hz", r.main_peak.frequency, "Hz"),
        n.q("jet_peak_velocity_m_per_s", r.main_peak.value, "m/s"),
        n.q(
            "jet_peak_max_velocity_m_per_s",
            r.sweep
                .iter()
                .map(|p| p.jet_velocity_max)
                .fold(f64::MIN, f64::max),
            "m/s",
        ),
    ];
    if let Some(p) = r.diaphragm_peak {
        quantities.push(n.q("diaphragm_peak_hz", p.frequency, "Hz"));
    }
    quantities.extend([
        n.q("plate_eigenfrequency_hz", r.plate.0, "Hz"),
        n.q("plate_decay_rate_per_s", r.plate.2, "1/s"),
        n.q("helmholtz_eq13_hz", res.eq13_hz, "Hz"),
    ]);
    if let Some((hz, lambda)) = res.eq21 {
        quantities.push(n.q("helmholtz_eq21_hz", hz, "Hz"));
        quantities.push(n.q("helmholtz_eq21_decay_rate_per_s", lambda, "1/s"));
    }
    if let Some((hz, lambda)) = res.exact {
        quantities.push(n.q("helmholtz_exact_hz", hz, "Hz"));
        quantities.push(n.q("helmholtz_exact_decay_rate_per_s", lambda, "1/s"));
    }
    quantities.extend([
        n.q("settle_time_ms", r.settle * 1e3, "ms"),
        n.q("coupling_ratio", r.lumped.gamma, "-"),
        n.q("lumped_lower_hz", r.lumped.lower, "Hz"),
        n.q("lumped_upper_hz", r.lumped.upper, "Hz"),
        n.q(
            "matching_orifice_radius_mm",
            r.lumped.matching_radius * 1e3,
            "mm",
        ),
        n.q("linearity_ratio", r.linearity[0], "-"),
        n.q("linearity_ratio_tenth_drive", r.linearity[1], "-"),
    ]);
    if let Some(p) = r.linear_peaks.jet {
        quantities.push(n.q("linear_jet_peak_hz", p.frequency, "Hz"));
    }
    if let Some(p) = r.linear_peaks.diaphragm {
        quantities.push(n.q("linear_diaphragm_peak_hz", p.frequency, "Hz"));
    }
    quantities
}
