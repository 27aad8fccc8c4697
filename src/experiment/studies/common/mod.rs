//! What the studies share, so that no study spells it out again:
//!
//! * [`simulation`] — for `compute.rs`: simulation settings from the grid table,
//!   parallel maps with progress and cancellation, resolved drive frequencies, modal
//!   analysis, refined maxima;
//! * [`table`] — Markdown tables for `report.rs`, and the rows that compare values with
//!   one reference;
//! * [`marks`] — for `figures.rs`: the paper's value and the experiment's band as
//!   markers, and the usual panels;
//! * [`text`] — number formatting and result-id tags, [`quantity`] — quantities
//!   named under a study's prefix;
//! * [`puff`] — the online summary of a puff that the step-response and
//!   Helmholtz-threshold studies both measure.

pub mod marks;
pub mod puff;
pub mod quantity;
pub mod simulation;
pub mod table;
pub mod text;

pub use simulation::{config, modes, par_map, refine_max, resolve_frequency};
pub use text::sig;
