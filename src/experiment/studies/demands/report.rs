//! The demands report: the conditions and rules, the two readings of the burst
//! frequency, how the paper's rounded statements are compared, and what it means for a
//! MEMS designer.

use super::DemandsResult;
use crate::demands::FlowRegime;
use crate::experiment::spec::{DemandsSpec, ExperimentFile};
use crate::experiment::studies::common::sig;
use crate::experiment::studies::common::table::Table;
use std::fmt::Write;

const UM: f64 = 1e-6;
const US: f64 = 1e-6;

fn regime_name(r: FlowRegime) -> &'static str {
    match r {
        FlowRegime::Continuum => "continuum",
        FlowRegime::Slip => "slip",
        FlowRegime::Transition => "transition",
        FlowRegime::FreeMolecular => "free-molecular",
    }
}

/// The Markdown section.
pub fn report(f: &ExperimentFile, spec: &DemandsSpec, res: &DemandsResult) -> String {
    let mut r = String::new();
    burst_period(f, spec, res, &mut r);
    references(f, &mut r);
    for_a_designer(spec, res, &mut r);
    r
}

/// The conditions and rules, and the two readings of the paper's burst frequency.
fn burst_period(f: &ExperimentFile, spec: &DemandsSpec, res: &DemandsResult, r: &mut String) {
    let d = &res.demands;
    let _ = writeln!(
        r,
        "Flight conditions U∞ = {} m/s, v* = {} m/s, ν = {} mm²/s; rules (wall units): streak spacing {}, streak \
         length {}× the spacing, largest orifice {}, burst angular frequency ω⁺ = {}, one firing every {} burst periods.\n",
        sig(spec.freestream_velocity, 3),
        sig(spec.friction_velocity, 3),
        sig(spec.kinematic_viscosity_mm2_per_s, 3),
        sig(spec.streak_spacing_wall_units, 3),
        sig(spec.streak_length_per_spacing, 3),
        sig(spec.max_orifice_diameter_wall_units, 3),
        sig(spec.burst_angular_frequency_wall_units, 3),
        sig(spec.burst_periods_per_actuation, 3),
    );
    let _ = writeln!(
        r,
        "**The burst period.** The paper states f⁺ = 0.04, f = 260 kHz, \"approximately 25 µs\" between bursts and \
         \"almost 20 billion\" actuations per second per m². f⁺v*²/ν = {} × 10³ s⁻¹. Read as a cyclic frequency \
         (Hz) the period is {} µs (T⁺ = 1/f⁺ = {} wall time units) and the array fires {:.3e} times per second per \
         m²: neither of the paper's numbers. Read as an angular frequency (rad/s) the period is 2π/ω = {} µs \
         (\"approximately 25\") and the rate {:.3e} (\"almost 20 billion\"). Only the angular reading reproduces \
         all the stated numbers, so the headline `{}.burst_period_us` uses it; the cyclic reading is kept as \
         `{}.burst_period_cyclic_us` (the paper's literal \"25\" is also 1/f⁺ in wall time units).\n",
        sig(d.burst_angular_frequency * 1e-3, 4),
        sig(d.burst_period_cyclic_reading / US, 3),
        sig(1.0 / spec.burst_angular_frequency_wall_units, 3),
        d.devices_per_square_metre
            / (spec.burst_periods_per_actuation * d.burst_period_cyclic_reading),
        sig(d.burst_period / US, 3),
        d.actuations_per_second_per_square_metre,
        f.id,
        f.id,
    );
}

/// The references as the intervals that encode the paper's wording.
fn references(f: &ExperimentFile, r: &mut String) {
    let _ = writeln!(
        r,
        "**How the paper's rounded statements are compared.** Each reference is an interval [paper − tolerance, \
         paper + tolerance] that encodes how the paper words or rounds the number:\n"
    );
    let mut table = Table::new(["result", "accepted interval", "the paper's words"]);
    for reference in &f.references {
        table.row([
            format!("`{}`", reference.id),
            format!(
                "[{}, {}]",
                sig_g(reference.paper - reference.tolerance),
                sig_g(reference.paper + reference.tolerance)
            ),
            reference.note.clone(),
        ]);
    }
    r.push_str(&table.to_string());
}

/// What the demands mean for a MEMS designer: rarefaction, and the relaxed demands of
/// a prototype.
fn for_a_designer(spec: &DemandsSpec, res: &DemandsResult, r: &mut String) {
    let d = &res.demands;
    let (kn_max_orifice, kn_10um) = (res.kn_max_orifice, res.kn_10um);
    let (continuum_diameter, regime) = (res.continuum_diameter, res.regime);
    let _ = write!(
        r,
        "\n**For a MEMS designer.** The flight-scale orifice limit, {} µm, has Kn = {:.2e} ({} flow; at the \
         paper's \"order of 10 µm\", Kn = {}). The no-slip orifice model needs Kn < 0.01, i.e. D > {} µm. ",
        sig(d.max_orifice_diameter / UM, 3),
        kn_max_orifice,
        regime_name(regime),
        sig(kn_10um, 2),
        sig(continuum_diameter / UM, 2),
    );
    if regime == FlowRegime::Continuum {
        let _ = write!(
            r,
            "The limit is a factor {} above that, so rarefaction does not bind at flight scale: the binding \
             demands are the {}-µm array pitch, {:.3e} devices per m² and a burst period of {} µs.",
            sig(d.max_orifice_diameter / continuum_diameter, 2),
            sig(d.streak_spacing / UM, 3),
            d.devices_per_square_metre,
            sig(d.burst_period / US, 3),
        );
    } else {
        let _ = write!(
            r,
            "An orifice at the flight-scale limit is outside the continuum regime: the Navier-Stokes orifice \
             model of the paper needs slip conditions (Maxwell, Smoluchowski) or a kinetic model there."
        );
    }
    if let Some(sweep) = &spec.friction_velocity_sweep {
        // Every length scales as 1/v*, every time as 1/v*² at fixed ν.
        let v = sweep.from;
        let ratio = spec.friction_velocity / v;
        let _ = write!(
            r,
            " The second figure shows how the demands relax at lower friction velocity (ν held at {} mm²/s): \
             lengths scale as 1/v* and times as 1/v*², so at the sweep's lowest v* = {} m/s (a wind-tunnel \
             prototype) the largest orifice is {} µm, the streak spacing {} mm and one device fires every {} ms.",
            sig(spec.kinematic_viscosity_mm2_per_s, 3),
            sig(v, 3),
            sig(d.max_orifice_diameter / UM * ratio, 3),
            sig(d.streak_spacing * 1e3 * ratio, 3),
            sig(1e3 / d.actuations_per_second_per_device * ratio * ratio, 3),
        );
    }
    let _ = writeln!(r);
}

/// Compact formatting of a number of any magnitude.
fn sig_g(x: f64) -> String {
    if x != 0.0 && (x.abs() >= 1e5 || x.abs() < 1e-3) {
        format!("{x:.4e}")
    } else {
        sig(x, 4)
    }
}
