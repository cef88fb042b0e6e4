//! What `solve` says is true and in the section's words: its notation
//! (2b = c/m), the closed form the steps derive, undefined coefficients
//! refused, non-oscillators named for what they do, one rule at the critical
//! boundary, and the command-line inputs a student types.

use oscillate::ode::steps::StepKind;
use oscillate::ode::{
    solve_text, Motion, Note, OdeError, Regime, RewriteReason, Solution, SolveError,
};
use oscillate::render::json::solution as json;
use oscillate::render::text::solution as text;
use oscillate::symbolic::eval::eval_real;
use oscillate::symbolic::print::ascii;
use std::collections::BTreeMap;
use std::process::Command;

fn solved(equation: &str, x0: Option<&str>, v0: Option<&str>) -> Solution {
    solve_text(equation, x0, v0, &[]).unwrap_or_else(|e| panic!("`{equation}`: {e}"))
}

fn at(e: &oscillate::symbolic::Expr, vars: &[(&str, f64)]) -> f64 {
    let env: BTreeMap<String, f64> = vars.iter().map(|(n, v)| (n.to_string(), *v)).collect();
    eval_real(e, &env).expect("evaluates")
}

/// The particular solution of `equation` released at x0 = 1 prints as `expected`,
/// the form the steps derive (no rewrite).
#[track_caller]
fn prints(equation: &str, expected: &str) {
    let s = solved(equation, Some("1"), Some("0"));
    assert_eq!(
        ascii(s.particular.as_ref().unwrap()),
        expected,
        "{equation}"
    );
    assert!(s.rewrite.is_none(), "{equation}: {:?}", s.rewrite);
}

#[test]
fn the_closed_form_is_the_one_the_steps_derive() {
    prints("x'' + 3x' + 2x = 0", "2*exp(-t) - exp(-2*t)");
    prints("x'' + 5x' + 6x = 0", "3*exp(-2*t) - 2*exp(-3*t)");
    prints("x'' + 6x' + 8x = 0", "2*exp(-2*t) - exp(-4*t)");
    // The step "Particular solution" shows that same expression.
    let s = solved("x'' + 3x' + 2x = 0", Some("1"), Some("0"));
    let shown = s.steps().into_iter().find_map(|st| match st.kind {
        StepKind::Particular { solution, .. } => Some(solution),
        _ => None,
    });
    assert_eq!(shown.as_ref(), s.particular.as_ref());
}

#[test]
fn a_rewrite_for_accuracy_says_why_and_shows_both_forms() {
    // γ/b = 1e-4: the two-exponential form would lose ~4 digits.
    let s = solved("x'' + 2x' + (1 - 10^-8)x = 0", Some("1"), Some("0"));
    let rewrite = s.rewrite.as_ref().expect("rewritten");
    assert!(matches!(rewrite.reason, RewriteReason::NearCritical { .. }));
    let steps = s.steps();
    assert!(steps.iter().any(|st| matches!(&st.kind, StepKind::Particular { solution, .. } if *solution == rewrite.textbook)));
    assert!(steps.iter().any(|st| matches!(&st.kind, StepKind::Rewritten { printed, .. } if Some(printed) == s.particular.as_ref())));
    // A stiff system: the slow root is written without cancellation.
    let s = solved("x'' + 10000x' + x = 0", Some("1"), Some("0"));
    assert!(matches!(
        s.rewrite.as_ref().map(|r| r.reason),
        Some(RewriteReason::SlowRoot { .. })
    ));
}

#[test]
fn symbolic_overdamped_solutions_evaluate_accurately_when_stiff() {
    // m = k = 1, x0 = 1, v0 = 0; c = 1e4 and 1e8: the exact solution against
    // the symbolic case's particular solution with the values put in.
    let s = solved("m*x'' + c*x' + k*x = 0", Some("1"), Some("0"));
    let over = s
        .cases
        .iter()
        .find(|c| c.regime == Regime::Overdamped)
        .expect("an overdamped case");
    let p = over.particular.as_ref().expect("particular");
    for c in [1e4f64, 1e8] {
        // Slow root −k/c·(1 + …) to double precision, fast root ≈ −c.
        let gamma = (c * c / 4.0 - 1.0).sqrt();
        let s2 = -1.0 / (c / 2.0 + gamma);
        let s1 = -c / 2.0 - gamma;
        let exact = |t: f64| (s2 * (s1 * t).exp() - s1 * (s2 * t).exp()) / (s2 - s1);
        for t in [1.0, 10.0, 1000.0] {
            let got = at(p, &[("m", 1.0), ("c", c), ("k", 1.0), ("t", t)]);
            let want = exact(t);
            assert!(
                ((got - want) / want).abs() < 1e-9,
                "c = {c}, t = {t}: {got} vs {want}"
            );
        }
    }
}

#[test]
fn the_sections_own_form_gives_the_sections_conditions() {
    let s = solved("x'' + 2b x' + a^2 x = 0", Some("x0"), Some("0"));
    // No `b = c/m = 2·b`, no `a² = a²`: the letters are the section's.
    let reduce = s
        .steps()
        .into_iter()
        .find_map(|st| match st.kind {
            StepKind::Reduce {
                b, a2, notation, ..
            } => Some((b, a2, notation)),
            _ => None,
        })
        .unwrap();
    assert_eq!((reduce.0, reduce.1), (None, None));
    assert!(reduce.2.is_book());
    let critical = s
        .cases
        .iter()
        .find(|c| c.regime == Regime::CriticallyDamped)
        .unwrap();
    assert_eq!(
        ascii(critical.particular.as_ref().unwrap()),
        "exp(-b*t)*(x0 + b*x0*t)"
    );
    let under = s
        .cases
        .iter()
        .find(|c| c.regime == Regime::Underdamped)
        .unwrap();
    assert!(
        ascii(&under.general).contains("sqrt(a^2 - b^2)*t"),
        "{}",
        ascii(&under.general)
    );
    // Another use of the letters b and a gets the other notation, mapped.
    let s = solved("x'' + b x' + a x = 0", None, None);
    let n = oscillate::ode::steps::notation(&s);
    assert_eq!((n.b.as_str(), n.a.as_str()), ("β", "ω0"));
    assert!(
        text(&s).contains("stands for the section's b"),
        "{}",
        text(&s)
    );
}

#[test]
fn undefined_coefficients_are_errors() {
    for equation in [
        "(0/0)x'' + x = 0",
        "(1/0)x'' + x = 0",
        "x'' + abs(x) = 0",
        "x'' + ln(0)x = 0",
        "x'' + sqrt(-1)x' + x = 0",
    ] {
        match solve_text(equation, None, None, &[]) {
            Err(SolveError::Ode(OdeError::UndefinedCoefficient { .. })) => {}
            other => panic!("{equation}: {other:?}"),
        }
    }
}

#[test]
fn non_oscillators_are_named_for_what_they_do() {
    for (equation, motion, code) in [
        ("x'' - x = 0", Motion::Divergence, "divergence"),
        (
            "x'' - 2x' + 5x = 0",
            Motion::GrowingOscillation,
            "growing_oscillation",
        ),
        (
            "x'' - 5x' + 4x = 0",
            Motion::ExponentialGrowth,
            "exponential_growth",
        ),
        ("x'' + x' = 0", Motion::ComesToRest, "comes_to_rest"),
        ("x'' = 0", Motion::Uniform, "uniform_motion"),
    ] {
        let s = solved(equation, Some("1"), Some("0"));
        assert_eq!(s.motion, Some(motion), "{equation}");
        assert_eq!(s.damping_regime(), None);
        assert!(s.notes.contains(&Note::NotAnOscillator(motion)));
        assert_eq!(json(&s)["regime"], code);
        let shown = text(&s);
        assert!(
            shown.contains(&format!("Regime:    {}", motion.words())),
            "{shown}"
        );
        for regime in ["overdamped", "underdamped", "critically damped"] {
            assert!(!shown.contains(regime), "{equation} said {regime}: {shown}");
        }
    }
}

#[test]
fn one_rule_at_the_critical_boundary() {
    // c = 14.14213563 for m = 5, k = 10: c² = 200.0000001773 > 200.
    let s = solved("5x'' + 14.14213563x' + 10x = 0", Some("2"), Some("0"));
    assert_eq!(s.damping_regime(), Some(Regime::CriticallyDamped));
    assert!(s.notes.iter().any(|n| matches!(
        n,
        Note::NearCritical {
            exact: Some(Regime::Overdamped),
            ..
        }
    )));
    assert_eq!(
        s.decision.accepted(Regime::CriticallyDamped),
        [Regime::CriticallyDamped, Regime::Overdamped]
    );
    // The printed solution solves the equation as typed, and a step says so.
    assert!(matches!(
        s.rewrite.as_ref().map(|r| r.reason),
        Some(RewriteReason::AsTyped {
            exact: Regime::Overdamped
        })
    ));
    // A regime part on that equation accepts both names, and not the third.
    let (accepted, _) =
        oscillate::grade::prepare::regime_of("5x'' + 14.14213563x' + 10x = 0", &BTreeMap::new())
            .unwrap();
    for (name, right) in [
        ("critically damped", true),
        ("overdamped", true),
        ("underdamped", false),
    ] {
        let o = oscillate::check::regime::check_regime(name, &accepted, None);
        assert_eq!(o.correct, right, "{name}");
    }
}

#[test]
fn a_double_root_does_not_cry_wolf_against_the_companion_matrix() {
    for equation in [
        "x'' + 4000x' + 4000000x = 0",
        "x'' + 2x' + x = 0",
        "0.001x'' + 2x' + 1000x = 0",
    ] {
        let s = solved(equation, None, None);
        assert_eq!(s.damping_regime(), Some(Regime::CriticallyDamped));
        assert!(
            !s.notes
                .iter()
                .any(|n| matches!(n, Note::CompanionDisagrees { .. })),
            "{equation}: {:?}",
            s.notes
        );
    }
}

#[test]
fn regime_parts_refuse_equations_without_a_regime() {
    for equation in ["(1/0)x'' + x = 0", "x'' - x = 0", "m*x'' + c*x' + k*x = 0"] {
        assert!(
            oscillate::grade::prepare::regime_of(equation, &BTreeMap::new()).is_err(),
            "{equation}"
        );
    }
}

fn run(args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_oscillate"))
        .args(args)
        .output()
        .expect("runs");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).to_string(),
        String::from_utf8_lossy(&out.stderr).to_string(),
    )
}

#[test]
fn command_line_inputs_a_student_types() {
    // One initial value: an error, not silently ignored.
    let (code, _, err) = run(&["solve", "x'' + x = 0", "--x0", "1"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("give both initial values"), "{err}");
    // A repeated --param is an error.
    let (code, _, err) = run(&[
        "solve",
        "x'' + c x' + x = 0",
        "--param",
        "c=1",
        "--param",
        "c=2",
    ]);
    assert_eq!(code, Some(2));
    assert!(err.contains("given twice"), "{err}");
    // --param keeps the equation's term order.
    let (_, out, _) = run(&[
        "solve",
        "m*x'' + c*x' + k*x = 0",
        "--param",
        "m=5",
        "--param",
        "c=20",
        "--param",
        "k=10",
    ]);
    assert!(
        out.starts_with("Equation:  5·x′′ + 20·x′ + 10·x = 0"),
        "{out}"
    );
    // After --param g=9.8, an answer may use g.
    let (code, out, _) = run(&[
        "check",
        "x'' + (g/l) x = 0",
        "--param",
        "g=9.8",
        "--param",
        "l=1",
        "--x0",
        "0.1",
        "--v0",
        "0",
        "--answer",
        "0.1 cos(sqrt(g/l) t)",
    ]);
    assert_eq!(code, Some(0), "{out}");
    // A leading minus reaches the range check.
    let (code, _, err) = run(&[
        "simulate",
        "x'' + x = 0",
        "--x0",
        "1",
        "--v0",
        "0",
        "--until",
        "-1",
    ]);
    assert_eq!(code, Some(2));
    assert!(!err.contains("unexpected argument"), "{err}");
    let (code, _, err) = run(&[
        "simulate",
        "x'' + x = 0",
        "--x0",
        "1",
        "--v0",
        "0",
        "--until",
        "1",
        "--step",
        "-1",
    ]);
    assert_eq!(code, Some(2));
    assert!(!err.contains("unexpected argument"), "{err}");
    // A forced equation points to simulate.
    let (code, _, err) = run(&["solve", "x'' + x = cos(2t)"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("oscillate simulate"), "{err}");
    // 45 "radians" suggests degrees; --degrees reads them.
    let (code, _, err) = run(&["period", "--length", "0.5", "--amplitude", "45"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("45°") && err.contains("--degrees"), "{err}");
    let (code, out, _) = run(&[
        "period",
        "--length",
        "0.5",
        "--amplitude",
        "45",
        "--degrees",
    ]);
    assert_eq!(code, Some(0));
    assert!(out.contains("0.785398163397"), "{out}");
    // A nonlinear equation is refused by `identities`, with the reason.
    let (code, _, err) = run(&[
        "identities",
        "--equation",
        "x''+(g/l) sin x=0",
        "--param",
        "g=9.8",
        "--param",
        "l=1",
        "--x0",
        "0.5",
    ]);
    assert_eq!(code, Some(2));
    assert!(
        err.contains("nonlinear") && err.contains("oscillate period"),
        "{err}"
    );
}

#[test]
fn the_period_table_lines_up_for_small_angles() {
    let (_, out, _) = run(&[
        "period",
        "--length",
        "0.5",
        "--amplitude",
        "pi/4, pi/100, 1e-5",
    ]);
    let lines: Vec<&str> = out.lines().skip(1).collect();
    let width = lines[0].chars().count();
    assert!(lines.iter().all(|l| l.chars().count() == width), "{out}");
    assert!(!out.contains("0.000000%"), "{out}");
}

#[test]
fn the_p6_key_says_nothing_stray() {
    let (code, out, _) = run(&["exercises", "key", "p6"]);
    assert_eq!(code, Some(0));
    assert!(!out.contains("assumes x0 > 0"), "{out}");
    assert!(!out.contains("b²/4"), "{out}");
}

#[test]
fn warnings_are_said_once_and_not_on_right_answers() {
    use oscillate::check::function::{FunctionSpec, PreparedFunction};
    use oscillate::check::Feedback;
    let spec = FunctionSpec {
        equation: Some("x'' + 16x = 0".to_string()),
        x0: Some("0".to_string()),
        v0: Some("9".to_string()),
        ..FunctionSpec::default()
    };
    let p = PreparedFunction::prepare(&spec, &["warn"]).unwrap();
    let count = |answer: &str| {
        let a = p.read(answer).unwrap();
        let o = p.check(&a, &["s"]);
        o.feedback
            .iter()
            .filter(|f| matches!(f, Feedback::Warning { .. }))
            .count()
    };
    // Right (9/4)·sin(4t), written twice the doubtful way: no note.
    assert_eq!(count("9/4 sin(4t)"), 0);
    // Wrong, with the habit twice: one note.
    assert_eq!(count("1/2t + 1/2t"), 1);
}
