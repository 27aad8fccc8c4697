//! Fuzz target: arbitrary bytes through the waveform-CSV reader and, for the tables it
//! accepts, the tabulated waveform at times around and between its samples — nothing
//! may panic, and an accepted table interpolates within the range of its samples.
//! Seed with `tests/bad_waveforms`:
//!   cargo +nightly fuzz run waveform_csv fuzz/corpus/waveform_csv tests/bad_waveforms

#![no_main]

use libfuzzer_sys::fuzz_target;

mod body {
    include!("../bodies/waveform_csv.rs");
}

fuzz_target!(|data: &[u8]| body::run(data));
