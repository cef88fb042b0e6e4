//! The data `solve` produces, shared by the solver (`solve.rs`), the
//! closed forms (`closed_form.rs`) and the steps (`steps.rs`), so none of
//! them depends on another for its types.
//!
//! Everything here is a value: expressions, regimes, typed notes. Words
//! are written only by the renderers in `render/`.

use super::linear::LinearForm;
use super::regime::{Decision, Regime};
use crate::symbolic::eval::eval_real;
use crate::symbolic::formula::{Formula, Rel};
use crate::symbolic::simplify::{
    is_simplified, simplify_assuming, simplify_given, Assumptions, StopReason,
};
use crate::symbolic::surd::Surd;
use crate::symbolic::Expr;
use crate::syntax::{Equation, Warning};
use num_complex::Complex64;
use std::collections::BTreeMap;

/// Initial values and parameter values for a solve.
#[derive(Clone, Debug, Default)]
pub struct SolveOptions {
    /// x(0), if given.
    pub x0: Option<Expr>,
    /// x'(0), if given.
    pub v0: Option<Expr>,
    /// Values substituted for symbols of the equation.
    pub params: BTreeMap<String, Expr>,
    /// What the equation models, when it is not read from the equation.
    pub model: Model,
}

/// What a linear equation models, for the steps' wording and citations.
/// The equation alone says it only for a pendulum linearised from sin x:
/// `x'' + 9.8*x = 0` reads as an undamped spring unless told otherwise.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Model {
    /// As read from the equation: the pendulum when linearised from sin x,
    /// else a mass–spring system (damped or not).
    #[default]
    FromEquation,
    /// The linearised pendulum x'' = −(g/l)·x (8.5.12): the equation must
    /// be undamped with a positive stiffness.
    Pendulum,
}

impl Model {
    /// The names [`Model::parse`] accepts, for messages.
    pub const NAMES: &'static [&'static str] = &["pendulum", "spring"];

    /// Whether this is [`Model::FromEquation`] (left out of serialized
    /// exercises, which then read as before the key existed).
    pub fn is_from_equation(&self) -> bool {
        *self == Model::FromEquation
    }

    /// `pendulum`, or `spring` for [`Model::FromEquation`].
    pub fn parse(name: &str) -> Option<Model> {
        match name {
            "pendulum" => Some(Model::Pendulum),
            "spring" => Some(Model::FromEquation),
            _ => None,
        }
    }
}

/// One root of the characteristic equation.
#[derive(Clone, Debug, PartialEq)]
pub struct Root {
    /// Exact real part.
    pub re: Expr,
    /// Exact imaginary part.
    pub im: Expr,
    /// The value, when the coefficients are numbers.
    pub value: Option<Complex64>,
}

/// A derived value as a derivation shows it: exact (`= 1 − √2`), or rounded
/// to 12 significant digits when the input had decimals (`≈ 0.585786437627`).
#[derive(Clone, Debug, PartialEq)]
pub struct Quantity {
    /// [`Rel::Eq`] for an exact value, [`Rel::Approx`] for a rounded one.
    pub rel: Rel,
    /// The value (tidied; a decimal number when rounded).
    pub value: Expr,
}

impl Quantity {
    /// The value of `e` as shown: tidied, and rounded when it came from
    /// decimal input and is not already a plain number.
    pub fn of(e: &Expr) -> Quantity {
        let e = tidy(e);
        if e.is_constant() && super::regime::has_decimal(&e) && !matches!(e, Expr::Num(_)) {
            if let Ok(v) = eval_real(&e, &Default::default()) {
                if let Some(n) = rounded(v) {
                    return Quantity {
                        rel: Rel::Approx,
                        value: n,
                    };
                }
            }
        }
        Quantity {
            rel: Rel::Eq,
            value: e,
        }
    }

    /// `lhs = value` (or `≈`).
    pub fn after(&self, lhs: impl Into<Formula>) -> Formula {
        Formula::rel(lhs, self.rel, &self.value)
    }

    /// Whether the value is only rounded.
    pub fn is_approximate(&self) -> bool {
        self.rel == Rel::Approx
    }
}

/// A double rounded to 12 significant digits, as an exact decimal number
/// (so it prints without float noise: `−3.41421356237`).
pub fn rounded(v: f64) -> Option<Expr> {
    if !v.is_finite() {
        return None;
    }
    if v == 0.0 {
        return Some(Expr::int(0));
    }
    // Far from 1 the decimal prints in scientific notation
    // (`1.80925139433·10⁻⁷¹`, see `print::scientific`).
    let text = format!("{v:.11e}");
    let shortest = crate::symbolic::print::float(text.parse().ok()?);
    crate::symbolic::number::Number::parse_literal(shortest.trim_start_matches('-')).map(|n| {
        let n = n.with_decimal(true);
        Expr::Num(if v < 0.0 { n.neg() } else { n })
    })
}

/// What kind of motion the equation describes. Only a damped oscillator
/// (b ≥ 0, a² > 0) has a damping regime; the others are named for what the
/// motion does.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
pub enum Motion {
    /// b ≥ 0 and a² > 0: one of the section's four regimes.
    Damped(Regime),
    /// b < 0 with complex roots: an oscillation whose amplitude grows.
    GrowingOscillation,
    /// b < 0 with real roots (both positive, or a² = 0): growth without
    /// oscillation.
    ExponentialGrowth,
    /// a² < 0: real roots of opposite signs; the equilibrium is unstable
    /// and the motion runs away from it.
    Divergence,
    /// a² = 0 and b > 0: no restoring force; friction brings the motion to
    /// rest at a new position.
    ComesToRest,
    /// a² = 0 and b = 0 (x'' = 0): x = x0 + v0·t.
    Uniform,
}

impl Motion {
    /// The JSON name: the regime's code for a damped oscillator, else
    /// `growing_oscillation`, `exponential_growth`, `divergence`,
    /// `comes_to_rest`, `uniform_motion`.
    pub fn code(self) -> &'static str {
        match self {
            Motion::Damped(r) => r.code(),
            Motion::GrowingOscillation => "growing_oscillation",
            Motion::ExponentialGrowth => "exponential_growth",
            Motion::Divergence => "divergence",
            Motion::ComesToRest => "comes_to_rest",
            Motion::Uniform => "uniform_motion",
        }
    }

    /// The name in prose: "critically damped", "growing oscillation".
    pub fn words(self) -> &'static str {
        match self {
            Motion::Damped(r) => r.words(),
            Motion::GrowingOscillation => "growing oscillation",
            Motion::ExponentialGrowth => "exponential growth",
            Motion::Divergence => "divergence",
            Motion::ComesToRest => "comes to rest (no restoring force)",
            Motion::Uniform => "uniform motion",
        }
    }

    /// The damping regime, for a damped oscillator.
    pub fn regime(self) -> Option<Regime> {
        match self {
            Motion::Damped(r) => Some(r),
            _ => None,
        }
    }
}

/// A remark `solve` makes about its own result.
#[derive(Clone, Debug, PartialEq)]
pub enum Note {
    /// The equation was linearised near 0, so the solution holds only for
    /// small amplitudes.
    Linearised,
    /// Decimal input within a relative `tolerance` of critical damping was
    /// taken as critically damped; `exact` is the regime of the numbers as
    /// typed (when b² − a² is not exactly 0).
    NearCritical {
        /// b² − a² as typed.
        discriminant: f64,
        /// The relative tolerance.
        tolerance: f64,
        /// The regime of the numbers exactly as typed.
        exact: Option<Regime>,
    },
    /// The sign of b² − a² was decided in floating point (coefficients
    /// with π or other transcendental numbers).
    FloatingPoint {
        /// b² − a².
        discriminant: f64,
    },
    /// The equation does not describe a damped oscillator.
    NotAnOscillator(Motion),
    /// The roots and the companion matrix's eigenvalues differ by more than
    /// rounding explains: a derivation bug, reported rather than hidden.
    CompanionDisagrees {
        /// The relative difference.
        relative: f64,
    },
}

/// One case of a regime that depends on symbols.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// The condition, in the equation's own letters (`c² > 4km`, or the
    /// section's `b² > a²` when typed in its letters).
    pub condition: Formula,
    /// The form of the roots under it, named by the regime it gives a
    /// damped oscillator (complex pair, double, distinct real).
    pub regime: Regime,
    /// What the motion is under it: a damping regime for a damped
    /// oscillator, else growth, divergence, coming to rest or uniform
    /// motion. Renderers print a case's name from this.
    pub motion: Motion,
    /// Whether this is the case of a damping letter equal to 0 (the
    /// section's c = 0), the one value a letter other than positive takes.
    pub damping_zero: bool,
    /// The general solution in this case.
    pub general: Expr,
    /// The particular solution, when both initial values are given.
    pub particular: Option<Expr>,
}

/// The quantities a derivation talks about, computed once, in the
/// section's notation: 2b = c/m, a² = k/m (8.5.30), and c² against 4mk.
#[derive(Clone, Debug, PartialEq)]
pub struct Quantities {
    /// c².
    pub c_squared: Expr,
    /// 4mk.
    pub four_mk: Expr,
    /// The two sides of the regime condition with common factors cancelled:
    /// `(c², 4km)`, or `(b², a²)` for an equation typed as x'' + 2bx' + a²x.
    pub sides: (Expr, Expr),
    /// The factor cancelled from both sides (1 when none): c² − 4mk =
    /// common·(sides.0 − sides.1).
    pub common: Expr,
    /// 2b = c/m, the coefficient of x' once divided by m.
    pub two_b: Expr,
    /// The section's b = c/(2m).
    pub b: Expr,
    /// b².
    pub b_squared: Expr,
    /// a² = k/m.
    pub a2: Expr,
    /// b² − a², whose sign decides the regime.
    pub discriminant: Expr,
}

/// Why the printed solution is not the textbook form the steps derive, and
/// that form: the two are the same function, written differently so that
/// it evaluates accurately.
#[derive(Clone, Debug, PartialEq)]
pub struct Rewrite {
    /// Why.
    pub reason: RewriteReason,
    /// The textbook form.
    pub textbook: Expr,
}

/// Where the textbook form loses digits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RewriteReason {
    /// Near critical damping the two exponentials' coefficients are huge and
    /// of opposite sign (γ/b is `ratio`); e^{−bt}(x0 cosh γt + … sinh γt) has
    /// no cancellation.
    NearCritical {
        /// γ/b.
        ratio: f64,
    },
    /// For a stiff system the slow root −b + γ cancels (|s2|/b is `ratio`);
    /// written as −a²/(b + γ) it does not.
    SlowRoot {
        /// |s2|/b.
        ratio: f64,
    },
    /// Decimal input taken as critically damped: the printed solution keeps
    /// the numbers' tiny b² − a² exactly (the `exact` regime's form), so it
    /// solves the equation as typed.
    AsTyped {
        /// The regime of the numbers exactly as typed.
        exact: Regime,
    },
}

/// The amplitude–phase form x = R e^{−bt} cos(αt − θ) (8.5.50).
#[derive(Clone, Debug, PartialEq)]
pub struct AmplitudePhase {
    /// R = √(C1² + C2²).
    pub amplitude: Expr,
    /// θ.
    pub theta: Expr,
    /// Whether θ is the section's tan⁻¹(b/α) (release from rest, (8.5.48));
    /// otherwise it is tan⁻¹(C2/C1), plus π when C1 < 0.
    pub from_rest: bool,
    /// The whole form.
    pub form: Expr,
}

/// Everything `solve` derives.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    /// The equation as read (after parameter substitution).
    pub equation: Equation,
    /// Its linear form.
    pub form: LinearForm,
    /// The quantities of the derivation (b, a², c² against 4mk, …).
    pub q: Quantities,
    /// How the sign of b² − a² was decided.
    pub decision: Decision,
    /// The form of the roots, named by the regime it gives an oscillator
    /// (complex pair, double, distinct real); `None` when it depends on
    /// symbols (see `cases`). What the motion *is* is `motion`.
    pub regime: Option<Regime>,
    /// What kind of motion this is, when decided.
    pub motion: Option<Motion>,
    /// The two roots (a double root twice), when the regime is decided.
    pub roots: Option<[Root; 2]>,
    /// α = √(a² − b²) for complex roots, or γ = √(b² − a²) for distinct real
    /// ones.
    pub frequency: Option<Expr>,
    /// The cases, when the regime depends on symbols.
    pub cases: Vec<Case>,
    /// The general solution, with constants C1 and C2.
    pub general: Expr,
    /// The particular solution, when both initial values are given, in the
    /// form that evaluates accurately.
    pub particular: Option<Expr>,
    /// When `particular` is not the textbook form the steps derive: why,
    /// and that form.
    pub rewrite: Option<Rewrite>,
    /// C1 and C2 (exact where the input is), when both initial values are
    /// given and the regime is decided.
    pub constants: Option<(Expr, Expr)>,
    /// The amplitude–phase form of an underdamped (or undamped) particular
    /// solution.
    pub amplitude_phase: Option<AmplitudePhase>,
    /// Whether this is a damped oscillator (b ≥ 0 and a² > 0).
    pub oscillator: bool,
    /// Remarks: approximations made, regimes decided in floating point.
    pub notes: Vec<Note>,
    /// Readings of the equation that may not be what was meant (`kx` as
    /// k·x), filled in by [`super::solve_text`], which reads the text.
    pub warnings: Vec<Warning>,
    /// x(0), as given (tidied).
    pub x0: Option<Expr>,
    /// x'(0), as given (tidied).
    pub v0: Option<Expr>,
    /// The values substituted for letters (`--param`), by name: the steps
    /// keep the section's letters apart from these names too.
    pub params: BTreeMap<String, Expr>,
    /// What the equation models, as the options said.
    pub model: Model,
}

impl Solution {
    /// The derivation, step by step, as typed values (see
    /// [`super::steps::Step`]); the renderers in `render/` write them out.
    pub fn steps(&self) -> Vec<super::steps::Step> {
        super::steps::derive(self)
    }

    /// How the summary of this solution shows an expression: a pendulum's
    /// with its g/l kept whole, as the section writes it (x'' = −(g/l)·sin x,
    /// √(g/l), see [`super::pendulum::BookForm`]), anything else as it is.
    pub fn display(&self) -> impl Fn(&Expr) -> Expr {
        let book = super::pendulum::BookForm::of(self);
        move |e: &Expr| book.as_ref().map_or_else(|| e.clone(), |b| b.show(e))
    }

    /// The damping regime, for a damped oscillator.
    pub fn damping_regime(&self) -> Option<Regime> {
        self.motion.and_then(Motion::regime)
    }

    /// s² + 2b s + a² with the numbers of this equation, in that order
    /// (`s² + 4·s + 2`).
    pub fn characteristic(&self) -> Expr {
        let s = Expr::sym("s");
        let mut terms = vec![Expr::pow(s.clone(), Expr::int(2))];
        let two_b = &self.q.two_b;
        if !two_b.is_zero() {
            terms.push(times_variable(two_b, s));
        }
        if !self.q.a2.is_zero() {
            terms.push(self.q.a2.clone());
        }
        Expr::Add(terms)
    }

    /// x'' + 2b x' + a² x with this equation's coefficients, in that order,
    /// written as [`Solution::characteristic`] writes its terms
    /// (`x'' − c·x'/m + k·x/m`).
    pub fn divided(&self) -> Expr {
        let x = |order| Expr::Deriv(self.form.dependent.clone(), order);
        let mut terms = vec![x(2)];
        for (coefficient, order) in [(&self.q.two_b, 1), (&self.q.a2, 0)] {
            if !coefficient.is_zero() {
                terms.push(times_variable(coefficient, x(order)));
            }
        }
        Expr::add(terms)
    }

    /// Whether the numbers came from decimal input (shown with ≈).
    pub fn is_inexact(&self) -> bool {
        super::regime::has_decimal(&self.q.two_b) || super::regime::has_decimal(&self.q.a2)
    }
}

/// `coefficient · v` as a term of a polynomial is written: `v` and `−v` for
/// ±1, the variable among a product's factors (`−c·s/m`, not `(−c/m)·s`).
fn times_variable(coefficient: &Expr, v: Expr) -> Expr {
    match coefficient {
        Expr::Num(n) if n.is_one() => v,
        Expr::Num(n) if n.neg().is_one() => Expr::neg(v),
        Expr::Num(_) | Expr::Sym(_) => Expr::times(coefficient.clone(), v),
        Expr::Mul(xs) => {
            let mut xs = xs.clone();
            xs.push(v);
            Expr::Mul(xs)
        }
        other => Expr::times(other.clone(), v),
    }
}

/// Tidies a constant: simplified, and as a + b√d when it is one.
pub fn tidy(e: &Expr) -> Expr {
    tidy_assuming(e, &Assumptions::default())
}

/// [`tidy`] with assumptions about the symbols.
pub fn tidy_assuming(e: &Expr, asm: &Assumptions) -> Expr {
    // A constant of one Q(√d) typed without decimals goes straight to its
    // a + b√d. The simplifier followed by the same conversion gives the
    // same tree: a value of Q(√d) has one such form (d square-free), and
    // without decimals no number carries a flag the two routes could set
    // differently. It skips the simplifier for most of a numeric solve's
    // constants (b, a², the roots, C1 and C2): 28% of the instructions of
    // the overdamped example. `tests/solve.rs` holds the two routes equal
    // on random constants.
    tidy_checked(e, asm).0
}

/// [`tidy_assuming`], and whether its result is known to be simplified: the
/// simplifier's own fixed point (it stopped because a pass changed
/// nothing; not a constant rewritten as a + b√d; no decimals). A term k·f built from
/// such a k needs no pass of the simplifier to tell that k is simplified
/// ([`simplified_term_given`]).
pub fn tidy_checked(e: &Expr, asm: &Assumptions) -> (Expr, bool) {
    tidy_checked_given(e, asm, &[])
}

/// [`tidy_checked`] of an expression built from pieces known to be
/// simplified (see [`simplify_given`]), which are not simplified again.
pub fn tidy_checked_given(e: &Expr, asm: &Assumptions, known: &[&Expr]) -> (Expr, bool) {
    if let Some(surd) = exact_surd(e) {
        return (surd.to_expr(), false);
    }
    let (s, stop) = simplify_given(e, asm, known);
    if s.is_constant() {
        if let Some(surd) = Surd::from_expr(&s) {
            return (surd.to_expr(), false);
        }
    }
    // The simplifier stops when a pass gives back a tree equal to its
    // input, and equality does not look at decimal flags (`8 == 8.0`): only
    // without decimals is that the strict fixed point a reuse relies on.
    let fixed = stop == StopReason::Saturated && !super::regime::has_decimal(&s);
    (s, fixed)
}

/// `e` as a + b√d when it is a constant of one Q(√d) without decimals.
fn exact_surd(e: &Expr) -> Option<Surd> {
    if exact(e) {
        Surd::from_expr(e)
    } else {
        None
    }
}

/// `k·f` simplified, known without running the simplifier when `k` is an
/// exact constant as [`tidy_assuming`] writes it (a + b√d, not 0, no
/// decimals) and `f` is `t` or e^u, cos u, sin u, cosh u, sinh u of an
/// already simplified product u = q·…·t with q > 0 (e^u for any sign of
/// q). The simplifier keeps such an `f` whole (it folds a call only at 0,
/// and turns the sign of an even or odd function's argument) and puts it
/// after every constant factor, so the result is `f` for k = 1 and the
/// flattened product k·f (as `e` is built) otherwise. `None` for any other
/// term, which the caller simplifies as before. The closed forms' terms are
/// of this kind (C1·e^(s1·t), C2·sin(α·t), s·t), and each was one or two
/// passes of the simplifier. The caller must know that u is simplified;
/// debug builds check every result against the simplifier, and
/// `tests/solve.rs` checks random constants.
pub fn simplified_exact_term(e: &Expr) -> Option<Expr> {
    let Expr::Mul(xs) = e else { return None };
    let (f, k) = xs.split_last()?;
    if !kept_whole(f) || !k.iter().all(exact) || !is_surd_form(k) {
        return None;
    }
    Some(if matches!(k, [Expr::Num(one)] if one.is_one()) {
        f.clone()
    } else {
        e.clone()
    })
}

/// Whether the simplifier keeps a factor `f` whole when it is already
/// simplified: a symbol, or e^u, cos u, sin u, cosh u, sinh u of a product
/// u whose numbers are not 0 and, for the even and odd functions, have a
/// positive product (the simplifier folds a call only at 0, and turns the
/// sign of an even or odd function's argument).
fn kept_whole(f: &Expr) -> bool {
    use crate::symbolic::Func;
    let positive_product = |u: &Expr| match u {
        Expr::Sym(_) => true,
        Expr::Mul(ys) => {
            let mut negative = false;
            for y in ys {
                match y {
                    Expr::Num(n) if n.is_zero() => return false,
                    Expr::Num(n) => negative ^= n.is_negative(),
                    _ => {}
                }
            }
            !negative
        }
        _ => false,
    };
    match f {
        Expr::Sym(_) => true,
        Expr::Call(Func::Exp, u) => matches!(**u, Expr::Sym(_) | Expr::Mul(_)),
        Expr::Call(Func::Cos | Func::Sin | Func::Cosh | Func::Sinh, u) => positive_product(u),
        _ => false,
    }
}

/// [`simplified_exact_term`], and also the same for a `k` in letters (or
/// with decimals) that is already simplified under `asm`
/// ([`is_simplified`], one pass instead of the two that simplifying k·f
/// takes). The simplifier's result is again the flattened k·f: `k` has no
/// call among its factors and no power of one (so nothing merges with `f`,
/// and `f`, ranked after every other kind of factor, comes last), and for
/// f = t no t in it (`t` comes after every other symbol and power). The
/// coefficient, the order of k's own factors and their decimal flags are
/// what simplifying k alone gave, and k's one pass showed that unchanged.
/// Also `None` for a symbol other than `t` as `f` (it would be sorted
/// among k's symbols). Debug builds check every result against the
/// simplifier.
pub fn simplified_term(e: &Expr, asm: &Assumptions) -> Option<Expr> {
    simplified_term_given(e, asm, &[])
}

/// [`simplified_term`], told that the expressions in `simplified` are
/// simplified (fixed points of the simplifier, from [`tidy_checked`]): a
/// `k` equal to one of them is not checked again.
pub fn simplified_term_given(e: &Expr, asm: &Assumptions, simplified: &[&Expr]) -> Option<Expr> {
    if let Some(direct) = simplified_exact_term(e) {
        return Some(direct);
    }
    let Expr::Mul(xs) = e else { return None };
    let (f, k) = xs.split_last()?;
    let f_is_t = matches!(f, Expr::Sym(s) if s == "t");
    if !kept_whole(f) || (matches!(f, Expr::Sym(_)) && !f_is_t) {
        return None;
    }
    let plain = |x: &Expr| match x {
        Expr::Call(..) => false,
        Expr::Pow(base, _) => !matches!(**base, Expr::Call(..)),
        _ => true,
    };
    if k.is_empty() || !k.iter().all(plain) || (f_is_t && k.iter().any(|x| x.contains_sym("t"))) {
        return None;
    }
    let k = Expr::mul(k.to_vec());
    if k.is_zero()
        || !(simplified.iter().any(|known| known.identical(&k)) || is_simplified(&k, asm))
    {
        return None;
    }
    Some(if k.is_one() { f.clone() } else { e.clone() })
}

/// tan⁻¹(u) tidied, when u is an exact constant (no decimals) whose tidy
/// form `k` ([`tidy_assuming`]'s direct route, a + b√d) is a rational q or
/// q√d, not 0: the simplifier folds such a u to
/// the same q or q√d, pulls the sign of a negative q out of the odd
/// function, tan⁻¹(−q√d) = −tan⁻¹(q√d), and keeps the call. `None` for any
/// other `k`, a + b√d among them: the simplifier leaves a product with a
/// sum in it unexpanded, (1/2 + √2/8)·√2/2, where the surd form is
/// 1/8 + √2/4. The amplitude–phase form's θ = tan⁻¹(C2/C1) is usually of
/// this kind. Debug builds check the result against the simplifier at every
/// call, and `tests/solve.rs` on random quotients.
pub fn simplified_exact_atan(u: &Expr) -> Option<Expr> {
    use crate::symbolic::Func;
    let k = exact_surd(u)?.to_expr();
    let factors = match &k {
        Expr::Mul(xs) => xs.as_slice(),
        other => std::slice::from_ref(other),
    };
    if matches!(factors, [Expr::Add(_)]) || !is_surd_form(factors) {
        return None;
    }
    let atan = |u: Expr| Expr::call(Func::Atan, u);
    Some(match factors {
        [Expr::Num(n)] if n.is_negative() => {
            Expr::Mul(vec![Expr::int(-1), atan(Expr::Num(n.neg()))])
        }
        [Expr::Num(b), root] if b.is_negative() => {
            let positive = if b.is_minus_one() {
                root.clone()
            } else {
                Expr::Mul(vec![Expr::Num(b.neg()), root.clone()])
            };
            Expr::Mul(vec![Expr::int(-1), atan(positive)])
        }
        _ => atan(k),
    })
}

/// Whether the factors `k` (a product's, flattened) are a non-zero a + b√d
/// exactly as [`Surd::to_expr`] writes it: `a`, `√d`, `b·√d`, `a + √d` or
/// `a + b·√d`, with a, b ≠ 0, b ≠ 1 and d a square-free integer > 1. Read
/// off the tree, which is what the conversion to a surd and back would
/// compare it with.
fn is_surd_form(k: &[Expr]) -> bool {
    fn root(e: &Expr) -> bool {
        let Expr::Pow(d, h) = e else { return false };
        let (Expr::Num(d), Expr::Num(h)) = (&**d, &**h) else {
            return false;
        };
        h.is_half()
            && d.is_integer()
            && d.is_positive()
            && !d.is_one()
            && d.square_split()
                .is_some_and(|(c, inside)| c.is_one() && inside == *d)
    }
    fn irrational(k: &[Expr]) -> bool {
        match k {
            [r] => root(r),
            [Expr::Num(b), r] => !b.is_zero() && !b.is_one() && root(r),
            _ => false,
        }
    }
    match k {
        [Expr::Num(a)] => !a.is_zero(),
        [Expr::Add(terms)] => match terms.as_slice() {
            [Expr::Num(a), Expr::Mul(r)] => !a.is_zero() && r.len() == 2 && irrational(r),
            [Expr::Num(a), r] => !a.is_zero() && root(r),
            _ => false,
        },
        k => irrational(k),
    }
}

/// Numbers, none typed as a decimal, under + · and powers (one walk that
/// stops at the first thing that is not; the other shapes are left to the
/// simplifier).
fn exact(e: &Expr) -> bool {
    match e {
        Expr::Num(n) => !n.is_decimal(),
        Expr::Add(xs) | Expr::Mul(xs) => xs.iter().all(exact),
        Expr::Pow(b, x) => exact(b) && exact(x),
        Expr::Const(_) | Expr::Sym(_) | Expr::Deriv(..) | Expr::Call(..) => false,
    }
}

/// [`tidy_assuming`] without the direct route for exact constants: the
/// simplifier first, then a + b√d when the result is one.
#[doc(hidden)]
pub fn tidy_by_simplifying(e: &Expr, asm: &Assumptions) -> Expr {
    let s = simplify_assuming(e, asm);
    if s.is_constant() {
        if let Some(surd) = Surd::from_expr(&s) {
            return surd.to_expr();
        }
    }
    s
}

/// The value of a constant expression, when it is a finite number.
pub fn value(e: &Expr) -> Option<f64> {
    if e.is_constant() {
        eval_real(e, &Default::default())
            .ok()
            .filter(|v| v.is_finite())
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::rounded;
    use crate::symbolic::eval::eval_real;
    use crate::symbolic::print::unicode;

    #[test]
    fn a_rounded_value_far_from_one_is_a_mantissa_times_a_power_of_ten() {
        for (v, shown) in [
            (0.585786437627, "0.585786437627"),
            (-3.414213562373095, "−3.41421356237"),
            (-1.99999999995e25, "−1.99999999995·10²⁵"),
            (1.2e-15, "1.2·10⁻¹⁵"),
            (1.2e-16, "1.2·10⁻¹⁶"),
            (123456.0, "123456"),
        ] {
            let e = rounded(v).unwrap();
            assert_eq!(unicode(&e), shown, "{v}");
            let back = eval_real(&e, &Default::default()).unwrap();
            assert!((back - v).abs() <= 1e-11 * v.abs(), "{v}: {back}");
        }
        // Never a fraction of ninety digits for a tiny value.
        let tiny = unicode(&rounded(1.80925139433e-75).unwrap());
        assert!(tiny.len() < 40, "{tiny}");
        assert!(rounded(f64::NAN).is_none());
    }
}
