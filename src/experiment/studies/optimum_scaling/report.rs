//! The Figs. 7–8 report: the search, the correction factor of every variant at every
//! g, the exponents, the time scales that explain the trend, and the instantaneous
//! limit.

use super::quantities::correction_factor_spread;
use super::{OptimumScalingResult, label};
use crate::experiment::spec::{ExperimentFile, OptimumScalingSpec};
use crate::experiment::studies::common::sig;
use crate::experiment::studies::common::table::Table;
use crate::theory;
use std::fmt::Write;

/// The Markdown section.
pub fn report(f: &ExperimentFile, spec: &OptimumScalingSpec, r: &OptimumScalingResult) -> String {
    let mut report = String::new();
    let _ = writeln!(
        report,
        "Step drive at a fixed field (amplitude ∝ t_p ∝ g, so the deflection ∝ g); optimum by a {}-point sweep of \
         R_o/R_opt(Eq. 27) over [{}, {}] and golden-section refinement to {} relative. Δt = min(plate period, \
         Helmholtz period)/{}.\n",
        spec.radius_ratio.points,
        spec.radius_ratio.from,
        spec.radius_ratio.to,
        spec.radius_tolerance,
        f.grid.steps_per_period
    );
    let mut header = vec!["g (µm)".to_string(), "Eq. 27 R_opt (µm)".to_string()];
    header.extend(r.variants.iter().map(|v| format!("c: {}", label(*v))));
    header.push("Ū_opt (m/s), critical damping".to_string());
    let mut table = Table::new(header);
    for (k, o) in r.optima[0].iter().enumerate() {
        let mut row = vec![sig(o.g * 1e6, 4), sig(o.eq27 * 1e6, 4)];
        row.extend(r.optima.iter().map(|pv| sig(pv[k].radius / pv[k].eq27, 4)));
        row.push(sig(o.velocity, 4));
        table.row(row);
    }
    report.push_str(&table.to_string());
    let (mean, spread) = correction_factor_spread(r);
    let _ = writeln!(
        report,
        "\nCorrection factor over g: mean {}, spread {} (max − min). Eq. 20/Eq. 27 threshold ratio at c = 1: \
         the Helmholtz-limited orifice is (64/12)^(1/6) = {} times smaller than Eq. 27's.\n",
        sig(mean, 4),
        sig(spread, 3),
        sig(theory::optimum_to_threshold_radius_ratio(), 4)
    );
    let _ = writeln!(
        report,
        "Scaling exponent of Ū_opt (least squares over g):\n"
    );
    let mut exponents = Table::new(["diaphragm", "exponent"]);
    for (v, fit) in r.variants.iter().zip(&r.fits) {
        exponents.row([label(*v), sig(fit.slope, 4)]);
    }
    report.push_str(&exponents.to_string());
    report.push_str(&time_scales(r));
    instantaneous_limit(&mut report, spec, r);
    report
}

/// Why c depends on g: the diaphragm's response time against the orifice's.
fn time_scales(r: &OptimumScalingResult) -> String {
    let mut table = Table::new([
        "g (µm)",
        "plate period T_p (µs)",
        "Helmholtz period at the optimum, Eq. 13 (µs)",
        "T_p / T_H",
        "Eq. 20 threshold (µm)",
    ]);
    for t in &r.time_scales {
        table.row([
            sig(t.g * 1e6, 4),
            sig(t.plate_period * 1e6, 4),
            sig(t.helmholtz_period * 1e6, 4),
            sig(t.plate_period / t.helmholtz_period, 3),
            sig(t.eq20 * 1e6, 4),
        ]);
    }
    format!("\n{table}")
}

/// The correction factor with an instantaneous deflection, and what it explains.
fn instantaneous_limit(report: &mut String, spec: &OptimumScalingSpec, r: &OptimumScalingResult) {
    let Some(inst) = r.optima.last().filter(|_| spec.instantaneous_limit) else {
        return;
    };
    let ci: Vec<f64> = inst.iter().map(|o| o.radius / o.eq27).collect();
    let (lo, hi) = ci
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), c| {
            (a.min(*c), b.max(*c))
        });
    let _ = writeln!(
        report,
        "\nWith an instantaneous deflection (the assumption of Eq. 29) the correction factor is {}–{} at every g:              design independent, as the paper says, and equal to its 1.14. With the real diaphragm it falls at small g:              the plate's period scales as g while the Helmholtz period scales as g^(4/3), so at small scales the              diaphragm is no longer fast against the orifice flow, the pressure jump is spread over the puff, and the              optimum moves to a smaller orifice. The paper's 1.14 is recovered where T_p/T_H is small (large g);              more damping (a slower diaphragm) lowers c further, less damping raises it. The same mechanism bends              the scaling exponent above 1/3 at small g (Fig. 8).",
        sig(lo, 4),
        sig(hi, 4)
    );
}
