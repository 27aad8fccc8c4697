//! microjet — a reproducibility suite and design tool for piezo-driven microjet
//! actuators, after Lockerby & Carpenter, "Modeling and Design of Microjet Actuators"
//! (AIAA Journal).
//!
//! Layout: [`model`] is the physics core (plate, cavity, orifice, coupled actuator);
//! [`closed_form`] holds exact solutions used to verify it. Sinks (plots, reports)
//! depend on the core, never the reverse.

pub mod analysis;
pub mod closed_form;
pub mod complex;
pub mod demands;
pub mod error;
pub mod figure;
pub mod model;
pub mod output;
pub mod plot;
pub mod theory;
