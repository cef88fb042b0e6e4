//! Snapshots of the feedback for a corpus of sample answers per exercise
//! (tests/data/answers/*.csv): right in several forms, wrong in each
//! diagnosed way, malformed. The `student` column names the case, so each
//! snapshot reads as "this kind of answer gets this feedback".

use oscillate::check::{FeedbackPolicy, Outcome};
use oscillate::grade::exercise::Exercise;
use oscillate::grade::prepare::{prepare, PreparedExercise};
use oscillate::grade::submission::{read_submissions, SubmissionFormat};
use oscillate::render::prose::feedback::{finding, lines};
use oscillate::render::text::markup;
use std::fmt::Write as _;

/// Every exercise file in exercises/, parsed, in file-name order.
pub fn exercises() -> Vec<Exercise> {
    crate::exercise_files::parse_dir("exercises")
}

/// Every exercise in exercises/, prepared for grading.
pub fn prepared() -> Vec<PreparedExercise> {
    exercises()
        .iter()
        .map(|e| prepare(e).unwrap_or_else(|err| panic!("{err}")))
        .collect()
}

/// The outcome as an instructor reads it: the answer, how it was read, the
/// verdict, the feedback and one line per check.
pub fn render(answer: &str, outcome: &Outcome) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "  answer:   {answer}");
    if let Some(i) = &outcome.interpreted {
        let _ = writeln!(out, "  read as:  {i}");
    }
    let _ = writeln!(
        out,
        "  verdict:  {} (score {})",
        if outcome.correct { "right" } else { "wrong" },
        outcome.score
    );
    // The `full` policy: every value an instructor may want to see.
    let policy = FeedbackPolicy::Full;
    for f in lines(&outcome.feedback, outcome.correct, policy) {
        let _ = writeln!(out, "  - {}", markup(&f).replace('\n', "\n    "));
    }
    for c in &outcome.checks {
        let _ = writeln!(
            out,
            "    [{}] {}: {}",
            if c.passed { "ok" } else { "no" },
            c.kind.name(),
            finding(c, policy)
        );
    }
    out
}

#[test]
fn feedback_corpus() {
    let exercises = prepared();
    insta::glob!("data/answers/*.csv", |path| {
        let text = std::fs::read_to_string(path).expect("corpus readable");
        let rows = read_submissions(&text, SubmissionFormat::Csv).expect("corpus header");
        let mut out = String::new();
        for row in rows {
            let s = row
                .content
                .unwrap_or_else(|bad| panic!("corpus {}", bad.reason(row.line)));
            let exercise = exercises
                .iter()
                .find(|e| e.id == s.exercise)
                .unwrap_or_else(|| panic!("line {}: no exercise {}", row.line, s.exercise));
            let part = exercise
                .part(&s.part)
                .unwrap_or_else(|| panic!("line {}: no part {}", row.line, s.part));
            let outcome = part.check(&s.exercise, &s.student, &s.answer);
            // Right answers are exactly the cases labelled right.
            assert_eq!(
                outcome.correct,
                s.student.starts_with("right"),
                "line {}: {} {} [{}] {}\n{}",
                row.line,
                s.exercise,
                s.part,
                s.student,
                s.answer,
                render(&s.answer, &outcome)
            );
            let _ = writeln!(out, "{} {} [{}]", s.exercise, s.part, s.student);
            out.push_str(&render(&s.answer, &outcome));
        }
        insta::assert_snapshot!(out);
    });
}
