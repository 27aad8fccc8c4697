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
//! * [`verify`] — a design simulated with the full coupled model;
//! * [`sequential`] — the sequential GP: the GP corrected by coupled simulations until
//!   its optimum is the coupled model's, with the local search that verifies it;
//! * [`power`] — the array's power budget at flight scale;
//! * [`report`] — tables of the design, active constraints and sensitivities;
//! * [`confirmation_report`] — tables of a confirmed design, its local search and the
//!   power budget.
//!
//! The physics core (`crate::model`) does not know this module; it uses the core.

pub mod brute;
pub mod confirmation_report;
pub mod gp;
pub mod plate_law;
pub mod power;
pub mod problem;
pub mod report;
pub mod sequential;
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
    /// The caller asked a cancellable search to stop.
    #[error("cancelled")]
    Cancelled,
    /// Requirements the GP meets and the coupled model does not.
    #[error(
        "the coupled model cannot meet `{constraint}`: {:.1} % over its bound in simulation ({detail})",
        100.0 * .excess
    )]
    CoupledInfeasible {
        /// The constraint that fails in simulation.
        constraint: String,
        /// Simulated value / bound − 1.
        excess: f64,
        /// What the simulation shows and what conflicts.
        detail: String,
    },
    /// The sequential GP did not converge.
    #[error(
        "the sequential GP did not converge in {iterations} iterations (last step: design {:.2} %, simulated velocity {:.2} %)",
        100.0 * .design_change,
        100.0 * .velocity_change
    )]
    NotConverged {
        /// Iterations run.
        iterations: usize,
        /// Largest relative size change of the last step.
        design_change: f64,
        /// Relative velocity change of the last step.
        velocity_change: f64,
    },
}
