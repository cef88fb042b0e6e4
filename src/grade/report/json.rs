//! The JSON report: `{"rows": [...], "students": [...], "summary": {...}}`,
//! and `"warnings": [...]` when it was given any.
//!
//! - `rows`: one object per line, as they are graded: `line` (the
//!   submissions line, `null` for a part left out), `student`, `exercise`,
//!   `part`, `answer` (as submitted, `null` when none), `status` (`graded`,
//!   `missing`, `error`, `replaced`, `not_counted`), `score` (points earned), `max_score` (points
//!   possible), `fraction`, `correct`, `interpreted` (how the answer was
//!   read, cut to 300 characters, or `null`), `feedback` (a list of lines,
//!   as the student reads them under the part's policy), `mistakes` (the
//!   kinds diagnosed, `damping_ignored`…; empty under `verdict`),
//!   `feedback_policy`, and for an exercise with a `[draw]` `draw` (the
//!   student's own values by name, as exact text).
//! - `students`: `student`, `score`, `max_score`, `fraction` per student.
//! - `summary`: `students`, `rows`, `mean` (of the fractions) and `parts`:
//!   `exercise`, `part`, `submitted`, `correct`, `success_rate`,
//!   `common_wrong_answers` (`answer`, `count`; the five most common),
//!   `mistakes` (how often each kind was diagnosed).
//!
//! Strings are written with control and bidirectional characters as
//! `\uXXXX` escapes ([`safe_json`]), which read back as the same text.

use super::{feedback_lines, mistakes, Tallied};
use crate::grade::batch::{Graded, Status};
use crate::render::safe_json;

/// A row as the JSON report writes it: text where the row holds typed
/// feedback, since the typed values carry the reference's numbers.
#[derive(serde::Serialize)]
struct Row<'a> {
    line: Option<usize>,
    student: &'a str,
    exercise: &'a str,
    part: &'a str,
    answer: Option<&'a str>,
    status: Status,
    score: f64,
    max_score: f64,
    fraction: f64,
    correct: bool,
    interpreted: Option<&'a str>,
    feedback: Vec<String>,
    mistakes: Vec<&'static str>,
    feedback_policy: &'static str,
    /// The student's own numbers, for an exercise with a `[draw]` (exact
    /// text, by name).
    #[serde(skip_serializing_if = "Option::is_none")]
    draw: Option<std::collections::BTreeMap<&'a str, &'a str>>,
}

impl<'a> Row<'a> {
    fn of(r: &'a Graded) -> Row<'a> {
        Row {
            line: r.line,
            student: &r.student,
            exercise: &r.exercise,
            part: &r.part,
            answer: r.answer.as_deref(),
            status: r.status,
            score: r.score,
            max_score: r.max_score,
            fraction: r.fraction,
            correct: r.correct,
            interpreted: r.interpreted.as_deref(),
            feedback: feedback_lines(r),
            mistakes: mistakes(r),
            feedback_policy: r.policy.name(),
            draw: r
                .draw
                .as_ref()
                .map(|d| d.iter().map(|(n, v)| (n.as_str(), v.as_str())).collect()),
        }
    }
}

/// The text before the first row.
pub fn start() -> String {
    "{\n\"rows\": [\n".to_string()
}

/// Rows, one JSON object per line; `first` when no row was written before.
pub fn rows(rows: &[Graded], first: bool) -> String {
    let mut out = String::with_capacity(rows.len() * 256);
    for (i, r) in rows.iter().enumerate() {
        if !(first && i == 0) {
            out.push_str(",\n");
        }
        out.push_str(&safe_json::compact(&Row::of(r)));
    }
    out
}

/// The text after the last row: the totals, the summary and, when there
/// are any, the warnings.
pub fn end(tallied: &Tallied, warnings: &[String]) -> String {
    let rows: usize = tallied.parts.iter().map(|p| p.submitted).sum();
    let summary = serde_json::json!({
        "students": tallied.totals.len(),
        "graded": rows,
        "mean": tallied.mean,
        "parts": tallied.parts,
    });
    let warnings = if warnings.is_empty() {
        String::new()
    } else {
        format!(",\n\"warnings\": {}", safe_json::pretty(warnings))
    };
    format!(
        "\n],\n\"students\": {},\n\"summary\": {}{warnings}\n}}\n",
        safe_json::pretty(&tallied.totals),
        safe_json::pretty(&summary)
    )
}
