//! `reproduce` loses nothing: a run killed or interrupted at any point leaves only
//! complete, readable outputs, and a study that fails keeps its previous results
//! while the others are written.
//!
//! The binary runs on copies of the Fig. 2 experiment (several ids, fewer sweep
//! points, so a run takes about a second in the dev profile) in a temporary
//! directory and is stopped at several points: during the studies, at the first
//! output file it replaces, at the first temporary it creates — by SIGKILL (nothing
//! can clean up) and by SIGTERM (the graceful path Ctrl-C also takes). After every
//! stop each file in the output directory must parse: PNG signature and full decode,
//! SVG complete, CSV re-readable, `results.json` valid. A graceful stop leaves no
//! temporary; a SIGKILL may leave one hidden temporary, which the next run removes.

use microjet::output::atomic::temporary_pid;
use microjet::output::{ResultsFile, StudyStatus, read_figure_csv};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant, SystemTime};

const FIG2: &str = include_str!("../../experiments/fig2_resonance.toml");
const STUDIES: [&str; 3] = ["ka", "kb", "kc"];

/// A copy of Fig. 2 under `id`, with a shorter sweep.
fn study(id: &str, points: usize) -> String {
    FIG2.replace("id = \"fig2\"", &format!("id = \"{id}\""))
        .replace("id = \"fig2.", &format!("id = \"{id}."))
        .replace("points = 61", &format!("points = {points}"))
}

/// A copy that diverges: a d31 and a voltage that are each allowed, together a
/// deflection larger than the diaphragm (the runaway-growth guard stops it).
fn diverging(id: &str) -> String {
    study(id, 5)
        .replace(
            "preset = \"crook\"",
            "preset = \"crook\"\nd31_pm_per_v = 5000.0",
        )
        .replace("field_v_per_um = 0.2", "amplitude_v = 10000.0")
}

fn write_experiments(dir: &Path, ids: &[&str], make: impl Fn(&str) -> String) -> Vec<PathBuf> {
    std::fs::create_dir_all(dir).expect("experiment dir");
    ids.iter()
        .map(|id| {
            let p = dir.join(format!("{id}.toml"));
            std::fs::write(&p, make(id)).expect("write experiment");
            p
        })
        .collect()
}

fn spawn(files: &[PathBuf], out: &Path) -> Child {
    Command::new(env!("CARGO_BIN_EXE_reproduce"))
        .args(files)
        .arg("--out")
        .arg(out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn reproduce")
}

fn finish(child: Child) -> (Option<i32>, String) {
    let out = child.wait_with_output().expect("wait");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// Every file below `dir`; temporaries separately.
fn walk(dir: &Path) -> (Vec<PathBuf>, Vec<PathBuf>) {
    let (mut files, mut temps) = (vec![], vec![]);
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p
                .file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| temporary_pid(n).is_some())
            {
                temps.push(p);
            } else {
                files.push(p);
            }
        }
    }
    (files, temps)
}

/// Asserts every output file is complete and readable; returns the temporaries.
fn check_outputs(dir: &Path, when: &str) -> Vec<PathBuf> {
    let (files, temps) = walk(dir);
    for p in &files {
        let bytes = std::fs::read(p).unwrap_or_else(|e| panic!("{when}: {}: {e}", p.display()));
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
        let ext = p.extension().and_then(|x| x.to_str()).unwrap_or("");
        match ext {
            "png" => {
                assert!(
                    bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
                    "{when}: {name} has no PNG signature"
                );
                let img = microjet::plot::png::decode(&bytes)
                    .unwrap_or_else(|e| panic!("{when}: {name} does not decode: {e}"));
                assert!(img.width > 100 && img.height > 100, "{when}: {name}");
            }
            "svg" => {
                let text = String::from_utf8(bytes).expect("svg is UTF-8");
                assert!(
                    text.starts_with("<svg") && text.trim_end().ends_with("</svg>"),
                    "{when}: {name} is not a complete SVG"
                );
            }
            "csv" => {
                let fig = read_figure_csv(p)
                    .unwrap_or_else(|e| panic!("{when}: {name} does not re-read: {e}"));
                assert!(!fig.panels.is_empty(), "{when}: {name} is empty");
            }
            "json" => {
                let r = ResultsFile::load(p)
                    .unwrap_or_else(|e| panic!("{when}: {name} is not valid: {e}"));
                assert!(!r.studies.is_empty(), "{when}: {name} has no study");
            }
            "md" => {
                let text = String::from_utf8(bytes).expect("markdown is UTF-8");
                let complete = if name == "REPORT.md" {
                    text.starts_with("# microjet") && text.contains("## Paper vs reproduced")
                } else {
                    text.starts_with("<!-- order:") && text.ends_with("\n\n")
                };
                assert!(complete, "{when}: {name} is incomplete");
            }
            _ => panic!("{when}: unexpected output {}", p.display()),
        }
    }
    temps
}

/// Newest modification time of the regular outputs.
fn newest(dir: &Path) -> SystemTime {
    walk(dir)
        .0
        .iter()
        .filter_map(|p| p.metadata().and_then(|m| m.modified()).ok())
        .max()
        .unwrap_or(SystemTime::UNIX_EPOCH)
}

#[derive(Debug, Clone, Copy)]
enum When {
    /// A fraction of a full run's duration after the start.
    After(f64),
    /// As soon as an output is replaced.
    FirstReplacedOutput,
    /// As soon as this run has created a temporary (one a killed earlier run left
    /// does not count: the run removes it once its signal handler is installed).
    FirstTemporary,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Signal {
    Kill,
    Term,
}

fn stop(child: &mut Child, signal: Signal) {
    match signal {
        Signal::Kill => {
            let _ = child.kill();
        }
        Signal::Term => {
            let _ = Command::new("kill")
                .arg("-TERM")
                .arg(child.id().to_string())
                .status();
        }
    }
}

#[test]
fn killed_or_interrupted_runs_leave_only_complete_outputs() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let files = write_experiments(&tmp.path().join("experiments"), &STUDIES, |id| {
        study(id, 11)
    });
    let out = tmp.path().join("figures");

    let t0 = Instant::now();
    let (code, stderr) = finish(spawn(&files, &out));
    let full = t0.elapsed();
    assert_eq!(code, Some(0), "first run failed: {stderr}");
    assert!(check_outputs(&out, "after a full run").is_empty());

    let plan = [
        (When::After(0.3), Signal::Kill),
        (When::After(0.5), Signal::Term),
        (When::FirstReplacedOutput, Signal::Kill),
        (When::FirstTemporary, Signal::Kill),
        (When::FirstReplacedOutput, Signal::Term),
        (When::After(0.9), Signal::Kill),
        (When::FirstTemporary, Signal::Term),
    ];
    for (when, signal) in plan {
        let label = format!("{signal:?} at {when:?}");
        let before = newest(&out);
        let mut child = spawn(&files, &out);
        let start = Instant::now();
        let deadline = start + full * 3 + Duration::from_secs(10);
        loop {
            if child.try_wait().expect("try_wait").is_some() {
                break; // finished before the stop point: still a valid case
            }
            let now = Instant::now();
            let due = match when {
                When::After(f) => now - start >= full.mul_f64(f),
                When::FirstReplacedOutput => newest(&out) > before,
                When::FirstTemporary => walk(&out).1.iter().any(|t| {
                    t.file_name()
                        .and_then(|n| n.to_str())
                        .and_then(temporary_pid)
                        == Some(child.id())
                }),
            };
            if due || now > deadline {
                stop(&mut child, signal);
                break;
            }
            std::thread::sleep(Duration::from_micros(200));
        }
        let stopped_after = start.elapsed();
        let (code, stderr) = finish(child);
        let temps = check_outputs(&out, &label);
        eprintln!(
            "{label}: stopped after {stopped_after:?} (full run {full:?}), exit {code:?}, {} temporar{} left",
            temps.len(),
            if temps.len() == 1 { "y" } else { "ies" }
        );
        match signal {
            Signal::Term => {
                assert!(temps.is_empty(), "{label}: temporaries left: {temps:?}");
                assert!(
                    matches!(code, Some(0) | Some(130)),
                    "{label}: exit {code:?}: {stderr}"
                );
            }
            Signal::Kill => {
                // Only hidden temporaries of the killed writer may remain.
                for t in &temps {
                    let name = t.file_name().and_then(|n| n.to_str()).unwrap_or("");
                    assert!(name.starts_with('.'), "{label}: visible temporary {name}");
                }
            }
        }
    }

    // A last complete run removes whatever a killed writer left.
    let (code, stderr) = finish(spawn(&files, &out));
    assert_eq!(code, Some(0), "final run failed: {stderr}");
    assert!(
        check_outputs(&out, "after the final run").is_empty(),
        "a temporary survived the final run"
    );
}

#[test]
fn a_failing_study_keeps_its_old_results_and_the_others_are_written() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let exp = tmp.path().join("experiments");
    let out = tmp.path().join("figures");
    let ids = ["fa", "fb"];
    let files = write_experiments(&exp, &ids, |id| study(id, 7));
    let (code, stderr) = finish(spawn(&files, &out));
    assert_eq!(code, Some(0), "{stderr}");
    let good_png = std::fs::read(out.join("fa.png")).expect("fa.png");
    let good = ResultsFile::load(&out.join("results.json")).expect("results");
    let good_value = good.quantity("fa.resonance_hz").expect("fa result").value;
    let fb_before = std::fs::metadata(out.join("fb.png"))
        .and_then(|m| m.modified())
        .expect("fb.png");

    // fa now diverges; fb still runs.
    write_experiments(&exp, &["fa"], diverging);
    std::thread::sleep(Duration::from_millis(20));
    let (code, stderr) = finish(spawn(&files, &out));
    assert_eq!(code, Some(1), "a failed study must fail the run: {stderr}");
    assert!(
        stderr.contains("1 study failed")
            && stderr.contains("fa: study `fa`: simulation diverged at t = "),
        "the failure names the study and the time: {stderr}"
    );
    assert!(stderr.contains("runaway growth"), "{stderr}");
    assert!(check_outputs(&out, "after a failed study").is_empty());

    assert_eq!(
        std::fs::read(out.join("fa.png")).expect("fa.png kept"),
        good_png,
        "the failed study's previous figure is kept"
    );
    let fb_after = std::fs::metadata(out.join("fb.png"))
        .and_then(|m| m.modified())
        .expect("fb.png");
    assert!(fb_after > fb_before, "the other study was written again");
    let results = ResultsFile::load(&out.join("results.json")).expect("results");
    let fa = results.quantity("fa.resonance_hz").expect("fa kept");
    assert!(fa.stale && fa.value == good_value, "{fa:?}");
    assert!(!results.quantity("fb.resonance_hz").expect("fb").stale);
    let status = |id: &str| {
        results
            .studies
            .iter()
            .find(|s| s.id == id)
            .map(|s| s.status)
    };
    assert_eq!(status("fa"), Some(StudyStatus::Failed));
    assert_eq!(status("fb"), Some(StudyStatus::Ok));
}

#[test]
fn an_unreadable_results_file_is_set_aside_not_lost() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let files = write_experiments(&tmp.path().join("experiments"), &["ua"], |id| study(id, 5));
    let out = tmp.path().join("figures");
    std::fs::create_dir_all(&out).expect("out");
    std::fs::write(
        out.join("results.json"),
        b"{ \"schema\": 1, \"quantities\": [ trunc",
    )
    .expect("corrupt file");
    let (code, stderr) = finish(spawn(&files, &out));
    assert_eq!(code, Some(0), "{stderr}");
    assert!(stderr.contains("could not be read"), "{stderr}");
    let aside = std::fs::read(out.join("results.json.unreadable-0")).expect("set aside");
    assert!(aside.ends_with(b"trunc"));
    assert!(ResultsFile::load(&out.join("results.json")).is_ok());
}

const FIG5: &str = include_str!("../../experiments/fig5_step_response.toml");

/// One coupled run of many minutes (Fig. 5 at one radius for 20 ms at 10⁵ steps per
/// plate period, 1.8·10⁹ steps, accepted with `allow_long_run`): one SIGINT must stop it inside its time loop, within a second,
/// and leave nothing of it: no figure, no section, no empty folder, no temporary.
#[test]
fn one_interrupt_stops_a_single_long_simulation_within_a_second() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let long = FIG5
        .replace("id = \"fig5\"", "id = \"long\"\nallow_long_run = true")
        .replace("id = \"fig5.", "id = \"long.")
        .replace("[3.8, 5.8, 7.8, 9.8]", "[9.8]")
        .replace("puff_time_constants = 5.0", "duration_us = 2e4")
        .replace("steps_per_period = 200", "steps_per_period = 100000");
    let files = write_experiments(&tmp.path().join("experiments"), &["long"], |_| long.clone());
    let out = tmp.path().join("figures");
    let mut child = spawn(&files, &out);
    // Loading (the modal analysis) takes well under a second; then the run steps.
    std::thread::sleep(Duration::from_millis(2500));
    if let Some(status) = child.try_wait().expect("try_wait") {
        let (_, stderr) = finish(child);
        panic!("the long run ended on its own ({status}): {stderr}");
    }
    let sent = Instant::now();
    let _ = Command::new("kill")
        .arg("-INT")
        .arg(child.id().to_string())
        .status();
    let code = loop {
        if let Some(status) = child.try_wait().expect("try_wait") {
            break status.code();
        }
        if sent.elapsed() > Duration::from_secs(10) {
            let _ = child.kill();
            panic!("still running 10 s after one SIGINT");
        }
        std::thread::sleep(Duration::from_millis(2));
    };
    let latency = sent.elapsed();
    let (_, stderr) = finish(child);
    eprintln!("one SIGINT: exit {code:?} after {latency:?}");
    assert_eq!(code, Some(130), "{stderr}");
    assert!(
        latency < Duration::from_secs(1),
        "stopped after {latency:?}"
    );
    assert!(
        stderr.contains("interrupted: long did not finish"),
        "{stderr}"
    );
    let temps = check_outputs(&out, "after one SIGINT");
    assert!(temps.is_empty(), "temporaries left: {temps:?}");
    let (files, _) = walk(&out);
    let names: Vec<String> = files
        .iter()
        .filter_map(|p| p.strip_prefix(&out).ok())
        .map(|p| p.display().to_string())
        .collect();
    assert!(
        names
            .iter()
            .all(|n| n == "results.json" || n == "REPORT.md"),
        "only the run's summary may be written: {names:?}"
    );
    assert!(
        !out.join("sections").exists(),
        "an empty sections/ was left"
    );
    let results = ResultsFile::load(&out.join("results.json")).expect("results");
    let status = results
        .studies
        .iter()
        .find(|s| s.id == "long")
        .map(|s| s.status);
    assert_eq!(status, Some(StudyStatus::Failed));
}
