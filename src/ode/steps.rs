//! The derivation, step by step, as the section does it, as typed values.
//!
//! A [`Step`] holds the mathematics it shows (expressions, values exact or
//! rounded, the letters of the notation) and the equations of the section it
//! cites; it holds no words. `render/` writes each step in prose, Unicode,
//! LaTeX, Markdown or MathML. The notation is the section's: 2b = c/m,
//! a² = k/m (8.5.30), α = √(a² − b²), θ = tan⁻¹(b/α) (8.5.48), unless the
//! equation itself uses those letters for something else (see
//! [`Notation`]).

use super::citation::{self, Citation};
use super::model::{tidy, Case, Motion, Note, Quantity, Rewrite, Solution};
use super::regime::Regime;
use crate::symbolic::formula::Formula;
use crate::symbolic::Expr;
use crate::syntax::Equation;
use std::collections::{BTreeMap, BTreeSet};

/// The letters the derivation writes the section's quantities with.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Notation {
    /// The section's b = c/(2m): `b`, or `β` when the equation uses b for
    /// something else.
    pub b: String,
    /// The section's a (a² = k/m): `a`, or `ω0`.
    pub a: String,
    /// The damped frequency √(a² − b²): `α`, or `ω`.
    pub alpha: String,
    /// The phase: `θ`, or `φ`.
    pub theta: String,
    /// Whether the steps may write the general form's coefficients as the
    /// section's letters m, c, k (`m x'' + c x' + k x = 0`, `b = c/(2m)`):
    /// false when the equation or a `--param` uses one of those letters in
    /// another role (`m x'' - c x' + k x = 0`, whose coefficient of x' is
    /// −c, not c). The steps then never print m, c, k for the section's
    /// coefficients: they name them in words (the damping coefficient −c)
    /// and show the equation's own expressions, so no letter has two
    /// meanings on the page.
    pub coefficients: bool,
    /// Whether the steps write the pendulum as the section does (8.5.12)–
    /// (8.5.19): with g/l where a spring has a² (s² + g/l = 0, roots
    /// ±i√(g/l), x = x0 cos(√(g/l) t), T = 2π√(l/g)), and no letter a. False
    /// for a spring, and for a pendulum whose own g or l has another role
    /// (`x'' + (l/g) x = 0`): its steps then write g/l as a² (a step says
    /// so), so that no letter has two meanings.
    pub pendulum: bool,
}

impl Notation {
    /// The section's own notation: b, a, α, θ and the letters m, c, k.
    pub fn book() -> Notation {
        Notation {
            b: "b".to_string(),
            a: "a".to_string(),
            alpha: "α".to_string(),
            theta: "θ".to_string(),
            coefficients: true,
            pendulum: false,
        }
    }

    /// Whether this is the section's own notation.
    pub fn is_book(&self) -> bool {
        self.b == "b"
            && self.a == "a"
            && self.alpha == "α"
            && self.theta == "θ"
            && self.coefficients
    }

    /// The letter b as an expression.
    pub fn b(&self) -> Expr {
        Expr::sym(&self.b)
    }

    /// a² as an expression.
    pub fn a2(&self) -> Expr {
        Expr::pow(Expr::sym(&self.a), Expr::int(2))
    }
}

/// Where the linear equation comes from, which decides what the section
/// calls it and which of its equations a step cites.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Origin {
    /// The pendulum, linearised: (8.5.10)–(8.5.19).
    Pendulum,
    /// An undamped spring, m x'' + k x = 0: (8.5.24)–(8.5.27).
    Spring,
    /// A damped system, m x'' + c x' + k x = 0: (8.5.28)–(8.5.50).
    Damped,
}

/// How the roots come out.
#[derive(Clone, Debug, PartialEq)]
pub enum RootsShown {
    /// Two distinct real roots s1 < s2.
    Distinct(Quantity, Quantity),
    /// One double root.
    Double(Quantity),
    /// A complex pair re ± im·i (re may be 0).
    Complex {
        /// The real part −b.
        re: Quantity,
        /// The imaginary part's size, α.
        im: Quantity,
    },
    /// The regime depends on the coefficients.
    Depends,
}

/// b² − a² that simplifies to a number though the coefficients have letters
/// (c² − (c² + 1) = −1 for x'' + 2c x' + (c² + 1) x = 0): its sign holds
/// whatever the letters are, which the Regime step says instead of comparing
/// c² with 4mk (4·c² against 4·(c² + 1), which the simplifier does not
/// expand).
#[derive(Clone, Debug, PartialEq)]
pub struct Whatever {
    /// b² in the equation's letters.
    pub b_squared: Expr,
    /// a² in the equation's letters.
    pub a2: Expr,
    /// b² − a², a number.
    pub difference: Quantity,
    /// Its sign, as decided.
    pub sign: std::cmp::Ordering,
    /// The equation's letters, in order.
    pub letters: Vec<String>,
    /// When the damping may still be 0, each case's condition and motion
    /// (c > 0 underdamped, c = 0 undamped); otherwise empty.
    pub cases: Vec<(Formula, Motion)>,
}

/// What a step does, with the mathematics it shows.
#[derive(Clone, Debug, PartialEq)]
pub enum StepKind {
    /// The equation as typed is the nonlinear pendulum x'' = −(g/l) sin x.
    Nonlinear {
        /// The equation as typed.
        equation: Equation,
    },
    /// A nonlinear term f(x) replaced by its first-order Taylor term f'(0)·x
    /// (sin x = x + o(x)), giving the linear equation.
    Linearise {
        /// The unknown's name.
        dependent: String,
        /// The term as typed.
        term: Expr,
        /// Its linear replacement.
        linear: Expr,
        /// The linear equation, `lhs = 0`.
        result: Expr,
    },
    /// The equation multiplied by −1, its x'' term having had a negative
    /// coefficient (the section's mass is positive).
    Negate {
        /// The unknown's name.
        dependent: String,
        /// The equation as typed (after parameter substitution).
        equation: Equation,
        /// The left side of the negated equation, `lhs = 0`, term by term
        /// in the order typed.
        result: Expr,
    },
    /// The linear equation, of the form m x'' + c x' + k x = 0 (c = 0 for a
    /// spring or the pendulum), with the coefficients that are not their own
    /// letter.
    Equation {
        /// The unknown's name.
        dependent: String,
        /// The letters (whether m, c, k may be written as letters).
        notation: Notation,
        /// Left side.
        lhs: Expr,
        /// Right side.
        rhs: Expr,
        /// (letter, value) for m, c, k, leaving out a letter that is its
        /// own value.
        coefficients: Vec<(&'static str, Quantity)>,
        /// Where the equation comes from.
        origin: Origin,
        /// The pendulum's g/l by its value, when the steps write the
        /// section's g/l (see [`Notation::pendulum`]) and the equation has
        /// another (4.9 for x'' + 4.9x = 0).
        g_over_l: Option<Quantity>,
    },
    /// Divided by m, in the section's notation: x'' + 2bx' + a²x = 0, or
    /// x'' + a²x = 0 without damping.
    Reduce {
        /// The unknown's name.
        dependent: String,
        /// The letters.
        notation: Notation,
        /// Where the equation comes from.
        origin: Origin,
        /// b = c/(2m) and its value, unless it is the letter b itself (or
        /// there is no damping).
        b: Option<Quantity>,
        /// a² = k/m and its value, unless it is the letter a² itself.
        a2: Option<Quantity>,
        /// x'' + (c/m) x' + (k/m) x with the equation's coefficients, each
        /// term simplified (`x'' − c·x'/m + k·x/m`).
        divided: Expr,
    },
    /// Trying x = e^{st}: the characteristic equation, in letters and with
    /// the equation's numbers.
    Characteristic {
        /// The unknown's name.
        dependent: String,
        /// The letters.
        notation: Notation,
        /// Where the equation comes from.
        origin: Origin,
        /// s² + 2bs + a² with the equation's numbers.
        polynomial: Expr,
    },
    /// The roots, from s = −b ± √(b² − a²).
    Roots {
        /// The letters.
        notation: Notation,
        /// Whether there is damping (b ≠ 0).
        damped: bool,
        /// b.
        b: Quantity,
        /// b² − a².
        discriminant: Quantity,
        /// The roots.
        roots: RootsShown,
    },
    /// The regime, from c² against 4mk.
    Regime {
        /// The letters b and a are written in.
        notation: Notation,
        /// c².
        c_squared: Quantity,
        /// 4mk.
        four_mk: Quantity,
        /// The form of the roots, when decided.
        regime: Option<Regime>,
        /// What the motion is, when decided.
        motion: Option<Motion>,
        /// The period T = 2π/a of undamped motion, with the letters it is
        /// written in: (8.5.19) for the pendulum, (8.5.26) for a spring.
        period: Option<Quantity>,
        /// Where the equation comes from.
        origin: Origin,
        /// Notes about how the regime was decided.
        notes: Vec<Note>,
        /// b² − a² when it is a number though the coefficients have
        /// letters.
        whatever: Option<Whatever>,
    },
    /// The general solution, with constants C1 and C2.
    General {
        /// The unknown's name.
        dependent: String,
        /// The form of the roots.
        regime: Option<Regime>,
        /// The letters.
        notation: Notation,
        /// The general solution with the equation's numbers.
        general: Expr,
    },
    /// C1 and C2 from the initial values.
    Constants {
        /// The unknown's name.
        dependent: String,
        /// The form of the roots.
        regime: Regime,
        /// The letters.
        notation: Notation,
        /// x(0).
        x0: Expr,
        /// x'(0).
        v0: Expr,
        /// C1.
        c1: Quantity,
        /// C2.
        c2: Quantity,
    },
    /// The particular solution, as derived.
    Particular {
        /// The unknown's name.
        dependent: String,
        /// The form of the roots.
        regime: Regime,
        /// The letters.
        notation: Notation,
        /// Whether the system is released from rest (the section's case).
        from_rest: bool,
        /// The solution the steps derive.
        solution: Expr,
    },
    /// The same solution written to evaluate accurately, and why.
    Rewritten {
        /// The unknown's name.
        dependent: String,
        /// The letters.
        notation: Notation,
        /// Why and the textbook form.
        rewrite: Rewrite,
        /// The printed form.
        printed: Expr,
    },
    /// The amplitude–phase form x = R e^{−bt} cos(αt − θ).
    AmplitudePhase {
        /// The unknown's name.
        dependent: String,
        /// The letters.
        notation: Notation,
        /// α.
        alpha: Quantity,
        /// θ.
        theta: Quantity,
        /// R.
        amplitude: Quantity,
        /// θ = tan⁻¹(b/α) (the section's case) or tan⁻¹(C2/C1) (+π).
        from_rest: bool,
        /// Whether θ has π added (C1 < 0).
        shifted: bool,
        /// The form.
        form: Expr,
    },
    /// Without both initial values the constants stay arbitrary.
    NeedInitialValues,
    /// One case of a regime that depends on the coefficients.
    Case {
        /// The unknown's name.
        dependent: String,
        /// The case.
        case: Case,
    },
}

/// One step of a derivation: what it does and the section's equations it
/// cites.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// What the step does.
    pub kind: StepKind,
    /// The equations of Section 8.5 it cites, in order.
    pub cites: Vec<Citation>,
}

fn step(kind: StepKind, cites: Vec<Citation>) -> Step {
    Step { kind, cites }
}

/// The notation for a solution: the section's letters unless the equation,
/// its initial values or its `--param` names use one of them for something
/// else. The equation's own letters are never renamed; the section's
/// quantities are: b and a become β and ω0 (a step says how they map to the
/// section's), α becomes ω, θ becomes φ, and the coefficients m, c, k are
/// named in words (see [`Notation::coefficients`]).
pub fn notation(solution: &Solution) -> Notation {
    let mut used: BTreeSet<String> = solution.equation.lhs.symbols();
    used.extend(solution.equation.rhs.symbols());
    for e in [&solution.x0, &solution.v0].into_iter().flatten() {
        used.extend(e.symbols());
    }
    used.insert(solution.form.dependent.clone());
    let q = &solution.q;
    let form = &solution.form;
    // A letter given a value by `--param` is used in the role it has in the
    // equation as typed: the section's letter of the same name must be
    // that same quantity (`--param b=1` for x'' + 2b x' + a² x = 0), not
    // another one (`--param b=2` for x'' + a x' + b x = 0, whose section's
    // b is a/2 = 3/2 when a = 3).
    let same = |name: &str, quantity: &Expr, own: Expr| {
        if quantity == &own {
            return true;
        }
        match solution.params.get(name) {
            Some(value) => {
                let given = BTreeMap::from([(name.to_string(), value.clone())]);
                tidy(&own.substitute(&given)) == tidy(quantity)
            }
            None => !used.contains(name),
        }
    };
    // b and a are the section's when unused, or used exactly as the section
    // uses them (x'' + 2b x' + a² x = 0).
    let b_ok = same("b", &q.b, Expr::sym("b"));
    let a_ok = same("a", &q.a2, Expr::pow(Expr::sym("a"), Expr::int(2)));
    let (b, a) = if b_ok && a_ok {
        ("b", "a")
    } else {
        ("β", "ω0")
    };
    let coefficients = same("m", &form.m, Expr::sym("m"))
        && same("c", &form.c, Expr::sym("c"))
        && same("k", &form.k, Expr::sym("k"));
    Notation {
        b: b.to_string(),
        a: a.to_string(),
        alpha: if used.contains("α") { "ω" } else { "α" }.to_string(),
        theta: if used.contains("θ") { "φ" } else { "θ" }.to_string(),
        coefficients,
        pendulum: origin(solution) == Origin::Pendulum && g_and_l_agree(&used, &q.a2),
    }
}

/// Whether the equation's own g and l (if it has them) are the section's in
/// its g/l: g only in the numerator of a², l only in its denominator
/// (g/l, g/L, g/2, 9.8/l), never l/g or g·l.
fn g_and_l_agree(used: &BTreeSet<String>, a2: &Expr) -> bool {
    let a2 = tidy(a2);
    let factors = match &a2 {
        Expr::Mul(xs) => xs.clone(),
        other => vec![other.clone()],
    };
    // A letter's power in a², and whether another letter is in it with an
    // exponent of that sign.
    let exponent = |f: &Expr| match f {
        Expr::Sym(name) => Some((name.to_string(), 1)),
        Expr::Pow(b, x) => match (&**b, &**x) {
            (Expr::Sym(name), Expr::Num(n)) if n.is_negative() => Some((name.to_string(), -1)),
            (Expr::Sym(name), _) => Some((name.to_string(), 1)),
            _ => None,
        },
        _ => None,
    };
    let powers: Vec<(String, i32)> = factors.iter().filter_map(exponent).collect();
    let alone = |letter: &str, sign: i32| {
        powers.contains(&(letter.to_string(), sign))
            && powers.iter().all(|(name, s)| name == letter || *s != sign)
    };
    (!used.contains("g") || alone("g", 1)) && (!used.contains("l") || alone("l", -1))
}

fn origin(solution: &Solution) -> Origin {
    if !solution.form.linearised.is_empty() || solution.model == super::Model::Pendulum {
        Origin::Pendulum
    } else if solution.form.c.is_zero() {
        Origin::Spring
    } else {
        Origin::Damped
    }
}

/// A quantity unless it is its own letter (`b = c/(2m)` is not worth
/// showing when the value is c/(2m), or b itself).
fn unless(q: Quantity, letters: &[Expr]) -> Option<Quantity> {
    (!letters.contains(&q.value)).then_some(q)
}

/// Builds the steps for a solution.
pub fn derive(solution: &Solution) -> Vec<Step> {
    let form = &solution.form;
    let q = &solution.q;
    let x = form.dependent.clone();
    let notation = notation(solution);
    let origin = origin(solution);
    let mut steps = Vec::new();
    // The pendulum's values with g/l kept whole, as the section writes them
    // (a display form only: see `pendulum.rs`).
    let book = super::pendulum::BookForm::of(solution);
    let shown = |e: &Expr| book.as_ref().map_or_else(|| e.clone(), |b| b.show(e));
    let quantity = |e: &Expr| {
        let q = Quantity::of(e);
        Quantity {
            value: shown(&q.value),
            ..q
        }
    };
    let shown_equation = |e: &Equation| Equation {
        lhs: shown(&e.lhs),
        rhs: shown(&e.rhs),
        dependent: e.dependent.clone(),
    };
    let negated = form
        .negated
        .then(|| shown(&negated_terms(&solution.equation)));
    let negate_step = |steps: &mut Vec<Step>| {
        if let Some(result) = &negated {
            steps.push(step(
                StepKind::Negate {
                    dependent: x.clone(),
                    equation: shown_equation(&solution.equation),
                    result: result.clone(),
                },
                Vec::new(),
            ));
        }
    };

    if form.linearised.is_empty() {
        negate_step(&mut steps);
    } else {
        // The section's numbers belong to the pendulum's sin x; another
        // f(x) with f(0) = 0 is linearised the same way, without them.
        let sine = form.linearised.iter().any(|(term, _)| contains_sine(term));
        steps.push(step(
            StepKind::Nonlinear {
                equation: shown_equation(&solution.equation),
            },
            if sine {
                vec![citation::PENDULUM]
            } else {
                Vec::new()
            },
        ));
        negate_step(&mut steps);
        for (term, coefficient) in &form.linearised {
            let linear = tidy(&Expr::times(coefficient.clone(), Expr::Deriv(x.clone(), 0)));
            let result = Expr::add(vec![
                Expr::times(form.m.clone(), Expr::Deriv(x.clone(), 2)),
                Expr::times(form.c.clone(), Expr::Deriv(x.clone(), 1)),
                Expr::times(form.k.clone(), Expr::Deriv(x.clone(), 0)),
            ]);
            steps.push(step(
                StepKind::Linearise {
                    dependent: x.clone(),
                    // Read after a multiplication by −1, the term is
                    // −(−sin x) as built: written simplified, sin x.
                    term: shown(&if form.negated {
                        crate::symbolic::simplify::simplify(term)
                    } else {
                        term.clone()
                    }),
                    linear: shown(&linear),
                    result: shown(&crate::symbolic::simplify::simplify(&result)),
                },
                if contains_sine(term) {
                    vec![citation::SMALL_ANGLE, citation::LINEARISED_PENDULUM]
                } else {
                    Vec::new()
                },
            ));
        }
    }

    // `m = m, c = c, k = k` says nothing: a coefficient that is its own
    // letter is left out.
    let coefficients = [("m", &form.m), ("c", &form.c), ("k", &form.k)]
        .into_iter()
        .filter(|(letter, value)| **value != Expr::sym(letter))
        .map(|(letter, value)| (letter, Quantity::of(value)))
        .collect();
    let (lhs, rhs) = if let (true, Some(result)) = (form.linearised.is_empty(), &negated) {
        (result.clone(), Expr::int(0))
    } else if form.linearised.is_empty() {
        (solution.equation.lhs.clone(), solution.equation.rhs.clone())
    } else {
        (
            crate::symbolic::simplify::simplify(&Expr::add(vec![
                Expr::times(form.m.clone(), Expr::Deriv(x.clone(), 2)),
                Expr::times(form.c.clone(), Expr::Deriv(x.clone(), 1)),
                Expr::times(form.k.clone(), Expr::Deriv(x.clone(), 0)),
            ])),
            Expr::int(0),
        )
    };
    // Without the step that writes g/l as a², the pendulum's own g/l is
    // said with its equation.
    let g_over_l = (notation.pendulum
        && tidy(&q.a2) != tidy(&Expr::div(Expr::sym("g"), Expr::sym("l"))))
    .then(|| quantity(&q.a2));
    steps.push(step(
        StepKind::Equation {
            dependent: x.clone(),
            notation: notation.clone(),
            lhs: shown(&lhs),
            rhs: shown(&rhs),
            coefficients,
            origin,
            g_over_l,
        },
        match origin {
            Origin::Damped => vec![citation::DAMPED],
            // Told it is the pendulum: the section's linearised equation.
            // Linearised here, the step before has cited it already.
            Origin::Pendulum if form.linearised.is_empty() => {
                vec![citation::LINEARISED_PENDULUM]
            }
            _ => Vec::new(),
        },
    ));

    let letter_b = [
        notation.b(),
        Expr::div(Expr::sym("c"), Expr::times(Expr::int(2), Expr::sym("m"))),
    ];
    let letter_a2 = [notation.a2(), Expr::div(Expr::sym("k"), Expr::sym("m"))];
    let simplified = |e: Expr| crate::symbolic::simplify::simplify(&e);
    let letter_b = letter_b.map(simplified);
    let letter_a2 = letter_a2.map(simplified);
    // Without the letters m, c, k the value is the only way the steps
    // show b and a², so it is shown even when it reads c/(2m).
    let unless = |q: Quantity, letters: &[Expr]| {
        if notation.coefficients {
            unless(q, letters)
        } else {
            Some(q)
        }
    };
    // The section writes the pendulum's g/l as it is: no a² (see
    // `Notation::pendulum`).
    if !notation.pendulum {
        steps.push(step(
            StepKind::Reduce {
                dependent: x.clone(),
                notation: notation.clone(),
                origin,
                b: if q.b.is_zero() {
                    None
                } else {
                    unless(Quantity::of(&q.b), &letter_b)
                },
                a2: unless(Quantity::of(&q.a2), &letter_a2),
                divided: solution.divided(),
            },
            match origin {
                Origin::Damped => vec![citation::DIVIDED_BY_M, citation::REDUCED_FORM],
                Origin::Spring => vec![citation::SPRING],
                Origin::Pendulum => Vec::new(),
            },
        ));
    }

    steps.push(step(
        StepKind::Characteristic {
            dependent: x.clone(),
            notation: notation.clone(),
            origin,
            polynomial: shown(&solution.characteristic()),
        },
        match origin {
            Origin::Damped => vec![citation::CHARACTERISTIC],
            Origin::Pendulum => vec![citation::PENDULUM_CHARACTERISTIC],
            Origin::Spring => Vec::new(),
        },
    ));

    let damped = !q.b.is_zero();
    let roots = roots_shown(solution, &shown);
    let complex = matches!(roots, RootsShown::Complex { .. });
    steps.push(step(
        StepKind::Roots {
            notation: notation.clone(),
            damped,
            b: Quantity::of(&q.b),
            discriminant: Quantity::of(&q.discriminant),
            roots,
        },
        match (damped, complex) {
            (true, true) => vec![citation::ROOTS, citation::COMPLEX_ROOTS],
            (true, false) => vec![citation::ROOTS],
            (false, _) => Vec::new(),
        },
    ));

    let period = (solution.regime == Some(Regime::Undamped) && solution.oscillator).then(|| {
        match &book {
            // 2π√(l/g) as (8.5.19) writes it: tidied without the solver's
            // positive letters, 2π/√(g/l) would stay as it is.
            Some(book) => Quantity {
                rel: crate::symbolic::formula::Rel::Eq,
                value: book.period(),
            },
            None => Quantity::of(&Expr::div(
                Expr::times(Expr::int(2), Expr::pi()),
                Expr::sqrt(q.a2.clone()),
            )),
        }
    });
    let notes: Vec<Note> = solution
        .notes
        .iter()
        .filter(|n| !matches!(n, Note::Linearised))
        .cloned()
        .collect();
    let mut letters: BTreeSet<String> = form.m.symbols();
    letters.extend(form.c.symbols());
    letters.extend(form.k.symbols());
    let whatever = match solution.decision.sign() {
        Some(sign) if q.discriminant.is_constant() && !letters.is_empty() => Some(Whatever {
            b_squared: q.b_squared.clone(),
            a2: q.a2.clone(),
            difference: Quantity::of(&q.discriminant),
            sign,
            letters: letters.into_iter().collect(),
            cases: solution
                .cases
                .iter()
                .map(|c| (c.condition.clone(), c.motion))
                .collect(),
        }),
        _ => None,
    };
    steps.push(step(
        StepKind::Regime {
            notation: notation.clone(),
            c_squared: Quantity::of(&q.c_squared),
            four_mk: Quantity::of(&q.four_mk),
            regime: solution.regime,
            motion: solution.motion,
            period: period.clone(),
            origin,
            notes,
            whatever,
        },
        match (&period, origin) {
            (Some(_), Origin::Pendulum) => vec![citation::PENDULUM_PERIOD],
            (Some(_), _) => vec![citation::SPRING_PERIOD],
            _ => Vec::new(),
        },
    ));

    if solution.regime.is_some() {
        steps.push(step(
            StepKind::General {
                dependent: x.clone(),
                regime: solution.regime,
                notation: notation.clone(),
                general: shown(&solution.general),
            },
            match solution.regime {
                Some(Regime::Overdamped) => vec![citation::OVERDAMPED_GENERAL],
                Some(Regime::Underdamped) => vec![citation::UNDERDAMPED_GENERAL],
                _ => Vec::new(),
            },
        ));
    }

    match (&solution.x0, &solution.v0, solution.regime) {
        (Some(x0), Some(v0), Some(regime)) => {
            if let Some((c1, c2)) = &solution.constants {
                steps.push(step(
                    StepKind::Constants {
                        dependent: x.clone(),
                        regime,
                        notation: notation.clone(),
                        x0: x0.clone(),
                        v0: v0.clone(),
                        c1: quantity(c1),
                        c2: quantity(c2),
                    },
                    Vec::new(),
                ));
            }
            let derived = solution
                .rewrite
                .as_ref()
                .map(|r| r.textbook.clone())
                .or_else(|| solution.particular.clone());
            if let Some(derived) = derived {
                steps.push(step(
                    StepKind::Particular {
                        dependent: x.clone(),
                        regime,
                        notation: notation.clone(),
                        from_rest: v0.is_zero(),
                        solution: shown(&derived),
                    },
                    particular_cites(regime, origin),
                ));
            }
            if let (Some(rewrite), Some(printed)) = (&solution.rewrite, &solution.particular) {
                steps.push(step(
                    StepKind::Rewritten {
                        dependent: x.clone(),
                        notation: notation.clone(),
                        rewrite: rewrite.clone(),
                        printed: printed.clone(),
                    },
                    Vec::new(),
                ));
            }
            if let (Some(ap), Some(alpha)) = (&solution.amplitude_phase, &solution.frequency) {
                let shifted = matches!(&ap.theta, Expr::Add(xs) if xs.contains(&Expr::pi()));
                steps.push(step(
                    StepKind::AmplitudePhase {
                        dependent: x.clone(),
                        notation: notation.clone(),
                        alpha: quantity(alpha),
                        theta: quantity(&ap.theta),
                        amplitude: quantity(&ap.amplitude),
                        from_rest: ap.from_rest,
                        shifted,
                        form: shown(&ap.form),
                    },
                    if ap.from_rest {
                        vec![citation::PHASE, citation::AMPLITUDE_PHASE]
                    } else {
                        vec![citation::AMPLITUDE_PHASE]
                    },
                ));
            }
        }
        (_, _, Some(_)) => steps.push(step(StepKind::NeedInitialValues, Vec::new())),
        _ => {}
    }

    for case in &solution.cases {
        steps.push(step(
            StepKind::Case {
                dependent: x.clone(),
                case: case.clone(),
            },
            Vec::new(),
        ));
    }
    steps
}

/// −(lhs − rhs) term by term, in the order typed: `-m x'' - c x' - k x = 0`
/// is `m x'' + c x' + k x`, `-m x'' = c x' + k x` also.
fn negated_terms(equation: &Equation) -> Expr {
    let terms = |e: &Expr| match e {
        Expr::Add(xs) => xs.clone(),
        other => vec![other.clone()],
    };
    let simplify = crate::symbolic::simplify::simplify;
    let mut out: Vec<Expr> = terms(&equation.lhs)
        .into_iter()
        .map(|t| simplify(&Expr::neg(t)))
        .collect();
    out.extend(terms(&equation.rhs).iter().map(simplify));
    out.retain(|t| !t.is_zero());
    Expr::add(out)
}

fn contains_sine(e: &Expr) -> bool {
    let mut found = false;
    e.visit(&mut |n| {
        if matches!(n, Expr::Call(crate::symbolic::Func::Sin, _)) {
            found = true;
        }
    });
    found
}

fn particular_cites(regime: Regime, origin: Origin) -> Vec<Citation> {
    match (regime, origin) {
        (Regime::Overdamped, _) => vec![citation::OVERDAMPED_SOLUTION],
        (Regime::CriticallyDamped, _) => vec![citation::CRITICAL_SOLUTION],
        (Regime::Underdamped, _) => vec![citation::UNDERDAMPED_SOLUTION],
        (Regime::Undamped, Origin::Pendulum) => vec![citation::PENDULUM_SOLUTION],
        (Regime::Undamped, _) => vec![citation::SPRING_SOLUTION],
    }
}

/// The roots as a step shows them: exact, or rounded when the input had
/// decimals.
fn roots_shown(solution: &Solution, display: &dyn Fn(&Expr) -> Expr) -> RootsShown {
    let Some([r1, r2]) = &solution.roots else {
        return RootsShown::Depends;
    };
    let inexact = super::regime::has_decimal(&r1.re) || super::regime::has_decimal(&r1.im);
    let shown = |e: &Expr| {
        if inexact {
            let v = super::model::value(e).unwrap_or(f64::NAN);
            match super::model::rounded(v) {
                Some(n) => Quantity {
                    rel: crate::symbolic::formula::Rel::Approx,
                    value: n,
                },
                None => Quantity::of(e),
            }
        } else {
            let q = Quantity::of(e);
            Quantity {
                value: display(&q.value),
                ..q
            }
        }
    };
    if r1.im.is_zero() && r1.re == r2.re {
        return RootsShown::Double(shown(&r1.re));
    }
    if r1.im.is_zero() {
        return RootsShown::Distinct(shown(&r1.re), shown(&r2.re));
    }
    RootsShown::Complex {
        re: shown(&r2.re),
        im: shown(&r2.im),
    }
}

/// The formula of a root for display: `−2 − √2`, or `−1/2 ± (√7/2)i`.
pub fn root_formula(re: &Expr, im: &Expr, plus_minus: bool) -> Formula {
    if im.is_zero() {
        Formula::Expr(re.clone())
    } else {
        Formula::Complex {
            re: re.clone(),
            im: im.clone(),
            plus_minus,
        }
    }
}
