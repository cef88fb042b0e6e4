//! Checking one answer against a reference, with checks that are reported
//! one by one and feedback that names the mistake.
//!
//! The kinds of answer: a function x(t) ([`function`]), a formula in named
//! variables ([`formula`]), a number with or without a unit ([`number`],
//! [`units`]), a damping regime ([`regime`]), a general solution
//! ([`general`]), the characteristic roots ([`roots`]) and an equation up to
//! a factor ([`equation`]). Every check is numerical and deterministic: points come
//! from a seeded generator ([`points`]), never from a clock or a global RNG. What a check says is
//! typed data ([`feedback`]); its words are written in `render/prose/`.
//!
//! Depends on `ode` (the reference solution and its quantities), `numeric`
//! (the seeded generator), `symbolic` and `syntax`.

pub mod diagnose;
pub mod equation;
pub mod feedback;
pub mod formula;
pub mod function;
pub mod general;
pub mod letters;
pub mod number;
pub mod points;
mod reach;
pub mod regime;
pub mod roots;
pub mod units;

pub use feedback::{
    Check, CheckKind, Feedback, FeedbackPolicy, Finding, Mistake, Range, Restriction, Secret,
};

use crate::symbolic::budget::{Complexity, TooComplex};
use crate::syntax::{ParseError, Warning};

/// The verdict on one answer: whether it is right, its score, how it was
/// read, and what to tell the student, as typed values (`render/` writes
/// them out under a [`FeedbackPolicy`]).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Outcome {
    /// Whether the answer is right.
    pub correct: bool,
    /// The score, 0 to 1 (partial credit where the part allows it; the
    /// rules are in exercises/README.md).
    pub score: f64,
    /// How the answer was read (ASCII), when it parsed.
    pub interpreted: Option<String>,
    /// Feedback for the student, most important first.
    pub feedback: Vec<Feedback>,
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
            feedback: vec![Feedback::Unreadable {
                source: source.to_string(),
                error: error.clone(),
                message: error.to_string(),
            }],
            checks: vec![Check {
                kind: CheckKind::Parses,
                passed: false,
                finding: Finding::Unreadable {
                    message: error.to_string(),
                },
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
            feedback: vec![Feedback::Empty],
            checks: vec![Check {
                kind: CheckKind::Parses,
                passed: false,
                finding: Finding::Unreadable {
                    message: "the answer is empty".to_string(),
                },
            }],
            too_complex: None,
        }
    }

    /// The outcome of an answer read as `interpreted` and compared whole with
    /// the reference: all or nothing, with the "parses" check and the
    /// "matches" check whose evidence is `finding`.
    pub fn matched(
        correct: bool,
        interpreted: String,
        feedback: Vec<Feedback>,
        finding: Finding,
    ) -> Outcome {
        Outcome {
            correct,
            score: if correct { 1.0 } else { 0.0 },
            checks: vec![
                read_as(&interpreted),
                Check {
                    kind: CheckKind::Matches,
                    passed: correct,
                    finding,
                },
            ],
            interpreted: Some(interpreted),
            feedback,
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
            feedback: vec![Feedback::TooComplex {
                reason: reason.clone(),
            }],
            checks: vec![Check {
                kind: CheckKind::Complexity,
                passed: false,
                finding: Finding::TooComplex {
                    reason: reason.clone(),
                },
            }],
            too_complex: Some(reason.clone()),
        }
    }

    /// Whether the answer was read: it is not empty and its "parses" check
    /// did not fail (an expression the grammar cannot read, a regime answer
    /// that names no regime). An answer refused as too complex was read, and
    /// so was a wrong one. In a batch, an answer that was not read is no
    /// attempt: it replaces no earlier answer to its part
    /// ([`crate::grade::batch::Attempts::Last`]).
    pub fn was_read(&self) -> bool {
        !self
            .checks
            .iter()
            .any(|c| c.kind == CheckKind::Parses && !c.passed)
    }

    /// Adds each reading warning once (a warning repeated for several
    /// occurrences of the same habit is said once), and none to a right
    /// answer: it was read as meant.
    pub fn warn(&mut self, warnings: &[Warning]) {
        if self.correct {
            return;
        }
        for w in warnings {
            let message = w.kind.to_string();
            let seen = self
                .feedback
                .iter()
                .any(|f| matches!(f, Feedback::Warning { message: m, .. } if *m == message));
            if !seen {
                self.feedback.push(Feedback::Warning {
                    warning: w.clone(),
                    message,
                });
            }
        }
    }

    /// The mistakes diagnosed, by kind.
    pub fn mistakes(&self) -> impl Iterator<Item = &Mistake> {
        self.feedback.iter().filter_map(|f| match f {
            Feedback::Mistake { mistake, .. } => Some(mistake),
            _ => None,
        })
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
        /// How the answer was read, when it was (the limits apply to what
        /// was read, so a refused answer can still be echoed, capped).
        interpreted: Option<String>,
    },
}

impl From<TooComplex> for AnswerError {
    fn from(refused: TooComplex) -> Self {
        AnswerError::TooComplex {
            reason: refused.reason,
            interpreted: None,
        }
    }
}

impl AnswerError {
    /// The score-0 outcome for this error of the answer `source`.
    pub fn outcome(&self, source: &str) -> Outcome {
        match self {
            AnswerError::Parse(error) => Outcome::unparsed(source, error),
            AnswerError::TooComplex {
                reason,
                interpreted,
            } => Outcome {
                interpreted: interpreted.clone(),
                ..Outcome::too_complex(reason)
            },
        }
    }
}

/// The "parses" check for an answer read as `reading`.
pub fn read_as(reading: &str) -> Check {
    Check {
        kind: CheckKind::Parses,
        passed: true,
        finding: Finding::ReadAs {
            reading: reading.to_string(),
        },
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
