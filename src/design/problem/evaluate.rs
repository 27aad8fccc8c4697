//! A design evaluated with the physical formulas (theory.rs, demands.rs, the plate
//! laws): what the GP's monomials stand for, and what the brute force and the tests
//! check them against.

use super::{DesignProblem, DesignVector, OSCILLATION_TOLERANCE, Performance, PuffTimeModel};
use crate::demands;
use crate::design::plate_law::PlateResponse;
use crate::error::Result as ModelResult;
use crate::theory::{self, Complex};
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
        self.evaluate_stem(&self.stem(x, plate), x.orifice_radius)
    }

    /// The part of [`evaluate_with_plate`](Self::evaluate_with_plate) that does not depend
    /// on the orifice radius (`x.orifice_radius` is ignored): the brute force's grid varies
    /// the radius fastest, so it evaluates this once per radius axis, not once per point
    /// (the two sixth roots of Eqs. 20 and 27, `pow`, were a fifth of its time).
    pub(crate) fn stem(&self, x: &DesignVector, plate: &PlateResponse) -> Stem {
        let r = &self.requirements;
        let air = r.template.air;
        let (l, h, rd, td) = (
            x.orifice_length,
            x.cavity_height,
            x.diaphragm_radius,
            x.diaphragm_thickness,
        );
        let volume = theory::cylindrical_cavity_volume(rd, h);
        let f1 = plate.mode1_frequency_hz;
        let w_free = plate.mean_deflection_per_field * r.drive_field;
        let kappa = if r.back_pressure {
            air.ambient_pressure * plate.mean_deflection_per_pressure / h
        } else {
            0.0
        };
        let w = w_free / (1.0 + kappa);
        let piezo_thickness = self.laws.piezo_thickness_ratio * td;
        let radii = |v: f64| {
            Ok::<_, crate::error::ModelError>((
                theory::helmholtz_threshold_radius(&air, l, v)?,
                theory::optimal_orifice_radius(&air, l, v)?,
            ))
        };
        Stem {
            design: *x,
            plate: *plate,
            radii: volume.clone().and_then(radii),
            volume,
            diaphragm_response_time: r.diaphragm_response_radians / (2.0 * PI * f1),
            free_mean_deflection: w_free,
            back_pressure_ratio: kappa,
            mean_deflection: w,
            pressure_jump: theory::pressure_jump(&air, w, h),
            piezo_thickness,
        }
    }

    /// Completes a [`stem`](Self::stem) at an orifice radius: the same numbers, and the
    /// same first error, as [`evaluate_with_plate`](Self::evaluate_with_plate) of the
    /// stem's design with that radius (the stem's parts are taken in the order the
    /// formulas need them).
    pub(crate) fn evaluate_stem(&self, stem: &Stem, ro: f64) -> ModelResult<Performance> {
        let air = self.requirements.template.air;
        let l = stem.design.orifice_length;
        let volume = stem.volume.clone()?;
        // ω_n and λ of Eq. 17 once: `damping_ratio` and `puff_time_constant` would each
        // compute both again. The same functions and the same quotient ζ = λ/ω_n, so the
        // same numbers and the same first error.
        let natural = theory::orifice_oscillator_natural_frequency(&air, ro, l, volume)?;
        let decay = theory::viscous_decay_rate(&air, ro)?;
        let roots = theory::auxiliary_roots(natural, decay)?;
        let pressure_jump = stem.pressure_jump.clone()?;
        let viscous = theory::viscous_peak_velocity(&air, ro, l, pressure_jump)?;
        let inviscid = theory::inviscid_peak_velocity(&air, ro, l, volume, pressure_jump)?;
        let knudsen = demands::knudsen_number(&air, 2.0 * ro)?;
        let radii = stem.radii.clone()?;
        let resolved = Resolved {
            volume,
            pressure_jump,
            radii,
        };
        let orifice = Orifice {
            natural,
            decay,
            roots,
            viscous,
            inviscid,
            knudsen,
        };
        Ok(self.complete(stem, ro, &resolved, &orifice))
    }

    /// The performance of a stem's design at radius `ro` from the numbers that need the
    /// radius (`orifice`) and the stem's own, found valid (`resolved`): the one assembly
    /// that [`evaluate_stem`](Self::evaluate_stem) and the grid's shortcut share.
    pub(super) fn complete(
        &self,
        stem: &Stem,
        ro: f64,
        resolved: &Resolved,
        orifice: &Orifice,
    ) -> Performance {
        let r = &self.requirements;
        let plate = &stem.plate;
        let x = DesignVector {
            orifice_radius: ro,
            ..stem.design
        };
        let (l, rd) = (x.orifice_length, x.diaphragm_radius);
        let Orifice {
            natural: omega_n,
            decay: lambda,
            ..
        } = *orifice;
        let zeta = lambda / omega_n;
        let tau_qs = 2.0 * lambda / (omega_n * omega_n);
        let envelope = 1.0 / lambda;
        let tau_slow = theory::slow_root_time_constant(&orifice.roots).unwrap_or(envelope);
        let puff = match r.puff_time {
            PuffTimeModel::QuasiSteady => tau_qs.max(envelope),
            PuffTimeModel::SlowRoot => tau_slow,
        };
        let tau_d = stem.diaphragm_response_time;
        let (visc, inv) = (orifice.viscous, orifice.inviscid);
        let velocity = if r.inviscid_cap { visc.min(inv) } else { visc };
        let (helmholtz_radius, velocity_optimal_radius) = resolved.radii;
        Performance {
            design: x,
            piezo_radius: self.laws.piezo_radius_ratio * rd,
            piezo_thickness: stem.piezo_thickness,
            drive_voltage: r.drive_field * stem.piezo_thickness,
            cavity_volume: resolved.volume,
            damping_ratio: zeta,
            puff_time_quasi_steady: tau_qs,
            puff_time_slow_root: tau_slow,
            // An optimum on ζ ≥ 1 sits there to the solver's tolerance, not exactly.
            oscillating: zeta < 1.0 - OSCILLATION_TOLERANCE,
            envelope_time: envelope,
            puff_time: puff,
            mode1_frequency_hz: plate.mode1_frequency_hz,
            critical_damping: plate.critical_damping,
            diaphragm_response_time: tau_d,
            response_time: puff + tau_d,
            free_mean_deflection: stem.free_mean_deflection,
            free_centre_deflection: plate.centre_deflection_per_field * r.drive_field,
            back_pressure_ratio: stem.back_pressure_ratio,
            mean_deflection: stem.mean_deflection,
            pressure_jump: resolved.pressure_jump,
            viscous_velocity: visc,
            inviscid_velocity: inv,
            velocity,
            knudsen: orifice.knudsen,
            area_ratio: (ro / rd).powi(2),
            length_to_radius: l / ro,
            helmholtz_radius,
            velocity_optimal_radius,
        }
    }
}

/// A stem's values that an evaluation needs, once none of them is an error.
#[derive(Debug, Clone, Copy)]
pub(super) struct Resolved {
    pub(super) volume: f64,
    pub(super) pressure_jump: f64,
    /// Eqs. 20 and 27: the Helmholtz threshold and velocity-optimal radii.
    pub(super) radii: (f64, f64),
}

/// The formulas of an evaluation that need the orifice radius.
#[derive(Debug, Clone, Copy)]
pub(super) struct Orifice {
    /// ω_n of Eq. 17.
    pub(super) natural: f64,
    /// λ = 3ν/R_o² of Eq. 17.
    pub(super) decay: f64,
    /// Eq. 19's roots.
    pub(super) roots: [Complex; 2],
    /// Eq. 26.
    pub(super) viscous: f64,
    /// Eq. 24.
    pub(super) inviscid: f64,
    /// Eq. 6 at the diameter 2R_o.
    pub(super) knudsen: f64,
}

/// What an evaluation computes without the orifice radius ([`DesignProblem::stem`]):
/// values, and the errors of the formulas that failed, to be raised where the full
/// evaluation would raise them.
#[derive(Debug, Clone)]
pub(crate) struct Stem {
    pub(super) design: DesignVector,
    pub(super) plate: PlateResponse,
    pub(super) volume: ModelResult<f64>,
    pub(super) diaphragm_response_time: f64,
    pub(super) free_mean_deflection: f64,
    pub(super) back_pressure_ratio: f64,
    pub(super) mean_deflection: f64,
    pub(super) pressure_jump: ModelResult<f64>,
    pub(super) piezo_thickness: f64,
    /// Eqs. 20 and 27: the Helmholtz threshold and velocity-optimal radii.
    pub(super) radii: ModelResult<(f64, f64)>,
}
