//! Diagnosing common mistakes: each is the wrong solution it produces; an
//! answer that agrees with one of them gets that [`Mistake`].
//!
//! The regime is the reference's, decided exactly (by `solve`, or from a
//! draw's letters); every number here is computed from m, c, k, x(0) and
//! x'(0) in floating point. The two mistakes that amount to solving another
//! initial value problem (m not divided out, x'(0) ignored) are evaluated by
//! [`free_motion`], one formula that is continuous across the regimes, so no
//! regime is decided again in floating point. (Until 2026-12-21 those two
//! were solved exactly, the first time an answer met them: ~0.16M
//! instructions a draw, a quarter of what a class with per-student variants
//! spent beyond one without.)

use super::feedback::{Mistake, Secret};
use crate::ode::Regime;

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

/// The solution of m x'' + c x' + k x = 0 with x(0) = `x0`, x'(0) = `v0`:
/// x(t) = e^(−bt)·(x0·C(t) + (v0 + b·x0)·S(t)), with 2b = c/m, a² = k/m,
/// d = b² − a², and C = cos(√−d·t), S = sin(√−d·t)/√−d for d < 0, C = 1,
/// S = t for d = 0, C = cosh(√d·t), S = sinh(√d·t)/√d for d > 0. S is taken
/// through its series where √|d|·t is small, so the formula is continuous
/// (and accurate) across critical damping; it needs no regime. The
/// exponentials are combined before they are evaluated, so an overdamped
/// motion never forms e^(bt)·e^(−bt). NaN where m is not a positive finite
/// number.
pub fn free_motion(m: f64, c: f64, k: f64, x0: f64, v0: f64) -> impl Fn(f64) -> f64 {
    let usable = m.is_finite() && m > 0.0 && c.is_finite() && k.is_finite();
    let b = c / (2.0 * m);
    let d = b * b - k / m;
    let lift = v0 + b * x0;
    let w = d.abs().sqrt();
    move |t: f64| {
        if !usable {
            return f64::NAN;
        }
        let wt = w * t;
        if wt.abs() < 1e-4 {
            // cos/cosh and sin/sinh through three terms of their series:
            // the next ones are below 1e-20 relative.
            let s = d * t * t;
            let (cc, ss) = (
                1.0 + s / 2.0 + s * s / 24.0,
                t * (1.0 + s / 6.0 + s * s / 120.0),
            );
            return (-b * t).exp() * (x0 * cc + lift * ss);
        }
        if d < 0.0 {
            (-b * t).exp() * (x0 * wt.cos() + lift * wt.sin() / w)
        } else {
            let (fast, slow) = ((-(b + w) * t).exp(), ((w - b) * t).exp());
            x0 * (slow + fast) / 2.0 + lift * (slow - fast) / (2.0 * w)
        }
    }
}

/// The wrong solutions for a reference of `regime` (decided exactly) with
/// coefficients m, c, k and initial values `x0`, `v0`. Only mistakes whose
/// wrong solution differs from the right one are listed (with no damping,
/// "damping ignored" is no mistake).
pub fn mistakes(regime: Regime, [m, c, k]: [f64; 3], x0: f64, v0: f64) -> Vec<WrongSolution> {
    let mut out = Vec::new();
    if ![m, c, k, x0, v0].iter().all(|v| v.is_finite()) || m <= 0.0 {
        return out;
    }
    let b = c / (2.0 * m);
    let a2 = k / m;
    let a = a2.abs().sqrt();
    let lift = v0 + b * x0;
    // α = √(a² − b²), for an oscillating regime.
    let alpha = match regime {
        Regime::Underdamped => Some((a2 - b * b).max(0.0).sqrt()).filter(|w| *w > 0.0),
        Regime::Undamped => Some(a),
        _ => None,
    };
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
    if v0 != 0.0 {
        out.push(wrong(
            Mistake::VelocityIgnored { v0 },
            free_motion(m, c, k, x0, 0.0),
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
            // s1 = −b − γ, s2 = −b + γ (as `solve` orders them), the slow
            // root as −a²/(b + γ), without cancellation; C1 and C2 from
            // x0 = C1 + C2, v0 = C1·s1 + C2·s2.
            let gamma = (b * b - a2).max(0.0).sqrt();
            if gamma > 0.0 {
                let s1 = -b - gamma;
                let s2 = if b + gamma != 0.0 {
                    -a2 / (b + gamma)
                } else {
                    -b + gamma
                };
                let k1 = (x0 * s2 - v0) / (2.0 * gamma);
                let k2 = (v0 - x0 * s1) / (2.0 * gamma);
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
    if (m - 1.0).abs() > 1e-12 {
        out.push(wrong(
            Mistake::MassIgnored { m },
            free_motion(1.0, c, k, x0, v0),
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ode::model::value;
    use crate::symbolic::compile::Program;
    use crate::symbolic::Expr;

    /// Exact rationals: numerator over denominator.
    fn q(n: i64, d: i64) -> Expr {
        Expr::div(Expr::int(n), Expr::int(d))
    }

    /// Problems of every regime, in integers and in fractions: undamped,
    /// under, critical, over, k = 0, a slow and a stiff one, and two a
    /// hair's breadth either side of critical (c² − 4mk = ±1 against 4·10⁸).
    fn problems() -> Vec<[(i64, i64); 5]> {
        vec![
            [(1, 1), (0, 1), (4, 1), (1, 1), (0, 1)],
            [(2, 1), (3, 1), (50, 1), (3, 2), (-1, 1)],
            [(1, 1), (4, 1), (4, 1), (2, 1), (1, 1)],
            [(2, 1), (12, 1), (18, 1), (4, 1), (0, 1)],
            [(1, 1), (5, 1), (6, 1), (1, 1), (-3, 1)],
            [(3, 1), (7, 2), (0, 1), (1, 1), (2, 1)],
            [(1, 2), (1, 10), (1, 1), (-2, 1), (5, 1)],
            [(1, 1), (1000, 1), (1, 1), (1, 1), (1, 1)],
            [(1, 1), (20000, 1), (100_000_000, 1), (1, 1), (0, 1)],
            [(4, 1), (40001, 1), (100_000_000, 1), (1, 1), (-7, 1)],
            [(4, 1), (39999, 1), (100_000_000, 1), (1, 1), (-7, 1)],
        ]
    }

    /// `free_motion` agrees with the exact solution of the same problem
    /// (solved by `solve`, compiled) at every time over several periods, in
    /// every regime and on both sides of critical damping.
    #[test]
    fn free_motion_is_the_exact_solution() {
        for p in problems() {
            let [m, c, k, x0, v0] = p.map(|(n, d)| q(n, d));
            let exact = crate::ode::solve_form(m, c, k, x0, v0).expect("solves");
            let program = Program::compile(exact.particular.as_ref().unwrap(), &["t"]).unwrap();
            let [m, c, k, x0, v0] = p.map(|(n, d)| n as f64 / d as f64);
            let numeric = free_motion(m, c, k, x0, v0);
            let size = x0.abs() + v0.abs();
            for i in 0..=400 {
                let t = i as f64 * 0.05 / (1.0 + (k / m).sqrt() + c / m).sqrt();
                let (want, got) = (program.eval(&[t]), numeric(t));
                assert!(
                    (want - got).abs() <= 1e-9 * size,
                    "{p:?} at t = {t}: exact {want}, numeric {got}"
                );
            }
        }
    }

    /// The numbers each mistake carries are the exact solution's: the
    /// overdamped roots and constants in `solve`'s order, α, a and b.
    #[test]
    fn mistakes_carry_the_solutions_numbers() {
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
        for p in problems() {
            let [m, c, k, x0, v0] = p.map(|(n, d)| q(n, d));
            let exact = crate::ode::solve_form(m, c, k, x0, v0).expect("solves");
            let [mf, cf, kf, x0f, v0f] = p.map(|(n, d)| n as f64 / d as f64);
            let list = mistakes(exact.regime.unwrap(), [mf, cf, kf], x0f, v0f);
            let b = value(&exact.q.b).unwrap();
            for wrong in &list {
                match &wrong.mistake {
                    Mistake::CoefficientsSwapped { c1, s1, c2, s2 } => {
                        let [r1, r2] = exact.roots.as_ref().unwrap();
                        let (k1, k2) = exact.constants.as_ref().unwrap();
                        assert!(close(s1.0, r1.value.unwrap().re), "{p:?} s1");
                        assert!(close(s2.0, r2.value.unwrap().re), "{p:?} s2");
                        assert!(close(c1.0, value(k1).unwrap()), "{p:?} C1");
                        assert!(close(c2.0, value(k2).unwrap()), "{p:?} C2");
                    }
                    Mistake::DampingIgnored { decay, damped, .. } => {
                        assert!(close(decay.0, b), "{p:?} b");
                        if let Some(alpha) = damped {
                            let right = value(exact.frequency.as_ref().unwrap()).unwrap();
                            assert!(close(alpha.0, right), "{p:?} α");
                        }
                    }
                    Mistake::FullRateExponent { right, .. } => assert!(close(right.0, b)),
                    _ => {}
                }
                // A wrong solution is another motion, not the right one.
                let right = Program::compile(exact.particular.as_ref().unwrap(), &["t"]).unwrap();
                let scale = 1.0 + b.abs() + (kf / mf).sqrt();
                let differs = (1..50).any(|i| {
                    let t = i as f64 * 0.1 / scale;
                    ((wrong.formula)(t) - right.eval(&[t])).abs() > 1e-6 * (x0f.abs() + v0f.abs())
                });
                assert!(differs, "{p:?}: {:?} is the right solution", wrong.mistake);
            }
            let kinds: Vec<&str> = list.iter().map(|w| w.mistake.kind()).collect();
            assert_eq!(kinds.contains(&"velocity_ignored"), v0f != 0.0, "{p:?}");
            assert_eq!(kinds.contains(&"mass_ignored"), mf != 1.0, "{p:?}");
            assert_eq!(
                kinds.contains(&"damping_ignored"),
                cf != 0.0 && kf != 0.0,
                "{p:?}"
            );
        }
    }

    /// The mistaken problems solved numerically are the exact solutions of
    /// those problems: x'(0) dropped, and m not divided out.
    #[test]
    fn the_mistaken_problems_are_solved_as_solve_would() {
        for p in problems() {
            let [m, c, k, x0, v0] = p.map(|(n, d)| q(n, d));
            let exact = crate::ode::solve_form(m.clone(), c.clone(), k.clone(), x0.clone(), v0)
                .expect("solves");
            let [mf, cf, kf, x0f, v0f] = p.map(|(n, d)| n as f64 / d as f64);
            let list = mistakes(exact.regime.unwrap(), [mf, cf, kf], x0f, v0f);
            let [_, _, _, _, v0e] = p.map(|(n, d)| q(n, d));
            let cases = [
                ("velocity_ignored", m.clone(), x0.clone(), Expr::int(0)),
                ("mass_ignored", Expr::int(1), x0.clone(), v0e),
            ];
            for (kind, mm, xx, vv) in cases {
                let Some(wrong) = list.iter().find(|w| w.mistake.kind() == kind) else {
                    continue;
                };
                let solved =
                    crate::ode::solve_form(mm, c.clone(), k.clone(), xx, vv).expect("solves");
                let program =
                    Program::compile(solved.particular.as_ref().unwrap(), &["t"]).unwrap();
                let scale = 1.0 + (cf / mf).abs() + (kf / mf).abs().sqrt();
                for i in 0..100 {
                    let t = i as f64 * 0.1 / scale;
                    let (want, got) = (program.eval(&[t]), (wrong.formula)(t));
                    assert!(
                        (want - got).abs() <= 1e-9 * (x0f.abs() + v0f.abs()).max(want.abs()),
                        "{p:?} {kind} at {t}: {want} against {got}"
                    );
                }
            }
        }
    }
}
