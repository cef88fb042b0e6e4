//! Equation answers: a typed equation (the characteristic equation `s^2 + 4s + 2 = 0`,
//! or the reduced ODE `x'' + 4x' + 2x = 0`) is right when it is the asked one up to a
//! nonzero constant factor and rearrangement: `2s^2 + 8s + 4 = 0` and `s^2 = -4s - 2`
//! are both right.
//!
//! Both equations are moved to one side, P = lhs − rhs, and compared at points spread over
//! several orders of magnitude of the unknowns (each derivative x, x', x'' is an unknown
//! of its own, since the equation is an identity in them): the answer's Q must equal λ·P
//! for one nonzero λ, to the tolerance relative to the size of the terms at each point.
//! A point where a small term is hidden by a large one is covered by points at other
//! magnitudes, where it is not.

use super::feedback::{EquationForm, Feedback, Finding, Secret};
use super::{Outcome, PrepareError};
use crate::numeric::random::{seed_of, Rng};
use crate::symbolic::eval::{deriv_key, eval_real, Bindings};
use crate::symbolic::print::{ascii, unicode};
use crate::symbolic::Expr;
use crate::syntax::{read_equation, Context, Mode};
use std::collections::BTreeMap;

/// The default tolerance, relative to the size of the equation's terms.
pub const DEFAULT_TOLERANCE: f64 = 1e-3;
/// Points an equation is compared at.
const POINTS: usize = 16;

/// An unknown of an equation: a symbol (`s`) or a derivative of the unknown function.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Unknown {
    Symbol(String),
    Derivative(String, u32),
}

impl Unknown {
    fn key(&self) -> String {
        match self {
            Unknown::Symbol(s) => s.clone(),
            Unknown::Derivative(name, order) => deriv_key(name, *order),
        }
    }
}

fn unknowns(e: &Expr) -> Vec<Unknown> {
    let mut out = Vec::new();
    e.visit(&mut |x| {
        let u = match x {
            Expr::Sym(s) => Unknown::Symbol(s.to_string()),
            Expr::Deriv(name, order) => Unknown::Derivative(name.clone(), *order),
            _ => return,
        };
        if !out.contains(&u) {
            out.push(u);
        }
    });
    out.sort();
    out
}

/// An equation part, ready to check answers against.
#[derive(Clone, Debug, PartialEq)]
pub struct PreparedEquation {
    /// lhs − rhs of the reference.
    difference: Expr,
    unknowns: Vec<Unknown>,
    /// The reference as written, with values substituted (Unicode).
    shown: String,
    points: Vec<Bindings>,
    tolerance: f64,
}

/// (value, size of the terms) of `e` at each of `points`; NaN where it does not
/// evaluate.
fn values_at(e: &Expr, points: &[Bindings]) -> Vec<(f64, f64)> {
    let terms: Vec<&Expr> = match e {
        Expr::Add(terms) => terms.iter().collect(),
        other => vec![other],
    };
    points
        .iter()
        .map(|p| {
            let mut total = 0.0;
            let mut size = 0.0;
            for t in &terms {
                let v = eval_real(t, p).unwrap_or(f64::NAN);
                total += v;
                size += v.abs();
            }
            (total, size)
        })
        .collect()
}

/// `lhs − rhs` of an equation as read.
fn difference(lhs: Expr, rhs: Expr) -> Expr {
    Expr::minus(lhs, rhs)
}

impl PreparedEquation {
    /// Prepares the reference `answer` with `values` substituted for symbols.
    pub fn prepare(
        answer: &str,
        values: &BTreeMap<String, Expr>,
        tolerance: f64,
        seed: &[&str],
    ) -> Result<PreparedEquation, PrepareError> {
        // A class with variants prepares the part once per student's draw,
        // with the same text; the reader keeps the reading.
        let read = read_equation(answer, &Context::open(Mode::Equation))
            .map(|r| r.value)
            .map_err(|error| PrepareError::Parse {
                what: "the reference equation".to_string(),
                text: answer.to_string(),
                error,
            })?;
        let lhs = read.lhs.substitute(values);
        let rhs = read.rhs.substitute(values);
        let shown = format!(
            "{} = {}",
            unicode(&crate::symbolic::simplify::simplify(&lhs)),
            unicode(&crate::symbolic::simplify::simplify(&rhs))
        );
        let difference = difference(lhs, rhs);
        let unknowns = unknowns(&difference);
        if unknowns.is_empty() {
            return Err(PrepareError::Invalid(format!(
                "the reference equation `{answer}` has no unknown once the values are substituted"
            )));
        }
        let mut rng = Rng::new(seed_of(seed));
        let points = (0..POINTS)
            .map(|_| {
                unknowns
                    .iter()
                    .map(|u| {
                        let magnitude = 10f64.powf(rng.range(-1.5, 1.5));
                        let sign = if rng.unit() < 0.5 { -1.0 } else { 1.0 };
                        (u.key(), sign * magnitude)
                    })
                    .collect()
            })
            .collect();
        let prepared = PreparedEquation {
            difference,
            unknowns,
            shown,
            points,
            tolerance: if tolerance > 0.0 {
                tolerance
            } else {
                DEFAULT_TOLERANCE
            },
        };
        if prepared
            .values(&prepared.difference)
            .iter()
            .all(|(v, _)| *v == 0.0)
        {
            return Err(PrepareError::Invalid(format!(
                "the reference equation `{answer}` holds for every value of its unknowns"
            )));
        }
        Ok(prepared)
    }

    /// The reference, as shown in a key (Unicode).
    pub fn shown(&self) -> &str {
        &self.shown
    }

    /// (value, size of the terms) of `e` at each point; NaN where it does not evaluate.
    fn values(&self, e: &Expr) -> Vec<(f64, f64)> {
        values_at(e, &self.points)
    }

    /// Checks a typed equation.
    pub fn check(&self, answer: &str) -> Outcome {
        if answer.trim().is_empty() {
            return Outcome::empty();
        }
        let read = match read_equation(answer, &Context::open(Mode::Equation)) {
            Ok(r) => r,
            Err(e) => {
                let mut outcome = Outcome::unparsed(answer, &e);
                if matches!(
                    e.kind,
                    crate::syntax::ParseErrorKind::MissingEquals
                        | crate::syntax::ParseErrorKind::TooManyEquals { .. }
                ) {
                    outcome.feedback.push(Feedback::NotAnEquation);
                }
                return outcome;
            }
        };
        let interpreted = format!("{} = {}", ascii(&read.value.lhs), ascii(&read.value.rhs));
        // The same shape limits as every answer.
        for side in [&read.value.lhs, &read.value.rhs] {
            if let Err(refused) =
                crate::symbolic::budget::gate(side, &crate::symbolic::budget::ANSWER_LIMITS)
            {
                return Outcome {
                    interpreted: Some(interpreted),
                    ..Outcome::too_complex(&refused.reason)
                };
            }
        }
        let mut q = difference(read.value.lhs, read.value.rhs);
        let mut feedback = Vec::new();
        // A single unknown written in another letter (`r` for `s`, `y` for `x`) is read
        // as the asked one's.
        let theirs = unknowns(&q);
        if theirs != self.unknowns {
            if let Some((from, to)) = renaming(&theirs, &self.unknowns) {
                q = rename(&q, &from, &to);
                feedback.push(Feedback::EquationVariable {
                    yours: from,
                    expected: to,
                });
            }
        }
        let ours = self.values(&self.difference);
        let yours = self.values(&q);
        let trivial = yours.iter().all(|(v, _)| *v == 0.0);
        let residual = worst_residual(&yours, &ours);
        let correct = !trivial && residual <= self.tolerance;
        if correct {
            feedback.insert(0, Feedback::Correct);
        } else if trivial {
            feedback.push(Feedback::EquationTrivial);
        } else if let Some(asked) = self.other_form(&q) {
            feedback.push(Feedback::EquationOtherForm { asked });
        } else {
            feedback.push(Feedback::EquationNotEquivalent {
                expected: Secret(self.shown.clone()),
            });
        }
        let residual = if residual.is_finite() {
            residual
        } else {
            f64::MAX
        };
        let mut outcome = Outcome::matched(
            correct,
            interpreted,
            feedback,
            Finding::Proportional { residual },
        );
        outcome.warn(&read.warnings);
        outcome
    }
}

/// The one letter to rename, when the answer's unknowns are the reference's but for one
/// symbol or one function name.
fn renaming(theirs: &[Unknown], ours: &[Unknown]) -> Option<(String, String)> {
    let symbols = |u: &[Unknown]| -> Vec<String> {
        u.iter()
            .filter_map(|x| match x {
                Unknown::Symbol(s) => Some(s.clone()),
                _ => None,
            })
            .collect()
    };
    let functions = |u: &[Unknown]| -> Vec<String> {
        let mut names: Vec<String> = u
            .iter()
            .filter_map(|x| match x {
                Unknown::Derivative(n, _) => Some(n.clone()),
                _ => None,
            })
            .collect();
        names.dedup();
        names
    };
    let (ts, os) = (symbols(theirs), symbols(ours));
    let (tf, of) = (functions(theirs), functions(ours));
    if ts.len() == 1 && os.len() == 1 && ts != os && tf == of {
        return Some((ts[0].clone(), os[0].clone()));
    }
    if tf.len() == 1 && of.len() == 1 && tf != of && ts == os {
        return Some((tf[0].clone(), of[0].clone()));
    }
    None
}

fn rename(e: &Expr, from: &str, to: &str) -> Expr {
    e.map_bottom_up(&mut |x| match x {
        Expr::Sym(s) if s == from => Expr::sym(to),
        Expr::Deriv(n, k) if n == from => Expr::Deriv(to.to_string(), k),
        other => other,
    })
}

/// The worst relative residual of `yours` against λ·`ours` (values and sizes of
/// their terms at the same points), for the factor λ fitted by weighted least
/// squares; infinite when no nonzero finite λ fits.
fn worst_residual(yours: &[(f64, f64)], ours: &[(f64, f64)]) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for ((s, _), (r, size)) in yours.iter().zip(ours) {
        if *size > 0.0 {
            let w = 1.0 / (size * size);
            num += w * s * r;
            den += w * r * r;
        }
    }
    let lambda = if den > 0.0 { num / den } else { f64::NAN };
    if !lambda.is_finite() || lambda == 0.0 {
        return f64::INFINITY;
    }
    let mut residual: f64 = 0.0;
    for ((s, s_size), (r, r_size)) in yours.iter().zip(ours) {
        let scale = s_size + lambda.abs() * r_size;
        let e = (s - lambda * r).abs() / scale.max(f64::MIN_POSITIVE);
        residual = if e.is_finite() {
            residual.max(e)
        } else {
            f64::INFINITY
        };
    }
    residual
}

/// The characteristic polynomial of a linear equation in the derivatives of one
/// function: each x⁽ⁿ⁾ becomes sⁿ (what trying x = e^(st) and dividing by it
/// gives).
fn characteristic_of(e: &Expr, s: &str) -> Expr {
    e.map_bottom_up(&mut |x| match x {
        Expr::Deriv(_, order) => Expr::pow(Expr::sym(s), Expr::int(i64::from(order))),
        other => other,
    })
}

/// The one function whose derivatives are all of `unknowns`, if so.
fn one_function(unknowns: &[Unknown]) -> Option<&str> {
    let mut names = unknowns.iter().map(|u| match u {
        Unknown::Derivative(name, _) => Some(name.as_str()),
        Unknown::Symbol(_) => None,
    });
    let first = names.next()??;
    names.all(|n| n == Some(first)).then_some(first)
}

/// The one symbol that is all of `unknowns`, if so.
fn one_symbol(unknowns: &[Unknown]) -> Option<&str> {
    match unknowns {
        [Unknown::Symbol(s)] => Some(s),
        _ => None,
    }
}

impl PreparedEquation {
    /// Whether `q` (an answer moved to one side) is the reference in its other
    /// form: the differential equation of a characteristic equation or the other
    /// way round, in any letters.
    fn other_form(&self, q: &Expr) -> Option<EquationForm> {
        let theirs = unknowns(q);
        let (ours, yours, asked) =
            if let (Some(s), Some(_)) = (one_symbol(&self.unknowns), one_function(&theirs)) {
                (
                    self.difference.clone(),
                    characteristic_of(q, s),
                    EquationForm::Characteristic,
                )
            } else if let (Some(_), Some(s)) = (one_function(&self.unknowns), one_symbol(&theirs)) {
                (
                    characteristic_of(&self.difference, s),
                    q.clone(),
                    EquationForm::Differential,
                )
            } else {
                return None;
            };
        // Both are polynomials in one letter now; compare them at spread points
        // of it, as answers are.
        let letter = unknowns(&ours);
        let [Unknown::Symbol(s)] = letter.as_slice() else {
            return None;
        };
        let mut rng = Rng::new(seed_of(&["other form"]));
        let points: Vec<Bindings> = (0..POINTS)
            .map(|_| {
                let magnitude = 10f64.powf(rng.range(-1.5, 1.5));
                let sign = if rng.unit() < 0.5 { -1.0 } else { 1.0 };
                std::iter::once((s.clone(), sign * magnitude)).collect()
            })
            .collect();
        let at = |e: &Expr| values_at(e, &points);
        let (ours, yours) = (at(&ours), at(&yours));
        if yours.iter().all(|(v, _)| *v == 0.0) {
            return None;
        }
        (worst_residual(&yours, &ours) <= self.tolerance).then_some(asked)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(reference: &str, answer: &str) -> Outcome {
        PreparedEquation::prepare(reference, &BTreeMap::new(), DEFAULT_TOLERANCE, &["t"])
            .unwrap()
            .check(answer)
    }

    #[test]
    fn equations_up_to_a_factor() {
        for answer in [
            "s^2 + 4s + 2 = 0",
            "2s^2 + 8s + 4 = 0",
            "s^2 = -4s - 2",
            "0 = -s² - 4s - 2",
            "r^2 + 4r + 2 = 0",
        ] {
            assert!(check("s^2 + 4*s + 2 = 0", answer).correct, "{answer}");
        }
        for answer in [
            "s^2 + 4s - 2 = 0",
            "s^2 + 4s = 0",
            "s^2 + 4.1s + 2 = 0",
            "0 = 0",
            "s + 4 + 2/s = 0",
        ] {
            assert!(!check("s^2 + 4*s + 2 = 0", answer).correct, "{answer}");
        }
        assert!(check("x'' + 4x' + 2x = 0", "5x'' + 20x' + 10x = 0").correct);
        assert!(check("x'' + 4x' + 2x = 0", "y'' = -4y' - 2y").correct);
        assert!(!check("x'' + 4x' + 2x = 0", "x'' + 2x' + 4x = 0").correct);
        assert!(check("x'' + 4x' + 2x = 0", "s^2 + 4s + 2")
            .feedback
            .contains(&Feedback::NotAnEquation));
        assert!(check("s^2 + 4*s + 2 = 0", "0 = 0")
            .feedback
            .contains(&Feedback::EquationTrivial));
    }
}
