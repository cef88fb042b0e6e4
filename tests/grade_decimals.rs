//! A class of distinct calculator-decimal answers (tests/support/decimal_class.rs,
//! the class the `grade` bench times at 100,000 rows), graded and reported:
//! the CSV report (every part under the `full` policy) is pinned by a snapshot taken with the grader as it was
//! before the fast paths for such answers (issue 11), so every verdict, score,
//! `read as` echo and feedback value of the faster grader is the old one.

#[path = "support/decimal_class.rs"]
mod decimal_class;

use oscillate::check::FeedbackPolicy;
use oscillate::grade::batch::{Assignment, Class};
use oscillate::grade::report::{Format, GradescopeStyle, ReportWriter};
use oscillate::grade::submission::{rows, ReadOptions, SubmissionFormat};
use std::ops::ControlFlow;

/// The report of `csv`, in `format`, with every part under the `full`
/// policy (so the feedback shows the values compared).
fn report(csv: &str, format: Format) -> String {
    let mut exercises = super::feedback::prepared();
    for part in exercises.iter_mut().flat_map(|e| e.parts.iter_mut()) {
        part.policy = FeedbackPolicy::Full;
    }
    let mut class = Class::new(&exercises);
    let lines = csv.lines().map(str::to_string);
    for row in rows(lines, SubmissionFormat::Csv, &ReadOptions::default()).expect("header") {
        class.push(row);
    }
    let plan = class.plan(&Assignment::Appearing).expect("plan");
    let mut writer = ReportWriter::new(format, &plan, GradescopeStyle::default()).expect("writer");
    let mut out = writer.start();
    plan.grade(&|_| {}, &mut |chunk| {
        out.push_str(&writer.rows(chunk));
        ControlFlow::Continue(())
    });
    out.push_str(&writer.finish().0);
    out
}

/// 60 students, every function part: about a thousand distinct answers.
fn corpus() -> String {
    let exercises = super::feedback::prepared();
    let (csv, distinct) = decimal_class::class(&exercises, 1000, 11);
    // Nearly every row is a text of its own (integer-only answers such as
    // `10*cos(t)` repeat).
    let rows = csv.lines().count() - 1;
    assert!(distinct * 10 > rows * 8, "{distinct} distinct of {rows}");
    csv
}

#[test]
fn decimal_class_report_is_unchanged() {
    insta::assert_snapshot!("decimal_class_csv", report(&corpus(), Format::Csv));
}

/// The kinds of mistake an outcome names.
fn mistakes(outcome: &oscillate::check::Outcome) -> Vec<&'static str> {
    outcome
        .feedback
        .iter()
        .filter_map(|f| match f {
            oscillate::check::Feedback::Mistake { mistake, .. } => Some(mistake.kind()),
            _ => None,
        })
        .collect()
}

#[test]
fn typed_decimals_keep_the_corpus_verdicts() {
    // The class's promise: writing the numbers as nudged 12-digit decimals
    // changes no verdict and no diagnosis, so the class is as right and as
    // wrong as the corpus.
    let exercises = super::feedback::prepared();
    let mut rng = decimal_class::Rng(5);
    for t in decimal_class::templates(&exercises) {
        let part = exercises
            .iter()
            .filter(|e| e.id == t.exercise)
            .flat_map(|e| &e.parts)
            .find(|p| p.id == t.part)
            .expect("a corpus part");
        let original = part.check(&t.exercise, "s1", &t.answer);
        for _ in 0..3 {
            let typed = decimal_class::typed(&t, &mut rng);
            let outcome = part.check(&t.exercise, "s1", &typed);
            let case = format!(
                "{} {} {}: {} as {typed}",
                t.exercise, t.part, t.case, t.answer
            );
            assert_eq!(outcome.correct, original.correct, "{case}");
            assert_eq!(outcome.correct, t.right(), "{case}");
            assert_eq!(mistakes(&outcome), mistakes(&original), "{case}");
        }
    }
}

#[test]
fn a_verdict_does_not_depend_on_which_answer_of_its_shape_came_first() {
    // Answers that differ only in their numbers share one compiled template
    // per part; checking them in two orders, each on freshly prepared
    // parts, gives the same outcomes, and the same work is charged to each
    // answer whether its template was derived for it or found ready.
    let mut rng = decimal_class::Rng(9);
    let fresh = super::feedback::prepared;
    let (forward, backward) = (fresh(), fresh());
    let templates = decimal_class::templates(&forward);
    let typed: Vec<(String, String, String)> = templates
        .iter()
        .flat_map(|t| {
            let mut versions = Vec::new();
            for _ in 0..3 {
                versions.push((
                    t.exercise.clone(),
                    t.part.clone(),
                    decimal_class::typed(t, &mut rng),
                ));
            }
            versions
        })
        .collect();
    assert!(typed.len() > 100);
    let check = |exercises: &[oscillate::grade::prepare::PreparedExercise],
                 (e, p, answer): &(String, String, String)| {
        let part = exercises
            .iter()
            .filter(|x| &x.id == e)
            .flat_map(|x| &x.parts)
            .find(|x| &x.id == p)
            .expect("a corpus part");
        let used = match &part.reference {
            oscillate::grade::prepare::Reference::Function(f) => {
                let budget = oscillate::symbolic::budget::Budget::answer();
                let _ = f.read_within(answer, &budget);
                budget.used()
            }
            _ => 0,
        };
        (format!("{:?}", part.check(e, "s1", answer)), used)
    };
    let one_way: Vec<_> = typed.iter().map(|x| check(&forward, x)).collect();
    let mut other_way: Vec<_> = typed.iter().rev().map(|x| check(&backward, x)).collect();
    other_way.reverse();
    assert_eq!(one_way.len(), other_way.len());
    for ((a, b), x) in one_way.iter().zip(&other_way).zip(&typed) {
        assert_eq!(a, b, "{x:?}");
    }
}

#[test]
fn grading_stops_when_told_and_hands_on_nothing_after() {
    // The server's time limit for an upload: once the flag is set, no answer
    // is read any more and no further chunk is handed on. 20,000 rows make
    // several chunks (8,192 report rows each).
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::Arc;
    let exercises = super::feedback::prepared();
    let (csv, _) = decimal_class::class(&exercises, 20_000, 5);
    let graded = |stop_after: Option<usize>| -> (usize, usize) {
        let mut class = Class::new(&exercises);
        let lines = csv.lines().map(str::to_string);
        for row in rows(lines, SubmissionFormat::Csv, &ReadOptions::default()).expect("header") {
            class.push(row);
        }
        let stop = Arc::new(AtomicBool::new(false));
        let plan = class
            .plan(&Assignment::Appearing)
            .expect("plan")
            .stopping_when(Arc::clone(&stop));
        let (mut chunks, mut rows_seen) = (0, 0);
        plan.grade(&|_| {}, &mut |chunk| {
            chunks += 1;
            rows_seen += chunk.len();
            if stop_after == Some(chunks) {
                stop.store(true, Ordering::Relaxed);
            }
            ControlFlow::Continue(())
        });
        (chunks, rows_seen)
    };
    let (all_chunks, all_rows) = graded(None);
    assert!(all_chunks >= 3, "{all_chunks} chunks");
    let (chunks, rows_seen) = graded(Some(1));
    // The chunk checked while the first was written is dropped too.
    assert_eq!(chunks, 1);
    assert!(rows_seen < all_rows);
}
