//! Turning results into text for people (terminal, LaTeX, Markdown,
//! MathML) and JSON for programs. Renderers only format: every value they
//! show was computed by the stage that produced the result, and every
//! sentence is composed once, as [`markup`], in [`prose`].
//!
//! One file per output format: [`text`] (Unicode), [`latex`],
//! [`markdown`], [`json`] and [`mathml`] (the web page's mathematics);
//! [`formula`] writes displayed mathematics in the print styles the string
//! formats share. Depends on every stage whose results it writes (`ode`,
//! `check`, `numeric`, `grade`'s exercise type). A few results have a small
//! module of their own, used by
//! the CLI and the web server alike so that each has one form wherever it
//! is asked for: [`eval`], [`period`], [`error`] (bad input) and
//! [`exercise`] (what a student may see of an exercise); [`sheet`] writes
//! students' own exercise sheets.

pub mod error;
pub mod eval;
pub mod exercise;
pub mod formula;
pub mod json;
pub mod key;
pub mod latex;
mod latin;
pub mod markdown;
pub mod markup;
pub mod mathml;
pub mod period;
pub mod prose;
pub mod safe_json;
pub mod sheet;
pub mod text;
