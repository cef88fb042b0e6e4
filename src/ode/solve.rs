//! Solving x'' + b x' + a² x = 0: roots, regime, general and particular
//! solutions, the amplitude–phase form, and the derivation steps.
//!
//! Accuracy: the particular solution is written in a form that evaluates to
//! ~1e-12 relative everywhere. Near critical damping the two-exponential
//! form cancels (measured: ~9 digits lost), so an overdamped system with
//! γ < β/2 (γ = √(β² − a²), β = b/2) is written as
//! e^{−βt}(x0 cosh γt + ((v0 + βx0)/γ) sinh γt). A stiff system (β ≫ γ
//! fails the other way: −β + γ cancels) gets its slow root written as
//! −a²/(β + γ), which equals −β + γ and has no cancellation.
//!
//! These forms are built in `closed_form.rs` (roots, closed forms,
//! amplitude–phase, symbolic cases); this module reads the coefficients,
//! decides the regime and assembles the [`Solution`].

use super::closed_form::Parts;
use super::linear::{linear_form, LinearForm};
use super::regime::{decide, has_decimal, Decision, Regime};
use super::steps::{self, Step};
use super::OdeError;
use crate::symbolic::budget::{gate, ANSWER_LIMITS};
use crate::symbolic::eval::eval_real;
use crate::symbolic::simplify::{simplify_assuming, Assumptions};
use crate::symbolic::surd::Surd;
use crate::symbolic::Expr;
use crate::syntax::Equation;
use num_complex::Complex64;
use std::cmp::Ordering;
use std::collections::BTreeMap;

pub use super::closed_form::ClosedForm;

/// Initial values and parameter values for a solve.
#[derive(Clone, Debug, Default)]
pub struct SolveOptions {
    /// x(0), if given.
    pub x0: Option<Expr>,
    /// x'(0), if given.
    pub v0: Option<Expr>,
    /// Values substituted for symbols of the equation.
    pub params: BTreeMap<String, Expr>,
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

/// One case of a regime that depends on symbols.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// The condition, in the equation's own letters, as (ASCII, Unicode,
    /// LaTeX): `c^2 > 4*k*m`.
    pub condition: [String; 3],
    /// The regime under it.
    pub regime: Regime,
    /// The general solution in this case.
    pub general: Expr,
    /// The particular solution, when both initial values are given.
    pub particular: Option<Expr>,
}

/// Everything `solve` derives.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    /// The equation as read (after parameter substitution).
    pub equation: Equation,
    /// Its linear form.
    pub form: LinearForm,
    /// b = c/m.
    pub b: Expr,
    /// a² = k/m.
    pub a2: Expr,
    /// The regime, or `None` when it depends on symbols (see `cases`).
    pub regime: Option<Regime>,
    /// The two roots (a double root twice), when the regime is decided.
    pub roots: Option<[Root; 2]>,
    /// The cases, when the regime depends on symbols.
    pub cases: Vec<Case>,
    /// The general solution, with constants C1 and C2.
    pub general: Expr,
    /// The particular solution, when both initial values are given.
    pub particular: Option<Expr>,
    /// C1 and C2 (exact where the input is), when both initial values are
    /// given and the regime is decided.
    pub constants: Option<(Expr, Expr)>,
    /// The amplitude–phase form of an underdamped (or undamped) particular
    /// solution.
    pub amplitude_phase: Option<Expr>,
    /// Whether this is a damped oscillator (b ≥ 0 and a² > 0); when not, the
    /// motion grows or diverges and a note says so.
    pub oscillator: bool,
    /// Remarks: approximations made, regimes decided in floating point.
    pub notes: Vec<String>,
    /// Readings of the equation that may not be what was meant (`kx` as
    /// k·x), filled in by [`super::solve_text`], which reads the text.
    pub warnings: Vec<crate::syntax::Warning>,
    /// b/2.
    pub beta: Expr,
    /// The discriminant b²/4 − a².
    pub discriminant: Expr,
    /// x(0), as given (tidied).
    pub x0: Option<Expr>,
    /// x'(0), as given (tidied).
    pub v0: Option<Expr>,
}

impl Solution {
    /// The derivation, step by step (title, Unicode text, LaTeX). The
    /// steps are rendered from the solution's data when asked for, so a
    /// caller that needs only the closed form does not pay for them.
    pub fn steps(&self) -> Vec<Step> {
        steps::derive(
            self,
            &self.beta,
            &self.discriminant,
            self.x0.as_ref(),
            self.v0.as_ref(),
        )
    }
}

/// Tidies a constant: simplified, and as a + b√d when it is one.
pub fn tidy(e: &Expr) -> Expr {
    tidy_assuming(e, &Assumptions::default())
}

/// [`tidy`] with assumptions about the symbols.
pub fn tidy_assuming(e: &Expr, asm: &Assumptions) -> Expr {
    let s = simplify_assuming(e, asm);
    if s.is_constant() {
        if let Some(surd) = Surd::from_expr(&s) {
            return surd.to_expr();
        }
    }
    s
}

pub(super) fn value(e: &Expr) -> Option<f64> {
    if e.is_constant() {
        eval_real(e, &Default::default())
            .ok()
            .filter(|v| v.is_finite())
    } else {
        None
    }
}

/// Solves `equation` (as read) with `options`.
pub fn solve(equation: &Equation, options: &SolveOptions) -> Result<Solution, OdeError> {
    // Substituted values are simplified into the equation as shown, so that
    // `x'' = -(g/l)*sin(x)` with l = 1 reads `x'' = −9.8·sin(x)`, not `…/1`.
    let substituted = |e: &Expr| {
        if options.params.is_empty() {
            e.clone()
        } else {
            crate::symbolic::simplify::simplify(&e.substitute(&options.params))
        }
    };
    let equation = Equation {
        lhs: substituted(&equation.lhs),
        rhs: substituted(&equation.rhs),
        dependent: equation.dependent.clone(),
    };
    // The same shape limits as answers (a coefficient of 4,001 digits, a
    // tower of powers), before any exact arithmetic: every step below works
    // on expressions of bounded size.
    let given = [
        Some(&equation.lhs),
        Some(&equation.rhs),
        options.x0.as_ref(),
        options.v0.as_ref(),
    ];
    for e in given.into_iter().flatten() {
        gate(&e.substitute(&options.params), &ANSWER_LIMITS).map_err(|refused| {
            OdeError::TooComplex {
                reason: refused.reason,
            }
        })?;
    }
    let form = linear_form(&equation)?;
    // The letters of the equation are physical constants (m, c, k, g, l,
    // L, R, C): they are taken as positive, which lets `0·g/l` vanish and
    // `√(m²)` be m. Initial values may have any sign.
    let mut letters = form.m.symbols();
    letters.extend(form.c.symbols());
    letters.extend(form.k.symbols());
    let asm = Assumptions::positive(letters);
    let tidy = |e: &Expr| tidy_assuming(e, &asm);
    let x0 = options
        .x0
        .as_ref()
        .map(|e| tidy(&e.substitute(&options.params)));
    let v0 = options
        .v0
        .as_ref()
        .map(|e| tidy(&e.substitute(&options.params)));
    for (which, given) in [("x(0)", &x0), ("x'(0)", &v0)] {
        if let Some(e) = given {
            if e.is_constant() && value(e).is_none() {
                return Err(OdeError::InvalidInitialValue {
                    which: which.to_string(),
                    value: crate::symbolic::print::ascii(e),
                });
            }
        }
    }
    let b = tidy(&Expr::div(form.c.clone(), form.m.clone()));
    let a2 = tidy(&Expr::div(form.k.clone(), form.m.clone()));
    let beta = tidy(&Expr::div(b.clone(), Expr::int(2)));
    let beta_squared = tidy(&Expr::pow(beta.clone(), Expr::int(2)));
    let discriminant = tidy(&Expr::minus(beta_squared.clone(), a2.clone()));
    let mut notes = Vec::new();
    if !form.linearised.is_empty() {
        notes.push(
            "the equation is nonlinear; it was linearised near x = 0 (sin x ≈ x, (8.5.12)), which is accurate only for small amplitudes"
                .to_string(),
        );
    }
    let b_value = value(&b);
    let a2_value = value(&a2);
    let oscillator = match (b_value, a2_value) {
        (Some(bv), Some(av)) => bv >= 0.0 && av > 0.0,
        _ => true,
    };
    if let (Some(bv), Some(av)) = (b_value, a2_value) {
        if bv < 0.0 {
            notes.push("b < 0: the \"damping\" feeds energy in, so this is not a damped oscillator; the motion grows".to_string());
        }
        if av <= 0.0 {
            notes.push("a² ≤ 0: there is no restoring force, so this is not an oscillator; the motion diverges (or drifts)".to_string());
        }
    }
    // b = 0 is undamped motion only with a restoring force (a² > 0); with
    // a² ≤ 0 the roots are real and the discriminant decides as usual.
    let undamped = b.is_zero() && !matches!(a2_value, Some(v) if v <= 0.0);
    let decision = if undamped {
        Decision::Exact(Ordering::Less)
    } else {
        decide(&discriminant, &beta_squared, &a2)
    };
    let regime = match &decision {
        Decision::Exact(sign) | Decision::Approximate(sign, _) => Some(regime_of(*sign, undamped)),
        Decision::Depends => None,
    };
    if let Decision::Approximate(_, note) = &decision {
        notes.push(note.clone());
    }
    let parts = Parts {
        b: &b,
        a2: &a2,
        beta: &beta,
        discriminant: &discriminant,
        x0: x0.as_ref(),
        v0: v0.as_ref(),
        asm: &asm,
        letters: match decision {
            Decision::Depends => Some(letter_frequencies(&form, &asm)),
            _ => None,
        },
    };
    let (roots, general, particular, constants, amplitude_phase, cases) = match regime {
        Some(r) => {
            let roots = parts.roots(r);
            let mut closed = parts.closed_form(r, true);
            // Decimal input within the tolerance of critical damping is called
            // critically damped, but the critical form e^{−βt}(x0 + (v0 + βx0)t)
            // is then only an approximation of the equation as typed (off by
            // ~|b²/4 − a²|·t², measured 1e-10 for c = 14.14213562, m = 5, k = 10).
            // The particular solution keeps the exact sign of the discriminant,
            // whose cosh/sinh (or cos/sin) form is accurate to ~1e-12.
            if r == Regime::CriticallyDamped && matches!(decision, Decision::Approximate(..)) {
                let exact = Surd::from_expr(&discriminant).map(|d| d.signum());
                if let Some(sign @ (Ordering::Less | Ordering::Greater)) = exact {
                    let typed = regime_of(sign, false);
                    closed.particular = parts.closed_form(typed, true).particular;
                    if closed.particular.is_some() {
                        notes.push(format!(
                            "the particular solution keeps the exact, tiny b²/4 − a² of the numbers as typed (the {} form), so it solves the equation as typed",
                            typed.words()
                        ));
                    }
                }
            }
            let amplitude_phase = match r {
                Regime::Underdamped | Regime::Undamped => parts.amplitude_phase(r, &mut notes),
                _ => None,
            };
            (
                Some(roots),
                closed.general,
                closed.particular,
                closed.constants,
                amplitude_phase,
                Vec::new(),
            )
        }
        None => {
            let cases = parts.cases(&form);
            let general = cases
                .first()
                .map(|c| c.general.clone())
                .unwrap_or_else(|| Expr::int(0));
            (None, general, None, None, None, cases)
        }
    };
    // An independent cross-check: the roots are the eigenvalues of the
    // companion matrix [[0, 1], [−a², −b]] (computed by nalgebra). Near a
    // double root the eigenvalue problem is ill-conditioned (errors grow
    // like √ε), hence the loose threshold; it flags a derivation bug, not
    // rounding.
    if let (Some(r), Some(bv), Some(av)) = (&roots, b_value, a2_value) {
        if let (Some(z1), Some(z2)) = (r[0].value, r[1].value) {
            let d = super::companion::disagreement(bv, av, &[z1, z2]);
            if d > 1e-6 {
                notes.push(format!("the roots differ from the companion matrix's eigenvalues by {d:.1e} (relative)"));
            }
        }
    }
    let solution = Solution {
        equation,
        form,
        b,
        a2,
        regime,
        roots,
        cases,
        general,
        particular,
        constants,
        amplitude_phase,
        oscillator,
        notes,
        warnings: Vec::new(),
        beta,
        discriminant,
        x0,
        v0,
    };
    Ok(solution)
}

/// γ = √(c² − 4mk)/(2m) and ω = √(4mk − c²)/(2m), in the equation's letters.
fn letter_frequencies(form: &LinearForm, asm: &Assumptions) -> (Expr, Expr) {
    // The radicand is left in the order c² − 4mk (the simplifier's canonical
    // order would print −4·k·m + c²); each side is tidied on its own.
    let c2 = tidy_assuming(&Expr::pow(form.c.clone(), Expr::int(2)), asm);
    let four_mk = tidy_assuming(
        &Expr::mul(vec![Expr::int(4), form.m.clone(), form.k.clone()]),
        asm,
    );
    let two_m = tidy_assuming(&Expr::times(Expr::int(2), form.m.clone()), asm);
    let over = |radicand: Expr| Expr::div(Expr::sqrt(radicand), two_m.clone());
    (
        over(Expr::minus(c2.clone(), four_mk.clone())),
        over(Expr::minus(four_mk, c2)),
    )
}

fn regime_of(sign: Ordering, undamped: bool) -> Regime {
    if undamped {
        return Regime::Undamped;
    }
    match sign {
        Ordering::Less => Regime::Underdamped,
        Ordering::Equal => Regime::CriticallyDamped,
        Ordering::Greater => Regime::Overdamped,
    }
}

/// Whether a solution's numbers came from decimal input (shown with ≈).
pub fn is_inexact(solution: &Solution) -> bool {
    has_decimal(&solution.b) || has_decimal(&solution.a2)
}
