//! The gradebook: one row per student, a column per graded exercise with
//! the points earned, and the total, for importing into Canvas or Moodle.
//!
//! Header: `Student,ID,SIS User ID,SIS Login ID,Section,<exercise id>…,Total`.
//! The first five columns are the ones Canvas's own gradebook export starts
//! with, so Canvas's importer recognises the file; the student's name from
//! the submissions fills `Student` and `SIS Login ID` (Canvas matches
//! students by login), `ID`, `SIS User ID` and `Section` stay empty.
//! Exercise columns are headed by the exercise id (`p3`): Canvas matches a
//! column to the assignment of that name, or offers to create one; Moodle's
//! CSV import maps each column to a grade item by hand, and the student
//! column (`SIS Login ID`) to the user field that holds it (username or ID
//! number). `Total` is the sum, for reading; both systems compute their own,
//! so leave it unmapped (Canvas: "ignore this column").
//!
//! Cells follow the same rules as every CSV report ([`super::csv::text_cell`]).

use super::csv::{line, text_cell};
use super::{number, Total};

/// The whole table.
pub fn table(exercise_ids: &[String], totals: &[Total]) -> String {
    let mut out = String::new();
    let mut header: Vec<String> = ["Student", "ID", "SIS User ID", "SIS Login ID", "Section"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    header.extend(exercise_ids.iter().map(|id| text_cell(id).into_owned()));
    header.push("Total".to_string());
    let cells: Vec<&str> = header.iter().map(String::as_str).collect();
    line(&mut out, &cells);
    for t in totals {
        let name = text_cell(&t.student);
        let mut row: Vec<String> = vec![
            name.to_string(),
            String::new(),
            String::new(),
            name.to_string(),
            String::new(),
        ];
        row.extend(t.exercises.iter().map(|&v| number(v)));
        row.push(number(t.score));
        let cells: Vec<&str> = row.iter().map(String::as_str).collect();
        line(&mut out, &cells);
    }
    out
}
