//! Turning results into text for people (terminal, LaTeX, Markdown) and
//! JSON for programs. Renderers only format: every value they show was
//! computed by the stage that produced the result, and every sentence is
//! composed once, as [`markup`], in [`prose`].
//!
//! One file per output format: [`text`] (Unicode), [`latex`],
//! [`markdown`] and [`json`]; [`sheet`] writes students' exercise sheets; [`formula`] writes displayed mathematics in
//! the print styles the string formats share.

pub mod formula;
pub mod json;
pub mod latex;
pub mod markdown;
pub mod markup;
pub mod prose;
pub mod safe_json;
pub mod sheet;
pub mod text;
