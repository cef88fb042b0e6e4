//! `check` without initial values (general solutions with arbitrary
//! constants), and formula answers off by a constant factor.

use oscillate::check::general::check_general;
use oscillate::check::{Feedback, FeedbackPolicy};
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
    assert_eq!(o.feedback, [Feedback::DependentTerms]);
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
