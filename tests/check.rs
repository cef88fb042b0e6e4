//! Table tests of `oscillate::check`: right answers in every form a student
//! types them, each diagnosed mistake with its feedback, undefined values,
//! symbolic parameters, parse errors, partial credit, determinism, regimes,
//! numbers and formulas.

use approx::assert_relative_eq;
use oscillate::check::formula::PreparedFormula;
use oscillate::check::function::{FunctionSpec, PreparedFunction};
use oscillate::check::number::check_number;
use oscillate::check::points::sample_times;
use oscillate::check::regime::check_regime;
use oscillate::check::{Feedback, FeedbackPolicy, Outcome, PrepareError};
use oscillate::numeric::random::{seed_of, Rng};
use oscillate::ode::Regime;
use oscillate::render::prose::feedback::{finding, lines};
use oscillate::render::text::markup;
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
    assert_eq!(o.feedback[0], Feedback::Correct);
    assert!(o.checks.iter().all(|c| c.passed), "{o:#?}");
}

/// The feedback of an outcome as a student reads it under `policy`.
fn words(o: &Outcome, policy: FeedbackPolicy) -> Vec<String> {
    lines(&o.feedback, o.correct, policy)
        .iter()
        .map(markup)
        .collect()
}

/// The kind of the one mistake diagnosed, if any.
fn mistake(o: &Outcome) -> Option<&'static str> {
    let kinds: Vec<&str> = o.mistakes().map(|m| m.kind()).collect();
    assert!(kinds.len() <= 1, "one diagnosis at most: {kinds:?}");
    kinds.first().copied()
}

/// `answer` is wrong, with score 0, and its feedback under the `full`
/// policy contains `expected`.
#[track_caller]
fn wrong(equation: &str, x0: &str, v0: &str, answer: &str, expected: &str) -> Outcome {
    let o = outcome(equation, x0, v0, answer);
    assert!(
        !o.correct,
        "{answer} should be wrong for {equation}: {o:#?}"
    );
    assert_relative_eq!(o.score, 0.0);
    let said = words(&o, FeedbackPolicy::Full);
    assert!(
        said.iter().any(|f| f.contains(expected)),
        "feedback for {answer} should contain {expected:?}: {said:#?}"
    );
    o
}

fn check<'a>(o: &'a Outcome, name: &str) -> &'a oscillate::check::Check {
    o.checks
        .iter()
        .find(|c| c.kind.name() == name)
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
        // A power of a function after a coefficient: cos t = 1 − 2sin²(t/2).
        ("x'' + x = 0", "10", "0", "10(1 - 2sin^2(t/2))"),
        ("x'' + x = 0", "10", "0", "10 - 20sin²(t/2)"),
        (UNDAMPED, "10", "0", "10(2cos^2(t/2) - 1)"),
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
    // sees the missing fast mode, and a right answer passes every check.
    let o = outcome(STIFF, "1", "0", "exp(-t/10000)");
    assert!(check(&o, "matches").passed, "{o:#?}");
    assert!(!check(&o, "x'(0)").passed, "{o:#?}");
    assert!(!o.correct, "{o:#?}");
    assert!(
        matches!(
            &o.feedback[0],
            Feedback::NotTheSolution {
                velocity: Some(_),
                ..
            }
        ),
        "{o:#?}"
    );
}

#[test]
fn each_diagnosed_mistake_is_named() {
    // (equation, x0, v0, answer, the mistake diagnosed, words of its
    // feedback under the `full` policy).
    #[rustfmt::skip]
    let table: &[(&str, &str, &str, &str, &str, &str)] = &[
        // Damping ignored: the undamped motion, in each damped regime.
        (UNDER, "10", "0", "10*cos(t)", "damping_ignored", "the damping term c·x' was ignored"),
        (UNDER, "10", "0", "10*cos(t)", "damping_ignored", "oscillates at α = √(a² − b²) = √(k/m − c²/(4m²)) ≈ 0.968246"),
        (CRITICAL, "10", "0", "10*cos(t)", "damping_ignored", "does not oscillate at all: this system is critically damped"),
        (OVER, "10", "0", "10cos(t)", "damping_ignored", "this system is overdamped"),
        // The natural instead of the damped frequency.
        (UNDER, "10", "0", "exp(-t/4)*(10*cos(t) + 2.5*sin(t))", "natural_frequency", "natural frequency a = √(k/m) ≈ 1"),
        // c/m instead of c/(2m) in the exponent.
        (UNDER, "10", "0", "exp(-t/2)*(10*cos(sqrt(15)*t/4) + (10/sqrt(15))*sin(sqrt(15)*t/4))", "full_rate_exponent", "not e^(−ct/m) = e^(−0.5t)"),
        (CRITICAL, "10", "0", "10*exp(-2*t)*(1 + t)", "full_rate_exponent", "the double root is −b = −c/(2m) = −1"),
        (CRITICAL, "10", "0", "10*exp(-2*t)*(1 + 2*t)", "full_rate_exponent", "factor is e^(−bt) = e^(−ct/(2m)) = e^(−t), not e^(−ct/m) = e^(−2t)"),
        // The phase's sign, in both forms.
        (UNDER, "10", "0", "exp(-t/4)*(10*cos(sqrt(15)*t/4) - (10/sqrt(15))*sin(sqrt(15)*t/4))", "phase_sign", "the sine term (the phase) has the wrong sign"),
        (UNDER, "10", "0", "(8*sqrt(15)/3)*exp(-t/4)*cos(sqrt(15)*t/4 + atan(1/sqrt(15)))", "phase_sign", "the argument is αt − θ, not αt + θ"),
        // The sine term missing.
        (UNDER, "10", "0", "10*exp(-t/4)*cos(sqrt(15)*t/4)", "sine_missing", "the sine term is missing"),
        (UNDER, "10", "0", "10*exp(-t/4)*cos(sqrt(15)*t/4)", "sine_missing", "C2 = (v0 + b·x0)/α ≈ 2.58199"),
        // The two exponentials' coefficients swapped.
        (OVER, "10", "0", "(40/3)*exp(-2*t) - (10/3)*exp(-t/2)", "coefficients_swapped", "coefficients are swapped"),
        (OVER, "10", "0", "(40/3)*exp(-2*t) - (10/3)*exp(-t/2)", "coefficients_swapped", "C1 = (x0·s2 − v0)/(s2 − s1) ≈ -3.33333"),
        // The critical formula for an overdamped system.
        (OVER, "10", "0", "10*exp(-5*t/4)*(1 + 5*t/4)", "critical_formula", "critically damped formula"),
        // A constant factor, and the sign.
        (UNDER, "10", "0", "2*exp(-t/4)*(10*cos(sqrt(15)*t/4) + (10/sqrt(15))*sin(sqrt(15)*t/4))", "constant_factor", "your answer is 2 times the solution"),
        (OVER, "10", "0", "(4/3)*exp(-t/2) - (1/3)*exp(-2*t)", "constant_factor", "0.1 times the solution"),
        (UNDER, "10", "0", "-exp(-t/4)*(10*cos(sqrt(15)*t/4) + (10/sqrt(15))*sin(sqrt(15)*t/4))", "wrong_sign", "wrong sign everywhere"),
        // v0 ignored: the motion released from rest.
        (UNDER, "10", "3", "exp(-t/4)*(10*cos(sqrt(15)*t/4) + (10/sqrt(15))*sin(sqrt(15)*t/4))", "velocity_ignored", "x'(0) = 3 was left out"),
        (CRITICAL, "10", "-4", "10*exp(-t)*(1 + t)", "velocity_ignored", "released from rest"),
        // m = 10 was not divided out: x'' + 10x = 0 solved instead.
        (UNDAMPED, "10", "0", "10*cos(sqrt(10)*t)", "mass_ignored", "divide the equation by m = 10 first"),
    ];
    for (equation, x0, v0, answer, kind, expected) in table {
        let o = wrong(equation, x0, v0, answer, expected);
        assert_eq!(mistake(&o), Some(*kind), "{answer} for {equation}");
    }
    // Not a named mistake: what is right and what is not.
    let o = wrong(
        UNDAMPED,
        "10",
        "0",
        "10*sin(t)",
        "fix the constants C1, C2 from the initial values",
    );
    assert_eq!(mistake(&o), None);
    assert!(o.feedback.contains(&Feedback::FixConstants));
    let o = wrong(
        UNDAMPED,
        "10",
        "0",
        "10*cos(2*t)",
        "the initial values are right; each term must have a form the roots",
    );
    assert!(o.feedback.contains(&Feedback::CheckRoots));
    // x = 0 solves the equation, but is no general solution to fix.
    let o = wrong(UNDAMPED, "10", "0", "0", "starts at rest at equilibrium");
    assert!(o.feedback.contains(&Feedback::ZeroMotion));
    assert!(!o.feedback.contains(&Feedback::FixConstants));
}

/// A frequency rounded to four digits starts right and solves the equation to
/// the tolerance, yet drifts out of phase: the feedback says so instead of
/// listing nothing wrong.
#[test]
fn rounded_numbers_that_drift_are_named() {
    // x'' + (9.8/1.15)x = 0: a = 2.91920…, so 2.919 is off by 7e-5.
    let pendulum = "x'' + (9.8/1.15)*x = 0";
    let o = wrong(
        pendulum,
        "5*pi/180",
        "0",
        "0.0873*cos(2.919*t)",
        "drifts away from the solution",
    );
    let Some(Feedback::Drifts { from, .. }) = o
        .feedback
        .iter()
        .find(|f| matches!(f, Feedback::Drifts { .. }))
    else {
        panic!("no drift: {:#?}", o.feedback)
    };
    // Not at the start: the first periods agree.
    assert!(*from > 2.0, "from t = {from}");
    assert!(o.checks.iter().filter(|c| !c.passed).count() == 1, "{o:#?}");
    // More digits pass; a frequency far off fails the equation instead.
    right(pendulum, "5*pi/180", "0", "0.0872665*cos(2.919202*t)");
    let o = wrong(
        pendulum,
        "5*pi/180",
        "0",
        "0.0873*cos(2.9*t)",
        "does not satisfy the differential equation",
    );
    assert!(!o
        .feedback
        .iter()
        .any(|f| matches!(f, Feedback::Drifts { .. })));
}

#[test]
fn feedback_policy_hides_the_references_values() {
    // Damping ignored: `hint` names the mistake without a = 1, b = 0.25 or
    // α ≈ 0.968246; `full` gives them; `verdict` says only that it is wrong.
    let o = outcome(UNDER, "10", "0", "10*cos(t)");
    assert_eq!(mistake(&o), Some("damping_ignored"));
    let full = words(&o, FeedbackPolicy::Full).join(" | ");
    let hint = words(&o, FeedbackPolicy::Hint).join(" | ");
    assert!(
        full.contains("≈ 0.968246") && full.contains("e^(−0.25t)"),
        "{full}"
    );
    assert!(hint.contains("the damping term c·x' was ignored"), "{hint}");
    for secret in ["0.968246", "0.25", "≈"] {
        assert!(!hint.contains(secret), "{secret} in {hint}");
    }
    assert_eq!(words(&o, FeedbackPolicy::Verdict), ["not correct"]);
    // Checks: the expected values only under `full`.
    let o = outcome(UNDER, "10", "0", "10*exp(-t/4)*cos(sqrt(15)*t/4)");
    let v0 = check(&o, "x'(0)");
    assert_eq!(finding(v0, FeedbackPolicy::Full), "yours -2.5, expected 0");
    assert_eq!(finding(v0, FeedbackPolicy::Hint), "yours -2.5");
    // A wrong constant: `hint` says x(0) is wrong, `full` what it should be.
    let o = outcome(UNDAMPED, "10", "0", "10*sin(t)");
    let hint = words(&o, FeedbackPolicy::Hint).join(" | ");
    assert!(hint.contains("x(0) is not right (yours is 0)"), "{hint}");
    assert!(!hint.contains("should be"), "{hint}");
    let full = words(&o, FeedbackPolicy::Full).join(" ");
    assert!(full.contains("x(0) should be 10, yours is 0"), "{full}");
    // Coefficients swapped: no C1, C2, s1, s2 values under `hint`.
    let o = outcome(OVER, "10", "0", "(40/3)*exp(-2*t) - (10/3)*exp(-t/2)");
    let hint = words(&o, FeedbackPolicy::Hint).join(" ");
    assert!(
        hint.contains("coefficients are swapped") && !hint.contains("3.33333"),
        "{hint}"
    );
    // A right answer is `correct` under every policy.
    let o = outcome(UNDAMPED, "10", "0", "10cos(t)");
    for policy in [
        FeedbackPolicy::Verdict,
        FeedbackPolicy::Hint,
        FeedbackPolicy::Full,
    ] {
        assert_eq!(words(&o, policy), ["correct"]);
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
    assert_eq!(mistake(&o), Some("sine_missing"));
    // Undamped: "damping ignored" cannot apply.
    let o = wrong(UNDAMPED, "10", "0", "20*cos(t)", "2 times the solution");
    assert_eq!(mistake(&o), Some("constant_factor"));
    // A right answer has no diagnosis.
    let o = outcome(
        UNDER,
        "10",
        "0",
        "exp(-t/4)*(10*cos(sqrt(15)*t/4) + (10/sqrt(15))*sin(sqrt(15)*t/4))",
    );
    assert_eq!(mistake(&o), None);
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
    assert!(matches!(
        o.feedback[0],
        Feedback::Undefined { nan: false, .. }
    ));
    assert!(words(&o, FeedbackPolicy::Hint)[0].contains("division by zero"));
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

/// A term too small to see over the horizon that grows past it is found
/// by the residual past the horizon (`beyond_horizon`), where a bounded
/// motion lets it show; right answers of every regime, in forms whose terms
/// grow or shrink far out, stay right.
#[test]
fn terms_that_grow_past_the_horizon_are_wrong() {
    // The horizon of 10x'' + 10x = 0: three periods.
    let horizon = 6.0 * std::f64::consts::PI;
    for answer in [
        "10cos(t) + exp(t - 60)",
        "10cos(t) + exp(t - 600)",
        "10cos(t) + t^8/1e16",
        "10cos(t) + 1e-30 cosh(t)",
    ] {
        let o = wrong(UNDAMPED, "10", "0", answer, "not the solution");
        assert!(check(&o, "matches").passed, "{answer}: {o:#?}");
        match check(&o, "ode").finding {
            oscillate::check::Finding::Residual { at: Some(t), .. } => {
                assert!(t > horizon, "{answer}: at t = {t}")
            }
            ref other => panic!("{answer}: {other:?}"),
        }
    }
    let damped = "exp(-t/4)*(10*cos(sqrt(15)*t/4) + (10/sqrt(15))*sin(sqrt(15)*t/4))";
    wrong(
        UNDER,
        "10",
        "0",
        &format!("{damped} + exp(t/2 - 40)"),
        "not the solution",
    );
    // Right answers whose parts overflow or underflow far out.
    right(UNDER, "10", "0", damped);
    right(
        OVER,
        "10",
        "0",
        "(10*cosh(3*t/4) + (50/3)*sinh(3*t/4))*exp(-5*t/4)",
    );
    right(OVER, "10", "0", "(40/3)*exp(-t/2) - (10/3)*exp(-2*t)");
    right(CRITICAL, "10", "0", "10*exp(-t)*(1 + t)");
    right(UNDAMPED, "10", "0", "10.0000001*cos(0.99999999*t)");
    // A motion that grows (a negative k) is not looked at past the horizon:
    // there, e^(−t) written as cosh(t) − sinh(t) is a difference of huge
    // numbers, and its rounding would pass for a residual.
    right("x'' - x = 0", "1", "-1", "cosh(t) - sinh(t)");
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
    assert_eq!(mistake(&o), Some("constant_factor"));
    let said = &words(&o, FeedbackPolicy::Hint)[0];
    assert!(
        said.contains("a constant multiple of the solution"),
        "{said}"
    );
    assert!(said.contains("(checked with x0 = "), "{said}");
    // The factor, which divided out gives the reference, only under `full`.
    assert!(!said.contains("times the solution"), "{said}");
    let said = &words(&o, FeedbackPolicy::Full)[0];
    assert!(said.contains(" times the solution"), "{said}");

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
            !o.checks[0].passed && o.checks[0].kind.name() == "parses",
            "{o:#?}"
        );
        assert!(
            matches!(o.feedback[0], Feedback::Unreadable { .. }),
            "{o:#?}"
        );
        // The caret is shown under every policy.
        for policy in [FeedbackPolicy::Verdict, FeedbackPolicy::Hint] {
            let said = &words(&o, policy)[0];
            assert!(said.starts_with("your answer could not be read:"), "{said}");
            assert!(said.contains('^'), "caret under the span: {said}");
        }
    }
    let o = outcome(UNDER, "10", "0", "10 cos(t");
    assert!(words(&o, FeedbackPolicy::Hint)[0].contains("missing `)`"));
    // Empty answers.
    assert_eq!(Outcome::empty().feedback, [Feedback::Empty]);
}

#[test]
fn interpreted_is_always_echoed() {
    let o = outcome(UNDAMPED, "10", "0", "x(t) = 10 cos t");
    assert_eq!(o.interpreted.as_deref(), Some("10*cos(t)"));
    assert_eq!(
        finding(check(&o, "parses"), FeedbackPolicy::Hint),
        "read as 10*cos(t)"
    );
    let o = outcome(UNDAMPED, "10", "0", "2t");
    assert_eq!(o.interpreted.as_deref(), Some("2*t"));
}

#[test]
fn independent_checks_are_reported() {
    let o = outcome(UNDER, "10", "0", "10*exp(-t/4)*cos(sqrt(15)*t/4)");
    let names: Vec<String> = o.checks.iter().map(|c| c.kind.name()).collect();
    assert_eq!(names, ["parses", "x(0)", "x'(0)", "ode", "matches"]);
    assert!(check(&o, "x(0)").passed);
    assert!(!check(&o, "x'(0)").passed);
    assert_eq!(
        finding(check(&o, "x'(0)"), FeedbackPolicy::Full),
        "yours -2.5, expected 0"
    );
    assert!(
        check(&o, "ode").passed,
        "cos alone still solves the equation"
    );
    assert!(!check(&o, "matches").passed);
    // The dependent variable's name follows the equation.
    let o = outcome("θ'' + 4θ = 0", "1", "0", "cos(2t)");
    assert!(o.checks.iter().any(|c| c.kind.name() == "θ(0)"), "{o:#?}");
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
    // Right is 1, and without partial credit a wrong answer is 0.
    assert_relative_eq!(with(UNDAMPED, "10cos(t)").score, 1.0);
    assert_relative_eq!(outcome(CRITICAL, "10", "0", "10*exp(-t)").score, 0.0);
}

#[test]
fn partial_credit_never_pays_for_a_trivial_answer() {
    // Each rule with answers that must not earn it (exercises/README.md):
    // 0 solves every homogeneous equation and has x'(0) = 0 right; a
    // constant has x(0) right; an answer with the right initial values but
    // the wrong roots does not solve the equation.
    let with = |equation: &str, answer: &str| {
        let mut s = spec(equation, "10", "0");
        s.partial_credit = true;
        outcome_for(&prepare(&s), answer, "s").score
    };
    for equation in [UNDAMPED, UNDER, CRITICAL, OVER] {
        for answer in [
            "0",
            "3",
            "10",
            "0*cos(t)",
            "1e-9*cos(t)",
            "t + 1",
            "t^2 + 10",
        ] {
            assert_relative_eq!(with(equation, answer), 0.0, epsilon = 0.0);
        }
    }
    // Right initial values on the wrong curve (damping ignored): nothing.
    assert_relative_eq!(with(UNDER, "10*cos(t)"), 0.0);
    assert_relative_eq!(with(UNDAMPED, "10*cos(sqrt(10)*t)"), 0.0);
    // A tiny multiple of a solution is trivial too.
    assert_relative_eq!(with(UNDAMPED, "1e-9*sin(t)"), 0.0);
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
    let scales = oscillate::ode::scales::time_scales(&[
        num_complex::Complex64::new(-9999.9999, 0.0),
        num_complex::Complex64::new(-1.0e-4, 0.0),
    ]);
    assert_eq!(scales.len(), 2);
    let end = oscillate::ode::scales::horizon(&scales, &[]);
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
        // `dampened`, as the word is often said.
        ("underdampened", Regime::Underdamped),
        ("Over-dampened", Regime::Overdamped),
        ("critically dampened", Regime::CriticallyDamped),
        ("undampened", Regime::Undamped),
    ];
    for (typed, regime) in table {
        let o = check_regime(typed, &[*regime], None);
        assert!(o.correct, "{typed}: {o:#?}");
        assert_eq!(o.interpreted.as_deref(), Some(regime.words()));
    }
    let sides = Some(("25".to_string(), "400".to_string()));
    let o = check_regime("overdamped", &[Regime::Underdamped], sides);
    assert!(!o.correct);
    assert!(words(&o, FeedbackPolicy::Full)[0]
        .starts_with("not overdamped: compare c² with 4mk (here c² = 25 and 4mk = 400)"));
    // c² and 4mk are the part's numbers: only under `full`.
    assert!(words(&o, FeedbackPolicy::Hint)[0].starts_with("not overdamped: compare c² with 4mk: "));
    let o = check_regime("overdampd", &[Regime::Overdamped], None);
    assert!(!o.correct);
    assert!(
        words(&o, FeedbackPolicy::Hint)[0].contains("(did you mean `overdamped`?)"),
        "{o:#?}"
    );
    let o = check_regime("bouncy", &[Regime::Overdamped], None);
    assert!(!words(&o, FeedbackPolicy::Hint)[0].contains("did you mean"));
    assert!(!check_regime("", &[Regime::Overdamped], None).correct);
    // On a decimal boundary both names the rule allows are right, with a note.
    let both = [Regime::CriticallyDamped, Regime::Overdamped];
    let o = check_regime("overdamped", &both, None);
    assert!(o.correct);
    assert!(o
        .feedback
        .iter()
        .any(|f| matches!(f, Feedback::BoundaryAccepted { .. })));
    assert!(check_regime("critically damped", &both, None).correct);
    assert!(!check_regime("underdamped", &both, None).correct);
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
    assert_eq!(
        check_number("10.07", g, 0.005, Some("m/s^2")).feedback[1],
        Feedback::UnitNote {
            unit: "m/s^2".to_string()
        }
    );
    assert_eq!(
        check_number("10.07 m/s^2", g, 0.005, Some("m/s^2"))
            .feedback
            .len(),
        1
    );

    let table: &[(&str, &str)] = &[
        ("10", "10 is off by 0.71% (allowed 0.5%)"),
        ("10", "10 is not within 0.5% of the answer"),
        (
            "4*pi^2*50/1.4^2",
            "check the units (a factor of 100 or 1000 is off)",
        ),
        ("-10.07", "the sign is wrong"),
        (
            "10.07 kg",
            "you gave a mass (kg); the question asks for an acceleration, in m/s^2; the number 10.07 is right",
        ),
        ("9 kg", "you gave a mass (kg)"),
        ("9 bananas", "`bananas` is not a unit this program knows"),
        ("sqrt(-1)", "is not a finite real number"),
    ];
    for (answer, expected) in table {
        let o = check_number(answer, g, 0.005, Some("m/s^2"));
        assert!(!o.correct, "{answer}");
        // `full` shows the error; `hint` the numbers of the answer alone.
        let said: Vec<String> = [FeedbackPolicy::Full, FeedbackPolicy::Hint]
            .into_iter()
            .map(|p| words(&o, p)[0].clone())
            .collect();
        assert!(
            said.iter().any(|w| w.contains(expected)),
            "{answer}: {said:#?}"
        );
    }
    assert!(!words(&check_number("10", g, 0.005, None), FeedbackPolicy::Hint)[0].contains("0.71"));
    let o = check_number("nearly ten", g, 0.005, Some("m/s^2"));
    let said = &words(&o, FeedbackPolicy::Hint)[0];
    assert!(said.contains("unknown name `nearly`") && said.contains('^'));
    assert!(
        !said.contains("known here"),
        "no names are known in a number"
    );
    // Minutes for seconds, degrees for radians.
    let o = check_number("5059", 84.3177, 1e-3, Some("min"));
    assert!(words(&o, FeedbackPolicy::Hint)[0].contains("time units"));
    let o = check_number("22.8", 0.39818, 0.05, Some("rad"));
    assert!(words(&o, FeedbackPolicy::Hint)[0].contains("degrees"));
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
        words(&o, FeedbackPolicy::Full)[0].starts_with("differs at c = "),
        "{:#?}",
        o.feedback
    );
    assert!(!words(&o, FeedbackPolicy::Hint)[0].contains("expected"));
    assert!(!p.check("2*pi/sqrt(k/m - c^2/(4*m^2)").correct);
    assert!(words(
        &p.check("2*pi/sqrt(k/m - c^2/(4*m^2)"),
        FeedbackPolicy::Hint
    )[0]
    .contains('^'));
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
    assert!(o.checks.iter().all(|c| c.kind.name() != "ode"));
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

#[test]
fn reading_warnings_reach_the_student_in_every_part_kind() {
    let warnings = |o: &Outcome| {
        o.feedback
            .iter()
            .filter(|f| matches!(f, Feedback::Warning { .. }))
            .count()
    };
    // A number part: `1/2pi` is read as π/2, with a word about it.
    let o = check_number("1/2pi", 1.0 / (2.0 * std::f64::consts::PI), 1e-3, None);
    assert!(!o.correct);
    assert_eq!(warnings(&o), 1, "{o:#?}");
    // A formula part: `sqrt(4km-c^2)/2m` is read as (…/2)·m.
    let vars = ranges(&[("m", 1.0, 10.0), ("k", 1.0, 10.0), ("c", 0.0, 2.0)]);
    let p = PreparedFormula::prepare(
        "sqrt(4*k*m - c^2)/(2*m)",
        &vars,
        Some("c^2 < 4*m*k"),
        0.0,
        &["w", "w"],
    )
    .unwrap();
    let o = p.check("sqrt(4k m-c^2)/2m");
    assert!(!o.correct);
    assert_eq!(warnings(&o), 1, "{o:#?}");
    // A function part, the habit twice: said once.
    let o = outcome(UNDAMPED, "10", "0", "1/2t + 1/2t");
    assert_eq!(warnings(&o), 1, "{o:#?}");
    // `e^-t/2` warns like `e^-2t`.
    let o = outcome(UNDER, "10", "0", "10e^-t/4");
    assert_eq!(warnings(&o), 1, "{o:#?}");
}

/// An answer whose constants are right to the digits typed, rounded too far
/// for the tolerance, is told so and how many digits to keep, not to fix its
/// constants from the initial values.
#[test]
fn constants_right_to_their_digits_are_told_to_keep_more() {
    let equation = "x'' + 3x' + 2x = 0";
    // 17/21 e^(−t) − 10/21 e^(−2t), to three digits.
    let o = wrong(
        equation,
        "1/3",
        "1/7",
        "0.810 e^(-t) - 0.476 e^(-2t)",
        "x(0) should be 0.333333, yours is 0.334",
    );
    assert!(o.feedback.contains(&Feedback::RoundedConstants {
        digits: 3,
        needed: Some(4)
    }));
    assert!(!o.feedback.contains(&Feedback::FixConstants));
    for policy in [FeedbackPolicy::Hint, FeedbackPolicy::Full] {
        let said = words(&o, policy);
        assert_eq!(
            said.last().map(String::as_str),
            Some("your numbers are right to the digits you typed, but 3 significant digits are too few for this question's tolerance: keep at least 4 in each (and round only at the end), or write exact values (fractions, square roots, pi)"),
            "{said:#?}"
        );
        assert!(
            !said.iter().any(|l| l.contains("fix the constants")),
            "{said:#?}"
        );
    }
    // Four digits are enough, as the feedback says.
    right(equation, "1/3", "1/7", "0.8095 e^(-t) - 0.4762 e^(-2t)");
    // Constants that are not the reference's rounded still get told to fix
    // them: 0.80 is 0.8095 rounded to one digit, not two.
    let o = wrong(
        equation,
        "1/3",
        "1/7",
        "0.80 e^(-t) - 0.476 e^(-2t)",
        "fix the constants C1, C2 from the initial values",
    );
    assert!(!o
        .feedback
        .iter()
        .any(|f| matches!(f, Feedback::RoundedConstants { .. })));
    // A one-term answer off by its rounding is no constant factor mistake.
    let o = wrong(
        UNDAMPED,
        "10/3",
        "0",
        "3.33cos(t)",
        "3 significant digits are too few",
    );
    assert_eq!(mistake(&o), None);
    // A frequency rounded too far drifts, and is told so.
    let o = wrong(
        "x'' + (9.8/1.15)*x = 0",
        "5*pi/180",
        "0",
        "0.0873*cos(2.919*t)",
        "your numbers are right to the digits you typed, but 3 significant digits are too few for this question's tolerance: keep at least ",
    );
    assert!(o
        .feedback
        .iter()
        .any(|f| matches!(f, Feedback::Drifts { .. })));
    // The digits it asks for pass at the student's points: 0.08727 and
    // 2.919 to four, or 0.087266 and 2.9192 to five.
    let Some(Feedback::RoundedConstants {
        needed: Some(needed),
        ..
    }) = o.feedback.last()
    else {
        panic!("{:#?}", o.feedback)
    };
    let kept = match needed {
        4 => "0.08727*cos(2.919*t)",
        5 => "0.087266*cos(2.9192*t)",
        n => panic!("{n} digits"),
    };
    right("x'' + (9.8/1.15)*x = 0", "5*pi/180", "0", kept);
}

/// An answer wrong by a term, or by a number that is not a rounding of the
/// right one, is never said to be rounded too far.
#[test]
fn answers_wrong_by_a_term_are_not_called_rounded() {
    let rounded = |o: &Outcome| {
        o.feedback
            .iter()
            .any(|f| matches!(f, Feedback::RoundedConstants { .. }))
            || words(o, FeedbackPolicy::Full)
                .iter()
                .any(|l| l.contains("rounded too far") || l.contains("right to the digits"))
    };
    let undamped = "x'' + 4x = 0";
    for answer in [
        "cos(2t) + 1e-6 t^3",
        "cos(2t) + 0.000001 t^3",
        "cos(2.0t) + 0.000001 t^3",
    ] {
        let o = outcome(undamped, "1", "0", answer);
        assert!(!o.correct && !rounded(&o), "{answer}: {o:#?}");
    }
    // Drifting answers whose decimals do not round the right values: a term
    // (t·sin 2t) or a frequency (2.001 is no rounding of 2).
    for answer in [
        "cos(2t) + 0.0005 t sin(2t)",
        "cos(2.0t) + 0.0005 t sin(2.0t)",
        "cos(2.001t)",
    ] {
        let o = wrong(
            undamped,
            "1",
            "0",
            answer,
            "it is off by more than rounding explains (no values the digits you typed stand for make it right): look for a frequency, a decay rate or a term that is slightly off, whose error grows with time",
        );
        assert!(
            o.feedback
                .iter()
                .any(|f| matches!(f, Feedback::Drifts { .. })),
            "{answer}"
        );
        assert!(!rounded(&o), "{answer}: {o:#?}");
        assert!(o
            .feedback
            .contains(&Feedback::SlightlyOff { checked: true }));
    }
}

/// A value too large for a double is not called infinite: the feedback
/// gives its size; a pole still is infinite.
#[test]
fn values_too_large_for_a_double_are_not_called_infinite() {
    let o = wrong(
        UNDAMPED,
        "10",
        "0",
        "10*cos(t) + exp(t^3)",
        "your answer is too large to evaluate (about ",
    );
    assert!(matches!(
        o.feedback[0],
        Feedback::Undefined {
            nan: false,
            too_large: Some(_),
            ..
        }
    ));
    let all: Vec<String> = words(&o, FeedbackPolicy::Full)
        .into_iter()
        .chain(o.checks.iter().map(|c| finding(c, FeedbackPolicy::Full)))
        .collect();
    assert!(
        all.iter()
            .all(|l| !l.contains("infinite") && !l.contains("inf ") && !l.ends_with("inf")),
        "{all:#?}"
    );
    assert!(
        all.iter()
            .any(|l| l.contains("relative residual too large to evaluate, or undefined")),
        "{all:#?}"
    );
    let o = wrong(
        UNDER,
        "10",
        "0",
        "1/(t-1)",
        "your answer is infinite at t = 1",
    );
    assert!(matches!(
        o.feedback[0],
        Feedback::Undefined {
            too_large: None,
            ..
        }
    ));
}

/// `oscillate check` says the same for the brief's rounded answer, under
/// both policies that name mistakes.
#[test]
fn the_command_tells_rounded_constants_to_keep_more_digits() {
    for policy in ["hint", "full"] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_oscillate"))
            .args([
                "check",
                "x'' + 3x' + 2x = 0",
                "--x0",
                "1/3",
                "--v0",
                "1/7",
                "--answer",
                "0.810 e^(-t) - 0.476 e^(-2t)",
                "--feedback",
                policy,
            ])
            .output()
            .unwrap();
        let text = String::from_utf8(out.stdout).unwrap();
        assert!(
            text.contains("  - your numbers are right to the digits you typed, but 3 significant digits are too few for this question's tolerance: keep at least 4 in each (and round only at the end), or write exact values (fractions, square roots, pi)\n"),
            "{policy}: {text}"
        );
        assert!(!text.contains("fix the constants"), "{policy}: {text}");
    }
}
