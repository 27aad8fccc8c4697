//! Study kind `design`: the geometric-programming design optimiser (`crate::design`)
//! run from an experiment file.
//!
//! Three studies (`[design] study = …`):
//! * `helmholtz_orifice` — for fixed geometries (the Crook device and the g-scaled
//!   pressure-jump device at every g of Fig. 7), the orifice radius Clarabel picks under
//!   the Helmholtz limit ζ ≥ ζ_min, against Eq. 20/32, and the velocity-optimal radius
//!   it picks without that limit (max of min(Eq. 26, Eq. 24)), against Eq. 27; their
//!   ratio and the paper's 1.5 of Eq. 33.
//! * `actuator` — the full problem (flight-scale requirements): the optimum, its active
//!   constraints and sensitivities, a brute-force check, and the coupled simulation of
//!   the optimum under its voltage step; the design drawn to scale.
//! * `pareto` — the optimal velocity against the response-time bound and against ζ_min.
//!
//! Result ids are `design.<name>.*` for a study id `design_<name>`.

use super::common::{par_map, sig};
use crate::demands::{FlightConditions, TargetingAssumptions, demands};
use crate::design::brute::{BruteForceSettings, brute_force};
use crate::design::problem::{Bounds, DesignProblem, H, L, RD, RO, Requirements, TD};
use crate::design::report;
use crate::design::verify::{SimulationSettings, simulate};
use crate::design::{DesignError, DesignSolution};
use crate::experiment::load::build_device;
use crate::experiment::spec::{DesignSpec, DesignStudy, DeviceSpec, Preset};
use crate::experiment::{Context, Experiment, StudyError, StudyOutput};
use crate::figure::{Axis, Figure, Marker, Panel, Series};
use crate::model::device::{DRIVE_FIELD, Device};
use crate::output::results::Quantity;
use crate::theory;
use std::fmt::Write;

/// Relative resolution of an optimum (Clarabel's default gap tolerances, in ln U): a
/// dual or a front slope below it is zero.
const SOLVER_RESOLUTION: f64 = 1e-6;

/// Runs the study.
pub fn run(ctx: &Context<'_>) -> Result<StudyOutput, StudyError> {
    let spec = ctx
        .experiment
        .file
        .design
        .as_ref()
        .ok_or_else(|| ctx.analysis_error("missing [design] table"))?;
    match spec.study {
        DesignStudy::HelmholtzOrifice => helmholtz(ctx, spec),
        DesignStudy::Actuator => actuator(ctx, spec),
        DesignStudy::Pareto => pareto(ctx, spec),
    }
}

/// Result-id prefix of a study: `design_flight` → `design.flight`.
pub fn result_prefix(study_id: &str) -> String {
    match study_id.strip_prefix("design_") {
        Some(rest) if !rest.is_empty() => format!("design.{rest}"),
        _ => format!("design.{study_id}"),
    }
}

fn analysis(exp: &Experiment, message: impl Into<String>) -> StudyError {
    StudyError::Analysis {
        study: exp.file.id.clone(),
        message: message.into(),
    }
}

fn design_error(exp: &Experiment, e: DesignError) -> StudyError {
    match e {
        DesignError::Model(source) => StudyError::Model {
            study: exp.file.id.clone(),
            source,
        },
        other => analysis(exp, other.to_string()),
    }
}

/// The requirements of an experiment file, in SI units, for its own device.
pub fn requirements(exp: &Experiment) -> Result<Requirements, StudyError> {
    let f = &exp.file;
    let spec = f
        .design
        .as_ref()
        .ok_or_else(|| analysis(exp, "missing [design] table"))?;
    let template =
        build_device(&f.device, f.grid.diaphragm_nodes).map_err(|source| StudyError::Model {
            study: f.id.clone(),
            source,
        })?;
    requirements_for(exp, spec, template)
}

fn requirements_for(
    exp: &Experiment,
    spec: &DesignSpec,
    mut template: Device,
) -> Result<Requirements, StudyError> {
    let f = &exp.file;
    let model = |source| StudyError::Model {
        study: f.id.clone(),
        source,
    };
    let r = &spec.requirements;
    let demand = match &spec.flight {
        Some(fl) => {
            let flight = FlightConditions {
                freestream_velocity: fl.freestream_velocity,
                friction_velocity: fl.friction_velocity,
                kinematic_viscosity: fl.kinematic_viscosity_mm2_per_s * 1e-6,
            };
            // The gas in the actuator is the flight's air.
            template.air.kinematic_viscosity = flight.kinematic_viscosity;
            Some(demands(&flight, &TargetingAssumptions::PAPER).map_err(model)?)
        }
        None => None,
    };
    let wall = |v: Option<f64>| v.zip(demand).map(|(v, d)| v * d.wall_unit);
    let b = &spec.bounds;
    let um = |v: Option<[f64; 2]>| v.map(|[lo, hi]| (lo * 1e-6, hi * 1e-6));
    let ranges = [
        um(b.orifice_radius_um),
        um(b.orifice_length_um),
        um(b.cavity_height_um),
        um(b.diaphragm_radius_um),
        um(b.diaphragm_thickness_um),
    ];
    let bounds = Bounds {
        lower: ranges.map(|r| r.map(|(lo, _)| lo)),
        upper: ranges.map(|r| r.map(|(_, hi)| hi)),
    };
    Ok(Requirements {
        drive_field: f.drive.field_v_per_um.map_or(DRIVE_FIELD, |e| e * 1e6),
        damping_factor: f.device.damping_factor.unwrap_or(1.0),
        diaphragm_nodes: f.grid.diaphragm_nodes,
        min_damping_ratio: r.min_damping_ratio,
        max_orifice_diameter: wall(r.max_orifice_diameter_wall_units),
        max_diaphragm_diameter: wall(r.max_diaphragm_diameter_wall_units),
        max_knudsen: r.max_knudsen,
        max_area_ratio: r.max_area_ratio,
        min_length_to_radius: r.min_length_to_radius,
        max_response_time: r
            .max_response_time_burst_periods
            .zip(demand)
            .map(|(k, d)| k * d.burst_period),
        diaphragm_response_radians: r.diaphragm_response_radians.unwrap_or(0.0),
        min_mode1_frequency: r
            .min_mode1_frequency_burst_multiples
            .zip(demand)
            .map(|(k, d)| k * d.burst_frequency_hz),
        max_deflection_to_thickness: r.max_deflection_to_thickness,
        max_compression: r.max_compression,
        max_drive_voltage: r.max_drive_voltage_v,
        bounds,
        fixed: [None; 5],
        puff_time: spec.puff_time,
        back_pressure: spec.back_pressure,
        inviscid_cap: spec.inviscid_cap,
        max_refinements: spec.max_refinements,
        refinement_tolerance: spec.refinement_tolerance,
        template,
    })
}

/// The design problem of an experiment file (the `design` binary uses it).
pub fn problem(exp: &Experiment) -> Result<DesignProblem, StudyError> {
    DesignProblem::new(requirements(exp)?).map_err(|e| design_error(exp, e))
}

fn solve(exp: &Experiment, p: &DesignProblem) -> Result<DesignSolution, StudyError> {
    p.solve().map_err(|e| design_error(exp, e))
}

// ---------------------------------------------------------------------------------
// helmholtz_orifice

struct Geometry {
    name: String,
    g_um: Option<f64>,
    device: Device,
}

fn helmholtz(ctx: &Context<'_>, spec: &DesignSpec) -> Result<StudyOutput, StudyError> {
    let exp = ctx.experiment;
    let f = &exp.file;
    let h = spec
        .helmholtz
        .as_ref()
        .ok_or_else(|| ctx.analysis_error("missing [design.helmholtz] table"))?;
    let prefix = result_prefix(&f.id);
    let nodes = f.grid.diaphragm_nodes;
    let mut geometries = vec![];
    if h.crook {
        let spec = DeviceSpec {
            preset: Preset::Crook,
            ..f.device.clone()
        };
        let spec = DeviceSpec {
            g_um: None,
            damping_factor: None,
            ..spec
        };
        geometries.push(Geometry {
            name: "Crook et al.".into(),
            g_um: None,
            device: build_device(&spec, nodes).map_err(|e| ctx.model_error(e))?,
        });
    }
    for &g in &h.g_um {
        let spec = DeviceSpec {
            preset: Preset::PressureJump,
            g_um: Some(g),
            ..f.device.clone()
        };
        geometries.push(Geometry {
            name: format!("g = {} µm", sig(g, 4)),
            g_um: Some(g),
            device: build_device(&spec, nodes).map_err(|e| ctx.model_error(e))?,
        });
    }
    let zeta = spec
        .requirements
        .min_damping_ratio
        .ok_or_else(|| ctx.analysis_error("min_damping_ratio is required"))?;
    ctx.progress.set_total(geometries.len() as u64);
    struct Row {
        helmholtz: f64,
        optimal: f64,
        eq20: f64,
        eq27: f64,
    }
    let rows = par_map(ctx, &geometries, |geo| {
        let d = &geo.device;
        let mut req = requirements_for(exp, spec, d.clone())?;
        // Only the orifice radius is free; the Helmholtz study asks nothing else.
        req.fixed = [
            None,
            Some(d.orifice.length),
            Some(d.cavity_height),
            Some(d.diaphragm.radius),
            Some(d.diaphragm.thickness),
        ];
        req.bounds = Bounds::default();
        req.max_orifice_diameter = None;
        req.max_diaphragm_diameter = None;
        req.max_knudsen = None;
        req.max_area_ratio = None;
        req.min_length_to_radius = None;
        req.max_response_time = None;
        req.min_mode1_frequency = None;
        req.max_deflection_to_thickness = None;
        req.max_compression = None;
        req.max_drive_voltage = None;
        req.inviscid_cap = true;
        req.min_damping_ratio = Some(zeta);
        let limited = DesignProblem::new(req.clone()).map_err(|e| design_error(exp, e))?;
        let limited = solve(exp, &limited)?;
        req.min_damping_ratio = None;
        let free = DesignProblem::new(req).map_err(|e| design_error(exp, e))?;
        let free = solve(exp, &free)?;
        let v = d.cavity_volume();
        let air = d.air;
        let l = d.orifice.length;
        Ok(Row {
            helmholtz: limited.design.orifice_radius,
            optimal: free.design.orifice_radius,
            eq20: theory::helmholtz_threshold_radius(&air, l, v).map_err(|e| ctx.model_error(e))?
                * zeta.powf(-1.0 / 3.0),
            eq27: theory::optimal_orifice_radius(&air, l, v).map_err(|e| ctx.model_error(e))?,
        })
    })?;
    let c = h.correction_factor;
    let model_ratio = theory::optimum_to_threshold_radius_ratio();
    let paper_ratio =
        theory::velocity_optimum_to_threshold_ratio(c).map_err(|e| ctx.model_error(e))?;
    let mut quantities = vec![];
    let mut warnings = vec![];
    let mut worst_eq20: f64 = 0.0;
    let mut worst_eq27: f64 = 0.0;
    let mut report_md = format!(
        "For each fixed geometry only R_o is free. Clarabel maximises U subject to U <= Eq. 26 and U <= Eq. 24 \
         (so without further limits it lands on their crossing, Eq. 27) and, for the Helmholtz-limited orifice, \
         zeta >= {} (Eq. 19; zeta = 1 is Eq. 20, zeta >= zeta_min is Eq. 32 with c = zeta_min^(-1/3)). \
         The pressure jump does not move either radius (it scales both estimates alike), so the back pressure \
         is left out here.\n\n\
         | geometry | Helmholtz-limited R_o, GP (µm) | Eq. 20/32 (µm) | velocity-optimal R_o, GP (µm) | Eq. 27 (µm) | c x Eq. 27 (µm) | GP ratio | c x GP ratio |\n\
         |---|---|---|---|---|---|---|---|\n",
        sig(zeta, 3)
    );
    for (geo, r) in geometries.iter().zip(&rows) {
        worst_eq20 = worst_eq20.max((r.helmholtz / r.eq20 - 1.0).abs());
        worst_eq27 = worst_eq27.max((r.optimal / r.eq27 - 1.0).abs());
        let ratio = r.optimal / r.helmholtz;
        let _ = writeln!(
            report_md,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            geo.name,
            sig(r.helmholtz * 1e6, 5),
            sig(r.eq20 * 1e6, 5),
            sig(r.optimal * 1e6, 5),
            sig(r.eq27 * 1e6, 5),
            sig(c * r.eq27 * 1e6, 5),
            sig(ratio, 5),
            sig(c * ratio, 4)
        );
        let tag = match geo.g_um {
            Some(g) => format!("g{}um", sig(g, 4).replace('.', "p")),
            None => "crook".into(),
        };
        quantities.push(Quantity::new(
            format!("{prefix}.helmholtz_radius_{tag}_um"),
            r.helmholtz * 1e6,
            "µm",
        ));
        quantities.push(Quantity::new(
            format!("{prefix}.velocity_optimal_radius_{tag}_um"),
            r.optimal * 1e6,
            "µm",
        ));
    }
    let mean_ratio =
        rows.iter().map(|r| r.optimal / r.helmholtz).sum::<f64>() / rows.len().max(1) as f64;
    if worst_eq20 > SOLVER_RESOLUTION || worst_eq27 > SOLVER_RESOLUTION {
        warnings.push(format!(
            "Clarabel's radii differ from Eq. 20/27 by {worst_eq20:.1e} / {worst_eq27:.1e} (relative)"
        ));
    }
    quantities.push(Quantity::new(
        format!("{prefix}.optimum_to_helmholtz_ratio"),
        mean_ratio,
        "-",
    ));
    quantities.push(Quantity::new(
        format!("{prefix}.velocity_optimum_to_helmholtz_ratio"),
        c * mean_ratio,
        "-",
    ));
    let _ = write!(
        report_md,
        "\nThe GP reproduces Eq. 20/32 to {:.0e} and Eq. 27 to {:.0e} (relative, worst geometry; Clarabel's tolerance): the Helmholtz-limited \
         orifice is the constraint zeta >= zeta_min made active, and the velocity-optimal one is the crossing of \
         Eqs. 24 and 26. Their ratio is (64/12)^(1/6) = {} at every scale (the model's; both radii grow as \
         (lV)^(1/6)). The paper's Eq. 33 puts its numerical correction c = {} (Fig. 7: the simulated optimum is c \
         times Eq. 27) on the velocity optimum: c x {} = {}, the paper's \"1.5 > 1\". A Helmholtz-limited \
         orifice is therefore 1/{} = {} of the velocity-optimal one. The value of c is the paper's, from the file; \
         the `fig7` study measures its own c from simulations (`fig7.correction_factor`), and with that c the \
         ratio is that c times {}.\n",
        worst_eq20.max(1e-12),
        worst_eq27.max(1e-12),
        sig(model_ratio, 5),
        sig(c, 3),
        sig(model_ratio, 4),
        sig(paper_ratio, 4),
        sig(paper_ratio, 4),
        sig(1.0 / paper_ratio, 3),
        sig(model_ratio, 4)
    );

    if !h.sensitivity_correction_factors.is_empty() {
        report_md.push_str(
            "\nSensitivity of the Eq. 33 ratio to c (the GP ratio itself does not depend on it):\n\n| c | c x ratio | Helmholtz / velocity-optimal |\n|---|---|---|\n",
        );
        for &ci in std::iter::once(&c).chain(&h.sensitivity_correction_factors) {
            let _ = writeln!(
                report_md,
                "| {} | {} | {} |",
                sig(ci, 3),
                sig(ci * mean_ratio, 4),
                sig(1.0 / (ci * mean_ratio), 3)
            );
        }
    }

    // Figure: radii vs g, and the ratio.
    let scaled: Vec<(f64, &Row)> = geometries
        .iter()
        .zip(&rows)
        .filter_map(|(g, r)| g.g_um.map(|g| (g, r)))
        .collect();
    let pts = |pick: &dyn Fn(&Row) -> f64| -> Vec<[f64; 2]> {
        scaled.iter().map(|(g, r)| [*g, pick(r) * 1e6]).collect()
    };
    let radii = Panel::new(
        "a) orifice radius vs scale g",
        Axis::log("scale g (µm)"),
        Axis::log("orifice radius R_o (µm)"),
    )
    .with_series(Series::line("Eq. 20/32 (Helmholtz condition)", pts(&|r| r.eq20)).with_color(0))
    .with_series(Series::line("Eq. 27 (velocity optimum)", pts(&|r| r.eq27)).with_color(1))
    .with_series(
        Series::dashed(
            format!("c x Eq. 27, c = {}", sig(c, 3)),
            pts(&|r| c * r.eq27),
        )
        .with_color(3),
    )
    .with_series(Series::markers("Clarabel, zeta >= zeta_min", pts(&|r| r.helmholtz)).with_color(0))
    .with_series(
        Series::markers("Clarabel, no Helmholtz limit", pts(&|r| r.optimal)).with_color(1),
    );
    let ratio_pts = |k: f64| -> Vec<[f64; 2]> {
        scaled
            .iter()
            .map(|(g, r)| [*g, k * r.optimal / r.helmholtz])
            .collect()
    };
    let ratio = Panel::new(
        "b) velocity-optimal / Helmholtz-limited radius",
        Axis::log("scale g (µm)"),
        Axis::linear("radius ratio (-)").with_range(1.0, 1.7),
    )
    .with_series(
        Series::markers(
            "Clarabel: velocity-optimal / Helmholtz-limited",
            ratio_pts(1.0),
        )
        .with_color(0),
    )
    .with_series(
        Series::markers(
            format!("c x Clarabel ratio (c = {})", sig(c, 3)),
            ratio_pts(c),
        )
        .with_color(3),
    )
    .with_marker(Marker::hline(1.5, "paper, Eq. 33: 1.5").with_color(1))
    .with_marker(Marker::hline(model_ratio, "(64/12)^(1/6) = 1.322"));
    let figure = Figure::grid(prefix.clone(), f.title.clone(), (1, 2), vec![radii, ratio]);
    Ok(StudyOutput {
        figures: vec![figure],
        quantities: quantities
            .into_iter()
            .map(|q| q.in_study(f.id.clone()))
            .collect(),
        report: report_md,
        warnings,
    })
}

// ---------------------------------------------------------------------------------
// actuator

fn actuator(ctx: &Context<'_>, spec: &DesignSpec) -> Result<StudyOutput, StudyError> {
    let exp = ctx.experiment;
    let f = &exp.file;
    let prefix = result_prefix(&f.id);
    ctx.progress.set_total(3);
    let p = problem(exp)?;
    let sol = solve(exp, &p)?;
    ctx.progress.advance(1);
    let d = sol.design;
    let perf = sol.performance;
    let mut q = vec![
        Quantity::new(
            format!("{prefix}.orifice_radius_um"),
            d.orifice_radius * 1e6,
            "µm",
        ),
        Quantity::new(
            format!("{prefix}.orifice_length_um"),
            d.orifice_length * 1e6,
            "µm",
        ),
        Quantity::new(
            format!("{prefix}.cavity_height_um"),
            d.cavity_height * 1e6,
            "µm",
        ),
        Quantity::new(
            format!("{prefix}.diaphragm_radius_um"),
            d.diaphragm_radius * 1e6,
            "µm",
        ),
        Quantity::new(
            format!("{prefix}.diaphragm_thickness_um"),
            d.diaphragm_thickness * 1e6,
            "µm",
        ),
        Quantity::new(
            format!("{prefix}.velocity_estimate_m_s"),
            sol.gp_velocity,
            "m/s",
        ),
        Quantity::new(format!("{prefix}.damping_ratio"), perf.damping_ratio, "-"),
        Quantity::new(
            format!("{prefix}.response_time_us"),
            perf.response_time * 1e6,
            "µs",
        ),
        Quantity::new(
            format!("{prefix}.mode1_frequency_khz"),
            perf.mode1_frequency_hz * 1e-3,
            "kHz",
        ),
        Quantity::new(
            format!("{prefix}.pressure_jump_pa"),
            perf.pressure_jump,
            "Pa",
        ),
    ];
    {
        let slow = perf.puff_time_slow_root;
        q.push(Quantity::new(
            format!("{prefix}.slow_root_over_quasi_steady"),
            slow / perf.puff_time_quasi_steady,
            "-",
        ));
    }
    for c in sol.active() {
        q.push(Quantity::new(
            format!("{prefix}.sensitivity.{}", c.name),
            c.sensitivity,
            "%/%",
        ));
    }
    let mut md = String::new();
    let _ = writeln!(
        md,
        "Clarabel's optimum ({} GP solve(s), puff time model `{:?}`, back pressure {}, inviscid cap {}). \
         Drive: a voltage step at {} V/um across the PZT; damping {} x critical of mode 1.\n",
        sol.gp_solves,
        sol.puff_time_model,
        p.requirements.back_pressure,
        p.requirements.inviscid_cap,
        sig(p.requirements.drive_field * 1e-6, 3),
        sig(p.requirements.damping_factor, 3)
    );
    md.push_str(&report::design_markdown(&sol));
    if p.requirements.back_pressure {
        let _ = writeln!(
            md,
            "\nThe cavity's back pressure on the diaphragm (cavity stiffness / plate stiffness kappa = {}) lowers the \
             pressure jump, and the estimate, by 1/(1 + kappa) = {} against Eq. 29 with the free deflection; the GP \
             keeps it exactly (a posynomial). The drive field enters linearly: the estimate scales with it, and so do \
             both deflection limits.",
            sig(perf.back_pressure_ratio, 3),
            sig(1.0 / (1.0 + perf.back_pressure_ratio), 3)
        );
    }
    md.push_str("\n**Constraints** (value / bound = 1 on the bound; sensitivity = dual: % more velocity per % relaxation of the bound; lower bounds relax downwards)\n\n");
    md.push_str(&report::constraints_markdown(&sol));
    md.push('\n');
    for s in report::sensitivity_sentences(&sol) {
        let _ = writeln!(md, "- {s}");
    }
    {
        let slow = perf.puff_time_slow_root;
        let _ = writeln!(
            md,
            "\nPuff time at the optimum: quasi-steady 8 nu l V/(pi R_o^4 kT) = {} µs, exact slow root of Eq. 17 = {} µs \
             (ratio {}; zeta = {}). The quasi-steady form is the one a single GP can use exactly; it over-states the \
             slow root by {} % here (tau/tau_qs = 1/(2 zeta^2 (1 - sqrt(1 - 1/zeta^2))), 1/2 at zeta = 1), so with \
             `puff_time = \"quasi_steady\"` the time limit is conservative by that much. {}",
            sig(perf.puff_time_quasi_steady * 1e6, 4),
            sig(slow * 1e6, 4),
            sig(slow / perf.puff_time_quasi_steady, 4),
            sig(perf.damping_ratio, 4),
            sig(100.0 * (perf.puff_time_quasi_steady / slow - 1.0), 3),
            match sol.constraint("response_time") {
                Some(c) if c.active => "The time limit is active here, so the exact model \
                    (`puff_time = \"slow_root\"`, a sequence of condensed GPs) would allow a faster design."
                    .to_string(),
                Some(c) => format!(
                    "The time limit is not active (the response time is {} of the bound), so the \
                     approximation does not move this optimum.",
                    sig(c.ratio, 3)
                ),
                None => String::new(),
            }
        );
    }
    let mut warnings = vec![];
    if let Some(bf) = &spec.brute_force {
        let settings = BruteForceSettings {
            points_per_axis: bf.points_per_axis,
            levels: bf.levels,
            shrink: bf.shrink,
        };
        let b = brute_force(&p, &settings).map_err(|e| design_error(exp, e))?;
        let dv = (b.velocity / sol.gp_velocity - 1.0).abs();
        let dx = b
            .design
            .to_array()
            .iter()
            .zip(d.to_array())
            .map(|(a, b)| (a / b - 1.0).abs())
            .fold(0.0, f64::max);
        q.push(Quantity::new(
            format!("{prefix}.brute_force_velocity_rel_diff"),
            dv,
            "-",
        ));
        q.push(Quantity::new(
            format!("{prefix}.brute_force_size_max_rel_diff"),
            dx,
            "-",
        ));
        let _ = writeln!(
            md,
            "\n**Brute force** over a zooming log-grid of the same model ({} points per axis, {} levels, {} designs, \
             last spacing {:.1e} in ln x), evaluated with the physical formulas of theory.rs: velocity {} m/s \
             (relative difference {:.1e}), largest relative size difference {:.1e}.",
            bf.points_per_axis,
            bf.levels,
            b.evaluations,
            b.final_spacing,
            sig(b.velocity, 5),
            dv,
            dx
        );
    }
    ctx.progress.advance(1);
    let mut figures = vec![layout_figure(&prefix, &sol, &p)];
    if let Some(v) = &spec.verification {
        let settings = SimulationSettings {
            duration_response_times: v.duration_response_times,
            steps_per_time_scale: v.steps_per_time_scale.unwrap_or(f.grid.steps_per_period),
            orifice_nodes: f.grid.orifice_nodes,
            trace_points: 800,
        };
        let s = simulate(&p, &sol, &settings).map_err(|e| ctx.model_error(e))?;
        let bound = p.requirements.max_response_time;
        q.push(Quantity::new(
            format!("{prefix}.simulated_peak_m_s"),
            s.peak_velocity,
            "m/s",
        ));
        q.push(Quantity::new(
            format!("{prefix}.simulated_to_estimate_ratio"),
            s.peak_ratio,
            "-",
        ));
        q.push(Quantity::new(
            format!("{prefix}.simulated_pressure_jump_ratio"),
            s.max_pressure_jump / perf.pressure_jump,
            "-",
        ));
        q.push(Quantity::new(
            format!("{prefix}.simulated_min_after_peak_ratio"),
            s.min_velocity_after_peak / s.peak_velocity,
            "-",
        ));
        if let Some(t) = s.puff_duration {
            q.push(Quantity::new(
                format!("{prefix}.simulated_puff_duration_us"),
                t * 1e6,
                "µs",
            ));
        }
        if let Some(t) = bound {
            q.push(Quantity::new(
                format!("{prefix}.response_time_bound_us"),
                t * 1e6,
                "µs",
            ));
        }
        let inflow = s.min_velocity_after_peak < -v.inflow_tolerance * s.peak_velocity;
        if inflow {
            warnings.push(format!(
                "the simulated optimum draws air in after its peak (min U = {} m/s): Helmholtz oscillation",
                sig(s.min_velocity_after_peak, 3)
            ));
        }
        if let (Some(t), Some(b)) = (s.puff_duration, bound)
            && t > b
        {
            warnings.push(format!(
                "the simulated puff lasts {} µs, longer than the {} µs bound",
                sig(t * 1e6, 3),
                sig(b * 1e6, 3)
            ));
        }
        let _ = writeln!(
            md,
            "\n**Simulated check** (coupled model, step of {} V, damping {} N s/m^3, dt = {} ns, {} steps): peak U = {} m/s \
             at t = {} µs, {} x the GP's linear estimate {} m/s; smallest U after the peak {} m/s ({} of the peak: {}); \
             puff duration (step to U = peak/e) {} µs against the bound {} µs.\n\n\
             Why the peak is lower than the estimate: the estimate is Eq. 26 with the pressure jump of an \
             instantaneous deflection (Eq. 29). The simulated cavity pressure peaks at {} Pa, {} of that jump, because \
             the diaphragm takes tau_d = {} µs to deflect while the orifice drains the cavity with the time constant \
             {} µs (tau_d/tau = {}): at flight scale the mode-1 frequency requirement, not the orifice, sets the pace. \
             This is the paper's caution that the estimates are linear, instantaneous-deflection theory; the ratio is \
             the correction a designer applies to the GP's velocity, and the response-time requirement (which does \
             include tau_d) is met with room to spare.",
            sig(s.voltage, 3),
            sig(s.damping, 3),
            sig(s.dt * 1e9, 3),
            s.steps,
            sig(s.peak_velocity, 4),
            sig(s.peak_time * 1e6, 3),
            sig(s.peak_ratio, 3),
            sig(s.gp_estimate, 4),
            sig(s.min_velocity_after_peak, 3),
            sig(s.min_velocity_after_peak / s.peak_velocity, 2),
            if inflow { "inflow" } else { "no inflow" },
            s.puff_duration.map_or("—".into(), |t| sig(t * 1e6, 3)),
            bound.map_or("—".into(), |t| sig(t * 1e6, 3)),
            sig(s.max_pressure_jump, 4),
            sig(s.max_pressure_jump / perf.pressure_jump, 3),
            sig(perf.diaphragm_response_time * 1e6, 3),
            sig(perf.puff_time_slow_root * 1e6, 3),
            sig(perf.diaphragm_response_time / perf.puff_time_slow_root, 3)
        );
        let trace: Vec<[f64; 2]> = s.trace.iter().map(|[t, u]| [t * 1e6, *u]).collect();
        let mut panel = Panel::new(
            "",
            Axis::linear("time after the step t (µs)"),
            Axis::linear("jet velocity U (m/s)"),
        )
        .with_series(Series::line("coupled simulation", trace))
        .with_marker(
            Marker::hline(
                sol.gp_velocity,
                format!("GP estimate {} m/s", sig(sol.gp_velocity, 3)),
            )
            .with_color(1),
        )
        .with_marker(Marker::hline(0.0, "U = 0"));
        if let Some(b) = bound {
            panel = panel.with_marker(
                Marker::vline(
                    b * 1e6,
                    format!("response-time bound {} µs", sig(b * 1e6, 3)),
                )
                .with_color(3),
            );
        }
        if let Some(t) = s.puff_duration {
            panel = panel.with_marker(
                Marker::point(
                    t * 1e6,
                    s.peak_velocity / std::f64::consts::E,
                    format!("U = peak/e at {} µs", sig(t * 1e6, 3)),
                )
                .with_color(2),
            );
        }
        figures.push(Figure::single(
            format!("{prefix}.puff"),
            format!("{}: simulated puff of the optimum", f.title),
            panel,
        ));
    }
    ctx.progress.advance(1);
    Ok(StudyOutput {
        figures,
        quantities: q.into_iter().map(|x| x.in_study(f.id.clone())).collect(),
        report: md,
        warnings,
    })
}

/// Cross-section of the design drawn to scale (µm): PZT, diaphragm, cavity, lid with
/// the orifice, and the clamping walls; the whole device and the orifice region.
fn layout_figure(id: &str, sol: &DesignSolution, p: &DesignProblem) -> Figure {
    let d = sol.design;
    let perf = sol.performance;
    let u = 1e6;
    let (ro, l, h, rd, td) = (
        d.orifice_radius * u,
        d.orifice_length * u,
        d.cavity_height * u,
        d.diaphragm_radius * u,
        d.diaphragm_thickness * u,
    );
    let (rp, tp) = (perf.piezo_radius * u, perf.piezo_thickness * u);
    // Walls out to half the array pitch when one is required, else a tenth of R_d.
    let outer = p
        .requirements
        .max_diaphragm_diameter
        .map_or(1.1 * rd, |pitch| (0.5 * pitch * u).max(1.05 * rd));
    let rect = |x0: f64, x1: f64, y0: f64, y1: f64| -> Vec<[f64; 2]> {
        vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]
    };
    let bottom = -td - tp;
    let top = h + l;
    let section = |caption: &str, half_width: f64, legend: bool| -> Panel {
        let name = |s: String| if legend { s } else { String::new() };
        let mut panel = Panel::new(
            caption,
            Axis::linear("radial position r (µm)"),
            Axis::linear("height above the diaphragm (µm)"),
        )
        .with_series(
            Series::line(
                name(format!(
                    "PZT: R_p = {} µm, t_p = {} µm",
                    sig(rp, 3),
                    sig(tp, 3)
                )),
                rect(-rp, rp, bottom, -td),
            )
            .with_color(1),
        )
        .with_series(
            Series::line(
                name(format!(
                    "diaphragm: R_d = {} µm, t_d = {} µm",
                    sig(rd, 3),
                    sig(td, 3)
                )),
                rect(-rd, rd, -td, 0.0),
            )
            .with_color(0),
        )
        .with_series(
            Series::dashed(
                name(format!("cavity: H = {} µm", sig(h, 3))),
                rect(-rd, rd, 0.0, h),
            )
            .with_color(5),
        )
        .with_series(
            Series::line(
                name(format!(
                    "lid: l = {} µm, orifice R_o = {} µm",
                    sig(l, 3),
                    sig(ro, 3)
                )),
                rect(ro, outer, h, top),
            )
            .with_color(6),
        )
        .with_series(Series::line("", rect(-outer, -ro, h, top)).with_color(6))
        .with_series(Series::line(name("walls".into()), rect(rd, outer, bottom, h)).with_color(2))
        .with_series(Series::line("", rect(-outer, -rd, bottom, h)).with_color(2))
        .with_marker(Marker::vline(0.0, if legend { "axis" } else { "" }));
        // Equal um per pixel on both axes: the plot area of a default panel is about
        // 1.55 times wider than high once the axes and the caption are drawn.
        let height = 2.0 * half_width / 1.55;
        let y_mid = 0.5 * (bottom + top);
        panel.x.range = Some((-half_width, half_width));
        panel.y.range = Some((y_mid - 0.5 * height, y_mid + 0.5 * height));
        panel
    };
    let whole = section("a) the whole device, to scale", 1.1 * outer, true);
    let zoom_half = (6.0 * ro).max(1.6 * (top - bottom)).min(1.1 * outer);
    let zoom = section("b) the orifice region, to scale", zoom_half, false);
    Figure::grid(
        id.to_string(),
        "The Clarabel optimum drawn to scale",
        (2, 1),
        vec![whole, zoom],
    )
}

// ---------------------------------------------------------------------------------
// pareto

fn pareto(ctx: &Context<'_>, spec: &DesignSpec) -> Result<StudyOutput, StudyError> {
    let exp = ctx.experiment;
    let f = &exp.file;
    let prefix = result_prefix(&f.id);
    let sweeps = spec
        .pareto
        .as_ref()
        .ok_or_else(|| ctx.analysis_error("missing [design.pareto] table"))?;
    let base = requirements(exp)?;
    let demand_period = match (
        base.max_response_time,
        spec.requirements.max_response_time_burst_periods,
    ) {
        (Some(t), Some(k)) => t / k,
        _ => {
            return Err(ctx.analysis_error(
                "the Pareto front needs max_response_time_burst_periods (and [design.flight])",
            ));
        }
    };
    let base_problem = DesignProblem::new(base.clone()).map_err(|e| design_error(exp, e))?;
    let base_sol = solve(exp, &base_problem)?;
    let laws = base_problem.laws;
    let times = sweeps.response_time_burst_periods.values();
    let zetas = sweeps.min_damping_ratio.values();
    ctx.progress.set_total((times.len() + zetas.len()) as u64);
    type Point = (Option<DesignSolution>, Option<String>);
    let run_one = |req: Requirements| -> Result<Point, StudyError> {
        let problem = DesignProblem::with_laws(req, laws);
        match problem.solve() {
            Ok(s) => Ok((Some(s), None)),
            Err(e @ DesignError::Program(crate::design::GpError::Infeasible { .. })) => {
                Ok((None, Some(e.to_string())))
            }
            Err(e) => Err(design_error(exp, e)),
        }
    };
    let (front_t, why_t): (Vec<_>, Vec<_>) = par_map(ctx, &times, |&k| {
        let mut r = base.clone();
        r.max_response_time = Some(k * demand_period);
        run_one(r)
    })?
    .into_iter()
    .unzip();
    let (front_z, why_z): (Vec<_>, Vec<_>) = par_map(ctx, &zetas, |&z| {
        let mut r = base.clone();
        r.min_damping_ratio = Some(z);
        run_one(r)
    })?
    .into_iter()
    .unzip();
    let to_us = demand_period * 1e6;
    let velocity = |xs: &[f64], sols: &[Option<DesignSolution>], k: f64| -> Vec<[f64; 2]> {
        xs.iter()
            .zip(sols)
            .map(|(x, s)| [x * k, s.as_ref().map_or(f64::NAN, |s| s.gp_velocity)])
            .collect()
    };
    let size = |xs: &[f64], sols: &[Option<DesignSolution>], k: f64, i: usize| -> Vec<[f64; 2]> {
        xs.iter()
            .zip(sols)
            .map(|(x, s)| {
                [
                    x * k,
                    s.as_ref()
                        .map_or(f64::NAN, |s| s.design.to_array()[i] * 1e6),
                ]
            })
            .collect()
    };
    let base_t = base.max_response_time.unwrap_or(f64::NAN) * 1e6;
    let base_z = base.min_damping_ratio.unwrap_or(f64::NAN);
    let sizes_panel =
        |title: &str, x: Axis, xs: &[f64], sols: &[Option<DesignSolution>], k: f64| {
            let mut p = Panel::new(title, x, Axis::log("optimal size (µm)"));
            for (i, name) in [(RO, "R_o"), (L, "l"), (H, "H"), (RD, "R_d"), (TD, "t_d")] {
                p = p.with_series(Series::line(name, size(xs, sols, k, i)).with_color(i));
            }
            p
        };
    let panel_a = Panel::new(
        "a) velocity vs response-time bound",
        Axis::log("response-time bound (µs)"),
        Axis::linear("optimal velocity estimate U (m/s)"),
    )
    .with_series(Series::line_markers(
        "Clarabel optimum",
        velocity(&times, &front_t, to_us),
    ))
    .with_marker(Marker::point(base_t, base_sol.gp_velocity, "the flight design").with_color(1));
    let panel_b = Panel::new(
        "b) velocity vs minimum damping ratio",
        Axis::linear("minimum damping ratio zeta_min (-)"),
        Axis::linear("optimal velocity estimate U (m/s)"),
    )
    .with_series(Series::line_markers(
        "Clarabel optimum",
        velocity(&zetas, &front_z, 1.0),
    ))
    .with_marker(Marker::vline(1.0, "Helmholtz condition (Eq. 20)"))
    .with_marker(Marker::point(base_z, base_sol.gp_velocity, "the flight design").with_color(1));
    let panel_c = sizes_panel(
        "c) sizes along front a",
        Axis::log("response-time bound (µs)"),
        &times,
        &front_t,
        to_us,
    );
    let panel_d = sizes_panel(
        "d) sizes along front b",
        Axis::linear("minimum damping ratio zeta_min (-)"),
        &zetas,
        &front_z,
        1.0,
    );
    let figure = Figure::grid(
        prefix.clone(),
        f.title.clone(),
        (2, 2),
        vec![panel_a, panel_b, panel_c, panel_d],
    );
    let infeasible_t = front_t.iter().filter(|s| s.is_none()).count();
    let infeasible_z = front_z.iter().filter(|s| s.is_none()).count();
    // Local slopes of the fronts at the base design against its duals.
    let dual = |name: &str| base_sol.constraint(name).map_or(0.0, |c| c.sensitivity);
    let slope = |xs: &[f64], sols: &[Option<DesignSolution>], at: f64| -> f64 {
        let pts: Vec<(f64, f64)> = xs
            .iter()
            .zip(sols)
            .filter_map(|(x, s)| s.as_ref().map(|s| (x.ln(), s.gp_velocity.ln())))
            .collect();
        let i = pts
            .windows(2)
            .position(|w| w[0].0 <= at.ln() && at.ln() <= w[1].0);
        let chord = i.map_or(f64::NAN, |i| {
            (pts[i + 1].1 - pts[i].1) / (pts[i + 1].0 - pts[i].0)
        });
        // Two solves agree to ~1e-9 in ln U: a smaller chord slope is a flat front.
        if chord.abs() < SOLVER_RESOLUTION {
            0.0
        } else {
            chord
        }
    };
    let k_base = spec
        .requirements
        .max_response_time_burst_periods
        .unwrap_or(f64::NAN);
    let slope_t = slope(&times, &front_t, k_base);
    let slope_z = slope(&zetas, &front_z, base_z);
    let mut md = format!(
        "Each point is one Clarabel solve of the flight problem with one requirement changed ({} + {} solves; \
         {} and {} infeasible, left as gaps). Burst period {} µs.\n\n\
         At the flight design the dual of the response-time bound is {} and the front's log-slope there is {}; \
         the dual of zeta_min is {} and the front's log-slope is {} (duals are -d ln U/d ln bound for lower \
         bounds, so the zeta front falls with that slope). Between grid points the slopes are chords, so they \
         agree with the duals only where the front is smooth.\n",
        times.len(),
        zetas.len(),
        infeasible_t,
        infeasible_z,
        sig(demand_period * 1e6, 4),
        sig(dual("response_time"), 3),
        sig(slope_t, 3),
        sig(dual("damping_ratio"), 3),
        sig(slope_z, 3),
    );
    for (what, xs, why, unit) in [
        ("response-time bound", &times, &why_t, "burst periods"),
        ("zeta_min", &zetas, &why_z, ""),
    ] {
        if let Some((x, msg)) = xs
            .iter()
            .zip(why.iter())
            .find_map(|(x, w)| w.as_ref().map(|w| (x, w)))
        {
            let _ = writeln!(
                md,
                "
First infeasible point of the {what} sweep ({} {unit}): {msg}.",
                sig(*x, 3)
            );
        }
    }
    let feasible_z: Vec<(f64, f64)> = zetas
        .iter()
        .zip(&front_z)
        .filter_map(|(z, s)| s.as_ref().map(|s| (*z, s.gp_velocity)))
        .collect();
    let cost = feasible_z
        .first()
        .map_or(f64::NAN, |first| 1.0 - base_sol.gp_velocity / first.1);
    if let (Some(first), Some(last)) = (feasible_z.first(), feasible_z.last()) {
        let _ = writeln!(
            md,
            "\nFrom zeta_min = {} to {} (the feasible range swept) the optimal velocity estimate falls from {} to {} m/s. \
             Against the most oscillating design swept, the Helmholtz limit of the flight design (zeta_min = {}) costs {} % \
             of the velocity: the price of a puff without inflow.",
            sig(first.0, 3),
            sig(last.0, 3),
            sig(first.1, 4),
            sig(last.1, 4),
            sig(base_z, 3),
            sig(100.0 * cost, 3)
        );
    }
    let quantities = vec![
        Quantity::new(
            format!("{prefix}.base_velocity_m_s"),
            base_sol.gp_velocity,
            "m/s",
        ),
        Quantity::new(
            format!("{prefix}.response_time_dual"),
            dual("response_time"),
            "%/%",
        ),
        Quantity::new(
            format!("{prefix}.response_time_front_slope"),
            slope_t,
            "%/%",
        ),
        Quantity::new(
            format!("{prefix}.damping_ratio_dual"),
            dual("damping_ratio"),
            "%/%",
        ),
        Quantity::new(
            format!("{prefix}.damping_ratio_front_slope"),
            slope_z,
            "%/%",
        ),
        Quantity::new(format!("{prefix}.helmholtz_limit_velocity_cost"), cost, "-"),
    ];
    Ok(StudyOutput {
        figures: vec![figure],
        quantities: quantities
            .into_iter()
            .map(|x| x.in_study(f.id.clone()))
            .collect(),
        report: md,
        warnings: vec![],
    })
}
