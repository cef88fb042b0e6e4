//! Reading a class's submissions: CSV with a header naming `student`,
//! `exercise`, `part` and `answer` (RFC 4180 quoting; other columns are
//! ignored), or JSON Lines with those keys. A line that cannot be read
//! becomes a [`Row`] with its reason, never a lost line.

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

/// One line of the submissions file: an answer, or why it could not be read
/// (with whatever could be recovered of who sent it).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Row {
    /// The 1-based line (record start) in the file.
    pub line: usize,
    /// The submission, or the reason it is unreadable.
    pub content: Result<Submission, BadRow>,
}

/// An unreadable line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BadRow {
    /// Why.
    pub reason: String,
    /// The student, if it could be read.
    pub student: Option<String>,
    /// The exercise, if it could be read.
    pub exercise: Option<String>,
    /// The part, if it could be read.
    pub part: Option<String>,
}

/// The two formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SubmissionFormat {
    /// Comma-separated values with a header.
    Csv,
    /// One JSON object per line.
    JsonLines,
}

/// Guesses the format from the file name, then from the first character.
pub fn detect_format(name: &str, text: &str) -> SubmissionFormat {
    let lower = name.to_lowercase();
    if lower.ends_with(".jsonl") || lower.ends_with(".ndjson") || lower.ends_with(".json") {
        return SubmissionFormat::JsonLines;
    }
    if lower.ends_with(".csv") {
        return SubmissionFormat::Csv;
    }
    match text.trim_start().chars().next() {
        Some('{') => SubmissionFormat::JsonLines,
        _ => SubmissionFormat::Csv,
    }
}

/// Reads submissions in `format`. Errors in the file as a whole (no usable
/// header) are returned as `Err`; errors in single lines become rows.
pub fn read_submissions(text: &str, format: SubmissionFormat) -> Result<Vec<Row>, String> {
    match format {
        SubmissionFormat::Csv => read_csv(text),
        SubmissionFormat::JsonLines => Ok(read_json_lines(text)),
    }
}

const COLUMNS: [&str; 4] = ["student", "exercise", "part", "answer"];

fn read_csv(text: &str) -> Result<Vec<Row>, String> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut reader = csv::ReaderBuilder::new()
        .flexible(true)
        .has_headers(true)
        .from_reader(text.as_bytes());
    let headers = reader
        .headers()
        .map_err(|e| format!("the CSV header cannot be read: {e}"))?
        .clone();
    let position = |name: &str| {
        headers
            .iter()
            .position(|h| h.trim().eq_ignore_ascii_case(name))
    };
    let mut index = [0usize; 4];
    for (slot, name) in index.iter_mut().zip(COLUMNS) {
        *slot = position(name).ok_or_else(|| {
            format!(
                "the CSV header must name the columns student,exercise,part,answer; `{name}` is missing (found: {})",
                headers.iter().collect::<Vec<_>>().join(",")
            )
        })?;
    }
    let mut rows = Vec::new();
    let mut record = csv::StringRecord::new();
    // A broken line (an unterminated quote, most often) would swallow the
    // lines after it into one field. Such a record becomes an error row for
    // its first line, and reading resumes on the next line with a fresh
    // reader; `base` is where that reader starts in the text and
    // `line_base` the line number of its first line.
    let body_start = reader.position().byte() as usize;
    let mut base = body_start;
    let mut line_base = reader.position().line() as usize;
    let mut reader = body_reader(&text[base..]);
    loop {
        let line_here = line_base + reader.position().line() as usize - 1;
        match reader.read_record(&mut record) {
            Ok(false) => break,
            Ok(true) => {
                let start = record.position().map(|p| p.byte() as usize).unwrap_or(0);
                let line =
                    line_base + record.position().map(|p| p.line() as usize).unwrap_or(1) - 1;
                if record.iter().all(|f| f.trim().is_empty()) {
                    continue;
                }
                let spans_lines = record.iter().any(|f| f.contains('\n'));
                if spans_lines && record.len() != headers.len() {
                    rows.push(Row {
                        line,
                        content: Err(BadRow {
                            reason: format!("line {line} is not valid CSV (a quote is not closed); the lines after it are read on their own"),
                            student: None,
                            exercise: None,
                            part: None,
                        }),
                    });
                    let absolute = base + start;
                    let Some(next) = text[absolute..].find('\n').map(|i| absolute + i + 1) else {
                        break;
                    };
                    base = next;
                    line_base = line + 1;
                    reader = body_reader(&text[base..]);
                    continue;
                }
                let field = |i: usize| record.get(i).map(|s| s.to_string());
                let [s, e, p, a] = index.map(field);
                // More fields than the header names is an unquoted comma
                // (in an answer, most likely): grading the fields that happen
                // to line up would grade a truncated answer, so it is a bad
                // row like a short one.
                let whole = record.len() == headers.len();
                let content = match (s, e, p, a) {
                    (Some(student), Some(exercise), Some(part), Some(answer))
                        if whole && !student.trim().is_empty() =>
                    {
                        Ok(Submission {
                            student: student.trim().to_string(),
                            exercise: exercise.trim().to_string(),
                            part: part.trim().to_string(),
                            answer,
                        })
                    }
                    (student, exercise, part, _) => Err(BadRow {
                        reason: if record.len() > headers.len() {
                            format!(
                                "line {line} has {} fields where the header has {}; quote answers that contain commas (\"2*exp(-t), …\")",
                                record.len(),
                                headers.len()
                            )
                        } else if record.len() < headers.len() {
                            format!(
                                "line {line} has {} fields where the header has {}; each line needs a student, an exercise, a part and an answer (which may be empty)",
                                record.len(),
                                headers.len()
                            )
                        } else {
                            format!("line {line} names no student")
                        },
                        student: student.filter(|s| !s.trim().is_empty()),
                        exercise,
                        part,
                    }),
                };
                rows.push(Row { line, content });
            }
            Err(e) => {
                let line = e
                    .position()
                    .map(|p| line_base + p.line() as usize - 1)
                    .unwrap_or(line_here);
                rows.push(Row {
                    line,
                    content: Err(BadRow {
                        reason: format!("line {line} is not valid CSV: {e}"),
                        student: None,
                        exercise: None,
                        part: None,
                    }),
                });
                // Resume on the line after the error.
                let absolute = e
                    .position()
                    .map(|p| base + p.byte() as usize)
                    .unwrap_or(text.len());
                let Some(next) = text
                    .get(absolute..)
                    .and_then(|rest| rest.find('\n'))
                    .map(|i| absolute + i + 1)
                else {
                    break;
                };
                base = next;
                line_base = line + 1;
                reader = body_reader(&text[base..]);
            }
        }
    }
    Ok(rows)
}

/// A reader for the lines after the header (no header of its own).
fn body_reader(text: &str) -> csv::Reader<&[u8]> {
    csv::ReaderBuilder::new()
        .flexible(true)
        .has_headers(false)
        .from_reader(text.as_bytes())
}

fn read_json_lines(text: &str) -> Vec<Row> {
    let mut rows = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        if raw.trim().is_empty() {
            continue;
        }
        let content = match serde_json::from_str::<serde_json::Value>(raw) {
            Ok(serde_json::Value::Object(map)) => {
                let get = |k: &str| -> Option<String> {
                    match map.get(k)? {
                        serde_json::Value::String(s) => Some(s.clone()),
                        serde_json::Value::Number(n) => Some(n.to_string()),
                        serde_json::Value::Bool(b) => Some(b.to_string()),
                        _ => None,
                    }
                };
                match (get("student"), get("exercise"), get("part"), get("answer")) {
                    (Some(student), Some(exercise), Some(part), Some(answer))
                        if !student.trim().is_empty() =>
                    {
                        Ok(Submission {
                            student: student.trim().to_string(),
                            exercise: exercise.trim().to_string(),
                            part: part.trim().to_string(),
                            answer,
                        })
                    }
                    (student, exercise, part, _) => {
                        let missing: Vec<&str> = COLUMNS
                            .iter()
                            .copied()
                            .filter(|k| get(k).is_none())
                            .collect();
                        Err(BadRow {
                            reason: format!("line {line} lacks {} (each line needs student, exercise, part and answer as strings)", missing.join(", ")),
                            student: student.filter(|s| !s.trim().is_empty()),
                            exercise,
                            part,
                        })
                    }
                }
            }
            Ok(_) => Err(BadRow {
                reason: format!("line {line} is not a JSON object"),
                student: None,
                exercise: None,
                part: None,
            }),
            Err(e) => Err(BadRow {
                reason: format!("line {line} is not valid JSON: {e}"),
                student: None,
                exercise: None,
                part: None,
            }),
        };
        rows.push(Row { line, content });
    }
    rows
}
