//! Regime answers: "overdamped", "critically damped", … as students type
//! them (any case, hyphens, spaces, `critical`, `no damping`).
//!
//! A name may come among other words (`It is overdamped.`). What denies it:
//!
//! - a word of negation (`not`, `no`, `neither`, `nor`, `never`, `isn't`)
//!   *before* the name in the same clause: `not overdamped`, `it is not
//!   underdamped`, `neither underdamped nor overdamped`. Clauses end at
//!   `, ; : ( ) [ ] { } . ! ? … — –`, a line break, and the words `but`,
//!   `rather`, `instead`, `whereas`, `although`, `though`, `so`, `because`,
//!   `since`, `hence`, `thus`, `therefore`. Words after a name, in its clause
//!   or a later one, explain it and never deny it (`overdamped: distinct real
//!   roots s1 < s2 < 0, no oscillation`, `critically damped, never crossing
//!   equilibrium`), and a denied name is not named (`overdamped, not
//!   underdamped` and `not underdamped but overdamped` are overdamped);
//! - a hedge one or two words before the name in its clause
//!   (`non-overdamped`, `hardly overdamped`, `anything but overdamped`):
//!   then the answer names no regime;
//! - a sign of negation just before the name (`!overdamped`, `¬`, `~`, `≠`);
//!   elsewhere a sign is punctuation or mathematics (`Underdamped!`,
//!   `c^2 != 4mk`).

use super::feedback::{Check, CheckKind, Feedback, Finding, Secret};
use super::{read_as, Outcome};
use crate::ode::Regime;

/// Checks a typed regime against the expected one. `accepted` lists the
/// regimes that count as right (the decided one, and at a decimal boundary
/// also the regime of the numbers exactly as typed); `sides` (c², 4mk as
/// text) are shown, under the `full` policy, to a student who is wrong.
pub fn check_regime(answer: &str, accepted: &[Regime], sides: Option<(String, String)>) -> Outcome {
    let trimmed = answer.trim();
    if trimmed.is_empty() {
        return Outcome::empty();
    }
    let Some(expected) = accepted.first().copied() else {
        return Outcome::empty();
    };
    // `!overdamped`, `¬ underdamped`: a sign of negation just before a name,
    // like a word of one, leaves no regime named (and no name to suggest).
    // Elsewhere it is punctuation or mathematics (`Underdamped!`, `c^2 != 4mk`).
    let negated = negates_a_name(trimmed);
    let named = Regime::parse(trimmed).filter(|_| !negated);
    let among_words = named.is_none();
    let Some(given) = named.or_else(|| named_among_words(trimmed).filter(|_| !negated)) else {
        return Outcome {
            correct: false,
            score: 0.0,
            interpreted: None,
            feedback: vec![Feedback::NotARegime {
                typed: trimmed.to_string(),
                // A name that is there but denied, hedged or beside another
                // is no typo: nothing to suggest.
                suggestion: if negated || holds_a_name(trimmed) {
                    None
                } else {
                    suggestion(trimmed)
                },
            }],
            checks: vec![Check {
                kind: CheckKind::Parses,
                passed: false,
                finding: Finding::NotARegimeName,
            }],
            too_complex: None,
        };
    };
    let correct = accepted.contains(&given);
    let mut feedback = Vec::new();
    if correct {
        feedback.push(Feedback::Correct);
        if among_words {
            feedback.push(Feedback::RegimeAmongWords { read: given });
        }
        if given != expected {
            feedback.push(Feedback::BoundaryAccepted {
                given,
                decided: expected,
            });
        }
    } else {
        feedback.push(Feedback::WrongRegime {
            given,
            sides: sides.map(Secret),
        });
        if among_words {
            feedback.push(Feedback::RegimeAmongWords { read: given });
        }
    }
    Outcome {
        correct,
        score: if correct { 1.0 } else { 0.0 },
        interpreted: Some(given.words().to_string()),
        feedback,
        checks: vec![
            read_as(given.words()),
            Check {
                kind: CheckKind::Regime,
                passed: correct,
                finding: Finding::ExpectedRegime {
                    expected: Secret(expected),
                },
            },
        ],
        too_complex: None,
    }
}

/// The one regime a sentence names (`It is overdamped.`, `Underdamped
/// (c^2 < 4mk)`, `critically damped, since c = 2*sqrt(mk)`), word by word and
/// pair by pair (`critically damped`, `under damped`, `no damping`), clause
/// by clause.
///
/// A word of negation ([`NEGATIONS`]) denies the names that come *after* it
/// in its own clause, and only those: clauses end at the marks in
/// [`CLAUSE_MARKS`] and the words in [`CLAUSE_WORDS`]. So `not overdamped`,
/// `it is not underdamped`, `isn't overdamped` and `neither underdamped nor
/// overdamped` name no regime, while words after a name, in its clause or a
/// later one, are an explanation and never deny it: `overdamped: distinct
/// real roots s1 < s2 < 0, no oscillation` (the program's own step),
/// `critically damped, never crossing equilibrium`, `Overdamped (not
/// oscillating)`. A denied name is not named: `overdamped, not underdamped`
/// and `not underdamped but overdamped` name overdamped.
///
/// A hedge ([`HEDGES`]) one or two words before a name in its clause
/// (`non-overdamped`, `hardly overdamped`, `anything but overdamped`) makes
/// the whole answer no regime, as does a sign of negation just before a name
/// (`negates_a_name`, checked by the caller).
///
/// `None` when it names none, more than one (not counting denied ones), a
/// hedged one, or has a misspelling of a word of a name (`critically dampd`
/// is a typo of the name, not `critically` and another word): which one is
/// meant is then not for the grader to guess.
fn named_among_words(text: &str) -> Option<Regime> {
    let mut named = None;
    let mut others: Vec<String> = Vec::new();
    for clause in clauses(text) {
        // A word of negation earlier in this clause.
        let mut denying = false;
        let mut i = 0;
        while i < clause.len() {
            let pair = clause
                .get(i + 1)
                .and_then(|next| Regime::parse(&format!("{}{next}", clause[i])));
            let (found, width) = match pair {
                Some(r) => (Some(r), 2),
                None => (Regime::parse(&clause[i]), 1),
            };
            match found {
                // A hedge one or two words before the name, in its clause.
                Some(_)
                    if clause[i.saturating_sub(2)..i]
                        .iter()
                        .any(|w| HEDGES.contains(&w.as_str())) =>
                {
                    return None
                }
                // Denied: not named.
                Some(_) if denying => {}
                Some(r) if named.is_some_and(|n| n != r) => return None,
                Some(r) => named = Some(r),
                None if NEGATIONS.contains(&clause[i].as_str()) => denying = true,
                None => others.push(clause[i].clone()),
            }
            i += width;
        }
    }
    // Only once a name is found are the other words looked at for typos.
    let misspelt = |w: &String| crate::suggest::did_you_mean(w, &NAME_WORDS).is_some();
    named.filter(|_| !others.iter().any(misspelt))
}

/// Words of negation: each denies the regime names after it in its clause
/// (`not overdamped`, `neither underdamped nor overdamped`, `isn't`, split at
/// its apostrophe as `isn`, `t`). After a name, or in an earlier clause, they
/// are words of an explanation (`overdamped, no oscillation`, `no oscillation,
/// so overdamped`).
const NEGATIONS: [&str; 7] = ["not", "no", "neither", "nor", "never", "isn", "isnt"];

/// Words that deny or hedge the name they come just before, one or two words
/// before it in its clause (`non-overdamped`, `anything but overdamped`,
/// `opposite of overdamped`, `without overdamping`, `instead of overdamped`,
/// `rather than overdamped`, `almost critically damped`); such an answer
/// names no regime. After the name, or further from it, they are other words
/// of an explanation ("critically damped: it returns without oscillating").
/// (`but`, `instead` and `rather` are read as hedges only in `anything but`,
/// `instead of` and `rather than`; elsewhere they end a clause.)
const HEDGES: [&str; 29] = [
    "non",
    "un",
    "none",
    "nothing",
    "aren",
    "arent",
    "wasn",
    "wasnt",
    "doesn",
    "doesnt",
    "don",
    "dont",
    "won",
    "wont",
    "cannot",
    "without",
    "but",
    "except",
    "opposite",
    "unlike",
    "instead",
    "rather",
    "hardly",
    "barely",
    "almost",
    "nearly",
    "false",
    "wrong",
    "incorrect",
];

/// Marks that end a clause: a negation before one of them does not reach a
/// name after it (`no oscillation, so overdamped`; `the motion (not
/// underdamped) is overdamped`). Hyphens, apostrophes, spaces and
/// mathematics (`<`, `=`, `^`) do not end one (`non-overdamped`, `isn't`).
/// An opening bracket right after a word of negation or a hedge is what it
/// denies, not a new clause (`not (overdamped)`).
const CLAUSE_MARKS: [char; 16] = [
    ',', ';', ':', '(', ')', '[', ']', '{', '}', '.', '!', '?', '…', '—', '–', '\n',
];

/// Words that end a clause, like [`CLAUSE_MARKS`]: conjunctions that start
/// another statement (`not underdamped but overdamped`, `no oscillation
/// because overdamped`). Not `and`, `or`, `nor`, which share the negation
/// (`neither underdamped nor overdamped`, `not underdamped or overdamped`),
/// nor `as`, `yet`, `while`, which as often belong to the clause (`not the
/// same as overdamped`, `not yet critically damped`). `but` after `anything`,
/// `everything`, `all` or `nothing`, `instead` before `of` and `rather`
/// before `than` are hedges instead ([`HEDGES`]).
const CLAUSE_WORDS: [&str; 12] = [
    "but",
    "rather",
    "instead",
    "whereas",
    "although",
    "though",
    "so",
    "because",
    "since",
    "hence",
    "thus",
    "therefore",
];

/// The clauses of `text`, each as its words, lowercased, split at every
/// character that is not a letter or digit ([`CLAUSE_MARKS`] and
/// [`CLAUSE_WORDS`] end a clause).
fn clauses(text: &str) -> Vec<Vec<String>> {
    // Words, and `None` where a clause ends.
    let mut tokens: Vec<Option<String>> = Vec::new();
    let mut word = String::new();
    for c in text.chars() {
        if c.is_alphanumeric() {
            word.extend(c.to_lowercase());
            continue;
        }
        if !word.is_empty() {
            tokens.push(Some(std::mem::take(&mut word)));
        }
        if CLAUSE_MARKS.contains(&c) {
            let denies =
                |w: &String| NEGATIONS.contains(&w.as_str()) || HEDGES.contains(&w.as_str());
            let opens_after_a_denial =
                matches!(c, '(' | '[') && matches!(tokens.last(), Some(Some(w)) if denies(w));
            if !opens_after_a_denial {
                tokens.push(None);
            }
        }
    }
    if !word.is_empty() {
        tokens.push(Some(word));
    }
    let word_at = |i: Option<usize>| i.and_then(|i| tokens.get(i)).and_then(Option::as_deref);
    let mut clauses = vec![Vec::new()];
    for (i, token) in tokens.iter().enumerate() {
        let Some(w) = token else {
            clauses.push(Vec::new());
            continue;
        };
        let before = word_at(i.checked_sub(1));
        let after = word_at(Some(i + 1));
        let hedge = match w.as_str() {
            "but" => matches!(before, Some("anything" | "everything" | "all" | "nothing")),
            "instead" => after == Some("of"),
            "rather" => after == Some("than"),
            _ => false,
        };
        if CLAUSE_WORDS.contains(&w.as_str()) && !hedge {
            clauses.push(Vec::new());
        } else if let Some(clause) = clauses.last_mut() {
            clause.push(w.clone());
        }
    }
    clauses.retain(|c| !c.is_empty());
    clauses
}

/// Whether some word of `text` (or two words together) is a whole regime
/// name (`overdamped`, `critically damped`; not `critically` alone, which
/// may start a misspelt name, `critically dampd`).
fn holds_a_name(text: &str) -> bool {
    let words: Vec<&str> = text
        .split(|c: char| !c.is_alphanumeric())
        .filter(|w| !w.is_empty())
        .collect();
    let whole = |w: &str| {
        Regime::parse(w).is_some()
            && !w.eq_ignore_ascii_case("critically")
            && !w.eq_ignore_ascii_case("critical")
    };
    words.iter().any(|w| whole(w))
        || words
            .windows(2)
            .any(|p| whole(&format!("{}{}", p[0], p[1])))
}

/// The words regime names are made of (`under damped`, `critical damping`).
const NAME_WORDS: [&str; 9] = [
    "undamped",
    "underdamped",
    "overdamped",
    "critically",
    "critical",
    "damped",
    "damping",
    "under",
    "over",
];

/// Signs of negation: one just before a regime name's word denies it.
const NEGATION_SIGNS: [char; 4] = ['!', '¬', '~', '≠'];

/// Whether a sign of negation comes just before (spaces and hyphens apart)
/// a word of a regime name.
fn negates_a_name(text: &str) -> bool {
    text.match_indices(NEGATION_SIGNS).any(|(at, sign)| {
        let rest = text[at + sign.len()..].trim_start_matches([' ', '-', '(']);
        let word: String = rest
            .chars()
            .take_while(|c| c.is_alphabetic())
            .flat_map(char::to_lowercase)
            .collect();
        // (`no damping` is a name too.)
        NAME_WORDS
            .iter()
            .chain(&["no"])
            .any(|name| word.starts_with(name))
    })
}

/// How many misspellings [`suggestion`] remembers (each of at most 64
/// bytes): a class's regime typos are a few hundred texts; past this,
/// suggestions are still made, only not kept.
const REMEMBERED: usize = 4096;

/// The regime name a misspelling is closest to ([`closest_regime`]),
/// remembered by text for the whole run. With per-student variants a regime
/// answer is checked once per student's draw (the sides its feedback shows
/// are theirs), so the same typo met a thousand times cost a thousand edit
/// distances (~45k instructions each, 1.5% of grading such a class). The
/// answer is a function of the text alone, so remembering it changes no
/// verdict.
fn suggestion(typed: &str) -> Option<Regime> {
    use std::collections::HashMap;
    use std::sync::{Mutex, OnceLock};
    static SEEN: OnceLock<Mutex<HashMap<String, Option<Regime>>>> = OnceLock::new();
    // (A longer text is no typo of a name and is answered at once.)
    if typed.len() > 64 {
        return closest_regime(typed);
    }
    let seen = SEEN.get_or_init(Default::default);
    if let Some(known) = seen.lock().ok().and_then(|m| m.get(typed).copied()) {
        return known;
    }
    let found = closest_regime(typed);
    if let Ok(mut m) = seen.lock() {
        if m.len() < REMEMBERED {
            m.insert(typed.to_string(), found);
        }
    }
    found
}

/// The regime name a misspelling is closest to, by the program's one
/// "did you mean" (which ignores case, spaces, hyphens and underscores).
fn closest_regime(typed: &str) -> Option<Regime> {
    // A word that is part of several names (`damped`) is not a typo of one of
    // them: the feedback lists the four instead of guessing.
    let squeeze = |s: &str| -> String {
        s.chars()
            .filter(|c| c.is_alphanumeric())
            .flat_map(char::to_lowercase)
            .collect()
    };
    let word = squeeze(typed);
    let containing = Regime::ALL
        .into_iter()
        .filter(|r| squeeze(r.words()).contains(&word))
        .count();
    if containing >= 2 {
        return None;
    }
    let words = Regime::ALL.map(Regime::words);
    let closest = crate::suggest::did_you_mean(typed, &words)?;
    Regime::ALL.into_iter().find(|r| r.words() == closest)
}
