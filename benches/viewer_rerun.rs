//! Cost of what the viewer re-runs after an edit of the Fig. 3 study (issue 11's target:
//! one sweep point under 50 ms): `experiments/fig3_orifice_radius.toml` as shipped but for
//! its sweep, cut to two orifice radii around the crossing (0.45 and 0.55 mm, one point on
//! each core) and no sensitivity sweeps. Each point is a coupled run to periodic state,
//! its stiff-cavity twin and the vacuum reference, through `experiment::run` exactly as
//! the viewer's runner calls it (figures and report built, nothing written).
//! Run with `cargo bench --profile dev --bench viewer_rerun` (the profile the viewer
//! runs in) or without `--profile dev` for the release build.

use criterion::{Criterion, criterion_group, criterion_main};
use microjet::experiment::{self, NoProgress, load};
use std::hint::black_box;
use std::path::Path;

/// The shipped Fig. 3 file with its sweep cut to the two points of a quick re-run.
fn two_point_fig3() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/fig3_orifice_radius.toml");
    let text = std::fs::read_to_string(&path).expect("the shipped Fig. 3 file");
    let mut out = String::new();
    for line in text.lines() {
        let line = if line.starts_with("range_mm") {
            "range_mm = { from = 0.45, to = 0.55, points = 2 }"
        } else if line.starts_with("sensitivity_frequencies") {
            "sensitivity_frequencies = []"
        } else if line.starts_with("sensitivity_fields_v_per_um") {
            "sensitivity_fields_v_per_um = []"
        } else {
            line
        };
        out.push_str(line);
        out.push('\n');
    }
    out
}

fn viewer_rerun(c: &mut Criterion) {
    let path = Path::new("fig3_two_points.toml");
    let exp = load::parse(&two_point_fig3(), path).expect("the edited file loads");
    let mut group = c.benchmark_group("viewer_rerun");
    group.sample_size(20);
    group.bench_function("fig3_two_points", |b| {
        b.iter(|| {
            let out = experiment::run(&exp, &NoProgress).expect("runs");
            black_box(out.quantities.len())
        })
    });
    group.finish();
}

criterion_group!(benches, viewer_rerun);
criterion_main!(benches);
