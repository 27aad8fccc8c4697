//! Finding and showing what is wrong with an experiment file, in three passes that
//! each report everything they find:
//!
//! 1. **Syntax**: the TOML parser recovers after an error, so every syntax error of
//!    the file is listed.
//! 2. **Structure**: the parsed document (with the byte span of every key and value)
//!    is walked against the [schema](super::schema) read off the spec types: unknown
//!    keys (with the nearest valid key, or the table a misplaced key belongs in),
//!    values of the wrong type, enum values that are not allowed (with the allowed
//!    list and the nearest one), missing required keys, and `[kind]` tables that do
//!    not match `kind`. Offending keys are pruned from a copy of the document, and
//!    serde then deserializes the copy repeatedly, each error pruning its key, so the
//!    few errors only serde can see (e.g. a misspelt named frequency) join the list.
//! 3. **Semantics** ([`super::load`]): ranges and relations between fields, located
//!    with [`locate`] by the field's dotted path.
//!
//! Every [`Problem`] carries the field, the line and column and the source line with
//! the offending part underlined.

use super::schema::{Field, Shape, experiment_schema, nearest, quoted_list};
use super::spec::{ExperimentFile, StudyKind};
use serde::Deserialize;
use std::collections::BTreeSet;
use std::fmt;
use std::ops::Range;
use std::path::Path;
use toml::de::{DeArray, DeTable, DeValue};

type Spanned<T> = toml::Spanned<T>;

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
fn floor_boundary(text: &str, offset: usize) -> usize {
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

fn excerpt(text: &str, span: Range<usize>) -> Excerpt {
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

/// The source text of a value, shortened for messages.
fn shown(text: &str, span: &Range<usize>) -> String {
    let s = text
        .get(floor_boundary(text, span.start)..floor_boundary(text, span.end))
        .unwrap_or("")
        .trim();
    let first = s.lines().next().unwrap_or("");
    if first.chars().count() > 40 || first.len() < s.len() {
        format!("{}…", first.chars().take(40).collect::<String>())
    } else {
        first.to_string()
    }
}

/// The outcome of the syntax and structure passes.
pub struct Structure<'t> {
    /// The deserialized file: the file itself when `problems` is empty; otherwise a
    /// stand-in (offending keys pruned, missing ones filled) on which the semantic
    /// checks of the untouched tables can still run. `None` after a syntax error.
    pub file: Option<ExperimentFile>,
    /// The parsed document with every key's and value's span.
    pub doc: Spanned<DeTable<'t>>,
    /// Every syntax or structural problem, in file order.
    pub problems: Vec<Problem>,
}

/// Parses `text` and checks its structure against the schema.
pub fn parse_structure(text: &str) -> Structure<'_> {
    let (doc, syntax) = DeTable::parse_recoverable(text);
    if !syntax.is_empty() {
        // The recovered document would give follow-on noise; syntax first.
        let problems = syntax
            .iter()
            .map(|e| {
                let mut message = format!("TOML syntax error: {}", e.message().trim());
                if let Some(span) = e.span().filter(|_| message.ends_with("duplicate key")) {
                    message.push_str(&format!(" `{}`", shown(text, &span)));
                }
                Problem::at(text, e.span(), "(syntax)", message)
            })
            .collect();
        return Structure {
            file: None,
            doc,
            problems,
        };
    }
    let mut pruned = doc.clone();
    let mut walker = Walker {
        text,
        problems: vec![],
        missing: BTreeSet::new(),
    };
    let schema = experiment_schema();
    let root_span = pruned.span();
    // A [kind] table of another kind is one problem, not one per key inside it.
    walker.kind_tables(pruned.get_mut());
    if let Shape::Struct { fields, .. } = schema {
        walker.table("", root_span, pruned.get_mut(), fields);
    }

    // Serde sees what the walk cannot (untagged values); each error prunes its key
    // and the next attempt continues past it.
    let mut file = None;
    for _ in 0..64 {
        match ExperimentFile::deserialize(toml::de::Deserializer::from(pruned.clone())) {
            Ok(f) => {
                file = Some(f);
                break;
            }
            Err(e) => {
                let message = e.message().trim().to_string();
                if let Some(name) = message
                    .strip_prefix("missing field `")
                    .and_then(|m| m.split('`').next())
                {
                    // Required keys are the walk's to report; serde only repeats
                    // one the walk pruned.
                    if walker.problems.is_empty() && !walker.missing.contains(name) {
                        walker.problems.push(Problem::at(
                            text,
                            e.span(),
                            name.to_string(),
                            message.clone(),
                        ));
                    }
                    break;
                }
                let Some(span) = e.span() else {
                    walker
                        .problems
                        .push(Problem::at(text, None, "(file)", message));
                    break;
                };
                match prune_at(pruned.get_mut(), span.start, "") {
                    Some((field, key_span)) => walker.problems.push(Problem::at(
                        text,
                        Some(key_span.start..span.end.max(key_span.end)),
                        field,
                        message,
                    )),
                    None => {
                        walker
                            .problems
                            .push(Problem::at(text, Some(span), "(file)", message));
                        break;
                    }
                }
            }
        }
    }
    let mut problems = walker.problems;
    problems.sort_by_key(|p| p.location.unwrap_or((usize::MAX, 0)));
    if file.is_none() && problems.is_empty() {
        problems.push(Problem::at(
            text,
            None,
            "(file)",
            "could not be read as an experiment file",
        ));
    }
    Structure {
        file,
        doc,
        problems,
    }
}

/// A valid value of `shape` (a required key's stand-in), placed at `span`.
fn placeholder(shape: &Shape, span: &Range<usize>) -> Option<Spanned<DeValue<'static>>> {
    let scalar = |src: &'static str| DeValue::parse(src).ok().map(|v| v.into_inner());
    let value = match shape.inner() {
        Shape::Struct { fields, .. } => {
            let mut t = DeTable::new();
            for f in fields.iter().filter(|f| f.required) {
                t.insert(
                    Spanned::new(span.clone(), std::borrow::Cow::Borrowed(f.name)),
                    placeholder(&f.shape, span)?,
                );
            }
            DeValue::Table(t)
        }
        Shape::Enum { variants, .. } => {
            DeValue::String(std::borrow::Cow::Borrowed(variants.first()?))
        }
        Shape::Seq(_) => DeValue::Array(DeArray::new()),
        Shape::Tuple(items) => {
            let mut a = DeArray::new();
            for item in items {
                a.push(placeholder(item, span)?);
            }
            DeValue::Array(a)
        }
        Shape::Bool => DeValue::Boolean(false),
        Shape::Int | Shape::UInt => scalar("1")?,
        Shape::Float => scalar("1.0")?,
        Shape::Str => DeValue::String(std::borrow::Cow::Borrowed("placeholder")),
        Shape::Option(_) | Shape::Any => return None,
    };
    Some(Spanned::new(span.clone(), value))
}

/// Removes the innermost key (or array element) whose key or value contains byte
/// `offset`; returns its dotted path and the span from its key to its value.
fn prune_at(
    table: &mut DeTable<'_>,
    offset: usize,
    prefix: &str,
) -> Option<(String, Range<usize>)> {
    let mut hit: Option<(String, Range<usize>)> = None;
    for (k, v) in table.iter_mut() {
        let (ks, vs) = (k.span(), v.span());
        let path = join(prefix, k.get_ref());
        // A `[table]`'s span is its header only: look inside every table.
        let inner = match v.get_mut() {
            DeValue::Table(t) => prune_at(t, offset, &path),
            DeValue::Array(a) => prune_in_array(a, offset, &path),
            _ => None,
        };
        if inner.is_some() {
            return inner;
        }
        if ks.contains(&offset) || vs.contains(&offset) {
            hit = Some((k.get_ref().to_string(), ks.start..vs.end.max(ks.end)));
            break;
        }
    }
    let (key, span) = hit?;
    table.remove(key.as_str());
    Some((join(prefix, &key), span))
}

fn prune_in_array(
    array: &mut DeArray<'_>,
    offset: usize,
    prefix: &str,
) -> Option<(String, Range<usize>)> {
    for (i, e) in array.iter_mut().enumerate() {
        if let DeValue::Table(t) = e.get_mut()
            && let Some(hit) = prune_at(t, offset, &format!("{prefix}[{i}]"))
        {
            return Some(hit);
        }
    }
    let i = array.iter().position(|e| e.span().contains(&offset))?;
    let path = format!("{prefix}[{i}]");
    let span = array[i].span();
    let kept: Vec<_> = array
        .iter()
        .enumerate()
        .filter(|(j, _)| *j != i)
        .map(|(_, e)| e.clone())
        .collect();
    *array = DeArray::new();
    for e in kept {
        array.push(e);
    }
    Some((path, span))
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

/// Where a key of the table at `path` is, for messages: "at the top level", "in [device]".
fn place(path: &str) -> String {
    if path.is_empty() {
        "at the top level".into()
    } else {
        format!("in {}", table_name(path))
    }
}

/// How a table is named in messages.
fn table_name(path: &str) -> String {
    if path.is_empty() {
        "the top level".into()
    } else if let Some(base) = path.strip_suffix(']').and_then(|p| p.rsplit_once('[')) {
        format!("[[{}]]", base.0)
    } else {
        format!("[{path}]")
    }
}

struct Walker<'t> {
    text: &'t str,
    problems: Vec<Problem>,
    /// Required keys that are absent or were pruned.
    missing: BTreeSet<String>,
}

impl Walker<'_> {
    fn push(&mut self, span: Range<usize>, field: String, message: String) {
        self.problems
            .push(Problem::at(self.text, Some(span), field, message));
    }

    /// Checks a table against `fields`; prunes unknown and bad keys.
    fn table(&mut self, path: &str, span: Range<usize>, table: &mut DeTable<'_>, fields: &[Field]) {
        let mut remove = vec![];
        for (k, v) in table.iter_mut() {
            let key = k.get_ref().as_ref();
            let child = join(path, key);
            let key_span = k.span();
            match fields.iter().find(|f| f.name == key) {
                Some(f) => {
                    if !self.value(&child, key_span, v, &f.shape) {
                        remove.push(key.to_string());
                        if f.required {
                            self.missing.insert(f.name.to_string());
                        }
                    }
                }
                None => {
                    let message = unknown_key_message(path, key, fields);
                    self.push(key_span, child, message);
                    remove.push(key.to_string());
                }
            }
        }
        for f in fields.iter().filter(|f| f.required) {
            if !table.contains_key(f.name) {
                self.missing.insert(f.name.to_string());
                let where_ = place(path);
                let mut problem = Problem::at(
                    self.text,
                    (!path.is_empty()).then(|| span.clone()),
                    join(path, f.name),
                    format!(
                        "missing required key `{}` ({}) {where_}",
                        f.name,
                        f.shape.describe()
                    ),
                );
                if path.is_empty() {
                    problem.location = Some((1, 1));
                }
                self.problems.push(problem);
            }
        }
        for key in remove {
            table.remove(key.as_str());
        }
        // Stand-ins for absent required keys let serde check the rest of the file.
        for f in fields.iter().filter(|f| f.required) {
            if !table.contains_key(f.name)
                && let Some(v) = placeholder(&f.shape, &span)
            {
                table.insert(
                    Spanned::new(span.clone(), std::borrow::Cow::Borrowed(f.name)),
                    v,
                );
            }
        }
    }

    /// Checks one value; false when it is wrong (the caller prunes it).
    fn value(
        &mut self,
        path: &str,
        key_span: Range<usize>,
        v: &mut Spanned<DeValue<'_>>,
        shape: &Shape,
    ) -> bool {
        let span = v.span();
        let whole = key_span.start.min(span.start)..span.end.max(key_span.end);
        let text = self.text;
        let mismatch = |w: &mut Self, what: &str| {
            let message = format!(
                "is {} ({what}); must be {}",
                shown(text, &span),
                shape.describe()
            );
            w.push(whole.clone(), path.to_string(), message);
            false
        };
        match (shape.inner(), v.get_mut()) {
            (Shape::Any, _) => true,
            (Shape::Struct { fields, .. }, DeValue::Table(t)) => {
                self.table(path, span.clone(), t, fields);
                true
            }
            (Shape::Enum { variants, .. }, DeValue::String(s)) => {
                if variants.contains(&s.as_ref()) {
                    return true;
                }
                let hint = nearest(s, variants.iter().copied())
                    .map_or(String::new(), |n| format!("; did you mean \"{n}\"?"));
                let message = format!("is \"{s}\"; must be one of {}{hint}", quoted_list(variants));
                self.push(span.clone(), path.to_string(), message);
                false
            }
            (Shape::Seq(element), DeValue::Array(a)) => {
                let mut bad = vec![];
                for (i, e) in a.iter_mut().enumerate() {
                    let espan = e.span();
                    if !self.value(&format!("{path}[{i}]"), espan, e, element) {
                        bad.push(i);
                    }
                }
                if !bad.is_empty() {
                    let kept: Vec<_> = a
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| !bad.contains(i))
                        .map(|(_, e)| e.clone())
                        .collect();
                    *a = DeArray::new();
                    for e in kept {
                        a.push(e);
                    }
                }
                true
            }
            (Shape::Tuple(items), DeValue::Array(a)) => {
                if a.len() != items.len() {
                    let message = format!(
                        "is {} ({} value{}); must be {}",
                        shown(text, &span),
                        a.len(),
                        if a.len() == 1 { "" } else { "s" },
                        shape.describe()
                    );
                    self.push(whole.clone(), path.to_string(), message);
                    return false;
                }
                let mut ok = true;
                for (i, (e, s)) in a.iter_mut().zip(items).enumerate() {
                    let espan = e.span();
                    ok &= self.value(&format!("{path}[{i}]"), espan, e, s);
                }
                ok
            }
            (Shape::Bool, DeValue::Boolean(_)) | (Shape::Str, DeValue::String(_)) => true,
            (Shape::Float, DeValue::Float(_) | DeValue::Integer(_)) => true,
            (Shape::Int, DeValue::Integer(i)) => {
                if i64::from_str_radix(i.as_str(), i.radix()).is_ok() {
                    true
                } else {
                    mismatch(self, "out of range")
                }
            }
            (Shape::UInt, DeValue::Integer(i)) => {
                if u64::from_str_radix(i.as_str(), i.radix()).is_ok() {
                    true
                } else if i.as_str().starts_with('-') {
                    mismatch(self, "negative")
                } else {
                    mismatch(self, "out of range")
                }
            }
            (_, value) => {
                let what = match value {
                    DeValue::String(_) => "a string",
                    DeValue::Integer(_) => "an integer",
                    DeValue::Float(_) => "a fractional number",
                    DeValue::Boolean(_) => "a boolean",
                    DeValue::Datetime(_) => "a date",
                    DeValue::Array(_) => "an array",
                    DeValue::Table(_) => "a table",
                };
                mismatch(self, what)
            }
        }
    }

    /// `kind` names the one `[kind]` table the file must have.
    fn kind_tables(&mut self, root: &mut DeTable<'_>) {
        let Some((kind_key, kind_value)) = root.get_key_value("kind") else {
            return;
        };
        let Some(kind) = kind_value.get_ref().as_str() else {
            return;
        };
        if !StudyKind::ALL.iter().any(|k| k.name() == kind) {
            return;
        }
        let kind = kind.to_string();
        let kind_span = kind_key.span().start..kind_value.span().end;
        let mut remove = vec![];
        for k in StudyKind::ALL {
            let name = k.name();
            match (root.get_key_value(name), name == kind) {
                (None, true) => self.push(
                    kind_span.clone(),
                    name.to_string(),
                    format!("kind = \"{name}\" needs a [{name}] table"),
                ),
                (Some((key, _)), false) => {
                    self.push(
                        key.span(),
                        name.to_string(),
                        format!("a [{name}] table does not belong to kind = \"{kind}\""),
                    );
                    remove.push(name);
                }
                _ => {}
            }
        }
        for name in remove {
            root.remove(name);
        }
    }
}

/// "unknown key …" with the nearest key of the table, or the table the key belongs
/// in, or the table's keys.
fn unknown_key_message(path: &str, key: &str, fields: &[Field]) -> String {
    let here = place(path);
    if let Some(n) = nearest(key, fields.iter().map(|f| f.name)) {
        return format!("unknown key {here}; did you mean `{n}`?");
    }
    let elsewhere: Vec<String> = experiment_schema()
        .paths()
        .into_iter()
        .filter(|(p, f)| f.name == key && p.rsplit_once('.').map_or("", |(t, _)| t) != path)
        .map(|(p, _)| table_name(p.rsplit_once('.').map_or("", |(t, _)| t)))
        .collect();
    if let Some(t) = elsewhere.first() {
        return format!("unknown key {here}; `{key}` belongs in {t}");
    }
    let keys: Vec<&str> = fields.iter().map(|f| f.name).collect();
    format!("unknown key {here}; allowed keys: {}", keys.join(", "))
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

    /// Found by the fuzz target: an error span on a stray '\r' lies past the line
    /// once its trailing '\r's are trimmed.
    #[test]
    fn excerpt_of_a_span_on_trailing_carriage_returns() {
        let text = "kind = \"resonance\"\r\r\r\n[device]\n";
        let start = text.find('\r').expect("cr") + 1;
        let x = excerpt(text, start..start + 1);
        assert_eq!(x.text, "kind = \"resonance\"");
        assert_eq!(x.width, 1);
        let structure = parse_structure(text);
        assert!(structure.file.is_none() && !structure.problems.is_empty());
    }

    #[test]
    fn line_col_counts_characters_not_bytes() {
        assert_eq!(line_col("µµ = 1\nab", 4), (1, 3));
        assert_eq!(line_col("a\nbc", 4), (2, 3));
        assert_eq!(line_col("a", 99), (1, 2));
    }
}
