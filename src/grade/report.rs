//! Reports of a graded class: CSV (one row per graded row, then one total
//! per student), JSON (rows, totals and a class summary) and Gradescope's
//! `results.json` for one student's submission.
//!
//! A student's total counts each part once, at the best score among the
//! rows submitted for it (a resubmission never lowers a grade).

use super::batch::{Graded, Status};
use super::prepare::PreparedExercise;
use serde_json::{json, Value};
use std::collections::BTreeMap;

/// A student's total.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Total {
    /// Who.
    pub student: String,
    /// Points earned.
    pub points: f64,
    /// Points possible.
    pub possible: f64,
    /// points / possible.
    pub score: f64,
}

/// The totals per student, in student order.
pub fn totals(rows: &[Graded], exercises: &[PreparedExercise]) -> Vec<Total> {
    let possible: f64 = exercises
        .iter()
        .flat_map(|e| e.parts.iter())
        .map(|p| p.points)
        .sum();
    let mut best: BTreeMap<&str, BTreeMap<(&str, &str), f64>> = BTreeMap::new();
    for r in rows
        .iter()
        .filter(|r| !r.student.is_empty() && r.status != Status::Error)
    {
        let entry = best
            .entry(&r.student)
            .or_default()
            .entry((&r.exercise, &r.part))
            .or_insert(0.0);
        *entry = entry.max(r.points);
    }
    for r in rows.iter().filter(|r| !r.student.is_empty()) {
        best.entry(&r.student).or_default();
    }
    best.into_iter()
        .map(|(student, parts)| {
            let points: f64 = parts.values().sum();
            Total {
                student: student.to_string(),
                points,
                possible,
                score: if possible > 0.0 {
                    points / possible
                } else {
                    0.0
                },
            }
        })
        .collect()
}

/// The feedback of a row under its policy, after how the answer was read
/// (always echoed, so a student sees the answer as the checker saw it).
fn feedback_text(r: &Graded, separator: &str) -> String {
    let mut parts: Vec<String> = Vec::new();
    if let Some(read) = &r.interpreted {
        parts.push(format!("read as {read}"));
    }
    parts.extend(
        crate::render::prose::feedback::lines(&r.feedback, r.correct, r.policy)
            .iter()
            .map(crate::render::text::markup),
    );
    parts.join(separator)
}

fn number(v: f64) -> String {
    let rounded = (v * 1e6).round() / 1e6;
    crate::symbolic::print::float(rounded)
}

/// CSV: `student,exercise,part,score,points,correct,feedback`, then one row
/// per student with part `TOTAL` (score = points / possible).
pub fn csv(rows: &[Graded], exercises: &[PreparedExercise]) -> String {
    let mut writer = csv::WriterBuilder::new().from_writer(Vec::new());
    let _ = writer.write_record([
        "student", "exercise", "part", "score", "points", "correct", "feedback",
    ]);
    for r in rows {
        let _ = writer.write_record([
            r.student.as_str(),
            r.exercise.as_str(),
            r.part.as_str(),
            &number(r.score),
            &number(r.points),
            if r.correct { "true" } else { "false" },
            &feedback_text(r, " | "),
        ]);
    }
    for t in totals(rows, exercises) {
        let _ = writer.write_record([
            t.student.as_str(),
            "",
            "TOTAL",
            &number(t.score),
            &number(t.points),
            "",
            &format!("{} of {} points", number(t.points), number(t.possible)),
        ]);
    }
    let bytes = writer.into_inner().unwrap_or_default();
    String::from_utf8(bytes).unwrap_or_default()
}

/// One row as JSON: the row's fields, its feedback as text under the
/// row's policy (never the typed values, which hold the reference's
/// numbers), and the kinds of mistake diagnosed.
fn row_json(r: &Graded) -> Value {
    let feedback: Vec<String> =
        crate::render::prose::feedback::lines(&r.feedback, r.correct, r.policy)
            .iter()
            .map(crate::render::text::markup)
            .collect();
    let mistakes: Vec<&str> = if r.policy == crate::check::FeedbackPolicy::Verdict {
        Vec::new()
    } else {
        r.feedback
            .iter()
            .filter_map(|f| match f {
                crate::check::Feedback::Mistake { mistake, .. } => Some(mistake.kind()),
                _ => None,
            })
            .collect()
    };
    let mut row = json!({
        "line": r.line,
        "student": r.student,
        "exercise": r.exercise,
        "part": r.part,
        "answer": r.answer,
        "score": r.score,
        "points": r.points,
        "max_points": r.max_points,
        "correct": r.correct,
        "feedback": feedback,
        "mistakes": mistakes,
        "feedback_policy": r.policy.name(),
        "interpreted": r.interpreted,
        "status": r.status,
    });
    // The student's own numbers, for an exercise with a `[draw]` (exact text).
    if let (Some(values), Some(map)) = (&r.draw, row.as_object_mut()) {
        let draw: serde_json::Map<String, Value> = values
            .iter()
            .map(|(n, v)| (n.clone(), Value::String(v.clone())))
            .collect();
        map.insert("draw".to_string(), Value::Object(draw));
    }
    row
}

/// JSON: `{"rows": [...], "students": [...], "summary": {"mean", "parts": [...]}}`.
pub fn json(rows: &[Graded], exercises: &[PreparedExercise]) -> Value {
    let totals = totals(rows, exercises);
    let mean = if totals.is_empty() {
        0.0
    } else {
        totals.iter().map(|t| t.score).sum::<f64>() / totals.len() as f64
    };
    let mut parts = Vec::new();
    for e in exercises {
        for p in &e.parts {
            let submitted: Vec<&Graded> = rows
                .iter()
                .filter(|r| r.exercise == e.id && r.part == p.id && r.status == Status::Graded)
                .collect();
            let right = submitted.iter().filter(|r| r.correct).count();
            let mut wrong: BTreeMap<String, usize> = BTreeMap::new();
            for r in submitted.iter().filter(|r| !r.correct) {
                let key = r
                    .interpreted
                    .clone()
                    .or_else(|| r.answer.clone())
                    .unwrap_or_default();
                *wrong.entry(key).or_default() += 1;
            }
            let mut mistakes: BTreeMap<&str, usize> = BTreeMap::new();
            for r in &submitted {
                for f in &r.feedback {
                    if let crate::check::Feedback::Mistake { mistake, .. } = f {
                        *mistakes.entry(mistake.kind()).or_default() += 1;
                    }
                }
            }
            let mut common: Vec<(String, usize)> = wrong.into_iter().collect();
            common.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
            common.truncate(5);
            parts.push(json!({
                "exercise": e.id,
                "part": p.id,
                "submitted": submitted.len(),
                "correct": right,
                "success_rate": if submitted.is_empty() { 0.0 } else { right as f64 / submitted.len() as f64 },
                "common_wrong_answers": common.iter().map(|(a, n)| json!({"answer": a, "count": n})).collect::<Vec<_>>(),
                "mistakes": mistakes,
            }));
        }
    }
    json!({
        "rows": rows.iter().map(row_json).collect::<Vec<_>>(),
        "students": totals,
        "summary": {
            "students": totals.len(),
            "rows": rows.len(),
            "mean": mean,
            "parts": parts,
        }
    })
}

/// Gradescope's `results.json` for one student: `{"score", "tests": [...]}`.
/// Fails when the rows name more than one student.
pub fn gradescope(rows: &[Graded], exercises: &[PreparedExercise]) -> Result<Value, String> {
    let totals = totals(rows, exercises);
    if totals.len() > 1 {
        return Err(format!(
            "the gradescope format is for one student's submission; these submissions name {} students",
            totals.len()
        ));
    }
    let tests: Vec<Value> = rows
        .iter()
        .map(|r| {
            json!({
                "name": format!("{} {}", r.exercise, r.part),
                "score": r.points,
                "max_score": r.max_points,
                "status": if r.correct { "passed" } else { "failed" },
                "output": feedback_text(r, "\n"),
            })
        })
        .collect();
    let score = totals.first().map(|t| t.points).unwrap_or(0.0);
    Ok(json!({
        "score": score,
        "output": format!("{} of {} points", number(score), number(totals.first().map(|t| t.possible).unwrap_or(0.0))),
        "tests": tests,
    }))
}
