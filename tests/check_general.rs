//! `check` without initial values (general solutions with arbitrary
//! constants), and formula answers off by a constant factor.

use oscillate::check::general::check_general;
use oscillate::check::{Feedback, FeedbackPolicy, Finding};
use oscillate::ode::Regime;
use oscillate::render::prose::feedback::lines;
use oscillate::render::text::markup;

#[track_caller]
fn general(equation: &str, answer: &str) -> oscillate::check::Outcome {
    check_general(equation, &[], answer, 1e-3, &["test", equation, answer])
        .expect("the equation is solvable")
}

#[test]
fn right_general_solutions() {
    for (equation, answer) in [
        (
            "5x'' + 20x' + 10x = 0",
            "C1 e^((-2+sqrt(2))t) + C2 e^((-2-sqrt(2))t)",
        ),
        ("x'' + 4x' + 4x = 0", "(A + B t) e^(-2t)"),
        ("x'' + 4x = 0", "x(t) = c1 cos(2t) + c2 sin(2t)"),
        ("m x'' + k x = 0", "A cos(sqrt(k/m) t) + B sin(sqrt(k/m) t)"),
        ("5x'' + 5x' + 10x = 0", "R e^(-t/2) cos(sqrt(7) t/2 - phi)"),
        // Typed without spaces: A·cos and B·sin, not arccos.
        ("x'' + 4x = 0", "Acos(2t) + Bsin(2t)"),
        ("x'' + 2x' + 5x = 0", "e^(-t)(Acos(2t) + Bsin(2t))"),
    ] {
        let outcome = general(equation, answer);
        assert!(
            outcome.correct,
            "{equation}: {answer}: {:?}",
            outcome.feedback
        );
        assert_eq!(outcome.score, 1.0);
    }
}

#[test]
fn wrong_general_solutions_say_why() {
    let o = general("x'' + 4x' + 4x = 0", "C1 e^(-2t) + C2 e^(-2t)");
    assert!(!o.correct);
    assert!(
        matches!(
            o.feedback.as_slice(),
            [Feedback::DependentTerms {
                regime: Some(Regime::CriticallyDamped),
                ..
            }]
        ),
        "{:?}",
        o.feedback
    );
    let o = general("x'' + 4x = 0", "A cos(2t)");
    assert!(!o.correct);
    assert!(o.feedback.contains(&Feedback::TooFewConstants {
        found: 1,
        letters: Vec::new()
    }));
    let o = general("x'' + 4x = 0", "C1 e^(-t) + C2");
    assert!(!o.correct);
    assert!(o.checks.iter().any(|c| c.kind.name() == "ode" && !c.passed));
    // The roots are named under `full` only.
    let said = |policy| -> String {
        lines(&o.feedback, o.correct, policy)
            .iter()
            .map(markup)
            .collect::<Vec<_>>()
            .join(" ")
    };
    assert!(
        said(FeedbackPolicy::Full).contains("(here 0 ± 2i)"),
        "{}",
        said(FeedbackPolicy::Full)
    );
    assert!(!said(FeedbackPolicy::Hint).contains("2i"));
    let o = general("x'' + 4x = 0", "C1 cos(2t");
    assert!(!o.correct);
    assert!(matches!(o.feedback[0], Feedback::Unreadable { .. }));
}

/// A term too small to see over the horizon that grows past it makes a
/// general solution wrong too (its residual past the horizon).
#[test]
fn general_solutions_with_a_term_that_grows_later_are_wrong() {
    for answer in [
        "(A + B t) e^(-2t) + exp(t - 60)",
        "(A + B t) e^(-2t) + 1e-30 cosh(t)",
    ] {
        let o = general("x'' + 4x' + 4x = 0", answer);
        assert!(!o.correct, "{answer}: {o:#?}");
        assert!(
            o.checks.iter().any(|c| c.kind.name() == "ode" && !c.passed),
            "{answer}: {o:#?}"
        );
    }
    let o = general(
        "x'' + 5x' + 4x = 0",
        "e^(-5t/2)(A cosh(3t/2) + B sinh(3t/2))",
    );
    assert!(o.correct, "{o:#?}");
}

/// A wrong answer whose terms overflow a double within the horizon is wrong:
/// its residual is not a finite number. (It was taken as ∞/∞ = NaN, which the
/// worst-of-the-draws ignored, and these passed as right.) The right
/// solutions of the same stiff equations, whose factors overflow a double
/// while their products do not, stay right.
#[test]
fn general_answers_that_overflow_are_wrong() {
    for (equation, answer) in [
        ("x'' + 100x' + x = 0", "C1 e^(-2t) + C2 e^(2t)"),
        ("x'' + 100x' + x = 0", "C1 e^(2t) + C2 e^(3t)"),
        ("x'' + 100x' + x = 0", "C1 cosh(2t) + C2 sinh(2t)"),
        ("x'' + 10000x' + x = 0", "C1 e^(-10000t) + C2 e^(t)"),
    ] {
        let o = general(equation, answer);
        assert!(!o.correct, "{equation}: {answer}: {o:#?}");
        assert!(
            o.checks.iter().any(|c| c.kind.name() == "ode" && !c.passed),
            "{equation}: {answer}: {o:#?}"
        );
    }
    for (equation, answer) in [
        (
            "x'' + 100x' + x = 0",
            "C1 e^((-50 + sqrt(2499))t) + C2 e^((-50 - sqrt(2499))t)",
        ),
        (
            "x'' + 100x' + x = 0",
            "e^(-50t)(C1 cosh(sqrt(2499) t) + C2 sinh(sqrt(2499) t))",
        ),
        (
            "x'' + 100x' + x = 0",
            "e^(-50t)(C1 cosh(49.99t) + C2 sinh(49.99t))",
        ),
        (
            "x'' + 10000x' + x = 0",
            "e^(-5000t)(C1 cosh(sqrt(24999999) t) + C2 sinh(sqrt(24999999) t))",
        ),
        (
            "x'' + 10000x' + x = 0",
            "C1 e^((-5000 + sqrt(24999999))t) + C2 e^((-5000 - sqrt(24999999))t)",
        ),
    ] {
        let o = general(equation, answer);
        assert!(o.correct, "{equation}: {answer}: {o:#?}");
    }
}

/// Each constant is also drawn alone, so each term must solve the equation on
/// its own scale: a slow mode that is wrong is not hidden by a fast one far
/// larger (the residual is relative to the draw's largest terms).
#[test]
fn general_answers_with_a_wrong_slow_root_are_wrong() {
    // s^2 + 29s + 13 = 0: -28.5446 and -0.455428.
    let eq = "x'' + 29x' + 13x = 0";
    for answer in [
        "C1 e^(-28.545t) + C2 e^(-0.43t)",
        "C1 e^(-0.43t) + C2 e^(-28.545t)",
        "A e^(-28.5446t) + B e^(-0.44t)",
    ] {
        let o = general(eq, answer);
        assert!(!o.correct, "{answer}: {o:#?}");
        assert!(
            o.checks.iter().any(|c| c.kind.name() == "ode" && !c.passed),
            "{answer}: {o:#?}"
        );
    }
    for answer in [
        "C1 e^((-29 + sqrt(789))t/2) + C2 e^((-29 - sqrt(789))t/2)",
        "C1 e^(-28.5446t) + C2 e^(-0.455428t)",
        "C1 e^(-28.54t) + C2 e^(-0.4554t)",
        "e^(-29t/2)(A cosh(sqrt(789) t/2) + B sinh(sqrt(789) t/2))",
    ] {
        let o = general(eq, answer);
        assert!(o.correct, "{answer}: {o:#?}");
    }
    // Three orders of magnitude apart: -999.999 and -0.001000001.
    let o = general("x'' + 1000x' + x = 0", "C1 e^(-1000t) + C2 e^(-0.0011t)");
    assert!(!o.correct, "{o:#?}");
    let o = general("x'' + 1000x' + x = 0", "C1 e^(-999.999t) + C2 e^(-0.001t)");
    assert!(o.correct, "{o:#?}");
    // Constants that enter nonlinearly, undamped motions (x and x'' through
    // zero together) and a constant that cannot be 0 (its draw alone is
    // undefined and left to the random draws) stay right.
    for (equation, answer) in [
        ("5x'' + 5x' + 10x = 0", "R e^(-t/2) cos(sqrt(7) t/2 - phi)"),
        ("x'' + 4x' + 4x = 0", "(A + B t) e^(-2t)"),
        ("x'' + 4x = 0", "A cos(2t) + B sin(2t)"),
        ("x'' + 4x = 0", "R sin(2t + phi)"),
    ] {
        let o = general(equation, answer);
        assert!(o.correct, "{equation}: {answer}: {o:#?}");
    }
    // A constant that cannot be 0 (its draw alone is undefined and left to
    // the random draws) solves the equation, but 1/C2 is never 0: e^(−2t)
    // alone (x(0) = 1, x'(0) = −2) is no value of its constants.
    let o = general("x'' + 4x' + 4x = 0", "C1 e^(-2t) + t e^(-2t)/C2");
    assert!(passed(&o, "ode"), "{o:#?}");
    assert!(!o.correct, "{o:#?}");
    assert_eq!(missed(&o), Some((1.0, -2.0)), "{o:#?}");
}

#[test]
fn the_command_checks_general_solutions_without_initial_values() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_oscillate"))
        .args([
            "check",
            "x'' + 4x = 0",
            "--answer",
            "C1 cos(2t) + C2 sin(2t)",
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["correct"], true);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_oscillate"))
        .args(["check", "x'' + 4x = 0", "--answer", "cos(2t)", "--x0", "1"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(2),
        "only one initial value is bad input"
    );
}

#[test]
fn formulas_off_by_a_constant_factor_say_so() {
    use oscillate::check::formula::PreparedFormula;
    use std::collections::BTreeMap;
    let variables = BTreeMap::from([
        ("m".to_string(), (1.0, 10.0)),
        ("k".to_string(), (1.0, 10.0)),
        ("c".to_string(), (0.0, 2.0)),
    ]);
    let f = PreparedFormula::prepare(
        "2*pi/sqrt(k/m - c^2/(4*m^2))",
        &variables,
        Some("c^2 < 4*m*k"),
        1e-6,
        &["t", "T"],
    )
    .unwrap();
    let o = f.check("1/sqrt(k/m - c^2/(4*m^2))");
    assert!(!o.correct);
    let first = |o: &oscillate::check::Outcome| {
        markup(&lines(&o.feedback, o.correct, FeedbackPolicy::Hint)[0])
    };
    assert!(first(&o).contains("1/(2π) times"), "{:?}", o.feedback);
    let o = f.check("-2*pi/sqrt(k/m - c^2/(4*m^2))");
    assert!(first(&o).contains("the sign is wrong"), "{:?}", o.feedback);
    assert!(f.check("2 pi / sqrt(k/m - c^2/(4m^2))").correct);
}

/// The feedback lines of `o` under `policy`, joined.
fn said(o: &oscillate::check::Outcome, policy: FeedbackPolicy) -> String {
    lines(&o.feedback, o.correct, policy)
        .iter()
        .map(markup)
        .collect::<Vec<_>>()
        .join("\n")
}

/// A term that does not solve the equation loses the rank as well
/// (t²e^(−t) and its derivative are 0 at t = 0), but its terms are not
/// multiples of one another: the feedback names the term that fails, and
/// says nothing of dependence.
#[test]
fn a_term_that_is_no_solution_is_named_and_not_called_dependent() {
    let o = general("x'' + 2x' + x = 0", "C1 e^(-t) + C2 t^2 e^(-t)");
    assert!(!o.correct);
    assert!(o.checks.iter().any(|c| c.kind.name() == "ode" && !c.passed));
    assert!(o
        .checks
        .iter()
        .any(|c| c.kind.name() == "general" && !c.passed));
    assert!(
        o.feedback.contains(&Feedback::FailingTerm {
            constant: "C2".to_string(),
            term: Some("C2*t^2*exp(-t)".to_string()),
        }),
        "{:?}",
        o.feedback
    );
    assert!(!o
        .feedback
        .iter()
        .any(|f| matches!(f, Feedback::DependentTerms { .. })));
    for policy in [FeedbackPolicy::Hint, FeedbackPolicy::Full] {
        let text = said(&o, policy);
        assert!(
            text.contains(
                "the term `C2*t^2*exp(-t)` does not solve the equation on its own (with the other constants 0): every term of a general solution must"
            ),
            "{text}"
        );
        assert!(
            !text.contains("not independent") && !text.contains("multiple"),
            "{text}"
        );
        assert!(!text.contains("double root"), "{text}");
    }
    // A term inside a product is named by its constant.
    let o = general("x'' + 2x' + x = 0", "(C1 + C2 t^2) e^(-t)");
    assert!(said(&o, FeedbackPolicy::Hint)
        .contains("with the other constants 0, the part with C2 does not solve the equation"));
    // When every term fails, the line that the answer is no solution says it.
    let o = general("x'' + 2x' + x = 0", "C1 e^(t) + C2 e^(2t)");
    assert!(!o
        .feedback
        .iter()
        .any(|f| matches!(f, Feedback::FailingTerm { .. })));
}

/// Terms that are multiples of one another are told the independent pair of
/// the equation's own regime, with its numbers, under `full`; under `hint`
/// the three pairs side by side, which does not give the regime away.
/// What `hint` says of dependent terms, whatever the regime.
const HINT_PAIRS: &str = "the pair depends on the roots of s² + 2bs + a² = 0: C1·e^(s1·t) + C2·e^(s2·t) for two real roots, C1·e^(st) + C2·t·e^(st) for a double root, e^(−bt)·(C1·cos(αt) + C2·sin(αt)) for complex roots −b ± iα (a cosine and a sine of the same frequency)";

#[test]
fn dependent_terms_are_told_the_pair_of_their_regime() {
    let lead = "your terms are multiples of one another, so the constants do not reach every initial state x(0), x'(0): a general solution is a combination of two independent solutions; ";
    for (equation, answer, hint, full) in [
        (
            "x'' + 4x = 0",
            "A cos(2t) + B cos(-2t)",
            "for the roots ±ia use C1·cos(at) + C2·sin(at), a cosine and a sine of the same frequency",
            " (here a = 2)",
        ),
        (
            "x'' + 2x' + 5x = 0",
            "C1 e^(-t) cos(2t) + C2 e^(-t) cos(2t)",
            "for the roots −b ± iα use e^(−bt)·(C1·cos(αt) + C2·sin(αt)), a cosine and a sine of the same frequency with the same decay",
            " (here b = 1, α = 2)",
        ),
        (
            "x'' + 3x' + 2x = 0",
            "C1 e^(-t) + C2 e^(-t)",
            "for the two real roots s1 and s2 use C1·e^(s1·t) + C2·e^(s2·t), two different exponentials",
            " (here s1 = -2, s2 = -1)",
        ),
        (
            "x'' + 4x' + 4x = 0",
            "C1 e^(-2t) + C2 e^(-2t)",
            "for the double root s use C1·e^(st) + C2·t·e^(st), the exponential and t times it",
            " (here s = -2)",
        ),
    ] {
        let o = general(equation, answer);
        assert!(!o.correct, "{equation}: {answer}");
        let (h, f) = (said(&o, FeedbackPolicy::Hint), said(&o, FeedbackPolicy::Full));
        assert_eq!(h, format!("{lead}{HINT_PAIRS}"), "{equation}: {answer}");
        assert_eq!(f, format!("{lead}{hint}{full}"), "{equation}: {answer}");
        // The old advice, a double root whatever the roots, is gone.
        if !equation.contains("4x' + 4x") {
            assert!(!f.contains("double root"), "{f}");
        }
        assert!(!h.contains("not independent"), "{h}");
    }
}

/// Whether the check named `name` passed.
fn passed(o: &oscillate::check::Outcome, name: &str) -> bool {
    o.checks.iter().any(|c| c.kind.name() == name && c.passed)
}

/// The initial state the general check's search missed, if it did.
fn missed(o: &oscillate::check::Outcome) -> Option<(f64, f64)> {
    o.feedback.iter().find_map(|f| match f {
        Feedback::Unreachable { missed, .. } => Some(*missed),
        _ => None,
    })
}

/// How many initial states the general check searched for (`None`: the rank
/// decided alone).
fn tried(o: &oscillate::check::Outcome) -> Option<usize> {
    o.checks.iter().find_map(|c| match c.finding {
        Finding::Reach { tried, .. } => tried,
        _ => None,
    })
}

/// The overdamped equation of the examples: roots −1 and −2.
const OVERDAMPED: &str = "x'' + 3x' + 2x = 0";

/// Constants that enter nonlinearly with a restricted image solve the
/// equation and have rank 2 at almost every point, but miss initial states:
/// each is wrong, with the state it misses, and the form that restricts it
/// when a constant enters only through one (C1 only as C1²).
#[test]
fn general_answers_whose_constants_miss_initial_states_are_wrong() {
    use oscillate::check::Range;
    for (answer, state, restricted) in [
        (
            "C1^2*exp(-t) + C2*exp(-2t)",
            (-1.0, 0.0),
            Some(("C1^2", Range::NonNegative)),
        ),
        (
            "exp(C1)*exp(-t) + C2*exp(-2t)",
            (-1.0, 0.0),
            Some(("exp(C1)", Range::Positive)),
        ),
        (
            "abs(C1)*exp(-t) + C2*exp(-2t)",
            (-1.0, 0.0),
            Some(("abs(C1)", Range::NonNegative)),
        ),
        (
            "(C1^2 + 1)*exp(-t) + C2*exp(-2t)",
            (-1.0, 0.0),
            Some(("C1^2", Range::NonNegative)),
        ),
        // Bounded: e^(−t)'s coefficient is 2 at x(0) = 1, x'(0) = 0.
        (
            "sin(C1)*exp(-t) + C2*exp(-2t)",
            (1.0, 0.0),
            Some(("sin(C1)", Range::UnitInterval)),
        ),
        (
            "cosh(C1)*exp(-t) + C2*exp(-2t)",
            (-1.0, 0.0),
            Some(("cosh(C1)", Range::AtLeastOne)),
        ),
        (
            "C1^2*exp(-t) + C2^2*exp(-2t)",
            (1.0, 0.0),
            Some(("C1^2", Range::NonNegative)),
        ),
        // Not through one form of C1 alone: the generic sentence.
        ("(C1 + C2)^2*exp(-t) + C2*exp(-2t)", (-1.0, 0.0), None),
        ("e^(-t + C1) + C2 e^(-2t)", (-1.0, 0.0), None),
        // Everything but a line: e^(−2t) alone needs C1 = 0 and C1·C2 = 1.
        ("C1*exp(-t) + C1*C2*exp(-2t)", (1.0, -2.0), None),
    ] {
        let o = general(OVERDAMPED, answer);
        assert!(!o.correct, "{answer}: {o:#?}");
        assert_eq!(o.score, 0.0);
        assert!(passed(&o, "ode"), "{answer}: {o:#?}");
        assert!(!passed(&o, "general"), "{answer}: {o:#?}");
        let Some(Feedback::Unreachable {
            constants,
            dependent,
            missed,
            restricted: named,
        }) = o
            .feedback
            .iter()
            .find(|f| matches!(f, Feedback::Unreachable { .. }))
        else {
            panic!("{answer}: {:?}", o.feedback)
        };
        assert_eq!(constants, &["C1", "C2"], "{answer}");
        assert_eq!(dependent, "x");
        assert_eq!(*missed, state, "{answer}");
        match restricted {
            Some((form, range)) => {
                assert_eq!(named[0].constant, "C1", "{answer}");
                assert_eq!((named[0].form.as_str(), named[0].range), (form, range));
            }
            None => assert!(named.is_empty(), "{answer}: {named:?}"),
        }
        // Never told its terms are multiples of one another, or that it
        // fails the equation.
        assert_eq!(o.feedback.len(), 1, "{answer}: {:?}", o.feedback);
        assert!(tried(&o).is_some());
    }
    // Two restricted constants are both named.
    let o = general(OVERDAMPED, "C1^2*exp(-t) + C2^2*exp(-2t)");
    assert!(said(&o, FeedbackPolicy::Hint).contains(
        "(C1 enters only as `C1^2`, which is never negative; C2 enters only as `C2^2`, which is never negative)"
    ));
    // Amplitude and phase of the wrong kind: cosh covers only the states
    // between the two modes.
    let o = general("x'' - x = 0", "A cosh(t + B)");
    assert!(!o.correct && passed(&o, "ode"), "{o:#?}");
    assert_eq!(missed(&o), Some((0.0, 1.0)));
}

/// What the student is told of missed states: the state, the form when it
/// is known, and how a general solution is built, the same under `hint` and
/// `full` (nothing in it is the reference's), and only "not correct" under
/// `verdict`.
#[test]
fn missed_states_are_said_in_words() {
    let o = general(OVERDAMPED, "C1^2*exp(-t) + C2*exp(-2t)");
    let sentence = "your constants do not reach every initial state: no values of C1, C2 were found that give x(0) = -1, x'(0) = 0 (C1 enters only as `C1^2`, which is never negative); a general solution gives every initial state for some values of its constants, as C1·y1(t) + C2·y2(t) does for two independent solutions y1, y2";
    assert_eq!(said(&o, FeedbackPolicy::Hint), sentence);
    assert_eq!(said(&o, FeedbackPolicy::Full), sentence);
    assert_eq!(said(&o, FeedbackPolicy::Verdict), "not correct");
    let check = o
        .checks
        .iter()
        .find(|c| c.kind.name() == "general")
        .unwrap();
    assert_eq!(
        check.finding,
        Finding::Reach {
            reached: false,
            tried: Some(2),
            missed: Some((-1.0, 0.0)),
        }
    );
    let o = general(OVERDAMPED, "C1*exp(-t) + C1*C2*exp(-2t)");
    assert_eq!(
        said(&o, FeedbackPolicy::Hint),
        "your constants do not reach every initial state: no values of C1, C2 were found that give x(0) = 1, x'(0) = -2; a general solution gives every initial state for some values of its constants, as C1·y1(t) + C2·y2(t) does for two independent solutions y1, y2"
    );
    // Many constants are counted, not listed.
    let o = general(
        OVERDAMPED,
        "exp(C1)^3*exp(-t)*cosh(C2*C3*C4*C5*C6) + atan(C2)*exp(-2t)*C7^5",
    );
    assert!(
        said(&o, FeedbackPolicy::Hint)
            .starts_with("your constants do not reach every initial state: no values of its 7 constants were found that give"),
        "{}",
        said(&o, FeedbackPolicy::Hint)
    );
    // The unknown's own name.
    let o = general("y'' + 4y = 0", "A^2 cos(2t) + B sin(2t)");
    assert!(
        said(&o, FeedbackPolicy::Hint).contains("that give y(0) = -1, y'(0) = 0"),
        "{}",
        said(&o, FeedbackPolicy::Hint)
    );
}

/// Constants that enter nonlinearly but reach every state stay right: the
/// amplitude–phase forms (R of any sign covers every phase), odd powers
/// (onto), sinh, a third constant that makes up for a square; each was
/// searched.
#[test]
fn nonlinear_general_answers_that_reach_every_state_are_right() {
    for (equation, answer) in [
        ("x'' + 4x = 0", "A cos(2t - phi)"),
        ("x'' + 4x = 0", "A sin(2t + phi)"),
        ("x'' + 4x = 0", "A^3 cos(2t - phi)"),
        // A² ≥ 0, but the phase turns it to either sign.
        ("x'' + 4x = 0", "A^2 cos(2t - phi)"),
        ("x'' + 2x' + 5x = 0", "A*exp(-t)*cos(2t + phi)"),
        ("5x'' + 5x' + 10x = 0", "R e^(-t/2) cos(sqrt(7) t/2 - phi)"),
        ("theta'' + 9.8*sin(theta) = 0", "A cos(sqrt(9.8) t - phi)"),
        ("x'' + 10000x = 0", "A cos(100t - phi)"),
        (OVERDAMPED, "C1^3*exp(-t) + C2*exp(-2t)"),
        (OVERDAMPED, "C1^9*exp(-t) + C2^7*exp(-2t)"),
        (OVERDAMPED, "sinh(C1)*exp(-t) + C2*exp(-2t)"),
        ("x'' + 4x' + 4x = 0", "A e^(-2t) + B^3 t e^(-2t)"),
        // Roots three orders of magnitude apart.
        (
            "x'' + 1000x' + x = 0",
            "C1^3 e^(-999.999t) + C2 e^(-0.001t)",
        ),
    ] {
        let o = general(equation, answer);
        assert!(o.correct, "{equation}: {answer}: {o:#?}");
        assert!(tried(&o).is_some_and(|n| n >= 24), "{equation}: {answer}");
    }
    // Affine in two constants whose columns are independent: with the
    // others held, an affine map of rank 2, so every state is reached
    // without a search (C2 and C3 of the first, A and B of the last, C1 and
    // C2 of the others).
    for (equation, answer) in [
        (OVERDAMPED, "(C1^2 - C3)*exp(-t) + C2*exp(-2t)"),
        (OVERDAMPED, "C1*exp(-t) + C2*exp(-2t) + C3^2*exp(-t)"),
        (OVERDAMPED, "C1*exp(-t) + C2*C3*exp(-2t)"),
        (OVERDAMPED, "C1*exp(-t + C3) + C2*exp(-2t)"),
        ("x'' + 4x = 0", "A cos(2t - phi) + B sin(2t)"),
    ] {
        let o = general(equation, answer);
        assert!(o.correct, "{answer}: {o:#?}");
        assert_eq!(tried(&o), None, "{answer}");
    }
}

/// An answer affine in its constants is decided by the rank alone: the
/// search never runs for the forms the section writes (nor for any linear
/// combination of their constants), so their checks cost what they did.
#[test]
fn answers_affine_in_their_constants_are_never_searched() {
    for (equation, answer) in [
        (OVERDAMPED, "C1*exp(-t) + C2*exp(-2t)"),
        (OVERDAMPED, "(C1 + C2)*exp(-t) + (C1 - C2)*exp(-2t)"),
        (OVERDAMPED, "(C1 + 1)*exp(-t) + C2*exp(-2t)/3"),
        ("x'' + 4x' + 4x = 0", "(A + B t) e^(-2t)"),
        ("x'' + 2x' + 5x = 0", "e^(-t)(A cos(2t) + B sin(2t))"),
        ("x'' + 4x = 0", "A cos(2t) + B sin(2t) + C cos(2t)"),
    ] {
        let o = general(equation, answer);
        assert!(o.correct, "{equation}: {answer}: {o:#?}");
        let check = o
            .checks
            .iter()
            .find(|c| c.kind.name() == "general")
            .unwrap();
        assert_eq!(
            check.finding,
            Finding::Reach {
                reached: true,
                tried: None,
                missed: None
            },
            "{answer}"
        );
    }
    // Nor for one that fails the equation, or whose rank is 1: wrong
    // already, and told why.
    for answer in ["C1^2*exp(-t) + C2*exp(-3t)", "C1^2*exp(-t) + C2*exp(-t)"] {
        let o = general(OVERDAMPED, answer);
        assert!(!o.correct && tried(&o).is_none(), "{answer}: {o:#?}");
        assert!(missed(&o).is_none());
    }
}

/// `oscillate check` without initial values: a restricted answer exits 1
/// and says the missed state in its general check and its feedback; an
/// amplitude–phase answer exits 0.
#[test]
fn the_command_says_which_state_the_constants_miss() {
    let run = |answer: &str| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_oscillate"))
            .args(["check", OVERDAMPED, "--answer", answer, "--format", "json"])
            .output()
            .unwrap();
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        (out.status.code(), v)
    };
    let (code, v) = run("exp(C1)*exp(-t) + C2*exp(-2t)");
    assert_eq!(code, Some(1));
    assert_eq!(v["correct"], false);
    let general = v["checks"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "general")
        .unwrap();
    assert_eq!(general["passed"], false);
    assert_eq!(
        general["detail"],
        "the constants do not reach every pair x(0), x'(0): none were found for x(0) = -1, x'(0) = 0"
    );
    assert_eq!(
        v["feedback"][0],
        "your constants do not reach every initial state: no values of C1, C2 were found that give x(0) = -1, x'(0) = 0 (C1 enters only as `exp(C1)`, which is always positive); a general solution gives every initial state for some values of its constants, as C1·y1(t) + C2·y2(t) does for two independent solutions y1, y2"
    );
    let (code, v) = run("A e^(-3t/2) cosh(t/2 - phi)");
    assert_eq!(code, Some(1), "{v}");
    let (code, v) = run("C1^3*exp(-t) + C2*exp(-2t)");
    assert_eq!(code, Some(0), "{v}");
    assert_eq!(v["correct"], true);
    let general = v["checks"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "general")
        .unwrap();
    assert_eq!(
        general["detail"],
        "the constants reach every x(0), x'(0) searched for: rank 2, and constants found for each of 30 initial states"
    );
}

/// A `general` part of an exercise grades the same way: a restricted answer
/// is wrong with the same feedback, the affine and amplitude–phase forms
/// right.
#[test]
fn a_general_part_of_an_exercise_grades_reach() {
    use oscillate::grade::batch::grade;
    use oscillate::grade::exercise::parse_exercise;
    use oscillate::grade::prepare::prepare;
    use oscillate::grade::submission::{Row, Submission};
    let text = "id = \"g\"\ntitle = \"General solutions\"\nseed = \"s\"\n\n\
        [[part]]\nid = \"over\"\nkind = \"general\"\nequation = \"x'' + 3x' + 2x = 0\"\n\n\
        [[part]]\nid = \"under\"\nkind = \"general\"\nequation = \"x'' + 2x' + 5x = 0\"\n";
    let exercise = parse_exercise("g.toml", text).unwrap();
    let prepared = [prepare(&exercise).unwrap()];
    let answers = [
        ("over", "C1 e^(-t) + C2 e^(-2t)", true),
        ("over", "C1^3 e^(-t) + C2 e^(-2t)", true),
        ("over", "C1^2 e^(-t) + C2 e^(-2t)", false),
        ("over", "C1 e^(-t) + C1 C2 e^(-2t)", false),
        ("under", "A e^(-t) cos(2t - phi)", true),
        ("under", "e^(-t)(A cos(2t) + B sin(2t))", true),
        ("under", "e^(-t)(A^2 cos(2t) + B sin(2t))", false),
    ];
    let rows: Vec<Row> = answers
        .iter()
        .enumerate()
        .map(|(i, (part, answer, _))| Row {
            line: i + 2,
            content: Ok(Submission {
                student: format!("s{i}"),
                exercise: "g".to_string(),
                part: part.to_string(),
                answer: answer.to_string(),
            }),
        })
        .collect();
    let graded = grade(&prepared, &rows, &|_| {});
    for (part, answer, right) in answers {
        let g = graded
            .iter()
            .find(|g| g.part == part && g.answer.as_deref() == Some(answer))
            .unwrap_or_else(|| panic!("{part}: {answer}: not graded"));
        assert_eq!(g.correct, right, "{part}: {answer}: {:?}", g.feedback);
        let unreachable = g
            .feedback
            .iter()
            .any(|f| matches!(f, Feedback::Unreachable { .. }));
        assert_eq!(unreachable, !right, "{part}: {answer}: {:?}", g.feedback);
    }
}
