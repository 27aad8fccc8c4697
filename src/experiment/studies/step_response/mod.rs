//! Fig. 5: the jet velocity Ū(t) of pressure-jump devices after a voltage step, one
//! panel per orifice radius.
//!
//! Each radius is one coupled run (diaphragm + cavity + orifice) from rest under a
//! step held afterwards. The time step comes from the shortest time scale (plate mode 1
//! and the Helmholtz period of Eq. 13 at the largest radius), the duration from the
//! slowest (the puff time constant, the slow root of Eq. 17, at the smallest radius, or
//! a few Helmholtz periods), so every panel shows the whole puff and its aftermath.
//!
//! What is measured per radius: the peak Ū_max and its time, the puff duration (the
//! time Ū stays above a level of Ū_max), the minimum after the peak and the inflow it
//! implies, and, where the flow oscillates, the oscillation's frequency and decay rate
//! compared with Eq. 21 and with the exact linear resonator. "Oscillates" uses the
//! Fig. 6 criterion: Ū < −ε·Ū_max *after* the peak, because Eq. 10's outlet velocity
//! dips below zero for an instant at the step itself (∂ρ₁/∂t > 0 while u₁ is still 0),
//! which is no Helmholtz oscillation.
//!
//! The figure's series are the time histories sampled evenly (every k-th step, at most
//! `max_points` per series), so the CSV doubles as a u(t) boundary condition for a CFD
//! code.
//!
//! The online peak / minimum-after-peak bookkeeping is
//! [`PuffTracker`](crate::experiment::studies::common::puff::PuffTracker), shared with
//! the Fig. 6 study.

mod compute;
mod estimate;
mod figures;
mod quantities;
mod report;
mod stream;

pub use compute::{Oscillation, RadiusRun, StepResponseResult};

use crate::experiment::spec::StepResponseSpec;

super::study_kind! {
    /// The `step_response` kind.
    StepResponse: StepResponseSpec => StepResponseResult, table step_response, warnings warnings
}
