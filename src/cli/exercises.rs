//! `oscillate exercises`: list, show and key (worked solutions of) the
//! exercises, each student's own version of them, and sheets for a roster.

use super::files::{
    builtin_set_of, exercise_files, load_prepared, refuse_inputs, write_atomically,
};
use super::output::{ExitCode, Output};
use oscillate::grade::exercise::Exercise;
use oscillate::grade::prepare::PreparedExercise;
use oscillate::grade::submission::{self, trim_name};
use oscillate::grade::variant::{sheet, sheet_with, Drawer, Draws};
use oscillate::render;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Arguments of `oscillate exercises`.
#[derive(clap::Args, Debug)]
pub struct ExercisesArgs {
    /// Exercise files or directories (default: the section's exercises
    /// built into the program); repeat the flag for several.
    // One value per flag: with `num_args = 1..` the subcommand after it
    // (`--exercises dir list`) was swallowed as a second path.
    #[arg(long, value_name = "PATH", global = true)]
    exercises: Vec<PathBuf>,
    /// The course seed for exercises with a `[draw]`, instead of the files'
    /// own `seed`.
    #[arg(long, value_name = "SEED", global = true)]
    seed: Option<String>,
    #[command(subcommand)]
    action: Option<Action>,
}

/// Sheet formats.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum SheetFormat {
    /// One `STUDENT.md` per student.
    Markdown,
    /// One `STUDENT.tex` per student (a whole LaTeX document).
    Latex,
}

#[derive(clap::Subcommand, Debug)]
enum Action {
    /// List the exercises (the default).
    List,
    /// Show an exercise's statement and parts (a student's own version with
    /// --student).
    Show {
        /// The exercise id (`p3`).
        id: String,
        /// The student whose numbers to fill in (for an exercise with a `[draw]`);
        /// trimmed of spaces, as `grade` and `sheets` trim it.
        #[arg(long, value_name = "ID")]
        student: Option<String>,
    },
    /// The worked solution of every part (solve's steps for x(t) parts), with
    /// a student's own numbers with --student.
    Key {
        /// The exercise id (`p3`).
        id: String,
        /// The student whose numbers to solve with (for an exercise with a
        /// `[draw]`); trimmed of spaces, as `grade` and `sheets` trim it.
        #[arg(long, value_name = "ID")]
        student: Option<String>,
        /// Also write the exercise's figures (SVG) into this directory.
        #[arg(long, value_name = "DIR")]
        plots: Option<PathBuf>,
    },
    /// One sheet per student of a roster: every exercise with the student's
    /// own numbers, ready to hand out.
    #[command(
        after_help = "The roster is a CSV file with a header that names a `student` column (other columns are ignored), read like the submissions (RFC 4180 quoting; UTF-8, UTF-16 after its byte-order mark, a line that is not UTF-8 as Windows-1252 with a warning; student ids trimmed of spaces, as grade trims them). A line that is not valid CSV (a quote not closed), a line with an empty student, an id over two lines and a student listed twice are errors naming their lines, and then no sheet is written; blank lines and lines of nothing but separators (`,,`) are skipped, the latter with a warning.\n\nEach student gets DIR/STUDENT.md (or .tex): letters and digits of any script are kept (José.md), any other character but `-`, `_` and `.` becomes `_`. Two students whose file names would be the same, compared without case (Alice and alice), are an error.\n\nThe exercises are prepared as grade prepares them: a file grade refuses is refused here too (exit 2, file:line), and so is a roster with a student whose own version of a part cannot be graded (named with the part), before any sheet is written.\n\nExample:\n  oscillate exercises --exercises @homework sheets --roster class.csv --out sheets/"
    )]
    Sheets {
        /// The roster: a CSV file with a `student` column.
        #[arg(long, value_name = "FILE")]
        roster: PathBuf,
        /// The directory to write the sheets into (created if needed).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// The sheets' format.
        #[arg(long, value_enum, default_value_t = SheetFormat::Markdown)]
        format: SheetFormat,
    },
}

fn find<'a>(exercises: &'a [Exercise], id: &str) -> Result<&'a Exercise, String> {
    exercises.iter().find(|e| e.id == id).ok_or_else(|| {
        let ids: Vec<&str> = exercises.iter().map(|e| e.id.as_str()).collect();
        let mut message = format!("no exercise `{id}`; the exercises are {}", ids.join(", "));
        if let Some(set) = builtin_set_of(id) {
            message.push_str(&format!(
                " (`{id}` is in the built-in set {set}: add `--exercises {set}`)"
            ));
        }
        message
    })
}

/// Runs `oscillate exercises`.
pub fn run(args: ExercisesArgs, out: &mut Output) -> ExitCode {
    // Prepared as `grade` prepares them, only to refuse what `grade` refuses:
    // a sheet or a key of a file that cannot be graded is never handed out.
    let (exercises, prepared) = match load_prepared(&args.exercises, args.seed.as_deref()) {
        Ok(loaded) => loaded,
        Err(message) => {
            out.error(&message);
            return ExitCode::BadInput;
        }
    };
    let result = match args.action.unwrap_or(Action::List) {
        Action::List => {
            let mut text = String::new();
            for e in &exercises {
                let n = e.parts.len();
                let parts = if n == 1 { "part " } else { "parts" };
                text.push_str(&format!("{:<16} {n:>2} {parts}  {}\n", e.id, e.title));
            }
            out.print_text(&text);
            Ok(())
        }
        Action::Show { id, student } => find(&exercises, &id).and_then(|e| {
            let student = student_id(student.as_deref())?;
            let text = show(e, student.as_deref())?;
            if let Some(s) = student.as_deref() {
                gradable_version(&prepared, &id, s)?;
            }
            out.print_text(&text);
            Ok(())
        }),
        Action::Key { id, student, plots } => find(&exercises, &id).and_then(|e| {
            let student = student_id(student.as_deref())?;
            // The key and the figures are made before anything is printed, so
            // a figure that cannot be written (no figure, a directory that
            // cannot be made) fails the command without half its output.
            let key = render::key::key(e, student.as_deref())?;
            if let Some(s) = student.as_deref() {
                gradable_version(&prepared, &id, s)?;
            }
            if let Some(dir) = plots {
                super::plot::exercise_figures(e, &dir, out)?;
            }
            out.print_text(&key);
            Ok(())
        }),
        Action::Sheets {
            roster,
            out: dir,
            format,
        } => exercise_files(&args.exercises).and_then(|files| {
            let sources = Sources {
                exercises: &exercises,
                prepared: &prepared,
                files: &files,
            };
            sheets(&sources, &roster, &dir, format, out)
        }),
    };
    match result {
        Ok(()) => ExitCode::Success,
        Err(message) => {
            out.error(&message);
            ExitCode::BadInput
        }
    }
}

/// An exercise as `student` sees it; without a student, a drawn exercise is
/// shown as its templates with a note on how to see a student's version.
fn show(e: &Exercise, student: Option<&str>) -> Result<String, String> {
    match (student, &e.draw) {
        (Some(s), _) => Ok(render::sheet::text(&sheet(e, s)?)),
        (None, Some(draw)) => {
            let mut out = plain(e);
            let names: Vec<&str> = draw.entries.iter().map(|d| d.name.as_str()).collect();
            out.push_str(&format!(
                "\nEach student draws {}: see a student's version with `exercises show {} --student ID`.\n",
                names.join(", "),
                e.id
            ));
            Ok(out)
        }
        (None, None) => Ok(plain(e)),
    }
}

fn plain(e: &Exercise) -> String {
    let mut out = format!("{} — {}\n", e.id, e.title);
    if let Some(s) = &e.source {
        out.push_str(&format!("({s})\n"));
    }
    if let Some(s) = &e.statement {
        out.push_str(&format!("\n{}\n", s.trim()));
    }
    out.push('\n');
    for p in &e.parts {
        out.push_str(&format!(
            "  {} [{}, {} point{}]: {}\n",
            p.id,
            p.kind(),
            p.points,
            if p.points == 1.0 { "" } else { "s" },
            p.prompt.as_deref().unwrap_or("")
        ));
    }
    out
}

/// The longest file stem written, in bytes: file systems allow 255 bytes a
/// name, and the extension and a margin for tools that add to names fit.
const LONGEST_STEM: usize = 120;

/// A student id as a file name: letters and digits (of any script, as UTF-8:
/// `José` and `Josè` are two files), `-`, `_` and `.` kept, any other
/// character `_`, and never a name that starts with `.`. An id longer than
/// [`LONGEST_STEM`] bytes keeps its first 100 and ends with a hash of the
/// whole id, so that two long ids that start alike stay two files.
fn file_stem(student: &str) -> String {
    let stem = safe_stem(student);
    if stem.len() <= LONGEST_STEM {
        return stem;
    }
    let mut cut = 100;
    while !stem.is_char_boundary(cut) {
        cut -= 1;
    }
    let hash = oscillate::numeric::random::seed_of(&["sheet file", student]);
    format!("{}-{hash:016x}", &stem[..cut])
}

fn safe_stem(student: &str) -> String {
    let stem: String = student
        .chars()
        .map(|c| {
            if c.is_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .collect();
    if stem.starts_with('.') || stem.is_empty() {
        format!("_{stem}")
    } else {
        stem
    }
}

/// `line 3`, `lines 3 and 4`, `lines 3, 4 and 9`.
fn lines_list(lines: &[usize]) -> String {
    let n: Vec<String> = lines.iter().map(usize::to_string).collect();
    match n.split_last() {
        None => String::new(),
        Some((only, [])) => format!("line {only}"),
        Some((last, rest)) => format!("lines {} and {last}", rest.join(", ")),
    }
}

/// The students of a roster CSV (its `student` column), in file order, read
/// by the submissions' reader (so a quote that is not closed never merges
/// lines), and the lines skipped because they hold nothing but separators
/// (`,,`, as spreadsheets export empty rows). Every other line must name a
/// student: a line that is not valid CSV, a line whose student is empty while
/// the line holds something else, an id over two lines and a student listed
/// twice are errors, all reported at once with their line numbers.
fn roster(
    path: &std::path::Path,
    output: &mut Output,
) -> Result<(Vec<String>, Vec<usize>), String> {
    // Decoded as the submissions are (see `encoding.rs`), so that a roster
    // and a class saved alike give the same ids.
    let mut lines = super::files::Lines::open(path)?;
    let name = path.display();
    let no_student = || format!("{name}: the roster names no student");
    let records = submission::csv_records(lines.by_ref())
        .map_err(|e| format!("{name}: {e}"))?
        .ok_or_else(no_student)?;
    let headers = records.header();
    let column = headers
        .iter()
        .position(|h| h.trim().eq_ignore_ascii_case("student"))
        .ok_or_else(|| {
            format!(
                "{name}: the roster needs a `student` column (found: {})",
                headers.join(",")
            )
        })?;
    let mut students: Vec<(String, usize)> = Vec::new();
    let mut skipped: Vec<usize> = Vec::new();
    let mut problems: Vec<String> = Vec::new();
    for record in records {
        let line = record.line;
        if let Some(problem) = &record.problem {
            problems.push(format!("{name}: line {line} {problem}"));
            continue;
        }
        let student = trim_name(record.fields.get(column).map_or("", String::as_str));
        if student.trim().is_empty() {
            if record.fields.iter().all(|f| f.trim().is_empty()) {
                skipped.push(line);
            } else {
                problems.push(format!(
                    "{name}: line {line}: the `student` column is empty; give the line a student id or delete it"
                ));
            }
            continue;
        }
        if student.chars().any(char::is_control) {
            problems.push(format!(
                "{name}: line {line}: the student id `{}` holds a line break or another control character; a student id is one line of text",
                student.escape_debug()
            ));
            continue;
        }
        if let Some((_, first)) = students.iter().find(|(s, _)| *s == *student) {
            problems.push(format!(
                "{name}: line {line}: student `{student}` is listed twice (first on line {first}); each student gets one sheet"
            ));
            continue;
        }
        students.push((student.to_string(), line));
    }
    if let Some(e) = &lines.error {
        return Err(format!("{name}: cannot read: {e}"));
    }
    if let Some(warning) = lines.legacy_warning(&name.to_string()) {
        output.warn(&warning);
    }
    match problems.len() {
        0 if students.is_empty() => Err(no_student()),
        0 => Ok((students.into_iter().map(|(s, _)| s).collect(), skipped)),
        1 => Err(format!("{}; no sheets were written", problems[0])),
        n => Err(format!(
            "{n} lines of the roster cannot be used; no sheets were written:\n{}",
            problems.join("\n")
        )),
    }
}

/// `--student` as every command reads it ([`trim_name`]); an id that is
/// empty once trimmed is refused, as `grade` refuses a row without one.
fn student_id(student: Option<&str>) -> Result<Option<std::borrow::Cow<'_, str>>, String> {
    match student.map(trim_name) {
        Some(s) if s.is_empty() => Err(
            "--student is empty: give the student id whose version to show (as in the submissions' `student` column)"
                .to_string(),
        ),
        other => Ok(other),
    }
}

fn plural(n: usize, word: &str) -> String {
    format!("{n} {word}{}", if n == 1 { "" } else { "s" })
}

/// The exercises sheets are made of: as read, as prepared for grading, and
/// the files they came from (which a sheet may never replace).
struct Sources<'a> {
    exercises: &'a [Exercise],
    prepared: &'a [PreparedExercise],
    files: &'a [PathBuf],
}

/// Every roster student's version of every part, prepared as `grade`
/// prepares it: a version that cannot be graded (a drawn reference that is
/// not a real number for some numbers the loader's check did not meet) is
/// refused here, before any sheet is handed out, naming the student and the
/// part. At most ten are listed.
fn gradable_versions(prepared: &[PreparedExercise], students: &[String]) -> Result<(), String> {
    let names: Vec<&str> = students.iter().map(String::as_str).collect();
    let draws = Draws::new(prepared, &names, &[]);
    let mut problems = Vec::new();
    let mut count = 0;
    for (e, exercise) in prepared.iter().enumerate() {
        if exercise.variants.is_none() {
            continue;
        }
        for student in &names {
            for (p, part) in exercise.parts.iter().enumerate() {
                if let Err(reason) = draws.part(e, p, student) {
                    count += 1;
                    if problems.len() < 10 {
                        problems.push(format!(
                            "student `{student}`, {} part `{}`: {reason}",
                            exercise.id, part.id
                        ));
                    }
                }
            }
        }
    }
    match count {
        0 => Ok(()),
        n => Err(format!(
            "{n} student version{} of a part cannot be graded, so no sheets were written (fix the exercise's [draw] or its `require`):\n{}",
            if n == 1 { "" } else { "s" },
            problems.join("\n")
        )),
    }
}

/// Refuses `student`'s version of exercise `id` when one of its parts cannot
/// be graded (as `grade` would give it an error row, and `exercises sheets`
/// refuses the roster), naming the student, the part and the reason in full:
/// `show` and `key` are the instructor's, and never hand out a version that
/// cannot be graded.
fn gradable_version(prepared: &[PreparedExercise], id: &str, student: &str) -> Result<(), String> {
    let Some(e) = prepared.iter().position(|x| x.id == id) else {
        return Ok(());
    };
    if prepared[e].variants.is_none() {
        return Ok(());
    }
    let graded: Vec<bool> = (0..prepared.len()).map(|i| i == e).collect();
    let draws = Draws::new(prepared, &[student], &graded);
    for (p, part) in prepared[e].parts.iter().enumerate() {
        if let Some(reason) = draws.reason(e, p, student) {
            return Err(format!(
                "student `{student}`'s version of exercise `{id}` part `{}` cannot be graded: {reason}",
                part.id
            ));
        }
    }
    Ok(())
}

/// Writes one sheet per student of the roster to `dir`.
fn sheets(
    sources: &Sources<'_>,
    roster_path: &std::path::Path,
    dir: &std::path::Path,
    format: SheetFormat,
    output: &mut Output,
) -> Result<(), String> {
    let Sources {
        exercises,
        prepared,
        files,
    } = *sources;
    let (students, skipped) = roster(roster_path, output)?;
    gradable_versions(prepared, &students)?;
    let extension = match format {
        SheetFormat::Markdown => "md",
        SheetFormat::Latex => "tex",
    };
    // Compared without case: `Alice.md` and `alice.md` are one file on the
    // usual macOS and Windows file systems.
    let mut stems: BTreeMap<String, &str> = BTreeMap::new();
    for s in &students {
        let stem = file_stem(s);
        if let Some(other) = stems.insert(stem.to_lowercase(), s) {
            return Err(format!(
                "students `{other}` and `{s}` would both be written to {}.{extension} (file names are compared without case); rename one in the roster",
                file_stem(other)
            ));
        }
    }
    if !skipped.is_empty() {
        output.note(&format!(
            "warning: {}: {} {} nothing but separators; skipped",
            roster_path.display(),
            lines_list(&skipped),
            if skipped.len() == 1 { "holds" } else { "hold" }
        ));
    }
    // Checked for every sheet before any is written: a roster or exercise
    // file kept in the output directory under a student's name is refused,
    // not replaced by a sheet.
    let mut inputs = vec![roster_path.to_path_buf()];
    inputs.extend_from_slice(files);
    let path_of = |student: &str| dir.join(format!("{}.{extension}", file_stem(student)));
    for student in &students {
        let path = path_of(student);
        refuse_inputs(&path, &inputs, &format!("the sheet {}", path.display()))?;
    }
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: cannot create: {e}", dir.display()))?;
    let drawers = exercises
        .iter()
        .map(Drawer::new)
        .collect::<Result<Vec<_>, _>>()
        .map_err(|err| err.to_string())?;
    for student in &students {
        let list: Vec<_> = exercises
            .iter()
            .zip(&drawers)
            .map(|(e, d)| sheet_with(e, d, student))
            .collect::<Result<_, _>>()?;
        let text = match format {
            SheetFormat::Markdown => render::sheet::markdown(student, &list),
            SheetFormat::Latex => render::sheet::latex(student, &list),
        };
        write_atomically(&path_of(student), text.as_bytes())?;
    }
    output.note(&format!(
        "wrote {} ({} each) to {}",
        plural(students.len(), "sheet"),
        plural(exercises.len(), "exercise"),
        dir.display()
    ));
    Ok(())
}
