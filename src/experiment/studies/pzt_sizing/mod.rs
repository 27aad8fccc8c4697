//! Study kind `pzt_sizing`: the PZT thickness and radius that give the Crook et al.
//! diaphragm its greatest static deflection (paper, "Model Validation":
//! t_p = 126 ± 0.5 µm, R_p = 10.9 ± 0.5 mm).
//!
//! The deflection is the plate solver's static solution under the PZT voltage alone
//! ([`Plate::static_deflection`](crate::model::plate::Plate::static_deflection) with no
//! pressure: DC, no cavity). The paper leaves two things open, and both move the
//! answer, so every combination is computed:
//!
//! * **what is held fixed.** At a fixed *voltage* a thinner PZT sees a larger field
//!   V/t_p; its force E_p·d31·V stays finite as t_p → 0 while the stiffening vanishes,
//!   so the thinnest PZT wins and there is no interior optimum. At a fixed *field* —
//!   what actually limits a PZT, which depoles above a coercive field — the moment
//!   grows with t_p until the added rigidity wins: an interior optimum.
//! * **which deflection counts**: the centre deflection w(0) or the swept volume ∫w dA
//!   (the volume displacement that the paper's "Actuator Design" section says sets the
//!   jet's net flux).
//!
//! Each is optimised one dimension at a time (t_p at the device's R_p, R_p at its t_p)
//! and jointly (nested golden-section searches), every optimum refined by
//! golden-section search from the bracket of a coarse sweep, not read off a grid.
//!
//! Two exact facts of the continuum plate halve the work and serve as checks:
//! * at a given t_p both constraints apply the same voltage up to a constant factor, so
//!   the best R_p at given t_p does not depend on the constraint;
//! * at a given R_p the unloaded inner disk bends into a paraboloid and the bare annulus's
//!   shape is fixed by the slope at R_p alone, so w(0) and ∫w dA are both proportional to
//!   that slope and their best t_p coincide (the report gives the discrete difference).

/// The paper's optimum PZT for Crook's diaphragm (Lockerby & Carpenter, "Model
/// Validation": "t_p = 126 ± .5 µm", "R_p = 10.9 ± 0.5 mm"), the one place the figures
/// and the report take it from.
pub struct PaperOptimum {
    /// Optimum PZT thickness, µm.
    pub thickness_um: f64,
    /// Its stated ± half-width, µm.
    pub thickness_half_um: f64,
    /// Optimum PZT radius, mm.
    pub radius_mm: f64,
    /// Its stated ± half-width, mm.
    pub radius_half_mm: f64,
}

/// [`PaperOptimum`]'s values.
pub const PAPER_OPTIMUM: PaperOptimum = PaperOptimum {
    thickness_um: 126.0,
    thickness_half_um: 0.5,
    radius_mm: 10.9,
    radius_half_mm: 0.5,
};

mod compute;
mod estimate;
mod figures;
mod quantities;
mod report;
mod search;

pub use compute::{PztSizingResult, Search, SensitivityCase, SensitivityRow, Variant};
pub use search::{Located, Optimum, SizingModel, StaticResponse, voltage};

const UM: f64 = 1e-6;
const MM: f64 = 1e-3;

use crate::experiment::spec::{DeflectionMetric, DriveConstraint, PztSizingSpec};

super::study_kind! {
    /// The `pzt_sizing` kind.
    PztSizing: PztSizingSpec => PztSizingResult, table pzt_sizing, warnings warnings
}

fn constraint_name(c: DriveConstraint) -> &'static str {
    match c {
        DriveConstraint::FixedField => "fixed field",
        DriveConstraint::FixedVoltage => "fixed voltage",
    }
}

fn metric_name(m: DeflectionMetric) -> &'static str {
    match m {
        DeflectionMetric::Centre => "centre deflection",
        DeflectionMetric::SweptVolume => "swept volume",
    }
}
