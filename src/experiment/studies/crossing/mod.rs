//! Figs. 3 and 4: where the compressible model's peak jet velocity meets the
//! incompressible solution Ū = (dV/dt)/(πR_o²), swept over orifice radius or cavity
//! height, for the Crook et al. synthetic jet.
//!
//! The paper's combined model switches from the compressible to the incompressible
//! solution where the two predict the same velocity; that crossing is its optimum.
//! It does not say whose dV/dt the incompressible solution uses, so three are
//! computed (DESIGN.md §3):
//! * `vacuum` — the free diaphragm's, driven with no cavity behind it;
//! * `coupled` — the diaphragm's own in the same compressible run;
//! * `stiff_cavity` — the same actuator with the cavity gas made (nearly)
//!   incompressible: kT multiplied by `stiff_cavity_factor`, so the cavity's Helmholtz
//!   frequency rises by √factor far above the drive and the orifice carries exactly the
//!   swept volume flux, while the diaphragm still feels the orifice's inertia and
//!   viscosity. This is the literal "incompressible treatment of the cavity" of the
//!   same model, and the experiment files make it the headline.
//!
//! Every velocity is the peak over one period of the periodic state (see
//! `analysis::periodic`); crossings are refined by bisection on the swept parameter
//! (in log space), not read off the grid.

mod compute;
mod estimate;
mod figures;
mod quantities;
mod report;

pub use compute::{CrossingPoint, CrossingResult, DriveChange, SizeRangeWarning};

use crate::experiment::spec::{CrossingParameter, CrossingSpec, ExperimentFile};

super::study_kind! {
    /// The `crossing` kind.
    Crossing: CrossingSpec => CrossingResult, table crossing, warnings warnings
}

/// The headline crossing's quantity id (`fig3.optimal_orifice_radius_mm`): what the
/// quantities publish and the one `[[reference]]` the figure marks as the paper's.
fn headline_id(file: &ExperimentFile, spec: &CrossingSpec) -> String {
    format!("{}.{}", file.id, parameter_names(spec.parameter).1)
}

/// How the swept parameter is named: axis label, headline result name, symbol.
fn parameter_names(p: CrossingParameter) -> (&'static str, &'static str, &'static str) {
    match p {
        CrossingParameter::OrificeRadius => (
            "orifice radius R_o (mm)",
            "optimal_orifice_radius_mm",
            "R_o",
        ),
        CrossingParameter::CavityHeight => {
            ("cavity height H (mm)", "optimal_cavity_height_mm", "H")
        }
    }
}
