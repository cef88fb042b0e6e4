//! `check` without initial values: general solutions with arbitrary
//! constants.

use oscillate::check::general::check_general;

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
        o.feedback[0].contains("not independent"),
        "{:?}",
        o.feedback
    );
    let o = general("x'' + 4x = 0", "A cos(2t)");
    assert!(!o.correct);
    assert!(
        o.feedback
            .iter()
            .any(|f| f.contains("two arbitrary constants")),
        "{:?}",
        o.feedback
    );
    let o = general("x'' + 4x = 0", "C1 e^(-t) + C2");
    assert!(!o.correct);
    assert!(o.checks.iter().any(|c| c.name == "ode" && !c.passed));
    let o = general("x'' + 4x = 0", "C1 cos(2t");
    assert!(!o.correct);
    assert!(o.feedback[0].contains("missing `)`"));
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
