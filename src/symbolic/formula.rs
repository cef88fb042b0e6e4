//! Displayed mathematics: what a derivation step or a piece of feedback
//! *shows*, as data. An [`Expr`] is one expression; a [`Formula`] adds what
//! a page of working needs around expressions: chains of relations
//! (`b = c/(2m) = 2`, `0 < c² < 4km`), `±`, complex roots, systems of
//! equations and short words inside mathematics.
//!
//! Formulas are built where a result is decided (`ode`, `check`) and turned
//! into Unicode, LaTeX, MathML or ASCII only in `render/`, so every format
//! shows the same statement.

use super::Expr;

/// A relation between the parts of a chain.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Rel {
    /// `=`
    Eq,
    /// `≈`: the right side is a rounded value.
    Approx,
    /// `<`
    Lt,
    /// `≤`
    Le,
    /// `>`
    Gt,
    /// `≥`
    Ge,
    /// `≠`
    Ne,
    /// `⇒`
    Implies,
}

/// A displayed piece of mathematics.
#[derive(Clone, Debug, PartialEq)]
pub enum Formula {
    /// One expression.
    Expr(Expr),
    /// `first rel₁ second rel₂ third …`.
    Chain(Box<Formula>, Vec<(Rel, Formula)>),
    /// `a ± b`, or `±b` without `a`.
    PlusMinus(Option<Box<Formula>>, Box<Formula>),
    /// A complex number `re + im·i` written as a root is written: `−1/2 ±
    /// (√7/2)i` (with `plus_minus`), `2i`, `−3 − i`.
    Complex {
        /// The real part.
        re: Expr,
        /// The imaginary part (its sign is shown, or ± with `plus_minus`).
        im: Expr,
        /// Whether to write `±` for the sign of the imaginary part.
        plus_minus: bool,
    },
    /// Formulas one after another, spaced: `the sign of c² − 4mk decides`.
    Seq(Vec<Formula>),
    /// A sum of formulas: `x + o(x)`.
    Sum(Vec<Formula>),
    /// Formulas side by side, separated by commas.
    List(Vec<Formula>),
    /// A system of equations, one per line (`\begin{cases}`).
    System(Vec<Formula>),
    /// Words inside mathematics (`\text{…}` in LaTeX).
    Words(String),
    /// A function written by name applied to an argument, as a derivation
    /// writes it: `x(0)`, `x′(0)`, `x(t)`, `o(x)`.
    Apply {
        /// The function's name.
        name: String,
        /// Primes after the name (x′(0)).
        primes: u32,
        /// The argument.
        arg: Box<Formula>,
    },
}

impl Formula {
    /// One expression.
    pub fn expr(e: Expr) -> Formula {
        Formula::Expr(e)
    }

    /// `lhs rel rhs`.
    pub fn rel(lhs: impl Into<Formula>, rel: Rel, rhs: impl Into<Formula>) -> Formula {
        Formula::Chain(Box::new(lhs.into()), vec![(rel, rhs.into())])
    }

    /// `lhs = rhs`.
    pub fn eq(lhs: impl Into<Formula>, rhs: impl Into<Formula>) -> Formula {
        Formula::rel(lhs, Rel::Eq, rhs)
    }

    /// Appends `rel next` to a chain (making one of a single formula).
    pub fn then(self, rel: Rel, next: impl Into<Formula>) -> Formula {
        match self {
            Formula::Chain(first, mut rest) => {
                rest.push((rel, next.into()));
                Formula::Chain(first, rest)
            }
            other => Formula::Chain(Box::new(other), vec![(rel, next.into())]),
        }
    }

    /// `name(arg)`.
    pub fn apply(name: &str, arg: impl Into<Formula>) -> Formula {
        Formula::Apply {
            name: name.to_string(),
            primes: 0,
            arg: Box::new(arg.into()),
        }
    }

    /// `name′…′(arg)` with `primes` primes.
    pub fn derivative_at(name: &str, primes: u32, arg: impl Into<Formula>) -> Formula {
        Formula::Apply {
            name: name.to_string(),
            primes,
            arg: Box::new(arg.into()),
        }
    }

    /// `a ± b`.
    pub fn plus_minus(a: impl Into<Formula>, b: impl Into<Formula>) -> Formula {
        Formula::PlusMinus(Some(Box::new(a.into())), Box::new(b.into()))
    }
}

impl From<Expr> for Formula {
    fn from(e: Expr) -> Formula {
        Formula::Expr(e)
    }
}

impl From<&Expr> for Formula {
    fn from(e: &Expr) -> Formula {
        Formula::Expr(e.clone())
    }
}
