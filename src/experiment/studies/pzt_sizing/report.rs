//! The PZT-sizing report: the setting, every variant, what they show, the headline
//! and its reasons, the paper's optimum, and the sensitivities; and the warnings.

use super::compute::{CONSTRAINTS, METRICS};
use super::{Located, PztSizingResult, SensitivityCase, Variant, constraint_name, metric_name};
use super::{MM, PAPER_OPTIMUM as PAPER, UM};
use crate::experiment::spec::{
    DeflectionMetric, DriveConstraint, ExperimentFile, PztSizingSpec, SizingSearch,
};
use crate::experiment::studies::common::sig;
use crate::experiment::studies::common::text::signed;
use crate::experiment::studies::pzt_sizing::{Search, voltage};
use std::fmt::Write;

/// The Markdown section.
pub fn report(f: &ExperimentFile, spec: &PztSizingSpec, res: &PztSizingResult) -> String {
    let mut r = String::new();
    intro(f, spec, res, &mut r);
    variants_table(res, &mut r);
    what_the_variants_show(spec, res, &mut r);
    headline(spec, res, &mut r);
    against_the_paper(res, &mut r);
    sensitivity(spec, res, &mut r);
    r
}

/// The warning of a headline optimum on the end of its range.
pub fn warnings(_: &ExperimentFile, _: &PztSizingSpec, res: &PztSizingResult) -> Vec<String> {
    let headline = &res.headline;
    let mut warnings = vec![];
    if headline.thickness_at_bound || headline.radius_at_bound {
        warnings.push(format!(
            "the headline PZT optimum lies on the end of the searched range (t_p {} µm, R_p {} mm): widen pzt_sizing.thickness_um / radius_mm",
            sig(headline.thickness / UM, 4),
            sig(headline.radius / MM, 4)
        ));
    }
    warnings
}

/// How a search is named in the variants table.
fn search_label(search: Search, actual_t_um: f64, actual_r_mm: f64) -> String {
    match search {
        Search::ThicknessOnly => format!("t_p only (R_p = {} mm)", sig(actual_r_mm, 3)),
        Search::RadiusOnly => format!("R_p only (t_p = {} µm)", sig(actual_t_um, 3)),
        Search::Pair => "one at a time (both 1-D optima)".into(),
        Search::Joint => "joint (2-D)".into(),
    }
}

/// How a sensitivity row is named.
fn case_name(c: &SensitivityCase) -> String {
    match *c {
        SensitivityCase::Grid { nodes, study_nodes } => {
            format!("plate grid N_d = {nodes} (study: {study_nodes})")
        }
        SensitivityCase::PoissonRatio {
            poisson_ratio,
            model,
        } => format!(
            "laminate ν_e = {} (model: D12/D11 = {})",
            sig(poisson_ratio, 3),
            sig(model, 4)
        ),
    }
}

/// The device, the drive and what the actual PZT does.
fn intro(f: &ExperimentFile, spec: &PztSizingSpec, res: &PztSizingResult, r: &mut String) {
    let (t_um, r_mm) = (res.actual.0 / UM, res.actual.1 / MM);
    let actual = res.actual;
    let actual_response = res.actual_response;
    let (device_name, rd, td) = (&res.device_name, res.diaphragm.0, res.diaphragm.1);
    let v_field = voltage(spec, DriveConstraint::FixedField, actual.0);
    let _ = writeln!(
        r,
        "Static (DC) deflection of the {} diaphragm (R_d = {} mm, t_d = {} µm) under the PZT voltage alone, \
         on N_d = {} plate nodes. At {} V/µm ({} V across the actual {} µm PZT of radius {} mm) the actual PZT \
         deflects the centre by {} µm and sweeps {} mm³.\n",
        device_name,
        sig(rd / MM, 3),
        sig(td / UM, 3),
        f.grid.diaphragm_nodes,
        sig(spec.field_v_per_um, 3),
        sig(v_field, 3),
        sig(t_um, 3),
        sig(r_mm, 3),
        sig(v_field * actual_response.centre / UM, 3),
        sig(v_field * actual_response.swept_volume / (MM * MM * MM), 3),
    );
    let _ = writeln!(
        r,
        "Every variant, each optimum refined by golden-section search (tolerances {} µm, {} mm) from the bracket \
         of the coarse sweep; \"gain\" is the metric at the optimum over the metric of the actual PZT under the \
         same constraint; \"bound\" marks an optimum on the end of the searched range (no interior maximum).\n",
        sig(spec.thickness_tolerance_um, 2),
        sig(spec.radius_tolerance_mm, 2)
    );
}

/// Every variant with its optimum, gain and value.
fn variants_table(res: &PztSizingResult, r: &mut String) {
    let (t_um, r_mm) = (res.actual.0 / UM, res.actual.1 / MM);
    let (variants, headline) = (&res.variants, &res.headline);
    let _ = writeln!(
        r,
        "| constraint | maximised | search | t_p (µm) | R_p (mm) | gain | value at optimum |\n|---|---|---|---|---|---|---|"
    );
    let order = [
        Search::ThicknessOnly,
        Search::RadiusOnly,
        Search::Pair,
        Search::Joint,
    ];
    for c in CONSTRAINTS {
        for m in METRICS {
            for search in order {
                let Some(v) = variants
                    .iter()
                    .find(|v| v.constraint == c && v.metric == m && v.search == search)
                else {
                    continue;
                };
                let bound = |b: bool| if b { " (bound)" } else { "" };
                let value = match m {
                    DeflectionMetric::Centre => format!("w(0) = {} µm", sig(v.value / UM, 4)),
                    DeflectionMetric::SweptVolume => {
                        format!("ΔV = {} mm³", sig(v.value / (MM * MM * MM), 4))
                    }
                };
                let is_headline = v.constraint == headline.constraint
                    && v.metric == headline.metric
                    && v.search == headline.search;
                let _ = writeln!(
                    r,
                    "| {} | {} | {}{} | {}{} | {}{} | {} | {} |",
                    constraint_name(c),
                    metric_name(m),
                    search_label(search, t_um, r_mm),
                    if is_headline { " — **headline**" } else { "" },
                    sig(v.thickness / UM, 5),
                    bound(v.thickness_at_bound && search != Search::RadiusOnly),
                    sig(v.radius / MM, 5),
                    bound(v.radius_at_bound && search != Search::ThicknessOnly),
                    sig(v.gain, 4),
                    value
                );
            }
        }
    }
}

/// What the constraints and metrics do to the optima.
fn what_the_variants_show(spec: &PztSizingSpec, res: &PztSizingResult, r: &mut String) {
    let variants = &res.variants;
    let centre_volume_mismatch = res.centre_volume_mismatch;
    let t_min = spec.thickness_um.from;
    let fixed_voltage_at_bound = variants
        .iter()
        .filter(|v| v.constraint == DriveConstraint::FixedVoltage && v.search != Search::RadiusOnly)
        .all(|v| v.thickness_at_bound);
    let _ = write!(r, "\n**What the variants show.** ");
    if fixed_voltage_at_bound {
        let _ = write!(
            r,
            "At a fixed voltage ({} V) every thickness search ends on the thinnest PZT of the range ({} µm): the \
             force E_p·d31·V of a thin layer stays finite while its stiffening vanishes. There the field is {} V/µm, \
             {}× the fixed-field value (soft PZT depoles under a reversing field of ≈ 0.5–1 V/µm), so this \
             \"optimum\" is set by the field the PZT survives: the fixed-field problem in disguise. ",
            sig(spec.voltage_v, 3),
            sig(t_min, 3),
            sig(spec.voltage_v / t_min, 3),
            sig(spec.voltage_v / t_min / spec.field_v_per_um, 3),
        );
    } else {
        let _ = write!(
            r,
            "At a fixed voltage ({} V) some thickness optima are interior to the range (see the table). ",
            sig(spec.voltage_v, 3)
        );
    }
    let _ = writeln!(
        r,
        "The fixed-field variants ({} V/µm) have interior optima and are the physically meaningful ones. At \
         fixed t_p the two constraints apply the same voltage up to a factor, so the radius-only optima do not \
         depend on the constraint. At fixed R_p the centre deflection and the swept volume are both proportional \
         to the slope at R_p (the unloaded inner disk bends into a paraboloid, the annulus's shape is set by that \
         slope), so their thickness-only optima coincide: the two normalised curves differ by at most {:.1e} on \
         this grid, and the best-t_p ridge of the second figure is one curve for both metrics. The joint optimum \
         of each metric is where that ridge crosses the metric's own best-R_p ridge.\n",
        sig(spec.field_v_per_um, 3),
        centre_volume_mismatch,
    );
}

/// The headline variant and why it is the one.
fn headline(spec: &PztSizingSpec, res: &PztSizingResult, r: &mut String) {
    let headline = &res.headline;
    let _ = writeln!(
        r,
        "**Headline: {}, {}, {}** (the `headline_*` fields of the file). The paper's \"Actuator Design\" section \
         says the jet's most important characteristic is its net flux, maximised by making the diaphragm's volume \
         displacement as large as possible: the swept volume is the deflection that matters to the jet. A PZT is \
         limited by the field it sustains, not by a voltage, so the field is what a designer holds fixed. And the \
         paper asks for the PZT *size*, thickness and radius together, which is a joint optimum. Result: \
         t_p = {} µm, R_p = {} mm, giving {}× the metric of the actual PZT under the same constraint.\n",
        constraint_name(headline.constraint),
        metric_name(headline.metric),
        match spec.headline_search {
            SizingSearch::Joint => "optimised jointly",
            SizingSearch::OneAtATime => "optimised one dimension at a time",
        },
        sig(headline.thickness / UM, 4),
        sig(headline.radius / MM, 4),
        sig(headline.gain, 4)
    );
}

/// The headline against the paper's optimum, and the closest variants.
fn against_the_paper(res: &PztSizingResult, r: &mut String) {
    let (t_um, r_mm) = (res.actual.0 / UM, res.actual.1 / MM);
    let (variants, headline) = (&res.variants, &res.headline);
    let (paper_t, paper_r) = (PAPER.thickness_um, PAPER.radius_mm);
    let (half_t, half_r) = (PAPER.thickness_half_um, PAPER.radius_half_mm);
    let dt = headline.thickness / UM - paper_t;
    let dr = headline.radius / MM - paper_r;
    let verdict = |d: f64, tol: f64| if d.abs() <= tol { "within" } else { "outside" };
    let _ = write!(
        r,
        "**Against the paper** ({paper_t} ± {half_t} µm, {paper_r} ± {half_r} mm): the radius is {} mm \
         from {paper_r} mm ({} the paper's ± {half_r} mm); the thickness is {} µm ({:+.1} %) from \
         {paper_t} µm ({} the paper's ± {half_t} µm, which looks like the resolution of the paper's \
         search rather than a modelling uncertainty). ",
        signed(dr, 3),
        verdict(dr, half_r),
        signed(dt, 3),
        100.0 * dt / paper_t,
        verdict(dt, half_t),
    );
    let fixed_field: Vec<&Variant> = variants
        .iter()
        .filter(|v| v.constraint == DriveConstraint::FixedField)
        .collect();
    let describe = |v: &Variant| {
        format!(
            "{}, {}",
            metric_name(v.metric),
            search_label(v.search, t_um, r_mm)
        )
    };
    let closest = |skip: Search, size: fn(&Variant) -> f64, paper: f64| {
        fixed_field
            .iter()
            .filter(|v| v.search != skip)
            .min_by(|a, b| (size(a) - paper).abs().total_cmp(&(size(b) - paper).abs()))
    };
    let closest_t = closest(Search::RadiusOnly, |v| v.thickness / UM, paper_t);
    let closest_r = closest(Search::ThicknessOnly, |v| v.radius / MM, paper_r);
    if let (Some(ct), Some(cr)) = (closest_t, closest_r) {
        let _ = writeln!(
            r,
            "Of all fixed-field variants the thickness closest to 126 µm is {} µm ({}) and the radius closest to \
             10.9 mm is {} mm ({}). Nothing in the file was tuned towards the paper's numbers; the table below \
             shows how far the choices the paper leaves open move the headline.\n",
            sig(ct.thickness / UM, 4),
            describe(ct),
            sig(cr.radius / MM, 4),
            describe(cr),
        );
    }
}

/// The headline on other grids and Poisson ratios.
fn sensitivity(spec: &PztSizingSpec, res: &PztSizingResult, r: &mut String) {
    let headline = &res.headline;
    let rows: Vec<_> = res.sensitivity.iter().map(|(_, s)| *s).collect();
    let sens = rows.as_slice();
    let sens_names: Vec<String> = res.sensitivity.iter().map(|(c, _)| case_name(c)).collect();
    if !sens.is_empty() {
        let _ = writeln!(
            r,
            "| sensitivity of the headline | t_p (µm) | Δt_p (µm) | R_p (mm) | ΔR_p (mm) |\n|---|---|---|---|---|"
        );
        for (name, ((t, tb), (rr, rb))) in sens_names.iter().zip(sens) {
            let _ = writeln!(
                r,
                "| {name} | {}{} | {} | {}{} | {} |",
                sig(t / UM, 5),
                if *tb { " (bound)" } else { "" },
                signed((t - headline.thickness) / UM, 3),
                sig(rr / MM, 5),
                if *rb { " (bound)" } else { "" },
                signed((rr - headline.radius) / MM, 3),
            );
        }
        let n_grid = spec.sensitivity_nodes.len();
        let span = |rows: &[(Located, Located)]| {
            rows.iter().fold(
                (f64::MAX, f64::MIN, f64::MAX, f64::MIN),
                |a, ((t, _), (rr, _))| (a.0.min(*t), a.1.max(*t), a.2.min(*rr), a.3.max(*rr)),
            )
        };
        let _ = write!(
            r,
            "\nThe effective Poisson ratio of the laminate is a choice the paper describes only as \"energy \
             equality\"; the model uses D12/D11 of the two-layer section. "
        );
        if sens.len() > n_grid {
            let (t0, t1, r0, r1) = span(&sens[n_grid..]);
            let _ = write!(
                r,
                "Over the Poisson ratios tried the headline thickness spans {}–{} µm and the radius {}–{} mm. ",
                sig(t0.min(headline.thickness) / UM, 4),
                sig(t1.max(headline.thickness) / UM, 4),
                sig(r0.min(headline.radius) / MM, 4),
                sig(r1.max(headline.radius) / MM, 4),
            );
        }
        if n_grid > 0 {
            let worst = sens[..n_grid]
                .iter()
                .map(|((t, _), _)| (t - headline.thickness).abs())
                .fold(0.0, f64::max);
            let _ = write!(
                r,
                "Across the grids the thickness moves by at most {} µm. ",
                sig(worst / UM, 2)
            );
        }
        let _ = writeln!(
            r,
            "The drive level (field or voltage) and d31 only scale the deflection: the plate is linear, so they \
             cannot move any optimum."
        );
    }
}
