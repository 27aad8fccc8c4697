//! The demands headline numbers: the wall units, the targeting scales, the burst
//! period under both readings, the actuation rates and the Knudsen numbers.

use super::DemandsResult;
use crate::experiment::spec::{DemandsSpec, ExperimentFile};
use crate::experiment::studies::common::quantity::Named;
use crate::output::results::Quantity;

const UM: f64 = 1e-6;
const US: f64 = 1e-6;

/// The quantities.
pub fn quantities(file: &ExperimentFile, spec: &DemandsSpec, r: &DemandsResult) -> Vec<Quantity> {
    let id = &file.id;
    let d = &r.demands;
    let n = Named(id);
    vec![
        n.q("wall_unit_um", d.wall_unit / UM, "µm"),
        n.q("wall_time_unit_us", d.wall_time_unit / US, "µs"),
        n.q("streak_spacing_um", d.streak_spacing / UM, "µm"),
        n.q("streak_length_mm", d.streak_length * 1e3, "mm"),
        n.q("max_orifice_diameter_um", d.max_orifice_diameter / UM, "µm"),
        n.q(
            "burst_angular_frequency_krad_per_s",
            d.burst_angular_frequency * 1e-3,
            "krad/s",
        ),
        n.q("burst_frequency_khz", d.burst_frequency_hz * 1e-3, "kHz"),
        n.q("burst_period_us", d.burst_period / US, "µs"),
        n.q(
            "burst_period_cyclic_us",
            d.burst_period_cyclic_reading / US,
            "µs",
        ),
        n.q("burst_period_wall_units", d.burst_period_wall_units, "-"),
        n.q("devices_per_m2", d.devices_per_square_metre, "1/m^2"),
        n.q(
            "actuations_per_s_per_device",
            d.actuations_per_second_per_device,
            "1/s",
        ),
        n.q(
            "actuations_per_s_per_m2",
            d.actuations_per_second_per_square_metre,
            "1/(s m^2)",
        ),
        n.q(
            "actuations_cyclic_per_s_per_m2",
            d.devices_per_square_metre
                / (spec.burst_periods_per_actuation * d.burst_period_cyclic_reading),
            "1/(s m^2)",
        ),
        n.q("knudsen_at_10um", r.kn_10um, "-"),
        n.q("knudsen_at_max_orifice", r.kn_max_orifice, "-"),
        n.q("continuum_min_diameter_um", r.continuum_diameter / UM, "µm"),
    ]
}
