//! A problem of an experiment file and where it is: the field, the line and column,
//! and the source line with the offending part underlined. Every pass of the loader
//! (syntax, structure, semantic checks) reports its findings as [`Problem`]s; this
//! module knows the text and the parsed TOML document, nothing of the spec.

use std::fmt;
use std::ops::Range;
use std::path::Path;
use toml::de::{DeTable, DeValue};

/// One thing wrong with an experiment file.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Dotted field path, e.g. `crossing.range_mm.points` (`(syntax)` for TOML errors).
    pub field: String,
    /// What is wrong and what is allowed.
    pub message: String,
    /// 1-based line and column (in characters), when known.
    pub location: Option<(usize, usize)>,
    /// The source line with the offending part, when known.
    pub excerpt: Option<Excerpt>,
}

/// A source line and the part of it a problem is about.
#[derive(Debug, Clone, PartialEq)]
pub struct Excerpt {
    /// The line, without its newline.
    pub text: String,
    /// 1-based column (characters) where the part starts.
    pub column: usize,
    /// Length of the part in characters (at least 1).
    pub width: usize,
}

impl Problem {
    /// A problem at a byte span of `text` (or without a place).
    pub fn at(
        text: &str,
        span: Option<Range<usize>>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> Problem {
        let (location, excerpt) = match span {
            Some(span) => {
                let (line, column) = line_col(text, span.start);
                (Some((line, column)), Some(excerpt(text, span)))
            }
            None => (None, None),
        };
        Problem {
            field: field.into(),
            message: message.into(),
            location,
            excerpt,
        }
    }
}

/// A list of problems of one file, displayed as the loader reports them.
pub struct Report<'a> {
    /// The file.
    pub path: &'a Path,
    /// Its problems.
    pub problems: &'a [Problem],
}

impl fmt::Display for Report<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = self.problems.len();
        let path = self.path.display();
        write!(
            f,
            "{path} has {n} problem{}:",
            if n == 1 { "" } else { "s" }
        )?;
        for p in self.problems {
            match p.location {
                Some((line, col)) => {
                    write!(f, "\n  {path}:{line}:{col}: `{}`: {}", p.field, p.message)?
                }
                None => write!(f, "\n  {path}: `{}`: {}", p.field, p.message)?,
            }
            if let (Some(x), Some((line, _))) = (&p.excerpt, p.location) {
                let gutter = line.to_string().len();
                write!(
                    f,
                    "\n   {:gutter$} |\n   {line} | {}\n   {:gutter$} | {}{}",
                    "",
                    x.text,
                    "",
                    " ".repeat(x.column - 1),
                    "^".repeat(x.width)
                )?;
            }
        }
        Ok(())
    }
}

/// Largest char boundary ≤ `offset` (spans always fall on boundaries; this keeps a
/// bad one from panicking).
pub(crate) fn floor_boundary(text: &str, offset: usize) -> usize {
    let mut i = offset.min(text.len());
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// Line and column (1-based, column in characters) of a byte offset.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..floor_boundary(text, offset)];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[line_start..].chars().count() + 1)
}

pub(crate) fn excerpt(text: &str, span: Range<usize>) -> Excerpt {
    let start = floor_boundary(text, span.start);
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
    let line = text[line_start..line_end].trim_end_matches('\r');
    // A span can start on the line's trailing '\r' (stray carriage returns are a
    // syntax error), past the trimmed line: underline one column there.
    let line_stop = (line_start + line.len()).max(start);
    let end = floor_boundary(text, span.end.clamp(start, line_stop));
    let column = text[line_start..start].chars().count() + 1;
    Excerpt {
        text: line.replace('\t', " "),
        column,
        width: text[start..end].chars().count().max(1),
    }
}

/// Span of a dotted field path (`reference[1].paper`, `device.g_um`) in the parsed
/// document, from its key to the end of its value; the nearest enclosing table or
/// array element that is present when the field itself is absent (a default).
pub fn locate(doc: &DeTable<'_>, field: &str) -> Option<Range<usize>> {
    let mut table = doc;
    let mut found: Option<Range<usize>> = None;
    for segment in field.split('.') {
        let (key, indices) = split_indices(segment);
        let Some((k, v)) = table.get_key_value(key) else {
            return found;
        };
        let mut value = v;
        let mut span = k.span().start.min(v.span().start)..v.span().end.max(k.span().end);
        for i in indices {
            match value.get_ref() {
                DeValue::Array(a) if i < a.len() => {
                    value = &a[i];
                    span = value.span();
                }
                _ => return Some(span),
            }
        }
        found = Some(span);
        match value.get_ref() {
            DeValue::Table(t) => table = t,
            _ => return found,
        }
    }
    found
}

/// `reference[2]` → (`reference`, [2]).
fn split_indices(segment: &str) -> (&str, Vec<usize>) {
    let mut parts = segment.split('[');
    let key = parts.next().unwrap_or("");
    let indices = parts
        .filter_map(|p| p.strip_suffix(']').and_then(|n| n.parse().ok()))
        .collect();
    (key, indices)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_counts_characters_not_bytes() {
        assert_eq!(line_col("µµ = 1\nab", 4), (1, 3));
        assert_eq!(line_col("a\nbc", 4), (2, 3));
        assert_eq!(line_col("a", 99), (1, 2));
    }
}
