//! The `helmholtz_orifice` design study: for fixed geometries (the Crook device and the
//! g-scaled pressure-jump device at every g of Fig. 7), the orifice radius Clarabel
//! picks under the Helmholtz limit ζ ≥ ζ_min, against Eq. 20/32, and the
//! velocity-optimal radius it picks without that limit (max of min(Eq. 26, Eq. 24)),
//! against Eq. 27; their ratio and the paper's 1.5 of Eq. 33.

mod compute;
mod estimate;
mod figures;
mod quantities;
mod report;

pub use compute::{HelmholtzOrificeResult, HelmholtzRow};

use crate::experiment::spec::DesignSpec;

crate::experiment::studies::study_kind! {
    /// The `helmholtz_orifice` design study.
    HelmholtzOrifice: DesignSpec => HelmholtzOrificeResult, table design, warnings warnings
}
