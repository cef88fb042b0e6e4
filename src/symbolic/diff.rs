//! Differentiation with respect to any variable.
//!
//! The rules are the textbook ones; the result is simplified. An unknown
//! function `x(t)` differentiates to `x'(t)` when the variable is the
//! independent one.

use super::expr::{Expr, Func};
use super::simplify::simplify;

/// d e / d var, simplified. `independent` names the variable that unknown
/// functions (`Expr::Deriv`) depend on; derivatives of them with respect to
/// any other variable are zero.
pub fn differentiate(e: &Expr, var: &str, independent: &str) -> Expr {
    simplify(&derive(e, var, independent))
}

fn derive(e: &Expr, var: &str, independent: &str) -> Expr {
    match e {
        Expr::Num(_) | Expr::Const(_) => Expr::int(0),
        Expr::Sym(s) => Expr::int(if s == var { 1 } else { 0 }),
        Expr::Deriv(name, order) => {
            if var == independent {
                Expr::Deriv(name.clone(), order + 1)
            } else {
                Expr::int(0)
            }
        }
        Expr::Add(xs) => Expr::add(xs.iter().map(|x| derive(x, var, independent)).collect()),
        Expr::Mul(xs) => {
            // Product rule over n factors: Σ_i (x_i)' Π_{j≠i} x_j, skipping
            // factors that do not depend on the variable. Equal factors are
            // grouped first, (u^k)' = k·u^(k−1)·u', because the plain rule
            // makes n terms of n factors each: `t*t*…*t` with 5,000 factors
            // built 25 million nodes and took over half a minute.
            let mut groups: Vec<(&Expr, i64)> = Vec::new();
            for x in xs {
                match groups.iter_mut().find(|(g, _)| *g == x) {
                    Some((_, k)) => *k += 1,
                    None => groups.push((x, 1)),
                }
            }
            let power = |u: &Expr, k: i64| {
                if k == 1 {
                    u.clone()
                } else {
                    Expr::pow(u.clone(), Expr::int(k))
                }
            };
            // Many distinct varying factors, as in (t+1)(t+2)…(t+1388): the
            // flat rule is quadratic in size (5.8 million nodes, minutes).
            // Split the product in halves, (AB)' = A'B + AB', which is
            // O(n log n) and only O(log n) deeper.
            let varying = groups
                .iter()
                .filter(|(u, _)| depends_on(u, var, independent))
                .count();
            if varying > 8 {
                let (left, right) = xs.split_at(xs.len() / 2);
                let (a, b) = (Expr::mul(left.to_vec()), Expr::mul(right.to_vec()));
                return Expr::add(vec![
                    Expr::mul(vec![derive(&a, var, independent), b.clone()]),
                    Expr::mul(vec![a, derive(&b, var, independent)]),
                ]);
            }
            let mut terms = Vec::new();
            for (i, (ui, ki)) in groups.iter().enumerate() {
                if !depends_on(ui, var, independent) {
                    continue;
                }
                let mut factors: Vec<Expr> = Vec::with_capacity(groups.len() + 2);
                if *ki > 1 {
                    factors.push(Expr::int(*ki));
                    factors.push(power(ui, ki - 1));
                }
                factors.extend(
                    groups
                        .iter()
                        .enumerate()
                        .filter(|(j, _)| *j != i)
                        .map(|(_, (u, k))| power(u, *k)),
                );
                factors.push(derive(ui, var, independent));
                terms.push(Expr::mul(factors));
            }
            Expr::add(terms)
        }
        Expr::Pow(base, exponent) => {
            let base_varies = depends_on(base, var, independent);
            let exponent_varies = depends_on(exponent, var, independent);
            match (base_varies, exponent_varies) {
                (false, false) => Expr::int(0),
                // (u^n)' = n u^(n−1) u'
                (true, false) => Expr::mul(vec![
                    (**exponent).clone(),
                    Expr::pow(
                        (**base).clone(),
                        Expr::plus((**exponent).clone(), Expr::int(-1)),
                    ),
                    derive(base, var, independent),
                ]),
                // (a^v)' = a^v ln(a) v'
                (false, true) => Expr::mul(vec![
                    e.clone(),
                    Expr::call(Func::Ln, (**base).clone()),
                    derive(exponent, var, independent),
                ]),
                // (u^v)' = u^v (v' ln u + v u'/u)
                (true, true) => Expr::mul(vec![
                    e.clone(),
                    Expr::add(vec![
                        Expr::mul(vec![
                            derive(exponent, var, independent),
                            Expr::call(Func::Ln, (**base).clone()),
                        ]),
                        Expr::mul(vec![
                            (**exponent).clone(),
                            derive(base, var, independent),
                            Expr::recip((**base).clone()),
                        ]),
                    ]),
                ]),
            }
        }
        Expr::Call(f, u) => {
            if !depends_on(u, var, independent) {
                return Expr::int(0);
            }
            let du = derive(u, var, independent);
            let u = (**u).clone();
            let outer = match f {
                Func::Exp => e.clone(),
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
                    if *f == Func::Asin {
                        root
                    } else {
                        Expr::neg(root)
                    }
                }
                Func::Atan => Expr::recip(Expr::plus(Expr::int(1), Expr::pow(u, Expr::int(2)))),
                // |u|' = u/|u| (undefined at u = 0, as it should be)
                Func::Abs => Expr::div(u.clone(), Expr::call(Func::Abs, u)),
            };
            Expr::times(outer, du)
        }
    }
}

/// Whether `e` depends on `var` (unknown functions depend on the independent
/// variable).
pub fn depends_on(e: &Expr, var: &str, independent: &str) -> bool {
    let mut found = false;
    e.visit(&mut |node| match node {
        Expr::Sym(s) if s == var => found = true,
        Expr::Deriv(..) if var == independent => found = true,
        _ => {}
    });
    found
}
