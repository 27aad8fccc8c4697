//! Fig. 6: the minimum jet velocity against orifice radius, and the radius at which
//! Helmholtz oscillation sets in, for the pressure-jump device at g = 625 µm.
//!
//! The criterion (DESIGN.md §3) is explicit: Eq. 10's outlet velocity dips below zero for
//! an instant at the step itself, before the puff, at every radius; Helmholtz
//! oscillation is a sign change *after* the velocity peak, counted when
//! min_{t > t_peak} Ū < −ε·Ū_max with ε from the file. The threshold is the radius where
//! that first happens, found by bisection between the first pair of swept radii that
//! straddle it (so the sweep only brackets; it never sets the number).
//!
//! Three comparisons separate what moves the threshold away from Eq. 20:
//! * the exact linear resonator (rigid diaphragm, Womersley profile instead of Eq. 14's
//!   parabola; [`threshold_radius`](crate::closed_form::helmholtz::threshold_radius)): the profile assumption alone;
//! * the simulated rigid-diaphragm cavity released from Eq. 29's pressure jump (the
//!   static mean deflection under the drive): the nonlinear orifice model with the same
//!   ε and duration, but no diaphragm;
//! * Eq. 17's oscillator with the same ε, whose inflow after a released jump is exactly
//!   e^{−πζ/√(1−ζ²)} of the peak: what the finite criterion alone does to Eq. 20.
//!
//! The coupled (compliant, finite-speed diaphragm) minus the rigid simulation is then the
//! diaphragm's effect. The threshold's sensitivity to ε, to the simulated duration and
//! to the time step is reported.

mod compute;
mod estimate;
mod figures;
mod quantities;
mod report;

pub use compute::{HelmholtzThresholdResult, InflowTheory, Setting, Threshold};

use crate::experiment::spec::HelmholtzThresholdSpec;

super::study_kind! {
    /// The `helmholtz_threshold` kind.
    HelmholtzThreshold: HelmholtzThresholdSpec => HelmholtzThresholdResult, table helmholtz_threshold, warnings warnings
}
