//! Turning results into text for people (terminal, LaTeX, Markdown) and
//! JSON for programs. Renderers only format: every value they show was
//! computed by the stage that produced the result.

pub mod safe_json;
pub mod solution;
