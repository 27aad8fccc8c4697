//! Metrics of one converged drive cycle of a synthetic jet, from its time series.
//!
//! Pure functions of plain data: the times tᵢ and jet velocities Ūᵢ of one cycle
//! (optionally the velocity profile u(r, tᵢ) across the orifice), the orifice
//! diameter D, the gas's ν and ρ, and the drive frequency f (ω = 2πf). The series is
//! taken as piecewise linear between samples; time averages are over its span, which
//! must be one period (to [`SPAN_TOLERANCE`]). [`last_cycle`] cuts that period from
//! a longer run and [`settled`] says whether the run had reached the periodic state,
//! with the criterion of [`crate::analysis::periodic`].
//!
//! Definitions (what [`CycleMetrics`] reports):
//! * peak Ū = max Ūᵢ, trough = min Ūᵢ; RMS Ū = √(⟨Ū²⟩), ⟨·⟩ = (1/T)∫·dt (trapezoid
//!   rule, spectrally accurate for a periodic series sampled over a whole period).
//! * momentum flux per unit area J = ρ⟨u²⟩, ⟨·⟩ over the cycle and the orifice area:
//!   from the profile when it is given ((2/R²)∫u²r dr at each time), otherwise ρ⟨Ū²⟩,
//!   the slug-flow value (a Poiseuille profile carries 4/3 of it). Ejection and
//!   ingestion both count; the total flux through the orifice is J·πD²/4.
//! * stroke length L₀ = ∫ Ū dt over the outflow part of the cycle (Ū > 0, zero
//!   crossings interpolated), the fluid slug's length (Smith & Glezer, "The formation
//!   and evolution of synthetic jets", Phys. Fluids 10, 2281, 1998).
//! * stroke velocity U₀ = L₀/T = L₀f; Reynolds number Re = U₀D/ν; Stokes number
//!   S = √(ωD²/ν); stroke ratio L₀/D.
//! * jet formation (Holman, Utturkar, Mittal, Smith & Cattafesta, "Formation
//!   criterion for synthetic jets", AIAA J. 43(10), 2110–2116, 2005): a jet forms —
//!   a time-averaged outward velocity on the axis, the vortex ring escaping — when
//!   1/Sr = Re/S² > K, with K ≈ 0.16 for an axisymmetric orifice (≈ 1 for a 2-D slot),
//!   Re and S as above with the orifice diameter. Re/S² = U₀/(ωD) = L₀/(2πD), so the
//!   criterion is L₀/D > 2πK ≈ 1.0.
//!
//! For a pure sine Ū = U sin ωt: peak U, RMS U/√2, L₀ = U/(πf), U₀ = U/π,
//! J = ρU²/2 without a profile (the unit tests check each).

use crate::analysis::periodic::PeakSettling;
use crate::model::orifice::cross_section_mean;
use std::f64::consts::PI;
use thiserror::Error;

/// Holman et al.'s (2005) formation constant K for an axisymmetric orifice.
pub const AXISYMMETRIC_FORMATION_CONSTANT: f64 = 0.16;

/// How far the series' span may differ from the drive period, relative.
pub const SPAN_TOLERANCE: f64 = 1e-2;

/// The velocity profile across the orifice at each time of the series.
#[derive(Debug, Clone, Copy)]
pub struct ProfileSeries<'a> {
    /// Radii from the axis (0) to the wall (R = D/2), uniform, m.
    pub radii: &'a [f64],
    /// u(r, tᵢ) at those radii, one vector per time, m/s.
    pub velocity: &'a [Vec<f64>],
}

/// One cycle's data and the constants the metrics need.
#[derive(Debug, Clone, Copy)]
pub struct CycleInput<'a> {
    /// Times, s, strictly increasing, spanning one period.
    pub times: &'a [f64],
    /// Jet velocity Ū at those times, m/s (positive out of the orifice).
    pub jet_velocity: &'a [f64],
    /// Optional profile u(r, t) for the momentum flux.
    pub profile: Option<ProfileSeries<'a>>,
    /// Orifice diameter D, m.
    pub orifice_diameter: f64,
    /// Kinematic viscosity ν of the gas, m²/s.
    pub kinematic_viscosity: f64,
    /// Density ρ of the jet (ambient), kg/m³.
    pub density: f64,
    /// Drive frequency f, Hz.
    pub frequency: f64,
}

/// Where the momentum flux came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MomentumFluxFrom {
    /// ρ⟨u²⟩ over the given profile.
    Profile,
    /// ρ⟨Ū²⟩: the profile taken as flat.
    MeanVelocity,
}

/// The metrics of one cycle (definitions in the module docs).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CycleMetrics {
    /// Period T = 1/f, s.
    pub period: f64,
    /// Largest Ū, m/s.
    pub peak_velocity: f64,
    /// Smallest Ū (negative: ingestion), m/s.
    pub min_velocity: f64,
    /// √⟨Ū²⟩, m/s.
    pub rms_velocity: f64,
    /// J = ρ⟨u²⟩, Pa (N/m²).
    pub momentum_flux_per_area: f64,
    /// J·πD²/4, N.
    pub momentum_flux: f64,
    /// Whether J used the profile or Ū.
    pub momentum_flux_from: MomentumFluxFrom,
    /// L₀ = ∫_{Ū>0} Ū dt, m.
    pub stroke_length: f64,
    /// U₀ = L₀ f, m/s.
    pub stroke_velocity: f64,
    /// Re = U₀D/ν.
    pub reynolds: f64,
    /// S = √(ωD²/ν).
    pub stokes: f64,
    /// L₀/D.
    pub stroke_ratio: f64,
    /// 1/Sr = Re/S².
    pub inverse_strouhal: f64,
    /// K of the criterion.
    pub formation_constant: f64,
    /// 1/Sr > K: Holman et al.'s jet forms.
    pub jet_forms: bool,
}

/// Why a series cannot be measured.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CycleError {
    /// Fewer than two samples.
    #[error("a cycle needs at least 2 samples, got {0}")]
    TooShort(usize),
    /// Two series of different lengths.
    #[error("{what} has {found} entries, expected {expected}")]
    LengthMismatch {
        /// Which series.
        what: &'static str,
        /// Its length.
        found: usize,
        /// The length of the times.
        expected: usize,
    },
    /// A time not after its predecessor.
    #[error("time {time} s at sample {index} is not after {previous} s")]
    NonMonotonic {
        /// Sample index.
        index: usize,
        /// Its time.
        time: f64,
        /// The previous time.
        previous: f64,
    },
    /// A NaN or infinite value.
    #[error("{what} at sample {index} is not finite")]
    NonFinite {
        /// Which series.
        what: &'static str,
        /// Sample index.
        index: usize,
    },
    /// A constant out of range.
    #[error("{name} = {value:e}: must be finite and > 0")]
    Parameter {
        /// The constant.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The series does not span one period.
    #[error("the series spans {span:e} s, the drive period is {period:e} s (must agree to 1 %)")]
    Span {
        /// t_last − t_first, s.
        span: f64,
        /// 1/f, s.
        period: f64,
    },
}

/// Checks times strictly increasing and finite, and `values` of the same length and finite.
fn check_series(times: &[f64], values: &[f64], what: &'static str) -> Result<(), CycleError> {
    if times.len() < 2 {
        return Err(CycleError::TooShort(times.len()));
    }
    if values.len() != times.len() {
        return Err(CycleError::LengthMismatch {
            what,
            found: values.len(),
            expected: times.len(),
        });
    }
    for (i, (&t, &v)) in times.iter().zip(values).enumerate() {
        if !t.is_finite() {
            return Err(CycleError::NonFinite {
                what: "time",
                index: i,
            });
        }
        if !v.is_finite() {
            return Err(CycleError::NonFinite { what, index: i });
        }
        if i > 0 && t <= times[i - 1] {
            return Err(CycleError::NonMonotonic {
                index: i,
                time: t,
                previous: times[i - 1],
            });
        }
    }
    Ok(())
}

fn positive(name: &'static str, value: f64) -> Result<f64, CycleError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(CycleError::Parameter { name, value })
    }
}

/// ∫ y dt by the trapezoid rule.
fn trapezoid(times: &[f64], y: impl Fn(usize) -> f64) -> f64 {
    (1..times.len())
        .map(|i| 0.5 * (times[i] - times[i - 1]) * (y(i - 1) + y(i)))
        .sum()
}

/// ∫ max(u, 0) dt of the piecewise-linear u, zero crossings interpolated.
pub fn outflow_integral(times: &[f64], u: &[f64]) -> f64 {
    let mut total = 0.0;
    for i in 1..times.len().min(u.len()) {
        let (h, a, b) = (times[i] - times[i - 1], u[i - 1], u[i]);
        total += if a >= 0.0 && b >= 0.0 {
            0.5 * h * (a + b)
        } else if a > 0.0 {
            // Positive triangle before the crossing at a fraction a/(a − b) of the step.
            0.5 * h * a * a / (a - b)
        } else if b > 0.0 {
            0.5 * h * b * b / (b - a)
        } else {
            0.0
        };
    }
    total
}

/// The metrics of one cycle (see the module docs for every definition).
pub fn cycle_metrics(input: &CycleInput) -> Result<CycleMetrics, CycleError> {
    let (t, u) = (input.times, input.jet_velocity);
    check_series(t, u, "jet velocity")?;
    let d = positive("orifice_diameter", input.orifice_diameter)?;
    let nu = positive("kinematic_viscosity", input.kinematic_viscosity)?;
    let rho = positive("density", input.density)?;
    let f = positive("frequency", input.frequency)?;
    let (period, span) = (1.0 / f, t[t.len() - 1] - t[0]);
    if (span * f - 1.0).abs() > SPAN_TOLERANCE {
        return Err(CycleError::Span { span, period });
    }
    let mean_square = trapezoid(t, |i| u[i] * u[i]) / span;
    let (momentum_mean_square, from) = match input.profile {
        Some(p) => (profile_mean_square(t, &p)?, MomentumFluxFrom::Profile),
        None => (mean_square, MomentumFluxFrom::MeanVelocity),
    };
    let stroke_length = outflow_integral(t, u);
    let stroke_velocity = stroke_length * f;
    let omega = 2.0 * PI * f;
    let reynolds = stroke_velocity * d / nu;
    let stokes = (omega * d * d / nu).sqrt();
    let inverse_strouhal = reynolds / (stokes * stokes);
    let momentum_flux_per_area = rho * momentum_mean_square;
    Ok(CycleMetrics {
        period,
        peak_velocity: u.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        min_velocity: u.iter().copied().fold(f64::INFINITY, f64::min),
        rms_velocity: mean_square.sqrt(),
        momentum_flux_per_area,
        momentum_flux: momentum_flux_per_area * PI * d * d / 4.0,
        momentum_flux_from: from,
        stroke_length,
        stroke_velocity,
        reynolds,
        stokes,
        stroke_ratio: stroke_length / d,
        inverse_strouhal,
        formation_constant: AXISYMMETRIC_FORMATION_CONSTANT,
        jet_forms: inverse_strouhal > AXISYMMETRIC_FORMATION_CONSTANT,
    })
}

/// ⟨u²⟩ over the cycle and the cross-section.
fn profile_mean_square(times: &[f64], profile: &ProfileSeries) -> Result<f64, CycleError> {
    if profile.velocity.len() != times.len() {
        return Err(CycleError::LengthMismatch {
            what: "velocity profiles",
            found: profile.velocity.len(),
            expected: times.len(),
        });
    }
    let mut area_means = Vec::with_capacity(times.len());
    for (i, u) in profile.velocity.iter().enumerate() {
        if u.len() != profile.radii.len() {
            return Err(CycleError::LengthMismatch {
                what: "a velocity profile",
                found: u.len(),
                expected: profile.radii.len(),
            });
        }
        let squares: Vec<f64> = u.iter().map(|v| v * v).collect();
        let mean = cross_section_mean(profile.radii, &squares);
        if !mean.is_finite() {
            return Err(CycleError::NonFinite {
                what: "velocity profile",
                index: i,
            });
        }
        area_means.push(mean);
    }
    let span = times[times.len() - 1] - times[0];
    Ok(trapezoid(times, |i| area_means[i]) / span)
}

/// Index range of the last whole period of a series ending at its last time: from the
/// last sample at or before t_last − 1/f. None if the series is shorter than a period.
pub fn last_cycle(times: &[f64], frequency: f64) -> Option<std::ops::Range<usize>> {
    let end = *times.last()?;
    let start_time = end - 1.0 / frequency;
    if times[0] > start_time {
        return None;
    }
    let start = times.partition_point(|&t| t <= start_time) - 1;
    Some(start..times.len())
}

/// Whether a recorded series had reached the periodic state: its per-period peaks
/// (periods counted from the first sample) settle by [`PeakSettling`]'s criterion.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Settled {
    /// Whole periods in the series.
    pub periods: usize,
    /// Whether the criterion was met within them.
    pub converged: bool,
}

/// Applies the periodic-steady-state criterion to the per-period peaks of `values`.
pub fn settled(times: &[f64], values: &[f64], frequency: f64, tolerance: f64) -> Settled {
    let (Some(&t0), true) = (times.first(), values.len() == times.len()) else {
        return Settled {
            periods: 0,
            converged: false,
        };
    };
    let period = 1.0 / frequency;
    let mut criterion = PeakSettling::new(tolerance);
    let (mut periods, mut converged, mut peak) = (0, false, f64::NEG_INFINITY);
    for (&t, &v) in times.iter().zip(values) {
        // A period ends at the first sample at or after t0 + (k+1)T.
        if t - t0 >= (periods + 1) as f64 * period * (1.0 - 1e-12) {
            periods += 1;
            peak = peak.max(v);
            converged = criterion.push(peak) || converged;
            peak = f64::NEG_INFINITY;
            continue;
        }
        peak = peak.max(v);
    }
    Settled { periods, converged }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One period of U sin(2πft) at n + 1 samples (both ends).
    fn sine(amplitude: f64, frequency: f64, n: usize) -> (Vec<f64>, Vec<f64>) {
        let period = 1.0 / frequency;
        let t: Vec<f64> = (0..=n).map(|i| i as f64 * period / n as f64).collect();
        let u = t
            .iter()
            .map(|t| amplitude * (2.0 * PI * frequency * t).sin())
            .collect();
        (t, u)
    }

    fn input<'a>(t: &'a [f64], u: &'a [f64], frequency: f64) -> CycleInput<'a> {
        CycleInput {
            times: t,
            jet_velocity: u,
            profile: None,
            orifice_diameter: 1e-3,
            kinematic_viscosity: 15e-6,
            density: 1.225,
            frequency,
        }
    }

    #[test]
    fn pure_sine_gives_the_hand_computed_values() {
        let (amp, f) = (20.0, 1000.0);
        let (t, u) = sine(amp, f, 2000);
        let m = cycle_metrics(&input(&t, &u, f)).unwrap();
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
        assert!(rel(m.peak_velocity, amp) < 1e-12);
        assert!(rel(m.min_velocity, -amp) < 1e-12);
        // Trapezoid rule on a whole period of a trigonometric polynomial: exact.
        assert!(
            rel(m.rms_velocity, amp / 2f64.sqrt()) < 1e-13,
            "{}",
            m.rms_velocity
        );
        assert!(rel(m.momentum_flux_per_area, 1.225 * amp * amp / 2.0) < 1e-13);
        assert_eq!(m.momentum_flux_from, MomentumFluxFrom::MeanVelocity);
        let l0 = amp / (PI * f);
        assert!(
            rel(m.stroke_length, l0) < 1e-6,
            "{} vs {l0}",
            m.stroke_length
        );
        assert!(rel(m.stroke_velocity, amp / PI) < 1e-6);
        assert!(rel(m.reynolds, amp / PI * 1e-3 / 15e-6) < 1e-6);
        assert!(rel(m.stokes, (2.0 * PI * f * 1e-6 / 15e-6).sqrt()) < 1e-14);
        assert!(rel(m.inverse_strouhal, l0 / (2.0 * PI * 1e-3)) < 1e-6);
        assert!(rel(m.stroke_ratio, l0 / 1e-3) < 1e-6);
        // L₀/D = 6.37 > 2πK: a jet forms; at a tenth of the amplitude (L₀/D = 0.64) not.
        assert!(m.jet_forms);
        let weak: Vec<f64> = u.iter().map(|v| v / 10.0).collect();
        assert!(!cycle_metrics(&input(&t, &weak, f)).unwrap().jet_forms);
    }

    #[test]
    fn stroke_length_converges_at_second_order() {
        // Sample phases that put no sample on the zero crossings.
        let (amp, f) = (1.0, 50.0);
        let mut errors = vec![];
        for n in [25, 50, 100, 200] {
            let period = 1.0 / f;
            let t: Vec<f64> = (0..=n).map(|i| i as f64 * period / n as f64).collect();
            let u: Vec<f64> = t
                .iter()
                .map(|t| amp * (2.0 * PI * f * t + 0.3).sin())
                .collect();
            errors.push((outflow_integral(&t, &u) - amp / (PI * f)).abs() * PI * f / amp);
        }
        let orders: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
        println!("stroke length: relative errors {errors:?}, orders {orders:.3?}");
        assert!(
            orders.iter().all(|o| (1.8..2.3).contains(o)),
            "{errors:?} {orders:?}"
        );
    }

    #[test]
    fn poiseuille_profile_carries_four_thirds_the_slug_momentum() {
        let (amp, f) = (10.0, 500.0);
        let (t, u) = sine(amp, f, 400);
        let radii: Vec<f64> = (0..=20).map(|j| j as f64 * 0.5e-3 / 20.0).collect();
        // u(r, t) = 2Ū(t)(1 − r²/R²): mean Ū, mean square (4/3)Ū².
        let velocity: Vec<Vec<f64>> = u
            .iter()
            .map(|ub| {
                radii
                    .iter()
                    .map(|r| 2.0 * ub * (1.0 - (r / 0.5e-3).powi(2)))
                    .collect()
            })
            .collect();
        let mut with = input(&t, &u, f);
        with.profile = Some(ProfileSeries {
            radii: &radii,
            velocity: &velocity,
        });
        let slug = cycle_metrics(&input(&t, &u, f)).unwrap();
        let m = cycle_metrics(&with).unwrap();
        assert_eq!(m.momentum_flux_from, MomentumFluxFrom::Profile);
        // Simpson on u²r (a degree-5 polynomial) is not exact: error ~1e-5 at 20 intervals.
        let ratio = m.momentum_flux_per_area / slug.momentum_flux_per_area;
        println!("Poiseuille/slug momentum flux {ratio:.8} (exact 4/3)");
        assert!((ratio - 4.0 / 3.0).abs() < 1e-4, "{ratio}");
        assert!((m.momentum_flux - m.momentum_flux_per_area * PI * 1e-6 / 4.0).abs() < 1e-15);
    }

    #[test]
    fn bad_series_are_errors() {
        let (t, u) = sine(1.0, 100.0, 10);
        assert_eq!(
            cycle_metrics(&input(&t[..1], &u[..1], 100.0)),
            Err(CycleError::TooShort(1))
        );
        assert!(matches!(
            cycle_metrics(&input(&t, &u[..5], 100.0)),
            Err(CycleError::LengthMismatch { .. })
        ));
        let mut back = t.clone();
        back[4] = back[3];
        assert!(matches!(
            cycle_metrics(&input(&back, &u, 100.0)),
            Err(CycleError::NonMonotonic { index: 4, .. })
        ));
        let mut nan = u.clone();
        nan[2] = f64::NAN;
        assert!(matches!(
            cycle_metrics(&input(&t, &nan, 100.0)),
            Err(CycleError::NonFinite { index: 2, .. })
        ));
        let e = cycle_metrics(&input(&t, &u, 50.0)).unwrap_err().to_string();
        assert!(e.contains("drive period"), "{e}");
        let mut zero = input(&t, &u, 100.0);
        zero.kinematic_viscosity = 0.0;
        assert!(
            cycle_metrics(&zero)
                .unwrap_err()
                .to_string()
                .contains("kinematic_viscosity")
        );
    }

    #[test]
    fn last_cycle_and_settling_of_a_decaying_transient() {
        let f = 100.0;
        let dt = 1e-4;
        let t: Vec<f64> = (0..=3000).map(|i| i as f64 * dt).collect();
        // A sine whose amplitude settles as 1 + e^{−t/τ}, τ = 0.02 s (two periods).
        let u: Vec<f64> = t
            .iter()
            .map(|t| (1.0 + (-t / 0.02).exp()) * (2.0 * PI * f * t).sin())
            .collect();
        let range = last_cycle(&t, f).unwrap();
        assert_eq!(range.end, t.len());
        let span = t[range.end - 1] - t[range.start];
        assert!(
            span >= 1.0 / f - 1e-12 && span < 1.0 / f + 1.5 * dt,
            "{range:?}"
        );
        let m = cycle_metrics(&input(&t[range.clone()], &u[range], f)).unwrap();
        assert!((m.peak_velocity - 1.0).abs() < 1e-6);
        let s = settled(&t, &u, f, 1e-4);
        assert_eq!(s.periods, 30);
        assert!(s.converged);
        // Two periods of it: not yet periodic.
        assert!(!settled(&t[..201], &u[..201], f, 1e-4).converged);
        assert_eq!(last_cycle(&t[..50], f), None);
    }
}
