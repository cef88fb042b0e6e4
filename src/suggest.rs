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
            let d = distance(&typed, &normalise(c));
            (d <= limit).then_some((d, c))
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
    if a.len() > MAX_CHARS || b.len() > MAX_CHARS {
        return usize::MAX;
    }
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
