//! The closed-form machinery behind [`solve`](super::solve::solve): the
//! roots (exact and in floating point), the general and particular solution
//! of each regime, the amplitude–phase form, and the cases of a regime that
//! depends on symbols.
//!
//! The particular solutions are written for accuracy, not only for
//! readability: near critical damping the overdamped form uses cosh/sinh, and
//! a stiff system writes its slow root as −a²/(β + γ). Why, and the measured
//! errors, are in the module doc of `solve.rs`.

use super::linear::LinearForm;
use super::regime::Regime;
use super::solve::{tidy_assuming, value, Case, Root};
use crate::symbolic::print::ascii;
use crate::symbolic::simplify::{simplify_assuming, Assumptions};
use crate::symbolic::{Expr, Func};
use num_complex::Complex64;

fn t() -> Expr {
    Expr::sym("t")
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

pub(super) struct Parts<'a> {
    pub(super) b: &'a Expr,
    pub(super) a2: &'a Expr,
    pub(super) beta: &'a Expr,
    pub(super) discriminant: &'a Expr,
    pub(super) x0: Option<&'a Expr>,
    pub(super) v0: Option<&'a Expr>,
    pub(super) asm: &'a Assumptions,
    /// For symbolic coefficients, γ = √(c² − 4mk)/(2m) and ω = √(4mk − c²)/(2m):
    /// equal to √(±(b²/4 − a²)) for m > 0, and far more readable than
    /// √(−k/m + c²/(4·m²)).
    pub(super) letters: Option<(Expr, Expr)>,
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

    pub(super) fn roots(&self, regime: Regime) -> [Root; 2] {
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

    pub(super) fn closed_form(&self, regime: Regime, accurate: bool) -> ClosedForm {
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
                                && value(self.a2).is_some_and(|a2| a2 != 0.0)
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
    pub(super) fn amplitude_phase(&self, regime: Regime, notes: &mut Vec<String>) -> Option<Expr> {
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
        let mut factors = Vec::with_capacity(3);
        if !amplitude.is_one() {
            factors.push(amplitude);
        }
        if !self.beta.is_zero() {
            factors.push(self.exp_of(&self.tidy(&Expr::neg(self.beta.clone()))));
        }
        factors.push(phase);
        Some(Expr::mul(factors))
    }

    /// The three (or four) regimes of symbolic coefficients, each with its
    /// condition in the equation's letters: c² against 4mk.
    pub(super) fn cases(&self, form: &LinearForm) -> Vec<Case> {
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
    } else if matches!(e, Expr::Add(_)) {
        Expr::times(factor.clone(), e)
    } else {
        // A single term: one product, with its numeric coefficient first
        // (`2·√3·e^(−t/2)·sin(…)/3`, not `e^(−t/2)·2·√3·sin(…)/3`).
        crate::symbolic::simplify::simplify(&Expr::times(factor.clone(), e))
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
