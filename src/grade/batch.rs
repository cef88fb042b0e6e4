//! Grading a class: every submitted row gets a graded row (an unreadable
//! line, an unknown exercise or part, an empty answer included, each with
//! its reason and score 0), and every part a student left out gets a row
//! too. Work is parallel (rayon) and identical answers to the same part
//! are read and compiled once; the order of the result is fixed (student,
//! exercise, part, line), so the same input gives the same report.

use super::prepare::{PreparedExercise, Reference};
use super::submission::Row;
use super::variant::Class;
use crate::check::function::PreparedAnswer;
use crate::check::{Feedback, FeedbackPolicy, Outcome};
use crate::syntax::ParseError;
use rayon::prelude::*;
use std::collections::{BTreeMap, BTreeSet, HashMap, HashSet};

/// What happened to a row.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// The answer was checked.
    Graded,
    /// The student submitted nothing for this part.
    Missing,
    /// The row could not be graded (unreadable, unknown exercise or part).
    Error,
}

/// One row of the report.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Graded {
    /// The submissions line, for submitted rows.
    pub line: Option<usize>,
    /// Who.
    pub student: String,
    /// Which exercise.
    pub exercise: String,
    /// Which part.
    pub part: String,
    /// The answer as submitted.
    pub answer: Option<String>,
    /// Score 0..1.
    pub score: f64,
    /// Points earned (score × the part's points).
    pub points: f64,
    /// Points the part is worth (0 when the part is unknown).
    pub max_points: f64,
    /// Whether the answer is right.
    pub correct: bool,
    /// Feedback, as typed values (the report writes them under `policy`).
    pub feedback: Vec<Feedback>,
    /// How much of the feedback the student sees.
    pub policy: FeedbackPolicy,
    /// How the answer was read.
    pub interpreted: Option<String>,
    /// What happened.
    pub status: Status,
    /// The student's own values, for an exercise with a `[draw]`: (name, exact
    /// value) in the file's order.
    pub draw: Option<Vec<(String, String)>>,
}

fn error_row(
    line: Option<usize>,
    student: &str,
    exercise: &str,
    part: &str,
    answer: Option<&str>,
    reason: String,
) -> Graded {
    Graded {
        line,
        student: student.to_string(),
        exercise: exercise.to_string(),
        part: part.to_string(),
        answer: answer.map(str::to_string),
        score: 0.0,
        points: 0.0,
        max_points: 0.0,
        correct: false,
        feedback: vec![Feedback::RowError { reason }],
        policy: FeedbackPolicy::default(),
        interpreted: None,
        status: Status::Error,
        draw: None,
    }
}

/// Exercise, part, slot (the student's draw of the names the part reads; 0
/// without a draw) and answer: what a cached reading depends on.
type AnswerKey<'a> = (usize, usize, usize, &'a str);

/// Grades `rows` against `exercises`. `progress` is called with the number
/// of rows done so far (from worker threads).
pub fn grade(
    exercises: &[PreparedExercise],
    rows: &[Row],
    progress: &(dyn Fn(usize) + Sync),
) -> Vec<Graded> {
    let index: BTreeMap<&str, usize> = exercises
        .iter()
        .enumerate()
        .map(|(i, e)| (e.id.as_str(), i))
        .collect();
    let locate = |exercise: &str, part: &str| -> Result<(usize, usize), String> {
        let Some(&e) = index.get(exercise) else {
            let known: Vec<&str> = index.keys().copied().collect();
            return Err(format!(
                "unknown exercise `{exercise}`; the exercises are {}",
                known.join(", ")
            ));
        };
        match exercises[e].parts.iter().position(|p| p.id == part) {
            Some(p) => Ok((e, p)),
            None => {
                let known: Vec<&str> = exercises[e].parts.iter().map(|p| p.id.as_str()).collect();
                Err(format!(
                    "unknown part `{part}` of exercise `{exercise}`; its parts are {}",
                    known.join(", ")
                ))
            }
        }
    };

    // Every student's own draw of the exercises that have one, with the
    // references prepared once per distinct draw of what each part reads.
    let mut named: Vec<&str> = rows
        .iter()
        .filter_map(|r| match &r.content {
            Ok(s) => Some(s.student.as_str()),
            Err(bad) => bad.student.as_deref(),
        })
        .filter(|s| !s.is_empty())
        .collect();
    named.sort_unstable();
    named.dedup();
    let class = Class::new(exercises, &named);

    // Distinct answers, read and compiled (function parts) or fully checked
    // (the other kinds, whose verdict does not depend on the student) once
    // per draw.
    let mut keys: Vec<AnswerKey> = rows
        .iter()
        .filter_map(|r| r.content.as_ref().ok())
        .filter_map(|s| {
            let (e, p) = locate(&s.exercise, &s.part).ok()?;
            let (_, slot) = class.part(e, p, &s.student).ok()?;
            Some((e, p, slot, s.answer.as_str()))
        })
        .collect();
    keys.sort_unstable();
    keys.dedup();
    enum Cached {
        Function(Result<PreparedAnswer, ParseError>),
        Done(Outcome),
    }
    let cache: HashMap<AnswerKey, Cached> = keys
        .par_iter()
        .filter_map(|&(e, p, slot, answer)| {
            let part = class.slot(e, p, slot)?;
            let cached = match &part.reference {
                Reference::Function(f) if !answer.trim().is_empty() => {
                    Cached::Function(f.read(answer))
                }
                _ => Cached::Done(part.check(&exercises[e].id, "", answer)),
            };
            Some(((e, p, slot, answer), cached))
        })
        .collect();

    let done = std::sync::atomic::AtomicUsize::new(0);
    let mut graded: Vec<(Option<(usize, usize)>, Graded)> = rows
        .par_iter()
        .map(|row| {
            let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            if n % 1024 == 0 {
                progress(n);
            }
            let line = Some(row.line);
            let submission = match &row.content {
                Ok(s) => s,
                Err(bad) => {
                    let student = bad.student.clone().unwrap_or_default();
                    let exercise = bad.exercise.clone().unwrap_or_default();
                    let part = bad.part.clone().unwrap_or_default();
                    let position = locate(&exercise, &part).ok();
                    return (
                        position,
                        error_row(line, &student, &exercise, &part, None, bad.reason.clone()),
                    );
                }
            };
            let (e, p) = match locate(&submission.exercise, &submission.part) {
                Ok(found) => found,
                Err(reason) => {
                    return (
                        None,
                        error_row(
                            line,
                            &submission.student,
                            &submission.exercise,
                            &submission.part,
                            Some(&submission.answer),
                            reason,
                        ),
                    )
                }
            };
            let (part, slot) = match class.part(e, p, &submission.student) {
                Ok(found) => found,
                Err(reason) => {
                    return (
                        Some((e, p)),
                        error_row(
                            line,
                            &submission.student,
                            &submission.exercise,
                            &submission.part,
                            Some(&submission.answer),
                            reason,
                        ),
                    )
                }
            };
            let drawn = class.drawn(e, &submission.student);
            let mut outcome = match cache.get(&(e, p, slot, submission.answer.as_str())) {
                Some(Cached::Function(Ok(prepared))) => match &part.reference {
                    Reference::Function(f) => {
                        f.check(prepared, &[&exercises[e].id, &part.id, &submission.student])
                    }
                    _ => Outcome::empty(),
                },
                Some(Cached::Function(Err(error))) => Outcome::unparsed(&submission.answer, error),
                Some(Cached::Done(outcome)) => outcome.clone(),
                None => part.check(&exercises[e].id, &submission.student, &submission.answer),
            };
            if let Some(values) = drawn {
                outcome.feedback.push(Feedback::DrawnValues {
                    values: values.to_vec(),
                });
            }
            let status = Status::Graded;
            (
                Some((e, p)),
                Graded {
                    line,
                    student: submission.student.clone(),
                    exercise: submission.exercise.clone(),
                    part: submission.part.clone(),
                    answer: Some(submission.answer.clone()),
                    score: outcome.score,
                    points: outcome.score * part.points,
                    max_points: part.points,
                    correct: outcome.correct,
                    feedback: outcome.feedback,
                    policy: part.policy,
                    interpreted: outcome.interpreted,
                    status,
                    draw: drawn.map(<[_]>::to_vec),
                },
            )
        })
        .collect();
    progress(rows.len());

    // Parts each student left out. (Borrowed keys and a separate vector of
    // missing rows: this runs once per student and part, and cloning names
    // for every lookup showed up in the benchmark.)
    let students: BTreeSet<&str> = graded
        .iter()
        .map(|(_, g)| g.student.as_str())
        .filter(|s| !s.is_empty())
        .collect();
    let answered: HashSet<(&str, usize, usize)> = graded
        .iter()
        .filter_map(|(pos, g)| pos.map(|(e, p)| (g.student.as_str(), e, p)))
        .collect();
    let mut missing = Vec::new();
    for &student in &students {
        for (e, exercise) in exercises.iter().enumerate() {
            for (p, part) in exercise.parts.iter().enumerate() {
                if !answered.contains(&(student, e, p)) {
                    missing.push((
                        Some((e, p)),
                        Graded {
                            line: None,
                            student: student.to_string(),
                            exercise: exercise.id.clone(),
                            part: part.id.clone(),
                            answer: None,
                            score: 0.0,
                            points: 0.0,
                            max_points: part.points,
                            correct: false,
                            feedback: vec![Feedback::NotSubmitted],
                            policy: part.policy,
                            interpreted: None,
                            status: Status::Missing,
                            draw: class.drawn(e, student).map(<[_]>::to_vec),
                        },
                    ));
                }
            }
        }
    }
    drop(answered);
    drop(students);
    graded.extend(missing);
    // The fixed order: named students first, by name, then exercise and part
    // in file order, then line. The key borrows, so sorting clones nothing.
    graded.par_sort_by(|(pa, a), (pb, b)| order_key(pa, a).cmp(&order_key(pb, b)));
    graded.into_iter().map(|(_, g)| g).collect()
}

/// The report's order: named students first, by name, then exercise and
/// part in file order, then line.
fn order_key<'a>(
    pos: &Option<(usize, usize)>,
    g: &'a Graded,
) -> (bool, &'a str, (usize, usize), usize) {
    (
        g.student.is_empty(),
        g.student.as_str(),
        pos.unwrap_or((usize::MAX, usize::MAX)),
        g.line.unwrap_or(usize::MAX),
    )
}
