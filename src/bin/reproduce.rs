//! `cargo run --bin reproduce` — regenerates every figure of the paper from the
//! experiment definitions in `experiments/`, writes `figures/` and prints the table of
//! paper vs reproduced numbers. Exits 1 if a file is invalid or a study fails (naming
//! them; the other studies still run and are written), 130 when interrupted.

use anyhow::{Context as _, Result, bail};
use clap::Parser;
use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use microjet::experiment::{self, Experiment, Progress, StudyError, StudyOutput};
use microjet::output::{ResultsFile, StudyRecord};
use microjet::pipeline;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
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
    /// List the studies with their estimated work (time steps, simulations, memory of
    /// the recordings, projected computing time) and exit.
    #[arg(long)]
    list: bool,
    /// Run studies whose estimated work is over the limits (10⁹ time steps, 1 GiB of
    /// recordings, 10 minutes of computing), as if every file said `allow_long_run = true`.
    #[arg(long)]
    allow_long: bool,
    /// Stream every study to a rerun viewer: the one listening on the default port, or
    /// a new one spawned from the `rerun` executable on PATH.
    #[cfg(feature = "rerun")]
    #[arg(long)]
    rerun: bool,
    /// Stream to the rerun viewer at this URL instead (e.g.
    /// `rerun+http://127.0.0.1:9876/proxy`).
    #[cfg(feature = "rerun")]
    #[arg(long, value_name = "URL")]
    rerun_url: Option<String>,
    /// Write the rerun recording to this `.rrd` file (no viewer needed).
    #[cfg(feature = "rerun")]
    #[arg(long, value_name = "FILE")]
    save_rrd: Option<PathBuf>,
}

/// Set by Ctrl-C / SIGTERM / SIGHUP: the studies' runs poll it inside their time loops
/// and stop within milliseconds, finished outputs are still written, then the run exits
/// with 130.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// What results.json and the recording say of a study the interrupt stopped.
const INTERRUPTED_BEFORE_FINISH: &str = "interrupted before it finished";

struct Bar(ProgressBar);

impl Progress for Bar {
    fn set_total(&self, total: u64) {
        self.0.set_length(total);
    }
    fn advance(&self, n: u64) {
        self.0.inc(n);
    }
    fn cancelled(&self) -> bool {
        INTERRUPTED.load(Ordering::Relaxed)
    }
}

/// How a study ended.
enum Outcome {
    Done(StudyOutput),
    Failed(String),
    Interrupted,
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

fn main() -> ExitCode {
    match run() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<ExitCode> {
    let args = Args::parse();
    let started = Instant::now();
    install_interrupt_handler();
    let (experiments, load_failures) = load_experiments(&args)?;
    if args.list {
        list(&experiments);
        return Ok(ExitCode::SUCCESS);
    }
    if experiments.is_empty() && load_failures == 0 {
        bail!("no study selected (ids: --only {:?})", args.only);
    }
    prepare_output_dir(&args.out)?;

    #[cfg(feature = "rerun")]
    let (mut recorder, mut rerun_failure) = recording::open(&args);

    let outcomes = run_studies(&experiments, &args.out);
    // The recording's representative runs, in parallel too (they are independent).
    #[cfg(feature = "rerun")]
    let traces = recording::traces(recorder.is_some(), &experiments, &outcomes);

    let mut written = Written::new();
    for Finished {
        index: i,
        outcome,
        elapsed,
        write_error,
    } in outcomes
    {
        let exp = &experiments[i];
        #[cfg(feature = "rerun")]
        if let Some(rec) = recorder.as_mut()
            && let Err(e) = recording::study(rec, exp, &outcome, traces.get(&i))
        {
            rerun_failure.get_or_insert(format!("recording {}: {e}", exp.file.id));
        }
        written.add(exp, outcome, elapsed, write_error);
    }
    let merged =
        pipeline::merge_results(&args.out, written.results).context("writing results.json")?;
    if let Some(aside) = &merged.set_aside {
        eprintln!(
            "warning: the previous results.json could not be read; it was moved to {}",
            aside.display()
        );
    }
    let merged = merged.results;
    let wall = started.elapsed().as_secs_f64();
    let mut timings = written.timings;
    timings.push_str(&format!("| **whole run (wall)** | {wall:.2} |\n"));
    pipeline::write_report(&args.out, &merged, &timings).context("writing REPORT.md")?;
    #[cfg(feature = "rerun")]
    if let Some(rec) = recorder.take()
        && let Err(e) = recording::finish(rec, &merged)
    {
        rerun_failure.get_or_insert(e.to_string());
    }
    println!("\n{}", merged.table_text());
    println!(
        "wrote {} ({} studies, {:.2} s wall)",
        args.out.display(),
        experiments.len(),
        wall
    );
    #[cfg(feature = "rerun")]
    let rerun_failed = recording::report_failure(rerun_failure, &args.out);
    #[cfg(not(feature = "rerun"))]
    let rerun_failed = false;
    Ok(exit_code(
        &written.failures,
        &written.interrupted,
        load_failures,
        rerun_failed,
    ))
}

/// `--list`: id, kind and title of every selected study, and the estimate of its work
/// (what the loader held to the limits).
fn list(experiments: &[Experiment]) {
    use microjet::experiment::estimate::number;
    for e in experiments {
        println!(
            "{:<16} {:<20} {}",
            e.file.id,
            e.file.kind.name(),
            e.file.title
        );
        match experiment::estimate_work(e) {
            Ok((w, _)) => println!(
                "{:<16} {} steps in {} simulations, {} recorded samples ({} MiB), ≈ {} s projected",
                "",
                number(w.steps),
                number(w.simulations),
                number(w.samples),
                number(w.bytes / 1_048_576.0),
                number(w.seconds)
            ),
            Err(err) => println!("{:<16} no estimate: {err}", ""),
        }
    }
}

/// Creates the output directory and removes what an interrupted run left there.
fn prepare_output_dir(out: &Path) -> Result<()> {
    for stale in
        pipeline::prepare_output_dir(out).with_context(|| format!("preparing {}", out.display()))?
    {
        eprintln!(
            "note: removed {} left by an interrupted run",
            stale.display()
        );
    }
    Ok(())
}

/// One signal stops the studies (every run polls the flag inside its time loop, so
/// they end within milliseconds), writes what finished and exits with 130. A second one
/// ends the process at once (a temporary being written may then remain: the next run
/// removes it).
fn install_interrupt_handler() {
    let _ = ctrlc::set_handler(|| {
        if INTERRUPTED.swap(true, Ordering::Relaxed) {
            std::process::exit(130);
        }
        eprintln!("\ninterrupted: stopping the studies; finished results are still written");
    });
}

/// The selected experiments in report order, and how many files failed to load
/// (each reported as it fails).
fn load_experiments(args: &Args) -> Result<(Vec<Experiment>, usize)> {
    let mut load_failures = 0;
    let mut experiments = vec![];
    let options = experiment::LoadOptions {
        allow_long: args.allow_long,
    };
    for path in experiment_files(args)? {
        match experiment::load_with(&path, options) {
            Ok(e) => experiments.push(e),
            Err(e) => {
                load_failures += 1;
                eprintln!("error: {e}");
            }
        }
    }
    experiments.retain(|e| selected(e, &args.only));
    experiments.sort_by_key(|e| (e.file.order, e.file.id.clone()));
    Ok((experiments, load_failures))
}

/// A study that ran: its index in the experiments, how it ended, its computing time in
/// seconds and, when it finished, why its files could not be written (if they could not).
struct Finished {
    index: usize,
    outcome: Outcome,
    elapsed: f64,
    write_error: Option<String>,
}

/// Runs every study in parallel, one progress bar each, and writes each finished study's
/// files (figures, exports, report section) on the worker that computed it: rendering
/// and PNG encoding are a third of the run's CPU time, so they run on both cores beside
/// the studies still computing. The longest studies start first ([`longest_first`]), so
/// that no long study is left to run alone at the end.
fn run_studies(experiments: &[Experiment], out_dir: &Path) -> Vec<Finished> {
    let bars = MultiProgress::new();
    let style =
        ProgressStyle::with_template("{prefix:>16} [{bar:30}] {pos:>4}/{len:4} {elapsed:>4} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> ");
    // `par_bridge` hands the studies out in this order as workers become free (an indexed
    // parallel iterator would start the second worker in the middle of the list).
    let mut finished: Vec<Finished> = longest_first(experiments, out_dir)
        .into_iter()
        .par_bridge()
        .map(|i| {
            let exp = &experiments[i];
            let bar = bars.add(
                ProgressBar::new(1)
                    .with_style(style.clone())
                    .with_prefix(exp.file.id.clone()),
            );
            let t = Instant::now();
            let outcome = if INTERRUPTED.load(Ordering::Relaxed) {
                Outcome::Interrupted
            } else {
                match experiment::run(exp, &Bar(bar.clone())) {
                    Ok(out) => Outcome::Done(out),
                    Err(StudyError::Cancelled(_)) => Outcome::Interrupted,
                    Err(e) => Outcome::Failed(e.to_string()),
                }
            };
            let elapsed = t.elapsed().as_secs_f64();
            let write_error = match &outcome {
                Outcome::Done(out) => pipeline::write_study(out_dir, exp, out, elapsed)
                    .err()
                    .map(|e| e.to_string()),
                _ => None,
            };
            bar.finish_with_message(match (&outcome, &write_error) {
                (Outcome::Done(_), None) => "done",
                (Outcome::Done(_), Some(_)) | (Outcome::Failed(_), _) => "FAILED",
                (Outcome::Interrupted, _) => "interrupted",
            });
            Finished {
                index: i,
                outcome,
                elapsed,
                write_error,
            }
        })
        .collect();
    finished.sort_by_key(|f| f.index);
    finished
}

/// The experiments' indices, the longest first: by the study's run time in the previous
/// `results.json` of `out_dir` when it has one (the work estimates are upper bounds, off by
/// up to 100× and in both directions between studies), else by the estimate's projected
/// time (a study with neither counts as the longest, so that it is not left to the end).
fn longest_first(experiments: &[Experiment], out_dir: &Path) -> Vec<usize> {
    let previous = ResultsFile::load_or_default(&out_dir.join(pipeline::RESULTS_FILE))
        .map(|r| r.studies)
        .unwrap_or_default();
    let seconds: Vec<f64> = experiments
        .iter()
        .map(|e| {
            previous
                .iter()
                .find(|s| s.id == e.file.id && s.elapsed_s.is_finite())
                .map(|s| s.elapsed_s)
                .or_else(|| experiment::estimate_work(e).ok().map(|(w, _)| w.seconds))
                .unwrap_or(f64::INFINITY)
        })
        .collect();
    let mut order: Vec<usize> = (0..experiments.len()).collect();
    order.sort_by(|&a, &b| seconds[b].total_cmp(&seconds[a]));
    order
}

/// What the run wrote: the results of this run, who failed or was interrupted, and
/// the run-time table.
struct Written {
    results: ResultsFile,
    failures: Vec<(String, String)>,
    interrupted: Vec<String>,
    timings: String,
}

impl Written {
    fn new() -> Written {
        Written {
            results: ResultsFile::new(format!("microjet {} reproduce", env!("CARGO_PKG_VERSION"))),
            failures: vec![],
            interrupted: vec![],
            timings: String::from("| study | time (s) |\n|---|---|\n"),
        }
    }

    /// Notes every outcome in results.json (a finished study's files are written by then;
    /// `write_error` says why they could not be).
    fn add(
        &mut self,
        exp: &Experiment,
        outcome: Outcome,
        elapsed: f64,
        write_error: Option<String>,
    ) {
        let f = &exp.file;
        self.timings
            .push_str(&format!("| {} | {elapsed:.2} |\n", f.id));
        match outcome {
            Outcome::Done(out) => {
                for w in &out.warnings {
                    eprintln!("warning: {}: {w}", f.id);
                }
                if let Some(e) = write_error {
                    self.failures.push((f.id.clone(), e.clone()));
                    self.results
                        .studies
                        .push(StudyRecord::failed(&f.id, &f.title, elapsed, e));
                    return;
                }
                self.results.quantities.extend(out.quantities);
                self.results
                    .studies
                    .push(StudyRecord::ok(&f.id, &f.title, elapsed));
            }
            Outcome::Failed(message) => {
                for w in experiment::file_regime_warnings(exp) {
                    eprintln!("warning: {}: {w}", f.id);
                }
                self.failures.push((f.id.clone(), message.clone()));
                self.results
                    .studies
                    .push(StudyRecord::failed(&f.id, &f.title, elapsed, message));
            }
            Outcome::Interrupted => {
                self.interrupted.push(f.id.clone());
                self.results.studies.push(StudyRecord::failed(
                    &f.id,
                    &f.title,
                    elapsed,
                    INTERRUPTED_BEFORE_FINISH,
                ));
            }
        }
    }
}

/// The exit code, with the closing messages: 130 when interrupted, 1 when a file was
/// invalid, a study failed or the recording failed.
fn exit_code(
    failures: &[(String, String)],
    interrupted: &[String],
    load_failures: usize,
    rerun_failed: bool,
) -> ExitCode {
    if !interrupted.is_empty() {
        eprintln!(
            "interrupted: {} did not finish; their previous results are kept, marked stale",
            interrupted.join(", ")
        );
        return ExitCode::from(130);
    }
    if INTERRUPTED.load(Ordering::Relaxed) {
        eprintln!(
            "interrupted while writing: every study had finished and its outputs are complete"
        );
        return ExitCode::from(130);
    }
    if load_failures > 0 {
        eprintln!(
            "error: {load_failures} experiment file{} invalid (see above); {} not run",
            if load_failures == 1 { " is" } else { "s are" },
            if load_failures == 1 {
                "it was"
            } else {
                "they were"
            }
        );
    }
    if !failures.is_empty() {
        let n = failures.len();
        eprintln!(
            "error: {n} {} failed (previous results kept, marked stale; the other studies' outputs are written):",
            if n == 1 { "study" } else { "studies" }
        );
        for (id, message) in failures {
            eprintln!("  {id}: {message}");
        }
    }
    if load_failures > 0 || !failures.is_empty() || rerun_failed {
        return ExitCode::FAILURE;
    }
    ExitCode::SUCCESS
}

/// The `--rerun` / `--save-rrd` recording: opened before the studies run, so that a
/// missing viewer is reported at once, and fed after they finish.
#[cfg(feature = "rerun")]
mod recording {
    use super::{Args, INTERRUPTED_BEFORE_FINISH, Outcome};
    use microjet::experiment::Experiment;
    use microjet::output::ResultsFile;
    use microjet::record::{RecordError, Recorder, Trace, TraceSettings, trace};
    use rayon::prelude::*;
    use std::collections::HashMap;

    /// The recorder the arguments ask for, and why there is none when that failed.
    /// Without a viewer the studies still run and write their files.
    pub fn open(args: &Args) -> (Option<Recorder>, Option<String>) {
        let opened = if let Some(path) = &args.save_rrd {
            Recorder::save(path).inspect(|_| eprintln!("recording to {}", path.display()))
        } else if let Some(url) = &args.rerun_url {
            Recorder::connect(url)
        } else if args.rerun {
            Recorder::spawn()
        } else {
            return (None, None);
        };
        match opened {
            Ok(r) => (Some(r), None),
            Err(e) => {
                eprintln!(
                    "error: rerun: {e}\nThe studies run anyway; their files are written as usual.\n"
                );
                let short = match e {
                    RecordError::ViewerNotFound(_) => {
                        "no rerun viewer (install hint above)".to_string()
                    }
                    other => other.to_string(),
                };
                (None, Some(short))
            }
        }
    }

    /// Representative runs of the studies that finished, by study index.
    pub fn traces(
        wanted: bool,
        experiments: &[Experiment],
        outcomes: &[super::Finished],
    ) -> HashMap<usize, Result<Trace, String>> {
        if !wanted {
            return HashMap::new();
        }
        let settings = TraceSettings::default();
        let stop = || super::INTERRUPTED.load(std::sync::atomic::Ordering::Relaxed);
        outcomes
            .par_iter()
            .filter(|f| matches!(f.outcome, Outcome::Done(_)))
            .map(|f| {
                (
                    f.index,
                    trace::record_cancellable(&experiments[f.index], &settings, &stop)
                        .map_err(|e| e.to_string()),
                )
            })
            .collect()
    }

    /// Logs a study's outcome (and its representative run, when there is one).
    pub fn study(
        rec: &mut Recorder,
        exp: &Experiment,
        outcome: &Outcome,
        trace: Option<&Result<Trace, String>>,
    ) -> Result<(), RecordError> {
        if let Some(Err(e)) = trace {
            eprintln!(
                "warning: {}: no representative run for rerun: {e}",
                exp.file.id
            );
        }
        let trace = trace.and_then(|t| t.as_ref().ok());
        match outcome {
            Outcome::Done(out) => rec.record_study(exp, out, trace).map(|_| ()),
            Outcome::Failed(message) => rec.record_failure(exp, message),
            Outcome::Interrupted => rec.record_failure(exp, INTERRUPTED_BEFORE_FINISH),
        }
    }

    /// Says why the recording is missing; true when it is.
    pub fn report_failure(failure: Option<String>, out: &std::path::Path) -> bool {
        match failure {
            Some(message) => {
                eprintln!(
                    "error: rerun: {message}\n(the studies ran and {} is written; only the recording failed)",
                    out.display()
                );
                true
            }
            None => false,
        }
    }

    /// Adds the summary table, sends the layout and flushes.
    pub fn finish(mut rec: Recorder, results: &ResultsFile) -> Result<(), RecordError> {
        rec.record_summary(results)?;
        rec.finish()
    }
}
