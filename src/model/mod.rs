//! The physics core: the actuator's subsystems and their coupling.
//!
//! Diaphragm + PZT plate (`laminate`, `plate`, `banded`, `modal`), cavity (`cavity`),
//! orifice (`orifice`), the drive (`drive`), the coupled time-stepping driver
//! (`actuator`), the device definitions (`device`) and the regime checks (`regime`).
//! Nothing here knows about files, plots, rerun or egui.

pub mod actuator;
pub mod air;
pub mod banded;
pub mod cavity;
pub mod device;
pub mod drive;
pub mod laminate;
pub mod lanes;
pub mod modal;
pub mod orifice;
pub mod plate;
pub mod regime;
pub mod tridiagonal;
pub mod twisted_penta;
