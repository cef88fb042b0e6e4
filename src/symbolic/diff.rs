//! Differentiation with respect to any variable.
//!
//! The rules are the textbook ones; the result is simplified. An unknown
//! function `x(t)` differentiates to `x'(t)` when the variable is the
//! independent one.
//!
//! Cost: a derivative copies subtrees (the chain rule copies the argument,
//! `(u^v)'` copies u, v and u^v), so a tower or nesting of depth n has a
//! derivative of about n² nodes. [`differentiate_within`] charges every node
//! it builds to a [`Budget`] and stops when it runs out; [`differentiate`]
//! is for expressions the program built itself (references, solutions).

use super::budget::{Budget, OutOfWork, Stage, TooComplex};
use super::expr::{Expr, Func};
use super::simplify::{self, Assumptions, StopReason};
use std::collections::HashMap;

/// d e / d var, simplified. `independent` names the variable that unknown
/// functions (`Expr::Deriv`) depend on; derivatives of them with respect to
/// any other variable are zero.
///
/// The derivative itself is not metered (simplifying it is, within
/// [`CALL_WORK`](super::budget::CALL_WORK)); use [`differentiate_within`] for what people typed.
pub fn differentiate(e: &Expr, var: &str, independent: &str) -> Expr {
    simplify::simplify(&derivative_for_evaluation(e, var, independent))
}

/// The derivative of `e` as the differentiation rules build it, not
/// simplified: for evaluating numerically (a reference's velocity, compiled
/// beside it), where simplifying it first costs more than the compiler's own
/// folding of constants and sharing of equal subexpressions saves.
pub fn derivative_for_evaluation(e: &Expr, var: &str, independent: &str) -> Expr {
    let unmetered = Budget::new(u64::MAX);
    let dx = Dx {
        var,
        independent,
        budget: &unmetered,
    };
    // An unlimited budget does not run out.
    dx.derive(e).unwrap_or_else(|OutOfWork| Expr::int(0))
}

/// [`differentiate`] within `budget`, which every node built and every
/// simplification step is charged to; too complex when it runs out.
pub fn differentiate_within(
    e: &Expr,
    var: &str,
    independent: &str,
    budget: &Budget,
) -> Result<Expr, TooComplex> {
    let dx = Dx {
        var,
        independent,
        budget,
    };
    let d = dx
        .derive(e)
        .map_err(|OutOfWork| budget.exhausted(Stage::Differentiating))?;
    // By value: a refusal then drops the derivative instead of copying it.
    let simplified = simplify::run_owned(d, &Assumptions::default(), budget);
    if simplified.stop == StopReason::OutOfWork {
        return Err(budget.exhausted(Stage::Simplifying));
    }
    Ok(simplified.expr)
}

type Step<T> = Result<T, OutOfWork>;

/// The units charged per node a derivative builds or copies. A new node is
/// an allocation, later a drop, and a node every later stage walks: about
/// four times the cost of visiting one (measured: ~90 ns per node against
/// ~25 ns per unit elsewhere), so a refused derivative stops at about a
/// million nodes (some 60 MB) rather than four.
const NODE_WORK: u64 = 8;

/// What the rules need: the variable, the independent variable, and the
/// budget every node is charged to.
struct Dx<'a> {
    var: &'a str,
    independent: &'a str,
    budget: &'a Budget,
}

impl Dx<'_> {
    /// A copy of `e`, charged [`NODE_WORK`] per node.
    fn copy(&self, e: &Expr) -> Step<Expr> {
        self.budget.charge(NODE_WORK * e.size() as u64)?;
        Ok(e.clone())
    }

    /// [`depends_on`], charged by the nodes it visits.
    fn depends(&self, e: &Expr) -> Step<bool> {
        let mut visited = 0u64;
        let found = depends_counted(e, self.var, self.independent, &mut visited);
        self.budget.charge(visited)?;
        Ok(found)
    }

    fn derive(&self, e: &Expr) -> Step<Expr> {
        self.budget.charge(NODE_WORK)?;
        Ok(match e {
            Expr::Num(_) | Expr::Const(_) => Expr::int(0),
            Expr::Sym(s) => Expr::int(if s == self.var { 1 } else { 0 }),
            Expr::Deriv(name, order) => {
                if self.var == self.independent {
                    Expr::Deriv(name.clone(), order + 1)
                } else {
                    Expr::int(0)
                }
            }
            Expr::Add(xs) => Expr::add(xs.iter().map(|x| self.derive(x)).collect::<Step<_>>()?),
            Expr::Mul(xs) => self.product(xs)?,
            Expr::Pow(base, exponent) => self.power(e, base, exponent)?,
            Expr::Call(f, u) => self.call(e, *f, u)?,
        })
    }

    fn product(&self, xs: &[Expr]) -> Step<Expr> {
        // Product rule over n factors: Σ_i (x_i)' Π_{j≠i} x_j, skipping
        // factors that do not depend on the variable. Equal factors are
        // grouped first, (u^k)' = k·u^(k−1)·u', because the plain rule makes
        // n terms of n factors each: `t*t*…*t` with 5,000 factors built 25
        // million nodes and took over half a minute. (Grouped through a
        // hash map: a search of the groups made this quadratic again.)
        let mut groups: Vec<(&Expr, i64)> = Vec::new();
        let mut index: HashMap<&Expr, usize> = HashMap::with_capacity(xs.len());
        for x in xs {
            self.budget.charge(1)?;
            match index.get(x) {
                Some(&i) => groups[i].1 += 1,
                None => {
                    index.insert(x, groups.len());
                    groups.push((x, 1));
                }
            }
        }
        let mut varying = Vec::with_capacity(groups.len());
        for (u, _) in &groups {
            varying.push(self.depends(u)?);
        }
        // Many distinct varying factors, as in (t+1)(t+2)…(t+1388): the flat
        // rule is quadratic in size (5.8 million nodes, minutes). Split the
        // product in halves, (AB)' = A'B + AB', which is O(n log n) and only
        // O(log n) deeper.
        if varying.iter().filter(|v| **v).count() > 8 {
            let (left, right) = xs.split_at(xs.len() / 2);
            let copy_all = |part: &[Expr]| -> Step<Expr> {
                Ok(Expr::mul(
                    part.iter().map(|x| self.copy(x)).collect::<Step<_>>()?,
                ))
            };
            let (a, b) = (copy_all(left)?, copy_all(right)?);
            let (da, db) = (self.derive(&a)?, self.derive(&b)?);
            let (a2, b2) = (self.copy(&a)?, self.copy(&b)?);
            return Ok(Expr::add(vec![
                Expr::mul(vec![da, b2]),
                Expr::mul(vec![a2, db]),
            ]));
        }
        let power = |u: &Expr, k: i64| -> Step<Expr> {
            let u = self.copy(u)?;
            Ok(if k == 1 {
                u
            } else {
                Expr::pow(u, Expr::int(k))
            })
        };
        let mut terms = Vec::new();
        for (i, (ui, ki)) in groups.iter().enumerate() {
            if !varying[i] {
                continue;
            }
            let mut factors: Vec<Expr> = Vec::with_capacity(groups.len() + 2);
            if *ki > 1 {
                factors.push(Expr::int(*ki));
                factors.push(power(ui, ki - 1)?);
            }
            for (j, (u, k)) in groups.iter().enumerate() {
                if j != i {
                    factors.push(power(u, *k)?);
                }
            }
            factors.push(self.derive(ui)?);
            terms.push(Expr::mul(factors));
        }
        Ok(Expr::add(terms))
    }

    fn power(&self, e: &Expr, base: &Expr, exponent: &Expr) -> Step<Expr> {
        let base_varies = self.depends(base)?;
        let exponent_varies = self.depends(exponent)?;
        Ok(match (base_varies, exponent_varies) {
            (false, false) => Expr::int(0),
            // (u^n)' = n u^(n−1) u'
            (true, false) => Expr::mul(vec![
                self.copy(exponent)?,
                Expr::pow(
                    self.copy(base)?,
                    Expr::plus(self.copy(exponent)?, Expr::int(-1)),
                ),
                self.derive(base)?,
            ]),
            // (a^v)' = a^v ln(a) v'
            (false, true) => Expr::mul(vec![
                self.copy(e)?,
                Expr::call(Func::Ln, self.copy(base)?),
                self.derive(exponent)?,
            ]),
            // (u^v)' = u^v (v' ln u + v u'/u)
            (true, true) => Expr::mul(vec![
                self.copy(e)?,
                Expr::add(vec![
                    Expr::mul(vec![
                        self.derive(exponent)?,
                        Expr::call(Func::Ln, self.copy(base)?),
                    ]),
                    Expr::mul(vec![
                        self.copy(exponent)?,
                        self.derive(base)?,
                        Expr::recip(self.copy(base)?),
                    ]),
                ]),
            ]),
        })
    }

    fn call(&self, e: &Expr, f: Func, u: &Expr) -> Step<Expr> {
        if !self.depends(u)? {
            return Ok(Expr::int(0));
        }
        let du = self.derive(u)?;
        let u = self.copy(u)?;
        let outer = match f {
            Func::Exp => self.copy(e)?,
            Func::Ln => Expr::recip(u),
            Func::Sin => Expr::call(Func::Cos, u),
            Func::Cos => Expr::neg(Expr::call(Func::Sin, u)),
            // tan' = 1/cos²
            Func::Tan => Expr::pow(Expr::call(Func::Cos, u), Expr::int(-2)),
            Func::Sinh => Expr::call(Func::Cosh, u),
            Func::Cosh => Expr::call(Func::Sinh, u),
            // tanh' = 1/cosh²
            Func::Tanh => Expr::pow(Expr::call(Func::Cosh, u), Expr::int(-2)),
            // asin' = 1/√(1−u²), acos' = −1/√(1−u²)
            Func::Asin | Func::Acos => {
                let root = Expr::pow(
                    Expr::minus(Expr::int(1), Expr::pow(u, Expr::int(2))),
                    Expr::frac(-1, 2),
                );
                if f == Func::Asin {
                    root
                } else {
                    Expr::neg(root)
                }
            }
            Func::Atan => Expr::recip(Expr::plus(Expr::int(1), Expr::pow(u, Expr::int(2)))),
            // |u|' = u/|u| (undefined at u = 0, as it should be)
            Func::Abs => {
                let copy = self.copy(&u)?;
                Expr::div(u, Expr::call(Func::Abs, copy))
            }
        };
        Ok(Expr::times(outer, du))
    }
}

/// Whether `e` depends on `var` (unknown functions depend on the independent
/// variable).
pub fn depends_on(e: &Expr, var: &str, independent: &str) -> bool {
    depends_counted(e, var, independent, &mut 0)
}

/// [`depends_on`], counting the nodes visited; stops at the first hit.
fn depends_counted(e: &Expr, var: &str, independent: &str, visited: &mut u64) -> bool {
    *visited += 1;
    match e {
        Expr::Sym(s) => s == var,
        Expr::Deriv(..) => var == independent,
        Expr::Num(_) | Expr::Const(_) => false,
        Expr::Add(xs) | Expr::Mul(xs) => xs
            .iter()
            .any(|x| depends_counted(x, var, independent, visited)),
        Expr::Pow(a, b) => {
            depends_counted(a, var, independent, visited)
                || depends_counted(b, var, independent, visited)
        }
        Expr::Call(_, a) => depends_counted(a, var, independent, visited),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::symbolic::budget::CALL_WORK;

    #[test]
    fn the_budgeted_derivative_equals_the_convenience_one() {
        let e = Expr::pow(Expr::sym("t"), Expr::sym("t"));
        assert_eq!(
            differentiate_within(&e, "t", "t", &Budget::new(CALL_WORK)),
            Ok(differentiate(&e, "t", "t"))
        );
    }

    #[test]
    fn running_out_while_differentiating_says_so() {
        let mut tower = Expr::sym("t");
        for _ in 0..30 {
            tower = Expr::pow(Expr::sym("t"), tower);
        }
        let budget = Budget::new(1000);
        let refused = differentiate_within(&tower, "t", "t", &budget).unwrap_err();
        assert_eq!(
            refused.reason,
            crate::symbolic::budget::Complexity::Work {
                stage: Stage::Differentiating,
                limit: 1000
            }
        );
        // Stopped soon after the limit: the last charge is one subtree.
        assert!(budget.used() < 2000, "{}", budget.used());
    }
}
