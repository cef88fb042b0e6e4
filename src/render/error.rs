//! Bad input to a command or a request, and its two renderings: the caret
//! diagnostic for a terminal and `{"error": {"message", "start", "end",
//! "input"}}` for programs. The CLI and the web server report through this
//! one type, so the JSON of an error is the same wherever it comes from.

use crate::check::PrepareError;
use crate::ode::SolveError;
use crate::syntax::{diagnostic, ParseError};
use serde_json::{json, Value};

/// Input that cannot be used: text that does not parse (with its span), or
/// a value that is missing, out of range or inconsistent.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum InputError {
    /// An input did not parse.
    #[error("{what}: {error}")]
    Parse {
        /// Which input (`the expression`, `--x0`, `the value of t`).
        what: String,
        /// Its text.
        text: String,
        /// The error, with its span in `text`.
        error: ParseError,
    },
    /// Anything else, with a message that says what to do.
    #[error("{0}")]
    Invalid(String),
}

impl InputError {
    /// An [`InputError::Invalid`] from anything that prints.
    pub fn invalid(message: impl std::fmt::Display) -> InputError {
        InputError::Invalid(message.to_string())
    }

    /// The caret diagnostic (`what:`, `error: …`, the line and the carets),
    /// or `error: message`.
    pub fn text(&self) -> String {
        match self {
            InputError::Parse { what, text, error } => {
                format!("{what}:\n{}", diagnostic::render(text, error))
            }
            InputError::Invalid(message) => format!("error: {message}"),
        }
    }

    /// `{"error": {"message", "start", "end", "input"}}` for a parse error,
    /// `{"error": {"message"}}` otherwise.
    pub fn json(&self) -> Value {
        match self {
            InputError::Parse { what, error, .. } => json!({
                "error": {
                    "message": error.to_string(),
                    "start": error.span.start,
                    "end": error.span.end,
                    "input": what,
                }
            }),
            InputError::Invalid(message) => json!({ "error": { "message": message } }),
        }
    }
}

impl From<SolveError> for InputError {
    fn from(e: SolveError) -> InputError {
        match e {
            SolveError::Parse { what, text, error } => InputError::Parse { what, text, error },
            SolveError::Ode(e) => InputError::invalid(e),
        }
    }
}

impl From<PrepareError> for InputError {
    fn from(e: PrepareError) -> InputError {
        match e {
            PrepareError::Parse { what, text, error } => InputError::Parse { what, text, error },
            other => InputError::invalid(other),
        }
    }
}
