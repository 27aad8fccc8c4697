//! The structure pass: the parsed document walked against the schema. Unknown keys
//! (with the nearest valid key, or the table a misplaced key belongs in), values of
//! the wrong type, enum values that are not allowed (with the allowed list and the
//! nearest one), missing required keys and `[kind]` tables that do not match `kind`
//! become problems, and the offending keys are pruned so serde can read the rest.

use super::prune::{join, placeholder};
use super::shown;
use crate::experiment::problem::Problem;
use crate::experiment::schema::{Field, Shape};
use crate::experiment::spec::StudyKind;
use crate::experiment::spelling::{nearest, quoted_list};
use std::collections::BTreeSet;
use std::ops::Range;
use toml::de::{DeArray, DeTable, DeValue};

type Spanned<T> = toml::Spanned<T>;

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

/// Walks the document, collecting problems.
pub(super) struct Walker<'t> {
    pub(super) text: &'t str,
    pub(super) problems: Vec<Problem>,
    /// Required keys that are absent or were pruned.
    pub(super) missing: BTreeSet<String>,
    /// The shape of the whole file (an experiment or a device file).
    pub(super) schema: &'static Shape,
}

impl Walker<'_> {
    fn push(&mut self, span: Range<usize>, field: String, message: String) {
        self.problems
            .push(Problem::at(self.text, Some(span), field, message));
    }

    /// Checks a table against `fields`; prunes unknown and bad keys.
    pub(super) fn table(
        &mut self,
        path: &str,
        span: Range<usize>,
        table: &mut DeTable<'_>,
        fields: &[Field],
    ) {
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
                    let message = unknown_key_message(self.schema, path, key, fields);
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
                self.sequence(path, a, element);
                true
            }
            (Shape::Tuple(items), DeValue::Array(a)) => {
                if a.len() != items.len() {
                    let message = format!(
                        "is {} ({} value{}); must be {}",
                        shown(self.text, &span),
                        a.len(),
                        if a.len() == 1 { "" } else { "s" },
                        shape.describe()
                    );
                    self.push(whole, path.to_string(), message);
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
            (inner, value) => match scalar_mismatch(inner, value) {
                None => true,
                Some(what) => {
                    let message = format!(
                        "is {} ({what}); must be {}",
                        shown(self.text, &span),
                        shape.describe()
                    );
                    self.push(whole, path.to_string(), message);
                    false
                }
            },
        }
    }

    /// Checks every element of an array; removes the bad ones.
    fn sequence(&mut self, path: &str, a: &mut DeArray<'_>, element: &Shape) {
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
    }

    /// `kind` names the one `[kind]` table the file must have.
    pub(super) fn kind_tables(&mut self, root: &mut DeTable<'_>) {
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

/// What is wrong with a scalar of a shape the structure pass checks by type alone
/// (an integer out of range, a negative count, a value of another type), or `None`
/// when it fits.
fn scalar_mismatch(shape: &Shape, value: &DeValue<'_>) -> Option<&'static str> {
    match (shape, value) {
        (Shape::Int, DeValue::Integer(i)) => {
            (i64::from_str_radix(i.as_str(), i.radix()).is_err()).then_some("out of range")
        }
        (Shape::UInt, DeValue::Integer(i)) => {
            if u64::from_str_radix(i.as_str(), i.radix()).is_ok() {
                None
            } else if i.as_str().starts_with('-') {
                Some("negative")
            } else {
                Some("out of range")
            }
        }
        (_, DeValue::String(_)) => Some("a string"),
        (_, DeValue::Integer(_)) => Some("an integer"),
        (_, DeValue::Float(_)) => Some("a fractional number"),
        (_, DeValue::Boolean(_)) => Some("a boolean"),
        (_, DeValue::Datetime(_)) => Some("a date"),
        (_, DeValue::Array(_)) => Some("an array"),
        (_, DeValue::Table(_)) => Some("a table"),
    }
}

/// "unknown key …" with the nearest key of the table, or the table the key belongs
/// in, or the table's keys.
fn unknown_key_message(schema: &Shape, path: &str, key: &str, fields: &[Field]) -> String {
    let here = place(path);
    if let Some(n) = nearest(key, fields.iter().map(|f| f.name)) {
        return format!("unknown key {here}; did you mean `{n}`?");
    }
    let elsewhere: Vec<String> = schema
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
