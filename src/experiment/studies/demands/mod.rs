//! Study kind `demands`: what targeted turbulence control asks of an actuator array at
//! flight scale (paper, "Demands of Targeted Control"), and the Knudsen number of the
//! orifices such an array needs (Eq. 6).
//!
//! The arithmetic lives in [`crate::demands`]; this module feeds it the flight
//! conditions and wall-unit rules of the experiment file, compares the results with the
//! paper's rounded statements ("in excess of four million", "almost 20 billion", encoded
//! as intervals by the file's references) and draws two figures for a MEMS designer:
//! the rarefaction regime of an orifice against its diameter, and how the demands relax
//! as the friction velocity falls from flight to wind-tunnel scale (a prototype's).

mod compute;
mod estimate;
mod figures;
mod quantities;
mod report;

pub use compute::{DemandsResult, air, flight_conditions, targeting};

use crate::experiment::spec::DemandsSpec;

super::study_kind! {
    /// The `demands` kind.
    Demands: DemandsSpec => DemandsResult, table demands
}
