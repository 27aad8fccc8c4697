//! `cargo run --bin design -- experiments/design_flight.toml` — solves a design
//! experiment's geometric program with Clarabel, prints the optimum, its active
//! constraints and their sensitivities, and writes `<out>/<id>.design.json` plus
//! `<id>.design.csv` and `<id>.constraints.csv`. Infeasible requirements are reported
//! with the constraints that conflict.

use anyhow::{Context as _, Result};
use clap::Parser;
use microjet::design::report;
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

fn main() -> Result<()> {
    let args = Args::parse();
    let exp = experiment::load(&args.file)?;
    let problem = studies::design::problem(&exp)?;
    let solution = problem
        .solve()
        .with_context(|| format!("{}: no design", args.file.display()))?;
    print!("{}", report::summary_text(&solution));
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let id = &exp.file.id;
    let json = serde_json::to_string_pretty(&serde_json::json!({
        "experiment": args.file.display().to_string(),
        "requirements": &problem.requirements,
        "plate_laws": &problem.laws,
        "solution": &solution,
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
