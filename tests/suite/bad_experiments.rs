//! The corpus of broken experiment files in `tests/bad_experiments/`: each file holds
//! one kind of mistake a user makes when copying and editing a study (or several at
//! once), and lists at its end what the loader must say:
//!
//! * `# problems: N` — how many problems the error reports (all of them, at once);
//! * `# expect: TEXT` — a line the error must contain, with the file, line, column,
//!   field, value and allowed range or suggestion.
//!
//! A new mistake is a new file; this harness needs no change.

use microjet::experiment::{ExperimentError, load};
use std::path::{Path, PathBuf};

fn corpus() -> Vec<PathBuf> {
    crate::support::corpus_files("tests/bad_experiments", "toml")
}

/// The `# key: value` lines of a corpus file.
fn directives<'a>(text: &'a str, key: &str) -> Vec<&'a str> {
    let prefix = format!("# {key}: ");
    text.lines()
        .filter_map(|l| l.strip_prefix(prefix.as_str()))
        .collect()
}

#[test]
fn every_bad_file_is_rejected_with_the_expected_errors() {
    let files = corpus();
    assert!(files.len() >= 25, "only {} bad files", files.len());
    let mut failures = vec![];
    for path in &files {
        let text = std::fs::read_to_string(path).expect("readable");
        let expects = directives(&text, "expect");
        let counts = directives(&text, "problems");
        assert!(
            !expects.is_empty() && counts.len() == 1,
            "{} lists no expectations",
            path.display()
        );
        let err = match load(path) {
            Ok(_) => {
                failures.push(format!("{}: accepted", path.display()));
                continue;
            }
            Err(e) => e,
        };
        let shown = err.to_string();
        let ExperimentError::Invalid { problems, .. } = &err else {
            failures.push(format!("{}: not an Invalid error: {shown}", path.display()));
            continue;
        };
        let n: usize = counts[0].trim().parse().expect("a count");
        if problems.len() != n {
            failures.push(format!(
                "{}: {} problems, expected {n}:\n{shown}",
                path.display(),
                problems.len()
            ));
        }
        for p in problems {
            if p.location.is_none() {
                failures.push(format!("{}: `{}` has no line", path.display(), p.field));
            }
        }
        for e in expects {
            if !shown.contains(e) {
                failures.push(format!(
                    "{}: missing\n    {e}\n  in\n{shown}",
                    path.display()
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn the_corpus_files_are_distinct_mistakes() {
    let files = corpus();
    let mut bodies: Vec<String> = files
        .iter()
        .map(|p| {
            std::fs::read_to_string(p)
                .expect("readable")
                .lines()
                .filter(|l| !l.starts_with('#'))
                .collect::<Vec<_>>()
                .join("\n")
        })
        .collect();
    let n = bodies.len();
    bodies.sort();
    bodies.dedup();
    assert_eq!(bodies.len(), n, "two corpus files hold the same text");
}

#[test]
fn errors_show_the_source_line_and_underline_the_key() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/bad_experiments/02_unknown_device_key.toml");
    let shown = load(&path).expect_err("invalid").to_string();
    assert!(
        shown.contains("   8 | orifice_radius = 0.5\n     | ^^^^^^^^^^^^^^"),
        "{shown}"
    );
}

#[test]
fn the_shipped_experiments_load() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments");
    for e in std::fs::read_dir(dir).expect("experiments/") {
        let path = e.expect("entry").path();
        if path.extension().is_some_and(|x| x == "toml") {
            load(&path).unwrap_or_else(|e| panic!("{e}"));
        }
    }
}
