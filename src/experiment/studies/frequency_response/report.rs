//! The frequency-response report: the runs, the settling time and its check, every
//! frequency of the two oscillators and of the coupled models, how the peaks relate to
//! the oscillators, and the paper's design precept; and the warnings.

use super::{FrequencyResponseResult, Peak};
use crate::experiment::spec::{ExperimentFile, FrequencyResponseSpec};
use crate::experiment::studies::common::sig;
use crate::experiment::studies::common::table::Table;
use crate::experiment::studies::common::text::{percent_from, signed};
use std::fmt::Write;

/// The Markdown section.
pub fn report(
    f: &ExperimentFile,
    spec: &FrequencyResponseSpec,
    d: &FrequencyResponseResult,
) -> String {
    let mut r = String::new();
    settling(f, spec, d, &mut r);
    frequencies(d, &mut r);
    peaks(f, d, &mut r);
    design_remark(d, &mut r);
    r
}

/// The warnings: the device's, and peaks that moved with a longer settling.
pub fn warnings(
    _: &ExperimentFile,
    spec: &FrequencyResponseSpec,
    d: &FrequencyResponseResult,
) -> Vec<String> {
    let mut warnings = d.device_warnings.clone();
    for (hz, is_jet, change) in &d.settle_changes {
        if *change > 1e-3 {
            warnings.push(format!(
                "the {} amplitude at {} Hz changed by {:.2e} when the settling time was multiplied by {}: raise settle_e_folds",
                if *is_jet { "jet" } else { "diaphragm" },
                sig(*hz, 5),
                change,
                spec.settle_check_factor
            ));
        }
    }
    warnings
}

/// The runs and the settling time, with its check.
fn settling(
    f: &ExperimentFile,
    spec: &FrequencyResponseSpec,
    d: &FrequencyResponseResult,
    r: &mut String,
) {
    let res = &d.resonator;
    let _ = writeln!(
        r,
        "The coupled {} (R_o = {} mm, l = {} mm, H = {} mm) driven by a {} V sine, N_d = {}, N_o = {}; each \
         frequency is a time-domain run from rest with Δt = 1/({}·max(f, {} Hz)) ({}–{} µs), measured over {} \
         drive periods by a least-squares fit of the fundamental.\n",
        d.device_name,
        sig(d.sizes.0 * 1e3, 3),
        sig(d.sizes.1 * 1e3, 3),
        sig(d.sizes.2 * 1e3, 3),
        sig(d.amplitude, 3),
        f.grid.diaphragm_nodes,
        f.grid.orifice_nodes,
        f.grid.steps_per_period,
        sig(d.plate.0.max(res.eq13_hz), 4),
        sig(d.dt_fast * 1e6, 3),
        sig(d.dt_slow * 1e6, 3),
        spec.periods
    );
    let _ = write!(
        r,
        "**Settling time.** Plate mode 1 ({} Hz, ζ = {}) decays at ζω_n = {} 1/s. The Helmholtz mode: Eq. 21's \
         λ = 3ν/R_o² = {} 1/s assumes a parabolic orifice profile, valid at small Womersley number; here \
         Wo = R_o√(ω/ν) = {} at Eq. 13's frequency, the profile is plug-like with thin Stokes layers, and the \
         exact linear resonator (Womersley profile, which the orifice solver reproduces) decays at ",
        sig(d.plate.0, 4),
        sig(d.plate.1, 3),
        sig(d.plate.2, 4),
        res.eq21
            .map_or("— (no oscillating root)".to_string(), |(_, l)| sig(l, 4)),
        sig(res.womersley, 3),
    );
    let _ = writeln!(
        r,
        "{} 1/s. The slowest of the two, {} 1/s, sets the settling: {} e-folds = {} ms (the transient falls by \
         e^-{}). Hybridised modes of coupled oscillators decay at rates between the uncoupled ones, so the slower \
         uncoupled rate should bound the settling from above.{}\n",
        res.exact.map_or(
            "— (root not found; Eq. 21's rate is used)".to_string(),
            |(_, l)| sig(l, 4)
        ),
        sig(d.plate.2.min(res.decay), 4),
        sig(spec.settle_e_folds, 3),
        sig(d.settle * 1e3, 3),
        sig(spec.settle_e_folds, 3),
        if d.settle_changes.is_empty() {
            String::new()
        } else {
            format!(
                " Check: re-running the peaks with {}× the settling changes the amplitudes by {}.",
                sig(spec.settle_check_factor, 2),
                d.settle_changes
                    .iter()
                    .map(|(hz, jet, c)| format!(
                        "{:.1e} ({} at {} Hz)",
                        c,
                        if *jet { "jet" } else { "diaphragm" },
                        sig(*hz, 5)
                    ))
                    .collect::<Vec<_>>()
                    .join(" and ")
            )
        }
    );
}

/// Every frequency of the two oscillators and of the coupled models.
fn frequencies(d: &FrequencyResponseResult, r: &mut String) {
    let res = &d.resonator;
    let peaks = &d.linear_peaks;
    let hz = |p: Option<Peak>| p.map(|p| p.frequency);
    let mut rows: Vec<(String, Option<f64>)> = [
        (
            "plate mode 1, undamped eigenfrequency (uncoupled)",
            Some(d.plate.0),
        ),
        (
            "plate in vacuum: volume-velocity peak (uncoupled)",
            hz(peaks.vacuum_diaphragm),
        ),
        (
            "plate with the orifice closed (cavity as a spring), f_n√(1+γ)",
            Some(d.lumped.closed_cavity_hz),
        ),
        ("plate mode 2 (uncoupled)", d.mode2_hz),
        ("Helmholtz, Eq. 13 (inviscid plug flow)", Some(res.eq13_hz)),
        (
            "Helmholtz, Eq. 21 (parabolic profile, damped)",
            res.eq21.map(|(hz, _)| hz),
        ),
        (
            "exact linear resonator, damped frequency (uncoupled)",
            res.exact.map(|(hz, _)| hz),
        ),
        (
            "resonator alone: jet/volume-velocity gain peak (uncoupled)",
            hz(peaks.gain),
        ),
        (
            "lumped two-oscillator estimate, lower mode",
            Some(d.lumped.lower),
        ),
        (
            "lumped two-oscillator estimate, upper mode",
            Some(d.lumped.upper),
        ),
        ("one-way (no back-reaction): jet peak", hz(peaks.oneway_jet)),
        ("linearised coupled model: jet peak", hz(peaks.jet)),
        (
            "linearised coupled model: diaphragm volume-velocity peak",
            hz(peaks.diaphragm),
        ),
        (
            "**time domain: jet peak** (largest)",
            Some(d.main_peak.frequency),
        ),
    ]
    .into_iter()
    .map(|(name, hz)| (name.to_string(), hz))
    .collect();
    for p in &d.further_jet_peaks {
        let name = format!(
            "time domain: further jet maximum, sweep point ({} m/s)",
            sig(p.value, 3)
        );
        rows.push((name, Some(p.frequency)));
    }
    rows.push((
        "**time domain: diaphragm volume-velocity peak**".to_string(),
        hz(d.diaphragm_peak),
    ));
    let mut table = Table::new(["frequency", "Hz"]);
    for (name, hz) in rows {
        if let Some(hz) = hz {
            table.row([name, sig(hz, 5)]);
        }
    }
    r.push_str(&table.to_string());
}

/// Which coupled mode each peak is, and what the back-reaction and the nonlinearity do.
fn peaks(f: &ExperimentFile, d: &FrequencyResponseResult, r: &mut String) {
    let res = &d.resonator;
    let main = d.main_peak;
    // Which coupled mode the jet peak is, and which oscillator lies lower uncoupled.
    let log_distance = |a: f64, b: f64| (a / b).ln().abs();
    let jet_is_lower =
        log_distance(main.frequency, d.lumped.lower) < log_distance(main.frequency, d.lumped.upper);
    let resonator_below = res.eq13_hz < d.plate.0;
    let lower_upper = |lower: bool| if lower { "lower" } else { "upper" };
    let res_hz = res.exact.map_or(res.eq13_hz, |(hz, _)| hz);
    let _ = writeln!(
        r,
        "\n**How the peaks relate to the two oscillators.** The diaphragm and the resonator share the cavity's \
         air spring. The plate's mode-1 volume compliance is γ = {} of the cavity's isothermal compliance V₀/P_a, \
         so the coupling is strong: two oscillators on a common spring repel, the lower coupled mode falling \
         below both uncoupled frequencies and the upper one rising above both (lumped estimate: {} and {} Hz \
         from {} and {} Hz). The jet peak at {} Hz is the {} mode: {} ({} Hz) from the exact \
         resonator, {} from Eq. 13 and {} from Eq. 21.",
        sig(d.lumped.gamma, 3),
        sig(d.lumped.lower, 4),
        sig(d.lumped.upper, 4),
        sig(res.eq13_hz.min(d.plate.0), 4),
        sig(res.eq13_hz.max(d.plate.0), 4),
        sig(main.frequency, 4),
        match (jet_is_lower, resonator_below) {
            (true, true) | (false, false) =>
                format!("{}, Helmholtz-like", lower_upper(jet_is_lower)),
            _ => format!("{}, plate-like", lower_upper(jet_is_lower)),
        },
        percent_from(main.frequency, res_hz),
        signed(main.frequency - res_hz, 3),
        percent_from(main.frequency, res.eq13_hz),
        res.eq21
            .map_or("—".into(), |(hz, _)| percent_from(main.frequency, hz)),
    );
    plate_like_peak(d, r);
    coupling_and_nonlinearity(f, d, r);
}

/// Where the plate-like coupled mode shows, and whether the jet has a peak there.
fn plate_like_peak(d: &FrequencyResponseResult, r: &mut String) {
    let resonator_below = d.resonator.eq13_hz < d.plate.0;
    if let Some(p) = d.diaphragm_peak {
        let _ = write!(
            r,
            " The {} mode shows as the peak of the diaphragm's volume velocity at {} Hz, {} ({} Hz) \
             from the plate's eigenfrequency",
            if resonator_below {
                "upper, plate-like"
            } else {
                "lower, plate-like"
            },
            sig(p.frequency, 4),
            percent_from(p.frequency, d.plate.0),
            signed(p.frequency - d.plate.0, 3),
        );
        let upper_in_jet = d
            .further_jet_peaks
            .iter()
            .chain([&d.main_peak])
            .any(|j| (j.frequency - p.frequency).abs() < 0.1 * p.frequency);
        if upper_in_jet {
            let _ = write!(r, "; the jet has a peak there too.");
        } else if !resonator_below {
            let _ = write!(r, "; in the jet it is only a shoulder.");
        } else {
            let _ = write!(
                r,
                "; in the jet it is only a shoulder, because above the resonator's frequency the orifice slug can no \
                 longer follow (the resonator's gain falls roughly as (f_H/f)²) and the plate's damping (ζ = {}) \
                 broadens it.",
                sig(d.plate.1, 3)
            );
        }
    }
}

/// What the back-reaction and the orifice's nonlinearity do to the jet peak, and the
/// further maxima.
fn coupling_and_nonlinearity(f: &ExperimentFile, d: &FrequencyResponseResult, r: &mut String) {
    let main = d.main_peak;
    if let (Some(ow), Some(lj)) = (d.linear_peaks.oneway_jet, d.linear_peaks.jet) {
        let _ = write!(
            r,
            " Without the back-reaction (the vacuum plate driving the resonator) the jet would peak at {} Hz with {} \
             m/s instead of {} Hz with {} m/s: the cavity pressure pushes the diaphragm back near the Helmholtz \
             frequency and is what shifts and flattens the peak.",
            sig(ow.frequency, 4),
            sig(ow.value, 3),
            sig(lj.frequency, 4),
            sig(lj.value, 3),
        );
    }
    if let Some(lj) = d.linear_peaks.jet {
        let _ = write!(
            r,
            " The time-domain jet peak sits {} in frequency from the linearised model's ({} vs {} m/s). At the \
             peak frequency the time-domain amplitude is {} of the linearised one at the file's drive and {} at a \
             tenth of it: the difference is mostly the orifice's nonlinear (compressibility) terms, and what \
             remains at small amplitude is the N_o = {} radial grid and the time step.",
            percent_from(main.frequency, lj.frequency),
            sig(main.value, 3),
            sig(lj.value, 3),
            sig(d.linearity[0], 4),
            sig(d.linearity[1], 4),
            f.grid.orifice_nodes,
        );
    }
    let further: Vec<String> = d
        .further_jet_peaks
        .iter()
        .map(|p| format!("{} Hz ({} m/s)", sig(p.frequency, 4), sig(p.value, 2)))
        .collect();
    if !further.is_empty() {
        let _ = write!(
            r,
            " Further jet maxima (at sweep points, not refined): {}{}.",
            further.join(", "),
            d.mode2_hz
                .map(|m| format!(" (plate mode 2 is at {} Hz)", sig(m, 4)))
                .unwrap_or_default()
        );
    }
}

/// The paper's precept, a diaphragm frequency equal to the Helmholtz frequency.
fn design_remark(d: &FrequencyResponseResult, r: &mut String) {
    let res = &d.resonator;
    let main = d.main_peak;
    let resonator_below = res.eq13_hz < d.plate.0;
    let _ = writeln!(
        r,
        "\n\n**Design remark.** The paper's precept — make the diaphragm's frequency equal to the Helmholtz \
         frequency — would, by Eq. 13, need R_o = {} mm for this cavity (Crook et al. measured the best orifice at \
         0.5 ± 0.05 mm). At this device's R_o = {} mm Eq. 13 puts the resonator {} % {} the plate, and the \
         coupling moves the jet peak to {} Hz.",
        sig(d.lumped.matching_radius * 1e3, 3),
        sig(d.sizes.0 * 1e3, 3),
        sig(100.0 * (d.plate.0 - res.eq13_hz).abs() / d.plate.0, 3),
        if resonator_below { "below" } else { "above" },
        sig(main.frequency, 4),
    );
}
