//! `cargo run --bin reproduce` — regenerates every figure of the paper from the
//! experiment definitions in `experiments/`, writes `figures/` and prints the table of
//! paper vs reproduced numbers. Exits non-zero if a file is invalid or a study fails.

use anyhow::{Context as _, Result, bail};
use clap::Parser;
use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use microjet::experiment::{self, Experiment, Progress, StudyOutput};
use microjet::output::{ResultsFile, StudyRecord};
use microjet::pipeline;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Reproduce Lockerby & Carpenter's figures from experiment definitions.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Args {
    /// Experiment files to run (default: every `experiments/*.toml`).
    files: Vec<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "figures")]
    out: PathBuf,
    /// Run only these studies (ids such as `fig2`, or result ids such as
    /// `fig7.correction_factor`, which select their study).
    #[arg(long, num_args = 1..)]
    only: Vec<String>,
    /// List the studies and exit.
    #[arg(long)]
    list: bool,
}

struct Bar(ProgressBar);

impl Progress for Bar {
    fn set_total(&self, total: u64) {
        self.0.set_length(total);
    }
    fn advance(&self, n: u64) {
        self.0.inc(n);
    }
}

fn experiment_files(args: &Args) -> Result<Vec<PathBuf>> {
    if !args.files.is_empty() {
        return Ok(args.files.clone());
    }
    let dir = Path::new("experiments");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| {
            format!(
                "cannot list {} (run from the repository root or pass files)",
                dir.display()
            )
        })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().and_then(|x| x.to_str()) == Some("toml"))
        .collect();
    files.sort();
    Ok(files)
}

fn selected(exp: &Experiment, only: &[String]) -> bool {
    only.is_empty()
        || only.iter().any(|o| {
            let study = o.split('.').next().unwrap_or(o);
            study == exp.file.id
        })
}

fn main() -> Result<()> {
    let args = Args::parse();
    let started = Instant::now();
    let mut load_failures = 0;
    let mut experiments = vec![];
    for path in experiment_files(&args)? {
        match experiment::load(&path) {
            Ok(e) => experiments.push(e),
            Err(e) => {
                load_failures += 1;
                eprintln!("error: {e}");
            }
        }
    }
    experiments.retain(|e| selected(e, &args.only));
    experiments.sort_by_key(|e| (e.file.order, e.file.id.clone()));
    if args.list {
        for e in &experiments {
            println!(
                "{:<16} {:<20} {}",
                e.file.id,
                e.file.kind.name(),
                e.file.title
            );
        }
        return Ok(());
    }
    if experiments.is_empty() && load_failures == 0 {
        bail!("no study selected (ids: --only {:?})", args.only);
    }

    let bars = MultiProgress::new();
    let style =
        ProgressStyle::with_template("{prefix:>16} [{bar:30}] {pos:>4}/{len:4} {elapsed:>4} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> ");
    let outcomes: Vec<(usize, Result<StudyOutput, String>, f64)> = experiments
        .par_iter()
        .enumerate()
        .map(|(i, exp)| {
            let bar = bars.add(
                ProgressBar::new(1)
                    .with_style(style.clone())
                    .with_prefix(exp.file.id.clone()),
            );
            let t = Instant::now();
            let result = experiment::run(exp, &Bar(bar.clone())).map_err(|e| e.to_string());
            let elapsed = t.elapsed().as_secs_f64();
            bar.finish_with_message(if result.is_ok() { "done" } else { "FAILED" });
            (i, result, elapsed)
        })
        .collect();

    let mut results = ResultsFile::new(format!("microjet {} reproduce", env!("CARGO_PKG_VERSION")));
    let mut failures = vec![];
    let mut timings = String::from("| study | time (s) |\n|---|---|\n");
    for (i, outcome, elapsed) in outcomes {
        let exp = &experiments[i];
        let f = &exp.file;
        timings.push_str(&format!("| {} | {elapsed:.2} |\n", f.id));
        match outcome {
            Ok(out) => {
                if let Err(e) = pipeline::write_study(&args.out, exp, &out, elapsed) {
                    failures.push(format!("{}: {e}", f.id));
                    results.studies.push(StudyRecord::failed(
                        &f.id,
                        &f.title,
                        elapsed,
                        e.to_string(),
                    ));
                    continue;
                }
                for w in &out.warnings {
                    eprintln!("warning: {}: {w}", f.id);
                }
                results.quantities.extend(out.quantities);
                results
                    .studies
                    .push(StudyRecord::ok(&f.id, &f.title, elapsed));
            }
            Err(message) => {
                eprintln!("error: {message}");
                failures.push(message.clone());
                results
                    .studies
                    .push(StudyRecord::failed(&f.id, &f.title, elapsed, message));
            }
        }
    }
    let merged = pipeline::merge_results(&args.out, results).context("writing results.json")?;
    let wall = started.elapsed().as_secs_f64();
    timings.push_str(&format!("| **whole run (wall)** | {wall:.2} |\n"));
    pipeline::write_report(&args.out, &merged, &timings).context("writing REPORT.md")?;
    println!("\n{}", merged.table_text());
    println!(
        "wrote {} ({} studies, {:.2} s wall)",
        args.out.display(),
        experiments.len(),
        wall
    );
    if load_failures > 0 || !failures.is_empty() {
        bail!(
            "{} experiment file(s) invalid, {} study(ies) failed{}",
            load_failures,
            failures.len(),
            if failures.is_empty() {
                String::new()
            } else {
                format!(": {}", failures.join("; "))
            }
        );
    }
    Ok(())
}
