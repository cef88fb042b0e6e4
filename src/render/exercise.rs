//! An exercise as a student may see it: statement and prompts, never the
//! references (answers, equations with their values, tolerances), which
//! stay with the grader.

use crate::grade::exercise::Exercise;
use serde_json::{json, Value};

/// `{"id", "title", "source", "statement", "parts": [{"id", "kind",
/// "prompt", "points"}]}`.
pub fn student_json(e: &Exercise) -> Value {
    let parts: Vec<Value> = e
        .parts
        .iter()
        .map(|p| {
            json!({
                "id": p.id,
                "kind": p.kind().to_string(),
                "prompt": p.prompt,
                "points": p.points,
            })
        })
        .collect();
    json!({
        "id": e.id,
        "title": e.title,
        "source": e.source,
        "statement": e.statement,
        "parts": parts,
    })
}
