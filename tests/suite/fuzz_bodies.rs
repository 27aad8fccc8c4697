//! The fuzz targets' bodies (fuzz/bodies/), compiled with the suite and run over their
//! seed files. The fuzz crate is a workspace of its own that `cargo test` and CI do not
//! build, so a change of the core API once broke its targets unseen; compiled here, it
//! cannot. Run over every shipped experiment, every bad experiment, the fuzz seeds and
//! every bad waveform, the properties the fuzzer checks (no panic; an accepted file is
//! estimated and under the work limits; an accepted table interpolates within its
//! samples) hold on the inputs it starts from.

use crate::support::corpus_files;
use std::path::Path;

mod experiment_file {
    include!("../../fuzz/bodies/experiment_file.rs");
}

mod waveform_csv {
    include!("../../fuzz/bodies/waveform_csv.rs");
}

/// Every file's bytes in the repository folder `dir` with extension `ext`.
fn files(dir: &str, ext: &str) -> Vec<Vec<u8>> {
    corpus_files(dir, ext)
        .iter()
        .map(|p| std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display())))
        .collect()
}

#[test]
fn the_experiment_file_body_holds_on_its_seeds() {
    let mut inputs = Vec::new();
    for dir in [
        "experiments",
        "tests/bad_experiments",
        "fuzz/seeds/experiment_file",
    ] {
        inputs.extend(files(dir, "toml"));
    }
    assert!(inputs.len() > 100, "{} seed files", inputs.len());
    for data in &inputs {
        experiment_file::run(data);
    }
    // The raw-parameter mode (first byte 0): the presets with their own parameters
    // (no f64 given), and every parameter zero, negative or non-finite.
    for preset in [0.0f64, 1.0] {
        experiment_file::run(&[[0u8].as_slice(), &preset.to_le_bytes()].concat());
        for value in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e300] {
            let mut data = vec![0u8];
            data.extend(preset.to_le_bytes());
            for _ in 0..16 {
                data.extend(value.to_le_bytes());
            }
            experiment_file::run(&data);
        }
    }
}

#[test]
fn the_waveform_body_holds_on_its_seeds() {
    let mut inputs = files("tests/bad_waveforms", "csv");
    assert!(inputs.len() > 5, "{} seed files", inputs.len());
    // One table the reader accepts, so that the interpolation checks run too.
    let valid = "t_s,voltage_v\n0,0\n1e-3,10\n2e-3,-10\n3e-3,0\n";
    let parsed = microjet::input::waveform_csv::parse_waveform_csv(valid, Path::new("ok.csv"));
    assert!(parsed.is_ok(), "{parsed:?}");
    inputs.push(valid.as_bytes().to_vec());
    for data in &inputs {
        waveform_csv::run(data);
    }
}
