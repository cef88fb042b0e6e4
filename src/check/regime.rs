//! Regime answers: "overdamped", "critically damped", … as students type
//! them (any case, hyphens, spaces, `critical`, `no damping`).

use super::{Check, Outcome};
use crate::ode::Regime;

/// Checks a typed regime against the expected one. `hint` (such as
/// `c² = 25 against 4mk = 400`) is shown to a student who is wrong.
pub fn check_regime(answer: &str, expected: Regime, hint: &str) -> Outcome {
    let trimmed = answer.trim();
    if trimmed.is_empty() {
        return Outcome::empty();
    }
    let Some(given) = Regime::parse(trimmed) else {
        return Outcome {
            correct: false,
            score: 0.0,
            interpreted: None,
            feedback: vec![format!(
                "`{trimmed}` is not a regime{}; answer one of: undamped, underdamped, critically damped, overdamped",
                suggestion(trimmed)
                    .map(|s| format!(" (did you mean `{s}`?)"))
                    .unwrap_or_default()
            )],
            checks: vec![Check {
                name: "parses".to_string(),
                passed: false,
                detail: "not a regime name".to_string(),
            }],
            too_complex: None,
        };
    };
    let correct = given == expected;
    let feedback = if correct {
        vec!["correct".to_string()]
    } else {
        vec![format!(
            "not {}: compare c² with 4mk ({hint}): c² > 4mk is overdamped, c² = 4mk critically damped, c² < 4mk underdamped, and c = 0 undamped",
            given.words(),
        )]
    };
    Outcome {
        correct,
        score: if correct { 1.0 } else { 0.0 },
        interpreted: Some(given.words().to_string()),
        feedback,
        checks: vec![
            Check {
                name: "parses".to_string(),
                passed: true,
                detail: format!("read as {}", given.words()),
            },
            Check {
                name: "regime".to_string(),
                passed: correct,
                detail: format!("expected {}", expected.words()),
            },
        ],
        too_complex: None,
    }
}

/// The regime name a misspelling is closest to (at most two edits away,
/// ignoring case, spaces, hyphens and underscores).
fn suggestion(typed: &str) -> Option<&'static str> {
    let squeeze = |s: &str| -> Vec<char> {
        s.chars()
            .filter(|c| c.is_alphanumeric())
            .flat_map(char::to_lowercase)
            .collect()
    };
    let typed = squeeze(typed);
    ["undamped", "underdamped", "critically damped", "overdamped"]
        .into_iter()
        .map(|name| (distance(&typed, &squeeze(name)), name))
        .filter(|(d, _)| *d <= 2)
        .min_by_key(|(d, _)| *d)
        .map(|(_, name)| name)
}

/// Levenshtein distance.
fn distance(a: &[char], b: &[char]) -> usize {
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut previous = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let substitution = previous + usize::from(ca != cb);
            previous = row[j + 1];
            row[j + 1] = substitution.min(row[j] + 1).min(previous + 1);
        }
    }
    row[b.len()]
}
