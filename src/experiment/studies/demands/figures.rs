//! The demands figures: the rarefaction of an orifice against its diameter, and how
//! the demands relax as the friction velocity falls.

use super::DemandsResult;
use crate::demands::{
    CONTINUUM_KNUDSEN_LIMIT, Demands, SLIP_KNUDSEN_LIMIT, TRANSITION_KNUDSEN_LIMIT,
};
use crate::experiment::spec::{DemandsSpec, ExperimentFile};
use crate::experiment::studies::common::sig;
use crate::figure::{Axis, Figure, Marker, Panel, Series};

const UM: f64 = 1e-6;
const US: f64 = 1e-6;

/// The Knudsen-number figure, and the scaling figure when the file sweeps v*.
pub fn figures(f: &ExperimentFile, spec: &DemandsSpec, r: &DemandsResult) -> Vec<Figure> {
    let mut figures = vec![knudsen(f, spec, r)];
    if let Some(all) = &r.scaling {
        figures.push(scaling(f, spec, r, all));
    }
    figures
}

/// Kn against the orifice diameter, with the regimes, the flight-scale limit and the
/// marked orifices.
fn knudsen(f: &ExperimentFile, spec: &DemandsSpec, r: &DemandsResult) -> Figure {
    let d = &r.demands;
    let points = r.knudsen.clone();
    let lambda_um = r.mean_free_path / UM;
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
    for (i, (m, &k)) in spec
        .marked_orifices
        .iter()
        .zip(&r.marked_knudsen)
        .enumerate()
    {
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
    Figure::single(
        f.id.clone(),
        "Orifice rarefaction: Knudsen number vs diameter (Eq. 6)",
        panel,
    )
}

/// The length and time scales against the friction velocity, from flight down to a
/// wind tunnel's.
fn scaling(
    f: &ExperimentFile,
    spec: &DemandsSpec,
    r: &DemandsResult,
    all: &[(f64, Demands)],
) -> Figure {
    let continuum_diameter = r.continuum_diameter;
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
    Figure::grid(
        format!("{}_scaling", f.id),
        format!(
            "Demands of targeted control vs friction velocity (ν = {} mm²/s)",
            sig(spec.kinematic_viscosity_mm2_per_s, 3)
        ),
        (1, 2),
        vec![lengths, times],
    )
}
