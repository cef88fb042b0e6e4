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
use crate::symbolic::formula::{Formula, Rel};
use crate::symbolic::simplify::{
    defined_everywhere, is_positive, simplify, split_coefficient, Assumptions,
};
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
    let mut form = linear_form(&equation)?;
    check_defined(&form)?;
    // The letters of the equation are physical constants (m, c, k, g, l,
    // L, R, C): they are taken as positive, which lets `0·g/l` vanish and
    // `√(m²)` be m. Initial values may have any sign. The one exception is
    // a damping coefficient that is a number times a single letter (c, 2c,
    // −c): that letter may also be 0, the section's undamped case c = 0,
    // which gets a case of its own (see [`zero_damping`]).
    let mut letters = form.m.symbols();
    letters.extend(form.c.symbols());
    letters.extend(form.k.symbols());
    let asm = Assumptions::positive(letters);
    let tidy = |e: &Expr| tidy_assuming(e, &asm);
    // The section's mass is positive. A leading coefficient provably
    // negative (`-m x'' - c x' - k x = 0`, where `linear_form` already
    // read the sides the other way round, or `(-m-1)x''`) is multiplied
    // through by −1, and a step says so; one whose sign the letters do not
    // decide (`(m-1)x''`) is refused: with it the damping's and the
    // stiffness's roles change sign.
    match sign_of(&form.m, &asm) {
        Sign::Positive => {}
        Sign::Negative => {
            form.m = tidy(&Expr::neg(form.m.clone()));
            form.c = tidy(&Expr::neg(form.c.clone()));
            form.k = tidy(&Expr::neg(form.k.clone()));
            form.linearised = form
                .linearised
                .iter()
                .map(|(term, c)| {
                    (
                        simplify(&Expr::neg(term.clone())),
                        tidy(&Expr::neg(c.clone())),
                    )
                })
                .collect();
            form.negated = true;
        }
        Sign::Zero | Sign::Unknown => return Err(unknown_sign(&form.m, "x''", &form.dependent)),
    }
    // With m > 0, b has the sign of c and a² that of k. The stiffness's
    // sign always matters; the damping's matters unless a² < 0, where the
    // roots are real and of opposite signs whatever b is.
    let c_sign = sign_of(&form.c, &asm);
    let k_sign = sign_of(&form.k, &asm);
    if k_sign == Sign::Unknown {
        return Err(unknown_sign(&form.k, "x", &form.dependent));
    }
    if c_sign == Sign::Unknown && k_sign != Sign::Negative {
        return Err(unknown_sign(&form.c, "x'", &form.dependent));
    }
    let vanishing = zero_damping(&form, &asm);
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
    // The signs of b and a²: the values' where they are numbers (as
    // decided before letters had signs), else the coefficients'.
    let b_sign = b_value.map(Sign::of_value).unwrap_or(c_sign);
    let a2_sign = a2_value.map(Sign::of_value).unwrap_or(k_sign);
    // b = 0 is undamped motion only with a restoring force (a² > 0); with
    // a² ≤ 0 the roots are real and the discriminant decides as usual.
    let undamped = q.b.is_zero() && a2_sign == Sign::Positive;
    if options.model == super::Model::Pendulum && !undamped {
        return Err(OdeError::NotAPendulum {
            equation: format!(
                "{} = {}",
                crate::symbolic::print::ascii(&equation.lhs),
                crate::symbolic::print::ascii(&equation.rhs)
            ),
            why: if q.b.is_zero() {
                "the coefficient of x is not positive, as g/l is".to_string()
            } else {
                "it has a damping term (x'), which the pendulum's equation does not".to_string()
            },
        });
    }
    let mut signed = false;
    let decision = if undamped {
        Decision::Exact(Ordering::Less)
    } else {
        match decide(&q.discriminant, &q.b_squared, &q.a2) {
            // In letters, the signs alone may decide b² − a² > 0: a² < 0
            // (real roots of opposite signs), or a² = 0 with damping that
            // cannot vanish (roots 0 and −2b).
            Decision::Depends
                if a2_sign == Sign::Negative || (a2_sign == Sign::Zero && vanishing.is_none()) =>
            {
                signed = true;
                Decision::Exact(Ordering::Greater)
            }
            other => other,
        }
    };
    let mut regime = decision.sign().map(|sign| regime_of(sign, undamped));
    // A discriminant decided without the damping letter's value
    // (x'' + 2c x' + (c² + 1) x = 0, b² − a² = −1; x'' + 2a x' + a² x = 0,
    // b² − a² = 0) leaves the damping that may vanish undecided: its letter
    // > 0 is the regime decided, its letter = 0 the case without damping
    // (undamped, or uniform motion x'' = 0), as for the plain form. With
    // a² < 0 nothing is split: the motion is divergence whatever b is.
    let split = regime.filter(|_| vanishing.is_some() && a2_sign != Sign::Negative);
    if split.is_some() {
        regime = None;
    }
    let motion = regime.map(|r| motion_of(r, b_sign, a2_sign));
    let mut oscillator = !matches!(motion, Some(m) if m.regime().is_none());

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

    let letters = (signed || matches!(decision, Decision::Depends))
        .then(|| letter_frequencies(&form, &q, &asm));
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
        params: options.params.clone(),
        model: options.model,
    };
    let Some(r) = regime else {
        let mut cases = if let Some(r) = split {
            // The roots' form holds for every value of the letter (−c ± i
            // is ±i at c = 0): they are shown, with the cases.
            solution.roots = Some(parts.roots(r, parts.frequency_of(r).as_ref()));
            let letter = vanishing.as_ref().map_or("c", |(l, _)| l.as_str());
            vec![parts.case(
                Formula::rel(Expr::sym(letter), Rel::Gt, Expr::int(0)),
                r,
                motion_of(r, b_sign, a2_sign),
            )]
        } else if a2_sign == Sign::Zero {
            // No restoring force and damping that may vanish: c > 0 has the
            // roots 0 and −2b (coming to rest, or growth for b < 0); c = 0
            // is the case below.
            let letter = vanishing.as_ref().map_or("c", |(l, _)| l.as_str());
            let motion = motion_of(Regime::Overdamped, b_sign, a2_sign);
            vec![parts.case(
                Formula::rel(Expr::sym(letter), Rel::Gt, Expr::int(0)),
                Regime::Overdamped,
                motion,
            )]
        } else {
            parts.oscillator_cases(b_sign == Sign::Negative, vanishing.is_some())
        };
        if let Some((letter, undamped_form)) = &vanishing {
            cases.push(zero_damping_case(
                undamped_form,
                letter,
                x0.as_ref(),
                v0.as_ref(),
                &asm,
            ));
        }
        oscillator = cases.iter().all(|c| c.motion.regime().is_some());
        solution.oscillator = oscillator;
        solution.cases = cases;
        solution.general = solution
            .cases
            .first()
            .map(|c| c.general.clone())
            .unwrap_or_else(|| Expr::int(0));
        return Ok(solution);
    };
    let frequency = parts.frequency_of(r);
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

/// The sign of a coefficient under the solver's assumption that letters
/// are positive.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Sign {
    Negative,
    Zero,
    Positive,
    /// Not decided by the letters' being positive (`m − 1`).
    Unknown,
}

impl Sign {
    fn of_value(v: f64) -> Sign {
        if v > 0.0 {
            Sign::Positive
        } else if v < 0.0 {
            Sign::Negative
        } else {
            Sign::Zero
        }
    }
}

/// The sign of `e`: a number's by its value, letters' when `e` or −`e` is
/// provably positive for positive letters.
fn sign_of(e: &Expr, asm: &Assumptions) -> Sign {
    if e.is_zero() {
        return Sign::Zero;
    }
    if e.is_constant() {
        return value(e).map_or(Sign::Unknown, Sign::of_value);
    }
    if is_positive(asm, e) {
        Sign::Positive
    } else if is_positive(asm, &tidy_assuming(&Expr::neg(e.clone()), asm)) {
        Sign::Negative
    } else {
        Sign::Unknown
    }
}

/// The refusal of a coefficient of unknown sign, naming its letters and
/// the flags that would decide it.
fn unknown_sign(coefficient: &Expr, of: &str, dependent: &str) -> OdeError {
    let names: Vec<String> = coefficient.symbols().into_iter().collect();
    let params: Vec<String> = names.iter().map(|n| format!("--param {n}=VALUE")).collect();
    let joined = match names.as_slice() {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    };
    OdeError::UnknownSign {
        of: of.replace('x', dependent),
        term: crate::symbolic::print::ascii(coefficient),
        names: joined,
        numbers: if names.len() == 1 {
            "a value"
        } else {
            "values"
        }
        .to_string(),
        params: params.join(" "),
    }
}

/// The letter a damping coefficient may take as 0, and the equation with
/// it 0: the coefficient is a number times one letter (or a power of it,
/// `c`, `2c`, `−c`, `c²`), the letter is not in m (whose positivity it
/// would break), and with it 0 the stiffness is defined and of known sign
/// (`x'' + c x' + c x = 0` with c = 0 is x'' = 0). Any other symbolic
/// damping is positive or negative throughout, with no case c = 0.
fn zero_damping(form: &LinearForm, asm: &Assumptions) -> Option<(String, LinearForm)> {
    if form.c.is_constant() {
        return None;
    }
    let (_, rest) = split_coefficient(&form.c);
    let letter = match &rest {
        Expr::Sym(name) => name.clone(),
        Expr::Pow(base, exponent) => match (&**base, &**exponent) {
            (Expr::Sym(name), Expr::Num(n)) if n.is_positive() => name.clone(),
            _ => return None,
        },
        _ => return None,
    };
    if form.m.contains_sym(&letter) {
        return None;
    }
    let k = tidy_assuming(&form.k.substitute_one(&letter, &Expr::int(0)), asm);
    if !defined_everywhere(asm, &k) || sign_of(&k, asm) == Sign::Unknown {
        return None;
    }
    Some((
        letter.to_string(),
        LinearForm {
            c: Expr::int(0),
            k,
            ..form.clone()
        },
    ))
}

/// The case of damping 0 (the section's c = 0): the equation without its
/// damping, solved as a decided one: undamped for a² > 0, uniform motion
/// x = C1 + C2·t for a² = 0, divergence for a² < 0.
fn zero_damping_case(
    form: &LinearForm,
    letter: &str,
    x0: Option<&Expr>,
    v0: Option<&Expr>,
    asm: &Assumptions,
) -> Case {
    let q = quantities(form, asm);
    let a2_sign = sign_of(&form.k, asm);
    let regime = match a2_sign {
        Sign::Positive => Regime::Undamped,
        Sign::Zero => Regime::CriticallyDamped,
        _ => Regime::Overdamped,
    };
    let parts = Parts {
        q: &q,
        form,
        x0,
        v0,
        asm,
        letters: None,
        shared: Default::default(),
    };
    let mut case = parts.case(
        Formula::eq(Expr::sym(letter), Expr::int(0)),
        regime,
        motion_of(regime, Sign::Zero, a2_sign),
    );
    case.damping_zero = true;
    case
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
fn motion_of(regime: Regime, b: Sign, a2: Sign) -> Motion {
    match (b, a2) {
        (Sign::Negative, Sign::Positive) => match regime {
            Regime::Underdamped | Regime::Undamped => Motion::GrowingOscillation,
            _ => Motion::ExponentialGrowth,
        },
        (_, Sign::Negative) => Motion::Divergence,
        (Sign::Positive, Sign::Zero) => Motion::ComesToRest,
        (Sign::Zero, Sign::Zero) => Motion::Uniform,
        (Sign::Negative, Sign::Zero) => Motion::ExponentialGrowth,
        _ => Motion::Damped(regime),
    }
}

/// Whether a solution's numbers came from decimal input (shown with ≈).
pub fn is_inexact(solution: &Solution) -> bool {
    solution.is_inexact()
}
