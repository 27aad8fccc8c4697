//! What the viewer shows before it computes anything: every study defined in
//! `experiments/`, and the results `reproduce` already wrote for it (`results.json`,
//! the figures' CSVs), with a verdict on whether those results are there and current.
//!
//! A study's figures are found the way `reproduce` writes them: its report section
//! (`sections/<id>.md`) lists each figure as `![title](<figure id>.png)`, and every
//! figure has a lossless `<figure id>.csv` beside it. Results are *stale* when the
//! experiment file changed after they were written, or when the last run of the study
//! failed and `results.json` kept older numbers.

use crate::experiment::{self, Experiment};
use crate::figure::Figure;
use crate::output::results::{Quantity, ResultsFile, StudyRecord, StudyStatus};
use crate::output::{OutputError, read_figure_csv};
use crate::pipeline::{RESULTS_FILE, SECTIONS_DIR};
use std::path::{Path, PathBuf};
use std::time::SystemTime;

/// Whether stored results can be trusted for a study.
#[derive(Debug, Clone, PartialEq)]
pub enum Freshness {
    /// Nothing stored for it.
    Missing(String),
    /// Stored, but older than its definition or kept from before a failed run.
    Stale(String),
    /// Stored and newer than its definition.
    Fresh,
}

impl Freshness {
    /// A one-word status for lists.
    pub fn word(&self) -> &'static str {
        match self {
            Freshness::Missing(_) => "missing",
            Freshness::Stale(_) => "stale",
            Freshness::Fresh => "up to date",
        }
    }
}

/// The results of one study as found on disk.
#[derive(Debug, Clone)]
pub struct StoredResults {
    /// Its figures, read from the CSVs.
    pub figures: Vec<Figure>,
    /// Its headline numbers, from `results.json`.
    pub quantities: Vec<Quantity>,
    /// Its last run, from `results.json`.
    pub record: Option<StudyRecord>,
    /// Whether they can be trusted.
    pub freshness: Freshness,
    /// Files that exist but could not be read.
    pub problems: Vec<String>,
    /// Its section of REPORT.md (Markdown), empty when missing.
    pub report: String,
}

/// One experiment file and its stored results.
#[derive(Debug, Clone)]
pub struct StudyEntry {
    /// The file.
    pub path: PathBuf,
    /// Its text, as read.
    pub text: String,
    /// Study id (the file's, or its stem when the file does not parse).
    pub id: String,
    /// Title for lists.
    pub title: String,
    /// Order in lists.
    pub order: i32,
    /// The checked experiment, or every problem of the file.
    pub experiment: Result<Experiment, String>,
    /// What `reproduce` left for it.
    pub stored: StoredResults,
}

/// State of the results file as a whole.
#[derive(Debug, Clone, PartialEq)]
pub enum ResultsState {
    /// Read.
    Loaded,
    /// Not there yet.
    Missing(String),
    /// There but unreadable.
    Unreadable(String),
}

/// Every study, in order, and the results directory's state.
#[derive(Debug, Clone)]
pub struct Catalog {
    /// Where the experiment files are.
    pub experiments_dir: PathBuf,
    /// Where `reproduce` writes.
    pub results_dir: PathBuf,
    /// The studies, sorted by (order, id).
    pub entries: Vec<StudyEntry>,
    /// `results.json`'s state.
    pub results: ResultsState,
    /// A problem listing `experiments_dir` itself.
    pub listing_error: Option<String>,
}

impl Catalog {
    /// Reads every `*.toml` of `experiments_dir` and the results in `results_dir`.
    /// Never fails: what cannot be read is described in the catalog.
    pub fn load(experiments_dir: &Path, results_dir: &Path) -> Catalog {
        let mut listing_error = None;
        let mut files: Vec<PathBuf> = match std::fs::read_dir(experiments_dir) {
            Ok(rd) => rd
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().and_then(|x| x.to_str()) == Some("toml"))
                .collect(),
            Err(e) => {
                listing_error = Some(format!(
                    "cannot list {}: {e} (start the viewer in the repository root, or pass --experiments DIR)",
                    experiments_dir.display()
                ));
                vec![]
            }
        };
        files.sort();
        let results_path = results_dir.join(RESULTS_FILE);
        let (results_file, results) = match ResultsFile::load(&results_path) {
            Ok(r) => (Some(r), ResultsState::Loaded),
            Err(OutputError::Io { source, .. })
                if source.kind() == std::io::ErrorKind::NotFound =>
            {
                (
                    None,
                    ResultsState::Missing(format!(
                        "No results yet: {} does not exist. Run `cargo run --release --bin reproduce` \
                         to compute every study, or select a study and press Run.",
                        results_path.display()
                    )),
                )
            }
            Err(e) => (
                None,
                ResultsState::Unreadable(format!(
                    "{} cannot be read ({e}); run `cargo run --release --bin reproduce` to rewrite it.",
                    results_path.display()
                )),
            ),
        };
        let mut entries: Vec<StudyEntry> = files
            .into_iter()
            .map(|path| load_entry(&path, results_dir, results_file.as_ref(), &results))
            .collect();
        entries.sort_by(|a, b| (a.order, &a.id).cmp(&(b.order, &b.id)));
        Catalog {
            experiments_dir: experiments_dir.to_path_buf(),
            results_dir: results_dir.to_path_buf(),
            entries,
            results,
            listing_error,
        }
    }
}

fn load_entry(
    path: &Path,
    results_dir: &Path,
    results: Option<&ResultsFile>,
    state: &ResultsState,
) -> StudyEntry {
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("study")
        .to_string();
    let (text, experiment) = match std::fs::read_to_string(path) {
        Ok(text) => {
            let exp = experiment::parse(&text, path).map_err(|e| e.to_string());
            (text, exp)
        }
        Err(e) => (
            String::new(),
            Err(format!("cannot read {}: {e}", path.display())),
        ),
    };
    let (id, title, order) = match &experiment {
        Ok(e) => (e.file.id.clone(), e.file.title.clone(), e.file.order),
        Err(_) => (stem.clone(), format!("{stem} (invalid file)"), i32::MAX),
    };
    let stored = stored_results(&id, path, results_dir, results, state);
    StudyEntry {
        path: path.to_path_buf(),
        text,
        id,
        title,
        order,
        experiment,
        stored,
    }
}

/// Figure ids a report section refers to (`![...](<id>.png)`), in order.
pub fn figure_ids_in_section(markdown: &str) -> Vec<String> {
    let mut ids = vec![];
    let mut rest = markdown;
    while let Some(start) = rest.find("](") {
        rest = &rest[start + 2..];
        let Some(end) = rest.find(')') else { break };
        let target = &rest[..end];
        if let Some(id) = target.strip_suffix(".png")
            && !id.contains('/')
            && !ids.iter().any(|i| i == id)
        {
            ids.push(id.to_string());
        }
        rest = &rest[end..];
    }
    ids
}

fn modified(path: &Path) -> Option<SystemTime> {
    std::fs::metadata(path).and_then(|m| m.modified()).ok()
}

fn stored_results(
    id: &str,
    definition: &Path,
    results_dir: &Path,
    results: Option<&ResultsFile>,
    state: &ResultsState,
) -> StoredResults {
    let section = results_dir.join(SECTIONS_DIR).join(format!("{id}.md"));
    let report = std::fs::read_to_string(&section).unwrap_or_default();
    let (figures, problems, oldest) = stored_figures(id, results_dir, &report, modified(&section));
    let quantities: Vec<Quantity> = results
        .map(|r| {
            r.quantities
                .iter()
                .filter(|q| q.study_id() == id)
                .cloned()
                .collect()
        })
        .unwrap_or_default();
    let record = results.and_then(|r| r.studies.iter().find(|s| s.id == id).cloned());
    let freshness = freshness(
        id,
        (definition, results_dir, state),
        (&figures, &quantities, record.as_ref()),
        oldest,
    );
    // The section starts with a machine-read order comment; people need not see it.
    let report = report
        .lines()
        .filter(|l| !l.starts_with("<!-- order:"))
        .collect::<Vec<_>>()
        .join("\n");
    StoredResults {
        figures,
        quantities,
        record,
        freshness,
        problems,
        report,
    }
}

/// The figures the study's section links (its id when it links none), read back from
/// their CSVs; what could not be read; and the oldest file's time (from `section_time`).
fn stored_figures(
    id: &str,
    results_dir: &Path,
    report: &str,
    section_time: Option<SystemTime>,
) -> (Vec<Figure>, Vec<String>, Option<SystemTime>) {
    let mut figure_ids = figure_ids_in_section(report);
    if figure_ids.is_empty() {
        figure_ids.push(id.to_string());
    }
    let mut figures = vec![];
    let mut problems = vec![];
    let mut oldest = section_time;
    for fid in &figure_ids {
        let csv = results_dir.join(format!("{fid}.csv"));
        if !csv.exists() {
            continue;
        }
        match read_figure_csv(&csv) {
            Ok(fig) => {
                figures.push(fig);
                if let Some(t) = modified(&csv) {
                    oldest = Some(oldest.map_or(t, |o| o.min(t)));
                }
            }
            Err(e) => problems.push(e.to_string()),
        }
    }
    (figures, problems, oldest)
}

/// Whether what reproduce wrote of study `id` is there, and current.
fn freshness(
    id: &str,
    (definition, results_dir, state): (&Path, &Path, &ResultsState),
    (figures, quantities, record): (&[Figure], &[Quantity], Option<&StudyRecord>),
    oldest: Option<SystemTime>,
) -> Freshness {
    if figures.is_empty() && quantities.is_empty() {
        Freshness::Missing(match state {
            ResultsState::Loaded => format!(
                "No results for `{id}` in {}: run `cargo run --release --bin reproduce -- --only {id}`, or press Run.",
                results_dir.display()
            ),
            ResultsState::Missing(m) | ResultsState::Unreadable(m) => m.clone(),
        })
    } else if let Some(StudyRecord {
        status: StudyStatus::Failed,
        message,
        ..
    }) = record
    {
        Freshness::Stale(format!(
            "The last run of `{id}` failed ({}); what is shown is from an earlier run.",
            message.as_deref().unwrap_or("no message")
        ))
    } else if quantities.iter().any(|q| q.stale) {
        Freshness::Stale(format!(
            "results.json keeps numbers of `{id}` from before a failed run."
        ))
    } else if let (Some(def), Some(written)) = (modified(definition), oldest)
        && def > written
    {
        Freshness::Stale(format!(
            "{} was changed after these results were written: run reproduce again, or press Run.",
            definition.display()
        ))
    } else if figures.is_empty() {
        Freshness::Stale(format!(
            "results.json has numbers for `{id}` but its figure CSVs are missing from {}.",
            results_dir.display()
        ))
    } else {
        Freshness::Fresh
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn section_figure_links_are_found() {
        let md = "## fig7\n![Fig. 7](fig7.png)\n\ntext ![b](fig8.png) [link](x.md) ![c](sub/y.png) ![Fig. 7](fig7.png)";
        assert_eq!(figure_ids_in_section(md), vec!["fig7", "fig8"]);
    }
}
