//! Table tests of `oscillate::check`: right answers in every form a student
//! types them, each diagnosed mistake with its feedback, undefined values,
//! symbolic parameters, parse errors, partial credit, determinism, regimes,
//! numbers and formulas.

use approx::assert_relative_eq;
use oscillate::check::formula::PreparedFormula;
use oscillate::check::function::{FunctionSpec, PreparedFunction};
use oscillate::check::number::check_number;
use oscillate::check::points::{sample_times, seed_of, Rng};
use oscillate::check::regime::check_regime;
use oscillate::check::{Outcome, PrepareError};
use oscillate::ode::Regime;
use std::collections::BTreeMap;

/// x'' + 10000x' + x = 0 (c = 10000, m = k = 1): time scales 1e-4 s and 1e4 s.
const STIFF: &str = "x'' + 10000x' + x = 0";
const STIFF_ANSWER: &str =
    "(5000*sqrt(24999999)*sinh(sqrt(24999999)*t)/24999999 + cosh(sqrt(24999999)*t))*exp(-5000*t)";

// The section's regimes with m = k = 10, x(0) = 10 (Problem 3).
const UNDAMPED: &str = "10x'' + 10x = 0";
const UNDER: &str = "10x'' + 5x' + 10x = 0";
const CRITICAL: &str = "10x'' + 20x' + 10x = 0";
const OVER: &str = "10x'' + 25x' + 10x = 0";

fn spec(equation: &str, x0: &str, v0: &str) -> FunctionSpec {
    FunctionSpec {
        equation: Some(equation.to_string()),
        x0: Some(x0.to_string()),
        v0: Some(v0.to_string()),
        ..FunctionSpec::default()
    }
}

#[track_caller]
fn prepare(spec: &FunctionSpec) -> PreparedFunction {
    PreparedFunction::prepare(spec, &["tests", spec.equation.as_deref().unwrap_or("")])
        .unwrap_or_else(|e| panic!("{e}"))
}

/// The outcome of `answer` for the student `student`.
#[track_caller]
fn outcome_for(p: &PreparedFunction, answer: &str, student: &str) -> Outcome {
    match p.read(answer) {
        Ok(a) => p.check(&a, &["tests", student]),
        Err(e) => e.outcome(answer),
    }
}

#[track_caller]
fn outcome(equation: &str, x0: &str, v0: &str, answer: &str) -> Outcome {
    outcome_for(&prepare(&spec(equation, x0, v0)), answer, "student")
}

/// `answer` is right for the IVP, with score 1 and "correct" first.
#[track_caller]
fn right(equation: &str, x0: &str, v0: &str, answer: &str) {
    let o = outcome(equation, x0, v0, answer);
    assert!(o.correct, "{answer} should be right for {equation}: {o:#?}");
    assert_relative_eq!(o.score, 1.0);
    assert_eq!(o.feedback[0], "correct");
    assert!(o.checks.iter().all(|c| c.passed), "{o:#?}");
}

/// `answer` is wrong, with score 0, and its feedback contains `expected`.
#[track_caller]
fn wrong(equation: &str, x0: &str, v0: &str, answer: &str, expected: &str) -> Outcome {
    let o = outcome(equation, x0, v0, answer);
    assert!(
        !o.correct,
        "{answer} should be wrong for {equation}: {o:#?}"
    );
    assert_relative_eq!(o.score, 0.0);
    assert!(
        o.feedback.iter().any(|f| f.contains(expected)),
        "feedback for {answer} should contain {expected:?}: {:#?}",
        o.feedback
    );
    o
}

fn check<'a>(o: &'a Outcome, name: &str) -> &'a oscillate::check::Check {
    o.checks
        .iter()
        .find(|c| c.name == name)
        .unwrap_or_else(|| panic!("no check {name}: {o:#?}"))
}

#[test]
fn right_answers_in_every_form() {
    let table: &[(&str, &str, &str, &str)] = &[
        // Undamped.
        (UNDAMPED, "10", "0", "10*cos(t)"),
        (UNDAMPED, "10", "0", "x(t) = 10 cos t"),
        (UNDAMPED, "10", "0", "x = 10cos(t)"),
        (UNDAMPED, "10", "3", "10cos(t) + 3sin(t)"),
        (UNDAMPED, "10", "3", "sqrt(109)*cos(t - atan(3/10))"),
        ("5x'' + 10x = 0", "2", "0", "2·cos(√2·t)"),
        (
            "5x'' + 10x = 0",
            "2",
            "0",
            "2 cos(sqrt(k/m) t)".replace("k/m", "10/5").leak(),
        ),
        // Underdamped: textbook, amplitude–phase, Unicode, implicit products.
        (
            UNDER,
            "10",
            "0",
            "exp(-t/4)*(10*cos(sqrt(15)*t/4) + (10/sqrt(15))*sin(sqrt(15)*t/4))",
        ),
        (
            UNDER,
            "10",
            "0",
            "(8*sqrt(15)/3)*exp(-t/4)*cos(sqrt(15)*t/4 - atan(1/sqrt(15)))",
        ),
        (
            UNDER,
            "10",
            "0",
            "x(t) = e^(−t/4)(10 cos(√15 t/4) + (10/√15) sin(√15 t/4))",
        ),
        (
            UNDER,
            "10",
            "0",
            "e^(-t/4)(10cos(sqrt(15)t/4) + 2sqrt(15)/3 sin(sqrt(15)t/4))",
        ),
        (
            UNDER,
            "10",
            "0",
            "10 e^(-0.25t) (cos(0.968245836551854t) + 0.258198889747161 sin(0.968245836551854t))",
        ),
        (
            UNDER,
            "10",
            "3",
            "exp(-t/4)*(10*cos(sqrt(15)*t/4) + (22/sqrt(15))*sin(sqrt(15)*t/4))",
        ),
        // Critically damped.
        (CRITICAL, "10", "0", "10*exp(-t)*(1 + t)"),
        (CRITICAL, "10", "0", "10e^(-t) + 10t e^(-t)"),
        (CRITICAL, "10", "-4", "exp(-t)*(10 + 6t)"),
        (
            "5x'' + sqrt(200)*x' + 10x = 0",
            "2",
            "0",
            "2*exp(-sqrt(2)*t)*(1 + sqrt(2)*t)",
        ),
        // Overdamped: two exponentials, the section's formula, cosh/sinh.
        (OVER, "10", "0", "(40/3)*exp(-t/2) - (10/3)*exp(-2*t)"),
        (
            OVER,
            "10",
            "0",
            "10/(-1/2 + 2)*(-1/2*exp(-2*t) + 2*exp(-t/2))",
        ),
        (
            OVER,
            "10",
            "0",
            "exp(-5t/4)*(10*cosh(3t/4) + (50/3)*sinh(3t/4))",
        ),
        (OVER, "10", "0", "x(t)=40/3 e^(-t/2) - 10/3 e^(-2t)"),
        (
            "5x'' + 20x' + 10x = 0",
            "2",
            "0",
            "(1 + sqrt(2))*exp((-2 + sqrt(2))*t) + (1 - sqrt(2))*exp((-2 - sqrt(2))*t)",
        ),
        // Other spellings of the equation.
        ("x'' = -9.8x", "0.1", "0", "0.1cos(sqrt(9.8)t)"),
        ("θ'' + 4θ = 0", "1", "0", "cos(2t)"),
    ];
    for (equation, x0, v0, answer) in table {
        right(equation, x0, v0, answer);
    }
}

#[test]
fn stiff_overdamped_answer_that_overflows_naive_floats_is_right() {
    right(STIFF, "1", "0", STIFF_ANSWER);
    // Its time scales are 1e-4 s and 1e4 s; the points reach both.
    let o = outcome(STIFF, "1", "0", STIFF_ANSWER);
    assert!(check(&o, "ode").passed);
    // Right on the slow mode alone is not enough: the fast one matters at
    // t = 0 (x'(0) = 0 needs both exponentials).
    wrong(
        STIFF,
        "1",
        "0",
        "cosh(sqrt(24999999)*t)*exp(-5000*t)",
        "not the solution",
    );
    // The slow mode alone is within the tolerance of the values (the fast
    // mode's share of the motion is 1e-4 of its size), but the x'(0) check
    // sees the missing fast mode.
    let o = outcome(STIFF, "1", "0", "exp(-t/10000)");
    assert!(o.correct, "{o:#?}");
    assert!(!check(&o, "x'(0)").passed, "{o:#?}");
}

#[test]
fn each_diagnosed_mistake_is_named() {
    let table: &[(&str, &str, &str, &str, &str)] = &[
        // Damping ignored: the undamped motion, in each damped regime.
        (
            UNDER,
            "10",
            "0",
            "10*cos(t)",
            "the damping term c·x' was ignored",
        ),
        (
            UNDER,
            "10",
            "0",
            "10*cos(t)",
            "oscillates at ω = √(k/m − c²/(4m²)) ≈ 0.968246",
        ),
        (
            CRITICAL,
            "10",
            "0",
            "10*cos(t)",
            "does not oscillate at all: this system is critically damped",
        ),
        (OVER, "10", "0", "10cos(t)", "this system is overdamped"),
        // The natural instead of the damped frequency.
        (
            UNDER,
            "10",
            "0",
            "exp(-t/4)*(10*cos(t) + 2.5*sin(t))",
            "natural frequency a = √(k/m) ≈ 1",
        ),
        // c/m instead of c/(2m) in the exponent.
        (
            UNDER,
            "10",
            "0",
            "exp(-t/2)*(10*cos(sqrt(15)*t/4) + (10/sqrt(15))*sin(sqrt(15)*t/4))",
            "not e^(−ct/m) = e^(−0.5t)",
        ),
        (
            CRITICAL,
            "10",
            "0",
            "10*exp(-2*t)*(1 + t)",
            "the double root is −b/2 = −c/(2m) = −1",
        ),
        (
            CRITICAL,
            "10",
            "0",
            "10*exp(-2*t)*(1 + 2*t)",
            "factor is e^(−ct/(2m)) = e^(−t), not e^(−ct/m) = e^(−2t)",
        ),
        // The phase's sign, in both forms.
        (
            UNDER,
            "10",
            "0",
            "exp(-t/4)*(10*cos(sqrt(15)*t/4) - (10/sqrt(15))*sin(sqrt(15)*t/4))",
            "the sine term (the phase) has the wrong sign",
        ),
        (
            UNDER,
            "10",
            "0",
            "(8*sqrt(15)/3)*exp(-t/4)*cos(sqrt(15)*t/4 + atan(1/sqrt(15)))",
            "the argument is ωt − θ, not ωt + θ",
        ),
        // The sine term missing.
        (
            UNDER,
            "10",
            "0",
            "10*exp(-t/4)*cos(sqrt(15)*t/4)",
            "the sine term is missing",
        ),
        (
            UNDER,
            "10",
            "0",
            "10*exp(-t/4)*cos(sqrt(15)*t/4)",
            "C2 = (v0 + (b/2)·x0)/ω ≈ 2.58199",
        ),
        // The two exponentials' coefficients swapped.
        (
            OVER,
            "10",
            "0",
            "(40/3)*exp(-2*t) - (10/3)*exp(-t/2)",
            "coefficients are swapped",
        ),
        (
            OVER,
            "10",
            "0",
            "(40/3)*exp(-2*t) - (10/3)*exp(-t/2)",
            "C1 = (x0·s2 − v0)/(s2 − s1) ≈ -3.33333",
        ),
        // The critical formula for an overdamped system.
        (
            OVER,
            "10",
            "0",
            "10*exp(-5*t/4)*(1 + 5*t/4)",
            "critically damped formula",
        ),
        // A constant factor, and the sign.
        (
            UNDER,
            "10",
            "0",
            "2*exp(-t/4)*(10*cos(sqrt(15)*t/4) + (10/sqrt(15))*sin(sqrt(15)*t/4))",
            "your answer is 2 times the solution",
        ),
        (
            OVER,
            "10",
            "0",
            "(4/3)*exp(-t/2) - (1/3)*exp(-2*t)",
            "0.1 times the solution",
        ),
        (
            UNDER,
            "10",
            "0",
            "-exp(-t/4)*(10*cos(sqrt(15)*t/4) + (10/sqrt(15))*sin(sqrt(15)*t/4))",
            "wrong sign everywhere",
        ),
        // v0 ignored: the motion released from rest.
        (
            UNDER,
            "10",
            "3",
            "exp(-t/4)*(10*cos(sqrt(15)*t/4) + (10/sqrt(15))*sin(sqrt(15)*t/4))",
            "x'(0) = 3 was left out",
        ),
        (
            CRITICAL,
            "10",
            "-4",
            "10*exp(-t)*(1 + t)",
            "released from rest",
        ),
        // Not a named mistake: what is right and what is not.
        (
            UNDAMPED,
            "10",
            "0",
            "10*sin(t)",
            "fix the constants C1, C2 from the initial values",
        ),
        (
            UNDAMPED,
            "10",
            "0",
            // m = 10 was not divided out: x'' + 10x = 0 solved instead.
            "10*cos(sqrt(10)*t)",
            "divide the equation by m = 10 first",
        ),
        (
            UNDAMPED,
            "10",
            "0",
            "10*cos(2*t)",
            "the initial values are right, so look at the exponents and the frequency",
        ),
    ];
    for (equation, x0, v0, answer, expected) in table {
        wrong(equation, x0, v0, answer, expected);
    }
}

#[test]
fn a_mistake_is_not_reported_for_a_right_answer_or_another_mistake() {
    // The sine-missing answer is not called "damping ignored", and so on:
    // exactly one diagnosis is given.
    let o = wrong(
        UNDER,
        "10",
        "0",
        "10*exp(-t/4)*cos(sqrt(15)*t/4)",
        "sine term is missing",
    );
    assert_eq!(o.feedback.len(), 1, "{:#?}", o.feedback);
    // Undamped: "damping ignored" cannot apply.
    let o = wrong(UNDAMPED, "10", "0", "20*cos(t)", "2 times the solution");
    assert!(!o.feedback.iter().any(|f| f.contains("damping")));
}

#[test]
fn undefined_and_infinite_values_are_wrong_with_their_own_feedback() {
    let o = wrong(
        UNDER,
        "10",
        "0",
        "1/(t-1)",
        "your answer is infinite at t = 1",
    );
    assert!(o.feedback[0].contains("division by zero"));
    let o = wrong(UNDER, "10", "0", "sqrt(-t)", "undefined (NaN)");
    assert!(!check(&o, "matches").passed);
    assert_eq!(
        o.feedback.len(),
        1,
        "only the NaN explanation: {:#?}",
        o.feedback
    );
    wrong(UNDER, "10", "0", "log(t - 2)", "undefined (NaN)");
    wrong(
        UNDAMPED,
        "10",
        "0",
        "10*cos(t)/(t - 2)",
        "infinite at t = 2",
    );
}

#[test]
fn symbolic_initial_value_and_parameters_are_drawn() {
    let mut s = spec("x'' + 4x = 0", "x0", "0");
    s.variables = BTreeMap::from([("x0".to_string(), (1.0, 10.0))]);
    let p = prepare(&s);
    assert_eq!(p.symbols(), ["x0".to_string()]);
    let o = outcome_for(&p, "x0*cos(2t)", "s1");
    assert!(o.correct, "{o:#?}");
    let o = outcome_for(&p, "x0 cos(2t) + sin(2t)", "s1");
    assert!(!o.correct);
    // A fixed value where a symbol is expected is wrong for some draw,
    // and the feedback says which values were used.
    let o = outcome_for(&p, "5*cos(2t)", "s1");
    assert!(!o.correct);
    assert!(o.feedback[0].contains("times the solution"), "{o:#?}");
    assert!(o.feedback[0].contains("(checked with x0 = "), "{o:#?}");

    // Problem 6: g and R drawn, the answer in terms of them.
    let mut s = spec("x'' + (g/R)*x = 0", "R", "0");
    s.variables = BTreeMap::from([
        ("g".to_string(), (1.0, 40.0)),
        ("R".to_string(), (1.0, 40.0)),
    ]);
    let p = prepare(&s);
    assert!(outcome_for(&p, "R*cos(sqrt(g/R)*t)", "a").correct);
    assert!(outcome_for(&p, "R cos(√(g/R) t)", "a").correct);
    assert!(!outcome_for(&p, "R*cos(sqrt(R/g)*t)", "a").correct);
}

#[test]
fn parse_errors_score_zero_with_the_caret_diagnostic() {
    for answer in [
        "10 cos(t",
        "exp(-t/4)*(10*cos(t) + )",
        "10cos(w t)",
        "10**",
        "x'' = 3",
    ] {
        let o = outcome(UNDER, "10", "0", answer);
        assert!(!o.correct);
        assert_relative_eq!(o.score, 0.0);
        assert_eq!(o.interpreted, None);
        assert!(
            !o.checks[0].passed && o.checks[0].name == "parses",
            "{o:#?}"
        );
        assert!(
            o.feedback[0].starts_with("your answer could not be read:"),
            "{o:#?}"
        );
        assert!(
            o.feedback[0].contains('^'),
            "caret under the span: {}",
            o.feedback[0]
        );
    }
    let o = outcome(UNDER, "10", "0", "10 cos(t");
    assert!(o.feedback[0].contains("missing `)`"), "{}", o.feedback[0]);
    // Empty answers.
    assert_eq!(Outcome::empty().feedback, ["no answer was given"]);
}

#[test]
fn interpreted_is_always_echoed() {
    let o = outcome(UNDAMPED, "10", "0", "x(t) = 10 cos t");
    assert_eq!(o.interpreted.as_deref(), Some("10*cos(t)"));
    assert_eq!(check(&o, "parses").detail, "read as 10*cos(t)");
    let o = outcome(UNDAMPED, "10", "0", "2t");
    assert_eq!(o.interpreted.as_deref(), Some("2*t"));
}

#[test]
fn independent_checks_are_reported() {
    let o = outcome(UNDER, "10", "0", "10*exp(-t/4)*cos(sqrt(15)*t/4)");
    let names: Vec<&str> = o.checks.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["parses", "x(0)", "x'(0)", "ode", "matches"]);
    assert!(check(&o, "x(0)").passed);
    assert!(!check(&o, "x'(0)").passed);
    assert_eq!(check(&o, "x'(0)").detail, "yours -2.5, expected 0");
    assert!(
        check(&o, "ode").passed,
        "cos alone still solves the equation"
    );
    assert!(!check(&o, "matches").passed);
    // The dependent variable's name follows the equation.
    let o = outcome("θ'' + 4θ = 0", "1", "0", "cos(2t)");
    assert!(o.checks.iter().any(|c| c.name == "θ(0)"), "{o:#?}");
}

#[test]
fn partial_credit_when_the_part_allows_it() {
    let with = |equation: &str, answer: &str| {
        let mut s = spec(equation, "10", "0");
        s.partial_credit = true;
        outcome_for(&prepare(&s), answer, "s")
    };
    // Solves the equation and has x(0) right, x'(0) wrong: 1/2 + 1/4.
    let o = with(CRITICAL, "10*exp(-t)");
    assert!(!o.correct);
    assert_relative_eq!(o.score, 0.75);
    // Solves the equation, both initial values wrong: 1/2.
    assert_relative_eq!(with(UNDAMPED, "10*sin(t)").score, 0.5);
    // Right initial values, not a solution: 1/4 + 1/4.
    assert_relative_eq!(with(UNDAMPED, "10*cos(sqrt(10)*t)").score, 0.5);
    // Only x'(0) right: 1/4; nothing right: 0.
    assert_relative_eq!(with(UNDAMPED, "t^2 + 1").score, 0.25);
    assert_relative_eq!(with(UNDAMPED, "t + 1").score, 0.0);
    // Right is 1, and without partial credit a wrong answer is 0.
    assert_relative_eq!(with(UNDAMPED, "10cos(t)").score, 1.0);
    assert_relative_eq!(outcome(CRITICAL, "10", "0", "10*exp(-t)").score, 0.0);
}

#[test]
fn points_are_deterministic() {
    let p = prepare(&spec(UNDER, "10", "0"));
    for answer in ["10cos(t)", "exp(-t/4)*10*cos(t)", "1/(t-1)"] {
        let a = outcome_for(&p, answer, "alice");
        let b = outcome_for(&prepare(&spec(UNDER, "10", "0")), answer, "alice");
        assert_eq!(a, b, "same seed, same outcome for {answer}");
    }
    // Seeds come from names; different students get different points.
    assert_eq!(
        seed_of(&["p3", "c5", "alice"]),
        seed_of(&["p3", "c5", "alice"])
    );
    assert_ne!(
        seed_of(&["p3", "c5", "alice"]),
        seed_of(&["p3", "c5", "bob"])
    );
    assert_ne!(seed_of(&["ab", "c"]), seed_of(&["a", "bc"]));
    let times = |student: &str| {
        let mut rng = Rng::new(seed_of(&["p3", "c5", student]));
        sample_times(&[4.0, 6.5], 24.0, 24, &mut rng)
    };
    assert_eq!(times("alice"), times("alice"));
    assert_ne!(times("alice"), times("bob"));
    let t = times("alice");
    assert_eq!(t[0], 0.0);
    assert!(t.contains(&1.0) && t.contains(&2.0));
    assert!(t.iter().all(|&x| (0.0..=24.0).contains(&x)));
    assert_eq!(t.len(), 25);
}

#[test]
fn points_cover_every_time_scale() {
    // c = 10000, m = k = 1: one sample near 1e-4 s and one near 1e4 s.
    let scales = oscillate::check::points::time_scales(&[
        num_complex::Complex64::new(-9999.9999, 0.0),
        num_complex::Complex64::new(-1.0e-4, 0.0),
    ]);
    assert_eq!(scales.len(), 2);
    let end = oscillate::check::points::horizon(&scales, &[]);
    let mut rng = Rng::new(7);
    let t = sample_times(&scales, end.max(5e4), 24, &mut rng);
    assert!(t.iter().any(|&x| x > 0.0 && x < 1e-3), "{t:?}");
    assert!(t.iter().any(|&x| x > 1e3), "{t:?}");
}

#[test]
fn regime_names_as_students_type_them() {
    let table: &[(&str, Regime)] = &[
        ("undamped", Regime::Undamped),
        ("no damping", Regime::Undamped),
        ("Undamped", Regime::Undamped),
        ("underdamped", Regime::Underdamped),
        ("Under-damped", Regime::Underdamped),
        ("under damped", Regime::Underdamped),
        ("UNDER_DAMPED", Regime::Underdamped),
        ("critically damped", Regime::CriticallyDamped),
        ("Critically-Damped", Regime::CriticallyDamped),
        ("critically_damped", Regime::CriticallyDamped),
        ("critical", Regime::CriticallyDamped),
        ("critical damping", Regime::CriticallyDamped),
        ("  overdamped ", Regime::Overdamped),
        ("over-damped", Regime::Overdamped),
        ("Overdamping", Regime::Overdamped),
    ];
    for (typed, regime) in table {
        let o = check_regime(typed, *regime, "here c² = 1 and 4mk = 4");
        assert!(o.correct, "{typed}: {o:#?}");
        assert_eq!(o.interpreted.as_deref(), Some(regime.words()));
    }
    let o = check_regime(
        "overdamped",
        Regime::Underdamped,
        "here c² = 25 and 4mk = 400",
    );
    assert!(!o.correct);
    assert!(o.feedback[0]
        .starts_with("not overdamped: compare c² with 4mk (here c² = 25 and 4mk = 400)"));
    let o = check_regime("overdampd", Regime::Overdamped, "");
    assert!(!o.correct);
    assert!(
        o.feedback[0].contains("(did you mean `overdamped`?)"),
        "{o:#?}"
    );
    let o = check_regime("bouncy", Regime::Overdamped, "");
    assert!(!o.feedback[0].contains("did you mean"));
    assert!(!check_regime("", Regime::Overdamped, "").correct);
}

#[test]
fn numbers_as_expressions_and_with_units() {
    let g = 4.0 * std::f64::consts::PI.powi(2) * 0.5 / 1.4f64.powi(2);
    let right = [
        "4*pi^2*0.5/1.4^2",
        "10.07",
        "10.07 m/s^2",
        "10.07 m / s^2",
        "4π²·0.5/1.4²",
        "1.007e1",
    ];
    for answer in right {
        let o = check_number(answer, g, 0.005, Some("m/s^2"));
        assert!(o.correct, "{answer}: {o:#?}");
    }
    // A note about the unit when it was left out, none when given.
    assert!(
        check_number("10.07", g, 0.005, Some("m/s^2")).feedback[1].contains("the unit is m/s^2")
    );
    assert_eq!(
        check_number("10.07 m/s^2", g, 0.005, Some("m/s^2"))
            .feedback
            .len(),
        1
    );

    let table: &[(&str, &str)] = &[
        ("10", "10 is off by 0.71% (allowed 0.5%)"),
        (
            "4*pi^2*50/1.4^2",
            "check the units (a factor of 100 or 1000 is off)",
        ),
        ("-10.07", "the sign is wrong"),
        (
            "10.07 kg",
            "the number 10.07 is right, but the unit here is m/s^2, not kg",
        ),
        ("9 kg", "`kg` is not the unit of this answer"),
        ("sqrt(-1)", "is not a finite real number"),
    ];
    for (answer, expected) in table {
        let o = check_number(answer, g, 0.005, Some("m/s^2"));
        assert!(!o.correct, "{answer}");
        assert!(
            o.feedback[0].contains(expected),
            "{answer}: {:#?}",
            o.feedback
        );
    }
    let o = check_number("about ten", g, 0.005, Some("m/s^2"));
    assert!(o.feedback[0].contains("unknown name `about`") && o.feedback[0].contains('^'));
    assert!(
        !o.feedback[0].contains("known here"),
        "no names are known in a number"
    );
    // Minutes for seconds, degrees for radians.
    let o = check_number("5059", 84.3177, 1e-3, Some("min"));
    assert!(o.feedback[0].contains("time units"));
    let o = check_number("22.8", 0.39818, 0.05, Some("rad"));
    assert!(o.feedback[0].contains("degrees"));
    assert!(!check_number("", g, 0.005, None).correct);
}

fn ranges(list: &[(&str, f64, f64)]) -> BTreeMap<String, (f64, f64)> {
    list.iter()
        .map(|(n, lo, hi)| (n.to_string(), (*lo, *hi)))
        .collect()
}

#[test]
fn formulas_with_require() {
    let vars = ranges(&[("m", 1.0, 10.0), ("k", 1.0, 10.0), ("c", 0.0, 2.0)]);
    let p = PreparedFormula::prepare(
        "2*pi/sqrt(k/m - c^2/(4*m^2))",
        &vars,
        Some("c^2 < 4*m*k"),
        0.0,
        &["p5", "T"],
    )
    .expect("prepares");
    for right in [
        "2*pi/sqrt(k/m - c^2/(4*m^2))",
        "4*pi*m/sqrt(4*m*k - c^2)",
        "2π/√(k/m − c²/(4m²))",
    ] {
        assert!(p.check(right).correct, "{right}");
    }
    let o = p.check("2*pi*sqrt(m/k)");
    assert!(!o.correct);
    assert!(
        o.feedback[0].starts_with("differs at c = "),
        "{:#?}",
        o.feedback
    );
    assert!(!p.check("2*pi/sqrt(k/m - c^2/(4*m^2)").correct);
    assert!(p.check("2*pi/sqrt(k/m - c^2/(4*m^2)").feedback[0].contains('^'));
    assert!(!p.check("").correct);
    // A name that is not a variable of the formula.
    assert!(!p.check("2*pi/w").correct);

    // Only points inside the constraint are used: sqrt(4mk − c²) is NaN
    // outside it, and this reference is fine where it is asked.
    let wide = ranges(&[("m", 0.1, 1.0), ("k", 0.1, 1.0), ("c", 0.0, 3.0)]);
    let p = PreparedFormula::prepare("sqrt(4*m*k - c^2)", &wide, Some("c^2 < 4*m*k"), 0.0, &["x"])
        .expect("prepares");
    assert!(p.check("2*sqrt(m*k - c^2/4)").correct);
    // A constraint that no point satisfies is the exercise's error.
    let none = ranges(&[("m", 5.0, 10.0), ("k", 5.0, 10.0), ("c", 0.0, 1.0)]);
    let err = PreparedFormula::prepare("c", &none, Some("c^2 > 4*m*k"), 0.0, &["x"]);
    assert!(matches!(err, Err(PrepareError::Invalid(_))));
    let err = PreparedFormula::prepare("c", &none, Some("c^2 4*m*k"), 0.0, &["x"]);
    assert!(err.is_err());
}

#[test]
fn explicit_reference_instead_of_an_equation() {
    let s = FunctionSpec {
        answer: Some("2*cos(sqrt(2)*t)".to_string()),
        until: Some(20.0),
        ..FunctionSpec::default()
    };
    let p = PreparedFunction::prepare(&s, &["explicit"]).expect("prepares");
    assert!(outcome_for(&p, "2cos(√2 t)", "s").correct);
    let o = outcome_for(&p, "2cos(t)", "s");
    assert!(!o.correct);
    // No equation: no ODE check.
    assert!(o.checks.iter().all(|c| c.name != "ode"));
    // Bad references are errors of the exercise, not of the student.
    let bad = FunctionSpec::default();
    assert!(matches!(
        PreparedFunction::prepare(&bad, &["x"]),
        Err(PrepareError::Invalid(_))
    ));
    let unparsable = FunctionSpec {
        answer: Some("2*cos(".to_string()),
        ..FunctionSpec::default()
    };
    assert!(matches!(
        PreparedFunction::prepare(&unparsable, &["x"]),
        Err(PrepareError::Parse { .. })
    ));
}

#[test]
fn tolerance_is_relative_to_the_size_of_the_motion() {
    // 0.05% off everywhere passes at the default 1e-3; 0.5% does not.
    right(UNDAMPED, "10", "0", "10.005*cos(t)");
    wrong(
        UNDAMPED,
        "10",
        "0",
        "10.05*cos(t)",
        "1.005 times the solution",
    );
    let mut s = spec(UNDAMPED, "10", "0");
    s.tolerance = 0.01;
    assert!(outcome_for(&prepare(&s), "10.05*cos(t)", "s").correct);
    // A tiny motion is judged relative to its own size, not absolutely.
    right("x'' + x = 0", "0.001", "0", "0.001cos(t)");
    wrong("x'' + x = 0", "0.001", "0", "0.0011cos(t)", "1.1 times");
}
