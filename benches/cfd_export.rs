//! Cost of the CFD boundary-condition export of one cycle (issue target: under 10 ms):
//! the Crook device's cycle at Δt = 2.5 µs (294 samples, 1364 Hz) with an orifice
//! profile of N_o = 20 nodes and 36 points per ring, formatted in memory and written
//! to a temporary directory. Run with `cargo bench --bench cfd_export`.

use criterion::{Criterion, criterion_group, criterion_main};
use microjet::output::cfd::{CfdOptions, CfdSeries, cfd_files, write_cfd_export};
use std::f64::consts::PI;
use std::hint::black_box;

fn one_cycle() -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<Vec<f64>>) {
    let f: f64 = 1364.0;
    let n = (1.0 / f / 2.5e-6).round() as usize;
    let times: Vec<f64> = (0..=n).map(|i| 0.1 + i as f64 * 2.5e-6).collect();
    let mean: Vec<f64> = times
        .iter()
        .map(|t| 30.0 * (2.0 * PI * f * t).sin())
        .collect();
    let radius = 0.5e-3;
    let radii: Vec<f64> = (0..20).map(|j| j as f64 * radius / 19.0).collect();
    let profiles = mean
        .iter()
        .map(|u| {
            radii
                .iter()
                .map(|r| 2.0 * u * (1.0 - (r / radius).powi(2)))
                .collect()
        })
        .collect();
    (times, mean, radii, profiles)
}

fn cfd_export(c: &mut Criterion) {
    let (times, mean, radii, profiles) = one_cycle();
    let series = CfdSeries {
        times: &times,
        mean_velocity: &mean,
        radii: &radii,
        profiles: &profiles,
    };
    let options = CfdOptions::default();
    c.bench_function("cfd_export/format_one_cycle", |b| {
        b.iter(|| {
            black_box(
                cfd_files(black_box(&series), &options)
                    .expect("valid")
                    .len(),
            )
        })
    });
    let root = tempfile::tempdir().expect("temporary directory");
    let dir = root.path().join("cfd");
    c.bench_function("cfd_export/write_one_cycle", |b| {
        b.iter(|| write_cfd_export(black_box(&series), &options, &dir).expect("written"))
    });
}

criterion_group!(benches, cfd_export);
criterion_main!(benches);
