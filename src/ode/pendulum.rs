//! The pendulum written as the section writes it (8.5.10)–(8.5.19): its g/l
//! kept whole, x'' = −(g/l) sin x and x'' = −(g/l) x, the roots ±i√(g/l),
//! x = α cos(√(g/l) t) and the period T = 2π√(l/g). The solver's simplified
//! forms of the same values read −g·sin(x)/l, √g/√l and 2·π·√l/√g: exact,
//! but not the section's. [`BookForm`] rewrites a pendulum's expressions for
//! display only; every value it is given has been computed and checked as
//! simplified, and nothing reads the rewritten trees back.

use super::model::Solution;
use crate::symbolic::Expr;

/// How a pendulum's expressions are shown in the section's notation.
#[derive(Clone, Debug, PartialEq)]
pub struct BookForm {
    /// The pendulum's a² (g/l), as solved: a product of letters' powers.
    a2: Vec<Expr>,
    /// Its reciprocal's factors (l/g).
    a2_inverse: Vec<Expr>,
    /// √(a²) as solved (√g·√l⁻¹): the factors the solver's roots and
    /// solutions hold.
    root: Vec<Expr>,
    /// 1/√(a²) as solved.
    root_inverse: Vec<Expr>,
}

impl BookForm {
    /// The book form of `solution`, when the steps write it as the
    /// pendulum's (see [`super::steps::Notation::pendulum`]) and its g/l is
    /// a ratio of letters (g/l, g/L); `None` for numbers (x'' + 4.9x = 0
    /// keeps its numbers) and for anything else.
    pub fn of(solution: &Solution) -> Option<BookForm> {
        if !super::steps::notation(solution).pendulum {
            return None;
        }
        let a2 = letter_powers(&solution.q.a2)?;
        // A ratio: g/l, not a product g·l or one letter, which need no
        // keeping whole.
        let ratio = a2.len() >= 2
            && a2.iter().any(
                |f| matches!(f, Expr::Pow(_, x) if matches!(&**x, Expr::Num(n) if n.is_negative())),
            );
        if !ratio {
            return None;
        }
        let root = match solution.frequency.as_ref()? {
            Expr::Mul(xs) => xs.clone(),
            other => vec![other.clone()],
        };
        Some(BookForm {
            a2_inverse: a2.iter().map(inverse).collect(),
            root_inverse: root.iter().map(inverse).collect(),
            a2,
            root,
        })
    }

    /// g/l as one fraction (g·l⁻¹).
    fn ratio(&self) -> Expr {
        Expr::mul(self.a2.clone())
    }

    /// l/g as one fraction, its numerator first (l·g⁻¹, the tree of
    /// `Expr::div(l, g)`).
    fn inverse_ratio(&self) -> Expr {
        let mut factors = self.a2_inverse.clone();
        factors.sort_by_key(
            |f| matches!(f, Expr::Pow(_, x) if matches!(&**x, Expr::Num(n) if n.is_negative())),
        );
        Expr::mul(factors)
    }

    /// `e` with g/l kept whole: √(g/l) and √(l/g) for the solver's √g/√l
    /// and √l/√g, and (g/l)·x for g·x/l (a product nested in the product,
    /// which the printers bracket).
    pub fn show(&self, e: &Expr) -> Expr {
        match e {
            Expr::Num(_) | Expr::Const(_) | Expr::Sym(_) | Expr::Deriv(..) => e.clone(),
            Expr::Add(xs) => Expr::Add(xs.iter().map(|x| self.show(x)).collect()),
            Expr::Call(f, a) => Expr::call(*f, self.show(a)),
            Expr::Pow(b, x) => {
                if self.root.len() == 1 && &self.root[0] == e {
                    return Expr::sqrt(self.ratio());
                }
                if self.root_inverse.len() == 1 && &self.root_inverse[0] == e {
                    return Expr::sqrt(self.inverse_ratio());
                }
                Expr::pow(self.show(b), self.show(x))
            }
            Expr::Mul(xs) => {
                let mut factors: Vec<Expr> = xs.iter().map(|x| self.show(x)).collect();
                let mut found = Vec::new();
                for (part, whole) in [
                    (&self.root, Expr::sqrt(self.ratio())),
                    (&self.root_inverse, Expr::sqrt(self.inverse_ratio())),
                    (&self.a2, self.ratio()),
                    (&self.a2_inverse, self.inverse_ratio()),
                ] {
                    if take(&mut factors, part) {
                        found.push(whole);
                    }
                }
                if found.is_empty() {
                    return Expr::Mul(factors);
                }
                // After a leading number, before the rest: −(g/l)·sin(x),
                // √(g/l)·t.
                let at = usize::from(matches!(factors.first(), Some(Expr::Num(_))));
                for (i, whole) in found.into_iter().enumerate() {
                    factors.insert(at + i, whole);
                }
                match <[Expr; 1]>::try_from(factors) {
                    Ok([one]) => one,
                    Err(factors) => Expr::Mul(factors),
                }
            }
        }
    }

    /// The period in the equation's letters, 2π√(l/g) as (8.5.19) writes
    /// it (2π√(m/k) for x'' + (k/m)x = 0).
    pub fn period(&self) -> Expr {
        Expr::mul(vec![
            Expr::int(2),
            Expr::pi(),
            Expr::sqrt(self.inverse_ratio()),
        ])
    }

    /// The section's period 2π√(l/g) (8.5.19), in its own letters.
    pub fn section_period() -> Expr {
        Expr::mul(vec![
            Expr::int(2),
            Expr::pi(),
            Expr::sqrt(Expr::div(Expr::sym("l"), Expr::sym("g"))),
        ])
    }
}

/// The factors of `e` when it is a product of powers of letters (g·l⁻¹),
/// or one such power.
fn letter_powers(e: &Expr) -> Option<Vec<Expr>> {
    let factors = match e {
        Expr::Mul(xs) => xs.clone(),
        other => vec![other.clone()],
    };
    factors
        .iter()
        .all(|f| match f {
            Expr::Sym(_) => true,
            Expr::Pow(b, x) => matches!((&**b, &**x), (Expr::Sym(_), Expr::Num(_))),
            _ => false,
        })
        .then_some(factors)
}

/// 1/f for a factor u^n (u^(−n)) or any other factor (f⁻¹).
fn inverse(f: &Expr) -> Expr {
    match f {
        Expr::Pow(b, x) => match &**x {
            Expr::Num(n) if n.neg().is_one() => (**b).clone(),
            Expr::Num(n) => Expr::pow((**b).clone(), Expr::Num(n.neg())),
            _ => Expr::recip(f.clone()),
        },
        other => Expr::recip(other.clone()),
    }
}

/// Removes the factors `part` from `factors` (each once), when all are there.
fn take(factors: &mut Vec<Expr>, part: &[Expr]) -> bool {
    let mut rest = factors.clone();
    for p in part {
        match rest.iter().position(|f| f == p) {
            Some(i) => {
                rest.remove(i);
            }
            None => return false,
        }
    }
    *factors = rest;
    true
}
