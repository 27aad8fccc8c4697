//! Fig. 2: the fundamental resonance of the diaphragm + PZT in vacuum.
//!
//! The plate alone (cavity pressure held at ambient) is driven by a sine at each
//! frequency of the sweep; the steady-state amplitudes of the centre deflection and of
//! the volume velocity give the frequency response. Four "resonances" are reported
//! (DESIGN.md §3): the undamped eigenfrequency, the velocity-response peak (the headline,
//! `fig2.resonance_hz`: for viscous damping it sits at the natural frequency, which is
//! what a resonance measurement seeks), the deflection-response peak and the ring-down
//! frequency, the last two lowered by the heavy damping (ζ ≈ 0.25).

mod compute;
mod estimate;
mod figures;
mod quantities;
mod report;

pub use compute::ResonanceResult;

use crate::experiment::spec::ResonanceSpec;

super::study_kind! {
    /// The `resonance` kind.
    Resonance: ResonanceSpec => ResonanceResult, table resonance
}
