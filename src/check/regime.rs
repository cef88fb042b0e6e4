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
    }
}

/// The regime name a misspelling is closest to, by the program's one
/// "did you mean" (which ignores case, spaces, hyphens and underscores).
fn suggestion(typed: &str) -> Option<&'static str> {
    crate::suggest::did_you_mean(
        typed,
        &["undamped", "underdamped", "critically damped", "overdamped"],
    )
}
