//! Study kind `frequency_response` ("beyond the paper"): the steady-state jet velocity of
//! the coupled actuator (plate + cavity + orifice) under a sine drive, over a range of
//! drive frequencies, and how its peaks relate to the two oscillators it is made of —
//! the diaphragm (plate mode 1) and the cavity–orifice Helmholtz resonator.
//!
//! Each frequency is a time-domain run of the full model from rest
//! ([`steady_response`](crate::analysis::frequency_response::steady_response)): the start-up transient must die out before the response is
//! measured, so the settling time is a number of e-folding times of the *slowest* free
//! decay of the two oscillators — plate mode 1 decays at ζω_n, the Helmholtz mode at the
//! decay rate of the exact linear resonator (Womersley profile; Eq. 21's λ = 3ν/R_o² when
//! that root does not exist). Both are computed and reported, and the settling is
//! checked by re-running the peaks with a longer settling time.
//!
//! To explain the peaks, the same discretised plate is also solved in the frequency
//! domain, linearised, with the cavity and an exact (Womersley) orifice, in three ways:
//! coupled (the small-amplitude limit the time-domain runs must approach), one-way (the
//! plate in vacuum driving the resonator, no back-reaction of the cavity pressure on the
//! plate), and the two oscillators alone. A lumped two-oscillator estimate (plate mode 1
//! as a piston on the cavity's air spring, the orifice slug on the same spring) gives the
//! coupled frequencies in closed form.

mod compute;
mod estimate;
mod figures;
mod quantities;
mod report;

pub use compute::{FrequencyResponseResult, LinearPeaks, LinearPoint, Lumped, Peak, Resonator};

use crate::experiment::spec::FrequencyResponseSpec;

super::study_kind! {
    /// The `frequency_response` kind.
    FrequencyResponse: FrequencyResponseSpec => FrequencyResponseResult, table frequency_response, warnings warnings
}
