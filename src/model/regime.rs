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
//!   times mode 1's resonant amplification 1/(2ζ).
//!
//! Warnings never stop a run: they are printed and written into REPORT.md.

use crate::model::device::{Device, Warning};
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
}

/// Every regime warning for `device` under `conditions`. Parts that cannot be
/// computed (an invalid device is reported elsewhere) are skipped.
// Long (≈85 lines): a flat list of independent checks, one per regime assumption; it
// reads as the README's table of validity limits.
pub fn regime_warnings(device: &Device, c: &Conditions) -> Vec<Warning> {
    let mut out = if c.gas { device.warnings() } else { vec![] };
    let plate = Plate::new(device.plate_spec(c.diaphragm_nodes)).ok();
    let mode = plate.as_ref().and_then(|p| fundamental_mode(p).ok());
    let mut periods: Vec<(&str, &str, f64)> = vec![];
    if let Some(m) = &mode {
        periods.push(("dt_structural", "plate mode-1", 1.0 / m.frequency_hz));
    }
    if c.gas
        && let Ok(f_h) = theory::helmholtz_frequency_hz(
            &device.air,
            device.orifice.radius,
            device.orifice.length,
            device.cavity_volume(),
        )
    {
        periods.push(("dt_helmholtz", "Helmholtz (Eq. 13)", 1.0 / f_h));
    }
    if let Some(f) = c.drive_frequency_hz.filter(|f| f.is_finite() && *f > 0.0) {
        periods.push(("dt_drive", "drive", 1.0 / f));
    }
    if let Some(dt) = c.dt.filter(|dt| dt.is_finite() && *dt > 0.0) {
        for (code, name, period) in periods {
            let steps = period / dt;
            if steps < MIN_STEPS_PER_PERIOD {
                out.push(Warning {
                    code: code.into(),
                    message: format!(
                        "Δt = {} µs resolves the {name} period ({} µs) with only {:.1} steps \
                         (< {MIN_STEPS_PER_PERIOD}): Crank-Nicolson's phase error ≈ {:.1} % of that frequency",
                        sig(dt * 1e6),
                        sig(period * 1e6),
                        steps,
                        100.0 * (2.0 * std::f64::consts::PI / steps).powi(2) / 12.0
                    ),
                });
            }
        }
    }
    if let Some(plate) = &plate
        && let Ok(w) = plate.static_deflection(0.0, c.voltage)
        && let Some(&w0) = w.first()
    {
        let thickness = device.diaphragm.thickness
            + if device.piezo.radius > 0.0 {
                device.piezo.thickness
            } else {
                0.0
            };
        let ratio = w0.abs() / thickness;
        let resonant = match (&mode, c.sine) {
            (Some(m), true) if m.damping_ratio > 0.0 && m.damping_ratio < 0.5 => {
                Some(ratio / (2.0 * m.damping_ratio))
            }
            (Some(m), true) if m.damping_ratio <= 0.0 => Some(f64::INFINITY),
            _ => None,
        };
        if ratio > MAX_DEFLECTION_RATIO {
            out.push(Warning {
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
        } else if let Some(r) = resonant.filter(|r| *r > MAX_DEFLECTION_RATIO) {
            out.push(Warning {
                code: "large_deflection_resonant".into(),
                message: format!(
                    "at resonance the centre deflection reaches ≈ {:.2} × the plate thickness (static {:.3} × \
                     amplified by 1/(2ζ), ζ = {:.3}; > {MAX_DEFLECTION_RATIO}): linear plate theory is stretched",
                    r,
                    ratio,
                    mode.as_ref().map_or(0.0, |m| m.damping_ratio)
                ),
            });
        }
    }
    out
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
        }
    }

    #[test]
    fn crook_at_the_papers_step_and_drive_is_clean() {
        let d = Device::crook();
        let w = regime_warnings(&d, &conditions(d.reference_voltage(), Some(2.5e-6)));
        assert!(w.is_empty(), "{w:?}");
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
