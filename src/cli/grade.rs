//! `oscillate grade`: a class's answers in, scores and feedback out.
//!
//! The submissions are read line by line into the library's compact
//! [`Class`], graded a chunk at a time and written as they are graded, so
//! memory stays near the size of the submissions file whatever the size of
//! the report.

use super::files::{
    builtin_set_of, exercise_files, load_prepared, refuse_inputs, Destination, Lines, OutFile,
};
use super::output::{ExitCode, Output};
use oscillate::grade::batch::{Assignment, Attempts, Class};
use oscillate::grade::prepare::PreparedExercise;
use oscillate::grade::report::{self, GradescopeStyle, ReportWriter};
use oscillate::grade::submission::{self, detect_format, ExerciseParts, ReadOptions};
use std::io::{IsTerminal, Write};
use std::ops::ControlFlow;
use std::path::PathBuf;

/// Report formats.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReportFormat {
    /// One row per graded row, then a TOTAL row per student.
    Csv,
    /// Rows, totals and a class summary.
    Json,
    /// One row per student, a column per exercise and a total (Canvas, Moodle).
    Gradebook,
    /// Gradescope's results.json for one student's submission.
    Gradescope,
}

impl ReportFormat {
    fn library(self) -> report::Format {
        match self {
            ReportFormat::Csv => report::Format::Csv,
            ReportFormat::Json => report::Format::Json,
            ReportFormat::Gradebook => report::Format::Gradebook,
            ReportFormat::Gradescope => report::Format::Gradescope,
        }
    }
}

/// Arguments of `oscillate grade`.
#[derive(clap::Args, Debug)]
#[command(after_help = GRADE_HELP)]
pub struct GradeArgs {
    /// Exercise files or directories of them (default: the section's
    /// exercises built into the program).
    #[arg(long, num_args = 1.., value_name = "PATH")]
    exercises: Vec<PathBuf>,
    /// The submissions file (CSV or JSON Lines); `-` reads them from standard
    /// input. A CSV file may have a row per student and a column per part (a
    /// form's export: `Timestamp,Email Address,p3.c0: question,…`): see below.
    #[arg(long, value_name = "FILE")]
    submissions: PathBuf,
    /// Where to write the report: a file (replaced atomically), `-` or
    /// nothing for standard output. Never an input of the run.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Report format.
    #[arg(long, value_enum, default_value_t = ReportFormat::Csv)]
    format: ReportFormat,
    /// The exercises assigned: only these are graded and counted, and only
    /// their parts get "no answer" rows (default: the exercises the
    /// submissions name; with --format gradescope, every exercise loaded).
    #[arg(long, num_args = 1.., value_name = "ID")]
    assignment: Vec<String>,
    /// One student's submission: every row is NAME's, and the file needs no
    /// `student` column (a Gradescope upload). A file whose student column
    /// names several students is a class's and is refused (a warning when
    /// it names one other student).
    #[arg(long, value_name = "NAME", conflicts_with = "gradescope_metadata")]
    student: Option<String>,
    /// Gradescope's submission_metadata.json: the submission is its first
    /// user's, named by --student-field, as --student NAME would name it (so
    /// that each student is graded against their own numbers).
    #[arg(long, value_name = "FILE")]
    gradescope_metadata: Option<PathBuf>,
    /// Which field of the metadata's user names the student: email, sid,
    /// name or id (the ids of the roster the sheets were made from).
    #[arg(
        long,
        value_name = "FIELD",
        default_value = "email",
        requires = "gradescope_metadata"
    )]
    student_field: String,
    /// The feedback policy for this run, overriding the exercise files':
    /// verdict (right or wrong only), hint (the mistake named, without the
    /// reference's values) or full (with them, for after the due date).
    #[arg(long, value_parser = super::check::parse_policy, value_name = "POLICY")]
    feedback: Option<oscillate::check::FeedbackPolicy>,
    /// The course seed for exercises with a `[draw]`, instead of the files'
    /// own `seed`: each student is graded against the numbers this seed
    /// gives them.
    #[arg(long, value_name = "SEED")]
    seed: Option<String>,
    /// Which answer counts when a student answers one part on several rows:
    /// last (by line, among the answers that can be read; the earlier rows
    /// are reported with status replaced, later unreadable ones with
    /// not_counted) or best (the highest score, which pays for listing
    /// guesses).
    #[arg(long, value_enum, default_value_t = AttemptsArg::Last, value_name = "WHICH")]
    attempts: AttemptsArg,
}

/// `--attempts`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum AttemptsArg {
    /// The last answer in the file that can be read.
    Last,
    /// The best-scored answer.
    Best,
}

const GRADE_HELP: &str = "\
Submissions: CSV with header student,exercise,part,answer (RFC 4180 quoting; other columns ignored; a header with semicolons or tabs and no comma makes them the separator), or JSON Lines with those keys (chosen by the file name's extension, .csv or .jsonl, else by content; a .jsonl file whose first line is a CSV header is refused, to be renamed .csv). A JSON line nested more than 128 levels deep is an error row under the student, exercise and part its top-level keys name. A quoted field may span lines only when the record it makes is well formed; otherwise its line is an error row and reading resumes on the next line. Files are UTF-8, or UTF-16 after its byte-order mark (Excel's Unicode Text); a line that is not UTF-8 is read as Windows-1252 (Excel's CSV), with a warning.

A row per student (Google Forms, Microsoft Forms, a quiz export): a CSV header with a student column (student, email, Email Address, sid, …; or --student) and no exercise, part or answer column is read with a column per part, each column whose header names a loaded exercise's part by its ids (p3.c0, p3/c0, p3:c0 or p3 c0, any case), ending there or followed by the question (p3.c0: The motion for c = 0). Each row is graded as the rows student,exercise,part,answer of its part columns, with the row's line; an empty cell is an empty answer. Other columns (Timestamp, Score) are not read and are listed in a warning; a column naming an exercise but none of its parts (p3.z), or two columns naming one part, are refused.

Every submitted row gets a report row; an unreadable line, an unknown exercise or part, or an empty answer gets score 0 and its reason; every part of a graded exercise a student left out gets a row too.

CSV columns: student, exercise, part, score (points earned), max_score (points possible), fraction (score / max_score), correct, status (graded, missing, error, replaced, not_counted), feedback (how the answer was read, then the feedback). Then a TOTAL row per student: the points earned and possible over the graded exercises.

A student who answers one part on several rows is counted once for it: at the last answer in the file that can be read (the earlier rows are checked and reported with status replaced and score 0; a later answer that cannot be read as mathematics, or an empty one, is no attempt and replaces nothing: it is reported with status not_counted and score 0, and an answer refused as too complex does count as an attempt), or with --attempts best at the best-scored one. Text cells that would start like a spreadsheet formula (= + - @ tab CR) are written with a leading ' so a spreadsheet shows them as text.

Gradebook columns: Student, ID, SIS User ID, SIS Login ID, Section (the Canvas layout; Student and SIS Login ID hold the student), one column of points earned per exercise, Total.

Feedback follows each part's policy (feedback = verdict, hint or full in the exercise file; default hint), or --feedback for the whole run; in Gradescope a test under full is visible only after the due date, and a replaced or not_counted row, an answer that is not the best under --attempts best, and an error row beside an answer to its part are tests worth 0 points (max_score 0), so in every mode the tests add up to the assignment.

The report is written atomically unless --out is a device or FIFO (written in place) or - (standard output).

Examples:
  oscillate grade --exercises exercises/ --submissions class.csv --out report.csv
  oscillate grade --submissions class.csv --assignment p3 p4 --format gradebook --out grades.csv
  oscillate grade --exercises exercises/p3.toml --submissions answers.csv --student ann --format gradescope";

/// Runs `oscillate grade`.
pub fn run(args: GradeArgs, out: &mut Output) -> ExitCode {
    match grade(args, out) {
        Ok(code) => code,
        Err(message) => {
            out.error(&message);
            ExitCode::BadInput
        }
    }
}

fn grade(mut args: GradeArgs, out: &mut Output) -> Result<ExitCode, String> {
    // `--student " ann "` is `ann`, as the same name in a submissions file or
    // a roster is: the same student, graded against the same draw.
    if let Some(path) = &args.gradescope_metadata {
        args.student = Some(gradescope_student(path, &args.student_field)?);
    }
    if let Some(name) = &mut args.student {
        *name = submission::trim_name(name).to_string();
        if name.is_empty() {
            return Err(
                "--student is empty: give the id of the student whose answers these are"
                    .to_string(),
            );
        }
    }
    let (_, mut prepared) = load_prepared(&args.exercises, args.seed.as_deref())?;
    if let Some(policy) = args.feedback {
        for part in prepared.iter_mut().flat_map(|e| e.parts.iter_mut()) {
            part.policy = policy;
        }
    }
    let destination = match &args.out {
        Some(path) => Destination::of(path),
        None => Destination::Stdout,
    };
    // Refused before anything is read or written, so the input is untouched.
    if let Destination::File(path) = &destination {
        let mut inputs = vec![args.submissions.clone()];
        inputs.extend(exercise_files(&args.exercises)?);
        refuse_inputs(path, &inputs, &format!("--out {}", path.display()))?;
    }

    let gradescope = args.format == ReportFormat::Gradescope;
    let mut class = Class::new(&prepared);
    if let Some(name) = &args.student {
        class.add_student(name);
    }
    // In Gradescope the submissions are the student's upload: a file that is
    // missing or unreadable is feedback for them (every part scores 0, with
    // the reason), not an error of the autograder.
    let problem = match read_class(&args, &mut class, out) {
        Ok(()) => None,
        Err(message) if gradescope => Some(message),
        Err(message) => return Err(message),
    };
    for warning in class_warnings(&class, &prepared) {
        out.warn(&warning);
    }
    for warning in unloaded_builtin_warnings(&class, args.exercises.is_empty()) {
        out.warn(&warning);
    }
    if gradescope && class.students() == 0 {
        // A blank upload without a name is still one student's submission.
        class.add_student("submission");
    }
    let assignment = if !args.assignment.is_empty() {
        Assignment::Exercises(args.assignment.clone())
    } else if gradescope {
        Assignment::Exercises(prepared.iter().map(|e| e.id.clone()).collect())
    } else {
        Assignment::Appearing
    };
    let plan = class.plan(&assignment)?.counting(match args.attempts {
        AttemptsArg::Last => Attempts::Last,
        AttemptsArg::Best => Attempts::Best,
    });
    let mut writer = ReportWriter::new(args.format.library(), &plan, GradescopeStyle::default())?;
    // The JSON report carries what was warned of, as `oscillate serve`'s
    // does (it has no standard error to give its client).
    for warning in out.warnings() {
        writer.warn(warning);
    }
    if let Some(message) = &problem {
        writer.note(&format!("Your submission could not be read: {message}"));
    }
    // Whose numbers a student's answers were checked against, where that
    // matters: a student who sees their sheet's numbers named can tell a
    // wrong answer from an autograder set up with other ids.
    if let (true, Some(name)) = (gradescope, &args.student) {
        if prepared.iter().any(|e| e.variants.is_some()) {
            writer.note(&format!(
                "Graded against the numbers of the version for {name}."
            ));
        }
    }

    let mut file = match &destination {
        Destination::File(path) => Some(OutFile::create(path)?),
        Destination::Stdout => None,
    };
    let bar = progress_bar(plan.submitted());
    let progress = |n: usize| {
        if let Some(b) = &bar {
            b.set_position(n as u64);
        }
    };
    let mut written = 0;
    let (tallied, failure) = {
        let mut sink = Sink {
            to: match &mut file {
                Some(f) => f,
                None => &mut *out,
            },
            failure: None,
        };
        let _ = sink.emit(&writer.start());
        if sink.failure.is_none() {
            plan.grade(&progress, &mut |rows| {
                written += rows.len();
                let text = writer.rows(rows);
                sink.emit(&text)
            });
        }
        let (text, tallied) = writer.finish();
        if sink.failure.is_none() {
            let _ = sink.emit(&text);
        }
        (tallied, sink.failure)
    };
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    match (file, failure) {
        // Dropping the unfinished file leaves the previous report as it was.
        (Some(_), Some(e)) => {
            let path = args.out.unwrap_or_default();
            return Err(format!("{}: cannot write: {e}", path.display()));
        }
        (Some(f), None) => f.commit()?,
        // Standard output failed: `Output::finish` reports it (a closed pipe
        // quietly), and nothing else is said.
        (None, Some(_)) => return Ok(ExitCode::Success),
        (None, None) => {}
    }
    out.note(&format!(
        "graded {written} rows ({} submitted) for {} student{}; mean score {:.1}%",
        plan.submitted(),
        tallied.totals.len(),
        if tallied.totals.len() == 1 { "" } else { "s" },
        tallied.mean * 100.0
    ));
    Ok(ExitCode::Success)
}

/// The student of a Gradescope submission: `field` of the first user in
/// its submission_metadata.json (a group submission is graded against its
/// first member's numbers). A string or a number; anything else, or a file
/// that does not read, is an error of the autograder's setup, not of the
/// student's upload.
fn gradescope_student(path: &std::path::Path, field: &str) -> Result<String, String> {
    const FIELDS: [&str; 4] = ["email", "sid", "name", "id"];
    if !FIELDS.contains(&field) {
        return Err(format!(
            "--student-field {field}: Gradescope's users have {}",
            FIELDS.join(", ")
        ));
    }
    let text = super::files::read(path)?;
    let shown = path.display();
    let metadata: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| format!("{shown}: not Gradescope's submission metadata (JSON): {e}"))?;
    let user = metadata
        .get("users")
        .and_then(|users| users.get(0))
        .ok_or_else(|| {
            format!("{shown}: the metadata names no user (`users` is missing or empty)")
        })?;
    let id = match user.get(field) {
        Some(serde_json::Value::String(s)) => s.clone(),
        Some(serde_json::Value::Number(n)) => n.to_string(),
        _ => String::new(),
    };
    if submission::trim_name(&id).is_empty() {
        return Err(format!(
            "{shown}: the submission's user has no `{field}`; choose another --student-field ({})",
            FIELDS.join(", ")
        ));
    }
    Ok(id)
}

/// The warnings about a class read into `class` from `exercises`: no row
/// names a loaded exercise (the wrong `--exercises`), and students whose ids
/// differ only in case, spaces or invisible characters. Also what
/// `oscillate serve` says of an uploaded class.
pub fn class_warnings(class: &Class, exercises: &[PreparedExercise]) -> Vec<String> {
    let mut warnings = Vec::new();
    if class.names_no_loaded_exercise() {
        let loaded: Vec<&str> = exercises.iter().map(|e| e.id.as_str()).take(12).collect();
        warnings.push(format!(
            "no row names an exercise that was loaded, so nothing is graded: every row is an error row (the exercises loaded are {}{}; is --exercises the assignment's?)",
            loaded.join(", "),
            if exercises.len() > loaded.len() { ", …" } else { "" }
        ));
    }
    let alike = class.look_alike_students();
    if !alike.is_empty() {
        let listed: Vec<String> = alike
            .iter()
            .take(5)
            .map(|group| {
                let names: Vec<String> = group
                    .iter()
                    .map(|n| format!("`{}`", n.escape_debug()))
                    .collect();
                names.join(" and ")
            })
            .collect();
        let more = alike.len().saturating_sub(5);
        warnings.push(format!(
            "{}{} differ only in case, spaces or invisible characters: each is graded as a student of their own (with their own numbers, where exercises draw them); if they are one student, write the id alike in every row",
            listed.join("; "),
            if more > 0 { format!("; and {more} more such groups") } else { String::new() },
        ));
    }
    warnings
}

/// Whether a file graded as one student's (`--student NAME`, the page's
/// one-student grading) is one: `named` are the students its student column
/// names ([`submission::Rows::students_named`]). None, or only `name`, is
/// fine; one other name is most likely the student's own id written another
/// way (a name where `--student` has an email), a warning; several are a
/// class's file, refused, since grading it would put everyone's answers
/// under `name`. Also what `oscillate serve` checks of an upload.
pub fn one_students_file(
    file: &str,
    name: &str,
    named: &std::collections::BTreeSet<String>,
) -> Result<Option<String>, String> {
    let listed: Vec<String> = named.iter().take(5).map(|n| format!("`{n}`")).collect();
    let more = if named.len() > listed.len() {
        ", …"
    } else {
        ""
    };
    match named.len() {
        0 => Ok(None),
        1 if named.contains(name) => Ok(None),
        1 => Ok(Some(format!(
            "{file}: its student column names {}, but the file is graded as one student's, `{name}`'s (--student): every row counts as `{name}`'s",
            listed.join(", ")
        ))),
        n => {
            let count = if n >= submission::NAMED_KEPT {
                format!("at least {n}")
            } else {
                n.to_string()
            };
            Err(format!(
                "{file}: its student column names {count} students ({}{more}), but the file is graded as one student's, `{name}`'s (--student), which would put everyone's answers under `{name}`: to grade the class, leave out --student; to grade one student, give a file with only their rows",
                listed.join(", ")
            ))
        }
    }
}

/// Rows naming an exercise of a built-in set that was not loaded (`hw-p3`
/// graded without `--exercises @homework`) are error rows: one warning per
/// set, naming those exercises and the flags to add. `default_set` is
/// whether the default set was loaded (no `--exercises`), which a flag
/// would replace: kept in the advice when other rows answer it.
fn unloaded_builtin_warnings(class: &Class, default_set: bool) -> Vec<String> {
    let mut elsewhere: Vec<(&str, &str)> = class
        .unknown_exercises()
        .into_iter()
        .filter_map(|id| Some((builtin_set_of(id)?, id)))
        .collect();
    elsewhere.sort_unstable();
    let keep = if default_set && !class.names_no_loaded_exercise() {
        " --exercises @section"
    } else {
        ""
    };
    ["@section", "@homework"]
        .into_iter()
        .filter_map(|set| {
            let ids: Vec<String> = elsewhere
                .iter()
                .filter(|(s, _)| *s == set)
                .map(|(_, id)| format!("`{id}`"))
                .collect();
            (!ids.is_empty()).then(|| {
                format!(
                    "rows name {} of the built-in set {set}, which was not loaded, so they are error rows: grade with{keep} --exercises {set}",
                    ids.join(", ")
                )
            })
        })
        .collect()
}

/// The warning about a row-per-student file (`file`) whose columns
/// `ignored` name no part and are not read (`Timestamp`, `Score`), if there
/// are any: what [`submission::Rows::ignored_columns`] gives. Also what
/// `oscillate serve` says of an uploaded file.
pub fn ignored_columns_warning(file: &str, ignored: Option<&[String]>) -> Option<String> {
    let ignored = ignored.filter(|c| !c.is_empty())?;
    let listed: Vec<String> = ignored
        .iter()
        .map(|c| format!("`{}`", c.escape_debug()))
        .collect();
    Some(format!(
        "{file}: read with a row per student; these columns name no part of a loaded exercise and are not read: {}",
        listed.join(", ")
    ))
}

/// Reads the submissions into `class`, line by line.
fn read_class(args: &GradeArgs, class: &mut Class, out: &mut Output) -> Result<(), String> {
    let mut lines = Lines::open(&args.submissions)?;
    let start = lines
        .peek()
        .map_err(|e| format!("{}: cannot read: {e}", args.submissions.display()))?;
    let format = detect_format(&args.submissions.to_string_lossy(), &start);
    let options = ReadOptions {
        student: args.student.clone(),
        exercises: ExerciseParts::of(class.exercises()),
    };
    let mut rows = submission::rows(&mut lines, format, &options)
        .map_err(|message| format!("{}: {message}", args.submissions.display()))?;
    if let Some(warning) = ignored_columns_warning(
        &args.submissions.display().to_string(),
        rows.ignored_columns(),
    ) {
        out.warn(&warning);
    }
    for row in rows.by_ref() {
        class.push(row);
    }
    if let Some(name) = &args.student {
        let shown = args.submissions.display().to_string();
        if let Some(warning) = one_students_file(&shown, name, rows.students_named())? {
            out.warn(&warning);
        }
    }
    if let Some(warning) = lines.legacy_warning(&args.submissions.display().to_string()) {
        out.warn(&warning);
    }
    match &lines.error {
        Some(e) => Err(format!("{}: cannot read: {e}", args.submissions.display())),
        None => Ok(()),
    }
}

/// Where the report goes, and the first error writing it (after which
/// grading stops: nobody would read the rest).
struct Sink<'a> {
    to: &'a mut dyn Write,
    failure: Option<std::io::Error>,
}

impl Sink<'_> {
    fn emit(&mut self, text: &str) -> ControlFlow<()> {
        if self.failure.is_some() {
            return ControlFlow::Break(());
        }
        match self.to.write_all(text.as_bytes()) {
            Ok(()) => ControlFlow::Continue(()),
            Err(e) => {
                self.failure = Some(e);
                ControlFlow::Break(())
            }
        }
    }
}

/// A progress bar on stderr for large interactive batches.
fn progress_bar(rows: usize) -> Option<indicatif::ProgressBar> {
    if !std::io::stderr().is_terminal() || rows < 10_000 {
        return None;
    }
    let bar = indicatif::ProgressBar::new(rows as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("grading {bar:40} {pos}/{len} rows ({per_sec})")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    Some(bar)
}
