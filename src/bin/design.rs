//! `cargo run --bin design -- experiments/design_flight.toml` — solves a design
//! experiment's geometric program with Clarabel, prints the optimum, its active
//! constraints and their sensitivities, and writes `<out>/<id>.design.json` plus
//! `<id>.design.csv` and `<id>.constraints.csv`. Infeasible requirements are reported
//! with the constraints that conflict.
//!
//! An `actuator` file with `[design.confirmation]` is then confirmed by the coupled
//! model (the sequential GP, `microjet::design::sequential`): the binary prints every
//! iteration, the confirmed design with its simulated velocity and no-inflow margin,
//! the local search and, with `[design.power]`, the array's power per m² against the
//! drag power, and for a no-slip orifice the slip option (the same problem confirmed with
//! a Maxwell-slip wall, at the slip model's Knudsen bound 0.1 and at the file's); the JSON
//! holds all of it. Nothing is written when any step fails.

use anyhow::{Context as _, Result};
use clap::Parser;
use microjet::design::{confirmation_report as confirmed, report};
use microjet::experiment::spec::DesignStudy;
use microjet::experiment::studies::design::actuator::{
    ActuatorResult, KnudsenComparison, SlipOption, compute_result, slip_option,
};
use microjet::experiment::{self, studies};
use microjet::output::write_atomic;
use std::path::PathBuf;

/// Solve an actuator design problem from an experiment file.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Args {
    /// The experiment file (kind = "design").
    file: PathBuf,
    /// Output directory of the JSON and CSV files.
    #[arg(long, default_value = "figures")]
    out: PathBuf,
}

/// Prints the confirmation, its local search and the power budget.
fn print_confirmation(
    problem: &microjet::design::DesignProblem,
    r: &ActuatorResult,
    tolerance: f64,
) {
    let Some(c) = &r.confirmation else {
        return;
    };
    println!("\nSequential GP with simulation corrections (coupled model):\n");
    print!("{}", confirmed::iterations_markdown(c));
    println!();
    print!("{}", confirmed::corrections_markdown(c));
    println!();
    print!(
        "{}",
        confirmed::confirmation_summary(&problem.requirements, c)
    );
    if let Some(note) = microjet::design::report::degenerate_note(&c.solution) {
        println!("\nAt the confirmed optimum (the last corrected GP's duals): {note}");
    }
    if let Some(l) = &r.local_search {
        println!("\n{}", confirmed::local_search_sentence(l, tolerance));
    }
    if let Some(p) = &r.power {
        println!("\nThe array's power budget at flight scale:\n");
        print!("{}", confirmed::power_markdown(p));
    }
}

/// Prints the slip option against the file's confirmed (no-slip) design.
fn print_slip_option(r: &ActuatorResult, slip: &SlipOption) {
    let Some(base) = r.confirmation.as_ref().map(|c| &c.design) else {
        return;
    };
    let (u0, r0) = (base.run.peak_velocity, base.design.orifice_radius);
    let line = |what: &str, k: &KnudsenComparison| {
        println!(
            "  {what} (Kn <= {}): R_o = {:.3} µm ({:+.1} %), simulated peak U = {:.3} m/s ({:+.1} %), {} iterations",
            k.max_knudsen,
            k.design.orifice_radius * 1e6,
            100.0 * (k.design.orifice_radius / r0 - 1.0),
            k.velocity,
            100.0 * (k.velocity / u0 - 1.0),
            k.iterations
        );
    };
    println!(
        "\nThe slip option (Maxwell slip at the orifice wall, σ = {}; against this design's R_o = {:.3} µm, U = {:.3} m/s):",
        slip.accommodation,
        r0 * 1e6,
        u0
    );
    if let Some(k) = &slip.at_file_bound {
        line("slip physics at this file's Knudsen bound", k);
    }
    line(
        "slip with the Knudsen bound relaxed to the slip model's",
        &slip.relaxed,
    );
}

fn main() -> Result<()> {
    let args = Args::parse();
    let exp = experiment::load(&args.file)?;
    let problem = studies::design::problem(&exp)?;
    let solution = problem
        .solve()
        .with_context(|| format!("{}: no design", args.file.display()))?;
    print!("{}", report::summary_text(&solution));
    let spec = exp.file.design.as_ref();
    let confirm =
        spec.is_some_and(|s| s.study == DesignStudy::Actuator && s.confirmation.is_some());
    let confirmation = if confirm {
        let start = std::time::Instant::now();
        let r = compute_result(&exp).with_context(|| {
            format!(
                "{}: the coupled model does not confirm the design",
                args.file.display()
            )
        })?;
        let tolerance = spec
            .and_then(|s| s.confirmation.as_ref())
            .map_or(0.0, |c| c.tolerance);
        print_confirmation(&problem, &r, tolerance);
        let slip = slip_option(&exp).with_context(|| {
            format!("{}: the slip option does not confirm", args.file.display())
        })?;
        if let Some(slip) = &slip {
            print_slip_option(&r, slip);
        }
        println!(
            "\n(actuator study with confirmation and its slip option: {:.2} s wall)",
            start.elapsed().as_secs_f64()
        );
        Some((r, slip))
    } else {
        None
    };
    let (confirmation, slip) = match confirmation {
        Some((r, slip)) => (Some(r), slip),
        None => (None, None),
    };
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let id = &exp.file.id;
    let json = serde_json::to_string_pretty(&serde_json::json!({
        "experiment": args.file.display().to_string(),
        "requirements": &problem.requirements,
        "plate_laws": &problem.laws,
        "solution": &solution,
        "confirmation": confirmation.as_ref().and_then(|r| r.confirmation.as_ref()),
        "local_search": confirmation.as_ref().and_then(|r| r.local_search.as_ref()),
        "power": confirmation.as_ref().and_then(|r| r.power.as_ref()),
        "slip_option": &slip,
    }))?;
    let files = [
        (format!("{id}.design.json"), json + "\n"),
        (format!("{id}.design.csv"), report::design_csv(&solution)),
        (
            format!("{id}.constraints.csv"),
            report::constraints_csv(&solution),
        ),
    ];
    for (name, text) in files {
        let path = args.out.join(name);
        write_atomic(&path, text.as_bytes())?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
