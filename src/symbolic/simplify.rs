//! A sound, bounded simplifier.
//!
//! Simplification is one bottom-up pass of local rewrites, repeated until
//! nothing changes, [`MAX_PASSES`] is reached, or the work [`Budget`] runs
//! out; [`run`] says which (egg's `Runner` habit), and every result, even a
//! partial one, equals its input. Every rule that could cancel something
//! undefined carries its side condition, stated where the rule is:
//!
//! * `u^a · u^b → u^(a+b)` only when both exponents are integers of the same
//!   sign, or u is provably non-zero and both are integers, or u is provably
//!   positive. So `t/t` stays `t·t^(−1)` (it is undefined at t = 0) while
//!   `t·t → t²` and `√2·√2 → 2`.
//! * `a·u − a·u → 0` and `0·u → 0` only when u is defined everywhere
//!   (no division, logarithm, tangent or inverse sine/cosine inside).
//! * `u^0 → 1` only when u is defined everywhere, and `1^x → 1` only when x
//!   is: `ln(t)^0` is undefined for t ≤ 0 and stays so.
//! * `(u^a)^b → u^(ab)` only when u is provably positive, or a and b are
//!   integers, not both negative unless u is provably non-zero: so `√(t²)`
//!   is not turned into `t`, nor `(√t)²` (undefined for t < 0), nor
//!   `(1/t)^(−1)` (undefined at 0).
//! * `(p·u)^b → p^b·u^b` only for positive constant factors p.
//!
//! Nothing is expanded, so the size of an expression never grows beyond a
//! constant factor. Numbers are folded only while the result stays within
//! [`MAX_EXACT_BITS`](super::number::MAX_EXACT_BITS); beyond it they are
//! left unfolded (still exact, and evaluated in extended range).
//!
//! Cost: one pass is near-linear in the size of the tree. Terms and factors
//! are grouped by sorting rather than by searching a list (a search made a
//! sum of n different terms cost n²), subtrees are moved rather than cloned,
//! and the walks that decide side conditions are counted against the budget.

use super::budget::{Budget, OutOfWork, CALL_WORK};
use super::expr::{Constant, Expr, Func};
use super::number::{Arith, Number, LONG_TRIAL_BITS};
use std::borrow::Cow;
use std::cmp::Ordering;

/// The most passes [`simplify`] makes before it stops.
pub const MAX_PASSES: usize = 6;

/// Why simplification stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopReason {
    /// A pass changed nothing: the result is a fixed point of the rules.
    Saturated,
    /// [`MAX_PASSES`] passes were made and the last still changed something.
    PassLimit,
    /// The work budget ran out during a pass; the result is that of the last
    /// completed pass (or the input itself), which is sound but partial.
    OutOfWork,
}

/// The result of [`run`].
#[derive(Clone, Debug, PartialEq)]
pub struct Simplified {
    /// The simplified expression (equal in value to the input).
    pub expr: Expr,
    /// Why simplification stopped.
    pub stop: StopReason,
    /// How many passes completed.
    pub passes: usize,
}

/// Simplifies `e` (see the module documentation for the rules), within a
/// budget of [`CALL_WORK`].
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

/// Simplifies `e` under `asm`, within a budget of [`CALL_WORK`], and says
/// why it stopped.
pub fn simplify_with_reason(e: &Expr, asm: &Assumptions) -> (Expr, StopReason) {
    let done = run(e, asm, &Budget::new(CALL_WORK));
    (done.expr, done.stop)
}

/// Simplifies `e` under `asm`, charging `budget`: passes until a fixed
/// point, [`MAX_PASSES`], or the budget runs out.
pub fn run(e: &Expr, asm: &Assumptions, budget: &Budget) -> Simplified {
    run_from(Cow::Borrowed(e), asm, budget, &[])
}

/// [`run`] on an expression the caller gives up, which is returned without
/// a copy when the first pass runs out of work.
pub fn run_owned(e: Expr, asm: &Assumptions, budget: &Budget) -> Simplified {
    run_from(Cow::Owned(e), asm, budget, &[])
}

/// [`simplify_with_reason`] of an expression built from pieces that are
/// already simplified: each of `known` must be a fixed point of the rules
/// under `asm` (a result the simplifier returned because a pass left it
/// unchanged). A subtree equal to one of them is kept as it is instead of
/// being simplified again in every pass. The rules are deterministic and see
/// only the subtree they rewrite, so the result is the one
/// [`simplify_with_reason`] gives (only the work counted is less; debug
/// builds check that each known piece is a fixed point).
pub fn simplify_given(e: &Expr, asm: &Assumptions, known: &[&Expr]) -> (Expr, StopReason) {
    debug_assert!(
        known.iter().all(|k| is_simplified(k, asm)),
        "a known piece is not simplified"
    );
    let done = run_from(Cow::Borrowed(e), asm, &Budget::new(CALL_WORK), known);
    (done.expr, done.stop)
}

fn run_from(e: Cow<Expr>, asm: &Assumptions, budget: &Budget, known: &[&Expr]) -> Simplified {
    let cx = Cx { asm, budget, known };
    let mut current: Option<Expr> = None;
    for passes in 0..MAX_PASSES {
        let input = current.as_ref().unwrap_or(&*e);
        let next = match pass(&cx, input) {
            Ok(next) => next,
            Err(OutOfWork) => {
                return Simplified {
                    expr: current.unwrap_or_else(|| e.into_owned()),
                    stop: StopReason::OutOfWork,
                    passes,
                }
            }
        };
        // Already simplified input (common: results are simplified again
        // when they are combined) is recognised after one pass.
        if next == *input {
            return Simplified {
                expr: next,
                stop: StopReason::Saturated,
                passes: passes + 1,
            };
        }
        current = Some(next);
    }
    Simplified {
        expr: current.unwrap_or_else(|| e.into_owned()),
        stop: StopReason::PassLimit,
        passes: MAX_PASSES,
    }
}

/// Whether `e` is already simplified under `asm`: one pass of the rules
/// leaves it unchanged (within a budget of [`CALL_WORK`]), so [`run`] would
/// return it after that one pass. Half of what simplifying it costs, and
/// what lets a caller that builds `k·f` from a simplified `k` skip the
/// simplifier (`ode::model::simplified_term`).
pub fn is_simplified(e: &Expr, asm: &Assumptions) -> bool {
    let budget = Budget::new(CALL_WORK);
    let cx = Cx {
        asm,
        budget: &budget,
        known: &[],
    };
    matches!(pass(&cx, e), Ok(next) if next == *e)
}

type Step<T> = Result<T, OutOfWork>;

/// What every rule needs: the assumptions and the budget to charge.
struct Cx<'a> {
    asm: &'a Assumptions,
    budget: &'a Budget,
    /// Fixed points of the rules (see [`simplify_given`]).
    known: &'a [&'a Expr],
}

impl Cx<'_> {
    fn charge(&self, units: u64) -> Step<()> {
        self.budget.charge(units)
    }

    /// `a + b` when it may be folded (see [`Number::checked_add`]), charged
    /// by its work when it is computed and one unit when it is refused.
    fn add(&self, a: &Number, b: &Number) -> Step<Option<Number>> {
        let sum = a.checked_add(b);
        self.charge(if sum.is_some() {
            a.work(b, Arith::Add)
        } else {
            1
        })?;
        Ok(sum)
    }

    /// `a · b` when it may be folded, charged as [`Cx::add`].
    fn mul(&self, a: &Number, b: &Number) -> Step<Option<Number>> {
        multiply(a, b, self.budget)
    }

    fn positive(&self, e: &Expr) -> Step<bool> {
        let answer = positive(self.asm, e, self.budget);
        self.budget.check()?;
        Ok(answer)
    }

    fn nonzero(&self, e: &Expr) -> Step<bool> {
        let answer = nonzero(self.asm, e, self.budget);
        self.budget.check()?;
        Ok(answer)
    }

    fn defined(&self, e: &Expr) -> Step<bool> {
        let answer = defined(self.asm, e, self.budget);
        self.budget.check()?;
        Ok(answer)
    }

    fn constant(&self, e: &Expr) -> Step<bool> {
        let answer = constant(e, self.budget);
        self.budget.check()?;
        Ok(answer)
    }
}

fn pass(cx: &Cx, e: &Expr) -> Step<Expr> {
    cx.charge(1)?;
    Ok(match e {
        Expr::Num(_) | Expr::Const(_) | Expr::Sym(_) | Expr::Deriv(..) => e.clone(),
        // A known fixed point: one pass would give it back unchanged.
        _ if cx.known.iter().any(|k| k.identical(e)) => e.clone(),
        Expr::Add(xs) => {
            let terms = xs.iter().map(|x| pass(cx, x)).collect::<Step<_>>()?;
            simplify_add(cx, terms)?
        }
        Expr::Mul(xs) => {
            let factors = xs.iter().map(|x| pass(cx, x)).collect::<Step<_>>()?;
            simplify_mul(cx, factors)?
        }
        Expr::Pow(b, x) => simplify_pow(cx, pass(cx, b)?, pass(cx, x)?)?,
        Expr::Call(f, a) => simplify_call(cx, *f, pass(cx, a)?)?,
    })
}

/// A budget for the public predicates, which have no error to return: they
/// are walks of the tree they are given, so their cost is its size.
fn unmetered() -> Budget {
    Budget::new(u64::MAX)
}

/// Whether `e` is provably positive for every value of its symbols.
pub fn is_positive(asm: &Assumptions, e: &Expr) -> bool {
    positive(asm, e, &unmetered())
}

/// Whether `e` is provably non-zero wherever it is defined.
pub fn is_nonzero(asm: &Assumptions, e: &Expr) -> bool {
    nonzero(asm, e, &unmetered())
}

/// Whether `e` is defined (finite) for every real value of its symbols.
pub fn defined_everywhere(asm: &Assumptions, e: &Expr) -> bool {
    defined(asm, e, &unmetered())
}

// The counted walks behind the predicates: one unit per node visited.

fn positive(asm: &Assumptions, e: &Expr, b: &Budget) -> bool {
    b.spend(1);
    match e {
        Expr::Num(n) => n.is_positive(),
        Expr::Sym(s) => asm.positive.contains(s.as_str()),
        Expr::Const(_) => true,
        Expr::Call(Func::Exp | Func::Cosh, a) => defined(asm, a, b),
        Expr::Mul(xs) | Expr::Add(xs) => xs.iter().all(|x| positive(asm, x, b)),
        Expr::Pow(base, x) => positive(asm, base, b) && defined(asm, x, b),
        _ => false,
    }
}

fn nonzero(asm: &Assumptions, e: &Expr, b: &Budget) -> bool {
    b.spend(1);
    match e {
        Expr::Num(n) => !n.is_zero(),
        Expr::Mul(xs) => xs.iter().all(|x| nonzero(asm, x, b)),
        Expr::Pow(base, _) => nonzero(asm, base, b),
        _ => positive(asm, e, b),
    }
}

fn defined(asm: &Assumptions, e: &Expr, b: &Budget) -> bool {
    b.spend(1);
    match e {
        Expr::Num(_) | Expr::Const(_) | Expr::Sym(_) | Expr::Deriv(..) => true,
        Expr::Add(xs) | Expr::Mul(xs) => xs.iter().all(|x| defined(asm, x, b)),
        Expr::Pow(base, x) => {
            let natural = matches!(&**x, Expr::Num(n) if n.is_integer() && !n.is_negative());
            defined(asm, base, b) && (natural || (positive(asm, base, b) && defined(asm, x, b)))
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
            ) && defined(asm, a, b)
        }
    }
}

/// [`Expr::is_constant`], counted, stopping at the first symbol.
fn constant(e: &Expr, b: &Budget) -> bool {
    b.spend(1);
    match e {
        Expr::Num(_) | Expr::Const(_) => true,
        Expr::Sym(_) | Expr::Deriv(..) => false,
        Expr::Add(xs) | Expr::Mul(xs) => xs.iter().all(|x| constant(x, b)),
        Expr::Pow(base, x) => constant(base, b) && constant(x, b),
        Expr::Call(_, a) => constant(a, b),
    }
}

/// `a · b` when it may be folded (see [`Number::checked_mul`]), charged by
/// its work when it is computed and one unit when it is refused.
fn multiply(a: &Number, b: &Number, budget: &Budget) -> Step<Option<Number>> {
    let product = a.checked_mul(b);
    budget.charge(if product.is_some() {
        a.work(b, Arith::Mul)
    } else {
        1
    })?;
    Ok(product)
}

/// Splits a term into its numeric coefficient and the rest (`1` if none).
pub fn split_coefficient(e: &Expr) -> (Number, Expr) {
    match split_owned(e.clone(), &unmetered()) {
        Ok(split) => split,
        Err(OutOfWork) => (Number::one(), e.clone()),
    }
}

/// [`split_coefficient`] of an owned term, without copying it. Numbers too
/// large to fold into one coefficient stay among the rest.
fn split_owned(e: Expr, b: &Budget) -> Step<(Number, Expr)> {
    Ok(match e {
        Expr::Num(n) => (n, Expr::int(1)),
        Expr::Mul(mut xs) => {
            // The factors that stay are moved to the front in their order
            // (the product's own vector is reused), the folded numbers are
            // dropped from the end.
            let mut coefficient = Number::one();
            let mut kept = 0;
            for i in 0..xs.len() {
                b.charge(1)?;
                let folded = match &xs[i] {
                    Expr::Num(n) => multiply(&coefficient, n, b)?,
                    _ => None,
                };
                match folded {
                    Some(product) => coefficient = product,
                    None => {
                        xs.swap(kept, i);
                        kept += 1;
                    }
                }
            }
            xs.truncate(kept);
            (coefficient, Expr::mul(xs))
        }
        other => (Number::one(), other),
    })
}

/// Whether the numeric coefficient of a term ([`split_coefficient`]) is
/// negative, without splitting it: the sign of the product of its numbers.
fn coefficient_is_negative(e: &Expr) -> bool {
    match e {
        Expr::Num(n) => n.is_negative(),
        Expr::Mul(xs) => {
            let numbers = xs.iter().filter_map(Expr::as_num);
            let mut negative = false;
            for n in numbers {
                if n.is_zero() {
                    return false;
                }
                negative ^= n.is_negative();
            }
            negative
        }
        _ => false,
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

/// Sorts with one unit charged per comparison (the comparisons themselves
/// walk at most the shorter of two trees that were paid for when built).
fn sort_counted<T>(cx: &Cx, items: &mut [T], mut cmp: impl FnMut(&T, &T) -> Ordering) -> Step<()> {
    items.sort_by(|a, b| {
        cx.budget.spend(1);
        cmp(a, b)
    });
    cx.budget.check()
}

fn simplify_add(cx: &Cx, terms: Vec<Expr>) -> Step<Expr> {
    let mut constant = Number::zero();
    // Numbers too large to fold into `constant` (see MAX_EXACT_BITS).
    let mut loose = Vec::new();
    let mut split: Vec<(Expr, Number)> = Vec::with_capacity(terms.len());
    let mut stack: Vec<Expr> = terms;
    stack.reverse();
    while let Some(t) = stack.pop() {
        cx.charge(1)?;
        match t {
            Expr::Add(inner) => stack.extend(inner.into_iter().rev()),
            Expr::Num(n) => match cx.add(&constant, &n)? {
                Some(sum) => constant = sum,
                None => loose.push(n),
            },
            other => {
                let (c, rest) = split_owned(other, cx.budget)?;
                split.push((rest, c));
            }
        }
    }
    // Like terms are merged after a stable sort by their rest, so each is
    // compared with its neighbours only; the order of the result is set by
    // the display sort below.
    sort_counted(cx, &mut split, |a, b| a.0.cmp(&b.0))?;
    let mut collected: Vec<(Expr, Number)> = Vec::with_capacity(split.len());
    for (rest, c) in split {
        if let Some((last, existing)) = collected.last_mut() {
            if *last == rest {
                if let Some(sum) = cx.add(existing, &c)? {
                    *existing = sum;
                    continue;
                }
            }
        }
        collected.push((rest, c));
    }
    let mut out: Vec<Expr> = Vec::with_capacity(collected.len() + 1);
    for (rest, c) in collected {
        if c.is_zero() {
            // u − u → 0 only where u is defined everywhere; otherwise keep
            // both terms so that the result stays undefined where u is.
            if !cx.defined(&rest)? {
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
    let mut keyed: Vec<(bool, bool, Expr)> = Vec::with_capacity(out.len());
    for e in out {
        keyed.push((cx.constant(&e)?, coefficient_is_negative(&e), e));
    }
    sort_counted(cx, &mut keyed, |a, b| a.cmp(b))?;
    let first_constant = keyed
        .iter()
        .position(|(is_constant, ..)| *is_constant)
        .unwrap_or(keyed.len());
    let numbers = std::iter::once(constant)
        .filter(|c| !c.is_zero())
        .chain(loose)
        .map(Expr::Num);
    // The terms with symbols, the numbers, then the constant terms, built
    // in one vector of the final length.
    let mut out: Vec<Expr> = Vec::with_capacity(keyed.len() + 1);
    let mut keyed = keyed.into_iter().map(|(.., e)| e);
    out.extend(keyed.by_ref().take(first_constant));
    out.extend(numbers);
    out.extend(keyed);
    match <[Expr; 1]>::try_from(out) {
        Ok([one]) => Ok(one),
        Err(out) if out.is_empty() => Ok(Expr::int(0)),
        Err(out) => Ok(Expr::Add(out)),
    }
}

/// Exponents as numbers when both are numbers.
fn can_merge_exponents(cx: &Cx, base: &Expr, a: &Expr, b: &Expr) -> Step<bool> {
    if cx.positive(base)? {
        return Ok(true);
    }
    Ok(match (a.as_num(), b.as_num()) {
        (Some(x), Some(y)) if x.is_integer() && y.is_integer() => {
            x.is_negative() == y.is_negative() || cx.nonzero(base)?
        }
        _ => false,
    })
}

fn simplify_mul(cx: &Cx, factors: Vec<Expr>) -> Step<Expr> {
    let mut coefficient = Number::one();
    // Numbers and radicands too large to fold (see MAX_EXACT_BITS).
    let mut loose: Vec<Expr> = Vec::new();
    let mut exp_args: Vec<Expr> = Vec::new();
    let mut radicand = Number::one();
    let mut powers: Vec<(Expr, Expr)> = Vec::with_capacity(factors.len());
    let mut stack: Vec<Expr> = factors;
    stack.reverse();
    while let Some(f) = stack.pop() {
        cx.charge(1)?;
        match f {
            Expr::Mul(inner) => stack.extend(inner.into_iter().rev()),
            Expr::Num(n) => match cx.mul(&coefficient, &n)? {
                Some(product) => coefficient = product,
                None => loose.push(Expr::Num(n)),
            },
            // exp(a)·exp(b) = exp(a + b) holds for all real a, b.
            Expr::Call(Func::Exp, a) => exp_args.push(*a),
            // √p·√q = √(pq) for positive rationals p, q.
            Expr::Pow(b, x) if matches!((&*b, &*x), (Expr::Num(p), Expr::Num(h)) if p.is_positive() && h.is_half()) => {
                if let Expr::Num(p) = *b {
                    match cx.mul(&radicand, &p)? {
                        Some(product) => radicand = product,
                        None => loose.push(Expr::pow(Expr::Num(p), *x)),
                    }
                }
            }
            other => {
                let (base, exponent) = match other {
                    Expr::Pow(b, x) => (*b, *x),
                    e => (e, Expr::int(1)),
                };
                powers.push((base, exponent));
            }
        }
    }
    // Equal bases are grouped by a stable sort (each compared with its
    // neighbours only), then merged in the order they were seen, each into
    // the first earlier power of its base it can merge with.
    sort_counted(cx, &mut powers, |a, b| a.0.cmp(&b.0))?;
    let mut merged: Vec<(Expr, Expr)> = Vec::with_capacity(powers.len());
    let mut group_start = 0;
    for (base, exponent) in powers {
        if merged.get(group_start).is_some_and(|(b, ..)| *b != base) {
            group_start = merged.len();
        }
        let mut slot = None;
        for (i, (b, x)) in merged.iter().enumerate().skip(group_start) {
            if can_merge_exponents(cx, b, x, &exponent)? {
                slot = Some(i);
                break;
            }
        }
        match slot {
            Some(i) => {
                let x = std::mem::replace(&mut merged[i].1, Expr::int(0));
                merged[i].1 = simplify_add(cx, vec![x, exponent])?;
            }
            None => merged.push((base, exponent)),
        }
    }
    // (The order of `out` is set by the display sort below.)
    let mut out: Vec<Expr> = Vec::with_capacity(merged.len() + loose.len() + 2);
    if !radicand.is_one() {
        match simplify_pow(cx, Expr::Num(radicand), Expr::frac(1, 2))? {
            Expr::Mul(xs) => {
                for x in xs {
                    absorb(cx, &mut coefficient, x, &mut out)?;
                }
            }
            other => absorb(cx, &mut coefficient, other, &mut out)?,
        }
    }
    for (base, exponent) in merged {
        let power = simplify_pow(cx, base, exponent)?;
        absorb(cx, &mut coefficient, power, &mut out)?;
    }
    if !exp_args.is_empty() {
        let arg = simplify_add(cx, exp_args)?;
        let call = simplify_call(cx, Func::Exp, arg)?;
        absorb(cx, &mut coefficient, call, &mut out)?;
    }
    out.extend(loose);
    if coefficient.is_zero() {
        // 0·u → 0 only where u is defined everywhere.
        let mut all_defined = true;
        for x in &out {
            if !cx.defined(x)? {
                all_defined = false;
                break;
            }
        }
        if all_defined {
            return Ok(Expr::Num(coefficient));
        }
    }
    // c·(a + b + …) → c·a + c·b + … when the sum is a constant, such as the
    // surd (−20 + 10√2)·(1/10): it then reads −2 + √2 (printed `-2 + sqrt(2)`)
    // instead of `(10*sqrt(2) - 20)/10`. Sums of symbols are left alone so
    // that `(t + 1)/2` keeps the shape that was typed. Distributing a number
    // is exact and never grows the tree beyond the sum's own size.
    if out.len() == 1 && !coefficient.is_one() && !coefficient.is_zero() {
        if let Expr::Add(_) = &out[0] {
            if cx.constant(&out[0])? {
                return distribute(cx, coefficient, out.pop());
            }
        }
    }
    let mut ranked: Vec<(u8, Expr)> = Vec::with_capacity(out.len());
    for e in out {
        ranked.push((factor_rank(cx, &e)?, e));
    }
    sort_counted(cx, &mut ranked, |a, b| a.cmp(b))?;
    // A negated sum of symbols is distributed too: −(a − b) is b − a.
    if ranked.len() == 1 && coefficient.is_minus_one() && matches!(ranked[0].1, Expr::Add(_)) {
        return distribute(cx, coefficient, ranked.pop().map(|(_, e)| e));
    }
    let with_number = !coefficient.is_one() || ranked.is_empty();
    if !with_number && ranked.len() == 1 {
        return Ok(ranked.pop().map_or_else(|| Expr::int(1), |(_, e)| e));
    }
    let mut out: Vec<Expr> = Vec::with_capacity(ranked.len() + 1);
    if with_number {
        out.push(Expr::Num(coefficient));
    }
    out.extend(ranked.into_iter().map(|(_, e)| e));
    match <[Expr; 1]>::try_from(out) {
        Ok([one]) => Ok(one),
        Err(out) => Ok(Expr::Mul(out)),
    }
}

/// Multiplies a number into the coefficient, or keeps any other factor (and
/// a number too large to fold) in `out`.
fn absorb(cx: &Cx, coefficient: &mut Number, e: Expr, out: &mut Vec<Expr>) -> Step<()> {
    match e {
        Expr::Num(n) => match cx.mul(coefficient, &n)? {
            Some(product) => *coefficient = product,
            None => out.push(Expr::Num(n)),
        },
        other => out.push(other),
    }
    Ok(())
}

/// c·(a + b + …) → c·a + c·b + …, simplified.
fn distribute(cx: &Cx, c: Number, sum: Option<Expr>) -> Step<Expr> {
    let Some(Expr::Add(terms)) = sum else {
        // Only called with a sum; anything else is multiplied as it is.
        super::never!(true, "distribute is called with a sum");
        return Ok(Expr::mul(
            std::iter::once(Expr::Num(c)).chain(sum).collect(),
        ));
    };
    let scaled = terms
        .into_iter()
        .map(|t| simplify_mul(cx, vec![Expr::Num(c.clone()), t]))
        .collect::<Step<_>>()?;
    simplify_add(cx, scaled)
}

/// The display order of factors: numbers, constants (π, √2, (1 + √2)),
/// bracketed sums, symbols, unknown functions, powers, function calls; so
/// `(−2 − √2)·t` rather than `t·(−2 − √2)`.
fn factor_rank(cx: &Cx, e: &Expr) -> Step<u8> {
    Ok(match e {
        Expr::Num(_) => 0,
        Expr::Const(_) => 1,
        other if cx.constant(other)? => 2,
        Expr::Add(_) => 3,
        // The independent variable goes last among symbols and powers, so
        // that `√2·t` and `ω·t` read as usual.
        Expr::Sym(s) if s == "t" => 7,
        Expr::Sym(_) => 4,
        Expr::Deriv(..) => 5,
        Expr::Pow(..) => 6,
        _ => 8,
    })
}

fn half() -> Number {
    // 1/2 is a valid fraction; the fallback is never taken.
    Number::fraction(1, 2).unwrap_or_else(Number::one)
}

fn simplify_pow(cx: &Cx, base: Expr, exponent: Expr) -> Step<Expr> {
    cx.charge(1)?;
    if exponent.is_zero() {
        // u^0 = 1 (with the usual convention 0^0 = 1), but only where u is
        // defined: ln(t)^0 is undefined for t ≤ 0.
        return Ok(if cx.defined(&base)? {
            Expr::int(1)
        } else {
            Expr::pow(base, exponent)
        });
    }
    if exponent.is_one() {
        return Ok(base);
    }
    if base.is_one() {
        // 1^x = 1 where x is defined (and finite: 1^∞ is undefined).
        return Ok(if cx.defined(&exponent)? {
            Expr::int(1)
        } else {
            Expr::pow(base, exponent)
        });
    }
    if let (Expr::Num(b), Expr::Num(x)) = (&base, &exponent) {
        if let Some(folded) = fold_numeric_power(cx, b, x)? {
            return Ok(folded);
        }
    }
    Ok(match base {
        Expr::Const(Constant::E) => simplify_call(cx, Func::Exp, exponent)?,
        // exp(u)^x = exp(u·x) for real u.
        Expr::Call(Func::Exp, u) => {
            let product = simplify_mul(cx, vec![*u, exponent])?;
            simplify_call(cx, Func::Exp, product)?
        }
        Expr::Pow(u, y) => {
            // (u^a)^b = u^(ab) keeps the domain only when u > 0, or both
            // exponents are integers and not both negative (or u ≠ 0):
            // (√t)² is undefined for t < 0 and (1/t)^(−1) at t = 0, while t
            // is defined there.
            let integer = |e: &Expr| matches!(e, Expr::Num(n) if n.is_integer());
            let negative = |e: &Expr| matches!(e, Expr::Num(n) if n.is_negative());
            let integers = integer(&y) && integer(&exponent);
            let keeps_domain = (integers
                && (!negative(&y) || !negative(&exponent) || cx.nonzero(&u)?))
                || cx.positive(&u)?;
            if keeps_domain {
                let product = simplify_mul(cx, vec![*y, exponent])?;
                simplify_pow(cx, *u, product)?
            } else {
                Expr::pow(Expr::Pow(u, y), exponent)
            }
        }
        Expr::Mul(xs) => {
            let integer_outer = matches!(&exponent, Expr::Num(n) if n.is_integer());
            let (positive, other): (Vec<Expr>, Vec<Expr>) = if integer_outer {
                (xs, Vec::new())
            } else {
                let mut positive = Vec::new();
                let mut other = Vec::new();
                for x in xs {
                    if cx.positive(&x)? {
                        positive.push(x);
                    } else {
                        other.push(x);
                    }
                }
                (positive, other)
            };
            if positive.is_empty() {
                return Ok(Expr::pow(Expr::mul(other), exponent));
            }
            let mut out = Vec::with_capacity(positive.len() + 1);
            for p in positive {
                out.push(simplify_pow(cx, p, exponent.clone())?);
            }
            if !other.is_empty() {
                out.push(Expr::pow(Expr::mul(other), exponent));
            }
            simplify_mul(cx, out)?
        }
        b => Expr::pow(b, exponent),
    })
}

/// The work of [`Number::square_split`] on `n`: trial division of
/// numerator·denominator by up to 3,334 candidates p (fewer when p³ passes
/// the value first, 334 beyond [`LONG_TRIAL_BITS`] bits), each a division of
/// its words, then an integer square root; machine-size values take a few
/// nanoseconds per candidate. (Beyond
/// [`MAX_EXACT_BITS`](super::number::MAX_EXACT_BITS) the split is not
/// tried, so the words are at most 256.)
fn square_split_work(n: &Number) -> u64 {
    let bits = 2 * n.bits();
    let candidates = if bits > LONG_TRIAL_BITS {
        334
    } else if bits >= 42 {
        3334
    } else {
        (1u64 << (bits / 3)).min(3334)
    };
    if bits <= 62 {
        1 + candidates / 8
    } else {
        let words = bits.div_ceil(64).min(256);
        1 + candidates * (4 + words / 16) + words * words
    }
}

/// p^x for rational p and x: exact when the result is rational, or
/// `c·d^(1/2)` for half-integer x; `None` when it must stay symbolic.
fn fold_numeric_power(cx: &Cx, b: &Number, x: &Number) -> Step<Option<Expr>> {
    cx.charge(b.work(x, Arith::Mul))?;
    if let Some(n) = x.to_i64() {
        let power = b.pow_int(n);
        // Bounded by MAX_EXACT_BITS; charged by the size of the result.
        if let Some(p) = &power {
            cx.charge(p.size_work())?;
        }
        return Ok(power.map(Expr::Num));
    }
    // Half-integer exponents of non-negative bases: b^(k + 1/2).
    let twice = x.mul(&Number::integer(2));
    let Some(k2) = twice.to_i64() else {
        return Ok(None);
    };
    if b.is_negative() {
        return Ok(None);
    }
    cx.charge(square_split_work(b))?;
    let Some((c, d)) = b.square_split() else {
        return Ok(None);
    };
    // b^(k2/2) = (c²d)^(k2/2) = c^k2 · d^(k2/2)
    let Some(ck) = c.pow_int(k2) else {
        return Ok(None);
    };
    let d_num = d.clone().with_decimal(b.is_decimal());
    let whole = (k2 - 1).div_euclid(2); // d^(k2/2) = d^whole · √d
    let Some(dw) = d_num.pow_int(whole) else {
        return Ok(None);
    };
    let Some(coefficient) = cx.mul(&ck, &dw)? else {
        return Ok(None);
    };
    if d.is_one() {
        return Ok(Some(Expr::Num(coefficient)));
    }
    if d.is_zero() {
        return Ok(Some(Expr::int(0)));
    }
    let root = Expr::pow(Expr::Num(d_num), Expr::Num(half()));
    Ok(Some(if coefficient.is_one() {
        root
    } else {
        Expr::Mul(vec![Expr::Num(coefficient), root])
    }))
}

/// −a for a term, by negating its coefficient.
fn negated(cx: &Cx, a: Expr) -> Step<Expr> {
    let (c, rest) = split_owned(a, cx.budget)?;
    Ok(with_coefficient(c.neg(), rest))
}

fn simplify_call(cx: &Cx, f: Func, a: Expr) -> Step<Expr> {
    cx.charge(1)?;
    let negative = coefficient_is_negative(&a);
    Ok(match f {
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
        Func::Cos | Func::Cosh | Func::Abs if negative => {
            let positive = negated(cx, a)?;
            simplify_call(cx, f, positive)?
        }
        Func::Sin | Func::Tan | Func::Sinh | Func::Tanh | Func::Asin | Func::Atan if negative => {
            let positive = negated(cx, a)?;
            let inner = simplify_call(cx, f, positive)?;
            simplify_mul(cx, vec![Expr::int(-1), inner])?
        }
        Func::Abs => match a {
            Expr::Num(n) => Expr::Num(n.abs()),
            ref p if cx.positive(p)? => a,
            other => Expr::call(Func::Abs, other),
        },
        _ => Expr::call(f, a),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> Expr {
        crate::syntax::read_expression(
            text,
            &crate::syntax::Context::open(crate::syntax::Mode::Expression),
        )
        .unwrap()
        .value
    }

    /// Expressions built from simplified pieces, as the closed forms build
    /// C1 and C2: kept pieces give the simplifier's own result, for less
    /// work; a piece that does not occur changes nothing.
    #[test]
    fn known_pieces_are_kept_and_change_nothing_but_the_work() {
        let asm = Assumptions::positive(["m", "c", "k"]);
        let simplified = |text: &str| {
            let (e, stop) = simplify_with_reason(&read(text), &asm);
            assert_eq!(stop, StopReason::Saturated, "{text}");
            e
        };
        let s2 = simplified("-c/(2m) + sqrt(c^2 - 4k m)/(2m)");
        let width = simplified("2 sqrt(c^2 - 4k m)/(2m)");
        let sum = simplified("c/(2m) + sqrt(c^2 - 4k m)/(2m)");
        let unrelated = simplified("k/m + 3");
        let built = [
            Expr::div(Expr::times(Expr::sym("x0"), s2.clone()), width.clone()),
            Expr::div(
                Expr::minus(Expr::times(Expr::sym("x0"), s2.clone()), Expr::sym("v0")),
                width.clone(),
            ),
            Expr::div(
                Expr::plus(Expr::sym("v0"), Expr::times(Expr::sym("x0"), sum.clone())),
                width.clone(),
            ),
            Expr::times(Expr::pow(sum.clone(), Expr::int(2)), Expr::int(4)),
            Expr::plus(s2.clone(), sum.clone()),
        ];
        let known = [&s2, &width, &sum, &unrelated];
        for e in &built {
            let plain = run(e, &asm, &Budget::new(CALL_WORK));
            let budget = Budget::new(CALL_WORK);
            let given = run_from(Cow::Borrowed(e), &asm, &budget, &known);
            assert_eq!(given.stop, plain.stop);
            assert!(given.expr.identical(&plain.expr), "{e:?}");
            assert_eq!(simplify_given(e, &asm, &known).0, plain.expr);
            assert!(budget.used() < plain_work(e, &asm), "{e:?}");
            let none = simplify_given(e, &asm, &[&unrelated]);
            assert!(none.0.identical(&plain.expr));
        }
    }

    fn plain_work(e: &Expr, asm: &Assumptions) -> u64 {
        let budget = Budget::new(CALL_WORK);
        run(e, asm, &budget);
        budget.used()
    }

    #[test]
    fn division_by_itself_is_kept() {
        let t = Expr::sym("t");
        let e = Expr::div(t.clone(), t.clone());
        assert_ne!(simplify(&e), Expr::int(1));
        let e = Expr::times(t.clone(), t.clone());
        assert_eq!(simplify(&e), Expr::pow(t, Expr::int(2)));
    }

    #[test]
    fn the_stop_reason_says_whether_the_result_is_partial() {
        let t = Expr::sym("t");
        let e = Expr::add(vec![
            Expr::times(t.clone(), t.clone()),
            Expr::times(Expr::int(2), Expr::pow(t.clone(), Expr::int(2))),
        ]);
        let asm = Assumptions::default();
        let done = run(&e, &asm, &Budget::new(CALL_WORK));
        assert_eq!(done.stop, StopReason::Saturated);
        assert_eq!(
            done.expr,
            Expr::times(Expr::int(3), Expr::pow(t, Expr::int(2)))
        );
        assert_eq!(done.passes, 2);
        // Out of work in the first pass: the input itself, which is sound.
        let starved = run(&e, &asm, &Budget::new(3));
        assert_eq!(starved.stop, StopReason::OutOfWork);
        assert_eq!((starved.expr, starved.passes), (e.clone(), 0));
        // Out of work in the second pass: the first pass's result.
        let needed = Budget::new(CALL_WORK);
        let _ = run(&e, &asm, &needed);
        let partial = run(&e, &asm, &Budget::new(needed.used() - 1));
        assert_eq!(partial.stop, StopReason::OutOfWork);
        assert_eq!(partial.passes, 1);
        assert_eq!(partial.expr, done.expr);
    }

    #[test]
    fn big_numbers_are_left_unfolded_past_the_exact_limit() {
        let big = Expr::Num(Number::parse_literal("1e999").unwrap());
        let product = Expr::mul(vec![big.clone(), big.clone(), big.clone(), Expr::sym("t")]);
        match simplify(&product) {
            // Two fold into 10^1998 (6,638 bits); the third would pass 8,192.
            Expr::Mul(xs) => assert_eq!(xs.iter().filter(|x| matches!(x, Expr::Num(_))).count(), 2),
            other => panic!("{other:?}"),
        }
        let tiny = Expr::Num(Number::parse_literal("1e-999").unwrap());
        assert_eq!(simplify(&Expr::mul(vec![big, tiny])), Expr::int(1));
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
