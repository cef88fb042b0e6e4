//! Gradescope's `results.json` for one student's submission:
//! `{"score", "output", "tests": [{"name", "score", "max_score", "status",
//! "output"}]}`. Every part of the graded exercises is a test, answered or
//! not, so a blank or partial submission still lists every part with its
//! `max_score`.

use super::{feedback_text, number, Tallied};
use crate::grade::batch::Graded;
use crate::render::safe_json;
use serde_json::{json, Value};

/// How Gradescope is told to show the results. The feedback policy
/// (`feedback = "verdict" | "hint" | "full"`) will set these; until it does,
/// the default leaves both out of `results.json`, which is today's
/// behaviour: Gradescope's defaults (plain-text output, every test visible).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct GradescopeStyle {
    /// `output_format` for the whole result and every test (`"text"`,
    /// `"md"`, `"simple_format"`, `"html"`, `"ansi"`).
    pub output_format: Option<String>,
    /// `visibility` of every test (`"visible"`, `"hidden"`,
    /// `"after_due_date"`, `"after_published"`).
    pub test_visibility: Option<String>,
}

/// The `results.json` text; `notes` (about the submission as a whole) come
/// first in its overall output.
pub fn results(
    rows: &[Graded],
    tallied: &Tallied,
    style: &GradescopeStyle,
    notes: &[String],
) -> String {
    let tests: Vec<Value> = rows
        .iter()
        .map(|r| {
            let mut test = json!({
                "name": format!("{} {}", r.exercise, r.part),
                "score": r.score,
                "max_score": r.max_score,
                "status": if r.correct { "passed" } else { "failed" },
                "output": feedback_text(r, "\n"),
            });
            if let Some(f) = &style.output_format {
                test["output_format"] = json!(f);
            }
            if let Some(v) = &style.test_visibility {
                test["visibility"] = json!(v);
            }
            test
        })
        .collect();
    let (score, possible) = tallied
        .totals
        .first()
        .map(|t| (t.score, t.max_score))
        .unwrap_or((0.0, 0.0));
    let mut output: Vec<String> = notes.to_vec();
    output.push(format!("{} of {} points", number(score), number(possible)));
    let mut result = json!({
        "score": score,
        "output": output.join("\n"),
        "tests": tests,
    });
    if let Some(f) = &style.output_format {
        result["output_format"] = json!(f);
    }
    safe_json::pretty(&result) + "\n"
}
