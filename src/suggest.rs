//! "Did you mean …?": the one typo matcher behind every suggestion the
//! program makes, for unknown names in typed expressions
//! ([`crate::syntax`]), unknown keys and values in exercise files
//! ([`crate::grade`]) and misspelt regime answers ([`crate::check`]).
//!
//! One rule everywhere, so that the same slip gets the same help wherever
//! it is made: case, spaces, hyphens and underscores do not count
//! (`Critically-Damped` is `critically damped`, `V_0` is `v0`), and a
//! candidate is offered when it is within a few edits, fewer for short
//! words, where every word is a few edits from every other.
//!
//! ```
//! use oscillate::suggest::did_you_mean;
//!
//! assert_eq!(did_you_mean("omga", &["omega", "t"]), Some("omega"));
//! assert_eq!(did_you_mean("overdampd", &["underdamped", "overdamped"]), Some("overdamped"));
//! // One letter is one edit from every other letter: no guess.
//! assert_eq!(did_you_mean("x", &["t"]), None);
//! // Only case differs: that is a guess worth making.
//! assert_eq!(did_you_mean("T", &["t"]), Some("t"));
//! ```

/// Words longer than this (after normalising) are not typos of anything a
/// suggestion is made for; skipping them keeps the cost of a suggestion
/// bounded whatever is typed.
const MAX_CHARS: usize = 64;

/// The candidate closest to `typed`, when it is close enough to be a
/// plausible typo; the first of equally close candidates.
///
/// Both sides are compared lowercased and with everything but letters and
/// digits removed. The distance is [`edit_distance`]; the most allowed is
/// 0 edits for a one-character word (only its case can be wrong), 1 up to 4
/// characters, 2 up to 8 and 3 beyond.
pub fn did_you_mean<'c>(typed: &str, candidates: &[&'c str]) -> Option<&'c str> {
    let typed = normalise(typed);
    let limit = match typed.len() {
        0 => return None,
        1 => 0,
        2..=4 => 1,
        5..=8 => 2,
        _ => 3,
    };
    candidates
        .iter()
        .filter_map(|&c| {
            let d = distance_within(&typed, &normalise(c), limit)?;
            Some((d, c))
        })
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
}

/// The optimal-string-alignment distance between `a` and `b`, in
/// characters: the fewest insertions, deletions, substitutions and swaps
/// of neighbours that turn one into the other (`titel` → `title` is one
/// swap). `usize::MAX` when either is longer than 64 characters.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    distance(&a, &b)
}

fn normalise(word: &str) -> Vec<char> {
    word.chars()
        .filter(|c| c.is_alphanumeric())
        .flat_map(char::to_lowercase)
        .collect()
}

fn distance(a: &[char], b: &[char]) -> usize {
    distance_within(a, b, usize::MAX).unwrap_or(usize::MAX)
}

/// [`distance`] when it is at most `limit`, else `None`, found row by row
/// in three rows on the stack, stopping at the first row whose every cell
/// is past `limit` (a row's least cell never decreases further down).
fn distance_within(a: &[char], b: &[char], limit: usize) -> Option<usize> {
    if a.len() > MAX_CHARS || b.len() > MAX_CHARS || a.len().abs_diff(b.len()) > limit {
        return None;
    }
    let width = b.len() + 1;
    let mut before = [0usize; MAX_CHARS + 1];
    let mut previous = [0usize; MAX_CHARS + 1];
    let mut row = [0usize; MAX_CHARS + 1];
    for (j, cell) in previous.iter_mut().enumerate().take(width) {
        *cell = j;
    }
    for i in 1..=a.len() {
        row[0] = i;
        let mut least = i;
        for j in 1..width {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut best = (previous[j] + 1)
                .min(row[j - 1] + 1)
                .min(previous[j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(before[j - 2] + 1);
            }
            row[j] = best;
            least = least.min(best);
        }
        if least > limit {
            return None;
        }
        before[..width].copy_from_slice(&previous[..width]);
        previous[..width].copy_from_slice(&row[..width]);
    }
    let d = previous[b.len()];
    (d <= limit).then_some(d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The distance by the whole table, as the definition reads.
    fn by_whole_table(a: &[char], b: &[char]) -> usize {
        let width = b.len() + 1;
        let mut d = vec![0usize; (a.len() + 1) * width];
        for i in 0..=a.len() {
            d[i * width] = i;
        }
        for (j, cell) in d.iter_mut().enumerate().take(width) {
            *cell = j;
        }
        for i in 1..=a.len() {
            for j in 1..=b.len() {
                let cost = usize::from(a[i - 1] != b[j - 1]);
                let mut best = (d[(i - 1) * width + j] + 1)
                    .min(d[i * width + j - 1] + 1)
                    .min(d[(i - 1) * width + j - 1] + cost);
                if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                    best = best.min(d[(i - 2) * width + j - 2] + 1);
                }
                d[i * width + j] = best;
            }
        }
        d[a.len() * width + b.len()]
    }

    proptest! {
        /// Stopping early never changes the answer: the distance within a
        /// limit is the whole table's when that is within it, else none.
        #[test]
        fn a_limited_distance_is_the_whole_tables(
            a in "[abcd]{0,12}",
            b in "[abcd]{0,12}",
            limit in 0usize..6,
        ) {
            let a: Vec<char> = a.chars().collect();
            let b: Vec<char> = b.chars().collect();
            let whole = by_whole_table(&a, &b);
            prop_assert_eq!(distance(&a, &b), whole);
            prop_assert_eq!(distance_within(&a, &b, limit), (whole <= limit).then_some(whole));
        }
    }

    #[test]
    fn swaps_and_long_words() {
        assert_eq!(edit_distance("titel", "title"), 1);
        assert_eq!(edit_distance("overdampd", "overdamped"), 1);
        assert_eq!(edit_distance(&"a".repeat(65), "a"), usize::MAX);
        assert_eq!(edit_distance(&"a".repeat(64), &"b".repeat(64)), 64);
    }
}
