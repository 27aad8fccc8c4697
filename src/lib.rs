//! microjet — a reproducibility suite and design tool for piezo-driven microjet
//! actuators, after Lockerby & Carpenter, "Modeling and Design of Microjet Actuators"
//! (AIAA Journal).
//!
//! Layout: [`model`] is the physics core (plate, cavity, orifice, coupled actuator);
//! [`closed_form`] holds exact solutions used to verify it. Sinks (plots, reports)
//! depend on the core, never the reverse.

// Numerical kernels index several arrays in lock-step; index loops say that best.
#![allow(clippy::needless_range_loop)]

pub mod analysis;
pub mod closed_form;
pub mod complex;
pub mod demands;
pub mod design;
pub mod error;
pub mod experiment;
pub mod figure;
pub mod format;
pub mod input;
pub mod library;
pub mod model;
pub mod output;
pub mod pipeline;
pub mod plot;
pub mod record;
pub mod suggest;
pub mod theory;
pub mod uq;
#[cfg(feature = "viewer")]
pub mod viewer;
