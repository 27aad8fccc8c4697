//! The integration tests, one module per part of microjet, linked into one test binary.
//!
//! One binary instead of one per file because every integration test links the whole
//! library (with the viewer and rerun trees of the default features): sixteen binaries
//! of ~600 MB each filled a CI machine's disk and spent minutes linking. Run one part
//! with a filter, e.g. `cargo test --test suite plate::`.

mod bad_experiments;
mod bounded;
mod cavity_process;
mod cfd;
mod confirmation;
mod coupled;
mod coupling_oracle;
mod design;
mod energy;
mod flight_device;
mod fuzz_bodies;
mod interrupt;
mod library;
mod orifice;
mod orifice_slip;
mod output;
mod plate;
mod record;
mod regime;
mod robustness;
mod simulate;
mod snapshots;
mod studies_a;
mod studies_b;
mod support;
mod theory;
mod tolerance;
mod uq;
mod viewer;
mod waveform;
