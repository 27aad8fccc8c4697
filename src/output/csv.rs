//! Figures as CSV: every number of a figure in one file, and back.
//!
//! The CSV is the figure's data for other tools (pandas, Excel, a CFD code reading a
//! velocity history as an inlet boundary condition) and the format the viewer opens.
//!
//! # Layout
//!
//! *Long* format, one row per point, so that panels and series with different x
//! values (a sweep next to a time history) share one table:
//!
//! ```text
//! # microjet figure: fig3
//! # title: Maximum jet velocity vs orifice radius
//! # panel 0: "" | x: orifice radius R_o (mm) | y: maximum mean velocity Ū_max (m/s)
//! # meta: {"format":"microjet-figure-csv","version":1,...}
//! panel,series,orifice radius R_o (mm),maximum mean velocity Ū_max (m/s)
//! 0,numerical,0.3,41.25
//! 0,numerical,0.35,47.5
//! 0,incompressible,0.3,90.125
//! ```
//!
//! * `panel` is the 0-based panel index (reading order), `series` the legend name.
//!   Rows of one series are contiguous and in drawing order.
//! * The two value columns are named after the axis labels (units included) when every
//!   panel has the same labels, otherwise `x` and `y`; the comment lines give each
//!   panel's labels either way. Readers should take the columns by position.
//! * Numbers are the shortest text that parses back to the same `f64` (plain decimal
//!   for 1e-4 ≤ |v| < 1e15, otherwise `1.5e-7` style), so nothing is lost; non-finite
//!   values are `NaN`, `inf`, `-inf`.
//! * Lines starting with `#` are comments. `# meta:` holds the figure as JSON without
//!   its points (styles, colours, markers, axis ranges), which makes the round trip
//!   through [`read_figure_csv`] lossless. UTF-8, no byte-order mark, `\n` line ends,
//!   fields quoted per RFC 4180 when needed.
//!
//! With pandas: `pd.read_csv(path, comment="#")`, then e.g.
//! `df[df.series == "R_o = 9.8 µm"].iloc[:, 2:4]` for one series' `(x, y)` columns.
//!
//! [`read_figure_csv`] also accepts CSVs written by hand or by other tools: without a
//! `# meta:` line, a header of 2 (`x,y`), 3 (`series,x,y`) or 4 (`panel,series,x,y`)
//! columns is read by position, series are grouped by name, and the value columns'
//! header names become the axis labels.

use super::{OutputError, write_atomic};
use crate::figure::{Axis, Figure, Panel, Series};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::Path;

/// Tag of the `# meta:` JSON, so that a foreign comment is not mistaken for ours.
const META_FORMAT: &str = "microjet-figure-csv";
/// Version of the layout described in the module documentation.
const META_VERSION: u32 = 1;
const META_PREFIX: &str = "# meta:";

/// What the `# meta:` line holds: the figure without points, and how many rows each
/// series owns so that rows can be given back to the right series even when two
/// series of a panel share a name.
#[derive(Serialize, Deserialize)]
struct Meta {
    format: String,
    version: u32,
    figure: Figure,
    /// `counts[panel][series]` = number of rows of that series.
    counts: Vec<Vec<usize>>,
}

/// Formats `v` as the shortest decimal text that parses back to exactly `v`.
pub fn format_f64(v: f64) -> String {
    if v.is_nan() {
        "NaN".to_owned()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.to_owned()
    } else if v == 0.0 || (1e-4..1e15).contains(&v.abs()) {
        // Display is shortest-round-trip and never uses an exponent: readable in the
        // range where that does not mean a long run of zeros.
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// The CSV text of `fig` (layout in the module documentation).
pub fn figure_to_csv(fig: &Figure) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "# microjet figure: {}", one_line(&fig.id));
    let _ = writeln!(out, "# title: {}", one_line(&fig.title));
    for (i, p) in fig.panels.iter().enumerate() {
        let _ = writeln!(
            out,
            "# panel {i}: \"{}\" | x: {}{} | y: {}{}",
            one_line(&p.title),
            one_line(&p.x.label),
            if p.x.log { " [log]" } else { "" },
            one_line(&p.y.label),
            if p.y.log { " [log]" } else { "" },
        );
    }

    let mut skeleton = fig.clone();
    for p in &mut skeleton.panels {
        for s in &mut p.series {
            s.points.clear();
        }
    }
    let meta = Meta {
        format: META_FORMAT.to_owned(),
        version: META_VERSION,
        figure: skeleton,
        counts: fig
            .panels
            .iter()
            .map(|p| p.series.iter().map(|s| s.points.len()).collect())
            .collect(),
    };
    // Compact JSON escapes control characters, so the meta always fits on one line.
    if let Ok(json) = serde_json::to_string(&meta) {
        let _ = writeln!(out, "{META_PREFIX} {json}");
    }

    let (xl, yl) = common_labels(fig);
    let _ = writeln!(out, "panel,series,{},{}", field(&xl), field(&yl));
    for (pi, p) in fig.panels.iter().enumerate() {
        for s in &p.series {
            let name = field(&s.name);
            for [x, y] in &s.points {
                let _ = writeln!(out, "{pi},{name},{},{}", format_f64(*x), format_f64(*y));
            }
        }
    }
    out
}

/// Writes `fig` as CSV to `path`, atomically.
pub fn write_figure_csv(fig: &Figure, path: &Path) -> Result<(), OutputError> {
    write_atomic(path, figure_to_csv(fig).as_bytes())
}

/// Reads a figure from a CSV file written by [`write_figure_csv`] or by hand.
pub fn read_figure_csv(path: &Path) -> Result<Figure, OutputError> {
    let text =
        std::fs::read_to_string(path).map_err(|e| OutputError::io("cannot read", path, e))?;
    parse_figure_csv(&text, path)
}

/// Parses CSV `text`; `source` names the file in errors and gives the figure id of a
/// CSV without metadata (its file stem).
pub fn parse_figure_csv(text: &str, source: &Path) -> Result<Figure, OutputError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let err = |line: usize, message: String| OutputError::Csv {
        path: source.to_path_buf(),
        line,
        message,
    };

    let mut meta_json = None;
    let mut header: Option<Vec<String>> = None;
    let mut rows: Vec<(usize, Vec<String>)> = Vec::new();
    for record in records(text) {
        let (line, fields) = record.map_err(|(line, m)| err(line, m))?;
        match fields {
            Record::Comment(c) => {
                if header.is_none()
                    && let Some(json) = c.strip_prefix(META_PREFIX)
                {
                    meta_json = Some((line, json.trim().to_owned()));
                }
            }
            Record::Fields(f) if f.len() == 1 && f[0].trim().is_empty() => {}
            Record::Fields(f) => {
                if header.is_none() {
                    header = Some(f);
                } else {
                    rows.push((line, f));
                }
            }
        }
    }
    let header = header.ok_or_else(|| err(1, "no header line".to_owned()))?;

    let meta = match meta_json {
        Some((line, json)) => match serde_json::from_str::<Meta>(&json) {
            Ok(m) if m.format == META_FORMAT && m.version == META_VERSION => Some(m),
            Ok(m) if m.format == META_FORMAT => {
                return Err(err(line, format!("unsupported version {}", m.version)));
            }
            Ok(_) => None,
            Err(e) => return Err(err(line, format!("invalid metadata: {e}"))),
        },
        None => None,
    };

    match meta {
        Some(meta) => fill_from_meta(meta, &header, rows, &err),
        None => build_without_meta(&header, rows, source, &err),
    }
}

/// Gives the rows back to the series the metadata lists, checking that panel and name
/// agree so that an edited file fails loudly instead of shuffling data.
fn fill_from_meta(
    meta: Meta,
    header: &[String],
    rows: Vec<(usize, Vec<String>)>,
    err: &dyn Fn(usize, String) -> OutputError,
) -> Result<Figure, OutputError> {
    if header.len() < 4 {
        return Err(err(
            0,
            format!("expected 4 columns, header has {}", header.len()),
        ));
    }
    let mut fig = meta.figure;
    let mut rows = rows.into_iter();
    let mut last_line = 0;
    for (pi, panel) in fig.panels.iter_mut().enumerate() {
        for (si, series) in panel.series.iter_mut().enumerate() {
            let n = meta
                .counts
                .get(pi)
                .and_then(|c| c.get(si))
                .copied()
                .unwrap_or(0);
            series.points.clear();
            series.points.reserve(n);
            for _ in 0..n {
                let (line, f) = rows.next().ok_or_else(|| {
                    err(
                        last_line + 1,
                        format!("file ends before the {n} rows of series `{}`", series.name),
                    )
                })?;
                last_line = line;
                if f.len() != 4 {
                    return Err(err(line, format!("expected 4 fields, found {}", f.len())));
                }
                let p: usize = f[0]
                    .trim()
                    .parse()
                    .map_err(|_| err(line, format!("panel `{}` is not an index", f[0])))?;
                if p != pi || f[1] != series.name {
                    return Err(err(
                        line,
                        format!(
                            "row belongs to panel {} series `{}`, expected panel {pi} series `{}`",
                            f[0], f[1], series.name
                        ),
                    ));
                }
                series
                    .points
                    .push([number(&f[2], line, err)?, number(&f[3], line, err)?]);
            }
        }
    }
    if let Some((line, _)) = rows.next() {
        return Err(err(line, "more rows than the metadata lists".to_owned()));
    }
    Ok(fig)
}

/// The index of the panel of `key`, made (after the others) when it is new.
fn panel_index(
    keys: &mut Vec<String>,
    panels: &mut Vec<Panel>,
    key: String,
    (x_label, y_label): (&str, &str),
) -> usize {
    if let Some(i) = keys.iter().position(|k| *k == key) {
        return i;
    }
    // A numeric key is an index, not a caption worth showing.
    let title = if key.parse::<f64>().is_ok() {
        String::new()
    } else {
        key.clone()
    };
    keys.push(key);
    panels.push(Panel::new(
        title,
        Axis::linear(x_label),
        Axis::linear(y_label),
    ));
    panels.len() - 1
}

/// Builds a figure from a plain table: panels and series by first appearance.
fn build_without_meta(
    header: &[String],
    rows: Vec<(usize, Vec<String>)>,
    source: &Path,
    err: &dyn Fn(usize, String) -> OutputError,
) -> Result<Figure, OutputError> {
    let ncol = header.len();
    if !(2..=4).contains(&ncol) {
        return Err(err(
            0,
            format!("expected 2 to 4 columns (panel, series, x, y), header has {ncol}"),
        ));
    }
    let label = |s: &str, default: &str| {
        let s = s.trim();
        if s.is_empty() { default } else { s }.to_owned()
    };
    let x_label = label(&header[ncol - 2], "x");
    let y_label = label(&header[ncol - 1], "y");

    let mut panel_keys: Vec<String> = Vec::new();
    let mut panels: Vec<Panel> = Vec::new();
    for (line, f) in rows {
        if f.len() != ncol {
            return Err(err(
                line,
                format!("expected {ncol} fields, found {}", f.len()),
            ));
        }
        let panel_key = if ncol == 4 {
            f[0].trim().to_owned()
        } else {
            String::new()
        };
        let series_name = if ncol >= 3 {
            f[ncol - 3].clone()
        } else {
            String::new()
        };
        let point = [
            number(&f[ncol - 2], line, err)?,
            number(&f[ncol - 1], line, err)?,
        ];

        let pi = panel_index(
            &mut panel_keys,
            &mut panels,
            panel_key,
            (&x_label, &y_label),
        );
        let panel = &mut panels[pi];
        match panel.series.iter_mut().find(|s| s.name == series_name) {
            Some(s) => s.points.push(point),
            None => panel.series.push(Series::line(series_name, vec![point])),
        }
    }

    let id = source
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "figure".to_owned());
    let n = panels.len();
    let cols = if n <= 1 { 1 } else { 2 };
    Ok(Figure::grid(
        id.clone(),
        id,
        (n.div_ceil(cols).max(1), cols),
        panels,
    ))
}

fn number(
    s: &str,
    line: usize,
    err: &dyn Fn(usize, String) -> OutputError,
) -> Result<f64, OutputError> {
    let t = s.trim();
    if t.is_empty() {
        // Spreadsheets write missing values as empty cells.
        return Ok(f64::NAN);
    }
    t.parse::<f64>()
        .map_err(|_| err(line, format!("`{s}` is not a number")))
}

/// Axis labels for the column header: shared ones when every panel agrees.
fn common_labels(fig: &Figure) -> (String, String) {
    let pick = |get: fn(&Panel) -> &str, default: &str| {
        let mut labels = fig.panels.iter().map(get);
        match labels.next() {
            Some(first) if !first.trim().is_empty() && labels.all(|l| l == first) => {
                one_line(first)
            }
            _ => default.to_owned(),
        }
    };
    (pick(|p| &p.x.label, "x"), pick(|p| &p.y.label, "y"))
}

/// Comment lines must stay one line.
fn one_line(s: &str) -> String {
    s.replace(['\n', '\r'], " ")
}

/// Quotes a field when RFC 4180 (or a comment-aware reader) requires it.
fn field(s: &str) -> String {
    let needs_quotes = s.contains([',', '"', '\n', '\r', '#'])
        || s.starts_with(char::is_whitespace)
        || s.ends_with(char::is_whitespace);
    if needs_quotes {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

enum Record {
    Comment(String),
    Fields(Vec<String>),
}

type RecordResult = Result<(usize, Record), (usize, String)>;

/// Splits CSV text into records (with the 1-based line each starts on). Quoted fields
/// may span lines; a `#` at the start of a record makes the line a comment.
fn records(text: &str) -> impl Iterator<Item = RecordResult> + '_ {
    let mut chars = text.chars().peekable();
    let mut line = 1usize;
    std::iter::from_fn(move || {
        chars.peek()?;
        let start = line;
        if chars.peek() == Some(&'#') {
            let mut c = String::new();
            for ch in chars.by_ref() {
                if ch == '\n' {
                    line += 1;
                    break;
                }
                c.push(ch);
            }
            return Some(Ok((
                start,
                Record::Comment(c.trim_end_matches('\r').to_owned()),
            )));
        }
        let mut fields = Vec::new();
        let mut cur = String::new();
        let mut quoted = false;
        let mut was_quoted = false;
        loop {
            let Some(ch) = chars.next() else {
                if quoted {
                    return Some(Err((start, "unterminated quoted field".to_owned())));
                }
                break;
            };
            if quoted {
                match ch {
                    '"' if chars.peek() == Some(&'"') => {
                        chars.next();
                        cur.push('"');
                    }
                    '"' => quoted = false,
                    '\n' => {
                        line += 1;
                        cur.push('\n');
                    }
                    _ => cur.push(ch),
                }
                continue;
            }
            match ch {
                '"' if cur.trim().is_empty() && !was_quoted => {
                    cur.clear();
                    quoted = true;
                    was_quoted = true;
                }
                ',' => {
                    fields.push(std::mem::take(&mut cur));
                    was_quoted = false;
                }
                '\n' => {
                    line += 1;
                    break;
                }
                '\r' if chars.peek() == Some(&'\n') => {}
                _ if was_quoted && ch.is_whitespace() => {}
                _ if was_quoted => {
                    return Some(Err((line, "text after a closing quote".to_owned())));
                }
                _ => cur.push(ch),
            }
        }
        fields.push(cur);
        Some(Ok((start, Record::Fields(fields))))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip_exactly() {
        for v in [
            0.0,
            -0.0,
            1.0,
            0.1,
            1.0 / 3.0,
            1366.0,
            2.5e-7,
            6.02214076e23,
            1e-4,
            9.99e-5,
            1e15,
            f64::MIN_POSITIVE,
            f64::MAX,
            -123.456,
        ] {
            let s = format_f64(v);
            assert_eq!(s.parse::<f64>().expect("parses"), v, "{s}");
        }
        assert_eq!(format_f64(0.51), "0.51");
        assert_eq!(format_f64(2.5e-7), "2.5e-7");
        assert_eq!(format_f64(f64::NEG_INFINITY), "-inf");
        assert!(
            format_f64(f64::NAN)
                .parse::<f64>()
                .expect("NaN parses")
                .is_nan()
        );
    }

    #[test]
    fn quoted_fields_and_crlf() {
        let text = "a,b\r\n\"x, \"\"q\"\"\",\"multi\nline\"\r\n";
        let recs: Vec<_> = records(text).map(|r| r.expect("valid")).collect();
        assert_eq!(recs.len(), 2);
        match &recs[1].1 {
            Record::Fields(f) => assert_eq!(f, &["x, \"q\"", "multi\nline"]),
            Record::Comment(_) => panic!("not a comment"),
        }
        assert!(records("\"open").any(|r| r.is_err()));
    }

    #[test]
    fn plain_table_without_meta() {
        let text = "time (s),velocity (m/s)\n0,1\n1e-3,2.5\n\n";
        let fig = parse_figure_csv(text, Path::new("dir/inlet.csv")).expect("parses");
        assert_eq!(fig.id, "inlet");
        assert_eq!(fig.panels.len(), 1);
        assert_eq!(fig.panels[0].x.label, "time (s)");
        assert_eq!(
            fig.panels[0].series[0].points,
            vec![[0.0, 1.0], [1e-3, 2.5]]
        );

        let text = "panel,series,x,y\na,s1,1,2\nb,s1,1,3\na,s2,1,4\na,s1,2,5\n";
        let fig = parse_figure_csv(text, Path::new("t.csv")).expect("parses");
        assert_eq!(fig.panels.len(), 2);
        assert_eq!(fig.panels[0].title, "a");
        assert_eq!(fig.panels[0].series.len(), 2);
        assert_eq!(fig.panels[0].series[0].points, vec![[1.0, 2.0], [2.0, 5.0]]);
    }

    #[test]
    fn errors_name_file_and_line() {
        let err = parse_figure_csv("x,y\n1,zz\n", Path::new("bad.csv")).expect_err("bad number");
        let msg = err.to_string();
        assert!(msg.contains("bad.csv") && msg.contains("line 2"), "{msg}");
    }
}
