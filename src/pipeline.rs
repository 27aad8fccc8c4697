//! From study results to files: the figures (PNG, SVG, CSV), the study's report
//! section, `results.json` and `REPORT.md` under an output directory.
//!
//! Every file goes through [`write_atomic`], so an interrupted run never leaves a
//! truncated output, and `results.json` is merged: re-running some studies replaces
//! their numbers and keeps everyone else's (a failed study keeps its previous numbers,
//! marked stale). `REPORT.md` is rebuilt from the per-study sections on disk, so it
//! always covers every study that has ever succeeded in this directory.

use crate::experiment::{Experiment, StudyOutput};
use crate::output::{
    OutputError, ResultsFile, remove_stale_temporaries, write_atomic, write_figure_csv,
    write_tree_atomic,
};
use crate::plot::{render_png, render_svg};
use rayon::prelude::*;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// File name of the merged results.
pub const RESULTS_FILE: &str = "results.json";
/// File name of the report.
pub const REPORT_FILE: &str = "REPORT.md";
/// Folder (inside the output directory) of the per-study report sections.
pub const SECTIONS_DIR: &str = "sections";

/// Creates `dir` (and parents) if needed.
pub fn ensure_dir(dir: &Path) -> Result<(), OutputError> {
    std::fs::create_dir_all(dir).map_err(|source| OutputError::Io {
        action: "create directory",
        path: dir.to_path_buf(),
        source,
    })
}

/// Creates `dir` and removes the temporaries a killed run left there and in its
/// sections folder; returns the temporaries removed. The sections folder itself is
/// made by the first study written ([`write_study`]), so a run stopped before any study
/// finished leaves no empty folder.
pub fn prepare_output_dir(dir: &Path) -> Result<Vec<PathBuf>, OutputError> {
    ensure_dir(dir)?;
    let mut removed = remove_stale_temporaries(dir);
    removed.extend(remove_stale_temporaries(&dir.join(SECTIONS_DIR)));
    Ok(removed)
}

/// Writes a study's figures and its report section; returns the files written.
pub fn write_study(
    out_dir: &Path,
    experiment: &Experiment,
    output: &StudyOutput,
    elapsed_s: f64,
) -> Result<Vec<PathBuf>, OutputError> {
    ensure_dir(out_dir)?;
    let sections = out_dir.join(SECTIONS_DIR);
    ensure_dir(&sections)?;
    // Every figure's three files in parallel (the PNGs' rendering and encoding is most
    // of a study's writing time), in the figures' order.
    let mut written = output
        .figures
        .par_iter()
        .flat_map_iter(|fig| [("png", 0), ("svg", 1), ("csv", 2)].map(|kind| (fig, kind)))
        .map(|(fig, (ext, kind))| {
            let path = out_dir.join(format!("{}.{ext}", fig.id));
            match kind {
                0 => render_png(fig, &path)?,
                1 => render_svg(fig, &path)?,
                _ => write_figure_csv(fig, &path)?,
            }
            Ok(path)
        })
        .collect::<Result<Vec<PathBuf>, OutputError>>()?;
    for export in &output.exports {
        let dir = out_dir.join(&export.dir);
        write_tree_atomic(&dir, &export.files)?;
        written.extend(export.files.iter().map(|(p, _)| dir.join(p)));
    }
    let md = study_section(experiment, output, elapsed_s);
    let path = sections.join(format!("{}.md", experiment.file.id));
    write_atomic(&path, md.as_bytes())?;
    written.push(path);
    Ok(written)
}

/// A study's section of REPORT.md: its heading, definition and run time, figures, the
/// quantities against the paper, the comparison mark, the study's own prose and its
/// warnings.
fn study_section(experiment: &Experiment, output: &StudyOutput, elapsed_s: f64) -> String {
    let f = &experiment.file;
    let mut md = String::new();
    let _ = writeln!(
        md,
        "<!-- order: {} -->\n## {} — {}\n",
        f.order, f.id, f.title
    );
    if !f.description.trim().is_empty() {
        let _ = writeln!(md, "{}\n", f.description.trim());
    }
    let _ = writeln!(
        md,
        "Definition: `{}` · run time {:.2} s\n",
        experiment.path.display(),
        elapsed_s
    );
    for fig in &output.figures {
        let _ = writeln!(md, "![{}]({}.png)\n", fig.title, fig.id);
    }
    if !output.quantities.is_empty() {
        let _ = writeln!(
            md,
            "| result | reproduced | unit | paper | tolerance | verdict |\n|---|---|---|---|---|---|"
        );
        for q in &output.quantities {
            let (paper, tol, verdict) = q.paper_cells();
            let _ = writeln!(
                md,
                "| `{}` | {} | {} | {paper} | {tol} | {verdict} |",
                q.id,
                fmt_value(q.value),
                q.unit
            );
        }
        md.push('\n');
    }
    if let Some(other) = &f.compare_with {
        // Filled in by `write_report`, which holds every study's merged results.
        let _ = writeln!(md, "{COMPARE_MARK}{other} -->\n");
    }
    md.push_str(output.report.trim());
    md.push_str("\n\n");
    if !output.warnings.is_empty() {
        md.push_str("**Warnings**\n\n");
        for w in &output.warnings {
            let _ = writeln!(md, "- {w}");
        }
        md.push('\n');
    }
    md
}

fn fmt_value(v: f64) -> String {
    if v == 0.0 || (1e-3..1e6).contains(&v.abs()) {
        let digits = if v == 0.0 {
            0
        } else {
            (4 - v.abs().log10().floor() as i32).max(0) as usize
        };
        format!("{v:.digits$}")
    } else {
        format!("{v:.4e}")
    }
}

/// What [`merge_results`] did.
#[derive(Debug)]
pub struct Merged {
    /// The merged results, as saved.
    pub results: ResultsFile,
    /// Where an unreadable previous `results.json` was moved (it is kept, never
    /// overwritten: it may hold numbers worth recovering by hand).
    pub set_aside: Option<PathBuf>,
}

/// Merges `results` into `out_dir/results.json` and saves it. A previous file that
/// cannot be read (edited by hand, another schema) is renamed to
/// `results.json.unreadable-<n>` and the merge starts from empty.
pub fn merge_results(out_dir: &Path, results: ResultsFile) -> Result<Merged, OutputError> {
    ensure_dir(out_dir)?;
    let path = out_dir.join(RESULTS_FILE);
    let (mut merged, set_aside) = match ResultsFile::load_or_default(&path) {
        Ok(r) => (r, None),
        Err(OutputError::Json { .. } | OutputError::Format { .. }) => {
            let aside = (0..)
                .map(|n| out_dir.join(format!("{RESULTS_FILE}.unreadable-{n}")))
                .find(|p| !p.exists())
                .unwrap_or_else(|| out_dir.join(format!("{RESULTS_FILE}.unreadable")));
            std::fs::rename(&path, &aside)
                .map_err(|e| OutputError::io("cannot set aside", &path, e))?;
            (ResultsFile::default(), Some(aside))
        }
        Err(e) => return Err(e),
    };
    merged.merge(results);
    merged.save(&path)?;
    Ok(Merged {
        results: merged,
        set_aside,
    })
}

/// The line of a section that `write_report` replaces by the comparison with another
/// study (`compare_with` in the experiment file).
const COMPARE_MARK: &str = "<!-- compare: ";

/// The results of `study`, each with its name after the study id.
fn named_results<'a>(
    results: &'a ResultsFile,
    study: &'a str,
) -> impl Iterator<Item = (&'a str, &'a crate::output::Quantity)> {
    results
        .quantities
        .iter()
        .filter(move |q| q.study == study)
        .map(|q| (q.id.split_once('.').map_or("", |(_, n)| n), q))
}

/// The results `study` shares with `other` (same name after the study id, same unit),
/// side by side with the relative change, led by a sentence on the first of them.
fn comparison(results: &ResultsFile, study: &str, other: &str) -> String {
    let pairs: Vec<_> = named_results(results, study)
        .filter_map(|(name, q)| {
            named_results(results, other)
                .find(|(n, o)| *n == name && o.unit == q.unit)
                .map(|(_, o)| (name, q, o))
        })
        .collect();
    let Some((name, q, o)) = pairs.first() else {
        return format!(
            "*Compared with `{other}`:* no result of `{other}` with the same name is in results.json \
             (run both studies)."
        );
    };
    let change = |a: f64, b: f64| {
        if b != 0.0 {
            format!("{:+.1} %", (a / b - 1.0) * 100.0)
        } else {
            "—".to_string()
        }
    };
    let mut md = format!(
        "*Compared with `{other}`:* `{name}` is {} {} here against {} {} there ({}).\n\n\
         | result | `{study}` | `{other}` | change |\n|---|---|---|---|\n",
        fmt_value(q.value),
        q.unit,
        fmt_value(o.value),
        o.unit,
        change(q.value, o.value)
    );
    for (name, q, o) in &pairs {
        let _ = writeln!(
            md,
            "| `{name}` | {} {} | {} {} | {} |",
            fmt_value(q.value),
            q.unit,
            fmt_value(o.value),
            o.unit,
            change(q.value, o.value)
        );
    }
    md.trim_end().to_string()
}

/// Rebuilds `REPORT.md` from the results and the per-study sections in `out_dir`.
pub fn write_report(
    out_dir: &Path,
    results: &ResultsFile,
    timings: &str,
) -> Result<PathBuf, OutputError> {
    let sections_dir = out_dir.join(SECTIONS_DIR);
    let mut sections: Vec<(i32, String, String)> = vec![];
    if let Ok(entries) = std::fs::read_dir(&sections_dir) {
        for e in entries.flatten() {
            let p = e.path();
            if p.extension().and_then(|x| x.to_str()) != Some("md") {
                continue;
            }
            let Ok(text) = std::fs::read_to_string(&p) else {
                continue;
            };
            let order = text
                .lines()
                .next()
                .and_then(|l| l.strip_prefix("<!-- order: "))
                .and_then(|l| l.strip_suffix(" -->"))
                .and_then(|n| n.trim().parse().ok())
                .unwrap_or(i32::MAX);
            let name = p
                .file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or("")
                .to_string();
            sections.push((order, name, text));
        }
    }
    sections.sort();
    let (pass, miss, info) = results.tally();
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# microjet — reproduction report\n\nLockerby & Carpenter, \"Modeling and Design of Microjet Actuators\" (AIAA J.), \
         reproduced by `cargo run --bin reproduce`. Generated by {}.\n\n\
         {pass} numbers within tolerance of the paper, {miss} outside it, {info} without a paper value.\n\n\
         ## Paper vs reproduced\n\n{}\n",
        results.generated_by,
        results.table_markdown()
    );
    let _ = writeln!(
        md,
        "## Choices the paper leaves open\n\n\
         * **d31** of the PZT: {} pm/V, PZT-5A (the paper's E_p = 63 GPa is PZT-5A's modulus); an experiment file \
           may override it (`d31_pm_per_v`).\n\
         * **Drive amplitude**: a field of {} V/µm across the PZT unless a file says otherwise (20 V on the Crook \
           device); a fixed field keeps the deflection ∝ g across the pressure-jump scales.\n\
         * **Drive frequency** of Figs. 3–4, **whose dV/dt** the incompressible solution uses, the \
           **pressure-jump damping** and the **Helmholtz-oscillation criterion**: each study's section names its \
           choice and shows how its headline number moves with the alternatives.\n\
         * **Jet velocity** Ū is the cross-section mean of the outlet velocity u₂ (Eq. 10) throughout.\n",
        crate::model::device::PZT5A_D31 * 1e12,
        crate::model::device::DRIVE_FIELD * 1e-6
    );
    if !timings.is_empty() {
        let _ = writeln!(md, "## Run times\n\n{timings}\n");
    }
    for (_, name, text) in sections {
        let body = text
            .lines()
            .skip(1)
            .map(|line| match line.strip_prefix(COMPARE_MARK) {
                Some(rest) => comparison(results, &name, rest.trim_end_matches(" -->")),
                None => line.to_string(),
            })
            .collect::<Vec<_>>()
            .join("\n");
        md.push_str(body.trim());
        md.push_str("\n\n");
    }
    let path = out_dir.join(REPORT_FILE);
    write_atomic(&path, md.as_bytes())?;
    Ok(path)
}
