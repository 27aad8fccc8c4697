//! Fuzz target: arbitrary bytes through the experiment loader and, for the inputs
//! it accepts, the device builder, the regime checks and the work estimate — nothing
//! may panic, and no accepted file (without `allow_long_run` or `max_steps`) is over
//! the limits of `experiment::estimate` (the property of `tests/suite/bounded.rs`).
//! Run it with `-timeout=2 -rss_limit_mb=2048`: a slow or memory-hungry input (the
//! loader never simulates) is then a crash too. A first
//! byte of 0 switches to raw device parameters (eight f64 from the remaining bytes)
//! handed to the builder directly, past the loader's checks, so the builder's own
//! validation is exercised on values no checked file can hold.

#![no_main]

use libfuzzer_sys::fuzz_target;

mod body {
    include!("../bodies/experiment_file.rs");
}

fuzz_target!(|data: &[u8]| body::run(data));
