//! Gradescope's `results.json` for one student's submission:
//! `{"score", "output", "tests": [{"name", "score", "max_score", "status",
//! "output"}]}`. Every part of the graded exercises is a test, answered or
//! not, so a blank or partial submission still lists every part with its
//! `max_score`. A part answered on several rows is listed once per row, but
//! only the row that counts carries the part's points ([`counting_rows`]): a
//! `replaced` or `not_counted` row, an answer that is not the best under
//! `--attempts best`, and an error row (a line that cannot be read) beside an
//! answer to the same part are tests with `score` and `max_score` 0, so the
//! tests' maxima add up to the assignment's total in every mode.

use super::{noted_feedback_text, number, Tallied};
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
    let counting = counting_rows(rows);
    let tests: Vec<Value> = rows
        .iter()
        .enumerate()
        .map(|(i, r)| {
            // A row that another row of its part counts instead of is listed
            // with nothing to earn, so that the tests' maxima add up to the
            // assignment's (its output says which line counts).
            let instead = counting[i].filter(|&k| k != i);
            // A row that names no student is no part of the one student's
            // submission, whose own rows list every part already.
            let (score, max_score) = match instead {
                None if !r.student.is_empty() => (r.score, r.max_score),
                _ => (0.0, 0.0),
            };
            // Replaced and not-counted rows say so in their feedback already.
            let told = matches!(r.status, Status::Replaced | Status::NotCounted);
            let note = instead.filter(|_| !told).map(|k| {
                let best = r.status == Status::Graded;
                match rows[k].line {
                    Some(line) if best => format!(
                        "not counted: your answer to this part on line {line} scores best, and counts"
                    ),
                    Some(line) => {
                        format!("not counted: your answer to this part on line {line} counts")
                    }
                    None => "not counted: another row of this part counts".to_string(),
                }
            });
            let output = noted_feedback_text(r, "\n", note);
            let mut test = json!({
                "name": format!("{} {}", r.exercise, r.part),
                "score": score,
                "max_score": max_score,
                "status": if r.correct { "passed" } else { "failed" },
                "output": output,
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

/// For each of `rows` (one student's, in report order, so that the rows of a
/// part are consecutive), the index of the row that carries its part's points:
/// the row itself when it counts, another row of the same student and part
/// when that one counts instead, `None` for a row that names no part or whose
/// part no row can earn points for. The row that counts is the one `graded`
/// row ([`crate::grade::batch::Attempts::Last`] leaves one), the best-scored
/// one when there are several (`--attempts best`, the last of equals), and
/// otherwise the first row that says what the part is worth (an error row at
/// the part, a missing part): the totals count each part once, and so do the
/// tests' maxima.
pub fn counting_rows(rows: &[Graded]) -> Vec<Option<usize>> {
    let mut counting = vec![None; rows.len()];
    let same = |a: &Graded, b: &Graded| {
        a.position.is_some() && a.position == b.position && a.student == b.student
    };
    let mut start = 0;
    while start < rows.len() {
        let mut end = start + 1;
        while end < rows.len() && same(&rows[start], &rows[end]) {
            end += 1;
        }
        let graded = (start..end)
            .filter(|&i| rows[i].status == Status::Graded)
            .fold(None, |best: Option<usize>, i| match best {
                Some(b) if rows[b].score > rows[i].score => Some(b),
                _ => Some(i),
            });
        let counts = graded.or_else(|| (start..end).find(|&i| rows[i].max_score > 0.0));
        if rows[start].position.is_some() {
            if let Some(k) = counts {
                counting[start..end].fill(Some(k));
            }
        }
        start = end;
    }
    counting
}
