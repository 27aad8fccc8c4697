//! A design evaluated with the physical formulas (theory.rs, demands.rs, the plate
//! laws): what the GP's monomials stand for, and what the brute force and the tests
//! check them against.

use super::{DesignProblem, DesignVector, OSCILLATION_TOLERANCE, Performance, PuffTimeModel};
use crate::demands;
use crate::design::plate_law::PlateResponse;
use crate::error::Result as ModelResult;
use crate::theory;
use std::f64::consts::PI;

impl DesignProblem {
    /// Physical evaluation of a design with the plate laws.
    pub fn evaluate(&self, x: &DesignVector) -> ModelResult<Performance> {
        let plate = self.laws.predict(x.diaphragm_radius, x.diaphragm_thickness);
        self.evaluate_with_plate(x, &plate)
    }

    /// Physical evaluation with a given plate response (e.g. from the solver itself).
    pub fn evaluate_with_plate(
        &self,
        x: &DesignVector,
        plate: &PlateResponse,
    ) -> ModelResult<Performance> {
        let r = &self.requirements;
        let air = r.template.air;
        let (ro, l, h, rd, td) = (
            x.orifice_radius,
            x.orifice_length,
            x.cavity_height,
            x.diaphragm_radius,
            x.diaphragm_thickness,
        );
        let volume = theory::cylindrical_cavity_volume(rd, h)?;
        let zeta = theory::damping_ratio(&air, ro, l, volume)?;
        let lambda = theory::viscous_decay_rate(&air, ro)?;
        let omega_n = theory::orifice_oscillator_natural_frequency(&air, ro, l, volume)?;
        let tau_qs = 2.0 * lambda / (omega_n * omega_n);
        let envelope = 1.0 / lambda;
        let tau_slow = theory::puff_time_constant(&air, ro, l, volume)?.unwrap_or(envelope);
        let puff = match r.puff_time {
            PuffTimeModel::QuasiSteady => tau_qs.max(envelope),
            PuffTimeModel::SlowRoot => tau_slow,
        };
        let f1 = plate.mode1_frequency_hz;
        let tau_d = r.diaphragm_response_radians / (2.0 * PI * f1);
        let w_free = plate.mean_deflection_per_field * r.drive_field;
        let w0_free = plate.centre_deflection_per_field * r.drive_field;
        let kappa = if r.back_pressure {
            air.ambient_pressure * plate.mean_deflection_per_pressure / h
        } else {
            0.0
        };
        let w = w_free / (1.0 + kappa);
        let dp = theory::pressure_jump(&air, w, h)?;
        let visc = theory::viscous_peak_velocity(&air, ro, l, dp)?;
        let inv = theory::inviscid_peak_velocity(&air, ro, l, volume, dp)?;
        let velocity = if r.inviscid_cap { visc.min(inv) } else { visc };
        let piezo_thickness = self.laws.piezo_thickness_ratio * td;
        Ok(Performance {
            design: *x,
            piezo_radius: self.laws.piezo_radius_ratio * rd,
            piezo_thickness,
            drive_voltage: r.drive_field * piezo_thickness,
            cavity_volume: volume,
            damping_ratio: zeta,
            puff_time_quasi_steady: tau_qs,
            puff_time_slow_root: tau_slow,
            // An optimum on ζ ≥ 1 sits there to the solver's tolerance, not exactly.
            oscillating: zeta < 1.0 - OSCILLATION_TOLERANCE,
            envelope_time: envelope,
            puff_time: puff,
            mode1_frequency_hz: f1,
            critical_damping: plate.critical_damping,
            diaphragm_response_time: tau_d,
            response_time: puff + tau_d,
            free_mean_deflection: w_free,
            free_centre_deflection: w0_free,
            back_pressure_ratio: kappa,
            mean_deflection: w,
            pressure_jump: dp,
            viscous_velocity: visc,
            inviscid_velocity: inv,
            velocity,
            knudsen: demands::knudsen_number(&air, 2.0 * ro)?,
            area_ratio: (ro / rd).powi(2),
            length_to_radius: l / ro,
            helmholtz_radius: theory::helmholtz_threshold_radius(&air, l, volume)?,
            velocity_optimal_radius: theory::optimal_orifice_radius(&air, l, volume)?,
        })
    }
}
