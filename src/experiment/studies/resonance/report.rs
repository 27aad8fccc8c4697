//! The Fig. 2 report: what each "resonance" measures, against the measured one.

use super::ResonanceResult;
use crate::experiment::spec::{ExperimentFile, ResonanceSpec};
use crate::experiment::studies::common::sig;
use crate::experiment::studies::common::table::Table;
use std::fmt::Write;

/// The Markdown section.
pub fn report(f: &ExperimentFile, spec: &ResonanceSpec, r: &ResonanceResult) -> String {
    let f_n = r.eigenfrequency_hz();
    let f_velocity = r.velocity_peak.0;
    let mut report = String::new();
    let _ = writeln!(
        report,
        "The plate alone (cavity held at ambient pressure) on {} nodes with Δt = {} µs, driven at {} V. \
         With d = {} N·s/m³ the fundamental mode has ζ = {}, so the \"resonance\" depends on what is measured:\n",
        f.grid.diaphragm_nodes,
        sig(r.dt * 1e6, 3),
        sig(r.amplitude, 3),
        sig(r.damping, 3),
        sig(r.damping_ratio, 3)
    );
    let mut table = Table::new([
        "measure".to_string(),
        "frequency (Hz)".to_string(),
        format!("vs measured {} Hz", sig(spec.measured_hz, 4)),
    ]);
    for (name, hz) in [
        ("undamped eigenfrequency (modal analysis)", f_n),
        (
            "velocity-response peak (time-domain sweep) — headline",
            f_velocity,
        ),
        (
            "deflection-response peak (time-domain sweep)",
            r.deflection_peak.0,
        ),
        ("free ring-down of mode 1", r.ring_down_hz),
    ] {
        table.compared(name, hz, 5, spec.measured_hz);
    }
    report.push_str(&table.to_string());
    let _ = writeln!(
        report,
        "\nThe headline is the velocity peak: under viscous damping the velocity response peaks at the natural \
         frequency, which is what a resonance measurement seeks. It sits {}% from the eigenfrequency (the damping is \
         not exactly proportional to the mass of the two regions, and higher modes add a little). The deflection \
         peak and the ring-down are lower by ≈ √(1−2ζ²) and √(1−ζ²): physics of a heavily damped plate, not error.",
        sig(100.0 * (f_velocity - f_n).abs() / f_n, 2)
    );
    report
}
