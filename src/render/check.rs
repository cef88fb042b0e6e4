//! The result of `check`: one [`Outcome`], for a terminal and as JSON.

use crate::check::Outcome;

/// `{"correct", "score", "interpreted", "feedback", "checks"}`.
pub fn json(outcome: &Outcome) -> serde_json::Value {
    serde_json::to_value(outcome).unwrap_or_default()
}

/// For a terminal: how the answer was read, the verdict, every check and
/// the feedback.
pub fn text(outcome: &Outcome) -> String {
    let mut out = String::new();
    if let Some(i) = &outcome.interpreted {
        out.push_str(&format!("read as:  {i}\n"));
    }
    out.push_str(&format!(
        "verdict:  {} (score {})\n",
        verdict(outcome),
        outcome.score
    ));
    out.push_str("checks:\n");
    for c in &outcome.checks {
        out.push_str(&format!(
            "  [{}] {}: {}\n",
            if c.passed { "ok" } else { "no" },
            c.name,
            c.detail
        ));
    }
    if !outcome.feedback.is_empty() {
        out.push_str("feedback:\n");
        for f in &outcome.feedback {
            out.push_str(&format!("  - {}\n", f.replace('\n', "\n    ")));
        }
    }
    out
}

/// `correct` or `wrong`.
pub fn verdict(outcome: &Outcome) -> &'static str {
    if outcome.correct {
        "correct"
    } else {
        "wrong"
    }
}
