//! The Fig. 5 figure: Ū(t) of every radius on common axes, the peak and, where it
//! oscillates, the inflow after the puff.

use super::StepResponseResult;
use crate::experiment::spec::{ExperimentFile, StepResponseSpec};
use crate::experiment::studies::common::sig;
use crate::figure::{Axis, Figure, Marker, Panel, Series};

/// The figure.
pub fn figures(f: &ExperimentFile, _: &StepResponseSpec, r: &StepResponseResult) -> Vec<Figure> {
    vec![runs(f, r)]
}

/// The 2×2 figure of Fig. 5 (a–d), one panel per radius on common axes.
fn runs(f: &ExperimentFile, r: &StepResponseResult) -> Figure {
    let (results, r20, duration) = (&r.radii, r.eq20_threshold_radius, r.duration);
    let (mut lo, mut hi) = (0.0f64, 0.0f64);
    for r in results {
        for p in &r.points {
            lo = lo.min(p[1]);
            hi = hi.max(p[1]);
        }
    }
    let pad = 0.05 * (hi - lo).max(f64::MIN_POSITIVE);
    let panels = results
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let letter = (b'a' + (i % 26) as u8) as char;
            let osc = r.oscillates;
            let mut panel = Panel::new(
                format!(
                    "{letter}) R_o = {} µm ({} Eq. 20's {} µm)",
                    sig(r.radius * 1e6, 3),
                    if r.radius > r20 { "above" } else { "below" },
                    sig(r20 * 1e6, 3)
                ),
                Axis::linear("time t (µs)").with_range(0.0, duration * 1e6),
                Axis::linear("jet velocity Ū (m/s)").with_range(lo - pad, hi + pad),
            )
            .with_series(
                Series::line(
                    format!("R_o = {} µm", sig(r.radius * 1e6, 3)),
                    r.points.clone(),
                )
                .with_color(0),
            )
            .with_marker(Marker::hline(0.0, "Ū = 0"))
            .with_marker(
                Marker::point(
                    r.puff.peak_time * 1e6,
                    r.puff.peak,
                    format!(
                        "peak {} m/s at {} µs",
                        sig(r.puff.peak, 3),
                        sig(r.puff.peak_time * 1e6, 3)
                    ),
                )
                .with_color(1),
            );
            if osc {
                panel = panel.with_marker(
                    Marker::point(
                        r.puff.min_after_time * 1e6,
                        r.puff.min_after,
                        format!("inflow {} m/s (Helmholtz)", sig(r.puff.min_after, 3)),
                    )
                    .with_color(3),
                );
            }
            panel
        })
        .collect();
    let cols = if results.len() > 1 { 2 } else { 1 };
    Figure::grid(
        f.id.clone(),
        f.title.clone(),
        (results.len().div_ceil(cols), cols),
        panels,
    )
}
