//! Materials and gases by name, each number with its source beside it.
//!
//! A device names its diaphragm and PZT materials and its gas (`"stainless_steel_304"`,
//! `"pzt_5h"`, `"helium"`) or gives explicit values; this module turns either into the
//! model's types: [`crate::model::laminate::Material`] (E, ν, ρ) plus
//! [`materials::PiezoProperties`] for a piezoceramic, and [`crate::model::air::Air`]
//! plus [`gases::GasThermo`] for a gas. The paper's brass, PZT-5A and air are entries
//! that reproduce the model's constants bit for bit.
//!
//! Data, no physics and no files: it lives beside the core (not in `model/`, whose
//! files belong to the time step) and depends only on the model's types, never on the
//! experiment layer; names are matched case- and separator-insensitively (`PZT-5A`,
//! `pzt_5a` and `pzt5a` are one name), and an unknown name is an error that lists the
//! known ones and the nearest ([`crate::suggest`]).

pub mod gases;
pub mod materials;

use crate::error::ModelError;
use thiserror::Error;

/// Errors of the material and gas libraries.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LibraryError {
    /// A name that is not in the library.
    #[error(
        "unknown {kind} \"{name}\": must be one of {}{}",
        quoted(.known),
        .nearest.map_or(String::new(), |n| format!("; did you mean \"{n}\"?"))
    )]
    Unknown {
        /// "material", "piezoceramic" or "gas".
        kind: &'static str,
        /// The name as given.
        name: String,
        /// Every name of that kind in the library.
        known: Vec<&'static str>,
        /// The nearest known name, if one is close.
        nearest: Option<&'static str>,
    },
    /// Explicit values (or a library entry) outside their physical range.
    #[error(transparent)]
    Invalid(#[from] ModelError),
}

/// `"a", "b", "c"` for messages.
fn quoted(names: &[&str]) -> String {
    names
        .iter()
        .map(|n| format!("\"{n}\""))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The form names are compared in: lower case, without `-`, `_`, spaces or dots.
pub fn normalise_name(name: &str) -> String {
    name.chars()
        .filter(|c| !matches!(c, '-' | '_' | ' ' | '.'))
        .flat_map(char::to_lowercase)
        .collect()
}

/// Finds `name` among `entries` (by canonical name or alias, normalised), or returns
/// the error that lists the canonical names and the nearest one.
fn lookup<'a, T>(
    kind: &'static str,
    name: &str,
    entries: &'a [T],
    canonical: impl Fn(&T) -> &'static str,
    aliases: &[(&str, &'static str)],
) -> Result<&'a T, LibraryError> {
    let key = normalise_name(name);
    let target = aliases
        .iter()
        .find(|(alias, _)| normalise_name(alias) == key)
        .map_or(key, |(_, c)| normalise_name(c));
    if let Some(entry) = entries
        .iter()
        .find(|e| normalise_name(canonical(e)) == target)
    {
        return Ok(entry);
    }
    let known: Vec<&'static str> = entries.iter().map(&canonical).collect();
    Err(LibraryError::Unknown {
        kind,
        name: name.to_owned(),
        nearest: crate::suggest::nearest_name(name, &known, normalise_name),
        known,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_compared_without_case_or_separators() {
        assert_eq!(normalise_name("PZT-5A"), "pzt5a");
        assert_eq!(normalise_name("pzt_5a"), "pzt5a");
        assert_eq!(normalise_name("Stainless Steel 304"), "stainlesssteel304");
    }
}
