//! Formula answers: an expression in named variables (m, c, k, …), compared
//! with the reference at points drawn from the variables' ranges, keeping
//! only points that satisfy an optional constraint such as `c^2 < 4*m*k`.

use super::feedback::{Feedback, Finding, Secret};
use super::{Outcome, PrepareError};
use crate::numeric::random::{seed_of, Rng};
use crate::symbolic::budget::{gate, Budget, Complexity, Stage, ANSWER_LIMITS};
use crate::symbolic::compile::Program;
use crate::symbolic::eval::EvalError;
use crate::symbolic::print::ascii;
use crate::syntax::{read_expression, Context, Mode};
use std::collections::BTreeMap;

/// The default relative tolerance of formula answers.
pub const DEFAULT_TOLERANCE: f64 = 1e-6;
/// Points per formula check.
pub const POINTS: usize = 16;
/// Attempts to find points that satisfy the constraint.
const MAX_ATTEMPTS: usize = 2000;

/// A formula part, ready to check answers against.
pub struct PreparedFormula {
    variables: Vec<String>,
    /// Symbols with a fixed value (a student's drawn numbers): the reference
    /// and the answers may use them, and their values are substituted.
    fixed: BTreeMap<String, crate::symbolic::Expr>,
    points: Vec<Vec<f64>>,
    reference: Vec<f64>,
    tolerance: f64,
}

impl PreparedFormula {
    /// Prepares the reference `answer` over `variables` (ranges), with an
    /// optional `require` constraint (`lhs < rhs`, `lhs > rhs`, `<=`, `>=`).
    pub fn prepare(
        answer: &str,
        variables: &BTreeMap<String, (f64, f64)>,
        require: Option<&str>,
        tolerance: f64,
        seed: &[&str],
    ) -> Result<PreparedFormula, PrepareError> {
        Self::prepare_with(
            answer,
            variables,
            require,
            tolerance,
            seed,
            &BTreeMap::new(),
        )
    }

    /// [`PreparedFormula::prepare`] with symbols of fixed value (`fixed`),
    /// which the reference, the constraint and the answers may use.
    pub fn prepare_with(
        answer: &str,
        variables: &BTreeMap<String, (f64, f64)>,
        require: Option<&str>,
        tolerance: f64,
        seed: &[&str],
        fixed: &BTreeMap<String, crate::symbolic::Expr>,
    ) -> Result<PreparedFormula, PrepareError> {
        let names: Vec<String> = variables.keys().cloned().collect();
        let known: Vec<&str> = names.iter().map(String::as_str).collect();
        let mut readable = known.clone();
        readable.extend(fixed.keys().map(String::as_str));
        let ctx = Context::new(Mode::Expression, &readable);
        let parse = |what: &str, text: &str| {
            read_expression(text, &ctx)
                .map(|r| r.value.substitute(fixed))
                .map_err(|error| PrepareError::Parse {
                    what: what.to_string(),
                    text: text.to_string(),
                    error,
                })
        };
        let reference = Program::compile(&parse("the reference formula", answer)?, &known)
            .map_err(|e| PrepareError::Invalid(e.to_string()))?;
        let constraint = match require {
            Some(text) => Some(parse_constraint(text, &parse, &known)?),
            None => None,
        };
        let mut rng = Rng::new(seed_of(seed));
        let mut points = Vec::new();
        let mut values = Vec::new();
        for _ in 0..MAX_ATTEMPTS {
            if points.len() == POINTS {
                break;
            }
            let point: Vec<f64> = names
                .iter()
                .map(|n| {
                    let (lo, hi) = variables[n];
                    rng.range(lo, hi)
                })
                .collect();
            if let Some((lhs, op, rhs)) = &constraint {
                let (l, r) = (lhs.eval(&point), rhs.eval(&point));
                let ok = match *op {
                    "<" => l < r,
                    "<=" => l <= r,
                    ">" => l > r,
                    _ => l >= r,
                };
                if !ok {
                    continue;
                }
            }
            let v = reference.eval(&point);
            if v.is_finite() {
                points.push(point);
                values.push(v);
            }
        }
        if points.len() < POINTS / 2 {
            return Err(PrepareError::Invalid(format!(
                "only {} of {MAX_ATTEMPTS} points drawn from the ranges satisfy the constraint and give a finite reference; widen the ranges",
                points.len()
            )));
        }
        Ok(PreparedFormula {
            variables: names,
            fixed: fixed.clone(),
            points,
            reference: values,
            tolerance: if tolerance > 0.0 {
                tolerance
            } else {
                DEFAULT_TOLERANCE
            },
        })
    }

    /// Checks an answer.
    pub fn check(&self, answer: &str) -> Outcome {
        if answer.trim().is_empty() {
            return Outcome::empty();
        }
        let known: Vec<&str> = self.variables.iter().map(String::as_str).collect();
        let mut readable = known.clone();
        readable.extend(self.fixed.keys().map(String::as_str));
        let ctx = Context::new(Mode::Answer, &readable);
        let reading = match crate::syntax::read_answer(answer, &ctx) {
            Ok(r) => r,
            Err(e) => return Outcome::unparsed(answer, &e),
        };
        // The same shape limits and work budget as every answer: compiling
        // and evaluating at the points are charged.
        let refused = |reason: &Complexity| Outcome {
            interpreted: Some(ascii(&reading.value)),
            ..Outcome::too_complex(reason)
        };
        // A student's drawn numbers are substituted before anything is charged.
        let value = if self.fixed.is_empty() {
            reading.value.clone()
        } else {
            reading.value.substitute(&self.fixed)
        };
        if let Err(refusal) = gate(&value, &ANSWER_LIMITS) {
            return refused(&refusal.reason);
        }
        let budget = Budget::answer();
        let compiled = Program::compile_within(&value, &known, &budget);
        if let Err(EvalError::TooComplex { reason }) = &compiled {
            return refused(reason);
        }
        // Twice per point: the comparison, and the constant-factor check.
        let evaluations = 2 * self.points.len() as u64;
        if let Ok(program) = &compiled {
            if budget.charge(evaluations * program.len() as u64).is_err() {
                return refused(&budget.exhausted(Stage::Evaluating).reason);
            }
        }
        let interpreted = ascii(&reading.value);
        let Ok(program) = compiled else {
            return Outcome::unparsed(
                answer,
                &crate::syntax::ParseError::new(
                    crate::syntax::ParseErrorKind::Empty,
                    crate::syntax::Span::new(0, 0),
                ),
            );
        };
        let mut worst = (0.0f64, 0usize);
        for (i, (p, r)) in self.points.iter().zip(&self.reference).enumerate() {
            let y = program.eval(p);
            let e = if y.is_finite() {
                ((y - r) / r.abs().max(f64::MIN_POSITIVE)).abs()
            } else {
                f64::INFINITY
            };
            if e > worst.0 {
                worst = (e, i);
            }
        }
        let correct = worst.0 <= self.tolerance;
        let mut feedback = Vec::new();
        if correct {
            feedback.push(Feedback::Correct);
        } else {
            let p = &self.points[worst.1];
            let at: Vec<(String, f64)> = self
                .variables
                .iter()
                .zip(p)
                .map(|(n, v)| (n.clone(), *v))
                .collect();
            // A formula off by a constant factor (2, π, 2π, −1) says so.
            let values: Vec<f64> = self.points.iter().map(|p| program.eval(p)).collect();
            let ratios: Vec<f64> = values
                .iter()
                .zip(&self.reference)
                .filter(|(_, r)| **r != 0.0)
                .map(|(y, r)| y / r)
                .collect();
            let first = ratios.first().copied().unwrap_or(f64::NAN);
            let constant = ratios.len() >= 3
                && first.is_finite()
                && first.abs() > self.tolerance
                && (first - 1.0).abs() > self.tolerance
                && ratios
                    .iter()
                    .all(|r| (r - first).abs() <= self.tolerance * first.abs().max(1.0));
            if constant {
                feedback.push(Feedback::FormulaFactor { factor: first });
            }
            feedback.push(Feedback::FormulaDiffers {
                at,
                yours: program.eval(p),
                expected: Secret(self.reference[worst.1]),
            });
        }
        let mut outcome = Outcome::matched(
            correct,
            interpreted,
            feedback,
            Finding::FormulaError {
                error: worst.0,
                points: self.points.len(),
            },
        );
        outcome.warn(&reading.warnings);
        outcome
    }
}

type Side = Program;

fn parse_constraint(
    text: &str,
    parse: &dyn Fn(&str, &str) -> Result<crate::symbolic::Expr, PrepareError>,
    known: &[&str],
) -> Result<(Side, &'static str, Side), PrepareError> {
    for op in ["<=", ">=", "<", ">"] {
        if let Some((lhs, rhs)) = text.split_once(op) {
            let compile =
                |e| Program::compile(&e, known).map_err(|e| PrepareError::Invalid(e.to_string()));
            return Ok((
                compile(parse("the constraint", lhs)?)?,
                op,
                compile(parse("the constraint", rhs)?)?,
            ));
        }
    }
    Err(PrepareError::Invalid(format!(
        "the constraint `{text}` needs one of <, <=, >, >="
    )))
}
