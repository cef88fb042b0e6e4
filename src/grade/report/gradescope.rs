//! Gradescope's `results.json` for one student's submission:
//! `{"score", "output", "tests": [{"name", "score", "max_score", "status",
//! "output"}]}`. Every part of the graded exercises is a test, answered or
//! not, so a blank or partial submission still lists every part with its
//! `max_score`. A part answered on several rows is listed once per row, but
//! only the row that counts carries the part's points: a `replaced` or
//! `not_counted` row is a test with `score` and `max_score` 0.

use super::{feedback_text, number, Tallied};
use crate::grade::batch::{Graded, Status};
use crate::render::safe_json;
use serde_json::{json, Value};

/// How Gradescope is told to show the results. By default both follow the
/// feedback policy of each part: the output is plain `text`, and a test is
/// `visible` under `verdict` and `hint` but shown only `after_due_date`
/// under `full`, whose feedback carries the reference's values. Either can
/// be forced for every test.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct GradescopeStyle {
    /// `output_format` for the whole result and every test (`"text"`,
    /// `"md"`, `"simple_format"`, `"html"`, `"ansi"`); default `"text"`.
    pub output_format: Option<String>,
    /// `visibility` of every test (`"visible"`, `"hidden"`,
    /// `"after_due_date"`, `"after_published"`); default by policy.
    pub test_visibility: Option<String>,
}

/// The visibility of a test whose part has `policy`: the reference's values
/// (`full`) wait for the due date.
pub fn visibility(policy: crate::check::FeedbackPolicy) -> &'static str {
    match policy {
        crate::check::FeedbackPolicy::Full => "after_due_date",
        _ => "visible",
    }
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
            // A row that another row of its part counts instead of is listed
            // with nothing to earn, so that the tests' maxima add up to the
            // assignment's (its output says which line counts).
            let counted = !matches!(r.status, Status::Replaced | Status::NotCounted);
            let (score, max_score) = if counted {
                (r.score, r.max_score)
            } else {
                (0.0, 0.0)
            };
            let mut test = json!({
                "name": format!("{} {}", r.exercise, r.part),
                "score": score,
                "max_score": max_score,
                "status": if r.correct { "passed" } else { "failed" },
                "output": feedback_text(r, "\n"),
            });
            test["output_format"] = json!(style.output_format.as_deref().unwrap_or("text"));
            test["visibility"] = json!(style
                .test_visibility
                .as_deref()
                .unwrap_or_else(|| visibility(r.policy)));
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
    result["output_format"] = json!(style.output_format.as_deref().unwrap_or("text"));
    safe_json::pretty(&result) + "\n"
}
