//! Regime answers: "overdamped", "critically damped", … as students type
//! them (any case, hyphens, spaces, `critical`, `no damping`).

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
    let Some(given) = Regime::parse(trimmed) else {
        return Outcome {
            correct: false,
            score: 0.0,
            interpreted: None,
            feedback: vec![Feedback::NotARegime {
                typed: trimmed.to_string(),
                suggestion: suggestion(trimmed),
            }],
            checks: vec![Check {
                kind: CheckKind::Parses,
                passed: false,
                finding: Finding::NotARegimeName,
            }],
        };
    };
    let correct = accepted.contains(&given);
    let mut feedback = Vec::new();
    if correct {
        feedback.push(Feedback::Correct);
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
    }
}

/// The regime name a misspelling is closest to (at most two edits away,
/// ignoring case, spaces, hyphens and underscores).
fn suggestion(typed: &str) -> Option<Regime> {
    let squeeze = |s: &str| -> Vec<char> {
        s.chars()
            .filter(|c| c.is_alphanumeric())
            .flat_map(char::to_lowercase)
            .collect()
    };
    let typed = squeeze(typed);
    // A word that is part of several names (`damped`) is not a typo of one of
    // them: the feedback lists the four instead of guessing.
    let containing = Regime::ALL
        .into_iter()
        .filter(|r| {
            let name: String = squeeze(r.words()).into_iter().collect();
            let word: String = typed.iter().collect();
            name.contains(&word)
        })
        .count();
    if containing >= 2 {
        return None;
    }
    Regime::ALL
        .into_iter()
        .map(|r| (distance(&typed, &squeeze(r.words())), r))
        .filter(|(d, _)| *d <= 2)
        .min_by_key(|(d, _)| *d)
        .map(|(_, r)| r)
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
