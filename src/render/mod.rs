//! Turning results into text for people (terminal, LaTeX, Markdown,
//! MathML) and JSON for programs, one module per result. Renderers only
//! format: every value they show was computed by the stage that produced
//! the result. The CLI and the web server call the same functions, so a
//! result has one JSON form wherever it is asked for.

pub mod check;
pub mod error;
pub mod eval;
pub mod exercise;
pub mod mathml;
pub mod period;
pub mod solution;
