//! `results.json`: every reproduced number next to the paper's, with a verdict.
//!
//! ```json
//! {"schema": 1, "generated_by": "microjet 0.1.0",
//!  "quantities": [{"id": "fig3.optimal_orifice_radius_mm", "study": "fig3",
//!                  "value": 0.52, "unit": "mm", "paper": 0.51,
//!                  "paper_note": "experiment 0.5 ± 0.05", "tolerance": 0.05, "pass": true}],
//!  "studies": [{"id": "fig3", "title": "Optimal orifice radius", "elapsed_s": 12.5,
//!               "status": "ok"}]}
//! ```
//!
//! Studies are run one at a time or all together, so the file is *merged*, not
//! overwritten: [`ResultsFile::merge`] replaces what a new run recomputed and keeps
//! everything else, and a study that fails keeps its previous numbers (marked
//! `stale`) instead of erasing them. The same data renders as the terminal table of
//! `reproduce` and as the Markdown table of `REPORT.md`.

use super::{OutputError, write_atomic};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::path::Path;

/// Version of the layout above; bumped on incompatible changes.
pub const SCHEMA_VERSION: u32 = 1;

/// The whole results file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ResultsFile {
    /// Layout version, [`SCHEMA_VERSION`].
    pub schema: u32,
    /// Program and version that wrote the file.
    pub generated_by: String,
    /// Reproduced numbers, grouped by study in study order.
    pub quantities: Vec<Quantity>,
    /// The studies that produced them, in the order they were first run.
    pub studies: Vec<StudyRecord>,
}

/// One reproduced number and how it compares with the paper.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Quantity {
    /// Dotted id, `<study>.<name>_<unit>` by convention (e.g. `fig2.resonance_hz`).
    pub id: String,
    /// Study that computes it; defaults to the id's part before the first `.`.
    #[serde(default)]
    pub study: String,
    /// Reproduced value in `unit`. JSON has no NaN: a failed computation is `null`.
    #[serde(serialize_with = "finite_or_null", deserialize_with = "null_as_nan")]
    pub value: f64,
    /// Unit of `value`, `paper` and `tolerance`, e.g. "mm"; empty if dimensionless.
    pub unit: String,
    /// The paper's value, if it gives one.
    #[serde(default)]
    pub paper: Option<f64>,
    /// Where the paper's value comes from or what it means ("experiment 0.5 ± 0.05").
    #[serde(default)]
    pub paper_note: String,
    /// Largest acceptable |value − paper|, in `unit`.
    #[serde(default)]
    pub tolerance: Option<f64>,
    /// |value − paper| ≤ tolerance; `None` when there is nothing to compare with.
    #[serde(default)]
    pub pass: Option<bool>,
    /// Kept from an earlier run because the study failed this time.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub stale: bool,
}

/// Outcome of one study.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StudyStatus {
    /// Ran to completion.
    Ok,
    /// Stopped with an error (see the record's `message`).
    Failed,
    /// Not run (e.g. disabled or filtered out).
    Skipped,
}

/// One study's run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyRecord {
    /// Study id, the prefix of its quantities' ids (e.g. `fig3`).
    pub id: String,
    /// Human-readable title.
    pub title: String,
    /// Wall-clock time of the run, s.
    #[serde(serialize_with = "finite_or_null", deserialize_with = "null_as_nan")]
    pub elapsed_s: f64,
    /// How it ended.
    pub status: StudyStatus,
    /// Error message of a failed study.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub message: Option<String>,
}

impl Quantity {
    /// A reproduced value without a reference; `study` is taken from the id's prefix.
    pub fn new(id: impl Into<String>, value: f64, unit: impl Into<String>) -> Self {
        let id = id.into();
        Self {
            study: study_of(&id).to_owned(),
            id,
            value,
            unit: unit.into(),
            paper: None,
            paper_note: String::new(),
            tolerance: None,
            pass: None,
            stale: false,
        }
    }

    /// Adds the paper's value and the tolerance, and computes the verdict.
    pub fn compared_with(
        mut self,
        paper: f64,
        tolerance: f64,
        paper_note: impl Into<String>,
    ) -> Self {
        self.paper = Some(paper);
        self.tolerance = Some(tolerance);
        self.paper_note = paper_note.into();
        self.pass = verdict(self.value, self.paper, self.tolerance);
        self
    }

    /// Adds the paper's value as information only (no tolerance, no verdict).
    pub fn with_paper(mut self, paper: f64, paper_note: impl Into<String>) -> Self {
        self.paper = Some(paper);
        self.tolerance = None;
        self.paper_note = paper_note.into();
        self.pass = None;
        self
    }

    /// Assigns the quantity to `study` explicitly.
    pub fn in_study(mut self, study: impl Into<String>) -> Self {
        self.study = study.into();
        self
    }

    /// The study this quantity belongs to (explicit, else the id's prefix).
    pub fn study_id(&self) -> &str {
        if self.study.is_empty() {
            study_of(&self.id)
        } else {
            &self.study
        }
    }

    /// The paper's value, the tolerance (`± t`) and the verdict (`pass`, `**MISS**`) as
    /// the Markdown tables of the report and the recording write them, `—` for none.
    pub fn paper_cells(&self) -> (String, String, &'static str) {
        let paper = self.paper.map_or("—".to_string(), |p| format!("{p}"));
        let tol = self.tolerance.map_or("—".to_string(), |t| format!("± {t}"));
        let verdict = match self.pass {
            Some(true) => "pass",
            Some(false) => "**MISS**",
            None => "—",
        };
        (paper, tol, verdict)
    }
}

/// |value − paper| ≤ tolerance, with a hair of slack so that a value quoted to the
/// tolerance's own precision (0.56 vs 0.51 ± 0.05) is not failed by rounding.
fn verdict(value: f64, paper: Option<f64>, tolerance: Option<f64>) -> Option<bool> {
    let (p, tol) = (paper?, tolerance?);
    if !(p.is_finite() && tol.is_finite() && tol >= 0.0) {
        return None;
    }
    if !value.is_finite() {
        return Some(false);
    }
    let slack = 1e-9 * tol.max(p.abs());
    Some((value - p).abs() <= tol + slack)
}

fn study_of(id: &str) -> &str {
    id.split('.').next().unwrap_or(id)
}

impl StudyRecord {
    /// A study that completed.
    pub fn ok(id: impl Into<String>, title: impl Into<String>, elapsed_s: f64) -> Self {
        Self {
            id: id.into(),
            title: title.into(),
            elapsed_s,
            status: StudyStatus::Ok,
            message: None,
        }
    }

    /// A study that failed with `message`.
    pub fn failed(
        id: impl Into<String>,
        title: impl Into<String>,
        elapsed_s: f64,
        message: impl Into<String>,
    ) -> Self {
        Self {
            status: StudyStatus::Failed,
            message: Some(message.into()),
            ..Self::ok(id, title, elapsed_s)
        }
    }

    /// A study that was not run.
    pub fn skipped(id: impl Into<String>, title: impl Into<String>) -> Self {
        Self {
            status: StudyStatus::Skipped,
            ..Self::ok(id, title, 0.0)
        }
    }
}

impl Default for ResultsFile {
    fn default() -> Self {
        Self::new(format!("microjet {}", env!("CARGO_PKG_VERSION")))
    }
}

impl ResultsFile {
    /// An empty results file.
    pub fn new(generated_by: impl Into<String>) -> Self {
        Self {
            schema: SCHEMA_VERSION,
            generated_by: generated_by.into(),
            quantities: Vec::new(),
            studies: Vec::new(),
        }
    }

    /// Reads `path`, rejecting other schema versions.
    pub fn load(path: &Path) -> Result<Self, OutputError> {
        let text =
            std::fs::read_to_string(path).map_err(|e| OutputError::io("cannot read", path, e))?;
        // Check the version before the layout so an old or future file gets a clear
        // message instead of a missing-field error.
        let probe: serde_json::Value =
            serde_json::from_str(&text).map_err(|source| OutputError::Json {
                path: path.to_path_buf(),
                source,
            })?;
        let schema = probe.get("schema").and_then(serde_json::Value::as_u64);
        if schema != Some(u64::from(SCHEMA_VERSION)) {
            return Err(OutputError::Format {
                path: path.to_path_buf(),
                message: format!(
                    "schema {} (this program reads schema {SCHEMA_VERSION})",
                    schema.map_or_else(|| "missing".to_owned(), |s| s.to_string())
                ),
            });
        }
        serde_json::from_value(probe).map_err(|source| OutputError::Json {
            path: path.to_path_buf(),
            source,
        })
    }

    /// Reads `path`, or starts empty if it does not exist yet (the first run).
    pub fn load_or_default(path: &Path) -> Result<Self, OutputError> {
        match Self::load(path) {
            Err(OutputError::Io { source, .. })
                if source.kind() == std::io::ErrorKind::NotFound =>
            {
                Ok(Self::default())
            }
            other => other,
        }
    }

    /// Writes pretty JSON to `path`, atomically.
    pub fn save(&self, path: &Path) -> Result<(), OutputError> {
        let mut json = serde_json::to_string_pretty(self).map_err(|source| OutputError::Json {
            path: path.to_path_buf(),
            source,
        })?;
        json.push('\n');
        write_atomic(path, json.as_bytes())
    }

    /// Folds a newer run into this file.
    ///
    /// * A study in `newer` replaces the old record of the same id.
    /// * Its quantities replace the old ones of that study, except when it did not
    ///   succeed and brought no numbers: then the old numbers stay, marked stale, so a
    ///   crash never erases good results.
    /// * Studies and quantities `newer` does not mention are kept as they were.
    /// * A quantity of `newer` replaces any old quantity with the same id.
    ///
    /// The result lists studies in first-run order (new ones appended) and quantities
    /// grouped by study in that order; `generated_by` is taken from `newer`.
    pub fn merge(&mut self, newer: ResultsFile) {
        let ResultsFile {
            generated_by,
            quantities: new_quantities,
            studies: new_studies,
            ..
        } = newer;

        let mut old_quantities = std::mem::take(&mut self.quantities);
        for study in &new_studies {
            let brought_numbers = new_quantities.iter().any(|q| q.study_id() == study.id);
            if study.status == StudyStatus::Ok || brought_numbers {
                old_quantities.retain(|q| q.study_id() != study.id);
            } else {
                for q in old_quantities
                    .iter_mut()
                    .filter(|q| q.study_id() == study.id)
                {
                    q.stale = true;
                }
            }
        }
        old_quantities.retain(|q| new_quantities.iter().all(|n| n.id != q.id));

        for study in new_studies {
            match self.studies.iter_mut().find(|s| s.id == study.id) {
                Some(slot) => *slot = study,
                None => self.studies.push(study),
            }
        }

        let mut pool: Vec<Quantity> = old_quantities.into_iter().chain(new_quantities).collect();
        let mut ordered = Vec::with_capacity(pool.len());
        for study in &self.studies {
            let (mine, rest): (Vec<_>, Vec<_>) =
                pool.into_iter().partition(|q| q.study_id() == study.id);
            ordered.extend(mine);
            pool = rest;
        }
        ordered.extend(pool);
        self.quantities = ordered;
        self.schema = SCHEMA_VERSION;
        self.generated_by = generated_by;
    }

    /// Looks a quantity up by id.
    pub fn quantity(&self, id: &str) -> Option<&Quantity> {
        self.quantities.iter().find(|q| q.id == id)
    }

    /// The paper-vs-reproduced table as aligned plain text, for the terminal.
    pub fn table_text(&self) -> String {
        let (q_rows, s_rows) = (self.quantity_rows(), self.study_rows());
        let mut out = aligned(&QUANTITY_HEADER, &q_rows);
        if !s_rows.is_empty() {
            out.push('\n');
            out.push_str(&aligned(&STUDY_HEADER, &s_rows));
        }
        let (pass, fail, none) = self.tally();
        out.push_str(&format!(
            "\n{pass} within tolerance of the paper, {fail} outside it, {none} without a paper value\n"
        ));
        out
    }

    /// The same table as Markdown, for `REPORT.md`.
    pub fn table_markdown(&self) -> String {
        let mut out = markdown(&QUANTITY_HEADER, &self.quantity_rows());
        let s_rows = self.study_rows();
        if !s_rows.is_empty() {
            out.push('\n');
            out.push_str(&markdown(&STUDY_HEADER, &s_rows));
        }
        out
    }

    /// Counts of (passed, failed, not compared) quantities.
    pub fn tally(&self) -> (usize, usize, usize) {
        self.quantities
            .iter()
            .fold((0, 0, 0), |(p, f, n), q| match q.pass {
                Some(true) => (p + 1, f, n),
                Some(false) => (p, f + 1, n),
                None => (p, f, n + 1),
            })
    }

    fn quantity_rows(&self) -> Vec<Vec<String>> {
        self.quantities
            .iter()
            .map(|q| {
                let with_unit = |v: String| {
                    if q.unit.is_empty() {
                        v
                    } else {
                        format!("{v} {}", q.unit)
                    }
                };
                let verdict = match q.pass {
                    Some(true) => "PASS",
                    Some(false) => "MISS",
                    None => "—",
                };
                vec![
                    q.id.clone(),
                    with_unit(format_sig(q.value)),
                    q.paper
                        .map_or_else(|| "—".to_owned(), |p| with_unit(format_sig(p))),
                    q.tolerance
                        .map_or_else(|| "—".to_owned(), |t| format!("± {}", format_sig(t))),
                    if q.stale {
                        format!("{verdict} (stale)")
                    } else {
                        verdict.to_owned()
                    },
                    q.paper_note.clone(),
                ]
            })
            .collect()
    }

    fn study_rows(&self) -> Vec<Vec<String>> {
        self.studies
            .iter()
            .map(|s| {
                let status = match s.status {
                    StudyStatus::Ok => "ok".to_owned(),
                    StudyStatus::Skipped => "skipped".to_owned(),
                    StudyStatus::Failed => match &s.message {
                        Some(m) => format!("FAILED: {m}"),
                        None => "FAILED".to_owned(),
                    },
                };
                vec![
                    s.id.clone(),
                    s.title.clone(),
                    format!("{:.1} s", s.elapsed_s),
                    status,
                ]
            })
            .collect()
    }
}

const QUANTITY_HEADER: [&str; 6] = [
    "quantity",
    "reproduced",
    "paper",
    "tolerance",
    "verdict",
    "note",
];
const STUDY_HEADER: [&str; 4] = ["study", "title", "time", "status"];

/// Four significant digits: enough to judge agreement at a glance; the JSON keeps
/// full precision.
fn format_sig(v: f64) -> String {
    if !v.is_finite() {
        return if v.is_nan() {
            "NaN".to_owned()
        } else {
            format!("{v}")
        };
    }
    if v == 0.0 {
        return "0".to_owned();
    }
    let mag = v.abs().log10().floor();
    if !(-4.0..6.0).contains(&mag) {
        return format!("{v:.3e}");
    }
    let decimals = (3.0 - mag).max(0.0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

fn one_line(s: &str) -> String {
    s.replace(['\n', '\r'], " ")
}

fn aligned(header: &[&str], rows: &[Vec<String>]) -> String {
    let cells = |row: &[String]| row.iter().map(|c| one_line(c)).collect::<Vec<_>>();
    let rows: Vec<Vec<String>> = rows.iter().map(|r| cells(r)).collect();
    let mut widths: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for row in &rows {
        for (w, c) in widths.iter_mut().zip(row) {
            *w = (*w).max(c.chars().count());
        }
    }
    let line = |row: &[&str]| {
        let mut s = String::new();
        for (i, (c, w)) in row.iter().zip(&widths).enumerate() {
            if i > 0 {
                s.push_str("  ");
            }
            s.push_str(c);
            if i + 1 < row.len() {
                s.extend(std::iter::repeat_n(' ', w - c.chars().count()));
            }
        }
        s.push('\n');
        s
    };
    let mut out = line(header);
    let rule: Vec<String> = widths.iter().map(|w| "-".repeat(*w)).collect();
    out.push_str(&line(&rule.iter().map(String::as_str).collect::<Vec<_>>()));
    for row in &rows {
        out.push_str(&line(&row.iter().map(String::as_str).collect::<Vec<_>>()));
    }
    out
}

fn markdown(header: &[&str], rows: &[Vec<String>]) -> String {
    let cell = |c: &str| one_line(c).replace('|', "\\|");
    let mut out = format!("| {} |\n", header.join(" | "));
    out.push_str(&format!("|{}\n", "---|".repeat(header.len())));
    for row in rows {
        let cells: Vec<String> = row.iter().map(|c| cell(c)).collect();
        out.push_str(&format!("| {} |\n", cells.join(" | ")));
    }
    out
}

fn finite_or_null<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
    if v.is_finite() {
        s.serialize_f64(*v)
    } else {
        s.serialize_none()
    }
}

fn null_as_nan<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn verdict_at_the_edge_of_the_tolerance() {
        let q = Quantity::new("fig3.r_mm", 0.56, "mm").compared_with(0.51, 0.05, "");
        assert_eq!(q.pass, Some(true));
        let q = Quantity::new("fig3.r_mm", 0.5601, "mm").compared_with(0.51, 0.05, "");
        assert_eq!(q.pass, Some(false));
        let q = Quantity::new("fig3.r_mm", f64::NAN, "mm").compared_with(0.51, 0.05, "");
        assert_eq!(q.pass, Some(false));
        assert_eq!(Quantity::new("a.b", 1.0, "").with_paper(2.0, "").pass, None);
        assert_eq!(q.study_id(), "fig3");
    }

    #[test]
    fn significant_digits() {
        assert_eq!(format_sig(1366.24), "1366");
        assert_eq!(format_sig(0.51234), "0.5123");
        assert_eq!(format_sig(1.14), "1.14");
        assert_eq!(format_sig(0.5), "0.5");
        assert_eq!(format_sig(123456789.0), "1.235e8");
        assert_eq!(format_sig(-2.0), "-2");
    }

    #[test]
    fn nan_value_is_stored_as_null() {
        let mut r = ResultsFile::new("t");
        r.quantities.push(Quantity::new("a.x", f64::NAN, "m"));
        let json = serde_json::to_string(&r).expect("serialise");
        assert!(json.contains("\"value\":null"), "{json}");
        let back: ResultsFile = serde_json::from_str(&json).expect("parse");
        assert!(back.quantities[0].value.is_nan());
    }
}
