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
//! 3. **Semantics** ([`super::load`](mod@super::load) and the `check` of each table in
//!    [`super::spec`]): ranges and relations between fields, located with
//!    [`locate`](super::problem::locate) by the field's dotted path.
//!
//! Every [`Problem`] carries the field, the line and column and the source line with
//! the offending part underlined.
//!
//! Here: the syntax pass and the serde retries; the walk is `walk`, the document
//! edits it needs are `prune`.

mod prune;
mod walk;

use super::problem::{Problem, floor_boundary};
use super::schema::{Shape, device_schema, experiment_schema};
use super::spec::{DeviceSpec, ExperimentFile};
use prune::prune_at;
use serde::Deserialize;
use std::collections::BTreeSet;
use std::ops::Range;
use toml::de::DeTable;
use walk::Walker;

type Spanned<T> = toml::Spanned<T>;

/// The source text of a value, shortened for messages.
pub(super) fn shown(text: &str, span: &Range<usize>) -> String {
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
pub struct Structure<'t, T = ExperimentFile> {
    /// The deserialized file: the file itself when `problems` is empty; otherwise a
    /// stand-in (offending keys pruned, missing ones filled) on which the semantic
    /// checks of the untouched tables can still run. `None` after a syntax error.
    pub file: Option<T>,
    /// The parsed document with every key's and value's span.
    pub doc: Spanned<DeTable<'t>>,
    /// Every syntax or structural problem, in file order.
    pub problems: Vec<Problem>,
}

/// Parses experiment `text` and checks its structure against the schema.
pub fn parse_structure(text: &str) -> Structure<'_> {
    parse_as(text, experiment_schema(), true, "an experiment file")
}

/// Parses device-file `text` (the keys of a `[device]` table at the top level) and
/// checks its structure against the [`DeviceSpec`] schema.
pub fn parse_device_structure(text: &str) -> Structure<'_, DeviceSpec> {
    parse_as(text, device_schema(), false, "a device file")
}

/// The syntax and structure passes against `schema`; `kind_tables` for experiment
/// files (one `[kind]` table, the one of `kind`).
fn parse_as<'t, T: for<'de> Deserialize<'de>>(
    text: &'t str,
    schema: &'static Shape,
    kind_tables: bool,
    what: &str,
) -> Structure<'t, T> {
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
        schema,
    };
    let root_span = pruned.span();
    if kind_tables {
        // A [kind] table of another kind is one problem, not one per key inside it.
        walker.kind_tables(pruned.get_mut());
    }
    if let Shape::Struct { fields, .. } = schema {
        walker.table("", root_span, pruned.get_mut(), fields);
    }
    let file = deserialize_pruning(text, &mut pruned, &mut walker);
    let mut problems = walker.problems;
    problems.sort_by_key(|p| p.location.unwrap_or((usize::MAX, 0)));
    if file.is_none() && problems.is_empty() {
        problems.push(Problem::at(
            text,
            None,
            "(file)",
            format!("could not be read as {what}"),
        ));
    }
    Structure {
        file,
        doc,
        problems,
    }
}

/// Serde sees what the walk cannot (untagged values); each error prunes its key
/// and the next attempt continues past it.
fn deserialize_pruning<T: for<'de> Deserialize<'de>>(
    text: &str,
    pruned: &mut Spanned<DeTable<'_>>,
    walker: &mut Walker<'_>,
) -> Option<T> {
    for _ in 0..64 {
        let e = match T::deserialize(toml::de::Deserializer::from(pruned.clone())) {
            Ok(f) => return Some(f),
            Err(e) => e,
        };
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
            return None;
        }
        let Some(span) = e.span() else {
            walker
                .problems
                .push(Problem::at(text, None, "(file)", message));
            return None;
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
                return None;
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::problem::excerpt;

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
}
