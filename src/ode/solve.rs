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

use super::linear::{linear_form, LinearForm};
use super::regime::{decide, has_decimal, Decision, Regime};
use super::steps::{self, Step};
use super::OdeError;
use crate::symbolic::eval::eval_real;
use crate::symbolic::print::ascii;
use crate::symbolic::simplify::{simplify_assuming, Assumptions};
use crate::symbolic::surd::Surd;
use crate::symbolic::{Expr, Func};
use crate::syntax::Equation;
use num_complex::Complex64;
use std::cmp::Ordering;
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

fn t() -> Expr {
    Expr::sym("t")
}

fn value(e: &Expr) -> Option<f64> {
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

/// General and particular solutions of one regime.
pub struct ClosedForm {
    /// With C1 and C2.
    pub general: Expr,
    /// With the initial values, when both are given.
    pub particular: Option<Expr>,
    /// C1 and C2, when both initial values are given.
    pub constants: Option<(Expr, Expr)>,
}

struct Parts<'a> {
    b: &'a Expr,
    a2: &'a Expr,
    beta: &'a Expr,
    discriminant: &'a Expr,
    x0: Option<&'a Expr>,
    v0: Option<&'a Expr>,
    asm: &'a Assumptions,
    /// For symbolic coefficients, γ = √(c² − 4mk)/(2m) and ω = √(4mk − c²)/(2m):
    /// equal to √(±(b²/4 − a²)) for m > 0, and far more readable than
    /// √(−k/m + c²/(4·m²)).
    letters: Option<(Expr, Expr)>,
}

impl Parts<'_> {
    fn tidy(&self, e: &Expr) -> Expr {
        tidy_assuming(e, self.asm)
    }

    fn simp(&self, e: &Expr) -> Expr {
        simplify_assuming(e, self.asm)
    }

    fn terms(&self, e: Expr) -> Expr {
        simplify_terms(e, self.asm)
    }

    /// e^{rate·t}, simplified (so a zero rate gives 1).
    fn exp_of(&self, rate: &Expr) -> Expr {
        self.simp(&Expr::call(
            Func::Exp,
            self.simp(&Expr::times(rate.clone(), t())),
        ))
    }

    /// ω = √(a² − β²) (or γ = √(β² − a²) with `negate`).
    fn frequency(&self, negate: bool) -> Expr {
        if let Some((gamma, omega)) = &self.letters {
            return if negate { omega.clone() } else { gamma.clone() };
        }
        let radicand = if negate {
            Expr::neg(self.discriminant.clone())
        } else {
            self.discriminant.clone()
        };
        self.tidy(&Expr::sqrt(radicand))
    }

    fn roots(&self, regime: Regime) -> [Root; 2] {
        let minus_beta = self.tidy(&Expr::neg(self.beta.clone()));
        let numeric = self.numeric_roots(regime);
        let (re1, im1, re2, im2) = match regime {
            Regime::Underdamped | Regime::Undamped => {
                let omega = self.frequency(true);
                (
                    minus_beta.clone(),
                    self.tidy(&Expr::neg(omega.clone())),
                    minus_beta,
                    omega,
                )
            }
            Regime::CriticallyDamped => {
                (minus_beta.clone(), Expr::int(0), minus_beta, Expr::int(0))
            }
            Regime::Overdamped => {
                let gamma = self.frequency(false);
                (
                    self.tidy(&Expr::minus(minus_beta.clone(), gamma.clone())),
                    Expr::int(0),
                    self.tidy(&Expr::plus(minus_beta, gamma)),
                    Expr::int(0),
                )
            }
        };
        let [n1, n2] = match numeric {
            Some([a, b]) => [Some(a), Some(b)],
            None => [None, None],
        };
        [
            Root {
                re: re1,
                im: im1,
                value: n1,
            },
            Root {
                re: re2,
                im: im2,
                value: n2,
            },
        ]
    }

    /// The roots in floating point, by the cancellation-free formula
    /// q = −(b + sign(b)√(b² − 4a²))/2, roots q and a²/q; ordered s1 ≤ s2
    /// (real) or with negative imaginary part first.
    /// The decided regime wins over the sign of the discriminant in f64
    /// (which rounding may flip at the boundary): a critically damped system
    /// has exactly one double root −b/2.
    fn numeric_roots(&self, regime: Regime) -> Option<[Complex64; 2]> {
        let b = value(self.b)?;
        let a2 = value(self.a2)?;
        let disc = match regime {
            Regime::CriticallyDamped => 0.0,
            Regime::Overdamped => (b * b - 4.0 * a2).max(0.0),
            Regime::Underdamped | Regime::Undamped => (b * b - 4.0 * a2).min(-0.0),
        };
        if regime == Regime::CriticallyDamped {
            let r = Complex64::new(-b / 2.0, 0.0);
            return Some([r, r]);
        }
        if disc >= 0.0 {
            let sign = if b >= 0.0 { 1.0 } else { -1.0 };
            let q = -(b + sign * disc.sqrt()) / 2.0;
            let (r1, r2) = if q == 0.0 { (0.0, 0.0) } else { (q, a2 / q) };
            let (s1, s2) = if r1 <= r2 { (r1, r2) } else { (r2, r1) };
            Some([Complex64::new(s1, 0.0), Complex64::new(s2, 0.0)])
        } else {
            let re = -b / 2.0;
            let im = (-disc).sqrt() / 2.0;
            Some([Complex64::new(re, -im), Complex64::new(re, im)])
        }
    }

    fn closed_form(&self, regime: Regime, accurate: bool) -> ClosedForm {
        let c1 = Expr::sym("C1");
        let c2 = Expr::sym("C2");
        let beta = self.beta;
        let decay = self.exp_of(&self.tidy(&Expr::neg(beta.clone())));
        let given = match (self.x0, self.v0) {
            (Some(x0), Some(v0)) => Some((x0.clone(), v0.clone())),
            _ => None,
        };
        // v0 + βx0, which appears in every regime.
        let lift = |x0: &Expr, v0: &Expr| {
            self.tidy(&Expr::plus(
                v0.clone(),
                Expr::times(beta.clone(), x0.clone()),
            ))
        };
        match regime {
            Regime::Underdamped | Regime::Undamped => {
                let omega = self.frequency(true);
                let wt = self.simp(&Expr::times(omega.clone(), t()));
                let cos = Expr::call(Func::Cos, wt.clone());
                let sin = Expr::call(Func::Sin, wt);
                let oscillation = |a: Expr, b: Expr| {
                    Expr::add(vec![
                        Expr::times(a, cos.clone()),
                        Expr::times(b, sin.clone()),
                    ])
                };
                let with_decay = |inner: Expr| {
                    if beta.is_zero() {
                        inner
                    } else {
                        scale_by(&decay, inner)
                    }
                };
                let general = with_decay(oscillation(c1, c2));
                let constants = given.map(|(x0, v0)| {
                    (
                        x0.clone(),
                        self.tidy(&Expr::div(lift(&x0, &v0), omega.clone())),
                    )
                });
                let particular = constants
                    .as_ref()
                    .map(|(a, b)| with_decay(self.terms(oscillation(a.clone(), b.clone()))));
                ClosedForm {
                    general,
                    particular,
                    constants,
                }
            }
            Regime::CriticallyDamped => {
                let general = scale_by(&decay, Expr::add(vec![c1, Expr::times(c2, t())]));
                let constants = given.map(|(x0, v0)| (x0.clone(), lift(&x0, &v0)));
                let particular = constants.as_ref().map(|(a, b)| {
                    scale_by(
                        &decay,
                        self.terms(Expr::add(vec![a.clone(), Expr::times(b.clone(), t())])),
                    )
                });
                ClosedForm {
                    general,
                    particular,
                    constants,
                }
            }
            Regime::Overdamped => {
                let gamma = self.frequency(false);
                let s1 = self.tidy(&Expr::minus(Expr::neg(beta.clone()), gamma.clone()));
                let s2 = self.tidy(&Expr::plus(Expr::neg(beta.clone()), gamma.clone()));
                let general = Expr::add(vec![
                    Expr::times(c1, self.exp_of(&s1)),
                    Expr::times(c2, self.exp_of(&s2)),
                ]);
                let width = self.tidy(&Expr::times(Expr::int(2), gamma.clone()));
                let textbook = |x0: &Expr, v0: &Expr, s2: &Expr| {
                    let k1 = Expr::div(
                        Expr::minus(Expr::times(x0.clone(), s2.clone()), v0.clone()),
                        width.clone(),
                    );
                    let k2 = Expr::div(
                        Expr::minus(v0.clone(), Expr::times(x0.clone(), s1.clone())),
                        width.clone(),
                    );
                    (k1, k2)
                };
                let constants = given.as_ref().map(|(x0, v0)| {
                    let (k1, k2) = textbook(x0, v0, &s2);
                    (self.tidy(&k1), self.tidy(&k2))
                });
                let particular = given.as_ref().map(|(x0, v0)| {
                    let ratio = match (value(&gamma), value(beta)) {
                        (Some(g), Some(b)) if b != 0.0 => Some(g / b.abs()),
                        _ => None,
                    };
                    match ratio {
                        // Near critical damping: cosh/sinh, whose sinh(γt)/γ
                        // tends to t without cancellation.
                        Some(r) if accurate && r < 0.5 => {
                            let gt = self.simp(&Expr::times(gamma.clone(), t()));
                            let inner = Expr::add(vec![
                                Expr::times(x0.clone(), Expr::call(Func::Cosh, gt.clone())),
                                Expr::times(
                                    self.tidy(&Expr::div(lift(x0, v0), gamma.clone())),
                                    Expr::call(Func::Sinh, gt),
                                ),
                            ]);
                            scale_by(&decay, self.terms(inner))
                        }
                        // Stiff: the slow root −β + γ as −a²/(β + γ).
                        Some(r)
                            if accurate
                                && r > 0.9
                                && value(&s2)
                                    .map(|v| v.abs() * 10.0 < value(beta).unwrap_or(0.0).abs())
                                    .unwrap_or(false) =>
                        {
                            let stable_s2 = Expr::neg(Expr::div(
                                self.a2.clone(),
                                Expr::plus(beta.clone(), gamma.clone()),
                            ));
                            let (k1, k2) = textbook(x0, v0, &stable_s2);
                            let slow = Expr::call(Func::Exp, Expr::times(stable_s2, t()));
                            Expr::add(vec![
                                Expr::times(self.simp(&k1), self.exp_of(&s1)),
                                Expr::times(self.simp(&k2), slow),
                            ])
                        }
                        _ => {
                            let (k1, k2) =
                                constants.clone().unwrap_or((Expr::int(0), Expr::int(0)));
                            self.terms(Expr::add(vec![
                                Expr::times(k1, self.exp_of(&s1)),
                                Expr::times(k2, self.exp_of(&s2)),
                            ]))
                        }
                    }
                });
                ClosedForm {
                    general,
                    particular,
                    constants,
                }
            }
        }
    }

    /// x = R e^{−βt} cos(ωt − θ) with R = √(C1² + C2²), θ = atan(C2/C1)
    /// (shifted by π when C1 < 0). With v0 = 0 this is the section's
    /// x0 (a/ω) e^{−bt/2} cos(ωt − θ), θ = arctan(b/(2ω)).
    fn amplitude_phase(&self, regime: Regime, notes: &mut Vec<String>) -> Option<Expr> {
        let closed = self.closed_form(regime, false);
        let (a, b) = closed.constants?;
        if a.is_zero() && b.is_zero() {
            return None;
        }
        let omega = self.frequency(true);
        let amplitude = self.tidy(&Expr::sqrt(Expr::plus(
            Expr::pow(a.clone(), Expr::int(2)),
            Expr::pow(b.clone(), Expr::int(2)),
        )));
        let theta = match value(&a) {
            Some(v) if v < 0.0 => self.tidy(&Expr::plus(
                Expr::call(Func::Atan, Expr::div(b.clone(), a.clone())),
                Expr::pi(),
            )),
            Some(0.0) => {
                let sign = value(&b).map(|v| if v < 0.0 { -1 } else { 1 }).unwrap_or(1);
                self.tidy(&Expr::times(Expr::frac(sign, 2), Expr::pi()))
            }
            Some(_) => self.tidy(&Expr::call(Func::Atan, Expr::div(b.clone(), a.clone()))),
            None => {
                notes.push(
                    "the amplitude–phase form assumes x0 > 0 (θ = arctan(C2/C1) needs C1 > 0)"
                        .to_string(),
                );
                self.tidy(&Expr::call(Func::Atan, Expr::div(b.clone(), a.clone())))
            }
        };
        if theta.is_zero() {
            // Released from rest without damping: already x0 cos(at).
            return None;
        }
        let phase = Expr::call(
            Func::Cos,
            Expr::add(vec![
                self.simp(&Expr::times(omega, t())),
                self.tidy(&Expr::neg(theta)),
            ]),
        );
        let mut factors = vec![amplitude];
        if !self.beta.is_zero() {
            factors.push(self.exp_of(&self.tidy(&Expr::neg(self.beta.clone()))));
        }
        factors.push(phase);
        Some(Expr::mul(factors))
    }

    /// The three (or four) regimes of symbolic coefficients, each with its
    /// condition in the equation's letters: c² against 4mk.
    fn cases(&self, form: &LinearForm) -> Vec<Case> {
        let c2 = self.tidy(&Expr::pow(form.c.clone(), Expr::int(2)));
        let four_mk = self.tidy(&Expr::mul(vec![
            Expr::int(4),
            form.m.clone(),
            form.k.clone(),
        ]));
        let condition = |op: &str, op_u: &str, op_l: &str| {
            use crate::symbolic::print::{latex, unicode};
            [
                format!("{} {op} {}", ascii(&c2), ascii(&four_mk)),
                format!("{} {op_u} {}", unicode(&c2), unicode(&four_mk)),
                format!("{} {op_l} {}", latex(&c2), latex(&four_mk)),
            ]
        };
        let mut cases = Vec::new();
        for (regime, cond) in [
            (Regime::Overdamped, condition(">", ">", ">")),
            (Regime::CriticallyDamped, condition("=", "=", "=")),
            (Regime::Underdamped, condition("<", "<", "<")),
        ] {
            let closed = self.closed_form(regime, false);
            let (general, particular) = if regime == Regime::CriticallyDamped {
                // On the boundary β² = a²: write the critical form in β only.
                (closed.general, closed.particular)
            } else {
                (closed.general, closed.particular)
            };
            cases.push(Case {
                condition: cond,
                regime,
                general,
                particular,
            });
        }
        // A symbolic damping coefficient may also be zero.
        if !form.c.is_constant() {
            let undamped = Parts {
                b: &Expr::int(0),
                a2: self.a2,
                beta: &Expr::int(0),
                discriminant: &self.tidy(&Expr::neg(self.a2.clone())),
                x0: self.x0,
                v0: self.v0,
                asm: self.asm,
                letters: None,
            };
            let closed = undamped.closed_form(Regime::Undamped, false);
            let c_text = [
                ascii(&form.c),
                crate::symbolic::print::unicode(&form.c),
                crate::symbolic::print::latex(&form.c),
            ];
            cases.push(Case {
                condition: [
                    format!("{} = 0", c_text[0]),
                    format!("{} = 0", c_text[1]),
                    format!("{} = 0", c_text[2]),
                ],
                regime: Regime::Undamped,
                general: closed.general,
                particular: closed.particular,
            });
        }
        cases
    }
}

/// `factor · e`, without a factor of 1 (e^{0·t} when b = 0).
fn scale_by(factor: &Expr, e: Expr) -> Expr {
    if factor.is_one() {
        e
    } else {
        Expr::times(factor.clone(), e)
    }
}

/// Simplifies each term of a sum (keeping the sum's order) and drops terms
/// with a zero coefficient: here a term is a constant times a basis
/// function that is finite under the case's own condition (ω ≠ 0, γ ≠ 0).
fn simplify_terms(e: Expr, asm: &Assumptions) -> Expr {
    let zero_coefficient =
        |t: &Expr| t.is_zero() || matches!(t, Expr::Mul(xs) if xs.iter().any(Expr::is_zero));
    match e {
        Expr::Add(terms) => {
            let terms: Vec<Expr> = terms
                .iter()
                .map(|t| simplify_assuming(t, asm))
                .filter(|t| !zero_coefficient(t))
                .collect();
            Expr::add(terms)
        }
        other => simplify_assuming(&other, asm),
    }
}

/// Whether a solution's numbers came from decimal input (shown with ≈).
pub fn is_inexact(solution: &Solution) -> bool {
    has_decimal(&solution.b) || has_decimal(&solution.a2)
}
