//! The JSON report: `{"rows": [...], "students": [...], "summary": {...}}`.
//!
//! - `rows`: one object per line, as they are graded: `line` (the
//!   submissions line, `null` for a part left out), `student`, `exercise`,
//!   `part`, `answer` (as submitted, `null` when none), `status` (`graded`,
//!   `missing`, `error`), `score` (points earned), `max_score` (points
//!   possible), `fraction`, `correct`, `interpreted` (how the answer was
//!   read, cut to 300 characters, or `null`), `feedback` (a list).
//! - `students`: `student`, `score`, `max_score`, `fraction` per student.
//! - `summary`: `students`, `rows`, `mean` (of the fractions) and `parts`:
//!   `exercise`, `part`, `submitted`, `correct`, `success_rate`,
//!   `common_wrong_answers` (`answer`, `count`; the five most common).
//!
//! Strings are written with control and bidirectional characters as
//! `\uXXXX` escapes ([`safe_json`]), which read back as the same text.

use super::Tallied;
use crate::grade::batch::Graded;
use crate::render::safe_json;

/// The text before the first row.
pub fn start() -> String {
    "{\n\"rows\": [\n".to_string()
}

/// Rows, one JSON object per line; `first` when no row was written before.
pub fn rows(rows: &[Graded], first: bool) -> String {
    let mut out = String::with_capacity(rows.len() * 256);
    for (i, r) in rows.iter().enumerate() {
        if !(first && i == 0) {
            out.push_str(",\n");
        }
        out.push_str(&safe_json::compact(r));
    }
    out
}

/// The text after the last row: the totals and the summary.
pub fn end(tallied: &Tallied) -> String {
    let rows: usize = tallied.parts.iter().map(|p| p.submitted).sum();
    let summary = serde_json::json!({
        "students": tallied.totals.len(),
        "graded": rows,
        "mean": tallied.mean,
        "parts": tallied.parts,
    });
    format!(
        "\n],\n\"students\": {},\n\"summary\": {}\n}}\n",
        safe_json::pretty(&tallied.totals),
        safe_json::pretty(&summary)
    )
}
