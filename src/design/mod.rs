//! The design optimiser: the damping-constrained pressure-jump actuator posed as a
//! geometric program in log variables and solved with Clarabel.
//!
//! * [`gp`] — monomials, posynomials and their conversion to Clarabel's conic form
//!   (exponential cones for posynomials, nonnegative cones for monomials), duals and
//!   infeasibility certificates;
//! * [`plate_law`] — the diaphragm's deflection, compliance and frequency as exact
//!   monomials in R_d and t_d, with coefficients from the plate solver;
//! * [`problem`] — the actuator design problem built from requirements, its physical
//!   evaluation from `theory.rs`, and the solution with active constraints and duals;
//! * [`brute`] — a dense log-grid search of the same model, the independent check;
//! * [`verify`] — the optimum simulated with the full coupled model;
//! * [`report`] — tables of the design, active constraints and sensitivities.
//!
//! The physics core (`crate::model`) does not know this module; it uses the core.

pub mod brute;
pub mod gp;
pub mod plate_law;
pub mod problem;
pub mod report;
pub mod verify;

pub use gp::GpError;
pub use problem::{DesignProblem, DesignSolution, DesignVector, PuffTimeModel, Requirements};

use crate::error::ModelError;
use thiserror::Error;

/// Why a design could not be found.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DesignError {
    /// The physical model rejected a value.
    #[error(transparent)]
    Model(ModelError),
    /// The geometric program has no optimum (infeasible requirements name the
    /// conflicting constraints).
    #[error(transparent)]
    Program(#[from] GpError),
    /// The slow-root refinement failed.
    #[error("slow-root refinement: {0}")]
    Refinement(String),
    /// The brute-force search could not run or found nothing.
    #[error("brute force: {0}")]
    BruteForce(String),
}
