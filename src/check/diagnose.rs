//! Diagnosing common mistakes: each is the wrong solution it produces; an
//! answer that agrees with one of them gets that [`Mistake`].
//!
//! Every number here is read from the reference [`Solution`] (its b, a², α,
//! roots, constants and regime, decided exactly by `solve`), and the two
//! mistakes that amount to solving another initial value problem (m not
//! divided out, x'(0) ignored) are solved exactly by `solve` too, so no
//! regime is decided again in floating point.

use super::feedback::{Mistake, Secret};
use crate::ode::model::value;
use crate::ode::{Regime, Solution};
use crate::symbolic::compile::Program;
use crate::symbolic::Expr;

/// A wrong solution a typical mistake produces.
pub struct WrongSolution {
    /// The mistake.
    pub mistake: Mistake,
    /// The wrong solution x(t).
    pub formula: Box<dyn Fn(f64) -> f64 + Send + Sync>,
}

fn wrong(mistake: Mistake, formula: impl Fn(f64) -> f64 + Send + Sync + 'static) -> WrongSolution {
    WrongSolution {
        mistake,
        formula: Box::new(formula),
    }
}

/// The particular solution of m x'' + c x' + k x = 0 with these initial
/// values, compiled, when it is defined and has no symbols left.
fn solved(m: Expr, c: Expr, k: Expr, x0: &Expr, v0: &Expr) -> Option<Program> {
    let s = crate::ode::solve_form(m, c, k, x0.clone(), v0.clone()).ok()?;
    let p = s.particular?;
    Program::compile(&p, &["t"]).ok()
}

/// The wrong solution of another initial value problem (see [`solved`]), solved
/// the first time an answer is compared with it. Most references meet no wrong
/// answer that gets this far down the list, and an exact solve costs more than
/// the rest of the list together. Where the problem has no solution the formula
/// is NaN everywhere, which no answer agrees with, as if it were not listed.
fn wrong_solved(mistake: Mistake, [m, c, k, x0, v0]: [Expr; 5]) -> WrongSolution {
    let program = std::sync::OnceLock::new();
    wrong(mistake, move |t| {
        program
            .get_or_init(|| solved(m.clone(), c.clone(), k.clone(), &x0, &v0))
            .as_ref()
            .map_or(f64::NAN, |p: &Program| p.eval(&[t]))
    })
}

/// The wrong solutions for the reference `solution` (numeric coefficients,
/// both initial values, a decided regime). Only mistakes whose wrong
/// solution differs from the right one are listed (with no damping,
/// "damping ignored" is no mistake).
pub fn mistakes(solution: &Solution, x0: f64, v0: f64) -> Vec<WrongSolution> {
    let mut out = Vec::new();
    let (Some(regime), Some(b), Some(a2)) =
        (solution.regime, value(&solution.q.b), value(&solution.q.a2))
    else {
        return out;
    };
    let a = a2.abs().sqrt();
    let lift = v0 + b * x0;
    let alpha = solution
        .frequency
        .as_ref()
        .and_then(value)
        .filter(|_| matches!(regime, Regime::Underdamped | Regime::Undamped));
    if b != 0.0 && a2 > 0.0 {
        out.push(wrong(
            Mistake::DampingIgnored {
                natural: Secret(a),
                decay: Secret(b),
                regime,
                damped: alpha.map(Secret),
            },
            move |t| x0 * (a * t).cos() + v0 / a * (a * t).sin(),
        ));
    }
    let form = &solution.form;
    let (Some(x0_exact), Some(v0_exact)) = (&solution.x0, &solution.v0) else {
        return out;
    };
    if v0 != 0.0 {
        out.push(wrong_solved(
            Mistake::VelocityIgnored { v0 },
            [
                form.m.clone(),
                form.c.clone(),
                form.k.clone(),
                x0_exact.clone(),
                Expr::int(0),
            ],
        ));
    }
    match regime {
        Regime::Underdamped | Regime::Undamped => {
            let omega = alpha.unwrap_or(a);
            let c2 = lift / omega;
            if b != 0.0 {
                let natural_c2 = lift / a;
                out.push(wrong(
                    Mistake::NaturalFrequency {
                        used: Secret(a),
                        right: Secret(omega),
                    },
                    move |t| (-b * t).exp() * (x0 * (a * t).cos() + natural_c2 * (a * t).sin()),
                ));
                out.push(wrong(
                    Mistake::FullRateExponent {
                        right: Secret(b),
                        regime,
                    },
                    move |t| {
                        (-2.0 * b * t).exp() * (x0 * (omega * t).cos() + c2 * (omega * t).sin())
                    },
                ));
            }
            if c2 != 0.0 {
                out.push(wrong(Mistake::PhaseSign { c2: Secret(c2) }, move |t| {
                    (-b * t).exp() * (x0 * (omega * t).cos() - c2 * (omega * t).sin())
                }));
                out.push(wrong(
                    Mistake::SineMissing { v0, c2: Secret(c2) },
                    move |t| (-b * t).exp() * x0 * (omega * t).cos(),
                ));
            }
        }
        Regime::CriticallyDamped => {
            // Two ways to make it: only the exponent doubled, or c/m used
            // for b throughout (which also doubles the t coefficient).
            out.push(wrong(
                Mistake::FullRateExponent {
                    right: Secret(b),
                    regime,
                },
                move |t| (-2.0 * b * t).exp() * (x0 + lift * t),
            ));
            let doubled_lift = v0 + 2.0 * b * x0;
            out.push(wrong(
                Mistake::FullRateExponent {
                    right: Secret(b),
                    regime,
                },
                move |t| (-2.0 * b * t).exp() * (x0 + doubled_lift * t),
            ));
        }
        Regime::Overdamped => {
            let roots = solution
                .roots
                .as_ref()
                .and_then(|[r1, r2]| Some((r1.value?.re, r2.value?.re)));
            let constants = solution
                .constants
                .as_ref()
                .and_then(|(k1, k2)| Some((value(k1)?, value(k2)?)));
            if let (Some((s1, s2)), Some((k1, k2))) = (roots, constants) {
                out.push(wrong(
                    Mistake::CoefficientsSwapped {
                        c1: Secret(k1),
                        s1: Secret(s1),
                        c2: Secret(k2),
                        s2: Secret(s2),
                    },
                    move |t| k2 * (s1 * t).exp() + k1 * (s2 * t).exp(),
                ));
            }
            out.push(wrong(Mistake::CriticalFormula, move |t| {
                (-b * t).exp() * (x0 + lift * t)
            }));
        }
    }
    // "Forgot to divide by m": the solution of x'' + c x' + k x = 0.
    if let Some(m) = value(&form.m).filter(|m| m.is_finite() && *m > 0.0 && (m - 1.0).abs() > 1e-12)
    {
        out.push(wrong_solved(
            Mistake::MassIgnored { m },
            [
                Expr::int(1),
                form.c.clone(),
                form.k.clone(),
                x0_exact.clone(),
                v0_exact.clone(),
            ],
        ));
    }
    out
}

/// "Off by a constant factor": the ratio of answer to reference is the same
/// at every point where the reference is not small.
pub fn constant_factor(values: &[f64], reference: &[f64], scale: f64, tol: f64) -> Option<Mistake> {
    let ratios: Vec<f64> = values
        .iter()
        .zip(reference)
        .filter(|(_, r)| r.abs() > 0.05 * scale)
        .map(|(y, r)| y / r)
        .collect();
    let first = *ratios.first()?;
    if ratios.len() < 3 || !first.is_finite() || (first - 1.0).abs() <= tol || first.abs() <= tol {
        return None;
    }
    if ratios
        .iter()
        .all(|r| (r - first).abs() <= tol * first.abs().max(1.0))
    {
        if (first + 1.0).abs() <= tol {
            return Some(Mistake::WrongSign);
        }
        return Some(Mistake::ConstantFactor { factor: first });
    }
    None
}
