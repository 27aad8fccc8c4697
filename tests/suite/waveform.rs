//! Drive waveforms: the tabulated waveform read from CSV against the sine it samples
//! (interpolation error ∝ Δt², observed order ≈ 2, on the voltage and on a coupled run
//! of the Crook device), and the corpus of broken waveform files in
//! `tests/bad_waveforms/`, each listing with `# expect: TEXT` what the error must say.

use microjet::input::waveform_csv::{parse_waveform_csv, read_waveform_csv};
use microjet::model::actuator::{Actuator, Sample, SimulationConfig};
use microjet::model::device::Device;
use microjet::model::drive::Waveform;
use microjet::output::csv::format_f64;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::support::{assert_second_order, observed_orders};

/// CSV text of `amplitude·sin(2πft)` sampled every `dt` over [0, t_end].
fn sine_csv(amplitude: f64, frequency: f64, dt: f64, t_end: f64) -> String {
    let mut text = String::from("# sampled sine\nt_s,voltage_v\n");
    let n = (t_end / dt).round() as usize;
    for i in 0..=n {
        let t = i as f64 * dt;
        let v = amplitude * (2.0 * PI * frequency * t).sin();
        text.push_str(&format!("{},{}\n", format_f64(t), format_f64(v)));
    }
    text
}

fn tabulated(text: &str) -> Waveform {
    let table = parse_waveform_csv(text, Path::new("sine.csv")).expect("valid CSV");
    Waveform::Tabulated(Arc::new(table))
}

#[test]
fn csv_sampled_from_a_sine_reproduces_its_voltage_at_second_order() {
    let (amplitude, frequency) = (20.0, 1364.0);
    let period = 1.0 / frequency;
    let mut errors = vec![];
    for n in [16, 32, 64, 128] {
        let dt = period / n as f64;
        let drive = tabulated(&sine_csv(amplitude, frequency, dt, period));
        let sine = Waveform::Sine {
            amplitude,
            frequency,
        };
        let max = (0..4000)
            .map(|i| (i as f64 + 0.37) / 4000.0 * period)
            .map(|t| (drive.voltage(t) - sine.voltage(t)).abs())
            .fold(0.0, f64::max);
        // Linear interpolation of A sin ωt errs by at most A(ωΔt)²/8.
        let bound = amplitude * (2.0 * PI * frequency * dt).powi(2) / 8.0;
        assert!(max <= bound * (1.0 + 1e-9), "n = {n}: {max} > {bound}");
        assert!(
            max > 0.9 * bound,
            "n = {n}: {max} well below the bound {bound}"
        );
        errors.push(max / amplitude);
    }
    assert_second_order("tabulated sine voltage", &errors);
}

/// Jet velocities of the Crook device driven by `drive` for two periods at Δt = 2.5 µs.
fn crook_jet(drive: &Waveform, t_end: f64) -> Vec<f64> {
    let mut actuator = Actuator::new(Device::crook(), SimulationConfig::new(2.5e-6)).unwrap();
    let mut jet = vec![];
    actuator
        .run(drive, t_end, &mut |s: &Sample, _: &Actuator| {
            jet.push(s.jet_velocity)
        })
        .unwrap();
    jet
}

#[test]
fn csv_sampled_from_a_sine_reproduces_the_sine_run() {
    let device = Device::crook();
    let (amplitude, frequency) = (device.reference_voltage(), 1364.0);
    let t_end = 2.0 / frequency;
    let reference = crook_jet(
        &Waveform::Sine {
            amplitude,
            frequency,
        },
        t_end,
    );
    let peak = reference.iter().fold(0.0_f64, |m, u| m.max(u.abs()));
    let mut errors = vec![];
    // Table spacings of 16, 8 and 4 solver steps (2.5 µs): the table's interpolation
    // error, not the solver's, is what differs between the runs.
    for spacing in [40e-6, 20e-6, 10e-6] {
        let jet = crook_jet(
            &tabulated(&sine_csv(amplitude, frequency, spacing, t_end)),
            t_end,
        );
        assert_eq!(jet.len(), reference.len());
        let max = jet
            .iter()
            .zip(&reference)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        errors.push(max / peak);
    }
    println!(
        "peak Ū {peak:.3} m/s; orders {:?}",
        observed_orders(&errors)
    );
    assert!(
        errors[2] < 2e-3,
        "spacing 10 µs: relative error {}",
        errors[2]
    );
    assert_second_order("tabulated sine run, max |ΔŪ|/Ū_peak", &errors);
    // Sampled at the solver's own step the table is the sine at every time the solver
    // looks at: the runs agree to round-off.
    let same = crook_jet(
        &tabulated(&sine_csv(amplitude, frequency, 2.5e-6, t_end)),
        t_end,
    );
    let max = same
        .iter()
        .zip(&reference)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(max <= 1e-9 * peak, "table at Δt: {max}");
}

#[test]
fn waveform_file_is_read_from_disk() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("drive.csv");
    std::fs::write(&path, "t_us,voltage_v\n0,0\n5,2\n10,0\n").unwrap();
    let drive = Waveform::Tabulated(Arc::new(read_waveform_csv(&path).unwrap()));
    assert_eq!(drive.voltage(2.5e-6), 1.0);
    assert_eq!(drive.voltage(20e-6), 0.0);
    let missing = dir.path().join("absent.csv");
    let e = read_waveform_csv(&missing).unwrap_err().to_string();
    assert!(e.contains("cannot read") && e.contains("absent.csv"), "{e}");
}

fn corpus() -> Vec<PathBuf> {
    crate::support::corpus_files("tests/bad_waveforms", "csv")
}

#[test]
fn every_bad_waveform_file_is_rejected_with_its_message() {
    let files = corpus();
    assert!(files.len() >= 12, "only {} bad files", files.len());
    let mut failures = vec![];
    for path in &files {
        let text = std::fs::read_to_string(path).unwrap();
        let expects: Vec<&str> = text
            .lines()
            .filter_map(|l| l.strip_prefix("# expect: "))
            .collect();
        assert!(
            !expects.is_empty(),
            "{} lists no expectation",
            path.display()
        );
        match read_waveform_csv(path) {
            Ok(_) => failures.push(format!("{}: accepted", path.display())),
            Err(e) => {
                let shown = e.to_string();
                let name = path.file_name().unwrap().to_string_lossy();
                if !shown.contains(name.as_ref()) {
                    failures.push(format!("{name}: message does not name the file: {shown}"));
                }
                for expect in expects {
                    if !shown.contains(expect) {
                        failures.push(format!("{name}: `{shown}` lacks `{expect}`"));
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
