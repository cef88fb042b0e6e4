//! Reading a class's submissions: CSV with a header naming `student`,
//! `exercise`, `part` and `answer` (RFC 4180 quoting; other columns are
//! ignored), or JSON Lines with those keys. A CSV file may also be wide, a
//! row per student and a column per part (a form's export): each record is
//! then read as the long rows it stands for, all with its line.
//!
//! The promise is that no line is lost: every physical line that starts a
//! record gives a [`Row`], an answer or a [`BadRow`] that says what is wrong
//! with it. The danger is the quote. RFC 4180 lets a quoted field run over
//! line breaks, so one stray `"` (`alice,p3,c0,"10cos(t)`) would otherwise
//! swallow every line up to the next quote in the file, and the students on
//! those lines would vanish from the report. Here a quoted field may span
//! lines only when the record it makes is well formed:
//!
//! - strictly RFC 4180 (every quote inside a quoted field doubled, each
//!   closing quote followed by a comma or the end of the record, no quote
//!   inside an unquoted field) with as many fields as the header;
//! - none of the lines it runs onto holds as many commas as a row: a line a
//!   stray quote would swallow is a row, and a row has a comma between each
//!   two of the header's columns, while the rest of a multi-line answer (a
//!   cell typed with Alt-Enter) has fewer: usually none, or the commas of the
//!   columns after the answer's (`damped",2026-01-01` where a timestamp
//!   follows) and none of its own. (Until 2026-12-21 any comma made a row,
//!   which split a multi-line answer followed by another column into an
//!   error row and a stray row.)
//! - at most [`MAX_RECORD_BYTES`] long.
//!
//! Otherwise its first line is an error row (a quote is not closed) and
//! reading resumes on the next line. A record on one line is read leniently:
//! a field whose quoting is not RFC 4180 (`10"`, `"a"b`) is taken as typed.
//!
//! Reading is streaming: [`rows`] takes the file's lines one at a time, so a
//! large class is never held in memory as text.

use std::collections::{BTreeSet, VecDeque};
use std::fmt;

/// The longest record that may span lines, in bytes: ten times the longest
/// answer the parser accepts. A quote left open in a large file would
/// otherwise make the reader look through the rest of the file for its
/// partner before deciding.
pub const MAX_RECORD_BYTES: usize = 100_000;

/// How deep a JSON Lines line may nest arrays and objects: serde_json's
/// recursion limit. A deeper line is an error row ([`Problem::TooDeep`]),
/// under the student, exercise and part its top-level keys name.
pub const MAX_JSON_DEPTH: usize = 128;

/// One submitted answer.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Submission {
    /// Who.
    pub student: String,
    /// Which exercise.
    pub exercise: String,
    /// Which part.
    pub part: String,
    /// The answer as typed.
    pub answer: String,
}

/// One record of the submissions file: an answer, or why it could not be
/// read (with whatever could be recovered of who sent it).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Row {
    /// The 1-based line (record start) in the file.
    pub line: usize,
    /// The submission, or the reason it is unreadable.
    pub content: Result<Submission, BadRow>,
}

/// An unreadable record.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BadRow {
    /// What is wrong with it.
    pub problem: Problem,
    /// The student, if it could be read.
    pub student: Option<String>,
    /// The exercise, if it could be read.
    pub exercise: Option<String>,
    /// The part, if it could be read.
    pub part: Option<String>,
}

impl BadRow {
    fn new(problem: Problem) -> BadRow {
        BadRow {
            problem,
            student: None,
            exercise: None,
            part: None,
        }
    }

    /// `line N <what is wrong>`, as the report shows it.
    pub fn reason(&self, line: usize) -> String {
        format!("line {line} {}", self.problem)
    }
}

/// A column or key a record must give.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Column {
    /// `student`.
    Student,
    /// `exercise`.
    Exercise,
    /// `part`.
    Part,
    /// `answer`.
    Answer,
}

impl Column {
    /// All four, in header order.
    pub const ALL: [Column; 4] = [
        Column::Student,
        Column::Exercise,
        Column::Part,
        Column::Answer,
    ];

    /// The column's name in the header.
    pub fn name(self) -> &'static str {
        match self {
            Column::Student => "student",
            Column::Exercise => "exercise",
            Column::Part => "part",
            Column::Answer => "answer",
        }
    }

    /// Other names a learning system's export or a spreadsheet gives the
    /// column (compared in lower case, `_` and `-` as spaces), read as it when the
    /// header lacks the column's own name and has exactly one of these; for
    /// the student, exactly one that identifies (an id, an email, a login)
    /// before exactly one name (`name`, `student name`).
    pub fn synonyms(self) -> &'static [&'static str] {
        match self {
            Column::Student => &[
                "student id",
                "studentid",
                "sid",
                "student name",
                "name",
                "email",
                "email address",
                "username",
                "user",
                "login",
            ],
            Column::Exercise => &["exercise id", "problem", "problem id"],
            Column::Part => &["part id", "question", "question id", "item"],
            Column::Answer => &["response", "student answer", "submission", "answer text"],
        }
    }

    /// Whether a synonym of the student column is a person's name
    /// (`name`, `student name`) rather than what identifies them. A form's
    /// export has both an `Email Address` and a `Name` question often, and
    /// the email is the one two students cannot share.
    fn is_a_name(key: &str) -> bool {
        matches!(key, "name" | "student name")
    }

    /// Where the column is among `names` (a header's fields or a JSON line's
    /// keys): its own name, in any case; else its one synonym there (for the
    /// student: its one identifying synonym, else its one name).
    fn position<'a>(self, names: impl Iterator<Item = &'a str> + Clone) -> Option<usize> {
        if let Some(at) = names
            .clone()
            .position(|n| n.trim().eq_ignore_ascii_case(self.name()))
        {
            return Some(at);
        }
        let only = |names_kind: bool| {
            let mut synonyms = names.clone().enumerate().filter(|(_, n)| {
                let key = header_key(n);
                self.synonyms().contains(&key.as_str())
                    && (self != Column::Student || Self::is_a_name(&key) == names_kind)
            });
            match (synonyms.next(), synonyms.next()) {
                (Some((at, _)), None) => Ok(Some(at)),
                (None, _) => Ok(None),
                _ => Err(()),
            }
        };
        match only(false) {
            Ok(Some(at)) => Some(at),
            Ok(None) if self == Column::Student => only(true).ok().flatten(),
            _ => None,
        }
    }
}

/// A header name compared with the synonyms: lower case, `_` and `-` as
/// spaces, runs of spaces as one (`Student_ID` is `student id`).
fn header_key(name: &str) -> String {
    name.to_lowercase()
        .replace(['_', '-'], " ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

/// What is wrong with an unreadable record. Displayed without the line
/// number ([`BadRow::reason`] adds it).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Problem {
    /// A quote opened on this line is not closed before the end of the file,
    /// or the record it would make is not well formed.
    UnclosedQuote,
    /// A quoted field opened on this line runs onto `next`, which holds as
    /// many commas as a row and so is read as a row of its own.
    QuoteRunsOn {
        /// The line it would swallow.
        next: usize,
    },
    /// A quoted field opened on this line would make a record longer than
    /// [`MAX_RECORD_BYTES`].
    RecordTooLong,
    /// The line itself is longer than [`MAX_RECORD_BYTES`] (a file with no
    /// line breaks, say): no answer is that long, and it is not kept.
    LineTooLong,
    /// Fewer fields than the header has.
    TooFewFields {
        /// Fields on the line.
        found: usize,
        /// Fields in the header.
        expected: usize,
    },
    /// Fewer fields than the header has, in a file with a row per student
    /// (a column per part).
    TooFewCells {
        /// Fields on the line.
        found: usize,
        /// Fields in the header.
        expected: usize,
    },
    /// More fields than the header has (an unquoted comma, most likely).
    TooManyFields {
        /// Fields on the line.
        found: usize,
        /// Fields in the header.
        expected: usize,
    },
    /// Fields that must not be empty are (`,,,` has all of them).
    Empty {
        /// Which, in header order.
        missing: Vec<Column>,
        /// Whether the answer is empty too: the line holds nothing but
        /// separators.
        blank: bool,
    },
    /// A JSON Lines line that is not JSON.
    NotJson {
        /// serde_json's message.
        message: String,
    },
    /// A JSON Lines line that is JSON but not an object.
    NotObject,
    /// A JSON object without some keys, or with values that are not text.
    MissingKeys {
        /// Keys that are absent or not a string, number or boolean.
        missing: Vec<Column>,
    },
    /// A JSON Lines line nested deeper than [`MAX_JSON_DEPTH`] (arrays or
    /// objects inside each other), which the JSON reader refuses.
    TooDeep,
    /// A JSON object that gives a key twice.
    RepeatedKey {
        /// The key.
        key: String,
    },
}

fn list(columns: &[Column], last: &str) -> String {
    let names: Vec<&str> = columns.iter().map(|c| c.name()).collect();
    match names.split_last() {
        None => String::new(),
        Some((only, [])) => only.to_string(),
        Some((final_name, rest)) => format!("{} {last} {final_name}", rest.join(", ")),
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Problem::UnclosedQuote => write!(
                f,
                "is not valid CSV: a quote opened on it is not closed (or the record it opens is not well formed); the lines after it are read on their own"
            ),
            Problem::QuoteRunsOn { next } => write!(
                f,
                "is not valid CSV: a quote opened on it is not closed on it, and line {next}, which it would run onto, holds a comma for each column, so it is read as a row of its own; the lines after it are read on their own"
            ),
            Problem::RecordTooLong => write!(
                f,
                "is not valid CSV: a quote opened on it is not closed within {MAX_RECORD_BYTES} bytes; the lines after it are read on their own"
            ),
            Problem::LineTooLong => write!(
                f,
                "is longer than {MAX_RECORD_BYTES} bytes (no answer is that long; is it a file without line breaks?); it is not read"
            ),
            Problem::TooFewFields { found, expected } => write!(
                f,
                "has {found} fields where the header has {expected}; each line needs a student, an exercise, a part and an answer (which may be empty)"
            ),
            Problem::TooFewCells { found, expected } => write!(
                f,
                "has {found} fields where the header has {expected}; each line needs the student and a cell for every column of the header (which may be empty)"
            ),
            Problem::TooManyFields { found, expected } => write!(
                f,
                "has {found} fields where the header has {expected}; quote answers that contain commas (\"2*exp(-t), …\")"
            ),
            Problem::Empty { missing, blank } => {
                write!(f, "names no {}", list(missing, "or"))?;
                if *blank {
                    write!(f, " and gives no answer: it holds nothing but separators")?;
                }
                Ok(())
            }
            Problem::NotJson { message } => write!(f, "is not valid JSON: {message}"),
            Problem::NotObject => write!(f, "is not a JSON object"),
            Problem::TooDeep => write!(
                f,
                "nests arrays or objects more than {MAX_JSON_DEPTH} levels deep, deeper than a line is read; each line needs student, exercise, part and answer as strings (\"answer\": \"2cos(t)\")"
            ),
            Problem::RepeatedKey { key } => write!(
                f,
                "gives the key `{}` twice, with different values; which one was meant cannot be known, so the line is not graded",
                key.escape_debug()
            ),
            Problem::MissingKeys { missing } => write!(
                f,
                "lacks {} (each line needs student, exercise, part and answer as strings)",
                list(missing, "and")
            ),
        }
    }
}

/// The two formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SubmissionFormat {
    /// Comma-separated values with a header.
    Csv,
    /// One JSON object per line.
    JsonLines,
}

/// Guesses the format from the file name, then from the first non-blank
/// text (`{` starts JSON Lines).
pub fn detect_format(name: &str, start: &str) -> SubmissionFormat {
    let lower = name.to_lowercase();
    if lower.ends_with(".jsonl") || lower.ends_with(".ndjson") || lower.ends_with(".json") {
        return SubmissionFormat::JsonLines;
    }
    if lower.ends_with(".csv") {
        return SubmissionFormat::Csv;
    }
    match start
        .trim_start_matches('\u{feff}')
        .trim_start()
        .chars()
        .next()
    {
        Some('{') => SubmissionFormat::JsonLines,
        _ => SubmissionFormat::Csv,
    }
}

/// How to read a file.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ReadOptions {
    /// Every row belongs to this student: a one-student file (a Gradescope
    /// upload) needs no `student` column, and one it has is ignored.
    pub student: Option<String>,
    /// The loaded exercises, by which a wide CSV file (one row per student,
    /// a column per part: a form's export) is read: see [`part_of_header`].
    /// Empty: only the long layout is read.
    pub exercises: Vec<ExerciseParts>,
}

/// An exercise as a wide file's header names it: its id and its parts' ids.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ExerciseParts {
    /// The exercise id.
    pub id: String,
    /// Its parts' ids, in file order.
    pub parts: Vec<String>,
}

impl ExerciseParts {
    /// The ids of loaded exercises and their parts.
    pub fn of(exercises: &[super::prepare::PreparedExercise]) -> Vec<ExerciseParts> {
        exercises
            .iter()
            .map(|e| ExerciseParts {
                id: e.id.clone(),
                parts: e.parts.iter().map(|p| p.id.clone()).collect(),
            })
            .collect()
    }
}

/// What a wide file's column header names.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum HeaderTarget {
    /// A part: the exercise's and the part's ids as loaded.
    Part(String, String),
    /// An exercise, but none of its parts (`p3.z`, `p3`): the exercise id.
    Exercise(String),
}

/// Whether a character may continue an id, so that `c0` does not end a
/// header that goes on `c0-motion`.
fn id_char(c: char) -> bool {
    c.is_alphanumeric() || c == '_' || c == '-'
}

/// Strips `prefix` from the start of `text`, compared in any case (of
/// letters whose cases are as long in UTF-8, as ids' letters are).
fn strip_prefix_nocase<'a>(text: &'a str, prefix: &str) -> Option<&'a str> {
    let head = text.get(..prefix.len())?;
    (head.eq_ignore_ascii_case(prefix) || head.to_lowercase() == prefix.to_lowercase())
        .then(|| &text[prefix.len()..])
}

/// What a wide file's column header names, if anything. A header names a
/// part when it starts with an exercise id, then `.`, `/`, `:` or spaces
/// (`p3.c0`, `p3/c0`, `p3:c0`, `p3 c0`), then one of its part ids, ending
/// there or at a character that cannot continue an id, after which any
/// text may follow (`p3.c0: The regime for c = 0`, `p3.c0 (regime)`). Ids
/// are compared in any case; the longest ids that fit win (`c0-motion`
/// over `c0`), an exact-case id over another. `None`: the header starts
/// with no exercise id (`Timestamp`, `Score`).
pub fn part_of_header(header: &str, exercises: &[ExerciseParts]) -> Option<HeaderTarget> {
    let header = header.trim();
    // (exercise, part, exact case), the best so far.
    let mut best: Option<(&ExerciseParts, Option<&str>, bool)> = None;
    let rank = |e: &ExerciseParts, p: Option<&str>, exact: bool| {
        (p.is_some(), e.id.len() + p.map_or(0, str::len), exact)
    };
    for exercise in exercises {
        let Some(rest) = strip_prefix_nocase(header, &exercise.id) else {
            continue;
        };
        if rest.starts_with(id_char) {
            continue;
        }
        let after = rest.trim_start();
        let after = after
            .strip_prefix(['.', '/', ':'])
            .unwrap_or(after)
            .trim_start();
        let exact_exercise = header.starts_with(exercise.id.as_str());
        let mut found: Option<(Option<&str>, bool)> = None;
        if after.len() < rest.len() {
            for part in &exercise.parts {
                let Some(tail) = strip_prefix_nocase(after, part) else {
                    continue;
                };
                if tail.starts_with(id_char) {
                    continue;
                }
                let exact = exact_exercise && after.starts_with(part.as_str());
                let better = match found {
                    Some((Some(p), e)) => (part.len(), exact) > (p.len(), e),
                    _ => true,
                };
                if better {
                    found = Some((Some(part), exact));
                }
            }
        }
        let (part, exact) = found.unwrap_or((None, exact_exercise));
        if best.is_none_or(|(e, p, x)| rank(exercise, part, exact) > rank(e, p, x)) {
            best = Some((exercise, part, exact));
        }
    }
    best.map(|(e, p, _)| match p {
        Some(p) => HeaderTarget::Part(e.id.clone(), p.to_string()),
        None => HeaderTarget::Exercise(e.id.clone()),
    })
}

/// Reads submissions in `format` from a whole text. Errors in the file as a
/// whole (no usable header) are returned as `Err`; errors in single records
/// become rows.
pub fn read_submissions(text: &str, format: SubmissionFormat) -> Result<Vec<Row>, String> {
    Ok(rows(
        text.lines().map(str::to_string),
        format,
        &ReadOptions::default(),
    )?
    .collect())
}

/// The rows of a file given line by line (without their line breaks; a
/// trailing carriage return is dropped). Streaming: one record's lines are
/// held at a time. `Err` when a CSV file has no usable header; an empty
/// file has no rows.
pub fn rows<I: Iterator<Item = String>>(
    lines: I,
    format: SubmissionFormat,
    options: &ReadOptions,
) -> Result<Rows<I>, String> {
    let mut source = Lines {
        source: lines,
        pending: VecDeque::new(),
        next_number: 1,
    };
    let inner = match format {
        SubmissionFormat::JsonLines => {
            refuse_csv_header(&mut source, options)?;
            Inner::Json
        }
        SubmissionFormat::Csv => match csv_header(&mut source, options)? {
            Some(Layout::Long(header)) => Inner::Csv(header),
            Some(Layout::Wide(header)) => Inner::Wide(header),
            None => Inner::Done,
        },
    };
    Ok(Rows {
        lines: source,
        inner,
        student: options.student.clone(),
        named: BTreeSet::new(),
        queued: VecDeque::new(),
    })
}

/// How many distinct names [`Rows::students_named`] keeps.
pub const NAMED_KEPT: usize = 1000;

/// Refuses a file read as JSON Lines whose first non-blank line is not a JSON
/// object but a CSV header naming the columns (`student,exercise,part,answer`):
/// a CSV saved with a `.jsonl` name, whose every line would otherwise be an
/// error row saying it is not JSON. The file is not read as CSV instead: its
/// name is what the instructor said it is, and one rename settles it. The
/// lines looked at are given back.
fn refuse_csv_header<I: Iterator<Item = String>>(
    lines: &mut Lines<I>,
    options: &ReadOptions,
) -> Result<(), String> {
    let mut taken = Vec::new();
    let first = loop {
        let Some((number, text)) = lines.next() else {
            break None;
        };
        let blank = text.trim_start_matches('\u{feff}').trim().is_empty();
        let first = (!blank).then(|| text.clone());
        taken.push((number, text));
        if first.is_some() {
            break first;
        }
    };
    lines.give_back(taken);
    let Some(first) = first else {
        return Ok(());
    };
    let text = first.trim_start_matches('\u{feff}').trim_start();
    if text.starts_with('{') || text.len() > MAX_RECORD_BYTES {
        return Ok(());
    }
    let mut header = Lines {
        source: std::iter::once(text.to_string()),
        pending: VecDeque::new(),
        next_number: 1,
    };
    match csv_header(&mut header, options) {
        Ok(Some(_)) => Err(format!(
            "the file is read as JSON Lines (by its name: .jsonl, .ndjson or .json), but its first line `{}` is a CSV header, not a JSON object; is it a CSV file saved with the wrong extension? Rename it to .csv and grade it again",
            crate::syntax::diagnostic::abbreviate(text, 80)
        )),
        _ => Ok(()),
    }
}

/// The rows of a submissions file, in file order (see [`rows`]).
pub struct Rows<I> {
    lines: Lines<I>,
    inner: Inner,
    student: Option<String>,
    /// See [`Rows::students_named`].
    named: BTreeSet<String>,
    /// The rest of a wide record's rows.
    queued: VecDeque<Row>,
}

impl<I> Rows<I> {
    /// For a wide file (one row per student, a column per part), the
    /// headers of its columns that name no part and are not the student's
    /// (`Timestamp`, `Score`), in file order: they are not read. `None` for
    /// a long file.
    pub fn ignored_columns(&self) -> Option<&[String]> {
        match &self.inner {
            Inner::Wide(header) => Some(&header.ignored),
            _ => None,
        }
    }

    /// With [`ReadOptions::student`], the distinct names (trimmed, not
    /// empty) that the file's own student column or key gives in the rows
    /// read so far, the first [`NAMED_KEPT`] of them: every row is graded as
    /// the option's student, and a file naming several students is a
    /// class's, not one student's. Empty without the option.
    pub fn students_named(&self) -> &BTreeSet<String> {
        &self.named
    }
}

enum Inner {
    Csv(Header),
    Wide(WideHeader),
    Json,
    Done,
}

impl<I: Iterator<Item = String>> Iterator for Rows<I> {
    type Item = Row;

    fn next(&mut self) -> Option<Row> {
        if let Some(row) = self.queued.pop_front() {
            return Some(row);
        }
        match &self.inner {
            Inner::Done => None,
            Inner::Json => loop {
                let (line, text) = self.lines.next()?;
                if text.trim().is_empty() {
                    continue;
                }
                return Some(json_row(
                    line,
                    &text,
                    self.student.as_deref(),
                    &mut self.named,
                ));
            },
            Inner::Csv(header) => csv_row(
                &mut self.lines,
                header,
                self.student.as_deref(),
                &mut self.named,
            ),
            Inner::Wide(header) => {
                let rows = wide_rows(
                    &mut self.lines,
                    header,
                    self.student.as_deref(),
                    &mut self.named,
                )?;
                self.queued.extend(rows);
                self.queued.pop_front()
            }
        }
    }
}

/// Physical lines with their numbers, and lines given back to be read
/// again (after a quoted field that may not span them).
struct Lines<I> {
    source: I,
    pending: VecDeque<(usize, String)>,
    next_number: usize,
}

impl<I: Iterator<Item = String>> Lines<I> {
    fn next(&mut self) -> Option<(usize, String)> {
        if let Some(line) = self.pending.pop_front() {
            return Some(line);
        }
        let mut text = self.source.next()?;
        if text.ends_with('\r') {
            text.pop();
        }
        let number = self.next_number;
        self.next_number += 1;
        Some((number, text))
    }

    /// Gives lines back, to be read next, in order.
    fn give_back(&mut self, lines: Vec<(usize, String)>) {
        for line in lines.into_iter().rev() {
            self.pending.push_front(line);
        }
    }
}

/// Where the needed columns are, how many fields a record has and what
/// separates them.
struct Header {
    width: usize,
    separator: u8,
    /// Indices of student (None with `ReadOptions::student`), exercise,
    /// part and answer.
    student: Option<usize>,
    /// The student column that `ReadOptions::student` overrides, if the
    /// file has one (its names are noted: see [`Rows::students_named`]).
    overridden: Option<usize>,
    exercise: usize,
    part: usize,
    answer: usize,
}

/// The separator of a file whose header is `header`: a comma, unless the
/// header has none and has semicolons (what a spreadsheet saves as CSV where
/// the comma is the decimal separator) or tabs (a sheet saved as tab-separated
/// text), which then separate every record's fields.
fn separator_of(header: &str) -> u8 {
    if header.contains(',') {
        b','
    } else if header.contains(';') {
        b';'
    } else if header.contains('\t') {
        b'\t'
    } else {
        b','
    }
}

/// The fields of a CSV file's header (its first non-blank line, without a
/// byte order mark) and the file's separator. `None` for a file with no
/// non-blank line.
fn header_fields<I: Iterator<Item = String>>(
    lines: &mut Lines<I>,
) -> Result<Option<(Vec<String>, u8)>, String> {
    let text = loop {
        match lines.next() {
            None => return Ok(None),
            Some((_, text)) if text.trim_start_matches('\u{feff}').trim().is_empty() => continue,
            Some((_, text)) => break text,
        }
    };
    let text = text.trim_start_matches('\u{feff}');
    if text.len() > MAX_RECORD_BYTES {
        return Err(format!(
            "the first line is longer than {MAX_RECORD_BYTES} bytes, so it is no CSV header (student,exercise,part,answer); is it a file without line breaks?"
        ));
    }
    let separator = separator_of(text);
    let mut scanner = Scanner::new(separator);
    if !scanner.run(text) {
        return Err("the CSV header cannot be read: a quote in it is not closed".to_string());
    }
    Ok(Some((scanner.fields, separator)))
}

/// One record of a CSV file, read by the rules of this module (a quoted field
/// spans lines only when the record it makes is well formed).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Record {
    /// The 1-based line the record starts on.
    pub line: usize,
    /// Its fields; for a record that is not well formed, the fields before the
    /// quote that is not closed.
    pub fields: Vec<String>,
    /// Why the record is not well formed: its first line is then given up, and
    /// reading resumes on the next line.
    pub problem: Option<Problem>,
}

/// The records of a CSV file after its header, skipping blank lines (see
/// [`csv_records`]).
pub struct Records<I> {
    header: Vec<String>,
    separator: u8,
    lines: Lines<I>,
}

impl<I> Records<I> {
    /// The header's fields.
    pub fn header(&self) -> &[String] {
        &self.header
    }
}

impl<I: Iterator<Item = String>> Iterator for Records<I> {
    type Item = Record;

    fn next(&mut self) -> Option<Record> {
        next_record(&mut self.lines, self.header.len(), self.separator)
    }
}

/// Any CSV file with a header (a roster, say) read by the same rules as the
/// submissions, given line by line: its header and the records after it, so
/// that no line is lost and a stray quote never merges lines. `None` for a
/// file with no non-blank line; `Err` when the header cannot be read.
pub fn csv_records<I: Iterator<Item = String>>(lines: I) -> Result<Option<Records<I>>, String> {
    let mut lines = Lines {
        source: lines,
        pending: VecDeque::new(),
        next_number: 1,
    };
    Ok(
        header_fields(&mut lines)?.map(|(header, separator)| Records {
            header,
            separator,
            lines,
        }),
    )
}

/// A name (a student, an exercise or a part id) as every reader takes it:
/// trimmed of spaces (`ann, p3, c5` is common), but only of spaces, so that a
/// leading tab stays visibly odd (`\t=1+1` does not become `=1+1`). Every
/// command that takes a student id (`grade`, `exercises show`, `key` and
/// `sheets`) trims it with this, so they all draw the same numbers.
///
/// A name is also put in Unicode's composed form (NFC): `José` with a
/// precomposed é and with e + a combining accent (NFD, as macOS writes file
/// names and some exports write text) look the same and are the same
/// student, with the same draw and the same sheet. ASCII names, nearly all,
/// are returned as they are.
pub fn trim_name(name: &str) -> std::borrow::Cow<'_, str> {
    use unicode_normalization::UnicodeNormalization;
    let trimmed = name.trim_matches(' ');
    if trimmed.is_ascii() || unicode_normalization::is_nfc(trimmed) {
        std::borrow::Cow::Borrowed(trimmed)
    } else {
        std::borrow::Cow::Owned(trimmed.nfc().collect())
    }
}

fn csv_header<I: Iterator<Item = String>>(
    lines: &mut Lines<I>,
    options: &ReadOptions,
) -> Result<Option<Layout>, String> {
    let Some((names, separator)) = header_fields(lines)? else {
        return Ok(None);
    };
    if let Some(wide) = wide_header(&names, separator, options)? {
        return Ok(Some(Layout::Wide(wide)));
    }
    let mut found = [None; 4];
    for (slot, column) in found.iter_mut().zip(Column::ALL) {
        let named: Vec<usize> = names
            .iter()
            .enumerate()
            .filter(|(_, n)| n.trim().eq_ignore_ascii_case(column.name()))
            .map(|(i, _)| i + 1)
            .collect();
        if let [first, second, ..] = named[..] {
            return Err(format!(
                "the CSV header names `{}` twice (columns {first} and {second}); which one is meant cannot be known: rename or delete one",
                column.name()
            ));
        }
        *slot = column.position(names.iter().map(String::as_str));
        let optional = column == Column::Student && options.student.is_some();
        if slot.is_none() && !optional {
            let candidates: Vec<&str> = names
                .iter()
                .map(String::as_str)
                .filter(|n| column.synonyms().contains(&header_key(n).as_str()))
                .collect();
            let which = if candidates.len() > 1 {
                format!(
                    "; `{}` could each be it: name one `{}`",
                    candidates.join("`, `"),
                    column.name()
                )
            } else {
                String::new()
            };
            // A header that could be a wide file's, but names no part.
            let wide = if !options.exercises.is_empty()
                && Column::ALL[1..]
                    .iter()
                    .all(|c| c.position(names.iter().map(String::as_str)).is_none())
            {
                " (or, for one row per student, a column per part named by the exercise and part ids, as `p3.c0` or `p3 c0: question`; none names a loaded exercise's part)"
            } else {
                ""
            };
            return Err(format!(
                "the CSV header must name the columns student,exercise,part,answer{wide}; `{}` is missing (found: {}){which}",
                column.name(),
                crate::syntax::diagnostic::abbreviate(&names.join(","), 200)
            ));
        }
    }
    let [student, exercise, part, answer] = found;
    Ok(Some(Layout::Long(Header {
        width: names.len(),
        separator,
        student: student.filter(|_| options.student.is_none()),
        overridden: student.filter(|_| options.student.is_some()),
        exercise: exercise.unwrap_or(0),
        part: part.unwrap_or(0),
        answer: answer.unwrap_or(0),
    })))
}

/// How a CSV file's records are laid out.
enum Layout {
    /// A row per answer: student, exercise, part, answer.
    Long(Header),
    /// A row per student, a column per part.
    Wide(WideHeader),
}

/// The header of a wide file: where the student is, which part each answer
/// column answers, and the columns that name none.
struct WideHeader {
    width: usize,
    separator: u8,
    /// As [`Header::student`].
    student: Option<usize>,
    /// As [`Header::overridden`].
    overridden: Option<usize>,
    /// Each answer column: where, the exercise id and the part id.
    parts: Vec<(usize, String, String)>,
    /// The headers of the columns that name no part, in file order.
    ignored: Vec<String>,
}

/// The header read as a wide file's, when it is one: it names a student
/// (or [`ReadOptions::student`] gives one) but no exercise, part or answer
/// column, and some column names a part of [`ReadOptions::exercises`] (see
/// [`part_of_header`]). `Err` for a column that names an exercise but none
/// of its parts, or two columns naming one part.
fn wide_header(
    names: &[String],
    separator: u8,
    options: &ReadOptions,
) -> Result<Option<WideHeader>, String> {
    let position = |c: Column| c.position(names.iter().map(String::as_str));
    if options.exercises.is_empty() || Column::ALL[1..].iter().any(|&c| position(c).is_some()) {
        return Ok(None);
    }
    let student = position(Column::Student);
    if student.is_none() && options.student.is_none() {
        return Ok(None);
    }
    let mut parts: Vec<(usize, String, String)> = Vec::new();
    let mut ignored = Vec::new();
    for (i, name) in names.iter().enumerate() {
        if Some(i) == student {
            continue;
        }
        match part_of_header(name, &options.exercises) {
            Some(HeaderTarget::Part(exercise, part)) => {
                if let Some((first, ..)) =
                    parts.iter().find(|(_, e, p)| *e == exercise && *p == part)
                {
                    return Err(format!(
                        "the CSV header names part `{part}` of exercise `{exercise}` twice (columns {} `{}` and {} `{}`); which one is meant cannot be known: rename or delete one",
                        first + 1,
                        names[*first].trim().escape_debug(),
                        i + 1,
                        name.trim().escape_debug()
                    ));
                }
                parts.push((i, exercise, part));
            }
            Some(HeaderTarget::Exercise(exercise)) => {
                let known = options
                    .exercises
                    .iter()
                    .find(|e| e.id == exercise)
                    .map(|e| e.parts.join(", "))
                    .unwrap_or_default();
                return Err(format!(
                    "the CSV header's column {} `{}` names exercise `{exercise}` but none of its parts, which are {known}; name the column `{exercise}.PART` (any text may follow, as `{exercise}.PART: question`)",
                    i + 1,
                    crate::syntax::diagnostic::abbreviate(name.trim(), 80)
                ));
            }
            None => ignored.push(name.trim().to_string()),
        }
    }
    if parts.is_empty() {
        return Ok(None);
    }
    Ok(Some(WideHeader {
        width: names.len(),
        separator,
        student: student.filter(|_| options.student.is_none()),
        overridden: student.filter(|_| options.student.is_some()),
        parts,
        ignored,
    }))
}

/// The rows of the next record of a wide file, skipping blank lines: one
/// per answer column, all with the record's line (an empty cell is an empty
/// answer, as in a long file), or one error row under the record's student.
fn wide_rows<I: Iterator<Item = String>>(
    lines: &mut Lines<I>,
    header: &WideHeader,
    student: Option<&str>,
    named: &mut BTreeSet<String>,
) -> Option<Vec<Row>> {
    let Record {
        line,
        fields,
        problem,
    } = next_record(lines, header.width, header.separator)?;
    if let Some(name) = header.overridden.and_then(|i| fields.get(i)) {
        note_name(named, name);
    }
    let who = match student {
        Some(s) => Some(s.to_string()),
        None => header
            .student
            .and_then(|i| fields.get(i))
            .map(|s| trim_name(s).to_string()),
    };
    let problem = problem.or_else(|| match fields.len() {
        n if n < header.width => Some(Problem::TooFewCells {
            found: n,
            expected: header.width,
        }),
        n if n > header.width => Some(Problem::TooManyFields {
            found: n,
            expected: header.width,
        }),
        _ if who.as_deref().is_none_or(str::is_empty) => Some(Problem::Empty {
            missing: vec![Column::Student],
            blank: header
                .parts
                .iter()
                .all(|(i, ..)| fields[*i].trim().is_empty()),
        }),
        _ => None,
    });
    if let Some(problem) = problem {
        let mut bad = BadRow::new(problem);
        bad.student = who.filter(|s| !s.is_empty());
        return Some(vec![Row {
            line,
            content: Err(bad),
        }]);
    }
    let who = who.unwrap_or_default();
    Some(
        header
            .parts
            .iter()
            .map(|(i, exercise, part)| Row {
                line,
                content: Ok(Submission {
                    student: who.clone(),
                    exercise: exercise.clone(),
                    part: part.clone(),
                    answer: fields[*i].clone(),
                }),
            })
            .collect(),
    )
}

/// The next CSV record as a row, skipping blank lines.
fn csv_row<I: Iterator<Item = String>>(
    lines: &mut Lines<I>,
    header: &Header,
    student: Option<&str>,
    named: &mut BTreeSet<String>,
) -> Option<Row> {
    let Record {
        line,
        fields,
        problem,
    } = next_record(lines, header.width, header.separator)?;
    if let Some(name) = header.overridden.and_then(|i| fields.get(i)) {
        note_name(named, name);
    }
    let Some(problem) = problem else {
        return Some(record_row(line, fields, header, student));
    };
    // The fields before the quote are kept, to say whose row it is.
    let field = |i: Option<usize>| {
        i.and_then(|i| fields.get(i))
            .map(|s| trim_name(s).to_string())
            .filter(|s| !s.is_empty())
    };
    let bad = BadRow {
        problem,
        student: match student {
            Some(s) => Some(s.to_string()),
            None => field(header.student),
        },
        exercise: field(Some(header.exercise)),
        part: field(Some(header.part)),
    };
    Some(Row {
        line,
        content: Err(bad),
    })
}

/// The next CSV record of a file whose header has `width` fields separated by
/// `separator`, skipping blank lines.
fn next_record<I: Iterator<Item = String>>(
    lines: &mut Lines<I>,
    width: usize,
    separator: u8,
) -> Option<Record> {
    let (line, first) = loop {
        let (line, text) = lines.next()?;
        if !text.trim().is_empty() {
            break (line, text);
        }
    };
    let mut scanner = Scanner::new(separator);
    if first.len() > MAX_RECORD_BYTES {
        // The fields its first bytes hold, to say whose line it is; the
        // last of them may be cut, and is dropped.
        let _ = scanner.run(&first[..crate::syntax::span::floor_boundary(&first, NAMES_SHOWN)]);
        let mut fields = scanner.fields;
        fields.pop();
        return Some(Record {
            line,
            fields,
            problem: Some(Problem::LineTooLong),
        });
    }
    if scanner.run(&first) {
        return Some(Record {
            line,
            fields: scanner.fields,
            problem: None,
        });
    }
    // A quote is open at the end of the line: the field may continue on the
    // next lines, if the record they make is well formed.
    let before = scanner.fields.clone();
    let mut text = first;
    let mut taken: Vec<(usize, String)> = Vec::new();
    let problem = loop {
        let Some((next_line, next)) = lines.next() else {
            break Problem::UnclosedQuote;
        };
        if reads_as_a_row(&next, width, separator) {
            taken.push((next_line, next));
            break Problem::QuoteRunsOn { next: next_line };
        }
        if text.len() + 1 + next.len() > MAX_RECORD_BYTES {
            taken.push((next_line, next));
            break Problem::RecordTooLong;
        }
        text.push('\n');
        text.push_str(&next);
        taken.push((next_line, next));
        if scanner.run(&text) {
            if !scanner.lax && scanner.fields.len() == width {
                return Some(Record {
                    line,
                    fields: scanner.fields,
                    problem: None,
                });
            }
            break Problem::UnclosedQuote;
        }
    };
    lines.give_back(taken);
    Some(Record {
        line,
        fields: before,
        problem: Some(problem),
    })
}

/// How many bytes of a line too long to read are looked at for the student,
/// exercise and part its row is reported under.
const NAMES_SHOWN: usize = 1024;

/// Whether a quoted field may not run onto `line`: it holds a separator
/// between each two of `width` columns, as every row does (see the module's
/// documentation), and at least one.
fn reads_as_a_row(line: &str, width: usize, separator: u8) -> bool {
    line.bytes().filter(|&b| b == separator).count() >= width.saturating_sub(1).max(1)
}

/// Adds a name the file gives to [`Rows::students_named`].
fn note_name(named: &mut BTreeSet<String>, name: &str) {
    let name = trim_name(name);
    if !name.is_empty() && named.len() < NAMED_KEPT && !named.contains(name.as_ref()) {
        named.insert(name.into_owned());
    }
}

/// Student, exercise, part and answer from a record's fields.
fn record_row(line: usize, fields: Vec<String>, header: &Header, student: Option<&str>) -> Row {
    let width = fields.len();
    let mut fields: Vec<Option<String>> = fields.into_iter().map(Some).collect();
    let mut take = |i: usize| fields.get_mut(i).and_then(Option::take);
    let name = |s: String| trim_name(&s).to_string();
    let who = match student {
        Some(s) => Some(s.to_string()),
        None => header.student.and_then(&mut take).map(name),
    };
    let exercise = take(header.exercise).map(name);
    let part = take(header.part).map(name);
    let answer = take(header.answer);
    let problem = if width < header.width {
        Some(Problem::TooFewFields {
            found: width,
            expected: header.width,
        })
    } else if width > header.width {
        Some(Problem::TooManyFields {
            found: width,
            expected: header.width,
        })
    } else {
        let missing: Vec<Column> = [
            (Column::Student, &who),
            (Column::Exercise, &exercise),
            (Column::Part, &part),
        ]
        .into_iter()
        .filter(|(_, v)| v.as_deref().is_none_or(str::is_empty))
        .map(|(c, _)| c)
        .collect();
        let blank = missing.len() == 3 && answer.as_deref().is_none_or(|a| a.trim().is_empty());
        (!missing.is_empty()).then_some(Problem::Empty { missing, blank })
    };
    let content = match (problem, who, exercise, part, answer) {
        (None, Some(student), Some(exercise), Some(part), Some(answer)) => Ok(Submission {
            student,
            exercise,
            part,
            answer,
        }),
        (problem, student, exercise, part, _) => Err(BadRow {
            problem: problem.unwrap_or(Problem::TooFewFields {
                found: width,
                expected: header.width,
            }),
            student: student.filter(|s| !s.is_empty()),
            exercise: exercise.filter(|s| !s.is_empty()),
            part: part.filter(|s| !s.is_empty()),
        }),
    };
    Row { line, content }
}

/// A resumable RFC 4180 field scanner over one record's text, which may
/// grow by whole lines while a quoted field is open.
struct Scanner {
    /// The byte between fields (`,` unless the header says otherwise).
    separator: u8,
    fields: Vec<String>,
    /// The next byte to look at.
    pos: usize,
    /// The quoted field being read, if the scan stopped inside one.
    quoted: Option<Quoted>,
    /// Set when some field's quoting is not RFC 4180.
    lax: bool,
}

struct Quoted {
    /// Where the field's opening quote is.
    raw_start: usize,
    /// The value so far (doubled quotes undone).
    value: String,
    /// The start of the text not yet copied into `value`.
    seg: usize,
}

impl Scanner {
    fn new(separator: u8) -> Scanner {
        Scanner {
            separator,
            fields: Vec::new(),
            pos: 0,
            quoted: None,
            lax: false,
        }
    }

    /// Scans `text` from where the last call stopped. Returns whether the
    /// record is complete (false: the text ends inside a quoted field).
    fn run(&mut self, text: &str) -> bool {
        let b = text.as_bytes();
        let len = b.len();
        let separator = self.separator;
        let find =
            |from: usize, byte: u8| b[from..].iter().position(|&c| c == byte).map(|i| from + i);
        loop {
            if let Some(q) = &mut self.quoted {
                let Some(at) = find(self.pos, b'"') else {
                    self.pos = len;
                    return false;
                };
                if at + 1 < len && b[at + 1] == b'"' {
                    q.value.push_str(&text[q.seg..=at]);
                    self.pos = at + 2;
                    q.seg = self.pos;
                    continue;
                }
                let raw_start = q.raw_start;
                let mut value = std::mem::take(&mut q.value);
                value.push_str(&text[q.seg..at]);
                self.quoted = None;
                self.pos = at + 1;
                if self.pos < len && b[self.pos] != separator {
                    // Text after the closing quote: not RFC 4180. The field is
                    // taken as typed, up to the next separator.
                    self.lax = true;
                    let end = find(self.pos, separator).unwrap_or(len);
                    value = text[raw_start..end].to_string();
                    self.pos = end;
                }
                self.fields.push(value);
            } else if self.pos < len && b[self.pos] == b'"' {
                self.quoted = Some(Quoted {
                    raw_start: self.pos,
                    value: String::new(),
                    seg: self.pos + 1,
                });
                self.pos += 1;
                continue;
            } else {
                let end = find(self.pos, separator).unwrap_or(len);
                let field = &text[self.pos..end];
                if field.contains('"') {
                    self.lax = true;
                }
                self.fields.push(field.to_string());
                self.pos = end;
            }
            // At a separator or the end of the record.
            if self.pos >= len {
                return true;
            }
            self.pos += 1;
            if self.pos == len {
                self.fields.push(String::new());
                return true;
            }
        }
    }
}

/// A JSON Lines line that is an object, read once: its keys and values
/// (a key given twice keeps its last value, as serde_json's own map does)
/// and the keys given twice with different values, at any depth. Read by
/// the submissions reader and by `solve --batch`.
pub struct ObjectLine {
    /// The keys and their (last) values.
    pub map: serde_json::Map<String, serde_json::Value>,
    /// Each key given twice with different values, as a path from the top
    /// (`answer`, `params.m`), in the order met.
    pub repeated: Vec<String>,
}

impl ObjectLine {
    /// Reads `raw` as one JSON object. `Err` when it is not JSON or not an
    /// object.
    pub fn parse(raw: &str) -> Result<ObjectLine, serde_json::Error> {
        serde_json::from_str(raw)
    }
}

impl<'de> serde::Deserialize<'de> for ObjectLine {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visit;
        impl<'de> serde::de::Visitor<'de> for Visit {
            type Value = ObjectLine;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a JSON object")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                access: A,
            ) -> Result<ObjectLine, A::Error> {
                let mut repeated = Vec::new();
                let map = tracked_map(access, "", &mut repeated)?;
                Ok(ObjectLine { map, repeated })
            }
        }
        d.deserialize_map(Visit)
    }
}

/// The entries of a JSON object, each value read by [`Tracked`], and the
/// paths of keys given twice with different values added to `repeated`.
fn tracked_map<'de, A: serde::de::MapAccess<'de>>(
    mut access: A,
    path: &str,
    repeated: &mut Vec<String>,
) -> Result<serde_json::Map<String, serde_json::Value>, A::Error> {
    let mut map = serde_json::Map::new();
    while let Some(key) = access.next_key::<String>()? {
        let here = if path.is_empty() {
            key.clone()
        } else {
            format!("{path}.{key}")
        };
        let value = access.next_value_seed(Tracked {
            path: &here,
            repeated: &mut *repeated,
        })?;
        if map.get(&key).is_some_and(|first| *first != value) {
            repeated.push(here);
        }
        map.insert(key, value);
    }
    Ok(map)
}

/// Reads any JSON value as `serde_json::Value` does, except that keys given
/// twice inside it are recorded (serde_json's map keeps the last silently).
struct Tracked<'a> {
    path: &'a str,
    repeated: &'a mut Vec<String>,
}

impl<'de> serde::de::DeserializeSeed<'de> for Tracked<'_> {
    type Value = serde_json::Value;
    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> serde::de::Visitor<'de> for Tracked<'_> {
    type Value = serde_json::Value;
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a JSON value")
    }
    fn visit_bool<E>(self, v: bool) -> Result<Self::Value, E> {
        Ok(v.into())
    }
    fn visit_i64<E>(self, v: i64) -> Result<Self::Value, E> {
        Ok(v.into())
    }
    fn visit_u64<E>(self, v: u64) -> Result<Self::Value, E> {
        Ok(v.into())
    }
    fn visit_f64<E>(self, v: f64) -> Result<Self::Value, E> {
        Ok(serde_json::Number::from_f64(v).map_or(serde_json::Value::Null, Into::into))
    }
    fn visit_str<E>(self, v: &str) -> Result<Self::Value, E> {
        Ok(v.into())
    }
    fn visit_string<E>(self, v: String) -> Result<Self::Value, E> {
        Ok(v.into())
    }
    fn visit_unit<E>(self) -> Result<Self::Value, E> {
        Ok(serde_json::Value::Null)
    }
    fn visit_none<E>(self) -> Result<Self::Value, E> {
        Ok(serde_json::Value::Null)
    }
    fn visit_some<D: serde::Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        d.deserialize_any(self)
    }
    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let mut items = Vec::new();
        while let Some(item) = seq.next_element_seed(Tracked {
            path: self.path,
            repeated: &mut *self.repeated,
        })? {
            items.push(item);
        }
        Ok(serde_json::Value::Array(items))
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(self, access: A) -> Result<Self::Value, A::Error> {
        Ok(serde_json::Value::Object(tracked_map(
            access,
            self.path,
            self.repeated,
        )?))
    }
}

impl ObjectLine {
    /// The first key of a column (its name or a synonym, as
    /// [`Column::position`] reads them) given twice with different values
    /// (`{"answer": "10.07", "answer": "0"}`): which one the student meant
    /// cannot be known. Other keys, and a value given twice alike, are
    /// harmless.
    fn repeated_column(&self) -> Option<&str> {
        let is_column = |key: &str| {
            Column::ALL.iter().any(|c| {
                key.trim().eq_ignore_ascii_case(c.name())
                    || c.synonyms().contains(&header_key(key).as_str())
            })
        };
        self.repeated
            .iter()
            .map(String::as_str)
            .find(|k| is_column(k))
    }
}

fn json_row(line: usize, raw: &str, student: Option<&str>, named: &mut BTreeSet<String>) -> Row {
    let bad = |problem| {
        let mut bad = BadRow::new(problem);
        bad.student = student.map(str::to_string);
        Err(bad)
    };
    if raw.len() > MAX_RECORD_BYTES {
        return Row {
            line,
            content: bad(Problem::LineTooLong),
        };
    }
    // Parsed once as an object; only a line that is not one is parsed again,
    // to say whether it is JSON at all.
    let content = match serde_json::from_str::<ObjectLine>(raw) {
        Ok(line_object) => {
            let map = &line_object.map;
            let in_file = |column: Column| -> Option<String> {
                let keys = map.keys().map(String::as_str);
                let key = map.keys().nth(column.position(keys)?)?;
                match map.get(key)? {
                    serde_json::Value::String(s) => Some(s.clone()),
                    serde_json::Value::Number(n) => Some(n.to_string()),
                    serde_json::Value::Bool(b) => Some(b.to_string()),
                    _ => None,
                }
            };
            if student.is_some() {
                if let Some(name) = in_file(Column::Student) {
                    note_name(named, &name);
                }
            }
            let get = |column: Column| match (column, student) {
                (Column::Student, Some(s)) => Some(s.to_string()),
                _ => in_file(column),
            };
            let name = |s: String| trim_name(&s).to_string();
            let [who, exercise, part, answer] = Column::ALL.map(get);
            let (who, exercise, part) = (who.map(name), exercise.map(name), part.map(name));
            let absent: Vec<Column> = Column::ALL
                .into_iter()
                .zip([&who, &exercise, &part, &answer])
                .filter(|(_, v)| v.is_none())
                .map(|(c, _)| c)
                .collect();
            let empty: Vec<Column> = Column::ALL[..3]
                .iter()
                .copied()
                .zip([&who, &exercise, &part])
                .filter(|(_, v)| v.as_deref() == Some(""))
                .map(|(c, _)| c)
                .collect();
            // Located, so the part it answers is not also reported missing.
            if let Some(key) = line_object.repeated_column() {
                return Row {
                    line,
                    content: Err(BadRow {
                        problem: Problem::RepeatedKey {
                            key: key.to_string(),
                        },
                        student: who.filter(|s| !s.is_empty()),
                        exercise: exercise.filter(|s| !s.is_empty()),
                        part: part.filter(|s| !s.is_empty()),
                    }),
                };
            }
            match (who, exercise, part, answer) {
                (Some(student), Some(exercise), Some(part), Some(answer)) if empty.is_empty() => {
                    Ok(Submission {
                        student,
                        exercise,
                        part,
                        answer,
                    })
                }
                (who, exercise, part, answer) => Err(BadRow {
                    problem: if absent.is_empty() {
                        let blank = empty.len() == 3
                            && answer.as_deref().is_none_or(|a| a.trim().is_empty());
                        Problem::Empty {
                            missing: empty,
                            blank,
                        }
                    } else {
                        Problem::MissingKeys { missing: absent }
                    },
                    student: who.filter(|s| !s.is_empty()),
                    exercise: exercise.filter(|s| !s.is_empty()),
                    part: part.filter(|s| !s.is_empty()),
                }),
            }
        }
        Err(first) => match serde_json::from_str::<serde_json::Value>(raw) {
            _ if too_deep(&first) => too_deep_row(raw, student),
            Ok(_) => bad(Problem::NotObject),
            Err(e) if too_deep(&e) => too_deep_row(raw, student),
            Err(e) => bad(Problem::NotJson {
                message: e.to_string(),
            }),
        },
    };
    Row { line, content }
}

/// Whether serde_json refused a line for its nesting. Its error kinds do not
/// tell this one apart (it is a syntax error), its message does.
fn too_deep(e: &serde_json::Error) -> bool {
    e.to_string().starts_with("recursion limit exceeded")
}

/// The error row of a line nested too deeply, under whoever its top-level
/// keys name, so that the student's row is theirs and its part is not also
/// reported missing.
fn too_deep_row(raw: &str, student: Option<&str>) -> Result<Submission, BadRow> {
    let mut bad = BadRow::new(Problem::TooDeep);
    let keys = serde_json::from_str::<ShallowLine>(raw)
        .map(|line| line.0)
        .unwrap_or_default();
    let get = |column: Column| -> Option<String> {
        let at = column.position(keys.iter().map(|(k, _)| k.as_str()))?;
        let value = keys.get(at)?.1.as_deref()?;
        Some(trim_name(value).to_string()).filter(|s| !s.is_empty())
    };
    bad.student = student.map(str::to_string).or_else(|| get(Column::Student));
    bad.exercise = get(Column::Exercise);
    bad.part = get(Column::Part);
    Err(bad)
}

/// A JSON object's top-level keys and their values when they are text (a
/// string, number or boolean), read without descending into arrays and
/// objects: those are skipped by serde_json's iterative skipping, which has no
/// depth limit, so a line too deep to read whole still says whose it is.
struct ShallowLine(Vec<(String, Option<String>)>);

impl<'de> serde::Deserialize<'de> for ShallowLine {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visit;
        impl<'de> serde::de::Visitor<'de> for Visit {
            type Value = ShallowLine;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a JSON object")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut access: A,
            ) -> Result<ShallowLine, A::Error> {
                let mut keys = Vec::new();
                while let Some(key) = access.next_key::<String>()? {
                    let Scalar(value) = access.next_value()?;
                    keys.push((key, value));
                }
                Ok(ShallowLine(keys))
            }
        }
        d.deserialize_map(Visit)
    }
}

/// A value as text when it is a string, number or boolean; `None` for
/// anything else, whose contents are skipped unread.
struct Scalar(Option<String>);

impl<'de> serde::Deserialize<'de> for Scalar {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::IgnoredAny;
        struct Visit;
        impl<'de> serde::de::Visitor<'de> for Visit {
            type Value = Scalar;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a JSON value")
            }
            fn visit_str<E>(self, v: &str) -> Result<Scalar, E> {
                Ok(Scalar(Some(v.to_string())))
            }
            fn visit_bool<E>(self, v: bool) -> Result<Scalar, E> {
                Ok(Scalar(Some(v.to_string())))
            }
            fn visit_i64<E>(self, v: i64) -> Result<Scalar, E> {
                Ok(Scalar(Some(v.to_string())))
            }
            fn visit_u64<E>(self, v: u64) -> Result<Scalar, E> {
                Ok(Scalar(Some(v.to_string())))
            }
            fn visit_f64<E>(self, v: f64) -> Result<Scalar, E> {
                // As serde_json writes a number, like the full reading.
                Ok(Scalar(
                    serde_json::Number::from_f64(v).map(|n| n.to_string()),
                ))
            }
            fn visit_unit<E>(self) -> Result<Scalar, E> {
                Ok(Scalar(None))
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<Scalar, A::Error> {
                while seq.next_element::<IgnoredAny>()?.is_some() {}
                Ok(Scalar(None))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> Result<Scalar, A::Error> {
                while map.next_entry::<IgnoredAny, IgnoredAny>()?.is_some() {}
                Ok(Scalar(None))
            }
        }
        d.deserialize_any(Visit)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scan(text: &str) -> (Vec<String>, bool, bool) {
        let mut s = Scanner::new(b',');
        let complete = s.run(text);
        (s.fields, complete, !s.lax)
    }

    #[test]
    fn scanner_follows_rfc_4180_and_keeps_lax_fields_as_typed() {
        let v = |items: &[&str]| items.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert_eq!(scan("a,b,,"), (v(&["a", "b", "", ""]), true, true));
        assert_eq!(scan(r#""a,1","x""y""#), (v(&["a,1", "x\"y"]), true, true));
        assert_eq!(scan(r#"10",x"#), (v(&["10\"", "x"]), true, false));
        assert_eq!(scan(r#""a"b,c"#), (v(&["\"a\"b", "c"]), true, false));
        assert!(!scan(r#"a,"open"#).1);
        assert_eq!(scan(""), (v(&[""]), true, true));
    }

    #[test]
    fn a_record_may_continue_over_lines() {
        let mut s = Scanner::new(b',');
        let mut text = String::from("ann,p3,\"one");
        assert!(!s.run(&text));
        text.push_str("\ntwo\",x");
        assert!(s.run(&text));
        assert_eq!(s.fields, ["ann", "p3", "one\ntwo", "x"]);
        assert!(!s.lax);
    }
}
