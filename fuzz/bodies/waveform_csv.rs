// The waveform_csv fuzz target's body, included by fuzz/fuzz_targets/waveform_csv.rs and
// by the test suite (tests/suite/fuzz_bodies.rs): see fuzz/bodies/experiment_file.rs.

use microjet::input::waveform_csv::parse_waveform_csv;
use microjet::model::drive::Waveform;
use std::path::Path;
use std::sync::Arc;

pub fn run(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(table) = parse_waveform_csv(text, Path::new("fuzz.csv")) else {
        return;
    };
    let (lo, hi) = table
        .volts()
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    let times = table.times().to_vec();
    let drive = Waveform::Tabulated(Arc::new(table));
    assert!(drive.validate().is_ok());
    for w in times.windows(2) {
        for t in [w[0] - 1.0, w[0], 0.5 * (w[0] + w[1]), w[1], w[1] + 1.0] {
            let v = drive.voltage(t);
            // Linear interpolation stays within the samples (up to round-off).
            let slack = 1e-12 * lo.abs().max(hi.abs());
            assert!(v.is_finite() || (hi - lo).is_infinite(), "{v}");
            assert!(v >= lo - slack && v <= hi + slack || !v.is_finite(), "{v} outside [{lo}, {hi}]");
        }
    }
}
