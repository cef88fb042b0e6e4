//! Reports of a graded class, written as the rows come ([`ReportWriter`]):
//!
//! - [`Format::Csv`]: one row per graded row, then a `TOTAL` row per student
//!   ([`csv`] documents the columns);
//! - [`Format::Json`]: the rows, the totals and a class summary ([`json`]);
//! - [`Format::Gradebook`]: one row per student, a column per exercise and a
//!   total, for Canvas and Moodle ([`gradebook`]);
//! - [`Format::Gradescope`]: `results.json` for one student ([`gradescope`]).
//!
//! Every row and total carries points earned (`score`) and points possible
//! (`max_score`), and their quotient (`fraction`). A student's total counts
//! each part once, over the exercises graded: at its one row of status
//! `graded` (the plan marks the others `replaced` or `not_counted`, see
//! [`crate::grade::batch::Attempts`]), or, when several are graded
//! ([`crate::grade::batch::Attempts::Best`]), at the best of them.
//!
//! Renderers return text; the caller writes it. Nothing here does IO.

pub mod csv;
pub mod gradebook;
pub mod gradescope;
pub mod json;

use super::batch::{Graded, Plan, Status};
use crate::syntax::diagnostic::{abbreviate, ECHO_LIMIT, FEEDBACK_LIMIT};
use std::collections::{BTreeMap, HashMap};

pub use gradescope::GradescopeStyle;

/// A student's total.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Total {
    /// Who.
    pub student: String,
    /// Points earned.
    pub score: f64,
    /// Points possible.
    pub max_score: f64,
    /// `score / max_score` (0 when nothing can be earned).
    pub fraction: f64,
    /// Points earned per graded exercise, in file order (the gradebook's
    /// columns).
    #[serde(skip)]
    pub exercises: Vec<f64>,
}

/// How one part went across the class.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct PartSummary {
    /// The exercise.
    pub exercise: String,
    /// The part.
    pub part: String,
    /// Rows graded for it.
    pub submitted: usize,
    /// Of which right.
    pub correct: usize,
    /// `correct / submitted` (0 when nothing was submitted).
    pub success_rate: f64,
    /// The five most common wrong answers (as read), most common first.
    pub common_wrong_answers: Vec<WrongAnswer>,
    /// How often each kind of mistake was diagnosed (`damping_ignored`).
    pub mistakes: BTreeMap<&'static str, usize>,
}

/// A wrong answer and how many gave it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct WrongAnswer {
    /// The answer as read (or as typed, when it did not parse).
    pub answer: String,
    /// How many rows gave it.
    pub count: usize,
}

/// What a class's rows add up to.
#[derive(Clone, Debug, PartialEq)]
pub struct Tallied {
    /// One per named student, in student order.
    pub totals: Vec<Total>,
    /// One per part of the graded exercises (empty unless asked for).
    pub parts: Vec<PartSummary>,
    /// The mean of the students' fractions.
    pub mean: f64,
}

/// The best points earned per (exercise, part).
type BestScores = HashMap<(usize, usize), f64>;

#[derive(Default)]
struct PartCount {
    submitted: usize,
    correct: usize,
    wrong: HashMap<String, usize>,
    mistakes: BTreeMap<&'static str, usize>,
}

/// Adds up rows as they come, in report order: totals per student (whose
/// rows arrive together) and, when asked, the per-part summary.
pub struct Tally {
    possible: f64,
    /// Exercise index → gradebook column.
    column: Vec<Option<usize>>,
    columns: usize,
    /// Flat index of each graded part, and its names.
    part_index: HashMap<(usize, usize), usize>,
    part_names: Vec<(String, String)>,
    /// The student whose rows are arriving, and their best score per part.
    current: Option<(String, BestScores)>,
    totals: Vec<Total>,
    parts: Option<Vec<PartCount>>,
}

impl Tally {
    /// A tally for `plan`'s class; `summary` also counts answers per part.
    pub fn new(plan: &Plan, summary: bool) -> Tally {
        let mut column = vec![None; plan.exercises().len()];
        let mut part_index = HashMap::new();
        let mut part_names = Vec::new();
        let mut columns = 0;
        for (e, exercise) in plan.graded_exercises() {
            column[e] = Some(columns);
            columns += 1;
            for (p, part) in exercise.parts.iter().enumerate() {
                part_index.insert((e, p), part_names.len());
                part_names.push((exercise.id.clone(), part.id.clone()));
            }
        }
        let parts = summary.then(|| {
            std::iter::repeat_with(PartCount::default)
                .take(part_names.len())
                .collect()
        });
        Tally {
            possible: plan.possible(),
            column,
            columns,
            part_index,
            part_names,
            current: None,
            totals: Vec::new(),
            parts,
        }
    }

    /// Counts `rows`, which follow the rows counted before in report order.
    pub fn add(&mut self, rows: &[Graded]) {
        for r in rows {
            if r.student.is_empty() {
                self.close_student();
            } else if self.current.as_ref().is_none_or(|(s, _)| *s != r.student) {
                self.close_student();
                self.current = Some((r.student.clone(), HashMap::new()));
            }
            let Some(at) = r.position.filter(|&(e, _)| self.column[e].is_some()) else {
                continue;
            };
            if r.status != Status::Graded {
                continue;
            }
            if let Some((_, best)) = &mut self.current {
                let entry = best.entry(at).or_insert(0.0);
                *entry = entry.max(r.score);
            }
            let (Some(parts), Some(&flat)) = (&mut self.parts, self.part_index.get(&at)) else {
                continue;
            };
            let count = &mut parts[flat];
            count.submitted += 1;
            for f in &r.feedback {
                if let crate::check::Feedback::Mistake { mistake, .. } = f {
                    *count.mistakes.entry(mistake.kind()).or_default() += 1;
                }
            }
            if r.correct {
                count.correct += 1;
            } else {
                let key = r
                    .interpreted
                    .clone()
                    .or_else(|| {
                        r.answer
                            .as_deref()
                            .map(|a| abbreviate(a, ECHO_LIMIT).into_owned())
                    })
                    .unwrap_or_default();
                *count.wrong.entry(key).or_default() += 1;
            }
        }
    }

    fn close_student(&mut self) {
        let Some((student, best)) = self.current.take() else {
            return;
        };
        let mut exercises = vec![0.0; self.columns];
        for (&(e, _), &points) in &best {
            if let Some(c) = self.column[e] {
                exercises[c] += points;
            }
        }
        // Summed in column order, so the total is the same whatever order
        // the parts were seen in.
        let score: f64 = exercises.iter().sum();
        self.totals.push(Total {
            student,
            score,
            max_score: self.possible,
            fraction: if self.possible > 0.0 {
                score / self.possible
            } else {
                0.0
            },
            exercises,
        });
    }

    /// The totals (and the summary, if asked for).
    pub fn finish(mut self) -> Tallied {
        self.close_student();
        let mean = if self.totals.is_empty() {
            0.0
        } else {
            self.totals.iter().map(|t| t.fraction).sum::<f64>() / self.totals.len() as f64
        };
        let parts = match self.parts {
            None => Vec::new(),
            Some(counts) => counts
                .into_iter()
                .zip(self.part_names)
                .map(|(count, (exercise, part))| {
                    let mut common: Vec<(String, usize)> = count.wrong.into_iter().collect();
                    common.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
                    common.truncate(5);
                    PartSummary {
                        exercise,
                        part,
                        submitted: count.submitted,
                        correct: count.correct,
                        success_rate: if count.submitted == 0 {
                            0.0
                        } else {
                            count.correct as f64 / count.submitted as f64
                        },
                        common_wrong_answers: common
                            .into_iter()
                            .map(|(answer, count)| WrongAnswer { answer, count })
                            .collect(),
                        mistakes: count.mistakes,
                    }
                })
                .collect(),
        };
        Tallied {
            totals: self.totals,
            parts,
            mean,
        }
    }
}

/// The report formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// One row per graded row, then a `TOTAL` row per student.
    Csv,
    /// Rows, totals and a class summary.
    Json,
    /// One row per student, a column per exercise and a total.
    Gradebook,
    /// Gradescope's `results.json` for one student.
    Gradescope,
}

/// Writes a report as rows arrive: [`start`](ReportWriter::start), then
/// [`rows`](ReportWriter::rows) for each chunk from [`Plan::grade`], then
/// [`finish`](ReportWriter::finish). Each returns the text to write next.
pub struct ReportWriter {
    format: Format,
    tally: Tally,
    rows_written: usize,
    /// Gradescope lists every row inside one JSON object, written at the
    /// end; one student's rows are few.
    kept: Vec<Graded>,
    graded_ids: Vec<String>,
    style: GradescopeStyle,
    notes: Vec<String>,
    warnings: Vec<String>,
}

impl ReportWriter {
    /// A writer for `plan`. Fails for the Gradescope format when the plan
    /// has more than one student.
    pub fn new(
        format: Format,
        plan: &Plan,
        style: GradescopeStyle,
    ) -> Result<ReportWriter, String> {
        if format == Format::Gradescope && plan.students() > 1 {
            return Err(format!(
                "the gradescope format is for one student's submission; these submissions name {} students",
                plan.students()
            ));
        }
        Ok(ReportWriter {
            format,
            tally: Tally::new(plan, format == Format::Json),
            rows_written: 0,
            kept: Vec::new(),
            graded_ids: plan.graded_exercises().map(|(_, e)| e.id.clone()).collect(),
            style,
            notes: Vec::new(),
            warnings: Vec::new(),
        })
    }

    /// A note about the submission as a whole (its file could not be
    /// read, say), shown to the student in Gradescope's overall output.
    /// The other formats have no place for it; the command reports it.
    pub fn note(&mut self, text: &str) {
        self.notes.push(text.to_string());
    }

    /// A warning about the file as a whole for whoever grades it (columns
    /// that were not read, say): in the JSON report's `warnings`, written
    /// after `summary` and only when there is one, so a report without
    /// warnings reads as before. The other formats have no place for it.
    /// `oscillate grade` writes its warnings on standard error and gives
    /// them here too; `oscillate serve`, which has no standard error to give
    /// its client, gives the same ones here.
    pub fn warn(&mut self, text: &str) {
        self.warnings.push(text.to_string());
    }

    /// The text before the first row.
    pub fn start(&self) -> String {
        match self.format {
            Format::Csv => csv::header(),
            Format::Json => json::start(),
            Format::Gradebook | Format::Gradescope => String::new(),
        }
    }

    /// The text for a chunk of rows.
    pub fn rows(&mut self, rows: Vec<Graded>) -> String {
        self.tally.add(&rows);
        // Rendered in parallel pieces (rendering a row's feedback is about
        // as much work as checking it), joined in order.
        let first = self.rows_written == 0;
        let text = match self.format {
            Format::Csv => in_pieces(&rows, |piece, _| csv::rows(piece)),
            Format::Json => in_pieces(&rows, |piece, i| json::rows(piece, first && i == 0)),
            Format::Gradebook => String::new(),
            Format::Gradescope => {
                self.kept.extend(rows.iter().cloned());
                String::new()
            }
        };
        self.rows_written += rows.len();
        text
    }

    /// The text after the last row, and what the rows add up to.
    pub fn finish(self) -> (String, Tallied) {
        let tallied = self.tally.finish();
        let text = match self.format {
            Format::Csv => csv::totals(&tallied.totals),
            Format::Json => json::end(&tallied, &self.warnings),
            Format::Gradebook => gradebook::table(&self.graded_ids, &tallied.totals),
            Format::Gradescope => {
                gradescope::results(&self.kept, &tallied, &self.style, &self.notes)
            }
        };
        (text, tallied)
    }
}

/// `render` applied to consecutive pieces of `rows` in parallel (with each
/// piece's index), the texts joined in order.
fn in_pieces(rows: &[Graded], render: impl Fn(&[Graded], usize) -> String + Sync) -> String {
    use rayon::prelude::*;
    const PIECE: usize = 512;
    let texts: Vec<String> = rows
        .par_chunks(PIECE)
        .enumerate()
        .map(|(i, piece)| render(piece, i))
        .collect();
    texts.concat()
}

/// The feedback of a row as the student reads it: rendered under the row's
/// policy (so the reference's values appear only under `full`), each line
/// cut to [`FEEDBACK_LIMIT`] characters.
pub fn feedback_lines(r: &Graded) -> Vec<String> {
    crate::render::prose::feedback::lines(&r.feedback, r.correct, r.policy)
        .iter()
        .map(|m| {
            let line = crate::render::text::markup(m);
            match abbreviate(&line, FEEDBACK_LIMIT) {
                std::borrow::Cow::Borrowed(_) => line,
                std::borrow::Cow::Owned(cut) => cut,
            }
        })
        .collect()
}

/// The feedback of a row after how the answer was read (always echoed, so
/// a student sees the answer as the checker saw it), joined by `separator`.
pub fn feedback_text(r: &Graded, separator: &str) -> String {
    noted_feedback_text(r, separator, None)
}

/// [`feedback_text`] with `note` put first among the feedback, after how
/// the answer was read (where a replaced row's note is).
pub fn noted_feedback_text(r: &Graded, separator: &str, note: Option<String>) -> String {
    let mut parts: Vec<String> = Vec::new();
    if let Some(read) = &r.interpreted {
        parts.push(format!("read as {read}"));
    }
    parts.extend(note);
    parts.extend(feedback_lines(r));
    parts.join(separator)
}

/// The kinds of mistake diagnosed in a row (`damping_ignored`), unless its
/// policy is `verdict`, which says only right or wrong.
pub fn mistakes(r: &Graded) -> Vec<&'static str> {
    if r.policy == crate::check::FeedbackPolicy::Verdict {
        return Vec::new();
    }
    r.feedback
        .iter()
        .filter_map(|f| match f {
            crate::check::Feedback::Mistake { mistake, .. } => Some(mistake.kind()),
            _ => None,
        })
        .collect()
}

/// A number as reports print it: rounded to 6 decimals, shortest form.
pub fn number(v: f64) -> String {
    let rounded = (v * 1e6).round() / 1e6;
    crate::symbolic::print::float(rounded)
}

/// A whole report of `rows` (already graded, in report order) in `format`,
/// with the totals over `plan`'s graded exercises: for small classes and
/// tests. Large classes stream through [`ReportWriter`].
pub fn render(format: Format, plan: &Plan, rows: Vec<Graded>) -> Result<String, String> {
    let mut writer = ReportWriter::new(format, plan, GradescopeStyle::default())?;
    let mut text = writer.start();
    text.push_str(&writer.rows(rows));
    text.push_str(&writer.finish().0);
    Ok(text)
}
