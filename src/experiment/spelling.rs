//! Suggestions for misspelt names: the nearest valid key, enum value or named
//! frequency, by edit distance. Used by the loader's structure pass and by the spec
//! types that deserialize names by hand; it knows nothing of experiment files. The
//! distance itself is [`crate::suggest::edit_distance`], shared with the material and gas
//! libraries; the rule for key names (a missing unit suffix is one edit) is this module's.

use crate::suggest::edit_distance;

/// `"a", "b", "c"`.
pub fn quoted_list(items: &[&str]) -> String {
    items
        .iter()
        .map(|v| format!("\"{v}\""))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The candidate nearest to `word` by edit distance (case-insensitive), if it is
/// close enough to be a plausible misspelling: at most a third (rounded up) of the
/// longer word's characters differ, or one is the other with a unit suffix missing
/// (`orifice_radius` → `orifice_radius_mm`).
pub fn nearest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let lower = word.to_lowercase();
    let mut best: Option<(usize, &str)> = None;
    for c in candidates {
        let d = if c.starts_with(&lower) && c[lower.len()..].starts_with('_') {
            // A missing unit suffix counts as one edit.
            1
        } else {
            edit_distance(&lower, c)
        };
        let limit = lower.chars().count().max(c.chars().count()).div_ceil(3);
        if d <= limit && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_finds_misspellings_and_missing_units() {
        let keys = ["orifice_radius_mm", "orifice_length_mm", "preset", "g_um"];
        assert_eq!(nearest("orifice_radius", keys), Some("orifice_radius_mm"));
        assert_eq!(
            nearest("orifice_raduis_mm", keys),
            Some("orifice_radius_mm")
        );
        assert_eq!(nearest("prest", keys), Some("preset"));
        assert_eq!(nearest("colour", keys), None);
        assert_eq!(nearest("titel", ["id", "title", "kind"]), Some("title"));
        assert_eq!(nearest("sinus", ["sine", "step"]), Some("sine"));
    }
}
