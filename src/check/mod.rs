//! Checking one answer against a reference, with checks that are reported
//! one by one and feedback that names the mistake.
//!
//! Four kinds of answer: a function x(t) ([`function`]), a formula in named
//! variables ([`formula`]), a number ([`number`]) and a damping regime
//! ([`regime`]). Every check is numerical and deterministic: points come
//! from a seeded generator ([`points`]), never from a clock or a global RNG.

pub mod diagnose;
pub mod formula;
pub mod function;
pub mod general;
pub mod number;
pub mod points;
pub mod regime;

use crate::symbolic::budget::{Complexity, TooComplex};
use crate::syntax::{diagnostic, ParseError};

/// One independent check and whether it passed.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Check {
    /// What was checked: `parses`, `x(0)`, `x'(0)`, `ode`, `matches`, …
    pub name: String,
    /// Whether it passed.
    pub passed: bool,
    /// What was found.
    pub detail: String,
}

/// The verdict on one answer.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Outcome {
    /// Whether the answer is right.
    pub correct: bool,
    /// The score, 0 to 1 (partial credit where the part allows it).
    pub score: f64,
    /// How the answer was read (ASCII), when it parsed.
    pub interpreted: Option<String>,
    /// Feedback for the student, most important first.
    pub feedback: Vec<String>,
    /// The checks, in order.
    pub checks: Vec<Check>,
    /// Set when the answer was refused as too complex to check (score 0;
    /// the feedback says why): the reason as data, for callers that count
    /// or explain refusals (see [`crate::symbolic::budget`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub too_complex: Option<Complexity>,
}

impl Outcome {
    /// The outcome for an answer that does not parse: score 0, the caret
    /// diagnostic as feedback.
    pub fn unparsed(source: &str, error: &ParseError) -> Outcome {
        Outcome {
            correct: false,
            score: 0.0,
            interpreted: None,
            feedback: vec![format!(
                "your answer could not be read:\n{}",
                diagnostic::render(source, error)
            )],
            checks: vec![Check {
                name: "parses".to_string(),
                passed: false,
                detail: error.to_string(),
            }],
            too_complex: None,
        }
    }

    /// The outcome for an empty answer.
    pub fn empty() -> Outcome {
        Outcome {
            correct: false,
            score: 0.0,
            interpreted: None,
            feedback: vec!["no answer was given".to_string()],
            checks: vec![Check {
                name: "parses".to_string(),
                passed: false,
                detail: "the answer is empty".to_string(),
            }],
            too_complex: None,
        }
    }

    /// The outcome for an answer refused as too complex to check: score 0,
    /// the reason in the feedback and as data.
    pub fn too_complex(reason: &Complexity) -> Outcome {
        Outcome {
            correct: false,
            score: 0.0,
            interpreted: None,
            feedback: vec![format!(
                "your answer is too complex to check ({reason}); write it in a simpler form"
            )],
            checks: vec![Check {
                name: "complexity".to_string(),
                passed: false,
                detail: reason.to_string(),
            }],
            too_complex: Some(reason.clone()),
        }
    }
}

/// Why an answer could not be checked: it does not parse, or it is too
/// complex to check within its budget.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AnswerError {
    /// The answer does not parse.
    #[error(transparent)]
    Parse(#[from] ParseError),
    /// The answer is too complex to check (see [`crate::symbolic::budget`]).
    #[error("too complex to check: {reason}")]
    TooComplex {
        /// Why.
        reason: Complexity,
    },
}

impl From<TooComplex> for AnswerError {
    fn from(refused: TooComplex) -> Self {
        AnswerError::TooComplex {
            reason: refused.reason,
        }
    }
}

impl AnswerError {
    /// The score-0 outcome for this error of the answer `source`.
    pub fn outcome(&self, source: &str) -> Outcome {
        match self {
            AnswerError::Parse(error) => Outcome::unparsed(source, error),
            AnswerError::TooComplex { reason } => Outcome::too_complex(reason),
        }
    }
}

/// Why a reference could not be prepared (a bad exercise or command input,
/// not a student's mistake).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PrepareError {
    /// An expression of the reference did not parse.
    #[error("{what} does not parse: {error}")]
    Parse {
        /// Which input.
        what: String,
        /// Its text.
        text: String,
        /// The error.
        error: ParseError,
    },
    /// The equation cannot be solved.
    #[error("{0}")]
    Solve(String),
    /// Something needed is missing or inconsistent.
    #[error("{0}")]
    Invalid(String),
}

/// Formats a double for feedback: 6 significant digits.
pub fn short(v: f64) -> String {
    if v == 0.0 {
        return "0".to_string();
    }
    if !v.is_finite() {
        return crate::symbolic::print::float(v);
    }
    let a = v.abs();
    if (1e-4..1e6).contains(&a) {
        let digits = (5 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.digits$}");
        let s = if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        };
        s
    } else {
        format!("{v:.5e}")
    }
}

/// An error size for a check's detail: rounding-level values (below 1e-12)
/// read `< 1e-12`, so reports do not change with the last bits of a double.
pub fn error_size(v: f64) -> String {
    if v < 1e-12 {
        "< 1e-12".to_string()
    } else {
        short(v)
    }
}
