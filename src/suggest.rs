//! "Did you mean …?" for names the user types: the nearest candidate by edit distance.
//!
//! A leaf module with no dependencies, so the physics-side libraries (materials and
//! gases by name, `crate::library`) can suggest a name without depending on the
//! experiment layer. `crate::experiment::spelling::nearest` uses the same distance and
//! adds a rule of its own for key names (a missing unit suffix counts as one edit).

/// Optimal-string-alignment distance between `a` and `b`, by characters: insertions,
/// deletions, substitutions, and transpositions of neighbours (`brsas` → `brass` is one).
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    // Three rolling rows: the transposition looks two rows back.
    let mut before: Vec<usize> = vec![0; b.len() + 1];
    let mut previous: Vec<usize> = (0..=b.len()).collect();
    let mut current: Vec<usize> = vec![0; b.len() + 1];
    for (i, ca) in a.iter().enumerate() {
        current[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let substitution = previous[j] + usize::from(ca != cb);
            let mut cost = substitution.min(previous[j + 1] + 1).min(current[j] + 1);
            if i > 0 && j > 0 && *ca == b[j - 1] && a[i - 1] == *cb {
                cost = cost.min(before[j - 1] + 1);
            }
            current[j + 1] = cost;
        }
        std::mem::swap(&mut before, &mut previous);
        std::mem::swap(&mut previous, &mut current);
    }
    previous[b.len()]
}

/// The candidate closest to `word`, if it is a plausible misspelling or completion:
/// at most a third (rounded up) of the longer name's characters differ, or the
/// candidate is the only one that contains `word`. Both sides are compared through
/// `normalise` (e.g. lower case without separators), the candidate is returned as
/// given.
pub fn nearest_name<'a>(
    word: &str,
    candidates: &[&'a str],
    normalise: impl Fn(&str) -> String,
) -> Option<&'a str> {
    let word = normalise(word);
    let mut best: Option<(usize, &'a str)> = None;
    for &candidate in candidates {
        let key = normalise(candidate);
        let d = edit_distance(&word, &key);
        let limit = word.chars().count().max(key.chars().count()).div_ceil(3);
        if d <= limit && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, candidate));
        }
    }
    if best.is_none() && !word.is_empty() {
        let mut containing = candidates.iter().filter(|c| normalise(c).contains(&word));
        if let (Some(only), None) = (containing.next(), containing.next()) {
            return Some(only);
        }
    }
    best.map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lower(s: &str) -> String {
        s.to_lowercase()
    }

    #[test]
    fn distances_count_edits_and_transpositions() {
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("ab", "ba"), 1);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("brass", "brass"), 0);
        assert_eq!(edit_distance("brsas", "brass"), 1);
    }

    #[test]
    fn nearest_finds_misspellings_and_unique_completions() {
        let names = ["brass", "nickel", "silicon", "stainless_steel_304"];
        assert_eq!(nearest_name("Bras", &names, lower), Some("brass"));
        assert_eq!(nearest_name("nikel", &names, lower), Some("nickel"));
        assert_eq!(
            nearest_name("stainless", &names, lower),
            Some("stainless_steel_304")
        );
        assert_eq!(nearest_name("unobtainium", &names, lower), None);
        // Contained in two candidates: no unique completion.
        assert_eq!(nearest_name("s", &["silicon", "steel"], lower), None);
    }
}
