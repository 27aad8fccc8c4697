//! Study kind `demands`: what targeted turbulence control asks of an actuator array at
//! flight scale (paper, "Demands of Targeted Control"), and the Knudsen number of the
//! orifices such an array needs (Eq. 6).
//!
//! The arithmetic lives in [`crate::demands`]; this module feeds it the flight
//! conditions and wall-unit rules of the experiment file, compares the results with the
//! paper's rounded statements ("in excess of four million", "almost 20 billion", encoded
//! as intervals by the file's references) and draws two figures for a MEMS designer:
//! the rarefaction regime of an orifice against its diameter, and how the demands relax
//! as the friction velocity falls from flight to wind-tunnel scale (a prototype's).

use super::common::sig;
use crate::demands::{
    CONTINUUM_KNUDSEN_LIMIT, Demands, FlightConditions, FlowRegime, SLIP_KNUDSEN_LIMIT,
    TRANSITION_KNUDSEN_LIMIT, TargetingAssumptions, demands, knudsen_number,
};
use crate::experiment::spec::DemandsSpec;
use crate::experiment::{Context, StudyError, StudyOutput};
use crate::figure::{Axis, Figure, Marker, Panel, Series};
use crate::model::air::Air;
use crate::output::results::Quantity;
use std::fmt::Write;

const UM: f64 = 1e-6;
const US: f64 = 1e-6;

/// The flight conditions of a `[demands]` table (SI).
pub fn flight_conditions(spec: &DemandsSpec) -> FlightConditions {
    FlightConditions {
        freestream_velocity: spec.freestream_velocity,
        friction_velocity: spec.friction_velocity,
        kinematic_viscosity: spec.kinematic_viscosity_mm2_per_s * 1e-6,
    }
}

/// The targeting rules of a `[demands]` table.
pub fn targeting(spec: &DemandsSpec) -> TargetingAssumptions {
    TargetingAssumptions {
        streak_spacing_wall_units: spec.streak_spacing_wall_units,
        streak_length_per_spacing: spec.streak_length_per_spacing,
        max_orifice_diameter_wall_units: spec.max_orifice_diameter_wall_units,
        burst_angular_frequency_wall_units: spec.burst_angular_frequency_wall_units,
        burst_periods_per_actuation: spec.burst_periods_per_actuation,
    }
}

/// The gas of a `[demands]` table: the paper's air with the file's mean free path.
pub fn air(spec: &DemandsSpec) -> Air {
    Air {
        mean_free_path: spec.mean_free_path_um * UM,
        ..Air::PAPER
    }
}

fn regime_name(r: FlowRegime) -> &'static str {
    match r {
        FlowRegime::Continuum => "continuum",
        FlowRegime::Slip => "slip",
        FlowRegime::Transition => "transition",
        FlowRegime::FreeMolecular => "free-molecular",
    }
}

/// Runs the study.
pub fn run(ctx: &Context<'_>) -> Result<StudyOutput, StudyError> {
    let f = &ctx.experiment.file;
    let spec = f
        .demands
        .as_ref()
        .ok_or_else(|| ctx.analysis_error("missing [demands] table"))?;
    let flight = flight_conditions(spec);
    let rules = targeting(spec);
    let gas = air(spec);
    let d = demands(&flight, &rules).map_err(|e| ctx.model_error(e))?;
    let kn = |diameter: f64| knudsen_number(&gas, diameter).map_err(|e| ctx.model_error(e));
    let lambda = gas.mean_free_path;
    let continuum_diameter = lambda / CONTINUUM_KNUDSEN_LIMIT;
    let kn_max_orifice = kn(d.max_orifice_diameter)?;
    let kn_10um = kn(10.0 * UM)?;
    ctx.progress.set_total(1);

    let id = &f.id;
    let q = |name: &str, v: f64, unit: &str| Quantity::new(format!("{id}.{name}"), v, unit);
    let quantities = vec![
        q("wall_unit_um", d.wall_unit / UM, "µm"),
        q("wall_time_unit_us", d.wall_time_unit / US, "µs"),
        q("streak_spacing_um", d.streak_spacing / UM, "µm"),
        q("streak_length_mm", d.streak_length * 1e3, "mm"),
        q("max_orifice_diameter_um", d.max_orifice_diameter / UM, "µm"),
        q(
            "burst_angular_frequency_krad_per_s",
            d.burst_angular_frequency * 1e-3,
            "krad/s",
        ),
        q("burst_frequency_khz", d.burst_frequency_hz * 1e-3, "kHz"),
        q("burst_period_us", d.burst_period / US, "µs"),
        q(
            "burst_period_cyclic_us",
            d.burst_period_cyclic_reading / US,
            "µs",
        ),
        q("burst_period_wall_units", d.burst_period_wall_units, "-"),
        q("devices_per_m2", d.devices_per_square_metre, "1/m^2"),
        q(
            "actuations_per_s_per_device",
            d.actuations_per_second_per_device,
            "1/s",
        ),
        q(
            "actuations_per_s_per_m2",
            d.actuations_per_second_per_square_metre,
            "1/(s m^2)",
        ),
        q(
            "actuations_cyclic_per_s_per_m2",
            d.devices_per_square_metre
                / (rules.burst_periods_per_actuation * d.burst_period_cyclic_reading),
            "1/(s m^2)",
        ),
        q("knudsen_at_10um", kn_10um, "-"),
        q("knudsen_at_max_orifice", kn_max_orifice, "-"),
        q("continuum_min_diameter_um", continuum_diameter / UM, "µm"),
    ];

    let mut figures = vec![knudsen_figure(ctx, spec, &gas, &d)?];
    if let Some(sweep) = &spec.friction_velocity_sweep {
        figures.push(scaling_figure(
            ctx,
            spec,
            sweep.values(),
            continuum_diameter,
        )?);
    }
    ctx.progress.advance(1);

    let regime = crate::demands::orifice_flow_regime(&gas, d.max_orifice_diameter)
        .map_err(|e| ctx.model_error(e))?;
    let report = report(
        ctx,
        spec,
        &d,
        kn_max_orifice,
        kn_10um,
        continuum_diameter,
        regime,
    );
    Ok(StudyOutput {
        figures,
        quantities,
        report,
        warnings: vec![],
    })
}

fn knudsen_figure(
    ctx: &Context<'_>,
    spec: &DemandsSpec,
    gas: &Air,
    d: &Demands,
) -> Result<Figure, StudyError> {
    let f = &ctx.experiment.file;
    let diameters = spec.orifice_diameter_um.values();
    let points = diameters
        .iter()
        .map(|&dm| Ok([dm, knudsen_number(gas, dm * UM)?]))
        .collect::<Result<Vec<[f64; 2]>, _>>()
        .map_err(|e| ctx.model_error(e))?;
    let lambda_um = gas.mean_free_path / UM;
    let mut panel = Panel::new(
        "",
        Axis::log("orifice diameter D (µm)"),
        Axis::log("Knudsen number Kn = λ/D (-)"),
    )
    .with_series(
        Series::line(format!("Kn = λ/D, λ = {} µm", sig(lambda_um, 2)), points).with_color(0),
    )
    .with_marker(
        Marker::vband(
            lambda_um / SLIP_KNUDSEN_LIMIT,
            lambda_um / CONTINUUM_KNUDSEN_LIMIT,
            format!(
                "slip regime: D = {}-{} µm (no-slip walls fail)",
                sig(lambda_um / SLIP_KNUDSEN_LIMIT, 2),
                sig(lambda_um / CONTINUUM_KNUDSEN_LIMIT, 2)
            ),
        )
        .with_color(4),
    )
    .with_marker(
        Marker::hline(
            CONTINUUM_KNUDSEN_LIMIT,
            "Kn = 0.01: continuum / slip (Navier-Stokes valid below)",
        )
        .with_color(2),
    )
    .with_marker(Marker::hline(SLIP_KNUDSEN_LIMIT, "Kn = 0.1: slip / transition").with_color(1))
    .with_marker(
        Marker::hline(
            TRANSITION_KNUDSEN_LIMIT,
            "Kn = 3: transition / free-molecular",
        )
        .with_color(3),
    )
    .with_marker(Marker::vline(
        d.max_orifice_diameter / UM,
        format!(
            "flight-scale limit {}ν/v* = {} µm",
            sig(spec.max_orifice_diameter_wall_units, 2),
            sig(d.max_orifice_diameter / UM, 3)
        ),
    ));
    for (i, m) in spec.marked_orifices.iter().enumerate() {
        let k = knudsen_number(gas, m.diameter_um * UM).map_err(|e| ctx.model_error(e))?;
        panel = panel.with_marker(
            Marker::point(
                m.diameter_um,
                k,
                format!(
                    "{}: D = {} µm, Kn = {}",
                    m.label,
                    sig(m.diameter_um, 3),
                    sig(k, 2)
                ),
            )
            .with_color([6, 5, 1][i % 3]),
        );
    }
    Ok(Figure::single(
        f.id.clone(),
        "Orifice rarefaction: Knudsen number vs diameter (Eq. 6)",
        panel,
    ))
}

fn scaling_figure(
    ctx: &Context<'_>,
    spec: &DemandsSpec,
    friction_velocities: Vec<f64>,
    continuum_diameter: f64,
) -> Result<Figure, StudyError> {
    let f = &ctx.experiment.file;
    let rules = targeting(spec);
    let all = friction_velocities
        .iter()
        .map(|&v| {
            let flight = FlightConditions {
                friction_velocity: v,
                ..flight_conditions(spec)
            };
            demands(&flight, &rules).map(|d| (v, d))
        })
        .collect::<Result<Vec<(f64, Demands)>, _>>()
        .map_err(|e| ctx.model_error(e))?;
    let series = |name: &str, pick: fn(&Demands) -> f64, scale: f64, color: usize| {
        Series::line(name, all.iter().map(|(v, d)| [*v, pick(d) / scale])).with_color(color)
    };
    let flight_v = spec.friction_velocity;
    let flight_marker = || {
        Marker::vline(
            flight_v,
            format!("flight scale v* = {} m/s", sig(flight_v, 3)),
        )
    };
    let lengths = Panel::new(
        "a) length scales",
        Axis::log("friction velocity v* (m/s)"),
        // Headroom above the data keeps the legend off the curves.
        Axis::log("length (µm)").with_range(0.3, 1e7),
    )
    .with_series(series("streak length", |d| d.streak_length, UM, 3))
    .with_series(series("streak spacing", |d| d.streak_spacing, UM, 0))
    .with_series(series(
        "largest orifice diameter",
        |d| d.max_orifice_diameter,
        UM,
        1,
    ))
    .with_series(series("wall unit ν/v*", |d| d.wall_unit, UM, 2))
    .with_marker(
        Marker::hline(
            continuum_diameter / UM,
            format!(
                "smallest continuum orifice (Kn = 0.01): {} µm",
                sig(continuum_diameter / UM, 2)
            ),
        )
        .with_color(4),
    )
    .with_marker(flight_marker());
    let times = Panel::new(
        "b) time scales",
        Axis::log("friction velocity v* (m/s)"),
        Axis::log("time (µs)"),
    )
    .with_series(series(
        "time between firings of one device",
        |d| 1.0 / d.actuations_per_second_per_device,
        US,
        3,
    ))
    .with_series(series(
        "burst period 2π/ω (f+ = 0.04 read as angular)",
        |d| d.burst_period,
        US,
        0,
    ))
    .with_series(series(
        "burst period 1/f (f+ = 0.04 read as cyclic)",
        |d| d.burst_period_cyclic_reading,
        US,
        1,
    ))
    .with_series(series("wall time unit ν/v*²", |d| d.wall_time_unit, US, 2))
    .with_marker(flight_marker());
    Ok(Figure::grid(
        format!("{}_scaling", f.id),
        format!(
            "Demands of targeted control vs friction velocity (ν = {} mm²/s)",
            sig(spec.kinematic_viscosity_mm2_per_s, 3)
        ),
        (1, 2),
        vec![lengths, times],
    ))
}

fn report(
    ctx: &Context<'_>,
    spec: &DemandsSpec,
    d: &Demands,
    kn_max_orifice: f64,
    kn_10um: f64,
    continuum_diameter: f64,
    regime: FlowRegime,
) -> String {
    let f = &ctx.experiment.file;
    let mut r = String::new();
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
    let _ = writeln!(
        r,
        "**How the paper's rounded statements are compared.** Each reference is an interval [paper − tolerance, \
         paper + tolerance] that encodes how the paper words or rounds the number:\n"
    );
    let _ = writeln!(
        r,
        "| result | accepted interval | the paper's words |\n|---|---|---|"
    );
    for reference in &f.references {
        let _ = writeln!(
            r,
            "| `{}` | [{}, {}] | {} |",
            reference.id,
            sig_g(reference.paper - reference.tolerance),
            sig_g(reference.paper + reference.tolerance),
            reference.note
        );
    }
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
    r
}

/// Compact formatting of a number of any magnitude.
fn sig_g(x: f64) -> String {
    if x != 0.0 && (x.abs() >= 1e5 || x.abs() < 1e-3) {
        format!("{x:.4e}")
    } else {
        sig(x, 4)
    }
}
