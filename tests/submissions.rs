//! Reading submissions: every physical line that starts a record gets its
//! row. Stray quotes (in every column and position) spoil only their own
//! line; a quoted field spans lines only when the record it makes is well
//! formed; `,,,` rows and blank students are error rows that say what is
//! missing.

use oscillate::grade::submission::{
    read_submissions, rows, Column, Problem, ReadOptions, Row, SubmissionFormat,
};

const HEADER: &str = "student,exercise,part,answer\n";

fn csv(body: &str) -> Vec<Row> {
    csv_with(HEADER, body)
}

fn csv_with(header: &str, body: &str) -> Vec<Row> {
    read_submissions(&format!("{header}{body}"), SubmissionFormat::Csv).expect("header")
}

#[track_caller]
fn ok(row: &Row) -> (&str, &str, &str, &str) {
    let s = row.content.as_ref().unwrap_or_else(|bad| panic!("{bad:?}"));
    (&s.student, &s.exercise, &s.part, &s.answer)
}

#[track_caller]
fn problem(row: &Row) -> &Problem {
    &row.content.as_ref().expect_err("an error row").problem
}

#[test]
fn an_unclosed_quote_spoils_only_its_line() {
    // The issue's case: with no later quote every following line vanished.
    let rows = csv("alice,p3,c0,\"10cos(t)\nbob,p3,c0,10*cos(t)\ncarol,p3,c0,10 cos t\n");
    assert_eq!(rows.len(), 3, "{rows:#?}");
    assert_eq!(
        (rows[0].line, problem(&rows[0])),
        (2, &Problem::QuoteRunsOn { next: 3 })
    );
    assert_eq!(
        (rows[1].line, ok(&rows[1])),
        (3, ("bob", "p3", "c0", "10*cos(t)"))
    );
    assert_eq!(
        (rows[2].line, ok(&rows[2])),
        (4, ("carol", "p3", "c0", "10 cos t"))
    );
    // With a later quoted field, the stray quote would pair with it.
    let rows = csv("alice,p3,c0,\"10cos(t)\nbob,p3,c0,\"10*cos(t)\"\ncarol,p3,c0,\"x\"\n");
    assert_eq!(rows.len(), 3);
    assert!(rows[0].content.is_err());
    assert_eq!(ok(&rows[1]), ("bob", "p3", "c0", "10*cos(t)"));
    assert_eq!(ok(&rows[2]), ("carol", "p3", "c0", "x"));
    // At the end of the file: an error row, with the student kept.
    let rows = csv("ann,p3,c0,\"10cos(t)");
    assert_eq!(rows.len(), 1);
    assert_eq!(problem(&rows[0]), &Problem::UnclosedQuote);
    assert!(rows[0]
        .content
        .as_ref()
        .unwrap_err()
        .reason(2)
        .starts_with("line 2 is not valid CSV"));
}

#[test]
fn quoted_fields_may_hold_commas_and_line_breaks() {
    let rows = csv(
        "ann,p3,c5,\"exp(-t)*(1,2)\"\nbob,p1,g,\"10.07\n\"\ncy,p1,g,\"x(t) = 10 \"\"cos\"\"(t)\"\n",
    );
    assert_eq!(rows.len(), 3);
    assert_eq!(ok(&rows[0]).3, "exp(-t)*(1,2)");
    assert_eq!((rows[1].line, ok(&rows[1]).3), (3, "10.07\n"));
    assert_eq!((rows[2].line, ok(&rows[2]).3), (5, "x(t) = 10 \"cos\"(t)"));
}

#[test]
fn a_multi_line_answer_may_have_columns_after_it() {
    // A spreadsheet's export with a timestamp after the answer: the rest of
    // the answer's cell holds the timestamp's comma, but not a row's four
    // (its line break reads as `\n`, as every line break of a cell does).
    let rows = csv_with(
        "student,exercise,part,answer,submitted\n",
        "ann,p3,c0,\"over\r\ndamped\",2026-01-01\nbob,p3,c0,10*cos(t),2026-01-02\n",
    );
    assert_eq!(rows.len(), 2, "{rows:#?}");
    assert_eq!(
        (rows[0].line, ok(&rows[0])),
        (2, ("ann", "p3", "c0", "over\ndamped"))
    );
    assert_eq!(
        (rows[1].line, ok(&rows[1])),
        (4, ("bob", "p3", "c0", "10*cos(t)"))
    );
    // A stray quote there still stops at the next row, which has all four
    // commas.
    let rows = csv_with(
        "student,exercise,part,answer,submitted\n",
        "ann,p3,c0,\"10cos(t),2026-01-01\nbob,p3,c0,10*cos(t),2026-01-02\n",
    );
    assert_eq!(rows.len(), 2, "{rows:#?}");
    assert_eq!(problem(&rows[0]), &Problem::QuoteRunsOn { next: 3 });
    assert_eq!(ok(&rows[1]).0, "bob");
}

#[test]
fn a_header_without_commas_may_separate_by_semicolons_or_tabs() {
    // What a spreadsheet saves as CSV where the comma is the decimal
    // separator, and a sheet saved as tab-separated text.
    let rows = csv_with(
        "\u{feff}Student;Exercise;Part;Answer\n",
        "ann;p3;c0;\"-1; -2\"\nbob;p3;c0;exp(-t)*(1,2)\ncy;p3;c0\n",
    );
    assert_eq!(rows.len(), 3, "{rows:#?}");
    assert_eq!(ok(&rows[0]), ("ann", "p3", "c0", "-1; -2"));
    assert_eq!(ok(&rows[1]), ("bob", "p3", "c0", "exp(-t)*(1,2)"));
    assert_eq!(
        problem(&rows[2]),
        &Problem::TooFewFields {
            found: 3,
            expected: 4
        }
    );
    let rows = csv_with(
        "student\texercise\tpart\tanswer\n",
        "ann\tp3\tc0\t10 cos t\n",
    );
    assert_eq!(ok(&rows[0]), ("ann", "p3", "c0", "10 cos t"));
    // A stray quote in a semicolon file stops at the next row, as in a comma
    // file.
    let rows = csv_with(
        "student;exercise;part;answer\n",
        "ann;p3;c0;\"10cos(t)\nbob;p3;c0;1\n",
    );
    assert_eq!(problem(&rows[0]), &Problem::QuoteRunsOn { next: 3 });
    assert_eq!(ok(&rows[1]).0, "bob");
    // A header with a comma is comma-separated, whatever else it holds.
    let rows = csv_with("student,exercise,part,answer,note;x\n", "ann,p3,c0,1;2,n\n");
    assert_eq!(ok(&rows[0]).3, "1;2");
}

#[test]
fn a_multi_line_field_that_is_not_well_formed_is_an_error_row() {
    // Well formed by RFC 4180, but the line it runs onto is a row of its own
    // (two stray quotes): both lines are kept.
    let rows = csv("ann,p3,c0,\"10cos(t)\nbob,p3,c0,10*cos(t)\"\n");
    assert_eq!(rows.len(), 2, "{rows:#?}");
    assert_eq!(problem(&rows[0]), &Problem::QuoteRunsOn { next: 3 });
    assert_eq!(ok(&rows[1]), ("bob", "p3", "c0", "10*cos(t)\""));
    // Text after a closing quote on a later line: not RFC 4180.
    let rows = csv("ann,p3,c0,\"10\ncos\"(t)\nbob,p3,c0,1\n");
    assert_eq!(problem(&rows[0]), &Problem::UnclosedQuote);
    assert_eq!(rows.len(), 3, "line 3 is read again on its own: {rows:#?}");
    assert_eq!(rows[1].line, 3);
    assert_eq!(ok(&rows[2]).0, "bob");
    // The wrong number of fields.
    let rows = csv("ann,p3,\"c0\nx\"\nbob,p3,c0,1\n");
    assert_eq!(problem(&rows[0]), &Problem::UnclosedQuote);
    assert_eq!(ok(rows.last().unwrap()).0, "bob");
}

#[test]
fn an_open_quote_looks_ahead_a_bounded_distance() {
    // Lines without commas are what a multi-line answer continues with, so
    // an open quote before many of them stops at the size limit.
    let filler = "t\n".repeat(60_000);
    let rows = csv(&format!("ann,p3,c0,\"10cos(t)\n{filler}bob,p3,c0,1\n"));
    assert_eq!(problem(&rows[0]), &Problem::RecordTooLong);
    assert_eq!(rows.len(), 60_002, "every filler line is a row");
    assert_eq!(ok(rows.last().unwrap()).0, "bob");
}

#[test]
fn quotes_in_a_one_line_record_are_taken_as_typed() {
    let rows = csv("ann,p3,c0,10\"cos(t)\nbob,p3,c0,\"10\"cos(t)\n");
    assert_eq!(ok(&rows[0]).3, "10\"cos(t)");
    assert_eq!(ok(&rows[1]).3, "\"10\"cos(t)");
}

#[test]
fn empty_fields_are_error_rows_that_say_what_is_missing() {
    let rows = csv(",,,\nann,,c5,1\n,p3,c5,1\n  \n\nann, p3 , c5 ,\n");
    assert_eq!(rows.len(), 4, "blank lines are not records: {rows:#?}");
    assert_eq!(
        problem(&rows[0]),
        &Problem::Empty {
            missing: vec![Column::Student, Column::Exercise, Column::Part],
            blank: true
        }
    );
    let reason = rows[0].content.as_ref().unwrap_err().reason(2);
    assert_eq!(
        reason,
        "line 2 names no student, exercise or part and gives no answer: it holds nothing but separators"
    );
    assert_eq!(
        rows[1].content.as_ref().unwrap_err().reason(3),
        "line 3 names no exercise"
    );
    let bad = rows[1].content.as_ref().unwrap_err();
    assert_eq!(bad.student.as_deref(), Some("ann"));
    assert_eq!(
        rows[2].content.as_ref().unwrap_err().reason(4),
        "line 4 names no student"
    );
    // Spaces around names are dropped; an empty answer is an answer.
    assert_eq!(ok(&rows[3]), ("ann", "p3", "c5", ""));
}

#[test]
fn names_keep_their_tabs() {
    // Trimming a tab would turn `\t=1+1` into the formula `=1+1`.
    let rows = csv("\t=1+1,p3,c5,1\n");
    assert_eq!(ok(&rows[0]).0, "\t=1+1");
}

#[test]
fn short_and_long_rows_are_error_rows_with_their_student() {
    let rows = csv("ann,p3\nbob,p3,c5,1,2\n");
    assert_eq!(rows.len(), 2);
    assert_eq!(
        problem(&rows[0]),
        &Problem::TooFewFields {
            found: 2,
            expected: 4
        }
    );
    assert_eq!(
        problem(&rows[1]),
        &Problem::TooManyFields {
            found: 5,
            expected: 4
        }
    );
    for (row, who) in rows.iter().zip(["ann", "bob"]) {
        let bad = row.content.as_ref().unwrap_err();
        assert_eq!(bad.student.as_deref(), Some(who));
    }
}

#[test]
fn json_lines_blank_and_missing_keys_say_what_is_missing() {
    let text = [
        r#"{"student": "", "exercise": "p3", "part": "c5", "answer": "1"}"#,
        r#"{"student": "  ", "exercise": "", "part": "c5", "answer": "1"}"#,
        r#"{"exercise": "p3", "answer": [1]}"#,
        r#"{"student": "ann", "exercise": "p3", "part": "c5", "answer": 2}"#,
    ]
    .join("\n");
    let rows = read_submissions(&text, SubmissionFormat::JsonLines).unwrap();
    let reasons: Vec<String> = rows
        .iter()
        .map(|r| match &r.content {
            Ok(s) => format!("ok {}", s.answer),
            Err(bad) => bad.reason(r.line),
        })
        .collect();
    assert_eq!(
        reasons,
        [
            "line 1 names no student",
            "line 2 names no student or exercise",
            "line 3 lacks student, part and answer (each line needs student, exercise, part and answer as strings)",
            "ok 2",
        ]
    );
}

#[test]
fn one_students_file_needs_no_student_column() {
    let options = ReadOptions {
        student: Some("ann".to_string()),
        ..ReadOptions::default()
    };
    let lines = ["exercise,part,answer", "p1,g,10.07", ",,"].map(str::to_string);
    let rows: Vec<Row> = rows(lines.into_iter(), SubmissionFormat::Csv, &options)
        .unwrap()
        .collect();
    assert_eq!(ok(&rows[0]), ("ann", "p1", "g", "10.07"));
    assert_eq!(
        problem(&rows[1]),
        &Problem::Empty {
            missing: vec![Column::Exercise, Column::Part],
            blank: false
        }
    );
    // Without the option the column is required.
    let err = read_submissions("exercise,part,answer\np1,g,1\n", SubmissionFormat::Csv);
    assert!(err.unwrap_err().contains("`student` is missing"));
}

#[test]
fn an_empty_file_has_no_rows_and_a_bom_is_dropped() {
    assert!(read_submissions("", SubmissionFormat::Csv)
        .unwrap()
        .is_empty());
    assert!(read_submissions("\n \n", SubmissionFormat::Csv)
        .unwrap()
        .is_empty());
    let rows = read_submissions(
        "\u{feff}student,exercise,part,answer\r\nann,p1,g,1\r\n",
        SubmissionFormat::Csv,
    )
    .unwrap();
    assert_eq!(ok(&rows[0]), ("ann", "p1", "g", "1"));
}

mod properties {
    use super::HEADER;
    use oscillate::grade::submission::{read_submissions, SubmissionFormat};
    use proptest::prelude::*;

    /// A field's text: letters, digits, operators, spaces, commas, quotes.
    fn text(min: usize) -> impl Strategy<Value = String> {
        proptest::collection::vec(
            prop_oneof![
                4 => proptest::char::range('a', 'z'),
                1 => Just('1'),
                1 => Just('*'),
                1 => Just('('),
                1 => Just(')'),
                1 => Just(' '),
                1 => Just(','),
                1 => Just('"'),
                1 => Just('é'),
            ],
            min..10,
        )
        .prop_map(|chars| chars.into_iter().collect())
    }

    fn name() -> impl Strategy<Value = String> {
        text(1)
            .prop_map(|s| s.trim_matches(' ').to_string())
            .prop_filter("not empty", |s| !s.is_empty())
    }

    /// RFC 4180, as a spreadsheet writes it.
    fn quote(field: &str) -> String {
        if field.contains([',', '"']) {
            format!("\"{}\"", field.replace('"', "\"\""))
        } else {
            field.to_string()
        }
    }

    type Record = (String, String, String, String);

    fn record() -> impl Strategy<Value = Record> {
        (name(), name(), name(), text(0))
    }

    fn line_of(r: &Record) -> String {
        [&r.0, &r.1, &r.2, &r.3].map(|f| quote(f)).join(",")
    }

    /// A stray quote: a line and a character position in it (as fractions,
    /// so they fit whatever was generated).
    fn strays() -> impl Strategy<Value = Vec<(f64, f64)>> {
        proptest::collection::vec((0.0..1.0f64, 0.0..=1.0f64), 1..4)
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 512, rng_seed: proptest::test_runner::RngSeed::Fixed(0x05c1_11a7e), ..ProptestConfig::default() })]

        /// Well-formed records read back exactly.
        #[test]
        fn records_round_trip(records in proptest::collection::vec(record(), 1..12)) {
            let body: Vec<String> = records.iter().map(line_of).collect();
            let text = format!("{HEADER}{}\n", body.join("\n"));
            let rows = read_submissions(&text, SubmissionFormat::Csv).unwrap();
            prop_assert_eq!(rows.len(), records.len());
            for (i, (row, r)) in rows.iter().zip(&records).enumerate() {
                let s = row.content.as_ref().map_err(|b| TestCaseError::fail(format!("{b:?}")))?;
                prop_assert_eq!(row.line, i + 2);
                prop_assert_eq!((&s.student, &s.exercise, &s.part, &s.answer), (&r.0, &r.1, &r.2, &r.3));
            }
        }

        /// Stray quotes anywhere (any line, any column, any position, one to
        /// three of them): every line still gets exactly one row, and every
        /// line without a stray quote reads exactly as written.
        #[test]
        fn stray_quotes_spoil_only_their_lines(
            records in proptest::collection::vec(record(), 1..12),
            strays in strays(),
        ) {
            let mut body: Vec<String> = records.iter().map(line_of).collect();
            let mut spoilt = std::collections::BTreeSet::new();
            for (which, at) in strays {
                let i = ((which * body.len() as f64) as usize).min(body.len() - 1);
                let chars: Vec<char> = body[i].chars().collect();
                let k = ((at * chars.len() as f64) as usize).min(chars.len());
                let mut line: String = chars[..k].iter().collect();
                line.push('"');
                line.extend(&chars[k..]);
                body[i] = line;
                spoilt.insert(i);
            }
            let text = format!("{HEADER}{}\n", body.join("\n"));
            let rows = read_submissions(&text, SubmissionFormat::Csv).unwrap();
            let lines: Vec<usize> = rows.iter().map(|r| r.line).collect();
            let expected: Vec<usize> = (2..body.len() + 2).collect();
            prop_assert_eq!(lines, expected, "{}", text);
            for (i, (row, r)) in rows.iter().zip(&records).enumerate() {
                if spoilt.contains(&i) {
                    continue;
                }
                let s = row.content.as_ref().map_err(|b| TestCaseError::fail(format!("line {}: {b:?}\n{text}", i + 2)))?;
                prop_assert_eq!((&s.student, &s.exercise, &s.part, &s.answer), (&r.0, &r.1, &r.2, &r.3));
            }
        }

        /// Answers with line breaks (comma-free continuations, as a
        /// spreadsheet writes a cell with Alt-Enter) are kept whole.
        #[test]
        fn multi_line_answers_survive(
            records in proptest::collection::vec(record(), 1..6),
            breaks in proptest::collection::vec(0.0..1.0f64, 1..6),
        ) {
            let mut records = records;
            for (r, at) in records.iter_mut().zip(&breaks) {
                let plain: String = r.3.chars().filter(|&c| c != ',').collect();
                let k = ((at * plain.chars().count() as f64) as usize).min(plain.chars().count());
                let mut a: String = plain.chars().take(k).collect();
                a.push('\n');
                a.extend(plain.chars().skip(k));
                r.3 = a;
            }
            let body: Vec<String> = records
                .iter()
                .map(|r| [quote(&r.0), quote(&r.1), quote(&r.2), format!("\"{}\"", r.3.replace('"', "\"\""))].join(","))
                .collect();
            let text = format!("{HEADER}{}\n", body.join("\n"));
            let rows = read_submissions(&text, SubmissionFormat::Csv).unwrap();
            prop_assert_eq!(rows.len(), records.len(), "{}", text);
            for (row, r) in rows.iter().zip(&records) {
                let s = row.content.as_ref().map_err(|b| TestCaseError::fail(format!("{b:?}\n{text}")))?;
                prop_assert_eq!(&s.answer, &r.3);
            }
        }

        /// Any JSON Lines text: one row per non-blank line, in order.
        #[test]
        fn json_lines_keep_every_line(lines in proptest::collection::vec(text(0), 0..12)) {
            let text = lines.join("\n");
            let rows = read_submissions(&text, SubmissionFormat::JsonLines).unwrap();
            let expected: Vec<usize> = lines
                .iter()
                .enumerate()
                .filter(|(_, l)| !l.trim().is_empty())
                .map(|(i, _)| i + 1)
                .collect();
            prop_assert_eq!(rows.iter().map(|r| r.line).collect::<Vec<_>>(), expected);
        }
    }
}

/// A header without a column's own name may have one of its synonyms, as a
/// learning system's export or a spreadsheet names them (`Student ID`,
/// `Response`, `Question`); two synonyms of one column are no guess, and the
/// column's own name wins over a synonym. JSON Lines keys are read the same way.
#[test]
fn a_header_may_name_a_column_by_a_synonym() {
    let rows = csv_with("Student ID,Problem,Question,Response\n", "s1,p3,c5,2.5\n");
    assert_eq!(ok(&rows[0]), ("s1", "p3", "c5", "2.5"));
    let rows = csv_with(
        "student_id,exercise,part,Student Answer\n",
        "s1,p3,c5,2.5\n",
    );
    assert_eq!(ok(&rows[0]), ("s1", "p3", "c5", "2.5"));
    // Google Forms names the respondent's column `Email Address`.
    let rows = csv_with(
        "Timestamp,Email Address,exercise,part,answer\n",
        "2026-12-01,ann@example.edu,p3,c5,2.5\n",
    );
    assert_eq!(ok(&rows[0]), ("ann@example.edu", "p3", "c5", "2.5"));
    // The column's own name first: `name` stays a column of its own.
    let rows = csv_with("name,student,exercise,part,answer\n", "Ann,s1,p3,c5,2.5\n");
    assert_eq!(ok(&rows[0]), ("s1", "p3", "c5", "2.5"));
    // A name and an id: the id identifies the student (a form's export with
    // an `Email Address` and a `Name` question).
    let rows = csv_with(
        "Name,Student ID,exercise,part,answer\n",
        "Ann,s1,p3,c5,2.5\n",
    );
    assert_eq!(ok(&rows[0]), ("s1", "p3", "c5", "2.5"));
    let rows = csv_with(
        "Timestamp,Name,Email Address,exercise,part,answer\n",
        "2026-12-01,Ann,ann@example.edu,p3,c5,2.5\n",
    );
    assert_eq!(ok(&rows[0]), ("ann@example.edu", "p3", "c5", "2.5"));
    // A name alone is the student.
    let rows = csv_with("Name,exercise,part,answer\n", "Ann,p3,c5,2.5\n");
    assert_eq!(ok(&rows[0]), ("Ann", "p3", "c5", "2.5"));
    // Two identifying synonyms of `student` and no `student`: an error that
    // names them.
    let err = read_submissions(
        "Email,Student ID,exercise,part,answer\nann@x.edu,s1,p3,c5,2.5\n",
        SubmissionFormat::Csv,
    );
    let err = err.unwrap_err();
    assert!(err.contains("`student` is missing"), "{err}");
    assert!(
        err.contains("`Email`, `Student ID` could each be it"),
        "{err}"
    );
    // So are two names.
    let err = read_submissions(
        "Name,Student Name,exercise,part,answer\nAnn,Ann,p3,c5,2.5\n",
        SubmissionFormat::Csv,
    )
    .unwrap_err();
    assert!(err.contains("could each be it"), "{err}");
    let rows = read_submissions(
        "{\"Student ID\": \"s1\", \"exercise\": \"p3\", \"part\": \"c5\", \"Response\": \"2.5\"}\n",
        SubmissionFormat::JsonLines,
    )
    .expect("reads");
    assert_eq!(ok(&rows[0]), ("s1", "p3", "c5", "2.5"));
}

#[test]
fn a_json_line_nested_too_deeply_keeps_its_student_and_part() {
    let deep_array = format!("{}{}", "[".repeat(200), "]".repeat(200));
    let deep_object = format!("{}1{}", "{\"a\":".repeat(300), "}".repeat(300));
    let text = format!(
        "{{\"student\":\"s1\",\"exercise\":\"p3\",\"part\":\"c0\",\"answer\":{deep_array}}}\n\
         {{\"student\":\" s2 \",\"exercise\":\"p3\",\"part\":\"c5\",\"answer\":\"x\",\"meta\":{deep_object}}}\n\
         {deep_array}\n\
         {{\"sid\":42,\"exercise\":\"p3\",\"part\":\"c10\",\"answer\":{deep_object}}}\n"
    );
    let rows = read_submissions(&text, SubmissionFormat::JsonLines).expect("rows");
    assert_eq!(rows.len(), 4);
    let located: Vec<(Option<&str>, Option<&str>, Option<&str>)> = rows
        .iter()
        .map(|r| {
            let bad = r.content.as_ref().expect_err("an error row");
            assert_eq!(bad.problem, Problem::TooDeep, "line {}", r.line);
            (
                bad.student.as_deref(),
                bad.exercise.as_deref(),
                bad.part.as_deref(),
            )
        })
        .collect();
    assert_eq!(
        located,
        [
            (Some("s1"), Some("p3"), Some("c0")),
            (Some("s2"), Some("p3"), Some("c5")),
            (None, None, None),
            (Some("42"), Some("p3"), Some("c10")),
        ]
    );
    let reason = rows[0].content.as_ref().unwrap_err().reason(1);
    assert_eq!(
        reason,
        "line 1 nests arrays or objects more than 128 levels deep, deeper than a line is read; each line needs student, exercise, part and answer as strings (\"answer\": \"2cos(t)\")"
    );
    // Within the limit the line is read as ever: an answer that is no text.
    let shallow = format!(
        "{{\"student\":\"s1\",\"exercise\":\"p3\",\"part\":\"c0\",\"answer\":{}{}}}\n",
        "[".repeat(100),
        "]".repeat(100)
    );
    let rows = read_submissions(&shallow, SubmissionFormat::JsonLines).expect("rows");
    assert!(
        matches!(problem(&rows[0]), Problem::MissingKeys { .. }),
        "{:?}",
        rows[0]
    );
}

#[test]
fn a_csv_file_named_as_json_lines_is_refused_with_the_fix() {
    let text = "\n\u{feff}student,exercise,part,answer\nann,p3,c0,10cos(t)\n";
    let err = rows(
        text.lines().map(str::to_string),
        SubmissionFormat::JsonLines,
        &ReadOptions::default(),
    )
    .err()
    .expect("refused");
    assert_eq!(
        err,
        "the file is read as JSON Lines (by its name: .jsonl, .ndjson or .json), but its first line `student,exercise,part,answer` is a CSV header, not a JSON object; is it a CSV file saved with the wrong extension? Rename it to .csv and grade it again"
    );
    // With --student the header needs no student column.
    let one = "exercise,part,answer\np3,c0,10cos(t)\n";
    let options = ReadOptions {
        student: Some("ann".to_string()),
        ..ReadOptions::default()
    };
    assert!(rows(
        one.lines().map(str::to_string),
        SubmissionFormat::JsonLines,
        &options
    )
    .is_err());
    // A JSON Lines file whose first line is bad JSON is still read, line by line.
    let json = "not json, at all\n{\"student\":\"ann\",\"exercise\":\"p3\",\"part\":\"c0\",\"answer\":\"1\"}\n";
    let read = read_submissions(json, SubmissionFormat::JsonLines).expect("rows");
    assert_eq!(read.len(), 2);
    assert!(matches!(problem(&read[0]), Problem::NotJson { .. }));
    assert_eq!(ok(&read[1]), ("ann", "p3", "c0", "1"));
}

#[test]
fn a_wide_header_names_a_part_by_its_ids() {
    use oscillate::grade::submission::{part_of_header, ExerciseParts, HeaderTarget};
    let exercises = [
        ExerciseParts {
            id: "p3".to_string(),
            parts: vec!["c0".to_string(), "c0-motion".to_string()],
        },
        ExerciseParts {
            id: "p30".to_string(),
            parts: vec!["a".to_string()],
        },
    ];
    let part = |e: &str, p: &str| Some(HeaderTarget::Part(e.to_string(), p.to_string()));
    for header in [
        "p3.c0",
        "p3/c0",
        "p3 c0",
        "p3:c0",
        " P3 . C0 ",
        "p3.c0: The motion for c = 0",
        "p3.c0 (motion)",
    ] {
        assert_eq!(
            part_of_header(header, &exercises),
            part("p3", "c0"),
            "{header}"
        );
    }
    // The longest part id that fits, and an exercise id is not a prefix of another.
    assert_eq!(
        part_of_header("p3 c0-motion — regime", &exercises),
        part("p3", "c0-motion")
    );
    assert_eq!(part_of_header("p30.a", &exercises), part("p30", "a"));
    // An exercise without one of its parts; and headers naming neither.
    let exercise = Some(HeaderTarget::Exercise("p3".to_string()));
    assert_eq!(part_of_header("p3.z", &exercises), exercise);
    assert_eq!(part_of_header("p3.c0x", &exercises), exercise);
    assert_eq!(part_of_header("p3", &exercises), exercise);
    for header in ["Timestamp", "Score", "p3c0", "p301", ""] {
        assert_eq!(part_of_header(header, &exercises), None, "{header}");
    }
}

#[test]
fn a_wide_record_is_its_long_rows_with_its_line() {
    use oscillate::grade::submission::ExerciseParts;
    let options = ReadOptions {
        exercises: vec![ExerciseParts {
            id: "p3".to_string(),
            parts: vec!["c0".to_string(), "c5".to_string()],
        }],
        ..ReadOptions::default()
    };
    let lines = [
        "Timestamp,Email,p3.c0,p3.c5",
        "t1,ann,\"10cos(t)\",",
        "t2,,x,y",
    ]
    .map(str::to_string);
    let read: Vec<Row> = rows(lines.into_iter(), SubmissionFormat::Csv, &options)
        .unwrap()
        .collect();
    assert_eq!(read.len(), 3, "{read:#?}");
    assert_eq!(
        (read[0].line, ok(&read[0])),
        (2, ("ann", "p3", "c0", "10cos(t)"))
    );
    assert_eq!((read[1].line, ok(&read[1])), (2, ("ann", "p3", "c5", "")));
    // A record without its student is one error row.
    let bad = read[2].content.as_ref().unwrap_err();
    assert_eq!(read[2].line, 3);
    assert_eq!(bad.reason(3), "line 3 names no student");
    // Without the exercises, the same header is not a submissions header.
    let lines = ["Timestamp,Email,p3.c0,p3.c5"].map(str::to_string);
    assert!(rows(
        lines.into_iter(),
        SubmissionFormat::Csv,
        &ReadOptions::default()
    )
    .is_err());
}
