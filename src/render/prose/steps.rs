//! The derivation's steps in English, as [`Markup`], in the section's words
//! and notation, plus the display mathematics each step shows (the line of a
//! LaTeX `align*`).

use crate::ode::citation::Citation;
use crate::ode::model::{Quantity, RewriteReason};
use crate::ode::steps::{Notation, Origin, RootsShown, Step, StepKind, Whatever};
use crate::ode::Regime;
use crate::render::markup::Markup;
use crate::symbolic::formula::{Formula, Rel};
use crate::symbolic::{Expr, Func};

/// A step written out: its title, its sentence(s) and its display formula.
#[derive(Clone, Debug, PartialEq)]
pub struct Paragraph {
    /// A short title (may hold mathematics: `Case c² > 4km`).
    pub title: Markup,
    /// The step in words and inline mathematics.
    pub body: Markup,
    /// The mathematics of the step on its own.
    pub display: Formula,
}

fn t() -> Expr {
    Expr::sym("t")
}

fn d(x: &str, order: u32) -> Expr {
    Expr::Deriv(x.to_string(), order)
}

fn sym(s: &str) -> Expr {
    Expr::sym(s)
}

fn int(n: i64) -> Expr {
    Expr::int(n)
}

/// `letter = value` (or `≈`).
fn named(letter: Expr, q: &Quantity) -> Formula {
    q.after(letter)
}

/// `letter = definition = value`, the value left out when absent.
fn defined(letter: Expr, definition: Expr, q: Option<&Quantity>) -> Formula {
    let f = Formula::eq(letter, definition);
    match q {
        Some(q) => f.then(q.rel, q.value.clone()),
        None => f,
    }
}

fn equation(lhs: Expr, rhs: Expr) -> Formula {
    Formula::eq(lhs, rhs)
}

fn exp(rate: Expr) -> Expr {
    Expr::call(Func::Exp, rate)
}

/// The letters as expressions: b, a, a², α, θ.
struct Letters {
    b: Expr,
    a: Expr,
    a2: Expr,
    alpha: Expr,
    theta: Expr,
}

fn letters(n: &Notation) -> Letters {
    // The pendulum's a is √(g/l), written out as the section writes it.
    let (a, a2) = if n.pendulum {
        (Expr::sqrt(g_over_l()), g_over_l())
    } else {
        (sym(&n.a), n.a2())
    };
    Letters {
        b: sym(&n.b),
        a,
        a2,
        alpha: sym(&n.alpha),
        theta: sym(&n.theta),
    }
}

/// c/m, k/m, c/(2m) in the letters m, c, k.
fn over_m(letter: &str) -> Expr {
    Expr::div(sym(letter), sym("m"))
}

fn c_over_2m() -> Expr {
    Expr::div(sym("c"), Expr::times(int(2), sym("m")))
}

/// The end of the reduced-form sentence, the same whether the coefficients
/// are named in words or as the section's m, c, k: the notation, then
/// "so x'' + 2bx' + a²x = 0 (8.5.30) with b = … and a² = …".
fn reduced_with(
    notation: &Notation,
    reduced: &Formula,
    cites: &[Citation],
    b: &Formula,
    a2: &Formula,
) -> Markup {
    notation_mapping(notation)
        .text(", so ")
        .math(reduced.clone())
        .cites(cites)
        .text(" with ")
        .math(b.clone())
        .text(" and ")
        .math(a2.clone())
}

/// The sentence naming the notation, when it is not the section's.
fn notation_mapping(n: &Notation) -> Markup {
    if n.b == "b" && n.a == "a" {
        return Markup::new();
    }
    let l = letters(n);
    Markup::words(" (the equation uses ")
        .math(Formula::List(vec![sym("b").into(), sym("a").into()]))
        .text(" for its own coefficients, so here ")
        .expr(&l.b)
        .text(" stands for the section's b and ")
        .expr(&l.a)
        .text(" for its a)")
}

/// Writes one step.
pub fn paragraph(step: &Step) -> Paragraph {
    let cites = &step.cites;
    match &step.kind {
        StepKind::Nonlinear { equation } => {
            let eq = Formula::eq(equation.lhs.clone(), equation.rhs.clone());
            let pendulum = Formula::eq(
                d("x", 2),
                minus_g_over_l_times(Expr::call(Func::Sin, d("x", 0))),
            );
            let body = if cites.is_empty() {
                Markup::new()
                    .math(eq.clone())
                    .text(" is not linear, and has no elementary closed form")
            } else {
                Markup::new()
                    .math(eq.clone())
                    .text(" is the pendulum equation ")
                    .math(pendulum)
                    .cites(cites)
                    .text(": it is not linear, and has no elementary closed form")
            };
            Paragraph {
                title: Markup::words("The equation"),
                body,
                display: eq,
            }
        }
        StepKind::Linearise {
            dependent,
            term,
            linear,
            result,
        } => {
            let x = d(dependent, 0);
            let small = Formula::eq(
                Expr::call(Func::Sin, x.clone()),
                Formula::Sum(vec![x.clone().into(), Formula::apply("o", x.clone())]),
            );
            let mut body = Markup::words("Near ")
                .math(Formula::eq(x.clone(), int(0)))
                .text(", ");
            let (first, rest) = cites
                .split_first()
                .map_or((None, &[][..]), |(f, r)| (Some(f), r));
            if let Some(first) = first {
                body = body.math(small).cite(*first).text(": replace ");
            } else {
                body = body.text("replace ");
            }
            body = body
                .expr(term)
                .text(" by its first-order Taylor term ")
                .expr(linear)
                .text(if first.is_some() {
                    " (the small-angle approximation), giving "
                } else {
                    ", giving "
                })
                .math(equation(result.clone(), int(0)))
                .cites(rest);
            Paragraph {
                title: Markup::words("Linearise near 0"),
                body,
                display: Formula::rel(term.clone(), Rel::Approx, linear.clone())
                    .then(Rel::Implies, equation(result.clone(), int(0))),
            }
        }
        StepKind::Negate {
            dependent,
            equation,
            result,
        } => {
            let typed = Formula::eq(equation.lhs.clone(), equation.rhs.clone());
            let negated = Formula::eq(result.clone(), int(0));
            Paragraph {
                title: Markup::words("Multiply by ").math(int(-1)),
                body: Markup::words("The coefficient of ")
                    .math(d(dependent, 2))
                    .text(" in ")
                    .math(typed.clone())
                    .text(" is negative, and the section's mass is positive: multiplied by −1 the equation is ")
                    .math(negated.clone()),
                display: typed.then(Rel::Implies, negated),
            }
        }
        StepKind::Equation {
            dependent,
            lhs,
            rhs,
            origin: Origin::Pendulum,
            g_over_l: value,
            ..
        } => {
            // The pendulum's equation has g/l where a spring's has k/m: its
            // coefficients are not named m, c, k (see the Reduce step, or
            // its g/l here when the steps write no a²).
            let eq = equation(lhs.clone(), rhs.clone());
            let mut body = Markup::new()
                .math(eq.clone())
                .text(" is the linearised pendulum equation ")
                .math(pendulum_equation(dependent))
                .cites(cites);
            let mut display = eq;
            if let Some(q) = value {
                let named = named(g_over_l(), q);
                body = body.text(", with ").math(named.clone());
                display = Formula::List(vec![display, named]);
            }
            Paragraph {
                title: Markup::words("The linearised equation"),
                body,
                display,
            }
        }
        StepKind::Equation {
            notation,
            lhs,
            rhs,
            coefficients,
            origin,
            ..
        } if !notation.coefficients => {
            // The equation's own letters include m, c or k in another role
            // (`m x'' - c x' + k x = 0`): the coefficients are named in
            // words, never as `c = −c`.
            let eq = equation(lhs.clone(), rhs.clone());
            let value = |letter: &str| {
                coefficients
                    .iter()
                    .find(|(l, _)| *l == letter)
                    .map_or_else(|| sym(letter), |(_, q)| q.value.clone())
            };
            let mut body = Markup::new().math(eq.clone());
            body = match origin {
                Origin::Damped => body.text(" is a damped mass–spring equation").cites(cites),
                Origin::Spring => body.text(" is an undamped spring equation"),
                Origin::Pendulum => body.text(" is linear"),
            };
            body = body.text(", with the mass coefficient ").expr(&value("m"));
            if *origin == Origin::Damped {
                body = body.text(", the damping coefficient ").expr(&value("c"));
            }
            body = body
                .text(" and the stiffness coefficient ")
                .expr(&value("k"))
                .text(" (named in words here, as the equation's own letters include the section's m, c, k in other roles)");
            Paragraph {
                title: Markup::words(if *origin == Origin::Pendulum {
                    "The linearised equation"
                } else {
                    "The equation"
                }),
                body,
                display: eq,
            }
        }
        StepKind::Equation {
            dependent,
            lhs,
            rhs,
            coefficients,
            origin,
            ..
        } => {
            let x = |k| d(dependent, k);
            let general = equation(
                Expr::add(vec![
                    Expr::times(sym("m"), x(2)),
                    Expr::times(sym("c"), x(1)),
                    Expr::times(sym("k"), x(0)),
                ]),
                int(0),
            );
            let named_list = Formula::List(
                coefficients
                    .iter()
                    .map(|(letter, q)| named(sym(letter), q))
                    .collect(),
            );
            let eq = equation(lhs.clone(), rhs.clone());
            let mut body = Markup::new().math(eq.clone());
            body = match origin {
                Origin::Damped => body
                    .text(" has the form ")
                    .math(general)
                    .text(", that is ")
                    .math(equation(
                        Expr::times(sym("m"), x(2)),
                        Expr::minus(
                            Expr::neg(Expr::times(sym("k"), x(0))),
                            Expr::times(sym("c"), x(1)),
                        ),
                    ))
                    .cites(cites),
                Origin::Spring => body
                    .text(" has the form ")
                    .math(general)
                    .text(" without damping (c = 0)"),
                Origin::Pendulum => body.text(" has the form ").math(general),
            };
            if !coefficients.is_empty() {
                body = body.text(", with ").math(named_list.clone());
            }
            let display = if coefficients.is_empty() {
                eq
            } else {
                Formula::List(vec![eq, named_list])
            };
            Paragraph {
                title: Markup::words(if *origin == Origin::Pendulum {
                    "The linearised equation"
                } else {
                    "The equation"
                }),
                body,
                display,
            }
        }
        StepKind::Reduce {
            dependent,
            notation,
            origin: Origin::Pendulum,
            a2,
            ..
        } => pendulum_reduce(dependent, notation, a2.as_ref()),
        StepKind::Reduce {
            dependent,
            notation,
            origin,
            b,
            a2,
            divided,
        } if !notation.coefficients => reduce_in_words(
            dependent,
            notation,
            *origin,
            b.as_ref(),
            a2.as_ref(),
            divided,
            cites,
        ),
        StepKind::Reduce {
            dependent,
            notation,
            origin,
            b,
            a2,
            ..
        } => reduce(dependent, notation, *origin, b.as_ref(), a2.as_ref(), cites),
        StepKind::Characteristic {
            dependent,
            notation,
            origin,
            polynomial,
        } => {
            let l = letters(notation);
            let s = sym("s");
            let mut lettered = vec![Expr::pow(s.clone(), int(2))];
            if *origin == Origin::Damped {
                lettered.push(Expr::mul(vec![int(2), l.b.clone(), s.clone()]));
            }
            lettered.push(l.a2.clone());
            let lettered = equation(Expr::Add(lettered), int(0));
            let numbers = equation(polynomial.clone(), int(0));
            let mut body = Markup::words("Trying ")
                .math(equation(d(dependent, 0), exp(Expr::times(s, t()))))
                .text(" gives ")
                .math(lettered.clone())
                .cites(cites);
            // The pendulum's s² + g/l = 0 in its own letters is the
            // section's, said once.
            let display = if notation.pendulum && numbers == lettered {
                lettered
            } else {
                body = body.text(": ").math(numbers.clone());
                lettered.then(Rel::Implies, numbers)
            };
            Paragraph {
                title: Markup::words("Characteristic equation"),
                body,
                display,
            }
        }
        StepKind::Roots {
            notation,
            damped,
            b,
            discriminant,
            roots,
        } => roots_paragraph(notation, *damped, b, discriminant, roots, cites),
        StepKind::Regime {
            notation,
            c_squared,
            four_mk,
            regime,
            motion,
            period,
            notes,
            origin,
            whatever,
        } => regime_paragraph(
            notation,
            *origin == Origin::Pendulum,
            c_squared,
            four_mk,
            *regime,
            *motion,
            period.as_ref(),
            notes,
            whatever.as_ref(),
            cites,
        ),
        StepKind::General {
            dependent,
            regime,
            notation,
            general,
        } => {
            let x = d(dependent, 0);
            let l = letters(notation);
            let (c1, c2) = (sym("C1"), sym("C2"));
            let lettered = match regime {
                Some(Regime::Overdamped) => Some(Expr::add(vec![
                    Expr::times(c1.clone(), exp(Expr::times(sym("s1"), t()))),
                    Expr::times(c2.clone(), exp(Expr::times(sym("s2"), t()))),
                ])),
                Some(Regime::CriticallyDamped) => {
                    let decay = exp(Expr::neg(Expr::times(l.b.clone(), t())));
                    Some(Expr::add(vec![
                        Expr::times(c1.clone(), decay.clone()),
                        Expr::mul(vec![c2.clone(), t(), decay]),
                    ]))
                }
                Some(Regime::Underdamped) => Some(Expr::times(
                    exp(Expr::neg(Expr::times(l.b.clone(), t()))),
                    Expr::add(vec![
                        Expr::times(
                            c1.clone(),
                            Expr::call(Func::Cos, Expr::times(l.alpha.clone(), t())),
                        ),
                        Expr::times(
                            c2.clone(),
                            Expr::call(Func::Sin, Expr::times(l.alpha.clone(), t())),
                        ),
                    ]),
                )),
                Some(Regime::Undamped) => Some(Expr::add(vec![
                    Expr::times(
                        c1.clone(),
                        Expr::call(Func::Cos, Expr::times(l.a.clone(), t())),
                    ),
                    Expr::times(
                        c2.clone(),
                        Expr::call(Func::Sin, Expr::times(l.a.clone(), t())),
                    ),
                ])),
                None => None,
            };
            let with_numbers = equation(x.clone(), general.clone());
            let mut body = Markup::new();
            // The pendulum's solution in its own letters is the section's,
            // said once.
            let lettered = lettered.filter(|e| !(notation.pendulum && e == general));
            if let Some(lettered) = &lettered {
                if *regime == Some(Regime::CriticallyDamped) {
                    body = body.text("A double root gives ");
                }
                body = body
                    .math(equation(x.clone(), lettered.clone()))
                    .cites(cites)
                    .text(": ");
            }
            body = body.math(with_numbers.clone());
            Paragraph {
                title: Markup::words("General solution"),
                body,
                display: Formula::eq(Formula::apply(dependent, t()), general.clone()),
            }
        }
        StepKind::Constants {
            dependent,
            regime,
            notation,
            x0,
            v0,
            c1,
            c2,
        } => constants_paragraph(dependent, *regime, notation, x0, v0, c1, c2),
        StepKind::Particular {
            dependent,
            regime,
            notation,
            from_rest,
            solution,
        } => particular_paragraph(dependent, *regime, notation, *from_rest, solution, cites),
        StepKind::Rewritten {
            dependent,
            notation,
            rewrite,
            printed,
        } => {
            let x = d(dependent, 0);
            let l = letters(notation);
            let root = Expr::sqrt(Expr::minus(Expr::pow(l.b.clone(), int(2)), l.a2.clone()));
            let result = equation(x, printed.clone());
            let body = match rewrite.reason {
                RewriteReason::NearCritical { ratio } => Markup::words(
                    "Near critical damping the two exponentials' coefficients are large and of opposite sign (",
                )
                .math(Formula::rel(
                    Expr::div(sym("γ"), l.b.clone()),
                    Rel::Approx,
                    short_number(ratio),
                ))
                .text(" with ")
                .math(Formula::eq(sym("γ"), root.clone()))
                .text("), so the form above loses digits when evaluated; the same solution written with cosh and sinh has no cancellation: ")
                .math(result.clone()),
                RewriteReason::SlowRoot { ratio } => Markup::words(
                    "The slow root ",
                )
                .math(Formula::eq(sym("s2"), Expr::plus(Expr::neg(l.b.clone()), root.clone())))
                .text(" is a small difference of large numbers (")
                .math(Formula::rel(Expr::div(Expr::call(Func::Abs, sym("s2")), l.b.clone()), Rel::Approx, short_number(ratio)))
                .text("); written as the equal ")
                .math(Formula::eq(sym("s2"), Expr::neg(Expr::div(l.a2.clone(), Expr::plus(l.b.clone(), root.clone())))))
                .text(" it evaluates without cancellation: ")
                .math(result.clone()),
                RewriteReason::AsTyped { exact } => Markup::words("As typed, ")
                .math(Formula::rel(Expr::minus(Expr::pow(l.b.clone(), int(2)), l.a2.clone()), Rel::Ne, int(0)))
                .text(" (the numbers are ")
                .text(exact.words())
                .text(" by a hair); the solution printed keeps their exact value, so it solves the equation as typed: ")
                .math(result.clone()),
            };
            Paragraph {
                title: Markup::words("Accurate form"),
                body,
                display: Formula::eq(Formula::apply(dependent, t()), printed.clone()),
            }
        }
        StepKind::AmplitudePhase {
            dependent,
            notation,
            alpha,
            theta,
            amplitude,
            from_rest,
            shifted,
            form,
        } => {
            let l = letters(notation);
            let x = d(dependent, 0);
            // Undamped motion oscillates at a itself.
            let undamped = !form_has_decay(form);
            let w = if undamped {
                l.a.clone()
            } else {
                l.alpha.clone()
            };
            let result = equation(x.clone(), form.clone());
            let decay = exp(Expr::neg(Expr::times(l.b.clone(), t())));
            let cos = Expr::call(
                Func::Cos,
                Expr::minus(Expr::times(w.clone(), t()), l.theta.clone()),
            );
            let mut body = Markup::words("With ");
            if !undamped {
                body = body
                    .math(defined(
                        l.alpha.clone(),
                        Expr::sqrt(Expr::minus(l.a2.clone(), Expr::pow(l.b.clone(), int(2)))),
                        Some(alpha),
                    ))
                    .text(" and ");
            }
            let (first, rest) = cites
                .split_first()
                .map_or((None, &[][..]), |(f, r)| (Some(f), r));
            let lettered;
            if *from_rest {
                body = body.math(defined(
                    l.theta.clone(),
                    Expr::call(Func::Atan, Expr::div(l.b.clone(), l.alpha.clone())),
                    Some(theta),
                ));
                if let Some(first) = first {
                    body = body.cite(*first);
                }
                lettered = Expr::mul(vec![
                    sym("x0"),
                    Expr::div(l.a.clone(), l.alpha.clone()),
                    decay,
                    cos,
                ]);
                body = body
                    .text(", the angle-subtraction formula gives ")
                    .math(equation(x.clone(), lettered))
                    .cites(rest);
            } else {
                let arctan = Expr::call(Func::Atan, Expr::div(sym("C2"), sym("C1")));
                let theta_def = if *shifted {
                    Expr::plus(arctan, Expr::pi())
                } else {
                    arctan
                };
                body = body
                    .math(defined(
                        sym("R"),
                        Expr::sqrt(Expr::plus(
                            Expr::pow(sym("C1"), int(2)),
                            Expr::pow(sym("C2"), int(2)),
                        )),
                        Some(amplitude),
                    ))
                    .text(" and ")
                    .math(defined(l.theta.clone(), theta_def, Some(theta)));
                lettered = if undamped {
                    Expr::times(sym("R"), cos)
                } else {
                    Expr::mul(vec![sym("R"), decay, cos])
                };
                body = body
                    .text(", the angle-subtraction formula gives ")
                    .math(equation(x.clone(), lettered))
                    .cites(cites);
            }
            body = body.text(": ").math(result);
            Paragraph {
                title: Markup::words("Amplitude–phase form"),
                body,
                display: Formula::List(vec![
                    named(l.theta, theta),
                    Formula::eq(Formula::apply(dependent, t()), form.clone()),
                ]),
            }
        }
        StepKind::NeedInitialValues => Paragraph {
            title: Markup::words("Initial values"),
            body: Markup::words("Give ")
                .math(Formula::List(vec![
                    Formula::apply("x", int(0)),
                    Formula::derivative_at("x", 1, int(0)),
                ]))
                .text(" (the initial position and velocity) to determine C1 and C2."),
            display: Formula::Words("give x(0), x'(0) to determine C1, C2".to_string()),
        },
        StepKind::Case { dependent, case } => {
            let x = d(dependent, 0);
            let mut body = Markup::words(case.motion.words())
                .text(": ")
                .math(equation(x.clone(), case.general.clone()));
            if let Some(p) = &case.particular {
                body = body
                    .text("; with the initial values, ")
                    .math(equation(x.clone(), p.clone()));
            }
            Paragraph {
                title: Markup::words("Case ").math(case.condition.clone()),
                body,
                display: case.condition.clone().then(
                    Rel::Implies,
                    Formula::List(vec![
                        Formula::Words(case.motion.words().to_string()),
                        Formula::eq(
                            Formula::apply(dependent, t()),
                            case.particular
                                .clone()
                                .unwrap_or_else(|| case.general.clone()),
                        ),
                    ]),
                ),
            }
        }
    }
}

fn form_has_decay(e: &Expr) -> bool {
    let mut found = false;
    e.visit(&mut |n| {
        if matches!(n, Expr::Call(Func::Exp, _)) {
            found = true;
        }
    });
    found
}

/// A ratio for prose, to 2 significant digits (`2e-8`, `0.35`).
fn short_number(v: f64) -> Formula {
    if (1e-3..1e3).contains(&v.abs()) {
        let rounded: f64 = format!("{v:.1e}").parse().unwrap_or(v);
        if let Some(e) = crate::ode::model::rounded(rounded) {
            return Formula::Expr(e);
        }
    }
    Formula::Words(format!("{v:.0e}"))
}

/// The Divide-by-m step without the letters m, c, k (see
/// [`Notation::coefficients`]): the equation divided by its mass
/// coefficient, and b and a² by their values.
fn reduce_in_words(
    dependent: &str,
    notation: &Notation,
    origin: Origin,
    b: Option<&Quantity>,
    a2: Option<&Quantity>,
    divided: &Expr,
    cites: &[Citation],
) -> Paragraph {
    let l = letters(notation);
    let x = |k| d(dependent, k);
    let divided = equation(divided.clone(), int(0));
    let a2_value = a2.map_or_else(|| Formula::Expr(l.a2.clone()), |q| named(l.a2.clone(), q));
    let mut body = Markup::words("Divided by the mass coefficient, ").math(divided.clone());
    let (reduced, values) = if origin == Origin::Damped {
        let (first, rest) = cites
            .split_first()
            .map_or((None, &[][..]), |(f, r)| (Some(f), r));
        if let Some(first) = first {
            body = body.cite(*first);
        }
        let reduced = equation(
            Expr::add(vec![
                x(2),
                Expr::mul(vec![int(2), l.b.clone(), x(1)]),
                Expr::times(l.a2.clone(), x(0)),
            ]),
            int(0),
        );
        let b_value = b.map_or_else(|| Formula::Expr(l.b.clone()), |q| named(l.b.clone(), q));
        body = body
            .text("; the section writes the coefficients of ")
            .math(Formula::List(vec![x(1).into(), x(0).into()]))
            .text(" as ")
            .math(Formula::List(vec![
                Expr::times(int(2), l.b.clone()).into(),
                l.a2.clone().into(),
            ]))
            .then(reduced_with(notation, &reduced, rest, &b_value, &a2_value));
        (reduced, vec![b_value, a2_value])
    } else {
        let reduced = equation(Expr::plus(x(2), Expr::times(l.a2.clone(), x(0))), int(0));
        body = body
            .text(", that is ")
            .math(reduced.clone())
            .then(notation_mapping(notation))
            .text(" with ")
            .math(a2_value.clone());
        (reduced, vec![a2_value])
    };
    let mut display = vec![reduced];
    display.extend(values);
    Paragraph {
        title: Markup::words("Divide by the mass coefficient"),
        body,
        display: Formula::List(display),
    }
}

/// g/l, the pendulum's a².
fn g_over_l() -> Expr {
    Expr::div(sym("g"), sym("l"))
}

/// −(g/l)·u with g/l kept whole, as the section writes it: a product
/// nested in the product, which the printers bracket (`Expr::mul` would
/// splice it into −g·u/l).
fn minus_g_over_l_times(u: Expr) -> Expr {
    Expr::Mul(vec![int(-1), g_over_l(), u])
}

/// x'' = −(g/l)·x (8.5.12).
fn pendulum_equation(dependent: &str) -> Formula {
    equation(d(dependent, 2), minus_g_over_l_times(d(dependent, 0)))
}

/// The pendulum's g/l written as the section's a², which the later steps
/// (s² + a² = 0, roots ±ia, T = 2π/a) use: a² = g/l and its value. Only for
/// a pendulum whose own g or l has another role (see
/// [`Notation::pendulum`]); any other is written with g/l kept whole.
fn pendulum_reduce(dependent: &str, notation: &Notation, a2: Option<&Quantity>) -> Paragraph {
    let l = letters(notation);
    let x = |k| d(dependent, k);
    let reduced = equation(Expr::plus(x(2), Expr::times(l.a2.clone(), x(0))), int(0));
    // `a² = g/l = g/l` says nothing: the value only when it is not g/l.
    let a2 = a2.filter(|q| q.value != g_over_l());
    let a2_def = defined(l.a2.clone(), g_over_l(), a2);
    Paragraph {
        title: Markup::words("Write g/l as a²"),
        body: Markup::new()
            .math(pendulum_equation(dependent))
            .text(", that is ")
            .math(reduced.clone())
            .then(notation_mapping(notation))
            .text(" with ")
            .math(a2_def.clone()),
        display: Formula::List(vec![reduced, a2_def]),
    }
}

fn reduce(
    dependent: &str,
    notation: &Notation,
    origin: Origin,
    b: Option<&Quantity>,
    a2: Option<&Quantity>,
    cites: &[Citation],
) -> Paragraph {
    let l = letters(notation);
    let x = |k| d(dependent, k);
    let a2_def = defined(l.a2.clone(), over_m("k"), a2);
    match origin {
        Origin::Damped => {
            let divided = equation(
                Expr::add(vec![
                    x(2),
                    Expr::times(over_m("c"), x(1)),
                    Expr::times(over_m("k"), x(0)),
                ]),
                int(0),
            );
            let reduced = equation(
                Expr::add(vec![
                    x(2),
                    Expr::mul(vec![int(2), l.b.clone(), x(1)]),
                    Expr::times(l.a2.clone(), x(0)),
                ]),
                int(0),
            );
            let b_def = defined(l.b.clone(), c_over_2m(), b);
            let (first, rest) = cites
                .split_first()
                .map_or((None, &[][..]), |(f, r)| (Some(f), r));
            let mut body = Markup::new().math(divided);
            if let Some(first) = first {
                body = body.cite(*first);
            }
            body = body
                .text("; the section writes ")
                .math(Formula::List(vec![
                    Formula::eq(Expr::times(int(2), l.b.clone()), over_m("c")),
                    Formula::eq(l.a2.clone(), over_m("k")),
                ]))
                .then(reduced_with(notation, &reduced, rest, &b_def, &a2_def));
            Paragraph {
                title: Markup::words("Divide by m"),
                body,
                display: Formula::List(vec![reduced, b_def, a2_def]),
            }
        }
        Origin::Spring | Origin::Pendulum => {
            let reduced = equation(Expr::plus(x(2), Expr::times(l.a2.clone(), x(0))), int(0));
            let mut body = Markup::new();
            if origin == Origin::Spring {
                body = body
                    .math(equation(x(2), Expr::neg(Expr::times(over_m("k"), x(0)))))
                    .cites(cites)
                    .text(", that is ");
            }
            body = body
                .math(reduced.clone())
                .then(notation_mapping(notation))
                .text(" with ")
                .math(a2_def.clone());
            Paragraph {
                title: Markup::words("Divide by m"),
                body,
                display: Formula::List(vec![reduced, a2_def]),
            }
        }
    }
}

fn roots_paragraph(
    notation: &Notation,
    damped: bool,
    b: &Quantity,
    discriminant: &Quantity,
    roots: &RootsShown,
    cites: &[Citation],
) -> Paragraph {
    let l = letters(notation);
    let s = sym("s");
    let radicand = Expr::minus(Expr::pow(l.b.clone(), int(2)), l.a2.clone());
    let mut shown_roots = shown(roots);
    if !damped {
        // s² + a² = 0: s = ±ia.
        let lettered = Formula::eq(
            s.clone(),
            Formula::Complex {
                re: int(0),
                im: l.a.clone(),
                plus_minus: true,
            },
        );
        let mut body = Markup::new()
            .math(Formula::eq(
                Expr::pow(s.clone(), int(2)),
                Expr::neg(l.a2.clone()),
            ))
            .text(" gives ")
            .math(lettered.clone())
            .cites(cites);
        // The pendulum's ±i√(g/l) in its own letters is the section's, said
        // once.
        if notation.pendulum && shown_roots.as_ref() == Some(&lettered) {
            shown_roots = None;
        }
        if let Some(r) = &shown_roots {
            body = body.text(": ").math(r.clone());
        }
        return Paragraph {
            title: Markup::words("Roots"),
            body,
            display: match shown_roots {
                Some(r) => lettered.then(Rel::Implies, r),
                None => lettered,
            },
        };
    }
    let lettered = Formula::List(vec![
        Formula::eq(
            sym("s1"),
            Expr::minus(Expr::neg(l.b.clone()), Expr::sqrt(radicand.clone())),
        ),
        Formula::eq(
            sym("s2"),
            Expr::plus(Expr::neg(l.b.clone()), Expr::sqrt(radicand.clone())),
        ),
    ]);
    let (first, rest) = cites
        .split_first()
        .map_or((None, &[][..]), |(f, r)| (Some(f), r));
    let b_value = named(l.b.clone(), b);
    let disc_value = named(radicand.clone(), discriminant);
    let mut body = Markup::new().math(lettered.clone());
    if let Some(first) = first {
        body = body.cite(*first);
    }
    // Values that are the letters themselves (b = b) are not shown.
    let simplified = crate::symbolic::simplify::simplify(&radicand);
    let shown_values: Vec<Formula> = [
        (b.value != l.b).then(|| b_value.clone()),
        (discriminant.value != simplified && discriminant.value != radicand)
            .then(|| disc_value.clone()),
    ]
    .into_iter()
    .flatten()
    .collect();
    if !shown_values.is_empty() {
        body = body.text(", with ");
        for (i, v) in shown_values.into_iter().enumerate() {
            if i > 0 {
                body = body.text(" and ");
            }
            body = body.math(v);
        }
    }
    body = match roots {
        RootsShown::Depends => {
            body.text(": the roots depend on the coefficients (see the cases below)")
        }
        RootsShown::Double(_) => body
            .text(": one double root ")
            .math(shown_roots.clone().unwrap_or(Formula::Words(String::new()))),
        RootsShown::Distinct(..) => body
            .text(": ")
            .math(shown_roots.clone().unwrap_or(Formula::Words(String::new()))),
        RootsShown::Complex { im, .. } => body
            .text(" < 0: the roots are complex, ")
            .math(Formula::eq(
                s.clone(),
                Formula::Complex {
                    re: Expr::neg(l.b.clone()),
                    im: l.alpha.clone(),
                    plus_minus: true,
                },
            ))
            .text(" with ")
            .math(defined(
                l.alpha.clone(),
                Expr::sqrt(Expr::minus(l.a2.clone(), Expr::pow(l.b.clone(), int(2)))),
                Some(im),
            ))
            .cites(rest)
            .text(": ")
            .math(shown_roots.clone().unwrap_or(Formula::Words(String::new()))),
    };
    let display = vec![
        Formula::eq(
            s,
            Formula::plus_minus(Expr::neg(l.b.clone()), Expr::sqrt(radicand)),
        ),
        b_value,
        disc_value,
    ];
    let display = Formula::List(display);
    Paragraph {
        title: Markup::words("Roots"),
        body,
        display: match shown_roots {
            Some(r) => display.then(Rel::Implies, r),
            None => display,
        },
    }
}

/// The roots with their values: `s1 = −2 − √2, s2 = −2 + √2`, `s = −√2`,
/// `s ≈ −0.5 ± 1.32287565553i`.
fn shown(roots: &RootsShown) -> Option<Formula> {
    match roots {
        RootsShown::Depends => None,
        RootsShown::Double(r) => Some(named(sym("s"), r)),
        RootsShown::Distinct(r1, r2) => Some(Formula::List(vec![
            named(sym("s1"), r1),
            named(sym("s2"), r2),
        ])),
        RootsShown::Complex { re, im } => {
            let rel = if re.is_approximate() || im.is_approximate() {
                Rel::Approx
            } else {
                Rel::Eq
            };
            Some(Formula::rel(
                sym("s"),
                rel,
                Formula::Complex {
                    re: re.value.clone(),
                    im: im.value.clone(),
                    plus_minus: true,
                },
            ))
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn regime_paragraph(
    notation: &Notation,
    pendulum: bool,
    c_squared: &Quantity,
    four_mk: &Quantity,
    regime: Option<Regime>,
    motion: Option<crate::ode::Motion>,
    period: Option<&Quantity>,
    notes: &[crate::ode::Note],
    whatever: Option<&Whatever>,
    cites: &[Citation],
) -> Paragraph {
    let l = &letters(notation);
    // c² and 4mk in the section's letters, or (when the equation uses m,
    // c, k in other roles) the equation's own expressions for them.
    let (c2, mk) = if notation.coefficients {
        (
            Expr::pow(sym("c"), int(2)),
            Expr::mul(vec![int(4), sym("m"), sym("k")]),
        )
    } else {
        (c_squared.value.clone(), four_mk.value.clone())
    };
    let against = Formula::List(vec![
        named(c2.clone(), c_squared),
        named(mk.clone(), four_mk),
    ]);
    // b² − a² = c²/(4m²) − k/m in the section's letters, b² − a² else.
    let in_coefficients = Expr::minus(
        Expr::div(c2.clone(), Expr::times(int(4), Expr::pow(sym("m"), int(2)))),
        Expr::div(sym("k"), sym("m")),
    );
    let b2_minus_a2 = {
        let lettered = Formula::from(Expr::minus(Expr::pow(l.b.clone(), int(2)), l.a2.clone()));
        if notation.coefficients {
            lettered.then(Rel::Eq, in_coefficients.clone())
        } else {
            lettered
        }
    };
    let Some(regime) = regime else {
        if let Some(w) = whatever.filter(|w| !w.cases.is_empty()) {
            // The sign is decided for every value of the letters, but the
            // damping may still vanish: the cases say what each is.
            let chain = whatever_chain(b2_minus_a2, w);
            let each: Vec<(String, Formula)> = w
                .cases
                .iter()
                .map(|(condition, motion)| (format!("{} for", motion.words()), condition.clone()))
                .collect();
            let mut body = Markup::new()
                .math(chain.clone())
                .text(whatever_words(&w.letters))
                .text(", but the damping may be 0: ");
            for (i, (words, condition)) in each.iter().enumerate() {
                if i > 0 {
                    body = body.text(", ");
                }
                body = body.text(words).text(" ").math(condition.clone());
            }
            body = body.text(" (see the cases)");
            let display = chain.then(
                Rel::Implies,
                Formula::List(
                    each.into_iter()
                        .map(|(words, condition)| {
                            Formula::Seq(vec![Formula::Words(words), condition])
                        })
                        .collect(),
                ),
            );
            return with_notes(body, display, notes, notation);
        }
        return Paragraph {
            title: Markup::words("Regime"),
            body: Markup::words("The sign of ")
                .math(Expr::minus(Expr::pow(l.b.clone(), int(2)), l.a2.clone()))
                .text(", that is of ")
                .math(Expr::minus(c2.clone(), mk.clone()))
                .text(", depends on the coefficients: see the cases."),
            display: Formula::Seq(vec![
                Formula::Words("the sign of".to_string()),
                Formula::Expr(Expr::minus(c2, mk)),
                Formula::Words("decides".to_string()),
            ]),
        };
    };
    // The pendulum has no c: its equation simply has no x' term.
    let damping_letter = notation.coefficients && !pendulum;
    let no_damping = if damping_letter {
        Formula::eq(sym("c"), int(0))
    } else {
        Formula::Words("no damping term".to_string())
    };
    let relation = match regime {
        Regime::Undamped => no_damping.clone(),
        Regime::Underdamped => Formula::rel(int(0), Rel::Lt, c2.clone()).then(Rel::Lt, mk.clone()),
        // Decimal input within rounding of the boundary is taken as critical
        // (see the note): c² and 4mk as typed are then only nearly equal.
        Regime::CriticallyDamped
            if notes
                .iter()
                .any(|n| matches!(n, crate::ode::Note::NearCritical { .. })) =>
        {
            Formula::rel(c2.clone(), Rel::Approx, mk.clone())
        }
        Regime::CriticallyDamped => Formula::eq(c2.clone(), mk.clone()),
        Regime::Overdamped => Formula::rel(c2.clone(), Rel::Gt, mk.clone()),
    };
    let oscillator = motion.is_none_or(|m| m.regime().is_some());
    let mut body = Markup::new();
    let display;
    if oscillator && regime == Regime::Undamped {
        body = if damping_letter {
            body.text("There is no damping (")
                .math(Formula::eq(sym("c"), int(0)))
                .text("), so the motion is undamped: ")
        } else {
            body.text("There is no damping term, so the motion is undamped: ")
        }
        .then(roots_words(l, Regime::Undamped, notation.coefficients));
        let undamped = Formula::Words(regime.words().to_string());
        display = match period.filter(|_| notation.pendulum) {
            // The pendulum's period (8.5.19) in the section's form,
            // T = 2π√(l/g), and its value when the equation has numbers.
            Some(p) => {
                let lettered = crate::ode::pendulum::BookForm::section_period();
                let mut t = Formula::eq(sym("T"), lettered.clone());
                if p.value != lettered {
                    t = t.then(p.rel, p.value.clone());
                }
                body = body.text(", with period ").math(t.clone()).cites(cites);
                no_damping.then(Rel::Implies, Formula::List(vec![undamped, t]))
            }
            None => {
                if let Some(p) = period {
                    body = body
                        .text(", with period ")
                        .math(
                            Formula::eq(
                                sym("T"),
                                Expr::div(Expr::times(int(2), Expr::pi()), l.a.clone()),
                            )
                            .then(p.rel, p.value.clone()),
                        )
                        .cites(cites);
                }
                no_damping.then(Rel::Implies, undamped)
            }
        };
    } else if let (true, Some(w)) = (oscillator, whatever) {
        // b² − a² is a number whatever the letters are: said so, where c²
        // against 4mk would compare 4·c² with 4·(c² + 1).
        let chain = whatever_chain(b2_minus_a2, w);
        body = body
            .math(chain.clone())
            .text(whatever_words(&w.letters))
            .text(", so the motion is ")
            .text(regime.words())
            .text(": ")
            .then(roots_words(l, regime, notation.coefficients));
        display = chain.then(Rel::Implies, Formula::Words(regime.words().to_string()));
    } else if oscillator {
        // Coefficients whose b² − a² is no number (numbers, or letters
        // decided by their signs): c² against 4mk.
        body = body.math(Expr::minus(Expr::pow(l.b.clone(), int(2)), l.a2.clone()));
        if notation.coefficients {
            body = body.text(" = ").math(in_coefficients.clone());
        }
        body = body
            .text(" has the sign of ")
            .math(Expr::minus(c2.clone(), mk.clone()))
            .text(": ");
        if notation.coefficients {
            body = body.math(against.clone()).text(": ");
        }
        body = body.math(relation.clone());
        display = against.then(
            Rel::Implies,
            Formula::List(vec![relation, Formula::Words(regime.words().to_string())]),
        );
        body = body
            .text(", so the motion is ")
            .text(regime.words())
            .text(": ")
            .then(roots_words(l, regime, notation.coefficients));
    } else {
        let m = motion.unwrap_or(crate::ode::Motion::Damped(regime));
        body = body.then(super::notes::motion_sentence_in(m, notation));
        display = Formula::Words(m.words().to_string());
    }
    with_notes(body, display, notes, notation)
}

/// The Regime paragraph of `body` and `display`, with the notes on how the
/// regime was decided.
fn with_notes(
    mut body: Markup,
    display: Formula,
    notes: &[crate::ode::Note],
    notation: &Notation,
) -> Paragraph {
    for n in notes {
        if matches!(n, crate::ode::Note::NotAnOscillator(_)) {
            continue;
        }
        body = body
            .text(". Note: ")
            .then(super::notes::note_in(n, notation));
    }
    Paragraph {
        title: Markup::words("Regime"),
        body,
        display,
    }
}

/// `b² − a² (= c²/(4m²) − k/m) = c² − (c² + 1) = −1 < 0`: the difference in
/// the equation's letters, the number it simplifies to, and its sign.
fn whatever_chain(b2_minus_a2: Formula, w: &Whatever) -> Formula {
    let chain = b2_minus_a2
        .then(Rel::Eq, Expr::minus(w.b_squared.clone(), w.a2.clone()))
        .then(w.difference.rel, w.difference.value.clone());
    if w.difference.value.is_zero() {
        return chain;
    }
    let rel = match w.sign {
        std::cmp::Ordering::Less => Rel::Lt,
        std::cmp::Ordering::Equal => Rel::Eq,
        std::cmp::Ordering::Greater => Rel::Gt,
    };
    chain.then(rel, int(0))
}

/// ` whatever c is`, ` whatever k and m are`.
fn whatever_words(letters: &[String]) -> String {
    match letters {
        [] => String::new(),
        [one] => format!(" whatever {one} is"),
        [init @ .., last] => format!(" whatever {} and {last} are", init.join(", ")),
    }
}

/// What the roots of `regime` are, in the notation's letters: the section's
/// words as they are (`roots ±ia`), or with the equation's own letters
/// replaced (`roots ±iω0` where the equation has a b of its own).
fn roots_words(l: &Letters, regime: Regime, coefficients: bool) -> Markup {
    if l.b == sym("b") && l.a == sym("a") && l.alpha == sym("α") && coefficients {
        return Markup::words(match regime {
            Regime::Undamped => "roots ±ia, the motion oscillates forever",
            Regime::Underdamped => "complex roots −b ± iα, an oscillation whose amplitude decays",
            Regime::CriticallyDamped => "one double root −b = −c/(2m), no oscillation",
            Regime::Overdamped => "distinct real roots s1 < s2 < 0, no oscillation",
        });
    }
    match regime {
        Regime::Undamped => Markup::words("roots ")
            .math(Formula::Complex {
                re: int(0),
                im: l.a.clone(),
                plus_minus: true,
            })
            .text(", the motion oscillates forever"),
        Regime::Underdamped => Markup::words("complex roots ")
            .math(Formula::Complex {
                re: Expr::neg(l.b.clone()),
                im: l.alpha.clone(),
                plus_minus: true,
            })
            .text(", an oscillation whose amplitude decays"),
        Regime::CriticallyDamped if coefficients => Markup::words("one double root ")
            .math(Formula::eq(Expr::neg(l.b.clone()), Expr::neg(c_over_2m())))
            .text(", no oscillation"),
        Regime::CriticallyDamped => Markup::words("one double root ")
            .math(Expr::neg(l.b.clone()))
            .text(", no oscillation"),
        Regime::Overdamped => Markup::words("distinct real roots s1 < s2 < 0, no oscillation"),
    }
}

fn constants_paragraph(
    dependent: &str,
    regime: Regime,
    notation: &Notation,
    x0: &Expr,
    v0: &Expr,
    c1: &Quantity,
    c2: &Quantity,
) -> Paragraph {
    let l = letters(notation);
    let (k1, k2) = (sym("C1"), sym("C2"));
    let (x0s, v0s) = (sym("x0"), sym("v0"));
    let start = Markup::new()
        .math(Formula::List(vec![
            Formula::eq(Formula::apply(dependent, int(0)), x0.clone()),
            Formula::eq(Formula::derivative_at(dependent, 1, int(0)), v0.clone()),
        ]))
        .text(" give ");
    let (system, c1_def, c2_def) = match regime {
        Regime::Overdamped => (
            vec![
                Formula::eq(Expr::plus(k1.clone(), k2.clone()), x0.clone()),
                Formula::eq(
                    Expr::plus(
                        Expr::times(sym("s1"), k1.clone()),
                        Expr::times(sym("s2"), k2.clone()),
                    ),
                    v0.clone(),
                ),
            ],
            Expr::div(
                Expr::minus(Expr::times(x0s.clone(), sym("s2")), v0s.clone()),
                Expr::minus(sym("s2"), sym("s1")),
            ),
            Expr::div(
                Expr::minus(v0s.clone(), Expr::times(x0s.clone(), sym("s1"))),
                Expr::minus(sym("s2"), sym("s1")),
            ),
        ),
        Regime::CriticallyDamped => (
            vec![
                Formula::eq(k1.clone(), x0.clone()),
                Formula::eq(
                    Expr::plus(Expr::neg(Expr::times(l.b.clone(), k1.clone())), k2.clone()),
                    v0.clone(),
                ),
            ],
            x0s.clone(),
            Expr::plus(v0s.clone(), Expr::times(l.b.clone(), x0s.clone())),
        ),
        Regime::Underdamped => (
            vec![
                Formula::eq(k1.clone(), x0.clone()),
                Formula::eq(
                    Expr::plus(
                        Expr::neg(Expr::times(l.b.clone(), k1.clone())),
                        Expr::times(l.alpha.clone(), k2.clone()),
                    ),
                    v0.clone(),
                ),
            ],
            x0s.clone(),
            Expr::div(
                Expr::plus(v0s.clone(), Expr::times(l.b.clone(), x0s.clone())),
                l.alpha.clone(),
            ),
        ),
        Regime::Undamped => (
            vec![
                Formula::eq(k1.clone(), x0.clone()),
                Formula::eq(Expr::times(l.a.clone(), k2.clone()), v0.clone()),
            ],
            x0s.clone(),
            Expr::div(v0s.clone(), l.a.clone()),
        ),
    };
    let c1_formula = defined(k1.clone(), c1_def, Some(c1));
    let c2_formula = defined(k2.clone(), c2_def, Some(c2));
    let body = start
        .math(Formula::System(system.clone()))
        .text(", so ")
        .math(c1_formula)
        .text(" and ")
        .math(c2_formula);
    Paragraph {
        title: Markup::words("Initial values"),
        body,
        display: Formula::System(system).then(
            Rel::Implies,
            Formula::List(vec![named(k1, c1), named(k2, c2)]),
        ),
    }
}

fn particular_paragraph(
    dependent: &str,
    regime: Regime,
    notation: &Notation,
    from_rest: bool,
    solution: &Expr,
    cites: &[Citation],
) -> Paragraph {
    let x = d(dependent, 0);
    let l = letters(notation);
    let (b, a, alpha) = (l.b, l.a, l.alpha);
    let x0 = sym("x0");
    let book = match regime {
        Regime::Overdamped => Expr::times(
            Expr::div(x0.clone(), Expr::minus(sym("s2"), sym("s1"))),
            Expr::minus(
                Expr::times(sym("s2"), exp(Expr::times(sym("s1"), t()))),
                Expr::times(sym("s1"), exp(Expr::times(sym("s2"), t()))),
            ),
        ),
        Regime::CriticallyDamped => Expr::mul(vec![
            x0.clone(),
            exp(Expr::neg(Expr::times(b.clone(), t()))),
            Expr::plus(int(1), Expr::times(b.clone(), t())),
        ]),
        Regime::Underdamped => Expr::mul(vec![
            Expr::div(x0.clone(), alpha.clone()),
            exp(Expr::neg(Expr::times(b.clone(), t()))),
            Expr::plus(
                Expr::times(
                    alpha.clone(),
                    Expr::call(Func::Cos, Expr::times(alpha.clone(), t())),
                ),
                Expr::times(
                    b.clone(),
                    Expr::call(Func::Sin, Expr::times(alpha.clone(), t())),
                ),
            ),
        ]),
        Regime::Undamped => Expr::times(x0.clone(), Expr::call(Func::Cos, Expr::times(a, t()))),
    };
    let result = equation(x.clone(), solution.clone());
    let body = if from_rest {
        Markup::words("Released from rest, ")
            .math(equation(x.clone(), book))
            .cites(cites)
            .text(": ")
            .math(result)
    } else {
        Markup::words("The same steps as for release from rest")
            .cites(cites)
            .text(", with the initial velocity kept, give ")
            .math(result)
    };
    Paragraph {
        title: Markup::words("Particular solution"),
        body,
        display: Formula::eq(Formula::apply(dependent, t()), solution.clone()),
    }
}
