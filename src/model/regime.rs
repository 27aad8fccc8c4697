//! Where the model's assumptions weaken for one device under one drive — computed
//! in one place, so every study reports the same warnings with the same thresholds.
//!
//! * the device's own checks ([`Device::warnings`]): Knudsen number λ/(2R_o) (no-slip
//!   walls: slip regime > 0.01, transition > 0.1; a Maxwell-slip orifice,
//!   [`crate::model::orifice::slip`], models the slip regime, so it warns only above
//!   [`MAX_SLIP_KNUDSEN`](crate::model::orifice::slip::MAX_SLIP_KNUDSEN) = 0.1), orifice
//!   area vs cavity cap, l/R_o for fully developed flow;
//! * the time step against the periods it must resolve: plate mode 1 (from the banded
//!   subspace iteration, cheap on any grid), the Helmholtz period (Eq. 13) when the gas
//!   is simulated, and the drive period of a sine;
//! * linear plate theory: the centre deflection of a static solve at the drive
//!   amplitude against the plate's thickness there, and for a sine drive the same
//!   times mode 1's resonant amplification 1/(2ζ);
//! * the cavity's thermal process ([`crate::model::cavity::thermal_regime`]) when the gas
//!   is simulated: its thermal diffusion time against the shortest of the drive period
//!   (when known) and the Helmholtz period (Eq. 13). The paper's isothermal cavities are
//!   flagged: the Crook cavity's diffusion time is ~70 drive periods.
//!
//! Warnings never stop a run: they are printed and written into REPORT.md.

use crate::model::cavity::{CavityProcess, thermal_regime};
use crate::model::device::{Device, Warning};
use crate::model::modal::Mode;
use crate::model::modal::fundamental_mode;
use crate::model::plate::Plate;
use crate::theory;

/// Fewest time steps per period before Δt counts as too coarse. Crank–Nicolson is
/// stable at any Δt, but its phase error is ≈ (ωΔt)²/12 of the frequency: 0.8 % at
/// 20 steps per period, the most a reproduced frequency should lose to the step.
pub const MIN_STEPS_PER_PERIOD: f64 = 20.0;

/// Largest centre deflection / thickness for linear (Kirchhoff) plate theory. Membrane
/// stiffening of a clamped plate grows as 1 + 0.488 (w/t)² (Timoshenko &
/// Woinowsky-Krieger, §97), i.e. 4 % stiffer at w/t = 0.3.
pub const MAX_DEFLECTION_RATIO: f64 = 0.3;

/// What the device is run with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conditions {
    /// Drive voltage amplitude, V.
    pub voltage: f64,
    /// Frequency of a sine drive, Hz (`None` for a step or a frequency resolved later).
    pub drive_frequency_hz: Option<f64>,
    /// Whether the drive is a sine (resonant amplification possible).
    pub sine: bool,
    /// Time step, s (`None` when the study derives it from the periods itself).
    pub dt: Option<f64>,
    /// Plate grid nodes.
    pub diaphragm_nodes: usize,
    /// Whether the cavity gas and orifice are simulated (not a plate-only study).
    pub gas: bool,
    /// The cavity gas's process, judged against the cavity's thermal diffusion time.
    pub cavity_process: CavityProcess,
}

impl Conditions {
    /// The drive frequency when it is a usable one (finite, positive), Hz.
    fn drive_hz(&self) -> Option<f64> {
        self.drive_frequency_hz
            .filter(|f| f.is_finite() && *f > 0.0)
    }
}

/// Every regime warning for `device` under `conditions`. Parts that cannot be
/// computed (an invalid device is reported elsewhere) are skipped.
pub fn regime_warnings(device: &Device, c: &Conditions) -> Vec<Warning> {
    let mut out = if c.gas { device.warnings() } else { vec![] };
    let plate = Plate::new(device.plate_spec(c.diaphragm_nodes)).ok();
    let mode = plate.as_ref().and_then(|p| fundamental_mode(p).ok());
    let helmholtz_hz = if c.gas {
        theory::helmholtz_frequency_hz(
            &device.air,
            device.orifice.radius,
            device.orifice.length,
            device.cavity_volume(),
        )
        .ok()
    } else {
        None
    };
    out.extend(time_step_warnings(c, mode.as_ref(), helmholtz_hz));
    if let Some(plate) = &plate {
        out.extend(deflection_warning(device, c, plate, mode.as_ref()));
    }
    if let Some(f_h) = helmholtz_hz {
        let fastest_hz = c.drive_hz().map_or(f_h, |hz| hz.max(f_h));
        out.extend(thermal_warning(device, c.cavity_process, 1.0 / fastest_hz));
    }
    out
}

/// Δt against each period it must resolve: plate mode 1, the Helmholtz period (Eq. 13)
/// and the drive period of a sine.
fn time_step_warnings(
    c: &Conditions,
    mode: Option<&Mode>,
    helmholtz_hz: Option<f64>,
) -> Vec<Warning> {
    let mut periods: Vec<(&str, &str, f64)> = vec![];
    if let Some(m) = mode {
        periods.push(("dt_structural", "plate mode-1", 1.0 / m.frequency_hz));
    }
    if let Some(f_h) = helmholtz_hz {
        periods.push(("dt_helmholtz", "Helmholtz (Eq. 13)", 1.0 / f_h));
    }
    if let Some(f) = c.drive_hz() {
        periods.push(("dt_drive", "drive", 1.0 / f));
    }
    let Some(dt) = c.dt.filter(|dt| dt.is_finite() && *dt > 0.0) else {
        return vec![];
    };
    periods
        .into_iter()
        .filter(|&(_, _, period)| period / dt < MIN_STEPS_PER_PERIOD)
        .map(|(code, name, period)| {
            let steps = period / dt;
            Warning {
                code: code.into(),
                message: format!(
                    "Δt = {} µs resolves the {name} period ({} µs) with only {:.1} steps \
                     (< {MIN_STEPS_PER_PERIOD}): Crank-Nicolson's phase error ≈ {:.1} % of that frequency",
                    sig(dt * 1e6),
                    sig(period * 1e6),
                    steps,
                    100.0 * (2.0 * std::f64::consts::PI / steps).powi(2) / 12.0
                ),
            }
        })
        .collect()
}

/// Linear plate theory: the static centre deflection at the drive amplitude against the
/// laminate's thickness, and for a sine drive the same amplified by mode 1's 1/(2ζ).
fn deflection_warning(
    device: &Device,
    c: &Conditions,
    plate: &Plate,
    mode: Option<&Mode>,
) -> Option<Warning> {
    let w = plate.static_deflection(0.0, c.voltage).ok()?;
    let w0 = *w.first()?;
    let thickness = device.diaphragm.thickness
        + if device.piezo.radius > 0.0 {
            device.piezo.thickness
        } else {
            0.0
        };
    let ratio = w0.abs() / thickness;
    let resonant = match (mode, c.sine) {
        (Some(m), true) if m.damping_ratio > 0.0 && m.damping_ratio < 0.5 => {
            Some(ratio / (2.0 * m.damping_ratio))
        }
        (Some(m), true) if m.damping_ratio <= 0.0 => Some(f64::INFINITY),
        _ => None,
    };
    if ratio > MAX_DEFLECTION_RATIO {
        return Some(Warning {
            code: "large_deflection".into(),
            message: format!(
                "static centre deflection at {} V is {} µm = {} × the plate thickness {} µm \
                 (> {MAX_DEFLECTION_RATIO}): linear plate theory underestimates the stiffness",
                sig(c.voltage),
                sig(w0.abs() * 1e6),
                sig(ratio),
                sig(thickness * 1e6)
            ),
        });
    }
    let r = resonant.filter(|r| *r > MAX_DEFLECTION_RATIO)?;
    Some(Warning {
        code: "large_deflection_resonant".into(),
        message: format!(
            "at resonance the centre deflection reaches ≈ {:.2} × the plate thickness (static {:.3} × \
             amplified by 1/(2ζ), ζ = {:.3}; > {MAX_DEFLECTION_RATIO}): linear plate theory is stretched",
            r,
            ratio,
            mode.map_or(0.0, |m| m.damping_ratio)
        ),
    })
}

/// The cavity's process against its thermal diffusion time over `shortest_period` (s).
/// The isothermal process is the paper's assumption, and the message says so.
fn thermal_warning(
    device: &Device,
    process: CavityProcess,
    shortest_period: f64,
) -> Option<Warning> {
    let mut warning = thermal_regime(device.cavity_height, &device.air, process, shortest_period)?;
    if process == CavityProcess::Isothermal {
        warning.message.push_str(" — the paper's model assumes it");
    }
    Some(warning)
}

/// Four significant digits for messages.
fn sig(x: f64) -> String {
    format!("{:.3e}", x)
        .parse::<f64>()
        .map_or_else(|_| x.to_string(), |v| v.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn codes(w: &[Warning]) -> Vec<&str> {
        w.iter().map(|w| w.code.as_str()).collect()
    }

    fn conditions(voltage: f64, dt: Option<f64>) -> Conditions {
        Conditions {
            voltage,
            drive_frequency_hz: None,
            sine: false,
            dt,
            diaphragm_nodes: 20,
            gas: true,
            cavity_process: CavityProcess::Isothermal,
        }
    }

    #[test]
    fn crook_at_the_papers_step_and_drive_is_clean_but_for_its_isothermal_cavity() {
        let d = Device::crook();
        let paper = conditions(d.reference_voltage(), Some(2.5e-6));
        let w = regime_warnings(&d, &paper);
        // The paper's isothermal Crook cavity: (H/2)²/α ≈ 0.05 s against a Helmholtz
        // period of ~1 ms, far beyond the tenth of a period an isothermal gas needs.
        assert_eq!(codes(&w), ["cavity_not_isothermal"], "{w:?}");
        assert!(
            w[0].message.contains("the paper's model assumes it"),
            "{w:?}"
        );
        let adiabatic = Conditions {
            cavity_process: CavityProcess::Adiabatic { gamma: 1.4 },
            ..paper
        };
        let w = regime_warnings(&d, &adiabatic);
        assert!(w.is_empty(), "{w:?}");
    }

    #[test]
    fn the_thermal_check_takes_the_drive_period_when_it_is_the_shorter() {
        let mut d = Device::crook();
        // A 20 µm cavity: τ_th = (10 µm)²/α ≈ 4.7 µs — isothermal against the Helmholtz
        // period, not against a 1 MHz drive (period 1 µs).
        d.cavity_height = 20e-6;
        let slow = conditions(20.0, None);
        assert!(!codes(&regime_warnings(&d, &slow)).contains(&"cavity_not_isothermal"));
        let fast = Conditions {
            drive_frequency_hz: Some(1e6),
            sine: true,
            ..slow
        };
        assert!(codes(&regime_warnings(&d, &fast)).contains(&"cavity_not_isothermal"));
    }

    #[test]
    fn coarse_step_large_drive_and_tiny_orifice_are_flagged() {
        let mut d = Device::crook();
        // Mode 1 ≈ 1.36 kHz: a 100 µs step is ~7 steps per period.
        let w = regime_warnings(&d, &conditions(20.0, Some(100e-6)));
        assert!(codes(&w).contains(&"dt_structural"), "{w:?}");
        // 2 kV: tens of µm of static deflection on a 0.2 mm laminate.
        let w = regime_warnings(&d, &conditions(2000.0, None));
        assert!(codes(&w).contains(&"large_deflection"), "{w:?}");
        d.orifice.radius = 1e-6;
        let w = regime_warnings(&d, &conditions(20.0, None));
        assert!(codes(&w).contains(&"knudsen_slip"), "{w:?}");
    }

    #[test]
    fn a_slip_orifice_warns_only_beyond_the_slip_regime() {
        use crate::model::orifice::MaxwellSlip;
        let mut d = Device::crook();
        let c = conditions(20.0, None);
        // Kn = 0.05: the slip regime, warned about with no-slip walls only.
        d.orifice.radius = d.air.mean_free_path / (2.0 * 0.05);
        assert!(codes(&regime_warnings(&d, &c)).contains(&"knudsen_slip"));
        d.orifice_slip = Some(MaxwellSlip::DIFFUSE);
        let w = regime_warnings(&d, &c);
        assert!(!codes(&w).iter().any(|c| c.starts_with("knudsen")), "{w:?}");
        // Kn = 0.2: beyond first-order slip.
        d.orifice.radius = d.air.mean_free_path / (2.0 * 0.2);
        let w = regime_warnings(&d, &c);
        assert!(codes(&w).contains(&"knudsen_transition"), "{w:?}");
        assert!(
            w.iter().any(|w| w.message.contains("Maxwell slip")),
            "{w:?}"
        );
    }

    #[test]
    fn plate_only_studies_skip_the_gas_checks() {
        let mut d = Device::crook();
        d.orifice.radius = 0.1e-6;
        let c = Conditions {
            gas: false,
            ..conditions(20.0, Some(2.5e-6))
        };
        assert!(regime_warnings(&d, &c).is_empty());
    }
}
