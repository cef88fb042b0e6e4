//! The closed-form machinery behind [`solve`](super::solve::solve): the
//! roots (exact and in floating point), the general and particular solution
//! of each regime, the amplitude–phase form, and the cases of a regime that
//! depends on symbols. Notation is the section's: b = c/(2m), a² = k/m,
//! α = √(a² − b²) for complex roots and γ = √(b² − a²) for real ones.
//!
//! The particular solution is the textbook form the steps derive
//! (x = C1 e^{s1 t} + C2 e^{s2 t}, …) wherever that form evaluates to
//! ~1e-12 relative. It is rewritten only where it loses digits, and the
//! [`Rewrite`] says why and keeps the textbook form for the steps:
//! - near critical damping (γ/b below [`NEAR_CRITICAL`]) the two
//!   exponentials' coefficients are ±x0·b/(2γ) and cancel (measured: ~9
//!   digits lost at γ/b = 1e-9), so x = e^{−bt}(x0 cosh γt + ((v0 + bx0)/γ)
//!   sinh γt);
//! - for a stiff system (|s2|/b below [`SLOW_ROOT`]) the slow root −b + γ
//!   cancels, so it is written −a²/(b + γ), which is equal and exact.
//!
//! Symbolic coefficients cannot be tested for either, so their overdamped
//! case always writes the slow root without cancellation (its coefficients
//! still grow near the boundary, where the critical case applies).

use super::linear::LinearForm;
use super::model::{
    simplified_exact_atan, simplified_term_given, tidy_assuming, tidy_checked, tidy_checked_given,
    value, AmplitudePhase, Case, Motion, Quantities, Rewrite, RewriteReason, Root,
};
use super::regime::{has_decimal, Regime};
use crate::symbolic::formula::{Formula, Rel};
use crate::symbolic::number::Number;
use crate::symbolic::simplify::{
    is_positive, simplify_assuming, simplify_given, simplify_with_reason, Assumptions, StopReason,
};
use crate::symbolic::{Expr, Func};
use num_complex::Complex64;
use std::collections::BTreeMap;

/// Below this γ/b the two-exponential form loses more than ~3 digits
/// (its error is ~ε·b/γ), and the cosh/sinh form is used.
pub const NEAR_CRITICAL: f64 = 1e-3;
/// Below this |s2|/b an irrational slow root −b + γ loses more than ~3
/// digits when evaluated, and is written −a²/(b + γ).
pub const SLOW_ROOT: f64 = 1e-3;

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
    /// When `particular` is not the textbook form.
    pub rewrite: Option<Rewrite>,
}

pub(super) struct Parts<'a> {
    pub(super) q: &'a Quantities,
    pub(super) form: &'a LinearForm,
    pub(super) x0: Option<&'a Expr>,
    pub(super) v0: Option<&'a Expr>,
    pub(super) asm: &'a Assumptions,
    /// For symbolic coefficients, γ = √(c² − 4mk)/(2m) and α = √(4mk − c²)/(2m):
    /// equal to √(±(b² − a²)) for m > 0, and far more readable than
    /// √(−k/m + c²/(4·m²)).
    pub(super) letters: Option<Letters>,
    /// What the closed forms of more than one regime use, computed once.
    pub(super) shared: Shared,
}

/// v0 + b·x0 and e^(−bt), which the critically damped and the underdamped
/// closed forms both use, and the frequencies, computed when first asked
/// for (for this [`Parts`]'s own b, x0, v0 and discriminant).
#[derive(Default)]
pub(super) struct Shared {
    lift: std::cell::OnceCell<(Expr, bool)>,
    decay: std::cell::OnceCell<Expr>,
    /// γ and α for numbers (the letters' are in [`Parts::letters`]), with
    /// whether each is known to be simplified.
    frequency: [std::cell::OnceCell<(Expr, bool)>; 2],
}

/// The frequencies of symbolic coefficients (see [`Parts::letters`]).
pub(super) struct Letters {
    /// γ = √(c² − 4mk)/(2m).
    pub(super) gamma: Expr,
    /// α = √(4mk − c²)/(2m).
    pub(super) alpha: Expr,
    /// Whether both are known to be simplified (the simplifier's fixed
    /// points), so that α·t needs no pass to tell.
    pub(super) simplified: bool,
}

impl Parts<'_> {
    fn tidy(&self, e: &Expr) -> Expr {
        tidy_assuming(e, self.asm)
    }

    fn simp(&self, e: &Expr) -> Expr {
        simplify_assuming(e, self.asm)
    }

    /// [`Parts::tidy`], and whether the result is known to be simplified
    /// ([`tidy_checked`]).
    fn tidy_checked(&self, e: &Expr) -> (Expr, bool) {
        tidy_checked(e, self.asm)
    }

    /// [`Parts::tidy_checked`] of an expression built from `pieces`, those
    /// marked simplified being kept as they are ([`tidy_checked_given`]).
    fn tidy_from(&self, e: &Expr, pieces: &[(&Expr, bool)]) -> (Expr, bool) {
        tidy_checked_given(e, self.asm, &simplified_pieces(pieces))
    }

    fn terms(&self, e: Expr) -> Expr {
        simplify_terms(e, self.asm, &[])
    }

    /// [`Parts::terms`] of a sum whose coefficients include the known
    /// simplified `known` (see [`simplified_term_given`]).
    fn terms_given(&self, e: Expr, known: &[&Expr]) -> Expr {
        simplify_terms(e, self.asm, known)
    }

    /// A term k·f simplified: directly when [`simplified_term`]
    /// applies (its argument's calls are simplified here), else by the
    /// simplifier.
    fn simp_term(&self, e: &Expr) -> Expr {
        simplify_term(e, self.asm, &[])
    }

    /// tan⁻¹(u), tidied: directly when u is an exact constant
    /// ([`simplified_exact_atan`]), else by the simplifier (once: u is not
    /// tidied on its own first).
    fn atan_of(&self, u: Expr) -> Expr {
        if let Some(direct) = simplified_exact_atan(&u) {
            debug_assert_eq!(direct, self.tidy(&Expr::call(Func::Atan, u)));
            return direct;
        }
        self.tidy(&Expr::call(Func::Atan, u))
    }

    /// −θ tidied, for a phase θ: −tan⁻¹(k) is written directly (tan⁻¹(k)
    /// is already simplified, and so is −1 times it), else by the
    /// simplifier.
    fn negated(&self, theta: &Expr) -> Expr {
        let direct = match theta {
            Expr::Call(Func::Atan, _) => Some(Expr::Mul(vec![Expr::int(-1), theta.clone()])),
            Expr::Mul(xs) => match xs.as_slice() {
                [Expr::Num(n), call @ Expr::Call(Func::Atan, _)] if n.is_minus_one() => {
                    Some(call.clone())
                }
                _ => None,
            },
            _ => None,
        };
        match direct {
            Some(direct) => {
                debug_assert_eq!(direct, self.tidy(&Expr::neg(theta.clone())));
                direct
            }
            None => self.tidy(&Expr::neg(theta.clone())),
        }
    }

    /// e^{rate·t}, simplified (so a zero rate gives 1), told whether the
    /// rate is known to be simplified (from [`Parts::tidy_checked`]).
    fn exp_of(&self, rate: &Expr, simplified: bool) -> Expr {
        let rate_t = Expr::times(rate.clone(), t());
        let known: &[&Expr] = if simplified { &[rate] } else { &[] };
        if let Some(exponent) = simplified_term_given(&rate_t, self.asm, known) {
            // e^u of a simplified u ≠ 0 is already simplified.
            let direct = Expr::call(Func::Exp, exponent);
            debug_assert_eq!(direct, self.simp(&direct), "e^({rate:?}·t)");
            return direct;
        }
        self.simp(&Expr::call(Func::Exp, self.simp(&rate_t)))
    }

    /// The frequency `regime`'s closed form uses: γ (overdamped), α
    /// (underdamped, undamped), none (critically damped).
    pub(super) fn frequency_of(&self, regime: Regime) -> Option<Expr> {
        match regime {
            Regime::CriticallyDamped => None,
            Regime::Overdamped => Some(self.frequency(false)),
            Regime::Underdamped | Regime::Undamped => Some(self.frequency(true)),
        }
    }

    /// α = √(a² − b²) (`complex`) or γ = √(b² − a²).
    pub(super) fn frequency(&self, complex: bool) -> Expr {
        if let Some(Letters { gamma, alpha, .. }) = &self.letters {
            return if complex {
                alpha.clone()
            } else {
                gamma.clone()
            };
        }
        let (frequency, _) = self.shared.frequency[usize::from(complex)].get_or_init(|| {
            let radicand = if complex {
                Expr::neg(self.q.discriminant.clone())
            } else {
                self.q.discriminant.clone()
            };
            self.tidy_checked(&Expr::sqrt(radicand))
        });
        frequency.clone()
    }

    /// Whether `w` is one of this solve's frequencies (as
    /// [`Parts::frequency`] gave it) and known to be simplified.
    fn frequency_simplified(&self, w: &Expr) -> bool {
        match &self.letters {
            Some(l) => l.simplified && (l.alpha.identical(w) || l.gamma.identical(w)),
            None => self
                .shared
                .frequency
                .iter()
                .filter_map(std::cell::OnceCell::get)
                .any(|(frequency, simplified)| *simplified && frequency.identical(w)),
        }
    }

    pub(super) fn roots(&self, regime: Regime, frequency: Option<&Expr>) -> [Root; 2] {
        let minus_b = self.tidy(&Expr::neg(self.q.b.clone()));
        let numeric = self.numeric_roots(regime);
        let zero = Expr::int(0);
        let w = frequency.cloned().unwrap_or_else(|| zero.clone());
        let (re1, im1, re2, im2) = match regime {
            Regime::Underdamped | Regime::Undamped => (
                minus_b.clone(),
                self.tidy(&Expr::neg(w.clone())),
                minus_b,
                w,
            ),
            Regime::CriticallyDamped => (minus_b.clone(), zero.clone(), minus_b, zero),
            Regime::Overdamped => (
                self.tidy(&Expr::minus(minus_b.clone(), w.clone())),
                zero.clone(),
                self.tidy(&Expr::plus(minus_b, w)),
                zero,
            ),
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

    /// The roots in floating point (see [`numeric_roots`]).
    fn numeric_roots(&self, regime: Regime) -> Option<[Complex64; 2]> {
        Some(numeric_roots(regime, value(&self.q.b)?, value(&self.q.a2)?))
    }

    /// v0 + b·x0, which appears in every regime.
    fn lift(&self, x0: &Expr, v0: &Expr) -> Expr {
        self.lift_checked(x0, v0).0
    }

    /// [`Parts::lift`], and whether it is known to be simplified. `x0` and
    /// `v0` are this `Parts`'s own (the closed forms' `given`), so the result
    /// is computed once.
    fn lift_checked(&self, x0: &Expr, v0: &Expr) -> (Expr, bool) {
        debug_assert!(self.x0.is_some_and(|own| own.identical(x0)));
        debug_assert!(self.v0.is_some_and(|own| own.identical(v0)));
        self.shared
            .lift
            .get_or_init(|| {
                self.tidy_checked(&Expr::plus(
                    v0.clone(),
                    Expr::times(self.q.b.clone(), x0.clone()),
                ))
            })
            .clone()
    }

    /// e^(−bt), computed once.
    fn decay(&self) -> Expr {
        self.shared
            .decay
            .get_or_init(|| {
                let (rate, simplified) = self.tidy_checked(&Expr::neg(self.q.b.clone()));
                self.exp_of(&rate, simplified)
            })
            .clone()
    }

    fn given(&self) -> Option<(Expr, Expr)> {
        match (self.x0, self.v0) {
            (Some(x0), Some(v0)) => Some((x0.clone(), v0.clone())),
            _ => None,
        }
    }

    pub(super) fn closed_form(&self, regime: Regime, frequency: Option<&Expr>) -> ClosedForm {
        let (c1, c2) = (Expr::sym("C1"), Expr::sym("C2"));
        let b = &self.q.b;
        // e^{−bt}, which the overdamped forms do not use.
        let given = self.given();
        let w = frequency.cloned().unwrap_or_else(|| Expr::int(0));
        match regime {
            Regime::Underdamped | Regime::Undamped => {
                let decay = self.decay();
                let w_simplified = self.frequency_simplified(&w);
                let known: &[&Expr] = if w_simplified { &[&w] } else { &[] };
                let wt = simplify_term(&Expr::times(w.clone(), t()), self.asm, known);
                let cos = Expr::call(Func::Cos, wt.clone());
                let sin = Expr::call(Func::Sin, wt);
                let oscillation = |a: Expr, b: Expr| {
                    Expr::add(vec![
                        Expr::times(a, cos.clone()),
                        Expr::times(b, sin.clone()),
                    ])
                };
                let with_decay = |inner: Expr| {
                    if b.is_zero() {
                        inner
                    } else {
                        scale_by(&decay, inner)
                    }
                };
                let general = with_decay(oscillation(c1, c2));
                let solved = given.map(|(x0, v0)| {
                    let (lift, lift_simplified) = self.lift_checked(&x0, &v0);
                    let (c2, simplified) = self.tidy_from(
                        &Expr::div(lift.clone(), w.clone()),
                        &[(&lift, lift_simplified), (&w, w_simplified)],
                    );
                    ((x0, c2), simplified)
                });
                let particular = solved.as_ref().map(|((a, b), simplified)| {
                    let known: &[&Expr] = if *simplified { &[b] } else { &[] };
                    with_decay(self.terms_given(oscillation(a.clone(), b.clone()), known))
                });
                let constants = solved.map(|(pair, _)| pair);
                ClosedForm {
                    general,
                    particular,
                    constants,
                    rewrite: None,
                }
            }
            Regime::CriticallyDamped => {
                let decay = self.decay();
                let general = scale_by(&decay, Expr::add(vec![c1, Expr::times(c2, t())]));
                let solved = given.map(|(x0, v0)| {
                    let (lift, simplified) = self.lift_checked(&x0, &v0);
                    ((x0, lift), simplified)
                });
                let particular = solved.as_ref().map(|((a, b), simplified)| {
                    let known: &[&Expr] = if *simplified { &[b] } else { &[] };
                    scale_by(
                        &decay,
                        self.terms_given(
                            Expr::add(vec![a.clone(), Expr::times(b.clone(), t())]),
                            known,
                        ),
                    )
                });
                let constants = solved.map(|(pair, _)| pair);
                ClosedForm {
                    general,
                    particular,
                    constants,
                    rewrite: None,
                }
            }
            Regime::Overdamped => self.overdamped(&w, given),
        }
    }

    fn overdamped(&self, gamma: &Expr, given: Option<(Expr, Expr)>) -> ClosedForm {
        let b = &self.q.b;
        let gamma_simplified = self.frequency_simplified(gamma);
        let with_gamma = [(gamma, gamma_simplified)];
        let (s1, s1_simplified) = self.tidy_from(
            &Expr::minus(Expr::neg(b.clone()), gamma.clone()),
            &with_gamma,
        );
        let (s2, s2_simplified) = self.tidy_from(
            &Expr::plus(Expr::neg(b.clone()), gamma.clone()),
            &with_gamma,
        );
        // Each exponential once: the general solution, the textbook form and
        // the stable rewrite share them.
        let (e1, e2) = (
            self.exp_of(&s1, s1_simplified),
            self.exp_of(&s2, s2_simplified),
        );
        // A zero root's e^(0·t) is 1 (a² = 0): its constant stands alone,
        // `C1·e^(−2·t) + C2`, not `C2·1`.
        let constant_times = |name: &str, e: &Expr| {
            if e.is_one() {
                Expr::sym(name)
            } else {
                Expr::times(Expr::sym(name), e.clone())
            }
        };
        let general = Expr::add(vec![constant_times("C1", &e1), constant_times("C2", &e2)]);
        let Some((x0, v0)) = given else {
            return ClosedForm {
                general,
                particular: None,
                constants: None,
                rewrite: None,
            };
        };
        let (width, width_simplified) =
            self.tidy_from(&Expr::times(Expr::int(2), gamma.clone()), &with_gamma);
        // −s1 = b + γ, built directly so that C2 reads (v0 + x0(b + γ))/(2γ),
        // not (v0 − x0(−b − γ))/(2γ).
        let (minus_s1, minus_s1_simplified) =
            self.tidy_from(&Expr::plus(b.clone(), gamma.clone()), &with_gamma);
        // C1 = (x0·s2 − v0)/(s2 − s1), C2 = (v0 − x0·s1)/(s2 − s1), from
        // x0 = C1 + C2 and v0 = C1 s1 + C2 s2.
        let coefficients = |s2: &Expr| {
            (
                Expr::div(
                    Expr::minus(Expr::times(x0.clone(), s2.clone()), v0.clone()),
                    width.clone(),
                ),
                Expr::div(
                    Expr::plus(v0.clone(), Expr::times(x0.clone(), minus_s1.clone())),
                    width.clone(),
                ),
            )
        };
        let (k1, k2) = coefficients(&s2);
        let (k1, _) = self.tidy_from(&k1, &[(&s2, s2_simplified), (&width, width_simplified)]);
        let (k2, _) = self.tidy_from(
            &k2,
            &[(&minus_s1, minus_s1_simplified), (&width, width_simplified)],
        );
        // The slow root −b + γ as −a²/(b + γ): equal, without cancellation.
        // With whether it is known to be simplified.
        let stable_slow_root = || match &self.letters {
            // In letters: −2k/(c + √(c² − 4km)), with the common factor F of
            // c² and 4mk divided out of both (−a²/(b + √(b² − a²)) for the
            // section's own form, where F = 4).
            Some(_) => {
                let root = root_of_factor(&self.q.common);
                let (lhs, rhs) = self.q.sides.clone();
                let (stable, stop) = simplify_with_reason(
                    &Expr::neg(Expr::div(
                        divided_by_root(Expr::times(Expr::int(2), self.form.k.clone()), &root),
                        Expr::plus(
                            divided_by_root(self.form.c.clone(), &root),
                            Expr::sqrt(Expr::minus(lhs, rhs)),
                        ),
                    )),
                    self.asm,
                );
                // As `tidy_checked` decides it: saturated, and without decimals.
                let simplified = stop == StopReason::Saturated && !has_decimal(&stable);
                (stable, simplified)
            }
            None => (
                Expr::neg(Expr::div(
                    self.q.a2.clone(),
                    Expr::plus(b.clone(), gamma.clone()),
                )),
                false,
            ),
        };
        let with_slow_root = || {
            let (stable, stable_simplified) = stable_slow_root();
            let (k1_stable, k2_stable) = coefficients(&stable);
            // C2 = (v0 − x0·s1)/(s2 − s1) does not involve the slow root, so
            // it is the C2 tidied above. Tidying is the simplifier itself but
            // for a constant result, which it writes as a + b√d: only then is
            // C2 simplified again here.
            let c2 = if k2.is_constant() {
                self.simp(&k2_stable)
            } else {
                k2.clone()
            };
            debug_assert_eq!(c2, self.simp(&k2_stable));
            Expr::add(vec![
                Expr::times(
                    simplify_given(
                        &k1_stable,
                        self.asm,
                        &simplified_pieces(&[
                            (&stable, stable_simplified),
                            (&width, width_simplified),
                        ]),
                    )
                    .0,
                    e1.clone(),
                ),
                Expr::times(
                    c2,
                    Expr::call(Func::Exp, {
                        let known: &[&Expr] = if stable_simplified { &[&stable] } else { &[] };
                        simplify_term(&Expr::times(stable.clone(), t()), self.asm, known)
                    }),
                ),
            ])
        };
        // The stable slow root is −b + γ written without cancellation for
        // b > 0; for b < 0 (growth) that root is the large one, and for
        // a² = 0 it is the exact 0: the textbook form then.
        if self.letters.is_some() && is_positive(self.asm, b) && !self.q.a2.is_zero() {
            return ClosedForm {
                general,
                particular: Some(with_slow_root()),
                constants: Some((k1, k2)),
                rewrite: None,
            };
        }
        // The textbook form, built only for numbers: in letters the particular
        // solution is always the stable one above.
        let textbook = self.terms(Expr::add(vec![
            Expr::times(k1.clone(), e1.clone()),
            Expr::times(k2.clone(), e2),
        ]));
        let rewrite = |reason, particular: Expr| ClosedForm {
            general: general.clone(),
            particular: Some(particular),
            constants: Some((k1.clone(), k2.clone())),
            rewrite: Some(Rewrite {
                reason,
                textbook: textbook.clone(),
            }),
        };
        if let (Some(g), Some(bv), Some(s2v)) = (value(gamma), value(b), value(&s2)) {
            if bv != 0.0 {
                let ratio = g / bv.abs();
                if ratio < NEAR_CRITICAL {
                    // Near critical damping: cosh/sinh, whose sinh(γt)/γ
                    // tends to t without cancellation.
                    let decay = self.decay();
                    let gt = self.simp_term(&Expr::times(gamma.clone(), t()));
                    let inner = Expr::add(vec![
                        Expr::times(x0.clone(), Expr::call(Func::Cosh, gt.clone())),
                        Expr::times(
                            self.tidy(&Expr::div(self.lift(&x0, &v0), gamma.clone())),
                            Expr::call(Func::Sinh, gt),
                        ),
                    ]);
                    return rewrite(
                        RewriteReason::NearCritical { ratio },
                        scale_by(&decay, self.terms(inner)),
                    );
                }
                let slow = s2v.abs() / bv.abs();
                // A rational slow root is a number and evaluates exactly;
                // only −b + (an irrational γ) cancels.
                if slow < SLOW_ROOT && !matches!(s2, Expr::Num(_)) && value(&self.q.a2) != Some(0.0)
                {
                    return rewrite(RewriteReason::SlowRoot { ratio: slow }, with_slow_root());
                }
            }
        }
        ClosedForm {
            general,
            particular: Some(textbook),
            constants: Some((k1, k2)),
            rewrite: None,
        }
    }

    /// x = R e^{−bt} cos(αt − θ) with R = √(C1² + C2²), θ = tan⁻¹(C2/C1)
    /// (shifted by π when C1 < 0). With v0 = 0 this is the section's
    /// x0 (a/α) e^{−bt} cos(αt − θ), θ = tan⁻¹(b/α) (8.5.48, 8.5.50). `None`
    /// when it says nothing new (released from rest without damping: already
    /// x0 cos(at)) or when the sign of C1 is unknown (θ depends on it).
    pub(super) fn amplitude_phase(
        &self,
        alpha: &Expr,
        constants: Option<&(Expr, Expr)>,
    ) -> Option<AmplitudePhase> {
        let (a, b) = constants?;
        if b.is_zero() {
            return None;
        }
        let from_rest = self.v0.is_some_and(Expr::is_zero);
        let amplitude = self.tidy(&Expr::sqrt(Expr::plus(
            Expr::pow(a.clone(), Expr::int(2)),
            Expr::pow(b.clone(), Expr::int(2)),
        )));
        let theta = match value(a) {
            Some(v) if v < 0.0 => self.tidy(&Expr::plus(
                Expr::call(Func::Atan, Expr::div(b.clone(), a.clone())),
                Expr::pi(),
            )),
            Some(0.0) => {
                let sign = value(b).map(|v| if v < 0.0 { -1 } else { 1 }).unwrap_or(1);
                self.tidy(&Expr::times(Expr::frac(sign, 2), Expr::pi()))
            }
            Some(_) if from_rest => self.atan_of(Expr::div(self.q.b.clone(), alpha.clone())),
            Some(_) => self.atan_of(Expr::div(b.clone(), a.clone())),
            None => return None,
        };
        let phase = Expr::call(
            Func::Cos,
            Expr::add(vec![
                self.simp_term(&Expr::times(alpha.clone(), t())),
                self.negated(&theta),
            ]),
        );
        let mut factors = Vec::with_capacity(3);
        if !amplitude.is_one() {
            factors.push(amplitude.clone());
        }
        if !self.q.b.is_zero() {
            factors.push(self.decay());
        }
        factors.push(phase);
        Some(AmplitudePhase {
            amplitude,
            theta,
            from_rest: from_rest && value(a).is_some_and(|v| v > 0.0),
            form: Expr::mul(factors),
        })
    }

    /// The regimes of symbolic coefficients, each with its condition in the
    /// equation's letters (c² against 4mk with common factors cancelled)
    /// and the motion it gives: a damping regime, or for damping of
    /// negative sign (`growing`) exponential growth and a growing
    /// oscillation. When the damping letter may be 0 (`zero_case`), c = 0
    /// is a case of its own (built by the caller), so that no two cases
    /// overlap: underdamped is then 0 < c² < 4mk.
    pub(super) fn oscillator_cases(&self, growing: bool, zero_case: bool) -> Vec<Case> {
        let (lhs, rhs) = self.q.sides.clone();
        let condition = |rel: Rel| Formula::rel(lhs.clone(), rel, rhs.clone());
        [
            (Regime::Overdamped, condition(Rel::Gt)),
            (Regime::CriticallyDamped, equality(&lhs, &rhs)),
            (
                Regime::Underdamped,
                if zero_case {
                    Formula::rel(Expr::int(0), Rel::Lt, lhs.clone()).then(Rel::Lt, rhs.clone())
                } else {
                    condition(Rel::Lt)
                },
            ),
        ]
        .into_iter()
        .map(|(regime, condition)| {
            let motion = match (growing, regime) {
                (false, _) => Motion::Damped(regime),
                (true, Regime::Underdamped) => Motion::GrowingOscillation,
                (true, _) => Motion::ExponentialGrowth,
            };
            self.case(condition, regime, motion)
        })
        .collect()
    }

    /// One case: the closed form of `regime` under `condition`.
    pub(super) fn case(&self, condition: Formula, regime: Regime, motion: Motion) -> Case {
        let frequency = self.frequency_of(regime);
        let closed = self.closed_form(regime, frequency.as_ref());
        Case {
            condition,
            regime,
            motion,
            damping_zero: false,
            general: closed.general,
            particular: closed.particular,
        }
    }
}

/// `lhs = rhs`, written `b = a` when both sides are squares of positive
/// letters (b² = a² for positive b, a).
fn equality(lhs: &Expr, rhs: &Expr) -> Formula {
    match (square_root_of(lhs), square_root_of(rhs)) {
        (Some(l), Some(r)) => Formula::eq(l, r),
        _ => Formula::eq(lhs.clone(), rhs.clone()),
    }
}

/// u when `e` is u² for a product of letters and a square number.
fn square_root_of(e: &Expr) -> Option<Expr> {
    let (coefficient, powers) = monomial(e)?;
    let root = coefficient.exact_sqrt()?;
    let mut factors = vec![Expr::Num(root)];
    for (name, exponent) in powers {
        let half = exponent.div(&Number::integer(2))?;
        if !half.is_integer() {
            return None;
        }
        factors.push(Expr::pow(Expr::sym(&name), Expr::Num(half)));
    }
    Some(crate::symbolic::simplify::simplify(&Expr::mul(factors)))
}

/// A product of a number and powers of letters, as (number, letter →
/// exponent).
fn monomial(e: &Expr) -> Option<(Number, BTreeMap<String, Number>)> {
    let mut coefficient = Number::one();
    let mut powers: BTreeMap<String, Number> = BTreeMap::new();
    let factors: Vec<&Expr> = match e {
        Expr::Mul(xs) => xs.iter().collect(),
        other => vec![other],
    };
    for f in factors {
        match f {
            Expr::Num(n) => coefficient = coefficient.mul(n),
            Expr::Sym(s) => {
                let entry = powers.entry(s.to_string()).or_insert_with(Number::zero);
                *entry = entry.add(&Number::one());
            }
            Expr::Pow(base, exponent) => match (&**base, &**exponent) {
                (Expr::Sym(s), Expr::Num(n)) => {
                    let entry = powers.entry(s.to_string()).or_insert_with(Number::zero);
                    *entry = entry.add(n);
                }
                _ => return None,
            },
            _ => return None,
        }
    }
    Some((coefficient, powers))
}

/// c² and 4mk with their common factor cancelled, when both are monomials:
/// `4·b²` against `4·a²` becomes `b²` against `a²`, with the common factor
/// 4. Otherwise as they are, with the factor 1.
pub(super) fn cancel_common(lhs: &Expr, rhs: &Expr) -> (Expr, Expr, Expr) {
    let unchanged = || (lhs.clone(), rhs.clone(), Expr::int(1));
    let (Some((cl, pl)), Some((cr, pr))) = (monomial(lhs), monomial(rhs)) else {
        return unchanged();
    };
    if !(cl.is_positive() && cr.is_positive()) {
        return unchanged();
    }
    // The common numeric factor: the smaller of the two when one divides
    // the other, so 4 and 4 cancel to 1 and 1, and 4 and 8 to 1 and 2.
    let common_number = match cr.div(&cl) {
        Some(ratio) if ratio.is_integer() => cl.clone(),
        _ => match cl.div(&cr) {
            Some(ratio) if ratio.is_integer() => cr.clone(),
            _ => Number::one(),
        },
    };
    let mut common: BTreeMap<String, Number> = BTreeMap::new();
    for (name, el) in &pl {
        if let Some(er) = pr.get(name) {
            let smaller = if el.sub(er).is_negative() { el } else { er };
            if smaller.is_positive() {
                common.insert(name.clone(), smaller.clone());
            }
        }
    }
    if common_number.is_one() && common.is_empty() {
        return unchanged();
    }
    let rebuild = |c: &Number, p: &BTreeMap<String, Number>| {
        let c = c.div(&common_number)?;
        let mut factors = vec![Expr::Num(c)];
        for (name, e) in p {
            let e = e.sub(common.get(name).unwrap_or(&Number::zero()));
            if !e.is_zero() {
                factors.push(Expr::pow(Expr::sym(name), Expr::Num(e)));
            }
        }
        Some(crate::symbolic::simplify::simplify(&Expr::mul(factors)))
    };
    let mut factor = vec![Expr::Num(common_number.clone())];
    for (name, e) in &common {
        factor.push(Expr::pow(Expr::sym(name), Expr::Num(e.clone())));
    }
    match (rebuild(&cl, &pl), rebuild(&cr, &pr)) {
        (Some(l), Some(r)) => (
            l,
            r,
            crate::symbolic::simplify::simplify(&Expr::mul(factor)),
        ),
        _ => unchanged(),
    }
}

/// √factor, exactly when the factor is a square (`√4 = 2`, `√(4m²) = 2m`).
pub(super) fn root_of_factor(factor: &Expr) -> Expr {
    square_root_of(factor).unwrap_or_else(|| Expr::sqrt(factor.clone()))
}

/// The pieces marked simplified.
fn simplified_pieces<'e>(pieces: &[(&'e Expr, bool)]) -> Vec<&'e Expr> {
    pieces
        .iter()
        .filter(|(_, simplified)| *simplified)
        .map(|(piece, _)| *piece)
        .collect()
}

/// `e / root`, or `e` itself when the root is 1 (the section's own form,
/// whose c² and 4mk share no factor): the simplifier gives the same either
/// way, and is spared the ·1⁻¹.
pub(super) fn divided_by_root(e: Expr, root: &Expr) -> Expr {
    if root.is_one() {
        e
    } else {
        Expr::div(e, root.clone())
    }
}

/// `root · e`, or `e` itself when the root is 1 (as [`divided_by_root`]).
pub(super) fn times_root(root: &Expr, e: Expr) -> Expr {
    if root.is_one() {
        e
    } else {
        Expr::times(root.clone(), e)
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

/// A term simplified: directly when [`simplified_term`] applies (the
/// closed forms' calls all have simplified arguments), else by the
/// simplifier. Debug builds check the direct route against the simplifier.
fn simplify_term(e: &Expr, asm: &Assumptions, known: &[&Expr]) -> Expr {
    match simplified_term_given(e, asm, known) {
        Some(direct) => {
            debug_assert_eq!(direct, simplify_assuming(e, asm), "{e:?}");
            direct
        }
        None => simplify_assuming(e, asm),
    }
}

/// Simplifies each term of a sum (keeping the sum's order, but for a
/// positive term moved to the front) and drops terms
/// with a zero coefficient: here a term is a constant times a basis
/// function that is finite under the case's own condition (α ≠ 0, γ ≠ 0).
fn simplify_terms(e: Expr, asm: &Assumptions, known: &[&Expr]) -> Expr {
    let zero_coefficient =
        |t: &Expr| t.is_zero() || matches!(t, Expr::Mul(xs) if xs.iter().any(Expr::is_zero));
    match e {
        Expr::Add(terms) => {
            let mut terms: Vec<Expr> = terms
                .iter()
                .map(|t| simplify_term(t, asm, known))
                .filter(|t| !zero_coefficient(t))
                .collect();
            // A positive term first, as a person writes a difference:
            // 2e^(−t) − e^(−2t), not −e^(−2t) + 2e^(−t).
            if let Some(i) = terms
                .iter()
                .position(|t| !crate::symbolic::print::is_negative_term(t))
            {
                let first = terms.remove(i);
                terms.insert(0, first);
            }
            Expr::add(terms)
        }
        other => simplify_assuming(&other, asm),
    }
}

/// The roots −b ± √(b² − a²) of a decided regime in floating point, by the
/// cancellation-free formula q = −(2b + sign(b)√(4b² − 4a²))/2, roots q and
/// a²/q; ordered s1 ≤ s2 (real) or with negative imaginary part first.
/// The decided regime wins over the sign of the discriminant in f64
/// (which rounding may flip at the boundary): a critically damped system
/// has exactly one double root −b.
pub fn numeric_roots(regime: Regime, b: f64, a2: f64) -> [Complex64; 2] {
    if regime == Regime::CriticallyDamped {
        let r = Complex64::new(-b, 0.0);
        return [r, r];
    }
    let disc = match regime {
        Regime::Overdamped => (b * b - a2).max(0.0),
        _ => (b * b - a2).min(-0.0),
    };
    // √|b² − a²|, scaled by the larger of |b| and √|a²| where b² overflows
    // (b > 1.3e154): `x'' + 1e155x' + x = 0` has the roots −1e155 and
    // −1e−155, not ∞ and 0. Elsewhere b² − a² as it is, to the last bit.
    let root_of_disc = if disc.is_finite() {
        disc.abs().sqrt()
    } else {
        let s = b.abs().max(a2.abs().sqrt());
        ((b / s) * (b / s) - (a2 / s) / s).abs().sqrt() * s
    };
    if disc >= 0.0 {
        let sign = if b >= 0.0 { 1.0 } else { -1.0 };
        let q = -(b + sign * root_of_disc);
        let (r1, r2) = if q == 0.0 { (0.0, 0.0) } else { (q, a2 / q) };
        let (s1, s2) = if r1 <= r2 { (r1, r2) } else { (r2, r1) };
        [Complex64::new(s1, 0.0), Complex64::new(s2, 0.0)]
    } else {
        let im = root_of_disc;
        [Complex64::new(-b, -im), Complex64::new(-b, im)]
    }
}
