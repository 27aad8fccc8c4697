//! Exact solutions the solvers are verified against (DESIGN.md §5).
//!
//! Kept in the library, not only in tests, so users can check their own grids and
//! devices against them.

pub mod helmholtz;
pub mod plate;
pub mod slip;
pub mod womersley;
