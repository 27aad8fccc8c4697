//! Analyses built on the core model: the measurements a study makes of a simulation
//! (frequency responses, peaks, ring-downs). Pure computation, no I/O.

pub mod frequency_response;
pub mod periodic;
pub mod profiles;
pub mod puff;
pub mod search;
