//! The CSV report, and the cell rules every CSV this program writes follows.
//!
//! Columns: `student,exercise,part,score,max_score,fraction,correct,status,feedback`.
//!
//! - `score`: points earned; `max_score`: points possible (what the part is
//!   worth; 0 for a row that names no graded part); `fraction`: their
//!   quotient, 0 to 1.
//! - `correct`: `true` or `false`; `status`: `graded`, `missing` (no answer
//!   submitted for the part), `error` (the row could not be graded: the
//!   feedback says why), `replaced` (checked, but a later row answers the
//!   same part and counts instead; score 0) or `not_counted` (checked, but
//!   the answer could not be read, so it replaces nothing and an earlier row
//!   of the part counts instead; score 0).
//! - `feedback`: how the answer was read (`read as …`), then the feedback,
//!   joined with ` | `.
//!
//! Then one row per student with part `TOTAL`, status `total`, the points
//! earned and possible over the graded exercises, and `N of M points`.
//!
//! Cells are safe to open in a spreadsheet ([`text_cell`]): a text cell that
//! would start with `=`, `+`, `-`, `@`, a tab or a carriage return (OWASP's
//! list for CSV injection, plus their full-width forms) is written with a
//! leading `'`, so it shows as text instead of running as a formula; and
//! control and bidirectional characters are written as escapes (`\u{202e}`).
//! The JSON report keeps every value exactly.

use super::{feedback_text, number, Total};
use crate::grade::batch::Graded;
use crate::syntax::diagnostic::{escape, escape_keeping_lines};
use std::borrow::Cow;

/// The header line.
pub fn header() -> String {
    "student,exercise,part,score,max_score,fraction,correct,status,feedback\n".to_string()
}

/// One line per row.
pub fn rows(rows: &[Graded]) -> String {
    let mut out = String::with_capacity(rows.len() * 96);
    for r in rows {
        line(
            &mut out,
            &[
                &text_cell(&r.student),
                &text_cell(&r.exercise),
                &text_cell(&r.part),
                &number(r.score),
                &number(r.max_score),
                &number(r.fraction),
                if r.correct { "true" } else { "false" },
                r.status.name(),
                &feedback_cell(&feedback_text(r, " | ")),
            ],
        );
    }
    out
}

/// One `TOTAL` line per student.
pub fn totals(totals: &[Total]) -> String {
    let mut out = String::new();
    for t in totals {
        line(
            &mut out,
            &[
                &text_cell(&t.student),
                "",
                "TOTAL",
                &number(t.score),
                &number(t.max_score),
                &number(t.fraction),
                "",
                "total",
                &format!("{} of {} points", number(t.score), number(t.max_score)),
            ],
        );
    }
    out
}

/// Appends one CSV line of already-made cells, quoting where RFC 4180 needs
/// it.
pub fn line(out: &mut String, cells: &[&str]) {
    for (i, cell) in cells.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        out.push_str(&quote(cell));
    }
    out.push('\n');
}

/// RFC 4180 quoting: a field with a comma, a quote or a line break is
/// quoted, its quotes doubled.
fn quote(cell: &str) -> Cow<'_, str> {
    if cell.contains([',', '"', '\n', '\r']) {
        Cow::Owned(format!("\"{}\"", cell.replace('"', "\"\"")))
    } else {
        Cow::Borrowed(cell)
    }
}

/// Characters that make a spreadsheet read a cell as a formula when they
/// start it (OWASP, "CSV Injection"), and their full-width forms, which some
/// spreadsheets fold into the ASCII ones.
const FORMULA_STARTS: [char; 10] = [
    '=', '+', '-', '@', '\t', '\r', '\u{ff1d}', '\u{ff0b}', '\u{ff0d}', '\u{ff20}',
];

/// A text cell from input (a name, an id): unsafe characters escaped, and a
/// leading `'` when it would otherwise start like a formula. Leading spaces
/// are looked through, since spreadsheets may trim them on import.
pub fn text_cell(text: &str) -> Cow<'_, str> {
    defuse(escape(text))
}

/// A multi-line text cell (feedback): like [`text_cell`], but line breaks
/// are kept.
pub fn feedback_cell(text: &str) -> Cow<'_, str> {
    defuse(escape_keeping_lines(text))
}

fn defuse(text: Cow<'_, str>) -> Cow<'_, str> {
    let starts_like_a_formula = text.trim_start_matches(' ').starts_with(FORMULA_STARTS);
    if starts_like_a_formula {
        Cow::Owned(format!("'{text}"))
    } else {
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_that_start_like_formulas_are_text() {
        for bad in [
            "=1+1", "+1", "-2+3", "@SUM(A1)", "\t=1+1", "\r=1", " =cmd", "＝1+1",
        ] {
            let cell = text_cell(bad);
            assert!(
                cell.starts_with('\'') || cell.starts_with('\\'),
                "{bad:?} → {cell:?}"
            );
            assert!(!cell.trim_start_matches(' ').starts_with(FORMULA_STARTS));
        }
        assert_eq!(text_cell("ann"), "ann");
        assert_eq!(text_cell("\t=1+1"), "\\t=1+1");
        assert_eq!(feedback_cell("read as -t\nnext"), "read as -t\nnext");
    }
}
