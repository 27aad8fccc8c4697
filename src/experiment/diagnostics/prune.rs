//! Editing the parsed document so serde can read what is left: stand-ins for absent
//! required keys ([`placeholder`]) and removal of the key an error points at
//! ([`prune_at`]), so that one pass can report every problem of a file.

use crate::experiment::schema::Shape;
use std::ops::Range;
use toml::de::{DeArray, DeTable, DeValue};

type Spanned<T> = toml::Spanned<T>;

/// A valid value of `shape` (a required key's stand-in), placed at `span`.
pub(super) fn placeholder(shape: &Shape, span: &Range<usize>) -> Option<Spanned<DeValue<'static>>> {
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
pub(super) fn prune_at(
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

pub(super) fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}
