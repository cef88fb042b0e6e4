//! Reading submissions: broken CSV lines become error rows and never take
//! the lines after them down with them.

use oscillate::grade::submission::{read_submissions, SubmissionFormat};

#[test]
fn an_unclosed_quote_spoils_only_its_line() {
    let text =
        "student,exercise,part,answer\n\"ann,p3,c5,10cos(t)\nbob,p3,c5,10cos(t)\ncid,p1,g,10.07\n";
    let rows = read_submissions(text, SubmissionFormat::Csv).unwrap();
    assert_eq!(rows.len(), 3, "{rows:?}");
    assert!(rows[0].content.is_err());
    assert_eq!(rows[0].line, 2);
    let bob = rows[1].content.as_ref().unwrap();
    assert_eq!((bob.student.as_str(), rows[1].line), ("bob", 3));
    let cid = rows[2].content.as_ref().unwrap();
    assert_eq!(
        (cid.student.as_str(), cid.answer.as_str(), rows[2].line),
        ("cid", "10.07", 4)
    );
}

#[test]
fn quoted_fields_may_hold_commas_and_line_breaks() {
    let text = "student,exercise,part,answer\nann,p3,c5,\"exp(-t)*(1,2)\"\nbob,p1,g,\"10.07\n\"\n";
    let rows = read_submissions(text, SubmissionFormat::Csv).unwrap();
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0].content.as_ref().unwrap().answer, "exp(-t)*(1,2)");
    assert_eq!(rows[1].content.as_ref().unwrap().answer, "10.07\n");
}

#[test]
fn short_and_long_rows_are_error_rows_with_their_student() {
    let text = "student,exercise,part,answer\nann,p3\nbob,p3,c5,1,2\n";
    let rows = read_submissions(text, SubmissionFormat::Csv).unwrap();
    assert_eq!(rows.len(), 2);
    for (row, who) in rows.iter().zip(["ann", "bob"]) {
        let bad = row.content.as_ref().unwrap_err();
        assert_eq!(bad.student.as_deref(), Some(who));
    }
}

mod properties {
    use oscillate::grade::submission::{read_submissions, SubmissionFormat};
    use proptest::prelude::*;

    fn line() -> impl Strategy<Value = String> {
        proptest::collection::vec(
            prop_oneof![
                Just("ann".to_string()),
                Just("p3".to_string()),
                Just("c5".to_string()),
                Just(",".to_string()),
                Just("\"".to_string()),
                Just("10cos(t)".to_string()),
                Just(" ".to_string()),
                Just("é".to_string()),
            ],
            0..8,
        )
        .prop_map(|parts| parts.concat())
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 256, rng_seed: proptest::test_runner::RngSeed::Fixed(0x05c1_11a7e), ..ProptestConfig::default() })]

        /// Any body under a valid header reads without panicking, every row
        /// names a line of the file, in order, and a file whose lines hold
        /// no quotes gives exactly one row per non-blank line.
        #[test]
        fn rows_follow_the_lines(lines in proptest::collection::vec(line(), 0..20)) {
            let text = format!("student,exercise,part,answer\n{}\n", lines.join("\n"));
            let rows = read_submissions(&text, SubmissionFormat::Csv).unwrap();
            let total = text.lines().count();
            let mut last = 0;
            for row in &rows {
                prop_assert!(row.line > last && row.line <= total, "line {} after {last} of {total}", row.line);
                last = row.line;
            }
            if lines.iter().all(|l| !l.contains('"')) {
                let non_blank = lines.iter().filter(|l| !l.split(',').all(|f| f.trim().is_empty())).count();
                prop_assert_eq!(rows.len(), non_blank);
            }
        }
    }
}
