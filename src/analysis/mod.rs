//! Analyses built on the core model: the measurements a study makes of a simulation
//! (frequency responses, peaks, ring-downs) and the model linearised in the frequency
//! domain. Pure computation, no I/O.

pub mod cycle;
pub mod device_metrics;
pub mod energy;
pub mod energy_budget;
pub mod frequency_response;
pub mod linear_response;
pub mod periodic;
pub mod profiles;
pub mod puff;
pub mod search;
