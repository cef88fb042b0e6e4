//! Solving m x'' + c x' + k x = 0 in the section's notation: divided by m
//! it is x'' + 2b x' + a² x = 0 (8.5.30) with b = c/(2m) and a² = k/m. This
//! module reads the coefficients, computes the derivation's quantities
//! once ([`Quantities`]), decides the regime and the kind of motion, and
//! assembles the [`Solution`]; the closed forms are built in
//! `closed_form.rs` (which explains their accuracy) and the steps in
//! `steps.rs`.

use super::closed_form::{cancel_common, Parts};
use super::linear::{linear_form, LinearForm};
use super::model::{tidy_assuming, value, Motion, Note, Quantities, Rewrite, RewriteReason};
use super::regime::{decide, Decision, Regime};
use super::OdeError;
use crate::symbolic::budget::{gate, ANSWER_LIMITS};
use crate::symbolic::simplify::{simplify, Assumptions};
use crate::symbolic::Expr;
use crate::syntax::Equation;
use std::cmp::Ordering;

pub use super::closed_form::ClosedForm;
pub use super::model::{Case, Root, Solution, SolveOptions};

/// Solves `equation` (as read) with `options`.
pub fn solve(equation: &Equation, options: &SolveOptions) -> Result<Solution, OdeError> {
    // Substituted values are simplified into the equation as shown, so that
    // `x'' = -(g/l)*sin(x)` with l = 1 reads `x'' = −9.8·sin(x)`, not `…/1`.
    // Each term is simplified on its own, so the equation keeps the order
    // it was typed in (`m*x'' + c*x' + k*x` with values stays x'', x', x).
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
    let substituted = |e: &Expr| {
        if options.params.is_empty() {
            return e.clone();
        }
        match e.substitute(&options.params) {
            Expr::Add(terms) => {
                let terms: Vec<Expr> = terms
                    .iter()
                    .map(simplify)
                    .filter(|t| !t.is_zero())
                    .collect();
                Expr::add(terms)
            }
            other => simplify(&other),
        }
    };
    let equation = Equation {
        lhs: substituted(&equation.lhs),
        rhs: substituted(&equation.rhs),
        dependent: equation.dependent.clone(),
    };
    let form = linear_form(&equation)?;
    check_defined(&form)?;
    // The letters of the equation are physical constants (m, c, k, g, l,
    // L, R, C): they are taken as positive, which lets `0·g/l` vanish and
    // `√(m²)` be m. Initial values may have any sign.
    let mut letters = form.m.symbols();
    letters.extend(form.c.symbols());
    letters.extend(form.k.symbols());
    let asm = Assumptions::positive(letters);
    let tidy = |e: &Expr| tidy_assuming(e, &asm);
    let initial = |given: &Option<Expr>, which: &str| -> Result<Option<Expr>, OdeError> {
        let Some(e) = given else { return Ok(None) };
        let mut names = e.symbols();
        e.visit(&mut |node| {
            if let Expr::Deriv(name, _) = node {
                names.insert(name.clone());
            }
        });
        if let Some(name) = names.into_iter().find(|n| n == "t" || *n == form.dependent) {
            return Err(OdeError::InitialValueNotConstant {
                which: which.to_string(),
                value: crate::symbolic::print::ascii(e),
                name,
                dependent: form.dependent.clone(),
            });
        }
        let e = tidy(&e.substitute(&options.params));
        if e.is_constant() && value(&e).is_none() {
            return Err(OdeError::InvalidInitialValue {
                which: which.to_string(),
                value: crate::symbolic::print::ascii(&e),
            });
        }
        Ok(Some(e))
    };
    let x0 = initial(&options.x0, "x(0)")?;
    let v0 = initial(&options.v0, "x'(0)")?;
    let q = quantities(&form, &asm);

    let b_value = value(&q.b);
    let a2_value = value(&q.a2);
    // b = 0 is undamped motion only with a restoring force (a² > 0); with
    // a² ≤ 0 the roots are real and the discriminant decides as usual.
    let undamped = q.b.is_zero() && !matches!(a2_value, Some(v) if v <= 0.0);
    let decision = if undamped {
        Decision::Exact(Ordering::Less)
    } else {
        decide(&q.discriminant, &q.b_squared, &q.a2)
    };
    let regime = decision.sign().map(|sign| regime_of(sign, undamped));
    let motion = regime.map(|r| motion_of(r, b_value, a2_value));
    let oscillator = !matches!(motion, Some(m) if m.regime().is_none());

    let mut notes = Vec::new();
    if !form.linearised.is_empty() {
        notes.push(Note::Linearised);
    }
    match &decision {
        Decision::NearBoundary { value, exact } => notes.push(Note::NearCritical {
            discriminant: *value,
            tolerance: super::regime::BOUNDARY_TOLERANCE,
            exact: exact.and_then(|s| (s != Ordering::Equal).then(|| regime_of(s, false))),
        }),
        Decision::FloatingPoint { value, .. } => notes.push(Note::FloatingPoint {
            discriminant: *value,
        }),
        _ => {}
    }
    if let Some(m) = motion.filter(|m| m.regime().is_none()) {
        notes.push(Note::NotAnOscillator(m));
    }

    let letters =
        matches!(decision, Decision::Depends).then(|| letter_frequencies(&form, &q, &asm));
    let parts = Parts {
        q: &q,
        form: &form,
        x0: x0.as_ref(),
        v0: v0.as_ref(),
        asm: &asm,
        letters,
        shared: Default::default(),
    };
    let mut solution = Solution {
        equation,
        form: form.clone(),
        q: q.clone(),
        decision: decision.clone(),
        regime,
        motion,
        roots: None,
        frequency: None,
        cases: Vec::new(),
        general: Expr::int(0),
        particular: None,
        rewrite: None,
        constants: None,
        amplitude_phase: None,
        oscillator,
        notes,
        warnings: Vec::new(),
        x0: x0.clone(),
        v0: v0.clone(),
    };
    let Some(r) = regime else {
        solution.cases = parts.cases();
        solution.general = solution
            .cases
            .first()
            .map(|c| c.general.clone())
            .unwrap_or_else(|| Expr::int(0));
        return Ok(solution);
    };
    let frequency = match r {
        Regime::CriticallyDamped => None,
        Regime::Overdamped => Some(parts.frequency(false)),
        Regime::Underdamped | Regime::Undamped => Some(parts.frequency(true)),
    };
    let roots = parts.roots(r, frequency.as_ref());
    let mut closed = parts.closed_form(r, frequency.as_ref());
    // Decimal input within the tolerance of critical damping is called
    // critically damped, and the steps derive the critical form
    // e^{−bt}(x0 + (v0 + bx0)t); that form is only an approximation of the
    // equation as typed (off by ~|b² − a²|·t², measured 1e-10 for
    // c = 14.14213562, m = 5, k = 10). The printed solution keeps the exact,
    // tiny b² − a² of the numbers: its cosh/sinh (or cos/sin) form is
    // accurate to ~1e-12, and the rewrite says so.
    if let Decision::NearBoundary {
        exact: Some(sign @ (Ordering::Less | Ordering::Greater)),
        ..
    } = decision
    {
        let typed = regime_of(sign, false);
        let w = parts.frequency(typed != Regime::Overdamped);
        let as_typed = parts.closed_form(typed, Some(&w)).particular;
        if let (Some(exact), Some(textbook)) = (as_typed, closed.particular.take()) {
            closed.particular = Some(exact);
            closed.rewrite = Some(Rewrite {
                reason: RewriteReason::AsTyped { exact: typed },
                textbook,
            });
        }
    }
    if matches!(r, Regime::Underdamped | Regime::Undamped) {
        if let Some(alpha) = &frequency {
            solution.amplitude_phase = parts.amplitude_phase(alpha, closed.constants.as_ref());
        }
    }
    // An independent cross-check: the roots are the eigenvalues of the
    // companion matrix [[0, 1], [−a², −2b]] (computed by nalgebra).
    if let (Some(bv), Some(av)) = (b_value, a2_value) {
        if let (Some(z1), Some(z2)) = (roots[0].value, roots[1].value) {
            let d = super::companion::disagreement(2.0 * bv, av, &[z1, z2]);
            if d > super::companion::tolerance(2.0 * bv, av) {
                solution
                    .notes
                    .push(Note::CompanionDisagrees { relative: d });
            }
        }
    }
    solution.roots = Some(roots);
    solution.frequency = frequency;
    solution.general = closed.general;
    solution.particular = closed.particular;
    solution.rewrite = closed.rewrite;
    solution.constants = closed.constants;
    Ok(solution)
}

/// Coefficients that are numbers must be finite real numbers: `(0/0)x''`,
/// `(1/0)x''`, `ln(0)x`, `sqrt(-1)x'` and the slope of `abs(x)` at 0 are
/// refused, not solved.
fn check_defined(form: &LinearForm) -> Result<(), OdeError> {
    for (letter, coefficient, of) in [
        ("m", &form.m, "x''"),
        ("c", &form.c, "x'"),
        ("k", &form.k, "x"),
    ] {
        if coefficient.is_constant() && value(coefficient).is_none() {
            return Err(OdeError::UndefinedCoefficient {
                letter: letter.to_string(),
                of: of.replace('x', &form.dependent),
                term: crate::symbolic::print::ascii(coefficient),
            });
        }
    }
    Ok(())
}

/// The derivation's quantities, each computed once.
fn quantities(form: &LinearForm, asm: &Assumptions) -> Quantities {
    let tidy = |e: &Expr| tidy_assuming(e, asm);
    let c_squared = tidy(&Expr::pow(form.c.clone(), Expr::int(2)));
    let four_mk = tidy(&Expr::mul(vec![
        Expr::int(4),
        form.m.clone(),
        form.k.clone(),
    ]));
    let (lhs, rhs, common) = cancel_common(&c_squared, &four_mk);
    let two_b = tidy(&Expr::div(form.c.clone(), form.m.clone()));
    let b = tidy(&Expr::div(
        form.c.clone(),
        Expr::times(Expr::int(2), form.m.clone()),
    ));
    let b_squared = tidy(&Expr::pow(b.clone(), Expr::int(2)));
    let a2 = tidy(&Expr::div(form.k.clone(), form.m.clone()));
    let discriminant = tidy(&Expr::minus(b_squared.clone(), a2.clone()));
    Quantities {
        c_squared,
        four_mk,
        sides: (lhs, rhs),
        common,
        two_b,
        b,
        b_squared,
        a2,
        discriminant,
    }
}

/// γ = √(c² − 4mk)/(2m) and α = √(4mk − c²)/(2m), in the equation's
/// letters, with the common factor of c² and 4mk taken out of the root
/// (√(b² − a²) for the section's own x'' + 2bx' + a²x, not √(4b² − 4a²)/2).
fn letter_frequencies(
    form: &LinearForm,
    q: &Quantities,
    asm: &Assumptions,
) -> super::closed_form::Letters {
    let (lhs, rhs) = q.sides.clone();
    let root = super::closed_form::root_of_factor(&q.common);
    let two_m = tidy_assuming(&Expr::times(Expr::int(2), form.m.clone()), asm);
    // The radicand keeps the order c² − 4mk (the simplifier's canonical
    // order would print −4·k·m + c²).
    let over = |radicand: Expr| {
        crate::symbolic::simplify::simplify_with_reason(
            &Expr::div(
                super::closed_form::times_root(&root, Expr::sqrt(radicand)),
                two_m.clone(),
            ),
            asm,
        )
    };
    let (gamma, gamma_stop) = over(Expr::minus(lhs.clone(), rhs.clone()));
    let (alpha, alpha_stop) = over(Expr::minus(rhs, lhs));
    let saturated = crate::symbolic::simplify::StopReason::Saturated;
    // As `tidy_checked` decides it: saturated, and without decimals.
    let simplified = gamma_stop == saturated
        && alpha_stop == saturated
        && !super::regime::has_decimal(&gamma)
        && !super::regime::has_decimal(&alpha);
    super::closed_form::Letters {
        gamma,
        alpha,
        simplified,
    }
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

/// What the motion is, from the roots' form and the signs of b and a².
/// Symbolic coefficients are positive letters, so they give an oscillator.
fn motion_of(regime: Regime, b: Option<f64>, a2: Option<f64>) -> Motion {
    match (b, a2) {
        (Some(b), Some(a2)) if a2 > 0.0 && b < 0.0 => match regime {
            Regime::Underdamped | Regime::Undamped => Motion::GrowingOscillation,
            _ => Motion::ExponentialGrowth,
        },
        (_, Some(a2)) if a2 < 0.0 => Motion::Divergence,
        (Some(b), Some(0.0)) => {
            if b > 0.0 {
                Motion::ComesToRest
            } else if b == 0.0 {
                Motion::Uniform
            } else {
                Motion::ExponentialGrowth
            }
        }
        _ => Motion::Damped(regime),
    }
}

/// Whether a solution's numbers came from decimal input (shown with ≈).
pub fn is_inexact(solution: &Solution) -> bool {
    solution.is_inexact()
}
