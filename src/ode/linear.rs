//! From an equation as read to the linear form m x'' + c x' + k x = 0.
//!
//! Both sides are moved to the left and split, without expanding, into the
//! coefficients of x'', x' and x, a part free of x (which must vanish: no
//! forcing), and nonlinear terms. A nonlinear term that depends on x alone
//! and vanishes at x = 0 (the pendulum's sin x) is replaced by its
//! first-order Taylor term, as the section does in (8.5.12); any other is an
//! error that names it.

use super::OdeError;
use crate::symbolic::diff::differentiate;
use crate::symbolic::print::ascii;
use crate::symbolic::simplify::{simplify, simplify_assuming, Assumptions};
use crate::symbolic::Expr;
use crate::syntax::Equation;
use std::collections::BTreeSet;

/// The placeholder symbol x stands for while a nonlinear term is expanded.
const PLACEHOLDER: &str = "\u{1}x";

/// m x'' + c x' + k x = 0, as read.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearForm {
    /// The unknown function's name.
    pub dependent: String,
    /// Coefficient of x'' (m).
    pub m: Expr,
    /// Coefficient of x' (c).
    pub c: Expr,
    /// Coefficient of x (k).
    pub k: Expr,
    /// Nonlinear terms replaced by their linear Taylor term, as
    /// (original term, linear coefficient).
    pub linearised: Vec<(Expr, Expr)>,
    /// Whether the equation was multiplied by −1 so that m is positive, as
    /// the section's mass is: the x'' term as typed had a negative
    /// coefficient on its own side (`-m x'' - c x' - k x = 0`). Moving a
    /// term across `=` (`0 = x'' + x`, `k x = -m x''`) is no negation.
    pub negated: bool,
}

#[derive(Default)]
struct Parts {
    coefficients: [Vec<Expr>; 3],
    free: Vec<Expr>,
    nonlinear: Vec<Expr>,
}

impl Parts {
    fn scaled(self, factor: &Expr) -> Parts {
        let scale = |xs: Vec<Expr>| -> Vec<Expr> {
            xs.into_iter()
                .map(|x| Expr::times(factor.clone(), x))
                .collect()
        };
        let [c0, c1, c2] = self.coefficients;
        Parts {
            coefficients: [scale(c0), scale(c1), scale(c2)],
            free: scale(self.free),
            nonlinear: scale(self.nonlinear),
        }
    }

    fn extend(&mut self, other: Parts) {
        let [c0, c1, c2] = other.coefficients;
        self.coefficients[0].extend(c0);
        self.coefficients[1].extend(c1);
        self.coefficients[2].extend(c2);
        self.free.extend(other.free);
        self.nonlinear.extend(other.nonlinear);
    }
}

/// The names of the unknown functions in `e`.
fn unknowns(e: &Expr, out: &mut BTreeSet<String>) {
    e.visit(&mut |n| {
        if let Expr::Deriv(name, _) = n {
            out.insert(name.clone());
        }
    });
}

fn highest_order(e: &Expr) -> u32 {
    let mut order = 0;
    e.visit(&mut |n| {
        if let Expr::Deriv(_, k) = n {
            order = order.max(*k);
        }
    });
    order
}

fn split(e: &Expr) -> Result<Parts, OdeError> {
    if !e.contains_deriv() {
        return Ok(Parts {
            free: vec![e.clone()],
            ..Parts::default()
        });
    }
    match e {
        Expr::Deriv(name, order) => {
            if *order > 2 {
                return Err(OdeError::HigherDerivative {
                    order: *order,
                    term: ascii(e),
                    name: name.clone(),
                });
            }
            let mut parts = Parts::default();
            parts.coefficients[*order as usize].push(Expr::int(1));
            Ok(parts)
        }
        Expr::Add(terms) => {
            let mut parts = Parts::default();
            for term in terms {
                parts.extend(split(term)?);
            }
            Ok(parts)
        }
        Expr::Mul(factors) => {
            let (with, without): (Vec<&Expr>, Vec<&Expr>) =
                factors.iter().partition(|f| f.contains_deriv());
            if with.len() == 1 {
                let coefficient = Expr::mul(without.into_iter().cloned().collect());
                Ok(split(with[0])?.scaled(&coefficient))
            } else {
                Ok(nonlinear(e))
            }
        }
        Expr::Pow(base, exponent) if exponent.is_one() => split(base),
        _ => Ok(nonlinear(e)),
    }
}

fn nonlinear(e: &Expr) -> Parts {
    Parts {
        nonlinear: vec![e.clone()],
        ..Parts::default()
    }
}

/// Replaces x(t) (order 0) by the placeholder symbol.
fn with_placeholder(e: &Expr, name: &str) -> Expr {
    e.map_bottom_up(&mut |n| match n {
        Expr::Deriv(ref f, 0) if f == name => Expr::sym(PLACEHOLDER),
        other => other,
    })
}

/// Reads `equation` as a linear (or linearisable) second-order equation with
/// constant coefficients, homogeneous, in one unknown function of `t`.
pub fn linear_form(equation: &Equation) -> Result<LinearForm, OdeError> {
    read_form(equation, false)
}

/// [`linear_form`], the sides read the other way round once already when
/// `flipped`.
fn read_form(equation: &Equation, flipped: bool) -> Result<LinearForm, OdeError> {
    let mut names = BTreeSet::new();
    unknowns(&equation.lhs, &mut names);
    unknowns(&equation.rhs, &mut names);
    if names.len() > 1 {
        return Err(OdeError::TwoUnknowns {
            names: names.into_iter().collect(),
        });
    }
    let Some(dependent) = names.into_iter().next() else {
        return Err(OdeError::NoSecondDerivative {
            name: "x".to_string(),
        });
    };
    let moved = Expr::minus(equation.lhs.clone(), equation.rhs.clone());
    let order = highest_order(&moved);
    if order > 2 {
        // Find the offending term for the message.
        let term = find_term(&moved, |t| highest_order(t) > 2).unwrap_or_else(|| moved.clone());
        return Err(OdeError::HigherDerivative {
            order,
            term: ascii(&term),
            name: dependent,
        });
    }
    let parts = split(&moved)?;
    let mut k_terms = parts.coefficients[0].clone();
    let mut linearised = Vec::new();
    let mut free_terms = parts.free;
    if !parts.nonlinear.is_empty() {
        // The nonlinear terms and the constant terms are one function f(x)
        // that must vanish at 0 as a whole: e^x − 1 is linearised to x,
        // though neither e^x nor −1 vanishes alone. Terms in t stay
        // forcing.
        let (constant, forcing): (Vec<Expr>, Vec<Expr>) =
            free_terms.into_iter().partition(|e| !e.contains_sym("t"));
        free_terms = forcing;
        let mut f = parts.nonlinear.clone();
        let constant = simplify(&Expr::add(constant));
        if !constant.is_zero() {
            f.push(constant);
        }
        let term = Expr::add(f);
        let (original, coefficient) = linearise(&term, &dependent)?;
        k_terms.push(coefficient.clone());
        linearised.push((original, coefficient));
    }
    let m = simplify(&Expr::add(parts.coefficients[2].clone()));
    // Written with x'' on the right (`0 = x'' + 4x' + 3x`, `k x = -m x''` is
    // already fine), the left minus the right has a negative mass: read the
    // sides the other way round, so m, c, k are the physical constants.
    if !flipped && crate::symbolic::print::is_negative_term(&m) {
        return read_form(
            &Equation {
                lhs: equation.rhs.clone(),
                rhs: equation.lhs.clone(),
                ..equation.clone()
            },
            true,
        );
    }
    let c = simplify(&Expr::add(parts.coefficients[1].clone()));
    let k = simplify(&Expr::add(k_terms));
    let free = simplify(&Expr::add(free_terms));
    if !free.is_zero() {
        return Err(OdeError::Forcing { term: ascii(&free) });
    }
    if m.is_zero() {
        return Err(OdeError::NoSecondDerivative { name: dependent });
    }
    for (coefficient, what) in [(&m, "x''"), (&c, "x'"), (&k, "x")] {
        if coefficient.contains_sym("t") {
            return Err(OdeError::TimeDependentCoefficient {
                term: ascii(coefficient),
                of: what.replace('x', &dependent),
            });
        }
    }
    // Read the other way round, the sides were swapped; the equation was
    // negated only if the side that is now the right one holds the x''
    // term as typed (it had a negative coefficient there).
    let negated = flipped && highest_order(&equation.rhs) == 2;
    Ok(LinearForm {
        dependent,
        m,
        c,
        k,
        linearised,
        negated,
    })
}

/// The first term of a sum (or the expression) satisfying `pred`.
fn find_term(e: &Expr, pred: impl Fn(&Expr) -> bool) -> Option<Expr> {
    match e {
        Expr::Add(terms) => terms.iter().find(|t| pred(t)).cloned(),
        other if pred(other) => Some(other.clone()),
        _ => None,
    }
}

/// The first-order Taylor term of a nonlinear term f(x) with f(0) = 0.
fn linearise(term: &Expr, dependent: &str) -> Result<(Expr, Expr), OdeError> {
    let depends_on_derivatives = {
        let mut found = false;
        term.visit(&mut |n| {
            if matches!(n, Expr::Deriv(_, k) if *k > 0) {
                found = true;
            }
        });
        found
    };
    // Only a function of x is linearised (sin x, as in the pendulum); a
    // polynomial nonlinearity such as x² or x·sin x is an error, since
    // dropping it would silently change the equation.
    if depends_on_derivatives || !only_inside_calls(term, dependent) {
        return Err(OdeError::Nonlinear { term: ascii(term) });
    }
    let f = with_placeholder(term, dependent);
    // The equation's letters (g, l) are positive constants, as `solve`
    // assumes throughout, so `0·g/l` simplifies to 0.
    let letters = Assumptions::positive(term.symbols());
    let at_zero = simplify_assuming(&f.substitute_one(PLACEHOLDER, &Expr::int(0)), &letters);
    if !at_zero.is_zero() {
        return Err(OdeError::NotLinearisable {
            term: ascii(term),
            value: ascii(&at_zero),
        });
    }
    let slope = differentiate(&f, PLACEHOLDER, "t");
    let coefficient = simplify(&slope.substitute_one(PLACEHOLDER, &Expr::int(0)));
    if coefficient.contains_sym(PLACEHOLDER) || coefficient.is_zero() {
        return Err(OdeError::Nonlinear { term: ascii(term) });
    }
    Ok((term.clone(), coefficient))
}

/// Whether every occurrence of x(t) in `e` is inside a function call.
fn only_inside_calls(e: &Expr, dependent: &str) -> bool {
    match e {
        Expr::Deriv(name, 0) => name != dependent,
        Expr::Call(..) => true,
        Expr::Add(xs) | Expr::Mul(xs) => xs.iter().all(|x| only_inside_calls(x, dependent)),
        Expr::Pow(b, x) => only_inside_calls(b, dependent) && only_inside_calls(x, dependent),
        _ => true,
    }
}
