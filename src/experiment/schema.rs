//! The shape of an experiment file — every table, key, type and allowed enum value —
//! read off the serde types of [`spec`](super::spec) themselves.
//!
//! The loader checks a file against this shape before deserializing it, so it can
//! report *every* unknown key (with the nearest valid one), misspelt enum value (with
//! the allowed list), wrong type and missing key of a file at once, where serde stops
//! at the first. Reading the shape from the types rather than writing it down a second
//! time means a field added to a `[kind]` table is known to the checks the moment it
//! exists in `spec.rs`.
//!
//! How: a probing [`serde::Deserializer`] answers each `deserialize_*` call the derived
//! code makes with a placeholder value and records what was asked for — the field list
//! of `deserialize_struct`, the variants of `deserialize_enum`, `deserialize_f64`, … A
//! field is required exactly when leaving it out of the probe's map makes the derived
//! code raise `missing_field` (a `#[serde(default)]` or `Option` field does not).

use super::spec::{DeviceSpec, ExperimentFile};
use super::spelling::quoted_list;
use serde::de::{self, DeserializeSeed, Deserializer, IntoDeserializer, Visitor};
use std::fmt;
use std::sync::OnceLock;

/// What a value in the file must look like.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A table with known keys.
    Struct {
        /// The Rust type's name (identifies the struct across the tree).
        name: &'static str,
        /// Its keys, in declaration order.
        fields: Vec<Field>,
    },
    /// One of a fixed set of strings.
    Enum {
        /// The Rust type's name.
        name: &'static str,
        /// The strings allowed in the file.
        variants: &'static [&'static str],
    },
    /// An array of values of one shape.
    Seq(Box<Shape>),
    /// A fixed-length array.
    Tuple(Vec<Shape>),
    /// A value that may be absent.
    Option(Box<Shape>),
    /// `true` / `false`.
    Bool,
    /// A signed integer.
    Int,
    /// A non-negative integer.
    UInt,
    /// A number (TOML integers are accepted too).
    Float,
    /// A string.
    Str,
    /// Anything the probe cannot describe (untagged enums, maps): left to serde.
    Any,
}

/// A key of a table.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    /// The key as written in the file.
    pub name: &'static str,
    /// Whether the file must give it.
    pub required: bool,
    /// Its value's shape.
    pub shape: Shape,
}

impl Shape {
    /// Strips `Option`s: a key that is present must hold the inner shape.
    pub fn inner(&self) -> &Shape {
        match self {
            Shape::Option(s) => s.inner(),
            s => s,
        }
    }

    /// The field `name` of a struct shape.
    pub fn field(&self, name: &str) -> Option<&Field> {
        match self.inner() {
            Shape::Struct { fields, .. } => fields.iter().find(|f| f.name == name),
            _ => None,
        }
    }

    /// What a value of this shape is, for messages ("a number", "a table").
    pub fn describe(&self) -> String {
        match self {
            Shape::Struct { .. } => "a table".into(),
            Shape::Enum { variants, .. } => format!("one of {}", quoted_list(variants)),
            Shape::Seq(s) => format!("an array of {}", plural(&s.describe())),
            Shape::Tuple(items) => format!("an array of {} values", items.len()),
            Shape::Option(s) => s.describe(),
            Shape::Bool => "true or false".into(),
            Shape::Int => "an integer".into(),
            Shape::UInt => "a non-negative integer".into(),
            Shape::Float => "a number".into(),
            Shape::Str => "a string".into(),
            Shape::Any => "a value".into(),
        }
    }

    /// Every dotted key path below this shape (array elements as `[]`), with its
    /// field; used to say where a key that is misplaced belongs.
    pub fn paths(&self) -> Vec<(String, &Field)> {
        let mut out = vec![];
        collect_paths(self, "", &mut out);
        out
    }
}

fn collect_paths<'a>(shape: &'a Shape, prefix: &str, out: &mut Vec<(String, &'a Field)>) {
    match shape.inner() {
        Shape::Struct { fields, .. } => {
            for f in fields {
                let path = if prefix.is_empty() {
                    f.name.to_string()
                } else {
                    format!("{prefix}.{}", f.name)
                };
                out.push((path.clone(), f));
                collect_paths(&f.shape, &path, out);
            }
        }
        Shape::Seq(s) => collect_paths(s, prefix, out),
        _ => {}
    }
}

fn plural(description: &str) -> String {
    // "a number" → "numbers", "one of …" stays.
    description
        .strip_prefix("a ")
        .or_else(|| description.strip_prefix("an "))
        .map_or_else(|| description.to_string(), |d| format!("{d}s"))
}

/// The shape of a device file ([`DeviceSpec`] at the top level), probed once.
pub fn device_schema() -> &'static Shape {
    static SCHEMA: OnceLock<Shape> = OnceLock::new();
    SCHEMA.get_or_init(probe_schema::<DeviceSpec>)
}

/// The shape of [`ExperimentFile`], probed once.
pub fn experiment_schema() -> &'static Shape {
    static SCHEMA: OnceLock<Shape> = OnceLock::new();
    SCHEMA.get_or_init(probe_schema::<ExperimentFile>)
}

/// Probes the shape of any derived `Deserialize` type.
pub fn probe_schema<T: for<'de> serde::Deserialize<'de>>() -> Shape {
    let mut shape = None;
    let _ = T::deserialize(Probe {
        omit: None,
        slot: &mut shape,
    });
    let mut shape = shape.unwrap_or(Shape::Any);
    mark_required::<T>(&mut shape);
    shape
}

/// Marks the fields whose absence makes deserialization fail.
fn mark_required<T: for<'de> serde::Deserialize<'de>>(shape: &mut Shape) {
    let mut structs: Vec<(&'static str, Vec<&'static str>)> = vec![];
    list_structs(shape, &mut structs);
    let mut required: Vec<(&'static str, &'static str)> = vec![];
    for (name, fields) in structs {
        for field in fields {
            let mut ignored = None;
            let result = T::deserialize(Probe {
                omit: Some((name, field)),
                slot: &mut ignored,
            });
            if matches!(result, Err(ProbeError::Missing(f)) if f == field) {
                required.push((name, field));
            }
        }
    }
    apply_required(shape, &required);
}

fn list_structs(shape: &Shape, out: &mut Vec<(&'static str, Vec<&'static str>)>) {
    match shape {
        Shape::Struct { name, fields } => {
            if !out.iter().any(|(n, _)| n == name) {
                out.push((name, fields.iter().map(|f| f.name).collect()));
            }
            for f in fields {
                list_structs(&f.shape, out);
            }
        }
        Shape::Seq(s) | Shape::Option(s) => list_structs(s, out),
        Shape::Tuple(items) => items.iter().for_each(|s| list_structs(s, out)),
        _ => {}
    }
}

fn apply_required(shape: &mut Shape, required: &[(&'static str, &'static str)]) {
    match shape {
        Shape::Struct { name, fields } => {
            for f in fields.iter_mut() {
                f.required = required.contains(&(*name, f.name));
                apply_required(&mut f.shape, required);
            }
        }
        Shape::Seq(s) | Shape::Option(s) => apply_required(s, required),
        Shape::Tuple(items) => items.iter_mut().for_each(|s| apply_required(s, required)),
        _ => {}
    }
}

/// Errors of the probe: a field the derived code reports missing, or anything else.
#[derive(Debug)]
enum ProbeError {
    Missing(&'static str),
    Other,
}

impl fmt::Display for ProbeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ProbeError::Missing(name) => write!(f, "missing field {name}"),
            ProbeError::Other => f.write_str("probe failed"),
        }
    }
}

impl std::error::Error for ProbeError {}

impl de::Error for ProbeError {
    fn custom<T: fmt::Display>(_: T) -> Self {
        ProbeError::Other
    }
    fn missing_field(field: &'static str) -> Self {
        ProbeError::Missing(field)
    }
}

/// Answers one value and records its shape in `slot`. With `omit = (struct, field)`
/// it leaves that field out of that struct's map.
struct Probe<'a> {
    omit: Option<(&'static str, &'static str)>,
    slot: &'a mut Option<Shape>,
}

impl Probe<'_> {
    fn record(&mut self, shape: Shape) {
        *self.slot = Some(shape);
    }
}

macro_rules! probe_primitive {
    ($($method:ident => $shape:expr, $visit:ident($($value:expr)?);)*) => {
        $(
            fn $method<V: Visitor<'de>>(mut self, visitor: V) -> Result<V::Value, ProbeError> {
                self.record($shape);
                visitor.$visit($($value)?)
            }
        )*
    };
}

impl<'de> Deserializer<'de> for Probe<'_> {
    type Error = ProbeError;

    probe_primitive! {
        deserialize_bool => Shape::Bool, visit_bool(false);
        deserialize_i8 => Shape::Int, visit_i64(1);
        deserialize_i16 => Shape::Int, visit_i64(1);
        deserialize_i32 => Shape::Int, visit_i64(1);
        deserialize_i64 => Shape::Int, visit_i64(1);
        deserialize_i128 => Shape::Int, visit_i64(1);
        deserialize_u8 => Shape::UInt, visit_u64(1);
        deserialize_u16 => Shape::UInt, visit_u64(1);
        deserialize_u32 => Shape::UInt, visit_u64(1);
        deserialize_u64 => Shape::UInt, visit_u64(1);
        deserialize_u128 => Shape::UInt, visit_u64(1);
        deserialize_f32 => Shape::Float, visit_f64(1.0);
        deserialize_f64 => Shape::Float, visit_f64(1.0);
        deserialize_char => Shape::Str, visit_char('a');
        deserialize_str => Shape::Str, visit_str("");
        deserialize_string => Shape::Str, visit_str("");
        deserialize_identifier => Shape::Str, visit_str("");
        deserialize_bytes => Shape::Any, visit_bytes(&[]);
        deserialize_byte_buf => Shape::Any, visit_bytes(&[]);
        deserialize_unit => Shape::Any, visit_unit();
        deserialize_ignored_any => Shape::Any, visit_unit();
        // Untagged enums buffer through `deserialize_any`; a number satisfies the
        // untagged "number or name" types of the spec, and serde checks the rest.
        deserialize_any => Shape::Any, visit_f64(1.0);
    }

    fn deserialize_option<V: Visitor<'de>>(mut self, visitor: V) -> Result<V::Value, ProbeError> {
        let mut inner = None;
        let result = visitor.visit_some(Probe {
            omit: self.omit,
            slot: &mut inner,
        });
        self.record(Shape::Option(Box::new(inner.unwrap_or(Shape::Any))));
        result
    }

    fn deserialize_unit_struct<V: Visitor<'de>>(
        mut self,
        _: &'static str,
        visitor: V,
    ) -> Result<V::Value, ProbeError> {
        self.record(Shape::Any);
        visitor.visit_unit()
    }

    fn deserialize_newtype_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        visitor: V,
    ) -> Result<V::Value, ProbeError> {
        visitor.visit_newtype_struct(self)
    }

    fn deserialize_seq<V: Visitor<'de>>(mut self, visitor: V) -> Result<V::Value, ProbeError> {
        let mut slots = vec![None];
        let result = visitor.visit_seq(ProbeSeq {
            omit: self.omit,
            slots: &mut slots,
            next: 0,
        });
        let element = slots.pop().flatten().unwrap_or(Shape::Any);
        self.record(Shape::Seq(Box::new(element)));
        result
    }

    fn deserialize_tuple<V: Visitor<'de>>(
        mut self,
        len: usize,
        visitor: V,
    ) -> Result<V::Value, ProbeError> {
        let mut slots = vec![None; len];
        let result = visitor.visit_seq(ProbeSeq {
            omit: self.omit,
            slots: &mut slots,
            next: 0,
        });
        self.record(Shape::Tuple(
            slots.into_iter().map(|s| s.unwrap_or(Shape::Any)).collect(),
        ));
        result
    }

    fn deserialize_tuple_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        len: usize,
        visitor: V,
    ) -> Result<V::Value, ProbeError> {
        self.deserialize_tuple(len, visitor)
    }

    fn deserialize_map<V: Visitor<'de>>(mut self, visitor: V) -> Result<V::Value, ProbeError> {
        self.record(Shape::Any);
        visitor.visit_map(ProbeMap {
            omit: None,
            omitted: None,
            fields: &[],
            slots: &mut vec![],
            next: 0,
        })
    }

    fn deserialize_struct<V: Visitor<'de>>(
        mut self,
        name: &'static str,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, ProbeError> {
        let mut slots = vec![None; fields.len()];
        let omitted = self.omit.filter(|(s, _)| *s == name).map(|(_, f)| f);
        let result = visitor.visit_map(ProbeMap {
            omit: self.omit,
            omitted,
            fields,
            slots: &mut slots,
            next: 0,
        });
        self.record(Shape::Struct {
            name,
            fields: fields
                .iter()
                .zip(slots)
                .map(|(f, s)| Field {
                    name: f,
                    required: false,
                    shape: s.unwrap_or(Shape::Any),
                })
                .collect(),
        });
        result
    }

    fn deserialize_enum<V: Visitor<'de>>(
        mut self,
        name: &'static str,
        variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, ProbeError> {
        self.record(Shape::Enum { name, variants });
        let variant = variants.first().copied().unwrap_or("");
        visitor.visit_enum(ProbeEnum {
            omit: self.omit,
            variant,
        })
    }
}

/// The map of a probed struct: every field once, except the omitted one.
struct ProbeMap<'a> {
    omit: Option<(&'static str, &'static str)>,
    /// The field of this struct left out (the `omit` target is this struct).
    omitted: Option<&'static str>,
    fields: &'static [&'static str],
    slots: &'a mut Vec<Option<Shape>>,
    next: usize,
}

impl<'de> de::MapAccess<'de> for ProbeMap<'_> {
    type Error = ProbeError;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, ProbeError> {
        while let Some(&field) = self.fields.get(self.next) {
            if self.omitted == Some(field) {
                self.next += 1;
                continue;
            }
            return seed
                .deserialize(IntoDeserializer::<ProbeError>::into_deserializer(field))
                .map(Some);
        }
        Ok(None)
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(
        &mut self,
        seed: V,
    ) -> Result<V::Value, ProbeError> {
        let i = self.next;
        self.next += 1;
        let mut scratch = None;
        let slot = self.slots.get_mut(i).unwrap_or(&mut scratch);
        seed.deserialize(Probe {
            omit: self.omit,
            slot,
        })
    }
}

/// The elements of a probed sequence or tuple.
struct ProbeSeq<'a> {
    omit: Option<(&'static str, &'static str)>,
    slots: &'a mut Vec<Option<Shape>>,
    next: usize,
}

impl<'de> de::SeqAccess<'de> for ProbeSeq<'_> {
    type Error = ProbeError;

    fn next_element_seed<T: DeserializeSeed<'de>>(
        &mut self,
        seed: T,
    ) -> Result<Option<T::Value>, ProbeError> {
        let Some(slot) = self.slots.get_mut(self.next) else {
            return Ok(None);
        };
        self.next += 1;
        seed.deserialize(Probe {
            omit: self.omit,
            slot,
        })
        .map(Some)
    }
}

/// An enum value: its first variant, as a unit (or probed payload).
struct ProbeEnum {
    omit: Option<(&'static str, &'static str)>,
    variant: &'static str,
}

impl<'de> de::EnumAccess<'de> for ProbeEnum {
    type Error = ProbeError;
    type Variant = ProbeEnum;

    fn variant_seed<V: DeserializeSeed<'de>>(
        self,
        seed: V,
    ) -> Result<(V::Value, ProbeEnum), ProbeError> {
        let v = seed.deserialize(IntoDeserializer::<ProbeError>::into_deserializer(
            self.variant,
        ))?;
        Ok((v, self))
    }
}

impl<'de> de::VariantAccess<'de> for ProbeEnum {
    type Error = ProbeError;

    fn unit_variant(self) -> Result<(), ProbeError> {
        Ok(())
    }

    fn newtype_variant_seed<T: DeserializeSeed<'de>>(
        self,
        seed: T,
    ) -> Result<T::Value, ProbeError> {
        let mut ignored = None;
        seed.deserialize(Probe {
            omit: self.omit,
            slot: &mut ignored,
        })
    }

    fn tuple_variant<V: Visitor<'de>>(
        self,
        len: usize,
        visitor: V,
    ) -> Result<V::Value, ProbeError> {
        let mut ignored = None;
        Probe {
            omit: self.omit,
            slot: &mut ignored,
        }
        .deserialize_tuple(len, visitor)
    }

    fn struct_variant<V: Visitor<'de>>(
        self,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, ProbeError> {
        let mut ignored = None;
        Probe {
            omit: self.omit,
            slot: &mut ignored,
        }
        .deserialize_struct("", fields, visitor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schema_knows_every_table_and_its_required_keys() {
        let s = experiment_schema();
        let paths: Vec<String> = s.paths().into_iter().map(|(p, _)| p).collect();
        for p in [
            "id",
            "device.preset",
            "device.orifice_radius_mm",
            "grid.dt_us",
            "reference.paper",
            "resonance.sweep_hz.points",
            "crossing.experiment_mm",
        ] {
            assert!(paths.iter().any(|x| x == p), "{p} missing from {paths:?}");
        }
        let required = |path: &str| {
            s.paths()
                .into_iter()
                .find(|(p, _)| p == path)
                .map(|(_, f)| f.required)
        };
        assert_eq!(required("id"), Some(true));
        assert_eq!(required("device"), Some(true));
        assert_eq!(required("drive"), Some(false));
        assert_eq!(required("device.g_um"), Some(false));
        assert_eq!(required("resonance.measured_hz"), Some(true));
        assert_eq!(required("resonance.periods"), Some(false));
        assert_eq!(required("reference.note"), Some(false));
        assert!(matches!(
            s.field("kind").map(|f| &f.shape),
            Some(Shape::Enum { variants, .. }) if variants.contains(&"step_response")
        ));
    }
}
