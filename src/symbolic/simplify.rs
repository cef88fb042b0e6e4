//! A sound, bounded simplifier.
//!
//! Simplification is one bottom-up pass of local rewrites, repeated until
//! nothing changes or [`MAX_PASSES`] is reached (so it always stops, and the
//! caller can tell which happened). Every rule that could cancel something
//! undefined carries its side condition, stated where the rule is:
//!
//! * `u^a · u^b → u^(a+b)` only when both exponents are integers of the same
//!   sign, or u is provably non-zero and both are integers, or u is provably
//!   positive. So `t/t` stays `t·t^(−1)` (it is undefined at t = 0) while
//!   `t·t → t²` and `√2·√2 → 2`.
//! * `a·u − a·u → 0` and `0·u → 0` only when u is defined everywhere
//!   (no division, logarithm, tangent or inverse sine/cosine inside).
//! * `(u^a)^b → u^(ab)` only when b is an integer or u is provably positive,
//!   so `√(t²)` is not turned into `t`.
//! * `(p·u)^b → p^b·u^b` only for positive constant factors p.
//!
//! Nothing is expanded, so the size of an expression never grows beyond a
//! constant factor; exact powers are bounded by [`super::number`]'s limits.

use super::expr::{Constant, Expr, Func};
use super::number::Number;
use num_bigint::BigInt;
use num_traits::One;

/// The most passes [`simplify`] makes before it stops.
pub const MAX_PASSES: usize = 6;

/// Why simplification stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopReason {
    /// A pass changed nothing: the result is a fixed point of the rules.
    Saturated,
    /// [`MAX_PASSES`] passes were made and the last still changed something.
    PassLimit,
}

/// Simplifies `e` (see the module documentation for the rules).
pub fn simplify(e: &Expr) -> Expr {
    simplify_with_reason(e, &Assumptions::default()).0
}

/// Simplifies `e` knowing that the symbols in `assumptions` are positive
/// (physical constants such as m, c, k, g, l), which licenses more rules:
/// `0·(g/l) → 0`, `√(m²) → m`, `l/l → 1`.
pub fn simplify_assuming(e: &Expr, assumptions: &Assumptions) -> Expr {
    simplify_with_reason(e, assumptions).0
}

/// What may be assumed about symbols.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Assumptions {
    /// Symbols known to be positive (and so finite and non-zero).
    pub positive: std::collections::BTreeSet<String>,
}

impl Assumptions {
    /// The given symbols are positive.
    pub fn positive<S: AsRef<str>>(names: impl IntoIterator<Item = S>) -> Assumptions {
        Assumptions {
            positive: names.into_iter().map(|s| s.as_ref().to_string()).collect(),
        }
    }
}

/// Simplifies `e` under `asm` and says why it stopped.
pub fn simplify_with_reason(e: &Expr, asm: &Assumptions) -> (Expr, StopReason) {
    let mut current = pass(asm, e);
    // Already simplified input (common: results are simplified again when
    // they are combined) is recognised without a second pass.
    if current == *e {
        return (current, StopReason::Saturated);
    }
    for _ in 1..MAX_PASSES {
        let next = pass(asm, &current);
        if next == current {
            return (current, StopReason::Saturated);
        }
        current = next;
    }
    (current, StopReason::PassLimit)
}

fn pass(asm: &Assumptions, e: &Expr) -> Expr {
    match e {
        Expr::Num(_) | Expr::Const(_) | Expr::Sym(_) | Expr::Deriv(..) => e.clone(),
        Expr::Add(xs) => simplify_add(asm, xs.iter().map(|x| pass(asm, x)).collect()),
        Expr::Mul(xs) => simplify_mul(asm, xs.iter().map(|x| pass(asm, x)).collect()),
        Expr::Pow(b, x) => simplify_pow(asm, pass(asm, b), pass(asm, x)),
        Expr::Call(f, a) => simplify_call(asm, *f, pass(asm, a)),
    }
}

/// Whether `e` is provably positive for every value of its symbols.
pub fn is_positive(asm: &Assumptions, e: &Expr) -> bool {
    match e {
        Expr::Num(n) => n.is_positive(),
        Expr::Sym(s) => asm.positive.contains(s),
        Expr::Const(_) => true,
        Expr::Call(Func::Exp | Func::Cosh, a) => defined_everywhere(asm, a),
        Expr::Mul(xs) | Expr::Add(xs) => xs.iter().all(|x| is_positive(asm, x)),
        Expr::Pow(b, x) => is_positive(asm, b) && defined_everywhere(asm, x),
        _ => false,
    }
}

/// Whether `e` is provably non-zero wherever it is defined.
pub fn is_nonzero(asm: &Assumptions, e: &Expr) -> bool {
    match e {
        Expr::Num(n) => !n.is_zero(),
        Expr::Mul(xs) => xs.iter().all(|x| is_nonzero(asm, x)),
        Expr::Pow(b, _) => is_nonzero(asm, b),
        _ => is_positive(asm, e),
    }
}

/// Whether `e` is defined (finite) for every real value of its symbols.
pub fn defined_everywhere(asm: &Assumptions, e: &Expr) -> bool {
    match e {
        Expr::Num(_) | Expr::Const(_) | Expr::Sym(_) | Expr::Deriv(..) => true,
        Expr::Add(xs) | Expr::Mul(xs) => xs.iter().all(|x| defined_everywhere(asm, x)),
        Expr::Pow(b, x) => {
            let natural = matches!(&**x, Expr::Num(n) if n.is_integer() && !n.is_negative());
            defined_everywhere(asm, b)
                && (natural || (is_positive(asm, b) && defined_everywhere(asm, x)))
        }
        Expr::Call(f, a) => {
            matches!(
                f,
                Func::Exp
                    | Func::Sin
                    | Func::Cos
                    | Func::Sinh
                    | Func::Cosh
                    | Func::Tanh
                    | Func::Atan
                    | Func::Abs
            ) && defined_everywhere(asm, a)
        }
    }
}

/// Splits a term into its numeric coefficient and the rest (`1` if none).
pub fn split_coefficient(e: &Expr) -> (Number, Expr) {
    match e {
        Expr::Num(n) => (n.clone(), Expr::int(1)),
        Expr::Mul(xs) => {
            let mut coefficient = Number::one();
            let mut rest = Vec::with_capacity(xs.len());
            for x in xs {
                match x {
                    Expr::Num(n) => coefficient = coefficient.mul(n),
                    other => rest.push(other.clone()),
                }
            }
            (coefficient, Expr::mul(rest))
        }
        other => (Number::one(), other.clone()),
    }
}

fn with_coefficient(c: Number, rest: Expr) -> Expr {
    if c.is_one() {
        return rest;
    }
    if rest.is_one() {
        return Expr::Num(c);
    }
    match rest {
        Expr::Mul(mut xs) => {
            xs.insert(0, Expr::Num(c));
            Expr::Mul(xs)
        }
        other => Expr::Mul(vec![Expr::Num(c), other]),
    }
}

fn simplify_add(asm: &Assumptions, terms: Vec<Expr>) -> Expr {
    let mut constant = Number::zero();
    // (rest, coefficient) pairs in first-seen order; merged by equal rest.
    let mut collected: Vec<(Expr, Number)> = Vec::new();
    let mut stack: Vec<Expr> = terms;
    stack.reverse();
    while let Some(t) = stack.pop() {
        match t {
            Expr::Add(inner) => stack.extend(inner.into_iter().rev()),
            Expr::Num(n) => constant = constant.add(&n),
            other => {
                let (c, rest) = split_coefficient(&other);
                match collected.iter_mut().find(|(r, _)| *r == rest) {
                    Some((_, existing)) => *existing = existing.add(&c),
                    None => collected.push((rest, c)),
                }
            }
        }
    }
    let mut out: Vec<Expr> = Vec::with_capacity(collected.len() + 1);
    for (rest, c) in collected {
        if c.is_zero() {
            // u − u → 0 only where u is defined everywhere; otherwise keep
            // both terms so that the result stays undefined where u is.
            if !defined_everywhere(asm, &rest) {
                out.push(rest.clone());
                out.push(Expr::neg(rest));
            }
            continue;
        }
        out.push(with_coefficient(c, rest));
    }
    // Display order: terms with symbols first, then the constant part as
    // a + b√d (the number before the surds).
    // Within the terms with symbols, positive ones come first, so that
    // `c² − 4·k·m` reads as usual rather than `−4·k·m + c²`.
    let negative = |e: &Expr| matches!(split_coefficient(e).0, ref c if c.is_negative());
    out.sort_by(|a, b| (a.is_constant(), negative(a), a).cmp(&(b.is_constant(), negative(b), b)));
    if !constant.is_zero() {
        let first_constant = out.iter().position(Expr::is_constant).unwrap_or(out.len());
        out.insert(first_constant, Expr::Num(constant));
    }
    match out.len() {
        0 => Expr::int(0),
        1 => out.pop().unwrap_or_else(|| Expr::int(0)),
        _ => Expr::Add(out),
    }
}

/// Exponents as numbers when both are numbers.
fn can_merge_exponents(asm: &Assumptions, base: &Expr, a: &Expr, b: &Expr) -> bool {
    if is_positive(asm, base) {
        return true;
    }
    match (a.as_num(), b.as_num()) {
        (Some(x), Some(y)) if x.is_integer() && y.is_integer() => {
            x.is_negative() == y.is_negative() || is_nonzero(asm, base)
        }
        _ => false,
    }
}

fn simplify_mul(asm: &Assumptions, factors: Vec<Expr>) -> Expr {
    let mut coefficient = Number::one();
    let mut exp_args: Vec<Expr> = Vec::new();
    let mut radicand = Number::one();
    // (base, exponent) in first-seen order.
    let mut powers: Vec<(Expr, Expr)> = Vec::new();
    let mut stack: Vec<Expr> = factors;
    stack.reverse();
    while let Some(f) = stack.pop() {
        match f {
            Expr::Mul(inner) => stack.extend(inner.into_iter().rev()),
            Expr::Num(n) => coefficient = coefficient.mul(&n),
            // exp(a)·exp(b) = exp(a + b) holds for all real a, b.
            Expr::Call(Func::Exp, a) => exp_args.push(*a),
            // √p·√q = √(pq) for positive rationals p, q.
            Expr::Pow(b, x)
                if matches!((&*b, &*x), (Expr::Num(p), Expr::Num(h))
                    if p.is_positive() && *h == Number::fraction(1, 2).unwrap_or_else(Number::zero)) =>
            {
                if let Expr::Num(p) = *b {
                    radicand = radicand.mul(&p);
                }
            }
            other => {
                let (base, exponent) = match other {
                    Expr::Pow(b, x) => (*b, *x),
                    e => (e, Expr::int(1)),
                };
                let slot = powers
                    .iter_mut()
                    .find(|(b, x)| *b == base && can_merge_exponents(asm, b, x, &exponent));
                match slot {
                    Some((_, x)) => *x = simplify_add(asm, vec![x.clone(), exponent]),
                    None => powers.push((base, exponent)),
                }
            }
        }
    }
    let mut out: Vec<Expr> = Vec::new();
    if !radicand.is_one() {
        match simplify_pow(asm, Expr::Num(radicand), Expr::frac(1, 2)) {
            Expr::Num(n) => coefficient = coefficient.mul(&n),
            Expr::Mul(xs) => {
                for x in xs {
                    match x {
                        Expr::Num(n) => coefficient = coefficient.mul(&n),
                        other => out.push(other),
                    }
                }
            }
            other => out.push(other),
        }
    }
    for (base, exponent) in powers {
        match simplify_pow(asm, base, exponent) {
            Expr::Num(n) => coefficient = coefficient.mul(&n),
            other => out.push(other),
        }
    }
    if !exp_args.is_empty() {
        let arg = simplify_add(asm, exp_args);
        match simplify_call(asm, Func::Exp, arg) {
            Expr::Num(n) => coefficient = coefficient.mul(&n),
            other => out.push(other),
        }
    }
    if coefficient.is_zero() {
        // 0·u → 0 only where u is defined everywhere.
        if out.iter().all(|x| defined_everywhere(asm, x)) {
            return Expr::Num(coefficient);
        }
    }
    // c·(a + b + …) → c·a + c·b + … when the sum is a constant, such as the
    // surd (−20 + 10√2)·(1/10): it then reads −2 + √2 (printed `-2 + sqrt(2)`)
    // instead of `(10*sqrt(2) - 20)/10`. Sums of symbols are left alone so
    // that `(t + 1)/2` keeps the shape that was typed. Distributing a number
    // is exact and never grows the tree beyond the sum's own size.
    if out.len() == 1 && !coefficient.is_one() && !coefficient.is_zero() {
        if let Expr::Add(terms) = &out[0] {
            if out[0].is_constant() {
                let terms = terms
                    .iter()
                    .map(|t| simplify_mul(asm, vec![Expr::Num(coefficient.clone()), t.clone()]))
                    .collect();
                return simplify_add(asm, terms);
            }
        }
    }
    out.sort_by(|a, b| (factor_rank(a), a).cmp(&(factor_rank(b), b)));
    // A negated sum of symbols is distributed too: −(a − b) is b − a.
    if out.len() == 1 && coefficient.is_minus_one() {
        if let Expr::Add(terms) = &out[0] {
            let scaled = terms
                .iter()
                .map(|t| simplify_mul(asm, vec![Expr::Num(coefficient.clone()), t.clone()]))
                .collect();
            return simplify_add(asm, scaled);
        }
    }
    if !coefficient.is_one() || out.is_empty() {
        out.insert(0, Expr::Num(coefficient));
    }
    match out.len() {
        1 => out.pop().unwrap_or_else(|| Expr::int(1)),
        _ => Expr::Mul(out),
    }
}

/// The display order of factors: numbers, constants (π, √2, (1 + √2)),
/// bracketed sums, symbols, unknown functions, powers, function calls; so
/// `(−2 − √2)·t` rather than `t·(−2 − √2)`.
fn factor_rank(e: &Expr) -> u8 {
    match e {
        Expr::Num(_) => 0,
        Expr::Const(_) => 1,
        other if other.is_constant() => 2,
        Expr::Add(_) => 3,
        // The independent variable goes last among symbols and powers, so
        // that `√2·t` and `ω·t` read as usual.
        Expr::Sym(s) if s == "t" => 7,
        Expr::Sym(_) => 4,
        Expr::Deriv(..) => 5,
        Expr::Pow(..) => 6,
        _ => 8,
    }
}

fn half() -> Number {
    Number::fraction(1, 2).unwrap_or_else(Number::zero)
}

fn simplify_pow(asm: &Assumptions, base: Expr, exponent: Expr) -> Expr {
    if exponent.is_zero() {
        // u^0 = 1 (with the usual convention 0^0 = 1).
        return Expr::int(1);
    }
    if exponent.is_one() {
        return base;
    }
    if base.is_one() {
        return Expr::int(1);
    }
    if let (Expr::Num(b), Expr::Num(x)) = (&base, &exponent) {
        if let Some(folded) = fold_numeric_power(b, x) {
            return folded;
        }
    }
    match base {
        Expr::Const(Constant::E) => simplify_call(asm, Func::Exp, exponent),
        // exp(u)^x = exp(u·x) for real u.
        Expr::Call(Func::Exp, u) => {
            simplify_call(asm, Func::Exp, simplify_mul(asm, vec![*u, exponent]))
        }
        Expr::Pow(u, y) => {
            let integer_outer = matches!(&exponent, Expr::Num(n) if n.is_integer());
            if integer_outer || is_positive(asm, &u) {
                simplify_pow(asm, *u, simplify_mul(asm, vec![*y, exponent]))
            } else {
                Expr::pow(Expr::Pow(u, y), exponent)
            }
        }
        Expr::Mul(xs) => {
            let integer_outer = matches!(&exponent, Expr::Num(n) if n.is_integer());
            let (positive, other): (Vec<Expr>, Vec<Expr>) = if integer_outer {
                (xs, Vec::new())
            } else {
                xs.into_iter().partition(|x| is_positive(asm, x))
            };
            if positive.is_empty() {
                return Expr::pow(Expr::mul(other), exponent);
            }
            let mut out: Vec<Expr> = positive
                .into_iter()
                .map(|p| simplify_pow(asm, p, exponent.clone()))
                .collect();
            if !other.is_empty() {
                out.push(Expr::pow(Expr::mul(other), exponent));
            }
            simplify_mul(asm, out)
        }
        b => Expr::pow(b, exponent),
    }
}

/// p^x for rational p and x: exact when the result is rational, or
/// `c·d^(1/2)` for half-integer x; `None` when it must stay symbolic.
fn fold_numeric_power(b: &Number, x: &Number) -> Option<Expr> {
    if let Some(n) = x.to_i64() {
        return b.pow_int(n).map(Expr::Num);
    }
    // Half-integer exponents of non-negative bases: b^(k + 1/2).
    let twice = x.mul(&Number::integer(2));
    let k2 = twice.to_i64()?;
    if b.is_negative() {
        return None;
    }
    let (c, d) = b.square_split()?;
    // b^(k2/2) = (c²d)^(k2/2) = c^k2 · d^(k2/2)
    let ck = c.pow_int(k2)?;
    let d_num = Number::from_rational(num_rational::BigRational::from_integer(d.clone()))
        .with_decimal(b.is_decimal());
    let whole = (k2 - 1).div_euclid(2); // d^(k2/2) = d^whole · √d
    let dw = d_num.pow_int(whole)?;
    let coefficient = ck.mul(&dw);
    if d == BigInt::one() {
        return Some(Expr::Num(coefficient));
    }
    if d == BigInt::from(0) {
        return Some(Expr::int(0));
    }
    let root = Expr::pow(Expr::Num(d_num), Expr::Num(half()));
    Some(if coefficient.is_one() {
        root
    } else {
        Expr::Mul(vec![Expr::Num(coefficient), root])
    })
}

fn simplify_call(asm: &Assumptions, f: Func, a: Expr) -> Expr {
    let (c, rest) = split_coefficient(&a);
    let negated = c.is_negative();
    let minus_a = || with_coefficient(c.neg(), rest.clone());
    match f {
        Func::Exp if a.is_zero() => Expr::int(1),
        // ln(exp(u)) = u for real u.
        Func::Ln => match a {
            Expr::Call(Func::Exp, u) => *u,
            ref n if n.is_one() => Expr::int(0),
            other => Expr::call(Func::Ln, other),
        },
        Func::Sin | Func::Tan | Func::Sinh | Func::Tanh | Func::Asin | Func::Atan
            if a.is_zero() =>
        {
            Expr::int(0)
        }
        Func::Cos | Func::Cosh if a.is_zero() => Expr::int(1),
        // Even functions drop a sign, odd ones pull it out: keeps printed
        // forms tidy (cosh(−5000t) is cosh(5000t)).
        Func::Cos | Func::Cosh | Func::Abs if negated => simplify_call(asm, f, minus_a()),
        Func::Sin | Func::Tan | Func::Sinh | Func::Tanh | Func::Asin | Func::Atan if negated => {
            simplify_mul(asm, vec![Expr::int(-1), simplify_call(asm, f, minus_a())])
        }
        Func::Abs => match a {
            Expr::Num(n) => Expr::Num(n.abs()),
            ref p if is_positive(asm, p) => a,
            other => Expr::call(Func::Abs, other),
        },
        _ => Expr::call(f, a),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn division_by_itself_is_kept() {
        let t = Expr::sym("t");
        let e = Expr::div(t.clone(), t.clone());
        assert_ne!(simplify(&e), Expr::int(1));
        let e = Expr::times(t.clone(), t.clone());
        assert_eq!(simplify(&e), Expr::pow(t, Expr::int(2)));
    }

    #[test]
    fn surds_simplify() {
        let e = Expr::sqrt(Expr::int(200));
        assert_eq!(
            simplify(&e),
            Expr::Mul(vec![Expr::int(10), Expr::sqrt(Expr::int(2))])
        );
        let e = Expr::times(Expr::sqrt(Expr::int(2)), Expr::sqrt(Expr::int(2)));
        assert_eq!(simplify(&e), Expr::int(2));
    }
}
