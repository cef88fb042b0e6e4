//! What checking one answer (or solving one equation) may cost, counted and
//! never timed, so that the same input gets the same verdict on any machine
//! and under any load.
//!
//! Two layers:
//!
//! 1. [`gate`]: limits on the shape of an expression as it was read (see
//!    [`Limits`]), checked in one linear walk before anything is computed.
//!    They name what is wrong in words a student understands ("a tower of
//!    60 powers") and are far above anything the section's answers need.
//! 2. [`Budget`]: a counter of work units, charged by
//!    [`simplify`](super::simplify::run),
//!    [`differentiate`](super::diff::differentiate_within),
//!    [`compile`](super::compile::Program::compile_within) and evaluation. One unit is
//!    roughly one node of a tree visited, built or copied, one instruction
//!    compiled or evaluated, or ~64 word operations of big-number arithmetic
//!    ([`Number::work`](super::Number::work)). It is the backstop
//!    for combinations no single shape limit sees (a product of 60 nested
//!    powers, say); when it runs out the answer is refused with
//!    [`Complexity::Work`].
//!
//! A unit is about 25 ns of work, so [`ANSWER_WORK`] units take about 0.1 s
//! at worst (measured: at most 0.15 s of CPU and 67 MB for the slowest
//! answers of the hostile corpus), and memory is bounded with them: every
//! node that exists was paid for when it was built.

use super::expr::Expr;
use std::cell::Cell;
use std::collections::HashSet;

/// The work units one answer may use: reading it, its two derivatives,
/// simplifying them, compiling the three and evaluating them at the
/// checker's fixed points (and one student's check). The section's closed
/// forms use under 40,000 and 10,000-byte sums under a million (asserted in
/// `tests/budget.rs`), so the budget refuses nothing a student writes, while
/// a refusal comes after at most ~0.1 s of work (release build, measured).
pub const ANSWER_WORK: u64 = 4_000_000;

/// The work one call of a convenience function ([`super::simplify::simplify`]
/// and its siblings, which have no error to return) may use. When it runs
/// out, simplification stops with the last completed pass, which is still
/// equal to its input (see [`super::simplify::StopReason::OutOfWork`]).
pub const CALL_WORK: u64 = ANSWER_WORK;

/// What was being done when a budget ran out.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    /// Measuring the expression as read.
    Reading,
    /// Simplifying.
    Simplifying,
    /// Taking a derivative.
    Differentiating,
    /// Compiling for evaluation.
    Compiling,
    /// Evaluating at the checker's points.
    Evaluating,
    /// Solving an equation.
    Solving,
}

impl Stage {
    /// The stage as a gerund: "differentiating".
    pub fn gerund(self) -> &'static str {
        match self {
            Stage::Reading => "reading",
            Stage::Simplifying => "simplifying",
            Stage::Differentiating => "differentiating",
            Stage::Compiling => "compiling",
            Stage::Evaluating => "evaluating",
            Stage::Solving => "solving",
        }
    }
}

/// Why an expression is too complex to check. `Display` gives the reason
/// as a phrase ("a tower of 60 powers") to follow "too complex to check:".
#[derive(Clone, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Complexity {
    /// Powers with varying exponents stacked `height` high (`t^t^…^t`).
    PowerTower {
        /// How many levels, counting the base: `t^t^t` has height 3.
        height: usize,
    },
    /// A product of `factors` different factors that vary
    /// (`(t+1)(t+2)…(t+400)`).
    Product {
        /// How many different varying factors.
        factors: usize,
    },
    /// Functions and powers of varying arguments nested `depth` deep
    /// (`exp(t*exp(t*…))`).
    Nesting {
        /// How many levels.
        depth: usize,
    },
    /// A number with `digits` decimal digits in its numerator or
    /// denominator (`1e-4000` has 4,001).
    LargeNumber {
        /// The digits of the larger of the two.
        digits: u64,
    },
    /// The work budget ran out.
    Work {
        /// While doing what.
        stage: Stage,
        /// The budget, in work units.
        limit: u64,
    },
}

/// `12345` as `12,345`.
fn grouped(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::with_capacity(digits.len() + digits.len() / 3);
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

impl std::fmt::Display for Complexity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Complexity::PowerTower { height } => write!(f, "a tower of {height} powers"),
            Complexity::Product { factors } => write!(f, "a product of {factors} factors"),
            Complexity::Nesting { depth } => {
                write!(f, "functions and powers nested {depth} deep")
            }
            Complexity::LargeNumber { digits } => {
                write!(f, "a number of {} digits", grouped(*digits))
            }
            Complexity::Work { stage, limit } => write!(
                f,
                "{} it takes more than {} steps",
                stage.gerund(),
                grouped(*limit)
            ),
        }
    }
}

/// An expression refused as too complex to check, and why.
#[derive(Clone, Debug, PartialEq, Eq, Hash, thiserror::Error, serde::Serialize)]
#[error("too complex to check: {reason}")]
pub struct TooComplex {
    /// Why.
    pub reason: Complexity,
}

impl From<Complexity> for TooComplex {
    fn from(reason: Complexity) -> Self {
        TooComplex { reason }
    }
}

/// A budget ran out (control flow inside the symbolic core; turned into a
/// [`TooComplex`] with the stage by whoever knows the stage).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OutOfWork;

/// A counter of work units with a limit. Shared by reference (`&Budget`)
/// through every stage of one answer; it is not `Sync`, as one answer is
/// checked on one thread.
#[derive(Debug)]
pub struct Budget {
    limit: u64,
    used: Cell<u64>,
}

impl Budget {
    /// A budget of `limit` units.
    pub fn new(limit: u64) -> Budget {
        Budget {
            limit,
            used: Cell::new(0),
        }
    }

    /// The budget of one answer, [`ANSWER_WORK`].
    pub fn answer() -> Budget {
        Budget::new(ANSWER_WORK)
    }

    /// The limit.
    pub fn limit(&self) -> u64 {
        self.limit
    }

    /// The units used so far. Past the limit only by work recorded with
    /// [`Budget::spend`] before the next check (a sort, a walk of a tree
    /// that was paid for), or by one unit after a refused [`Budget::charge`].
    pub fn used(&self) -> u64 {
        self.used.get()
    }

    /// Records `units` of work without checking the limit (for loops that
    /// check once at their end; see [`Budget::check`]).
    #[inline]
    pub fn spend(&self, units: u64) {
        self.used.set(self.used.get().saturating_add(units));
    }

    /// Whether the limit has been passed.
    #[inline]
    pub fn check(&self) -> Result<(), OutOfWork> {
        if self.used.get() > self.limit {
            Err(OutOfWork)
        } else {
            Ok(())
        }
    }

    /// Records `units` of work about to be done, or fails when they would
    /// pass the limit. A refused charge is not recorded as work (it is not
    /// done: a large evaluation is charged before it starts), only as the
    /// limit being passed, so that every later check fails too.
    #[inline]
    pub fn charge(&self, units: u64) -> Result<(), OutOfWork> {
        let after = self.used.get().saturating_add(units);
        if after > self.limit {
            self.used
                .set(self.used.get().max(self.limit.saturating_add(1)));
            return Err(OutOfWork);
        }
        self.used.set(after);
        Ok(())
    }

    /// The refusal for running out while doing `stage`.
    pub fn exhausted(&self, stage: Stage) -> TooComplex {
        TooComplex {
            reason: Complexity::Work {
                stage,
                limit: self.limit,
            },
        }
    }
}

/// Limits on the shape of an expression as read. An expression within them
/// is still subject to the work [`Budget`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// The highest tower of powers with varying exponents.
    pub tower: usize,
    /// The most different varying factors in one product.
    pub factors: usize,
    /// The deepest nesting of functions and powers of varying arguments.
    pub nesting: usize,
    /// The most decimal digits of one number.
    pub digits: u64,
}

/// The limits answers and equations are read under.
///
/// Each is far beyond the section's answers (whose towers have height 1,
/// products a handful of factors, nesting 3 or 4, and numbers at most a few
/// dozen digits), and each is where the work of checking starts to grow
/// steeply: the first and second derivatives of a tower or a nesting of
/// depth n have about n² and n³ nodes, those of a product of n different
/// factors about n·log n and n·log² n. At these limits an answer of that
/// shape alone uses under half of [`ANSWER_WORK`] (asserted in the tests,
/// which also check that one past each limit is refused).
pub const ANSWER_LIMITS: Limits = Limits {
    tower: 12,
    factors: 50,
    nesting: 20,
    digits: 1000,
};

/// What [`measure`] finds in an expression.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Shape {
    /// The highest tower of powers with varying exponents (0 without one,
    /// 2 for `t^t`).
    pub tower: usize,
    /// The most different varying factors in one product.
    pub factors: usize,
    /// The deepest nesting of functions and powers of varying arguments.
    pub nesting: usize,
    /// The most decimal digits of one number.
    pub digits: u64,
    /// The number of nodes.
    pub size: usize,
}

/// Per-node facts, computed bottom-up.
#[derive(Clone, Copy)]
struct Node {
    /// Contains a symbol or an unknown function.
    varying: bool,
    /// The height of the tower of powers this node heads (1 if none).
    tower: usize,
    /// The nesting depth of functions and varying powers at this node.
    nesting: usize,
}

/// Measures `e` in one walk (recursive, bounded by the tree's depth like
/// every walk of the symbolic core; see [`super::expr`]).
pub fn measure(e: &Expr) -> Shape {
    let mut shape = Shape::default();
    walk(e, &mut shape);
    shape
}

fn walk(e: &Expr, shape: &mut Shape) -> Node {
    shape.size += 1;
    let leaf = |varying| Node {
        varying,
        tower: 1,
        nesting: 0,
    };
    let node = match e {
        Expr::Num(n) => {
            // Only a number that may have more digits than the most so far
            // is formatted to count them (formatting costs about the square
            // of its size): one of b bits has at most ⌊b·log₁₀2⌋ + 1.
            let most = n.bits() * 30_103 / 100_000 + 1;
            if most > shape.digits {
                shape.digits = shape.digits.max(n.digits());
            }
            leaf(false)
        }
        Expr::Const(_) => leaf(false),
        Expr::Sym(_) | Expr::Deriv(..) => leaf(true),
        Expr::Add(xs) => {
            let nodes: Vec<Node> = xs.iter().map(|x| walk(x, shape)).collect();
            Node {
                varying: nodes.iter().any(|n| n.varying),
                tower: 1,
                nesting: nodes.iter().map(|n| n.nesting).max().unwrap_or(0),
            }
        }
        Expr::Mul(xs) => {
            let nodes: Vec<Node> = xs.iter().map(|x| walk(x, shape)).collect();
            // Equal factors are grouped by the product rule (t·t·…·t is
            // t^n), so only different varying factors make a product costly.
            let varying: Vec<&Expr> = xs
                .iter()
                .zip(&nodes)
                .filter(|(_, n)| n.varying)
                .map(|(x, _)| x)
                .collect();
            // Counted by comparing each with those before it when there are
            // few (the usual product: no hashing of whole subtrees), through
            // a set when there are many.
            let distinct = if varying.len() <= 8 {
                (0..varying.len())
                    .filter(|&i| !varying[..i].contains(&varying[i]))
                    .count()
            } else {
                varying.iter().collect::<HashSet<_>>().len()
            };
            shape.factors = shape.factors.max(distinct);
            Node {
                varying: distinct > 0,
                tower: 1,
                nesting: nodes.iter().map(|n| n.nesting).max().unwrap_or(0),
            }
        }
        Expr::Pow(b, x) => {
            let base = walk(b, shape);
            let exponent = walk(x, shape);
            let varying = base.varying || exponent.varying;
            // A power with a varying exponent heads a tower one higher than
            // its exponent's; the base of a tower counts as its first level.
            let tower = if exponent.varying {
                let height = exponent.tower + 1;
                shape.tower = shape.tower.max(height);
                height
            } else {
                1
            };
            Node {
                varying,
                tower,
                nesting: base.nesting.max(exponent.nesting) + usize::from(varying),
            }
        }
        Expr::Call(_, a) => {
            let arg = walk(a, shape);
            Node {
                varying: arg.varying,
                tower: 1,
                nesting: arg.nesting + usize::from(arg.varying),
            }
        }
    };
    shape.nesting = shape.nesting.max(node.nesting);
    node
}

impl Shape {
    /// The first limit this shape passes, if any, in the order tower,
    /// nesting, product, number (the most specific reason first: a tower is
    /// also a nesting).
    pub fn exceeds(&self, limits: &Limits) -> Option<Complexity> {
        if self.tower > limits.tower {
            return Some(Complexity::PowerTower { height: self.tower });
        }
        if self.nesting > limits.nesting {
            return Some(Complexity::Nesting {
                depth: self.nesting,
            });
        }
        if self.factors > limits.factors {
            return Some(Complexity::Product {
                factors: self.factors,
            });
        }
        if self.digits > limits.digits {
            return Some(Complexity::LargeNumber {
                digits: self.digits,
            });
        }
        None
    }
}

/// Measures `e` and refuses it when it passes one of `limits`.
pub fn gate(e: &Expr, limits: &Limits) -> Result<Shape, TooComplex> {
    let shape = measure(e);
    match shape.exceeds(limits) {
        Some(reason) => Err(TooComplex { reason }),
        None => Ok(shape),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::syntax::{read_answer, Context, Mode};

    fn shape(text: &str) -> Shape {
        measure(
            &read_answer(text, &Context::new(Mode::Answer, &[]))
                .unwrap()
                .value,
        )
    }

    #[test]
    fn towers_count_their_levels() {
        assert_eq!(shape("t^t^t").tower, 3);
        assert_eq!(shape("t^2").tower, 0);
        assert_eq!(shape("2^t").tower, 2);
        assert_eq!(shape("cos(t)^cos(t)^2").tower, 2);
    }

    #[test]
    fn products_count_different_varying_factors() {
        assert_eq!(shape("(t+1)(t+2)(t+3)").factors, 3);
        assert_eq!(shape("t*t*t*t").factors, 1);
        assert_eq!(shape("2*pi*t").factors, 1);
    }

    #[test]
    fn nesting_counts_functions_and_varying_powers() {
        assert_eq!(shape("exp(t*exp(t*exp(t)))").nesting, 3);
        assert_eq!(shape("sin(2)*t").nesting, 0);
        assert_eq!(shape("sqrt(t+1)").nesting, 1);
    }

    #[test]
    fn numbers_count_digits_of_numerator_and_denominator() {
        assert_eq!(shape("1e-4000*t").digits, 4001);
        assert_eq!(shape("123456789012345678901234567890").digits, 30);
        assert_eq!(shape("2.5").digits, 1);
    }

    #[test]
    fn reasons_read_as_phrases() {
        assert_eq!(
            Complexity::PowerTower { height: 60 }.to_string(),
            "a tower of 60 powers"
        );
        assert_eq!(
            Complexity::LargeNumber { digits: 4001 }.to_string(),
            "a number of 4,001 digits"
        );
        assert_eq!(
            TooComplex::from(Complexity::Work {
                stage: Stage::Differentiating,
                limit: 8_000_000
            })
            .to_string(),
            "too complex to check: differentiating it takes more than 8,000,000 steps"
        );
    }

    #[test]
    fn a_budget_fails_only_past_its_limit() {
        let b = Budget::new(10);
        assert_eq!(b.charge(10), Ok(()));
        assert_eq!(b.check(), Ok(()));
        // A refused charge marks the limit passed, not the refused work.
        assert_eq!(b.charge(1_000), Err(OutOfWork));
        assert_eq!(b.used(), 11);
        assert_eq!(b.check(), Err(OutOfWork));
        assert_eq!(b.charge(0), Err(OutOfWork));
        let spent = Budget::new(10);
        spent.spend(12);
        assert_eq!((spent.used(), spent.check()), (12, Err(OutOfWork)));
    }
}
